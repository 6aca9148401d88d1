"""Checks the compiled-engine tests share (imported by the tests/test_kernels_*.py files)."""

from __future__ import annotations

import numpy as np


def assert_same_agents(a, b) -> None:
    """Two tabular agents took the same steps: same tables, episodes, counters and RNG state."""
    ta, tb = a.algo.tables(), b.algo.tables()
    assert ta.keys() == tb.keys()
    for key in ta:
        assert np.array_equal(ta[key], tb[key]), key
    assert np.array_equal(a.log.array()[:, :5], b.log.array()[:, :5])
    assert a.steps == b.steps and np.array_equal(a.episodes, b.episodes)
    assert a.rng.bit_generator.state == b.rng.bit_generator.state


def epsilon_greedy_draws(q: np.ndarray, eps: float, rng: np.random.Generator) -> int:
    """The kernels' epsilon-greedy decision on the action values ``q``, written out in Python.

    Two raw 64-bit draws of ``rng``: ``u`` (the top 53 bits as a double) is
    compared with ``eps``; ``v`` picks the random action, ``floor(v A / 2**64)``,
    or the ``floor(v k / 2**64)``-th of the ``k`` tied greedy actions.
    """
    d = rng.bit_generator.random_raw(2)
    u = float(int(d[0]) >> 11) * 2.0**-53
    v = int(d[1])
    if u < eps:
        return (v * q.size) >> 64
    ties = np.flatnonzero(q == q.max())
    return int(ties[(v * ties.size) >> 64])
