"""tdlab/Warehouse-v0: the rware adapter against PettingZoo's API and seed tests, and its bookkeeping."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("rware")
pytest.importorskip("pettingzoo")

import gymnasium as gym  # noqa: E402
from pettingzoo.test import parallel_api_test, parallel_seed_test  # noqa: E402
from rware.warehouse import Action, Direction  # noqa: E402

from tdlab.envs.multiagent import make_parallel  # noqa: E402
from tdlab.envs.warehouse import LAYOUTS, WarehouseEnv, resolve_layout  # noqa: E402
from tdlab.errors import ConfigError, UnknownNameError  # noqa: E402


def test_parallel_api_test_tiny_2ag() -> None:
    env = make_parallel("tdlab/Warehouse-v0", layout="tiny-2ag")  # rware's 500-step episodes
    parallel_api_test(env, num_cycles=1000)


def test_parallel_seed_test_tiny_2ag() -> None:
    parallel_seed_test(lambda: WarehouseEnv(layout="tiny-2ag"), num_cycles=500)


def test_same_seed_same_episode_other_seed_another() -> None:
    def rollout(seed: int) -> list[np.ndarray]:
        env = WarehouseEnv(layout="tiny-2ag")
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        states = [env.state()]
        for _ in range(30):
            env.step({a: int(rng.integers(5)) for a in env.agents})
            states.append(env.state())
        return states

    a, b, c = rollout(3), rollout(3), rollout(4)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=True))


@pytest.mark.parametrize(("layout", "n", "dim"), [("tiny-2ag", 2, 71), ("small-4ag", 4, 71)])
def test_spaces_per_agent_and_state(layout: str, n: int, dim: int) -> None:
    env = WarehouseEnv(layout=layout)
    assert env.possible_agents == [f"robot_{i}" for i in range(n)]
    for i, agent in enumerate(env.possible_agents):
        assert env.action_space(agent) == gym.spaces.Discrete(5)
        assert env.observation_space(agent).shape == (dim,)
        assert env.observation_space(agent) == env._env.observation_space[i]
        assert env.observation_space(agent) is env.observation_space(agent)
    assert env.state_space.shape == (n * dim,)
    obs, infos = env.reset(seed=1)
    assert set(obs) == set(infos) == set(env.possible_agents)
    for agent in env.agents:
        assert env.observation_space(agent).contains(obs[agent])
    state = env.state()
    assert state.shape == env.state_space.shape and state.dtype == np.float32
    assert np.array_equal(state, np.concatenate([obs[a] for a in env.possible_agents]))
    obs, *_ = env.step(dict.fromkeys(env.agents, 1))
    assert env.state_space.contains(env.state())
    assert np.array_equal(env.state(), np.concatenate([obs[a] for a in env.possible_agents]))


def test_sensor_range_changes_the_observation_size() -> None:
    env = WarehouseEnv(layout="tiny-2ag", sensor_range=2)
    assert env.observation_space("robot_0").shape == (8 + 7 * 25,)
    env.reset(seed=0)
    assert env.state().shape == env.state_space.shape == (2 * (8 + 7 * 25),)


def test_layouts_short_names_and_rware_ids() -> None:
    for name in (
        "tiny-2ag",
        "tiny-4ag",
        "small-4ag",
        "medium-6ag",
        "large-8ag-hard",
        "tiny-2ag-easy",
    ):
        assert name in LAYOUTS
    assert resolve_layout("small-4ag") == ("small-4ag", "rware-small-4ag-v2")
    assert resolve_layout("rware-tiny-4ag-hard-v2") == ("tiny-4ag-hard", "rware-tiny-4ag-hard-v2")
    assert len(WarehouseEnv(layout="rware-tiny-4ag-v2").possible_agents) == 4


def test_unknown_layout_is_one_sentence_naming_the_valid_ones() -> None:
    with pytest.raises(ConfigError) as err:
        WarehouseEnv(layout="tiny-2agg")
    msg = str(err.value)
    assert "'tiny-2agg'" in msg and "tiny, small, medium, large" in msg and "1..19" in msg
    assert "-easy or -hard" in msg and "Did you mean 'tiny-2ag'?" in msg
    assert "\n" not in msg and msg.endswith("?")
    with pytest.raises(ConfigError, match="unknown rware layout 42"):
        WarehouseEnv(layout=42)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"difficulty": "medium"}, "difficulty must be one of easy, normal, hard"),
        ({"layout": "tiny-2ag-easy", "difficulty": "hard"}, "contradicts layout 'tiny-2ag-easy'"),
        ({"reward_type": "team"}, "reward_type must be one of individual, global, two-stage"),
        ({"max_steps": 0}, "max_steps must be an integer >= 1"),
        ({"sensor_range": 0}, "sensor_range must be an integer >= 1"),
        ({"request_queue_size": 32}, r"request_queue_size must be an integer in \[1, 31\]"),
        ({"render_mode": "human"}, "render_mode must be None or 'rgb_array'"),
    ],
)
def test_bad_kwargs_are_one_sentence(kwargs: dict, needle: str) -> None:
    with pytest.raises(ConfigError, match=needle):
        WarehouseEnv(**kwargs)


def test_difficulty_sets_the_request_queue() -> None:
    assert WarehouseEnv(layout="tiny-4ag").request_queue_size == 4
    assert WarehouseEnv(layout="tiny-4ag-easy").request_queue_size == 8
    assert WarehouseEnv(layout="tiny-4ag", difficulty="hard").request_queue_size == 2
    assert WarehouseEnv(layout="tiny-4ag", request_queue_size=3).request_queue_size == 3
    env = WarehouseEnv(layout="tiny-2ag", difficulty="easy")
    env.reset(seed=0)
    assert len(env._env.request_queue) == 4


def test_episode_ends_after_max_steps_all_truncated_and_agents_empty() -> None:
    env = WarehouseEnv(layout="tiny-4ag", max_steps=25)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for t in range(1, 26):
        assert len(env.agents) == 4
        _, _, term, trunc, _ = env.step({a: int(rng.integers(5)) for a in env.agents})
        assert not any(term.values())
        assert all(trunc.values()) == (t == 25) and any(trunc.values()) == (t == 25)
    assert set(trunc) == set(env.possible_agents) and env.agents == [] and env.steps == 25
    with pytest.raises(gym.error.ResetNeeded, match="call reset"):
        env.step({})
    env.reset()
    assert env.agents == env.possible_agents and env.steps == 0 and env.deliveries == 0


def test_default_horizon_is_rwares_500_steps() -> None:
    env = WarehouseEnv()
    env.reset(seed=0)
    for _ in range(499):
        env.step(dict.fromkeys(env.agents, 0))
    assert len(env.agents) == 2
    *_, trunc, _ = env.step(dict.fromkeys(env.agents, 0))
    assert all(trunc.values()) and env.agents == []


def test_missing_or_bad_actions_are_one_sentence() -> None:
    env = WarehouseEnv()
    env.reset(seed=0)
    with pytest.raises(ConfigError, match="missing robot_1"):
        env.step({"robot_0": 1})
    with pytest.raises(ConfigError, match=r"action of robot_1 must be an integer in \[0, 5\)"):
        env.step({"robot_0": 1, "robot_1": 5})
    with pytest.raises(UnknownNameError, match="unknown agent 'robot_9'"):
        env.observation_space("robot_9")


def _stage_two_deliveries(env: WarehouseEnv) -> list[tuple[int, int]]:
    """Put robot_0 and robot_1 one step north of the two goals, facing south, each carrying a
    requested shelf, and the other robots far away, so that two FORWARDs deliver both shelves.

    Returns the shelves' home cells (now free shelf cells, off the highway).
    """
    w = env._env
    shelves = w.request_queue[:2]
    homes = [(s.x, s.y) for s in shelves]
    spare = [(x, y) for y in range(3) for x in range(w.grid_size[1])]
    for robot in w.agents[2:]:
        robot.x, robot.y = spare.pop()
        robot.carrying_shelf = None
    for robot, shelf, (gx, gy) in zip(w.agents[:2], shelves, w.goals, strict=True):
        robot.x, robot.y, robot.dir = gx, gy - 1, Direction.DOWN
        shelf.x, shelf.y = gx, gy - 1
        robot.carrying_shelf = shelf
    w._recalc_grid()
    return homes


@pytest.mark.parametrize("reward_type", ["individual", "global", "two-stage"])
def test_constructed_deliveries_are_counted(reward_type: str) -> None:
    env = WarehouseEnv(layout="tiny-4ag", reward_type=reward_type)
    env.reset(seed=0)
    homes = _stage_two_deliveries(env)
    noop, fwd = Action.NOOP.value, Action.FORWARD.value
    _, rew, _, _, infos = env.step(
        {"robot_0": fwd, "robot_1": fwd, "robot_2": noop, "robot_3": noop}
    )
    assert env.deliveries == 2 and all(i["deliveries"] == 2 for i in infos.values())
    expected = {
        "individual": [1.0, 1.0, 0.0, 0.0],
        "global": [2.0, 2.0, 2.0, 2.0],
        "two-stage": [0.5, 0.5, 0.0, 0.0],
    }[reward_type]
    assert [rew[a] for a in env.possible_agents] == expected
    # Carry robot_0's delivered shelf home and put it down: two-stage rewards pay the second
    # half for that, which is not a delivery.
    w = env._env
    robot = w.agents[0]
    robot.x, robot.y = homes[0]
    robot.carrying_shelf.x, robot.carrying_shelf.y = homes[0]
    w._recalc_grid()
    _, rew, *_ = env.step(dict.fromkeys(env.agents, noop) | {"robot_0": Action.TOGGLE_LOAD.value})
    assert robot.carrying_shelf is None
    assert rew["robot_0"] == (0.5 if reward_type == "two-stage" else 0.0)
    assert env.deliveries == 2


def test_deliveries_agree_across_reward_types_and_equal_individual_rewards() -> None:
    """The dynamics ignore the reward type: one seed and one action stream deliver the same."""
    counts, individual_sum = {}, 0.0
    for reward_type in ("individual", "global", "two-stage"):
        env = WarehouseEnv(layout="tiny-2ag-easy", reward_type=reward_type, max_steps=300)
        env.reset(seed=7)
        _stage_two_deliveries(env)
        rng = np.random.default_rng(11)
        first = True
        while env.agents:
            if first:  # deliver the two staged shelves, then act at random
                actions = dict.fromkeys(env.agents, Action.FORWARD.value)
                first = False
            else:
                actions = {a: int(rng.integers(5)) for a in env.agents}
            _, rew, *_ = env.step(actions)
            if reward_type == "individual":
                individual_sum += sum(rew.values())
        counts[reward_type] = env.deliveries
    assert counts["individual"] >= 2
    assert counts["individual"] == counts["global"] == counts["two-stage"] == individual_sum


def test_render_without_display_is_one_sentence(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    import sys

    if not sys.platform.startswith("linux"):
        pytest.skip("the DISPLAY check is Linux's")
    with pytest.raises(ConfigError, match="needs an X display"):
        WarehouseEnv(render_mode="rgb_array")
    with pytest.warns(UserWarning, match="render_mode=None"):
        assert WarehouseEnv().render() is None
