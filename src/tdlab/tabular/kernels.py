"""Compiled kernels of the tabular engine: the RNG, action selection, the model sampler, updates.

A kernel advances all ``R`` runs of a tabular learner by a chunk of steps in one
call (numba ``@njit(cache=True)``): it samples the env's
:class:`~tdlab.mdp.FiniteMDP` from the CSR cumulative tables of its sampler
(:class:`tdlab.mdp.finite._Sampler`), selects epsilon-greedy actions with
random tie-breaking, applies the update, and keeps the episode bookkeeping
(returns, lengths, ``terminated`` / ``truncated`` by the time limit, resets from
the start distribution). Python keeps the chunk boundaries, the metrics and the
checkpoints (see :meth:`tdlab.tabular.core.TabularAgent.learn`).

The RNG is NumPy's PCG64 stream of the agent's and the batch's own Generators,
drawn in compiled code by :mod:`tdlab.rng` (re-exported here); the state goes
back into the ``np.random.Generator`` after each chunk, and the checkpoint
keeps holding ordinary Generator states (it never needs to know numba
exists). Gaussian reward noise (``FiniteMDP.reward_std``) is NumPy's
``standard_normal`` too, so the compiled engine and the numpy model sampler
draw the same rewards.

Kernels take plain arrays and scalars, always float64 / int64 / bool (the
Python side converts up front), so one signature is compiled per kernel and a
model with unusual dtypes never reaches numba's type inference.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numba import njit
from numba.extending import overload

from tdlab.rng import (  # noqa: F401  (re-exported: the algorithms' kernels draw through here)
    _M32,
    _TWO53,
    _U11,
    _U32,
    integers,
    next_uint64,
    normal,
    random,
    rng_state,
    set_rng_state,
)

#: Codes of schedule kinds (see :func:`schedule_params`).
CONSTANT, LINEAR, EXPONENTIAL = 0, 1, 2


# ---------------------------------------------------------------------- schedules
def schedule_params(sched: Any) -> tuple[float, float, float, float]:
    """``(kind, p0, p1, p2)`` of a :mod:`tdlab.explore` schedule, for :func:`schedule_value`."""
    from tdlab.explore import Constant, Linear

    if isinstance(sched, Constant):
        return float(CONSTANT), float(sched.value), 0.0, 0.0
    if isinstance(sched, Linear):
        return float(LINEAR), float(sched.start), float(sched.end), float(sched.duration)
    return float(EXPONENTIAL), float(sched.start), float(sched.decay), float(sched.floor)


@njit(cache=True, inline="always")
def schedule_value(p: np.ndarray, off: int, t: float) -> float:
    """Value at count ``t`` of the schedule stored in ``p[off:off + 4]`` (same formulas as explore)."""
    kind = int(p[off])
    if kind == CONSTANT:
        return p[off + 1]
    if kind == LINEAR:
        frac = min(max(t / p[off + 3], 0.0), 1.0)
        return (1.0 - frac) * p[off + 1] + frac * p[off + 2]
    return max(p[off + 3], p[off + 1] * p[off + 2] ** t)


@njit(cache=True)
def schedule_values(p: np.ndarray, off: int, counts: np.ndarray, out: np.ndarray) -> None:
    """:func:`schedule_value` at every count of ``counts`` into ``out`` (for Python callers)."""
    for i in range(counts.size):
        out[i] = schedule_value(p, off, counts[i])


# ---------------------------------------------------------------------- action selection
# Every epsilon-greedy decision draws the same two 64-bit numbers whatever it
# decides: ``u``, a double in [0, 1) as ``Generator.random()`` makes it from the
# first, is compared with epsilon; the second, ``v``, picks either the random
# action or the greedy action among ties (only one of the two is ever used), by
# multiply-shift (Lemire 2019) on all 64 bits, whose bias (under n / 2**64) is
# below the resolution of a double. A fixed count keeps the draws independent
# of the table, and the code has no branch on the data beyond the final select:
# draws on demand (a tie-break only on ties) and a rejection loop both cost
# more than the whole rest of a step (mispredictions; and a call in a
# conditional block cost 22 ns a decision even when never taken, most likely
# numba's reference counting around it).
@njit(cache=True)
def below(v: Any, n: int) -> int:
    """``floor(v * n / 2**64)``: an integer in [0, n) from the 64-bit draw ``v`` (``0 < n < 2**32``)."""
    nn = np.uint64(n)
    lo = (v & _M32) * nn
    return np.int64(((v >> _U32) * nn + (lo >> _U32)) >> _U32)


@njit(cache=True, inline="always")
def greedy_pick(Q: np.ndarray, Q2: np.ndarray, both: bool, i: int, x: int, v: Any) -> int:
    """An action of ``argmax_b Q[i, x, b]`` (of ``Q + Q2`` when ``both``), ties uniform from ``v``."""
    A = Q.shape[2]
    best = -np.inf
    for b in range(A):
        best = max(best, Q[i, x, b] + Q2[i, x, b] if both else Q[i, x, b])
    ties = 0
    for b in range(A):
        ties += np.int64((Q[i, x, b] + Q2[i, x, b] if both else Q[i, x, b]) == best)
    k = below(v, ties)
    pick = 0
    for b in range(A):  # the k-th tied action, branch-free
        hit = np.int64((Q[i, x, b] + Q2[i, x, b] if both else Q[i, x, b]) == best)
        pick = b if (hit == 1) & (k == 0) else pick
        k -= hit
    return pick


@njit(cache=True, inline="always")
def epsilon_greedy_one(
    Q: np.ndarray, Q2: np.ndarray, both: bool, i: int, x: int, eps: float, st: np.ndarray
) -> int:
    """Run ``i``'s epsilon-greedy action in state ``x`` (on ``Q + Q2`` when ``both``): two draws."""
    u = float(next_uint64(st) >> _U11) * _TWO53
    v = next_uint64(st)
    A = Q.shape[2]
    # greedy_pick's body, written out: a level of inlining costs a second of compile time.
    best = -np.inf
    for b in range(A):
        best = max(best, Q[i, x, b] + Q2[i, x, b] if both else Q[i, x, b])
    ties = 0
    for b in range(A):
        ties += np.int64((Q[i, x, b] + Q2[i, x, b] if both else Q[i, x, b]) == best)
    k = below(v, ties)
    pick = 0
    for b in range(A):
        hit = np.int64((Q[i, x, b] + Q2[i, x, b] if both else Q[i, x, b]) == best)
        pick = b if (hit == 1) & (k == 0) else pick
        k -= hit
    return below(v, A) if u < eps else pick


@njit(cache=True)
def select_epsilon_greedy(
    Q: np.ndarray,
    Q2: np.ndarray,
    both: bool,
    runs: np.ndarray,
    states: np.ndarray,
    eps: np.ndarray,
    st: np.ndarray,
    out: np.ndarray,
) -> None:
    """:func:`epsilon_greedy_one` for ``runs`` in ``states`` into ``out[runs]``, in run order."""
    for j in range(runs.size):
        r = runs[j]
        out[r] = epsilon_greedy_one(Q, Q2, both, r, states[j], eps[r], st)


# ---------------------------------------------------------------------- the algorithm hooks
# The engine below runs any tabular algorithm whose per-run state is a NamedTuple
# of arrays (and scalars) whose class names its kernels in class attributes:
#
#   start_kernel(algo, idx, states, eps, st, out)           required
#       first actions of runs idx (in states, one per idx) into out[idx[j]]
#   step_kernel(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st) -> int
#       required: run i learns from its transition (s, a, r, s2) (scalars) and
#       returns its next action; the engine calls it run by run, in run order,
#       for the runs that are active
#   end_kernel(algo, idx, alpha, eps, gamma, st)            optional
#       the episodes of runs idx just ended (Monte Carlo updates, trace resets)
#   start_state_kernel(algo, idx, st, out) -> bool          optional
#       start states of runs idx into out[j] (exploring starts); False: the env's
#   room_kernel(algo) -> bool                               optional
#       False when a run's buffers cannot take another step (the engine returns
#       with err[0] = 2 and Python grows them)
#
# In the batch hooks alpha and eps are per run (R,), in step_kernel the run's
# own values; all come from the algorithm's schedules. st is the agent's kernel
# RNG.  A step hook that touches only its own run lets the engine do all of a
# run's step in one pass (sample, learn, act, bookkeeping).
#
# In hooks numba inlines, bind the state's arrays one per statement: with
# numba 0.68.1, writes through arrays bound by a tuple unpacking
# (``ep_i, length = algo.ep_i, algo.length``) in an inlined function that
# returns a value are silently lost (the book-transcription tests catch it).
#
# The hooks below are resolved at compile time from the state's class (numba overloads), so each algorithm compiles its own engine and
# numba caches it on disk like any kernel. Class names of kernel states must be
# unique: numba's cache keys on them.
def algo_start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    """First actions of runs ``idx`` (compiled code only; see the hooks above)."""
    raise TypeError("algo_start is called from compiled code only")


def algo_step(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    """One learning step of run ``i``; its next action (compiled code only)."""
    raise TypeError("algo_step is called from compiled code only")


def algo_end(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    """Episodes of runs ``idx`` ended (compiled code only)."""
    raise TypeError("algo_end is called from compiled code only")


def algo_start_states(algo, idx, st, out):  # type: ignore[no-untyped-def]
    """Start states the algorithm picks, or False (compiled code only)."""
    raise TypeError("algo_start_states is called from compiled code only")


def algo_room(algo):  # type: ignore[no-untyped-def]
    """Whether the algorithm's buffers take another step (compiled code only)."""
    raise TypeError("algo_room is called from compiled code only")


# numba caches overload implementations too (its typing stubs do not list the option).
_CACHED: Any = {"cache": True}


def _hook(algo: Any, name: str, required: bool) -> Any:
    fn = getattr(getattr(algo, "instance_class", None), name, None)
    if fn is None and required:
        raise TypeError(f"{algo} is not a kernel state with a {name}")
    return fn


@overload(algo_start, jit_options=_CACHED, inline="always")
def _ov_start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    return _hook(algo, "start_kernel", True).py_func  # (see _ov_step)


@overload(algo_step, jit_options=_CACHED, inline="always")
def _ov_step(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    # The hook's own Python function is the implementation: one level of
    # inlining less than a wrapper calling it (numba re-runs its passes and
    # copies the callee's IR at every level, the bulk of the compile time).
    return _hook(algo, "step_kernel", True).py_func


@overload(algo_end, jit_options=_CACHED, inline="always")
def _ov_end(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    fn = _hook(algo, "end_kernel", False)
    if fn is None:

        def nothing(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
            return None

        return nothing

    def impl(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
        fn(algo, idx, alpha, eps, gamma, st)

    return impl


@overload(algo_start_states, jit_options=_CACHED, inline="always")
def _ov_start_states(algo, idx, st, out):  # type: ignore[no-untyped-def]
    fn = _hook(algo, "start_state_kernel", False)
    if fn is None:

        def env_starts(algo, idx, st, out):  # type: ignore[no-untyped-def]
            return False

        return env_starts

    def impl(algo, idx, st, out):  # type: ignore[no-untyped-def]
        return fn(algo, idx, st, out)

    return impl


@overload(algo_room, jit_options=_CACHED, inline="always")
def _ov_room(algo):  # type: ignore[no-untyped-def]
    fn = _hook(algo, "room_kernel", False)
    if fn is None:

        def always(algo):  # type: ignore[no-untyped-def]
            return True

        return always

    def impl(algo):  # type: ignore[no-untyped-def]
        return fn(algo)

    return impl


# ---------------------------------------------------------------------- entry points for Python
@njit(cache=True)
def start_runs(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    """:data:`algo_start` from Python (one call for all runs ``idx``)."""
    algo_start(algo, idx, states, eps, st, out)


@njit(cache=True)
def step_runs(algo, s, a, r, s2, term, trunc, active, alpha, eps, gamma, st, a2):  # type: ignore[no-untyped-def]
    """:data:`algo_step` from Python: every active run in run order, next actions into ``a2``."""
    for i in range(s.size):
        if active[i]:
            a2[i] = algo_step(
                algo, i, s[i], a[i], r[i], s2[i], term[i], trunc[i], alpha[i], eps[i], gamma, st
            )


@njit(cache=True)
def end_runs(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    """:data:`algo_end` from Python."""
    algo_end(algo, idx, alpha, eps, gamma, st)


@njit(cache=True)
def start_states_of(algo, idx, st, out):  # type: ignore[no-untyped-def]
    """:data:`algo_start_states` from Python: True when the algorithm chose ``out``."""
    return algo_start_states(algo, idx, st, out)


@njit(cache=True)
def step_one(algo, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    """:data:`algo_step` of a single run, from and to scalars; returns the next action.

    One run stepping a Gymnasium env calls this once per step, and a call with
    a dozen scalars costs a fraction of one with a dozen arrays.
    """
    return algo_step(algo, 0, s, a, r, s2, term, trunc, alpha, eps, gamma, st)


# ---------------------------------------------------------------------- the model engine
class KModel(NamedTuple):
    """A FiniteMDP's sampler tables as the engine reads them (float64 / int64 / bool arrays)."""

    padded: np.ndarray  # (A*S, k) within-row running sums, or (0, 0): binary search instead
    row_lo: np.ndarray  # first CSR position of each row a*S + s
    cum: np.ndarray  # global running sum of the CSR probabilities
    row_base: np.ndarray
    row_total: np.ndarray
    row_last: np.ndarray
    row_empty: np.ndarray  # rows with no successor (terminal states)
    succ: np.ndarray  # successor state of each CSR position
    reward_nnz: np.ndarray  # reward of each CSR position, or (0,): R_sa instead
    R_sa: np.ndarray  # (A, S) expected rewards
    reward_std: np.ndarray  # (A, S) Gaussian reward noise, or (0, 0)
    terminal: np.ndarray  # (S,) bool
    start_cum: np.ndarray  # running sum of the start distribution
    start_only: int  # the start state when there is only one, else -1
    max_steps: int  # the TimeLimit, 0 for none


@njit(cache=True, inline="always")
def _sample_successor(m: Any, x: int, b: int, u: float) -> tuple[int, float]:
    # (S', R) for state x and action b from the uniform u, as _Sampler.sample finds it:
    # the padded within-row table, or a binary search of the global running sum.
    row = b * m.terminal.size + x
    if m.padded.shape[0] > 0:
        k = 0
        for j in range(m.padded.shape[1]):
            k += m.padded[row, j] <= u
        pos = m.row_lo[row] + k
    else:
        target = u * m.row_total[row] + m.row_base[row]
        lo, hi = 0, m.cum.size  # searchsorted(cum, target, side="right")
        while lo < hi:
            mid = (lo + hi) >> 1
            if m.cum[mid] <= target:
                lo = mid + 1
            else:
                hi = mid
        pos = min(lo, m.row_last[row])
    rew = m.R_sa[b, x] if m.reward_nnz.size == 0 else m.reward_nnz[pos]
    return m.succ[pos], rew


@njit(cache=True)
def _noise(st: np.ndarray) -> float:
    # A call, not inlined: the ziggurat's code would double the engine's compile time.
    return normal(st)


@njit(cache=True)
def _sample_start(m: Any, st: np.ndarray) -> int:
    if m.start_only >= 0:
        return m.start_only
    target = random(st) * m.start_cum[-1]
    lo, hi = 0, m.start_cum.size
    while lo < hi:
        mid = (lo + hi) // 2
        if m.start_cum[mid] <= target:
            lo = mid + 1
        else:
            hi = mid
    return min(lo, m.start_cum.size - 1)


@njit(cache=True)
def model_chunk(
    algo: Any,
    m: Any,
    gamma: float,
    sched: np.ndarray,
    per_episode: bool,
    # per-run state, updated in place
    s: np.ndarray,
    a: np.ndarray,
    t: np.ndarray,
    episodes: np.ndarray,
    ep_return: np.ndarray,
    ep_length: np.ndarray,
    run_steps: np.ndarray,
    env_rng: np.ndarray,
    agent_rng: np.ndarray,
    # the chunk
    steps0: int,
    step_limit: int,
    target_eps: int,
    episode_limit: int,
    rows: np.ndarray,
    err: np.ndarray,
) -> tuple[int, int]:
    """Advance all runs of a tabular algorithm on a model by up to ``step_limit`` steps.

    One step is what :meth:`tdlab.tabular.core.TabularAgent.learn` does per
    loop, done in one pass over the runs: each active run, in run order,
    samples ``(S', R)`` (one uniform from ``env_rng``), learns and picks its
    next action (:data:`algo_step`, drawing from ``agent_rng``) and keeps its
    episode's books; finished episodes are written to ``rows`` (``run,
    episode, run_step, return, length``). Then the algorithm hears of them
    (:data:`algo_end`), and their runs restart in start states (the
    algorithm's, or the start distribution's from ``env_rng``) with fresh first
    actions (:data:`algo_start`). Each stream sees its draws in the order the
    generic loop makes them, because the env and the agent draw from separate
    streams; with Gaussian reward noise the env's draws keep the numpy
    sampler's order (every uniform, then every noise) in a pass of their own.
    Runs with ``episodes >= target_eps`` (when ``target_eps >= 0``) wait at the
    start of their next episode. ``sched`` holds the alpha (0..3) and epsilon
    (4..7) schedules, counted in episodes or steps (``per_episode``).

    The chunk ends after ``step_limit`` steps, when no run is active, when
    ``episode_limit`` episodes finished in it, or when ``rows`` could not hold
    another step's episodes.

    Returns:
        ``(steps_taken, rows_written)``. ``err[0] = 1`` (with the state and
        action in ``err[1:3]``) when a row of P to sample from was empty;
        ``err[0] = 2`` when the algorithm's buffers are full (before the step).
    """
    R, S = s.size, m.terminal.size
    noisy = m.reward_std.size > 0
    s2 = np.empty(R, dtype=np.int64)
    rew = np.zeros(R)
    alpha = np.empty(R)
    eps = np.empty(R)
    idx = np.empty(R, dtype=np.int64)
    starts = np.empty(R, dtype=np.int64)
    taken, n_rows = 0, 0
    if per_episode:  # each run's values change with its episode count only
        for i in range(R):
            alpha[i] = schedule_value(sched, 0, float(episodes[i]))
            eps[i] = schedule_value(sched, 4, float(episodes[i]))
    while taken < step_limit and n_rows + R <= rows.shape[0]:
        step = steps0 + taken
        al = schedule_value(sched, 0, float(step))  # the values now, when counted in steps
        ep = schedule_value(sched, 4, float(step))
        if not algo_room(algo):
            err[0] = 2
            return taken, n_rows
        if noisy:  # the numpy sampler's order: every active run's uniform, then the noise
            for i in range(R):
                if target_eps >= 0 and episodes[i] >= target_eps:
                    continue
                if m.row_empty[a[i] * S + s[i]]:
                    err[0], err[1], err[2] = 1, s[i], a[i]
                    return taken, n_rows
                s2[i], rew[i] = _sample_successor(m, s[i], a[i], random(env_rng))
            for i in range(R):
                if target_eps < 0 or episodes[i] < target_eps:
                    rew[i] += m.reward_std[a[i], s[i]] * _noise(env_rng)
        # One pass does all of a run's step: the env (one uniform of env_rng, in
        # run order), the schedules, the learner (agent_rng, in run order), the
        # episode's bookkeeping. Runs at their episode target wait.
        n_active, n_done = 0, 0
        for i in range(R):
            if target_eps >= 0 and episodes[i] >= target_eps:
                continue
            n_active += 1
            x, b = s[i], a[i]
            if noisy:
                x2, r = s2[i], rew[i]
            else:
                if m.row_empty[b * S + x]:
                    err[0], err[1], err[2] = 1, x, b
                    return taken, n_rows
                x2, r = _sample_successor(m, x, b, random(env_rng))
            t[i] += 1
            te = m.terminal[x2]
            tr = not te and m.max_steps > 0 and t[i] >= m.max_steps
            a[i] = algo_step(
                algo,
                i,
                x,
                b,
                r,
                x2,
                te,
                tr,
                alpha[i] if per_episode else al,
                eps[i] if per_episode else ep,
                gamma,
                agent_rng,
            )
            s[i] = x2
            run_steps[i] += 1
            ep_return[i] += r
            ep_length[i] += 1
            if te or tr:
                rows[n_rows, 0] = i
                rows[n_rows, 1] = episodes[i]
                rows[n_rows, 2] = run_steps[i]
                rows[n_rows, 3] = ep_return[i]
                rows[n_rows, 4] = ep_length[i]
                n_rows += 1
                episodes[i] += 1
                ep_return[i] = 0.0
                ep_length[i] = 0
                idx[n_done] = i
                n_done += 1
        if n_active == 0:
            break
        taken += 1
        if n_done:
            done = idx[:n_done]
            for j in range(n_done):
                i = done[j]
                c = float(episodes[i]) if per_episode else float(steps0 + taken)
                alpha[i] = schedule_value(sched, 0, c)
                eps[i] = schedule_value(sched, 4, c)
            algo_end(algo, done, alpha, eps, gamma, agent_rng)
            # -- resets: start states (the algorithm's from agent_rng, or env_rng's), then first actions
            chosen = algo_start_states(algo, done, agent_rng, starts)
            for j in range(n_done):
                i = done[j]
                t[i] = 0
                s[i] = starts[j] if chosen else _sample_start(m, env_rng)
            algo_start(algo, done, s[done], eps, agent_rng, a)
        if n_rows >= episode_limit:
            break
    return taken, n_rows
