"""Tabular updates per second: the chapter's plain loop vs tdlab, single-run and batched.

Q-learning (alpha 0.1, epsilon 0.1, gamma 0.99) on Gymnasium's FrozenLake-v1,
measured in one process:

* ``chapter loop``: the textbook's plain-Python loop over ``gymnasium.make``'s
  env, one ``env.step`` and one table update per step;
* ``tdlab, 1 run``: ``make_agent("q-learning", "FrozenLake-v1").learn(...)``;
* ``tdlab, 1,000 runs``: the same call with ``runs=1000``: one vectorized model
  sampler steps every copy and one numpy expression updates every (R, S, A) table.

Run: ``python benchmarks/tabular.py [--steps N] [--runs R] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import time

import gymnasium as gym
import numpy as np

import tdlab


def chapter_loop(steps: int, seed: int = 0) -> float:
    """Updates per second of the plain loop a reader of the chapter writes."""
    env = gym.make("FrozenLake-v1")
    rng = np.random.default_rng(seed)
    Q = np.zeros((env.observation_space.n, env.action_space.n))
    alpha, gamma, epsilon = 0.1, 0.99, 0.1
    s, _ = env.reset(seed=seed)
    t0 = time.perf_counter()
    for _ in range(steps):
        if rng.random() < epsilon:
            a = int(env.action_space.sample())
        else:
            a = int(np.argmax(Q[s]))
        s2, r, terminated, truncated, _ = env.step(a)
        target = r + (0.0 if terminated else gamma * np.max(Q[s2]))
        Q[s, a] += alpha * (target - Q[s, a])
        s = s2
        if terminated or truncated:
            s, _ = env.reset()
    return steps / (time.perf_counter() - t0)


def tdlab_rate(steps: int, runs: int, seed: int = 0) -> float:
    agent = tdlab.make_agent(
        "q-learning", "FrozenLake-v1", runs=runs, seed=seed, alpha=0.1, epsilon=0.1, gamma=0.99
    )
    t0 = time.perf_counter()
    agent.learn(total_steps=steps)
    return steps * runs / (time.perf_counter() - t0)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=50_000, help="steps of the single-run contenders")
    ap.add_argument("--runs", type=int, default=1000, help="runs of the batched contender")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    loop = chapter_loop(args.steps)
    single = tdlab_rate(args.steps, 1)
    batched = tdlab_rate(max(1, args.steps // 20), args.runs)
    out = {
        "chapter_loop_updates_per_s": loop,
        "tdlab_single_updates_per_s": single,
        "tdlab_batched_updates_per_s": batched,
        "runs": args.runs,
        "batched_vs_loop": batched / loop,
        "single_vs_loop": single / loop,
    }
    if args.json:
        print(json.dumps(out))
    else:
        print("Q-learning on FrozenLake-v1, table updates per second (same process)")
        print(f"  chapter's plain loop (gymnasium env)   {loop:12,.0f}")
        print(f"  tdlab, 1 run                            {single:12,.0f}   {single / loop:6.1f}x")
        print(
            f"  tdlab, {args.runs:,} runs batched             {batched:12,.0f}   {batched / loop:6.1f}x"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
