"""One sweep trial, as a worker runs it: a normal tdlab run directory, trained, resumed or kept.

:func:`run_trial` is what a process-pool worker or a Ray task executes. It
takes a plain dict (so it pickles anywhere) and returns a plain dict:

* a trial whose ``summary.json`` exists is finished and is returned as it is;
* a trial with a checkpoint but no summary (its worker died) is resumed with
  ``train(resume=...)``, so a retry loses only the steps after the checkpoint;
* anything else starts afresh (a directory without a checkpoint holds nothing
  that can be continued, so it is cleared first).

Where the run directory lives. The driver writes a token into the sweep
directory; a worker that reads the same token there shares the driver's disk
(the local pool, or a Ray cluster on one machine or on a shared file system)
and writes the trial in place. A worker that cannot see it (a Ray node with a
disk of its own) trains into a scratch folder on its node and returns the
run's text files (config.toml, metrics.csv, eval.csv, summary.json), which the
driver writes into the sweep directory; checkpoints stay on that node.

While a trial trains in place, ``SWEEP_DIR/.running/TRIAL.json`` holds the
worker's pid: after a worker dies, the file left behind names the trial it
was running (and tests use it to pick a worker to kill).
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import socket
import tempfile
import time
from pathlib import Path
from typing import Any

from tdlab.errors import TdlabError

#: The run files a worker without the driver's disk sends back (checkpoints stay behind).
SHIPPED_FILES = ("config.toml", "metrics.csv", "eval.csv", "summary.json")
#: The file in the sweep directory whose token tells a worker it shares the driver's disk.
TOKEN_FILE = ".tdlab-sweep-token"
#: The folder of the markers of running trials.
RUNNING_DIR = ".running"


class _Capture(logging.Handler):
    """Keeps a trial's harness notes (workers print nothing; the driver stores them)."""

    def __init__(self) -> None:
        super().__init__()
        self.lines: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        kind = "warning" if record.levelno >= logging.WARNING else "note"
        self.lines.append(f"{kind}: {record.getMessage()}")


def shares_disk(task: dict[str, Any]) -> bool:
    """Whether this worker sees the driver's sweep directory (see the module docstring)."""
    if task.get("shared") is not None:
        return bool(task["shared"])
    try:
        text = (Path(task["sweep_dir"]) / TOKEN_FILE).read_text(encoding="utf-8")
    except OSError:
        return False
    return text.strip() == task["token"]


def scratch_dir(task: dict[str, Any]) -> Path:
    """Where a worker without the driver's disk trains the trial (stable across retries)."""
    return Path(tempfile.gettempdir()) / "tdlab-sweeps" / task["scratch_key"] / task["trial_id"]


def run_trial(task: dict[str, Any]) -> dict[str, Any]:
    """Train, resume or keep one trial and return its summary (see the module docstring).

    Args:
        task: ``trial_id``, ``config`` (a run config dict, seed included),
            ``run_dir`` (absolute, in the sweep directory), ``sweep_dir``,
            ``token``, ``scratch_key``, ``plots`` and ``shared`` (True/False to
            force where to write, None to detect).

    Returns:
        ``trial_id``, ``summary``, ``how`` (``"fresh"``, ``"resumed"`` or
        ``"cached"``), ``notes`` (the harness's notes and warnings), ``pid``,
        ``host``, ``seconds``, and ``files`` (name -> text) when the worker
        trained away from the driver's disk.
    """
    t0 = time.perf_counter()
    shared = shares_disk(task)
    run_dir = Path(task["run_dir"]) if shared else scratch_dir(task)
    marker = Path(task["sweep_dir"]) / RUNNING_DIR / f"{task['trial_id']}.json"
    logger = logging.getLogger("tdlab.run")
    saved = (list(logger.handlers), logger.level, logger.propagate)
    capture = _Capture()
    logger.handlers = [capture]
    logger.setLevel(logging.INFO)
    logger.propagate = False
    try:
        if shared:
            marker.parent.mkdir(parents=True, exist_ok=True)
            marker.write_text(
                json.dumps({"pid": os.getpid(), "trial": task["trial_id"]}), encoding="utf-8"
            )
        summary, how = _train_or_resume(run_dir, task, capture)
    finally:
        logger.handlers, logger.level, logger.propagate = saved[0], saved[1], saved[2]
        if shared:
            marker.unlink(missing_ok=True)
    out: dict[str, Any] = {
        "trial_id": task["trial_id"],
        "summary": summary,
        "how": how,
        "notes": capture.lines,
        "pid": os.getpid(),
        "host": socket.gethostname(),
        "seconds": time.perf_counter() - t0,
    }
    if not shared:
        out["files"] = {
            name: (run_dir / name).read_text(encoding="utf-8")
            for name in SHIPPED_FILES
            if (run_dir / name).is_file()
        }
        out["remote_run_dir"] = str(run_dir)
    return out


def _train_or_resume(
    run_dir: Path, task: dict[str, Any], capture: _Capture
) -> tuple[dict[str, Any], str]:
    from tdlab.run.harness import train

    summary_path = run_dir / "summary.json"
    if summary_path.is_file():
        try:
            return json.loads(summary_path.read_text(encoding="utf-8")), "cached"
        except (OSError, ValueError):
            pass  # unreadable: train it again below
    plots = bool(task.get("plots", False))
    if (run_dir / "checkpoints" / "last.npz").is_file() and not summary_path.is_file():
        try:
            return train(resume=run_dir, progress=False, plots=plots), "resumed"
        except TdlabError as e:  # a damaged checkpoint: start the trial again
            capture.lines.append(f"warning: could not resume ({e}); starting the trial again")
    if run_dir.exists():
        shutil.rmtree(run_dir)
    return train(config=task["config"], run_dir=run_dir, progress=False, plots=plots), "fresh"
