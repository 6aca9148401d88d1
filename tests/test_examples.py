"""Every chapter example runs (in seconds) and shows what its docstring promises."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def load(name: str):
    sys.path.insert(0, str(EXAMPLES))
    try:
        spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod
    finally:
        sys.path.remove(str(EXAMPLES))


def test_chain_q_learning_prefers_right():
    out = load("chain_q_learning").main([])
    for policy in out.values():
        assert policy[1:-1] == [1, 1, 1, 1]  # Right in every non-terminal cell


def test_epsilon_decay(tmp_path):
    out = load("epsilon_decay").main(["--out", str(tmp_path)])
    assert (tmp_path / "epsilon_decay.png").stat().st_size > 1000
    assert out["after_100"] == pytest.approx(0.995**100)
    assert 900 < out["floor_episode"] < 1000  # 0.995**n = 0.01 at n = 919


def test_maze_sarsa_learns_the_shortest_path(tmp_path):
    out = load("maze_sarsa").main(["--out", str(tmp_path)])
    assert (tmp_path / "maze_sarsa_learning_curve.png").exists()
    assert out["last"] < out["first"] / 3


def test_wind_exercise_changes_the_values():
    out = load("wind_exercise").main([])
    assert out["gust=0.1"]["optimal"] != out["gust=0.0"]["optimal"]
    for r in out.values():
        assert r["learned"] > r["optimal"] - 0.1


@pytest.mark.slow
def test_ucb_ten_arms(tmp_path):
    late = load("ucb_ten_arms").main(["--out", str(tmp_path)])
    assert late["UCB c=2"] > late["epsilon-greedy 0.1"] > late["greedy"]


def test_td_lambda_vs_td0(tmp_path):
    final = load("td_lambda_vs_td0").main(["--out", str(tmp_path)])
    # Measured: TD(0) 0.25, TD(0.8) 0.11 after 50 episodes of 100 runs; the traces
    # carry each reward back along the whole episode, so they must be clearly ahead.
    td0 = final["TD(0), alpha 0.1"]
    assert final["TD(lambda=0.8), alpha 0.1"] < 0.7 * td0
    assert final["true online TD(0.8), alpha 0.1"] < 0.7 * td0
    assert td0 < 0.4
