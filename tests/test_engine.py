"""The compiled tabular engine: chunk boundaries, pauses, per-chunk callbacks and the epsilon-greedy draws."""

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


def test_exponential_schedules_agree_bit_for_bit_between_the_loops():
    # NumPy's vectorized power and libm's differ by an ulp at some counts (0.99**3);
    # both loops take their schedule values from the kernels' formula.
    from tdlab.envs.base import FiniteEnv
    from tdlab.mdp import FiniteMDP

    rng = np.random.default_rng(0)
    P = rng.random((2, 6, 6)) + 0.1
    P[:, 0, :] = 0.0
    P[:, 0, 0] = 1.0  # state 0 is terminal
    P /= P.sum(axis=2, keepdims=True)
    start = np.r_[0.0, np.full(5, 0.2)]
    env = FiniteEnv(FiniteMDP(P, rng.normal(size=(2, 6, 6)), 0.9, terminal=[0], start=start))
    kw = dict(alpha="exp:0.5:0.99:0.05", epsilon="exp:0.5:0.98:0.05", schedule_unit="step")
    a = tdlab.make_agent("q-learning", env, runs=3, seed=2, **kw)
    b = tdlab.make_agent("q-learning", env, runs=3, seed=2, **kw)
    a.learn(total_steps=400)
    b._learn_python(400, None, None)
    b._sync_rng()
    assert np.array_equal(a.algo.Q, b.algo.Q)
    assert a.rng.bit_generator.state == b.rng.bit_generator.state


def test_a_kernel_that_cannot_compile_is_one_sentence():
    import pytest

    from tdlab.errors import KernelError, TdlabError, call_kernel
    from tdlab.tabular import kernels

    with pytest.raises(KernelError, match="tabular kernel schedule_values cannot run") as e:
        call_kernel(kernels.schedule_values, "p", 0, np.zeros(2), np.zeros(2), family="tabular")
    assert "\n" not in str(e.value) and "str" in str(e.value)
    assert isinstance(e.value, TdlabError)


def test_epsilon_greedy_draws_two_numbers_and_picks_uniformly_among_ties():
    # The compiled decision equals its Python transcription draw for draw, and
    # its frequencies are those of epsilon-greedy with ties shared.
    from engine_checks import epsilon_greedy_draws

    from tdlab.tabular import kernels

    rows = np.array([[0.0, 0.0, 0.0, 0.0], [1.0, 3.0, 3.0, -1.0], [2.0, 0.5, 2.0, 2.0]])
    Q = rows[None].copy()  # (1, 3, 4)
    eps = 0.3
    states = np.random.default_rng(3).integers(0, 3, size=60_000)
    runs = np.zeros(1, dtype=np.int64)
    gen_a, gen_b = np.random.default_rng(11), np.random.default_rng(11)
    st = kernels.rng_state(gen_a)
    out, picks = np.zeros(1, dtype=np.int64), np.zeros((3, 4))
    for k, x in enumerate(states):
        kernels.select_epsilon_greedy(
            Q, Q, False, runs, states[k : k + 1], np.full(1, eps), st, out
        )
        if k < 2_000:
            assert out[0] == epsilon_greedy_draws(rows[x], eps, gen_b)
        picks[x, out[0]] += 1
    kernels.set_rng_state(gen_a, st)
    for _ in range(2_000, states.size):
        gen_b.bit_generator.random_raw(2)
    assert gen_a.bit_generator.state == gen_b.bit_generator.state  # exactly two draws each
    for x, row in enumerate(rows):
        best = row == row.max()
        want = eps / 4 + (1 - eps) * best / best.sum()
        n = picks[x].sum()
        # 5 standard errors of a binomial proportion
        assert np.all(np.abs(picks[x] / n - want) < 5 * np.sqrt(want * (1 - want) / n) + 1e-12)
