"""Finite MDPs and exact dynamic programming (knows nothing about Gymnasium).

>>> from tdlab.mdp import solve
>>> from tdlab.mdp.examples import two_state_mdp
>>> solve(two_state_mdp(), "policy-iteration").V
array([19., 20.])
"""

from tdlab.mdp.convert import from_env, from_transition_table
from tdlab.mdp.finite import FiniteMDP, sample_transitions
from tdlab.mdp.solvers import (
    SOLVERS,
    FiniteHorizonResult,
    SolveResult,
    backward_induction,
    evaluate_policy,
    greedy_policy,
    modified_policy_iteration,
    policy_iteration,
    q_from_v,
    solve,
    value_iteration,
)

__all__ = [
    "SOLVERS",
    "FiniteHorizonResult",
    "FiniteMDP",
    "SolveResult",
    "backward_induction",
    "evaluate_policy",
    "from_env",
    "from_transition_table",
    "greedy_policy",
    "modified_policy_iteration",
    "policy_iteration",
    "q_from_v",
    "sample_transitions",
    "solve",
    "value_iteration",
]
