"""Exploration: schedules and action selection, vectorized over runs and seeded.

Every selector takes a batch of action values ``Q`` of shape ``(N, A)`` (one
row per run or per state) and an explicit ``np.random.Generator``; none uses
global random state. Ties in the greedy choice are broken uniformly at random,
never always toward action 0 (which would bias learning on symmetric problems).

Schedules map a counter (episodes or steps, as an int or an array with one
counter per run) to a value such as epsilon, alpha or a temperature:

>>> eps = parse_schedule("exp:1.0:0.995:0.01")
>>> float(eps(0)), round(float(eps(100)), 4), float(eps(10_000))
(1.0, 0.6058, 0.01)
>>> parse_schedule("linear:1.0:0.1:10")(np.array([0, 5, 20])).tolist()
[1.0, 0.55, 0.1]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tdlab.errors import ConfigError

ArrayOrFloat = Any


# ---------------------------------------------------------------------- schedules
@dataclass(frozen=True)
class Constant:
    """The same value at every step or episode."""

    value: float

    def __call__(self, t: ArrayOrFloat) -> ArrayOrFloat:
        return np.full(np.shape(t), self.value, dtype=float) if np.ndim(t) else float(self.value)

    def spec(self) -> str:
        return f"{self.value:g}"


@dataclass(frozen=True)
class Linear:
    """From ``start`` to ``end`` in ``duration`` counts, then ``end`` for ever."""

    start: float
    end: float
    duration: float

    def __post_init__(self) -> None:
        if not self.duration > 0:
            raise ConfigError(
                f"a linear schedule needs a positive duration, got {self.duration!r}."
            )

    def __call__(self, t: ArrayOrFloat) -> ArrayOrFloat:
        frac = np.clip(np.asarray(t, dtype=float) / self.duration, 0.0, 1.0)
        out = (1.0 - frac) * self.start + frac * self.end
        return out if np.ndim(t) else float(out)

    def spec(self) -> str:
        return f"linear:{self.start:g}:{self.end:g}:{self.duration:g}"


@dataclass(frozen=True)
class Exponential:
    """``max(floor, start * decay**t)``: the chapter's ``epsilon *= 0.995`` with a floor."""

    start: float
    decay: float
    floor: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 < self.decay <= 1.0:
            raise ConfigError(f"an exponential schedule needs decay in (0, 1], got {self.decay!r}.")

    def __call__(self, t: ArrayOrFloat) -> ArrayOrFloat:
        out = np.maximum(self.floor, self.start * self.decay ** np.asarray(t, dtype=float))
        return out if np.ndim(t) else float(out)

    def spec(self) -> str:
        return f"exp:{self.start:g}:{self.decay:g}:{self.floor:g}"


Schedule = Constant | Linear | Exponential


def parse_schedule(
    spec: Any, name: str = "schedule", low: float | None = None, high: float | None = None
) -> Schedule:
    """Turn a number or a spec string into a schedule, checking its values lie in ``[low, high]``.

    Specs: ``0.1`` (constant), ``"linear:START:END:DURATION"``,
    ``"exp:START:DECAY[:FLOOR]"``; a schedule object is returned as is.

    Raises:
        ConfigError: naming ``name``, the spec and the valid form or range.
    """
    sched: Schedule | None
    if isinstance(spec, (Constant, Linear, Exponential)):
        sched = spec
    elif isinstance(spec, (int, float)) and not isinstance(spec, bool):
        sched = Constant(float(spec))
    elif isinstance(spec, str):
        parts = spec.split(":")
        try:
            nums = [float(x) for x in parts[1:]] if len(parts) > 1 else [float(parts[0])]
        except ValueError:
            nums = None
        if nums is None:
            sched = None
        elif len(parts) == 1:
            sched = Constant(nums[0])
        elif parts[0] == "linear" and len(nums) == 3:
            sched = Linear(*nums)
        elif parts[0] in ("exp", "exponential") and len(nums) in (2, 3):
            sched = Exponential(*nums)
        else:
            sched = None
        if sched is None:
            raise ConfigError(
                f"{name} = {spec!r} is not a schedule; use a number, 'linear:START:END:DURATION' "
                f"or 'exp:START:DECAY[:FLOOR]'."
            )
    else:
        raise ConfigError(f"{name} must be a number or a schedule string, got {spec!r}.")
    values = _extremes(sched)
    if (low is not None and min(values) < low) or (high is not None and max(values) > high):
        rng = f"[{low if low is not None else '-inf'}, {high if high is not None else 'inf'}]"
        raise ConfigError(f"{name} = {spec!r} takes values outside {rng}.")
    return sched


def _extremes(s: Schedule) -> list[float]:
    if isinstance(s, Constant):
        return [s.value]
    if isinstance(s, Linear):
        return [s.start, s.end]
    return [s.start, s.floor] if s.decay < 1 else [s.start]


# ---------------------------------------------------------------------- action selection
def row_max(Q: np.ndarray) -> np.ndarray:
    """``Q.max(axis=-1)``, fast for the few actions tabular problems have.

    numpy's reduction over a short last axis is slow (tens of microseconds for a
    (1000, 4) array); an elementwise maximum over the A columns is ~10x faster.

    >>> row_max(np.array([[1.0, 3.0, 2.0], [0.0, -1.0, 5.0]])).tolist()
    [3.0, 5.0]
    """
    Q = np.asarray(Q)
    if Q.ndim < 2 or Q.shape[-1] > 32:
        return Q.max(axis=-1)
    out = Q[..., 0].copy()
    for j in range(1, Q.shape[-1]):
        np.maximum(out, Q[..., j], out=out)
    return out


def argmax_random(Q: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Greedy actions over the last axis of ``Q``, ties broken uniformly at random.

    >>> rng = np.random.default_rng(0)
    >>> picks = argmax_random(np.zeros((1000, 2)), rng)
    >>> 400 < int(picks.sum()) < 600  # both tied actions get picked
    True
    """
    Q = np.asarray(Q)
    noise = rng.random(Q.shape)
    best = Q == row_max(Q)[..., None]
    # Among the tied maxima pick the one with the largest uniform key (noise > 0 a.s.).
    noise *= best
    return np.argmax(noise, axis=-1)


def greedy_probs(Q: np.ndarray) -> np.ndarray:
    """Probabilities of the greedy policy, ties sharing equally; shape of ``Q``."""
    best = Q == row_max(Q)[..., None]
    return best / best.sum(axis=-1, keepdims=True)


def epsilon_greedy_probs(Q: np.ndarray, epsilon: ArrayOrFloat) -> np.ndarray:
    """``pi(a|s)`` of epsilon-greedy: ``epsilon / A`` each, plus ``1 - epsilon`` on the greedy set."""
    Q = np.asarray(Q, dtype=float)
    A = Q.shape[-1]
    eps = np.asarray(epsilon, dtype=float)[..., None] if np.ndim(epsilon) else float(epsilon)
    return eps / A + (1.0 - eps) * greedy_probs(Q)


def epsilon_greedy(Q: np.ndarray, epsilon: ArrayOrFloat, rng: np.random.Generator) -> np.ndarray:
    """Sample epsilon-greedy actions for a batch ``Q`` of shape ``(N, A)``; epsilon scalar or ``(N,)``."""
    Q = np.asarray(Q)
    n, A = Q.shape[0], Q.shape[-1]
    greedy = argmax_random(Q, rng)
    explore = rng.random(n) < np.asarray(epsilon)
    random_actions = rng.integers(0, A, size=n)
    return np.where(explore, random_actions, greedy)


def softmax_probs(Q: np.ndarray, temperature: ArrayOrFloat) -> np.ndarray:
    """Boltzmann probabilities ``exp(Q / T) / sum exp(Q / T)``, computed stably."""
    T = np.asarray(temperature, dtype=float)
    if np.any(T <= 0):
        raise ConfigError(f"temperature must be positive, got {temperature!r}.")
    z = np.asarray(Q, dtype=float) / (T[..., None] if T.ndim else T)
    z -= z.max(axis=-1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=-1, keepdims=True)


def sample_categorical(probs: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """One draw per row of ``probs`` (shape ``(N, A)``) by inverse CDF."""
    cdf = np.cumsum(probs, axis=-1)
    u = rng.random(cdf.shape[:-1] + (1,)) * cdf[..., -1:]
    return np.minimum((cdf <= u).sum(axis=-1), probs.shape[-1] - 1)


def softmax(Q: np.ndarray, temperature: ArrayOrFloat, rng: np.random.Generator) -> np.ndarray:
    """Sample Boltzmann actions for a batch ``Q`` of shape ``(N, A)``."""
    return sample_categorical(softmax_probs(Q, temperature), rng)


def ucb(
    Q: np.ndarray, counts: np.ndarray, t: ArrayOrFloat, c: float, rng: np.random.Generator
) -> np.ndarray:
    """UCB1 (Auer et al. 2002; Sutton & Barto eq. 2.10): ``argmax Q + c sqrt(ln t / N)``.

    Untried actions (``N = 0``) count as maximizing and go first, ties at random.
    ``t`` is the number of steps taken so far (scalar or ``(N,)``), at least 1.
    """
    counts = np.asarray(counts, dtype=float)
    t = np.maximum(np.asarray(t, dtype=float), 1.0)
    logt = np.log(t)[..., None] if np.ndim(t) else np.log(t)
    with np.errstate(divide="ignore", invalid="ignore"):
        bonus = c * np.sqrt(logt / counts)
    score = np.where(counts > 0, np.asarray(Q, dtype=float) + bonus, np.inf)
    return argmax_random(score, rng)


def thompson_beta(
    successes: np.ndarray,
    failures: np.ndarray,
    rng: np.random.Generator,
    prior: tuple[float, float] = (1.0, 1.0),
) -> np.ndarray:
    """Thompson sampling for Bernoulli rewards with Beta(prior + counts) posteriors."""
    draws = rng.beta(np.asarray(successes) + prior[0], np.asarray(failures) + prior[1])
    return argmax_random(draws, rng)


def thompson_gaussian(
    mean: np.ndarray,
    counts: np.ndarray,
    rng: np.random.Generator,
    noise_std: float = 1.0,
    prior_mean: float = 0.0,
    prior_std: float = 1.0,
) -> np.ndarray:
    """Thompson sampling for Gaussian rewards of known ``noise_std``.

    ``mean`` is the sample average of each arm and ``counts`` its pulls; the
    posterior of the arm's mean under a ``N(prior_mean, prior_std^2)`` prior is
    Gaussian with precision ``1/prior_std^2 + n/noise_std^2``.
    """
    counts = np.asarray(counts, dtype=float)
    prec = 1.0 / prior_std**2 + counts / noise_std**2
    post_mean = (
        prior_mean / prior_std**2 + counts * np.asarray(mean, dtype=float) / noise_std**2
    ) / prec
    return argmax_random(post_mean + rng.standard_normal(post_mean.shape) / np.sqrt(prec), rng)
