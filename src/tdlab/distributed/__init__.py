"""Sweeps and hyperparameter tuning, local or on Ray (the optional ``ray`` and ``tune`` extras).

* :func:`run_sweep` (``tdlab sweep``): a grid or random search times seeds,
  each trial a normal run directory, aggregated into sweep.csv and plots; on
  a local process pool by default, as Ray tasks with ``ray_address``.
* :func:`tune` (``tdlab tune``): hyperparameter optimisation with pruning,
  on Optuna locally and on Ray Tune with ``ray_address``.

Ray and Optuna are imported only when used: ``import tdlab.distributed`` needs neither.
"""

from __future__ import annotations

from typing import Any

__all__ = ["read_sweep_file", "run_sweep", "sweep_spec", "tune"]


def __getattr__(name: str) -> Any:
    if name in ("run_sweep", "read_sweep_file", "sweep_spec"):
        from tdlab.distributed import sweep

        return getattr(sweep, name)
    if name == "tune":
        from tdlab.distributed.tune import tune

        return tune
    raise AttributeError(f"module 'tdlab.distributed' has no attribute {name!r}")
