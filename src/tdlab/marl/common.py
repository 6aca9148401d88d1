"""What the multi-agent learners over agent rows share: the env factory, the rows, acting."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from tdlab.errors import ConfigError
from tdlab.marl.vector import AgentRows


def env_factory(env: Any, copies: int) -> Callable[[], Any]:
    """A function making the parallel env: from an id, a factory, or one instance (one copy only)."""
    from tdlab.envs.multiagent import as_parallel, is_multiagent_id, make_parallel

    if isinstance(env, str):
        if not is_multiagent_id(env):
            raise ConfigError(
                f"{env!r} is not one of tdlab's multi-agent envs; pass its id, a PettingZoo "
                f"ParallelEnv, or a function that makes one."
            )
        return lambda: make_parallel(env)
    if callable(env) and not hasattr(env, "possible_agents"):
        return lambda: as_parallel(env())
    par = as_parallel(env)
    if copies != 1:
        raise ConfigError(
            f"num_envs = {copies} copies need the env's id or a function that makes it, not one "
            f"env instance."
        )
    return lambda: par


class AgentRowsLearner:
    """A single-agent learner over :class:`~tdlab.marl.vector.AgentRows`, acting per agent.

    Subclasses call :meth:`make_rows` before their learner's ``__init__`` and
    get :meth:`act_all` (a parallel env's observations to every agent's action,
    through the learner's own ``act`` with each agent's row and mask) and
    :attr:`env_steps`.
    """

    rows: AgentRows
    agent_names: list[str]
    n_agents: int
    mask_dim: int | None
    steps: int
    act: Callable[..., Any]  # the learner's own (PPO's, DQN's): one row, its mask

    def make_rows(self, env: Any, config: Any, with_state: bool, same_step: bool) -> AgentRows:
        copies = int(config.num_envs)
        self.rows = AgentRows(
            env_factory(env, copies),
            copies=copies,
            processes=config.vectorization == "async",
            with_state=with_state,
            same_step=same_step,
        )
        self.agent_names = self.rows.agent_names
        self.n_agents = self.rows.n_agents
        self._format = self.rows.formatter()
        return self.rows

    @property
    def env_steps(self) -> int:
        """Steps of the env copies (``steps / agents``)."""
        return self.steps // self.n_agents

    def act_all(
        self,
        observations: dict[str, Any],
        infos: dict[str, Any] | None = None,
        deterministic: bool = True,
    ) -> dict[str, int]:
        """Every present agent's action for a parallel env's observations (and infos' masks)."""
        rows, masks = self._format(observations, infos or {})
        out: dict[str, int] = {}
        for i, a in enumerate(self.agent_names):
            if a in observations:
                mask = masks[i] if self.mask_dim is not None else None
                out[a] = int(self.act(rows[i], deterministic, mask))
        return out
