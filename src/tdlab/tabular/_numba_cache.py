"""numba's disk cache for the tabular and bandit kernels, keyed by the source of both packages.

numba stamps a cached kernel with the source of the file that defines it,
and nothing else. The tabular engine (:func:`tdlab.tabular.kernels.model_chunk`)
compiles each algorithm's hooks, defined in that algorithm's module, into
itself; an edit to ``traces.py`` alone would leave the cached engine for
SARSA(lambda) stale and in use. The locators installed here stamp every
kernel of ``tdlab/tabular`` and ``tdlab/bandits`` (whose chunk kernels inline
the tabular PCG64) with the source of all of ``tdlab/tabular/*.py`` and
``tdlab/bandits/*.py`` instead, so any edit there recompiles them, and nothing
else changes: the
cache lives where numba would put it (``NUMBA_CACHE_DIR``, the package's
``__pycache__``, or the user-wide cache).

This leans on numba's cache-locator classes (``numba.core.caching``), which are
internal; if a numba release renames them, nothing is installed and the
kernels are cached as numba does by default.
"""

from __future__ import annotations

import hashlib
import os
from typing import Any

_DIRS = tuple(
    os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), d)
    for d in ("tabular", "bandits")
)
_stamp: str | None = None


def _package_stamp() -> str:
    global _stamp
    if _stamp is None:
        h = hashlib.sha256()
        for d in _DIRS:
            for name in sorted(os.listdir(d)):
                if name.endswith(".py"):
                    with open(os.path.join(d, name), "rb") as f:
                        h.update(name.encode() + b"\0" + f.read())
        _stamp = h.hexdigest()
    return _stamp


def _ours(py_file: str) -> bool:
    return os.path.dirname(os.path.abspath(py_file)) in _DIRS


def install() -> None:
    """Put the package-stamped locators first in numba's list (once per process)."""
    try:
        from numba.core import caching

        impl = caching.CacheImpl
        bases = [
            caching.UserProvidedCacheLocator,
            caching.InTreeCacheLocator,
            caching.UserWideCacheLocator,
        ]
    except AttributeError:
        return
    if any(getattr(c, "_tdlab", False) for c in impl._locator_classes):
        return
    impl._locator_classes[0:0] = [_stamped(base) for base in bases]


def _stamped(base: Any) -> Any:
    class Stamped(base):  # type: ignore[misc,valid-type]
        _tdlab = True

        def get_source_stamp(self) -> str:
            return _package_stamp()

        @classmethod
        def from_function(cls, py_func: Any, py_file: str) -> Any:
            if not _ours(py_file):
                return None
            return super().from_function(py_func, py_file)

    Stamped.__name__ = Stamped.__qualname__ = f"TdlabTabular{base.__name__}"
    return Stamped
