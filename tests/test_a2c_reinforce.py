"""A2C and REINFORCE: config errors, the exact update, returns and baselines, state, learning.

Oracles: each algorithm's loss written out by hand on the batch it trained on
and stepped with a copy of its optimizer (the parameters must come out the
same); discounted returns summed step by step; the critic's value of a known
final observation for a time-limit bootstrap.
"""

from __future__ import annotations

import copy
import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

torch = pytest.importorskip("torch")

import tdlab  # noqa: E402
from tdlab.deep.reinforce import _Episode  # noqa: E402
from tdlab.errors import ConfigError  # noqa: E402


@pytest.fixture(autouse=True)
def registered(monkeypatch):
    """agents.py registers ppo, a2c and reinforce; where a checkout's registry lacks them
    (while it is being edited), the tests add them for their own duration."""
    import dataclasses

    from tdlab import agents

    fields = {f.name for f in dataclasses.fields(agents.AlgoInfo)}
    spaces_kw = {}
    if "observations" in fields:
        spaces_kw = {
            "observations": ("Box", "Discrete", "MultiDiscrete", "MultiBinary", "Dict", "Tuple"),
            "actions": ("Discrete", "MultiDiscrete", "Box"),
        }
    for name in ("ppo", "a2c", "reinforce"):
        if name not in agents.ALGORITHMS:
            info = agents.AlgoInfo(name, "deep", f"tdlab.deep.{name}", "build", name, **spaces_kw)
            monkeypatch.setitem(agents.ALGORITHMS, name, info)


class _Clock(gym.Env):
    """Observation t / 10 at step t, reward 1, never terminates (a time limit ends it)."""

    observation_space = spaces.Box(0.0, 10.0, (1,), np.float32)
    action_space = spaces.Discrete(2)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return np.array([0.0], np.float32), {}

    def step(self, action):
        self.t += 1
        return np.array([self.t / 10], np.float32), 1.0, False, False, {}


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("algo", "hp", "needle"),
    [
        ("a2c", {"n_steps": 0}, "n_steps must be > 0"),
        ("a2c", {"rms_prop_eps": 0}, "rms_prop_eps must be > 0"),
        ("a2c", {"use_rms_prop": "yes"}, "use_rms_prop must be true or false"),
        ("a2c", {"ent_coef": -0.1}, "ent_coef must be >= 0"),
        ("reinforce", {"episodes_per_update": 0}, "episodes_per_update must be > 0"),
        ("reinforce", {"gamma": 2}, "gamma must lie in [0, 1]"),
        ("reinforce", {"baseline": 1}, "baseline must be true or false"),
        ("reinforce", {"net_arch": []}, None),  # an empty MLP is legal: a linear policy
    ],
)
def test_bad_hyperparameters_are_one_sentence(algo, hp, needle):
    if needle is None:
        tdlab.make_agent(algo, "CartPole-v1", **hp)
        return
    with pytest.raises(ConfigError) as e:
        tdlab.make_agent(algo, "CartPole-v1", **hp)
    assert needle in str(e.value) and str(e.value).count(". ") == 0


@pytest.mark.parametrize("algo", ["a2c", "reinforce"])
def test_checkpoint_of_another_algorithm_and_runs_are_refused(algo):
    with pytest.raises(ConfigError, match=f"not '{algo}'"):
        tdlab.make_agent(algo, "CartPole-v1").load_state_dict(
            tdlab.make_agent("ppo", "CartPole-v1").state_dict()
        )
    with pytest.raises(ConfigError, match="one run at a time"):
        tdlab.make_agent(algo, "CartPole-v1", runs=2)


# ---------------------------------------------------------------------- A2C
def test_a2c_update_is_one_optimizer_step_on_the_a2c_loss():
    agent = tdlab.make_agent("a2c", "CartPole-v1", num_envs=4, ent_coef=0.01, seed=0)
    agent.learn(total_steps=100)  # 5 updates: RMSprop has a running average by now
    shadow = copy.deepcopy(agent.policy)
    shadow_opt = torch.optim.RMSprop(shadow.parameters(), lr=7e-4, alpha=0.99, eps=1e-5)
    shadow_opt.load_state_dict(copy.deepcopy(agent.optimizer.state_dict()))  # own moments
    seen = {}
    real = agent._update

    def spy(batch):
        seen["batch"] = copy.deepcopy(batch)  # its tensors are views of the rollout storage
        return real(batch)

    agent._update = spy
    agent.learn(total_steps=120)  # exactly one more rollout of 5 x 4 steps
    b = seen["batch"]
    assert b.size == 20
    logits, values = shadow(b.obs)
    lsm = torch.log_softmax(logits, -1)
    logp = lsm.gather(1, b.actions[:, None]).squeeze(1)
    entropy = -(lsm.exp() * lsm).sum(-1).mean()
    loss = -(b.advantages * logp).mean() + 0.5 * ((b.returns - values) ** 2).mean()
    loss = loss - 0.01 * entropy
    shadow_opt.zero_grad()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(shadow.parameters(), 0.5)
    shadow_opt.step()
    for p, q in zip(agent.policy.parameters(), shadow.parameters(), strict=True):
        assert torch.allclose(p, q, atol=1e-6)
    assert agent.progress_stats["loss"] == pytest.approx(float(loss.detach()), rel=1e-5)
    # n-step returns (gae_lambda = 1): advantages are returns minus the values acted with
    assert torch.allclose(b.advantages, b.returns - b.values, atol=1e-5)


@pytest.mark.parametrize("env", ["Pendulum-v1", "MountainCar-v0"])
def test_a2c_runs_on_box_and_discrete_actions(env):
    agent = tdlab.make_agent("a2c", env, num_envs=2, use_rms_prop=False, norm_obs=True)
    agent.learn(total_steps=400)
    assert agent.updates == 40 and math.isfinite(agent.progress_stats["loss"])
    a = agent.act(agent.env.reset(seed=0)[0])
    assert agent.env.action_space.contains(a)


def test_a2c_state_round_trip():
    a = tdlab.make_agent("a2c", "CartPole-v1", num_envs=2, seed=1)
    a.learn(total_steps=300)
    b = tdlab.make_agent("a2c", "CartPole-v1", num_envs=2, seed=2)
    b.load_state_dict(a.state_dict())
    obs = np.random.default_rng(0).normal(size=4).astype(np.float32)
    assert a.act(obs) == b.act(obs) and b.steps == 300 and b.updates == a.updates
    sa, sb = a.optimizer.state_dict()["state"], b.optimizer.state_dict()["state"]
    assert all(torch.equal(sa[k]["square_avg"], sb[k]["square_avg"]) for k in sa)


# ---------------------------------------------------------------------- REINFORCE
def test_reinforce_returns_are_discounted_sums_cut_at_the_end():
    agent = tdlab.make_agent("reinforce", "CartPole-v1", gamma=0.5)
    ep = _Episode(
        np.zeros((3, 4), np.float32), np.zeros(3, np.int64), np.array([1.0, 2.0, 4.0]), None, None
    )
    # G_2 = 4, G_1 = 2 + 0.5 * 4, G_0 = 1 + 0.5 * 2 + 0.25 * 4; each episode on its own
    assert agent._returns([ep, ep]).tolist() == [3.0, 4.0, 4.0] * 2


def test_reinforce_with_a_baseline_bootstraps_truncated_episodes():
    env = gym.wrappers.TimeLimit(_Clock(), max_episode_steps=3)
    agent = tdlab.make_agent("reinforce", env, gamma=0.9, baseline=True, episodes_per_update=5)
    agent.learn(episodes=2)
    ep = agent._done[0]
    assert ep.rewards.tolist() == [1.0, 1.0, 1.0]
    assert ep.final_obs == pytest.approx(np.array([[0.3]]))
    with torch.no_grad():
        v = float(agent.policy.critic(torch.tensor([[0.3]])))
    want = [1 + 0.9 + 0.81 + 0.9**3 * v, 1 + 0.9 + 0.81 * v, 1 + 0.9 * v]
    assert agent._returns([ep]) == pytest.approx(want, rel=1e-6)
    plain = tdlab.make_agent("reinforce", env, gamma=0.9, episodes_per_update=5)
    plain.learn(episodes=1)
    assert plain._returns(plain._done) == pytest.approx([2.71, 1.9, 1.0])  # no critic: cut


def test_reinforce_update_is_one_adam_step_on_the_normalized_loss():
    agent = tdlab.make_agent("reinforce", "CartPole-v1", episodes_per_update=2, seed=0)
    agent.learn(episodes=4)
    shadow = copy.deepcopy(agent.policy)
    opt = torch.optim.Adam(shadow.parameters(), lr=agent.config.learning_rate)
    opt.load_state_dict(copy.deepcopy(agent.optimizer.state_dict()))
    seen = {}
    real = agent._update

    def spy(episodes):
        seen["eps"] = list(episodes)
        return real(episodes)

    agent._update = spy
    agent.learn(episodes=6)
    eps = seen["eps"]
    assert len(eps) == 2 and agent.updates == 3
    G = torch.as_tensor(agent._returns(eps), dtype=torch.float32)
    G = (G - G.mean()) / (G.std() + 1e-8)
    obs = torch.as_tensor(np.concatenate([e.obs for e in eps]))
    acts = torch.as_tensor(np.concatenate([e.actions for e in eps]))
    logp = torch.log_softmax(shadow.actor(obs), -1).gather(1, acts[:, None]).squeeze(1)
    loss = -(logp * G).mean()
    opt.zero_grad()
    loss.backward()
    opt.step()
    for p, q in zip(agent.policy.parameters(), shadow.parameters(), strict=True):
        assert torch.allclose(p, q, atol=1e-6)


def test_reinforce_counts_episodes_and_runs_on_box_actions():
    agent = tdlab.make_agent("reinforce", "Pendulum-v1", baseline=True, num_envs=2, seed=0)
    agent.learn(episodes=3)
    # the two envs end their 200-step episodes together: one update takes both
    assert agent.episodes[0] == 4 and agent.updates == 2
    a = agent.act(agent.env.reset(seed=0)[0], deterministic=False)
    assert a.shape == (1,) and -2 <= a[0] <= 2
    assert math.isfinite(agent.train_stats["value_loss"])


def test_reinforce_state_round_trip_and_vector_envs():
    a = tdlab.make_agent("reinforce", "CartPole-v1", num_envs=4, vectorization="vector", seed=3)
    a.learn(episodes=12)
    b = tdlab.make_agent("reinforce", "CartPole-v1", num_envs=4, vectorization="vector", seed=4)
    b.load_state_dict(a.state_dict())
    obs = np.random.default_rng(0).normal(size=(8, 4)).astype(np.float32)
    with torch.no_grad():
        assert torch.equal(
            a.policy.actor(torch.as_tensor(obs)), b.policy.actor(torch.as_tensor(obs))
        )
    assert b.episodes[0] == a.episodes[0] and b.updates == a.updates
    b.learn(episodes=20)
    assert b.episodes[0] >= 20
    lengths = b.log.array()[:, 4]
    assert lengths.sum() <= b.steps


# ---------------------------------------------------------------------- learning
@pytest.mark.slow
def test_a2c_solves_cartpole_with_the_zoo_settings(tmp_path):
    """RL-Zoo's A2C CartPole settings (8 envs, SB3 defaults) on the batched CartPole."""
    s = tdlab.train(
        "a2c",
        "CartPole-v1",
        steps=500_000,
        seed=1,
        target_return=475,
        eval_freq=25_000,
        eval_episodes=20,
        run_dir=tmp_path / "run",
        overrides=["num_envs=8", "vectorization=vector"],
        plots=False,
    )
    assert s["steps_to_target"] is not None, s["best_eval"]


@pytest.mark.slow
def test_reinforce_solves_cartpole_within_1000_episodes(tmp_path):
    """The defaults (Adam 5e-3, one episode per update, normalized returns). Measured: seeds
    0-5 reach a 20-episode greedy mean >= 475 within 150-550 episodes."""
    solved = []
    for seed in range(3):
        s = tdlab.train(
            "reinforce",
            "CartPole-v1",
            episodes=1000,
            seed=seed,
            target_return=475,
            eval_freq=5000,
            eval_episodes=20,
            run_dir=tmp_path / f"s{seed}",
            plots=False,
        )
        solved.append(s["steps_to_target"] is not None)
    assert sum(solved) >= 2, solved
