"""Gauss-Seidel sweeps with solved self-loops and the residual-bound stopping rule.

Oracles: values worked by hand on a sticky chain, a plain Python loop of the
self-loop-eliminated sweep (Puterman 1994, Section 6.3.3), scipy's sparse
linear solve for V^pi and V*, and the Bellman residual computed from scratch.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from tdlab.errors import ConfigError
from tdlab.mdp import FiniteMDP, evaluate_policy, from_env, policy_iteration, solve, value_iteration
from tdlab.mdp.finite import hops_to
from tdlab.mdp.solvers import distance_order

GAMMA = 0.9


def sticky_chain(gamma: float = GAMMA) -> FiniteMDP:
    """States 0 (terminal), 1, 2; actions Go (0) and Wait (1).

    Go moves one state left with probability 1/2 and stays with probability
    1/2; it pays +1 in state 1 and -1 in state 2. Wait stays for sure and pays
    0.15. By hand at gamma 0.9: Go in state 1 is worth ``V = 1 + 0.45 V``, so
    ``1 / 0.55 = 20/11``; Wait for ever is worth ``0.15 / 0.1 = 1.5``. In state
    2, Go is worth ``(-1 + 0.45 * 20/11) / 0.55 = -40/121`` and Wait 1.5, so
    ``V* = (0, 20/11, 1.5)`` with policy (-, Go, Wait).
    """
    P = np.zeros((2, 3, 3))
    P[:, 0, 0] = 1.0
    P[0, 1, 0] = P[0, 1, 1] = 0.5
    P[0, 2, 1] = P[0, 2, 2] = 0.5
    P[1, 1, 1] = P[1, 2, 2] = 1.0
    R = np.array([[0.0, 1.0, -1.0], [0.0, 0.15, 0.15]])
    return FiniteMDP(P, R, gamma, terminal=[0])


def random_sticky_mdp(S: int, A: int, k: int, seed: int, gamma: float = 0.95) -> FiniteMDP:
    """k successors a row, the state itself among them, with a random self-loop weight."""
    rng = np.random.default_rng(seed)
    blocks = []
    for _ in range(A):
        cols = np.stack([rng.choice(S, size=k, replace=False) for _ in range(S)])
        cols[:, 0] = np.arange(S)  # a self-loop in every row (the column may repeat: summed)
        w = rng.random((S, k))
        w[:, 0] *= rng.uniform(0, 10, size=S)  # some rows stick hard
        w /= w.sum(axis=1, keepdims=True)
        M = sp.csr_matrix((w.ravel(), (np.repeat(np.arange(S), k), cols.ravel())), shape=(S, S))
        M.sum_duplicates()
        blocks.append(M)
    return FiniteMDP(blocks, rng.normal(size=(A, S)), gamma, terminal=[0, 1])


def exact_policy_values(mdp: FiniteMDP, policy: np.ndarray) -> np.ndarray:
    """V^pi of a deterministic policy by scipy's sparse solve of (I - gamma P_pi) V = r_pi."""
    S = mdp.num_states
    P = sp.csr_matrix(mdp.P_stacked)[policy * S + np.arange(S)]
    r = mdp.R_sa[policy, np.arange(S)]
    live = np.flatnonzero(~mdp.terminal)
    M = sp.identity(live.size, format="csc") - mdp.gamma * P[live][:, live].tocsc()
    V = np.zeros(S)
    V[live] = spla.spsolve(M, r[live])
    return V


def bellman_residual(mdp: FiniteMDP, V: np.ndarray, pi: np.ndarray | None = None) -> float:
    """``||B V - V||`` (or ``||T_pi V - V||``), terminal states excluded, from the dense model."""
    P = mdp.dense_P()
    Q = mdp.R_sa + mdp.gamma * np.einsum("ast,t->as", P, V)
    backed = Q.max(axis=0) if pi is None else np.einsum("sa,as->s", pi, Q)
    live = ~mdp.terminal
    return float(np.max(np.abs(backed - V)[live]))


def python_self_loop_sweep(mdp: FiniteMDP, order: np.ndarray, V: np.ndarray) -> np.ndarray:
    """The self-loop-eliminated in-place sweep as a plain loop (the oracle)."""
    P, R, g = mdp.dense_P(), mdp.R_sa, mdp.gamma
    V = V.copy()
    for s in order:
        if mdp.terminal[s]:
            continue
        q = []
        for a in range(mdp.num_actions):
            p = P[a, s, s]
            rest = P[a, s] @ V - p * V[s]
            q.append((R[a, s] + g * rest) / (1 - g * p))
        V[s] = max(q)
    return V


# ---------------------------------------------------------------------- by hand
def test_sticky_chain_by_hand_in_one_sweep():
    mdp = sticky_chain()
    want = [0.0, 20 / 11, 1.5]
    res = value_iteration(mdp, tol=1e-12, variant="gauss-seidel", solve_self_loops=True)
    np.testing.assert_allclose(res.V, want, rtol=0, atol=1e-14)
    assert res.policy[1:].tolist() == [0, 1]
    # One sweep: every value it reads is already final (the terminal state, the
    # solved self-loop, state 1 before state 2), so its residual bound is 0.
    assert res.iterations == 1 and res.converged and res.bound == 0.0
    textbook = value_iteration(mdp, tol=1e-12, variant="gauss-seidel")
    np.testing.assert_allclose(textbook.V, want, rtol=0, atol=1e-11)
    assert textbook.iterations > 100  # the self-loops shrink the error by 0.45 or 0.9 a sweep


def test_sticky_chain_policy_evaluation_by_hand():
    mdp = sticky_chain()
    go = evaluate_policy(mdp, np.zeros(3, dtype=int), "gauss-seidel", solve_self_loops=True)
    np.testing.assert_allclose(go.V, [0.0, 20 / 11, -40 / 121], rtol=0, atol=1e-14)
    assert go.iterations == 1 and go.bound == 0.0 and go.method == "gauss-seidel-evaluation"
    # In state 2 a coin flip between Go and Wait: it stays with probability
    # 0.5 * 0.5 + 0.5 = 0.75 and pays 0.5 * (-1) + 0.5 * 0.15 = -0.425 a step, so
    # V(2) = (-0.425 + 0.9 * 0.25 * 20/11) / (1 - 0.9 * 0.75).
    pi = np.array([[1.0, 0.0], [1.0, 0.0], [0.5, 0.5]])
    mixed = evaluate_policy(mdp, pi, "gauss-seidel", tol=1e-12, solve_self_loops=True)
    v2 = (-0.425 + 0.9 * 0.25 * 20 / 11) / (1 - 0.9 * 0.75)
    np.testing.assert_allclose(mixed.V, [0.0, 20 / 11, v2], rtol=0, atol=1e-14)


def test_gamma_one_keeps_the_plain_backup_where_a_self_loop_is_certain():
    """At gamma 1, Wait (stay for sure, -1) cannot be solved (1 - gamma p = 0): it is backed up as usual."""
    P = np.zeros((2, 2, 2))
    P[:, 0, 0] = 1.0
    P[0, 1, 0] = P[0, 1, 1] = 0.5  # Go: done with probability 1/2, -1 a step: V = -2
    P[1, 1, 1] = 1.0  # Wait
    mdp = FiniteMDP(P, -np.ones((2, 2)), 1.0, terminal=[0])
    res = value_iteration(mdp, tol=1e-12, variant="gauss-seidel", solve_self_loops=True)
    np.testing.assert_allclose(res.V, [0.0, -2.0], rtol=0, atol=1e-14)
    assert res.converged and res.bound is None and res.policy[1] == 0
    ev = evaluate_policy(mdp, np.array([0, 0]), "gauss-seidel", solve_self_loops=True)
    np.testing.assert_allclose(ev.V, [0.0, -2.0], rtol=0, atol=1e-14)


# ---------------------------------------------------------------------- kernels
@pytest.mark.parametrize("k", [3, 7])  # padded rows, then CSR rows
@pytest.mark.parametrize("solve_self_loops", [False, True])
def test_one_sweep_equals_the_python_loop_and_bounds_the_residual(k, solve_self_loops):
    """Sweep values equal the oracle loop's; the bound covers the true residual from any start."""
    from tdlab.mdp import kernels
    from tdlab.mdp.solvers import _GaussSeidelSweeps

    mdp = random_sticky_mdp(60, 3, k, seed=k)
    rng = np.random.default_rng(0)
    for trial in range(5):
        V0 = rng.normal(size=60) * 3
        V0[mdp.terminal] = 0.0
        gs = _GaussSeidelSweeps(mdp, V0, None, solve_self_loops, target=np.inf)
        assert gs.layout["width"] == (kernels.PADDED_WIDTH if k == 3 else 0)
        delta = gs.sweep()
        V = gs.values()
        if solve_self_loops:
            want = python_self_loop_sweep(mdp, gs.order, V0)
        else:
            want = V0.copy()
            P = mdp.dense_P()
            for s in gs.order[: gs.num_live]:
                want[s] = (mdp.R_sa[:, s] + mdp.gamma * P[:, s] @ want).max()
        np.testing.assert_allclose(V, want, rtol=0, atol=1e-12)
        assert delta == pytest.approx(np.max(np.abs(want - V0)), abs=1e-12)
        true = bellman_residual(mdp, V)
        assert true <= gs.residual + 1e-12, trial
        assert gs.residual <= mdp.gamma * delta + 1e-12


def test_compiled_distance_order_is_the_breadth_first_order():
    """Distance to a terminal state, ties and unreachable states by index (the old definition)."""
    maze = from_env(gym.make("tdlab/GridWorld-v0", map="maze:31x31:0", slip=0.1))
    P = np.zeros((2, 5, 5))
    P[:, 0, 0] = P[:, 2, 2] = P[:, 4, 4] = 1.0
    P[0, 1, 0] = P[1, 1, 1] = 1.0
    P[0, 3, 4] = P[1, 3, 1] = 1.0  # state 3 reaches 0 through 1; states 2 and 4 never do
    small = FiniteMDP(P, np.zeros((2, 5)), 0.9, terminal=[0])
    for mdp in (maze, small, random_sticky_mdp(80, 3, 4, seed=5)):
        d = hops_to(mdp.transition_graph(), mdp.terminal)
        want = np.lexsort((np.arange(mdp.num_states), d))
        np.testing.assert_array_equal(distance_order(mdp), want)
    assert distance_order(small).tolist() == [0, 1, 3, 2, 4]


# ---------------------------------------------------------------------- solvers
@pytest.mark.parametrize("k", [3, 7])
@pytest.mark.parametrize("solve_self_loops", [False, True])
def test_tol_is_honoured_against_scipys_exact_solve(k, solve_self_loops):
    mdp = random_sticky_mdp(300, 3, k, seed=10 + k)
    star = policy_iteration(mdp)
    v_star = exact_policy_values(mdp, star.policy)
    assert bellman_residual(mdp, v_star) < 1e-10  # so it is V*
    for tol in (1e-1, 1e-4, 1e-8):
        res = value_iteration(
            mdp, tol=tol, variant="gauss-seidel", solve_self_loops=solve_self_loops
        )
        assert res.converged and res.bound is not None and res.bound < tol
        assert np.max(np.abs(res.V - v_star)) <= res.bound / 2
        loss = np.max(v_star - exact_policy_values(mdp, res.policy))
        assert loss <= res.bound
        ev = evaluate_policy(
            mdp, star.policy, "gauss-seidel", tol=tol, solve_self_loops=solve_self_loops
        )
        assert ev.converged and ev.bound is not None and ev.bound < tol
        assert np.max(np.abs(ev.V - v_star)) <= ev.bound


def test_solved_self_loops_need_fewer_sweeps_on_a_slippery_maze():
    mdp = from_env(
        gym.make("tdlab/GridWorld-v0", map="maze:61x61:0", slip=0.1, step_reward=-0.04),
        gamma=0.99,
    )
    star = policy_iteration(mdp, tol=1e-10).V
    plain = value_iteration(mdp, tol=2e-6, variant="gauss-seidel")
    solved = solve(mdp, "gauss-seidel", tol=2e-6, solve_self_loops=True)
    for res in (plain, solved):
        assert res.converged and np.max(np.abs(res.V - star)) <= 1e-6
    # Measured: 39 sweeps with the self-loops solved, 111 without (deterministic).
    assert solved.iterations <= plain.iterations / 2
    assert solved.extra["solve_self_loops"] and not plain.extra["solve_self_loops"]


def test_gauss_seidel_evaluation_starts_below_and_needs_fewer_sweeps_on_a_maze():
    mdp = from_env(
        gym.make("tdlab/GridWorld-v0", map="maze:61x61:0", slip=0.1, step_reward=-0.04),
        gamma=0.99,
    )
    policy = policy_iteration(mdp).policy
    exact = exact_policy_values(mdp, policy)
    jacobi = evaluate_policy(mdp, policy, "iterative", tol=1e-6)
    plain = evaluate_policy(mdp, policy, "gauss-seidel", tol=1e-6)
    solved = evaluate_policy(mdp, policy, "gauss-seidel", tol=1e-6, solve_self_loops=True)
    for res in (jacobi, plain, solved):
        assert res.converged and np.max(np.abs(res.V - exact)) <= 1e-6
    # Measured: 361 Jacobi sweeps, 111 in place from below, 39 with the self-loops solved.
    assert plain.iterations <= jacobi.iterations / 2
    assert solved.iterations <= plain.iterations / 2


def test_residual_rule_stops_no_later_than_the_change_rule():
    """eps <= gamma delta, so stopping on eps never takes more sweeps than stopping on delta."""
    mdp = random_sticky_mdp(200, 3, 3, seed=2, gamma=0.97)
    for solve_self_loops in (False, True):
        deltas: list[float] = []
        res = value_iteration(
            mdp,
            tol=1e-7,
            variant="gauss-seidel",
            solve_self_loops=solve_self_loops,
            callback=lambda k, V, d, seen=deltas: seen.append(d),
        )
        assert res.converged and res.iterations == len(deltas)
        # The change rule (delta < tol (1 - gamma) / (2 gamma)) did not hold before the last sweep.
        thr = 1e-7 * (1 - 0.97) / (2 * 0.97)
        assert all(d >= thr for d in deltas[:-1])


def test_self_loops_option_is_refused_outside_gauss_seidel_with_one_sentence():
    mdp = sticky_chain()
    with pytest.raises(
        ConfigError,
        match=r"^solve_self_loops=True needs variant='gauss-seidel' \(got variant='jacobi'\)\.$",
    ):
        value_iteration(mdp, solve_self_loops=True)
    with pytest.raises(
        ConfigError,
        match=r"^solve_self_loops=True needs method='gauss-seidel' \(got method='exact'\)\.$",
    ):
        evaluate_policy(mdp, np.zeros(3, dtype=int), solve_self_loops=True)
    with pytest.raises(ConfigError, match=r"value-iteration does not take solve_self_loops"):
        solve(mdp, "value-iteration", solve_self_loops=True)
