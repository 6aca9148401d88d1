"""Multi-agent learners on PettingZoo parallel envs (the ``marl`` extra).

* :mod:`tdlab.marl.vector`: a parallel env's agents as rows of a Gymnasium vector env;
* :mod:`tdlab.marl.ppo`: IPPO and MAPPO, tdlab's PPO over those rows with one shared network.
"""
