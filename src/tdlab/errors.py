"""The few exception types tdlab raises for bad input.

Every user-facing error is one sentence that names the culprit and what would be
valid. They subclass ``ValueError`` (or ``KeyError``-free ``LookupError``) so that
callers who do not know tdlab can still catch them with the builtin types.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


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


def suggest(name: str, choices: Iterable[str]) -> str:
    """Return ``" Did you mean 'x'?"`` for the closest match of ``name``, or ``""``.

    >>> suggest("FrozenLak-v1", ["FrozenLake-v1", "Taxi-v4"])
    " Did you mean 'FrozenLake-v1'?"
    """
    matches = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f" Did you mean '{matches[0]}'?" if matches else ""
