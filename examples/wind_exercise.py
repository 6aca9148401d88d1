"""The chapter's exercise: wind pushes Right moves Up 10% of the time. How does the Q-table change?

Q-learning on the book's 3x4 grid, once without wind and once with a 10% gust
on every Right move; the exact optimal values (DP) are printed beside the
learned greedy policy's value, and the Q-tables side by side.

Run: ``python examples/wind_exercise.py``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import tdlab
from tdlab.mdp import from_env, solve
from tdlab.mdp.solvers import start_value
from tdlab.tabular.utils import format_q_table


def main(argv: list[str] | None = None) -> dict[str, dict[str, float]]:
    results = {}
    for gust in (0.0, 0.1):
        env = gym.make("tdlab/GridWorld-v0", map="book", gust=gust)
        mdp = from_env(env)
        opt = solve(mdp, "policy-iteration")
        agent = tdlab.make_agent("q-learning", env, runs=20, seed=0, alpha=0.2, epsilon=0.2)
        agent.learn(episodes=1000)
        learned = float(np.mean([start_value(mdp, p) for p in agent.greedy_policy()]))
        best = float(mdp.start @ opt.V)
        print(
            f"gust {gust:.0%}: optimal start value {best:.3f}, learned greedy policies {learned:.3f} (mean of 20 runs)"
        )
        print(format_q_table(agent.algo.greedy_q(), env))
        results[f"gust={gust}"] = {"optimal": best, "learned": learned}
    return results


if __name__ == "__main__":
    main()
