"""One-step TD control: SARSA, Expected SARSA, Q-learning and Double Q-learning.

Sutton & Barto (2018), chapter 6:

* ``sarsa`` (Rummery & Niranjan 1994; S&B 6.4): on-policy,
  ``Q(S,A) += alpha [R + gamma Q(S',A') - Q(S,A)]`` with ``A'`` the action the
  epsilon-greedy behaviour policy actually takes next.
* ``expected-sarsa`` (van Seijen et al. 2009; S&B 6.6): the target averages
  ``Q(S', .)`` under the epsilon-greedy policy instead of sampling ``A'``.
* ``q-learning`` (Watkins 1989; S&B 6.5): off-policy, target ``R + gamma max_a Q(S',a)``.
* ``double-q`` (van Hasselt 2010; S&B 6.7): two tables; a coin picks which one
  learns, the other evaluates its greedy action, which removes the
  maximization bias. The behaviour policy is epsilon-greedy on ``Q1 + Q2``.

Implementation details that matter: the target never bootstraps from a
terminal state (``terminated``) but does from a truncated one (a TimeLimit is
not part of the MDP); greedy ties are broken at random during learning. The
step loop is compiled (:mod:`tdlab.tabular.kernels`): on an env that publishes
its model one kernel call advances all ``R`` runs by a chunk of steps.
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from tdlab.tabular import kernels
from tdlab.tabular.core import TabularAgent, TabularConfig
from tdlab.tabular.engine import KernelAlgorithm


@dataclasses.dataclass
class TDControlConfig(TabularConfig):
    """SARSA, Expected SARSA, Q-learning and Double Q share these (see :class:`TabularConfig`)."""


def _kernel_state(name: str) -> Any:
    # One state class per kind, so each kind's engine compiles its own update and no other.
    return NamedTuple(
        name,
        [
            ("Q", np.ndarray),  # (R, S, A)
            ("Q2", np.ndarray),  # Double Q's second table (the first one again otherwise)
        ],
    )


SarsaKernelState = _kernel_state("SarsaKernelState")
ExpectedSarsaKernelState = _kernel_state("ExpectedSarsaKernelState")
QLearningKernelState = _kernel_state("QLearningKernelState")
DoubleQKernelState = _kernel_state("DoubleQKernelState")


# The hooks are inlined into the engine: a call passing the state's arrays costs
# more in reference counting than a one-run update.
@njit(cache=True, inline="always")
def _start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    kernels.select_epsilon_greedy(algo.Q, algo.Q, False, idx, states, eps, st, out)


@njit(cache=True, inline="always")
def _start_double(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    # Double Q behaves epsilon-greedily on Q1 + Q2.
    kernels.select_epsilon_greedy(algo.Q, algo.Q2, True, idx, states, eps, st, out)


@njit(cache=True, inline="always")
def _sarsa(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    # A' first (the target needs it), from the table before the update.
    Q = algo.Q
    a2 = kernels.epsilon_greedy_one(Q, Q, False, i, s2, eps, st)
    live = 0.0 if term else 1.0
    Q[i, s, a] += alpha * (r + gamma * live * Q[i, s2, a2] - Q[i, s, a])
    return a2


@njit(cache=True, inline="always")
def _greedy_target(Q, i, x, eps, expected):  # type: ignore[no-untyped-def]
    # max_b Q(x, b), or its expectation under the epsilon-greedy policy (greedy ties sharing).
    A = Q.shape[2]
    m = -np.inf
    for b in range(A):
        m = max(m, Q[i, x, b])
    if not expected:
        return m
    ties = 0
    for b in range(A):
        ties += 1 if Q[i, x, b] == m else 0
    v = 0.0
    for b in range(A):
        g = 1.0 / ties if Q[i, x, b] == m else 0.0
        v += (eps / A + (1.0 - eps) * g) * Q[i, x, b]
    return v


# Q-learning and Expected SARSA: the update first, then A' from the new table.
# (Each hook is one body, not a call of a shared one: numba copies the IR of
# every inlined level at every use, which is most of the compile time.)
@njit(cache=True, inline="always")
def _q_learning(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    Q = algo.Q
    live = 0.0 if term else 1.0
    target = r + gamma * live * _greedy_target(Q, i, s2, eps, False)
    Q[i, s, a] += alpha * (target - Q[i, s, a])
    return kernels.epsilon_greedy_one(Q, Q, False, i, s2, eps, st)


@njit(cache=True, inline="always")
def _expected_sarsa(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    Q = algo.Q
    live = 0.0 if term else 1.0
    target = r + gamma * live * _greedy_target(Q, i, s2, eps, True)
    Q[i, s, a] += alpha * (target - Q[i, s, a])
    return kernels.epsilon_greedy_one(Q, Q, False, i, s2, eps, st)


@njit(cache=True, inline="always")
def _double_q(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    # Two draws: a coin picks the table that learns (the book's "with
    # probability 0.5"), the second breaks ties in that table's greedy action,
    # which the other table evaluates.
    first = kernels.random(st) < 0.5
    learn = algo.Q if first else algo.Q2
    judge = algo.Q2 if first else algo.Q
    best = kernels.greedy_pick(learn, learn, False, i, s2, kernels.next_uint64(st))
    live = 0.0 if term else 1.0
    learn[i, s, a] += alpha * (r + gamma * live * judge[i, s2, best] - learn[i, s, a])
    return kernels.epsilon_greedy_one(algo.Q, algo.Q2, True, i, s2, eps, st)


_STATES = {
    "sarsa": SarsaKernelState,
    "expected-sarsa": ExpectedSarsaKernelState,
    "q-learning": QLearningKernelState,
    "double-q": DoubleQKernelState,
}
for _cls, _step in (
    (SarsaKernelState, _sarsa),
    (ExpectedSarsaKernelState, _expected_sarsa),
    (QLearningKernelState, _q_learning),
    (DoubleQKernelState, _double_q),
):
    _cls.start_kernel = _start_double if _cls is DoubleQKernelState else _start
    _cls.step_kernel = _step


class OneStepTD(KernelAlgorithm):
    """The update rules of this module, chosen by ``kind``, run by the compiled engine.

    Each kind has its own kernel state class and step hook; the engine
    (:mod:`tdlab.tabular.engine`) runs it on a model batch a chunk of steps per
    call, and once per step on Gymnasium envs.
    """

    KINDS = ("sarsa", "expected-sarsa", "q-learning", "double-q")

    def __init__(self, kind: str, config: TDControlConfig) -> None:
        super().__init__(kind, config)
        self.state_class = _STATES[kind]

    def allocate(self, agent: TabularAgent) -> None:
        self.Q = self.new_q(self.config.q_init)
        self.Q2 = self.new_q(self.config.q_init) if self.name == "double-q" else None

    def make_state(self) -> Any:
        # The kernels always take two tables.
        return self.state_class(self.Q, self.Q if self.Q2 is None else self.Q2)

    # -- tables ------------------------------------------------------------------
    def greedy_q(self) -> np.ndarray:
        return self.Q if self.Q2 is None else (self.Q + self.Q2) / 2.0

    def tables(self) -> dict[str, np.ndarray]:
        out = {"Q": self.Q}
        if self.Q2 is not None:
            out["Q2"] = self.Q2
        return out

    def load_tables(self, d: dict[str, Any]) -> None:
        self.Q[...] = d["Q"]
        if self.Q2 is not None:
            self.Q2[...] = d["Q2"]


def config_class(name: str) -> type:
    return TDControlConfig


def build(
    name: str,
    env: Any,
    config: TDControlConfig,
    runs: int = 1,
    seed: int = 0,
    batched: bool | None = None,
) -> TabularAgent:
    """The agent of :func:`tdlab.make_agent` for the algorithms of this module."""
    return TabularAgent(env, OneStepTD(name, config), runs=runs, seed=seed, batched=batched)
