"""Independent Q-learning (Tan 1993): one tabular Q-learner per agent, on discretized observations.

Each agent of a PettingZoo parallel env is one *run* of tdlab's tabular
Q-learning (:class:`tdlab.tabular.core.TabularAgent` with the compiled
``q-learning`` update of :mod:`tdlab.tabular.td_control`): the runs' tables
``Q[agent, state, action]`` are the agents' own, they step together because
they share one env (:class:`AgentsBatch`), and each learns as if the others
were part of its environment, which is what makes the problem non-stationary
for every one of them (the chapter's open research problem).

Observations are discretized per agent (:class:`Discretizer`): every column of
the flattened observation is cut into ``bins`` equal bins over its bounds
(the Box's, or ``bounds``), and each distinct tuple of bin numbers gets the
next free state number the first time it is seen, up to ``max_states``; so the
table holds only the states the agents visit, not ``bins ** columns``.

All agents must have the same number of actions (the tables share their
shape) and must end their episodes together (the runs restart together).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from gymnasium import spaces

from tdlab.errors import ConfigError
from tdlab.tabular.core import TabularAgent
from tdlab.tabular.td_control import OneStepTD, TDControlConfig
from tdlab.validate import check_positive_int


@dataclasses.dataclass
class IQLConfig(TDControlConfig):
    """Q-learning's hyperparameters (see :class:`~tdlab.tabular.core.TabularConfig`), plus:

    Attributes:
        bins: equal-width bins per observation column (a Discrete observation keeps its values).
        bounds: ``[low, high]`` for columns whose Box bounds are infinite (None: the Box's own).
        max_states: distinct discretized observations each agent's table can hold.
    """

    bins: int = 4
    bounds: Any = None
    max_states: int = 4096

    def __post_init__(self) -> None:
        super().__post_init__()
        self.bins = check_positive_int("bins", self.bins)
        self.max_states = check_positive_int("max_states", self.max_states)
        if self.bounds is not None:
            lo, hi = (float(x) for x in self.bounds)
            if not lo < hi:
                raise ConfigError(
                    f"bounds must be [low, high] with low < high, got {self.bounds!r}."
                )
            self.bounds = [lo, hi]


class Discretizer:
    """One agent's observations to state numbers, assigned in order of first sight.

    Args:
        space: the agent's observation space (anything Gymnasium can flatten).
        bins: bins per column of a Box (a flattened Discrete is a one-hot: its columns are 0/1).
        max_states: how many distinct observations may be numbered.
        bounds: ``(low, high)`` for infinite Box bounds.
        name: the agent's name, for messages.
    """

    def __init__(
        self, space: Any, bins: int, max_states: int, bounds: Any = None, name: str = "agent"
    ) -> None:
        self.space = space
        self.name = name
        self.bins = int(bins)
        self.max_states = int(max_states)
        flat: Any = spaces.flatten_space(space)
        if not isinstance(flat, spaces.Box):
            raise ConfigError(f"{name}'s observation space {space} does not flatten to a Box.")
        low = np.asarray(flat.low, dtype=np.float64)
        high = np.asarray(flat.high, dtype=np.float64)
        if bounds is not None:
            low = np.where(np.isfinite(low), low, bounds[0])
            high = np.where(np.isfinite(high), high, bounds[1])
        if not (np.isfinite(low).all() and np.isfinite(high).all()):
            col = int(np.flatnonzero(~(np.isfinite(low) & np.isfinite(high)))[0])
            raise ConfigError(
                f"{name}'s observation column {col} is unbounded, so it cannot be cut into bins; "
                f"give bounds = [low, high]."
            )
        self.low = low
        self.width = np.where(high > low, (high - low) / self.bins, 1.0)
        self.ids: dict[bytes, int] = {}

    def index(self, obs: Any, add: bool = True) -> int:
        """The state number of ``obs`` (a new one if unseen and ``add``; -1 if unseen otherwise)."""
        x = np.asarray(spaces.flatten(self.space, obs), dtype=np.float64)
        cells = np.clip(((x - self.low) / self.width).astype(np.int64), 0, self.bins - 1)
        key = cells.astype(np.int16).tobytes()
        s = self.ids.get(key)
        if s is not None:
            return s
        if not add:
            return -1
        if len(self.ids) >= self.max_states:
            raise ConfigError(
                f"{self.name} has seen more than max_states = {self.max_states} distinct "
                f"discretized observations; raise max_states or use fewer bins."
            )
        s = self.ids[key] = len(self.ids)
        return s


class AgentsBatch:
    """A parallel env's agents as the runs of a tabular learner (the :class:`EnvBatch` protocol)."""

    def __init__(self, env: Any, config: IQLConfig, seed: int) -> None:
        self.env = env
        self.agents = list(env.possible_agents)
        self.runs = len(self.agents)
        counts = set()
        for a in self.agents:
            act = env.action_space(a)
            if not isinstance(act, spaces.Discrete):
                raise ConfigError(f"iql needs Discrete actions; {a} has {act}.")
            counts.add(int(act.n))
        if len(counts) != 1:
            raise ConfigError(
                f"iql keeps one table shape for all agents, but their action counts differ "
                f"({sorted(counts)}); use ippo, which pads and masks them."
            )
        self.num_actions = counts.pop()
        self.num_states = int(config.max_states)
        self.disc = [
            Discretizer(env.observation_space(a), config.bins, config.max_states, config.bounds, a)
            for a in self.agents
        ]
        self.seed = int(seed)
        self.seeded = False
        self.s = np.zeros(self.runs, dtype=np.int64)
        self.can_choose_start = False

    def _states(self, obs: dict[str, Any]) -> np.ndarray:
        return np.array(
            [
                d.index(obs[a]) if a in obs else 0
                for a, d in zip(self.agents, self.disc, strict=True)
            ],
            dtype=np.int64,
        )

    def reset(self, idx: np.ndarray, states: np.ndarray | None = None) -> np.ndarray:
        if states is not None:
            raise ConfigError("iql cannot start its agents in chosen states.")
        idx = np.asarray(idx, dtype=np.int64)
        if idx.size != self.runs:
            raise ConfigError(
                "iql restarts all agents together, but some agents' episodes ended before the "
                "others'; use ippo for envs whose agents leave early."
            )
        obs, _ = self.env.reset(seed=None if self.seeded else self.seed)
        self.seeded = True
        self.s = self._states(obs)
        return self.s.copy()

    def step(
        self, actions: np.ndarray, active: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        live = set(self.env.agents)
        acts = {a: int(actions[i]) for i, a in enumerate(self.agents) if a in live}
        obs, rewards, terms, truncs, _ = self.env.step(acts)
        r = np.array([float(rewards.get(a, 0.0)) for a in self.agents])
        te = np.array([bool(terms.get(a, False)) for a in self.agents])
        tr = np.array([bool(truncs.get(a, False)) for a in self.agents]) & ~te
        done = te | tr
        if done.any() and not done.all():
            raise ConfigError(
                "iql needs every agent to end its episode on the same step; use ippo for envs "
                "whose agents leave early."
            )
        self.s = self._states(obs) if obs else self.s
        return self.s.copy(), r, te, tr

    def state_dict(self) -> dict[str, Any]:
        raise ConfigError(
            "iql's env (a PettingZoo env) keeps state tdlab cannot save, so an iql run cannot be "
            "checkpointed mid-episode."
        )

    def load_state_dict(self, d: dict[str, Any]) -> None:
        raise ConfigError("iql runs cannot be restored mid-episode.")


class IQL(TabularAgent):
    """Independent Q-learners, one per agent (see the module docstring)."""

    def __init__(self, env: Any, config: IQLConfig, seed: int = 0) -> None:
        from tdlab.envs.multiagent import as_parallel, make_parallel

        par = (
            make_parallel(env)
            if isinstance(env, str)
            else as_parallel(
                env() if callable(env) and not hasattr(env, "possible_agents") else env
            )
        )
        batch = AgentsBatch(par, config, seed)
        self.agent_names = batch.agents
        super().__init__(
            par, OneStepTD("q-learning", config), runs=batch.runs, seed=seed, batch=batch
        )

    def act_all(
        self,
        observations: dict[str, Any],
        infos: dict[str, Any] | None = None,
        deterministic: bool = True,
    ) -> dict[str, int]:
        """Each present agent's greedy action (ties to the lowest; unseen observations: action 0)."""
        Q = self.algo.greedy_q()  # type: ignore[attr-defined]
        batch: AgentsBatch = self.batch  # type: ignore[assignment]
        out = {}
        for i, a in enumerate(self.agent_names):
            if a in observations:
                s = batch.disc[i].index(observations[a], add=False)
                out[a] = 0 if s < 0 else int(np.argmax(Q[i, s]))
        return out


def config_class(name: str) -> type:
    return IQLConfig


def build(
    name: str, env: Any, config: IQLConfig, runs: int = 1, seed: int = 0, batched: Any = None
) -> IQL:
    if runs != 1:
        raise ConfigError(
            f"{name} learns one run at a time (its agents are the table's runs); use --runs 1."
        )
    return IQL(env, config, seed)
