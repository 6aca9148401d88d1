"""The presets of issue 17 reach their targets (slow: run with ``--slow``).

Each test trains one preset (``tdlab presets NAME`` shows it) on fixed seeds
with the preset's own evaluation (greedy episodes every ``eval_freq`` steps) and
holds the first evaluation whose mean reaches the preset's ``target_return``
within a step bound well above what was measured. The measured steps are in
each test's docstring; RL-Zoo's published scores (``benchmark.md``) are in the
presets' ``reference``. The longer budgets (LunarLander) are in
``benchmarks/zoo_table.py`` instead.
"""

from __future__ import annotations

import csv

import pytest

import tdlab
from tdlab.presets import get_preset


def steps_to_target(name: str, seed: int, tmp_path, steps: int | None = None) -> int | None:
    """Train the preset ``name`` on ``seed`` for ``steps`` (default: its budget); the step
    of its first eval mean >= its target, or None if no evaluation reached it."""
    p = get_preset(name)
    assert p.target_return is not None
    s = tdlab.train(
        preset=name, seed=seed, steps=steps, run_dir=tmp_path / f"{p.algo}-{seed}", plots=False
    )
    return s["steps_to_target"]


@pytest.mark.slow
def test_ppo_acrobot_reaches_minus_100(tmp_path):
    """RL-Zoo's settings: seed 0 measured -86.6 at 16,384 steps (3-4 s of training)."""
    assert steps_to_target("ppo/Acrobot-v1", 0, tmp_path, steps=65_536) is not None


@pytest.mark.slow
def test_a2c_acrobot_reaches_minus_100(tmp_path):
    """RL-Zoo's settings: seeds 0 and 1 measured -92.1 and -89.5 at 24,000 steps (3.4 s each)."""
    for seed in (0, 1):
        assert steps_to_target("a2c/Acrobot-v1", seed, tmp_path, steps=96_000) is not None, seed


@pytest.mark.slow
def test_ppo_mountaincar_reaches_minus_130(tmp_path):
    """RL-Zoo's settings: seed 0 measured -119 at 16,000 steps. The preset's -110 took
    272,000-336,000 steps (47-63 s of training) on seeds 0-2, too long for CI, so the test
    holds the issue's other MountainCar target, -130."""
    s = tdlab.train(
        preset="ppo/MountainCar-v0",
        seed=0,
        steps=64_000,
        target_return=-130,
        run_dir=tmp_path / "run",
        plots=False,
    )
    assert s["steps_to_target"] is not None


@pytest.mark.slow
def test_a2c_mountaincar_reaches_minus_110(tmp_path):
    """RL-Zoo's settings: seed 0 measured -104.8 at 48,000 steps (4-6 s of training; seeds 1
    and 2 need 864,000 and 608,000 steps, too long for CI)."""
    assert steps_to_target("a2c/MountainCar-v0", 0, tmp_path, steps=160_000) is not None


@pytest.mark.slow
def test_sac_gsde_mountaincar_continuous_finds_the_flag(tmp_path):
    """RL-Zoo's settings (gSDE): the first training episode that reaches the flag (return
    > 0: reaching it pays 100, fuel costs at most 0.1 a step over 999 steps) came at 1,864
    env steps on seed 0 (3,994 and 6,595 on seeds 1 and 2); the same settings with SAC's white Gaussian noise
    (use_sde = false) reached no flag in 5,000 steps. The preset's target, a greedy mean of
    90, took 20,000, 15,000 and 20,000 steps on seeds 0-2 (benchmarks/zoo_table.py;
    370-560 s of training on a loaded 2-core machine), too long for CI, so the test holds
    the exploration that gSDE brings."""
    s = tdlab.train(
        preset="sac/MountainCarContinuous-v0",
        seed=0,
        steps=3_000,
        eval_freq=3_000,
        eval_episodes=1,
        run_dir=tmp_path / "run",
        plots=False,
    )
    assert s["steps"] == 3_000
    returns = [float(r["return"]) for r in csv.DictReader(open(tmp_path / "run" / "metrics.csv"))]
    assert max(returns) > 0, returns
