"""Control with eligibility traces: SARSA(lambda), true online SARSA(lambda) and Watkins's Q(lambda).

Sutton & Barto (2018), chapter 12, with one-hot (tabular) features:

* ``sarsa-lambda`` (Rummery & Niranjan 1994; S&B 12.7): with
  ``delta = R + gamma Q(S', A') - Q(S, A)`` for the action ``A'`` the
  epsilon-greedy policy takes next, every step does
  ``z(S, A) += 1`` (``trace="accumulating"``) or ``z(S, A) = 1``
  (``"replacing"``, Singh & Sutton 1996), ``Q += alpha delta z``,
  ``z <- gamma lambda z``.
* ``sarsa-lambda`` with ``trace="dutch"``: true online SARSA(lambda) (van
  Seijen & Sutton 2014; S&B 12.8). With ``Q = Q(S, A)``, ``Q' = Q(S', A')``
  (0 after a terminal state) and ``Q_old`` the ``Q'`` of the previous step
  (0 at an episode's start): the dutch trace
  ``z <- gamma lambda z + (1 - alpha gamma lambda z(S, A)) e_{S,A}``, then
  ``Q += alpha (delta + Q - Q_old) z - alpha (Q - Q_old) e_{S,A}``,
  ``Q_old <- Q'``.
* ``q-lambda`` (Watkins 1989; S&B 12.10): the accumulating or replacing
  update with the greedy target ``delta = R + gamma max_a Q(S', a) - Q(S, A)``;
  the traces decay by ``gamma lambda`` after a greedy next action and are cut
  to zero after an exploratory one (a next action that ties with the best
  counts as greedy), since the returns after it no longer follow the greedy
  policy.

Implementation details that matter:

* ``A'`` is drawn (every run, random tie-breaking) before the update, from the
  table the update then changes, as in the book's loop; the draws are those of
  one-step SARSA, so ``lam = 0`` gives SARSA's tables bit for bit.
* The traces ``z`` have shape ``(R, S, A)`` and are reset at the end of every
  episode. A step costs ``O(pairs visited in the episode)``, not ``O(S A)``:
  each run keeps the list of the ``(S, A)`` pairs it visited since its
  episode started (``pairs[i, :n_listed[i]]``, flat indices ``s A + a``;
  ``listed`` marks them), and the update and the decay run over that list
  only. Every other entry of ``z`` is exactly 0, where the full-table update
  ``Q += c z`` and ``z *= d`` change nothing, so the list gives the full-table
  result exactly. A cut (Q(lambda)'s exploratory step, or ``gamma lambda = 0``)
  and the episode's end zero the listed entries and empty the list.
* Terminal states are never bootstrapped from, truncated ones (a TimeLimit)
  are; a terminal state's row of ``Q`` is set to 0 when it is reached (so an
  env without a model ends up with ``Q(terminal) = 0`` too).
* The step loop is compiled (:mod:`tdlab.tabular.kernels`, the engine of
  :mod:`tdlab.tabular.engine`): on an env that publishes its model one kernel
  call advances all ``R`` runs by a chunk of steps. The step hook is inlined into
  the engine (numba ``inline="always"``): the calls of a hook that takes the
  whole kernel state cost more, in reference counting, than its update.
  A wrapped ``step`` (a recorder in the tests) sends the agent to its generic
  Python loop, which calls it (``KernelAlgorithm.compiled``).
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, NamedTuple

import numpy as np
from numba import njit

from tdlab.tabular import kernels
from tdlab.tabular.core import TabularAgent, TabularConfig
from tdlab.tabular.engine import KernelAlgorithm
from tdlab.validate import check_choice, check_unit_interval

#: Trace kinds of Q(lambda) (and of SARSA(lambda), which also has "dutch").
TRACE_KINDS = ("accumulating", "replacing")
#: Codes of the trace kinds in the kernels.
ACCUMULATING, REPLACING, DUTCH = 0, 1, 2
_TRACE_CODE = {"accumulating": ACCUMULATING, "replacing": REPLACING, "dutch": DUTCH}


@dataclasses.dataclass
class TraceControlConfig(TabularConfig):
    """SARSA(lambda) and Q(lambda) (see :class:`TabularConfig` for the shared fields).

    Attributes:
        lam: trace decay lambda in [0, 1] (0 is one-step SARSA / Q-learning).
        trace: ``"accumulating"`` (``z += 1``) or ``"replacing"`` (``z = 1``).
    """

    lam: float = 0.9
    trace: str = "accumulating"

    #: The valid values of ``trace``.
    traces: ClassVar[tuple[str, ...]] = TRACE_KINDS

    def __post_init__(self) -> None:
        super().__post_init__()
        self.lam = check_unit_interval("lam", self.lam)
        self.trace = check_choice("trace", self.trace, self.traces)


@dataclasses.dataclass
class SarsaLambdaConfig(TraceControlConfig):
    """SARSA(lambda) (see :class:`TabularConfig` for the shared fields).

    Attributes:
        lam: trace decay lambda in [0, 1] (0 is one-step SARSA).
        trace: ``"accumulating"`` (``z += 1``), ``"replacing"`` (``z = 1``) or
            ``"dutch"`` (true online SARSA(lambda), S&B 12.8).
    """

    traces: ClassVar[tuple[str, ...]] = (*TRACE_KINDS, "dutch")


class TraceKernelState(NamedTuple):
    """The per-run state of SARSA(lambda) / Q(lambda) in the compiled engine.

    ``Qf``, ``zf`` are flat ``(R, S A)`` views of ``Q`` and ``z`` (entry ``s A + a``).
    """

    sarsa: bool  # SARSA(lambda) (else Watkins's Q(lambda))
    trace: int  # ACCUMULATING, REPLACING or DUTCH
    lam: float
    Q: np.ndarray  # (R, S, A)
    Qf: np.ndarray  # (R, S*A) view of Q
    zf: np.ndarray  # (R, S*A) view of the traces z
    listed: np.ndarray  # (R, S*A) bool: the pair is in the run's list
    pairs: np.ndarray  # (R, S*A) int64: flat indices of the listed pairs, in order of first visit
    n_listed: np.ndarray  # (R,) int64: length of each run's list
    q_old: np.ndarray  # (R,) true online's Q_old


@njit(cache=True)
def _start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    kernels.select_epsilon_greedy(algo.Q, algo.Q, False, idx, states, eps, st, out)


@njit(cache=True, inline="always")
def _cut(zf, listed, pairs, count, i):  # type: ignore[no-untyped-def]
    # z of run i to exactly 0 (the listed entries are the only nonzero ones), list emptied.
    for k in range(count[i]):
        p = pairs[i, k]
        zf[i, p] = 0.0
        listed[i, p] = False
    count[i] = 0


@njit(cache=True, inline="always")
def _step(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    Q = algo.Q
    Qf = algo.Qf
    zf = algo.zf
    q_old = algo.q_old
    listed = algo.listed
    pairs = algo.pairs
    count = algo.n_listed
    sarsa = algo.sarsa
    trace = algo.trace
    A = Q.shape[2]
    # A' first (the draws of one-step SARSA), from the table before the update.
    b = kernels.epsilon_greedy_one(Q, Q, False, i, s2, eps, st)
    decay = gamma * algo.lam
    if sarsa:
        boot = Q[i, s2, b]
        keep = decay != 0.0
    else:
        boot = -np.inf
        for b2 in range(A):
            boot = max(boot, Q[i, s2, b2])
        keep = decay != 0.0 and Q[i, s2, b] >= boot  # A' ties with the best: greedy
    live = 0.0 if term else 1.0
    p = s * A + a
    q = Qf[i, p]
    delta = r + gamma * live * boot - q
    if not listed[i, p]:  # first visit in this episode: onto the list
        listed[i, p] = True
        pairs[i, count[i]] = p
        count[i] += 1
    n = count[i]
    if trace == DUTCH:
        # z <- gamma lambda z + (1 - alpha gamma lambda z(S,A)) e_SA, then
        # Q += alpha (delta + Q - Q_old) z - alpha (Q - Q_old) e_SA.
        z_sa = zf[i, p]
        for k in range(n):
            zf[i, pairs[i, k]] *= decay
        zf[i, p] += 1.0 - alpha * decay * z_sa
        c1 = alpha * (delta + q - q_old[i])
        for k in range(n):
            j = pairs[i, k]
            Qf[i, j] += c1 * zf[i, j]
        Qf[i, p] -= alpha * (q - q_old[i])
        q_old[i] = live * boot
        if decay == 0.0:  # every trace is exactly 0 again
            _cut(zf, listed, pairs, count, i)
    else:
        if trace == ACCUMULATING:
            zf[i, p] += 1.0
        else:
            zf[i, p] = 1.0
        c0 = alpha * delta
        if keep:
            for k in range(n):
                j = pairs[i, k]
                Qf[i, j] += c0 * zf[i, j]
                zf[i, j] *= decay
        else:
            for k in range(n):
                j = pairs[i, k]
                Qf[i, j] += c0 * zf[i, j]
            _cut(zf, listed, pairs, count, i)
    if term:  # a terminal state is worth 0 (matters when the model is unknown)
        for b2 in range(A):
            Q[i, s2, b2] = 0.0
    return b


@njit(cache=True)
def _end(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    zf = algo.zf
    listed = algo.listed
    pairs = algo.pairs
    count = algo.n_listed
    for j in range(idx.size):
        _cut(zf, listed, pairs, count, idx[j])
        algo.q_old[idx[j]] = 0.0


TraceKernelState.start_kernel = _start  # type: ignore[attr-defined]
TraceKernelState.step_kernel = _step  # type: ignore[attr-defined]
TraceKernelState.end_kernel = _end  # type: ignore[attr-defined]


class TraceControl(KernelAlgorithm):
    """SARSA(lambda) or Watkins's Q(lambda), chosen by ``kind``, run by the compiled engine.

    Attributes:
        Q: the action values, ``(R, S, A)``.
        z: the eligibility traces, ``(R, S, A)`` (0 between episodes).
    """

    KINDS = ("sarsa-lambda", "q-lambda")

    def __init__(self, kind: str, config: TraceControlConfig) -> None:
        super().__init__(kind, config)
        self.trace = _TRACE_CODE[config.trace]

    def allocate(self, agent: TabularAgent) -> None:
        R, S, A = agent.runs, agent.num_states, agent.num_actions
        self.Q = self.new_q(self.config.q_init)
        self.z = np.zeros_like(self.Q)
        self._listed = np.zeros((R, S * A), dtype=bool)
        self._pairs = np.zeros((R, S * A), dtype=np.int64)
        self._count = np.zeros(R, dtype=np.int64)
        self.q_old = np.zeros(R)

    def make_state(self) -> TraceKernelState:
        R = self.runs.size
        return TraceKernelState(
            self.name == "sarsa-lambda",
            self.trace,
            float(self.config.lam),
            self.Q,
            self.Q.reshape(R, -1),
            self.z.reshape(R, -1),
            self._listed,
            self._pairs,
            self._count,
            self.q_old,
        )

    # -- tables ------------------------------------------------------------------
    def greedy_q(self) -> np.ndarray:
        return self.Q

    def tables(self) -> dict[str, np.ndarray]:
        out = {"Q": self.Q, "z": self.z}
        if self.trace == DUTCH:
            out["q_old"] = self.q_old
        return out

    def load_tables(self, d: dict[str, Any]) -> None:
        """Restore :meth:`tables` in place; the lists of visited pairs are rebuilt from ``z``.

        The nonzero traces are the listed pairs (a listed pair whose trace
        underflowed to 0 changes nothing), and the order of a list does not
        change any result, so the rebuilt lists continue exactly.
        """
        self.Q[...] = d["Q"]
        self.z[...] = d["z"]
        self.q_old[...] = d["q_old"] if "q_old" in d else 0.0
        zf = self.z.reshape(self.runs.size, -1)
        np.not_equal(zf, 0.0, out=self._listed)
        for i in range(self.runs.size):
            nz = np.flatnonzero(self._listed[i])
            self._pairs[i, : nz.size] = nz
            self._count[i] = nz.size


def config_class(name: str) -> type:
    return SarsaLambdaConfig if name == "sarsa-lambda" else TraceControlConfig


def build(
    name: str,
    env: Any,
    config: TraceControlConfig,
    runs: int = 1,
    seed: int = 0,
    batched: bool | None = None,
) -> TabularAgent:
    """The agent of :func:`tdlab.make_agent` for the algorithms of this module."""
    return TabularAgent(env, TraceControl(name, config), runs=runs, seed=seed, batched=batched)
