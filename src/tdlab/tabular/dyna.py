"""Dyna-Q: Q-learning plus planning on a learned model (Sutton 1990; Sutton & Barto 2018, 8.2).

Every real step of every run does, as in the book's tabular Dyna-Q:

(d) direct RL: ``Q(S, A) += alpha [R + gamma max_a Q(S', a) - Q(S, A)]``;
(e) model learning: ``Model(S, A) <- (R, S')``, a deterministic model
    (the last outcome seen), kept per run as ``(R, S, A)`` arrays of next
    states, rewards, whether ``S'`` was not terminal, and a seen mask;
(f) planning, ``planning_steps`` times: a random previously observed state
    ``S``, a random action previously taken in ``S``, and the same Q-learning
    update on the model's ``(R, S')``;

and only then picks the next action, epsilon-greedy on the table planning left.

Implementation details that matter:

* the whole step is one compiled kernel (:func:`_step`, run by the engine of
  :mod:`tdlab.tabular.engine`): on an env that publishes its model one call
  advances all runs by a chunk of real steps, planning included;
* the observed states and, per state, the observed actions are kept in
  insertion-ordered lists, so a uniform planning sample is two integer draws;
* the draw order of one step, all from the agent's RNG: for each active run in
  run order, its ``planning_steps`` samples (``integers(n_states)`` for the
  state, then ``integers(n_actions[S])`` for the action, each followed by its
  update), then its epsilon-greedy next action
  (:func:`tdlab.tabular.kernels.epsilon_greedy_one`, two draws). A count of
  one draws nothing (NumPy's ``integers(0, 1)`` does not either);
* a truncated transition (a TimeLimit) is stored as non-terminal, so planning
  bootstraps from it as direct RL does;
* ``planning_steps = 0`` is Q-learning exactly (the same actions and tables as
  ``q-learning`` for a seed);
* in a stochastic env the model holds the last outcome seen, as the book's
  algorithm does (it assumes a deterministic env).
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from tdlab.errors import ConfigError
from tdlab.tabular import kernels
from tdlab.tabular.core import TabularAgent, TabularConfig
from tdlab.tabular.engine import KernelAlgorithm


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


class DynaKernelState(NamedTuple):
    """The per-run state of Dyna-Q in the compiled engine (every array has the run axis first)."""

    planning_steps: int
    Q: np.ndarray  # (R, S, A)
    model_next: np.ndarray  # (R, S, A) int64: S' last seen after (S, A)
    model_reward: np.ndarray  # (R, S, A): R last seen
    model_live: np.ndarray  # (R, S, A): 1.0 where that S' was not terminal
    seen: np.ndarray  # (R, S, A) bool
    states_seen: np.ndarray  # (R, S) int64: observed states in order of first visit
    n_states: np.ndarray  # (R,) int64: length of that list
    actions_seen: np.ndarray  # (R, S, A) int64: per state, the actions taken in order
    n_actions: np.ndarray  # (R, S) int64


@njit(cache=True)
def _q_update(Q, i, x, b, r, x2, live, alpha, gamma):  # type: ignore[no-untyped-def]
    # Q-learning on run i's table; the target written as td_step writes it, so that
    # planning_steps = 0 is q-learning bit for bit.
    A = Q.shape[2]
    m = -np.inf
    for c in range(A):
        if Q[i, x2, c] > m:
            m = Q[i, x2, c]
    target = r + gamma * live * m
    Q[i, x, b] += alpha * (target - Q[i, x, b])


@njit(cache=True)
def _start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    Q = algo.Q
    kernels.select_epsilon_greedy(Q, Q, False, idx, states, eps, st, out)


@njit(cache=True, inline="always")
def _step(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    Q = algo.Q
    live = 0.0 if term else 1.0
    # (d) direct RL
    _q_update(Q, i, s, a, r, s2, live, alpha, gamma)
    # (e) model learning: first visits join the lists planning samples from
    if algo.n_actions[i, s] == 0:
        algo.states_seen[i, algo.n_states[i]] = s
        algo.n_states[i] += 1
    if not algo.seen[i, s, a]:
        algo.actions_seen[i, s, algo.n_actions[i, s]] = a
        algo.n_actions[i, s] += 1
        algo.seen[i, s, a] = True
    algo.model_next[i, s, a] = s2
    algo.model_reward[i, s, a] = r
    algo.model_live[i, s, a] = live
    # (f) planning: uniform over observed states, then over the actions taken there
    for _ in range(algo.planning_steps):
        # (kernels.integers types as float64 in numba: its two returns unify so)
        ps = algo.states_seen[i, np.int64(kernels.integers(st, algo.n_states[i]))]
        pa = algo.actions_seen[i, ps, np.int64(kernels.integers(st, algo.n_actions[i, ps]))]
        _q_update(
            Q,
            i,
            ps,
            pa,
            algo.model_reward[i, ps, pa],
            algo.model_next[i, ps, pa],
            algo.model_live[i, ps, pa],
            alpha,
            gamma,
        )
    return kernels.epsilon_greedy_one(Q, Q, False, i, s2, eps, st)


DynaKernelState.start_kernel = _start  # type: ignore[attr-defined]
DynaKernelState.step_kernel = _step  # type: ignore[attr-defined]


class DynaQ(KernelAlgorithm):
    """Tabular Dyna-Q with a deterministic learned model per run, run by the compiled engine.

    Attributes:
        Q: action values, ``(R, S, A)``.
        model_next, model_reward, model_live, seen: the learned model, ``(R, S, A)``.
        states_seen, n_states, actions_seen, n_actions: the observed states and
            per-state actions planning samples from (the first ``n_states[r]``
            entries of ``states_seen[r]``, the first ``n_actions[r, s]`` of
            ``actions_seen[r, s]``).
    """

    def __init__(self, config: DynaQConfig) -> None:
        super().__init__("dyna-q", config)

    def allocate(self, agent: TabularAgent) -> None:
        R, S, A = agent.runs, agent.num_states, agent.num_actions
        self.Q = self.new_q(self.config.q_init)
        self.model_next = np.zeros((R, S, A), dtype=np.int64)
        self.model_reward = np.zeros((R, S, A))
        self.model_live = np.zeros((R, S, A))
        self.seen = np.zeros((R, S, A), dtype=bool)
        self.states_seen = np.zeros((R, S), dtype=np.int64)
        self.n_states = np.zeros(R, dtype=np.int64)
        self.actions_seen = np.zeros((R, S, A), dtype=np.int64)
        self.n_actions = np.zeros((R, S), dtype=np.int64)

    def make_state(self) -> DynaKernelState:
        return DynaKernelState(
            self.config.planning_steps,
            self.Q,
            self.model_next,
            self.model_reward,
            self.model_live,
            self.seen,
            self.states_seen,
            self.n_states,
            self.actions_seen,
            self.n_actions,
        )

    # -- tables ------------------------------------------------------------------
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
        # In place: the kernel state holds these very arrays.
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
