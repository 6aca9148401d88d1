"""Where sweep trials run: in this process, on a local process pool, or as Ray tasks.

Each executor takes the trials' task dicts, runs :func:`tdlab.distributed.trial.run_trial`
on them and reports through :class:`Events` as trials finish. One retry
policy serves both parallel executors, kept by the driver rather than by
Ray's own ``max_retries``, so that the sweep knows exactly which trials were
retried and why:

* a worker that dies (killed, out of memory, a lost node) costs its trial one
  attempt; the trial is submitted again and resumes from its checkpoint;
  after ``max_retries`` deaths it is reported as failed;
* an exception raised by the trial itself (bad input, a NaN in a loss) is not
  retried: it would fail the same way again.

A dead worker breaks a :class:`~concurrent.futures.ProcessPoolExecutor` as a
whole (the pool then terminates its other workers), so after
``BrokenProcessPool`` the pool is rebuilt and every unfinished trial is
submitted again; the markers in ``SWEEP_DIR/.running`` name the trials that
were running, and the pool's exit codes tell which worker was killed. Trials
interrupted only because the pool went down are resumed without using up an
attempt.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from tdlab.distributed.trial import RUNNING_DIR, run_trial
from tdlab.errors import ConfigError, MissingDependencyError, TdlabError

#: Object store of a Ray instance the sweep starts itself (trials return small dicts).
LOCAL_RAY_OBJECT_STORE = 128 * 1024**2


@dataclasses.dataclass
class Events:
    """Callbacks of an executor: a trial finished, failed, or is being retried."""

    done: Callable[[str, dict[str, Any]], None]
    failed: Callable[[str, str], None]
    retry: Callable[[str, str, bool], None]  # trial id, reason, counts as an attempt


def import_ray(flag: str = "--ray-address") -> Any:
    """``import ray``, or one sentence telling how to install it."""
    try:
        import ray
    except ImportError as e:
        raise MissingDependencyError(
            f"{flag} needs Ray, which is not installed; install it with pip install 'tdlab[ray]' "
            f"(without {flag}, sweeps run on a local process pool)."
        ) from e
    return ray


def _error_text(e: BaseException) -> str:
    text = str(e).strip().splitlines()[0] if str(e).strip() else ""
    return text if isinstance(e, TdlabError) else f"{type(e).__name__}: {text}"


# ---------------------------------------------------------------------- serial
def run_serial(tasks: list[dict[str, Any]], events: Events) -> None:
    """Run the trials one after another in this process (no worker can die apart from us)."""
    for task in tasks:
        try:
            result = run_trial(task)
        except Exception as e:
            if os.environ.get("TDLAB_DEBUG"):
                raise
            events.failed(task["trial_id"], _error_text(e))
            continue
        events.done(task["trial_id"], result)


# ---------------------------------------------------------------------- process pool
def default_start_method() -> str:
    """``fork`` where it is the cheap and usual choice (Linux), else ``spawn``.

    The sweep driver holds no threads or open Ray/torch state when the pool
    starts, which is what makes fork safe here; spawn costs every worker a
    fresh interpreter and imports (about 0.5 s).
    """
    return "fork" if sys.platform.startswith("linux") else "spawn"


def run_pool(
    tasks: list[dict[str, Any]],
    events: Events,
    workers: int,
    max_retries: int,
    sweep_dir: Path,
    start_method: str | None = None,
) -> None:
    """Run the trials on a local process pool of ``workers`` processes, rebuilt if a worker dies."""
    pending = {t["trial_id"]: t for t in tasks}
    deaths: dict[str, int] = {}
    fruitless = 0  # pool breaks in a row that no trial can be blamed for
    ctx = multiprocessing.get_context(start_method or default_start_method())
    running = sweep_dir / RUNNING_DIR
    while pending:
        pool = ProcessPoolExecutor(max_workers=max(1, min(workers, len(pending))), mp_context=ctx)
        broken = False
        dead: set[int] | None = None
        try:
            futures = {pool.submit(run_trial, t): tid for tid, t in pending.items()}
            left = set(futures)
            while left:
                finished, left = wait(left, return_when=FIRST_COMPLETED)
                for fut in finished:
                    tid = futures[fut]
                    try:
                        result = fut.result()
                    except BrokenProcessPool:
                        broken = True
                        continue
                    except Exception as e:
                        pending.pop(tid, None)
                        events.failed(tid, _error_text(e))
                        continue
                    pending.pop(tid, None)
                    events.done(tid, result)
                if broken and dead is None:
                    dead = _dead_pids(pool)
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
        if not broken:
            continue
        blamed = 0
        for tid, pid in _running_markers(running).items():
            if tid not in pending:
                continue
            killed = dead is None or pid in dead
            if killed:
                blamed += 1
                deaths[tid] = deaths.get(tid, 0) + 1
                reason = f"its worker (pid {pid}) died"
                if deaths[tid] > max_retries:
                    pending.pop(tid)
                    events.failed(
                        tid, f"its worker died {deaths[tid]} times (max_retries = {max_retries})"
                    )
                    continue
            else:
                reason = f"the pool stopped its worker (pid {pid}) when another worker died"
            events.retry(tid, reason, killed)
        _clear_markers(running)
        fruitless = 0 if blamed else fruitless + 1
        if fruitless > max_retries:
            for tid in list(pending):
                pending.pop(tid)
                events.failed(tid, "the process pool kept breaking before this trial started")


def _dead_pids(pool: ProcessPoolExecutor) -> set[int] | None:
    """Pids of the pool's workers that died by themselves (not stopped by the pool's SIGTERM)."""
    procs = getattr(pool, "_processes", None)  # private, hence the fallback to None
    if not isinstance(procs, dict):
        return None
    dead = set()
    for pid, p in list(procs.items()):
        code = getattr(p, "exitcode", None)
        if code is not None and code != 0 and code != -signal.SIGTERM:
            dead.add(int(pid))
    return dead or None


def _running_markers(folder: Path) -> dict[str, int]:
    out: dict[str, int] = {}
    if not folder.is_dir():
        return out
    for path in folder.glob("*.json"):
        try:
            d = json.loads(path.read_text(encoding="utf-8"))
            out[str(d["trial"])] = int(d["pid"])
        except (OSError, ValueError, KeyError, TypeError):
            continue
    return out


def _clear_markers(folder: Path) -> None:
    if folder.is_dir():
        for path in folder.glob("*.json"):
            path.unlink(missing_ok=True)


# ---------------------------------------------------------------------- Ray
def connect_ray(address: str | None, workers: int) -> tuple[Any, bool]:
    """``(ray, started_here)``: the running Ray session, a cluster at ``address``, or a local one.

    ``address`` is what ``ray.init`` takes: ``HOST:PORT`` of a cluster's head
    (``ray start --head`` prints it), ``auto`` for the cluster this machine
    belongs to, ``local`` or None for a new local instance of ``workers`` CPUs.
    """
    ray = import_ray("--ray-address" if address else "--backend ray")
    if ray.is_initialized():
        return ray, False
    kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
    try:
        if address is None or address == "local":
            ray.init(num_cpus=workers, object_store_memory=LOCAL_RAY_OBJECT_STORE, **kwargs)
        else:
            ray.init(address=address, **kwargs)
    except (ConnectionError, RuntimeError, ValueError) as e:
        raise ConfigError(
            f"cannot connect to the Ray cluster at {address}: {_error_text(e)} (start one with "
            f"ray start --head, or leave out --ray-address to run locally)."
        ) from e
    return ray, True


def run_ray(
    tasks: list[dict[str, Any]],
    events: Events,
    address: str | None,
    workers: int,
    max_retries: int,
    cpus_per_trial: float = 1.0,
) -> None:
    """Run every trial as a Ray task of ``cpus_per_trial`` CPUs; resubmit those whose worker died."""
    # Ray prints the raylet's notices (a worker died, ...) on stdout, which --json keeps
    # for its one object; they go to stderr instead.
    with contextlib.redirect_stdout(sys.stderr):
        _run_ray(tasks, events, address, workers, max_retries, cpus_per_trial)


def _run_ray(
    tasks: list[dict[str, Any]],
    events: Events,
    address: str | None,
    workers: int,
    max_retries: int,
    cpus_per_trial: float,
) -> None:
    ray, started = connect_ray(address, workers)
    try:
        remote = ray.remote(run_trial).options(num_cpus=cpus_per_trial, max_retries=0)
        inflight = {remote.remote(t): t for t in tasks}
        deaths: dict[str, int] = {}
        while inflight:
            ready, _ = ray.wait(list(inflight), num_returns=1)
            ref = ready[0]
            task = inflight.pop(ref)
            tid = task["trial_id"]
            try:
                result = ray.get(ref)
            except ray.exceptions.RayTaskError as e:  # the trial itself raised
                cause = getattr(e, "cause", None)
                events.failed(tid, _error_text(cause if cause is not None else e))
                continue
            except ray.exceptions.RayError as e:  # the worker or its node died
                deaths[tid] = deaths.get(tid, 0) + 1
                if deaths[tid] > max_retries:
                    events.failed(
                        tid,
                        f"its Ray worker died {deaths[tid]} times (max_retries = {max_retries}): "
                        f"{type(e).__name__}",
                    )
                    continue
                events.retry(tid, f"its Ray worker died ({type(e).__name__})", True)
                inflight[remote.remote(task)] = task
                continue
            events.done(tid, result)
    finally:
        if started:
            ray.shutdown()
