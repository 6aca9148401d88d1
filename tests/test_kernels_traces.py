"""The compiled kernels of SARSA(lambda), Q(lambda) and n-step SARSA (tdlab.tabular.traces, .nstep).

Oracles:

* the engine's paths agree: a model chunk, the lean Gymnasium loops (one run
  and several) and the generic Python loop take exactly the same steps and
  draws and leave bit-identical tables (dense models, time limits, schedules);
* the per-run lists of visited pairs give exactly the full-table math: every
  recorded step replayed with full ``(S, A)`` traces in numpy gives the same
  bits (accumulating and replacing), and true online SARSA(lambda) (dutch
  traces) equals a transcription of S&B 12.8's pseudocode;
* resume from a mid-episode checkpoint (nonzero traces, a half-full n-step
  buffer) equals the uninterrupted run bit for bit;
* the kernels' n-step buffer helpers keep the last ``n + 1`` steps of each run.
"""

from __future__ import annotations

import copy

import gymnasium as gym
import numpy as np
import pytest
from engine_checks import assert_same_agents

import tdlab
from tdlab.errors import ConfigError
from tdlab.tabular.nstep import NStepBuffer, buffer_push, buffer_return

VARIANTS = [
    ("sarsa-lambda", {"trace": "accumulating", "lam": 0.9}),
    ("sarsa-lambda", {"trace": "replacing", "lam": 0.8}),
    ("sarsa-lambda", {"trace": "dutch", "lam": 0.9}),
    ("q-lambda", {"trace": "accumulating", "lam": 0.9}),
    ("q-lambda", {"trace": "replacing", "lam": 0.7}),
    ("n-step-sarsa", {"n": 3}),
]
VARIANT_IDS = ["sarsa-acc", "sarsa-rep", "sarsa-dutch", "q-acc", "q-rep", "nstep-3"]


def make(algo, env, runs=1, seed=0, **kw):
    return tdlab.make_agent(algo, env, runs=runs, seed=seed, **kw)


def dense_env(S: int = 24, A: int = 3, seed: int = 0):
    """A model where every state reaches every other one (the kernel's binary-search sampler)."""
    from tdlab.envs.base import FiniteEnv
    from tdlab.mdp import FiniteMDP

    rng = np.random.default_rng(seed)
    P = rng.random((A, S, S)) + 0.05
    P[:, :, 0] *= 3.0  # state 0 is terminal and reached often
    P /= P.sum(axis=2, keepdims=True)
    P[:, 0, :] = 0.0
    P[:, 0, 0] = 1.0
    start = rng.random(S)
    start[0] = 0.0
    mdp = FiniteMDP(
        P, rng.normal(size=(A, S, S)), gamma=0.9, terminal=[0], start=start / start.sum()
    )
    return FiniteEnv(mdp)


def short_grid(max_steps: int = 12):
    """The 4x3 world with a TimeLimit: episodes both terminate and truncate."""
    return gym.make("tdlab/GridWorld-v0", max_episode_steps=max_steps)


ENVS = [
    ("FrozenLake-v1", {"epsilon": "linear:0.6:0.05:30", "alpha": "exp:0.5:0.99:0.05"}),
    ("tdlab/GridWorld-v0", {"schedule_unit": "step", "epsilon": "linear:0.5:0.1:300"}),
    (dense_env, {"q_init": 1.0, "alpha": 0.2}),
    (short_grid, {"alpha": 0.3, "epsilon": 0.3}),
]
ENV_IDS = ["frozen-lake", "grid-step-schedule", "dense-model", "time-limit"]


# ---------------------------------------------------------------------- the engine's paths agree
@pytest.mark.parametrize(("algo", "kw"), VARIANTS, ids=VARIANT_IDS)
@pytest.mark.parametrize(("env", "env_kw"), ENVS, ids=ENV_IDS)
def test_model_chunks_equal_the_python_loop(algo, kw, env, env_kw):
    env = env() if callable(env) else env
    a = make(algo, env, runs=5, seed=4, **kw, **env_kw)
    b = make(algo, env, runs=5, seed=4, **kw, **env_kw)
    assert type(a.batch).__name__ == "ModelBatch"
    a.learn(episodes=25)
    b._learn_python(None, 25, None)
    b._sync_rng()
    assert_same_agents(a, b)
    assert np.array_equal(a.batch.s, b.batch.s)
    assert a.batch.rng.bit_generator.state == b.batch.rng.bit_generator.state
    a.learn(total_steps=a.steps + 300)  # then a steps target, in one chunk
    b._learn_python(b.steps + 300, None, None)
    b._sync_rng()
    assert_same_agents(a, b)
    if "lam" in kw:  # stopped mid-episode somewhere: traces are live and listed exactly
        assert np.array_equal(a.algo._count, (a.algo.z != 0).reshape(5, -1).sum(axis=1))


@pytest.mark.parametrize("runs", [1, 3])
@pytest.mark.parametrize(("algo", "kw"), VARIANTS, ids=VARIANT_IDS)
def test_the_gymnasium_loops_equal_the_python_loop(algo, kw, runs):
    a = make(algo, short_grid(), runs=runs, seed=2, batched=False, **kw)
    b = make(algo, short_grid(), runs=runs, seed=2, batched=False, **kw)
    assert type(a.batch).__name__ == "GymBatch"
    a.learn(episodes=15)
    b._learn_python(None, 15, None)
    b._sync_rng()
    assert_same_agents(a, b)


@pytest.mark.parametrize(("algo", "kw"), VARIANTS, ids=VARIANT_IDS)
def test_resume_mid_episode_equals_uninterrupted(algo, kw):
    whole = make(algo, "tdlab/GridWorld-v0", runs=3, seed=7, **kw).learn(total_steps=700)
    first = make(algo, "tdlab/GridWorld-v0", runs=3, seed=7, **kw).learn(total_steps=333)
    assert (first.ep_length > 0).any()  # some run is in the middle of an episode
    if "lam" in kw:
        assert (first.algo.z != 0).any()
    else:
        assert (first.algo.buf.t > 0).any()
    state = copy.deepcopy(first.state_dict())
    fresh = make(algo, "tdlab/GridWorld-v0", runs=3, seed=99, **kw)
    fresh.load_state_dict(state)
    fresh.learn(total_steps=700)
    assert_same_agents(whole, fresh)


@pytest.mark.parametrize(("algo", "kw"), VARIANTS, ids=VARIANT_IDS)
def test_waiting_runs_keep_empty_traces_and_buffers(algo, kw):
    agent = make(algo, "tdlab/GridWorld-v0", runs=6, seed=0, **kw).learn(episodes=10)
    assert (agent.episodes == 10).all()
    if "lam" in kw:
        assert (agent.algo.z == 0).all() and (agent.algo._count == 0).all()
        assert not agent.algo._listed.any() and (agent.algo.q_old == 0).all()
    else:
        assert (agent.algo.buf.t == 0).all()


# ---------------------------------------------------------------------- the lists are the full-table math
def record_steps(agent) -> list[dict]:
    """Wrap ``agent.algo.step`` to record copies of its inputs, the next actions and Q before."""
    rec: list[dict] = []
    algo, inner = agent.algo, agent.algo.step

    def step(s, a, r, s2, terminated, truncated, active):
        Q = algo.Q.copy()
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
                "Q": Q,
            }
        )
        return a2

    algo.step = step
    return rec


@pytest.mark.parametrize(
    ("algo", "trace"),
    [
        ("sarsa-lambda", "accumulating"),
        ("sarsa-lambda", "replacing"),
        ("q-lambda", "accumulating"),
        ("q-lambda", "replacing"),
    ],
)
def test_visited_pair_lists_equal_full_table_traces_bit_for_bit(algo, trace):
    # The kernel touches only the pairs of each run's list; the full-table
    # update (every entry of z and Q, as the chapter writes it) must give the
    # same bits. Replay every recorded step on full numpy tables.
    agent = make(algo, short_grid(), runs=4, seed=6, lam=0.8, trace=trace, alpha=0.2, epsilon=0.3)
    rec = record_steps(agent)
    agent.learn(episodes=40)
    assert not agent.algo.compiled  # the recorder made the agent call step at every step
    Q = np.zeros_like(agent.algo.Q)
    z = np.zeros_like(Q)
    runs = np.arange(4)
    gamma, decay = agent.gamma, agent.gamma * 0.8
    cuts = 0
    for x in rec:
        assert np.array_equal(Q, x["Q"])
        act, s, a, s2, a2 = x["active"], x["s"], x["a"], x["s2"], x["a2"]
        q2 = Q[runs, s2]
        boot = q2[runs, a2] if algo == "sarsa-lambda" else q2.max(axis=1)
        live = np.where(x["term"], 0.0, 1.0)
        delta = x["r"] + gamma * live * boot - Q[runs, s, a]
        for i in runs[act]:
            z[i, s[i], a[i]] = z[i, s[i], a[i]] + 1.0 if trace == "accumulating" else 1.0
            Q[i] += (0.2 * delta[i]) * z[i]
            if algo == "sarsa-lambda" or q2[i, a2[i]] >= boot[i]:
                z[i] *= decay
            else:
                z[i] *= 0.0
                cuts += 1
            if x["term"][i]:
                Q[i, s2[i]] = 0.0
            if x["term"][i] or x["trunc"][i]:
                z[i] = 0.0
    assert np.array_equal(Q, agent.algo.Q)
    assert np.array_equal(z, agent.algo.z)
    assert algo == "sarsa-lambda" or cuts > 0


def book_true_online_sarsa(Q, ep, alpha, gamma, lam):
    """S&B 12.8's true online SARSA(lambda) for one episode, one-hot features of (S, A)."""
    z = np.zeros_like(Q)
    q_old = 0.0
    for t, (s, a, r, s2, a2) in enumerate(ep["steps"]):
        x = np.zeros_like(Q)
        x[s, a] = 1.0
        terminal = ep["terminated"] and t + 1 == len(ep["steps"])
        q = Q[s, a]
        q2 = 0.0 if terminal else Q[s2, a2]
        delta = r + gamma * q2 - q
        z = gamma * lam * z + (1.0 - alpha * gamma * lam * np.sum(z * x)) * x
        Q += alpha * (delta + q - q_old) * z - alpha * (q - q_old) * x
        q_old = q2


def test_dutch_traces_are_true_online_sarsa_lambda():
    agent = make(
        "sarsa-lambda", short_grid(), runs=3, seed=8, lam=0.8, trace="dutch", alpha=0.2,
        epsilon=0.3, gamma=0.95,
    )  # fmt: skip
    rec = record_steps(agent)
    agent.learn(episodes=40)
    for run in range(3):
        episodes, cur = [], []
        for x in rec:
            if not x["active"][run]:
                continue
            cur.append(
                (int(x["s"][run]), int(x["a"][run]), float(x["r"][run]), int(x["s2"][run]),
                 int(x["a2"][run]))
            )  # fmt: skip
            if x["term"][run] or x["trunc"][run]:
                episodes.append({"steps": cur, "terminated": bool(x["term"][run])})
                cur = []
        assert any(e["terminated"] for e in episodes) and not all(e["terminated"] for e in episodes)
        Q = np.zeros_like(agent.algo.Q[run])
        for ep in episodes:
            book_true_online_sarsa(Q, ep, 0.2, 0.95, 0.8)
        np.testing.assert_allclose(agent.algo.Q[run], Q, rtol=0, atol=1e-12)
    assert set(agent.algo.tables()) == {"Q", "z", "q_old"}


def test_dutch_traces_learn_the_windy_gridworld():
    # S&B example 6.5: the shortest path takes 15 steps. True online
    # SARSA(lambda) with epsilon decaying to 0 over 200 episodes: every run's
    # greedy path must reach the goal within 25 steps and the median within 20
    # (measured over seeds 0-5: 15-22 steps, medians 17-18; a policy that has
    # not learned loops until the 100-step limit).
    env = gym.make("tdlab/GridWorld-v0", map="windy")
    agent = make(
        "sarsa-lambda", env, runs=10, seed=0, trace="dutch", lam=0.9, alpha=0.5,
        epsilon="linear:0.2:0.0:200",
    )  # fmt: skip
    agent.learn(episodes=300)
    mdp, P = agent.mdp, agent.mdp.dense_P()
    lengths = []
    for pol in agent.greedy_policy():
        s, length = int(np.argmax(mdp.start)), 0
        while not mdp.terminal[s] and length < 100:
            s, length = int(np.argmax(P[pol[s], s])), length + 1
        lengths.append(length)
    assert max(lengths) <= 25 and np.median(lengths) <= 20, lengths


# ---------------------------------------------------------------------- config and the buffer
@pytest.mark.parametrize(
    ("algo", "trace"), [("q-lambda", "dutch"), ("sarsa-lambda", "true-online")]
)
def test_trace_kinds_outside_an_algorithm_give_one_sentence(algo, trace):
    with pytest.raises(ConfigError) as info:
        make(algo, "tdlab/GridWorld-v0", trace=trace)
    msg = str(info.value)
    assert "trace must be one of" in msg and repr(trace) in msg and "\n" not in msg, msg


def test_kernel_buffer_helpers_keep_the_last_n_plus_1_steps():
    # buffer_push / buffer_return against each run's whole history in a list.
    rng = np.random.default_rng(0)
    runs, n, gamma = 3, 4, 0.9
    buf = NStepBuffer(runs, n)
    hist: list[list[tuple[int, int, float]]] = [[] for _ in range(runs)]
    for _ in range(11):
        s, a, r = rng.integers(0, 9, runs), rng.integers(0, 3, runs), rng.normal(size=runs)
        for i in np.flatnonzero(rng.random(runs) < 0.8):
            T = buffer_push(buf.S, buf.A, buf.R, buf.t, i, s[i], a[i], r[i])
            hist[i].append((int(s[i]), int(a[i]), float(r[i])))
            assert T == buf.t[i] == len(hist[i])
    for i in range(runs):
        T = len(hist[i])
        assert T > n
        for tau in range(T - n, T):
            assert buf.S[i, tau % (n + 1)] == hist[i][tau][0]
            assert buf.A[i, tau % (n + 1)] == hist[i][tau][1]
            for count in range(1, T - tau + 1):
                G, g = buffer_return(buf.R, i, tau, count, gamma)
                want = sum(gamma**k * hist[i][tau + k][2] for k in range(count))
                assert G == pytest.approx(want, abs=1e-12) and g == pytest.approx(gamma**count)
    buf.reset(np.array([1]))
    assert buf.t.tolist()[1] == 0
