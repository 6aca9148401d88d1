"""Monte Carlo prediction and control on the compiled engine (Sutton & Barto 2018, chapter 5).

* ``mc-prediction`` (S&B 5.1): ``V(S_t)`` moves toward the return ``G_t`` of
  first visits (``first_visit=True``) or of every visit, as a sample average
  (``alpha=None``, the book's ``Returns(s)`` lists kept as a count) or with a
  constant or scheduled step ``alpha`` (S&B 6.1's constant-alpha MC).
* ``mc-control`` (S&B 5.3, 5.4): the same for ``Q(S_t, A_t)``, with either
  exploring starts (``exploring_starts=True``: every episode starts in a
  uniformly random state of ``start_states`` (default: every non-terminal
  state) with a uniformly random first action, then follows the greedy policy;
  needs the env's model, which lets the sampler put a run in any state) or an
  epsilon-greedy (epsilon-soft) policy.
* ``off-policy-mc-prediction`` (S&B 5.5, 5.6): ``V^pi`` of a target policy
  from episodes of a behaviour policy ``b``, by ordinary importance sampling
  (``weighting="ordinary"``, eq. 5.5: ``sum rho G / |T(s)|``) or weighted
  importance sampling (``"weighted"``, eq. 5.6: ``sum rho G / sum rho``, zero
  while the denominator is zero), with ``rho_{t:T-1} = prod_k pi(A_k|S_k) /
  b(A_k|S_k)``. ``start_state`` starts every episode in one state, as the
  book's Example 5.4 does (Blackjack's ``(13, 2, 1)``; needs the env's model).
* ``off-policy-mc`` (S&B 5.7): off-policy control with weighted importance
  sampling. The behaviour policy is epsilon-greedy on ``Q`` (or uniform), the
  target policy greedy; walking the episode backward, ``C(S,A) += W`` and
  ``Q(S,A) += W / C(S,A) (G - Q(S,A))`` until the first action the greedy
  policy would not have taken, with ``W /= b(A|S)`` after each step.

Implementation details that matter:

* Everything runs in the compiled tabular engine (:mod:`tdlab.tabular.engine`,
  :mod:`tdlab.tabular.kernels`): the per-run state is one :class:`MCKernelState`
  whose kernels the engine calls: ``step_kernel`` appends ``(S_t, A_t,
  R_{t+1}, b(A_t|S_t))`` to the run's episode buffer, ``end_kernel`` runs the
  Monte Carlo update as one backward loop over the finished episode, and
  ``room_kernel`` / :meth:`MonteCarlo.grow` double the buffers' capacity when
  a run's episode outgrows them.
* The backward loop is the book's (``G <- gamma G + R_{t+1}`` for ``t = T-1 ..
  0``), so updates land in the book's order. First visits are found in
  ``O(T)`` with a counting scratch array: a forward pass counts each key's
  occurrences in the episode, the backward pass counts them down, and a visit
  is the first one exactly when its count reaches 0 (the scratch is all zeros
  again afterwards, so it is shared by the runs and never saved).
* The step size and epsilon of an episode's update are those of its last step
  (the schedule values the episode ran with), recorded by ``step_kernel``;
  ``b(A|S)`` of off-policy MC is stored when the action is drawn, so schedules
  cannot change it afterwards.
* A truncated episode (a TimeLimit, not part of the MDP) has no complete
  return: its tail is bootstrapped with the current estimate of the last
  state (``V(S_T)``; for control the policy's expected ``Q(S_T, .)`` under the
  episode's epsilon; greedy for exploring starts and off-policy MC). Without a
  TimeLimit, greedy behaviour (exploring starts) can loop for ever in a
  deterministic env whose greedy policy does not terminate (the windy
  gridworld): wrap it in a TimeLimit.
* Only runs still learning (``active``) record steps and act; the others
  wait at the start of their next episode with their pending action.

Random draws, all from the agent's generator (:attr:`TabularAgent.kernel_rng`),
in run order within a call:

* a fixed policy (prediction's ``pi``, off-policy prediction's ``b``): one
  uniform per run, by inverse CDF over the policy table's running sums
  (:func:`tdlab.tabular.prediction.sample_action`, as
  :func:`tdlab.explore.sample_categorical`);
* epsilon-greedy (``mc-control`` without exploring starts, ``off-policy-mc``):
  :func:`tdlab.tabular.kernels.epsilon_greedy_one`, two 64-bit draws per run
  (one against epsilon, one for the action);
* greedy with random ties (exploring starts after the first step): one 64-bit
  draw per run picks among the tied actions
  (:func:`tdlab.tabular.kernels.greedy_pick`);
* exploring starts: per new episode one ``integers(K)`` for the start state
  (``K`` allowed states), then, after all start states, one ``integers(A)``
  per run for the first action.
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from tdlab.errors import ConfigError
from tdlab.explore import parse_schedule
from tdlab.tabular import kernels
from tdlab.tabular.core import TabularAgent, TabularConfig, check_schedule_unit, check_step_size
from tdlab.tabular.engine import KernelAlgorithm
from tdlab.tabular.prediction import (
    PredictionConfig,
    check_policy_spec,
    lookahead_q,
    policy_cdf,
    policy_table,
    sample_action,
)
from tdlab.validate import check_bool, check_choice, check_finite, check_gamma

#: Kinds of Monte Carlo learner in the kernels.
PREDICTION, CONTROL_ES, CONTROL_SOFT, OFF_POLICY_CONTROL, OFF_POLICY_PREDICTION = 0, 1, 2, 3, 4


# ---------------------------------------------------------------------- episode buffers
class EpisodeBuffer:
    """Per run, the states, actions, rewards and behaviour probabilities of the current episode.

    Row ``i`` holds run ``i``'s steps ``0 .. length[i] - 1`` (the kernels append
    to it); :meth:`grow` doubles the capacity. Entries past ``length`` are
    stale and never read. ``s``, ``a`` are views of ``ints`` ``(2, R, L)``,
    ``r``, ``b`` of ``floats`` ``(2, R, L)``: the kernel state holds two arrays.
    """

    def __init__(self, runs: int, capacity: int = 64) -> None:
        self.length = np.zeros(runs, dtype=np.int64)
        self._set(np.zeros((2, runs, capacity), dtype=np.int64), np.zeros((2, runs, capacity)))
        self.b[:] = 1.0

    def _set(self, ints: np.ndarray, floats: np.ndarray) -> None:
        self.ints, self.floats = ints, floats
        self.s, self.a = ints[0], ints[1]
        self.r, self.b = floats[0], floats[1]

    @property
    def capacity(self) -> int:
        return int(self.ints.shape[2])

    def grow(self) -> None:
        """Double the capacity, keeping the contents."""
        _, R, cap = self.ints.shape
        ints = np.zeros((2, R, 2 * cap), dtype=np.int64)
        floats = np.ones((2, R, 2 * cap))
        ints[:, :, :cap] = self.ints
        floats[:, :, :cap] = self.floats
        self._set(ints, floats)

    def tables(self) -> dict[str, np.ndarray]:
        """The filled part of the buffers; entries past a run's length read 0 (``b``: 1).

        Stale entries are never read, and blanking them makes the tables of two
        agents that took the same steps equal however their buffers were filled.
        """
        L = max(1, int(self.length.max(initial=0)))
        valid = np.arange(L)[None, :] < self.length[:, None]
        return {
            "ep_s": np.where(valid, self.s[:, :L], 0),
            "ep_a": np.where(valid, self.a[:, :L], 0),
            "ep_r": np.where(valid, self.r[:, :L], 0.0),
            "ep_b": np.where(valid, self.b[:, :L], 1.0),
            "ep_length": self.length,
        }

    def load_tables(self, d: dict[str, Any]) -> None:
        """Restore :meth:`tables`: new arrays (the owner remakes its kernel state), same ``length``."""
        L = np.asarray(d["ep_s"]).shape[1]
        cap = max(64, 1 << int(np.ceil(np.log2(max(L, 1)))))
        R = self.length.size
        ints = np.zeros((2, R, cap), dtype=np.int64)
        floats = np.ones((2, R, cap))
        ints[0, :, :L], ints[1, :, :L] = d["ep_s"], d["ep_a"]
        floats[0, :, :L], floats[1, :, :L] = d["ep_r"], d["ep_b"]
        self._set(ints, floats)
        self.length[...] = d["ep_length"]


# ---------------------------------------------------------------------- kernel state
class MCKernelState(NamedTuple):
    """The per-run state of the Monte Carlo learners in the compiled engine.

    ``R`` runs, ``S`` states, ``A`` actions, ``K`` the keys averaged over
    (``S``, or ``S * A`` for control), ``L`` the buffers' capacity. Arrays a
    kind does not use are size-1 placeholders of the right dimension, so every
    kind shares one compiled engine.

    Speed: a compiled function that takes the state updates the reference
    count of each of its arrays on entry and exit (two calls into numba's
    runtime per array). So the hooks are inlined into the engine
    (``inline="always"``: one Blackjack episode end cost 0.85 us as a call,
    0.3 us inlined), their helpers take arrays rather than the state, and the
    per-run vectors are stacked into a few arrays.
    """

    kind: int  # PREDICTION, CONTROL_ES, CONTROL_SOFT, OFF_POLICY_CONTROL, OFF_POLICY_PREDICTION
    first_visit: bool
    averages: bool  # sample averages (alpha None), else a step size
    weighted: bool  # off-policy prediction: weighted (else ordinary) importance sampling
    start_state: int  # off-policy prediction's fixed start state, or -1
    v_init: float  # off-policy prediction's estimate while a denominator is 0
    Q: np.ndarray  # (R, S, A) control's action values
    table: np.ndarray  # (R, K) what MC averages: V (prediction) or Q flattened (on-policy control)
    counts: np.ndarray  # (R, K) visit counts of sample averages
    C: np.ndarray  # (R, S, A) off-policy control's cumulative weights
    is_sums: np.ndarray  # (3, R, S) off-policy prediction's sum rho G, sum rho, visit count
    act_cum: np.ndarray  # (S, A) running sums of the fixed policy that acts (prediction)
    ratio: np.ndarray  # (S, A) pi / b (off-policy prediction)
    es_states: np.ndarray  # (k,) the states exploring starts draw from
    ep_i: np.ndarray  # (2, R, L) int64 episode buffers: S_t, A_t
    ep_f: np.ndarray  # (2, R, L) float64 episode buffers: R_{t+1}, b(A_t|S_t)
    length: np.ndarray  # (R,) steps in each run's buffer
    run_i: np.ndarray  # (2, R) int64: last S', last truncated (0/1)
    run_f: np.ndarray  # (3, R) float64: last alpha, last epsilon, b(A|S) of the pending action
    occ: np.ndarray  # (K,) int64 scratch, zero between episodes


# Rows of run_i and run_f.
_LAST_S2, _LAST_TRUNC = 0, 1
_LAST_ALPHA, _LAST_EPS, _B_NEXT = 0, 1, 2


# ---------------------------------------------------------------------- compiled pieces
# Helpers take arrays, not the state (see MCKernelState on reference counts).
@njit(cache=True)
def _row_max(Q: np.ndarray, i: int, x: int) -> float:
    m = -np.inf
    for b in range(Q.shape[2]):
        m = max(m, Q[i, x, b])
    return m


@njit(cache=True)
def _argmax_lowest(Q: np.ndarray, i: int, x: int) -> int:
    # np.argmax: the first maximum (the target policy greedy_policy() reports).
    best = 0
    for b in range(1, Q.shape[2]):
        if Q[i, x, b] > Q[i, x, best]:
            best = b
    return best


@njit(cache=True)
def _eps_greedy_prob(Q: np.ndarray, i: int, x: int, a: int, eps: float) -> float:
    # pi(a|x) of epsilon-greedy, greedy ties sharing (tdlab.explore.epsilon_greedy_probs).
    A = Q.shape[2]
    m = _row_max(Q, i, x)
    ties = 0
    for b in range(A):
        ties += Q[i, x, b] == m
    g = 1.0 / ties if Q[i, x, a] == m else 0.0
    return eps / A + (1.0 - eps) * g


@njit(cache=True)
def _eps_greedy_value(Q: np.ndarray, i: int, x: int, eps: float) -> float:
    # sum_b pi(b|x) Q(x, b) under epsilon-greedy.
    v = 0.0
    for b in range(Q.shape[2]):
        v += _eps_greedy_prob(Q, i, x, b, eps) * Q[i, x, b]
    return v


@njit(cache=True)
def _visit(table, counts, averages, i, key, G, alpha):  # type: ignore[no-untyped-def]
    # One visit's update: the incremental sample average, or a constant step.
    if averages:
        counts[i, key] += 1.0
        table[i, key] += (G - table[i, key]) / counts[i, key]
    else:
        table[i, key] += alpha * (G - table[i, key])


@njit(cache=True)
def _is_value(is_sums, weighted, v_init, i, x):  # type: ignore[no-untyped-def]
    # The importance-sampling estimate of V(x): v_init while its denominator is 0.
    den = is_sums[1, i, x] if weighted else is_sums[2, i, x]
    return is_sums[0, i, x] / den if den > 0 else v_init


@njit(cache=True)
def _flat_key(ep_i, i, t, mult):  # type: ignore[no-untyped-def]
    return ep_i[0, i, t] if mult == 0 else ep_i[0, i, t] * mult + ep_i[1, i, t]


@njit(cache=True)
def _on_policy_episode(ep_i, ep_f, T, i, G, gamma, alpha, mult, table, counts, averages, first_visit, occ):  # type: ignore[no-untyped-def]  # fmt: skip
    """S&B 5.1 / 5.3 / 5.4 (and constant-alpha MC): the backward loop over one episode.

    ``G`` enters as the tail (0, or the bootstrapped value after a
    truncation); the key of a step is ``S_t * mult + A_t`` (control, ``mult =
    A``: the flat index into Q) or ``S_t`` (prediction, ``mult = 0``).
    """
    if first_visit:
        for t in range(T):
            occ[_flat_key(ep_i, i, t, mult)] += 1
    for t in range(T - 1, -1, -1):
        G = gamma * G + ep_f[0, i, t]
        key = _flat_key(ep_i, i, t, mult)
        if first_visit:
            occ[key] -= 1
            if occ[key] > 0:  # an earlier visit in this episode: not the first
                continue
        _visit(table, counts, averages, i, key, G, alpha)


@njit(cache=True)
def _off_policy_control_episode(ep_i, ep_f, T, i, G, gamma, Q, C):  # type: ignore[no-untyped-def]
    """S&B 5.7's backward loop over one episode, stopped at the first non-greedy action."""
    W = 1.0
    for t in range(T - 1, -1, -1):
        G = gamma * G + ep_f[0, i, t]
        x, a = ep_i[0, i, t], ep_i[1, i, t]
        C[i, x, a] += W
        Q[i, x, a] += W / C[i, x, a] * (G - Q[i, x, a])
        if a != _argmax_lowest(Q, i, x):
            break
        W /= ep_f[1, i, t]


@njit(cache=True)
def _off_policy_prediction_episode(ep_i, ep_f, T, i, G, gamma, ratio, is_sums, first_visit, occ):  # type: ignore[no-untyped-def]  # fmt: skip
    """S&B 5.5 / 5.6: add rho_{t:T-1} G_t, rho_{t:T-1} and 1 of the (first) visits to the sums."""
    if first_visit:
        for t in range(T):
            occ[ep_i[0, i, t]] += 1
    rho = 1.0
    for t in range(T - 1, -1, -1):
        G = gamma * G + ep_f[0, i, t]
        x = ep_i[0, i, t]
        rho *= ratio[x, ep_i[1, i, t]]  # every step's ratio enters, first visit or not
        if first_visit:
            occ[x] -= 1
            if occ[x] > 0:
                continue
        is_sums[0, i, x] += rho * G
        is_sums[1, i, x] += rho
        is_sums[2, i, x] += 1.0


@njit(cache=True, inline="always")
def _act_one(kind, Q, act_cum, run_f, i, x, eps, st):  # type: ignore[no-untyped-def]
    # The behaviour policy's action of run i in state x.
    if kind == PREDICTION or kind == OFF_POLICY_PREDICTION:
        b = sample_action(act_cum, x, st)
    elif kind == CONTROL_ES:
        b = kernels.greedy_pick(Q, Q, False, i, x, kernels.next_uint64(st))
    else:
        b = kernels.epsilon_greedy_one(Q, Q, False, i, x, eps, st)
        if kind == OFF_POLICY_CONTROL:
            run_f[_B_NEXT, i] = _eps_greedy_prob(Q, i, x, b, eps)
    return b


# ---------------------------------------------------------------------- the engine's hooks
@njit(cache=True, inline="always")
def _start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    kind = algo.kind
    Q = algo.Q
    act_cum = algo.act_cum
    run_f = algo.run_f
    if kind == CONTROL_ES:  # a uniformly random first action
        A = Q.shape[2]
        for j in range(idx.size):
            out[idx[j]] = kernels.integers(st, A)
    else:
        for j in range(idx.size):
            i = idx[j]
            out[i] = _act_one(kind, Q, act_cum, run_f, i, states[j], eps[i], st)


@njit(cache=True, inline="always")
def _step(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    kind = algo.kind
    Q = algo.Q
    table = algo.table
    act_cum = algo.act_cum
    ep_i = algo.ep_i
    ep_f = algo.ep_f
    length = algo.length
    run_i = algo.run_i
    run_f = algo.run_f
    t = length[i]
    ep_i[0, i, t] = s
    ep_i[1, i, t] = a
    ep_f[0, i, t] = r
    ep_f[1, i, t] = run_f[_B_NEXT, i]
    length[i] = t + 1
    run_i[_LAST_S2, i] = s2
    run_i[_LAST_TRUNC, i] = trunc
    run_f[_LAST_ALPHA, i] = alpha
    run_f[_LAST_EPS, i] = eps
    if term:  # a terminal state is worth 0 (matters when the model is unknown)
        if kind == PREDICTION:
            table[i, s2] = 0.0
        elif kind != OFF_POLICY_PREDICTION:
            for b in range(Q.shape[2]):
                Q[i, s2, b] = 0.0
    return _act_one(kind, Q, act_cum, run_f, i, s2, eps, st)


@njit(cache=True, inline="always")
def _end(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    kind = algo.kind
    Q = algo.Q
    C = algo.C
    table = algo.table
    counts = algo.counts
    is_sums = algo.is_sums
    ratio = algo.ratio
    occ = algo.occ
    ep_i = algo.ep_i
    ep_f = algo.ep_f
    length = algo.length
    run_i = algo.run_i
    run_f = algo.run_f
    averages, first_visit, weighted, v_init = (
        algo.averages,
        algo.first_visit,
        algo.weighted,
        algo.v_init,
    )
    mult = 0 if kind == PREDICTION else Q.shape[2]
    for j in range(idx.size):
        i = idx[j]
        T = length[i]
        # The tail: 0 after a termination, the estimate of S_T after a truncation.
        G = 0.0
        if run_i[_LAST_TRUNC, i]:
            x = run_i[_LAST_S2, i]
            if kind == PREDICTION:
                G = table[i, x]
            elif kind == CONTROL_ES or kind == OFF_POLICY_CONTROL:
                G = _row_max(Q, i, x)
            elif kind == CONTROL_SOFT:
                G = _eps_greedy_value(Q, i, x, run_f[_LAST_EPS, i])
            else:
                G = _is_value(is_sums, weighted, v_init, i, x)
        if kind == OFF_POLICY_CONTROL:
            _off_policy_control_episode(ep_i, ep_f, T, i, G, gamma, Q, C)
        elif kind == OFF_POLICY_PREDICTION:
            _off_policy_prediction_episode(ep_i, ep_f, T, i, G, gamma, ratio, is_sums, first_visit, occ)  # fmt: skip
        else:
            alpha_i = run_f[_LAST_ALPHA, i]
            _on_policy_episode(ep_i, ep_f, T, i, G, gamma, alpha_i, mult, table, counts, averages, first_visit, occ)  # fmt: skip
        length[i] = 0


@njit(cache=True, inline="always")
def _start_states(algo, idx, st, out):  # type: ignore[no-untyped-def]
    kind = algo.kind
    es_states = algo.es_states
    start_state = algo.start_state
    if kind == CONTROL_ES:
        k = es_states.size
        for j in range(idx.size):
            out[j] = es_states[int(kernels.integers(st, k))]
        return True
    if start_state >= 0:
        for j in range(idx.size):
            out[j] = start_state
        return True
    return False


@njit(cache=True, inline="always")
def _room(algo):  # type: ignore[no-untyped-def]
    length = algo.length
    cap = algo.ep_i.shape[2]
    for i in range(length.size):
        if length[i] >= cap:
            return False
    return True


MCKernelState.start_kernel = _start  # type: ignore[attr-defined]
MCKernelState.step_kernel = _step  # type: ignore[attr-defined]
MCKernelState.end_kernel = _end  # type: ignore[attr-defined]
MCKernelState.start_state_kernel = _start_states  # type: ignore[attr-defined]
MCKernelState.room_kernel = _room  # type: ignore[attr-defined]


# ---------------------------------------------------------------------- returns and updates
@njit(cache=True)
def _returns(r, lengths, gamma, tail, out):  # type: ignore[no-untyped-def]
    for e in range(r.shape[0]):
        G = tail[e]
        for t in range(lengths[e] - 1, -1, -1):
            G = gamma * G + r[e, t]
            out[e, t] = G


def discounted_returns(
    r: np.ndarray, lengths: np.ndarray, gamma: float, tail: np.ndarray
) -> np.ndarray:
    """``G_t = R_{t+1} + gamma G_{t+1}`` for a batch of zero-padded episodes (the kernels' loop).

    Args:
        r: rewards, shape ``(k, L)``; ``r[i, t]`` is ``R_{t+1}`` of episode ``i``.
        lengths: episode lengths ``T_i``, shape ``(k,)``.
        gamma: the discount factor.
        tail: value bootstrapped after the last step (0 for terminated episodes), ``(k,)``.

    Returns:
        Returns of shape ``(k, L)`` (zero past each episode's end).

    >>> discounted_returns(np.array([[1.0, 1.0, 1.0]]), np.array([3]), 0.5, np.array([8.0])).tolist()
    [[2.75, 3.5, 5.0]]
    """
    r = np.ascontiguousarray(r, dtype=np.float64)
    out = np.zeros_like(r)
    _returns(r, _i64(lengths), float(gamma), np.ascontiguousarray(tail, dtype=np.float64), out)
    return out


@njit(cache=True)
def _update_batch(table, counts, averages, rows, keys, G, lengths, first_visit, alpha, occ):  # type: ignore[no-untyped-def]
    for e in range(rows.size):
        T = lengths[e]
        if first_visit:
            for t in range(T):
                occ[keys[e, t]] += 1
        for t in range(T - 1, -1, -1):
            key = keys[e, t]
            if first_visit:
                occ[key] -= 1
                if occ[key] > 0:
                    continue
            _visit(table, counts, averages, rows[e], key, G[e, t], alpha[e])


def mc_update(
    table: np.ndarray,
    counts: np.ndarray | None,
    rows: np.ndarray,
    keys: np.ndarray,
    G: np.ndarray,
    valid: np.ndarray,
    first_visit: bool,
    alpha: np.ndarray | None,
) -> None:
    """Move ``table[row, key]`` toward the returns of the visits of a batch of episodes.

    The backward loop of the end kernel (visits ``t = T-1 .. 0`` in the book's
    order, first visits by counting), on given returns.

    Args:
        table: values, shape ``(R, K)``, float64 C-contiguous; updated in place.
        counts: visit counts ``(R, K)`` for sample averages (float64, updated in place), or None.
        rows: the run of each episode, shape ``(k,)``.
        keys: the state (or state-action) index of each step, shape ``(k, L)``.
        G: the return of each step, ``(k, L)``.
        valid: which steps exist, ``(k, L)`` (a prefix of each row).
        first_visit: only the first visit of each key in an episode counts.
        alpha: constant step of each episode ``(k,)``, or None for sample averages.
    """
    rows = _i64(rows)
    averages = alpha is None
    if averages and counts is None:
        raise ConfigError("mc_update needs counts for sample averages (alpha None).")
    _update_batch(
        table,
        np.zeros((1, 1)) if counts is None else counts,
        averages,
        rows,
        _i64(keys),
        np.ascontiguousarray(G, dtype=np.float64),
        _i64(np.asarray(valid).sum(axis=1)),
        bool(first_visit),
        np.zeros(rows.size) if alpha is None else np.ascontiguousarray(alpha, dtype=np.float64),
        np.zeros(table.shape[1], dtype=np.int64),
    )


def _i64(x: Any) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=np.int64)


# ---------------------------------------------------------------------- configs
@dataclasses.dataclass
class MCPredictionConfig(PredictionConfig):
    """Monte Carlo prediction (see :class:`~tdlab.tabular.prediction.PredictionConfig`).

    Attributes:
        alpha: None for sample averages of the returns (the book's first
            algorithm), else a constant or scheduled step size in (0, 1].
        first_visit: average first-visit returns (True) or every-visit returns.
    """

    alpha: float | str | None = None  # type: ignore[assignment]
    first_visit: bool = True

    def __post_init__(self) -> None:
        self.gamma = check_gamma(self.gamma)
        if self.alpha is not None:
            check_step_size("alpha", self.alpha)
        check_schedule_unit(self.schedule_unit)
        check_policy_spec(self.policy)
        self.v_init = check_finite("v_init", self.v_init)
        self.first_visit = check_bool("first_visit", self.first_visit)


@dataclasses.dataclass
class MCControlConfig(TabularConfig):
    """On-policy Monte Carlo control (see :class:`TabularConfig` for the shared fields).

    Attributes:
        alpha: None for sample averages of the returns, else a step size in (0, 1].
        first_visit: average first-visit returns (True) or every-visit returns.
        exploring_starts: start every episode in a random state with a random
            action and act greedily (S&B 5.3; epsilon is then not used), or
            act epsilon-greedily from the env's start (S&B 5.4).
        start_states: the states exploring starts draw from, uniformly (state
            indices, or observations such as ``[13, 2, 1]``); None draws from
            every non-terminal state. The book's blackjack draws from its 200
            states of sums 12-21 (:func:`tdlab.envs.blackjack.book_states`).
    """

    alpha_may_be_none = True

    alpha: float | str | None = None  # type: ignore[assignment]
    first_visit: bool = True
    exploring_starts: bool = False
    start_states: list[Any] | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        self.first_visit = check_bool("first_visit", self.first_visit)
        self.exploring_starts = check_bool("exploring_starts", self.exploring_starts)
        if self.start_states is not None:
            if not self.exploring_starts:
                raise ConfigError(
                    "start_states applies to exploring starts; set exploring_starts=True."
                )
            if isinstance(self.start_states, (str, bytes)) or not len(self.start_states):
                raise ConfigError(
                    f"start_states must be a non-empty list of state indices or observations, "
                    f"got {self.start_states!r}."
                )


BEHAVIOURS = ("epsilon-greedy", "uniform")


@dataclasses.dataclass
class OffPolicyMCConfig:
    """Off-policy Monte Carlo control with weighted importance sampling (S&B 5.7).

    The step size is the importance weight's share ``W / C(S, A)``, so there is no alpha.

    Attributes:
        gamma: discount factor in [0, 1]; None takes the env's textbook value.
        epsilon: exploration of the epsilon-greedy behaviour policy, in (0, 1]
            (a number or schedule); it must stay positive so that the behaviour
            covers the greedy target policy.
        behaviour: ``"epsilon-greedy"`` on the current Q, or ``"uniform"``.
        schedule_unit: whether schedules count ``"episode"`` or ``"step"``.
        q_init: initial value of every table entry.
    """

    gamma: float | None = None
    epsilon: float | str = 0.1
    behaviour: str = "epsilon-greedy"
    schedule_unit: str = "episode"
    q_init: float = 0.0

    def __post_init__(self) -> None:
        self.gamma = check_gamma(self.gamma)
        self.behaviour = check_choice("behaviour", self.behaviour, BEHAVIOURS)
        if self.behaviour == "epsilon-greedy":
            check_step_size("epsilon", self.epsilon)
        check_schedule_unit(self.schedule_unit)
        self.q_init = check_finite("q_init", self.q_init)


WEIGHTINGS = ("ordinary", "weighted")


@dataclasses.dataclass
class OffPolicyMCPredictionConfig:
    """Off-policy Monte Carlo prediction by importance sampling (S&B 5.5, 5.6).

    There is no step size: the estimates are the book's ratios of sums.

    Attributes:
        gamma: discount factor in [0, 1]; None takes the env's textbook value.
        policy: the target policy ``pi`` evaluated: ``"uniform"``, an ``(S, A)``
            table of probabilities, or an ``(S,)`` list of actions.
        behaviour: the policy ``b`` that acts, in the same forms; it must give
            every action ``pi`` may take a positive probability (coverage).
        weighting: ``"ordinary"`` (eq. 5.5, unbiased, unbounded variance) or
            ``"weighted"`` (eq. 5.6, biased, far smaller variance).
        first_visit: use first visits (True) or every visit of a state.
        start_state: start every episode in this state (an index, or an
            observation such as ``[13, 2, 1]``), as in Example 5.4; None uses
            the env's start distribution. Needs the env's exact model.
        schedule_unit: unused (no schedules); kept so every tabular config has it.
        v_init: the estimate of a state before any return with a nonzero denominator.
    """

    gamma: float | None = None
    policy: str | list[Any] = "uniform"
    behaviour: str | list[Any] = "uniform"
    weighting: str = "weighted"
    first_visit: bool = True
    start_state: int | list[int] | None = None
    schedule_unit: str = "episode"
    v_init: float = 0.0

    def __post_init__(self) -> None:
        self.gamma = check_gamma(self.gamma)
        check_policy_spec(self.policy)
        check_policy_spec(self.behaviour)
        self.weighting = check_choice("weighting", self.weighting, WEIGHTINGS)
        self.first_visit = check_bool("first_visit", self.first_visit)
        check_schedule_unit(self.schedule_unit)
        self.v_init = check_finite("v_init", self.v_init)
        s = self.start_state
        if s is not None and (
            isinstance(s, bool)
            or not isinstance(s, (int, np.integer, list, tuple))
            or (isinstance(s, (list, tuple)) and not s)
        ):
            raise ConfigError(
                f"start_state must be a state index, an observation such as [13, 2, 1], "
                f"or None, got {s!r}."
            )


# ---------------------------------------------------------------------- the learner
class MonteCarlo(KernelAlgorithm):
    """The Monte Carlo learners of this module, chosen by name, on the compiled engine.

    Public tables (shape ``(R, ...)``, one row per run), by algorithm:

    * ``mc-prediction``: ``V`` ``(R, S)``, and ``N`` (visit counts) for sample averages;
    * ``mc-control``: ``Q`` ``(R, S, A)``, and ``N`` for sample averages;
      ``es_states`` with exploring starts;
    * ``off-policy-mc``: ``Q`` and ``C`` (cumulative weights), ``b_next``;
    * ``off-policy-mc-prediction``: ``G_rho``, ``C`` (``sum rho``) and ``N``
      ``(R, S)``; :meth:`values` is their ratio. ``probs`` / ``behaviour_probs``
      are the target's and the behaviour's ``(S, A)`` tables.
    """

    NAMES = ("mc-prediction", "mc-control", "off-policy-mc", "off-policy-mc-prediction")

    def __init__(self, name: str, config: Any) -> None:
        super().__init__(name, config)
        if name == "mc-prediction":
            self.kind = PREDICTION
        elif name == "mc-control":
            self.kind = CONTROL_ES if config.exploring_starts else CONTROL_SOFT
        elif name == "off-policy-mc":
            self.kind = OFF_POLICY_CONTROL
        else:
            self.kind = OFF_POLICY_PREDICTION
        # Exploring starts act greedily (epsilon 0); a uniform behaviour is epsilon 1.
        if self.kind == CONTROL_ES:
            self.epsilon = parse_schedule(0.0)
        elif self.kind == OFF_POLICY_CONTROL and config.behaviour == "uniform":
            self.epsilon = parse_schedule(1.0)
        self.sched = np.array(
            kernels.schedule_params(self.alpha) + kernels.schedule_params(self.epsilon)
        )
        self.averages = self.kind in (PREDICTION, CONTROL_ES, CONTROL_SOFT) and config.alpha is None

    # -- set-up ------------------------------------------------------------------
    def allocate(self, agent: TabularAgent) -> None:
        R, S, A = agent.runs, agent.num_states, agent.num_actions
        cfg, kind = self.config, self.kind
        control = kind in (CONTROL_ES, CONTROL_SOFT, OFF_POLICY_CONTROL)
        # Tables a kind does not use are None (Any: each kind reads only its own).
        self.Q: Any = self.new_q(cfg.q_init) if control else None
        self.V: Any = self.new_v(cfg.v_init) if kind == PREDICTION else None
        table = self.V if kind == PREDICTION else self.Q
        self.N: Any = np.zeros_like(table) if self.averages else None
        self.C: Any = np.zeros_like(self.Q) if kind == OFF_POLICY_CONTROL else None
        self.es_states = self._es_states(agent) if kind == CONTROL_ES else None
        self.start_state = self._start_state(agent) if kind == OFF_POLICY_PREDICTION else None
        self.probs: Any = None
        self.behaviour_probs: Any = None
        self.ratio: Any = None
        if kind == PREDICTION:
            self.probs = policy_table(cfg.policy, S, A)
        self._is_sums = np.zeros((3, R, S) if kind == OFF_POLICY_PREDICTION else (3, 1, 1))
        if kind == OFF_POLICY_PREDICTION:
            self._importance_tables(S, A)
            self.G_rho, self.C, self.N = self._is_sums  # views: sum rho G, sum rho, visits
        self.buf = EpisodeBuffer(R)
        self._run_i = np.zeros((2, R), dtype=np.int64)
        self._run_f = np.zeros((3, R))
        self._run_f[_B_NEXT] = 1.0
        self.b_next = self._run_f[_B_NEXT]  # b(A|S) of each run's pending action
        self._occ = np.zeros(S * A if control else S, dtype=np.int64)

    def _importance_tables(self, S: int, A: int) -> None:
        self.probs = policy_table(self.config.policy, S, A)  # the target (what DP evaluates)
        self.behaviour_probs = policy_table(self.config.behaviour, S, A)
        uncovered = (self.probs > 0) & (self.behaviour_probs == 0)
        if uncovered.any():
            s, a = (int(x[0]) for x in np.nonzero(uncovered))
            raise ConfigError(
                f"the behaviour policy never takes action {a} in state {s}, which the target "
                f"policy may take; off-policy prediction needs b(a|s) > 0 wherever pi(a|s) > 0."
            )
        with np.errstate(divide="ignore", invalid="ignore"):
            self.ratio = np.where(self.behaviour_probs > 0, self.probs / self.behaviour_probs, 0.0)

    def _es_states(self, agent: TabularAgent) -> np.ndarray:
        if agent.mdp is None or not getattr(agent.batch, "can_choose_start", False):
            raise ConfigError(
                "exploring starts need the env's exact model (to start episodes in any state); "
                "this env or batched=False does not provide it. Use exploring_starts=False."
            )
        spec = self.config.start_states
        if spec is None:
            return np.flatnonzero(~agent.mdp.terminal).astype(np.int64)
        out = []
        for x in spec:
            if isinstance(x, (list, tuple)):
                out.append(agent.state_of(tuple(x)))
            elif isinstance(x, (int, np.integer)) and 0 <= int(x) < agent.num_states:
                out.append(int(x))
            else:
                raise ConfigError(
                    f"start_states holds {x!r}, which is neither a state index in "
                    f"[0, {agent.num_states - 1}] nor an observation."
                )
        states = np.asarray(out, dtype=np.int64)
        if agent.mdp.terminal[states].any():
            bad = int(states[agent.mdp.terminal[states]][0])
            raise ConfigError(
                f"start_states holds the terminal state {agent.mdp.state_names[bad]}; exploring "
                f"starts need states where the episode goes on."
            )
        return states

    def _start_state(self, agent: TabularAgent) -> int | None:
        spec = self.config.start_state
        if spec is None:
            return None
        if agent.mdp is None or not getattr(agent.batch, "can_choose_start", False):
            raise ConfigError(
                "start_state needs the env's exact model (to start episodes in a chosen state); "
                "this env or batched=False does not provide it. Leave start_state unset."
            )
        if isinstance(spec, (list, tuple)):
            s = agent.state_of(tuple(spec))
        elif 0 <= int(spec) < agent.num_states:
            s = int(spec)
        else:
            raise ConfigError(
                f"start_state must be a state index in [0, {agent.num_states - 1}] or an "
                f"observation, got {spec!r}."
            )
        if agent.mdp.terminal[s]:
            raise ConfigError(
                f"start_state {spec!r} is the terminal state {agent.mdp.state_names[s]}; "
                f"give a state where the episode goes on."
            )
        return s

    def make_state(self) -> MCKernelState:
        kind, R = self.kind, self.runs.size
        d2, d3 = np.zeros((1, 1)), np.zeros((1, 1, 1))
        if kind == PREDICTION:
            table = self.V
        elif kind in (CONTROL_ES, CONTROL_SOFT):
            table = self.Q.reshape(R, -1)  # a view: Q flattened over (state, action)
        else:
            table = d2
        acting = self.behaviour_probs if kind == OFF_POLICY_PREDICTION else self.probs
        cfg = self.config
        return MCKernelState(
            kind,
            bool(getattr(cfg, "first_visit", False)),
            bool(self.averages),
            getattr(cfg, "weighting", "") == "weighted",
            -1 if self.start_state is None else int(self.start_state),
            float(getattr(cfg, "v_init", 0.0)),
            d3 if self.Q is None else self.Q,
            table,
            self.N.reshape(R, -1) if self.averages else d2,  # flat like table
            self.C if kind == OFF_POLICY_CONTROL else d3,
            self._is_sums,
            d2 if acting is None else policy_cdf(acting),
            d2 if self.ratio is None else self.ratio,
            np.zeros(1, dtype=np.int64) if self.es_states is None else self.es_states,
            self.buf.ints,
            self.buf.floats,
            self.buf.length,
            self._run_i,
            self._run_f,
            self._occ,
        )

    def grow(self) -> None:
        self.buf.grow()
        self.kstate = self.make_state()

    # -- values and tables -----------------------------------------------------------
    @property
    def values(self) -> Any:
        """``values()``: the state values ``(R, S)`` of the prediction learners.

        Control learners have none (``hasattr(algo, "values")`` is False: the
        harness and plots tell prediction from control by it).
        """
        if self.kind not in (PREDICTION, OFF_POLICY_PREDICTION):
            raise AttributeError(f"{self.name} learns action values (Q), not values()")
        return self._values

    def _values(self) -> np.ndarray:
        # Off-policy prediction: the ratio of the sums, v_init where nothing was seen.
        if self.kind == PREDICTION:
            return self.V
        den = self.N if self.config.weighting == "ordinary" else self.C
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(den > 0, self.G_rho / den, self.config.v_init)

    def greedy_q(self) -> np.ndarray:
        if self.Q is not None:
            return self.Q
        return lookahead_q(self.agent, self.values())

    def tables(self) -> dict[str, np.ndarray]:
        kind = self.kind
        if kind == OFF_POLICY_PREDICTION:
            out = {"G_rho": self.G_rho, "C": self.C, "N": self.N}
        elif kind == OFF_POLICY_CONTROL:
            out = {"Q": self.Q, "C": self.C, "b_next": self.b_next}
        else:
            out = {"V": self.V} if kind == PREDICTION else {"Q": self.Q}
            if self.N is not None:
                out["N"] = self.N
        return {**out, **self.buf.tables()}

    def load_tables(self, d: dict[str, Any]) -> None:
        for key, arr in self.tables().items():
            if not key.startswith("ep_"):
                arr[...] = d[key]
        self.buf.load_tables(d)
        self.kstate = self.make_state()


# ---------------------------------------------------------------------- registry hooks
def config_class(name: str) -> type:
    return {
        "mc-prediction": MCPredictionConfig,
        "off-policy-mc-prediction": OffPolicyMCPredictionConfig,
        "mc-control": MCControlConfig,
        "off-policy-mc": OffPolicyMCConfig,
    }[name]


def build(
    name: str,
    env: Any,
    config: Any,
    runs: int = 1,
    seed: int = 0,
    batched: bool | None = None,
) -> TabularAgent:
    """The agent of :func:`tdlab.make_agent` for the algorithms of this module."""
    return TabularAgent(env, MonteCarlo(name, config), runs=runs, seed=seed, batched=batched)
