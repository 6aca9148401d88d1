"""Multi-agent environments: tdlab's ids for PettingZoo ``ParallelEnv``s.

Gymnasium's registry holds single-agent envs only, so tdlab keeps its own for
its multi-agent ones (the ``marl`` extra: PettingZoo, SUMO, rware). Entry
points are imported on first use, so ``import tdlab`` never imports SUMO:

>>> from tdlab.envs.multiagent import MULTIAGENT_ENV_IDS, is_multiagent_id
>>> "tdlab/TrafficSignals-v0" in MULTIAGENT_ENV_IDS, is_multiagent_id("CartPole-v1")
(True, False)

:func:`make_parallel` builds one by id; an AEC env (PettingZoo's other API)
is turned into a parallel one by PettingZoo's own converter
(:func:`pettingzoo.utils.conversions.aec_to_parallel`).
"""

from __future__ import annotations

import importlib
from typing import Any

from tdlab.errors import ConfigError

#: id -> (entry point "module:attribute", default kwargs, one-line description).
_REGISTRY: dict[str, tuple[str, dict[str, Any], str]] = {
    "tdlab/TrafficSignals-v0": (
        "tdlab.envs.traffic:TrafficSignalsEnv",
        {},
        "Traffic signals on SUMO: one agent per signalised junction, queues in, green phases out.",
    ),
    "tdlab/Warehouse-v0": (
        "tdlab.envs.warehouse:WarehouseEnv",
        {},
        "The multi-robot warehouse of Papoudakis et al. (2021, rware): robots fetch and deliver shelves.",
    ),
}

#: The multi-agent ids tdlab ships.
MULTIAGENT_ENV_IDS: tuple[str, ...] = tuple(_REGISTRY)


def is_multiagent_id(env_id: Any) -> bool:
    """Whether ``env_id`` names one of tdlab's multi-agent envs."""
    return isinstance(env_id, str) and env_id in _REGISTRY


def describe(env_id: str) -> str:
    """The one-line description of a multi-agent id."""
    return _REGISTRY[env_id][2]


def _load(entry: str) -> Any:
    module, _, attr = entry.partition(":")
    try:
        mod = importlib.import_module(module)
    except ImportError as e:
        raise ConfigError(
            f"{entry.split(':')[1]} needs the 'marl' extra ({e}); install it with "
            "pip install 'tdlab[marl]'."
        ) from e
    return getattr(mod, attr)


def make_parallel(env_id: str, **kwargs: Any) -> Any:
    """A PettingZoo ``ParallelEnv`` by tdlab id, its registered defaults overridden by ``kwargs``.

    Raises:
        ConfigError: for an unknown id (naming the known ones) or a missing extra.
    """
    if env_id not in _REGISTRY:
        known = ", ".join(MULTIAGENT_ENV_IDS)
        raise ConfigError(f"unknown multi-agent env {env_id!r}; tdlab has {known}.")
    entry, defaults, _ = _REGISTRY[env_id]
    return _load(entry)(**{**defaults, **kwargs})


def as_parallel(env: Any) -> Any:
    """``env`` as a ``ParallelEnv``: parallel envs as they are, AEC envs through PettingZoo's converter.

    Raises:
        ConfigError: when ``env`` is neither.
    """
    from pettingzoo.utils.env import AECEnv, ParallelEnv

    if isinstance(env, ParallelEnv):
        return env
    if isinstance(env, AECEnv):
        from pettingzoo.utils.conversions import aec_to_parallel

        return aec_to_parallel(env)
    raise ConfigError(f"expected a PettingZoo ParallelEnv or AECEnv, got {type(env).__name__}.")
