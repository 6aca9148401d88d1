"""IPPO and MAPPO: PPO over the rows of every agent, one shared network.

* ``ippo`` (independent PPO with parameter sharing; de Witt et al. 2020, "Is
  independent learning all you need in the StarCraft multi-agent challenge?"):
  every agent of every env copy is one row of tdlab's PPO
  (:class:`tdlab.deep.ppo.PPO`), so a rollout is ``n_steps x copies x agents``
  samples, one policy and one value network act and learn for all agents, and
  the agent's one-hot id in the input lets them behave differently. Each row
  has its own reward, end flags, GAE and value (its agent's own return).
* ``mappo`` (Yu et al. 2022): the same actor, and a centralized critic that
  sees the env's global ``state()`` and the agent id instead of the agent's
  own observation (the rows carry ``[observation | id | state]``; the actor
  reads the first two parts, the critic the last two; see
  :class:`tdlab.deep.actor_critic.ActorCritic`'s ``slices``).

Nothing of PPO is copied: the rows are a Gymnasium ``VectorEnv``
(:class:`tdlab.marl.vector.AgentRows`) and PPO takes it as it is, with its
update, schedules, normalizers, checkpoints and action masks (heterogeneous
action counts are padded and masked). ``num_envs`` is the number of env
copies and ``vectorization = "async"`` runs each copy in its own process (one
SUMO simulation each). Steps (``total_steps``, ``agent.steps``) count agent
transitions, ``agents x`` the env's steps (:attr:`IPPO.env_steps`).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from tdlab.deep import common
from tdlab.deep.ppo import PPO, PPOConfig
from tdlab.errors import ConfigError
from tdlab.marl.common import AgentRowsLearner


@dataclasses.dataclass
class IPPOConfig(PPOConfig):
    """Hyperparameters of :class:`IPPO`: PPO's (see :class:`~tdlab.deep.ppo.PPOConfig`).

    ``num_envs`` counts env copies (each holding all agents); ``vectorization``
    is "sync" (every copy in this process) or "async" (a process per copy).
    """

    def __post_init__(self) -> None:
        super().__post_init__()
        common.check_choice("vectorization", self.vectorization, ("sync", "async"))
        if self.rollout_workers:
            raise ConfigError(
                "the multi-agent PPOs collect rollouts in this process; set rollout_workers = 0 "
                "(use vectorization = 'async' for a process per env copy)."
            )


@dataclasses.dataclass
class MAPPOConfig(IPPOConfig):
    """Hyperparameters of MAPPO: IPPO's; the critic's input is the global state and the agent id."""


class IPPO(AgentRowsLearner, PPO):
    """PPO for a PettingZoo parallel env, one row per agent (see the module docstring).

    Args:
        env: a tdlab multi-agent id, a ``ParallelEnv`` (or AEC env) instance, or a
            function that makes one.
        config: the hyperparameters.
        seed: seeds the network, the sampling, the minibatches and the env resets.
    """

    centralized = False

    def __init__(self, env: Any, config: IPPOConfig, seed: int = 0, name: str = "ippo") -> None:
        rows = self.make_rows(env, config, with_state=self.centralized, same_step=False)
        if self.centralized:
            config.input_slices = (rows.actor_slice, rows.critic_slice)  # type: ignore[attr-defined]
        PPO.__init__(self, rows, config, seed, name)


class MAPPO(IPPO):
    """IPPO's actor with a centralized critic on the global state (Yu et al. 2022)."""

    centralized = True

    def __init__(self, env: Any, config: MAPPOConfig, seed: int = 0, name: str = "mappo") -> None:
        super().__init__(env, config, seed, name)


# ---------------------------------------------------------------------- registry hooks
def config_class(name: str) -> type:
    return MAPPOConfig if name == "mappo" else IPPOConfig


def build(
    name: str, env: Any, config: IPPOConfig, runs: int = 1, seed: int = 0, batched: Any = None
) -> IPPO:
    if runs != 1:
        raise ConfigError(f"{name} learns one run at a time; use --runs 1.")
    cls = MAPPO if name == "mappo" else IPPO
    return cls(env, config, seed, name)  # type: ignore[arg-type]
