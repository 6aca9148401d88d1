"""Shared bits of the chapter examples: an --out folder and a matplotlib figure saver."""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def parse_out(description: str, argv: list[str] | None, default: str) -> Path:
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--out", default=default, help="folder for the figures (created if missing)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    return out


def save(fig, path: Path) -> Path:
    """Write a figure atomically (temp file in the same folder, then rename)."""
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    os.replace(tmp, path)
    print(f"wrote {path}")
    return path


def figure(*args, **kwargs):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    return Figure(*args, **kwargs)
