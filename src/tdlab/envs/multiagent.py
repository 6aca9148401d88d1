"""Multi-agent environments: tdlab's ids for PettingZoo ``ParallelEnv``s.

Gymnasium's registry holds single-agent envs only, so tdlab keeps its own for
its multi-agent ones (the ``marl`` extra: PettingZoo, SUMO, rware). Entry
points are imported on first use, so ``import tdlab`` never imports SUMO:

>>> from tdlab.envs.multiagent import MULTIAGENT_ENV_IDS, is_multiagent_id
>>> "tdlab/TrafficSignals-v0" in MULTIAGENT_ENV_IDS, is_multiagent_id("CartPole-v1")
(True, False)

:func:`make_parallel` builds one by id; an AEC env (PettingZoo's other API)
is turned into a parallel one by PettingZoo's own converter
(:func:`pettingzoo.utils.conversions.aec_to_parallel`). :func:`play_episodes`
plays episodes with any policy or controller and collects the returns and the
env's team metrics (:func:`team_metrics`), for evaluations and benchmarks.
"""

from __future__ import annotations

import importlib
from typing import Any

import numpy as np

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


def team_metrics(infos: dict[str, Any]) -> dict[str, float]:
    """The env's team metrics in an episode's last infos.

    They are the numbers an env reports at an episode's end: the ``"metrics"``
    dict of an agent's last ``info`` (TrafficSignals) and that info's other
    numeric scalars (Warehouse's ``deliveries``), from the first agent that has any.

    >>> team_metrics({"a": {"metrics": {"mean_delay": 3.0}, "deliveries": 2, "action_mask": [1]}})
    {'mean_delay': 3.0, 'deliveries': 2.0}
    """
    out: dict[str, float] = {}
    for info in infos.values():
        if not isinstance(info, dict):
            continue
        nested = info.get("metrics")
        if isinstance(nested, dict):
            for k, v in nested.items():
                if _is_number(v):
                    out.setdefault(str(k), float(v))
        for k, v in info.items():
            if k not in ("metrics", "action_mask") and _is_number(v):
                out.setdefault(str(k), float(v))
        if out:
            break
    return out


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def play_episodes(act: Any, make_env: Any, seeds: Any) -> dict[str, Any]:
    """Episodes of a fresh parallel env per ``act(env, obs, infos) -> actions``, one per seed.

    Returns ``{"team": (E,) team returns, "returns": (E, agents) each agent's
    return (``possible_agents`` order), "lengths": (E,), "truncated": (E,) bool,
    "metrics": [the env's team metrics per episode]}``.
    """
    seeds = [int(s) for s in seeds]
    env = make_env()
    team, lengths, truncated, metrics = [], [], [], []
    names = list(env.possible_agents)
    returns = np.zeros((len(seeds), len(names)))
    try:
        for e, s in enumerate(seeds):
            obs, infos = env.reset(seed=s)
            total, n, cut = 0.0, 0, False
            while env.agents:
                obs, rewards, _, truncs, infos = env.step(act(env, obs, infos))
                total += float(sum(float(v) for v in rewards.values()))
                for i, a in enumerate(names):
                    returns[e, i] += float(rewards.get(a, 0.0))
                n += 1
                cut = cut or any(bool(v) for v in truncs.values())
            team.append(total)
            lengths.append(n)
            truncated.append(cut)
            metrics.append(team_metrics(infos))
    finally:
        env.close()
    return {
        "team": np.asarray(team, dtype=float),
        "returns": returns,
        "lengths": np.asarray(lengths, dtype=np.int64),
        "truncated": np.asarray(truncated, dtype=bool),
        "metrics": metrics,
    }
