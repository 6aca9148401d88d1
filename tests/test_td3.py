"""TD3: smoothing bounds, the clipped double-Q target by hand, the policy delay, state, errors, learning."""

from __future__ import annotations

import csv
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

torch = pytest.importorskip("torch")

import tdlab  # noqa: E402
from tdlab.deep.common import NonFiniteError  # noqa: E402
from tdlab.deep.td3 import smoothed_target_action  # noqa: E402
from tdlab.errors import ConfigError  # noqa: E402
from tdlab.run.checkpoint import checkpoint_bytes, load_checkpoint  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FAST = {"learning_starts": 64, "batch_size": 32, "buffer_size": 5000, "net_arch": [32, 32]}


def small(env="Pendulum-v1", seed=0, **hp):
    return tdlab.make_agent("td3", env, seed=seed, **{**FAST, **hp})


class _Box2(gym.Env):
    """Observation: the step count; 2-D actions in an asymmetric box; ends after ``length`` steps."""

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


def _params(module):
    return [p.detach().clone() for p in module.parameters()]


def _same(a, b):
    return all(torch.equal(x, y) for x, y in zip(a, b, strict=True))


# ---------------------------------------------------------------------- target policy smoothing
def test_smoothing_noise_is_clipped_then_the_action_is_clipped_to_the_box():
    """a~ = clip(mu + clip(0.2 * n, -0.5, 0.5), -1, 1), worked by hand."""
    mu = torch.tensor([[0.0, 0.0, 0.0, 0.8, -0.8, 0.3]])
    n = torch.tensor([[1.0, 2.5, -3.0, 1.5, -1.5, -10.0]])
    got = smoothed_target_action(mu, n, sigma=0.2, noise_clip=0.5)
    # noise 0.2 * n = 0.2, 0.5, -0.6 -> -0.5, 0.3, -0.3, -2 -> -0.5
    want = torch.tensor([[0.2, 0.5, -0.5, 1.0, -1.0, -0.2]])
    assert torch.allclose(got, want, atol=1e-7)


def test_smoothed_actions_stay_within_the_noise_clip_and_the_box():
    g = torch.Generator().manual_seed(0)
    mu = torch.rand(10_000, 3, generator=g) * 2 - 1
    n = torch.randn(10_000, 3, generator=g) * 4  # heavy noise: the clips must bind
    got = smoothed_target_action(mu, n, sigma=0.2, noise_clip=0.5)
    assert float(got.abs().max()) == 1.0  # reached, never passed
    inner = got.abs() < 1  # where the box did not clip, the noise is within +-0.5
    assert float((got - mu)[inner].abs().max()) <= 0.5 + 1e-6
    assert float((got - mu).abs().max()) == pytest.approx(0.5, abs=1e-6)


# ---------------------------------------------------------------------- the clipped double-Q target
def _linear_critics(agent, w_s, w_a, bias):
    """Make the agent's target critics ``Q'_i(s, a) = w_s[i] . s + w_a[i] . a + bias[i]``."""
    q = agent.q_target
    with torch.no_grad():
        for w, b in zip(q.weights, q.biases, strict=True):
            w.zero_()
            b.zero_()
        # one hidden unit carries the affine value through the ReLUs (kept positive)
        first, rest = q.weights[0], q.weights[1:]
        d_s = len(w_s[0])
        for i in range(2):
            first[i, :d_s, 0] = torch.tensor(w_s[i])
            first[i, d_s:, 0] = torch.tensor(w_a[i])
            q.biases[0][i, 0, 0] = 100.0 + bias[i]
            for w in rest:
                w[i, 0, 0] = 1.0
            q.biases[-1][i, 0, 0] = -100.0


def test_target_is_reward_plus_discounted_min_of_target_critics_by_hand():
    """Three transitions, a constant target actor and two known linear critics, noise given."""
    agent = small(gamma=0.9)
    with torch.no_grad():  # mu'(s) = tanh(0.5) for every state
        agent.actor_target.head.weight.zero_()
        agent.actor_target.head.bias.fill_(0.5)
    _linear_critics(agent, w_s=[[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]], w_a=[[1.0], [-1.0]], bias=[0, 0])
    s2 = torch.tensor([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [3.0, 1.0, 0.0]])
    noise = torch.tensor([[0.0], [5.0], [-1.0]])
    t = {
        "next_obs": s2,
        "reward": torch.tensor([1.0, -1.0, 0.5]),
        "live_discount": torch.tensor([0.9, 0.9, 0.0]),  # the third terminated
    }
    got = agent.targets(t, noise)
    mu = np.tanh(0.5)  # 0.46212
    a2 = [mu, min(mu + 0.5, 1.0), mu - 0.2]  # noise 0, 1.0 -> clipped 0.5, -0.2
    q1 = [1.0 + a2[0], 0.0 + a2[1], 3.0 + a2[2]]
    q2 = [0.0 - a2[0], 2.0 - a2[1], 2.0 - a2[2]]
    want = [1.0 + 0.9 * min(q1[0], q2[0]), -1.0 + 0.9 * min(q1[1], q2[1]), 0.5]
    assert np.allclose(got.numpy(), want, atol=1e-5)
    # the first transition takes Q'_2, the second Q'_1: the min really is per sample
    assert q2[0] < q1[0] and q1[1] < q2[1]


def test_critic_loss_is_the_sum_of_both_critics_mse():
    agent = small(learning_starts=10_000)
    agent.learn(total_steps=100)
    t = agent.batch_tensors(agent.buffer.gather(np.arange(32)))
    noise = torch.zeros(32, 1)
    y = agent.targets(t, noise)
    with torch.no_grad():
        q = agent.q(t["obs"], t["action"])
    want = float(((q[0] - y) ** 2).mean() + ((q[1] - y) ** 2).mean())
    agent._update(t, noise)
    agent._check_losses()  # the mean over the updates since the last check: this one
    assert agent.last_losses["critic_loss"] == pytest.approx(want, rel=1e-5)


# ---------------------------------------------------------------------- the policy delay
@pytest.mark.parametrize("delay", [2, 3])
def test_actor_and_targets_change_only_every_policy_delay_updates(delay):
    agent = small(policy_delay=delay, learning_starts=10_000)
    agent.learn(total_steps=200)
    assert agent.updates == 0
    for u in range(1, 2 * delay + 1):
        actor, actor_t, q, q_t = (_params(m) for m in agent.modules().values())
        agent._train(1)
        assert agent.updates == u
        assert not _same(q, _params(agent.q))  # the critics learn on every update
        moved = u % delay == 0
        assert _same(actor, _params(agent.actor)) != moved, u
        assert _same(actor_t, _params(agent.actor_target)) != moved, u
        assert _same(q_t, _params(agent.q_target)) != moved, u


def test_targets_are_polyak_averages_with_tau():
    agent = small(policy_delay=1, tau=0.25, learning_starts=10_000)
    agent.learn(total_steps=100)
    before_t = _params(agent.actor_target) + _params(agent.q_target)
    agent._train(1)
    after = _params(agent.actor) + _params(agent.q)
    after_t = _params(agent.actor_target) + _params(agent.q_target)
    for old, new, online in zip(before_t, after_t, after, strict=True):
        assert torch.allclose(new, 0.75 * old + 0.25 * online, atol=1e-6)


def test_the_actor_step_ascends_q1_and_leaves_the_critics_alone():
    import copy

    agent = small(policy_delay=1, learning_starts=10_000, learning_rate=1e-4)
    agent.learn(total_steps=200)
    t = agent.batch_tensors(agent.buffer.gather(np.arange(64)))
    old_actor = copy.deepcopy(agent.actor)
    critic_grads = []
    real_step = agent.q_optimizer.step

    def record_then_step(*a, **k):
        critic_grads.append([p.grad.clone() for p in agent.q.parameters()])
        return real_step(*a, **k)

    agent.q_optimizer.step = record_then_step
    agent._update(t, torch.zeros(64, 1))
    # the actor's backward pass stopped at the actor: the critics' gradients are still the
    # critic loss's alone
    for p, g in zip(agent.q.parameters(), critic_grads[0], strict=True):
        assert torch.equal(p.grad, g)
    with torch.no_grad():  # under the updated critic, the new actor's Q1 is higher
        q1_old = float(agent.q.one(t["obs"], old_actor(t["obs"])).mean())
        q1_new = float(agent.q.one(t["obs"], agent.actor(t["obs"])).mean())
    assert q1_new > q1_old


def test_first_critic_alone_equals_the_stacked_forward():
    agent = small()
    g = torch.Generator().manual_seed(0)
    obs, a = torch.randn(16, 3, generator=g), torch.rand(16, 1, generator=g) * 2 - 1
    with torch.no_grad():
        both = agent.q(obs, a)
        assert torch.allclose(agent.q.one(obs, a, 0), both[0], atol=1e-6)
        assert torch.allclose(agent.q.one(obs, a, 1), both[1], atol=1e-6)


# ---------------------------------------------------------------------- acting and exploration
def test_acting_is_the_rescaled_actor_and_exploration_stays_in_the_box():
    env = _Box2(length=50)  # _Box2.step asserts every action lies in the box
    agent = tdlab.make_agent("td3", env, seed=0, **{**FAST, "learning_starts": 50})
    obs = env.reset(seed=0)[0]
    low, high = env.action_space.low, env.action_space.high
    with torch.no_grad():
        agent.actor.head.weight.zero_()
        agent.actor.head.bias.copy_(torch.tensor([0.7, -100.0]))
    want = low + (np.tanh([0.7, -100.0]) + 1) * (high - low) / 2
    assert np.allclose(agent.act(obs), want, atol=1e-6)
    exported = agent.policy_module()(torch.as_tensor(obs)[None])[0].detach().numpy()
    assert np.allclose(agent.act(obs), exported, atol=1e-6)
    noisy = np.array([agent.act(obs, deterministic=False) for _ in range(2000)])
    assert np.all(noisy >= low) and np.all(noisy <= high)
    # dimension 0: mu = tanh(0.7) plus N(0, 0.1) in squashed units, half-range 2
    assert np.std(noisy[:, 0]) == pytest.approx(0.1 * 2, rel=0.1)
    agent.learn(total_steps=300)
    assert agent.updates == 251 and agent.episodes[0] == 6
    assert np.all(np.abs(agent.buffer.gather(np.arange(300))["action"]) <= 1)


@pytest.mark.parametrize("sigma", [0.0, 0.1])
def test_exploration_adds_gaussian_noise_of_action_noise_to_the_actor(sigma):
    """No updates (train_freq beyond the run): stored actions are mu(s) plus N(0, sigma^2), clipped."""
    agent = small(action_noise=sigma, learning_starts=50, train_freq=10_000)
    agent.learn(total_steps=1050)
    assert agent.updates == 0
    data = agent.buffer.gather(np.arange(50, 1050))
    with torch.no_grad():
        mu = agent.actor(torch.as_tensor(data["obs"])).numpy()
    residual = data["action"] - mu
    if sigma == 0:
        assert np.allclose(residual, 0.0, atol=1e-6)
    else:
        inside = np.abs(data["action"]) < 1  # clipping at the box edge shortens the noise
        assert np.std(residual[inside]) == pytest.approx(sigma, rel=0.1)
        assert abs(np.mean(residual[inside])) < 0.02


@pytest.mark.parametrize("terminate", [False, True])
def test_truncation_bootstraps_from_the_final_obs_and_termination_does_not(terminate):
    agent = tdlab.make_agent("td3", _Box2(terminate=terminate), learning_starts=10_000, seed=0)
    agent.learn(total_steps=12)
    data = agent.buffer.gather(np.arange(len(agent.buffer)))
    ends = np.flatnonzero(data["obs"][:, 0] == 4)
    assert ends.tolist() == [4, 9]
    assert np.all(data["next_obs"][ends, 0] == 5)  # the final observation, not the reset one
    live = agent.batch_tensors(data)["live_discount"].numpy()
    assert np.allclose(live[ends], 0.0 if terminate else 0.99)
    assert np.allclose(np.delete(live, ends), 0.99)


# ---------------------------------------------------------------------- determinism and state
def test_seeded_runs_are_identical():
    a, b, c = small(seed=7), small(seed=7), small(seed=8)
    for agent in (a, b, c):
        agent.learn(total_steps=420)
    assert np.array_equal(a.log.array()[:, :5], b.log.array()[:, :5])
    for name, m in a.modules().items():
        assert _same(_params(m), _params(b.modules()[name])), name
    assert not np.array_equal(a.log.array()[:, 3], c.log.array()[:, 3])


def test_state_dict_round_trip_restores_the_learner(tmp_path):
    a = small(seed=1)
    a.learn(total_steps=401)  # an odd number of updates: the next one is an actor step
    path = tmp_path / "ckpt.npz"
    path.write_bytes(checkpoint_bytes(a.state_dict(), {}))
    state, _ = load_checkpoint(path)
    b = small(seed=99)
    b.load_state_dict(state)
    obs = np.random.default_rng(0).normal(size=(16, 3)).astype(np.float32)
    act = np.random.default_rng(1).uniform(-2, 2, size=(16, 1))
    assert np.array_equal([a.act(o) for o in obs], [b.act(o) for o in obs])
    assert np.array_equal(a.q_values(obs, act), b.q_values(obs, act))
    assert b.steps == a.steps and b.updates == a.updates == 338
    assert b.last_losses == a.last_losses and set(a.last_losses) == {"critic_loss", "actor_loss"}
    # optimizers, targets, the update counter (policy delay) and both RNGs came back
    a._train(2)
    b._train(2)
    for name, m in a.modules().items():
        assert _same(_params(m), _params(b.modules()[name])), name
    assert a.rng.bit_generator.state == b.rng.bit_generator.state
    b.learn(total_steps=700)
    assert b.steps == 700


def test_checkpoint_of_another_algorithm_is_refused():
    with pytest.raises(ConfigError, match="not 'td3'"):
        small().load_state_dict(tdlab.make_agent("sac", "Pendulum-v1", **FAST).state_dict())


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("hp", "needle"),
    [
        ({"learning_rate": 0}, "learning_rate must be > 0"),
        ({"tau": 0}, "tau must lie in (0, 1]"),
        ({"policy_delay": 0}, "policy_delay must be > 0"),
        ({"policy_delay": 1.5}, "policy_delay must be a finite integer"),
        ({"target_policy_noise": -0.1}, "target_policy_noise must be >= 0"),
        ({"target_noise_clip": float("nan")}, "target_noise_clip must be a finite number"),
        ({"action_noise": "normal"}, "action_noise must be a finite number"),
        ({"net_arch": [64, 0]}, "net_arch must be a list of positive layer sizes"),
        ({"buffer_size": 2, "num_envs": 4}, "buffer_size = 2 must be at least num_envs = 4"),
    ],
)
def test_bad_hyperparameters_are_one_sentence(hp, needle):
    with pytest.raises(ConfigError) as e:
        tdlab.make_agent("td3", "Pendulum-v1", **hp)
    assert needle in str(e.value)
    assert str(e.value).count(". ") == 0


def test_discrete_actions_are_refused_naming_the_alternatives():
    with pytest.raises(ConfigError) as e:
        tdlab.make_agent("td3", "CartPole-v1")
    msg = str(e.value)
    assert "td3" in msg and "CartPole-v1" in msg and "dqn" in msg


def test_unbounded_actions_are_refused():
    class Unbounded(_Box2):
        action_space = spaces.Box(-np.inf, np.inf, (2,), np.float32)

    with pytest.raises(ConfigError, match="RescaleAction"):
        tdlab.make_agent("td3", Unbounded())


def test_exploding_learning_rate_is_caught():
    agent = small(learning_rate=1e30)
    with pytest.raises(NonFiniteError, match="non-finite (loss|gradient|action|observation)"):
        agent.learn(total_steps=1000)


# ---------------------------------------------------------------------- the harness
def test_train_evaluates_checkpoints_resumes_and_exports(tmp_path):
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
    cut = tdlab.train("td3", "Pendulum-v1", run_dir=run, _stop_after_steps=450, **kw)
    assert cut["interrupted"]
    done = tdlab.train(resume=run, progress=False, plots=False)
    assert done["steps"] == 600 and done["evaluations"] == 2
    assert done["hyperparameters"]["policy_delay"] == 2
    rows = list(csv.DictReader(open(run / "metrics.csv")))
    assert [(int(r["episode"]), int(r["step"])) for r in rows] == [(0, 200), (1, 500)]
    ev = tdlab.run.harness.evaluate_run(run, episodes=1)
    assert np.isfinite(ev["mean"])
    from tdlab.run.export import export_run

    out = export_run(run, torchscript=tmp_path / "pi.pt")
    assert out["output"]["shape"] == ["batch", 1]
    assert out["torchscript"]["max_abs_error"] < 1e-5


# ---------------------------------------------------------------------- learning
@pytest.mark.slow
def test_pendulum_solved_by_the_preset(tmp_path):
    """Eval mean >= -200 (10 deterministic episodes every 1,000 steps) within 20,000 steps.

    Measured: the first evaluation at or above -200 comes at 8,000 steps for seeds 0, 2
    and 3 and at 7,000 for seed 1.
    """
    from tdlab.presets import get_preset

    config = get_preset("td3/Pendulum-v1").run_config()
    s = tdlab.train(config=config, seed=0, run_dir=tmp_path / "s0", plots=False, progress=False)
    assert s["steps_to_target"] is not None and s["steps_to_target"] <= 20_000, s["best_eval"]


# ---------------------------------------------------------------------- a peer library
def test_updates_equal_stable_baselines3_td3():
    """Same weights, replay contents, sampled indices and smoothing noise: tdlab's updates equal
    SB3's TD3.train, through two delayed actor steps and their Polyak steps."""
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import TD3 as SB3TD3
    from stable_baselines3.common.logger import configure

    B = 64
    ours = small(seed=0, batch_size=B, learning_starts=10_000, gamma=0.98, tau=0.1)
    ours.learn(total_steps=500)  # fill the buffer with random actions; no update yet
    theirs = SB3TD3(
        "MlpPolicy", gym.make("Pendulum-v1"), policy_kwargs={"net_arch": [32, 32]},
        batch_size=B, gamma=0.98, tau=0.1, seed=0, device="cpu",
    )  # fmt: skip
    theirs.set_logger(configure(None, []))

    def linears(module):
        return [m for m in module.modules() if isinstance(m, torch.nn.Linear)]

    with torch.no_grad():
        for src, dst in ((ours.actor, theirs.actor), (ours.actor_target, theirs.actor_target)):
            for a, b in zip(linears(src), linears(dst), strict=True):
                b.weight.copy_(a.weight)
                b.bias.copy_(a.bias)
        for src, dst in ((ours.q, theirs.critic), (ours.q_target, theirs.critic_target)):
            for i, net in enumerate(dst.q_networks):
                for w, bias, lin in zip(src.weights, src.biases, linears(net), strict=True):
                    lin.weight.copy_(w[i].T)
                    lin.bias.copy_(bias[i, 0])
    sd, rb = ours.buffer.state_dict(), theirs.replay_buffer
    n = sd["size"]
    rb.observations[:n, 0], rb.next_observations[:n, 0] = sd["obs"], sd["next_obs"]
    rb.actions[:n, 0], rb.rewards[:n, 0] = sd["action"], sd["reward"]
    rb.dones[:n, 0] = sd["terminated"] | sd["truncated"]
    rb.timeouts[:n, 0] = sd["truncated"] & ~sd["terminated"]
    rb.pos = n
    twin = np.random.default_rng()
    twin.bit_generator.state = ours.rng.bit_generator.state
    batches = iter(twin.integers(0, n, size=(4, B)))  # the indices tdlab will draw
    rb.sample = lambda batch_size, env=None: rb._get_samples(next(batches), env=env)

    for u in range(4):  # updates 2 and 4 also step the actors and move the targets
        ours.gen.manual_seed(100 + u)  # SB3 draws its smoothing noise from torch's global RNG
        ours._train(1)
        torch.manual_seed(100 + u)
        theirs.train(gradient_steps=1, batch_size=B)
    assert ours.updates == theirs._n_updates == 4
    pairs = [(ours.actor, theirs.actor), (ours.actor_target, theirs.actor_target)]
    for a, b in pairs:
        for la, lb in zip(linears(a), linears(b), strict=True):
            assert torch.allclose(la.weight, lb.weight, atol=1e-6)
            assert torch.allclose(la.bias, lb.bias, atol=1e-6)
    for src, dst in ((ours.q, theirs.critic), (ours.q_target, theirs.critic_target)):
        for i, net in enumerate(dst.q_networks):
            for w, bias, lin in zip(src.weights, src.biases, linears(net), strict=True):
                assert torch.allclose(w[i].T, lin.weight, atol=1e-6)
                assert torch.allclose(bias[i, 0], lin.bias, atol=1e-6)
    # and they moved: the actor and its target changed from their start
    assert not torch.allclose(linears(ours.actor)[0].weight, linears(ours.actor_target)[0].weight)


# ---------------------------------------------------------------------- Ornstein-Uhlenbeck noise
def _ou_agent(**kw):
    env = gym.make("Pendulum-v1")
    return tdlab.make_agent(
        "td3", env, noise_type="ornstein-uhlenbeck", action_noise=0.5, net_arch=[8], **kw
    )


def test_ou_noise_is_the_sde_discretised_as_sb3_does():
    """x_{t+1} = x_t - theta x_t dt + sigma sqrt(dt) eps, from 0: the variance after n steps is
    sigma^2 dt (1 - r^(2n)) / (1 - r^2) with r = 1 - theta dt, and successive values are
    correlated with coefficient r (stationary); checked over 4,000 independent processes."""
    agent = _ou_agent()
    c = agent.config
    mu, ou = np.zeros((4000, 1)), np.zeros((4000, 1))
    xs = []
    for _ in range(300):
        agent._explore(mu, ou=ou)
        xs.append(ou.copy())
    xs = np.array(xs)[:, :, 0]
    r = 1 - c.noise_theta * c.noise_dt
    n = np.arange(1, 301)
    var = 0.25 * c.noise_dt * (1 - r ** (2 * n)) / (1 - r**2)
    assert np.allclose(xs.var(axis=1)[[49, 149, 299]], var[[49, 149, 299]], rtol=0.08)
    lag1 = np.mean(xs[-1] * xs[-2]) / np.sqrt(np.mean(xs[-1] ** 2) * np.mean(xs[-2] ** 2))
    assert abs(lag1 - r * np.sqrt(var[-2] / var[-1])) < 0.01
    white = tdlab.make_agent("td3", gym.make("Pendulum-v1"), action_noise=0.5, net_arch=[8])
    a, b = white._explore(mu), white._explore(mu)
    assert abs(np.corrcoef(a[:, 0], b[:, 0])[0, 1]) < 0.05  # the Gaussian default is white


def test_ou_noise_restarts_when_an_episode_ends():
    agent = _ou_agent(learning_starts=0, num_envs=2)
    agent.learn(total_steps=199 * 2)  # Pendulum's episodes end at step 200
    assert np.all(agent._ou != 0)
    agent.learn(total_steps=200 * 2)
    assert np.all(agent._ou == 0)


def _actor_weights(agent):
    return [p.detach().clone() for p in agent.actor.parameters()]


def test_a_loaded_learner_goes_on_as_a_fresh_one_loaded_from_the_same_checkpoint():
    """Loading restarts the episodes and their noise processes, whatever the learner did
    before: one that trained first and a new one continue identically."""
    a = _ou_agent(learning_starts=10)
    a.learn(total_steps=60)
    d = a.state_dict()
    fresh, used = _ou_agent(learning_starts=10), _ou_agent(learning_starts=10)
    used.learn(total_steps=40)
    assert np.all(used._ou != 0)
    fresh.load_state_dict(d)
    used.load_state_dict(d)
    assert np.all(used._ou == 0)
    fresh.learn(total_steps=120)
    used.learn(total_steps=120)
    for x, y in zip(_actor_weights(fresh), _actor_weights(used), strict=True):
        assert torch.equal(x, y)


@pytest.mark.parametrize("noise_type", ["normal", "ornstein-uhlenbeck"])
def test_acting_with_noise_never_changes_learning(noise_type):
    """act(obs, deterministic=False) draws from its own generator and noise process."""
    runs = []
    for acting in (False, True):
        agent = tdlab.make_agent(
            "td3",
            gym.make("Pendulum-v1"),
            noise_type=noise_type,
            action_noise=0.5,
            net_arch=[8],
            learning_starts=10,
            num_envs=2,
        )
        obs = agent.env.reset(seed=0)[0] if hasattr(agent, "env") else None
        for n in (30, 60, 90):
            agent.learn(total_steps=n)
            if acting:
                for _ in range(5):
                    agent.act(obs, deterministic=False)
        runs.append((_actor_weights(agent), agent._ou.copy()))
    (w0, ou0), (w1, ou1) = runs
    assert np.array_equal(ou0, ou1)
    for x, y in zip(w0, w1, strict=True):
        assert torch.equal(x, y)


def test_ou_settings_with_gaussian_noise_warn_that_they_do_nothing():
    with pytest.warns(UserWarning, match="noise_theta and noise_dt only matter"):
        tdlab.make_agent("td3", gym.make("Pendulum-v1"), noise_theta=0.3, net_arch=[8])


def test_noise_type_is_checked():
    with pytest.raises(ConfigError, match="noise_type"):
        tdlab.make_agent("td3", gym.make("Pendulum-v1"), noise_type="pink")
