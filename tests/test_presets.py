"""Tuned presets (tdlab.presets) as the defaults of ``tdlab train``, ``--preset``, ``--zoo``
and ``tdlab presets``."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import gymnasium as gym
import pytest
import tomllib

import tdlab
from tdlab import presets
from tdlab.agents import make_config
from tdlab.cli import main
from tdlab.errors import ConfigError, UnknownNameError
from tdlab.run.harness import resolve_config

ROOT = Path(__file__).resolve().parents[1]
ZOO = ROOT / "tests" / "data" / "zoo"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def train_json(capsys, tmp_path, *argv):
    code, out, err = run(capsys, "train", *argv, "--run-dir", str(tmp_path / "run"), "--json")
    assert code == 0, err
    config = tomllib.loads((tmp_path / "run" / "config.toml").read_text())
    return json.loads(out), config, err


# ---------------------------------------------------------------------- the registry
@pytest.mark.parametrize("name", sorted(presets.all_presets()))
def test_every_preset_builds_its_algorithm_config_and_env(name):
    p = presets.get_preset(name)
    cfg = resolve_config({}, None, [], preset=name)
    assert (cfg.algo, cfg.env, cfg.preset) == (p.algo, p.env, name)
    make_config(p.algo, **cfg.hyperparameters)  # every key is a field, every value valid
    assert p.env in gym.registry
    assert p.steps is not None and p.steps > 0
    assert p.about and p.checked
    if p.reference is not None:
        assert {"source", "score", "steps"} <= set(p.reference)


def test_a_preset_sets_only_run_config_keys():
    """tdlab.presets (base layer) keeps its own list of the keys; it must stay within RUN_KEYS."""
    from tdlab.run.config import RUN_KEYS

    assert set(presets.RUN_CONFIG_KEYS) <= set(RUN_KEYS) - {"algo", "env", "preset"}


def test_every_test_a_preset_cites_exists():
    """``checked`` names the tests that hold a preset's claim: they must exist."""
    for p in presets.all_presets().values():
        for path, test in re.findall(r"(tests/\w+\.py)::(\w+)", p.checked):
            text = (ROOT / path).read_text()
            assert f"def {test}(" in text, f"{p.name} cites {path}::{test}, which does not exist"


def test_names_and_refusals():
    assert presets.get_preset("CartPole-v1", algo="dqn").name == "dqn/CartPole-v1"
    with pytest.raises(UnknownNameError, match=r"unknown preset 'dqn/Nope-v0'; dqn's presets are"):
        presets.get_preset("dqn/Nope-v0", algo="dqn")
    with pytest.raises(ConfigError, match="preset sac/Pendulum-v1 is for sac, not dqn"):
        presets.get_preset("sac/Pendulum-v1", algo="dqn")


def test_the_applications_recipes_are_their_presets():
    from tdlab.apps.scoring import RECIPES

    for env_id, recipe in RECIPES.items():
        p = presets.get_preset(f"{recipe.algo}/{env_id}")
        assert (recipe.steps, dict(recipe.settings)) == (p.steps, p.hyperparameters)
        assert dict(recipe.env_kwargs) == p.env_kwargs


def test_examples_name_the_presets_they_were():
    for name in ("dqn_cartpole", "ppo_cartpole", "sac_pendulum", "td3_pendulum", "a3c_cartpole"):
        cfg = resolve_config({}, ROOT / "examples" / f"{name}.toml", [])
        p = presets.get_preset(cfg.preset)
        assert cfg.hyperparameters == p.hyperparameters and cfg.steps == p.steps


# ---------------------------------------------------------------------- layering
def test_precedence_preset_then_file_then_flags_then_set(tmp_path):
    file = tmp_path / "c.toml"
    file.write_text(
        'algo = "dqn"\nenv = "CartPole-v1"\npreset = "dqn/CartPole-v1"\nepisodes = 7\n'
        "[hyperparameters]\nbatch_size = 32\ngamma = 0.9\n"
    )
    cfg = resolve_config({"eval_episodes": 3}, file, ["gamma=0.5"])
    assert cfg.preset == "dqn/CartPole-v1"
    assert cfg.episodes == 7 and cfg.steps is None  # the file's target replaces the preset's
    assert cfg.eval_episodes == 3 and cfg.target_return == 475.0  # a flag; the preset's
    hp = cfg.hyperparameters
    assert (hp["batch_size"], hp["gamma"], hp["n_step"]) == (32, 0.5, 3)


def test_a_file_without_a_preset_key_stays_complete(tmp_path):
    file = tmp_path / "c.toml"
    file.write_text('algo = "dqn"\nenv = "CartPole-v1"\nsteps = 100\n')
    cfg = resolve_config({}, file, [], preset="auto")  # what the CLI passes by default
    assert cfg.preset is None and cfg.hyperparameters == {} and cfg.target_return is None


def test_the_python_api_applies_a_preset_only_when_asked():
    assert resolve_config({"algo": "dqn", "env": "CartPole-v1"}, None, []).preset is None
    cfg = resolve_config({"algo": "dqn", "env": "CartPole-v1"}, None, [], preset="auto")
    assert cfg.preset == "dqn/CartPole-v1"


# ---------------------------------------------------------------------- the command line
def test_train_uses_the_preset_and_says_so_in_one_line(capsys, tmp_path):
    s, config, err = train_json(capsys, tmp_path, "dqn", "CartPole-v1", "--steps", "300")
    p = presets.get_preset("dqn/CartPole-v1")
    lines = [line for line in err.splitlines() if "preset dqn/CartPole-v1" in line]
    assert len(lines) == 1 and "--preset none" in lines[0]
    assert config["preset"] == "dqn/CartPole-v1"
    assert s["steps"] == 300 and config["target_return"] == 475
    assert {k: s["hyperparameters"][k] for k in p.hyperparameters} == p.hyperparameters


def test_preset_none_gives_the_library_defaults(capsys, tmp_path):
    from tdlab.deep.dqn import DQNConfig

    s, config, err = train_json(
        capsys, tmp_path, "dqn", "CartPole-v1", "--steps", "300", "--preset", "none"
    )
    assert "preset" not in config and "note: preset" not in err
    defaults = {k: v for k, v in dataclasses.asdict(DQNConfig()).items() if v is not None}
    assert s["hyperparameters"] == defaults


def test_set_overrides_one_preset_value(capsys, tmp_path):
    s, config, _ = train_json(
        capsys, tmp_path, "dqn", "CartPole-v1", "--steps", "300", "--set", "n_step=1"
    )
    assert s["hyperparameters"]["n_step"] == 1 and s["hyperparameters"]["train_freq"] == 256


def test_a_named_preset_can_stand_for_algo_and_env(capsys, tmp_path):
    _, config, _ = train_json(capsys, tmp_path, "--preset", "sac/Pendulum-v1", "--steps", "150")
    assert (config["algo"], config["env"], config["preset"]) == (
        "sac",
        "Pendulum-v1",
        "sac/Pendulum-v1",
    )


def test_the_recorded_config_repeats_the_run(capsys, tmp_path):
    _, first, _ = train_json(capsys, tmp_path / "a", "dqn", "CartPole-v1", "--steps", "300")
    code, out, err = run(
        capsys,
        "train",
        "--config",
        str(tmp_path / "a" / "run" / "config.toml"),
        "--run-dir",
        str(tmp_path / "b"),
        "--json",
    )
    assert code == 0, err
    second = tomllib.loads((tmp_path / "b" / "config.toml").read_text())
    assert second == first


@pytest.mark.parametrize(
    "argv, message",
    [
        (["dqn", "CartPole-v1", "--preset", "nope"], "unknown preset 'nope'; dqn's presets"),
        (["dqn", "CartPole-v1", "--preset", "sac/Pendulum-v1"], "is for sac, not dqn"),
        (["dqn", "CartPole-v1", "--zoo", str(ZOO / "nope.yml")], "does not exist"),
        (["dqn", "Taxi-v3", "--zoo", str(ZOO)], "has no entry for 'Taxi-v3'"),
    ],
)
def test_bad_preset_or_zoo_input_is_one_sentence(capsys, tmp_path, argv, message):
    code, _, err = run(capsys, "train", *argv, "--run-dir", str(tmp_path / "r"), "--steps", "10")
    assert code == 2 and message in err, err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_zoo_and_preset_exclude_each_other(capsys):
    code, _, err = run(capsys, "train", "dqn", "CartPole-v1", "--zoo", "--preset", "none")
    assert code == 2 and "not allowed with argument" in err


def test_zoo_file_settings_and_one_warning_per_unsupported_key(capsys, tmp_path):
    from tdlab.run.zoo import zoo_config

    zoo = tmp_path / "ppo.yml"  # the shape of an RL-Zoo entry, written for this test
    zoo.write_text(
        "CartPole-v1:\n  n_envs: 2\n  n_timesteps: !!float 1e5\n  n_steps: 64\n"
        "  learning_rate: lin_0.001\n  frame_stack: 4\n  use_sde: False\n"
        '  policy_kwargs: "dict(net_arch=[32, 32], activation_fn=nn.Tanh)"\n'
    )
    z = zoo_config("ppo", "CartPole-v1", path=zoo)
    assert len(z.warnings) == 2
    s, config, err = train_json(
        capsys, tmp_path, "ppo", "CartPole-v1", "--zoo", str(zoo), "--steps", "256"
    )
    assert "preset" not in config
    for key, value in z.hyperparameters.items():
        assert s["hyperparameters"][key] == value, key
    for warning in z.warnings:
        assert sum(warning in line for line in err.splitlines()) == 1, warning


def test_resume_keeps_the_preset_and_refuses_a_new_one(capsys, tmp_path):
    s, config, _ = train_json(capsys, tmp_path, "dqn", "CartPole-v1", "--steps", "300")
    code, _, err = run(capsys, "train", "--resume", str(tmp_path / "run"), "--preset", "none")
    assert code == 2 and "drop --preset" in err
    code, out, err = run(capsys, "train", "--resume", str(tmp_path / "run"), "--json")
    assert code == 0, err
    assert json.loads(out)["steps"] == 300


def test_presets_lists_each_with_its_published_score(capsys):
    code, out, _ = run(capsys, "presets", "--json")
    rows = {r["name"]: r for r in json.loads(out)["presets"]}
    assert code == 0 and set(rows) == set(presets.all_presets())
    assert rows["dqn/CartPole-v1"]["reference"]["score"] == 500.0
    code, out, _ = run(capsys, "presets")
    assert code == 0 and "dqn/Acrobot-v1" in out and "-76.6 @ 100k" in out


def test_presets_name_prints_a_config_that_trains_the_same(capsys, tmp_path):
    code, out, _ = run(capsys, "presets", "td3/Pendulum-v1")
    assert code == 0
    assert "net_arch = [64, 64]\n" in out  # an array of numbers on one line
    (tmp_path / "p.toml").write_text(out)
    shown = resolve_config({}, tmp_path / "p.toml", [])
    direct = resolve_config({"algo": "td3", "env": "Pendulum-v1"}, None, [], preset="auto")
    assert shown == direct


def test_tdlab_train_python_api_takes_preset(tmp_path):
    s = tdlab.train(
        "sac",
        "Pendulum-v1",
        steps=150,
        preset="auto",
        run_dir=tmp_path / "r",
        plots=False,
        progress=False,
    )
    assert s["hyperparameters"]["net_arch"] == [64, 64]
