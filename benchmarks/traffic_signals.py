"""Traffic signals on a shipped SUMO grid (2x2 or 4x4): the non-learning controllers against learners.

Each controller and each trained learner runs one simulated hour
(``num_seconds=3600``) on three held-out demand seeds (``--eval-seeds``,
default 1001-1003), and the table reports SUMO's tripinfo metrics averaged
over them: mean delay per trip (timeLoss + departDelay, RESCO's definition),
mean waiting time, mean trip time, throughput, and the vehicles still in or waiting to enter the net
(a controller that blocks the net has few, fast trips: read the means with them).

The learners train on other seeds (SUMO's ``--seed`` of each episode follows
from the training seed), through the Python API (``tdlab.make_agent``), for
``--hours`` simulated hours each; the wall time of training is printed.

Run: ``python benchmarks/traffic_signals.py [--net grid4x4] [--hours H] [--learners ippo,idqn] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import numpy as np

import tdlab
from tdlab.envs.multiagent import make_parallel, play_episodes
from tdlab.envs.traffic.controllers import (
    FixedTimeController,
    LongestQueueFirstController,
    MaxPressureController,
    RandomController,
)
from tdlab.envs.traffic.metrics import METRIC_NAMES

KEYS = METRIC_NAMES


def run_controller(make: Any, seed: int, num_seconds: int, net: str) -> dict[str, float]:
    """One episode of a fresh controller on a fresh env: the env's team metrics."""
    holder: dict[str, Any] = {}

    def act(env: Any, obs: Any, infos: Any) -> dict[str, int]:
        if "c" not in holder:
            holder["c"] = make(env)
            holder["c"].reset()
        return holder["c"].act(env)

    return play_episodes(act, lambda: traffic_env(net, num_seconds), [seed])["metrics"][0]


def run_learner(agent: Any, seed: int, num_seconds: int, net: str) -> dict[str, float]:
    """One greedy episode of a trained learner: the env's team metrics."""
    act = lambda env, obs, infos: agent.act_all(obs, infos)  # noqa: E731
    return play_episodes(act, lambda: traffic_env(net, num_seconds), [seed])["metrics"][0]


def traffic_env(net: str, num_seconds: int) -> Any:
    return make_parallel("tdlab/TrafficSignals-v0", net_file=net, num_seconds=num_seconds)


def mean_metrics(rows: list[dict[str, float]]) -> dict[str, float]:
    return {k: float(np.mean([r[k] for r in rows])) for k in KEYS if k in rows[0]}


LEARNERS: dict[str, dict[str, Any]] = {
    "ippo": {"n_steps": 256, "batch_size": 256, "n_epochs": 4, "learning_rate": 3e-4},
    "idqn": {
        "learning_starts": 1000,
        "exploration_fraction": 0.2,
        "target_update_interval": 500,
        "buffer_size": 50_000,
    },
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=10.0, help="simulated hours of training each")
    ap.add_argument("--learners", default="ippo,idqn")
    ap.add_argument("--eval-seeds", default="1001,1002,1003")
    ap.add_argument("--num-seconds", type=int, default=3600)
    ap.add_argument("--net", default="grid2x2", help="a shipped net (grid2x2, grid4x4) or a path")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    seeds = [int(s) for s in args.eval_seeds.split(",")]
    table: dict[str, dict[str, float]] = {}
    for name, make in (
        ("fixed-time", FixedTimeController),
        ("max-pressure", MaxPressureController),
        ("longest-queue-first", LongestQueueFirstController),
        ("random", RandomController),
    ):
        table[name] = mean_metrics(
            [run_controller(make, s, args.num_seconds, args.net) for s in seeds]
        )
    probe = traffic_env(args.net, args.num_seconds)
    n_agents = len(probe.possible_agents)
    delta = float(probe.delta_time)
    probe.close()
    for name in [x for x in args.learners.split(",") if x]:
        env_steps = int(args.hours * 3600 / delta)
        agent = tdlab.make_agent(
            name,
            lambda: traffic_env(args.net, args.num_seconds),
            seed=0,
            **LEARNERS[name],
        )
        t0 = time.perf_counter()
        agent.learn(total_steps=env_steps * n_agents)
        wall = time.perf_counter() - t0
        row = mean_metrics([run_learner(agent, s, args.num_seconds, args.net) for s in seeds])
        row["train_wall_s"] = wall
        row["train_sim_hours"] = args.hours
        table[name] = row
        agent.close() if hasattr(agent, "close") else None
    if args.json:
        print(json.dumps(table, indent=2))
        return 0
    print(f"{args.net}, {args.num_seconds} s episodes, eval seeds {seeds}")
    print(f"{'controller':22s}" + "".join(f"{k:>20s}" for k in KEYS))
    for name, row in table.items():
        print(f"{name:22s}" + "".join(f"{row.get(k, float('nan')):20.2f}" for k in KEYS))
        if "train_wall_s" in row:
            print(
                f"{'':22s}trained {row['train_sim_hours']:g} simulated h in {row['train_wall_s']:.0f} s"
            )
    fixed = table["fixed-time"]["mean_delay"]
    for name in table:
        print(
            f"{name}: mean delay {100 * (1 - table[name]['mean_delay'] / fixed):+.1f}% vs fixed-time"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
