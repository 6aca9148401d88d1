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
not part of the MDP); greedy ties are broken at random during learning; every
update is one vectorized expression over the ``R`` runs.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from tdlab.explore import (
    Constant,
    argmax_random,
    epsilon_greedy,
    epsilon_greedy_probs,
    parse_schedule,
    row_max,
)
from tdlab.tabular.core import TabularAgent, TabularConfig


@dataclasses.dataclass
class TDControlConfig(TabularConfig):
    """SARSA, Expected SARSA, Q-learning and Double Q share these (see :class:`TabularConfig`)."""


class OneStepTD:
    """The update rules of this module, chosen by ``kind``."""

    KINDS = ("sarsa", "expected-sarsa", "q-learning", "double-q")

    def __init__(self, kind: str, config: TDControlConfig) -> None:
        self.name = kind
        self.config = config
        self.alpha = parse_schedule(config.alpha, "alpha")
        self.epsilon = parse_schedule(config.epsilon, "epsilon")

    def setup(self, agent: TabularAgent) -> None:
        self.agent = agent
        self.rng = agent.rng
        R, S, A = agent.runs, agent.num_states, agent.num_actions
        self.gamma = agent.gamma
        self.runs = np.arange(R)
        self.Q = np.full((R, S, A), float(self.config.q_init))
        self.Q2 = np.full((R, S, A), float(self.config.q_init)) if self.name == "double-q" else None
        self._zero_terminal(self.Q)
        if self.Q2 is not None:
            self._zero_terminal(self.Q2)

    def _zero_terminal(self, Q: np.ndarray) -> None:
        # Terminal states are worth 0 whatever q_init says (S&B: Q(terminal, .) = 0).
        if self.agent.mdp is not None:
            Q[:, self.agent.mdp.terminal, :] = 0.0

    # -- policy ------------------------------------------------------------------
    def behaviour_q(self, s: np.ndarray, runs: np.ndarray) -> np.ndarray:
        q = self.Q[runs, s]
        return q if self.Q2 is None else q + self.Q2[runs, s]

    def current_epsilon(self) -> np.ndarray:
        """Epsilon of each run now, shape ``(R,)``."""
        return np.broadcast_to(
            np.asarray(self._value(self.epsilon), dtype=float), (self.runs.size,)
        )

    def _value(self, sched: Any) -> Any:
        # A constant needs no per-run array (a measurable cost at every step).
        if isinstance(sched, Constant):
            return sched.value
        return np.asarray(sched(self.agent.counter(self.config.schedule_unit)), dtype=float)

    def start(self, idx: np.ndarray, s: np.ndarray) -> np.ndarray:
        eps = self._value(self.epsilon)
        return epsilon_greedy(
            self.behaviour_q(s, idx), eps if np.ndim(eps) == 0 else eps[idx], self.rng
        )

    # -- learning ----------------------------------------------------------------
    def step(self, s, a, r, s2, terminated, truncated, active) -> np.ndarray:
        runs = self.runs
        eps = self._value(self.epsilon)
        alpha = np.asarray(self._value(self.alpha) * active, dtype=float)
        live = (~terminated).astype(float)
        g = self.gamma
        if self.name == "sarsa":
            a2 = epsilon_greedy(self.Q[runs, s2], eps, self.rng)
            target = r + g * live * self.Q[runs, s2, a2]
            self.Q[runs, s, a] += alpha * (target - self.Q[runs, s, a])
            return a2
        if self.name == "q-learning":
            target = r + g * live * row_max(self.Q[runs, s2])
            self.Q[runs, s, a] += alpha * (target - self.Q[runs, s, a])
        elif self.name == "expected-sarsa":
            q2 = self.Q[runs, s2]
            pi = epsilon_greedy_probs(q2, eps)
            target = r + g * live * (pi * q2).sum(axis=1)
            self.Q[runs, s, a] += alpha * (target - self.Q[runs, s, a])
        else:  # double-q
            assert self.Q2 is not None
            first = self.rng.random(runs.size) < 0.5
            for learn, judge, m in ((self.Q, self.Q2, first), (self.Q2, self.Q, ~first)):
                if not m.any():
                    continue
                r_i, s_i, a_i, s2_i = runs[m], s[m], a[m], s2[m]
                best = argmax_random(learn[r_i, s2_i], self.rng)
                target = r[m] + g * live[m] * judge[r_i, s2_i, best]
                learn[r_i, s_i, a_i] += alpha[m] * (target - learn[r_i, s_i, a_i])
        return epsilon_greedy(self.behaviour_q(s2, runs), eps, self.rng)

    def end(self, idx: np.ndarray) -> None:
        return None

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
