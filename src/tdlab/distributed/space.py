"""Search spaces shared by ``tdlab sweep`` and ``tdlab tune``: parsing, sampling, applying.

A search key names what it changes in a run config:

* ``env.KEY`` an environment kwarg (``env.slip``),
* a run config key (``algo``, ``env``, ``episodes``, ``steps``, ``runs``, ...)
  that key itself (``seed`` is not one: seeds are the sweep's own axis),
* any other ``KEY`` a hyperparameter (``alpha``, ``learning_rate``).

A grid lists values, ``alpha = [0.1, 0.5]``. A random or tuned dimension is a
table: ``{low = 1e-4, high = 1e-2, log = true}`` (a float, log-uniform with
``log``), ``{low = 1, high = 8, int = true}`` (an integer), or
``{choices = [[64, 64], [128]]}`` (one of the values, lists allowed).
A plain list in a random space means ``{choices = [...]}``.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from tdlab.errors import ConfigError
from tdlab.run.config import RUN_KEYS

#: Run config keys a search key may set directly (the rest are tables or the seed).
RUN_LEVEL_KEYS = tuple(k for k in RUN_KEYS if k not in ("seed", "env_kwargs", "hyperparameters"))


@dataclasses.dataclass(frozen=True)
class Dimension:
    """One searched key: a float or int range, or a set of choices.

    Attributes:
        key: the search key (``alpha``, ``env.slip``, ``episodes``).
        low: lower bound of a range (inclusive).
        high: upper bound of a range (inclusive).
        log: sample the range log-uniformly (needs ``low > 0``).
        integer: the range holds integers.
        choices: the values of a categorical dimension (None for a range).
    """

    key: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    integer: bool = False
    choices: tuple[Any, ...] | None = None

    def sample(self, rng: np.random.Generator) -> Any:
        """One value drawn from the dimension."""
        if self.choices is not None:
            return copy.deepcopy(self.choices[int(rng.integers(len(self.choices)))])
        assert self.low is not None and self.high is not None
        if self.integer:
            if self.log:
                x = math.exp(rng.uniform(math.log(self.low), math.log(self.high + 1)))
                return int(min(self.high, max(self.low, math.floor(x))))
            return int(rng.integers(int(self.low), int(self.high) + 1))
        if self.log:
            return float(math.exp(rng.uniform(math.log(self.low), math.log(self.high))))
        return float(rng.uniform(self.low, self.high))

    def describe(self) -> str:
        if self.choices is not None:
            return "one of " + ", ".join(format_value(c) for c in self.choices)
        kind = "integer" if self.integer else "float"
        return f"{kind} in [{self.low:g}, {self.high:g}]" + (" (log)" if self.log else "")


def check_key(key: str, source: str) -> None:
    """Raise one sentence if ``key`` cannot name a run setting."""
    if not isinstance(key, str) or not key:
        raise ConfigError(f"{source} has an empty search key; use e.g. alpha or env.slip.")
    if key == "seed":
        raise ConfigError(
            f"{source} searches 'seed'; seeds are the sweep's own axis, give [sweep] seeds = N "
            f"(or --seeds N) instead."
        )
    if key in ("env_kwargs", "hyperparameters"):
        raise ConfigError(
            f"{source} searches {key!r} as a whole; search its entries instead "
            f"({'env.KEY' if key == 'env_kwargs' else 'KEY'} = [...])."
        )
    name = key[4:] if key.startswith("env.") else key
    if not name.replace("-", "_").isidentifier():
        raise ConfigError(f"{source}: search key {key!r} is not a valid name.")


def parse_grid(table: Any, source: str) -> dict[str, list[Any]]:
    """``[sweep.grid]``: every key maps to a non-empty list of values."""
    if not isinstance(table, Mapping) or not table:
        raise ConfigError(
            f"{source} needs a non-empty [sweep.grid] table of KEY = [values] for method = "
            f"'grid', e.g. alpha = [0.1, 0.5]."
        )
    out: dict[str, list[Any]] = {}
    for key, values in table.items():
        check_key(key, source)
        if not isinstance(values, list) or not values:
            raise ConfigError(
                f"{source}: sweep.grid.{key} must be a non-empty list of values, got "
                f"{values!r} (write {key} = [{format_value(values)}] for a single value)."
            )
        out[key] = list(values)
    return out


def parse_space(table: Any, source: str, what: str = "sweep.space") -> dict[str, Dimension]:
    """A random or tuned space: every key maps to a range table, a choices table or a list."""
    if not isinstance(table, Mapping) or not table:
        raise ConfigError(
            f"{source} needs a non-empty [{what}] table, e.g. alpha = {{low = 0.01, high = 1, "
            f"log = true}} or epsilon = {{choices = [0.05, 0.1]}}."
        )
    return {key: parse_dimension(key, spec, source, what) for key, spec in table.items()}


def parse_dimension(key: str, spec: Any, source: str, what: str = "sweep.space") -> Dimension:
    """One entry of a random or tuned space (see the module docstring for the forms)."""
    check_key(key, source)
    where = f"{source}: {what}.{key}"
    if isinstance(spec, list):
        spec = {"choices": spec}
    if not isinstance(spec, Mapping):
        raise ConfigError(
            f"{where} must be a table {{low = ..., high = ...}} or {{choices = [...]}}, got "
            f"{spec!r}."
        )
    unknown = sorted(set(spec) - {"low", "high", "log", "int", "choices"})
    if unknown:
        raise ConfigError(
            f"{where} has an unknown field {unknown[0]!r}; a dimension takes low, high, log, "
            f"int, or choices."
        )
    if "choices" in spec:
        choices = spec["choices"]
        extra = sorted(set(spec) - {"choices"})
        if extra:
            raise ConfigError(f"{where} gives choices and {extra[0]}; give one of the two forms.")
        if not isinstance(choices, list) or not choices:
            raise ConfigError(f"{where}.choices must be a non-empty list, got {choices!r}.")
        return Dimension(key, choices=tuple(choices))
    if "low" not in spec or "high" not in spec:
        missing = "low" if "low" not in spec else "high"
        raise ConfigError(f"{where} has no {missing!r}; a range needs low and high.")
    low, high = spec["low"], spec["high"]
    for name, v in (("low", low), ("high", high)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ConfigError(f"{where}.{name} must be a finite number, got {v!r}.")
    log, integer = spec.get("log", False), spec.get("int", False)
    for name, v in (("log", log), ("int", integer)):
        if not isinstance(v, bool):
            raise ConfigError(f"{where}.{name} must be true or false, got {v!r}.")
    if integer and not (float(low).is_integer() and float(high).is_integer()):
        raise ConfigError(f"{where} is an integer range, but low = {low!r}, high = {high!r}.")
    if low > high:
        raise ConfigError(f"{where} has low = {low!r} above high = {high!r}.")
    if log and low <= 0:
        raise ConfigError(f"{where} is log-scaled, so low must be > 0, got {low!r}.")
    return Dimension(key, low=float(low), high=float(high), log=log, integer=integer)


def apply(base: Mapping[str, Any], params: Mapping[str, Any]) -> dict[str, Any]:
    """The run config dict ``base`` with the searched ``params`` set (a deep copy).

    >>> apply({"algo": "q-learning", "hyperparameters": {"alpha": 0.1}},
    ...       {"alpha": 0.5, "env.slip": 0.1, "episodes": 50})["hyperparameters"]
    {'alpha': 0.5}
    """
    cfg = copy.deepcopy(dict(base))
    env_kwargs = dict(cfg.get("env_kwargs") or {})
    hyper = dict(cfg.get("hyperparameters") or {})
    for key, value in params.items():
        if key.startswith("env."):
            env_kwargs[key[4:]] = copy.deepcopy(value)
        elif key in RUN_LEVEL_KEYS:
            if key in ("steps", "episodes"):  # a searched target replaces the base's
                cfg.pop("steps", None)
                cfg.pop("episodes", None)
            cfg[key] = copy.deepcopy(value)
        else:
            hyper[key] = copy.deepcopy(value)
    cfg["env_kwargs"] = env_kwargs
    cfg["hyperparameters"] = hyper
    return cfg


def format_value(value: Any) -> str:
    """A compact text of a searched value (CSV cells, labels, legends).

    >>> format_value(0.5), format_value("cliff"), format_value([64, 64]), format_value(True)
    ('0.5', 'cliff', '[64,64]', 'true')
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, str):
        return value
    return json.dumps(value, separators=(",", ":"), sort_keys=True)


def label(params: Mapping[str, Any]) -> str:
    """``alpha=0.5 epsilon=0.1``: a config's searched values, as legends show them."""
    return " ".join(f"{k}={format_value(v)}" for k, v in params.items()) or "base"
