"""Small textbook MDPs: the three-state MDP, a 1-D corridor with a trap,
Sutton & Barto's random walk and their maximization-bias example.

Each env builds its exact :class:`~tdlab.mdp.FiniteMDP` (dense: these models are
tiny) and ``step()`` samples from it. Rewards are paid on arrival: the reward of
a transition is fixed by the state it ends in (the maximization-bias MDP adds
Gaussian noise to B's rewards). Terminal states are absorbing self-loops with
reward 0.
"""

from __future__ import annotations

import string

import numpy as np

from tdlab.envs._checks import check_float, check_int
from tdlab.envs.base import FiniteEnv
from tdlab.mdp.finite import FiniteMDP

LEFT, RIGHT = 0, 1


def _corridor_mdp(
    n_states: int,
    start: int,
    slip: float,
    arrival_reward: np.ndarray,
    gamma: float,
    state_names: list[str],
) -> FiniteMDP:
    """Left/Right moves on a line whose two end states are terminal.

    ``arrival_reward[s2]`` is the reward of entering ``s2``; with probability
    ``slip`` a move goes the opposite way.
    """
    S = n_states
    P = np.zeros((2, S, S))
    R = np.zeros((2, S, S))
    inner = np.arange(1, S - 1)
    for a, step in ((LEFT, -1), (RIGHT, +1)):  # loop over actions only
        for s2, p in ((inner + step, 1.0 - slip), (inner - step, slip)):
            P[a, inner, s2] += p
            R[a, inner, s2] = arrival_reward[s2]
        P[a, [0, S - 1], [0, S - 1]] = 1.0  # terminal self-loops, reward 0
    terminal = np.zeros(S, dtype=bool)
    terminal[[0, S - 1]] = True
    return FiniteMDP(
        P,
        R,
        gamma=gamma,
        terminal=terminal,
        start=start,
        state_names=state_names,
        action_names=["Left", "Right"],
    )


class ThreeStateEnv(FiniteEnv):
    """The chapter's three-state MDP.

    ## Description
    ::

        [S1] <--Left-- (S2) --Right--> [S3]
         +1                   (slip: S1)  +10

    The episode starts in S2; S1 and S3 are terminal. One decision, so the
    values need no iteration: at ``gamma = 0.9`` (or any gamma),
    ``V(S2) = 10`` with ``slip = 0`` and ``0.8 * 10 + 0.2 * 1 = 8.2`` with
    ``slip = 0.2``.

    ## Observation space
    ``Discrete(3)``: 0 S1, 1 S2, 2 S3.

    ## Action space
    ``Discrete(2)``: 0 Left, 1 Right.

    ## Rewards
    +1 on arrival in S1, +10 on arrival in S3.

    ## Dynamics
    Left from S2 reaches S1. Right from S2 reaches S3 with probability
    ``1 - slip`` and S1 with probability ``slip``.

    ## Arguments
    * ``slip``: probability in ``[0, 1]`` that Right lands in S1 (default 0).
    * ``render_mode``: ``"ansi"``, ``"rgb_array"`` or None.

    >>> env = ThreeStateEnv(slip=0.2)
    >>> env.reset(seed=0)[0], env.mdp.R_sa[:, 1].tolist()
    (1, [1.0, 8.2])
    """

    default_gamma = 0.9

    def __init__(self, slip: float = 0.0, render_mode: str | None = None) -> None:
        self.slip = check_float("slip", slip, 0.0, 1.0)
        P = np.zeros((2, 3, 3))
        P[:, 0, 0] = P[:, 2, 2] = 1.0
        P[LEFT, 1, 0] = 1.0
        P[RIGHT, 1, 2] = 1.0 - self.slip
        P[RIGHT, 1, 0] += self.slip
        R = np.zeros((2, 3, 3))
        R[:, 1, 0] = 1.0
        R[:, 1, 2] = 10.0
        mdp = FiniteMDP(
            P,
            R,
            gamma=self.default_gamma,
            terminal=[0, 2],
            start=1,
            state_names=["S1", "S2", "S3"],
            action_names=["Left", "Right"],
        )
        super().__init__(mdp, render_mode=render_mode)

    def render_ansi(self) -> str:
        """``[S1] (S2) [S3]`` with the agent's state starred."""
        cells = ["[S1]", "(S2)", "[S3]"]
        cells[self.s] += "*"
        return " ".join(cells) + "\n"


class ChainEnv(FiniteEnv):
    """The chapter's 1-D corridor with a trap at one end and a goal at the other.

    ## Description
    With the default ``length=6``::

        +------+-----+-----+-----+-----+------+
        | trap |  1  |  2  |  3  |  4  | goal |
        +------+-----+-----+-----+-----+------+
           0      ^                       5
                start

    Cell 0 is a trap and cell ``length - 1`` the goal, both terminal. The agent
    starts in cell 1, right next to the trap, so one wrong step ends the episode
    badly (in the chapter's listing the trap could never be reached).

    ## Observation space
    ``Discrete(length)``: the cell index.

    ## Action space
    ``Discrete(2)``: 0 Left, 1 Right.

    ## Rewards
    ``trap_reward`` (-10) on arrival in the trap, ``goal_reward`` (+10) on
    arrival in the goal, ``step_reward`` (-1) for every other move.

    ## Dynamics
    A move goes one cell in the chosen direction with probability ``1 - slip``
    and one cell the opposite way with probability ``slip``.

    ## Arguments
    * ``length``: number of cells, an integer >= 3 (default 6).
    * ``slip``: probability in ``[0, 1]`` that a move goes the opposite way
      (default 0).
    * ``step_reward``, ``trap_reward``, ``goal_reward``: rewards as above.
    * ``render_mode``: ``"ansi"``, ``"rgb_array"`` or None.

    >>> env = ChainEnv()
    >>> env.reset(seed=0)[0], env.step(0)[1:3]
    (1, (-10.0, True))
    """

    default_gamma = 0.9

    def __init__(
        self,
        length: int = 6,
        slip: float = 0.0,
        step_reward: float = -1.0,
        trap_reward: float = -10.0,
        goal_reward: float = 10.0,
        render_mode: str | None = None,
    ) -> None:
        self.length = check_int("length", length, 3)
        self.slip = check_float("slip", slip, 0.0, 1.0)
        self.step_reward = check_float("step_reward", step_reward)
        self.trap_reward = check_float("trap_reward", trap_reward)
        self.goal_reward = check_float("goal_reward", goal_reward)
        reward = np.full(self.length, self.step_reward)
        reward[0], reward[-1] = self.trap_reward, self.goal_reward
        names = ["trap", *(str(i) for i in range(1, self.length - 1)), "goal"]
        mdp = _corridor_mdp(self.length, 1, self.slip, reward, self.default_gamma, names)
        super().__init__(mdp, render_mode=render_mode)

    def render_ansi(self) -> str:
        """The corridor as ``T A . . . G`` with the agent as ``A``."""
        cells = ["T", *["."] * (self.length - 2), "G"]
        cells[self.s] = "A"
        return " ".join(cells) + "\n"


class RandomWalkEnv(FiniteEnv):
    """Sutton & Barto's random walk (Example 6.2, and the 19-state walk of Ch. 7).

    ## Description
    With the default ``n=5``::

        [left] - A - B - (C) - D - E - [right]
                         start          +1

    ``n`` non-terminal states (1..n, named A, B, C, ... for ``n <= 26``) lie
    between two terminal states 0 and ``n + 1``; the walk starts in the middle,
    state ``(n + 1) // 2``. The textbook's random walk is the uniform-random
    policy on this MDP; its true values are ``V(k) = k / (n + 1)`` with the
    default rewards and ``gamma = 1``. The 19-state walk of Chapter 7 is
    ``RandomWalkEnv(n=19, left_reward=-1)`` (``V(k) = k / 10 - 1``).

    ## Observation space
    ``Discrete(n + 2)``: 0 the left end, 1..n the walk's states, n + 1 the right end.

    ## Action space
    ``Discrete(2)``: 0 Left, 1 Right (deterministic moves).

    ## Rewards
    ``right_reward`` (+1) on entering the right end, ``left_reward`` (0) on
    entering the left end, 0 otherwise.

    ## Dynamics
    Left moves one state left, Right one state right.

    ## Arguments
    * ``n``: number of non-terminal states, an integer >= 1 (default 5).
    * ``left_reward``: reward of entering the left end (default 0; -1 for the
      19-state book variant).
    * ``right_reward``: reward of entering the right end (default +1).
    * ``render_mode``: ``"ansi"``, ``"rgb_array"`` or None.

    >>> env = RandomWalkEnv()
    >>> env.mdp.state_names
    ['left', 'A', 'B', 'C', 'D', 'E', 'right']
    >>> env.reset(seed=0)[0]
    3
    """

    default_gamma = 1.0

    def __init__(
        self,
        n: int = 5,
        left_reward: float = 0.0,
        right_reward: float = 1.0,
        render_mode: str | None = None,
    ) -> None:
        self.n = check_int("n", n, 1)
        self.left_reward = check_float("left_reward", left_reward)
        self.right_reward = check_float("right_reward", right_reward)
        reward = np.zeros(self.n + 2)
        reward[0], reward[-1] = self.left_reward, self.right_reward
        if self.n <= 26:
            inner = list(string.ascii_uppercase[: self.n])
        else:
            inner = [str(i) for i in range(1, self.n + 1)]
        names = ["left", *inner, "right"]
        start = (self.n + 1) // 2
        mdp = _corridor_mdp(self.n + 2, start, 0.0, reward, self.default_gamma, names)
        super().__init__(mdp, render_mode=render_mode)

    def render_ansi(self) -> str:
        """The walk as ``[ A B C D E ]`` with the agent's state in brackets."""
        names = self.mdp.state_names[1:-1]
        cells = [f"<{x}>" if i + 1 == self.s else x for i, x in enumerate(names)]
        left = "<|" if self.s == 0 else "|"
        right = "|>" if self.s == self.n + 1 else "|"
        return f"{left} {' '.join(cells)} {right}\n"


class MaximizationBiasEnv(FiniteEnv):
    """Sutton & Barto's maximization-bias MDP (Example 6.7, Figure 6.5).

    ## Description
    ::

        [end] <-- B <--left-- (A) --right--> [end]
              N(-0.1, 1)

    The episode starts in A. Right ends it at once with reward 0; left moves to
    B with reward 0, and every action in B ends the episode with a reward drawn
    from ``N(mean, std^2)``. Left is worse in expectation (``mean = -0.1``), but
    the maximum of many noisy estimates of B's actions looks positive for a
    while, which is what lures Q-learning left.

    ## Observation space
    ``Discrete(4)``: 0 the left end, 1 B, 2 A, 3 the right end.

    ## Action space
    ``Discrete(max(2, n_actions_b))``. A FiniteMDP has one action set for all
    states, so A gets as many actions as B: in A the even actions go left and
    the odd ones right (with the default 10 actions, five of each), which keeps
    the book's odds: a random action goes left half the time, and an
    epsilon-greedy policy that prefers right still goes left ``epsilon / 2``
    of the time. In B every action ends the episode the same way.

    ## Rewards
    0 for every move out of A; ``N(mean, std^2)`` for every action in B.

    ## Arguments
    * ``n_actions_b``: number of actions in B, an integer >= 1 (default 10).
    * ``mean``, ``std``: the reward distribution of B's actions (-0.1, 1).
    * ``render_mode``: ``"ansi"``, ``"rgb_array"`` or None.

    >>> env = MaximizationBiasEnv()
    >>> env.reset(seed=0)[0], env.step(1)[1:3], env.mdp.num_actions
    (2, (0.0, True), 10)
    """

    default_gamma = 1.0

    def __init__(
        self,
        n_actions_b: int = 10,
        mean: float = -0.1,
        std: float = 1.0,
        render_mode: str | None = None,
    ) -> None:
        self.n_actions_b = check_int("n_actions_b", n_actions_b, 1)
        self.mean = check_float("mean", mean)
        self.std = check_float("std", std, 0.0)
        A = max(2, self.n_actions_b)
        END_L, B, STATE_A, END_R = 0, 1, 2, 3
        P = np.zeros((A, 4, 4))
        P[:, END_L, END_L] = P[:, END_R, END_R] = 1.0  # terminal self-loops
        left = np.arange(A) % 2 == 0
        P[left, STATE_A, B] = 1.0
        P[~left, STATE_A, END_R] = 1.0
        P[:, B, END_L] = 1.0
        R = np.zeros((A, 4))
        R[:, B] = self.mean
        std_sa = np.zeros((A, 4))
        std_sa[:, B] = self.std
        names = [("left" if a % 2 == 0 else "right") + ("" if a < 2 else str(a)) for a in range(A)]
        mdp = FiniteMDP(
            P,
            R,
            gamma=self.default_gamma,
            terminal=[END_L, END_R],
            start=STATE_A,
            state_names=["end-left", "B", "A", "end-right"],
            action_names=names,
            reward_std=std_sa,
        )
        super().__init__(mdp, render_mode=render_mode)

    def render_ansi(self) -> str:
        """``[end] B (A) [end]`` with the agent's state starred."""
        cells = ["[end]", "B", "(A)", "[end]"]
        cells[self.s] += "*"
        return " ".join(cells) + "\n"
