"""PNG pictures of DP results: a grid world's value map and a bar chart of V.

matplotlib is imported inside the functions (``import tdlab`` stays light) and
figures are drawn with the object-oriented :class:`matplotlib.figure.Figure`
on the Agg canvas, so plotting never needs a display and never touches the
pyplot state of a notebook that calls it. Files are written atomically: to a
temporary file in the same folder, fsynced, then renamed over ``path``.
"""

from __future__ import annotations

import os
import secrets
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tdlab.errors import ConfigError
from tdlab.gridinfo import GRID_ACTION_NAMES, GYM_ACTION_NAMES, GridInfo, grid_info

#: Unit vectors (column, row) of direction-like action names; rows grow downward.
_DIRECTIONS = {
    "up": (0.0, -1.0),
    "north": (0.0, -1.0),
    "right": (1.0, 0.0),
    "east": (1.0, 0.0),
    "down": (0.0, 1.0),
    "south": (0.0, 1.0),
    "left": (-1.0, 0.0),
    "west": (-1.0, 0.0),
}

#: RGBA colors of the map cells that are drawn instead of a value.
_MARK_COLORS = {
    "#": (0.35, 0.35, 0.35, 1.0),
    "H": (0.08, 0.08, 0.08, 1.0),
    "C": (0.55, 0.35, 0.16, 1.0),
    "G": (0.16, 0.67, 0.24, 1.0),
}

#: Grids with more cells than this get no per-cell text; more than
#: ``_MAX_ARROW_CELLS``, no arrows either (a 301x301 maze is a picture, not a table).
_MAX_TEXT_CELLS = 400
_MAX_ARROW_CELLS = 4096


def _figure(width: float, height: float) -> Any:
    import matplotlib

    if "matplotlib.pyplot" not in sys.modules:
        matplotlib.use("Agg")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Any, path: str | os.PathLike[str]) -> Path:
    """Write ``fig`` to ``path`` atomically (temp file in the same folder, fsync, rename).

    The format follows the suffix (``.png``, ``.pdf``, ``.svg``); anything else is PNG.
    Missing parent folders are created.
    """
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    suffix = out.suffix.lower().lstrip(".")
    fmt = suffix if suffix in ("png", "pdf", "svg") else "png"
    # Not tempfile.mkstemp: its 0600 mode would survive the rename; this honours the umask.
    tmp = str(out.parent / f".{out.name}.{secrets.token_hex(6)}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format=fmt, bbox_inches="tight")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return out


def _guess_action_names(env: Any, num_actions: int) -> list[str]:
    base = getattr(env, "unwrapped", env)
    mdp = getattr(base, "mdp", None)
    if mdp is not None and len(getattr(mdp, "action_names", [])) == num_actions:
        return list(mdp.action_names)
    known = GYM_ACTION_NAMES.get(type(base).__name__)
    if known is not None and len(known) == num_actions:
        return list(known)
    if num_actions == 4:
        return list(GRID_ACTION_NAMES)
    return [f"a{i}" for i in range(num_actions)]


def plot_value_map(
    V: np.ndarray,
    policy: np.ndarray,
    env_or_grid: Any,
    path: str | os.PathLike[str],
    title: str | None = None,
    action_names: Sequence[str] | None = None,
    terminal: np.ndarray | None = None,
) -> Path:
    """Draw a grid world's values as a heatmap with the greedy policy's arrows.

    Walls are grey, holes black, cliff cells brown and goals green (each with
    its letter); every other state's cell is colored by ``V(s)``, labeled with
    its value and an arrow of its greedy action (small grids; large mazes are
    drawn as a heatmap only).

    Args:
        V: state values, shape ``(S,)``.
        policy: greedy action per state, shape ``(S,)``.
        env_or_grid: the environment (or its ``unwrapped``) or a
            :class:`~tdlab.gridinfo.GridInfo`.
        path: where to write the picture (PNG unless the suffix says pdf or svg).
        title: the figure title.
        action_names: names of the actions (arrows follow Up/Right/Down/Left,
            North/East/South/West); by default the env's.
        terminal: boolean mask of terminal states, which get no arrow.

    Returns:
        The written path.

    Raises:
        ConfigError: if ``env_or_grid`` is not a grid world with ``len(V)`` states.
    """
    V = np.asarray(V, dtype=float)
    policy = np.asarray(policy, dtype=np.int64)
    info = grid_info(env_or_grid, len(V))
    if info is None:
        raise ConfigError(
            f"plot_value_map needs a grid world with {len(V)} states; "
            f"use plot_values_bar for other MDPs."
        )
    names = list(action_names) if action_names is not None else None
    if names is None:
        names = _guess_action_names(env_or_grid, int(policy.max(initial=0)) + 1)
    return _draw_value_map(V, policy, info, path, title, names, terminal)


def _draw_value_map(
    V: np.ndarray,
    policy: np.ndarray,
    info: GridInfo,
    path: str | os.PathLike[str],
    title: str | None,
    names: Sequence[str],
    terminal: np.ndarray | None,
) -> Path:
    from matplotlib import colormaps

    nr, nc = info.n_rows, info.n_cols
    chars = np.array([list(row) for row in info.grid], dtype="<U1")
    values = np.full((nr, nc), np.nan)
    values[info.cells[:, 0], info.cells[:, 1]] = V
    marked = np.isin(chars, list(_MARK_COLORS))
    shown = np.ma.masked_where(marked | ~np.isfinite(values), values)

    scale = 0.9 if nr * nc <= _MAX_TEXT_CELLS else max(6.0 / max(nr, nc), 0.02)
    width = float(np.clip(nc * scale + 1.6, 4.0, 14.0))
    height = float(np.clip(nr * scale + 0.8, 3.0, 14.0))
    fig = _figure(width, height)
    ax = fig.add_subplot(1, 1, 1)
    cmap = colormaps["viridis"].with_extremes(bad=(0.35, 0.35, 0.35, 1.0))
    finite = values[~marked & np.isfinite(values)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if vmin == vmax:
        vmin, vmax = vmin - 1.0, vmax + 1.0
    im = ax.imshow(shown, cmap=cmap, vmin=vmin, vmax=vmax, interpolation="nearest")
    overlay = np.zeros((nr, nc, 4))
    for ch, color in _MARK_COLORS.items():
        overlay[chars == ch] = color
    ax.imshow(overlay, interpolation="nearest")
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label="V(s)")

    term = np.zeros(len(V), dtype=bool) if terminal is None else np.asarray(terminal, dtype=bool)
    cells = info.cells
    cell_chars = chars[cells[:, 0], cells[:, 1]]
    free = ~np.isin(cell_chars, list(_MARK_COLORS))
    if nr * nc <= _MAX_TEXT_CELLS:
        for r, c in np.argwhere(marked):
            ch = chars[r, c]
            if ch != "#":
                ax.text(
                    c, r, ch, ha="center", va="center", color="white", fontsize=12, weight="bold"
                )
        mid = 0.5 * (vmin + vmax)
        for s in np.flatnonzero(free):
            r, c = cells[s]
            ink = "black" if V[s] > mid else "white"
            dy = -0.22 if not term[s] else 0.0
            ax.text(c, r + dy, f"{V[s]:.3g}", ha="center", va="center", color=ink, fontsize=8)
            if cell_chars[s] == "S":
                ax.text(c - 0.42, r - 0.42, "S", ha="left", va="top", color=ink, fontsize=7)
    if nr * nc <= _MAX_ARROW_CELLS:
        arrow_states = np.flatnonzero(free & ~term)
        vec = np.array(
            [_DIRECTIONS.get(str(n).strip().lower(), (0.0, 0.0)) for n in names], dtype=float
        )
        if arrow_states.size and np.any(vec != 0):
            u = vec[policy[arrow_states], 0] * 0.4
            v = vec[policy[arrow_states], 1] * 0.4
            has_text = nr * nc <= _MAX_TEXT_CELLS
            y0 = cells[arrow_states, 0] + (0.18 if has_text else 0.0)
            x0 = cells[arrow_states, 1].astype(float)
            ax.quiver(
                x0 - u / 2,
                y0 - v / 2,
                u,
                v,
                angles="xy",
                scale_units="xy",
                scale=1.0,
                color="red",
                width=float(np.clip(0.025 / max(nr, nc), 0.0015, 0.006)),
            )
    ax.set_xticks(np.arange(nc) if nc <= 30 else [])
    ax.set_yticks(np.arange(nr) if nr <= 30 else [])
    ax.set_xlim(-0.5, nc - 0.5)
    ax.set_ylim(nr - 0.5, -0.5)
    if title:
        ax.set_title(title)
    return save_figure(fig, path)


def plot_values_bar(
    V: np.ndarray,
    policy: np.ndarray,
    mdp: Any,
    path: str | os.PathLike[str],
    title: str | None = None,
    action_names: Sequence[str] | None = None,
) -> Path:
    """Bar chart of ``V(s)``, each bar colored by its greedy action.

    Terminal states are grey. Small models get the state names under the
    bars and the greedy action's name above them; a legend maps colors to
    actions.

    Args:
        V: state values, shape ``(S,)``.
        policy: greedy action per state, shape ``(S,)``.
        mdp: the :class:`~tdlab.mdp.FiniteMDP` (state and action names, terminal states).
        path: where to write the picture.
        title: the figure title.
        action_names: overrides ``mdp.action_names``.

    Returns:
        The written path.
    """
    from matplotlib import colormaps
    from matplotlib.patches import Patch

    V = np.asarray(V, dtype=float)
    policy = np.asarray(policy, dtype=np.int64)
    S = len(V)
    names = list(action_names) if action_names is not None else list(mdp.action_names)
    terminal = np.asarray(mdp.terminal, dtype=bool)
    palette = colormaps["tab10"]
    colors = [
        palette(int(a) % 10) if not terminal[s] else (0.6, 0.6, 0.6, 1.0)
        for s, a in enumerate(policy)
    ]
    fig = _figure(float(np.clip(0.45 * S + 2.0, 5.0, 16.0)), 4.0)
    ax = fig.add_subplot(1, 1, 1)
    x = np.arange(S)
    ax.bar(x, V, color=colors, width=0.8 if S <= 200 else 1.0)
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.set_ylabel("V(s)")
    ax.set_xlabel("state")
    if S <= 40:
        ax.set_xticks(x)
        ax.set_xticklabels(
            [str(n) for n in mdp.state_names],
            rotation=45 if S > 12 else 0,
            ha="right" if S > 12 else "center",
        )
    if S <= 30:
        span = float(np.ptp(V)) if S else 1.0
        pad = 0.02 * (span if span > 0 else 1.0)
        for s in range(S):
            label = "terminal" if terminal[s] else names[int(policy[s])]
            y = V[s] + pad if V[s] >= 0 else V[s] - pad
            ax.text(s, y, label, ha="center", va="bottom" if V[s] >= 0 else "top", fontsize=8)
    used = sorted({int(a) for a, t in zip(policy, terminal, strict=True) if not t})
    handles = [Patch(color=palette(a % 10), label=names[a]) for a in used]
    if terminal.any():
        handles.append(Patch(color=(0.6, 0.6, 0.6, 1.0), label="terminal"))
    if handles:
        ax.legend(handles=handles, title="greedy action", fontsize=8, loc="best")
    if title:
        ax.set_title(title)
    return save_figure(fig, path)
