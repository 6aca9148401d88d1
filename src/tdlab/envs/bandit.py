"""The k-armed bandit testbed of Sutton & Barto, Chapter 2."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from tdlab.envs._checks import check_bool, check_float, check_int


class BanditEnv(gym.Env):
    """The k-armed bandit testbed (Sutton & Barto, Section 2.3 and Exercise 2.5).

    ## Description
    Each arm ``a`` has a true value ``q*(a)``, drawn at every ``reset`` from
    ``N(mean, std^2)``. With ``nonstationary=True`` all arms start equal at
    ``mean`` (0 by default, as in the book) and after every step each ``q*(a)``
    takes an independent random-walk step ``N(0, walk_std^2)``.

    ## Observation space
    ``Discrete(1)``: the single state, always 0.

    ## Action space
    ``Discrete(k)``: the arm to pull.

    ## Rewards
    Pulling arm ``a`` pays ``N(q*(a), reward_std^2)``.

    ## Dynamics
    There is one state and no end: ``terminated`` and ``truncated`` are always
    False (a harness or a ``TimeLimit`` bounds the run). ``info`` holds
    ``optimal_action`` (``argmax q*``, ties to the lowest arm) and ``regret``
    (``max q* - q*(a)``), both for the values the pulled arm was paid from
    (before the random walk of that step).

    ## Arguments
    * ``k``: number of arms, an integer >= 1 (default 10).
    * ``nonstationary``: random-walk the true values (default False).
    * ``mean``, ``std``: distribution of ``q*`` at reset (default 0, 1).
    * ``reward_std``: reward noise (default 1), >= 0.
    * ``walk_std``: random-walk step size (default 0.01), >= 0.
    * ``render_mode``: ``"ansi"``, ``"rgb_array"`` or None.

    >>> env = BanditEnv(k=3)
    >>> obs, info = env.reset(seed=0)
    >>> obs, env.q_star.shape, info["optimal_action"] == env.optimal_action
    (0, (3,), True)
    """

    metadata: dict[str, Any] = {"render_modes": ["ansi", "rgb_array"], "render_fps": 30}

    def __init__(
        self,
        k: int = 10,
        nonstationary: bool = False,
        mean: float = 0.0,
        std: float = 1.0,
        reward_std: float = 1.0,
        walk_std: float = 0.01,
        render_mode: str | None = None,
    ) -> None:
        self.k = check_int("k", k, 1)
        self.nonstationary = check_bool("nonstationary", nonstationary)
        self.mean = check_float("mean", mean)
        self.std = check_float("std", std, 0.0)
        self.reward_std = check_float("reward_std", reward_std, 0.0)
        self.walk_std = check_float("walk_std", walk_std, 0.0)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, "
                f"got {render_mode!r}."
            )
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(1)
        self.action_space = spaces.Discrete(self.k)
        self._q: np.ndarray | None = None
        self.last_action: int | None = None

    @property
    def q_star(self) -> np.ndarray:
        """The arms' current true values, shape ``(k,)`` (a copy)."""
        if self._q is None:
            raise gym.error.ResetNeeded("call reset() before reading q_star on BanditEnv.")
        return self._q.copy()

    @property
    def optimal_action(self) -> int:
        """The arm with the highest true value now (ties to the lowest index)."""
        return int(np.argmax(self.q_star))

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        if self.nonstationary:
            self._q = np.full(self.k, self.mean)
        else:
            self._q = self.np_random.normal(self.mean, self.std, size=self.k)
        self.last_action = None
        return 0, {"optimal_action": self.optimal_action}

    def step(self, action: Any):
        if self._q is None:
            raise gym.error.ResetNeeded("call reset() before step() on BanditEnv.")
        a = int(action)
        if not self.action_space.contains(a):
            raise ValueError(f"action must be an arm in [0, {self.k - 1}], got {action!r}.")
        q = self._q
        reward = float(self.np_random.normal(q[a], self.reward_std))
        best = int(np.argmax(q))
        info = {"optimal_action": best, "regret": float(q[best] - q[a])}
        if self.nonstationary:
            self._q = q + self.np_random.normal(0.0, self.walk_std, size=self.k)
        self.last_action = a
        return 0, reward, False, False, info

    # ------------------------------------------------------------------ rendering
    def render(self):
        if self.render_mode == "ansi":
            return self.render_ansi()
        if self.render_mode == "rgb_array":
            return self.render_rgb()
        return None

    def render_ansi(self) -> str:
        """One line per arm: its true value, ``*`` on the best arm, ``<`` on the last pulled."""
        q = self.q_star
        best = int(np.argmax(q))
        lines = []
        for a, v in enumerate(q.tolist()):
            mark = ("*" if a == best else " ") + ("<" if a == self.last_action else " ")
            lines.append(f"arm {a:>3}: q* = {v:+.3f} {mark}")
        return "\n".join(lines) + "\n"

    def render_rgb(self) -> np.ndarray:
        """A bar chart of ``q*`` around a zero line; best arm green, last pulled red.

        Shape ``(120, 12 * k + 8, 3)``, uint8; bars are scaled to ``max |q*|``.
        """
        q = self.q_star
        bar, H = 12, 120
        img = np.full((H, bar * self.k + 8, 3), 250, dtype=np.uint8)
        mid = H // 2
        scale = (mid - 6) / max(float(np.max(np.abs(q))), 1e-9)
        best = int(np.argmax(q))
        for a, v in enumerate(q.tolist()):  # one bar per arm
            color = (40, 170, 60) if a == best else (120, 120, 200)
            if a == self.last_action:
                color = (210, 40, 40)
            h = int(round(abs(v) * scale))
            x0 = 4 + a * bar
            y0, y1 = (mid - h, mid) if v >= 0 else (mid, mid + h)
            img[y0:y1, x0 + 1 : x0 + bar - 1] = color
        img[mid, :] = 0
        return img
