"""Independent DQN with parameter sharing: tdlab's DQN over the rows of every agent.

Every agent of every env copy is one row of :class:`tdlab.deep.dqn.DQN` (its
replay buffer, target network, exploration schedule and action masks
unchanged): one Q-network, the one-hot agent id in its input, all agents'
transitions in one buffer (Tampuu et al. 2017 ran one DQN per agent; sharing
the network, as Gupta et al. 2017 and Terry et al. 2020 do, is what scales
to many junctions). The rows (:class:`tdlab.marl.vector.AgentRows`) autoreset
on the same step, as DQN's runner expects, so a time limit's last
observation is bootstrapped. Steps count agent transitions.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from tdlab.deep.dqn import DQN, DQNConfig
from tdlab.errors import ConfigError
from tdlab.marl.common import AgentRowsLearner


@dataclasses.dataclass
class IDQNConfig(DQNConfig):
    """DQN's hyperparameters (:class:`~tdlab.deep.dqn.DQNConfig`); ``num_envs`` counts env copies."""


class IDQN(AgentRowsLearner, DQN):
    """DQN for a PettingZoo parallel env, one row per agent, one shared Q-network.

    Args:
        env: a tdlab multi-agent id, a ``ParallelEnv`` (or AEC env), or a function making one.
        config: the hyperparameters.
        seed: seeds the network, exploration, replay sampling and env resets.
    """

    def __init__(self, env: Any, config: IDQNConfig, seed: int = 0, name: str = "idqn") -> None:
        rows = self.make_rows(env, config, with_state=False, same_step=True)
        DQN.__init__(self, rows, config, seed, name)


def config_class(name: str) -> type:
    return IDQNConfig


def build(
    name: str, env: Any, config: IDQNConfig, runs: int = 1, seed: int = 0, batched: Any = None
) -> IDQN:
    if runs != 1:
        raise ConfigError(f"{name} learns one run at a time; use --runs 1.")
    return IDQN(env, config, seed, name)
