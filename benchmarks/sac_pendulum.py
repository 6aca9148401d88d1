"""SAC on Pendulum-v1: tdlab against Stable-Baselines3, side by side in one process.

For each seed, each contender trains until a periodic deterministic evaluation
(10 episodes every 2,000 env steps, the same evaluation code and episode seeds
for every contender) reaches a mean return of -200, or 20,000 env steps pass.
Reported: env steps and training seconds to the target (evaluation time
excluded, as ``time_to_target_s`` in the CLI contract), the training loop's
steps/s, and where its time goes: stepping the env, choosing actions, and the
gradient updates (the rest is replay writes and loop overhead). All contenders
run with one torch thread.

Contenders:

* ``sb3 zoo``: Stable-Baselines3 SAC with the RL-Zoo hyperparameters for
  Pendulum-v1 (learning_rate 1e-3, SB3's defaults otherwise: 256-256 MLPs, one
  gradient step of batch 256 per env step, automatic temperature).
* ``tdlab zoo``: tdlab's SAC with exactly those hyperparameters (the same
  algorithm and compute; only the implementation differs).
* ``tdlab preset``: the preset ``sac/Pendulum-v1`` (``tdlab presets sac/Pendulum-v1``) (the zoo settings with 64-64
  networks).

Run: ``python benchmarks/sac_pendulum.py [--seeds 2]`` (needs ``pip install
stable-baselines3``; without it, only the tdlab rows are measured).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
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
ZOO: dict[str, Any] = {
    "learning_rate": 1e-3
}  # rl-zoo hyperparams/sac.yml, Pendulum-v1; SB3 defaults otherwise


def tdlab_run(seed: int, hyper: dict, label: str) -> dict:
    """Train with tdlab's harness; time env steps, actions and update bursts separately."""
    from tdlab.deep import common, sac

    timers = Timers()
    patched = [
        (sac.SAC, "_train", "update"),
        (sac.SAC, "_sample_squashed", "act"),
        (common.VecRunner, "step", "env"),
    ]
    originals = [(cls, attr, getattr(cls, attr)) for cls, attr, _ in patched]
    for cls, attr, name in patched:
        setattr(cls, attr, timers.wrap(name, getattr(cls, attr)))
    try:
        s = tdlab.train(
            "sac",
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
    model = sb3_offpolicy_model("sac", ENV, {**SB3_DEFAULTS["sac"], **ZOO}, seed)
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--json", default=None, help="also write the rows to this file")
    args = ap.parse_args()
    import torch

    torch.set_num_threads(1)
    preset = get_preset("sac/Pendulum-v1").hyperparameters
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
        rows.append(tdlab_run(seed, {**SB3_DEFAULTS["sac"], **ZOO}, "tdlab zoo"))
        print(rows[-1], file=sys.stderr)
        rows.append(tdlab_run(seed, preset, "tdlab preset"))
        print(rows[-1], file=sys.stderr)
    print_table(rows)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")


def print_table(rows: list[dict]) -> None:
    who = list(dict.fromkeys(r["who"] for r in rows))
    print(
        f"SAC on {ENV}: eval mean >= {TARGET:g} ({EVAL_EPISODES} episodes every {EVAL_FREQ} "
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
