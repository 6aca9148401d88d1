"""The chapter's decaying epsilon (``epsilon *= 0.995`` each episode, floor 0.01) over 1,000 episodes.

Run: ``python examples/epsilon_decay.py [--out DIR]``.
"""

from __future__ import annotations

import numpy as np
from _common import figure, parse_out, save

from tdlab.explore import parse_schedule


def main(argv: list[str] | None = None) -> dict[str, float]:
    out = parse_out(__doc__.splitlines()[0], argv, "out/examples")
    episodes = np.arange(1000)
    schedules = {
        "exp:1.0:0.995:0.01": "exponential, 0.995 per episode",
        "linear:1.0:0.01:500": "linear over 500 episodes",
    }
    fig = figure(figsize=(6, 3.5))
    ax = fig.subplots()
    values = {}
    for spec, label in schedules.items():
        eps = parse_schedule(spec, "epsilon")(episodes)
        values[spec] = eps
        ax.plot(episodes, eps, label=label)
    ax.set_xlabel("episode")
    ax.set_ylabel("epsilon")
    ax.set_title("Decaying exploration")
    ax.legend()
    save(fig, out / "epsilon_decay.png")
    exp = values["exp:1.0:0.995:0.01"]
    first_floor = int(np.argmax(exp <= 0.01))
    print(
        f"exponential schedule: {exp[100]:.3f} after 100 episodes, reaches its floor at episode {first_floor}"
    )
    return {"after_100": float(exp[100]), "floor_episode": first_floor}


if __name__ == "__main__":
    main()
