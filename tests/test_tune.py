"""``tdlab tune``: the study, pruning, best.toml that ``tdlab train --config`` takes, spaces, errors.

Oracles: ``tdlab train --config best.toml`` itself (it must accept the file
and train with the best trial's values), a space with one clearly bad value
(only its trials may be pruned), and Optuna's stored study (a second run
continues it instead of starting over).
"""

from __future__ import annotations

import csv
import importlib.util
import json
import shutil
import sys
from pathlib import Path

import pytest

from tdlab.cli import main
from tdlab.distributed.tune import default_space, read_space, tune
from tdlab.errors import ConfigError

needs_optuna = pytest.mark.skipif(
    importlib.util.find_spec("optuna") is None, reason="needs optuna (the tune extra)"
)


def cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, dict | None, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, (json.loads(out) if "--json" in argv and out.strip() else None), err


def read_rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


@needs_optuna
def test_tune_writes_a_best_toml_that_train_accepts(tmp_path, capsys):
    out = tmp_path / "tune"
    code, s, err = cli(
        capsys, "tune", "q-learning", "tdlab/Chain-v0", "--trials", "4", "--episodes", "20",
        "--evals", "2", "--eval-episodes", "3", "--out", str(out), "--json",
    )  # fmt: skip
    assert code == 0, err
    assert s["engine"] == "optuna" and s["trials"] == 4 and s["complete"] + s["pruned"] == 4
    assert set(s["space"]) == {"alpha", "epsilon"}
    rows = read_rows(out / "trials.csv")
    assert list(rows[0]) == ["number", "state", "value", "alpha", "epsilon", "evals", "seconds"]
    assert len(rows) == 4
    best = s["best"]
    assert best["value"] == max(float(r["value"]) for r in rows if r["state"] == "complete")
    assert 0.01 <= best["params"]["alpha"] <= 1.0

    code, run, err = cli(
        capsys, "train", "--config", str(out / "best.toml"), "--run-dir", str(tmp_path / "run"),
        "--json",
    )  # fmt: skip
    assert code == 0, err
    assert run["hyperparameters"]["alpha"] == best["params"]["alpha"]
    assert run["hyperparameters"]["epsilon"] == best["params"]["epsilon"]
    assert run["episodes_per_run"] == 20 and run["env"] == "tdlab/Chain-v0"


@needs_optuna
def test_trials_below_the_median_are_pruned(tmp_path):
    # alpha = 0.01 cannot learn the cliff in 60 episodes; alpha = 0.9 can (return -13).
    space = tmp_path / "space.toml"
    space.write_text("[space]\nalpha = {choices = [0.9, 0.01]}\n")
    s = tune(
        "q-learning",
        "tdlab/CliffWalking-v0",
        trials=8,
        episodes=60,
        evals=3,
        eval_episodes=2,
        space=space,
        overrides=["env.max_episode_steps=200", "epsilon=0.1"],
        out_dir=tmp_path / "tune",
    )
    rows = read_rows(tmp_path / "tune" / "trials.csv")
    pruned = [r for r in rows if r["state"] == "pruned"]
    assert s["pruned"] == len(pruned) >= 1
    assert all(r["alpha"] == "0.01" and int(r["evals"]) < 3 for r in pruned)
    assert s["best"]["params"] == {"alpha": 0.9} and s["best"]["value"] == -13.0


@needs_optuna
def test_running_again_continues_the_study(tmp_path):
    kw = dict(trials=2, episodes=10, evals=1, eval_episodes=2, out_dir=tmp_path / "t")
    first = tune("sarsa", "tdlab/Chain-v0", **kw)
    assert first["trials"] == 2
    second = tune("sarsa", "tdlab/Chain-v0", **{**kw, "trials": 3})
    assert second["trials"] == 3  # one more trial, not three
    assert [r["number"] for r in read_rows(tmp_path / "t" / "trials.csv")] == ["0", "1", "2"]
    with pytest.raises(ConfigError, match="holds a study of another"):
        tune("q-learning", "tdlab/Chain-v0", **kw)


def test_default_spaces_follow_the_algorithm():
    assert set(default_space("q-learning")) == {"alpha", "epsilon"}
    assert "n" in default_space("n-step-sarsa")
    assert "lam" in default_space("sarsa-lambda")
    assert "planning_steps" in default_space("dyna-q")
    pytest.importorskip("torch")
    dqn = default_space("dqn")
    assert dqn["learning_rate"].log and dqn["learning_rate"].low == 1e-5
    assert {"gradient_steps", "train_freq", "net_arch"} <= set(dqn)
    assert dqn["net_arch"].choices == ([64, 64], [128, 128], [256, 256])


@needs_optuna
@pytest.mark.parametrize(
    "argv, message",
    [
        (["td0", "tdlab/RandomWalk-v0"], "learns the values of a fixed policy"),
        (["ucb", "tdlab/Bandit-v0", "--steps", "100"], "is a bandit algorithm"),
        (["q-learning", "tdlab/Chain-v0", "--trials", "0"], "--trials must be a positive integer"),
        (["q-learning"], "tune needs ENV_ID"),
    ],
)
def test_bad_tune_input_fails_in_one_sentence(tmp_path, capsys, argv, message):
    code, _, err = cli(capsys, "tune", *argv, "--out", str(tmp_path / "t"))
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], err


@needs_optuna
@pytest.mark.parametrize(
    "space, message",
    [
        (
            "alph = {low = 0.1, high = 0.5}",
            "search space alph = 0.1: q-learning has no hyperparameter",
        ),
        ("alpha = {low = 0.1, high = 2}", "search space alpha = 2: alpha must lie in (0, 1]"),
        ("alpha = {low = 0.1}", "space.alpha has no 'high'"),
        ("alpha = {low = 0.1, high = 0.5, step = 2}", "unknown field 'step'"),
        ("alpha = 0.5", "must be a table"),
    ],
)
def test_bad_space_files_name_the_key(tmp_path, capsys, space, message):
    path = tmp_path / "space.toml"
    path.write_text("[space]\n" + space + "\n")
    code, _, err = cli(
        capsys, "tune", "q-learning", "tdlab/Chain-v0", "--space", str(path), "--out",
        str(tmp_path / "t"),
    )  # fmt: skip
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1, err


def test_a_random_sweep_file_serves_as_a_space():
    text = {"sweep": {"method": "random", "space": {"epsilon": {"choices": [0.1, 0.2]}}}}
    assert read_space(text)["epsilon"].choices == (0.1, 0.2)


def test_without_optuna_tune_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "optuna", None)
    code, _, err = cli(capsys, "tune", "q-learning", "tdlab/Chain-v0", "--out", str(tmp_path))
    assert code == 2
    assert "pip install 'tdlab[tune]'" in err and len(err.strip().splitlines()) == 1


@needs_optuna
@pytest.mark.slow
def test_tune_on_ray_tune(tmp_path, capsys):
    pytest.importorskip("ray.tune")
    import tempfile

    import ray

    tmp = tempfile.mkdtemp(prefix="r", dir="/tmp")
    ray.init(num_cpus=2, include_dashboard=False, _temp_dir=tmp, log_to_driver=False,
             object_store_memory=80 * 1024**2)  # fmt: skip
    try:
        code, s, err = cli(
            capsys, "tune", "q-learning", "tdlab/Chain-v0", "--trials", "3", "--episodes", "20",
            "--evals", "2", "--eval-episodes", "2", "--out", str(tmp_path / "t"),
            "--ray-address", "auto", "--json",
        )  # fmt: skip
    finally:
        ray.shutdown()
        shutil.rmtree(tmp, ignore_errors=True)
    assert code == 0, err
    assert s["engine"] == "ray-tune" and s["trials"] == 3 and s["best"] is not None
    assert len(read_rows(tmp_path / "t" / "trials.csv")) == 3
    code, run, err = cli(
        capsys, "train", "--config", str(tmp_path / "t" / "best.toml"), "--run-dir",
        str(tmp_path / "run"), "--json",
    )  # fmt: skip
    assert code == 0, err
    assert run["hyperparameters"]["alpha"] == pytest.approx(s["best"]["params"]["alpha"])
