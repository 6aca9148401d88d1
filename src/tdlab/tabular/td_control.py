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

_KIND_CODE = {
    "sarsa": kernels.SARSA,
    "expected-sarsa": kernels.EXPECTED_SARSA,
    "q-learning": kernels.Q_LEARNING,
    "double-q": kernels.DOUBLE_Q,
}


@dataclasses.dataclass
class TDControlConfig(TabularConfig):
    """SARSA, Expected SARSA, Q-learning and Double Q share these (see :class:`TabularConfig`)."""


class TDKernelState(NamedTuple):
    """The per-run state of one-step TD control in the compiled engine."""

    kind: int  # SARSA, EXPECTED_SARSA, Q_LEARNING or DOUBLE_Q (tdlab.tabular.kernels)
    Q: np.ndarray  # (R, S, A)
    Q2: np.ndarray  # Double Q's second table (the first one again otherwise)
    runs: np.ndarray  # arange(R)
    greedy: np.ndarray  # scratch (R,)
    coin: np.ndarray  # scratch (R,) bool


@njit(cache=True)
def _start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    kernels.select_epsilon_greedy(
        algo.Q, algo.Q2, algo.kind == kernels.DOUBLE_Q, idx, states, eps, st, algo.greedy, out
    )


@njit(cache=True)
def _step(algo, s, a, r, s2, term, trunc, active, alpha, eps, gamma, st, a2):  # type: ignore[no-untyped-def]
    kernels.td_step(algo.kind, algo.Q, algo.Q2, s, a, r, s2, term, active, alpha, eps, gamma,
                    st, algo.runs, algo.greedy, algo.coin, a2)  # fmt: skip


TDKernelState.start_kernel = _start  # type: ignore[attr-defined]
TDKernelState.step_kernel = _step  # type: ignore[attr-defined]


class OneStepTD(KernelAlgorithm):
    """The update rules of this module, chosen by ``kind``, run by the compiled engine.

    The update is :func:`tdlab.tabular.kernels.td_step`; the engine
    (:mod:`tdlab.tabular.engine`) runs it on a model batch a chunk of steps per
    call, and once per step on Gymnasium envs.
    """

    KINDS = ("sarsa", "expected-sarsa", "q-learning", "double-q")

    def __init__(self, kind: str, config: TDControlConfig) -> None:
        super().__init__(kind, config)
        self.kind = _KIND_CODE[kind]

    def allocate(self, agent: TabularAgent) -> None:
        self.Q = self.new_q(self.config.q_init)
        self.Q2 = self.new_q(self.config.q_init) if self.name == "double-q" else None

    def make_state(self) -> TDKernelState:
        R = self.runs.size
        return TDKernelState(
            self.kind,
            self.Q,
            self.Q if self.Q2 is None else self.Q2,  # the kernels always take two tables
            self.runs,
            np.zeros(R, dtype=np.int64),
            np.zeros(R, dtype=bool),
        )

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
