"""Tabular learning: Monte Carlo, TD, SARSA, Q-learning and friends, batched over runs."""

from tdlab import numba_cache

# Before any kernel of the package is defined: stamp their disk cache (see tdlab.numba_cache).
numba_cache.install()

from tdlab.episodes import EpisodeLog  # noqa: E402
from tdlab.tabular.core import (  # noqa: E402
    GymBatch,
    ModelBatch,
    TabularAgent,
    TabularConfig,
    make_batch,
)

__all__ = ["EpisodeLog", "GymBatch", "ModelBatch", "TabularAgent", "TabularConfig", "make_batch"]
