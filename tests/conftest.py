"""Test options: learning tests are marked slow and run only with --slow (CI passes it)."""

from __future__ import annotations

import hashlib
import os
import pathlib

import matplotlib
import pytest

matplotlib.use("Agg")


def _numba_cache_dir() -> str:
    # numba's disk cache notices edits to a kernel's own file only, not to the
    # kernels it inlines from other files (the tabular engine inlines every
    # algorithm's hooks). Tests therefore use a cache keyed by the source of the
    # whole package: an edit anywhere compiles afresh, an unchanged tree loads.
    src = pathlib.Path(__file__).resolve().parents[1] / "src" / "tdlab"
    h = hashlib.sha1()
    for path in sorted(src.rglob("*.py")):
        h.update(path.read_bytes())
    return str(pathlib.Path(__file__).resolve().parents[1] / ".numba-cache" / h.hexdigest()[:16])


os.environ.setdefault("NUMBA_CACHE_DIR", _numba_cache_dir())


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--slow", action="store_true", default=False, help="also run tests marked slow"
    )


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--slow") or os.environ.get("TDLAB_SLOW") == "1":
        return
    skip = pytest.mark.skip(reason="slow: run with --slow (make test does)")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)
