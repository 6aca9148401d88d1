"""SAC: squashed log-prob math, soft targets and time limits, temperature, state, acting, errors, learning."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

torch = pytest.importorskip("torch")

import tdlab  # noqa: E402
from tdlab.deep.common import NonFiniteError  # noqa: E402
from tdlab.deep.sac import squashed_log_prob  # noqa: E402
from tdlab.errors import ConfigError  # noqa: E402
from tdlab.run.checkpoint import checkpoint_bytes, load_checkpoint  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FAST = {"learning_starts": 64, "batch_size": 32, "buffer_size": 5000, "net_arch": [32, 32]}


def small(env="Pendulum-v1", seed=0, **hp):
    return tdlab.make_agent("sac", env, seed=seed, **{**FAST, **hp})


class _Box2(gym.Env):
    """Observation: the step count; 2-D actions in an asymmetric box; ends after ``length`` steps.

    ``terminate`` chooses how the episode ends: terminated (the MDP ends) or truncated
    (a time limit, as Pendulum's).
    """

    observation_space = spaces.Box(-np.inf, np.inf, (2,), np.float32)
    action_space = spaces.Box(np.array([-1.0, 0.0], np.float32), np.array([3.0, 0.5], np.float32))

    def __init__(self, terminate=False, length=5):
        self.terminate, self.length = terminate, length

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return self._obs(), {}

    def _obs(self):
        return np.array([self.t, 1.0], np.float32)

    def step(self, action):
        assert self.action_space.contains(np.asarray(action, np.float32)), action
        self.t += 1
        end = self.t >= self.length
        return self._obs(), 1.0, end and self.terminate, end and not self.terminate, {}


# ---------------------------------------------------------------------- the log-prob correction
def test_log_prob_matches_a_numerical_change_of_variables():
    """log p(a) for a = loc + scale * tanh(u) equals log N(u) - log|det da/du|, the Jacobian by autograd."""
    rng = np.random.default_rng(0)
    loc = torch.tensor([0.5, -1.0, 2.0], dtype=torch.float64)
    scale = torch.tensor([2.0, 0.25, 1.5], dtype=torch.float64)
    for _ in range(5):
        mean = torch.tensor(rng.normal(size=3))
        log_std = torch.tensor(rng.uniform(-2, 1, size=3))
        u = torch.tensor(rng.normal(size=3) * 3)  # up to |u| ~ 8: tanh' ~ 1e-7
        jac = torch.autograd.functional.jacobian(lambda x: loc + scale * torch.tanh(x), u)
        normal = torch.distributions.Normal(mean, log_std.exp()).log_prob(u).sum()
        want = normal - torch.linalg.slogdet(jac).logabsdet
        got = squashed_log_prob(u[None], mean[None], log_std[None], scale)[0]
        assert float(got) == pytest.approx(float(want), abs=1e-9)
        # the squashed [-1, 1] action itself (what SAC's entropy terms use): no scale term
        got1 = squashed_log_prob(u[None], mean[None], log_std[None])[0]
        assert float(got1) == pytest.approx(float(want + scale.log().sum()), abs=1e-9)


def test_log_prob_matches_the_histogram_of_samples():
    """An independent oracle: the density of 400,000 rescaled samples, binned, against exp(log p)."""
    g = torch.Generator().manual_seed(0)
    mean, log_std, scale = torch.tensor([[0.3]]), torch.tensor([[-0.2]]), torch.tensor([2.0])
    u = mean + log_std.exp() * torch.randn(400_000, 1, generator=g)
    a = (scale * torch.tanh(u)).numpy().ravel()
    counts, edges = np.histogram(a, bins=40, range=(-2, 2))
    density = counts / (a.size * np.diff(edges))
    centers = torch.tensor((edges[:-1] + edges[1:]) / 2)[:, None]
    u_c = torch.atanh(centers / scale)
    want = squashed_log_prob(u_c, mean.double(), log_std.double(), scale.double()).exp().numpy()
    inner = slice(2, -2)  # the density is steep at the edges; compare where bins resolve it
    assert np.allclose(density[inner], want[inner], rtol=0.05, atol=0.01)


def test_actor_sample_log_prob_is_the_squashed_log_prob():
    agent = small()
    g = torch.Generator().manual_seed(0)
    obs = torch.randn(64, 3, generator=g)
    noise = torch.randn(64, 1, generator=g)
    with torch.no_grad():
        a, logp = agent.actor.sample(obs, noise)
        mean, log_std = agent.actor(obs)
        u = mean + log_std.exp() * noise
        assert torch.allclose(a, torch.tanh(u))
        assert torch.allclose(logp, squashed_log_prob(u, mean, log_std), atol=1e-5)


# ---------------------------------------------------------------------- targets and time limits
def test_targets_take_the_min_of_twin_target_critics_and_the_entropy_term():
    agent = small()
    g = torch.Generator().manual_seed(1)
    with torch.no_grad():  # make the two target critics disagree clearly
        for w in agent.q_target.weights:
            w[1].add_(0.5 * torch.randn(w[1].shape, generator=g))
    s2 = torch.randn(64, 3, generator=g)
    reward = torch.randn(64, generator=g)
    live = torch.full((64,), 0.99)
    live[::4] = 0.0  # terminated transitions
    noise = torch.randn(64, 1, generator=g)
    alpha = torch.tensor(0.3)
    t = {"next_obs": s2, "reward": reward, "live_discount": live}
    got = agent.targets(t, noise, alpha)
    with torch.no_grad():
        a2, logp2 = agent.actor.sample(s2, noise)
        q = agent.q_target(s2, a2)  # (2, B)
    assert q.shape == (2, 64) and (q[0] < q[1]).any() and (q[1] < q[0]).any()
    want = reward + live * (torch.minimum(q[0], q[1]) - 0.3 * logp2)
    assert torch.allclose(got, want, atol=1e-5)
    assert torch.equal(got[::4], reward[::4])  # no bootstrap where terminated


@pytest.mark.parametrize("terminate", [False, True])
def test_truncation_bootstraps_from_the_final_obs_and_termination_does_not(terminate):
    agent = tdlab.make_agent("sac", _Box2(terminate=terminate), learning_starts=10_000, seed=0)
    agent.learn(total_steps=12)
    data = agent.buffer.gather(np.arange(len(agent.buffer)))
    ends = np.flatnonzero(data["obs"][:, 0] == 4)  # the last step of each 5-step episode
    assert ends.tolist() == [4, 9]
    assert np.all(data["next_obs"][ends, 0] == 5)  # the final observation, not the reset one
    assert data["terminated"][ends].tolist() == [terminate] * 2
    assert data["truncated"][ends].tolist() == [not terminate] * 2
    live = agent.batch_tensors(data)["live_discount"].numpy()
    assert np.allclose(live[ends], 0.0 if terminate else 0.99)
    mid = np.setdiff1d(np.arange(len(live)), ends)
    assert np.allclose(live[mid], 0.99)


def test_pendulum_only_truncates_so_every_transition_bootstraps():
    agent = small(learning_starts=10_000)
    agent.learn(total_steps=450)
    data = agent.buffer.gather(np.arange(len(agent.buffer)))
    assert data["truncated"].sum() == 2 and not data["terminated"].any()
    assert np.allclose(agent.batch_tensors(data)["live_discount"].numpy(), 0.99)


# ---------------------------------------------------------------------- the temperature
def _with_log_std(agent, log_std):
    with torch.no_grad():  # a state-independent Gaussian: mean 0, log sigma = log_std
        agent.actor.head.weight.zero_()
        agent.actor.head.bias.zero_()
        agent.actor.head.bias[agent.action_dim :] = log_std
    return agent


@pytest.mark.parametrize("hidden", [[16], [32, 16], [8, 8, 8]])
def test_min_value_equals_the_min_of_the_critics_and_autograd_s_action_gradient(hidden):
    """TwinQ.min_value (the actor step's hand-written backward through the smaller critic)
    against ``forward(obs, a).amin(0)`` and its autograd gradient, in value and in the
    gradient with respect to the action; the critics' weights get no gradient."""
    import torch
    from gymnasium import spaces as sp

    from tdlab.deep.sac import TwinQ

    torch.manual_seed(0)
    q = TwinQ(sp.Box(-1, 1, (5,)), action_dim=3, hidden=hidden)
    obs = torch.randn(257, 5)
    a = torch.randn(257, 3, requires_grad=True)
    with torch.no_grad():  # shift critic 1 so that each critic is the smaller on some rows
        both = q(obs, a)
        q.biases[-1][1] += (both[0] - both[1]).median() + 1e-3  # no exact ties (see min_value)
    weight = torch.randn(257)  # a loss that weights rows differently
    ref = q(obs, a).amin(0)
    (g_ref,) = torch.autograd.grad((weight * ref).sum(), a)
    b = a.detach().clone().requires_grad_(True)
    v = q.min_value(obs, b)
    (g,) = torch.autograd.grad((weight * v).sum(), b)
    assert torch.allclose(v, ref.detach(), atol=1e-6)
    assert torch.allclose(g, g_ref, atol=1e-5)
    v = q.min_value(obs, b)
    v.sum().backward()
    assert all(p.grad is None for p in q.parameters())
    both = q(obs, a).detach()
    assert 0 < int((both[0] < both[1]).sum()) < 257  # both critics are the minimum somewhere


@pytest.mark.parametrize(("log_std", "direction"), [(-5.0, +1), (0.0, -1)])
def test_temperature_moves_alpha_toward_the_target_entropy(log_std, direction):
    """Entropy below -dim(A) (sigma = e^-5) raises alpha; above it (sigma = 1) lowers it."""
    agent = small(learning_starts=10_000)
    agent.learn(total_steps=300)
    _with_log_std(agent, log_std)
    with torch.no_grad():
        g = torch.Generator().manual_seed(0)
        obs, noise = torch.randn(4096, 3, generator=g), torch.randn(4096, 1, generator=g)
        _, logp = agent.actor.sample(obs, noise)
    entropy = -float(logp.mean())
    assert (entropy - agent.target_entropy) * direction < 0
    before = agent.alpha
    agent._train(1)
    assert (agent.alpha - before) * direction > 0
    # Adam's first step moves log alpha by about the learning rate
    assert abs(math.log(agent.alpha / before)) == pytest.approx(3e-4, rel=0.01)


def test_a_fixed_ent_coef_is_not_learned():
    agent = small(ent_coef=0.05, learning_starts=100)
    agent.learn(total_steps=300)
    assert agent.updates > 0 and agent.alpha == pytest.approx(0.05)
    assert not agent.learn_alpha and all(p is not agent.log_alpha for p in agent._pi_params)


def test_auto_with_an_initial_value_and_a_target_entropy():
    agent = small(ent_coef="auto_0.1", target_entropy=-3.0)
    assert agent.alpha == pytest.approx(0.1) and agent.target_entropy == -3.0
    assert small(target_entropy="auto").target_entropy == -1.0


# ---------------------------------------------------------------------- acting
def test_deterministic_act_is_the_rescaled_tanh_mean_within_bounds():
    env = _Box2()
    agent = tdlab.make_agent("sac", env, seed=0, **FAST)
    obs = env.reset(seed=0)[0]
    low, high = env.action_space.low, env.action_space.high
    _with_log_std(agent, 0.0)
    a = agent.act(obs)
    assert a.shape == (2,) and a.dtype == np.float32
    assert np.allclose(a, (low + high) / 2)  # tanh(0) = 0 maps to the middle of the box
    for bias in (-100.0, 100.0, 0.7):  # saturated and interior means
        with torch.no_grad():
            agent.actor.head.bias[:2] = bias
        a = agent.act(obs)
        assert np.all(a >= low) and np.all(a <= high)
        exported = agent.policy_module()(torch.as_tensor(obs)[None])[0].detach().numpy()
        assert np.allclose(a, exported, atol=1e-6)
        for _ in range(20):
            s = agent.act(obs, deterministic=False)
            assert np.all(s >= low) and np.all(s <= high) and s.dtype == np.float32
    with torch.no_grad():
        agent.actor.head.bias[:2] = 0.7
    want = low + (np.tanh(0.7) + 1) * (high - low) / 2
    assert np.allclose(agent.act(obs), want, atol=1e-6)


def test_learning_steps_the_env_inside_the_box_and_trains():
    env = _Box2(length=50)  # _Box2.step asserts every action lies in the box
    agent = tdlab.make_agent("sac", env, seed=0, **{**FAST, "learning_starts": 50})
    agent.learn(total_steps=300)
    assert agent.updates == 251 and agent.episodes[0] == 6
    assert np.all(np.abs(agent.buffer.gather(np.arange(300))["action"]) <= 1)


def test_vector_envs_bursts_clipping_and_fixed_alpha_run():
    agent = small(num_envs=3, train_freq=2, gradient_steps=-1, max_grad_norm=1.0, ent_coef=0.2)
    agent.learn(total_steps=600)
    assert agent.steps == 600 and agent.runner.n == 3
    assert agent.updates > 0 and np.isfinite(agent.last_losses["critic_loss"])
    assert set(agent.progress_stats) == {"alpha", "critic_loss", "actor_loss"}


def test_seeded_runs_are_identical():
    a, b, c = small(seed=7), small(seed=7), small(seed=8)
    for agent in (a, b, c):
        agent.learn(total_steps=420)  # two episodes, 356 updates
    assert np.array_equal(a.log.array()[:, :5], b.log.array()[:, :5])
    for pa, pb in zip(a.actor.parameters(), b.actor.parameters(), strict=True):
        assert torch.equal(pa, pb)
    assert not np.array_equal(a.log.array()[:, 3], c.log.array()[:, 3])


# ---------------------------------------------------------------------- state
def test_state_dict_round_trip_restores_the_learner(tmp_path):
    a = small(seed=1)
    a.learn(total_steps=400)
    state, _ = _through_a_checkpoint_file(a.state_dict(), tmp_path)
    b = small(seed=99)
    b.load_state_dict(state)
    obs = np.random.default_rng(0).normal(size=(16, 3)).astype(np.float32)
    act = np.random.default_rng(1).uniform(-2, 2, size=(16, 1))
    assert np.array_equal([a.act(o) for o in obs], [b.act(o) for o in obs])
    assert np.array_equal(a.q_values(obs, act), b.q_values(obs, act))
    assert b.alpha == a.alpha and b.steps == a.steps and b.updates == a.updates
    assert b.rng.bit_generator.state == a.rng.bit_generator.state
    # the optimizers, the target critics and both RNGs came back: one update is identical
    a._train(1)
    b._train(1)
    for name, m in a.modules().items():
        for pa, pb in zip(m.parameters(), b.modules()[name].parameters(), strict=True):
            assert torch.equal(pa, pb), name
    assert b.alpha == a.alpha
    assert torch.equal(a.gen.get_state(), b.gen.get_state())
    b.learn(total_steps=700)  # and learning continues
    assert b.steps == 700


def _through_a_checkpoint_file(state, tmp_path):
    path = tmp_path / "ckpt.npz"
    path.write_bytes(checkpoint_bytes(state, {}))
    return load_checkpoint(path)


def test_checkpoint_of_another_algorithm_is_refused():
    dqn = tdlab.make_agent("dqn", "CartPole-v1")
    with pytest.raises(ConfigError, match="not 'sac'"):
        small().load_state_dict(dqn.state_dict())


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("hp", "needle"),
    [
        ({"learning_rate": 0}, "learning_rate must be > 0"),
        ({"tau": 0}, "tau must lie in (0, 1]"),
        ({"gamma": 1.5}, "gamma must lie in [0, 1]"),
        ({"gradient_steps": 0}, "gradient_steps must be > 0"),
        ({"ent_coef": "autox"}, "ent_coef must be 'auto'"),
        ({"ent_coef": "auto_-1"}, "ent_coef must be 'auto'"),
        ({"ent_coef": 0.0}, "ent_coef must be 'auto'"),
        ({"target_entropy": float("nan")}, "target_entropy must be a finite number"),
        ({"target_update_interval": 0}, "target_update_interval must be > 0"),
        ({"net_arch": [64, 0]}, "net_arch must be a list of positive layer sizes"),
        ({"max_grad_norm": 0}, "max_grad_norm must be > 0"),
        ({"buffer_size": 2, "num_envs": 4}, "buffer_size = 2 must be at least num_envs = 4"),
    ],
)
def test_bad_hyperparameters_are_one_sentence(hp, needle):
    with pytest.raises(ConfigError) as e:
        tdlab.make_agent("sac", "Pendulum-v1", **hp)
    assert needle in str(e.value)
    assert str(e.value).count(". ") == 0


def test_discrete_actions_suggest_dqn_or_ppo():
    with pytest.raises(ConfigError) as e:  # the registry's space check answers first
        tdlab.make_agent("sac", "CartPole-v1")
    msg = str(e.value)
    assert "CartPole-v1" in msg and "dqn" in msg and "ppo" in msg
    from tdlab.deep.sac import SAC, SACConfig

    with pytest.raises(ConfigError) as e:  # and the agent's own, for direct construction
        SAC(gym.make("CartPole-v1"), SACConfig())
    msg = str(e.value)
    assert "continuous (Box) action space" in msg and "CartPole-v1" in msg
    assert "dqn or ppo" in msg and msg.count(". ") == 0


def test_unbounded_actions_are_refused():
    class Unbounded(_Box2):
        action_space = spaces.Box(-np.inf, np.inf, (2,), np.float32)

    with pytest.raises(ConfigError, match="RescaleAction"):
        tdlab.make_agent("sac", Unbounded())


def test_runs_other_than_one_is_refused():
    with pytest.raises(ConfigError, match="one run at a time"):
        tdlab.make_agent("sac", "Pendulum-v1", runs=2)


class _NaNReward(gym.Wrapper):
    def __init__(self, env, at):
        super().__init__(env)
        self.at, self.t = at, 0

    def step(self, action):
        obs, r, term, trunc, info = self.env.step(action)
        self.t += 1
        return obs, (float("nan") if self.t == self.at else r), term, trunc, info


def test_nan_reward_stops_with_step_and_quantity():
    agent = tdlab.make_agent("sac", _NaNReward(gym.make("Pendulum-v1"), 37), **FAST)
    with pytest.raises(NonFiniteError, match="non-finite reward at step 37"):
        agent.learn(total_steps=100)


def test_exploding_learning_rate_is_caught():
    agent = small(learning_rate=1e30)
    with pytest.raises(NonFiniteError, match="non-finite (loss|gradient|observation)"):
        agent.learn(total_steps=1000)


# ---------------------------------------------------------------------- the harness
def test_train_writes_a_run_directory_that_evaluates_and_exports(tmp_path):
    s = tdlab.train(
        "sac",
        "Pendulum-v1",
        steps=600,
        eval_freq=300,
        eval_episodes=2,
        run_dir=tmp_path / "run",
        overrides=[f"{k}={v}" for k, v in FAST.items()],
        plots=False,
        progress=False,
    )
    assert s["steps"] == 600 and s["evaluations"] == 2 and s["final_eval"]["episodes"] == 2
    assert s["hyperparameters"]["ent_coef"] == "auto"
    assert "target_entropy" not in s["hyperparameters"]  # None: dropped from config.toml
    rows = list(csv.DictReader(open(tmp_path / "run" / "metrics.csv")))
    assert len(rows) == s["episodes"] == 3
    ev = tdlab.run.harness.evaluate_run(tmp_path / "run", episodes=2)
    assert ev["mean"] == pytest.approx(s["final_eval"]["mean"])
    from tdlab.run.export import export_run

    out = export_run(tmp_path / "run", torchscript=tmp_path / "pi.pt")
    assert out["output"]["shape"] == ["batch", 1]
    assert out["torchscript"]["max_abs_error"] < 1e-5


def test_an_interrupted_run_resumes_from_its_checkpoint(tmp_path):
    kw = {
        "steps": 600,
        "checkpoint_every": 300,
        "eval_freq": 300,
        "eval_episodes": 1,
        "overrides": [f"{k}={v}" for k, v in FAST.items()],
        "plots": False,
        "progress": False,
    }
    run = tmp_path / "run"
    cut = tdlab.train("sac", "Pendulum-v1", run_dir=run, _stop_after_steps=450, **kw)
    assert cut["interrupted"]
    done = tdlab.train(resume=run, progress=False, plots=False)
    assert done["steps"] == 600 and done["evaluations"] == 2
    rows = list(csv.DictReader(open(run / "metrics.csv")))
    # episode 1 (steps 200-400) was in flight at the step-300 checkpoint: after the resume the
    # envs restart there, so the next episode ends at step 500; no row is duplicated or lost
    assert [(int(r["episode"]), int(r["step"])) for r in rows] == [(0, 200), (1, 500)]


@pytest.mark.parametrize("use_sde", [False, True])
def test_acting_with_noise_never_changes_learning(use_sde):
    """act(obs, deterministic=False) draws from its own generator (gSDE: reads env 0's matrix)."""
    runs = []
    for acting in (False, True):
        agent = tdlab.make_agent("sac", "Pendulum-v1", use_sde=use_sde, **FAST)
        obs = np.zeros(3, dtype=np.float32)
        for n in (60, 120):
            agent.learn(total_steps=n)
            if acting:
                for _ in range(5):
                    agent.act(obs, deterministic=False)
        runs.append([p.detach().clone() for p in agent.actor.parameters()])
    for x, y in zip(*runs, strict=True):
        assert torch.equal(x, y)


# ---------------------------------------------------------------------- learning
@pytest.mark.slow
def test_pendulum_solved_by_the_preset(tmp_path):
    """Eval mean >= -200 (10 deterministic episodes every 2,000 steps) within 20,000 steps.

    Measured: the first evaluation at or above -200 comes at 4,000 steps for seeds 0-3
    and at 6,000 steps for seed 4 (mean -371 at 4,000).
    """
    from tdlab.presets import get_preset

    config = get_preset("sac/Pendulum-v1").run_config()
    s = tdlab.train(config=config, seed=0, run_dir=tmp_path / "s0", plots=False, progress=False)
    assert s["steps_to_target"] is not None and s["steps_to_target"] <= 20_000, s["best_eval"]
