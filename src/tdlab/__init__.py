"""tdlab: reinforcement learning from the Bellman equations to deep agents."""

__version__ = "0.1.0"

from tdlab.envs import register_envs as _register_envs

# Make every ``tdlab/...`` id available to ``gymnasium.make`` on ``import tdlab``.
_register_envs()
