"""Tabular updates per second: the chapter's plain loop vs tdlab, single-run and batched.

Q-learning (alpha 0.1, epsilon 0.1, gamma 0.99) on Gymnasium's FrozenLake-v1,
measured in one process:

* ``chapter loop``: the textbook's plain-Python loop over ``gymnasium.make``'s
  env, one ``env.step`` and one table update per step;
* ``tdlab, 1 run``: ``make_agent("q-learning", "FrozenLake-v1").learn(...)``;
* ``tdlab, 1,000 runs``: the same call with ``runs=1000``;
* both tdlab contenders run the compiled kernels of :mod:`tdlab.tabular.kernels`
  (one call advances every run by a chunk of steps on the env's model);
* ``CliffWalking-v1 without a model``: the bare env's ``step`` rate (random
  actions drawn up front) against tdlab's Q-learning forced onto the
  Gymnasium env (``batched=False``: the env steps in Python, the agent's side
  is one compiled call per step);
* ``SARSA(lambda)``: replacing traces (lambda 0.9, alpha 0.5, epsilon 0.1) on
  the windy gridworld (``tdlab/GridWorld-v0`` with ``map="windy"``, S&B
  Example 6.5): :func:`plain_sarsa_lambda`, the loop a reader of S&B 12.7
  writes (numpy ``Q`` and ``z``, ``z`` updated and decayed in full every step),
  against tdlab's one run on the env's model;
* ``first call``: a fresh process with an empty ``NUMBA_CACHE_DIR`` makes a
  Q-learning agent and learns 100 steps; the time is the kernels' compilation.

Run: ``python benchmarks/tabular.py [--steps N] [--tdlab-steps N] [--runs R] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import gymnasium as gym
import numpy as np

import tdlab
import tdlab.envs  # noqa: F401  (registers tdlab's ids)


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


def tdlab_rate(steps: int, runs: int, seed: int = 0, env_id: str = "FrozenLake-v1", **kw) -> float:
    agent = tdlab.make_agent(
        "q-learning", env_id, runs=runs, seed=seed, alpha=0.1, epsilon=0.1, gamma=0.99, **kw
    )
    agent.learn(total_steps=100)  # compiled (or loaded from the cache) before the clock starts
    t0 = time.perf_counter()
    agent.learn(total_steps=100 + steps)
    return steps * runs / (time.perf_counter() - t0)


def bare_env_rate(steps: int, env_id: str = "CliffWalking-v1", seed: int = 0) -> float:
    """Steps per second of the env alone: ``env.step`` with actions drawn up front."""
    env = gym.make(env_id)
    actions = np.random.default_rng(seed).integers(0, env.action_space.n, size=steps)
    env.reset(seed=seed)
    t0 = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(int(a))
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - t0)


TRACE_ALPHA, TRACE_EPSILON, LAM = 0.5, 0.1, 0.9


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
        if rng.random() < TRACE_EPSILON:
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
        Q += TRACE_ALPHA * delta * z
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
        "sarsa-lambda",
        windy(),
        seed=seed,
        trace="replacing",
        lam=LAM,
        alpha=TRACE_ALPHA,
        epsilon=TRACE_EPSILON,
    )
    agent.learn(total_steps=1000)  # compiled (or loaded from the cache) before the clock starts
    t0 = time.perf_counter()
    agent.learn(total_steps=1000 + steps)
    return steps / (time.perf_counter() - t0)


def first_call_seconds() -> float:
    """Seconds a fresh process with an empty numba cache spends on its first 100 Q-learning steps."""
    code = (
        "import time, tdlab; a = tdlab.make_agent('q-learning', 'FrozenLake-v1'); "
        "t = time.perf_counter(); a.learn(total_steps=100); print(time.perf_counter() - t)"
    )
    with tempfile.TemporaryDirectory() as cache:
        out = subprocess.run(
            [sys.executable, "-c", code],
            env={**os.environ, "NUMBA_CACHE_DIR": cache},
            capture_output=True,
            text=True,
            check=True,
        )
    return float(out.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=50_000, help="steps of the plain loops")
    ap.add_argument(
        "--tdlab-steps", type=int, default=1_000_000, help="steps of tdlab's single run"
    )
    ap.add_argument("--runs", type=int, default=1000, help="runs of the batched contender")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    compile_s = first_call_seconds()
    loop = chapter_loop(args.steps)
    single = tdlab_rate(args.tdlab_steps, 1)
    batched = tdlab_rate(max(1, args.tdlab_steps // 200), args.runs)
    bare = bare_env_rate(args.steps)
    gym_q = tdlab_rate(args.steps, 1, env_id="CliffWalking-v1", batched=False)
    trace_loop = plain_sarsa_lambda(args.steps)
    trace_single = tdlab_sarsa_lambda(args.tdlab_steps)
    out = {
        "chapter_loop_updates_per_s": loop,
        "tdlab_single_updates_per_s": single,
        "tdlab_batched_updates_per_s": batched,
        "runs": args.runs,
        "batched_vs_loop": batched / loop,
        "single_vs_loop": single / loop,
        "cliff_bare_env_steps_per_s": bare,
        "cliff_tdlab_gym_steps_per_s": gym_q,
        "cliff_tdlab_vs_bare_env": gym_q / bare,
        "sarsa_lambda_loop_steps_per_s": trace_loop,
        "sarsa_lambda_tdlab_single_steps_per_s": trace_single,
        "sarsa_lambda_single_vs_loop": trace_single / trace_loop,
        "first_call_compile_s": compile_s,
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
        print("Q-learning on CliffWalking-v1 without a model, env steps per second")
        print(f"  the bare env                            {bare:12,.0f}")
        print(f"  tdlab (batched=False)                   {gym_q:12,.0f}   {gym_q / bare:6.2f}x")
        print("SARSA(lambda), replacing traces, windy gridworld, steps per second")
        print(f"  plain Python loop (gymnasium env)       {trace_loop:12,.0f}")
        print(
            f"  tdlab, 1 run                            {trace_single:12,.0f}   "
            f"{trace_single / trace_loop:6.1f}x"
        )
        print(f"first call with an empty numba cache: {compile_s:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
