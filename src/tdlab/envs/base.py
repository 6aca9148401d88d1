"""A Gymnasium environment that samples from an exact :class:`~tdlab.mdp.FiniteMDP`.

Model and simulator cannot disagree: ``step()`` draws the next state and reward
from the very tables that :func:`tdlab.mdp.from_env` hands to the solvers.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from tdlab.mdp.finite import FiniteMDP, sample_start, sample_transitions


def env_name(env: Any) -> str:
    """The env's Gymnasium id, or its class name when it has no spec (for messages)."""
    spec = getattr(env, "spec", None)
    return getattr(spec, "id", None) or type(getattr(env, "unwrapped", env)).__name__


class FiniteEnv(gym.Env):
    """Base class of tdlab's finite environments.

    Subclasses build a :class:`FiniteMDP` and pass it to ``__init__``; they may
    override :meth:`render_ansi` and :meth:`render_rgb` for a nicer picture.

    Observations are state indices (``Discrete(S)``), actions ``Discrete(A)``.
    ``terminated`` is True on arrival in a terminal state of the model; tdlab
    envs never truncate by themselves (a ``TimeLimit`` does, where registered).
    ``info`` holds ``prob``, the model's probability of the sampled transition.
    """

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}  # noqa: RUF012

    #: Discount factor the textbook uses with this problem (``tdlab solve`` default).
    default_gamma: float = 0.9

    def __init__(self, mdp: FiniteMDP, render_mode: str | None = None) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}."
            )
        self.mdp = mdp
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(mdp.num_states)
        self.action_space = spaces.Discrete(mdp.num_actions)
        self.s = 0
        self.last_action: int | None = None

    def get_mdp(self, gamma: float | None = None) -> FiniteMDP:
        """The exact model of this environment (optionally with another gamma)."""
        return self.mdp if gamma is None else self.mdp.with_gamma(gamma)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.s = int(sample_start(self.mdp, self.np_random)[0])
        self.last_action = None
        return self.s, {"prob": float(self.mdp.start[self.s])}

    def step(self, action: Any):
        a = int(action)
        if not self.action_space.contains(a):
            raise ValueError(
                f"action must be an integer in [0, {self.mdp.num_actions - 1}], got {action!r}."
            )
        nxt, rew = sample_transitions(self.mdp, [self.s], [a], self.np_random)
        self.s = int(nxt[0])
        self.last_action = a
        prob = float(self.mdp.__dict__["_sampler_cache"].last_prob[0])
        terminated = bool(self.mdp.terminal[self.s])
        return self.s, float(rew[0]), terminated, False, {"prob": prob}

    # ------------------------------------------------------------------ rendering
    def render(self):
        if self.render_mode == "ansi":
            return self.render_ansi()
        if self.render_mode == "rgb_array":
            return self.render_rgb()
        return None

    def render_ansi(self) -> str:
        names = self.mdp.state_names
        act = (
            ""
            if self.last_action is None
            else f" (after {self.mdp.action_names[self.last_action]})"
        )
        return f"state {names[self.s]}{act}\n"

    def render_rgb(self) -> np.ndarray:
        """One cell per state in a row: the current state red, terminal states dark."""
        S = self.mdp.num_states
        cell = 24
        img = np.full((cell, cell * S, 3), 235, dtype=np.uint8)
        for i in np.flatnonzero(self.mdp.terminal):
            img[:, i * cell : (i + 1) * cell] = (90, 90, 90)
        img[4:-4, self.s * cell + 4 : (self.s + 1) * cell - 4] = (200, 40, 40)
        img[:, ::cell] = 0
        return img
