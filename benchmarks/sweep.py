"""Sweep throughput: a 16-trial tabular sweep in-process, on the local process pool, and on Ray.

The sweep: Q-learning on tdlab/CliffWalking-v0, a 2 x 2 grid (alpha 0.3/0.5,
epsilon 0.05/0.1) times 4 seeds, every trial ``--steps`` steps (default
20,000) with the harness's usual checkpoints and a final 10-episode
evaluation, no plots. Each contender writes a fresh sweep directory.

* ``sequential``: ``backend="serial"``, every trial in this process;
* ``pool (fork)`` / ``pool (spawn)``: the local ProcessPoolExecutor of
  ``--workers`` processes (default 2);
* ``ray, cold``: a local Ray instance of ``--workers`` CPUs started by the sweep
  (``ray.init`` and the first worker processes included);
* ``ray, warm``: the same sweep again on an already running instance whose
  workers have imported tdlab.

Printed: wall time, trials per second, and the ratios pool/sequential
(speed-up) and ray/pool (Ray's overhead on the same sweep).

Run: ``python benchmarks/sweep.py [--steps N] [--workers W] [--repeat K] [--no-ray] [--json]``
(``--repeat K`` keeps each contender's best of K runs, for a busy machine).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path
from typing import Any


def spec(steps: int) -> Any:
    from tdlab.distributed.sweep import sweep_spec

    return sweep_spec(
        {
            "algo": "q-learning",
            "env": "tdlab/CliffWalking-v0",
            "steps": steps,
            "eval_episodes": 10,
            "sweep": {
                "method": "grid",
                "seeds": 4,
                "grid": {"alpha": [0.3, 0.5], "epsilon": [0.05, 0.1]},
            },
        },
        name="bench",
    )


REPEAT = 1


def timed(steps: int, root: Path, name: str, **kw: Any) -> dict[str, Any]:
    """The best (least) wall time of REPEAT runs, each into a fresh sweep directory."""
    from tdlab.distributed.sweep import run_sweep

    walls = []
    for k in range(REPEAT):
        t0 = time.perf_counter()
        s = run_sweep(spec(steps), root / f"{name}-{k}", plots=False, **kw)
        walls.append(time.perf_counter() - t0)
        assert s["finished"] == 16 and s["ran"] == 16, s
    wall = min(walls)
    return {"contender": name, "wall_s": wall, "trials_per_s": 16 / wall, "walls": walls}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20_000, help="steps per trial")
    ap.add_argument("--workers", type=int, default=2, help="pool processes / Ray CPUs")
    ap.add_argument("--no-ray", action="store_true", help="skip the Ray contenders")
    ap.add_argument(
        "--repeat", type=int, default=1, help="runs per contender; the best counts (noisy hosts)"
    )
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    global REPEAT
    REPEAT = args.repeat
    root = Path(tempfile.mkdtemp(prefix="tdlab-sweep-bench-"))
    w = args.workers
    rows = [
        timed(args.steps, root, "sequential", backend="serial"),
        timed(args.steps, root, "pool (fork)", backend="pool", workers=w, start_method="fork"),
        timed(args.steps, root, "pool (spawn)", backend="pool", workers=w, start_method="spawn"),
    ]
    if not args.no_ray:
        import ray

        rows.append(timed(args.steps, root, "ray, cold", backend="ray", workers=w))
        # Warm: one running instance; a first sweep starts its workers and imports tdlab.
        ray.init(num_cpus=w, include_dashboard=False, log_to_driver=False)
        try:
            timed(args.steps, root, "ray warm-up", backend="ray", workers=w)
            rows.append(timed(args.steps, root, "ray, warm", backend="ray", workers=w))
        finally:
            ray.shutdown()
    by = {r["contender"]: r["wall_s"] for r in rows}
    ratios = {
        "pool (fork) / sequential speed-up": by["sequential"] / by["pool (fork)"],
        "pool (spawn) / sequential speed-up": by["sequential"] / by["pool (spawn)"],
    }
    if not args.no_ray:
        ratios["ray cold / pool (fork) wall time"] = by["ray, cold"] / by["pool (fork)"]
        ratios["ray warm / pool (fork) wall time"] = by["ray, warm"] / by["pool (fork)"]
    if args.json:
        print(json.dumps({"steps": args.steps, "workers": w, "rows": rows, "ratios": ratios}))
        return 0
    print(f"16-trial sweep, q-learning on tdlab/CliffWalking-v0, {args.steps:,} steps a trial, "
          f"{w} workers")  # fmt: skip
    print(f"{'contender':<14} {'wall s':>8} {'trials/s':>9}")
    for r in rows:
        print(f"{r['contender']:<14} {r['wall_s']:>8.2f} {r['trials_per_s']:>9.2f}")
    for k, v in ratios.items():
        print(f"{k}: {v:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
