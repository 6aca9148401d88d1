"""SAC, TD3 and PPO on HalfCheetah-v5 and Hopper-v5 at the budget this machine allows,
against published learning curves at the same budgets (not RL-Zoo's 1M-step finals).

Every run uses RL-Zoo's hyperparameters for the pair (``tdlab train ALGO ENV --zoo``:
the HalfCheetah-v4 / Hopper-v4 entries, which the v5 envs read with a warning), a
deterministic evaluation of 10 episodes every 10,000 steps (the protocol of the
references below that evaluate separately), and a fixed seed. Runs live in
``--runs-dir`` (one directory per algorithm, env and seed) and are resumable: a run
killed, or stopped at the end of a session, continues from its last checkpoint when
the same command is given again, and a larger ``--steps`` extends finished runs.
So the table fills in over several sessions on a 2-core machine (SAC at SB3's 256-256
networks trains at about 60 steps/s here: 100,000 steps take about half an hour).

The references (mean over seeds of a deterministic evaluation at that step count,
from the authors' published per-seed data; see :data:`REFERENCES`):

* TD3: Fujimoto et al. 2018, the paper's own learning curves
  (``github.com/sfujim/TD3`` ``learning_curves/*.npy``, 10 seeds, gym v1).
* SAC: Tianshou's MuJoCo benchmark (``thu-ml/tianshou`` at commit 39acf20,
  ``examples/mujoco/benchmark/*-v3/sac/test_rew_10seeds.csv``, 10 seeds, fixed
  alpha 0.2; RL-Zoo's auto-tuned SAC is lower at these budgets).
* RL-Zoo's own trained agents (:data:`ZOO_AGENT`): the same hyperparameters as these
  runs, so the closest comparison, but one seed each (Hopper's swings widely).
* PPO: Tianshou's MuJoCo benchmark as for SAC (``*-v3/ppo/test_rew_10seeds.csv``, 10
  seeds; its test episodes sample from the policy, and its learning rate decays over 3M
  steps); no deterministic evaluation of a 1M-budget PPO is published at these budgets
  (OpenAI Baselines' ppo2 curves are training-episode returns of untuned settings).

Run: ``python benchmarks/mujoco_curves.py --runs-dir /work/runs/mujoco --algo sac
--env HalfCheetah-v5 --seeds 3 --steps 100000``; ``--report`` prints the table from
the runs as they stand (no training) and writes ``benchmarks/results/mujoco_curves.json``.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

import tdlab  # noqa: E402

RESULTS = ROOT / "benchmarks" / "results" / "mujoco_curves.json"
EVAL_FREQ, EVAL_EPISODES = 10_000, 10
BUDGETS = (50_000, 100_000, 200_000, 300_000, 500_000, 1_000_000)

#: (algo, env) -> budget -> (mean return, source). Values from the per-seed files
#: named in the module docstring (means over their seeds at that step).
REFERENCES: dict[tuple[str, str], dict[int, tuple[float, str]]] = {
    ("td3", "HalfCheetah-v5"): {
        50_000: (3352, "TD3 paper curves, 10 seeds"),
        100_000: (5514, "TD3 paper curves, 10 seeds"),
        200_000: (6833, "TD3 paper curves, 10 seeds"),
        300_000: (7697, "TD3 paper curves, 10 seeds"),
        500_000: (8445, "TD3 paper curves, 10 seeds"),
        1_000_000: (9567, "TD3 paper curves, 10 seeds"),
    },
    ("td3", "Hopper-v5"): {
        50_000: (285, "TD3 paper curves, 10 seeds"),
        100_000: (660, "TD3 paper curves, 10 seeds"),
        200_000: (2441, "TD3 paper curves, 10 seeds"),
        300_000: (2410, "TD3 paper curves, 10 seeds"),
    },
    ("sac", "HalfCheetah-v5"): {
        50_000: (4747, "Tianshou, 10 seeds"),
        100_000: (6515, "Tianshou, 10 seeds"),
        200_000: (8208, "Tianshou, 10 seeds"),
        300_000: (9059, "Tianshou, 10 seeds"),
        500_000: (10410, "Tianshou, 10 seeds"),
        1_000_000: (12122, "Tianshou, 10 seeds"),
    },
    # PPO: Tianshou's PPO (64 envs, 64-64 tanh nets, observation normalization, lr decayed
    # over 3M steps), evaluated with sampled actions, interpolated between its 30,720-step
    # evaluation points; RL-Zoo's tuned PPO (what these runs use) is in ZOO_AGENT.
    ("ppo", "HalfCheetah-v5"): {
        50_000: (221, "Tianshou, 10 seeds, sampled actions"),
        100_000: (1027, "Tianshou, 10 seeds, sampled actions"),
        200_000: (2704, "Tianshou, 10 seeds, sampled actions"),
        300_000: (3853, "Tianshou, 10 seeds, sampled actions"),
        500_000: (4883, "Tianshou, 10 seeds, sampled actions"),
        1_000_000: (5708, "Tianshou, 10 seeds, sampled actions"),
    },
    ("ppo", "Hopper-v5"): {
        50_000: (298, "Tianshou, 10 seeds, sampled actions"),
        100_000: (377, "Tianshou, 10 seeds, sampled actions"),
        200_000: (528, "Tianshou, 10 seeds, sampled actions"),
        300_000: (867, "Tianshou, 10 seeds, sampled actions"),
        500_000: (2045, "Tianshou, 10 seeds, sampled actions"),
        1_000_000: (2432, "Tianshou, 10 seeds, sampled actions"),
    },
    ("sac", "Hopper-v5"): {
        50_000: (851, "Tianshou, 10 seeds"),
        100_000: (2614, "Tianshou, 10 seeds"),
        200_000: (3234, "Tianshou, 10 seeds"),
        300_000: (3388, "Tianshou, 10 seeds"),
    },
}


#: RL-Zoo's own trained agents at the same hyperparameters (the closest comparison, but
#: one seed): ``github.com/DLR-RM/rl-trained-agents`` ``ALGO/ENV-v3_1/evaluations.npz``
#: (seed 594371, 20 deterministic episodes per evaluation, v3 envs), the row at each budget.
ZOO_AGENT: dict[tuple[str, str], dict[int, float]] = {
    ("sac", "HalfCheetah-v5"): dict(
        zip(BUDGETS, (3044, 4961, 6701, 7197, 8647, 9537), strict=True)
    ),
    ("sac", "Hopper-v5"): dict(zip(BUDGETS, (452, 897, 3052, 1540, 3137, 2279), strict=True)),
    ("td3", "HalfCheetah-v5"): dict(
        zip(BUDGETS, (3309, 5217, 7231, 8488, 9550, 10385), strict=True)
    ),
    ("td3", "Hopper-v5"): dict(zip(BUDGETS, (351, 350, 1432, 2671, 3534, 3607), strict=True)),
    ("ppo", "HalfCheetah-v5"): dict(
        zip(BUDGETS, (1682, 2779, 3464, 4189, 5233, 5728), strict=True)
    ),
    ("ppo", "Hopper-v5"): dict(zip(BUDGETS, (984, 234, 892, 984, 34, 2335), strict=True)),
}


def run_dir(runs: Path, algo: str, env: str, seed: int) -> Path:
    return runs / f"{algo}_{env}_s{seed}"


def train_one(runs: Path, algo: str, env: str, seed: int, steps: int) -> None:
    """Train (or resume, or extend) one seed to ``steps``."""
    d = run_dir(runs, algo, env, seed)
    summary = d / "summary.json"
    if summary.is_file() and json.loads(summary.read_text()).get("steps", 0) >= steps:
        print(f"{d.name}: done ({steps:,} steps)", flush=True)
        return
    if (d / "config.toml").is_file():
        print(f"{d.name}: resuming to {steps:,} steps", flush=True)
        tdlab.train(resume=d, steps=steps, plots=False)
        return
    print(f"{d.name}: training {steps:,} steps", flush=True)
    tdlab.train(
        algo,
        env,
        zoo=True,
        seed=seed,
        steps=steps,
        eval_freq=EVAL_FREQ,
        eval_episodes=EVAL_EPISODES,
        run_dir=d,
        plots=False,
    )


def evals(d: Path) -> dict[int, float]:
    """A run's evaluations so far, step -> mean return."""
    f = d / "eval.csv"
    if not f.is_file():
        return {}
    with open(f, newline="") as fh:
        return {int(r["step"]): float(r["mean"]) for r in csv.DictReader(fh)}


def report(runs: Path, algo: str, env: str, seeds: int) -> dict[str, Any]:
    """The mean over seeds of the evaluation at each budget every seed has reached."""
    per_seed = [evals(run_dir(runs, algo, env, s)) for s in range(seeds)]
    rows = []
    refs = REFERENCES.get((algo, env), {})
    zoo = ZOO_AGENT.get((algo, env), {})
    for b in BUDGETS:
        values = [e[b] for e in per_seed if b in e]
        if not values:
            continue
        ref = refs.get(b)
        rows.append(
            {
                "steps": b,
                "seeds": len(values),
                "mean": float(np.mean(values)),
                "min": float(np.min(values)),
                "max": float(np.max(values)),
                "reference": None if ref is None else ref[0],
                "reference_source": None if ref is None else ref[1],
                "rl_zoo_agent": zoo.get(b),
            }
        )
    print(f"{algo} on {env} (RL-Zoo settings, {seeds} seeds asked):")
    for r in rows:
        ref = (
            ""
            if r["reference"] is None
            else f"   published {r['reference']:,.0f} ({r['reference_source']})"
        )
        if r["rl_zoo_agent"] is not None:
            ref += f"; RL-Zoo's agent {r['rl_zoo_agent']:,.0f} (1 seed)"
        print(
            f"  {r['steps']:>9,} steps  {r['mean']:8.1f}  ({r['min']:.0f} to {r['max']:.0f}, "
            f"{r['seeds']} seeds){ref}"
        )
    return {"algo": algo, "env": env, "rows": rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs-dir", type=Path, required=True)
    ap.add_argument("--algo", choices=["sac", "td3", "ppo"], required=True)
    ap.add_argument("--env", choices=["HalfCheetah-v5", "Hopper-v5"], required=True)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument(
        "--only-seed",
        type=int,
        default=None,
        help="train this one seed (e.g. two processes on two seeds); the table covers --seeds",
    )
    ap.add_argument("--report", action="store_true", help="only print the table")
    args = ap.parse_args()
    if args.only_seed is not None and not 0 <= args.only_seed < args.seeds:
        ap.error(f"--only-seed {args.only_seed} is outside the table's seeds 0-{args.seeds - 1}.")
    if not args.report:
        seeds = range(args.seeds) if args.only_seed is None else [args.only_seed]
        for seed in seeds:
            train_one(args.runs_dir, args.algo, args.env, seed, args.steps)
    result = report(args.runs_dir, args.algo, args.env, args.seeds)
    data = json.loads(RESULTS.read_text()) if RESULTS.is_file() else {}
    data[f"{args.algo}/{args.env}"] = result
    RESULTS.write_text(json.dumps(data, indent=2) + "\n")


if __name__ == "__main__":
    main()
