"""TD(lambda) against TD(0): how fast each approaches the exact values of the 19-state random walk.

RMS error against DP's exact values (the uniform random policy), averaged over
100 runs, after each of 50 episodes (Sutton & Barto Figure 12.3 in spirit).

Run: ``python examples/td_lambda_vs_td0.py [--out DIR]``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from _common import figure, parse_out, save

import tdlab
from tdlab.mdp import evaluate_policy, from_env
from tdlab.tabular.utils import rms_error


def main(argv: list[str] | None = None) -> dict[str, float]:
    out = parse_out(__doc__.splitlines()[0], argv, "out/examples")
    env = gym.make("tdlab/RandomWalk-v0", n=19, left_reward=-1.0)
    mdp = from_env(env, gamma=1.0)
    uniform = np.full((mdp.num_states, mdp.num_actions), 1.0 / mdp.num_actions)
    v_true = evaluate_policy(mdp, uniform).V
    inner = ~mdp.terminal
    contenders = {
        "TD(0), alpha 0.1": ("td0", {"alpha": 0.1}),
        "TD(lambda=0.8), alpha 0.1": ("td-lambda", {"alpha": 0.1, "lam": 0.8}),
        "true online TD(0.8), alpha 0.1": (
            "td-lambda",
            {"alpha": 0.1, "lam": 0.8, "trace": "true-online"},
        ),
    }
    runs, episodes = 100, 50
    fig = figure(figsize=(6, 3.5))
    ax = fig.subplots()
    final = {}
    for label, (algo, hp) in contenders.items():
        agent = tdlab.make_agent(algo, env, runs=runs, seed=0, gamma=1.0, **hp)
        errors = []
        for ep in range(1, episodes + 1):
            agent.learn(episodes=ep)
            errors.append(float(np.mean(rms_error(agent.algo.values(), v_true, inner))))
        ax.plot(np.arange(1, episodes + 1), errors, label=label)
        final[label] = errors[-1]
        print(
            f"{label:32s} RMS error after 10 episodes {errors[9]:.3f}, after {episodes}: {errors[-1]:.3f}"
        )
    ax.set_xlabel("episode")
    ax.set_ylabel("RMS error (mean of 100 runs)")
    ax.set_title("19-state random walk")
    ax.legend()
    save(fig, out / "td_lambda_vs_td0.png")
    return final


if __name__ == "__main__":
    main()
