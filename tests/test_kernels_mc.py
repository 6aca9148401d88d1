"""Monte Carlo prediction and control (tdlab.tabular.mc) on the compiled tabular engine.

Oracles:

* the engine's model chunk takes exactly the steps of the generic Python loop
  (``TabularAgent._learn_python``) over the numpy model sampler, one kernel
  call per step: same tables, buffers, logs, counters and RNG states, on a
  dense model whose rows the kernel binary-searches and on time-limited envs
  whose episodes both terminate and truncate, for every variant (first/every
  visit, sample averages/constant alpha, exploring starts/epsilon-soft,
  epsilon-greedy/uniform behaviour, ordinary/weighted importance sampling,
  a fixed start state);
* the lean Gymnasium loops (one run and several) equal the generic loop too;
* buffers that outgrow their capacity are doubled and nothing changes;
* a resume from a checkpoint taken mid-episode equals the uninterrupted run;
* exploring starts draw the documented numbers: start states
  ``es_states[integers(K)]`` run by run, then first actions ``integers(A)``,
  from the agent's generator, so the distribution is uniform over the allowed
  states and actions.
"""

from __future__ import annotations

import copy

import gymnasium as gym
import numpy as np
import pytest
from engine_checks import assert_same_agents

import tdlab
from tdlab.errors import ConfigError
from tdlab.mdp import from_env

VARIANTS = {  # test id: (algorithm, hyperparameters)
    "pred-first-avg": ("mc-prediction", {}),
    "pred-every-alpha": ("mc-prediction", {"first_visit": False, "alpha": "linear:0.5:0.05:30"}),
    "es": ("mc-control", {"exploring_starts": True}),
    "es-every-alpha": (
        "mc-control",
        {"exploring_starts": True, "first_visit": False, "alpha": 0.2},
    ),
    "soft": ("mc-control", {"epsilon": "linear:0.6:0.1:30"}),
    "soft-every-alpha": ("mc-control", {"epsilon": 0.3, "first_visit": False, "alpha": 0.1}),
    "off-eps": ("off-policy-mc", {"epsilon": "linear:0.9:0.2:30"}),
    "off-uniform": ("off-policy-mc", {"behaviour": "uniform"}),
    "is-weighted": ("off-policy-mc-prediction", {}),
    "is-ordinary-every": (
        "off-policy-mc-prediction",
        {"weighting": "ordinary", "first_visit": False},
    ),
}
NEEDS_MODEL = {"es", "es-every-alpha"}


def kwargs(key: str, env) -> dict:
    name, kw = VARIANTS[key]
    kw = dict(kw)
    if name == "off-policy-mc-prediction":
        # A target that mostly takes action 0, a behaviour that mostly does not.
        S, A = env.observation_space.n, env.action_space.n
        pi = np.full((S, A), 0.2 / (A - 1))
        pi[:, 0] = 0.8
        b = np.full((S, A), 0.6 / (A - 1))
        b[:, 0] = 0.4
        kw |= {"policy": pi.tolist(), "behaviour": b.tolist()}
    return kw


def make(key: str, env, runs: int = 1, seed: int = 0, **kw):
    name = VARIANTS[key][0]
    return tdlab.make_agent(name, env, runs=runs, seed=seed, **(kwargs(key, env) | kw))


def dense_env(S: int = 16, A: int = 3, seed: int = 3):
    """Every state reaches every other (the binary-search sampler); state 0 is terminal."""
    from tdlab.envs.base import FiniteEnv
    from tdlab.mdp import FiniteMDP

    rng = np.random.default_rng(seed)
    P = rng.random((A, S, S)) + 0.1
    P[:, :, 0] *= 2.0
    P[:, 0, :] = 0.0
    P[:, 0, 0] = 1.0
    P /= P.sum(axis=2, keepdims=True)
    start = np.r_[0.0, rng.random(S - 1)]
    mdp = FiniteMDP(
        P, rng.normal(size=(A, S, S)), gamma=0.9, terminal=[0], start=start / start.sum()
    )
    return FiniteEnv(mdp)


def short_walk():
    return gym.make("tdlab/RandomWalk-v0", max_episode_steps=6)


def short_grid():
    return gym.make("tdlab/GridWorld-v0", max_episode_steps=12)


def prediction(key: str) -> bool:
    return VARIANTS[key][0] in ("mc-prediction", "off-policy-mc-prediction")


# ---------------------------------------------------------------------- model chunks vs the Python loop
@pytest.mark.parametrize("key", list(VARIANTS))
@pytest.mark.parametrize("env_id", ["dense-model", "time-limit"])
def test_model_chunks_equal_the_python_loop(key, env_id):
    if env_id == "dense-model":
        env = dense_env()
    else:  # episodes that terminate and others the TimeLimit truncates
        env = short_walk() if prediction(key) else short_grid()
    a, b = make(key, env, runs=4, seed=5), make(key, env, runs=4, seed=5)
    assert type(a.batch).__name__ == "ModelBatch" and a.algo.compiled
    a.learn(episodes=30)
    b._learn_python(None, 30, None)
    b._sync_rng()
    assert_same_agents(a, b)
    assert np.array_equal(a.batch.s, b.batch.s)
    assert a.batch.rng.bit_generator.state == b.batch.rng.bit_generator.state
    if env_id == "time-limit":
        limit = 6 if prediction(key) else 12
        ends = a.log.array()[:, 4]
        assert (ends == limit).any() and (ends < limit).any()  # truncations and terminations
    a.learn(total_steps=a.steps + 300)  # then a steps target, ending mid-episode
    b._learn_python(b.steps + 300, None, None)
    b._sync_rng()
    assert_same_agents(a, b)
    assert (a.algo._occ == 0).all()  # the first-visit counts are back to zero


@pytest.mark.parametrize("runs", [1, 3])
@pytest.mark.parametrize("key", sorted(set(VARIANTS) - NEEDS_MODEL))
def test_the_gymnasium_loops_equal_the_python_loop(key, runs):
    env = short_walk if prediction(key) else short_grid
    a = make(key, env(), runs=runs, seed=2, batched=False)
    b = make(key, env(), runs=runs, seed=2, batched=False)
    assert type(a.batch).__name__ == "GymBatch"
    a.learn(episodes=20)
    b._learn_python(None, 20, None)
    assert_same_agents(a, b)


@pytest.mark.parametrize(("batched", "runs"), [(True, 3), (False, 1), (False, 3)])
def test_buffers_double_when_episodes_outgrow_them(batched, runs):
    # A uniform behaviour on the 4x3 world under a 300-step limit: episodes run past 64 steps.
    env = gym.make("tdlab/GridWorld-v0", max_episode_steps=300)
    kw = {"behaviour": "uniform", "batched": batched}
    a = tdlab.make_agent("off-policy-mc", env, runs=runs, seed=1, **kw)
    b = tdlab.make_agent("off-policy-mc", env, runs=runs, seed=1, **kw)
    a.learn(episodes=40)
    b._learn_python(None, 40, None)
    b._sync_rng()
    assert a.log.array()[:, 4].max() > 64
    assert a.algo.buf.capacity >= 128 and a.algo.kstate.ep_i.shape[2] == a.algo.buf.capacity
    assert_same_agents(a, b)


def test_a_wrapped_step_runs_the_generic_loop_with_the_same_numbers():
    # Tests record transitions by wrapping algo.step; the agent then runs the
    # generic loop (which calls it) and must take the compiled chunk's steps.
    a, b = make("soft", short_grid(), runs=3, seed=4), make("soft", short_grid(), runs=3, seed=4)
    calls = []
    inner = b.algo.step

    def step(*args):
        calls.append(1)
        return inner(*args)

    b.algo.step = step
    assert a.algo.compiled and not b.algo.compiled
    a.learn(episodes=10)
    b.learn(episodes=10)
    assert len(calls) == b.steps
    assert_same_agents(a, b)


# ---------------------------------------------------------------------- resume
@pytest.mark.parametrize("key", ["pred-every-alpha", "es", "soft", "off-eps", "is-weighted"])
def test_resume_mid_episode_equals_uninterrupted(key):
    env = short_walk() if prediction(key) else short_grid()
    whole = make(key, env, runs=3, seed=9).learn(episodes=40)

    def stop(agent, rows):
        return bool(agent.episodes.sum() < 50)  # stops with some runs mid-episode

    first = make(key, env, runs=3, seed=9).learn(episodes=40, callback=stop)
    assert (first.algo.buf.length > 0).any()
    state = copy.deepcopy(first.state_dict())
    fresh = make(key, env, runs=3, seed=123)
    fresh.load_state_dict(state)
    fresh.learn(episodes=40)
    assert_same_agents(whole, fresh)


def test_resume_with_grown_buffers():
    env = gym.make("tdlab/GridWorld-v0", max_episode_steps=300)
    kw = {"behaviour": "uniform"}
    whole = tdlab.make_agent("off-policy-mc", env, runs=2, seed=3, **kw).learn(total_steps=900)
    first = tdlab.make_agent("off-policy-mc", env, runs=2, seed=3, **kw).learn(total_steps=450)
    assert first.algo.buf.length.max() > 64 or first.algo.buf.capacity > 64
    fresh = tdlab.make_agent("off-policy-mc", env, runs=2, seed=0, **kw)
    fresh.load_state_dict(copy.deepcopy(first.state_dict()))
    fresh.learn(total_steps=900)
    assert_same_agents(whole, fresh)


# ---------------------------------------------------------------------- exploring starts and start_state
def test_exploring_starts_draw_the_documented_numbers():
    # Start states es_states[integers(K)] run by run, then first actions integers(A),
    # from the agent's generator.
    agent = tdlab.make_agent(
        "mc-control", "tdlab/GridWorld-v0", runs=50, seed=6, exploring_starts=True
    )
    ref = copy.deepcopy(agent.rng)  # the agent's generator before any draw
    es = agent.algo.es_states
    assert np.array_equal(es, np.flatnonzero(~agent.mdp.terminal))
    states = agent._reset(np.arange(50))
    actions = agent.algo.start(np.arange(50), states)
    agent._sync_rng()
    assert np.array_equal(states, es[ref.integers(0, es.size, size=50)])
    assert np.array_equal(actions, ref.integers(0, agent.num_actions, size=50))
    assert agent.rng.bit_generator.state == ref.bit_generator.state


def test_exploring_starts_cover_the_allowed_states_uniformly():
    env = gym.make("tdlab/GridWorld-v0", max_episode_steps=1)  # one step per episode
    allowed = np.flatnonzero(~from_env(env).terminal)[[0, 2, 3, 5]].tolist()
    agent = tdlab.make_agent(
        "mc-control",
        env,
        runs=20,
        seed=0,
        exploring_starts=True,
        start_states=allowed,
    )
    starts, firsts = [], []
    inner = agent.algo.step

    def step(s, a, *rest):
        starts.append(s.copy())
        firsts.append(np.asarray(a).copy())
        return inner(s, a, *rest)

    agent.algo.step = step
    agent.learn(episodes=200)  # every step is a first step
    s, a = np.concatenate(starts), np.concatenate(firsts)
    n = s.size
    assert n == 4000 and set(np.unique(s)) == set(allowed)
    # Counts within 5 standard deviations of n/4 each (multinomial, p = 1/4).
    sd = np.sqrt(n * 0.25 * 0.75)
    for x in allowed:
        assert abs((s == x).sum() - n / 4) < 5 * sd
    for b in range(agent.num_actions):
        assert abs((a == b).sum() - n / 4) < 5 * sd


def test_start_state_starts_every_episode_there():
    agent = tdlab.make_agent(
        "off-policy-mc-prediction", "tdlab/RandomWalk-v0", runs=3, seed=0, start_state=2
    )
    starts = []
    inner = agent.algo.step

    def step(s, a, r, s2, term, trunc, active):
        starts.append((s.copy(), agent.ep_length.copy(), active.copy()))
        return inner(s, a, r, s2, term, trunc, active)

    agent.algo.step = step
    agent.learn(episodes=25)
    first_steps = [s[(length == 0) & act] for s, length, act in starts]
    assert np.concatenate(first_steps).size == 75 and (np.concatenate(first_steps) == 2).all()


def test_bad_start_states_give_one_sentence():
    with pytest.raises(ConfigError) as info:
        tdlab.make_agent(
            "mc-control", "tdlab/GridWorld-v0", exploring_starts=True, start_states=[1, "x"]
        )
    msg = str(info.value)
    assert "start_states holds 'x'" in msg and "\n" not in msg and msg.endswith(".")


def test_only_prediction_learners_have_values():
    # The harness and the plots tell prediction from control by hasattr(algo, "values").
    for key in VARIANTS:
        env = short_walk() if prediction(key) else short_grid()
        agent = make(key, env, runs=2)
        assert hasattr(agent.algo, "values") == prediction(key), key
        if prediction(key):
            assert agent.algo.values().shape == (2, agent.num_states)
