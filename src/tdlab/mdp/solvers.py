"""Exact dynamic programming on a :class:`~tdlab.mdp.FiniteMDP`.

Every solver is vectorized over states: a Bellman backup of all ``(s, a)`` pairs
is one (sparse) matrix-vector product ``P_stacked @ V`` of shape ``(A*S,)``; no
Python loop ever runs over states. The Gauss-Seidel sweeps, which are sequential
over states by definition, run as compiled kernels (:mod:`tdlab.mdp.kernels`).

Solvers and their stopping rules (``tol`` is the accuracy asked for):

* :func:`value_iteration` (Bellman 1957): Jacobi sweeps ``V <- max_a Q(V)``,
  stopped when ``||V_{k+1} - V_k|| < tol (1 - gamma) / (2 gamma)``. Then the
  greedy policy is ``tol``-optimal and ``||V_{k+1} - V*|| < tol / 2``
  (Puterman 1994, Thm 6.3.1). ``variant="gauss-seidel"`` updates one state at
  a time in place, in order of distance to a terminal state, so values flow
  from the goal outward within one sweep (Puterman Section 6.3.3, Thm 6.3.4).
  For in-place sweeps in any order, if ``w`` is what the update of ``s`` read
  (new values of the states before ``s``, old ones after), ``|v_{k+1} - w| <=
  |v_{k+1} - v_k|`` entrywise, so the Bellman residual obeys ``||B v_{k+1} -
  v_{k+1}|| <= gamma ||v_{k+1} - v_k||``, the inequality the Jacobi proof
  uses. The sweeps bound that residual more tightly, state by state, by the
  weight of the stale values each update read (:func:`tdlab.mdp.kernels.residual_bound`),
  and stop once the bound ``eps`` gives ``eps / (1 - gamma) < tol / 2``:
  Puterman Thm 6.3.1's residual bounds ``||v - V*|| <= eps / (1 - gamma)``
  and a greedy-policy loss ``<= 2 eps / (1 - gamma)`` hold for any ``v``, and
  ``eps <= gamma delta``, so this never stops later than the Jacobi rule.
  ``solve_self_loops=True`` also solves each state's self-transition exactly
  in the sweep (Puterman Section 6.3.3), with the same fixed point and bounds.
* :func:`policy_iteration` (Howard 1960): exact evaluation by a sparse linear
  solve, greedy improvement that keeps the incumbent action on ties, stops when
  the policy is stable (exactly optimal).
* :func:`modified_policy_iteration` (Puterman & Shin 1978): greedy step plus
  ``m`` partial evaluation sweeps; the value-iteration stopping rule.
* :func:`backward_induction`: the finite-horizon optimum for ``H`` steps to go,
  with a time-dependent policy. A Gymnasium ``TimeLimit`` makes a problem
  finite-horizon, and its optimum can differ from the discounted one.
* :func:`evaluate_policy`: ``V^pi`` of a deterministic ``(S,)`` or stochastic
  ``(S, A)`` policy, exactly, by Jacobi sweeps or by in-place Gauss-Seidel
  sweeps (over the rows of ``P_pi``, with the same residual bound).

With ``gamma = 1`` there is no contraction, so the bound is not available
(``bound`` is None); the MDP must let every state reach a terminal state, and
policy iteration starts from a proper policy (one that reaches a terminal
state from everywhere) so that every evaluation is finite.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from tdlab.errors import ConfigError, MDPError, UnknownNameError, suggest
from tdlab.mdp.finite import FiniteMDP, hops_to

#: Relative tolerance under which two action values count as tied.
TIE_RTOL = 1e-9


@dataclass
class SolveResult:
    """What a DP solver returns.

    Attributes:
        V: state values, shape ``(S,)``.
        Q: action values, shape ``(S, A)``.
        policy: greedy action per state, shape ``(S,)`` (ties -> lowest index).
        iterations: sweeps (value iteration) or improvement steps (policy iteration).
        converged: whether the stopping rule was met before ``max_iter``.
        residual: sup-norm of the last change of V (the Bellman residual).
        seconds: wall time of the solve.
        method: the solver's kebab-case name.
        gamma: the discount factor used.
        bound: guaranteed ``||V^policy - V*||_inf`` when known (None otherwise).
        trace: per-sweep records when asked for with ``trace=True``.
    """

    V: np.ndarray
    Q: np.ndarray
    policy: np.ndarray
    iterations: int
    converged: bool
    residual: float
    seconds: float
    method: str
    gamma: float
    bound: float | None = None
    trace: list[dict[str, Any]] | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (lists instead of arrays)."""
        return {
            "method": self.method,
            "gamma": self.gamma,
            "iterations": int(self.iterations),
            "converged": bool(self.converged),
            "residual": float(self.residual),
            "bound": None if self.bound is None else float(self.bound),
            "seconds": float(self.seconds),
            **({"horizon": int(self.horizon)} if hasattr(self, "horizon") else {}),
            "V": self.V.tolist(),
            "policy": self.policy.astype(int).tolist(),
            "Q": self.Q.tolist(),
            **{
                k: v
                for k, v in self.extra.items()
                if isinstance(v, (int, float, str, bool, type(None)))
            },
        }


@dataclass
class FiniteHorizonResult(SolveResult):
    """Backward induction's result: ``V``, ``Q`` and ``policy`` are those at time 0.

    Attributes:
        horizon: the number of steps ``H``.
        V_t: values with ``H - t`` steps to go, shape ``(H + 1, S)`` (``V_t[H] = 0``).
        policy_t: the optimal action at time ``t``, shape ``(H, S)``.
    """

    horizon: int = 0
    V_t: np.ndarray = field(default_factory=lambda: np.zeros((1, 0)))
    policy_t: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), dtype=np.int64))


# ---------------------------------------------------------------------- helpers
def _backup(mdp: FiniteMDP, V: np.ndarray) -> np.ndarray:
    """``Q(s, a) = r(s, a) + gamma * sum_s2 P(s2|s,a) V(s2)`` as an ``(A, S)`` array.

    Terminal states get Q = 0 (absorbing, zero value).
    """
    A, S = mdp.num_actions, mdp.num_states
    Q = mdp.P_stacked @ V
    Q = np.asarray(Q).reshape(A, S)
    Q *= mdp.gamma
    Q += mdp.R_sa
    Q[:, mdp.terminal] = 0.0
    return Q


def q_from_v(mdp: FiniteMDP, V: np.ndarray) -> np.ndarray:
    """Action values of the one-step lookahead on ``V``, shape ``(S, A)``.

    >>> from tdlab.mdp.examples import two_state_mdp
    >>> q_from_v(two_state_mdp(), np.zeros(2))
    array([[0., 1.],
           [2., 0.]])
    """
    V = _check_values(mdp, V)
    return _backup(mdp, V).T.copy()


def greedy_policy(
    mdp: FiniteMDP | None = None, V: np.ndarray | None = None, Q: np.ndarray | None = None
) -> np.ndarray:
    """Greedy policy from ``Q`` (shape ``(S, A)``) or from ``V`` via the model.

    Ties (action values within a relative ``1e-9``) go to the lowest action
    index, so the answer is deterministic and the same across solvers.
    """
    if Q is None:
        if mdp is None or V is None:
            raise ConfigError("greedy_policy needs Q, or both mdp and V.")
        Q = q_from_v(mdp, V)
    Q = np.asarray(Q, dtype=float)
    if Q.ndim != 2:
        raise ConfigError(f"Q must have shape (S, A), got {Q.shape}.")
    return _greedy_rows(Q)


def _greedy_rows(Q: np.ndarray) -> np.ndarray:
    best = Q.max(axis=1, keepdims=True)
    tied = Q >= best - TIE_RTOL * np.maximum(1.0, np.abs(best))
    return np.argmax(tied, axis=1).astype(np.int64)


def _check_values(mdp: FiniteMDP, V: np.ndarray) -> np.ndarray:
    V = np.asarray(V, dtype=float)
    if V.shape != (mdp.num_states,):
        raise MDPError(f"V must have shape ({mdp.num_states},), got {V.shape}.")
    return V


def _check_tol(tol: float, max_iter: int) -> None:
    if not (np.isfinite(tol) and tol > 0):
        raise ConfigError(f"tol must be a positive number, got {tol!r}.")
    if int(max_iter) < 1:
        raise ConfigError(f"max_iter must be a positive integer, got {max_iter!r}.")


def _vi_threshold(gamma: float, tol: float) -> float:
    """Residual below which the greedy policy is tol-optimal (Puterman 6.3.1)."""
    if gamma == 0.0:
        return np.inf
    if gamma == 1.0:
        return tol
    return tol * (1.0 - gamma) / (2.0 * gamma)


def _policy_bound(gamma: float, residual: float) -> float | None:
    """``||V^pi - V*|| <= 2 gamma delta / (1 - gamma)`` for the greedy policy."""
    if gamma == 1.0:
        return None
    return 2.0 * gamma * residual / (1.0 - gamma)


def _finish(
    mdp: FiniteMDP,
    V: np.ndarray,
    method: str,
    iterations: int,
    converged: bool,
    residual: float,
    t0: float,
    bound: float | None,
    trace: list[dict[str, Any]] | None,
    **extra: Any,
) -> SolveResult:
    Q = _backup(mdp, V).T.copy()
    return SolveResult(
        V=V,
        Q=Q,
        policy=_greedy_rows(Q),
        iterations=iterations,
        converged=converged,
        residual=float(residual),
        seconds=time.perf_counter() - t0,
        method=method,
        gamma=mdp.gamma,
        bound=bound,
        trace=trace,
        extra=extra,
    )


def _lower_start(mdp: FiniteMDP) -> np.ndarray:
    """``min(0, min r) / (1 - gamma)`` on live states (a lower bound on V*), 0 on terminals.

    Zeros where gamma = 1 (no such bound).
    """
    S, g = mdp.num_states, mdp.gamma
    live = ~mdp.terminal
    if g < 1.0 and mdp.R_sa.size:
        V = np.full(S, float(mdp.R_sa[:, live].min(initial=0.0)) / (1.0 - g))
    else:
        V = np.zeros(S)
    V[mdp.terminal] = 0.0
    return V


def distance_order(mdp: FiniteMDP) -> np.ndarray:
    """States sorted by breadth-first distance to the nearest terminal state.

    States at equal distance, and those that cannot reach a terminal state
    (last), come in index order. Used to order Gauss-Seidel sweeps so values
    flow outward from the goals. A compiled breadth-first search
    (:func:`tdlab.mdp.kernels.distance_order_kernel`): 12 ms on the 100k-state
    maze, against 120 ms through scipy's graph search and a lexsort.
    """
    S = mdp.num_states
    if not mdp.terminal.any():
        return np.arange(S)
    from tdlab.mdp import kernels

    indptr, indices, data = kernels.csr_arrays(mdp.P_stacked)
    terminal = np.ascontiguousarray(mdp.terminal, dtype=np.bool_)
    return kernels.distance_order_kernel(indptr, indices, data, terminal, mdp.num_actions)


# ---------------------------------------------------------------------- evaluation
def evaluate_policy(
    mdp: FiniteMDP,
    policy: np.ndarray,
    method: str = "exact",
    tol: float = 1e-10,
    max_iter: int = 100_000,
    V0: np.ndarray | None = None,
    solve_self_loops: bool = False,
) -> SolveResult:
    """``V^pi`` of a deterministic ``(S,)`` or stochastic ``(S, A)`` policy.

    Args:
        mdp: the model.
        policy: action indices of shape ``(S,)`` or probabilities of shape ``(S, A)``.
        method: ``"exact"`` (a sparse linear solve of ``(I - gamma P_pi) V = r_pi``),
            ``"iterative"`` (Jacobi sweeps until ``||V - V^pi|| < tol``) or
            ``"gauss-seidel"`` (compiled in-place sweeps of ``P_pi``'s rows in
            distance-to-terminal order, stopped once their bound on the residual
            ``||T_pi V - V|| <= eps`` gives ``eps / (1 - gamma) < tol``; see
            :func:`value_iteration`).
        tol: accuracy of the iterative method.
        max_iter: most sweeps of the iterative method.
        V0: starting values of the iterative method. By default zeros, and for
            Gauss-Seidel sweeps (gamma < 1) the lower bound ``min(0, min r_pi) /
            (1 - gamma)`` of V^pi: on the 100k-state maze the optimal policy's
            values take 295 in-place sweeps from there against 1513 from zeros
            (81 against 363 with the self-loops solved; Jacobi sweeps take 1513).
        solve_self_loops: Gauss-Seidel only: solve each state's self-transition
            under ``pi`` exactly, ``V(s) <- (r_pi(s) + gamma sum_{s2 != s}
            P_pi(s2|s) V(s2)) / (1 - gamma P_pi(s|s))`` (Puterman 1994, Section 6.3.3).

    Returns:
        A :class:`SolveResult`; ``policy`` there is the greedy policy of ``V^pi``.

    Raises:
        MDPError: for a malformed policy, or with gamma = 1 a policy under which
            some state never reaches a terminal state (its value would diverge).

    >>> from tdlab.mdp.examples import two_state_mdp
    >>> res = evaluate_policy(two_state_mdp(), np.array([1, 1]))  # always Switch
    >>> np.round(res.V, 6)  # V(0) = 1 / (1 - 0.81), V(1) = 0.9 V(0)
    array([5.263158, 4.736842])
    """
    if solve_self_loops and method != "gauss-seidel":
        raise ConfigError(
            f"solve_self_loops=True needs method='gauss-seidel' (got method={method!r})."
        )
    t0 = time.perf_counter()
    pi = mdp.as_stochastic(policy)
    if mdp.gamma == 1.0:
        mdp.check_terminates(pi)
    if method == "exact":
        V = _exact_values(mdp, pi)
        return _finish(mdp, V, "exact-evaluation", 1, True, 0.0, t0, 0.0, None)
    if method not in ("iterative", "gauss-seidel"):
        raise UnknownNameError(
            f"unknown evaluation method {method!r}; use 'exact', 'iterative' or 'gauss-seidel'."
        )
    _check_tol(tol, max_iter)
    g = mdp.gamma
    # ||V_k - V^pi|| <= gamma delta / (1 - gamma): stop when that is below tol. The
    # Gauss-Seidel sweeps bound ||T_pi v - v|| <= eps <= gamma delta directly and stop
    # once eps / (1 - gamma) < tol.
    thr = tol if g == 1.0 else (np.inf if g == 0 else tol * (1 - g) / g)
    if V0 is not None:
        V = _check_values(mdp, V0).copy()
    elif method == "gauss-seidel" and 0.0 < g < 1.0:
        # From below, as in value_iteration: min(0, min r_pi) / (1 - gamma) <= V^pi.
        live = ~mdp.terminal
        r_pi = np.einsum("sa,as->s", pi, mdp.R_sa)
        V = np.full(mdp.num_states, min(0.0, float(r_pi[live].min(initial=0.0))) / (1.0 - g))
    else:
        V = np.zeros(mdp.num_states)
    V[mdp.terminal] = 0.0
    by_residual = method == "gauss-seidel" and g < 1.0
    gs = (
        _GaussSeidelSweeps(mdp, V, pi, solve_self_loops, tol * (1.0 - g) if by_residual else None)
        if method == "gauss-seidel"
        else None
    )
    sweeps = gs if gs is not None else _JacobiSweeps(mdp, V, pi)
    delta = np.inf
    k = 0
    converged = False
    for k in range(1, int(max_iter) + 1):  # noqa: B007 (k is reported after the loop)
        delta = sweeps.sweep()
        if by_residual and gs is not None:
            converged = gs.residual < tol * (1.0 - g)
        else:
            converged = delta < thr
        if converged:
            break
    V = sweeps.values()
    if by_residual and gs is not None:
        bound: float | None = gs.residual / (1.0 - g)
    else:
        bound = None if g == 1.0 else g * delta / (1 - g)
    name = "iterative-evaluation" if method == "iterative" else "gauss-seidel-evaluation"
    return _finish(mdp, V, name, k, converged, delta, t0, bound, None)


def _policy_rows(mdp: FiniteMDP, pi: np.ndarray) -> tuple[Any, np.ndarray]:
    """``(P_pi, r_pi)``; a deterministic policy just selects rows of the stacked P."""
    S = mdp.num_states
    ar = np.arange(S)
    actions = pi.argmax(axis=1)
    if np.all(pi[ar, actions] == 1.0):
        P_pi = mdp.P_stacked[actions * S + ar]
        return P_pi, mdp.R_sa[actions, ar]
    return mdp.policy_matrix(pi), np.einsum("sa,as->s", pi, mdp.R_sa)


def _exact_values(
    mdp: FiniteMDP, pi: np.ndarray, x0: np.ndarray | None = None, krylov: list[bool] | None = None
) -> np.ndarray:
    """Solve ``(I - gamma P_pi) V = r_pi`` on the non-terminal states.

    Sparse models first try BiCGSTAB (warm-started from ``x0``), which needs a
    handful of matrix-vector products when P mixes fast (random MDPs, where an
    LU factorization fills in badly), and fall back to a sparse LU (SuperLU)
    when it does not reach a residual of 1e-11 quickly (long corridors, mazes).
    """
    S = mdp.num_states
    live = ~mdp.terminal
    V = np.zeros(S)
    if not live.any():
        return V
    P_pi, r_pi = _policy_rows(mdp, pi)
    g = mdp.gamma
    if sp.issparse(P_pi):
        P_pi = sp.csr_matrix(P_pi)
        if mdp.terminal.any():
            idx = np.flatnonzero(live)
            P_pi = P_pi[idx][:, idx]
        M = (sp.identity(P_pi.shape[0], format="csr") - g * P_pi).tocsr()
        b = r_pi[live]
        use = krylov is None or krylov[0]
        x = _krylov(M, b, None if x0 is None else x0[live]) if use else None
        if x is None and krylov is not None:
            krylov[0] = False
        if x is None:
            with np.errstate(all="ignore"):
                x = spla.spsolve(M.tocsc(), b)
    else:
        M = np.eye(int(live.sum())) - g * np.asarray(P_pi)[np.ix_(live, live)]
        try:
            x = np.linalg.solve(M, r_pi[live])
        except np.linalg.LinAlgError:
            x = np.full(int(live.sum()), np.nan)
    if not np.all(np.isfinite(x)):
        raise MDPError(
            "policy evaluation is singular: under this policy some states never reach a "
            "terminal state with gamma = 1; use gamma < 1 or a proper policy."
        )
    V[live] = x
    return V


def _krylov(M: sp.csr_matrix, b: np.ndarray, x0: np.ndarray | None) -> np.ndarray | None:
    """BiCGSTAB to a tight residual, or None if it does not get there in 200 steps."""
    scale = max(1.0, float(np.max(np.abs(b))) if b.size else 1.0)
    with np.errstate(all="ignore"):
        x, info = spla.bicgstab(M, b, x0=x0, rtol=1e-14, atol=1e-12 * scale, maxiter=200)
    if info != 0 or not np.all(np.isfinite(x)):
        return None
    if float(np.max(np.abs(M @ x - b))) > 1e-11 * scale:
        return None
    return x


def start_value(mdp: FiniteMDP, policy: np.ndarray) -> float:
    """Expected return of ``policy`` from the start distribution, exactly.

    Only the states the policy can reach from the start matter, so a policy
    that is improper somewhere unreachable still gets its true value. With
    gamma = 1, a policy that can loop for ever from the start is worth -inf
    when it collects negative rewards (the usual cost-per-step problems) and
    raises otherwise.
    """
    pi = mdp.as_stochastic(policy)
    P_pi, r_pi = _policy_rows(mdp, pi)
    G = sp.csr_matrix(P_pi)
    G = sp.diags((~mdp.terminal).astype(float)) @ G
    S = mdp.num_states
    # States the policy can reach from the start: paths to a start state in G^T.
    reach = np.isfinite(hops_to(sp.csr_matrix(G.T), mdp.start > 0))
    sub_terminal = mdp.terminal[reach]
    idx = np.flatnonzero(reach)
    if mdp.gamma == 1.0:
        # Can every reachable state reach a terminal state under the policy?
        stuck = ~np.isfinite(hops_to(G[idx][:, idx], sub_terminal))
        if stuck.any():
            if np.all(r_pi[idx][stuck] <= 0) and np.any(r_pi[idx][stuck] < 0):
                return -np.inf
            raise MDPError(
                "at gamma = 1 this policy can loop for ever from the start without a cost per step; its value is undefined."
            )
    live = idx[~sub_terminal]
    V = np.zeros(S)
    if live.size:
        M = (
            sp.identity(live.size, format="csc")
            - mdp.gamma * sp.csr_matrix(P_pi)[live][:, live].tocsc()
        )
        V[live] = np.atleast_1d(spla.spsolve(M, r_pi[live]))
    return float(mdp.start @ V)


# ---------------------------------------------------------------------- control
def value_iteration(
    mdp: FiniteMDP,
    tol: float = 1e-6,
    max_iter: int = 1_000_000,
    V0: np.ndarray | None = None,
    variant: str = "jacobi",
    blocks: int | None = None,
    trace: bool = False,
    callback: Callable[[int, np.ndarray, float], None] | None = None,
    solve_self_loops: bool = False,
) -> SolveResult:
    """Value iteration that stops once its greedy policy is ``tol``-optimal.

    Args:
        mdp: the model.
        tol: wanted accuracy: the greedy policy's value is within ``tol`` of V*
            (and the returned V within ``tol / 2``); with gamma = 1 the sweeps
            stop at a residual below ``tol`` and no bound is claimed.
        max_iter: most sweeps.
        V0: starting values. By default zeros for Jacobi sweeps; for Gauss-Seidel
            sweeps (gamma < 1) the lower bound ``min(0, min r) / (1 - gamma)`` of V*.
            From below, the greedy action at a state prefers the neighbours this
            sweep has already raised (those nearer a goal), so values flow outward
            in one pass; from an optimistic start it prefers the stale, too-high
            values of states not yet updated, and the distance order buys little
            (measured on a 61x61 slippery maze: 115 sweeps from below, 282 from
            zeros, Jacobi 361).
        variant: ``"jacobi"`` (synchronous sweeps) or ``"gauss-seidel"`` (compiled
            in-place sweeps, one state at a time, ordered by distance to a
            terminal state; index order when there is none).
        blocks: no longer taken (the compiled Gauss-Seidel sweep updates single
            states); anything but None is refused with a ConfigError.
        trace: record V, the greedy policy and the residual of every sweep.
        callback: called as ``callback(sweep, V, residual)`` after each sweep.
        solve_self_loops: Gauss-Seidel only: solve each state's self-transition
            exactly inside the sweep (Puterman 1994, Section 6.3.3):
            ``V(s) <- max_a (r(s,a) + gamma sum_{s2 != s} P(s2|s,a) V(s2)) /
            (1 - gamma P(s|s,a))``. Same fixed point V*, still a gamma-contraction
            (each action's weights sum to ``gamma (1 - p) / (1 - gamma p) <= gamma``),
            and far fewer sweeps where actions often leave the state unchanged
            (walls): 81 sweeps instead of 295 on the 100k-state slippery maze
            at tol 2e-6.
            Off by default, so that the sweeps are the textbook ones sweep for
            sweep (pymdptoolbox's ValueIterationGS).

    Gauss-Seidel stopping rule (gamma < 1): each sweep bounds the Bellman
    residual, ``||B V - V|| <= eps`` (:func:`tdlab.mdp.kernels.residual_bound`:
    only the values a state read before they were updated can make its
    backup stale, and they enter with their probability), and the sweeps stop
    once ``eps < tol (1 - gamma) / 2``. Then ``||V - V*|| <= eps / (1 - gamma)
    < tol / 2`` and the greedy policy loses at most ``2 eps / (1 - gamma) < tol``
    (Puterman Thm 6.3.1's residual bounds, which hold for any V). ``eps <=
    gamma delta``, so this never stops later than the Jacobi rule on the change
    ``delta``, and it stops sooner when few of the values read were stale (on
    the maze ``eps`` is 0.2 ``delta``: 81 sweeps instead of 90 with the
    self-loops solved, 295 instead of 327 without). With gamma = 1 the sweeps
    stop at a change below ``tol``.

    Returns:
        A :class:`SolveResult` with ``bound`` = the guaranteed policy loss.

    >>> from tdlab.mdp.examples import two_state_mdp
    >>> res = value_iteration(two_state_mdp(), tol=1e-8)
    >>> res.policy, np.round(res.V, 6), res.converged
    (array([1, 0]), array([19., 20.]), True)
    """
    _check_tol(tol, max_iter)
    if variant not in ("jacobi", "gauss-seidel"):
        raise UnknownNameError(
            f"unknown value-iteration variant {variant!r}; use 'jacobi' or 'gauss-seidel'."
        )
    if blocks is not None:
        raise ConfigError(
            f"blocks={blocks!r} is no longer an option: Gauss-Seidel value iteration is a "
            "compiled sweep that updates one state at a time in distance order; leave blocks out."
        )
    if solve_self_loops and variant != "gauss-seidel":
        raise ConfigError(
            f"solve_self_loops=True needs variant='gauss-seidel' (got variant={variant!r})."
        )
    t0 = time.perf_counter()
    thr = _vi_threshold(mdp.gamma, tol)
    if V0 is not None:
        V = _check_values(mdp, V0).copy()
    elif variant == "gauss-seidel":
        V = _lower_start(mdp)
    else:
        V = np.zeros(mdp.num_states)
    V[mdp.terminal] = 0.0
    records: list[dict[str, Any]] | None = [] if trace else None
    # Gauss-Seidel with gamma < 1 stops on its residual bound (docstring), otherwise on delta.
    by_residual = variant == "gauss-seidel" and mdp.gamma < 1.0
    eps_thr = tol * (1.0 - mdp.gamma) / 2.0
    gs = (
        _GaussSeidelSweeps(mdp, V, None, solve_self_loops, eps_thr if by_residual else None)
        if variant == "gauss-seidel"
        else None
    )
    sweeps = gs if gs is not None else _JacobiSweeps(mdp, V)
    delta = np.inf
    k = 0
    done = False
    for k in range(1, int(max_iter) + 1):
        delta = sweeps.sweep()
        done = bool(gs.residual < eps_thr) if by_residual and gs is not None else delta < thr
        if records is None and callback is None:
            if done:
                break
            continue
        V = sweeps.values()
        if records is not None:
            Qk = _backup(mdp, V).T
            records.append(
                {"iteration": k, "V": V.copy(), "policy": _greedy_rows(Qk), "residual": delta}
            )
        if callback is not None:
            callback(k, V, delta)
        if done:
            break
    V = sweeps.values()
    name = "value-iteration" if variant == "jacobi" else "gauss-seidel-value-iteration"
    if by_residual and gs is not None:
        bound: float | None = 2.0 * gs.residual / (1.0 - mdp.gamma)
    else:
        bound = _policy_bound(mdp.gamma, delta)
    extra = {"solve_self_loops": bool(solve_self_loops)} if gs is not None else {}
    return _finish(mdp, V, name, k, done, delta, t0, bound, records, **extra)


class _JacobiSweeps:
    """Synchronous sweeps ``V <- max_a r + gamma P V`` (or ``r_pi + gamma P_pi V``).

    gamma and the terminal mask are folded into the matrix once, so a sweep is
    one sparse product, one max over actions and one residual pass.
    """

    def __init__(self, mdp: FiniteMDP, V: np.ndarray, pi: np.ndarray | None = None) -> None:
        A, S = mdp.num_actions, mdp.num_states
        self.V = V
        self.work = np.empty(S)
        self.shape = (A, S)
        if pi is None:
            live = np.tile((~mdp.terminal).astype(float), A)
            P = mdp.P_stacked
            r = (mdp.R_sa * (~mdp.terminal)).ravel()
        else:
            live = (~mdp.terminal).astype(float)
            P, r = _policy_rows(mdp, pi)
            r = r * live
            self.shape = (1, S)
        if sp.issparse(P):
            self.Pg = sp.csr_matrix(sp.diags(mdp.gamma * live) @ P)
        else:
            self.Pg = (mdp.gamma * live)[:, None] * np.asarray(P)
        self.r = r

    def sweep(self) -> float:
        """One sweep; returns ``||V_new - V||`` (sup norm)."""
        Q = np.asarray(self.Pg @ self.V).ravel()
        Q += self.r
        V_new = Q.reshape(self.shape).max(axis=0)
        delta = 0.0
        if V_new.size:
            np.subtract(V_new, self.V, out=self.work)
            np.abs(self.work, out=self.work)
            delta = float(self.work.max())
        self.V = V_new
        return delta

    def values(self) -> np.ndarray:
        """The current values (a new array after every sweep)."""
        return self.V


class _GaussSeidelSweeps:
    """Compiled in-place sweeps in distance-to-terminal order: optimal backups, or ``pi``'s.

    The backups are laid out once (:func:`tdlab.mdp.kernels.backup_layout`):
    live states in :func:`distance_order`, one row per (state, action), or one
    row per state for a policy (the rows of ``P_pi``), gamma folded into the
    weights, transitions into terminal states dropped (V = 0 there, never
    written), and with ``solve_self_loops`` each row's self-transition solved
    exactly. Rows with at most four successors go to the padded kernel, others
    to the CSR one.

    After every sweep ``residual`` bounds the Bellman residual ``||B V - V||``
    (``||T_pi V - V||`` for a policy). A plain sweep gives ``gamma * delta``
    (module docstring); a *bounded* sweep also tracks the two best actions and
    gives :func:`tdlab.mdp.kernels.residual_bound`, usually far smaller (0.2
    ``delta`` on the maze), but a bounded sweep costs almost twice as much.
    So a sweep is bounded only when that may end the solve: when the last
    bounded sweep's ratio of the two bounds, applied to the last ``delta``,
    comes within a factor 2 of ``target``, and every 32nd sweep to refresh the
    ratio. ``target=None`` (gamma = 1, where the solvers stop on ``delta``)
    never bounds. numba is imported here, not with tdlab.mdp, so ``import
    tdlab`` does not pay for it.
    """

    REFRESH = 32

    def __init__(
        self,
        mdp: FiniteMDP,
        V: np.ndarray,
        pi: np.ndarray | None = None,
        solve_self_loops: bool = False,
        target: float | None = None,
    ) -> None:
        from tdlab.mdp import kernels

        self.kernels = kernels
        order = distance_order(mdp)
        live = order[~mdp.terminal[order]]
        self.order = np.concatenate([live, np.flatnonzero(mdp.terminal)]).astype(np.int64)
        self.num_live = int(live.size)
        if pi is None:
            P, R = mdp.P_stacked, mdp.R_sa
        else:
            P, r_pi = _policy_rows(mdp, pi)
            R = np.asarray(r_pi, dtype=np.float64)[None, :]
        self.gamma = float(mdp.gamma)
        self.layout = kernels.backup_layout(
            P, R, self.order, self.num_live, self.gamma, solve_self_loops
        )
        self.V = np.ascontiguousarray(V[self.order], dtype=np.float64)
        self.V[self.num_live :] = 0.0
        self.scratch = (
            np.zeros(self.num_live),
            np.zeros(self.num_live),
            np.zeros(self.num_live, dtype=np.int64),
        )
        self.target = target
        self.residual = np.inf
        self.ratio = 1.0  # last bounded sweep: residual_bound / (gamma * delta)
        self.last_delta = np.inf
        self.since_bounded = self.REFRESH  # so the first sweep is bounded

    def sweep(self) -> float:
        """One in-place sweep; returns ``||V_new - V_old||`` (sup norm) and sets ``residual``."""
        g = self.gamma
        bounded = self.target is not None and (
            self.since_bounded >= self.REFRESH
            or self.ratio * g * self.last_delta < 2.0 * self.target
        )
        L = self.layout
        rows = (L["r"], L["num_actions"], L["upper_rows"], L["upper_any"], self.V, *self.scratch)
        if L["width"]:
            delta, bound = self.kernels.padded_sweep(L["cols"], L["weights"], *rows, bounded)
        else:
            delta, bound = self.kernels.csr_sweep(
                L["indptr"], L["cols"], L["weights"], *rows, bounded
            )
        delta = float(delta)
        self.residual = min(float(bound), g * delta)
        if bounded:
            self.ratio = self.residual / (g * delta) if g * delta > 0 else 0.0
            self.since_bounded = 0
        else:
            self.since_bounded += 1
        self.last_delta = delta
        return delta

    def values(self) -> np.ndarray:
        """The current values in state order (a new array each call)."""
        V = np.empty_like(self.V)
        V[self.order] = self.V
        return V


def _initial_proper_policy(mdp: FiniteMDP) -> np.ndarray:
    """A policy that reaches a terminal state from every state that can (for gamma = 1).

    Each state takes an action that moves, with positive probability, one step
    closer (in breadth-first distance) to a terminal state.
    """
    S, A = mdp.num_states, mdp.num_actions
    dist = hops_to(mdp.transition_graph(), mdp.terminal)
    best = np.full(S, np.inf)
    policy = np.zeros(S, dtype=np.int64)
    P = sp.csr_matrix(mdp.P_stacked)
    for a in range(A):  # loop over actions only
        Pa = P[a * S : (a + 1) * S]
        # min distance among successors of (s, a), via a sparse row-wise min.
        coo = Pa.tocoo()
        m = coo.data > 0
        dmin = np.full(S, np.inf)
        np.minimum.at(dmin, coo.row[m], dist[coo.col[m]])
        better = dmin < best
        best[better] = dmin[better]
        policy[better] = a
    return policy


def policy_iteration(
    mdp: FiniteMDP,
    max_iter: int = 10_000,
    policy0: np.ndarray | None = None,
    evaluation: str = "exact",
    trace: bool = False,
    tol: float | None = None,
) -> SolveResult:
    """Howard's policy iteration: exact evaluation, greedy improvement, until stable.

    Args:
        mdp: the model.
        max_iter: most improvement steps.
        policy0: the starting deterministic policy. By default, where the MDP
            has terminal states, each state heads for the nearest one (a proper
            policy, which gamma = 1 needs); otherwise greedy on the immediate reward.
        evaluation: ``"exact"`` (sparse linear solve) or ``"iterative"``.
        trace: record each evaluation and improvement step.
        tol: if given, stop as soon as ``||V^pi - V*|| <= tol`` is guaranteed
            (Bellman residual ``delta`` of ``V^pi`` with ``delta / (1 - gamma) <= tol``)
            instead of waiting for a stable policy; long-horizon problems spend
            most improvement steps on changes far below any useful accuracy.

    Returns:
        A :class:`SolveResult`; ``converged`` means the policy is stable (optimal),
        or, with ``tol``, that the bound was reached.

    >>> from tdlab.mdp.examples import two_state_mdp
    >>> policy_iteration(two_state_mdp()).policy
    array([1, 0])
    """
    if int(max_iter) < 1:
        raise ConfigError(f"max_iter must be a positive integer, got {max_iter!r}.")
    t0 = time.perf_counter()
    if policy0 is not None:
        policy = mdp.as_stochastic(policy0).argmax(axis=1)
    elif mdp.terminal.any():
        # Head for the nearest terminal state: a proper policy (needed at gamma 1)
        # that saves many improvement steps on goal-reaching problems.
        policy = _initial_proper_policy(mdp)
    else:
        policy = _greedy_rows(mdp.R_sa.T)
    if tol is not None:
        _check_tol(tol, max_iter)
        if mdp.gamma == 1.0:
            raise ConfigError(
                "policy-iteration's tol needs gamma < 1 (no contraction bound at gamma 1)."
            )
    records: list[dict[str, Any]] | None = [] if trace else None
    converged = False
    k = 0
    V = np.zeros(mdp.num_states)
    delta = np.inf
    krylov = [True]  # switched off for the rest of the run once BiCGSTAB fails
    bound: float | None = None
    for k in range(1, int(max_iter) + 1):
        if evaluation == "exact":
            pi = mdp.as_stochastic(policy)
            if mdp.gamma == 1.0:
                mdp.check_terminates(pi)
            V_new = _exact_values(mdp, pi, x0=V if k > 1 else None, krylov=krylov)
        else:
            V_new = evaluate_policy(mdp, policy, method=evaluation).V
        V = V_new
        Q = _backup(mdp, V).T
        best = Q.max(axis=1)
        # The Bellman residual ||BV - V||: 0 (up to the linear solve) once optimal.
        delta = float(np.max(np.abs(best - V))) if V.size else 0.0
        current = Q[np.arange(mdp.num_states), policy]
        # Switch only on a strict improvement, so ties never make PI cycle.
        improve = current < best - TIE_RTOL * np.maximum(1.0, np.abs(best))
        changed = int(improve.sum())
        if records is not None:
            records.append(
                {
                    "iteration": k,
                    "phase": "evaluation",
                    "V": V.copy(),
                    "policy": policy.copy(),
                    "residual": delta,
                }
            )
        if changed == 0:
            converged = True
            bound = 0.0
            break
        if tol is not None and delta / (1.0 - mdp.gamma) <= tol:
            converged = True
            bound = delta / (1.0 - mdp.gamma)
            break
        policy = np.where(improve, _greedy_rows(Q), policy)
        if records is not None:
            records.append(
                {
                    "iteration": k,
                    "phase": "improvement",
                    "V": V.copy(),
                    "policy": policy.copy(),
                    "changed": changed,
                }
            )
    return _finish(mdp, V, "policy-iteration", k, converged, delta, t0, bound, records)


def modified_policy_iteration(
    mdp: FiniteMDP,
    tol: float = 1e-6,
    m: int = 20,
    max_iter: int = 100_000,
    trace: bool = False,
) -> SolveResult:
    """Modified policy iteration: a greedy backup, then ``m`` evaluation sweeps of that policy.

    ``m = 0`` is value iteration; ``m -> infinity`` is policy iteration. Stops
    with value iteration's rule on the greedy backup's residual.

    >>> from tdlab.mdp.examples import two_state_mdp
    >>> modified_policy_iteration(two_state_mdp(), tol=1e-8).policy
    array([1, 0])
    """
    _check_tol(tol, max_iter)
    if int(m) < 0:
        raise ConfigError(f"m (evaluation sweeps per step) must be >= 0, got {m!r}.")
    t0 = time.perf_counter()
    S = mdp.num_states
    g = mdp.gamma
    thr = _vi_threshold(g, tol)
    live = ~mdp.terminal
    # Start below V* (B V0 >= V0) so the iterates increase monotonically (Puterman 6.5).
    V = _lower_start(mdp)
    P = mdp.P_stacked
    rows_base = np.arange(S)
    records: list[dict[str, Any]] | None = [] if trace else None
    delta = np.inf
    k = 0
    for k in range(1, int(max_iter) + 1):
        Q = _backup(mdp, V)
        policy = _greedy_rows(Q.T)
        V_new = Q[policy, rows_base]
        delta = float(np.max(np.abs(V_new - V))) if S else 0.0
        V = V_new
        if records is not None:
            records.append(
                {"iteration": k, "V": V.copy(), "policy": policy.copy(), "residual": delta}
            )
        if delta < thr:
            break
        if m:
            rows = policy * S + rows_base
            P_pi = P[rows]
            r_pi = mdp.R_sa[policy, rows_base] * live
            for _ in range(int(m)):
                V = r_pi + g * live * np.asarray(P_pi @ V).ravel()
    return _finish(
        mdp,
        V,
        "modified-policy-iteration",
        k,
        delta < thr,
        delta,
        t0,
        _policy_bound(g, delta),
        records,
        m=int(m),
    )


def backward_induction(mdp: FiniteMDP, horizon: int) -> FiniteHorizonResult:
    """The optimum of the ``horizon``-step problem by backward induction.

    ``V_t[H] = 0`` and ``V_t[t] = max_a r + gamma P V_t[t+1]``; the policy
    depends on the time step (with few steps left, a risky shortcut may pay).

    >>> from tdlab.mdp.examples import two_state_mdp
    >>> res = backward_induction(two_state_mdp(), horizon=1)
    >>> res.V, res.policy
    (array([1., 2.]), array([1, 0]))
    """
    H = int(horizon)
    if H < 1:
        raise ConfigError(f"horizon must be a positive integer, got {horizon!r}.")
    t0 = time.perf_counter()
    S = mdp.num_states
    V_t = np.zeros((H + 1, S))
    policy_t = np.zeros((H, S), dtype=np.int64)
    Q0 = np.zeros((mdp.num_actions, S))
    for t in range(H - 1, -1, -1):  # loop over time steps, vectorized over states
        Q = _backup(mdp, V_t[t + 1])
        policy_t[t] = _greedy_rows(Q.T)
        V_t[t] = Q.max(axis=0)
        Q0 = Q
    residual = float(np.max(np.abs(V_t[0] - V_t[1]))) if S else 0.0
    return FiniteHorizonResult(
        V=V_t[0].copy(),
        Q=Q0.T.copy(),
        policy=policy_t[0].copy(),
        iterations=H,
        converged=True,
        residual=residual,
        seconds=time.perf_counter() - t0,
        method="backward-induction",
        gamma=mdp.gamma,
        bound=0.0,
        horizon=H,
        V_t=V_t,
        policy_t=policy_t,
    )


# ---------------------------------------------------------------------- dispatch
SOLVERS: dict[str, Callable[..., SolveResult]] = {
    "value-iteration": value_iteration,
    "gauss-seidel": lambda mdp, **kw: value_iteration(mdp, variant="gauss-seidel", **kw),
    "policy-iteration": policy_iteration,
    "modified-policy-iteration": modified_policy_iteration,
}

#: Keyword arguments each solver accepts through :func:`solve`.
_SOLVER_KWARGS = {
    "value-iteration": {"tol", "max_iter", "V0", "blocks", "trace", "callback"},
    "gauss-seidel": {"tol", "max_iter", "V0", "blocks", "trace", "callback", "solve_self_loops"},
    "policy-iteration": {"max_iter", "policy0", "evaluation", "trace", "tol"},
    "modified-policy-iteration": {"tol", "m", "max_iter", "trace"},
}


def solve(
    mdp: FiniteMDP, method: str = "value-iteration", horizon: int | None = None, **kwargs: Any
) -> SolveResult:
    """Solve ``mdp`` with the named method (or by backward induction with a horizon).

    Args:
        mdp: the model.
        method: one of ``value-iteration``, ``gauss-seidel``, ``policy-iteration``,
            ``modified-policy-iteration``.
        horizon: if given, solve the finite-horizon problem instead.
        **kwargs: passed to the solver; unknown ones raise ConfigError.
    """
    if horizon is not None:
        return backward_induction(mdp, horizon)
    if method not in SOLVERS:
        raise UnknownNameError(
            f"unknown DP method {method!r}; valid methods are {', '.join(SOLVERS)}.{suggest(method, SOLVERS)}"
        )
    extra = set(kwargs) - _SOLVER_KWARGS[method]
    if extra:
        raise ConfigError(
            f"{method} does not take {', '.join(sorted(extra))}; it takes {', '.join(sorted(_SOLVER_KWARGS[method]))}."
        )
    return SOLVERS[method](mdp, **kwargs)
