"""Dyna-Q and TD prediction (td0, n-step-td, td-lambda) on the compiled tabular engine.

Oracles:

* the engine's model chunk takes exactly the steps of the generic Python loop
  (``TabularAgent._learn_python``) over the numpy model sampler, one kernel
  call per step: same tables, logs, counters and RNG states (a dense model
  whose rows the kernel binary-searches, and time-limited envs that truncate);
* the lean Gymnasium loops (one run and several) equal the generic loop too;
* a resume from a checkpoint taken mid-episode equals the uninterrupted run;
* Dyna-Q equals a plain Python transcription of the book's loop drawing the
  documented random numbers from a NumPy Generator (planning per run in run
  order, then epsilon-greedy), and its model holds the last outcome seen;
* the policy sampler of the prediction kernels draws the actions of
  :func:`tdlab.explore.sample_categorical` from the same uniforms.
"""

from __future__ import annotations

import copy

import gymnasium as gym
import numpy as np
import pytest
from engine_checks import assert_same_agents, epsilon_greedy_draws

import tdlab
from tdlab.explore import sample_categorical
from tdlab.tabular import kernels
from tdlab.tabular.prediction import policy_cdf, sample_action

ALGOS = {  # test id: (algorithm, hyperparameters)
    "dyna-q": ("dyna-q", {"planning_steps": 3}),
    "dyna-q-0": ("dyna-q", {"planning_steps": 0}),
    "td0": ("td0", {}),
    "n-step-td": ("n-step-td", {"n": 3}),
    "td-lambda-acc": ("td-lambda", {"lam": 0.8}),
    "td-lambda-rep": ("td-lambda", {"lam": 0.8, "trace": "replacing"}),
    "td-lambda-true": ("td-lambda", {"lam": 0.8, "trace": "true-online"}),
}


def make(key: str, env, runs: int = 1, seed: int = 0, **kw):
    name, base = ALGOS[key]
    return tdlab.make_agent(name, env, runs=runs, seed=seed, **(base | kw))


def dense_env(S: int = 20, A: int = 3, seed: int = 1):
    """A finite env whose every state reaches every other: the kernel's binary-search sampler.

    State 0 is terminal; rewards differ per (s, a, s'), without reward noise.
    """
    from tdlab.envs.base import FiniteEnv
    from tdlab.mdp import FiniteMDP

    rng = np.random.default_rng(seed)
    P = rng.random((A, S, S)) + 0.1
    P[:, :, 0] *= 3.0
    P[:, 0, :] = 0.0
    P[:, 0, 0] = 1.0
    P /= P.sum(axis=2, keepdims=True)
    start = np.r_[0.0, rng.random(S - 1)]
    mdp = FiniteMDP(
        P,
        rng.normal(size=(A, S, S)),
        gamma=0.9,
        terminal=[0],
        start=start / start.sum(),
    )
    return FiniteEnv(mdp)


def short_walk():
    return gym.make("tdlab/RandomWalk-v0", max_episode_steps=5)


def short_grid():
    return gym.make("tdlab/GridWorld-v0", max_episode_steps=10)


# ---------------------------------------------------------------------- model chunks vs the Python loop
ENVS = {
    # (not an exponential schedule: the kernels' power is an ulp off NumPy's at some counts)
    "dense-model": (dense_env, {"alpha": "linear:0.5:0.05:25"}),
    "time-limit": (None, {"alpha": "linear:0.4:0.05:30", "schedule_unit": "step"}),
}


@pytest.mark.parametrize("key", list(ALGOS))
@pytest.mark.parametrize("env_id", list(ENVS))
def test_model_chunks_equal_the_python_loop(key, env_id):
    make_env, kw = ENVS[env_id]
    if make_env is None:  # episodes that terminate and others the TimeLimit truncates
        make_env = short_grid if key.startswith("dyna") else short_walk
    if key.startswith("dyna"):
        kw = kw | {"epsilon": "linear:0.5:0.1:40"}
    env = make_env()
    a, b = make(key, env, runs=4, seed=7, **kw), make(key, env, runs=4, seed=7, **kw)
    assert type(a.batch).__name__ == "ModelBatch"
    a.learn(episodes=30)
    b._learn_python(None, 30, None)
    b._sync_rng()
    assert_same_agents(a, b)
    assert np.array_equal(a.batch.s, b.batch.s)
    assert a.batch.rng.bit_generator.state == b.batch.rng.bit_generator.state
    if env_id == "time-limit":
        ends = a.log.array()[:, 4]
        assert (ends == 10 if key.startswith("dyna") else ends == 5).any()  # some truncated
        assert (ends < (10 if key.startswith("dyna") else 5)).any()  # some terminated
    a.learn(total_steps=a.steps + 400)  # then a steps target
    b._learn_python(b.steps + 400, None, None)
    b._sync_rng()
    assert_same_agents(a, b)


@pytest.mark.parametrize("runs", [1, 3])
@pytest.mark.parametrize("key", list(ALGOS))
def test_the_gymnasium_loops_equal_the_python_loop(key, runs):
    env = short_grid if key.startswith("dyna") else short_walk
    a = make(key, env(), runs=runs, seed=2, batched=False, alpha=0.3)
    b = make(key, env(), runs=runs, seed=2, batched=False, alpha=0.3)
    assert type(a.batch).__name__ == "GymBatch"
    a.learn(episodes=20)
    b._learn_python(None, 20, None)
    assert_same_agents(a, b)


@pytest.mark.parametrize("key", ["dyna-q", "n-step-td", "td-lambda-true"])
def test_a_wrapped_step_runs_the_generic_loop_with_the_same_numbers(key):
    # Tests record transitions by wrapping algo.step; the agent then runs the
    # generic loop (the only one that calls it) and must learn the same tables.
    a = make(key, "tdlab/RandomWalk-v0", runs=3, seed=4)
    b = make(key, "tdlab/RandomWalk-v0", runs=3, seed=4)
    calls = []
    inner = b.algo.step

    def step(*args):
        calls.append(1)
        return inner(*args)

    b.algo.step = step
    a.learn(episodes=10)
    b.learn(episodes=10)
    assert len(calls) == b.steps
    assert_same_agents(a, b)


# ---------------------------------------------------------------------- resume
@pytest.mark.parametrize("batched", [True, False])
@pytest.mark.parametrize("key", list(ALGOS))
def test_resume_mid_episode_equals_the_uninterrupted_run(key, batched):
    env = "tdlab/GridWorld-v0" if key.startswith("dyna") else "tdlab/RandomWalk-v0"
    kw = {"alpha": "linear:0.5:0.05:20", "batched": batched}
    whole = make(key, env, runs=3, seed=5, **kw).learn(total_steps=700)
    first = make(key, env, runs=3, seed=5, **kw).learn(total_steps=333)
    assert (first.ep_length > 0).any()  # some run is in the middle of an episode
    fresh = make(key, env, runs=3, seed=123, **kw)
    fresh.load_state_dict(copy.deepcopy(first.state_dict()))
    fresh.learn(total_steps=700)
    assert_same_agents(whole, fresh)


# ---------------------------------------------------------------------- Dyna-Q against the book
def book_dyna_q(agent, n: int):
    """S&B 8.2's tabular Dyna-Q over the agent's arrays, drawing from ``agent.rng``.

    Returns ``(start, step)`` hooks for the generic loop. Draw order: per active
    run in run order, ``n`` pairs (observed state, then action taken there),
    then its epsilon-greedy next action (:func:`epsilon_greedy_draws`).
    """
    algo = agent.algo
    g = agent.gamma
    Q = algo.Q
    R, S, A = Q.shape
    states = [[] for _ in range(R)]
    actions = [[[] for _ in range(S)] for _ in range(R)]
    model: list[dict] = [{} for _ in range(R)]

    def update(i, x, b, r, x2, live, alpha):
        Q[i, x, b] += alpha * (r + g * live * Q[i, x2].max() - Q[i, x, b])

    def start(idx, s):
        eps = algo.current_epsilon()
        return np.array(
            [epsilon_greedy_draws(Q[i, x], eps[i], agent.rng) for i, x in zip(idx, s, strict=True)],
            dtype=int,
        )

    def step(s, a, r, s2, term, trunc, active):
        alpha, eps = algo.current_alpha(), algo.current_epsilon()
        a2 = np.array(a, dtype=int)
        for i in range(R):
            if not active[i]:
                continue
            live = 0.0 if term[i] else 1.0
            update(i, s[i], a[i], r[i], s2[i], live, alpha[i])
            if s[i] not in states[i]:
                states[i].append(int(s[i]))
            if a[i] not in actions[i][s[i]]:
                actions[i][s[i]].append(int(a[i]))
            model[i][s[i], a[i]] = (r[i], s2[i], live)
            for _ in range(n):
                x = states[i][agent.rng.integers(0, len(states[i]))]
                b = actions[i][x][agent.rng.integers(0, len(actions[i][x]))]
                update(i, x, b, *model[i][x, b], alpha[i])
            a2[i] = epsilon_greedy_draws(Q[i, s2[i]], eps[i], agent.rng)
        return a2

    return start, step


@pytest.mark.parametrize("n", [1, 5])
def test_dyna_q_equals_the_books_loop_with_the_documented_draws(n):
    kw = {"planning_steps": n, "alpha": 0.2, "epsilon": "linear:0.5:0.05:15"}
    a = tdlab.make_agent("dyna-q", short_grid(), runs=4, seed=9, **kw).learn(episodes=25)
    b = tdlab.make_agent("dyna-q", short_grid(), runs=4, seed=9, **kw)
    b.algo.start, b.algo.step = book_dyna_q(b, n)
    b._learn_python(None, 25, None)
    np.testing.assert_array_equal(a.algo.Q, b.algo.Q)
    assert np.array_equal(a.log.array()[:, :5], b.log.array()[:, :5])
    assert a.rng.bit_generator.state == b.rng.bit_generator.state


def test_dyna_q_model_holds_the_last_outcome_seen_on_a_stochastic_env():
    # FrozenLake slips: Model(S, A) must be the outcome of the last visit of (S, A).
    a = tdlab.make_agent("dyna-q", "FrozenLake-v1", runs=2, seed=0, planning_steps=2)
    last: list[dict] = [{}, {}]
    inner = a.algo.step

    def step(s, a_, r, s2, term, trunc, active):
        for i in np.flatnonzero(active):
            last[i][int(s[i]), int(a_[i])] = (float(r[i]), int(s2[i]), not term[i])
        return inner(s, a_, r, s2, term, trunc, active)

    a.algo.step = step
    a._learn_python(None, 50, None)
    algo = a.algo
    for i in range(2):
        assert int(algo.seen[i].sum()) == len(last[i]) > 10
        for (x, b), (r, x2, live) in last[i].items():
            assert algo.seen[i, x, b]
            assert (algo.model_reward[i, x, b], algo.model_next[i, x, b]) == (r, x2)
            assert algo.model_live[i, x, b] == float(live)
        seen = [x for x in range(algo.Q.shape[1]) if algo.seen[i, x].any()]
        assert sorted(algo.states_seen[i, : algo.n_states[i]].tolist()) == seen


def test_dyna_q_without_planning_is_q_learning_on_the_gymnasium_loop():
    q = tdlab.make_agent("q-learning", short_grid(), runs=1, seed=3, batched=False)
    d = tdlab.make_agent("dyna-q", short_grid(), runs=1, seed=3, batched=False, planning_steps=0)
    q.learn(episodes=30)
    d.learn(episodes=30)
    assert np.array_equal(q.algo.Q, d.algo.Q)
    assert np.array_equal(q.log.array()[:, :5], d.log.array()[:, :5])


# ---------------------------------------------------------------------- the policy sampler
def test_sample_action_draws_sample_categoricals_actions():
    from numba import njit

    @njit
    def draws(cdf, states, st):
        out = np.empty(states.size, dtype=np.int64)
        for j in range(states.size):
            out[j] = sample_action(cdf, states[j], st)
        return out

    rng = np.random.default_rng(0)
    probs = rng.random((6, 4)) ** 3
    probs[2] = [0.0, 1.0, 0.0, 0.0]  # deterministic rows and zero-probability actions
    probs[4] = [0.0, 0.0, 0.0, 1.0]
    probs /= probs.sum(axis=1, keepdims=True)
    states = rng.integers(0, 6, 5000)
    gen, ref = np.random.default_rng(1), np.random.default_rng(1)
    st = kernels.rng_state(gen)
    got = draws(policy_cdf(probs), states, st)
    assert np.array_equal(got, sample_categorical(probs[states], ref))
    kernels.set_rng_state(gen, st)
    assert gen.bit_generator.state == ref.bit_generator.state
    assert set(got[states == 2]) == {1} and set(got[states == 4]) == {3}


def test_prediction_follows_a_stochastic_policy_table():
    # A right-leaning walk, pi(right) = 0.6, evaluated exactly by DP: V = 0.37 ... 0.95
    # (the uniform policy's are 1/6 ... 5/6, at least 0.1 away everywhere).
    from tdlab.mdp import evaluate_policy, from_env

    pi = np.tile([0.4, 0.6], (7, 1))
    V_true = evaluate_policy(from_env(gym.make("tdlab/RandomWalk-v0")), pi).V
    agent = tdlab.make_agent(
        "td0",
        "tdlab/RandomWalk-v0",
        runs=10,
        seed=0,
        policy=pi.tolist(),
        v_init=0.5,
        alpha="linear:0.1:0.01:400",
    )
    agent.learn(episodes=500)
    err = np.abs(agent.algo.values().mean(axis=0) - V_true)[1:-1]
    # Measured over seeds 0-3: at most 0.026 from the truth for the mean of ten runs.
    assert err.max() < 0.05, (agent.algo.values().mean(axis=0), V_true)
    lengths = agent.log.array()[:, 4]  # the policy is stochastic: so are the episodes
    assert lengths.min() == 3 and lengths.max() > 5
