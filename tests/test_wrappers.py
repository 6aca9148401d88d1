"""Exercise wrappers on CartPole: center penalty (plain and potential-based) and wind."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from tdlab.deep.wrappers import CenterPenalty, Wind
from tdlab.errors import ConfigError


def _actions(n: int, seed: int = 1) -> list[int]:
    return np.random.default_rng(seed).integers(0, 2, size=n).tolist()


def _rollout(env: gym.Env, actions: list[int], seed: int) -> list[tuple]:
    """Step ``actions`` from ``reset(seed)``, resetting (unseeded) after an episode ends."""
    obs, _ = env.reset(seed=seed)
    out = [(obs, None, False, False, {})]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            obs, _ = env.reset()
            out.append((obs, None, False, False, {}))
    return out


# ---------------------------------------------------------------------- CenterPenalty
def test_center_penalty_subtracts_coef_times_abs_position() -> None:
    actions = _actions(300)
    plain = _rollout(gym.make("CartPole-v1"), actions, seed=3)
    shaped = _rollout(CenterPenalty(gym.make("CartPole-v1"), coef=0.3), actions, seed=3)
    assert len(plain) == len(shaped) > 300  # several episodes, same resets
    for (obs0, r0, term0, trunc0, _), (obs1, r1, term1, trunc1, info) in zip(
        plain, shaped, strict=True
    ):
        np.testing.assert_array_equal(obs0, obs1)
        assert (term0, trunc0) == (term1, trunc1)
        if r0 is not None:
            assert r1 == r0 - 0.3 * abs(float(obs1[0]))
            assert info["raw_reward"] == r0 and info["shaping"] == -0.3 * abs(float(obs1[0]))


@pytest.mark.parametrize("gamma", [0.9, 1.0])
def test_potential_based_shaping_per_step_and_telescoping(gamma: float) -> None:
    coef = 0.7
    env = CenterPenalty(gym.make("CartPole-v1"), coef=coef, potential_based=True, gamma=gamma)
    obs, _ = env.reset(seed=5)
    phi = -coef * abs(float(obs[0]))
    phi0, discounted_shaping, t = phi, 0.0, 0
    for a in _actions(500, seed=2):
        obs, reward, terminated, truncated, info = env.step(a)
        phi_next = 0.0 if terminated else -coef * abs(float(obs[0]))
        assert info["shaping"] == pytest.approx(gamma * phi_next - phi, abs=1e-12)
        assert reward == pytest.approx(info["raw_reward"] + info["shaping"], abs=1e-12)
        discounted_shaping += gamma**t * info["shaping"]
        phi, t = -coef * abs(float(obs[0])), t + 1
        if terminated or truncated:
            break
    assert terminated  # random actions drop the pole long before the time limit
    # sum_t gamma^t (gamma Phi(s_{t+1}) - Phi(s_t)) = gamma^T Phi(s_T) - Phi(s_0), Phi(s_T) = 0
    assert discounted_shaping == pytest.approx(-phi0, abs=1e-12)


def test_potential_based_truncation_keeps_the_last_potential() -> None:
    env = CenterPenalty(
        gym.make("CartPole-v1", max_episode_steps=3), coef=1.0, potential_based=True, gamma=0.5
    )
    obs, _ = env.reset(seed=0)
    for _ in range(3):
        prev = -abs(float(obs[0]))
        obs, _, terminated, truncated, info = env.step(0)
    assert truncated and not terminated
    assert info["shaping"] == pytest.approx(0.5 * -abs(float(obs[0])) - prev, abs=1e-12)


def test_center_penalty_errors_and_warning() -> None:
    env = gym.make("CartPole-v1")
    with pytest.raises(ConfigError, match="coef must be a finite number in \\[0.0, inf\\], got -1"):
        CenterPenalty(env, coef=-1)
    with pytest.raises(ConfigError, match="index = 4 is outside the observation of length 4"):
        CenterPenalty(env, index=4)
    with pytest.raises(ConfigError, match="needs gamma"):
        CenterPenalty(env, potential_based=True)
    with pytest.raises(ConfigError, match="gamma must be a finite number in \\[0.0, 1.0\\]"):
        CenterPenalty(env, potential_based=True, gamma=1.5)
    with pytest.raises(ConfigError, match="flat Box observation space"):
        CenterPenalty(gym.make("FrozenLake-v1"))
    with pytest.warns(UserWarning, match="gamma = 0.9 is ignored"):
        CenterPenalty(env, gamma=0.9)


# ---------------------------------------------------------------------- Wind
def test_wind_with_p_zero_is_the_identity() -> None:
    actions = _actions(200)
    plain = _rollout(gym.make("CartPole-v1"), actions, seed=7)
    windless = _rollout(Wind(gym.make("CartPole-v1"), p=0.0), actions, seed=7)
    for (obs0, r0, *done0, _), (obs1, r1, *done1, info) in zip(plain, windless, strict=True):
        np.testing.assert_array_equal(obs0, obs1)
        assert (r0, done0) == (r1, done1)
        assert not info.get("wind", False)


def test_wind_with_p_one_is_random_and_reproducible_by_seed() -> None:
    def executed(seed: int) -> list[int]:
        steps = _rollout(Wind(gym.make("CartPole-v1"), p=1.0), [0] * 200, seed=seed)
        return [int(s[4]["executed_action"]) for s in steps if s[1] is not None]

    a, b, c = executed(11), executed(11), executed(12)
    assert a == b and a != c
    assert 0.35 < np.mean(a) < 0.65  # uniform over {0, 1} although the agent always chose 0
    # The inner env's stream is untouched: the first state is the unwrapped env's.
    np.testing.assert_array_equal(
        Wind(gym.make("CartPole-v1"), p=1.0).reset(seed=11)[0],
        gym.make("CartPole-v1").reset(seed=11)[0],
    )


def test_wind_box_actions_get_clipped_gaussian_noise() -> None:
    env = Wind(gym.make("Pendulum-v1"), p=1.0, scale=0.5)
    env.reset(seed=0)

    def executed(action: float, n: int = 400) -> np.ndarray:
        act = np.array([action], np.float32)
        return np.array([env.step(act)[4]["executed_action"][0] for _ in range(n)])

    centered = executed(0.0)  # the bounds +-2 are 4 standard deviations away
    assert centered.dtype == np.float32
    assert np.mean(centered) == pytest.approx(0.0, abs=0.1)
    assert np.std(centered) == pytest.approx(0.5, rel=0.15)
    edge = executed(1.9)  # 1.9 + N(0, 0.5) is above the bound 2 about 42% of the time
    assert edge.max() == 2.0 and 0.3 < (edge == 2.0).mean() < 0.55


def test_wind_force_adds_to_the_cart_velocity() -> None:
    calm, windy = gym.make("CartPole-v1"), Wind(gym.make("CartPole-v1"), p=0.0, force=0.05)
    calm.reset(seed=0)
    windy.reset(seed=0)
    obs_calm, *_ = calm.step(1)
    obs_windy, *_ = windy.step(1)
    # Euler: x' = x + tau * v, v' = v + tau * a, with v pushed by +0.05 first.
    assert obs_windy[1] - obs_calm[1] == pytest.approx(0.05, abs=1e-6)
    assert obs_windy[0] - obs_calm[0] == pytest.approx(0.02 * 0.05, abs=1e-6)
    for _ in range(20):  # a steady push drifts the cart to the right
        obs_windy, *_ = windy.step(1 - int(obs_windy[2] < 0))
    assert obs_windy[1] > 0.5


def test_wind_errors() -> None:
    env = gym.make("CartPole-v1")
    with pytest.raises(ConfigError, match="p must be a finite number in \\[0.0, 1.0\\], got 1.5"):
        Wind(env, p=1.5)
    with pytest.raises(ConfigError, match="scale must be a finite number in \\[0.0, inf\\]"):
        Wind(env, scale=-0.1)
    with pytest.raises(ConfigError, match="force = 0.1 needs.*FrozenLakeEnv has none"):
        Wind(gym.make("FrozenLake-v1"), force=0.1)
    with pytest.raises(ConfigError, match="Wind perturbs Box, Discrete"):
        Wind(_TupleActions())
    with pytest.raises(gym.error.ResetNeeded):
        Wind(gym.make("CartPole-v1").unwrapped, force=0.1).step(0)


class _TupleActions(gym.Env):
    observation_space = gym.spaces.Discrete(2)
    action_space = gym.spaces.Tuple((gym.spaces.Discrete(2), gym.spaces.Discrete(2)))


# ---------------------------------------------------------------------- Gymnasium's checker
@pytest.mark.filterwarnings(
    "ignore"
)  # check_env warns that the env is wrapped and about inf bounds
@pytest.mark.parametrize(
    "make",
    [
        lambda: CenterPenalty(gym.make("CartPole-v1").unwrapped, coef=0.1),
        lambda: CenterPenalty(gym.make("CartPole-v1").unwrapped, potential_based=True, gamma=0.9),
        lambda: Wind(gym.make("CartPole-v1").unwrapped, p=0.5, force=0.05),
        lambda: Wind(gym.make("Pendulum-v1").unwrapped, p=0.5),
    ],
)
def test_wrappers_pass_check_env(make) -> None:
    env = make()
    check_env(env, skip_render_check=True)
    assert env.spec.additional_wrappers[-1].name == type(env).__name__
