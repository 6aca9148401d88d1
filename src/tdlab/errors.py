"""The few exception types tdlab raises for bad input.

Every user-facing error is one sentence that names the culprit and what would be
valid. They subclass ``ValueError`` (or ``KeyError``-free ``LookupError``) so that
callers who do not know tdlab can still catch them with the builtin types.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from typing import Any

import numpy as np


class TdlabError(Exception):
    """Base class of every error tdlab raises on purpose."""


class ConfigError(TdlabError, ValueError):
    """A hyperparameter, keyword argument or command-line value is invalid."""


class MDPError(TdlabError, ValueError):
    """A finite MDP (transition or reward table, gamma, policy) is invalid."""


class UnknownNameError(TdlabError, LookupError):
    """An environment, algorithm or method name is not known."""


class MissingDependencyError(TdlabError, ImportError):
    """An optional extra is needed but not installed."""


class SimulationDied(TdlabError, RuntimeError):
    """The simulator behind an env stopped answering (SUMO: its process died or SUMO failed).

    ``reason`` holds SUMO's own message (or the connection error), without the advice around it.
    """

    def __init__(self, message: str, reason: str = "") -> None:
        super().__init__(message)
        self.reason = reason


class KernelError(TdlabError, TypeError):
    """A compiled (numba) kernel could not be compiled for the arguments it got: a tdlab bug."""


def call_kernel(kernel: Any, *args: Any, family: str = "tdlab") -> Any:
    """``kernel(*args)``, with a numba compile error turned into one :class:`KernelError` sentence.

    tdlab converts every kernel argument to float64 / int64 / bool arrays up
    front, so a compile error means a tdlab bug, never bad user input; the
    sentence names the kernel and the argument types it got.
    """
    try:
        return kernel(*args)
    except Exception as err:
        from numba.core.errors import NumbaError

        if not isinstance(err, NumbaError):
            raise
        types = ", ".join(
            f"{a.dtype}[{a.ndim}d]" if isinstance(a, np.ndarray) else type(a).__name__ for a in args
        )
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        raise KernelError(
            f"the compiled {family} kernel {getattr(kernel, '__name__', kernel)} cannot run on "
            f"arguments ({types}): {first}; tdlab passes float64 tables and int64 indices, "
            "so please report this as a tdlab bug."
        ) from None


def suggest(name: str, choices: Iterable[str]) -> str:
    """Return ``" Did you mean 'x'?"`` for the closest match of ``name``, or ``""``.

    >>> suggest("FrozenLak-v1", ["FrozenLake-v1", "Taxi-v4"])
    " Did you mean 'FrozenLake-v1'?"
    """
    matches = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f" Did you mean '{matches[0]}'?" if matches else ""
