"""DQN on CartPole-v1: tdlab against Stable-Baselines3, side by side in one process.

For each seed, each contender trains until a periodic deterministic evaluation
(20 episodes every 2,500 env steps, the same evaluation code and episode seeds
for every contender) reaches a mean return of 475, or 50,000 env steps pass.
Reported: env steps and training seconds to the target (evaluation time
excluded, as ``time_to_target_s`` in the CLI contract), and the training loop's
steps/s. All contenders run with one torch thread.

Contenders:

* ``sb3 zoo``: Stable-Baselines3 DQN with the RL-Zoo hyperparameters for
  CartPole-v1 (256-256 MLP, 128 gradient steps every 256 env steps).
* ``tdlab zoo``: tdlab's DQN with exactly those hyperparameters (the same
  algorithm and compute; only the implementation differs).
* ``tdlab preset``: the preset ``dqn/CartPole-v1`` (``tdlab presets dqn/CartPole-v1``) (64-64 MLP, 64 gradient steps
  every 256 env steps).

Run: ``python benchmarks/dqn_cartpole.py [--seeds 3]`` (needs ``pip install
stable-baselines3``; without it, only the tdlab rows are measured).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from _sb3 import run_to_target, span  # noqa: E402  (benchmarks/_sb3.py)

import tdlab  # noqa: E402
from tdlab.presets import get_preset  # noqa: E402

ENV = "CartPole-v1"
TARGET, EVAL_FREQ, EVAL_EPISODES, BUDGET = 475.0, 2500, 20, 50_000
ZOO = {
    "learning_rate": 2.3e-3,
    "batch_size": 64,
    "buffer_size": 100_000,
    "learning_starts": 1000,
    "gamma": 0.99,
    "target_update_interval": 10,
    "train_freq": 256,
    "gradient_steps": 128,
    "exploration_fraction": 0.16,
    "exploration_final_eps": 0.04,
}


def tdlab_run(seed: int, hyper: dict, label: str) -> dict:
    """Train with tdlab's harness; time the update bursts separately for the breakdown."""
    from tdlab.deep import dqn

    spent = {"update": 0.0}
    original = dqn.DQN._train

    def timed(self: dqn.DQN, n: int) -> None:
        t = time.perf_counter()
        original(self, n)
        spent["update"] += time.perf_counter() - t

    dqn.DQN._train = timed  # type: ignore[method-assign]
    try:
        s = tdlab.train(
            "dqn",
            ENV,
            steps=BUDGET,
            seed=seed,
            target_return=TARGET,
            eval_freq=EVAL_FREQ,
            eval_episodes=EVAL_EPISODES,
            run_dir=tempfile.mkdtemp() + "/run",
            overrides=[f"{k}={json.dumps(v)}" for k, v in hyper.items()],
            plots=False,
            progress=False,
        )
    finally:
        dqn.DQN._train = original  # type: ignore[method-assign]
    return {
        "who": label,
        "seed": seed,
        "steps_to_target": s["steps_to_target"],
        "time_to_target_s": s["time_to_target_s"],
        "train_s": s["train_s"],
        "steps": s["steps"],
        "steps_per_s": s["steps"] / s["train_s"],
        "update_share": spent["update"] / s["train_s"],
    }


def sb3_run(seed: int, net_arch: list[int] | None = None) -> dict:
    import gymnasium as gym
    import torch
    from stable_baselines3 import DQN

    torch.set_num_threads(1)

    model = DQN(
        "MlpPolicy",
        gym.make(ENV),
        policy_kwargs={"net_arch": net_arch or [256, 256]},
        seed=seed,
        device="cpu",
        verbose=0,
        **ZOO,
    )
    return run_to_target(
        model,
        ENV,
        seed,
        eval_freq=EVAL_FREQ,
        episodes=EVAL_EPISODES,
        target=TARGET,
        budget=BUDGET,
        max_steps=500,
        who="sb3 zoo",
        cast=int,
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--json", default=None, help="also write the rows to this file")
    ap.add_argument(
        "--net-arch",
        default="256,256",
        help="hidden sizes of the two zoo rows (SB3 and tdlab), e.g. 64,64 for a cheap "
        "comparison of the two implementations over many seeds",
    )
    ap.add_argument("--no-preset", action="store_true", help="skip the tdlab preset row")
    args = ap.parse_args()
    arch = [int(x) for x in args.net_arch.split(",")]
    import torch

    torch.set_num_threads(1)
    preset = get_preset("dqn/CartPole-v1").hyperparameters
    try:
        import stable_baselines3  # noqa: F401

        have_sb3 = True
    except ModuleNotFoundError:
        have_sb3 = False
        print("stable-baselines3 is not installed: measuring tdlab only", file=sys.stderr)
    rows = []
    for seed in range(args.seeds):  # interleaved, so machine noise hits every contender alike
        if have_sb3:
            rows.append(sb3_run(seed, arch))
            print(rows[-1], file=sys.stderr)
        rows.append(tdlab_run(seed, {**ZOO, "net_arch": arch}, "tdlab zoo"))
        print(rows[-1], file=sys.stderr)
        if not args.no_preset:
            rows.append(tdlab_run(seed, preset, "tdlab preset"))
            print(rows[-1], file=sys.stderr)
    print_table(rows)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")


def print_table(rows: list[dict]) -> None:
    who = list(dict.fromkeys(r["who"] for r in rows))
    print(
        f"DQN on {ENV}: eval mean >= {TARGET:g} ({EVAL_EPISODES} episodes every {EVAL_FREQ} steps)"
    )
    print(
        f"{'contender':<14} {'solved':>6} {'steps to target':>16} {'train s to target':>18} "
        f"{'steps/s':>8} {'update share':>12}"
    )
    med: dict[str, float] = {}
    for w in who:
        rs = [r for r in rows if r["who"] == w]
        hit = [r for r in rs if r["time_to_target_s"] is not None]
        steps = [r["steps_to_target"] for r in hit]
        secs = [r["time_to_target_s"] for r in hit]
        sps = np.mean([r["steps_per_s"] for r in rs])
        share = [r["update_share"] for r in rs if r["update_share"] is not None]
        med[w] = float(np.median(secs)) if secs else float("nan")
        print(
            f"{w:<14} {len(hit)}/{len(rs):<4} "
            f"{span(steps, '{:,.0f}'):>16} {span(secs, '{:.1f}'):>18} {sps:>8,.0f} "
            f"{(f'{np.mean(share):.0%}' if share else '-'):>12}"
        )
    if "sb3 zoo" in med:
        for w in who:
            if w != "sb3 zoo":
                print(f"median time to target, {w} / sb3 zoo: {med[w] / med['sb3 zoo']:.2f}")


if __name__ == "__main__":
    main()
