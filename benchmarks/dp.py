"""Dynamic-programming benchmark: tdlab's solvers vs plain numpy VI vs pymdptoolbox.

Two models, gamma 0.99:

* a slippery perfect maze of about 100,000 states (``tdlab/GridWorld-v0`` with
  ``map="maze:447x447:0"``, slip 0.1, step -0.04, goal +1), built from the env;
* a random sparse MDP with 20,000 states, 4 actions and 10 successors per
  (state, action), built from arrays.

Every contender is compared end to end (building the model, then solving) at
equal accuracy: the sup-norm distance of its V to V* from a tight solve must be
at most 1e-6. Stopping thresholds are not comparable across libraries
(pymdptoolbox stops value iteration on a span rule), so pymdptoolbox's
threshold is tightened until its V is within 1e-6, and the plain numpy VI is
stopped by an oracle the moment it is within 1e-6 (a generous baseline).

tdlab's ``gauss-seidel`` is value iteration with compiled in-place sweeps
(numba, :mod:`tdlab.mdp.kernels`) in distance-to-goal order;
``gauss-seidel+self-loops`` is the same with ``solve_self_loops=True`` (each
state's self-transition solved exactly in the sweep). numba's one-time
cost per process (loading the cached kernels, or compiling them on a fresh
cache) is paid by a warm-up call before the timed runs and reported on its own:
child processes time the first call with a fresh ``NUMBA_CACHE_DIR`` and again
with that cache filled.

Run: ``python benchmarks/dp.py`` (``--quick`` for small models, ``--json``,
``--repeat N`` to keep the fastest of N builds and runs of each contender,
which a shared machine needs: one run's timings there can be off by 2x).
pymdptoolbox runs in a subprocess with a time limit (``--toolbox-timeout``)
since its constructor alone validates the model state by state.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import subprocess
import sys
import tempfile
import time
from typing import Any

import numpy as np
import scipy.sparse as sp

ACCURACY = 1e-6
GAMMA = 0.99
#: tdlab's Gauss-Seidel value iteration with each state's self-transition solved exactly.
GS_SELF_LOOPS = "gauss-seidel+self-loops"


# ---------------------------------------------------------------------- models
def build_maze(side: int) -> tuple[Any, float]:
    """Build the maze model from the env; returns (FiniteMDP, seconds)."""
    import gymnasium as gym

    import tdlab  # noqa: F401  (registers the envs)
    from tdlab.mdp import from_env

    t0 = time.perf_counter()
    env = gym.make(
        "tdlab/GridWorld-v0",
        map=f"maze:{side}x{side}:0",
        slip=0.1,
        step_reward=-0.04,
        goal_reward=1.0,
    )
    mdp = from_env(env, gamma=GAMMA)
    return mdp, time.perf_counter() - t0


def random_arrays(S: int, A: int, k: int, seed: int = 0) -> tuple[list[sp.csr_matrix], np.ndarray]:
    """P as A sparse (S, S) matrices with k successors per row, R ~ N(0, 1) of shape (A, S)."""
    rng = np.random.default_rng(seed)
    blocks = []
    for _ in range(A):
        # k distinct successors per row: a random offset pattern avoids a Python loop.
        base = rng.integers(0, S, size=(S, 1))
        offs = np.sort(rng.choice(S - 1, size=(S, k), replace=True), axis=1)
        offs += np.arange(k)  # strictly increasing -> distinct
        cols = (base + offs) % S
        w = rng.random((S, k))
        w /= w.sum(axis=1, keepdims=True)
        rows = np.repeat(np.arange(S), k)
        blocks.append(sp.csr_matrix((w.ravel(), (rows, cols.ravel())), shape=(S, S)))
    return blocks, rng.normal(size=(A, S))


def build_random(
    S: int, A: int, k: int
) -> tuple[Any, float, tuple[list[sp.csr_matrix], np.ndarray]]:
    from tdlab.mdp import FiniteMDP

    arrays = random_arrays(S, A, k)
    t0 = time.perf_counter()
    mdp = FiniteMDP(arrays[0], arrays[1], GAMMA)
    return mdp, time.perf_counter() - t0, arrays


# ---------------------------------------------------------------------- contenders
def plain_numpy_vi(
    P: list[sp.csr_matrix], R: np.ndarray, gamma: float, live: np.ndarray, v_star: np.ndarray
) -> tuple[float, int]:
    """Textbook vectorized VI: one sparse matvec per action per sweep, oracle-stopped."""
    t0 = time.perf_counter()
    A, S = R.shape
    V = np.zeros(S)
    Q = np.empty((A, S))
    sweeps = 0
    while np.max(np.abs(V - v_star)) > ACCURACY:
        for a in range(A):
            Q[a] = R[a] + gamma * (P[a] @ V)
        V = Q.max(axis=0) * live
        sweeps += 1
    return time.perf_counter() - t0, sweeps


def _toolbox_worker(P: list, R: np.ndarray, gamma: float, v_star: np.ndarray, out: Any) -> None:
    import mdptoolbox.mdp

    t0 = time.perf_counter()
    try:
        vi = mdptoolbox.mdp.ValueIteration(P, R.T.copy(), gamma, epsilon=ACCURACY, max_iter=10**7)
    except (MemoryError, Exception) as exc:  # its validation densifies sparse P
        out.put(
            {
                "failed": f"{type(exc).__name__}: {str(exc)[:120]}",
                "after_s": time.perf_counter() - t0,
            }
        )
        return
    build = time.perf_counter() - t0
    out.put({"build_s": build})
    eps = ACCURACY
    for _ in range(8):
        vi.V = np.zeros(len(v_star))
        vi.iter = 0
        vi.max_iter = 10**7
        vi.thresh = eps * (1 - gamma) / gamma
        t1 = time.perf_counter()
        vi.run()
        err = float(np.max(np.abs(np.asarray(vi.V) - v_star)))
        out.put(
            {
                "build_s": build,
                "solve_s": time.perf_counter() - t1,
                "sweeps": vi.iter,
                "error": err,
                "epsilon": eps,
            }
        )
        if err <= ACCURACY:
            return
        eps /= 10


def pymdptoolbox_vi(
    P: list, R: np.ndarray, gamma: float, v_star: np.ndarray, timeout: float
) -> dict[str, Any]:
    """pymdptoolbox's ValueIteration in a subprocess, threshold tightened to reach ACCURACY."""
    try:
        import mdptoolbox  # noqa: F401
    except ImportError:
        return {"skipped": "pymdptoolbox is not installed (pip install pymdptoolbox)"}
    ctx = mp.get_context("fork")
    q: Any = ctx.Queue()
    proc = ctx.Process(target=_toolbox_worker, args=(P, R, gamma, v_star, q))
    t0 = time.perf_counter()
    proc.start()
    last: dict[str, Any] = {}
    while proc.is_alive() or not q.empty():
        try:
            last = q.get(timeout=0.5)
        except Exception:  # queue.Empty
            pass
        if time.perf_counter() - t0 > timeout:
            proc.kill()
            proc.join()
            last["timed_out_after_s"] = timeout
            break
        if ("error" in last and last["error"] <= ACCURACY) or "failed" in last:
            break
    proc.join(timeout=5)
    return last


def tdlab_solvers(
    build_s: float, mdp: Any, v_star: np.ndarray, skip: tuple[str, ...] = (), repeat: int = 1
) -> dict[str, dict[str, Any]]:
    """Each contender ``repeat`` times (policy iteration once: it is slow); the fastest solve counts."""
    from tdlab.mdp import solve

    out = {}
    runs: dict[str, tuple[str, dict[str, Any]]] = {
        "value-iteration": ("value-iteration", {"tol": 2 * ACCURACY}),  # V within tol/2 of V*
        "gauss-seidel": ("gauss-seidel", {"tol": 2 * ACCURACY}),
        GS_SELF_LOOPS: ("gauss-seidel", {"tol": 2 * ACCURACY, "solve_self_loops": True}),
        "modified-policy-iteration": ("modified-policy-iteration", {"tol": 2 * ACCURACY}),
        # stops once ||V^pi - V*|| <= 1e-6 is proven
        "policy-iteration": ("policy-iteration", {"tol": ACCURACY}),
    }
    for label, (method, kw) in runs.items():
        if label in skip:
            continue
        solve_s = np.inf
        for _ in range(1 if method == "policy-iteration" else repeat):
            t0 = time.perf_counter()
            res = solve(mdp, method, **kw)
            solve_s = min(solve_s, time.perf_counter() - t0)
        out[label] = {
            "build_s": build_s,
            "solve_s": solve_s,
            "total_s": build_s + solve_s,
            "iterations": res.iterations,
            "error": float(np.max(np.abs(res.V - v_star))),
        }
    return out


# Rows of 6 successors and a terminal state: the CSR sweep and the breadth-first order.
_WIDE_MDP = """
import numpy as np
from tdlab.mdp import FiniteMDP
P = np.zeros((2, 8, 8))
P[:, 0, 0] = 1.0
P[0, 1:, 0:6] = 1.0 / 6
P[1, 1:, 1:7] = 1.0 / 6
wide = FiniteMDP(P, -np.ones((2, 8)), 0.9, terminal=[0])
"""

_FIRST_CALL = (
    """
import time
t0 = time.perf_counter()
import numba  # noqa: F401
t1 = time.perf_counter()
import numpy as np
from tdlab.mdp import evaluate_policy, value_iteration
from tdlab.mdp.examples import two_state_mdp
mdp = two_state_mdp()
t2 = time.perf_counter()
value_iteration(mdp, variant="gauss-seidel")
t3 = time.perf_counter()
evaluate_policy(mdp, np.array([1, 1]), method="gauss-seidel")
t4 = time.perf_counter()
"""
    + _WIDE_MDP
    + """
t5 = time.perf_counter()
value_iteration(wide, variant="gauss-seidel", solve_self_loops=True)
t6 = time.perf_counter()
print(t1 - t0, t3 - t2, t4 - t3, t6 - t5)
"""
)


def compile_times() -> dict[str, Any]:
    """First-call seconds of the Gauss-Seidel kernels in fresh processes.

    The first process gets an empty ``NUMBA_CACHE_DIR`` (it compiles and writes
    the cache), the second the filled one (it only loads). ``import numba`` is
    timed apart from the first calls: VI on the two-state model (the layout and
    padded-sweep kernels), then evaluation there (the same kernels), then VI on
    a model with wide rows and a terminal state (the CSR sweep, the order).
    """
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        for label in ("fresh_cache", "cached"):
            proc = subprocess.run(
                [sys.executable, "-c", _FIRST_CALL], env=env, capture_output=True, text=True
            )
            if proc.returncode != 0:
                return {"failed": proc.stderr.strip().splitlines()[-1:]}
            imp, vi, ev, wide = (float(x) for x in proc.stdout.split())
            out[label] = {
                "import_numba_s": imp,
                "vi_first_call_s": vi,
                "eval_first_call_s": ev,
                "wide_vi_first_call_s": wide,
            }
    return out


def warm_up() -> None:
    """Load (or compile) the Gauss-Seidel kernels so the timed solves exclude numba's start.

    Two models: the two-state one (padded rows) and one with six successors a
    row and a terminal state (CSR rows, the compiled breadth-first order).
    """
    import numpy as np

    from tdlab.mdp import evaluate_policy, value_iteration
    from tdlab.mdp.examples import two_state_mdp

    scope: dict[str, Any] = {}
    exec(_WIDE_MDP, scope)
    for mdp in (two_state_mdp(), scope["wide"]):
        value_iteration(mdp, variant="gauss-seidel")
        value_iteration(mdp, variant="gauss-seidel", solve_self_loops=True)
        evaluate_policy(mdp, np.ones(mdp.num_states, dtype=int), method="gauss-seidel")


def memory_bytes(mdp: Any) -> int:
    P = mdp.P_stacked
    if sp.issparse(P):
        return int(P.data.nbytes + P.indices.nbytes + P.indptr.nbytes)
    return int(P.nbytes)


def run_case(
    name: str,
    mdp: Any,
    build_s: float,
    arrays: tuple[list, np.ndarray],
    timeout: float,
    skip: tuple[str, ...] = (),
    repeat: int = 1,
) -> dict[str, Any]:
    from tdlab.mdp import policy_iteration

    print(f"\n== {name}: {mdp}", file=sys.stderr)
    ref = policy_iteration(mdp, tol=1e-11)  # V* to 1e-11, far below the compared accuracy
    v_star = ref.V
    P, R = arrays
    live = (~mdp.terminal).astype(float)
    rows = {
        "states": mdp.num_states,
        "nnz": mdp.nnz,
        "P_bytes": memory_bytes(mdp),
        "dense_bytes": 8 * mdp.num_actions * mdp.num_states**2,
    }
    rows["tdlab"] = tdlab_solvers(build_s, mdp, v_star, skip, repeat)
    plain_s = np.inf
    for _ in range(repeat):
        t, plain_sweeps = plain_numpy_vi(P, R, mdp.gamma, live, v_star)
        plain_s = min(plain_s, t)
    rows["plain-numpy-vi"] = {
        "total_s": build_s + plain_s,
        "solve_s": plain_s,
        "sweeps": plain_sweeps,
    }
    rows["pymdptoolbox"] = pymdptoolbox_vi(P, R, mdp.gamma, v_star, timeout)
    best = min(rows["tdlab"].items(), key=lambda kv: kv[1]["total_s"])
    rows["best_tdlab"] = best[0]
    rows["ratio_vs_plain"] = rows["plain-numpy-vi"]["total_s"] / best[1]["total_s"]
    for label, key in (
        ("gauss-seidel", "gauss_seidel"),
        (GS_SELF_LOOPS, "gauss_seidel_self_loops"),
    ):
        if label in rows["tdlab"]:
            gs = rows["tdlab"][label]
            rows[f"{key}_vs_plain"] = rows["plain-numpy-vi"]["total_s"] / gs["total_s"]
            rows[f"{key}_vs_plain_solve_only"] = plain_s / gs["solve_s"]
    tb = rows["pymdptoolbox"]
    if "solve_s" in tb and tb.get("error", 1.0) <= ACCURACY:
        rows["ratio_vs_pymdptoolbox"] = (tb["build_s"] + tb["solve_s"]) / best[1]["total_s"]
    elif "timed_out_after_s" in tb:
        rows["ratio_vs_pymdptoolbox_at_least"] = tb["timed_out_after_s"] / best[1]["total_s"]
    return rows


def print_case(name: str, r: dict[str, Any]) -> None:
    print(
        f"\n{name}: {r['states']:,} states, {r['nnz']:,} nonzeros, P uses {r['P_bytes'] / 2**20:.1f} MiB (dense would be {r['dense_bytes'] / 2**30:.1f} GiB)"
    )
    print(
        f"  {'contender':40s} {'build s':>8s} {'solve s':>8s} {'total s':>8s} {'iters':>7s} {'|V-V*|':>9s}"
    )
    for method, m in r["tdlab"].items():
        label = f"{method} (compiled)" if method.startswith("gauss-seidel") else method
        print(
            f"  tdlab {label:34s} {m['build_s']:8.3f} {m['solve_s']:8.3f} {m['total_s']:8.3f} {m['iterations']:7d} {m['error']:9.1e}"
        )
    p = r["plain-numpy-vi"]
    print(
        f"  {'plain numpy VI (oracle stop)':40s} {r['tdlab']['value-iteration']['build_s']:8.3f} {p['solve_s']:8.3f} {p['total_s']:8.3f} {p['sweeps']:7d} {'<=1e-06':>9s}"
    )
    tb = r["pymdptoolbox"]
    if "failed" in tb:
        print(
            f"  pymdptoolbox ValueIteration: could not build the model after {tb['after_s']:.1f} s ({tb['failed']})"
        )
    if "skipped" in tb:
        print(f"  pymdptoolbox: {tb['skipped']}")
    elif "solve_s" in tb:
        print(
            f"  {'pymdptoolbox ValueIteration':40s} {tb['build_s']:8.3f} {tb['solve_s']:8.3f} {tb['build_s'] + tb['solve_s']:8.3f} {tb['sweeps']:7d} {tb['error']:9.1e}  (epsilon {tb['epsilon']:g})"
        )
    if "timed_out_after_s" in tb:
        built = (
            f"constructor took {tb['build_s']:.1f} s"
            if "build_s" in tb
            else "constructor still running"
        )
        print(
            f"  pymdptoolbox ValueIteration: stopped after {tb['timed_out_after_s']:.0f} s ({built})"
        )
    print(f"  best tdlab ({r['best_tdlab']}) vs plain numpy VI: {r['ratio_vs_plain']:.1f}x")
    for label, key in (
        ("gauss-seidel", "gauss_seidel"),
        (GS_SELF_LOOPS, "gauss_seidel_self_loops"),
    ):
        if f"{key}_vs_plain" in r:
            print(
                f"  tdlab {label} (compiled) vs plain numpy VI: {r[f'{key}_vs_plain']:.1f}x "
                f"end to end, {r[f'{key}_vs_plain_solve_only']:.1f}x solve only"
            )
    if "ratio_vs_pymdptoolbox" in r:
        print(f"  best tdlab vs pymdptoolbox: {r['ratio_vs_pymdptoolbox']:.0f}x")
    if "ratio_vs_pymdptoolbox_at_least" in r:
        print(f"  best tdlab vs pymdptoolbox: more than {r['ratio_vs_pymdptoolbox_at_least']:.0f}x")


def print_compile(c: dict[str, Any]) -> None:
    if "failed" in c:
        print(f"\nfirst-call timing failed: {c['failed']}")
        return
    print(
        "\nnumba, first call in a new process (Gauss-Seidel VI, then evaluation, then VI on"
        " wide rows with a terminal state):"
    )
    for label, m in c.items():
        print(
            f"  {label:12s} import numba {m['import_numba_s']:.2f} s, VI first call "
            f"{m['vi_first_call_s']:.2f} s, evaluation first call {m['eval_first_call_s']:.2f} s, "
            f"wide-row VI first call {m['wide_vi_first_call_s']:.2f} s"
        )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small models (a smoke run)")
    ap.add_argument(
        "--toolbox-timeout",
        type=float,
        default=600.0,
        help="seconds allowed to pymdptoolbox per model",
    )
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    ap.add_argument(
        "--repeat",
        type=int,
        default=1,
        help="build each model and run each contender this many times and keep the fastest "
        "(policy iteration and pymdptoolbox run once); on a shared machine 3 or more",
    )
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error(f"--repeat must be a positive integer, got {args.repeat}.")
    repeat = args.repeat
    side, S_rand = (61, 2000) if args.quick else (447, 20_000)
    results: dict[str, Any] = {"compile": compile_times()}
    warm_up()
    build_s = np.inf
    for _ in range(repeat):
        mdp, t = build_maze(side)
        build_s = min(build_s, t)
    P = [sp.csr_matrix(mdp.P(a)) for a in range(mdp.num_actions)]
    # Modified PI with m = 20 needs tens of thousands of sweeps on the long maze
    # corridors (measured: residual 3e-3 after 200 steps and 4.4 s), so it is left out there.
    results["maze"] = run_case(
        "maze",
        mdp,
        build_s,
        (P, mdp.R_sa),
        args.toolbox_timeout,
        skip=("modified-policy-iteration",),
        repeat=repeat,
    )
    build_s = np.inf
    for _ in range(repeat):
        mdp, t, arrays = build_random(S_rand, 4, 10)
        build_s = min(build_s, t)
    results["random"] = run_case(
        "random", mdp, build_s, arrays, args.toolbox_timeout, repeat=repeat
    )
    results["repeat"] = repeat
    if args.json:
        print(json.dumps(results))
    else:
        if repeat > 1:
            print(
                f"(fastest of {repeat} builds and of {repeat} runs of each contender but policy iteration)"
            )
        for name in ("maze", "random"):
            print_case(name, results[name])
        print_compile(results["compile"])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
