"""tdlab's presets against RL-Zoo's published table (``benchmark.md`` of rl-baselines3-zoo).

Two modes.

``--algo ALGO --env ENV`` (the table): train the preset ``ALGO/ENV`` (or, with
``--zoo``, RL-Zoo's own hyperparameters for the pair, read from the installed
``rl-zoo3`` package) on each of ``--seeds`` fixed seeds for the preset's step
budget (or ``--steps``), evaluating greedily every ``eval_freq`` steps on
``eval_episodes`` episodes as the preset says. Reported per seed: the env steps
and training seconds to the preset's ``target_return`` (the first evaluation
whose mean reaches it), the best evaluation, and the greedy evaluation return at
the budget. By default a run stops at its target, as ``tdlab train`` does (the
return at the budget is then the evaluation that reached the target);
``--to-budget`` trains every seed to the full budget. The reference is the
published score the preset records (``reference``).

``--race`` (DQN on LunarLander-v3, training time to 154, RL-Zoo's score at
100,000 steps): the preset ``dqn/LunarLander-v3`` against Stable-Baselines3's
DQN at RL-Zoo's settings, seeds alternating between the two, both evaluated by
the same code on the same episode seeds (``benchmarks/_sb3.py``'s ``eval_stop``,
20 episodes every 5,000 steps), evaluation time kept out of the training clock,
one torch thread each.

Run: ``python benchmarks/zoo_table.py --algo dqn --env LunarLander-v3 --seeds 3``,
``python benchmarks/zoo_table.py --race --seeds 3``. Rows are merged into
``benchmarks/results/zoo_table.json`` (key ``ALGO/ENV``, ``ALGO/ENV zoo`` or
``race dqn/LunarLander-v3``).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from _sb3 import run_to_target, span  # noqa: E402  (benchmarks/_sb3.py)

import tdlab  # noqa: E402
from tdlab.presets import get_preset  # noqa: E402

RESULTS = ROOT / "benchmarks" / "results" / "zoo_table.json"
RACE_ENV, RACE_TARGET, RACE_FREQ, RACE_EPISODES, RACE_BUDGET = (
    "LunarLander-v3",
    154.0,
    5000,
    20,
    100_000,
)


def read_evals(run_dir: Path) -> list[tuple[int, float]]:
    """The run's periodic evaluations, ``(step, mean return)`` in order."""
    with open(run_dir / "eval.csv", newline="") as f:
        return [(int(r["step"]), float(r["mean"])) for r in csv.DictReader(f)]


def table_run(
    algo: str, env: str, seed: int, steps: int | None, zoo: bool, to_budget: bool
) -> dict[str, Any]:
    """One seed of the preset (or the zoo settings) on ``env``; see the module docstring."""
    p = get_preset(f"{algo}/{env}")
    target = p.target_return
    run_dir = Path(tempfile.mkdtemp()) / "run"
    if zoo:
        kwargs: dict[str, Any] = {"zoo": True, "eval_freq": p.config.get("eval_freq")}
        kwargs["eval_episodes"] = p.config.get("eval_episodes")
        if not to_budget:
            kwargs["target_return"] = target
        s = tdlab.train(algo, env, seed=seed, steps=steps, run_dir=run_dir, plots=False, **kwargs)
    else:
        cfg = p.run_config()
        if to_budget:
            cfg.pop("target_return", None)
        s = tdlab.train(config=cfg, seed=seed, steps=steps, run_dir=run_dir, plots=False)
    evals = read_evals(run_dir)
    hit = next((step for step, g in evals if target is not None and g >= target), None)
    return {
        "settings": "zoo" if zoo else p.name,
        "seed": seed,
        "budget": steps or p.steps,
        "target": target,
        "steps_to_target": hit,
        "time_to_target_s": s["time_to_target_s"],
        "best_eval": max((g for _, g in evals), default=None),
        "final_eval": s["final_eval"]["mean"] if s.get("final_eval") else None,
        "steps": s["steps"],
        "train_s": s["train_s"],
        "evals": evals,
    }


def sb3_race_run(seed: int) -> dict[str, Any]:
    """SB3 DQN at RL-Zoo's LunarLander-v3 settings until its eval mean reaches 154."""
    import gymnasium as gym
    import torch
    from stable_baselines3 import DQN

    from tdlab.run.zoo import zoo_config

    torch.set_num_threads(1)
    zoo = zoo_config("dqn", RACE_ENV).hyperparameters
    settings = {k: zoo[k] for k in SB3_DQN_KEYS}
    model = DQN(
        "MlpPolicy",
        gym.make(RACE_ENV),
        policy_kwargs={"net_arch": list(zoo["net_arch"])},
        seed=seed,
        device="cpu",
        verbose=0,
        **settings,
    )
    row = run_to_target(
        model,
        RACE_ENV,
        seed,
        eval_freq=RACE_FREQ,
        episodes=RACE_EPISODES,
        target=RACE_TARGET,
        budget=RACE_BUDGET,
        max_steps=1000,
        who="sb3 zoo",
        cast=int,
    )
    return row | {"settings": settings | {"net_arch": list(zoo["net_arch"])}}


#: The RL-Zoo DQN keys SB3's constructor takes as they are (net_arch goes in policy_kwargs).
SB3_DQN_KEYS = (
    "learning_rate",
    "batch_size",
    "buffer_size",
    "learning_starts",
    "gamma",
    "target_update_interval",
    "train_freq",
    "gradient_steps",
    "exploration_fraction",
    "exploration_final_eps",
)


def tdlab_race_run(seed: int) -> dict[str, Any]:
    """The preset dqn/LunarLander-v3 until its eval mean reaches 154 (the same evaluation).

    The preset's own target, evaluation and budget are the race's, so this row is
    also a row of the preset's table.
    """
    p = get_preset(f"dqn/{RACE_ENV}")
    race = (RACE_TARGET, RACE_FREQ, RACE_EPISODES, RACE_BUDGET)
    if (p.target_return, p.config["eval_freq"], p.config["eval_episodes"], p.steps) != race:
        raise SystemExit(f"the preset {p.name} no longer has the race's settings {race}")
    return {"who": "tdlab preset", **table_run("dqn", RACE_ENV, seed, None, False, False)}


def merge_results(key: str, value: Any) -> None:
    data = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    data[key] = value
    RESULTS.write_text(json.dumps(data, indent=1) + "\n")


def print_table(key: str, rows: list[dict[str, Any]], reference: str) -> None:
    hit = [r for r in rows if r["steps_to_target"] is not None]
    print(
        f"{key}: target {rows[0]['target']}, budget {rows[0]['budget']:,} steps; RL-Zoo {reference}"
    )
    print(f"{'seed':>4} {'steps to target':>16} {'train s':>8} {'best':>8} {'at end':>8}")
    for r in rows:
        st = "-" if r["steps_to_target"] is None else f"{r['steps_to_target']:,}"
        print(
            f"{r['seed']:>4} {st:>16} {r['train_s']:>8.0f} {r['best_eval']:>8.1f} "
            f"{r['final_eval']:>8.1f}"
        )
    finals = [r["final_eval"] for r in rows]
    print(
        f"solved {len(hit)}/{len(rows)}; steps to target {span([r['steps_to_target'] for r in hit], '{:,.0f}')}; "
        f"return at end {np.mean(finals):.1f} ± {np.std(finals):.1f}"
    )


def print_race(rows: list[dict[str, Any]]) -> None:
    print(f"DQN on {RACE_ENV}: training time to an eval mean >= {RACE_TARGET:g}")
    med = {}
    for who in dict.fromkeys(r["who"] for r in rows):
        rs = [r for r in rows if r["who"] == who]
        hit = [r for r in rs if r["time_to_target_s"] is not None]
        secs = [r["time_to_target_s"] for r in hit]
        med[who] = float(np.median(secs)) if secs else float("nan")
        print(
            f"{who:<13} solved {len(hit)}/{len(rs)}  steps "
            f"{span([r['steps_to_target'] for r in hit], '{:,.0f}')}  train s {span(secs, '{:.0f}')}"
        )
    if len(med) == 2:
        print(
            f"median time to 154, tdlab preset / sb3 zoo: {med['tdlab preset'] / med['sb3 zoo']:.2f}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--algo")
    ap.add_argument("--env")
    ap.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 (default 3)")
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--steps", type=int, default=None, help="the budget (default: the preset's)")
    ap.add_argument("--zoo", action="store_true", help="RL-Zoo's settings instead of the preset")
    ap.add_argument("--to-budget", action="store_true", help="do not stop at the target")
    ap.add_argument("--race", action="store_true", help="DQN LunarLander-v3 time to 154 vs SB3")
    ap.add_argument("--no-save", action="store_true", help="do not write the results file")
    args = ap.parse_args()
    import torch

    torch.set_num_threads(1)
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    if args.race:
        rows = []
        for seed in seeds:  # alternating, so machine noise hits both alike
            for run in (sb3_race_run, tdlab_race_run):
                rows.append(run(seed))
                print({k: v for k, v in rows[-1].items() if k != "settings"}, file=sys.stderr)
        print_race(rows)
        mine = [{k: v for k, v in r.items() if k != "who"} for r in rows if r["who"] != "sb3 zoo"]
        p = get_preset(f"dqn/{RACE_ENV}")
        print_table(p.name, mine, p.reference_text())
        if not args.no_save:
            merge_results(f"race dqn/{RACE_ENV}", rows)
            merge_results(p.name, {"reference": p.reference, "to_budget": False, "rows": mine})
        return
    if not (args.algo and args.env):
        ap.error("give --algo and --env (or --race)")
    p = get_preset(f"{args.algo}/{args.env}")
    rows = []
    key = f"{p.name} zoo" if args.zoo else p.name
    for seed in seeds:
        rows.append(table_run(args.algo, args.env, seed, args.steps, args.zoo, args.to_budget))
        print({k: v for k, v in rows[-1].items() if k != "evals"}, file=sys.stderr)
        if not args.no_save:  # after every seed, so an interrupted benchmark keeps its rows
            merge_results(
                key, {"reference": p.reference, "to_budget": args.to_budget, "rows": rows}
            )
    print_table(key, rows, p.reference_text())


if __name__ == "__main__":
    main()
