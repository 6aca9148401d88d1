"""Multi-armed bandits (Sutton & Barto, chapter 2): the batched testbed and four learners.

Build them through :func:`tdlab.make_agent` with ``epsilon-greedy``, ``ucb``,
``thompson`` or ``gradient-bandit``:

>>> import tdlab
>>> agent = tdlab.make_agent("epsilon-greedy", "tdlab/Bandit-v0", runs=20, epsilon=0.1)
>>> agent.learn(total_steps=100).curves()["mean_reward"].shape
(100,)
"""

from __future__ import annotations

from tdlab.bandits.agents import (
    BanditAgent,
    EpsilonGreedyConfig,
    GradientBanditConfig,
    ThompsonConfig,
    UCBConfig,
)
from tdlab.bandits.testbed import BanditBatch, GymBanditBatch

__all__ = [
    "BanditAgent",
    "BanditBatch",
    "EpsilonGreedyConfig",
    "GradientBanditConfig",
    "GymBanditBatch",
    "ThompsonConfig",
    "UCBConfig",
]
