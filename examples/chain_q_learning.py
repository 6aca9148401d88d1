"""The chapter's first listing: Q-learning on the 1-D chain, then its SARSA modification.

Both learn to walk Right to the goal; the printed Q-tables prefer Right in every
non-terminal cell. The trap sits next to the start, so exploration pays for it.

Run: ``python examples/chain_q_learning.py``.
"""

from __future__ import annotations

import gymnasium as gym

import tdlab
from tdlab.tabular.utils import format_q_table


def main(argv: list[str] | None = None) -> dict[str, list[int]]:
    env = gym.make("tdlab/Chain-v0")
    out = {}
    for algo in ("q-learning", "sarsa"):
        agent = tdlab.make_agent(algo, env, alpha=0.5, epsilon=0.1, gamma=0.9, seed=0)
        agent.learn(episodes=200)
        print(f"{algo} after 200 episodes:")
        print(format_q_table(agent.algo.greedy_q(), env))
        out[algo] = agent.greedy_policy()[0].tolist()
    return out


if __name__ == "__main__":
    main()
