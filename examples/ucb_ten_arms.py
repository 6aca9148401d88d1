"""UCB on the 10-armed testbed against epsilon-greedy and greedy (Sutton & Barto Figure 2.4).

2,000 independent testbeds, 1,000 steps each, all in one batched call per method.

Run: ``python examples/ucb_ten_arms.py [--out DIR]``.
"""

from __future__ import annotations

import numpy as np
from _common import figure, parse_out, save

import tdlab


def main(argv: list[str] | None = None) -> dict[str, float]:
    out = parse_out(__doc__.splitlines()[0], argv, "out/examples")
    methods = {
        "UCB c=2": ("ucb", {"c": 2.0}),
        "epsilon-greedy 0.1": ("epsilon-greedy", {"epsilon": 0.1}),
        "greedy": ("epsilon-greedy", {"epsilon": 0.0}),
    }
    fig = figure(figsize=(6, 3.5))
    ax = fig.subplots()
    late = {}
    for label, (algo, hp) in methods.items():
        agent = tdlab.make_agent(algo, "tdlab/Bandit-v0", runs=2000, seed=0, **hp)
        agent.learn(total_steps=1000)
        c = agent.curves()
        ax.plot(c["step"], c["mean_reward"], label=label, lw=1)
        late[label] = float(np.mean(c["mean_reward"][500:]))
        print(f"{label:20s} average reward over steps 500-1000: {late[label]:.3f}")
    ax.set_xlabel("step")
    ax.set_ylabel("average reward")
    ax.set_title("10-armed testbed, 2,000 runs")
    ax.legend()
    save(fig, out / "ucb_ten_arms.png")
    return late


if __name__ == "__main__":
    main()
