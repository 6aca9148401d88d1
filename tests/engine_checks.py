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
