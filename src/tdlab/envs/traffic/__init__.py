"""Traffic-signal control on SUMO: ``tdlab/TrafficSignals-v0`` and what it is made of.

* :mod:`~tdlab.envs.traffic.sumo`: finding SUMO, libsumo or TraCI, one simulation's lifetime;
* :mod:`~tdlab.envs.traffic.nets`: grid nets from ``netgenerate``, the shipped nets, a net's signals;
* :mod:`~tdlab.envs.traffic.demand`: seeded Poisson demand written as a ``.rou.xml``;
* :mod:`~tdlab.envs.traffic.env`: :class:`TrafficSignalsEnv`, the PettingZoo ParallelEnv;
* :mod:`~tdlab.envs.traffic.metrics`: the team metrics from SUMO's tripinfo output;
* :mod:`~tdlab.envs.traffic.controllers`: fixed-time, max-pressure, longest-queue-first, random;
* :mod:`~tdlab.envs.traffic.render`: the matplotlib picture behind ``render_mode="rgb_array"``.
"""

from tdlab.envs.traffic.env import TrafficSignalsEnv
from tdlab.envs.traffic.sumo import SimulationDied

__all__ = ["SimulationDied", "TrafficSignalsEnv"]
