"""Bandits (Sutton & Barto, chapter 2): exact update math, the book's figures, state and errors."""

from __future__ import annotations

import copy
import json
import math
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

import tdlab
from tdlab.bandits.agents import (
    ActionValues,
    BanditAgent,
    GradientPolicy,
    ThompsonConfig,
    ThompsonPolicy,
    config_class,
    make_policy,
)
from tdlab.bandits.testbed import BanditBatch, GymBanditBatch
from tdlab.envs.bandit import BanditEnv
from tdlab.errors import ConfigError

ALGOS = ["epsilon-greedy", "ucb", "thompson", "gradient-bandit"]


def agent(algo: str, runs: int = 20, seed: int = 0, env: Any = None, **hp: Any) -> BanditAgent:
    return tdlab.make_agent(algo, env or "tdlab/Bandit-v0", runs=runs, seed=seed, **hp)


def late(a: BanditAgent, start: int = 500) -> tuple[float, float]:
    """Average reward and optimal fraction over steps ``start+1 .. T``."""
    c = a.curves()
    return float(c["mean_reward"][start:].mean()), float(c["optimal_fraction"][start:].mean())


# ---------------------------------------------------------------------- a 0/1-reward bandit
class CoinBandit(gym.Env):
    """Arms pay 1 with probability ``p[a]``, else 0 (or ``0.5`` with ``half=True``)."""

    def __init__(self, p: tuple[float, ...] = (0.2, 0.3, 0.8), half: bool = False) -> None:
        self.p = np.asarray(p)
        self.half = half
        self.observation_space = spaces.Discrete(1)
        self.action_space = spaces.Discrete(len(p))

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        return 0, {}

    def step(self, action: Any):
        a = int(action)
        r = 0.5 if self.half else float(self.np_random.random() < self.p[a])
        best = int(np.argmax(self.p))
        return (
            0,
            r,
            False,
            False,
            {"optimal_action": best, "regret": float(self.p[best] - self.p[a])},
        )


COIN_ID = "tdlab_test/Coin-v0"
if COIN_ID not in gym.registry:
    gym.register(COIN_ID, entry_point=CoinBandit)


# ---------------------------------------------------------------------- the testbed
def test_testbed_draws_q_star_from_env_parameters() -> None:
    env = gym.make("tdlab/Bandit-v0", k=4, mean=4.0, std=2.0)
    batch = BanditBatch.from_env(env, runs=5000, rng=np.random.default_rng(0))
    assert batch.q_star.shape == (5000, 4)
    assert abs(batch.q_star.mean() - 4.0) < 0.05
    assert abs(batch.q_star.std() - 2.0) < 0.05
    np.testing.assert_array_equal(batch.optimal, np.argmax(batch.q_star, axis=1))


def test_testbed_rewards_are_normal_around_q_star_of_the_pulled_arm() -> None:
    batch = BanditBatch(runs=20_000, k=3, rng=np.random.default_rng(1), reward_std=0.5)
    actions = np.arange(20_000) % 3
    q = batch.q_star[np.arange(20_000), actions]
    reward, regret, hit = batch.step(actions)
    noise = reward - q
    assert abs(noise.mean()) < 0.02 and abs(noise.std() - 0.5) < 0.02
    np.testing.assert_allclose(regret, batch.q_star.max(axis=1) - q)
    np.testing.assert_array_equal(hit, (actions == batch.optimal).astype(float))


def test_nonstationary_testbed_starts_equal_and_walks() -> None:
    batch = BanditBatch(
        runs=500, k=10, rng=np.random.default_rng(2), nonstationary=True, walk_std=0.01
    )
    assert np.all(batch.q_star == 0.0)
    _, regret, hit = batch.step(np.full(500, 7))
    assert np.all(regret == 0.0) and np.all(hit == 1.0)  # ties: every arm is optimal at first
    for _ in range(99):
        batch.step(np.zeros(500, dtype=int))
    walked = batch.q_star
    assert abs(walked.std() - 0.1) < 0.01  # 100 steps of N(0, 0.01^2): std 0.01 * sqrt(100)
    np.testing.assert_array_equal(batch.optimal, np.argmax(walked, axis=1))


def test_testbed_state_round_trip() -> None:
    a = BanditBatch(runs=8, k=5, rng=np.random.default_rng(3), nonstationary=True)
    a.step(np.zeros(8, dtype=int))
    d = copy.deepcopy(a.state_dict())
    b = BanditBatch(runs=8, k=5, rng=np.random.default_rng(99), nonstationary=True)
    b.load_state_dict(d)
    ra, rb = a.step(np.ones(8, dtype=int)), b.step(np.ones(8, dtype=int))
    for x, y in zip(ra, rb, strict=True):
        np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(a.q_star, b.q_star)


# ---------------------------------------------------------------------- exact update math
def test_sample_averages_equal_the_mean_of_observed_rewards() -> None:
    a = agent("epsilon-greedy", runs=6, seed=4, epsilon=0.3)
    values = a.policy.values
    sums = np.zeros((6, 10))
    counts = np.zeros((6, 10), dtype=np.int64)
    rows = np.arange(6)
    for t in range(1, 301):  # drive the agent's own pieces by hand, recording every reward
        actions = a.policy.select(a.rng, t, slice(None))
        reward, _, _ = a.batch.step(actions)
        a.policy.update(actions, reward, t)
        np.add.at(sums, (rows, actions), reward)
        np.add.at(counts, (rows, actions), 1)
    np.testing.assert_array_equal(values.N, counts)
    pulled = counts > 0
    np.testing.assert_allclose(values.Q[pulled], sums[pulled] / counts[pulled], rtol=0, atol=1e-12)
    assert np.all(values.Q[~pulled] == 0.0)


def test_sample_averages_with_noiseless_rewards_recover_q_star() -> None:
    env = gym.make("tdlab/Bandit-v0", reward_std=0.0)
    a = agent("epsilon-greedy", runs=10, env=env, epsilon=0.5).learn(total_steps=100)
    N, Q = a.policy.values.N, a.policy.values.Q
    np.testing.assert_allclose(Q[N > 0], a.batch.q_star[N > 0], atol=1e-12)


def test_constant_step_size_is_the_recency_weighted_average() -> None:
    # S&B eq. 2.6: Q_{n+1} = (1 - a)^n Q_1 + sum_i a (1 - a)^(n - i) R_i.
    alpha, q1, rewards = 0.1, 5.0, [1.0, -2.0, 3.0, 0.5]
    v = ActionValues(runs=1, k=2, alpha=alpha, q_init=q1)
    for r in rewards:
        v.update(np.array([1]), np.array([r]))
    n = len(rewards)
    expected = (1 - alpha) ** n * q1 + sum(
        alpha * (1 - alpha) ** (n - i) * r for i, r in enumerate(rewards, start=1)
    )
    assert v.Q[0, 1] == pytest.approx(expected, abs=1e-12)
    assert v.Q[0, 0] == q1 and v.N[0].tolist() == [0, n]


def test_ucb_pulls_every_arm_once_in_the_first_k_steps() -> None:
    a = agent("ucb", runs=50, seed=5).learn(total_steps=10)
    np.testing.assert_array_equal(a.policy.values.N, np.ones((50, 10), dtype=np.int64))


def test_ucb_bonus_matches_eq_2_10_by_hand() -> None:
    # Q = [1, 0.5], N = [10, 1], t = 11, c = 2:
    # arm 0: 1 + 2 sqrt(ln 11 / 10) = 1.979; arm 1: 0.5 + 2 sqrt(ln 11) = 3.597  -> arm 1.
    # With c = 0.1: 1.049 vs 0.655 -> arm 0.
    for c, best in ((2.0, 1), (0.1, 0)):
        pol = make_policy(
            "ucb", config_class("ucb")(c=c), BanditBatch(1, 2, np.random.default_rng(0)), None
        )
        pol.values.Q[:] = [[1.0, 0.5]]
        pol.values.N[:] = [[10, 1]]
        assert int(pol.select(np.random.default_rng(0), 11, slice(None))[0]) == best


def test_gradient_bandit_matches_eq_2_12_by_hand() -> None:
    alpha = 0.1
    pol = GradientPolicy(runs=1, k=3, alpha=alpha, baseline=True)
    # Step 1: Rbar_1 = R_1, so the preferences do not move.
    pol.update(np.array([0]), np.array([1.0]), 1)
    np.testing.assert_array_equal(pol.H, np.zeros((1, 3)))
    # Step 2: pi uniform (1/3), A = 1, R = 3, Rbar = 1: H(1) += 0.1 * 2 * 2/3, others -= 0.1 * 2 / 3.
    pol.update(np.array([1]), np.array([3.0]), 2)
    np.testing.assert_allclose(pol.H, [[-0.2 / 3, 0.4 / 3, -0.2 / 3]], atol=1e-15)
    assert pol.reward_mean[0] == pytest.approx(2.0)
    # Step 3 with a non-uniform pi: A = 2, R = 0, Rbar = 2.
    H = pol.H[0].copy()
    pi = np.exp(H) / np.exp(H).sum()
    pol.update(np.array([2]), np.array([0.0]), 3)
    expected = H - alpha * (0.0 - 2.0) * pi
    expected[2] = H[2] + alpha * (0.0 - 2.0) * (1 - pi[2])
    np.testing.assert_allclose(pol.H[0], expected, atol=1e-15)
    assert pol.reward_mean[0] == pytest.approx(4.0 / 3.0)


def test_gradient_bandit_without_baseline_uses_the_raw_reward() -> None:
    pol = GradientPolicy(runs=1, k=2, alpha=0.5, baseline=False)
    pol.update(np.array([0]), np.array([2.0]), 1)  # pi = (1/2, 1/2)
    np.testing.assert_allclose(pol.H, [[0.5, -0.5]], atol=1e-15)


def test_gradient_bandit_policy_is_the_softmax_of_preferences() -> None:
    pol = GradientPolicy(runs=1, k=3, alpha=0.1, baseline=True)
    pol.H[:] = [[0.0, 1.0, 2.0]]
    e = np.exp([0.0, 1.0, 2.0])
    np.testing.assert_allclose(pol.probs(slice(None))[0], e / e.sum())


def test_thompson_gaussian_posterior_by_hand() -> None:
    # Prior N(0, 1), noise 1, two rewards with mean 3: precision 1 + 2 = 3, mean 2 * 3 / 3 = 2.
    pol = ThompsonPolicy(runs=1, k=2, config=ThompsonConfig(), noise_std=1.0)
    pol.update(np.array([1]), np.array([2.0]), 1)
    pol.update(np.array([1]), np.array([4.0]), 2)
    np.testing.assert_allclose(pol.posterior_mean(slice(None)), [[0.0, 2.0]])


def test_thompson_picks_the_clearly_best_arm() -> None:
    a = agent("thompson", runs=200, seed=6)
    q = np.zeros((200, 10))
    q[:, 3] = 2.0
    a.batch.q_star = q
    a.learn(total_steps=200)
    assert late(a, 100)[1] > 0.9
    assert all(a.act(0, run=r) == 3 for r in range(0, 200, 20))


def test_thompson_bernoulli_on_a_coin_bandit() -> None:
    a = agent("thompson", runs=50, seed=7, env=COIN_ID, likelihood="bernoulli")
    a.learn(total_steps=400)
    assert late(a, 200)[1] > 0.85
    s, N = a.policy.successes, a.policy.values.N
    assert np.all((s >= 0) & (s <= N)) and np.all(N.sum(axis=1) == 400)


def test_thompson_bernoulli_refuses_non_binary_rewards() -> None:
    with pytest.raises(ConfigError, match=r"likelihood='bernoulli' needs rewards in \{0, 1\}"):
        agent("thompson", likelihood="bernoulli")  # the Gaussian testbed
    a = agent("thompson", runs=1, env=CoinBandit(half=True), likelihood="bernoulli")
    with pytest.raises(ConfigError, match="paid 0.5"):
        a.learn(total_steps=5)


# ---------------------------------------------------------------------- the book's figures
def test_quick_learning_epsilon_beats_greedy() -> None:
    eps = late(agent("epsilon-greedy", runs=300, epsilon=0.1).learn(total_steps=1000))
    greedy = late(agent("epsilon-greedy", runs=300, epsilon=0.0).learn(total_steps=1000))
    assert eps[0] > greedy[0] + 0.1 and eps[1] > greedy[1] + 0.2


@pytest.mark.slow
def test_figure_2_2_and_2_4_testbed(record_property: Any) -> None:
    # 2000 runs x 1000 steps of the 10-armed testbed; book: greedy ~1.0, eps 0.1 ~1.35-1.4, UCB ~1.5.
    res = {
        "greedy": late(agent("epsilon-greedy", runs=2000, epsilon=0.0).learn(total_steps=1000)),
        "eps-0.1": late(agent("epsilon-greedy", runs=2000, epsilon=0.1).learn(total_steps=1000)),
        "ucb-2": late(agent("ucb", runs=2000, c=2.0).learn(total_steps=1000)),
    }
    for name, (reward, optimal) in res.items():
        print(f"{name}: average reward {reward:.3f}, optimal {100 * optimal:.1f}% (steps 501-1000)")
        record_property(name, {"reward": reward, "optimal": optimal})
    greedy, eps, ucb = res["greedy"], res["eps-0.1"], res["ucb-2"]
    assert 0.9 < greedy[0] < 1.15 and 1.25 < eps[0] < 1.45 and 1.38 < ucb[0] < 1.6
    assert eps[0] > greedy[0] + 0.2 and eps[1] > greedy[1] + 0.3
    assert ucb[0] > eps[0] + 0.05


@pytest.mark.slow
def test_figure_2_3_optimistic_initial_values(record_property: Any) -> None:
    optimistic = late(
        agent("epsilon-greedy", runs=2000, epsilon=0.0, q_init=5.0, alpha=0.1).learn(
            total_steps=1000
        )
    )
    realistic = late(
        agent("epsilon-greedy", runs=2000, epsilon=0.1, q_init=0.0, alpha=0.1).learn(
            total_steps=1000
        )
    )
    print(f"optimistic greedy: {optimistic}, realistic eps-greedy: {realistic} (reward, optimal)")
    record_property("optimistic", optimistic)
    record_property("realistic", realistic)
    assert optimistic[1] > realistic[1] + 0.05


@pytest.mark.slow
def test_figure_2_5_gradient_bandit_baseline(record_property: Any) -> None:
    env = gym.make("tdlab/Bandit-v0", mean=4.0)
    with_b = late(agent("gradient-bandit", runs=2000, env=env, alpha=0.1).learn(total_steps=1000))
    env = gym.make("tdlab/Bandit-v0", mean=4.0)
    without = late(
        agent("gradient-bandit", runs=2000, env=env, alpha=0.1, baseline=False).learn(
            total_steps=1000
        )
    )
    print(f"gradient with baseline: {with_b}, without: {without} (reward, optimal)")
    record_property("with_baseline", with_b)
    record_property("without_baseline", without)
    assert with_b[1] > without[1] + 0.2 and with_b[0] > without[0]


# ---------------------------------------------------------------------- the agent interface
@pytest.mark.parametrize("algo", ALGOS)
def test_curves_shapes_and_meaning(algo: str) -> None:
    a = agent(algo, runs=30).learn(total_steps=120)
    c = a.curves()
    assert a.kind == "bandit" and a.steps == 120
    np.testing.assert_array_equal(c["step"], np.arange(1, 121))
    for key in ("mean_reward", "optimal_fraction", "regret"):
        assert c[key].shape == (120,) and np.all(np.isfinite(c[key]))
    assert np.all((c["optimal_fraction"] >= 0) & (c["optimal_fraction"] <= 1))
    assert np.all(np.diff(c["regret"]) >= 0)  # cumulative regret never decreases


@pytest.mark.parametrize("algo", ALGOS)
def test_resume_equals_one_call(algo: str) -> None:
    kw: dict[str, Any] = {"epsilon": "linear:1.0:0.05:200"} if algo == "epsilon-greedy" else {}
    env = lambda: gym.make("tdlab/Bandit-v0", nonstationary=True)  # noqa: E731  (the walk too)
    one = agent(algo, runs=16, seed=8, env=env(), **kw).learn(total_steps=500)

    chunked = agent(algo, runs=16, seed=8, env=env(), **kw)
    for target in (1, 37, 300, 500):
        chunked.learn(total_steps=target)

    half = agent(algo, runs=16, seed=8, env=env(), **kw).learn(total_steps=250)
    saved = json.loads(json.dumps(half.state_dict(), default=lambda x: x.tolist()))
    fresh = agent(algo, runs=16, seed=8, env=env(), **kw)
    fresh.load_state_dict(saved)
    assert fresh.steps == 250
    fresh.learn(total_steps=500)

    for other in (chunked, fresh):
        for key, value in one.curves().items():
            assert np.array_equal(value, other.curves()[key]), key
        for key, table in one.policy.tables().items():
            assert np.array_equal(table, other.policy.tables()[key]), key
        assert np.array_equal(one.batch.q_star, other.batch.q_star)


def test_determinism_and_seeds() -> None:
    a = agent("ucb", runs=40, seed=9).learn(total_steps=200).curves()
    b = agent("ucb", runs=40, seed=9).learn(total_steps=200).curves()
    c = agent("ucb", runs=40, seed=10).learn(total_steps=200).curves()
    for key in a:
        assert np.array_equal(a[key], b[key])
    assert not np.array_equal(a["mean_reward"], c["mean_reward"])


def test_same_seed_same_problems_for_every_algorithm() -> None:
    q = [agent(algo, runs=5, seed=11).batch.q_star for algo in ALGOS]
    for other in q[1:]:
        np.testing.assert_array_equal(q[0], other)


def test_act_is_greedy_and_does_not_disturb_learning() -> None:
    a = agent("epsilon-greedy", runs=4, seed=12).learn(total_steps=50)
    Q = a.policy.values.Q
    assert [a.act(0, run=r) for r in range(4)] == np.argmax(Q, axis=1).tolist()
    for _ in range(20):
        assert 0 <= a.act(0, deterministic=False, run=1) < 10
    a.learn(total_steps=100)
    b = agent("epsilon-greedy", runs=4, seed=12).learn(total_steps=100)
    assert np.array_equal(a.curves()["mean_reward"], b.curves()["mean_reward"])


def test_callback_every_and_stop() -> None:
    seen: list[int] = []

    def cb(agent: BanditAgent, step: int) -> bool:
        seen.append(step)
        return step < 60

    a = agent("gradient-bandit", runs=3).learn(total_steps=200, callback=cb, callback_every=20)
    assert seen == [20, 40, 60] and a.steps == 60
    seen.clear()
    a.learn(total_steps=90, callback=lambda ag, s: seen.append(s), callback_every=25)
    assert seen == [75, 90]


def test_gym_fallback_matches_the_interface() -> None:
    a = agent("ucb", runs=3, seed=13, batched=False)
    assert isinstance(a.batch, GymBanditBatch)
    c = a.learn(total_steps=40).curves()
    assert np.all(np.isfinite(c["optimal_fraction"])) and np.all(np.isfinite(c["regret"]))
    with pytest.raises(ConfigError, match="cannot be checkpointed"):
        a.state_dict()


# ---------------------------------------------------------------------- errors
@pytest.mark.parametrize(
    ("algo", "hp", "match"),
    [
        ("epsilon-greedy", {"epsilon": 1.5}, r"epsilon = 1.5 takes values outside \[0.0, 1.0\]"),
        ("epsilon-greedy", {"epsilon": "linear:1:2:10"}, "epsilon"),
        ("epsilon-greedy", {"alpha": 0}, r"alpha must lie in \(0, 1\]"),
        ("epsilon-greedy", {"alpha": 1.5}, r"alpha must lie in \(0, 1\]"),
        ("epsilon-greedy", {"q_init": float("nan")}, "q_init must be a finite number"),
        ("ucb", {"c": 0}, "c must be a number > 0, got 0"),
        ("ucb", {"c": -1.0}, "c must be a number > 0"),
        ("ucb", {"alpha": 0.0}, "alpha must lie in"),
        ("gradient-bandit", {"alpha": 0}, "alpha must be a number > 0"),
        ("gradient-bandit", {"baseline": "yes"}, "baseline must be True or False"),
        ("thompson", {"likelihood": "poisson"}, "likelihood must be one of gaussian, bernoulli"),
        ("thompson", {"prior_std": 0.0}, "prior_std must be a number > 0"),
        ("ucb", {"epsilon": 0.1}, "ucb has no hyperparameter 'epsilon'"),
        ("epsilon-greedy", {"epsilom": 0.1}, "Did you mean 'epsilon'"),
    ],
)
def test_validation_errors(algo: str, hp: dict[str, Any], match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        tdlab.make_agent(algo, "tdlab/Bandit-v0", **hp)


def test_learn_and_act_errors() -> None:
    a = agent("ucb", runs=2)
    with pytest.raises(ConfigError, match="bandits have no episodes"):
        a.learn(episodes=10)
    with pytest.raises(ConfigError, match="total_steps"):
        a.learn()
    with pytest.raises(ConfigError, match="single state"):
        a.act(3)
    with pytest.raises(ConfigError, match="run must be"):
        a.act(0, run=2)


def test_non_bandit_envs_are_refused_clearly() -> None:
    with pytest.raises(ConfigError, match="single-state env like tdlab/Bandit-v0.*tdlab/Chain-v0"):
        tdlab.make_agent("ucb", "tdlab/Chain-v0")
    with pytest.raises(ConfigError, match="not the tdlab bandit testbed"):
        tdlab.make_agent("ucb", COIN_ID, batched=True)


def test_thompson_needs_reward_noise() -> None:
    env = gym.make("tdlab/Bandit-v0", reward_std=0.0)
    with pytest.raises(ConfigError, match="noise_std"):
        tdlab.make_agent("thompson", env)
    tdlab.make_agent("thompson", env, noise_std=0.01)  # fine when told


def test_checkpoint_of_another_agent_is_refused() -> None:
    d = agent("ucb", runs=2).learn(total_steps=5).state_dict()
    with pytest.raises(ConfigError, match="checkpoint is of ucb with 2 runs"):
        agent("ucb", runs=3).load_state_dict(d)
    with pytest.raises(ConfigError, match="hyperparameters"):
        agent("ucb", runs=2, c=1.0).load_state_dict(d)


def test_bandit_env_subclass_with_new_dynamics_is_not_vectorized() -> None:
    class Shifted(BanditEnv):
        def step(self, action: Any):
            obs, r, te, tr, info = super().step(action)
            return obs, r + 100.0, te, tr, info

    a = tdlab.make_agent("epsilon-greedy", Shifted(), runs=1)
    assert isinstance(a.batch, GymBanditBatch)
    assert a.learn(total_steps=10).curves()["mean_reward"].min() > 90


# ---------------------------------------------------------------------- the compiled kernels
def _pick_max(values: list[float], rng: np.random.Generator) -> int:
    """The kernels' tie rule: the unique maximum, else the floor(u * m)-th of the m tied arms."""
    best = max(values)
    tied = [a for a, v in enumerate(values) if v == best]
    return tied[0] if len(tied) == 1 else tied[int(rng.random() * len(tied))]


def _reference(a: BanditAgent, steps: int, **hp: Any) -> dict[str, np.ndarray]:
    """The agent's algorithm as a plain Python loop over steps and runs, on copies of its state.

    It draws from copies of the agent's two generators in the order the kernels document:
    per run the learner's draws then one reward noise; after all runs the random walk.
    """
    rng, env_rng = copy.deepcopy(a.rng), copy.deepcopy(a.batch.rng)
    q = a.batch.q_star.tolist()
    R, k, batch = a.runs, a.num_actions, a.batch
    Q = [[hp.get("q_init", 0.0)] * k for _ in range(R)]
    N = [[0] * k for _ in range(R)]
    H = [[0.0] * k for _ in range(R)]
    rbar = [0.0] * R
    alpha = hp.get("alpha")
    curve: list[float] = []
    for t in range(1, steps + 1):
        total = 0.0
        for r in range(R):
            if a.name == "epsilon-greedy":
                if rng.random() < hp["epsilon"]:
                    arm = int(rng.random() * k)
                else:
                    arm = _pick_max(Q[r], rng)
            elif a.name == "ucb":
                scores = [
                    math.inf
                    if N[r][b] == 0
                    else Q[r][b] + hp["c"] * math.sqrt(math.log(t) / N[r][b])
                    for b in range(k)
                ]
                arm = _pick_max(scores, rng)
            elif a.name == "thompson":
                scores = []
                for b in range(k):  # prior N(0, 1), noise 1: precision 1 + n, mean n Q / (1 + n)
                    prec = 1.0 + N[r][b] * 1.0
                    scores.append(
                        (N[r][b] * Q[r][b] * 1.0) / prec + rng.standard_normal() / math.sqrt(prec)
                    )
                arm = _pick_max(scores, rng)
            else:
                top = max(H[r])
                e = [math.exp(h - top) for h in H[r]]
                pi = [x / sum(e) for x in e]
                u, acc, arm = rng.random() * sum(pi), 0.0, k - 1
                for b in range(k):
                    acc += pi[b]
                    if acc > u:
                        arm = b
                        break
            reward = q[r][arm] + batch.reward_std * env_rng.standard_normal()
            total += reward
            if a.name == "gradient-bandit":
                adv = reward - (rbar[r] if t > 1 else reward)
                for b in range(k):
                    H[r][b] += hp["alpha"] * adv * ((1.0 if b == arm else 0.0) - pi[b])
                rbar[r] += (reward - rbar[r]) / t
            else:
                N[r][arm] += 1
                step = 1.0 / N[r][arm] if alpha is None else alpha
                Q[r][arm] += step * (reward - Q[r][arm])
        curve.append(total / R)
        if batch.nonstationary:
            q = [[v + batch.walk_std * env_rng.standard_normal() for v in row] for row in q]
    return {"Q": np.array(Q), "N": np.array(N), "H": np.array(H), "mean_reward": np.array(curve)}


@pytest.mark.parametrize(
    ("algo", "hp"),
    [
        ("epsilon-greedy", {"epsilon": 0.3}),
        ("epsilon-greedy", {"epsilon": 0.0, "alpha": 0.1, "q_init": 5.0}),
        ("ucb", {"c": 2.0}),
        ("thompson", {}),
        ("gradient-bandit", {"alpha": 0.1}),
    ],
)
def test_kernels_equal_a_plain_python_loop_of_the_book(algo: str, hp: dict[str, Any]) -> None:
    env = gym.make("tdlab/Bandit-v0", nonstationary=algo != "thompson")
    a = agent(algo, runs=7, seed=21, env=env, **hp)
    ref = _reference(a, 150, **hp)
    a.learn(total_steps=150)
    tables = a.policy.tables()
    if algo == "gradient-bandit":
        np.testing.assert_allclose(tables["H"], ref["H"], rtol=0, atol=1e-12)
    else:
        np.testing.assert_array_equal(tables["N"], ref["N"])  # the same arm at every step
        np.testing.assert_allclose(tables["Q"], ref["Q"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.curves()["mean_reward"], ref["mean_reward"], rtol=0, atol=1e-12)


@pytest.mark.parametrize("algo", ALGOS)
def test_chunk_kernel_equals_the_per_step_path(algo: str) -> None:
    env = lambda: gym.make("tdlab/Bandit-v0", nonstationary=True)  # noqa: E731
    fused = agent(algo, runs=9, seed=22, env=env()).learn(total_steps=120)
    by_hand = agent(algo, runs=9, seed=22, env=env())
    rewards = []
    for t in range(1, 121):  # select, testbed step and update as separate compiled calls
        actions = by_hand.policy.select(by_hand.rng, t, slice(None))
        reward, _, _ = by_hand.batch.step(actions)
        by_hand.policy.update(actions, reward, t)
        rewards.append(reward.mean())
    for key, table in fused.policy.tables().items():
        np.testing.assert_allclose(table, by_hand.policy.tables()[key], rtol=0, atol=1e-12)
    np.testing.assert_allclose(fused.curves()["mean_reward"], rewards, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(fused.batch.q_star, by_hand.batch.q_star)


def test_greedy_ties_are_broken_uniformly() -> None:
    from tdlab.bandits import kernels

    rows, out = np.arange(30_000, dtype=np.int64), np.empty(30_000, dtype=np.int64)
    Q = np.tile([1.0, 5.0, 0.0, 5.0, 5.0], (30_000, 1))
    kernels.select_epsilon_greedy(Q, rows, 0.0, np.random.default_rng(23), out)
    counts = np.bincount(out, minlength=5)
    assert counts[0] == counts[2] == 0
    sigma = math.sqrt(30_000 * (1 / 3) * (2 / 3))
    assert np.all(np.abs(counts[[1, 3, 4]] - 10_000) < 4.5 * sigma), counts
    Q[:, 1] = 6.0  # a unique maximum draws no uniform
    rng, twin = np.random.default_rng(24), np.random.default_rng(24)
    kernels.select_epsilon_greedy(Q, rows[:10], 0.0, rng, out[:10])
    assert np.all(out[:10] == 1)
    twin.random(10)  # the ten epsilon draws, and nothing else
    assert rng.random() == twin.random()


def test_kernel_compile_errors_become_one_sentence() -> None:
    from tdlab.bandits import kernels

    Q, N = np.zeros((2, 3)), np.zeros((2, 3), dtype=np.int64)
    actions, rewards = np.zeros(2, dtype=np.int64), np.zeros(2)
    with pytest.raises(
        tdlab.errors.KernelError, match="bandit kernel update_values cannot run"
    ) as e:
        kernels.call(kernels.update_values, Q, N, actions, rewards, "fast")
    assert "\n" not in str(e.value) and "str" in str(e.value)
    assert isinstance(e.value, tdlab.errors.TdlabError)


@pytest.mark.slow
def test_kernels_are_cached_on_disk(tmp_path: Any) -> None:
    import os
    import subprocess
    import sys

    code = (
        "import tdlab; from tdlab.bandits import kernels as K; "
        "tdlab.make_agent('ucb', 'tdlab/Bandit-v0', runs=3).learn(total_steps=5); "
        "s = K.run_ucb.stats; print(sum(s.cache_hits.values()), sum(s.cache_misses.values()))"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    runs = [
        subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        for _ in range(2)
    ]
    assert [r.returncode for r in runs] == [0, 0], runs[0].stderr[-2000:]
    assert runs[0].stdout.split() == ["0", "1"]  # compiled, and written to the empty cache
    assert runs[1].stdout.split() == ["1", "0"]  # loaded from it
