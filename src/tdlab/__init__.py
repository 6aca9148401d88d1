"""tdlab: reinforcement learning from the Bellman equations to deep agents.

``import tdlab`` registers the ``tdlab/...`` Gymnasium ids and stays light: no
torch, matplotlib or rich until something asks for them.
"""

from __future__ import annotations

from typing import Any

from tdlab.envs import register_envs as _register_envs

__version__ = "0.1.0"

# Make every ``tdlab/...`` id available to ``gymnasium.make`` on ``import tdlab``.
_register_envs()


def make_agent(algo: str, env: Any, **kwargs: Any) -> Any:
    """Build any learner by name; see :func:`tdlab.agents.make_agent`."""
    from tdlab.agents import make_agent as _make

    return _make(algo, env, **kwargs)


def train(algo: str | None = None, env_id: str | None = None, **kwargs: Any) -> dict[str, Any]:
    """Train into a run directory and return the summary; see :func:`tdlab.run.harness.train`."""
    from tdlab.run.harness import train as _train

    return _train(algo, env_id, **kwargs)


def __getattr__(name: str) -> Any:
    if name == "ALGORITHMS":
        from tdlab.agents import ALGORITHMS

        return ALGORITHMS
    raise AttributeError(f"module 'tdlab' has no attribute {name!r}")
