"""TD3 on Pendulum-v1: tdlab against Stable-Baselines3, side by side in one process.

For each seed, each contender trains until a periodic deterministic evaluation
(10 episodes every 2,000 env steps, the same evaluation code and episode seeds
for every contender) reaches a mean return of -200, or 20,000 env steps pass.
Reported: env steps and training seconds to the target (evaluation time
excluded, as ``time_to_target_s`` in the CLI contract), the training loop's
steps/s, and where its time goes: stepping the env, choosing actions, and the
gradient updates (the rest is replay writes and loop overhead). All contenders
run with one torch thread.

Contenders:

* ``sb3 zoo``: Stable-Baselines3 TD3 with the RL-Zoo hyperparameters for
  Pendulum-v1 (rl-zoo3 hyperparams/td3.yml: gamma 0.98, buffer_size 200,000,
  learning_starts 10,000, normal action noise of std 0.1, learning_rate 1e-3,
  400-300 MLPs; SB3's defaults otherwise: batch 256, one gradient step per env
  step, policy_delay 2, target_policy_noise 0.2, target_noise_clip 0.5, tau 0.005).
* ``tdlab zoo``: tdlab's TD3 with exactly those hyperparameters (the same
  algorithm and compute; only the implementation differs).
* ``tdlab preset``: the preset ``td3/Pendulum-v1`` (``tdlab presets td3/Pendulum-v1``).

Run: ``python benchmarks/td3_pendulum.py [--seeds 2]`` (needs ``pip install
stable-baselines3``; without it, only the tdlab rows are measured).
``--update-cost`` only times gradient updates at the zoo settings, tdlab and SB3
interleaved (CPU time, so a busy machine blurs the comparison less).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from _sb3 import (  # noqa: E402  (benchmarks/_sb3.py)
    SB3_DEFAULTS,
    Timers,
    run_to_target,
    sb3_offpolicy_model,
    span,
)

import tdlab  # noqa: E402
from tdlab.presets import get_preset  # noqa: E402

ENV = "Pendulum-v1"
TARGET, EVAL_FREQ, EVAL_EPISODES, BUDGET = -200.0, 2000, 10, 20_000
#: rl-zoo3 hyperparams/td3.yml, Pendulum-v1 (noise_type normal, noise_std 0.1).
ZOO: dict[str, Any] = {
    "gamma": 0.98,
    "buffer_size": 200_000,
    "learning_starts": 10_000,
    "action_noise": 0.1,
    "gradient_steps": 1,
    "train_freq": 1,
    "learning_rate": 1e-3,
    "net_arch": [400, 300],
}


def tdlab_run(seed: int, hyper: dict, label: str) -> dict:
    """Train with tdlab's harness; time env steps, actions and update bursts separately."""
    from tdlab.deep import common, td3

    timers = Timers()
    patched = [
        (td3.TD3, "_train", "update"),
        (td3.TD3, "_actor_actions", "act"),
        (common.VecRunner, "step", "env"),
    ]
    originals = [(cls, attr, getattr(cls, attr)) for cls, attr, _ in patched]
    for cls, attr, name in patched:
        setattr(cls, attr, timers.wrap(name, getattr(cls, attr)))
    try:
        s = tdlab.train(
            "td3",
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
        for cls, attr, fn in originals:
            setattr(cls, attr, fn)
    return {
        "who": label,
        "seed": seed,
        "steps_to_target": s["steps_to_target"],
        "time_to_target_s": s["time_to_target_s"],
        "train_s": s["train_s"],
        "steps": s["steps"],
        "steps_per_s": s["steps"] / s["train_s"],
        **timers.shares(s["train_s"]),
    }


def sb3_run(seed: int) -> dict:
    model = sb3_offpolicy_model("td3", ENV, {**SB3_DEFAULTS["td3"], **ZOO}, seed)
    return run_to_target(
        model,
        ENV,
        seed,
        eval_freq=EVAL_FREQ,
        episodes=EVAL_EPISODES,
        target=TARGET,
        budget=BUDGET,
        max_steps=200,
        who="sb3 zoo",
    )


def update_cost(reps: int = 3, updates: int = 100) -> None:
    """CPU ms per gradient update at the zoo settings (400-300, batch 256), interleaved.

    The same replay size and update count for both; time measured with
    ``time.process_time`` so that other processes on the machine count less.
    """
    import gymnasium as gym
    from stable_baselines3 import TD3
    from stable_baselines3.common.logger import configure

    ours = tdlab.make_agent(
        "td3", ENV, seed=0, learning_starts=10_000, net_arch=ZOO["net_arch"], batch_size=256
    )
    ours.learn(total_steps=1000)  # random actions into replay, no update
    theirs = TD3(
        "MlpPolicy",
        gym.make(ENV),
        policy_kwargs={"net_arch": ZOO["net_arch"]},
        batch_size=256,
        learning_starts=1000,
        seed=0,
        device="cpu",
    )
    theirs.set_logger(configure(None, []))
    theirs.learn(total_timesteps=1000)  # the same, SB3's way
    spent: dict[str, list[float]] = {"tdlab": [], "sb3": []}
    for _ in range(reps):
        t = time.process_time()
        ours._train(updates)
        spent["tdlab"].append((time.process_time() - t) / updates * 1e3)
        t = time.process_time()
        theirs.train(gradient_steps=updates, batch_size=256)
        spent["sb3"].append((time.process_time() - t) / updates * 1e3)
    for who, ms in spent.items():
        print(
            f"{who:<6} CPU ms per update (400-300, batch 256): " + ", ".join(f"{m:.1f}" for m in ms)
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--json", default=None, help="also write the rows to this file")
    ap.add_argument(
        "--update-cost", action="store_true", help="only time updates, tdlab and SB3 interleaved"
    )
    args = ap.parse_args()
    import torch

    torch.set_num_threads(1)
    if args.update_cost:
        update_cost()
        return
    preset = get_preset("td3/Pendulum-v1").hyperparameters
    try:
        import stable_baselines3  # noqa: F401

        have_sb3 = True
    except ModuleNotFoundError:
        have_sb3 = False
        print("stable-baselines3 is not installed: measuring tdlab only", file=sys.stderr)
    rows = []
    for seed in range(args.seeds):  # interleaved, so machine noise hits every contender alike
        if have_sb3:
            rows.append(sb3_run(seed))
            print(rows[-1], file=sys.stderr)
        rows.append(tdlab_run(seed, {**SB3_DEFAULTS["td3"], **ZOO}, "tdlab zoo"))
        print(rows[-1], file=sys.stderr)
        rows.append(tdlab_run(seed, preset, "tdlab preset"))
        print(rows[-1], file=sys.stderr)
    print_table(rows)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")


def print_table(rows: list[dict]) -> None:
    who = list(dict.fromkeys(r["who"] for r in rows))
    print(
        f"TD3 on {ENV}: eval mean >= {TARGET:g} ({EVAL_EPISODES} episodes every {EVAL_FREQ} "
        f"steps), at most {BUDGET:,} steps"
    )
    print(
        f"{'contender':<13} {'solved':>6} {'steps to target':>22} {'train s to target':>18} "
        f"{'steps/s':>8} {'update':>7} {'env':>5} {'act':>5}"
    )
    med: dict[str, float] = {}
    for w in who:
        rs = [r for r in rows if r["who"] == w]
        hit = [r for r in rs if r["time_to_target_s"] is not None]
        steps = [r["steps_to_target"] for r in hit]
        secs = [r["time_to_target_s"] for r in hit]
        sps = np.mean([r["steps_per_s"] for r in rs])
        med[w] = float(np.median(secs)) if secs else float("nan")
        shares = [f"{np.mean([r[f'{k}_share'] for r in rs]):.0%}" for k in ("update", "env", "act")]
        print(
            f"{w:<13} {len(hit)}/{len(rs):<4} {span(steps, '{:,.0f}'):>22} "
            f"{span(secs, '{:.1f}'):>18} {sps:>8,.0f} {shares[0]:>7} {shares[1]:>5} {shares[2]:>5}"
        )
    print("(update, env, act: shares of the training time; the rest is replay and loop overhead)")
    if "sb3 zoo" in med:
        for w in who:
            if w != "sb3 zoo":
                print(f"median time to target, {w} / sb3 zoo: {med[w] / med['sb3 zoo']:.2f}")


if __name__ == "__main__":
    main()
