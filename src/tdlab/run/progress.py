"""A rich progress bar on stderr: episodes (or steps), mean recent return, epsilon, steps/s.

Shown only when asked for (the CLI asks when stderr is a terminal and
``--json`` is not given); otherwise :class:`NullProgress` does nothing.
Updates are rate-limited, so the bar costs nothing measurable per step.
"""

from __future__ import annotations

import collections
import sys
import time
from typing import Any

import numpy as np

_REFRESH_S = 0.1


class NullProgress:
    """The progress reporter that shows nothing."""

    def start(self, total: float, done: float, unit: str) -> None:
        pass

    def episodes(self, agent: Any, rows: np.ndarray) -> None:
        pass

    def steps(self, agent: Any) -> None:
        pass

    def note(self, text: str) -> None:
        pass

    def close(self) -> None:
        pass


class RichProgress(NullProgress):
    """A rich :class:`~rich.progress.Progress` bar on stderr."""

    def __init__(self, description: str) -> None:
        self.description = description
        self._bar: Any = None
        self._task: Any = None
        self._recent: collections.deque[float] = collections.deque(maxlen=100)
        self._last = 0.0
        self._t0 = time.perf_counter()
        self._steps0 = 0

    def start(self, total: float, done: float, unit: str) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.unit = unit
        self._bar = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(bar_width=24),
            MofNCompleteColumn(),
            TextColumn(unit),
            TextColumn("{task.fields[stats]}"),
            TimeElapsedColumn(),
            TimeRemainingColumn(),
            console=Console(file=sys.stderr),
            transient=True,
        )
        self._bar.start()
        self._task = self._bar.add_task(self.description, total=total, completed=done, stats="")
        self._t0 = time.perf_counter()
        self._steps0 = -1

    def _due(self) -> bool:
        now = time.perf_counter()
        if now - self._last < _REFRESH_S:
            return False
        self._last = now
        return True

    def _rate(self, steps: int) -> float:
        if self._steps0 < 0:
            self._steps0 = steps
            self._t0 = time.perf_counter()
            return 0.0
        dt = time.perf_counter() - self._t0
        return (steps - self._steps0) / dt if dt > 0 else 0.0

    def episodes(self, agent: Any, rows: np.ndarray) -> None:
        if self._bar is None:
            return
        self._recent.extend(rows[:, 3].tolist())
        if not self._due():
            return
        parts = []
        if self._recent:
            parts.append(f"return {np.mean(self._recent):.3g}")
        eps = _epsilon(agent)
        if eps is not None:
            parts.append(f"eps {eps:.3g}")
        for key, value in _stats(agent).items():
            parts.append(f"{key} {value:.3g}")
        parts.append(f"{self._rate(agent.steps):,.0f} steps/s")
        done = agent.log.count if self.unit == "episodes" else agent.steps
        self._bar.update(self._task, completed=done, stats=" | ".join(parts))

    def steps(self, agent: Any) -> None:
        if self._bar is None or not self._due():
            return
        parts = [f"{self._rate(agent.steps):,.0f} steps/s"]
        eps = _epsilon(agent)
        if eps is not None:
            parts.insert(0, f"eps {eps:.3g}")
        self._bar.update(self._task, completed=agent.steps, stats=" | ".join(parts))

    def note(self, text: str) -> None:
        if self._bar is not None:
            self._bar.console.print(text, markup=False, highlight=False)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
            self._bar = None


def _stats(agent: Any) -> dict[str, float]:
    """A deep agent's own numbers for the bar (epsilon, loss, ...), if it offers them."""
    try:
        return dict(getattr(agent, "progress_stats", None) or {})
    except Exception:  # the bar must never stop a run
        return {}


def _epsilon(agent: Any) -> float | None:
    algo = getattr(agent, "algo", None)
    fn = getattr(algo, "current_epsilon", None)
    if fn is None:
        return None
    try:
        return float(np.mean(fn()))
    except Exception:  # the bar must never stop a run
        return None
