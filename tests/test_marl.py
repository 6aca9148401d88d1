"""The multi-agent rows (tdlab.marl.vector) and the multi-agent PPOs (tdlab.marl.ppo)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
pytest.importorskip("torch")

from gymnasium import spaces  # noqa: E402
from pettingzoo import ParallelEnv  # noqa: E402
from pettingzoo.test import parallel_api_test  # noqa: E402

import tdlab  # noqa: E402
from tdlab.envs.multiagent import play_episodes  # noqa: E402
from tdlab.errors import ConfigError  # noqa: E402
from tdlab.marl.vector import AgentRows, FlatAgents  # noqa: E402


class Match(ParallelEnv):
    """Two agents, each shown a target (a Discrete observation) and paid 1 for choosing it.

    Heterogeneous on purpose: ``a_0`` has 2 targets and actions, ``a_1`` has 3.
    ``leave`` makes ``a_0`` leave after 3 steps; episodes last ``horizon`` steps.
    """

    metadata = {"name": "match_v0"}

    def __init__(
        self, horizon: int = 8, leave: bool = False, with_state: bool = True, same: bool = False
    ):
        self.render_mode = None
        self.possible_agents = ["a_0", "a_1"]
        self.k = {"a_0": 3 if same else 2, "a_1": 3}
        self.horizon, self.leave = horizon, leave
        if with_state:
            self.state_space = spaces.Box(0, 1, (5,), np.float32)
        self.rng = np.random.default_rng(0)
        self.agents: list[str] = []
        self._spaces = {a: spaces.Discrete(k) for a, k in self.k.items()}

    def observation_space(self, agent):
        return self._spaces[agent]

    def action_space(self, agent):
        return self._spaces[agent]

    def _observe(self):
        self.target = {a: int(self.rng.integers(self.k[a])) for a in self.possible_agents}
        return {a: self.target[a] for a in self.agents}

    def state(self):
        s = np.zeros(5, np.float32)
        s[self.target["a_0"]] = 1.0
        s[2 + self.target["a_1"]] = 1.0
        return s

    def reset(self, seed=None, options=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.agents = list(self.possible_agents)
        self.t = 0
        return self._observe(), {a: {} for a in self.agents}

    def step(self, actions):
        self.t += 1
        rewards = {a: float(actions[a] == self.target[a]) for a in self.agents}
        done = self.t >= self.horizon
        gone = self.leave and self.t == 3 and "a_0" in self.agents
        terms = {a: gone and a == "a_0" for a in self.agents}
        truncs = {a: done for a in self.agents}
        infos = {a: {} for a in self.agents}
        obs = self._observe()  # for every agent that acted, including those that just left
        self.agents = [] if done else [a for a in self.agents if not terms[a]]
        return obs, rewards, terms, truncs, infos


def test_the_toy_env_passes_pettingzoos_parallel_api_test():
    parallel_api_test(Match(), num_cycles=20)


def test_rows_pad_observations_add_ids_and_mask_missing_actions():
    flat = FlatAgents(Match())
    rows, info = flat.reset(seed=1)
    assert rows.shape == (2, 3 + 2) and flat.observation_space.shape == (2, 5)
    # a_0's one-hot of 2 padded with a zero, then the ids
    assert rows[0, 2] == 0.0 and rows[0, 3:].tolist() == [1.0, 0.0]
    assert rows[1, 3:].tolist() == [0.0, 1.0]
    assert rows[:, :3].sum(axis=1).tolist() == [1.0, 1.0]
    assert info["action_mask"].tolist() == [[True, True, False], [True, True, True]]
    with pytest.raises(ConfigError, match="action 2 for a_0, which has 2 actions"):
        flat.step(np.array([2, 0]))


def test_rows_carry_each_agents_reward_and_end_flags():
    env = Match(horizon=4)
    venv = AgentRows(lambda: Match(horizon=4), copies=2)
    obs, _ = venv.reset(seed=3)
    assert venv.num_envs == 4 and obs.shape == (4, 5)
    env.reset(seed=3)  # copy 0 is seeded with 3: the same targets
    targets = [env.target["a_0"], env.target["a_1"]]
    right = np.array([targets[0], targets[1], 0, 0])
    _, reward, term, trunc, _ = venv.step(right)
    assert reward[:2].tolist() == [1.0, 1.0]
    for _ in range(3):
        _, reward, term, trunc, info = venv.step(np.zeros(4, dtype=int))
    assert trunc.all() and not term.any()  # the time limit, in every row
    venv.close()


def test_an_agent_that_leaves_ends_its_row_and_then_idles():
    flat = FlatAgents(Match(horizon=6, leave=True))
    flat.reset(seed=0)
    for t in range(1, 7):
        rows, reward, terminated, truncated, info = flat.step(np.array([0, 0]))
        if t == 3:
            assert info["agent_terminated"].tolist() == [True, False]
        if t > 3:
            assert rows[0, :3].sum() == 0.0
            assert info["action_mask"][0].tolist() == [True, False, False]
            assert info["agent_rewards"][0] == 0.0
    assert truncated and not terminated


def test_mappo_needs_a_global_state_and_says_so():
    with pytest.raises(ConfigError, match="has no state"):
        tdlab.make_agent("mappo", lambda: Match(with_state=False), n_steps=8, batch_size=8)


def test_continuous_actions_are_refused_in_one_sentence():
    class Steer(Match):
        box = spaces.Box(-1, 1, (1,))

        def action_space(self, agent):
            return self.box

    with pytest.raises(ConfigError, match="Discrete actions only"):
        FlatAgents(Steer())


def test_one_env_instance_cannot_be_copied():
    with pytest.raises(ConfigError, match="need the env's id or a function"):
        tdlab.make_agent("ippo", Match(), num_envs=2, n_steps=8, batch_size=8)


def test_mappos_critic_reads_the_state_and_its_actor_does_not():
    agent = tdlab.make_agent("mappo", Match, n_steps=8, batch_size=8)
    net = agent.policy
    # rows [own obs (3) | id (2) | state (5)]
    assert net.slices == ((0, 5), (3, 10))
    assert net.pi_encoder.torso[0].in_features == 5 and net.vf_encoder.torso[0].in_features == 7


PG = {"num_envs": 2, "n_steps": 32, "batch_size": 64, "n_epochs": 4, "learning_rate": 3e-3}
DQN_KW = {
    "num_envs": 2,
    "learning_starts": 200,
    "exploration_fraction": 0.3,
    "learning_rate": 3e-3,
    "target_update_interval": 100,
    "batch_size": 64,
}


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["ippo", "mappo", "idqn"])
def test_the_shared_policy_learns_each_agents_own_mapping(algo):
    # Random play earns about 5.3 of 16 per episode (1/2 + 1/3 per step); both
    # agents must learn their own observation -> action map through one network.
    kw = DQN_KW if algo == "idqn" else PG
    agent = tdlab.make_agent(algo, Match, seed=0, **kw)
    agent.learn(total_steps=6000)
    result = play_episodes(lambda env, o, i: agent.act_all(o, i), Match, range(100, 120))
    assert result["returns"].shape == (20, 2)
    assert result["team"].mean() >= 15.0
    assert agent.env_steps == agent.steps // 2


def test_act_all_returns_an_action_per_present_agent_within_its_space():
    agent = tdlab.make_agent("ippo", Match, n_steps=8, batch_size=8)
    env = Match()
    obs, infos = env.reset(seed=0)
    for _ in range(5):
        actions = agent.act_all(obs, infos, deterministic=False)
        assert set(actions) == set(env.agents)
        assert all(0 <= actions[a] < env.k[a] for a in actions)
        obs, _, _, _, infos = env.step(actions)


def test_a_checkpoint_restores_the_policy():
    a = tdlab.make_agent("ippo", Match, seed=1, n_steps=16, batch_size=16)
    a.learn(total_steps=64)
    b = tdlab.make_agent("ippo", Match, seed=2, n_steps=16, batch_size=16)
    b.load_state_dict(a.state_dict())
    obs, infos = Match().reset(seed=5)
    assert a.act_all(obs, infos) == b.act_all(obs, infos)
    for pa, pb in zip(a.policy.parameters(), b.policy.parameters(), strict=True):
        assert np.array_equal(pa.detach().numpy(), pb.detach().numpy())


# ---------------------------------------------------------------------- iql
def test_iql_refuses_agents_with_different_action_counts():
    with pytest.raises(ConfigError, match="action counts differ"):
        tdlab.make_agent("iql", Match)


def test_iql_gives_each_agent_its_own_table_and_learns_its_mapping():
    # Both agents see one of 3 targets; the states are numbered in order of first sight.
    agent = tdlab.make_agent(
        "iql", lambda: Match(same=True), seed=0, alpha=0.5, epsilon=0.2, max_states=8
    )
    agent.learn(total_steps=600)
    assert agent.algo.Q.shape == (2, 8, 3)
    assert agent.episodes.tolist() == [75, 75]  # 600 steps of 8-step episodes, per agent
    result = play_episodes(
        lambda env, o, i: agent.act_all(o, i), lambda: Match(same=True), range(50, 60)
    )
    assert result["team"].mean() == 16.0
    # unseen observations number nothing at acting time
    assert len(agent.batch.disc[0].ids) == 3


def test_iql_says_when_the_tables_are_full():
    agent = tdlab.make_agent("iql", lambda: Match(same=True), max_states=2)
    with pytest.raises(ConfigError, match="more than max_states = 2"):
        agent.learn(total_steps=50)


def test_same_step_rows_keep_the_last_steps_reward_and_final_observation():
    venv = AgentRows(lambda: Match(horizon=2), copies=1, same_step=True)
    venv.reset(seed=4)
    env = Match(horizon=2)
    env.reset(seed=4)
    env.step({"a_0": 0, "a_1": 0})
    last = [env.target["a_0"], env.target["a_1"]]  # the targets of the episode's last step
    venv.step(np.zeros(2, dtype=int))
    obs, reward, term, trunc, info = venv.step(np.array(last))
    assert reward.tolist() == [1.0, 1.0] and trunc.all() and not term.any()
    assert info["_final_obs"].all()
    final = np.stack(info["final_obs"])
    assert final.shape == (2, 5) and final[:, 3:].tolist() == [[1.0, 0.0], [0.0, 1.0]]
    assert info["final_info"]["action_mask"].tolist() == [[True, True, False], [True] * 3]
    venv.close()


def test_a_single_agent_algorithm_on_a_multi_agent_id_is_one_sentence():
    with pytest.raises(
        ConfigError, match="multi-agent env and dqn a single-agent algorithm; use one of iql"
    ):
        tdlab.make_agent("dqn", "tdlab/TrafficSignals-v0")
    with pytest.raises(ConfigError, match="not one of tdlab's multi-agent envs"):
        tdlab.make_agent("ippo", "CartPole-v1")
