"""FiniteMDP validation and the DP solvers against values worked by hand."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import scipy.sparse as sp
from scipy import stats

from tdlab.errors import ConfigError, MDPError, UnknownNameError
from tdlab.mdp import (
    FiniteMDP,
    backward_induction,
    evaluate_policy,
    from_env,
    greedy_policy,
    modified_policy_iteration,
    policy_iteration,
    q_from_v,
    sample_transitions,
    solve,
    value_iteration,
)
from tdlab.mdp.examples import two_state_mdp

METHODS = ["value-iteration", "gauss-seidel", "policy-iteration", "modified-policy-iteration"]


def three_state(slip: float = 0.0, gamma: float = 0.9) -> FiniteMDP:
    """The chapter's S1 <- S2 -> S3 example, built by hand."""
    P = np.zeros((2, 3, 3))
    P[:, 0, 0] = P[:, 2, 2] = 1.0
    P[0, 1, 0] = 1.0
    P[1, 1, 2] = 1.0 - slip
    P[1, 1, 0] = slip
    R = np.zeros((2, 3, 3))
    R[:, 1, 0] = 1.0  # arriving in S1
    R[:, 1, 2] = 10.0  # arriving in S3
    return FiniteMDP(P, R, gamma, terminal=[0, 2], start=1)


def random_mdp(S: int, A: int, k: int, seed: int, gamma: float = 0.95) -> FiniteMDP:
    rng = np.random.default_rng(seed)
    blocks = []
    for _ in range(A):
        cols = np.stack([rng.choice(S, size=k, replace=False) for _ in range(S)])
        w = rng.random((S, k))
        w /= w.sum(axis=1, keepdims=True)
        blocks.append(
            sp.csr_matrix((w.ravel(), (np.repeat(np.arange(S), k), cols.ravel())), shape=(S, S))
        )
    return FiniteMDP(blocks, rng.normal(size=(A, S)), gamma)


# ---------------------------------------------------------------------- hand-worked values
def test_two_state_by_hand():
    mdp = two_state_mdp()
    for method in METHODS:
        res = solve(mdp, method) if method == "policy-iteration" else solve(mdp, method, tol=1e-10)
        np.testing.assert_allclose(res.V, [19.0, 20.0], atol=1e-8)
        assert res.policy.tolist() == [1, 0]
        assert res.converged
    # Always Switch: V0 = 1 + 0.9 V1, V1 = 0.9 V0.
    ev = evaluate_policy(mdp, np.array([1, 1]))
    np.testing.assert_allclose(ev.V, [1 / 0.19, 0.9 / 0.19], atol=1e-12)
    np.testing.assert_allclose(
        q_from_v(mdp, np.array([19.0, 20.0])), [[17.1, 19.0], [20.0, 17.1]], atol=1e-12
    )


@pytest.mark.parametrize(("slip", "expected"), [(0.0, 10.0), (0.2, 8.2)])
def test_three_state_by_hand(slip, expected):
    mdp = three_state(slip)
    for method in METHODS:
        res = solve(mdp, method)
        assert res.V[1] == pytest.approx(expected, abs=1e-8)
        assert res.V[0] == 0.0 and res.V[2] == 0.0  # terminal states are worth nothing
        assert res.policy[1] == 1  # Right


def test_stochastic_policy_random_walk_values():
    """Uniform random policy on the 5-state random walk: V(k) = k / 6 (Sutton & Barto 6.2)."""
    S = 7
    P = np.zeros((2, S, S))
    for s in range(1, 6):
        P[0, s, s - 1] = 1.0
        P[1, s, s + 1] = 1.0
    P[:, 0, 0] = P[:, 6, 6] = 1.0
    R = np.zeros((2, S, S))
    R[1, 5, 6] = 1.0
    mdp = FiniteMDP(P, R, 1.0, terminal=[0, 6])
    uniform = np.full((S, 2), 0.5)
    exact = evaluate_policy(mdp, uniform).V
    np.testing.assert_allclose(exact[1:6], np.arange(1, 6) / 6, atol=1e-12)
    it = evaluate_policy(mdp, uniform, method="iterative", tol=1e-12)
    np.testing.assert_allclose(it.V, exact, atol=1e-9)


def test_backward_induction_short_horizon_changes_the_policy():
    """State 0: Cash out (+1, episode ends) or Wait (0, go to state 1 where Cash pays 10)."""
    P = np.zeros((2, 3, 3))
    P[0, 0, 2] = 1.0  # Cash from 0 -> terminal
    P[1, 0, 1] = 1.0  # Wait from 0 -> 1
    P[:, 1, 2] = 1.0  # anything from 1 -> terminal
    P[:, 2, 2] = 1.0
    R = np.zeros((2, 3))
    R[0, 0] = 1.0
    R[:, 1] = 10.0
    mdp = FiniteMDP(P, R, 1.0, terminal=[2])
    one = backward_induction(mdp, 1)
    two = backward_induction(mdp, 2)
    assert one.policy[0] == 0 and one.V[0] == 1.0  # one step left: cash out
    assert two.policy[0] == 1 and two.V[0] == 10.0  # two steps: wait
    assert two.policy_t.shape == (2, 3) and two.V_t.shape == (3, 3)
    np.testing.assert_array_equal(two.V_t[2], 0.0)
    assert solve(mdp, "value-iteration").V[0] == 10.0


def test_backward_induction_approaches_discounted_optimum():
    mdp = random_mdp(50, 3, 5, seed=1, gamma=0.8)
    bi = backward_induction(mdp, 200)
    vi = value_iteration(mdp, tol=1e-12)
    np.testing.assert_allclose(bi.V, vi.V, atol=1e-9)


# ---------------------------------------------------------------------- solver agreement
@pytest.mark.parametrize("seed", [0, 1])
def test_solvers_agree_on_random_sparse_mdp(seed):
    mdp = random_mdp(300, 4, 6, seed)
    pi = policy_iteration(mdp)
    exact = evaluate_policy(mdp, pi.policy).V
    for method in ["value-iteration", "gauss-seidel", "modified-policy-iteration"]:
        res = solve(mdp, method, tol=1e-9)
        assert res.converged
        np.testing.assert_allclose(res.V, pi.V, atol=1e-8)
        # The stopping rule's promise: the greedy policy is tol-optimal.
        v_greedy = evaluate_policy(mdp, res.policy).V
        assert np.max(pi.V - v_greedy) <= 1e-9
        assert res.bound is not None and res.bound <= 1e-9
    np.testing.assert_allclose(exact, pi.V, atol=1e-10)


def test_value_iteration_bound_is_honest_at_loose_tolerance():
    mdp = random_mdp(200, 3, 4, seed=3, gamma=0.9)
    star = policy_iteration(mdp).V
    for tol in [1e-1, 1e-3]:
        res = value_iteration(mdp, tol=tol)
        assert np.max(np.abs(res.V - star)) <= tol / 2
        assert np.max(star - evaluate_policy(mdp, res.policy).V) <= tol


@pytest.mark.parametrize("env_id", ["FrozenLake-v1", "FrozenLake8x8-v1", "CliffWalking-v1"])
def test_gymnasium_toy_text_models_solved_by_every_method(env_id):
    mdp = from_env(gym.make(env_id), gamma=0.99 if "Frozen" in env_id else 1.0)
    results = [
        solve(mdp, m) if m == "policy-iteration" else solve(mdp, m, tol=1e-10) for m in METHODS
    ]
    for res in results:
        np.testing.assert_allclose(res.V, results[2].V, atol=1e-8)


def test_frozen_lake_and_cliff_known_values():
    fl = solve(from_env(gym.make("FrozenLake-v1"), gamma=0.99), "policy-iteration")
    assert fl.V[0] == pytest.approx(0.5420, abs=1e-4)  # the well-known 4x4 optimum at gamma 0.99
    cliff = solve(from_env(gym.make("CliffWalking-v1"), gamma=1.0), "policy-iteration")
    assert cliff.V[36] == pytest.approx(-13.0)  # 13 steps along the cliff edge, -1 each


def test_taxi_model_from_table():
    taxi_id = next(i for i in ("Taxi-v4", "Taxi-v3") if i in gym.registry)
    env = gym.make(taxi_id)
    mdp = from_env(env, gamma=1.0)
    res = solve(mdp, "policy-iteration")
    assert mdp.num_states == 500 and res.converged
    # The optimal episode return lies between 20 - 1 - (longest trip) and 20 - 1 - 1.
    ret = float(mdp.start @ res.V)
    assert 0.0 < ret < 19.0


def test_sparse_and_dense_inputs_agree():
    mdp_sparse = random_mdp(40, 2, 3, seed=5)
    dense = FiniteMDP(mdp_sparse.dense_P(), mdp_sparse.R_sa, mdp_sparse.gamma)
    assert not dense.sparse and mdp_sparse.sparse
    np.testing.assert_allclose(
        policy_iteration(dense).V, policy_iteration(mdp_sparse).V, atol=1e-10
    )


def test_transition_rewards_are_averaged_into_expected_rewards():
    mdp = three_state(slip=0.2)
    assert mdp.R_sa[1, 1] == pytest.approx(0.8 * 10 + 0.2 * 1)
    assert mdp.reward_of(1, 1, 0) == 1.0 and mdp.reward_of(1, 1, 2) == 10.0


def test_greedy_policy_breaks_ties_toward_lowest_action():
    Q = np.array([[1.0, 1.0, 0.0], [0.0, 2.0, 2.0]])
    assert greedy_policy(Q=Q).tolist() == [0, 1]


def test_gamma_one_policy_iteration_starts_proper():
    # Cliff walking at gamma 1: a greedy-on-reward start would loop forever.
    mdp = from_env(gym.make("CliffWalking-v1"), gamma=1.0)
    res = policy_iteration(mdp)
    assert res.converged


def test_modified_policy_iteration_m_zero_is_value_iteration():
    mdp = random_mdp(100, 3, 4, seed=7)
    a = modified_policy_iteration(mdp, tol=1e-8, m=0)
    b = value_iteration(mdp, tol=1e-8)
    np.testing.assert_allclose(a.V, policy_iteration(mdp).V, atol=1e-8)
    assert a.converged and b.converged


def test_trace_records_every_sweep():
    res = value_iteration(three_state(0.2), tol=1e-6, trace=True)
    assert len(res.trace) == res.iterations
    assert res.trace[0]["V"][1] == pytest.approx(8.2)  # one sweep from zeros already exact
    pi = policy_iteration(three_state(0.2), trace=True)
    assert {r["phase"] for r in pi.trace} <= {"evaluation", "improvement"}


# ---------------------------------------------------------------------- sampling
def test_sampling_matches_P():
    mdp = three_state(slip=0.3)
    rng = np.random.default_rng(0)
    n = 20_000
    nxt, rew = sample_transitions(mdp, np.ones(n, int), np.ones(n, int), rng)
    counts = np.bincount(nxt, minlength=3)
    assert counts[1] == 0
    _, p = stats.chisquare(counts[[0, 2]], n * np.array([0.3, 0.7]))
    assert p > 1e-3
    np.testing.assert_array_equal(rew[nxt == 0], 1.0)
    np.testing.assert_array_equal(rew[nxt == 2], 10.0)


# ---------------------------------------------------------------------- validation
def _valid():
    P = np.zeros((2, 2, 2))
    P[:, :, 0] = 1.0
    return P, np.zeros((2, 2))


def test_row_not_summing_to_one_names_state_and_action():
    P, R = _valid()
    P[1, 1, 1] = 0.5
    with pytest.raises(MDPError, match=r"row of P for state 1, action 1 sums to 1\.5"):
        FiniteMDP(P, R, 0.9)


def test_negative_probability_named():
    P, R = _valid()
    P[0, 1] = [1.5, -0.5]
    with pytest.raises(MDPError, match=r"negative probability in the row of state 1, action 0"):
        FiniteMDP(P, R, 0.9)


def test_non_finite_probability_named():
    P, R = _valid()
    P[1, 0, 1] = np.nan
    with pytest.raises(MDPError, match=r"non-finite number in the row of state 0, action 1"):
        FiniteMDP(P, R, 0.9)


def test_shape_mismatches():
    P, R = _valid()
    with pytest.raises(MDPError, match=r"R must have shape \(A, S\) = \(2, 2\)"):
        FiniteMDP(P, np.zeros((3, 2)), 0.9)
    with pytest.raises(MDPError, match=r"must be square"):
        FiniteMDP(np.zeros((2, 2, 3)), R, 0.9)
    with pytest.raises(MDPError, match=r"shape \(A, S, S\)"):
        FiniteMDP(np.zeros((2, 2)), R, 0.9)


def test_non_finite_reward_named():
    P, R = _valid()
    R[1, 0] = np.inf
    with pytest.raises(MDPError, match=r"non-finite reward for state 0, action 1"):
        FiniteMDP(P, R, 0.9)


@pytest.mark.parametrize("gamma", [-0.1, 1.5, float("nan")])
def test_gamma_out_of_range(gamma):
    P, R = _valid()
    with pytest.raises(MDPError, match=r"gamma must be a number in \[0, 1\]"):
        FiniteMDP(P, R, gamma)


def test_gamma_one_without_reachable_terminal():
    P, R = _valid()
    with pytest.raises(MDPError, match=r"no terminal state is reachable from state 0"):
        FiniteMDP(P, R, 1.0)
    # Terminal reachable only under one action: the model is fine, a policy may not be.
    P = np.zeros((2, 2, 2))
    P[0] = np.eye(2)  # Stay
    P[1, :, 1] = 1.0  # Go to terminal state 1
    mdp = FiniteMDP(P, np.zeros((2, 2)), 1.0, terminal=[1])
    with pytest.raises(MDPError, match=r"from state 0 \(s0\) under this policy"):
        evaluate_policy(mdp, np.array([0, 0]))
    assert evaluate_policy(mdp, np.array([1, 1])).V.tolist() == [0.0, 0.0]


def test_bad_policies():
    mdp = two_state_mdp()
    with pytest.raises(MDPError, match=r"picks action 5 in state 1"):
        evaluate_policy(mdp, np.array([0, 5]))
    with pytest.raises(MDPError, match=r"row for state 0 is not a probability distribution"):
        evaluate_policy(mdp, np.array([[0.7, 0.7], [0.5, 0.5]]))
    with pytest.raises(MDPError, match=r"shape \(2,\)"):
        evaluate_policy(mdp, np.array([0, 1, 0]))


def test_solver_argument_errors():
    mdp = two_state_mdp()
    with pytest.raises(
        UnknownNameError, match=r"unknown DP method 'value-iter'.*Did you mean 'value-iteration'"
    ):
        solve(mdp, "value-iter")
    with pytest.raises(ConfigError, match=r"tol must be a positive number"):
        value_iteration(mdp, tol=0)
    with pytest.raises(ConfigError, match=r"horizon must be a positive integer"):
        backward_induction(mdp, 0)
    with pytest.raises(ConfigError, match=r"policy-iteration does not take m"):
        solve(mdp, "policy-iteration", m=3)


def test_policy_iteration_tol_stops_early_with_an_honest_bound():
    mdp = random_mdp(300, 4, 6, seed=11, gamma=0.99)
    exact = policy_iteration(mdp)
    for tol in (1e-2, 1e-6):
        res = policy_iteration(mdp, tol=tol)
        assert res.converged and res.bound is not None and res.bound <= tol
        assert np.max(np.abs(res.V - exact.V)) <= tol


def test_non_finite_env_has_no_model():
    with pytest.raises(MDPError, match=r"CartPole-v1 does not publish an exact finite model"):
        from_env(gym.make("CartPole-v1"))
