"""Compiled inner loops of the bandits: selection, the testbed's draws and the updates.

The rules are those of Sutton & Barto (2018), chapter 2, and Thompson (1933);
:mod:`tdlab.bandits.agents` states them and holds the configuration. This
module is the only implementation of each rule: the agent's per-step methods
(``select``, ``update``, used on plain Gymnasium bandits) and the fused kernels
that advance all ``R`` runs of the vectorized testbed by a chunk of steps in one
call are built from the same per-run functions below.

Implementation details that matter:

* Every kernel is a numba ``@njit(cache=True)`` function over plain arrays and
  scalars; compiled code is cached on disk, so only the first call on a machine
  pays for compilation. Callers always pass float64 tables and int64 indices
  (the agent allocates them), so each kernel compiles one signature.
* Randomness comes from ``np.random.Generator`` objects passed in explicitly.
  numba draws from the generator's own bit generator, so the Python object's
  state advances with the kernel's draws and remains the whole RNG state of a
  checkpoint. numba's ``standard_normal``, ``random``, ``integers`` and
  ``beta`` follow numpy's algorithms, so the testbed's draws are the numbers
  ``Generator.standard_normal`` gives. The chunk kernels (``run_*``) take the generators as ``uint64[6]`` copies of
  their PCG64 states instead (:func:`with_pcg_state`) and draw with the tabular
  engine's inline re-implementations (:mod:`tdlab.rng`) of ``Generator.random()`` and
  ``standard_normal()`` (NumPy's ziggurat): the same numbers, without numba's
  call through the bit generator per draw.
* Loops run step-major (every run's step ``t`` before any run's step
  ``t + 1``) and in run order, so the sequence of draws from each generator does
  not depend on where the caller cuts the chunks: a run learned in one call, in
  chunks, or resumed from a checkpoint ends bit-identical.
* Greedy ties are broken uniformly at random: one uniform ``u`` picks the
  ``floor(u * m)``-th of the ``m`` tied arms, and no uniform is drawn when the
  maximum is unique. A uniformly random arm is ``floor(u * k)`` likewise (numba's
  ``Generator.integers`` costs about 15 uniforms; the bias of ``floor(u * k)``
  for 53-bit ``u`` and ``k`` arms is below ``k / 2^53``).
* The testbed draws reward noise for every run at every step, then (when
  nonstationary) the random walk of all arms, in that order: the stream of
  :meth:`tdlab.bandits.testbed.BanditBatch.step`.
* The generators are used only in the kernels' own loops, never handed to the
  per-run pieces: those take the uniforms and normals as numbers or in a
  buffer (only the once-a-step random walk takes one). A helper that receives a
  ``Generator`` (even one that draws from it only on a rare tie) made an
  epsilon-greedy step about twice as slow. Passing a ``Generator`` into a
  kernel costs about 25 microseconds a call (numba unboxes it), which is why
  Python hands a kernel whole chunks of steps.
* A compile or typing error in numba never reaches a user as a traceback:
  :func:`call` turns it into one :class:`~tdlab.errors.KernelError` sentence (a
  :class:`~tdlab.errors.TdlabError`, which the command line prints as one line)
  naming the kernel and the argument types it got.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit, types
from numba.extending import overload

from tdlab import rng as pcg
from tdlab.errors import call_kernel

# numba caches overload implementations too (its typing stubs do not list the option).
_CACHED: Any = {"cache": True}


def with_pcg_state(kernel: Any, *args: Any) -> Any:
    """``call(kernel, *args)`` with every Generator in ``args`` replaced by its PCG64 state array.

    The kernel draws from the copies (:func:`tdlab.rng.random` and ``normal``: the
    same numbers, without numba's call through the bit generator per draw);
    the advanced states go back into the Generators, which stay the whole RNG
    state of a checkpoint.
    """
    gens = [a for a in args if isinstance(a, np.random.Generator)]
    states = [pcg.rng_state(g) for g in gens]
    by_id = {id(g): st for g, st in zip(gens, states, strict=True)}
    try:
        return call(kernel, *(by_id.get(id(a), a) for a in args))
    finally:
        for g, st in zip(gens, states, strict=True):
            pcg.set_rng_state(g, st)


def call(kernel: Any, *args: Any) -> Any:
    """``kernel(*args)`` through :func:`tdlab.errors.call_kernel` (a compile error is one sentence)."""
    return call_kernel(kernel, *args, family="bandit")


# ---------------------------------------------------------------------- draws
def std_normal(rng: Any) -> float:
    """``rng.standard_normal()`` in compiled code, from a Generator or a PCG64 state array.

    Only :func:`walk` needs it: the per-step testbed passes a Generator, the
    chunk kernels a state. (Inlining it puts a numba IR check on edge.)
    """
    raise TypeError("std_normal is called from compiled code only")


@overload(std_normal, jit_options=_CACHED)
def _ov_std_normal(rng):  # type: ignore[no-untyped-def]
    if isinstance(rng, types.Array):
        return lambda rng: pcg.normal(rng)
    return lambda rng: rng.standard_normal()


# ---------------------------------------------------------------------- per-run pieces
# They take a table and a row index rather than a row view: a view per call costs a reference
# count increment and decrement, which were most of a step's time.


@njit(cache=True, inline="always")
def unique_argmax(x: np.ndarray, r: int) -> int:
    """Index of the largest entry of row ``r`` of ``x``, or -1 when several entries tie for it."""
    # One branch-free pass tracking the first (``>``) and the last (``>=``) maximum: a
    # data-dependent branch per arm costs more in mispredictions than the rest of a step.
    first = last = 0
    top = top_last = x[r, 0]
    for a in range(1, x.shape[1]):
        v = x[r, a]
        first = a if v > top else first
        top = v if v > top else top
        last = a if v >= top_last else last
        top_last = v if v >= top_last else top_last
    return first if first == last else -1


@njit(cache=True, inline="always")
def nth_max(x: np.ndarray, r: int, u: float) -> int:
    """The ``floor(u * m)``-th (from 0) of the ``m`` entries of row ``r`` tied for the maximum.

    With ``u`` uniform in [0, 1) this breaks the tie uniformly at random.
    """
    k = x.shape[1]
    top = x[r, 0]
    for a in range(1, k):
        top = max(top, x[r, a])
    m = 0
    for a in range(k):
        m += 1 if x[r, a] == top else 0
    j = int(u * m)
    for a in range(k):
        if x[r, a] == top:
            if j == 0:
                return a
            j -= 1
    return unique_argmax(x, r)  # unreachable for finite x; NaNs fall back to the first max


@njit(cache=True, inline="always")
def argmax_first(x: np.ndarray, r: int) -> int:
    """Index of the largest entry of row ``r`` of ``x``, ties to the lowest (``np.argmax``)."""
    best = x[r, 0]
    pick = 0
    for a in range(1, x.shape[1]):
        v = x[r, a]
        pick = a if v > best else pick
        best = v if v > best else best
    return pick


@njit(cache=True, inline="always")
def ucb_scores(
    Q: np.ndarray, N: np.ndarray, r: int, log_t: float, c: float, score: np.ndarray
) -> None:
    """S&B eq. 2.10 into the ``(1, k)`` row ``score``: ``Q(a) + c sqrt(ln t / N(a))``, untried +inf."""
    for a in range(Q.shape[1]):
        n = N[r, a]
        score[0, a] = np.inf if n == 0 else Q[r, a] + c * math.sqrt(log_t / n)


@njit(cache=True, inline="always")
def gaussian_posterior(
    q: float, n: float, noise_std: float, prior_mean: float, prior_std: float
) -> tuple[float, float]:
    """Mean and precision of an arm's Normal posterior after ``n`` rewards averaging ``q``."""
    prior_prec = 1.0 / prior_std**2
    noise_prec = 1.0 / noise_std**2
    prec = prior_prec + n * noise_prec
    return (prior_mean * prior_prec + n * q * noise_prec) / prec, prec


@njit(cache=True, inline="always")
def thompson_scores(
    Q: np.ndarray,
    N: np.ndarray,
    r: int,
    noise_std: float,
    prior_mean: float,
    prior_std: float,
    z: np.ndarray,
    score: np.ndarray,
) -> None:
    """Thompson (1933) with known noise: a draw from every arm's Normal posterior into ``score``.

    ``z`` holds ``k`` standard normals, one per arm; ``score`` is a ``(1, k)`` row.
    """
    for a in range(Q.shape[1]):
        mean, prec = gaussian_posterior(Q[r, a], N[r, a], noise_std, prior_mean, prior_std)
        score[0, a] = mean + z[a] / math.sqrt(prec)


@njit(cache=True, inline="always")
def softmax(H: np.ndarray, r: int, pi: np.ndarray, i: int) -> None:
    """S&B eq. 2.11, ``exp H / sum exp H`` of row ``r`` into row ``i`` of ``pi``; shifted by max H."""
    k = H.shape[1]
    top = H[r, 0]
    for a in range(1, k):
        top = max(top, H[r, a])
    total = 0.0
    for a in range(k):
        e = math.exp(H[r, a] - top)
        pi[i, a] = e
        total += e
    for a in range(k):
        pi[i, a] /= total


@njit(cache=True, inline="always")
def sample_arm(pi: np.ndarray, i: int, u: float) -> int:
    """The arm of uniform ``u`` under the probabilities in row ``i`` of ``pi`` (inverse CDF)."""
    k = pi.shape[1]
    total = 0.0
    for a in range(k):
        total += pi[i, a]
    u *= total
    acc = 0.0
    for a in range(k):
        acc += pi[i, a]
        if acc > u:
            return a
    return k - 1  # rounding: u landed on the last partial sum


@njit(cache=True, inline="always")
def update_value(Q: np.ndarray, N: np.ndarray, r: int, a: int, reward: float, alpha: float) -> None:
    """S&B eq. 2.3 (``alpha <= 0``: sample average, step ``1/N(a)``) or eq. 2.5 (constant)."""
    N[r, a] += 1
    q = Q[r, a]
    step = 1.0 / N[r, a] if alpha <= 0.0 else alpha
    Q[r, a] = q + step * (reward - q)


@njit(cache=True, inline="always")
def learn_preferences(
    H: np.ndarray,
    r: int,
    pi: np.ndarray,
    i: int,
    a: int,
    reward: float,
    alpha: float,
    baseline: bool,
    reward_mean: np.ndarray,
    count: int,
) -> None:
    """Run ``r``'s gradient step (eq. 2.12), policy in row ``i`` of ``pi``, then its baseline.

    ``H += alpha (R - Rbar) (1[b = A] - pi)``, where ``Rbar_t`` averages the
    ``count`` rewards before step ``t``, with ``Rbar_1 = R_1`` (S&B p. 37), so the
    first step leaves ``H`` unchanged.
    """
    if baseline:
        advantage = reward - (reward_mean[r] if count > 0 else reward)
    else:
        advantage = reward
    step = alpha * advantage
    for b in range(H.shape[1]):
        H[r, b] += step * ((1.0 if b == a else 0.0) - pi[i, b])
    reward_mean[r] += (reward - reward_mean[r]) / (count + 1)


@njit(cache=True, inline="always")
def refresh(q: np.ndarray, best: np.ndarray, optimal: np.ndarray) -> None:
    """Each run's best arm (ties to the lowest) and its value, from the true values ``q``."""
    for r in range(q.shape[0]):
        o = argmax_first(q, r)
        optimal[r] = o
        best[r] = q[r, o]


@njit(cache=True, inline="always")
def walk(q: np.ndarray, walk_std: float, rng: Any) -> None:
    """Exercise 2.5's random walk: every true value takes an ``N(0, walk_std^2)`` step."""
    for r in range(q.shape[0]):
        for a in range(q.shape[1]):
            q[r, a] += walk_std * std_normal(rng)


# ---------------------------------------------------------------------- per-step kernels
@njit(cache=True)
def testbed_step(
    q: np.ndarray,
    best: np.ndarray,
    optimal: np.ndarray,
    actions: np.ndarray,
    reward_std: float,
    nonstationary: bool,
    walk_std: float,
    rng: Any,
    reward: np.ndarray,
    regret: np.ndarray,
    hit: np.ndarray,
) -> None:
    """Pull ``actions[r]`` in every run of the testbed; writes reward, regret and hit (R,)."""
    for r in range(q.shape[0]):
        picked = q[r, actions[r]]
        reward[r] = picked + reward_std * rng.standard_normal()
        regret[r] = best[r] - picked
        hit[r] = 1.0 if regret[r] == 0.0 else 0.0
    if nonstationary:
        walk(q, walk_std, rng)
        refresh(q, best, optimal)


@njit(cache=True)
def select_epsilon_greedy(
    Q: np.ndarray, rows: np.ndarray, epsilon: float, rng: Any, out: np.ndarray
) -> None:
    """Epsilon-greedy arms of the runs ``rows`` into ``out``."""
    k = Q.shape[1]
    for i in range(rows.size):
        r = rows[i]
        if rng.random() < epsilon:  # S&B 2.2: a uniformly random arm
            out[i] = int(rng.random() * k)
        else:
            a = unique_argmax(Q, r)
            out[i] = a if a >= 0 else nth_max(Q, r, rng.random())


@njit(cache=True)
def select_ucb(
    Q: np.ndarray, N: np.ndarray, rows: np.ndarray, t: int, c: float, rng: Any, out: np.ndarray
) -> None:
    """UCB arms at step ``t`` (counted from 1) of the runs ``rows`` into ``out``."""
    score = np.empty((1, Q.shape[1]))
    log_t = math.log(max(t, 1))
    for i in range(rows.size):
        r = rows[i]
        ucb_scores(Q, N, r, log_t, c, score)
        a = unique_argmax(score, 0)
        out[i] = a if a >= 0 else nth_max(score, 0, rng.random())


@njit(cache=True)
def select_thompson_gaussian(
    Q: np.ndarray,
    N: np.ndarray,
    rows: np.ndarray,
    noise_std: float,
    prior_mean: float,
    prior_std: float,
    rng: Any,
    out: np.ndarray,
) -> None:
    """Gaussian Thompson arms of the runs ``rows`` into ``out``."""
    k = Q.shape[1]
    score, z = np.empty((1, k)), np.empty(k)
    for i in range(rows.size):
        r = rows[i]
        for b in range(k):
            z[b] = rng.standard_normal()
        thompson_scores(Q, N, r, noise_std, prior_mean, prior_std, z, score)
        a = unique_argmax(score, 0)
        out[i] = a if a >= 0 else nth_max(score, 0, rng.random())


@njit(cache=True)
def select_thompson_beta(
    S: np.ndarray,
    N: np.ndarray,
    rows: np.ndarray,
    prior_alpha: float,
    prior_beta: float,
    rng: Any,
    out: np.ndarray,
) -> None:
    """Beta-Bernoulli Thompson arms of the runs ``rows`` into ``out``."""
    score = np.empty((1, S.shape[1]))
    for i in range(rows.size):
        r = rows[i]
        for b in range(S.shape[1]):  # a draw from every arm's Beta posterior
            score[0, b] = rng.beta(S[r, b] + prior_alpha, N[r, b] - S[r, b] + prior_beta)
        a = unique_argmax(score, 0)
        out[i] = a if a >= 0 else nth_max(score, 0, rng.random())


@njit(cache=True)
def select_gradient(
    H: np.ndarray, rows: np.ndarray, rng: Any, pi: np.ndarray, out: np.ndarray
) -> None:
    """Soft-max arms of the runs ``rows`` into ``out``; their policies into ``pi`` (rows, k)."""
    for i in range(rows.size):
        softmax(H, rows[i], pi, i)
        out[i] = sample_arm(pi, i, rng.random())


@njit(cache=True)
def softmax_rows(H: np.ndarray, rows: np.ndarray, pi: np.ndarray) -> None:
    """The soft-max policies of the runs ``rows`` into ``pi`` (rows, k)."""
    for i in range(rows.size):
        softmax(H, rows[i], pi, i)


@njit(cache=True)
def posterior_means(
    Q: np.ndarray,
    N: np.ndarray,
    rows: np.ndarray,
    noise_std: float,
    prior_mean: float,
    prior_std: float,
    out: np.ndarray,
) -> None:
    """The Normal posterior mean of every arm of the runs ``rows`` into ``out`` (rows, k)."""
    for i in range(rows.size):
        r = rows[i]
        for a in range(Q.shape[1]):
            out[i, a] = gaussian_posterior(Q[r, a], N[r, a], noise_std, prior_mean, prior_std)[0]


@njit(cache=True)
def update_values(
    Q: np.ndarray, N: np.ndarray, actions: np.ndarray, rewards: np.ndarray, alpha: float
) -> None:
    """One estimate update in every run (``alpha <= 0``: sample averages)."""
    for r in range(Q.shape[0]):
        update_value(Q, N, r, actions[r], rewards[r], alpha)


@njit(cache=True)
def update_gradient(
    H: np.ndarray,
    pi: np.ndarray,
    actions: np.ndarray,
    rewards: np.ndarray,
    alpha: float,
    baseline: bool,
    reward_mean: np.ndarray,
    count: int,
) -> None:
    """One preference update in every run; ``count`` rewards per run were seen before."""
    for r in range(H.shape[0]):
        learn_preferences(H, r, pi, r, actions[r], rewards[r], alpha, baseline, reward_mean, count)


# ---------------------------------------------------------------------- fused chunk kernels
# Each advances all R runs of the testbed (q, best, optimal) by the steps t0+1 .. t0+T, where
# T = out_reward.size, and writes the per-step averages over runs into the three outputs.


@njit(cache=True, inline="always")
def _pull(
    q: np.ndarray, best: np.ndarray, r: int, a: int, reward_std: float, z: float
) -> tuple[float, float]:
    """Run ``r`` pulls arm ``a``: its reward with standard normal noise ``z``, and its regret."""
    picked = q[r, a]
    return picked + reward_std * z, best[r] - picked


@njit(cache=True, inline="always")
def _end_step(
    q: np.ndarray,
    best: np.ndarray,
    optimal: np.ndarray,
    nonstationary: bool,
    walk_std: float,
    env_rng: Any,
) -> None:
    if nonstationary:
        walk(q, walk_std, env_rng)
        refresh(q, best, optimal)


@njit(cache=True)
def run_epsilon_greedy(
    Q: np.ndarray,
    N: np.ndarray,
    alpha: float,
    epsilon: np.ndarray,
    st: np.ndarray,
    q: np.ndarray,
    best: np.ndarray,
    optimal: np.ndarray,
    reward_std: float,
    nonstationary: bool,
    walk_std: float,
    env_rng: Any,
    out_reward: np.ndarray,
    out_optimal: np.ndarray,
    out_regret: np.ndarray,
) -> None:
    """Epsilon-greedy on the testbed; ``epsilon[i]`` is the value at the chunk's step ``i``."""
    R, k = Q.shape
    for i in range(out_reward.size):
        sum_reward = sum_hit = sum_regret = 0.0
        for r in range(R):
            if pcg.random(st) < epsilon[i]:
                a = int(pcg.random(st) * k)
            else:
                a = unique_argmax(Q, r)
                a = a if a >= 0 else nth_max(Q, r, pcg.random(st))
            reward, regret = _pull(q, best, r, a, reward_std, pcg.normal(env_rng))
            update_value(Q, N, r, a, reward, alpha)
            sum_reward += reward
            sum_regret += regret
            sum_hit += 1.0 if regret == 0.0 else 0.0
        out_reward[i], out_optimal[i], out_regret[i] = sum_reward / R, sum_hit / R, sum_regret / R
        _end_step(q, best, optimal, nonstationary, walk_std, env_rng)


@njit(cache=True)
def run_ucb(
    Q: np.ndarray,
    N: np.ndarray,
    alpha: float,
    c: float,
    t0: int,
    st: np.ndarray,
    q: np.ndarray,
    best: np.ndarray,
    optimal: np.ndarray,
    reward_std: float,
    nonstationary: bool,
    walk_std: float,
    env_rng: Any,
    out_reward: np.ndarray,
    out_optimal: np.ndarray,
    out_regret: np.ndarray,
) -> None:
    """UCB on the testbed, from step ``t0 + 1``."""
    R = Q.shape[0]
    score = np.empty((1, Q.shape[1]))
    for i in range(out_reward.size):
        log_t = math.log(t0 + i + 1)
        sum_reward = sum_hit = sum_regret = 0.0
        for r in range(R):
            ucb_scores(Q, N, r, log_t, c, score)
            a = unique_argmax(score, 0)
            a = a if a >= 0 else nth_max(score, 0, pcg.random(st))
            reward, regret = _pull(q, best, r, a, reward_std, pcg.normal(env_rng))
            update_value(Q, N, r, a, reward, alpha)
            sum_reward += reward
            sum_regret += regret
            sum_hit += 1.0 if regret == 0.0 else 0.0
        out_reward[i], out_optimal[i], out_regret[i] = sum_reward / R, sum_hit / R, sum_regret / R
        _end_step(q, best, optimal, nonstationary, walk_std, env_rng)


@njit(cache=True)
def run_thompson_gaussian(
    Q: np.ndarray,
    N: np.ndarray,
    noise_std: float,
    prior_mean: float,
    prior_std: float,
    rng: Any,
    q: np.ndarray,
    best: np.ndarray,
    optimal: np.ndarray,
    reward_std: float,
    nonstationary: bool,
    walk_std: float,
    env_rng: Any,
    out_reward: np.ndarray,
    out_optimal: np.ndarray,
    out_regret: np.ndarray,
) -> None:
    """Gaussian Thompson sampling on the testbed (sample averages are its statistics)."""
    R, k = Q.shape
    score, z = np.empty((1, k)), np.empty(k)
    for i in range(out_reward.size):
        sum_reward = sum_hit = sum_regret = 0.0
        for r in range(R):
            for b in range(k):
                z[b] = pcg.normal(rng)
            thompson_scores(Q, N, r, noise_std, prior_mean, prior_std, z, score)
            a = unique_argmax(score, 0)
            a = a if a >= 0 else nth_max(score, 0, pcg.random(rng))
            reward, regret = _pull(q, best, r, a, reward_std, pcg.normal(env_rng))
            update_value(Q, N, r, a, reward, 0.0)
            sum_reward += reward
            sum_regret += regret
            sum_hit += 1.0 if regret == 0.0 else 0.0
        out_reward[i], out_optimal[i], out_regret[i] = sum_reward / R, sum_hit / R, sum_regret / R
        _end_step(q, best, optimal, nonstationary, walk_std, env_rng)


@njit(cache=True)
def run_gradient(
    H: np.ndarray,
    alpha: float,
    baseline: bool,
    reward_mean: np.ndarray,
    count: int,
    st: np.ndarray,
    q: np.ndarray,
    best: np.ndarray,
    optimal: np.ndarray,
    reward_std: float,
    nonstationary: bool,
    walk_std: float,
    env_rng: Any,
    out_reward: np.ndarray,
    out_optimal: np.ndarray,
    out_regret: np.ndarray,
) -> None:
    """The gradient bandit on the testbed; ``count`` rewards per run were seen before the chunk."""
    R = H.shape[0]
    pi = np.empty((1, H.shape[1]))
    for i in range(out_reward.size):
        n = count + i
        sum_reward = sum_hit = sum_regret = 0.0
        for r in range(R):
            softmax(H, r, pi, 0)
            a = sample_arm(pi, 0, pcg.random(st))
            reward, regret = _pull(q, best, r, a, reward_std, pcg.normal(env_rng))
            learn_preferences(H, r, pi, 0, a, reward, alpha, baseline, reward_mean, n)
            sum_reward += reward
            sum_regret += regret
            sum_hit += 1.0 if regret == 0.0 else 0.0
        out_reward[i], out_optimal[i], out_regret[i] = sum_reward / R, sum_hit / R, sum_regret / R
        _end_step(q, best, optimal, nonstationary, walk_std, env_rng)
