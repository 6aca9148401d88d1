"""Compiled in-place (Gauss-Seidel) Bellman sweeps over a FiniteMDP's arrays.

Gauss-Seidel value iteration (Puterman 1994, Section 6.3.3, Theorem 6.3.4;
Bertsekas & Tsitsiklis 1989, Section 1.2.4; the "in-place" sweeps of Sutton &
Barto 2018, Section 4.1) updates one state at a time and uses each new value at
once, so a value computed near a goal reaches the states behind it within the
same sweep. That loop is sequential over states, which numpy cannot express
without a Python loop; here it is a numba ``@njit(cache=True)`` kernel over
plain arrays.

The solvers (:class:`tdlab.mdp.solvers._GaussSeidelSweeps`) read the model in
*state-major sweep order*, built once per solve by :func:`backup_layout`:
position ``i`` is the ``i``-th state to update, its ``A`` backups are rows
``i*A .. i*A + A - 1`` whose column indices are positions too, and ``V`` is
indexed by position; the positions past ``num_live`` hold the terminal states
(value 0, never written, and dropped from the rows). gamma is folded into the
weights, and with ``solve_self_loops`` each row's self-transition is solved
exactly (Puterman 1994, Section 6.3.3): ``q = (r + gamma sum_{s2 != s} P V(s2))
/ (1 - gamma P(s|s,a))``, the same fixed point V* and still a gamma-contraction,
which on the slippery maze (most moves bump into walls) cuts 295 sweeps to 81.
Rows with at most :data:`PADDED_WIDTH` successors are padded to that width
(:func:`padded_sweep`, 1 to 2 ms a sweep on the 100k-state maze), others stay
CSR (:func:`csr_sweep`). Why a copy rather than reading
:attr:`FiniteMDP.P_stacked` in place: that matrix is action-major (row ``a*S +
s``), so a sweep in distance order jumps between ``A`` distant rows and a
random ``V`` entry per state (20 ms a sweep on the maze).

A sweep returns its sup-norm change and, when asked (``bounded``), a bound on
the Bellman residual of the values it leaves (:func:`residual_bound`), which
the solvers' stopping rule uses. The caller keeps the outer loop (stopping
rule, iteration cap, trace, callback). Kernels do no I/O and hold no state.
:func:`csr_arrays` and :func:`backup_layout` always hand them float64 data
and int64 indices (int32 positions in the layout), whatever dtypes the model's
arrays have, so numba compiles one signature per kernel and a model with
unusual dtypes can never reach numba's type inference.

:func:`sweep_layout`, :func:`gauss_seidel_vi_sweep` and
:func:`gauss_seidel_eval_sweep` are the first, plain form of these sweeps (CSR
over all rows, gamma applied in the kernel, no bound); the solvers no longer
call them, and they are kept as that reference.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp
from numba import njit


def sweep_layout(
    P: Any, R_sa: np.ndarray, order: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The model in state-major sweep order, in the dtypes the kernels are compiled for.

    Args:
        P: the stacked ``(A*S, S)`` transition matrix (row ``a*S + s``), dense or sparse.
        R_sa: expected rewards, shape ``(A, S)`` (the ``(A, S, S)`` reward form is
            already averaged into it by FiniteMDP).
        order: a permutation of the ``S`` states: the sweep order, terminal states last.

    Returns:
        ``(indptr, indices, data, r)``: CSR arrays with row ``i*A + a`` holding
        ``P(. | order[i], a)`` over positions (int64 ``indptr`` of shape
        ``(A*S + 1,)``, int64 ``indices`` and float64 ``data`` of shape ``(nnz,)``),
        and ``r`` of shape ``(A*S,)`` with ``r[i*A + a] = R_sa[a, order[i]]``.
    """
    A, S = R_sa.shape
    csr = P if sp.issparse(P) and P.format == "csr" else sp.csr_matrix(P)
    rows = (np.asarray(order, dtype=np.int64)[:, None] + S * np.arange(A)[None, :]).ravel()
    sub = csr[rows]
    position = np.empty(S, dtype=np.int64)
    position[order] = np.arange(S)
    indptr = np.ascontiguousarray(sub.indptr, dtype=np.int64)
    indices = np.ascontiguousarray(position[sub.indices])
    data = np.ascontiguousarray(sub.data, dtype=np.float64)
    r = np.ascontiguousarray(np.asarray(R_sa, dtype=np.float64)[:, order].T).ravel()
    return indptr, indices, data, r


@njit(cache=True)
def gauss_seidel_vi_sweep(
    indptr: np.ndarray,
    indices: np.ndarray,
    data: np.ndarray,
    r: np.ndarray,
    gamma: float,
    num_live: int,
    num_actions: int,
    V: np.ndarray,
) -> float:
    """One in-place sweep ``V(s) <- max_a r(s, a) + gamma sum_s2 P(s2|s,a) V(s2)``.

    Args:
        indptr: CSR row pointers in sweep layout, shape ``(A*S + 1,)``.
        indices: CSR column positions, shape ``(nnz,)``.
        data: CSR probabilities, shape ``(nnz,)``.
        r: expected rewards, shape ``(A*S,)`` (row ``i*A + a``).
        gamma: discount factor.
        num_live: positions ``0 .. num_live - 1`` are updated, in that order.
        num_actions: A.
        V: values by position, shape ``(S,)``, updated in place.

    Returns:
        ``max |V_new - V_old|`` over the positions updated.
    """
    delta = 0.0
    for s in range(num_live):
        best = -np.inf
        for a in range(num_actions):
            row = s * num_actions + a
            acc = 0.0
            for k in range(indptr[row], indptr[row + 1]):
                acc += data[k] * V[indices[k]]
            q = r[row] + gamma * acc
            if q > best:
                best = q
        change = abs(best - V[s])
        if change > delta:
            delta = change
        V[s] = best
    return delta


@njit(cache=True)
def gauss_seidel_eval_sweep(
    indptr: np.ndarray,
    indices: np.ndarray,
    data: np.ndarray,
    r: np.ndarray,
    gamma: float,
    num_live: int,
    pi: np.ndarray,
    V: np.ndarray,
) -> float:
    """One in-place sweep ``V(s) <- sum_a pi(a|s) [r(s, a) + gamma sum_s2 P(s2|s,a) V(s2)]``.

    Args:
        indptr: CSR row pointers in sweep layout, shape ``(A*S + 1,)``.
        indices: CSR column positions, shape ``(nnz,)``.
        data: CSR probabilities, shape ``(nnz,)``.
        r: expected rewards, shape ``(A*S,)`` (row ``i*A + a``).
        gamma: discount factor.
        num_live: positions ``0 .. num_live - 1`` are updated, in that order.
        pi: action probabilities by position, shape ``(S, A)`` (deterministic = one-hot).
        V: values by position, shape ``(S,)``, updated in place.

    Returns:
        ``max |V_new - V_old|`` over the positions updated.
    """
    delta = 0.0
    num_actions = pi.shape[1]
    for s in range(num_live):
        v = 0.0
        for a in range(num_actions):
            p = pi[s, a]
            if p == 0.0:  # a deterministic policy reads one row per state
                continue
            row = s * num_actions + a
            acc = 0.0
            for k in range(indptr[row], indptr[row + 1]):
                acc += data[k] * V[indices[k]]
            v += p * (r[row] + gamma * acc)
        change = abs(v - V[s])
        if change > delta:
            delta = change
        V[s] = v
    return delta


# ---------------------------------------------------------------------- backup layout
#: Rows with at most this many stored successors (after the terminal states and
#: the solved self-loops are dropped) use the padded layout: a fixed-width,
#: unrolled inner loop with no row pointers. On the 100k-state slippery maze
#: (at most 3 successors a row) a padded sweep took 1.9 ms against 5.0 ms for
#: the same rows in CSR form: the CSR loop's trip count changes from row to row
#: and its branch mispredicts.
PADDED_WIDTH = 4


@njit(cache=True, inline="always")  # a plain call cost 3x in _layout_counts
def _self_probability(
    P_indptr: np.ndarray, P_indices: np.ndarray, P_data: np.ndarray, src: int, state: int
) -> float:
    """``P(state | state, a)`` for the stacked row ``src = a*S + state``."""
    p = 0.0
    for k in range(P_indptr[src], P_indptr[src + 1]):
        if P_indices[k] == state:
            p += P_data[k]
    return p


@njit(cache=True)
def _layout_counts(
    P_indptr: np.ndarray,
    P_indices: np.ndarray,
    P_data: np.ndarray,
    position: np.ndarray,
    num_states: int,
    num_live: int,
    num_actions: int,
    gamma: float,
    solve_self_loops: bool,
) -> np.ndarray:
    """Kept entries per output row ``i*A + a`` (live positions only).

    States are visited in index order, so the ``A`` source rows ``a*S + s`` are
    read as ``A`` sequential streams, and the ``A`` output rows of a state,
    which lie side by side, are written together.
    """
    counts = np.zeros(num_live * num_actions, dtype=np.int64)
    for state in range(num_states):
        i = position[state]
        if i >= num_live:
            continue
        for a in range(num_actions):
            src = a * num_states + state
            p = _self_probability(P_indptr, P_indices, P_data, src, state)
            solve = solve_self_loops and gamma * p < 1.0
            c = 0
            for k in range(P_indptr[src], P_indptr[src + 1]):
                pos = position[P_indices[k]]
                if P_data[k] != 0.0 and pos < num_live and not (solve and pos == i):
                    c += 1
            counts[i * num_actions + a] = c
    return counts


@njit(cache=True)
def _layout_fill(
    P_indptr: np.ndarray,
    P_indices: np.ndarray,
    P_data: np.ndarray,
    R_sa: np.ndarray,
    position: np.ndarray,
    num_live: int,
    gamma: float,
    solve_self_loops: bool,
    starts: np.ndarray,
    width: int,
    cols: np.ndarray,
    weights: np.ndarray,
    r: np.ndarray,
    upper_rows: np.ndarray,
    upper_any: np.ndarray,
) -> None:
    """Write the kept entries (``width > 0``: padded rows of that width; 0: CSR at ``starts``).

    The same visiting order as :func:`_layout_counts` (the order of the sweep
    instead made every source row a cache miss: 88 ms on the maze against 25).
    """
    num_actions, num_states = R_sa.shape
    for state in range(num_states):
        i = position[state]
        if i >= num_live:
            continue
        u_max = 0.0
        for a in range(num_actions):
            src = a * num_states + state
            out = i * num_actions + a
            p = _self_probability(P_indptr, P_indices, P_data, src, state)
            solve = solve_self_loops and gamma * p < 1.0
            scale = 1.0 / (1.0 - gamma * p) if solve else 1.0
            r[out] = R_sa[a, state] * scale
            k_out = out * width if width > 0 else starts[out]
            if width > 0:
                for j in range(width):  # padding: weight 0 on the row's own state
                    cols[k_out + j] = i
                    weights[k_out + j] = 0.0
            u = 0.0
            for k in range(P_indptr[src], P_indptr[src + 1]):
                pos = position[P_indices[k]]
                if P_data[k] == 0.0 or pos >= num_live or (solve and pos == i):
                    continue
                cols[k_out] = pos
                weights[k_out] = gamma * P_data[k] * scale
                k_out += 1
                if pos >= i:
                    u += gamma * P_data[k]
            upper_rows[out] = u
            u_max = max(u_max, u * scale)
        upper_any[i] = u_max


@njit(cache=True)
def distance_order_kernel(
    P_indptr: np.ndarray,
    P_indices: np.ndarray,
    P_data: np.ndarray,
    terminal: np.ndarray,
    num_actions: int,
) -> np.ndarray:
    """States by breadth-first distance to the nearest terminal state, ties and unreachable ones by index.

    The predecessor lists (``s`` precedes ``s2`` when some action of a
    non-terminal ``s`` reaches ``s2`` with positive probability) are built by
    a counting sort over the stacked rows, then one breadth-first search from
    all terminal states at once, then a stable counting sort by distance.
    """
    S = terminal.size
    head = np.zeros(S + 1, dtype=np.int64)
    for src in range(num_actions * S):
        state = src % S
        if terminal[state]:
            continue
        for k in range(P_indptr[src], P_indptr[src + 1]):
            if P_data[k] != 0.0:
                head[P_indices[k] + 1] += 1
    for v in range(S):
        head[v + 1] += head[v]
    fill = head[:-1].copy()
    pred = np.empty(head[S], dtype=np.int64)
    for src in range(num_actions * S):
        state = src % S
        if terminal[state]:
            continue
        for k in range(P_indptr[src], P_indptr[src + 1]):
            if P_data[k] != 0.0:
                v = P_indices[k]
                pred[fill[v]] = state
                fill[v] += 1
    far = S + 1  # the distance of states that cannot reach a terminal state
    dist = np.full(S, far, dtype=np.int64)
    queue = np.empty(S, dtype=np.int64)
    tail = 0
    for v in range(S):
        if terminal[v]:
            dist[v] = 0
            queue[tail] = v
            tail += 1
    front = 0
    while front < tail:
        v = queue[front]
        front += 1
        for k in range(head[v], head[v + 1]):
            u = pred[k]
            if dist[u] == far:
                dist[u] = dist[v] + 1
                queue[tail] = u
                tail += 1
    count = np.zeros(far + 2, dtype=np.int64)
    for v in range(S):
        count[dist[v] + 1] += 1
    for d in range(far + 1):
        count[d + 1] += count[d]
    order = np.empty(S, dtype=np.int64)
    for v in range(S):
        order[count[dist[v]]] = v
        count[dist[v]] += 1
    return order


def csr_arrays(P: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(indptr, indices, data)`` of ``P`` as CSR in int64 / int64 / float64 (dense P is converted)."""
    csr = P if sp.issparse(P) and P.format == "csr" else sp.csr_matrix(P)
    return (
        np.asarray(csr.indptr, dtype=np.int64),
        np.asarray(csr.indices, dtype=np.int64),
        np.asarray(csr.data, dtype=np.float64),
    )


def backup_layout(
    P: Any,
    R_sa: np.ndarray,
    order: np.ndarray,
    num_live: int,
    gamma: float,
    solve_self_loops: bool,
) -> dict[str, Any]:
    """The Bellman backups of the live states in sweep order, ready for :func:`padded_sweep` / :func:`csr_sweep`.

    Row ``i*A + a`` (``i < num_live``) is the backup of action ``a`` in the state
    at position ``i`` as ``q = r[row] + sum_k weights[k] * V[cols[k]]``, with
    gamma folded into ``weights``. Transitions into terminal states are dropped
    (their value is 0). With ``solve_self_loops`` the self-transition is solved
    exactly (Puterman 1994, Section 6.3.3): ``q = (r + gamma sum_{s2 != s} P V(s2))
    / (1 - gamma P(s|s,a))``, so the row stores ``r / (1 - gamma p)`` and
    ``gamma P / (1 - gamma p)`` without its diagonal; a row where ``gamma p = 1``
    (gamma 1 and a certain self-loop) keeps the plain backup.

    ``upper_rows[i*A + a]`` is ``sum gamma P(s2|s,a)`` over the stored
    successors at positions ``>= i``: the weight with which the values that a
    sweep reads before they are updated enter that backup; ``upper_any[i]`` is
    the largest such sum over the actions with the row's scaling (``1 / (1 -
    gamma p)``) applied. The sweeps turn them into a bound on the Bellman
    residual (:func:`residual_bound`).

    Args:
        P: the stacked ``(A*S, S)`` transition matrix (row ``a*S + s``), dense or sparse.
        R_sa: expected rewards, shape ``(A, S)``.
        order: the sweep order, a permutation of the ``S`` states with the
            ``S - num_live`` terminal states last.
        num_live: how many positions the sweeps update.
        gamma: discount factor.
        solve_self_loops: solve each row's self-transition exactly.

    Returns:
        A dict with ``width`` (``PADDED_WIDTH``, or 0 for CSR), ``indptr``
        (int64, ``(A*num_live + 1,)``; empty when padded), ``cols`` (int32
        positions), ``weights``, ``r`` and ``upper_rows`` (float64, ``(A*num_live,)``
        for the last two) and ``upper_any`` (float64, ``(num_live,)``).
    """
    A, S = R_sa.shape
    P_indptr, P_indices, P_data = csr_arrays(P)
    order = np.asarray(order, dtype=np.int64)
    position = np.empty(S, dtype=np.int64)
    position[order] = np.arange(S)
    R = np.ascontiguousarray(R_sa, dtype=np.float64)
    g, n, solve = float(gamma), int(num_live), bool(solve_self_loops)
    counts = _layout_counts(P_indptr, P_indices, P_data, position, S, n, A, g, solve)
    width = PADDED_WIDTH if counts.size == 0 or counts.max() <= PADDED_WIDTH else 0
    indptr = np.zeros(A * n + 1 if width == 0 else 0, dtype=np.int64)
    if width == 0:
        np.cumsum(counts, out=indptr[1:])
    size = A * n * width if width else int(indptr[-1])
    cols = np.empty(size, dtype=np.int32)
    weights = np.empty(size, dtype=np.float64)
    r = np.empty(A * n, dtype=np.float64)
    upper_rows = np.empty(A * n, dtype=np.float64)
    upper_any = np.empty(n, dtype=np.float64)
    _layout_fill(
        P_indptr, P_indices, P_data, R, position, n, g, solve, indptr,
        width, cols, weights, r, upper_rows, upper_any,
    )  # fmt: skip
    return {
        "width": width,
        "indptr": indptr,
        "cols": cols,
        "weights": weights,
        "r": r,
        "upper_rows": upper_rows,
        "upper_any": upper_any,
        "num_actions": A,
    }


@njit(cache=True)
def residual_bound(
    upper_rows: np.ndarray,
    upper_any: np.ndarray,
    num_actions: int,
    change: np.ndarray,
    gap: np.ndarray,
    arg: np.ndarray,
) -> float:
    """A bound on the Bellman residual ``||B V - V||`` of the values a sweep left.

    When the sweep updated position ``i`` it read the new values of positions
    ``< i`` and the old ones of positions ``>= i`` (its own old value too,
    unless its self-loop was solved). With ``m = max_{j >= i} change[j]``, the
    backup of action ``a`` on the values after the sweep exceeds what the sweep
    computed by at most ``upper_rows[i*A + a] * m``. The greedy action's backup
    was ``V(i)``, so it moves by at most ``upper_rows[i*A + arg[i]] * m`` either
    way; every other action was at least ``gap[i]`` (best minus second best)
    below, so it can overtake by at most ``upper_any[i] * m - gap[i]``. Hence
    ``|B V(i) - V(i)| <= max(upper_rows[i*A + arg[i]] * m, upper_any[i] * m - gap[i])``.
    A solved self-loop does not change this: with ``x = V(i)`` the new value,
    action ``a``'s plain backup at ``x`` is ``x - (1 - gamma p) (x - q_a)``
    (``q_a`` its solved value), at most ``x`` and equal for the greedy action,
    and ``upper_any`` is scaled by ``1 / (1 - gamma p)`` to match ``gap``.
    One backward pass with a running maximum; the largest bound is returned.
    """
    running = 0.0
    bound = 0.0
    for i in range(upper_any.size - 1, -1, -1):
        if change[i] > running:
            running = change[i]
        b = upper_rows[i * num_actions + arg[i]] * running
        other = upper_any[i] * running - gap[i]
        if other > b:
            b = other
        if b > bound:
            bound = b
    return bound


@njit(cache=True)
def padded_sweep(
    cols: np.ndarray,
    weights: np.ndarray,
    r: np.ndarray,
    num_actions: int,
    upper_rows: np.ndarray,
    upper_any: np.ndarray,
    V: np.ndarray,
    change: np.ndarray,
    gap: np.ndarray,
    arg: np.ndarray,
    bounded: bool,
) -> tuple[float, float]:
    """One in-place sweep ``V(i) <- max_a r[i*A + a] + sum_j weights V[cols]`` over rows of width 4.

    Args:
        cols, weights: shape ``(A * num_live * 4,)``, from :func:`backup_layout`.
        r, upper_rows: shape ``(A * num_live,)``.
        num_actions: A (A = 1 evaluates a policy whose rows were laid out).
        upper_any: shape ``(num_live,)``; its size is the number of positions swept.
        V: values by position, shape ``(S,)``, updated in place.
        change, gap, arg: scratch of shape ``(num_live,)`` (float64, float64,
            int64): ``|V_new - V_old|``, best minus second-best backup, and the
            greedy action, per position (written only when ``bounded``).
        bounded: also bound the residual. Tracking the two best actions costs
            a sweep about 1.5 ms on the maze (3.4 ms against 1.9 ms), so the
            solvers ask for it only when the bound may stop them.

    Returns:
        ``(max change, bound on ||B V - V||)``; the bound is ``inf`` unless
        ``bounded`` (see :func:`residual_bound`).
    """
    delta = 0.0
    for i in range(upper_any.size):
        best = -np.inf
        second = -np.inf
        best_a = 0
        for a in range(num_actions):
            row = i * num_actions + a
            o = 4 * row
            q = r[row] + (
                (weights[o] * V[cols[o]] + weights[o + 1] * V[cols[o + 1]])
                + (weights[o + 2] * V[cols[o + 2]] + weights[o + 3] * V[cols[o + 3]])
            )
            if bounded:  # branch-free: the comparisons are coin flips
                second = max(second, min(best, q))
                best_a = a if q > best else best_a
            best = max(best, q)
        c = abs(best - V[i])
        if bounded:
            change[i] = c
            gap[i] = best - second
            arg[i] = best_a
        delta = max(delta, c)
        V[i] = best
    if not bounded:
        return delta, np.inf
    return delta, residual_bound(upper_rows, upper_any, num_actions, change, gap, arg)


@njit(cache=True)
def csr_sweep(
    indptr: np.ndarray,
    cols: np.ndarray,
    weights: np.ndarray,
    r: np.ndarray,
    num_actions: int,
    upper_rows: np.ndarray,
    upper_any: np.ndarray,
    V: np.ndarray,
    change: np.ndarray,
    gap: np.ndarray,
    arg: np.ndarray,
    bounded: bool,
) -> tuple[float, float]:
    """:func:`padded_sweep` for rows of any length (CSR, int64 ``indptr`` of shape ``(A*num_live + 1,)``)."""
    delta = 0.0
    for i in range(upper_any.size):
        best = -np.inf
        second = -np.inf
        best_a = 0
        for a in range(num_actions):
            row = i * num_actions + a
            q = r[row]
            for k in range(indptr[row], indptr[row + 1]):
                q += weights[k] * V[cols[k]]
            if bounded:
                second = max(second, min(best, q))
                best_a = a if q > best else best_a
            best = max(best, q)
        c = abs(best - V[i])
        if bounded:
            change[i] = c
            gap[i] = best - second
            arg[i] = best_a
        delta = max(delta, c)
        V[i] = best
    if not bounded:
        return delta, np.inf
    return delta, residual_bound(upper_rows, upper_any, num_actions, change, gap, arg)
