"""The experiment harness: run directories, evaluation, checkpoints, resume and plots.

:func:`train` is what ``tdlab train`` calls; :func:`evaluate_run` is ``tdlab eval``
and :func:`plot_runs` is ``tdlab plot``. See :mod:`tdlab.run.harness` for the
run-directory contract and the resume guarantee.
"""

from __future__ import annotations

from typing import Any

__all__ = ["evaluate_run", "load_run", "plot_runs", "train"]


def __getattr__(name: str) -> Any:
    # Lazy, so that `tdlab.run.envs` (used by the CLI for every command) stays cheap.
    if name in ("train", "evaluate_run", "load_run"):
        from tdlab.run import harness

        return getattr(harness, name)
    if name == "plot_runs":
        from tdlab.run.plotting import plot_runs

        return plot_runs
    raise AttributeError(f"module 'tdlab.run' has no attribute {name!r}")
