"""Small MDPs whose values are worked by hand (used in docs and tests)."""

from __future__ import annotations

import numpy as np

from tdlab.mdp.finite import FiniteMDP


def two_state_mdp(gamma: float = 0.9) -> FiniteMDP:
    """Two states, actions Stay (0) and Switch (1), deterministic.

    Rewards: in state 0, Stay pays 0 and Switch pays 1; in state 1, Stay pays 2
    and Switch pays 0. By hand at gamma 0.9: staying in state 1 forever is worth
    ``V*(1) = 2 / (1 - 0.9) = 20``, and from state 0 switching once is worth
    ``V*(0) = 1 + 0.9 * 20 = 19``; the optimal policy is (Switch, Stay).

    >>> two_state_mdp().num_states
    2
    """
    P = np.zeros((2, 2, 2))
    P[0] = np.eye(2)
    P[1] = np.array([[0.0, 1.0], [1.0, 0.0]])
    R = np.array([[0.0, 2.0], [1.0, 0.0]])
    return FiniteMDP(P, R, gamma, state_names=["s0", "s1"], action_names=["Stay", "Switch"])
