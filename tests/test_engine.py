"""The compiled tabular engine's chunk boundaries: pauses and per-chunk callbacks."""

from __future__ import annotations

import numpy as np

import tdlab


def _agent(runs: int = 3):
    return tdlab.make_agent("q-learning", "FrozenLake-v1", runs=runs, seed=5, epsilon=0.3)


def test_until_step_pauses_exactly_and_resuming_equals_one_call():
    a, b = _agent(), _agent()
    a.learn(episodes=40, until_step=123)
    assert a.steps == 123 and int(a.episodes.min()) < 40
    a.learn(episodes=40, until_step=301)
    assert a.steps == 301
    a.learn(episodes=40)
    b.learn(episodes=40)
    assert a.steps == b.steps
    assert np.array_equal(a.algo.Q, b.algo.Q)
    assert np.array_equal(a.log.array()[:, :5], b.log.array()[:, :5])
    assert a.rng.bit_generator.state == b.rng.bit_generator.state


def test_until_count_pauses_after_the_step_that_reached_it():
    a = _agent()
    a.learn(total_steps=10_000, until_count=50)
    # One step can finish several runs' episodes, so the count may pass 50 by less than R.
    assert 50 <= a.log.count < 50 + a.runs
    b = _agent()
    b.learn(total_steps=a.steps)
    assert b.log.count == a.log.count and np.array_equal(a.algo.Q, b.algo.Q)


def test_a_per_chunk_callback_sees_every_episode_once():
    seen: list[np.ndarray] = []
    a = _agent(runs=4)
    a.learn(
        episodes=300, callback=lambda ag, rows: seen.append(rows.copy()), callback_per_chunk=True
    )
    rows = np.concatenate([r for r in seen if r.size])
    assert np.array_equal(rows[:, :5], a.log.array()[:, :5])
    assert len(seen) < 300  # chunks of many episodes, not one call per episode


def test_the_gymnasium_loop_pauses_after_the_episode_that_passes_until_step():
    a = tdlab.make_agent("q-learning", "FrozenLake-v1", runs=1, seed=5, batched=False)
    a.learn(episodes=50, until_step=40)
    assert a.steps >= 40 and a.ep_length[0] == 0  # at an episode's end
    assert a.steps - 40 < int(a.log.array()[-1, 4])  # the episode that crossed 40 steps
