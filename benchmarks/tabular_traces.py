"""SARSA(lambda) with replacing traces: the chapter's plain loop vs tdlab, one run.

Windy gridworld (``tdlab/GridWorld-v0`` with ``map="windy"``, Sutton & Barto
example 6.5; 70 states, 4 actions, gamma 1, a 100-step TimeLimit), lambda 0.9,
alpha 0.5, epsilon 0.1, measured in one process:

* ``plain loop``: :func:`plain_sarsa_lambda`, the loop a reader of S&B 12.7
  writes: ``gymnasium.make``'s env, a numpy Q table and a numpy trace table
  ``z`` updated and decayed in full at every step;
* ``tdlab, 1 run``: ``make_agent("sarsa-lambda", env, trace="replacing", ...)
  .learn(total_steps=...)``, the compiled engine on the env's model
  (:mod:`tdlab.tabular.traces`).

Each contender runs once per round, alternating, and its best round counts
(a shared machine's busy spells slow both down).

Run: ``python benchmarks/tabular_traces.py [--steps N] [--tdlab-steps N] [--repeat K] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import time

import gymnasium as gym
import numpy as np

import tdlab
import tdlab.envs  # noqa: F401  (registers tdlab's ids)

ALPHA, EPSILON, LAM = 0.5, 0.1, 0.9


def windy() -> gym.Env:
    return gym.make("tdlab/GridWorld-v0", map="windy")


def plain_sarsa_lambda(steps: int, seed: int = 0) -> float:
    """Steps per second of the plain Python SARSA(lambda) loop (replacing traces, S&B 12.7)."""
    env = windy()
    gamma = 1.0
    rng = np.random.default_rng(seed)
    nS, nA = int(env.observation_space.n), int(env.action_space.n)  # type: ignore[attr-defined]
    Q = np.zeros((nS, nA))
    z = np.zeros_like(Q)

    def policy(s: int) -> int:
        if rng.random() < EPSILON:
            return int(rng.integers(nA))
        return int(np.argmax(Q[s]))

    s, _ = env.reset(seed=seed)
    a = policy(s)
    t0 = time.perf_counter()
    for _ in range(steps):
        s2, r, terminated, truncated, _ = env.step(a)
        a2 = policy(s2)
        delta = r + (0.0 if terminated else gamma * Q[s2, a2]) - Q[s, a]  # type: ignore[operator]
        z[s, a] = 1.0
        Q += ALPHA * delta * z
        z *= gamma * LAM
        s, a = s2, a2
        if terminated or truncated:
            z[:] = 0.0
            s, _ = env.reset()
            a = policy(s)
    return steps / (time.perf_counter() - t0)


def tdlab_sarsa_lambda(steps: int, seed: int = 0) -> float:
    """Steps per second of tdlab's SARSA(lambda), one run on the windy gridworld's model."""
    agent = tdlab.make_agent(
        "sarsa-lambda", windy(), seed=seed, trace="replacing", lam=LAM, alpha=ALPHA, epsilon=EPSILON
    )
    agent.learn(total_steps=1000)  # compiled (or loaded from the cache) before the clock starts
    t0 = time.perf_counter()
    agent.learn(total_steps=1000 + steps)
    return steps / (time.perf_counter() - t0)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=50_000, help="steps of the plain loop")
    ap.add_argument("--tdlab-steps", type=int, default=1_000_000, help="steps of tdlab's run")
    ap.add_argument(
        "--repeat", type=int, default=3, help="rounds (each contender once per round); best kept"
    )
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    loop = single = 0.0
    for _ in range(max(1, args.repeat)):  # alternating, so a busy spell hits both
        loop = max(loop, plain_sarsa_lambda(args.steps))
        single = max(single, tdlab_sarsa_lambda(args.tdlab_steps))
    out = {
        "plain_loop_steps_per_s": loop,
        "tdlab_single_steps_per_s": single,
        "single_vs_loop": single / loop,
    }
    if args.json:
        print(json.dumps(out))
    else:
        print(
            "SARSA(lambda), replacing traces, windy gridworld, steps per second "
            f"(same process, best of {max(1, args.repeat)})"
        )
        print(f"  plain Python loop (gymnasium env)   {loop:12,.0f}")
        print(f"  tdlab, 1 run                        {single:12,.0f}   {single / loop:6.1f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
