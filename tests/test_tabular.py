"""Tests of the tabular learners (tdlab.tabular).

Tiers, each with an oracle:

* exact math: the one-step special cases of the multi-step methods equal the
  one-step methods bit for bit; every multi-step and Monte Carlo update equals
  a direct, per-run transcription of the book's pseudocode replayed on the same
  recorded trajectories (terminations and truncations included);
* learning on small envs against known answers: the exact DP values of the
  random walk, Sutton & Barto's figures (6.2, 6.3, 6.4, 6.5, 8.2), and the
  DP-optimal start value on the 4x3 world and FrozenLake for every control method;
* batched (model sampler) vs sequential Gymnasium path, resume == uninterrupted,
  determinism, and one-sentence errors for bad input.

Learning tests run fixed seeds with margins a correct implementation clears
for any seed (each margin is explained where it is set); the heavy ones are
marked slow (``pytest --slow``).
"""

from __future__ import annotations

import copy

import gymnasium as gym
import numpy as np
import pytest

import tdlab
from tdlab.envs import GridWorldEnv
from tdlab.errors import ConfigError, UnknownNameError
from tdlab.explore import epsilon_greedy_probs
from tdlab.mdp import evaluate_policy, from_env, solve
from tdlab.mdp.solvers import start_value
from tdlab.tabular.mc import discounted_returns, mc_update
from tdlab.tabular.utils import format_q_table, greedy_policy_from_q, rms_error

CONTROL = [
    "sarsa",
    "expected-sarsa",
    "q-learning",
    "double-q",
    "mc-control",
    "off-policy-mc",
    "n-step-sarsa",
    "sarsa-lambda",
    "q-lambda",
    "dyna-q",
]
PREDICTION = ["mc-prediction", "td0", "n-step-td", "td-lambda"]


# ---------------------------------------------------------------------- helpers
def make(algo: str, env, runs: int = 1, seed: int = 0, **kw):
    return tdlab.make_agent(algo, env, runs=runs, seed=seed, **kw)


def record_steps(agent) -> list[dict]:
    """Record the inputs and output of every ``algo.step`` call (copies)."""
    rec: list[dict] = []
    algo = agent.algo
    inner = algo.step

    def step(s, a, r, s2, terminated, truncated, active):
        b = getattr(algo, "b_next", None)
        b = None if b is None else b.copy()  # before the step overwrites it
        a2 = inner(s, a, r, s2, terminated, truncated, active)
        rec.append(
            {
                "s": s.copy(),
                "a": np.asarray(a).copy(),
                "r": r.copy(),
                "s2": s2.copy(),
                "term": terminated.copy(),
                "trunc": truncated.copy(),
                "active": active.copy(),
                "a2": np.asarray(a2).copy(),
                "b": b,
            }
        )
        return a2

    algo.step = step
    return rec


def episodes_of(rec: list[dict], run: int) -> list[dict]:
    """Run ``run``'s episodes: S_0..S_T, A_0..A_{T-1}, R_1..R_T (R[0] unused), the
    action drawn after each step (``A2``), behaviour probabilities, and how it ended."""
    out, cur = [], None
    for x in rec:
        if not x["active"][run]:
            continue
        if cur is None:
            cur = {"S": [int(x["s"][run])], "A": [], "R": [0.0], "A2": [], "b": []}
        cur["A"].append(int(x["a"][run]))
        cur["R"].append(float(x["r"][run]))
        cur["S"].append(int(x["s2"][run]))
        cur["A2"].append(int(x["a2"][run]))
        if x["b"] is not None:
            cur["b"].append(float(x["b"][run]))
        if x["term"][run] or x["trunc"][run]:
            cur["terminated"], cur["truncated"] = bool(x["term"][run]), bool(x["trunc"][run])
            out.append(cur)
            cur = None
    assert cur is None, "learn(episodes=...) stops every run at an episode boundary"
    return out


def optimal_start_value(env, gamma: float) -> float:
    mdp = from_env(env).with_gamma(gamma)
    return start_value(mdp, solve(mdp, "policy-iteration").policy)


def greedy_rollout_length(mdp, policy, max_steps: int = 1000) -> int | None:
    """Steps the deterministic policy takes from the start to a terminal state (deterministic env)."""
    P = mdp.dense_P()
    s = int(np.argmax(mdp.start))
    for t in range(max_steps):
        if mdp.terminal[s]:
            return t
        s = int(np.argmax(P[policy[s], s]))
    return None


def short_walk(max_steps: int = 6):
    """The 5-state random walk with a TimeLimit, so that episodes both terminate and truncate."""
    return gym.make("tdlab/RandomWalk-v0", max_episode_steps=max_steps)


def short_grid(max_steps: int = 12):
    return gym.make("tdlab/GridWorld-v0", max_episode_steps=max_steps)


# ---------------------------------------------------------------------- utilities
def test_greedy_policy_from_q_breaks_ties_to_the_lowest_action():
    Q = np.array([[1.0, 1.0, 0.0], [0.0, 2.0, 2.0], [-1.0, -3.0, -0.5]])
    assert greedy_policy_from_q(Q).tolist() == [0, 1, 2]
    assert greedy_policy_from_q(np.stack([Q, -Q])).shape == (2, 3)


def test_rms_error_per_run_and_over_chosen_states():
    V_true = np.array([0.0, 0.5, 1.0, 0.0])
    est = np.array([[0.0, 0.5, 1.0, 0.0], [9.0, 1.5, 0.0, 9.0]])
    assert rms_error(est, V_true, states=[1, 2]).tolist() == [0.0, 1.0]
    mask = np.array([False, True, True, False])
    assert rms_error(est[1], V_true, states=mask) == 1.0
    assert rms_error(est, V_true)[0] == 0.0


def test_format_q_table_draws_the_grid_for_grid_worlds():
    env = gym.make("tdlab/GridWorld-v0")
    mdp = from_env(env)
    Q = np.zeros((mdp.num_states, 4))
    Q[:, 1] = 0.5  # Right everywhere
    text = format_q_table(Q, env)
    lines = text.splitlines()
    assert len(lines) == 3  # the 4x3 world's three rows
    assert "[G]" in lines[0] and "[H]" in lines[1] and "#" in lines[1]
    assert lines[2].count("→ 0.50") == 4


def test_format_q_table_is_a_state_by_action_table_otherwise():
    env = gym.make("tdlab/Chain-v0")
    Q = np.zeros((1, 6, 2))
    Q[0, 1:5, 1] = 1.0
    lines = format_q_table(Q, env).splitlines()
    assert lines[0].split() == ["state", "Left", "Right", "best"]
    assert [ln.split()[-1] for ln in lines[2:6]] == ["Right"] * 4
    assert lines[1].endswith("(terminal)") and lines[-1].endswith("(terminal)")


def test_discounted_returns_with_bootstrapped_tails():
    r = np.array([[1.0, 2.0, 3.0], [1.0, 0.0, 0.0]])
    G = discounted_returns(r, np.array([3, 1]), 0.5, tail=np.array([0.0, 10.0]))
    assert G.tolist() == [[1 + 0.5 * 2 + 0.25 * 3, 2 + 0.5 * 3, 3.0], [1 + 0.5 * 10, 0.0, 0.0]]


def test_mc_update_matches_the_books_loops():
    """First/every visit, sample averages/constant alpha, against the loop over t = T-1..0."""
    rng = np.random.default_rng(0)
    K, k, L = 3, 4, 9
    rows = np.array([0, 2, 3, 5])
    keys = rng.integers(0, K, size=(k, L))
    G = rng.normal(size=(k, L))
    lengths = np.array([9, 5, 1, 7])
    valid = np.arange(L)[None, :] < lengths[:, None]
    for first_visit in (True, False):
        for alpha in (None, np.array([0.1, 0.2, 0.3, 0.4])):
            table = rng.normal(size=(6, K))
            counts = rng.integers(1, 4, size=(6, K)).astype(float)
            want, want_n = table.copy(), counts.copy()
            for i, row in enumerate(rows):
                for t in range(lengths[i] - 1, -1, -1):
                    key = keys[i, t]
                    if first_visit and key in keys[i, :t]:
                        continue
                    if alpha is None:
                        want_n[row, key] += 1
                        want[row, key] += (G[i, t] - want[row, key]) / want_n[row, key]
                    else:
                        want[row, key] += alpha[i] * (G[i, t] - want[row, key])
            mc_update(
                table, counts if alpha is None else None, rows, keys, G, valid, first_visit, alpha
            )
            np.testing.assert_allclose(table, want, rtol=0, atol=1e-12)


# ---------------------------------------------------------------------- exact special cases
@pytest.mark.parametrize(
    ("one_step", "multi_step", "kw"),
    [
        ("sarsa", "n-step-sarsa", {"n": 1}),
        ("sarsa", "sarsa-lambda", {"lam": 0.0}),
        ("sarsa", "sarsa-lambda", {"lam": 0.0, "trace": "replacing"}),
        ("q-learning", "dyna-q", {"planning_steps": 0}),
    ],
)
def test_one_step_special_cases_equal_the_one_step_methods(one_step, multi_step, kw):
    # Same seed, same random draws: the tables and logs must be identical.
    a = make(one_step, "tdlab/GridWorld-v0", runs=8, seed=3).learn(episodes=60)
    b = make(multi_step, "tdlab/GridWorld-v0", runs=8, seed=3, **kw).learn(episodes=60)
    assert np.array_equal(a.algo.greedy_q(), b.algo.greedy_q())
    assert np.array_equal(a.log.array()[:, :5], b.log.array()[:, :5])


@pytest.mark.parametrize(
    ("algo", "kw"),
    [
        ("n-step-td", {"n": 1}),
        ("td-lambda", {"lam": 0.0}),
        ("td-lambda", {"lam": 0.0, "trace": "replacing"}),
        ("td-lambda", {"lam": 0.0, "trace": "true-online"}),
    ],
)
def test_one_step_special_cases_equal_td0(algo, kw):
    a = make("td0", short_walk(), runs=8, seed=5, alpha=0.2).learn(episodes=80)
    b = make(algo, short_walk(), runs=8, seed=5, alpha=0.2, **kw).learn(episodes=80)
    if kw.get("trace") == "true-online":  # the same values, computed in another order
        np.testing.assert_allclose(a.algo.V, b.algo.V, rtol=0, atol=1e-12)
    else:
        assert np.array_equal(a.algo.V, b.algo.V)


# ---------------------------------------------------------------------- against the book's pseudocode
def book_nstep_td(V, ep, n, alpha, gamma):
    """S&B 7.1 for one episode; updates happen in order of tau, as online."""
    S, R, T = ep["S"], ep["R"], len(ep["S"]) - 1
    for tau in range(T):
        G = sum(gamma ** (i - tau - 1) * R[i] for i in range(tau + 1, min(tau + n, T) + 1))
        if tau + n < T:
            G += gamma**n * V[S[tau + n]]
        elif ep["truncated"]:  # a time limit is not part of the MDP: bootstrap from S_T
            G += gamma ** (T - tau) * V[S[T]]
        V[S[tau]] += alpha * (G - V[S[tau]])


def book_nstep_sarsa(Q, ep, n, alpha, gamma):
    """S&B 7.2 for one episode (the actions are the recorded ones)."""
    S, A, R, T = ep["S"], ep["A"], ep["R"], len(ep["S"]) - 1
    A_T = ep["A2"][-1]
    for tau in range(T):
        G = sum(gamma ** (i - tau - 1) * R[i] for i in range(tau + 1, min(tau + n, T) + 1))
        if tau + n < T:
            G += gamma**n * Q[S[tau + n], A[tau + n]]
        elif ep["truncated"]:
            G += gamma ** (T - tau) * Q[S[T], A_T]
        Q[S[tau], A[tau]] += alpha * (G - Q[S[tau], A[tau]])


def book_td_lambda(V, ep, alpha, gamma, lam, kind):
    """S&B 12.2 (accumulating/replacing) and 12.5 (true online) with one-hot features."""
    S, R, T = ep["S"], ep["R"], len(ep["S"]) - 1
    z = np.zeros_like(V)
    v_old = 0.0
    for t in range(T):
        s, s2 = S[t], S[t + 1]
        terminal = ep["terminated"] and t + 1 == T
        v, v2 = V[s], (0.0 if terminal else V[s2])
        delta = R[t + 1] + gamma * v2 - v
        x = np.zeros_like(V)
        x[s] = 1.0
        if kind == "true-online":
            z = gamma * lam * z + (1 - alpha * gamma * lam * (z @ x)) * x
            V += alpha * (delta + v - v_old) * z - alpha * (v - v_old) * x
            v_old = v2
        else:
            z = gamma * lam * z
            z[s] = z[s] + 1 if kind == "accumulating" else 1.0
            V += alpha * delta * z


def book_trace_control(Q, ep, alpha, gamma, lam, kind, trace):
    """S&B 12.7 SARSA(lambda) and Watkins's Q(lambda) (12.10), tabular."""
    S, A, R, A2, T = ep["S"], ep["A"], ep["R"], ep["A2"], len(ep["S"]) - 1
    z = np.zeros_like(Q)
    for t in range(T):
        s, a, s2, a2 = S[t], A[t], S[t + 1], A2[t]
        terminal = ep["terminated"] and t + 1 == T
        boot = Q[s2, a2] if kind == "sarsa-lambda" else Q[s2].max()
        greedy = Q[s2, a2] >= Q[s2].max()  # A' ties for the max: A* = A'
        delta = R[t + 1] + (0.0 if terminal else gamma * boot) - Q[s, a]
        z[s, a] = z[s, a] + 1 if trace == "accumulating" else 1.0
        Q += alpha * delta * z
        z = gamma * lam * z if (kind == "sarsa-lambda" or greedy) else 0.0 * z


def book_mc(table, counts, ep, gamma, first_visit, alpha, control, tail):
    """S&B 5.1 / 5.3 / 5.4: the backward loop over t = T-1 .. 0 (tail: the bootstrapped G_T)."""
    S, A, R, T = ep["S"], ep["A"], ep["R"], len(ep["S"]) - 1
    keys = [(S[t], A[t]) if control else S[t] for t in range(T)]
    G = tail
    for t in range(T - 1, -1, -1):
        G = gamma * G + R[t + 1]
        if first_visit and keys[t] in keys[:t]:
            continue
        k = keys[t]
        if alpha is None:
            counts[k] += 1
            table[k] += (G - table[k]) / counts[k]
        else:
            table[k] += alpha * (G - table[k])


def book_off_policy_mc(Q, C, ep, gamma):
    """S&B 5.7, weighted importance sampling (target: greedy, ties to the lowest action)."""
    S, A, R, b, T = ep["S"], ep["A"], ep["R"], ep["b"], len(ep["S"]) - 1
    G = Q[S[T]].max() if ep["truncated"] else 0.0
    W = 1.0
    for t in range(T - 1, -1, -1):
        G = gamma * G + R[t + 1]
        s, a = S[t], A[t]
        C[s, a] += W
        Q[s, a] += W / C[s, a] * (G - Q[s, a])
        if a != np.argmax(Q[s]):
            break
        W /= b[t]


@pytest.mark.parametrize("n", [2, 3, 5])
def test_n_step_td_matches_the_book(n):
    agent = make("n-step-td", short_walk(), runs=4, seed=1, n=n, alpha=0.3, v_init=0.5, gamma=0.9)
    V0 = agent.algo.V.copy()
    rec = record_steps(agent)
    agent.learn(episodes=40)
    for run in range(4):
        V = V0[run].copy()
        eps = episodes_of(rec, run)
        assert any(e["truncated"] for e in eps) and any(e["terminated"] for e in eps)
        for ep in eps:
            book_nstep_td(V, ep, n, 0.3, 0.9)
        np.testing.assert_allclose(agent.algo.V[run], V, rtol=0, atol=1e-12)


@pytest.mark.parametrize("n", [2, 4])
def test_n_step_sarsa_matches_the_book(n):
    agent = make("n-step-sarsa", short_grid(), runs=4, seed=2, n=n, alpha=0.3, epsilon=0.3)
    rec = record_steps(agent)
    agent.learn(episodes=40)
    for run in range(4):
        Q = np.zeros_like(agent.algo.Q[run])
        eps = episodes_of(rec, run)
        assert any(e["truncated"] for e in eps) and any(e["terminated"] for e in eps)
        for ep in eps:
            book_nstep_sarsa(Q, ep, n, 0.3, agent.gamma)
        np.testing.assert_allclose(agent.algo.Q[run], Q, rtol=0, atol=1e-12)


@pytest.mark.parametrize("trace", ["accumulating", "replacing", "true-online"])
def test_td_lambda_matches_the_book(trace):
    agent = make(
        "td-lambda", short_walk(), runs=3, seed=4, lam=0.7, trace=trace, alpha=0.2, gamma=0.95
    )
    V0 = agent.algo.V.copy()
    rec = record_steps(agent)
    agent.learn(episodes=40)
    for run in range(3):
        V = V0[run].copy()
        for ep in episodes_of(rec, run):
            book_td_lambda(V, ep, 0.2, 0.95, 0.7, trace)
        np.testing.assert_allclose(agent.algo.V[run], V, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    ("algo", "trace"),
    [("sarsa-lambda", "accumulating"), ("sarsa-lambda", "replacing"), ("q-lambda", "accumulating")],
)
def test_trace_control_matches_the_book(algo, trace):
    agent = make(algo, short_grid(), runs=3, seed=6, lam=0.8, trace=trace, alpha=0.2, epsilon=0.3)
    rec = record_steps(agent)
    agent.learn(episodes=40)
    for run in range(3):
        Q = np.zeros_like(agent.algo.Q[run])
        eps = episodes_of(rec, run)
        assert any(e["truncated"] for e in eps)
        for ep in eps:
            book_trace_control(Q, ep, 0.2, agent.gamma, 0.8, algo, trace)
        np.testing.assert_allclose(agent.algo.Q[run], Q, rtol=0, atol=1e-12)


@pytest.mark.parametrize("first_visit", [True, False])
@pytest.mark.parametrize("alpha", [None, 0.1])
def test_mc_prediction_matches_the_book(first_visit, alpha):
    agent = make(
        "mc-prediction",
        short_walk(8),
        runs=3,
        seed=7,
        first_visit=first_visit,
        alpha=alpha,
        gamma=0.9,
    )
    rec = record_steps(agent)
    agent.learn(episodes=50)
    for run in range(3):
        V, N = np.zeros(7), np.zeros(7)
        eps = episodes_of(rec, run)
        assert any(e["truncated"] for e in eps) and any(e["terminated"] for e in eps)
        for ep in eps:
            tail = V[ep["S"][-1]] if ep["truncated"] else 0.0
            book_mc(V, N, ep, 0.9, first_visit, alpha, control=False, tail=tail)
        np.testing.assert_allclose(agent.algo.V[run], V, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "kw",
    [
        {"exploring_starts": True},
        {"exploring_starts": False, "epsilon": 0.2},
        {"exploring_starts": False, "epsilon": 0.2, "first_visit": False, "alpha": 0.1},
    ],
)
def test_mc_control_matches_the_book(kw):
    agent = make("mc-control", short_grid(), runs=3, seed=8, **kw)
    rec = record_steps(agent)
    agent.learn(episodes=50)
    S, A = agent.num_states, agent.num_actions
    for run in range(3):
        Q, N = np.zeros((S, A)), np.zeros((S, A))
        eps = episodes_of(rec, run)
        if kw["exploring_starts"]:  # every non-terminal state starts some episode
            starts = {e["S"][0] for e in eps}
            assert len(starts) > 4 and not any(agent.mdp.terminal[list(starts)])
        for ep in eps:
            q = Q[ep["S"][-1]]
            if not ep["truncated"]:
                tail = 0.0
            elif kw["exploring_starts"]:
                tail = q.max()
            else:
                tail = float(epsilon_greedy_probs(q[None], kw["epsilon"])[0] @ q)
            book_mc(Q, N, ep, agent.gamma, kw.get("first_visit", True), kw.get("alpha"), True, tail)
        np.testing.assert_allclose(agent.algo.Q[run], Q, rtol=0, atol=1e-12)


@pytest.mark.parametrize("behaviour", ["epsilon-greedy", "uniform"])
def test_off_policy_mc_matches_the_book(behaviour):
    agent = make("off-policy-mc", short_grid(), runs=3, seed=9, epsilon=0.3, behaviour=behaviour)
    rec = record_steps(agent)
    agent.learn(episodes=60)
    S, A = agent.num_states, agent.num_actions
    for run in range(3):
        Q, C = np.zeros((S, A)), np.zeros((S, A))
        eps = episodes_of(rec, run)
        if behaviour == "uniform":
            assert all(b == 0.25 for e in eps for b in e["b"])
        for ep in eps:
            book_off_policy_mc(Q, C, ep, agent.gamma)
        np.testing.assert_allclose(agent.algo.Q[run], Q, rtol=0, atol=1e-12)
        np.testing.assert_allclose(agent.algo.C[run], C, rtol=1e-12, atol=0)


def test_dyna_q_model_holds_the_observed_transitions():
    env = gym.make("tdlab/Maze-v0")  # deterministic: the learned model must be exact
    agent = make("dyna-q", env, runs=3, seed=0, planning_steps=3).learn(episodes=5)
    mdp = agent.mdp
    P, algo = mdp.dense_P(), agent.algo
    for run in range(3):
        r_, s_, a_ = np.nonzero(algo.seen[run][None])
        assert s_.size > 0
        assert np.array_equal(algo.model_next[run, s_, a_], np.argmax(P[a_, s_], axis=1))
        assert np.array_equal(algo.model_reward[run, s_, a_], mdp.R_sa[a_, s_])
        seen_states = np.flatnonzero(algo.seen[run].any(axis=1))
        assert sorted(algo.states_seen[run, : algo.n_states[run]]) == seen_states.tolist()
        assert np.array_equal(algo.n_actions[run], algo.seen[run].sum(axis=1))


@pytest.mark.slow
def test_dyna_q_planning_speeds_up_learning_on_the_dyna_maze():
    # S&B Figure 8.2: the 6x9 Dyna maze, reward 1 at the goal, gamma 0.95,
    # alpha 0.1, epsilon 0.1. Without planning, episodes 2-10 still take
    # hundreds of steps; with 50 planning steps the agent is near the 14-step
    # optimum by the third episode (the book's curves: ~20 vs ~300 steps).
    rows = [
        ".......#G",
        "..#....#.",
        "S.#....#.",
        "..#......",
        ".....#...",
        ".........",
    ]
    env = GridWorldEnv(map=rows, step_reward=0.0, goal_reward=1.0, slip=0.0)
    lengths = {}
    for n in (0, 50):
        agent = make(
            "dyna-q", env, runs=10, seed=0, gamma=0.95, alpha=0.1, epsilon=0.1, planning_steps=n
        )
        agent.learn(episodes=10)
        lengths[n] = np.nanmean(agent.log.lengths_matrix(10, 10)[:, 2:])
    assert lengths[50] < 40 < 100 < lengths[0], lengths


# ---------------------------------------------------------------------- learning: known answers
def test_q_learning_learns_right_everywhere_on_the_chain():
    agent = make("q-learning", "tdlab/Chain-v0", runs=5, seed=1, alpha=0.5).learn(episodes=200)
    assert (agent.greedy_policy()[:, 1:-1] == 1).all()
    text = format_q_table(agent.algo.Q, agent.env)
    assert [line.split()[-1] for line in text.splitlines()[2:6]] == ["Right"] * 4


def random_walk_truth():
    env = gym.make("tdlab/RandomWalk-v0")
    mdp = from_env(env)
    V = evaluate_policy(mdp, np.full((mdp.num_states, mdp.num_actions), 0.5)).V
    return mdp, V


def test_random_walk_exact_values_are_k_over_6():
    _, V = random_walk_truth()
    np.testing.assert_allclose(V, [0, 1 / 6, 2 / 6, 3 / 6, 4 / 6, 5 / 6, 0], atol=1e-12)


@pytest.mark.parametrize(
    ("algo", "kw"),
    [
        ("mc-prediction", {}),  # sample averages: converges with no step size to tune
        ("mc-prediction", {"first_visit": False}),
        ("td0", {"alpha": "linear:0.1:0.01:500"}),
        ("n-step-td", {"n": 3, "alpha": "linear:0.1:0.01:500"}),
        ("td-lambda", {"lam": 0.8, "alpha": "linear:0.1:0.01:500"}),
        ("td-lambda", {"lam": 0.8, "trace": "replacing", "alpha": "linear:0.1:0.01:500"}),
        ("td-lambda", {"lam": 0.8, "trace": "true-online", "alpha": "linear:0.1:0.01:500"}),
    ],
)
def test_prediction_converges_to_the_dp_values_on_the_random_walk(algo, kw):
    mdp, V_true = random_walk_truth()
    agent = make(algo, "tdlab/RandomWalk-v0", runs=20, seed=0, v_init=0.5, **kw).learn(episodes=600)
    err = rms_error(agent.algo.values(), V_true, states=~mdp.terminal)
    # After 600 episodes a run's RMS error is a few hundredths (the step size
    # ends at 0.01; sample averages of ~1000 returns per state, return std ~0.5,
    # give ~0.02); 0.06 leaves room for a bad seed, while the initial error
    # (v_init 0.5) is 0.24 and a wrong target would stall well above it.
    assert np.median(err) < 0.06, err
    np.testing.assert_allclose(agent.algo.values().mean(axis=0), V_true, atol=0.03)


def test_td_beats_monte_carlo_on_the_random_walk():
    # S&B Example 6.2 / Figure 6.2: RMS error over the 5 states, averaged over
    # 100 runs, after 100 episodes, V initialized to 0.5. The book's curves:
    # TD(alpha=0.05) ~0.05 and TD(0.1) ~0.07 beat every MC step size (best
    # ~0.08, alpha 0.03-0.04; alpha 0.02 ~0.1).
    mdp, V_true = random_walk_truth()
    live = ~mdp.terminal

    def rms(algo, alpha):
        agent = make(algo, "tdlab/RandomWalk-v0", runs=100, seed=0, alpha=alpha, v_init=0.5)
        agent.learn(episodes=100)
        return float(rms_error(agent.algo.values(), V_true, states=live).mean())

    td = {a: rms("td0", a) for a in (0.05, 0.1)}
    mc = {a: rms("mc-prediction", a) for a in (0.01, 0.02, 0.03, 0.04)}
    # The mean of 100 per-run errors has a standard error of ~0.002-0.003, so
    # these margins (>= 0.015) are many standard errors wide.
    assert td[0.05] < 0.8 * min(mc.values()), (td, mc)
    assert td[0.1] < mc[0.02] - 0.015, (td, mc)
    assert 0.02 < td[0.05] < 0.06 and 0.05 < mc[0.02] < 0.12, (td, mc)  # the book's scale


def test_maximization_bias_double_q_goes_left_far_less_often():
    # S&B Figure 6.5: epsilon 0.1, alpha 0.1, gamma 1, 300 episodes. An
    # episode went "left" when it lasted two steps (A -> B -> end).
    left = {}
    for algo in ("q-learning", "double-q"):
        agent = make(
            algo, "tdlab/MaximizationBias-v0", runs=2000, seed=0, alpha=0.1, epsilon=0.1, gamma=1.0
        )
        agent.learn(episodes=300)
        left[algo] = (agent.log.lengths_matrix(2000, 300) == 2).mean(axis=0)
    q, dq = left["q-learning"], left["double-q"]
    # Ties at the start: both pick left half the time (the env keeps the book's
    # odds, see MaximizationBiasEnv); 2000 runs give a standard error of ~0.011.
    assert abs(q[0] - 0.5) < 0.05 and abs(dq[0] - 0.5) < 0.05
    # Q-learning is lured left early (book: ~0.7 around episode 10; here the
    # max over five left copies in A makes it stronger), Double Q is not.
    assert q[5:50].mean() > 0.6 and q[5:50].mean() > dq[5:50].mean() + 0.2
    # From episode 100 on, Double Q is close to the epsilon-greedy optimum
    # epsilon / 2 = 0.05; Q-learning is still far above it.
    assert dq[100:].mean() < 0.1 and q[100:].mean() > 2 * dq[100:].mean()


@pytest.mark.slow
def test_cliff_walking_sarsa_walks_safe_q_learning_learns_the_edge():
    # S&B Example 6.6 / Figure 6.4: epsilon 0.1, alpha 0.5. The book's online
    # returns: SARSA ~ -25, Q-learning ~ -50 (it walks the cliff edge and falls
    # now and then), while Q-learning's greedy policy is the optimal edge path.
    mean, agents = {}, {}
    for algo in ("sarsa", "q-learning"):
        agent = make(algo, "tdlab/CliffWalking-v0", runs=50, seed=0, alpha=0.5, epsilon=0.1)
        agent.learn(episodes=500)
        mean[algo] = agent.log.returns_matrix(50, 500)[:, 100:].mean()
        agents[algo] = agent
    assert -35 < mean["sarsa"] < -20 and -60 < mean["q-learning"] < -40, mean
    assert mean["sarsa"] > mean["q-learning"] + 15, mean
    mdp = agents["q-learning"].mdp.with_gamma(1.0)
    assert optimal_start_value(agents["q-learning"].env, 1.0) == pytest.approx(-13.0)
    v = agents["q-learning"].exact_greedy_values()
    assert np.mean(v == -13.0) >= 0.9, v  # 50/50 runs in practice
    assert start_value(mdp, agents["q-learning"].greedy_policy()[0]) == -13.0


@pytest.mark.slow
def test_windy_gridworld_sarsa_finds_the_15_step_path():
    # S&B Example 6.5 / Figure 6.3: alpha 0.5, epsilon 0.1; 170 episodes take
    # about 8,000 time steps.
    agent = make("sarsa", "tdlab/WindyGridWorld-v0", runs=20, seed=0, alpha=0.5, epsilon=0.1)
    agent.learn(episodes=170)
    steps_170 = np.nansum(agent.log.lengths_matrix(20, 170)) / 20
    assert 7000 < steps_170 < 9500, steps_170
    # With alpha fixed at 0.5 the greedy policy keeps flickering (a loop now and
    # then); annealing alpha from the book's 0.5 to 0.05 (epsilon stays 0.1)
    # lets it settle on the optimum: 15 steps, start value -15 (the step into the
    # goal pays -1 too, Example 6.5).
    agent = make(
        "sarsa",
        "tdlab/WindyGridWorld-v0",
        runs=20,
        seed=0,
        alpha="linear:0.5:0.05:500",
        epsilon=0.1,
    )
    agent.learn(episodes=500)
    assert optimal_start_value(agent.env, 1.0) == -15.0
    v = agent.exact_greedy_values()
    assert np.median(v) == -15.0 and np.mean(v == -15.0) >= 0.8, v  # 19-20/20 in practice
    best = int(np.flatnonzero(v == -15.0)[0])
    assert greedy_rollout_length(agent.mdp, agent.greedy_policy()[best]) == 15


# Learning settings per algorithm: the step size anneals from a fast start, and
# epsilon decays so that the on-policy methods (whose greedy policy improves on
# the epsilon-greedy policy they evaluate) end near the optimum of the problem
# itself. Monte Carlo control uses a constant alpha (sample averages keep the
# returns of early, bad policies for ever); off-policy MC keeps a fixed small
# epsilon: weighted importance sampling never forgets, so episodes of a
# near-uniform early behaviour (W growing 4x per step) would dominate C(s, a),
# and a larger epsilon makes the greedy tails it learns from shorter.
GRID_DECAY = {"alpha": "linear:0.5:0.05:1000", "epsilon": "linear:0.5:0.01:800"}
GRID_SETTINGS = {
    **{algo: (1000, GRID_DECAY) for algo in CONTROL},
    "mc-control": (1000, {"alpha": 0.05, "epsilon": "linear:0.5:0.01:800"}),
    "off-policy-mc": (2000, {"epsilon": 0.1}),
    "dyna-q": (1000, {"alpha": "linear:0.1:0.01:1000", "epsilon": "linear:0.5:0.01:800"}),
}


@pytest.mark.slow
@pytest.mark.parametrize("algo", CONTROL)
def test_control_reaches_the_dp_optimum_on_the_4x3_world(algo):
    # Russell & Norvig's 4x3 world (slip 0.1, -0.04 a step, gamma 1): V*(start)
    # = 0.745. Tolerance 0.05: policies within it all take the safe route up the
    # left column and along the top; they differ only in states off that route
    # (e.g. the famous near-tie next to the hole costs 0.013), whose Q values
    # 1000 episodes estimate from few, noisy visits. The next policies down
    # (the bottom route past the hole, a detour into walls) are worth <= 0.55,
    # and a policy that can loop for ever is worth -inf. The median of 20 runs
    # must be within it (measured over seeds 0-2: medians 0.719-0.745; 16-20
    # runs within for the TD methods, 11-17 for Dyna-Q and off-policy MC).
    episodes, kw = GRID_SETTINGS[algo]
    agent = make(algo, "tdlab/GridWorld-v0", runs=20, seed=0, **kw).learn(episodes=episodes)
    best = optimal_start_value(agent.env, 1.0)
    assert best == pytest.approx(0.7453, abs=1e-4)
    v = agent.exact_greedy_values()
    assert np.median(v) >= best - 0.05, np.round(v, 3)


FROZEN_DECAY = {"alpha": "linear:0.5:0.05:2000", "epsilon": "linear:1:0.05:1500"}
FROZEN_SETTINGS = {
    "sarsa": (2000, FROZEN_DECAY),
    "expected-sarsa": (2000, FROZEN_DECAY),
    "q-learning": (2000, FROZEN_DECAY),
    # Each of Double Q's tables gets half the updates: a gentler, longer anneal.
    "double-q": (4000, {"alpha": "linear:0.3:0.03:4000", "epsilon": "linear:1:0.05:3000"}),
    "mc-control": (3000, {"exploring_starts": True, "alpha": 0.05}),
    "n-step-sarsa": (
        3000,
        {"n": 2, "alpha": "linear:0.5:0.02:3000", "epsilon": "linear:1:0.05:2000"},
    ),
    "sarsa-lambda": (
        3000,
        {"lam": 0.5, "alpha": "linear:0.2:0.02:3000", "epsilon": "linear:1:0.05:2000"},
    ),
    "q-lambda": (
        2000,
        {"lam": 0.5, "alpha": "linear:0.2:0.02:2000", "epsilon": "linear:1:0.05:1500"},
    ),
    # Dyna-Q's model is deterministic (the last outcome seen): on the slippery
    # lake a small, decaying alpha averages planning over the outcomes seen.
    "dyna-q": (
        4000,
        {"planning_steps": 1, "alpha": "linear:0.1:0.005:4000", "epsilon": "linear:1:0.05:3000"},
    ),
}


@pytest.mark.slow
@pytest.mark.parametrize("algo", sorted(FROZEN_SETTINGS))
def test_control_reaches_the_dp_optimum_on_frozen_lake(algo):
    # Gymnasium's FrozenLake-v1 (slippery 4x4), gamma 0.99: V*(start) = 0.542
    # (the DP optimum ignores the 100-step TimeLimit; the learners bootstrap at
    # truncation, so they estimate the same infinite-horizon values). Tolerance
    # 0.05: one-state deviations from the optimal policy cost 0.0-0.025 (near
    # ties a few thousand slippery episodes cannot resolve), while policies that
    # walk along a hole or the wrong corridor are worth <= 0.49. The median of
    # 20 runs must be within it (measured over seeds 0-2: medians 0.526-0.542,
    # 12-20 runs within; the TD methods 16-20, Dyna-Q and MC control 12-17).
    #
    # off-policy-mc is left out: it learns Q(s, a) only from the tails of
    # episodes that follow the greedy target policy to the end. FrozenLake's
    # good paths are ~40 slippery steps long, so at epsilon 0.1 about
    # 0.925^40 = 4% of episodes carry information about the start state, and
    # weighted importance sampling averages them with every earlier return of a
    # worse target policy (C never forgets). Measured: median 0.06 after 3000
    # episodes, 0.12 after 10,000 (the optimum is 0.54); its correctness is
    # covered by test_off_policy_mc_matches_the_book and the 4x3 world.
    episodes, kw = FROZEN_SETTINGS[algo]
    agent = make(algo, "FrozenLake-v1", runs=20, seed=0, gamma=0.99, **kw).learn(episodes=episodes)
    best = optimal_start_value(agent.env, 0.99)
    assert best == pytest.approx(0.542, abs=1e-3)
    v = agent.exact_greedy_values()
    assert np.median(v) >= best - 0.05, np.round(v, 3)


@pytest.mark.slow
def test_batched_and_gymnasium_paths_give_the_same_statistics():
    # Q-learning on the 4x3 world, 200 runs of 40 episodes each way: the mean
    # return per episode must agree within 4 standard errors of the difference.
    means, ses = [], []
    for batched in (True, False):
        agent = make("q-learning", "tdlab/GridWorld-v0", runs=200, seed=0, batched=batched)
        assert type(agent.batch).__name__ == ("ModelBatch" if batched else "GymBatch")
        agent.learn(episodes=40)
        per_run = agent.log.returns_matrix(200, 40).mean(axis=1)
        means.append(per_run.mean())
        ses.append(per_run.std(ddof=1) / np.sqrt(per_run.size))
    assert abs(means[0] - means[1]) < 4 * np.hypot(*ses), (means, ses)


# ---------------------------------------------------------------------- state: resume, determinism
RESUME_ENV = {algo: "tdlab/GridWorld-v0" for algo in CONTROL} | {
    algo: "tdlab/RandomWalk-v0" for algo in PREDICTION
}
RESUME_KW = {
    "mc-control": {"exploring_starts": True},
    "n-step-sarsa": {"n": 3},
    "n-step-td": {"n": 3},
    "td-lambda": {"trace": "true-online"},
    "dyna-q": {"planning_steps": 3},
    "mc-prediction": {"alpha": 0.05},
}


@pytest.mark.parametrize("algo", CONTROL + PREDICTION)
def test_resume_equals_uninterrupted(algo):
    env_id, kw = RESUME_ENV[algo], RESUME_KW.get(algo, {})
    whole = make(algo, env_id, runs=4, seed=11, **kw).learn(episodes=30)

    seen = []

    def stop_midway(agent, rows):
        seen.append(len(rows))
        return sum(seen) < 50  # stops with some runs in the middle of an episode

    first = make(algo, env_id, runs=4, seed=11, **kw).learn(episodes=30, callback=stop_midway)
    assert first.episodes.sum() < 4 * 30
    state = copy.deepcopy(first.state_dict())
    fresh = make(algo, env_id, runs=4, seed=99, **kw)  # the state dict brings every RNG state
    fresh.load_state_dict(state)
    fresh.learn(episodes=30)

    a, b = whole.algo.tables(), fresh.algo.tables()
    assert a.keys() == b.keys()
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    assert np.array_equal(whole.log.array()[:, :5], fresh.log.array()[:, :5])
    assert whole.steps == fresh.steps


@pytest.mark.parametrize("algo", CONTROL + PREDICTION)
def test_same_seed_same_result_other_seed_other_result(algo):
    env_id, kw = RESUME_ENV[algo], RESUME_KW.get(algo, {})

    def run(seed):
        agent = make(algo, env_id, runs=3, seed=seed, **kw).learn(episodes=15)
        return agent.algo.greedy_q() if algo in CONTROL else agent.algo.values(), agent.log.array()

    (t1, log1), (t2, log2), (t3, log3) = run(1), run(1), run(2)
    assert np.array_equal(t1, t2) and np.array_equal(log1[:, :5], log2[:, :5])
    assert not np.array_equal(t1, t3) or not np.array_equal(log1[:, :5], log3[:, :5])


def test_waiting_runs_do_not_learn_or_record():
    # With an episode target, runs that are done wait at the start of their next
    # episode while the others finish; nothing of them may change meanwhile.
    agent = make("n-step-sarsa", "tdlab/GridWorld-v0", runs=6, seed=0, n=3).learn(episodes=10)
    assert (agent.algo.buf.t == 0).all()
    agent = make("mc-control", "tdlab/GridWorld-v0", runs=6, seed=0).learn(episodes=10)
    assert (agent.algo.buf.length == 0).all()
    agent = make("td-lambda", "tdlab/RandomWalk-v0", runs=6, seed=0, trace="true-online")
    agent.learn(episodes=10)
    assert (agent.algo.z == 0).all() and (agent.algo.v_old == 0).all()


def test_prediction_agents_expose_values_and_a_lookahead_policy():
    mdp, V_true = random_walk_truth()
    agent = make("td0", "tdlab/RandomWalk-v0", runs=2, seed=0, alpha=0.1)
    agent.algo.V[...] = V_true
    Q = agent.algo.greedy_q()
    assert Q.shape == (2, 7, 2) and agent.algo.values().shape == (2, 7)
    np.testing.assert_allclose(Q[0, 1:-1, 1] - Q[0, 1:-1, 0], 1 / 3)  # right is better
    assert (agent.greedy_policy()[:, 1:-1] == 1).all()


def test_prediction_follows_a_given_deterministic_policy():
    # "Always right" on the walk: every episode is 3 steps from C and V = 1 everywhere.
    agent = make("td0", "tdlab/RandomWalk-v0", runs=2, seed=0, alpha=0.5, policy=[1] * 7)
    agent.learn(episodes=40)
    assert (agent.log.array()[:, 4] == 3).all()
    np.testing.assert_allclose(agent.algo.values()[:, 3:6], 1.0, atol=1e-6)


# ---------------------------------------------------------------------- errors
@pytest.mark.parametrize(
    ("algo", "kw", "needle"),
    [
        ("sarsa", {"alpha": 0}, "alpha must lie in (0, 1]"),
        ("td0", {"alpha": -0.1}, "alpha must lie in (0, 1]"),
        ("mc-control", {"alpha": 1.5}, "alpha must lie in (0, 1]"),
        ("td-lambda", {"lam": 1.5}, "lam must lie in [0, 1]"),
        ("sarsa-lambda", {"lam": -0.1}, "lam must lie in [0, 1]"),
        ("n-step-sarsa", {"n": 0}, "n must be a positive integer"),
        ("n-step-td", {"n": 2.5}, "n must be a positive integer"),
        ("dyna-q", {"planning_steps": -1}, "planning_steps must be a non-negative integer"),
        ("td-lambda", {"trace": "dutch"}, "trace must be one of"),
        ("q-lambda", {"trace": "true-online"}, "trace must be one of"),
        ("mc-prediction", {"first_visit": "yes"}, "first_visit must be True or False"),
        ("off-policy-mc", {"behaviour": "greedy"}, "behaviour must be one of"),
        ("off-policy-mc", {"epsilon": 0.0}, "epsilon must lie in (0, 1]"),
        ("off-policy-mc", {"alpha": 0.1}, "off-policy-mc has no hyperparameter 'alpha'"),
        ("td0", {"epsilon": 0.1}, "td0 has no hyperparameter 'epsilon'"),
        ("sarsa", {"lambda": 0.9}, "sarsa has no hyperparameter 'lambda'"),
        ("td0", {"policy": "greedy"}, "policy must be 'uniform'"),
        ("td0", {"policy": [0, 1]}, "policy must have shape (S, A) = (7, 2)"),
        ("td0", {"policy": [[0.5, 0.6]] * 7}, "policy row 0 is not a probability distribution"),
        ("td0", {"gamma": 2}, "gamma must lie in [0, 1]"),
    ],
)
def test_bad_hyperparameters_give_one_clear_sentence(algo, kw, needle):
    with pytest.raises(ConfigError) as info:
        make(algo, "tdlab/RandomWalk-v0", **kw)
    msg = str(info.value)
    assert needle in msg and "\n" not in msg and msg.rstrip().endswith((".", "?")), msg


def test_unknown_algorithm_names_the_valid_ones():
    with pytest.raises(UnknownNameError, match="unknown algorithm 'sarsa-lamda'.*sarsa-lambda"):
        tdlab.make_agent("sarsa-lamda", "tdlab/Chain-v0")


def test_continuous_observations_are_refused():
    with pytest.raises(ConfigError, match="Discrete observation space"):
        tdlab.make_agent("q-learning", "CartPole-v1")
    with pytest.raises(ConfigError, match="Discrete observation space"):
        tdlab.make_agent("td-lambda", "CartPole-v1")


def test_exploring_starts_need_the_model():
    with pytest.raises(ConfigError, match="exploring starts need the env's exact model"):
        tdlab.make_agent("mc-control", "tdlab/GridWorld-v0", exploring_starts=True, batched=False)


# ---------------------------------------------------------------------- compiled kernels
def test_kernel_rng_draws_numpys_pcg64_numbers():
    # The kernels re-implement PCG64 and NumPy's random() / integers(0, n): the
    # same numbers in the same order, and the state goes back into the Generator.
    from numba import njit

    from tdlab.tabular import kernels

    @njit
    def draws(st, n, k):
        u = np.empty(n)
        x = np.empty(n, dtype=np.int64)
        for i in range(n):
            u[i] = kernels.random(st)
        for i in range(n):
            x[i] = kernels.integers(st, k)
        return u, x

    for seed, k in ((0, 4), (1, 10), (2, 1), (3, 7)):
        gen, ref = np.random.default_rng(seed), np.random.default_rng(seed)
        st = kernels.rng_state(gen)
        for n in (1, 3, 1000):  # odd counts leave PCG64's 32-bit half buffered
            u, x = draws(st, n, k)
            assert np.array_equal(u, ref.random(n)) and np.array_equal(x, ref.integers(0, k, n))
        kernels.set_rng_state(gen, st)
        assert gen.bit_generator.state == ref.bit_generator.state
        assert np.array_equal(gen.random(5), ref.random(5))


def test_kernel_normals_are_numpys_standard_normal():
    # NumPy's ziggurat on the PCG64 state: the numbers Generator.standard_normal draws
    # (n = 200,000 reaches the rare tail and wedge branches), and the state goes back.
    from numba import njit

    from tdlab.tabular import kernels

    @njit
    def draws(st, n):
        out = np.empty(n)
        for i in range(n):
            out[i] = kernels.normal(st)
        return out

    for seed in (0, 1, 2):
        gen, ref = np.random.default_rng(seed), np.random.default_rng(seed)
        st = kernels.rng_state(gen)
        for n in (1, 5, 200_000):
            assert np.array_equal(draws(st, n), ref.standard_normal(n))
        kernels.set_rng_state(gen, st)
        assert gen.bit_generator.state == ref.bit_generator.state


def _dense_env(S: int = 24, A: int = 3, seed: int = 0):
    # Every state reaches every other one: more successors than the padded
    # sampler table takes, so the kernel's binary search runs.
    from tdlab.envs.base import FiniteEnv
    from tdlab.mdp import FiniteMDP

    rng = np.random.default_rng(seed)
    P = rng.random((A, S, S)) + 0.05
    P[:, :, 0] *= 4.0  # state 0 is terminal and often reached
    P /= P.sum(axis=2, keepdims=True)
    P[:, 0, :] = 0.0
    P[:, 0, 0] = 1.0
    start = rng.random(S)
    start[0] = 0.0
    mdp = FiniteMDP(
        P, rng.normal(size=(A, S, S)), gamma=0.9, terminal=[0], start=start / start.sum()
    )
    return FiniteEnv(mdp)


@pytest.mark.parametrize("algo", ["sarsa", "expected-sarsa", "q-learning", "double-q"])
@pytest.mark.parametrize(
    ("env", "kw"),
    [
        ("FrozenLake-v1", {"epsilon": "linear:0.6:0.05:30", "alpha": "exp:0.5:0.99:0.05"}),
        ("tdlab/GridWorld-v0", {"schedule_unit": "step", "epsilon": "linear:0.5:0.1:300"}),
        (_dense_env, {"q_init": 1.0}),
    ],
    ids=["frozen-lake", "grid-step-schedule", "dense-model"],
)
def test_compiled_chunks_equal_the_python_loop(algo, env, kw):
    # The kernel's chunk (its sampler, resets, schedules, bookkeeping and RNG)
    # must take exactly the steps the Python loop takes with the numpy model
    # sampler and one kernel call per step: same tables, same episodes.
    env = env() if callable(env) else env
    a = make(algo, env, runs=5, seed=4, **kw)
    b = make(algo, env, runs=5, seed=4, **kw)
    a.learn(episodes=25)
    b._learn_python(None, 25, None)
    b._sync_rng()
    for key, table in a.algo.tables().items():
        assert np.array_equal(table, b.algo.tables()[key]), key
    assert np.array_equal(a.log.array()[:, :5], b.log.array()[:, :5])
    assert a.steps == b.steps and np.array_equal(a.batch.s, b.batch.s)
    assert a.rng.bit_generator.state == b.rng.bit_generator.state
    assert a.batch.rng.bit_generator.state == b.batch.rng.bit_generator.state
    a.learn(total_steps=a.steps + 300)  # then a steps target, in one chunk
    b._learn_python(b.steps + 300, None, None)
    assert np.array_equal(a.algo.greedy_q(), b.algo.greedy_q())


def test_a_callback_sees_every_step_that_finished_episodes():
    # With a callback the kernel stops after each step that finished an
    # episode, so the callback sees what it sees on the Python loop.
    seen_a, seen_b = [], []
    a = make("q-learning", "tdlab/GridWorld-v0", runs=3, seed=1)
    b = make("q-learning", "tdlab/GridWorld-v0", runs=3, seed=1)
    a.learn(episodes=20, callback=lambda ag, rows: seen_a.append((ag.steps, rows[:, :5].copy())))
    b._learn_python(None, 20, lambda ag, rows: seen_b.append((ag.steps, rows[:, :5].copy())))
    assert len(seen_a) == len(seen_b) > 20
    for (sa, ra), (sb, rb) in zip(seen_a, seen_b, strict=True):
        assert sa == sb and np.array_equal(ra, rb)


@pytest.mark.parametrize("runs", [1, 3])
@pytest.mark.parametrize("algo", ["sarsa", "double-q"])
def test_the_gymnasium_loop_of_compiled_algorithms_equals_the_python_loop(algo, runs):
    # The lean loops on Gymnasium envs take the steps and draws of the generic loop.
    a = make(algo, "tdlab/GridWorld-v0", runs=runs, seed=2, batched=False)
    b = make(algo, "tdlab/GridWorld-v0", runs=runs, seed=2, batched=False)
    a.learn(episodes=15)
    b._learn_python(None, 15, None)
    assert np.array_equal(a.algo.greedy_q(), b.algo.greedy_q())
    assert np.array_equal(a.log.array()[:, :5], b.log.array()[:, :5]) and a.steps == b.steps
