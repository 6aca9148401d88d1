"""Demo: Russell & Norvig's 4x3 grid world solved exactly, then learned by Q-learning.

Run ``python -m tdlab.demo`` (no arguments needed; ``--out DIR`` picks where
the picture goes). It builds ``tdlab/GridWorld-v0`` with the book's settings
(map ``4x3``, step reward -0.04, ``slip=0.1``: the intended move with
probability 0.8 and each perpendicular one with 0.1, ``gamma = 1``), solves it
with value iteration and with policy iteration, prints the value table with the
greedy arrows, checks that the two methods agree, compares the values with the
book's Figure 17.3, and writes ``value_map_4x3.png``. Then it trains
Q-learning on the same world (20 independent runs, 2,000 episodes each, one
batched call of ``tdlab.train``) into ``q-learning-4x3/`` (a normal run
directory: metrics.csv, summary.json, learning curve and a value map next to
the DP optimum) and scores every run's greedy policy exactly against V*.

The book pays ``R(s) = -0.04`` for *being* in a state and quotes utilities
``U(s)`` that include it; tdlab pays the reward on arrival, so ``U(s) = V(s) +
step_reward``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import numpy as np

#: The book's settings (AIMA, Fig. 17.1).
ENV_ID = "tdlab/GridWorld-v0"
STEP_REWARD = -0.04
ENV_KWARGS: dict[str, Any] = {"map": "4x3", "step_reward": STEP_REWARD, "slip": 0.1}
GAMMA = 1.0
TOL = 1e-10

#: The learning part: Q-learning with constant step size and exploration.
LEARN_RUNS = 20
LEARN_EPISODES = 2000
LEARN_HP: dict[str, Any] = {"alpha": 0.1, "epsilon": 0.2}

#: Utilities of AIMA Fig. 17.3 by (row, col), row 0 on top; walls and terminals omitted.
BOOK_UTILITIES = {
    (0, 0): 0.812,
    (0, 1): 0.868,
    (0, 2): 0.918,
    (1, 0): 0.762,
    (1, 2): 0.660,
    (2, 0): 0.705,
    (2, 1): 0.655,
    (2, 2): 0.611,
    (2, 3): 0.388,
}


def main(argv: list[str] | None = None) -> int:
    """Solve the 4x3 world by value and policy iteration, print and plot it; returns 0."""
    parser = argparse.ArgumentParser(
        prog="python -m tdlab.demo", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--out", default="out/demo", help="folder of the PNG (default out/demo)")
    args = parser.parse_args(argv)

    import gymnasium as gym
    from rich.console import Console

    import tdlab
    from tdlab import display, plots
    from tdlab.gridinfo import grid_info
    from tdlab.mdp import from_env, solve

    console = Console(file=sys.stdout, highlight=False)
    env = gym.make(ENV_ID, **ENV_KWARGS)
    mdp = from_env(env, gamma=GAMMA)
    grid = grid_info(env, mdp.num_states)
    if grid is None:  # cannot happen for the 4x3 map; guards a change of the env
        raise RuntimeError(f"{ENV_ID} no longer exposes its grid layout.")
    names = list(mdp.action_names)
    env.close()

    vi = solve(mdp, "value-iteration", tol=TOL)
    pi = solve(mdp, "policy-iteration")
    kw = ", ".join(f"{k}={v!r}" for k, v in ENV_KWARGS.items())
    console.print(f"[bold]{ENV_ID}[/bold] ({kw}), gamma {GAMMA:g}: {mdp.num_states} states")
    console.print(
        display.value_grid(pi.V, pi.policy, grid, mdp.terminal, names, title="V* and greedy policy")
    )
    console.print(display.summary_line(vi.to_dict()), soft_wrap=True)
    console.print(display.summary_line(pi.to_dict()), soft_wrap=True)

    gap = float(np.max(np.abs(vi.V - pi.V)))
    same = bool(np.array_equal(vi.policy, pi.policy))
    verdict = "agree" if same and gap < 1e-6 else "DISAGREE"
    console.print(
        f"value iteration ({vi.iterations} sweeps) and policy iteration "
        f"({pi.iterations} improvements) {verdict}: same policy: {same}, max |V_vi - V_pi| = {gap:.2e}",
        soft_wrap=True,
    )

    step = STEP_REWARD
    state_at = grid.state_at()
    book_gap = max(
        abs(float(pi.V[state_at[r, c]]) + step - u) for (r, c), u in BOOK_UTILITIES.items()
    )
    console.print(
        f"book check (AIMA Fig. 17.3, U(s) = V(s) {step:+g}): largest difference {book_gap:.4f} "
        + ("(matches to the book's 3 decimals)" if book_gap <= 5e-4 else "(DIFFERS from the book)"),
        soft_wrap=True,
    )

    path = plots.plot_value_map(
        pi.V,
        pi.policy,
        grid,
        Path(args.out) / "value_map_4x3.png",
        title="4x3 world: V* and optimal policy (gamma 1)",
        action_names=names,
        terminal=mdp.terminal,
    )
    console.print(f"wrote {path}")

    # --- learning: Q-learning on the same world, scored exactly by DP --------------
    import shutil

    run_dir = Path(args.out) / "q-learning-4x3"
    if (run_dir / "summary.json").exists():  # the demo's own output of an earlier call
        shutil.rmtree(run_dir)
    summary = tdlab.train(
        "q-learning",
        ENV_ID,
        episodes=LEARN_EPISODES,
        runs=LEARN_RUNS,
        seed=0,
        overrides=[f"env.{k}={v}" for k, v in ENV_KWARGS.items()]
        + [f"{k}={v}" for k, v in LEARN_HP.items()],
        run_dir=run_dir,
        progress=False,
    )
    exact = summary.get("exact") or {}
    console.print(
        f"q-learning ({LEARN_RUNS} runs x {LEARN_EPISODES} episodes, alpha {LEARN_HP['alpha']}, "
        f"epsilon {LEARN_HP['epsilon']}, {summary['train_s']:.1f} s): greedy policies are worth "
        f"{exact.get('greedy_start_value', float('nan')):.3f} on average from the start "
        f"(DP optimum {exact.get('optimal_start_value', float('nan')):.3f}); "
        f"{exact.get('runs_optimal', '?')} of {LEARN_RUNS} runs found an optimal policy",
        soft_wrap=True,
    )
    console.print(
        f"wrote {run_dir}/ (metrics.csv, summary.json, plots/learning_curve.png, plots/value_map.png)"
    )
    return 0 if verdict == "agree" else 1


if __name__ == "__main__":
    sys.exit(main())
