"""The chapter's mini project: SARSA solves the 5x5 maze; learning curve of steps to the goal.

Averaged over 50 independent runs (one batched call), the number of steps per
episode falls from a random walk's hundreds to the shortest path.

Run: ``python examples/maze_sarsa.py [--out DIR]``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from _common import figure, parse_out, save

import tdlab
from tdlab.mdp import from_env, solve


def main(argv: list[str] | None = None) -> dict[str, float]:
    out = parse_out(__doc__.splitlines()[0], argv, "out/examples")
    env = gym.make("tdlab/Maze-v0")
    runs, episodes = 50, 150
    agent = tdlab.make_agent(
        "sarsa", env, runs=runs, seed=0, alpha=0.5, epsilon="exp:0.3:0.97:0.01", gamma=0.95
    )
    agent.learn(episodes=episodes)
    steps = agent.log.lengths_matrix(runs, episodes)
    mean = np.nanmean(steps, axis=0)
    shortest = (
        -solve(from_env(env, gamma=1.0), "policy-iteration").V @ from_env(env, gamma=1.0).start
    )
    fig = figure(figsize=(6, 3.5))
    ax = fig.subplots()
    ax.plot(np.arange(1, episodes + 1), mean, label=f"SARSA, mean of {runs} runs")
    ax.set_yscale("log")
    ax.set_xlabel("episode")
    ax.set_ylabel("steps to the goal")
    ax.set_title("SARSA on the 5x5 maze")
    ax.legend()
    save(fig, out / "maze_sarsa_learning_curve.png")
    print(f"steps per episode: first {mean[0]:.0f}, last 10 episodes {np.mean(mean[-10:]):.1f}")
    return {
        "first": float(mean[0]),
        "last": float(np.mean(mean[-10:])),
        "shortest_value": float(shortest),
    }


if __name__ == "__main__":
    main()
