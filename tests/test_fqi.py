"""Tests of fitted Q-iteration (tdlab.fqi).

Tiers, each with an oracle:

* exact math: hand-worked FQI targets on a hand-made dataset (terminated
  transitions do not bootstrap, truncated ones do), with the number and size of
  the ``predict`` calls counted (one per action over all next states);
* learning: on the deterministic Chain, full trees on data covering every
  (s, a) reproduce the DP optimum ``Q*``; on CartPole (slow), the greedy policy
  of a random dataset beats the random policy by a wide margin;
* datasets: save/load round trips, and a one-sentence error naming the file for
  every kind of damaged or mismatched dataset;
* state: ``state_dict`` round trips through a real checkpoint reproduce the
  predictions and the continuation exactly; chunked ``learn`` calls and a
  callback stop learn exactly what one call does; the harness resumes a killed
  run to the same numbers.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

pytest.importorskip("sklearn")

import tdlab  # noqa: E402
from tdlab import fqi  # noqa: E402
from tdlab.errors import ConfigError, MissingDependencyError  # noqa: E402
from tdlab.fqi import FQI, FQIConfig  # noqa: E402
from tdlab.mdp import from_env, solve  # noqa: E402
from tdlab.run.checkpoint import checkpoint_bytes, load_checkpoint  # noqa: E402
from tdlab.run.files import atomic_write_bytes  # noqa: E402

#: Small forests keep the fast tests fast; the math does not depend on the size.
SMALL = dict(iterations=3, n_estimators=5)


def make(env: Any, seed: int = 0, **kw: Any) -> FQI:
    if isinstance(env, str):
        env = gym.make(env)
    return fqi.build("fqi", env, FQIConfig(**kw), seed=seed)


def no_wall(log: np.ndarray) -> np.ndarray:
    """Episode rows without the wall_s column (the one that differs between identical runs)."""
    return log[:, :5]


class LineEnv(gym.Env):
    """A 1-D env for hand-made datasets: obs is a number, two actions, nothing else matters."""

    def __init__(self) -> None:
        self.observation_space = spaces.Box(-100.0, 100.0, shape=(1,), dtype=np.float32)
        self.action_space = spaces.Discrete(2)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        return np.zeros(1, dtype=np.float32), {}

    def step(self, action: Any):
        return np.zeros(1, dtype=np.float32), 0.0, True, False, {}


class StubRegressor:
    """Predicts the fixed ``Q(s, a) = 10 s + a`` whatever it was fit on, and records everything."""

    fits: list[np.ndarray] = []
    predicts: list[int] = []

    def __init__(self, config: Any = None, random_state: int = 0) -> None:
        pass

    def fit(self, x: np.ndarray, y: np.ndarray) -> StubRegressor:
        StubRegressor.fits.append(np.array(y, copy=True))
        return self

    def predict(self, x: np.ndarray) -> np.ndarray:
        StubRegressor.predicts.append(int(x.shape[0]))
        return 10.0 * x[:, 0] + x[:, 2]  # features: [s, onehot(a)]


def line_dataset() -> dict[str, np.ndarray]:
    return {
        "obs": np.array([[0.0], [1.0], [2.0], [3.0]], dtype=np.float32),
        "action": np.array([0, 1, 0, 1]),
        "reward": np.array([1.0, 2.0, 3.0, 4.0]),
        "next_obs": np.array([[1.0], [2.0], [3.0], [4.0]], dtype=np.float32),
        "terminated": np.array([False, True, False, False]),
        "truncated": np.array([False, False, True, False]),
    }


# ---------------------------------------------------------------------- config and spaces
@pytest.mark.parametrize(
    "kw, fragment",
    [
        (dict(gamma=1.5), "gamma must lie in [0, 1], got 1.5"),
        (dict(iterations=0), "iterations must be a positive integer, got 0"),
        (dict(regressor="extratrees"), "Did you mean 'extra-trees'?"),
        (dict(n_estimators=2.5), "n_estimators must be a positive integer, got 2.5"),
        (dict(min_samples_leaf=0), "min_samples_leaf must be a positive integer, got 0"),
        (dict(mlp_hidden=[]), "mlp_hidden must be a non-empty list of positive integers"),
        (dict(mlp_hidden=[8, 0]), "got [8, 0]"),
        (dict(collect="greedy"), "collect must be one of 'random', 'epsilon-greedy'"),
        (dict(epsilon=-0.1, collect="epsilon-greedy", refit_every=10), "epsilon must lie in"),
        (dict(refit_every=0), "refit_every must be a positive integer, got 0"),
        (dict(n_jobs=0), "n_jobs must be a positive integer or -1"),
        (dict(dataset=""), "dataset must be a file path or None"),
        (dict(collect="epsilon-greedy"), "needs refit_every"),
        (dict(dataset="a.npz", save_dataset="b.npz"), "set one of them"),
        (dict(dataset="a.npz", collect="epsilon-greedy", refit_every=5), "drop collect"),
    ],
)
def test_config_rejects_bad_values(kw, fragment):
    with pytest.raises(ConfigError) as e:
        FQIConfig(**kw)
    msg = str(e.value)
    assert fragment in msg and "\n" not in msg and msg.endswith((".", "?"))


def test_config_defaults_and_warning():
    c = FQIConfig()
    assert (c.gamma, c.iterations, c.regressor, c.n_estimators, c.min_samples_leaf) == (
        0.99,
        50,
        "extra-trees",
        50,
        1,
    )
    assert c.behaviour_epsilon == 1.0
    assert FQIConfig(collect="epsilon-greedy", refit_every=10).behaviour_epsilon == 0.1
    with pytest.warns(UserWarning, match="epsilon = 0.3 has no effect"):
        FQIConfig(epsilon=0.3)


def test_env_checks():
    with pytest.raises(
        ConfigError, match=r"fqi needs a Discrete action space; Pendulum-v1 has Box"
    ):
        make("Pendulum-v1")
    with pytest.raises(ConfigError, match="use sac or ppo"):
        make("Pendulum-v1")
    with pytest.raises(ConfigError, match=r"fqi learns one run at a time.*use --runs 1"):
        fqi.build("fqi", gym.make("CartPole-v1"), FQIConfig(), runs=2)


def test_missing_sklearn_is_one_sentence(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "sklearn", None)
    with pytest.raises(MissingDependencyError, match=r"pip install 'tdlab\[fqi\]'"):
        make("CartPole-v1")


# ---------------------------------------------------------------------- exact math
def test_targets_bootstrap_rules_and_one_predict_per_action(tmp_path, monkeypatch):
    StubRegressor.fits, StubRegressor.predicts = [], []
    monkeypatch.setattr(fqi, "make_regressor", StubRegressor)
    path = fqi.save_dataset(tmp_path / "line.npz", line_dataset())
    agent = fqi.build("fqi", LineEnv(), FQIConfig(gamma=0.5, iterations=3, dataset=str(path)))
    agent.learn(total_steps=4)
    # Q(s', .) = (10 s', 10 s' + 1): max is 10 s' + 1.
    want = [
        1.0 + 0.5 * 11.0,  # an ordinary transition bootstraps
        2.0,  # terminated: no bootstrap
        3.0 + 0.5 * 31.0,  # truncated (a time limit): bootstraps from its final observation
        4.0 + 0.5 * 41.0,
    ]
    assert len(StubRegressor.fits) == 3
    np.testing.assert_array_equal(StubRegressor.fits[0], [1.0, 2.0, 3.0, 4.0])  # Q_1 regresses r
    np.testing.assert_allclose(StubRegressor.fits[1], want)
    np.testing.assert_allclose(StubRegressor.fits[2], want)
    np.testing.assert_allclose(agent.fit.targets, want)
    # Iterations 2 and 3 each ask for Q(s', a) with one predict per action over all 4 next states.
    assert StubRegressor.predicts == [4, 4, 4, 4]
    # Acting is one predict over both actions of one observation.
    assert agent.act(np.array([1.0], dtype=np.float32)) == 1 and StubRegressor.predicts[-1] == 2


def test_bellman_targets_and_action_values():
    y = fqi.bellman_targets(
        np.array([1.0, -1.0]), np.array([True, False]), np.array([[3.0, 5.0], [2.0, -4.0]]), 0.9
    )
    np.testing.assert_allclose(y, [1.0, -1.0 + 0.9 * 2.0])
    q = fqi.action_values(StubRegressor(), np.array([[0.5], [2.0]], dtype=np.float32), 2)
    np.testing.assert_allclose(q, [[5.0, 6.0], [20.0, 21.0]])


def test_forest_predict_matches_sklearn():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(300, 5)).astype(np.float32)
    y = x[:, 0] - 2 * x[:, 1] ** 2
    for name in ("extra-trees", "random-forest"):
        model = fqi.make_regressor(FQIConfig(regressor=name, n_estimators=7), 3).fit(x, y)
        np.testing.assert_allclose(fqi.predict(model, x), model.predict(x), rtol=1e-12)


def test_chain_converges_to_dp_optimum():
    env = gym.make("tdlab/Chain-v0")
    agent = make(env, seed=1, gamma=0.9, iterations=20, n_estimators=5)
    agent.learn(total_steps=1500)
    data = agent.data.view()
    live = np.arange(1, 5)  # the non-terminal cells; every (s, a) of them is in the data
    seen = {(int(s), int(a)) for s, a in zip(data["obs"], data["action"], strict=True)}
    assert seen == {(int(s), a) for s in live for a in (0, 1)}
    dp = solve(from_env(env, gamma=0.9), "value-iteration", tol=1e-12)
    Q = np.array([agent.q_values(s) for s in live])
    # A deterministic chain whose optimal paths end within 4 steps: Q_20 is Q* exactly,
    # and full trees fit every distinct (s, a) exactly.
    np.testing.assert_allclose(Q, dp.Q[live], atol=1e-9)
    assert [agent.act(s) for s in live] == [1, 1, 1, 1]


# ---------------------------------------------------------------------- datasets
def test_dataset_round_trip(tmp_path):
    path = tmp_path / "sub" / "cartpole.npz"
    a = make("CartPole-v1", save_dataset=str(path), **SMALL)
    a.learn(total_steps=600)
    loaded = fqi.load_dataset(path, gym.make("CartPole-v1"))
    for k, v in a.data.view().items():
        np.testing.assert_array_equal(loaded[k], v)
        assert loaded[k].dtype == v.dtype
    with np.load(path, allow_pickle=False) as z:
        assert str(z["env_id"]) == "CartPole-v1"
    # Learning from the file is learning from the same transitions: same log, same model.
    b = make("CartPole-v1", dataset=str(path), **SMALL)
    b.learn(total_steps=300)
    b.learn(total_steps=600)
    np.testing.assert_array_equal(no_wall(b.log.array()), no_wall(a.log.array()))
    np.testing.assert_array_equal(b.fit.targets, a.fit.targets)
    obs = loaded["obs"][:50]
    assert np.array_equal([b.q_values(o) for o in obs], [a.q_values(o) for o in obs])
    with pytest.raises(ConfigError, match=r"holds 600 transitions, fewer than the 601 steps"):
        b.learn(total_steps=601)
    with pytest.raises(ConfigError, match=r"finished episodes, fewer than the 100000"):
        b.learn(episodes=100_000)


def _corrupt(tmp_path: Path, how: str) -> Path:
    path = tmp_path / f"{how}.npz"
    d = {k: np.array(v) for k, v in line_dataset().items()}
    if how == "garbage":
        path.write_bytes(b"not an npz at all")
        return path
    if how == "missing":
        del d["reward"]
        atomic_write_bytes(path, _npz(d))
        return path
    if how == "obs-shape":
        d["obs"] = np.zeros((4, 2), dtype=np.float32)
    elif how == "action-range":
        d["action"] = np.array([0, 1, 2, 0])
    elif how == "reward-nan":
        d["reward"] = np.array([0.0, np.nan, 0.0, 0.0])
    elif how == "flags":
        d["terminated"] = np.array([0, 2, 0, 0])
    elif how == "length":
        d["truncated"] = np.zeros(3, dtype=bool)
    elif how == "pickle":
        d["obs"] = np.array([None] * 4, dtype=object)
        path.write_bytes(_npz(d, allow_pickle=True))
        return path
    return fqi.save_dataset(path, d)


def _npz(arrays: dict[str, np.ndarray], allow_pickle: bool = False) -> bytes:
    import io

    buf = io.BytesIO()
    np.savez(buf, allow_pickle=allow_pickle, **arrays)
    return buf.getvalue()


@pytest.mark.parametrize(
    "how, fragment",
    [
        ("garbage", "cannot be read as an .npz"),
        ("missing", "has no array 'reward'"),
        ("obs-shape", "array 'obs' has shape (4, 2)"),
        ("action-range", "array 'action' must hold integer actions in [0, 1]"),
        ("reward-nan", "array 'reward' holds a non-finite value"),
        ("flags", "array 'terminated' must hold booleans"),
        ("length", "array 'truncated' has shape (3,)"),
        ("env-id", "was collected on Acrobot-v1, not CartPole-v1"),
        ("pickle", "cannot be read as an .npz without pickle"),
    ],
)
def test_bad_datasets_give_one_sentence(tmp_path, how, fragment):
    if how == "env-id":  # a CartPole-shaped file that says it was recorded on another env
        env: Any = gym.make("CartPole-v1")
        d = fqi.load_dataset(_cartpole_file(tmp_path), env)
        path = fqi.save_dataset(tmp_path / "other.npz", d, "Acrobot-v1")
    else:
        env, path = LineEnv(), _corrupt(tmp_path, how)
    with pytest.raises(ConfigError) as e:
        make(env, dataset=str(path))
    msg = str(e.value)
    assert f"dataset {path}" in msg and fragment in msg and "\n" not in msg and msg.endswith(".")


def _cartpole_file(tmp_path: Path) -> Path:
    a = make("CartPole-v1", save_dataset=str(tmp_path / "cp.npz"), iterations=1, n_estimators=2)
    a.learn(total_steps=50)
    return tmp_path / "cp.npz"


def test_missing_dataset_file(tmp_path):
    with pytest.raises(ConfigError, match=r"dataset .*nope.npz does not exist\."):
        make(LineEnv(), dataset=str(tmp_path / "nope.npz"))


# ---------------------------------------------------------------------- state and chunks
def _through_checkpoint(state: dict[str, Any], tmp_path: Path) -> dict[str, Any]:
    path = atomic_write_bytes(tmp_path / "ckpt.npz", checkpoint_bytes(state))
    return load_checkpoint(path)[0]


def test_state_dict_round_trip_reproduces_model_and_continuation(tmp_path):
    a = make("CartPole-v1", seed=3, **SMALL)
    a.learn(total_steps=707)
    assert a._obs is not None  # mid-episode: the env has to be restored too
    b = make("CartPole-v1", seed=3, **SMALL)
    b.load_state_dict(_through_checkpoint(a.state_dict(), tmp_path))
    obs = np.random.default_rng(0).uniform(-0.2, 0.2, size=(64, 4)).astype(np.float32)
    assert np.array_equal([b.q_values(o) for o in obs], [a.q_values(o) for o in obs])
    assert (b.steps, b.episodes.tolist(), b.log.count) == (
        a.steps,
        a.episodes.tolist(),
        a.log.count,
    )
    a.learn(total_steps=1300)
    b.learn(total_steps=1300)
    for k, v in a.data.view().items():
        np.testing.assert_array_equal(b.data.view()[k], v)
    np.testing.assert_array_equal(no_wall(b.log.array()), no_wall(a.log.array()))
    assert np.array_equal([b.q_values(o) for o in obs], [a.q_values(o) for o in obs])


def test_load_refuses_foreign_checkpoints():
    a = make("CartPole-v1", **SMALL)
    a.learn(total_steps=100)
    state = a.state_dict()
    with pytest.raises(ConfigError, match=r"checkpoint is of 'q-learning', not of fqi"):
        make("CartPole-v1", **SMALL).load_state_dict({**state, "algo": "q-learning"})
    with pytest.raises(
        ConfigError, match=r"made with iterations = 3, but the agent has iterations = 4"
    ):
        make("CartPole-v1", iterations=4, n_estimators=5).load_state_dict(state)
    with pytest.raises(ConfigError, match=r"made with seed 0, but the agent has seed 1"):
        make("CartPole-v1", seed=1, **SMALL).load_state_dict(state)
    # An env that does not replay to the recorded observations is caught, not silently resumed.
    bad = {**state, "data": {**state["data"], "next_obs": state["data"]["next_obs"] + 1.0}}
    with pytest.raises(ConfigError, match=r"cannot restore CartPole-v1: replaying"):
        make("CartPole-v1", **SMALL).load_state_dict(bad)


def test_chunks_and_callback_stops_learn_what_one_call_learns():
    one = make("CartPole-v1", seed=5, **SMALL).learn(total_steps=900)
    chunked = make("CartPole-v1", seed=5, **SMALL)
    for t in (250, 500, 900):
        chunked.learn(total_steps=t)
    stopped = make("CartPole-v1", seed=5, **SMALL)
    calls: list[int] = []

    def stop_every_third_episode(agent: FQI, rows: np.ndarray) -> bool | None:
        calls.append(rows.shape[0])
        return False if rows.size and agent.log.count % 3 == 0 else None

    while stopped.steps < 900:
        stopped.learn(total_steps=900, callback=stop_every_third_episode)
    assert calls.count(0) > 1 and set(calls) == {0, 1}  # one empty call ends every learn
    obs = one.data.view()["obs"][::10]
    for other in (chunked, stopped):
        np.testing.assert_array_equal(other.data.view()["action"], one.data.view()["action"])
        np.testing.assert_array_equal(no_wall(other.log.array()), no_wall(one.log.array()))
        assert np.array_equal([other.q_values(o) for o in obs], [one.q_values(o) for o in obs])
    # Stopping early leaves the fit to the call that reaches the target.
    early = make("CartPole-v1", seed=5, **SMALL)
    early.learn(total_steps=900, callback=lambda agent, rows: False if rows.size else None)
    assert early.fit is None and 0 < early.steps < 900


def test_episodes_target():
    agent = make("CartPole-v1", **SMALL).learn(episodes=12)
    rows = agent.log.array()
    assert agent.episodes.tolist() == [12] and rows.shape == (12, 6)
    assert rows[-1, 2] == agent.steps and rows[:, 4].sum() == agent.steps
    assert agent.fit is not None and agent.fit.n == agent.steps


def test_epsilon_greedy_rounds_act_on_the_previous_round_fit():
    kw = dict(collect="epsilon-greedy", epsilon=0.0, refit_every=200, **SMALL)
    agent = make("CartPole-v1", seed=2, **kw).learn(total_steps=500)
    assert agent.round_fit is not None and agent.round_fit.n == 400 and agent.fit.n == 500
    d = agent.data.view()
    q = fqi.action_values(agent.round_fit.model, agent.spaces.phi(d["obs"][400:]), 2)
    greedy = q == q.max(axis=1, keepdims=True)
    assert greedy[np.arange(100), d["action"][400:]].all()  # epsilon 0: greedy on the round's fit
    # Where the harness cuts training changes nothing (the behaviour policy only uses round fits).
    chunked = make("CartPole-v1", seed=2, **kw)
    for t in (130, 200, 333, 500):
        chunked.learn(total_steps=t)
    np.testing.assert_array_equal(chunked.data.view()["action"], d["action"])


def test_act_before_fit_and_stochastic_act():
    agent = make("CartPole-v1", **SMALL)
    obs = np.zeros(4, dtype=np.float32)
    assert agent.act(obs) == 0
    assert {agent.act(obs, deterministic=False) for _ in range(50)} == {0, 1}
    agent.learn(total_steps=200)
    before = agent.rng.bit_generator.state
    agent.act(obs, deterministic=False)
    assert agent.rng.bit_generator.state == before  # acting never draws from training's generator


@pytest.mark.parametrize("regressor", ["mlp", "random-forest"])
def test_other_regressors_round_trip(tmp_path, regressor):
    kw = dict(regressor=regressor, iterations=2, n_estimators=5, mlp_hidden=[16])
    a = make("CartPole-v1", **kw)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the MLP's ConvergenceWarning on so little data
        a.learn(total_steps=300)
        b = make("CartPole-v1", **kw)
        b.load_state_dict(_through_checkpoint(a.state_dict(), tmp_path))
    obs = a.data.view()["obs"][:40]
    assert np.array_equal([b.q_values(o) for o in obs], [a.q_values(o) for o in obs])


# ---------------------------------------------------------------------- learning (slow)
@pytest.mark.slow
def test_cartpole_from_a_random_dataset():
    """Greedy on FQI of 20,000 random transitions vs the random policy (mean return ~22).

    Measured with this config (20 episodes each): 360, 256, 343, 209, 266 and
    397 for seeds 0 to 5; the bar of 100 is over 4 times random and half the
    worst seed's mean.
    """
    from tdlab.run.evaluate import evaluate_agent

    agent = make("CartPole-v1", seed=0, iterations=30, n_jobs=-1)
    agent.learn(total_steps=20_000)
    behaviour = agent.log.array()[:, 3].mean()
    assert 15 < behaviour < 30  # the data really is from the random policy
    ev = evaluate_agent(agent, 20, seed=0, step=agent.steps)
    print(f"CartPole FQI greedy mean over 20 episodes: {ev.mean:.1f} (random data {behaviour:.1f})")
    assert ev.mean >= 100


# ---------------------------------------------------------------------- the harness
@pytest.fixture
def registered(monkeypatch):
    from tdlab import agents

    if "fqi" not in agents.ALGORITHMS:
        monkeypatch.setitem(
            agents.ALGORITHMS,
            "fqi",
            agents.AlgoInfo(
                "fqi",
                "deep",
                "tdlab.fqi",
                "build",
                "fitted Q-iteration on a scikit-learn regressor (Ernst et al. 2005)",
            ),
        )


def test_harness_trains_and_resumes(tmp_path, registered):
    kw: dict[str, Any] = dict(
        steps=1500,
        eval_freq=500,
        eval_episodes=3,
        overrides=["iterations=4", "n_estimators=8"],
        plots=False,
    )
    u = tdlab.train("fqi", "CartPole-v1", run_dir=tmp_path / "u", **kw)
    assert u["steps"] == 1500 and u["final_eval"]["episodes"] == 3 and u["evaluations"] == 3
    killed = tdlab.train("fqi", "CartPole-v1", run_dir=tmp_path / "i", _stop_after_steps=800, **kw)
    assert killed["interrupted"]
    r = tdlab.train(resume=tmp_path / "i", plots=False)
    for key in ("steps", "episodes", "final_eval", "best_eval", "evaluations"):
        assert r[key] == u[key], key
    for name in ("metrics.csv", "eval.csv"):
        rows_u = (tmp_path / "u" / name).read_text().splitlines()
        rows_r = (tmp_path / "i" / name).read_text().splitlines()
        cut = (lambda line: line.rsplit(",", 1)[0]) if name == "metrics.csv" else (lambda s: s)
        assert [cut(x) for x in rows_r] == [cut(x) for x in rows_u], name
    summary = json.loads((tmp_path / "u" / "summary.json").read_text())
    assert summary["hyperparameters"]["iterations"] == 4 and summary["algo"] == "fqi"
