"""n-step SARSA (Sutton & Barto 2018, section 7.2) and the n-step buffer it shares with n-step TD.

The n-step return of time ``tau`` is

    G = R_{tau+1} + gamma R_{tau+2} + ... + gamma^{n-1} R_{tau+n} + gamma^n Q(S_{tau+n}, A_{tau+n}),

and ``Q(S_tau, A_tau)`` moves toward it once ``R_{tau+n}`` is known, i.e. ``n - 1``
steps after ``tau`` (the book's ``tau = t - n + 1``).

Implementation details that matter:

* every run keeps its last ``n + 1`` states, actions and rewards in a circular
  buffer (:class:`NStepBuffer`), indexed by the time step modulo ``n + 1``;
* at the end of an episode the ``n - 1`` pending updates are made at once, in
  the book's order (increasing ``tau``, each reading the table as the previous
  one left it): after a terminal state with no bootstrap (the returns just get
  shorter), after a truncation (a TimeLimit, not part of the MDP) bootstrapping
  from ``Q(S_T, A_T)`` with ``A_T`` drawn from the policy in the last state;
* ``A_{t+1}`` is chosen (every run, random tie-breaking) before the update of
  step ``t`` (the book's order), so the update uses the table the action was
  chosen from; the draws are one-step SARSA's, so ``n = 1`` gives SARSA's
  tables bit for bit;
* the step loop is compiled (:mod:`tdlab.tabular.kernels`, the engine of
  :mod:`tdlab.tabular.engine`): on an env that publishes its model one kernel
  call advances all ``R`` runs by a chunk of steps. The step hook is inlined into
  the engine (numba ``inline="always"``): the calls of a hook that takes the
  whole kernel state cost more, in reference counting, than its update.
  A wrapped ``step`` (a recorder in the tests) sends the agent to its generic
  Python loop, which calls it (``KernelAlgorithm.compiled``).

The buffer's layout, for compiled kernels (any n-step method can share it):
the four arrays of an :class:`NStepBuffer`, ``S`` and ``A`` (int64, ``(R, n + 1)``),
``R`` (float64, ``(R, n + 1)``) and ``t`` (int64, ``(R,)``, the steps of each
run's current episode). ``S_t`` and ``A_t`` live at slot ``t % (n + 1)``,
``R_{t+1}`` at slot ``(t + 1) % (n + 1)``. A kernel's step does, per active
run ``i``: ``T = buffer_push(S, A, R, t, i, s, a, r)`` (now ``t[i] = T``); if
``T >= n`` the update of ``tau = T - n`` (``n`` rewards, bootstrap unless the
state reached is terminal); then, if the episode ended, those of ``tau = T -
count`` for ``count = n - 1, ..., 1`` where ``T >= count`` (bootstrap only after
a truncation), each with :func:`buffer_return` for the rewards and the slot
``tau % (n + 1)`` for ``S_tau``, ``A_tau``. The episode's end sets ``t[i] = 0``.
All four arrays are updated in place (a kernel state may hold them).
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from tdlab.tabular import kernels
from tdlab.tabular.core import TabularAgent, TabularConfig
from tdlab.tabular.engine import KernelAlgorithm
from tdlab.validate import check_positive_int


class NStepBuffer:
    """The last ``n + 1`` states, actions and rewards of every run, circular (the arrays kernels use).

    ``S_t`` and ``A_t`` live at slot ``t % (n + 1)``, ``R_{t+1}`` at slot
    ``(t + 1) % (n + 1)``; ``t`` counts the steps of each run's current
    episode. Kernels write and read it with :func:`buffer_push` and
    :func:`buffer_return` (see the module docstring).

    Args:
        runs: number of runs ``R``.
        n: the number of steps of the returns.
    """

    def __init__(self, runs: int, n: int) -> None:
        self.n = n
        self.size = n + 1
        self.S = np.zeros((runs, self.size), dtype=np.int64)
        self.A = np.zeros((runs, self.size), dtype=np.int64)
        self.R = np.zeros((runs, self.size))
        self.t = np.zeros(runs, dtype=np.int64)

    def reset(self, idx: np.ndarray) -> None:
        """Empty the buffers of runs ``idx`` (their episodes ended)."""
        self.t[idx] = 0

    def tables(self, prefix: str = "nstep_") -> dict[str, np.ndarray]:
        return {
            f"{prefix}S": self.S,
            f"{prefix}A": self.A,
            f"{prefix}R": self.R,
            f"{prefix}t": self.t,
        }

    def load_tables(self, d: dict[str, Any], prefix: str = "nstep_") -> None:
        """Restore :meth:`tables` in place (kernel states hold these arrays)."""
        self.S[...] = d[f"{prefix}S"]
        self.A[...] = d[f"{prefix}A"]
        self.R[...] = d[f"{prefix}R"]
        self.t[...] = d[f"{prefix}t"]


# ---------------------------------------------------------------------- the buffer in kernels
@njit(cache=True)
def buffer_push(S, A, Rw, t, i, s, a, r):  # type: ignore[no-untyped-def]
    """Store ``S_t = s``, ``A_t = a`` and ``R_{t+1} = r`` of run ``i``; returns its new ``t``."""
    size = S.shape[1]
    T = t[i]
    S[i, T % size] = s
    A[i, T % size] = a
    Rw[i, (T + 1) % size] = r
    t[i] = T + 1
    return T + 1


@njit(cache=True)
def buffer_return(Rw, i, tau, count, gamma):  # type: ignore[no-untyped-def]
    """``(sum_{k < count} gamma^k R_{tau+1+k}, gamma^count)`` of run ``i`` (``count <= n``)."""
    size = Rw.shape[1]
    g, G = 1.0, 0.0
    for k in range(count):
        G += g * Rw[i, (tau + 1 + k) % size]
        g *= gamma
    return G, g


# ---------------------------------------------------------------------- n-step SARSA
@dataclasses.dataclass
class NStepSarsaConfig(TabularConfig):
    """n-step SARSA (see :class:`TabularConfig` for the shared fields).

    Attributes:
        n: number of rewards before bootstrapping, a positive integer (1 is SARSA).
    """

    n: int = 4

    def __post_init__(self) -> None:
        super().__post_init__()
        self.n = check_positive_int("n", self.n)


class NStepSarsaKernelState(NamedTuple):
    """The per-run state of n-step SARSA in the compiled engine."""

    n: int
    Q: np.ndarray  # (R, S, A)
    S: np.ndarray  # the NStepBuffer's arrays (see the module docstring)
    A: np.ndarray
    Rw: np.ndarray
    t: np.ndarray


@njit(cache=True)
def _start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    kernels.select_epsilon_greedy(algo.Q, algo.Q, False, idx, states, eps, st, out)


@njit(cache=True)
def _update(algo, i, tau, count, boot, x, b, alpha, gamma):  # type: ignore[no-untyped-def]
    # Q(S_tau, A_tau) toward count rewards, plus gamma^count Q(x, b) where boot.
    G, g = buffer_return(algo.Rw, i, tau, count, gamma)
    value = algo.Q[i, x, b] if boot else 0.0
    G += g * value
    slot = tau % algo.S.shape[1]
    s, a = algo.S[i, slot], algo.A[i, slot]
    algo.Q[i, s, a] += alpha * (G - algo.Q[i, s, a])


@njit(cache=True, inline="always")
def _step(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    Q = algo.Q
    n = algo.n
    b = kernels.epsilon_greedy_one(Q, Q, False, i, s2, eps, st)  # A_{t+1}
    T = buffer_push(algo.S, algo.A, algo.Rw, algo.t, i, s, a, r)
    if T >= n:
        _update(algo, i, T - n, n, not term, s2, b, alpha, gamma)
    if term or trunc:
        for count in range(n - 1, 0, -1):  # tau = T - count, increasing
            if T >= count:
                _update(algo, i, T - count, count, trunc, s2, b, alpha, gamma)
    if term:  # a terminal state is worth 0 (matters when the model is unknown)
        for c in range(Q.shape[2]):
            Q[i, s2, c] = 0.0
    return b


@njit(cache=True)
def _end(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    for j in range(idx.size):
        algo.t[idx[j]] = 0


NStepSarsaKernelState.start_kernel = _start  # type: ignore[attr-defined]
NStepSarsaKernelState.step_kernel = _step  # type: ignore[attr-defined]
NStepSarsaKernelState.end_kernel = _end  # type: ignore[attr-defined]


class NStepSarsa(KernelAlgorithm):
    """On-policy n-step SARSA with an epsilon-greedy behaviour policy (S&B 7.2), compiled.

    Attributes:
        Q: the action values, ``(R, S, A)``.
        buf: the :class:`NStepBuffer` (its arrays are the kernel's).
    """

    def __init__(self, config: NStepSarsaConfig) -> None:
        super().__init__("n-step-sarsa", config)

    def allocate(self, agent: TabularAgent) -> None:
        self.Q = self.new_q(self.config.q_init)
        self.buf = NStepBuffer(agent.runs, self.config.n)

    def make_state(self) -> NStepSarsaKernelState:
        b = self.buf
        return NStepSarsaKernelState(
            int(self.config.n),
            self.Q,
            b.S,
            b.A,
            b.R,
            b.t,
        )

    # -- tables ------------------------------------------------------------------
    def greedy_q(self) -> np.ndarray:
        return self.Q

    def tables(self) -> dict[str, np.ndarray]:
        return {"Q": self.Q, **self.buf.tables()}

    def load_tables(self, d: dict[str, Any]) -> None:
        self.Q[...] = d["Q"]
        self.buf.load_tables(d)


def config_class(name: str) -> type:
    return NStepSarsaConfig


def build(
    name: str,
    env: Any,
    config: NStepSarsaConfig,
    runs: int = 1,
    seed: int = 0,
    batched: bool | None = None,
) -> TabularAgent:
    """The agent of :func:`tdlab.make_agent` for ``n-step-sarsa``."""
    return TabularAgent(env, NStepSarsa(config), runs=runs, seed=seed, batched=batched)
