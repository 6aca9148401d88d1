"""SAC with gSDE (generalized state-dependent exploration): the math, the schedule, state, errors.

Known answers: the log-density against torch.distributions (and against
Stable-Baselines3's own distribution where it is installed), the noise's variance
over many exploration matrices against ``(z^2) @ (std^2)``, expln's values, the
resampling schedule of SB3's ``collect_rollouts``, exact resume.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from gymnasium import spaces

torch = pytest.importorskip("torch")

import tdlab  # noqa: E402
from tdlab.deep.sac import (  # noqa: E402
    SDE_CLIP_MEAN,
    SDE_EPS,
    GSDEActor,
    expln,
    gsde_log_prob,
    sde_variance,
)
from tdlab.errors import ConfigError  # noqa: E402
from tdlab.run.checkpoint import checkpoint_bytes, load_checkpoint  # noqa: E402

BOX3 = spaces.Box(-np.inf, np.inf, (3,), np.float32)
GSDE = {
    "use_sde": True,
    "learning_starts": 0,
    "batch_size": 32,
    "buffer_size": 5000,
    "net_arch": [16, 16],
    "train_freq": 8,
    "gradient_steps": 8,
}


def sde_agent(seed=0, env="Pendulum-v1", **hp):
    return tdlab.make_agent("sac", env, seed=seed, **{**GSDE, **hp})


def _fixed(B=5, F=4, A=3, seed=0):
    g = torch.Generator().manual_seed(seed)
    z = torch.randn(B, F, generator=g).relu() + 0.1  # ReLU-like features, none all zero
    std = torch.rand(F, A, generator=g) * 0.8 + 0.1
    mean = torch.randn(B, A, generator=g) * 0.5
    u = mean + torch.randn(B, A, generator=g) * 0.3
    return z, std, mean, u


# ---------------------------------------------------------------------- the math
def test_log_prob_is_the_tanh_transformed_gaussian_of_torch_distributions():
    z, std, mean, u = _fixed()
    sigma = torch.sqrt((z.unsqueeze(-1) ** 2 * std**2).sum(1) + SDE_EPS)  # sum_i z_i^2 std_ij^2
    base = torch.distributions.Independent(torch.distributions.Normal(mean, sigma), 1)
    squashed = torch.distributions.TransformedDistribution(
        base, [torch.distributions.transforms.TanhTransform()]
    )
    want = squashed.log_prob(torch.tanh(u))
    assert torch.allclose(gsde_log_prob(u, mean, z, std), want, atol=1e-5)


def test_log_prob_of_one_feature_and_one_action_by_hand():
    """F = A = 1: u ~ N(m, z^2 s^2 + eps); log p(tanh u) = log N(u) - log(1 - tanh(u)^2)."""
    z, s, m, u = 2.0, 0.5, 0.1, 0.7
    var = z * z * s * s + SDE_EPS
    want = -0.5 * (u - m) ** 2 / var - 0.5 * math.log(2 * math.pi * var)
    want -= math.log(1 - math.tanh(u) ** 2)
    got = gsde_log_prob(
        torch.tensor([[u]]), torch.tensor([[m]]), torch.tensor([[z]]), torch.tensor([[s]])
    )
    assert float(got) == pytest.approx(want, abs=1e-5)


def test_log_prob_matches_stable_baselines3s_distribution():
    sb3 = pytest.importorskip("stable_baselines3.common.distributions")
    z, std, mean, u = _fixed(B=6, F=5, A=2, seed=3)
    dist = sb3.StateDependentNoiseDistribution(2, squash_output=True, learn_features=True)
    dist.latent_sde_dim = 5
    dist.proba_distribution(mean, torch.log(std), z)
    want = dist.log_prob(torch.tanh(u))
    assert torch.allclose(gsde_log_prob(u, mean, z, std), want, atol=1e-4)


def test_the_noise_variance_over_many_exploration_matrices_is_z2_at_std2():
    """The agent's own draws: Var[(z @ theta)_j] over 5,000 matrices = sum_i z_i^2 std_ij^2."""
    agent = sde_agent(use_expln=True)
    with torch.no_grad():  # a std matrix with entries on both sides of expln's kink
        agent.actor.log_std.copy_(
            torch.linspace(-2.0, 1.0, agent.actor.log_std.numel()).view(16, 1)
        )
    thetas = []
    for _ in range(5000):
        agent.resample_sde()
        thetas.append(agent.sde_theta[0])
    theta = torch.stack(thetas)  # (K, F, A)
    z = torch.linspace(0.0, 1.5, 16).view(1, 16)
    noise = (z @ theta).squeeze(-1).squeeze(-1)  # (K,)
    want = float(sde_variance(z, agent.actor.std().detach()).squeeze()) - SDE_EPS
    assert float(noise.var()) == pytest.approx(want, rel=0.1)  # 5 standard errors
    assert abs(float(noise.mean())) < 4 * math.sqrt(want / 5000)


def test_expln_values_gradients_and_its_use_as_the_std():
    x = torch.tensor([-50.0, -1.0, 0.0, 1e-3, math.e - 1.0, 1e6], requires_grad=True)
    y = expln(x)
    want = [math.exp(-50.0), math.exp(-1.0), 1.0, math.log1p(1e-3) + 1.0, 2.0, math.log1p(1e6) + 1]
    assert y.tolist() == pytest.approx(want, rel=1e-6)
    (g,) = torch.autograd.grad(y.sum(), x)
    want_g = [math.exp(-50.0), math.exp(-1.0), 1.0, 1 / (1 + 1e-3), 1 / math.e, 1 / (1 + 1e6)]
    assert g.tolist() == pytest.approx(want_g, rel=1e-5)
    a = GSDEActor(BOX3, 1, [8], "relu", 0.5, True)
    assert torch.allclose(a.std(), torch.full((8, 1), math.log1p(0.5) + 1.0))
    b = GSDEActor(BOX3, 1, [8], "relu", 0.5, False)
    assert torch.allclose(b.std(), torch.full((8, 1), math.exp(0.5)))


def test_sample_is_reparameterized_through_log_std_and_agrees_with_its_log_prob():
    """``u = mean + z @ (eps * std)``: d sum(u) / d log_std_ij = sum_b z_bi eps_ij std_ij."""
    actor = GSDEActor(BOX3, 1, [8], "relu", -1.0, False)
    obs = torch.randn(7, 3, generator=torch.Generator().manual_seed(1))
    eps = torch.randn(8, 1, generator=torch.Generator().manual_seed(2))
    a, logp = actor.sample(obs, eps)
    z, mean = actor.features(obs)
    u = torch.atanh(a)
    assert torch.allclose(u, mean + z @ (eps * actor.std()), atol=1e-5)
    assert torch.allclose(logp, gsde_log_prob(u, mean, z, actor.std()), atol=1e-4)
    (g,) = torch.autograd.grad(u.sum(), actor.log_std, retain_graph=True)
    want = z.detach().sum(0).view(8, 1) * eps * actor.std().detach()
    assert torch.allclose(g, want, atol=1e-5)


# ---------------------------------------------------------------------- acting
def test_deterministic_action_is_tanh_of_the_mean_clipped_to_two():
    agent = sde_agent()
    with torch.no_grad():
        agent.actor.mu.weight.zero_()
        agent.actor.mu.bias.fill_(5.0)  # clipped to SDE_CLIP_MEAN
    obs = np.array([0.3, -0.2, 1.0], np.float32)
    assert agent.act(obs)[0] == pytest.approx(2.0 * math.tanh(SDE_CLIP_MEAN), abs=1e-6)
    with torch.no_grad():
        agent.actor.mu.bias.fill_(-0.4)
    assert agent.act(obs)[0] == pytest.approx(2.0 * math.tanh(-0.4), abs=1e-6)
    assert agent.policy_module()(torch.as_tensor(obs)[None]).item() == pytest.approx(
        2.0 * math.tanh(-0.4), abs=1e-6
    )


@pytest.mark.parametrize(("freq", "draws"), [(-1, [0, 10, 20]), (4, [0, 4, 8, 10, 14, 18, 20, 24])])
def test_exploration_matrices_are_redrawn_on_sb3s_schedule(freq, draws):
    """New matrices at each burst's start (every train_freq = 10 steps) and, with
    sde_sample_freq = 4, every 4 steps inside a burst (SB3's collect_rollouts); between
    draws the action is ``tanh(mean(s) + z(s) @ theta)`` with the same theta."""
    agent = sde_agent(
        train_freq=10,
        gradient_steps=1,
        sde_sample_freq=freq,
        learning_starts=1000,
        use_sde_at_warmup=True,
        num_envs=2,
    )
    changed = []
    previous = agent.sde_theta.clone()
    for step in range(27):
        agent.learn(total_steps=2 * (step + 1))
        theta = agent.sde_theta.clone()
        if not torch.equal(theta, previous):
            changed.append(step)
            assert not torch.equal(theta[0], theta[1])  # one matrix per env
        previous = theta
        row = agent.buffer.gather(np.array([2 * step, 2 * step + 1]))  # this step's two envs
        with torch.inference_mode():
            want = agent.actor.explore(torch.as_tensor(row["obs"]), theta)
        assert np.allclose(row["action"], want.numpy(), atol=1e-6)
    assert changed == draws


def test_warm_up_is_uniform_unless_use_sde_at_warmup():
    for at_warmup in (False, True):
        agent = sde_agent(learning_starts=50, use_sde_at_warmup=at_warmup, log_std_init=-5.0)
        agent.learn(total_steps=50)
        a = agent.buffer.gather(np.arange(50))["action"]
        # gSDE with std e^-5 around a near-zero mean stays near tanh(mean); uniform covers [-1, 1]
        assert (float(np.ptp(a)) > 1.0) is (not at_warmup), at_warmup


def test_training_moves_log_std_toward_more_entropy_under_a_large_fixed_alpha():
    """The entropy term alone pushes the std up (Adam's steps are at most lr = 3e-3 each)."""
    agent = sde_agent(ent_coef=50.0, log_std_init=-2.0, learning_rate=3e-3)
    before = agent.actor.log_std.detach().clone()
    agent.learn(total_steps=96)
    assert agent.updates == 96
    moved = agent.actor.log_std.detach() - before
    assert float(moved.mean()) > 0.05 and (moved > 0).sum() > 2 * (moved < 0).sum()


# ---------------------------------------------------------------------- state
def _through_a_checkpoint_file(state, tmp_path):
    path = tmp_path / "ckpt.npz"
    path.write_bytes(checkpoint_bytes(state, {}))
    return load_checkpoint(path)[0]


def test_resume_with_gsde_is_exact(tmp_path):
    """A checkpoint taken mid-burst carries the matrices in use and log_std: a learner loaded
    from it acts and updates as the saver does, and two learners loaded from it (one with
    other matrices and RNG draws before the load) continue identically."""
    hp = {"train_freq": 32, "gradient_steps": 32, "sde_sample_freq": -1}
    a = sde_agent(seed=1, **hp)
    a.learn(total_steps=200)  # 200 % 32 = 8: the matrices drawn at step 192 act until 224
    state = _through_a_checkpoint_file(a.state_dict(), tmp_path)
    b, c = sde_agent(seed=98, **hp), sde_agent(seed=98, **hp)
    for _ in range(3):
        c.resample_sde()
    b.load_state_dict(state)
    c.load_state_dict(state)
    assert torch.equal(b.sde_theta, a.sde_theta) and torch.equal(c.sde_theta, a.sde_theta)
    assert torch.equal(b.actor.log_std, a.actor.log_std)
    obs = np.array([0.1, 0.9, -0.3], np.float32)
    assert np.array_equal(a.act(obs, deterministic=False), b.act(obs, deterministic=False))
    a._train(1)  # a fresh matrix per update from the restored generator: the same update
    b._train(1)
    for pa, pb in zip(a.actor.parameters(), b.actor.parameters(), strict=True):
        assert torch.equal(pa, pb)
    c._train(1)
    b.learn(total_steps=420)
    c.learn(total_steps=420)
    assert np.array_equal(b.log.array()[:, :5], c.log.array()[:, :5])
    for pb, pc in zip(b.actor.parameters(), c.actor.parameters(), strict=True):
        assert torch.equal(pb, pc)
    assert torch.equal(b.sde_theta, c.sde_theta)
    assert not torch.equal(b.sde_theta, a.sde_theta)


def test_seeded_gsde_runs_are_identical_and_seeds_differ():
    a, b, c = sde_agent(seed=3), sde_agent(seed=3), sde_agent(seed=4)
    for agent in (a, b, c):
        agent.learn(total_steps=150)
    assert torch.equal(a.actor.log_std, b.actor.log_std)
    assert torch.equal(a.sde_theta, b.sde_theta)
    assert not torch.equal(a.sde_theta, c.sde_theta)


def test_a_checkpoint_without_gsde_is_refused_by_a_gsde_learner():
    plain = tdlab.make_agent("sac", "Pendulum-v1", net_arch=[16, 16])
    with pytest.raises(ConfigError):
        sde_agent().load_state_dict(plain.state_dict())


def test_a_checkpoint_with_other_exploration_matrices_is_refused_in_one_sentence():
    """Same networks, another number of envs: the weights fit, the matrices do not."""
    one = sde_agent(num_envs=1)
    with pytest.raises(ConfigError, match="gSDE exploration matrices") as e:
        sde_agent(num_envs=2).load_state_dict(one.state_dict())
    assert "(1, 16, 1)" in str(e.value) and "(2, 16, 1)" in str(e.value)


def test_gsde_settings_without_use_sde_warn_that_they_do_nothing():
    with pytest.warns(UserWarning, match="use_expln, sde_sample_freq|sde_sample_freq, use_expln"):
        tdlab.make_agent("sac", "Pendulum-v1", use_expln=True, sde_sample_freq=4)


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("hp", "needle"),
    [
        ({"sde_sample_freq": 0}, "sde_sample_freq must be a whole number >= 1"),
        ({"sde_sample_freq": -2}, "sde_sample_freq must be a whole number >= 1"),
        ({"sde_sample_freq": 2.5}, "sde_sample_freq must be a whole number >= 1"),
        ({"use_sde": "yes"}, "use_sde must be True or False"),
        ({"use_expln": 1}, "use_expln must be True or False"),
        ({"use_sde_at_warmup": None}, "use_sde_at_warmup must be True or False"),
        ({"log_std_init": float("nan")}, "log_std_init must be a finite number"),
        ({"log_std_init": "low"}, "log_std_init must be a finite number"),
    ],
)
def test_bad_gsde_settings_are_one_sentence(hp, needle):
    with pytest.raises(ConfigError) as e:
        tdlab.make_agent("sac", "Pendulum-v1", **hp)
    assert needle in str(e.value)
    assert str(e.value).count(". ") == 0
