"""How a finite environment's states sit on a grid, for tables and plots.

Duck-typed over the environments tdlab can solve (no Gymnasium import):

* tdlab's grid worlds (``tdlab.envs.gridworld.GridWorldEnv``): ``n_rows``,
  ``n_cols``, ``grid`` (row strings of ``S G H C # .``) and ``cell_of(state)``;
* Gymnasium's ``FrozenLake`` (``desc``: a byte array of ``S F H G``);
* Gymnasium's ``CliffWalking`` (``shape`` and the boolean ``_cliff`` mask).

Anything else (Taxi, a chain, a bandit) is not a grid: :func:`grid_info`
returns None and callers fall back to a plain table of states.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

#: Arrow drawn for an action whose name is a compass or screen direction.
ARROWS = {
    "up": "↑",
    "north": "↑",
    "right": "→",
    "east": "→",
    "down": "↓",
    "south": "↓",
    "left": "←",
    "west": "←",
    "stay": "·",
    "noop": "·",
}

#: Action names of Gymnasium's toy-text envs, which do not publish them.
GYM_ACTION_NAMES = {
    "FrozenLakeEnv": ["Left", "Down", "Right", "Up"],
    "CliffWalkingEnv": ["Up", "Right", "Down", "Left"],
    "TaxiEnv": ["South", "North", "East", "West", "Pickup", "Dropoff"],
}

#: tdlab's grid action order (0 Up, 1 Right, 2 Down, 3 Left), used when names are missing.
GRID_ACTION_NAMES = ["Up", "Right", "Down", "Left"]


@dataclass
class GridInfo:
    """The layout of a grid world's states.

    Attributes:
        n_rows: number of rows.
        n_cols: number of columns.
        grid: ``n_rows`` strings of ``n_cols`` characters: ``S`` start, ``G`` goal,
            ``H`` hole, ``C`` cliff, ``#`` wall, ``.`` free cell.
        cells: ``(S, 2)`` integer array, the ``(row, col)`` of every state.
    """

    n_rows: int
    n_cols: int
    grid: list[str]
    cells: np.ndarray

    def char(self, row: int, col: int) -> str:
        """The map character of cell ``(row, col)``."""
        return self.grid[row][col]

    def state_at(self) -> np.ndarray:
        """``(n_rows, n_cols)`` array of the state in each cell (-1 where none)."""
        out = np.full((self.n_rows, self.n_cols), -1, dtype=np.int64)
        out[self.cells[:, 0], self.cells[:, 1]] = np.arange(len(self.cells))
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description (``n_rows``, ``n_cols``, ``map``, ``cells``)."""
        return {
            "n_rows": int(self.n_rows),
            "n_cols": int(self.n_cols),
            "map": list(self.grid),
            "cells": self.cells.astype(int).tolist(),
        }


def _decode(row: Any) -> str:
    return "".join(c.decode() if isinstance(c, bytes) else str(c) for c in row)


def grid_info(env: Any, num_states: int | None = None) -> GridInfo | None:
    """The grid layout of ``env`` (an env, its ``unwrapped``, or a GridInfo), or None.

    Args:
        env: a Gymnasium environment (wrappers are looked through) or a
            :class:`GridInfo`, returned as is.
        num_states: the model's number of states; a layout whose cell count
            does not match is rejected (None), so a table never mislabels states.
    """
    if isinstance(env, GridInfo):
        return env
    base = getattr(env, "unwrapped", env)
    info: GridInfo | None = None
    if hasattr(base, "cell_of") and hasattr(base, "n_rows") and hasattr(base, "grid"):
        cells = getattr(base, "cells", None)
        n = num_states if num_states is not None else len(cells) if cells is not None else 0
        if cells is None:
            cells = np.array([base.cell_of(s) for s in range(n)], dtype=np.int64).reshape(-1, 2)
        info = GridInfo(
            int(base.n_rows),
            int(base.n_cols),
            [str(r) for r in base.grid],
            np.asarray(cells, np.int64),
        )
    elif getattr(base, "desc", None) is not None:  # FrozenLake
        rows = [_decode(r).replace("F", ".") for r in np.asarray(base.desc)]
        nr, nc = len(rows), len(rows[0])
        cells = np.stack(np.divmod(np.arange(nr * nc), nc), axis=1)
        info = GridInfo(nr, nc, rows, cells)
    elif getattr(base, "shape", None) is not None and hasattr(base, "_cliff"):  # CliffWalking
        nr, nc = (int(x) for x in base.shape)
        chars = np.full((nr, nc), ".", dtype="<U1")
        chars[np.asarray(base._cliff, dtype=bool)] = "C"
        start = int(getattr(base, "start_state_index", (nr - 1) * nc))
        chars[divmod(start, nc)] = "S"
        chars[nr - 1, nc - 1] = "G"
        cells = np.stack(np.divmod(np.arange(nr * nc), nc), axis=1)
        info = GridInfo(nr, nc, ["".join(r) for r in chars], cells)
    if info is None:
        return None
    if num_states is not None and len(info.cells) != num_states:
        return None
    return info


def action_names(env: Any, mdp: Any) -> list[str]:
    """Readable action names: the model's, else the known ones of Gymnasium's toy text."""
    names = list(mdp.action_names)
    if names != [f"a{i}" for i in range(mdp.num_actions)]:
        return names
    base = getattr(env, "unwrapped", env)
    known = GYM_ACTION_NAMES.get(type(base).__name__)
    if known is not None and len(known) == mdp.num_actions:
        return list(known)
    if hasattr(base, "cell_of") and mdp.num_actions == 4:
        return list(GRID_ACTION_NAMES)
    return names


def arrow(name: str) -> str:
    """The arrow of a direction-like action name, else its first letter."""
    key = name.strip().lower()
    return ARROWS.get(key, name[:1] if name else "?")
