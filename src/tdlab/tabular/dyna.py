"""Dyna-Q: Q-learning plus planning on a learned model (Sutton 1990; Sutton & Barto 2018, 8.2).

Every real step of every run does, as in the book's tabular Dyna-Q:

(d) direct RL: ``Q(S, A) += alpha [R + gamma max_a Q(S', a) - Q(S, A)]``;
(e) model learning: ``Model(S, A) <- (R, S')``, a deterministic model
    (the last outcome seen), kept per run as ``(R, S, A)`` arrays of next
    states, rewards, whether ``S'`` was terminal, and a seen mask;
(f) planning, ``planning_steps`` times: a random previously observed state
    ``S``, a random action previously taken in ``S``, and the same Q-learning
    update on the model's ``(R, S')``;

and only then picks the next action, epsilon-greedy on the table planning left.

Implementation details that matter: each planning step is one vectorized
update over the runs (a Python loop over the ``planning_steps``, never over
runs); the observed states and, per state, the observed actions are kept in
insertion-ordered lists, so sampling them uniformly is two integer draws per
run; a truncated transition (a TimeLimit) is stored as non-terminal, so
planning bootstraps from it as direct RL does. ``planning_steps = 0`` is
Q-learning exactly (the same actions and tables as ``q-learning`` for a seed).
In a stochastic env the model holds the last outcome seen, as the book's
algorithm does (it assumes a deterministic env).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from tdlab.errors import ConfigError
from tdlab.explore import epsilon_greedy, parse_schedule, row_max
from tdlab.tabular.core import TabularAgent, TabularConfig
from tdlab.tabular.utils import new_q_table, schedule_now


@dataclasses.dataclass
class DynaQConfig(TabularConfig):
    """Dyna-Q (see :class:`TabularConfig` for the shared fields).

    Attributes:
        planning_steps: simulated updates from the learned model after every
            real step, an integer >= 0 (the book's ``n``; 0 is Q-learning).
    """

    planning_steps: int = 5

    def __post_init__(self) -> None:
        super().__post_init__()
        n = self.planning_steps
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise ConfigError(f"planning_steps must be a non-negative integer, got {n!r}.")
        self.planning_steps = int(n)


class DynaQ:
    """Tabular Dyna-Q with a deterministic learned model per run."""

    name = "dyna-q"

    def __init__(self, config: DynaQConfig) -> None:
        self.config = config
        self.alpha = parse_schedule(config.alpha, "alpha")
        self.epsilon = parse_schedule(config.epsilon, "epsilon")

    def setup(self, agent: TabularAgent) -> None:
        self.agent = agent
        self.rng = agent.rng
        self.gamma = agent.gamma
        R, S, A = agent.runs, agent.num_states, agent.num_actions
        self.runs = np.arange(R)
        self.Q = new_q_table(agent, self.config.q_init)
        # The learned model.
        self.model_next = np.zeros((R, S, A), dtype=np.int64)
        self.model_reward = np.zeros((R, S, A))
        self.model_live = np.zeros((R, S, A))  # 1 where S' was not terminal
        self.seen = np.zeros((R, S, A), dtype=bool)
        # Insertion-ordered lists of observed states and, per state, of actions.
        self.states_seen = np.zeros((R, S), dtype=np.int64)
        self.n_states = np.zeros(R, dtype=np.int64)
        self.actions_seen = np.zeros((R, S, A), dtype=np.int64)
        self.n_actions = np.zeros((R, S), dtype=np.int64)

    def current_epsilon(self) -> np.ndarray:
        return schedule_now(self.epsilon, self.agent, self.config.schedule_unit)

    def start(self, idx: np.ndarray, s: np.ndarray) -> np.ndarray:
        return epsilon_greedy(self.Q[idx, s], self.current_epsilon()[idx], self.rng)

    def _q_update(self, rows, s, a, r, s2, live, alpha) -> None:
        Q = self.Q
        target = r + self.gamma * live * row_max(Q[rows, s2])
        Q[rows, s, a] += alpha * (target - Q[rows, s, a])

    def step(self, s, a, r, s2, terminated, truncated, active) -> np.ndarray:
        runs = self.runs
        alpha = schedule_now(self.alpha, self.agent, self.config.schedule_unit) * active
        live = (~terminated).astype(float)
        # (d) direct RL
        self._q_update(runs, s, a, r, s2, live, alpha)
        if terminated.any():
            self.Q[runs[terminated], s2[terminated]] = 0.0
        # (e) model learning, for the runs still learning
        rows, ss, aa = runs[active], s[active], a[active]
        if rows.size:
            self._remember(rows, ss, aa)
            self.model_next[rows, ss, aa] = s2[active]
            self.model_reward[rows, ss, aa] = r[active]
            self.model_live[rows, ss, aa] = live[active]
            # (f) planning
            for _ in range(self.config.planning_steps):
                ps = self.states_seen[rows, self.rng.integers(0, self.n_states[rows])]
                pa = self.actions_seen[rows, ps, self.rng.integers(0, self.n_actions[rows, ps])]
                self._q_update(
                    rows,
                    ps,
                    pa,
                    self.model_reward[rows, ps, pa],
                    self.model_next[rows, ps, pa],
                    self.model_live[rows, ps, pa],
                    alpha[rows],
                )
        return epsilon_greedy(self.Q[runs, s2], self.current_epsilon(), self.rng)

    def _remember(self, rows: np.ndarray, s: np.ndarray, a: np.ndarray) -> None:
        """Add first-time states and state-action pairs to the observed lists."""
        new_s = self.n_actions[rows, s] == 0
        if new_s.any():
            r_new, s_new = rows[new_s], s[new_s]
            self.states_seen[r_new, self.n_states[r_new]] = s_new
            self.n_states[r_new] += 1
        new_sa = ~self.seen[rows, s, a]
        if new_sa.any():
            r_new, s_new, a_new = rows[new_sa], s[new_sa], a[new_sa]
            self.actions_seen[r_new, s_new, self.n_actions[r_new, s_new]] = a_new
            self.n_actions[r_new, s_new] += 1
            self.seen[r_new, s_new, a_new] = True

    def end(self, idx: np.ndarray) -> None:
        return None

    def greedy_q(self) -> np.ndarray:
        return self.Q

    def tables(self) -> dict[str, np.ndarray]:
        return {
            "Q": self.Q,
            "model_next": self.model_next,
            "model_reward": self.model_reward,
            "model_live": self.model_live,
            "seen": self.seen,
            "states_seen": self.states_seen,
            "n_states": self.n_states,
            "actions_seen": self.actions_seen,
            "n_actions": self.n_actions,
        }

    def load_tables(self, d: dict[str, Any]) -> None:
        for key, arr in self.tables().items():
            arr[...] = d[key]


def config_class(name: str) -> type:
    return DynaQConfig


def build(
    name: str,
    env: Any,
    config: DynaQConfig,
    runs: int = 1,
    seed: int = 0,
    batched: bool | None = None,
) -> TabularAgent:
    """The agent of :func:`tdlab.make_agent` for ``dyna-q``."""
    return TabularAgent(env, DynaQ(config), runs=runs, seed=seed, batched=batched)
