"""Box2D and MuJoCo: the extras install what Gymnasium needs, ``tdlab envs`` lists the
envs, one short run of each family trains end to end, and a missing engine is one
sentence with the install command."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

import tdlab
from tdlab.cli import main
from tdlab.errors import MissingDependencyError
from tdlab.run.envs import make_env

BOX2D = ["LunarLander-v3", "LunarLanderContinuous-v3", "BipedalWalker-v3"]
MUJOCO = ["HalfCheetah-v5", "Hopper-v5", "Walker2d-v5", "Ant-v5"]


def test_envs_lists_every_issue_env_as_installed(capsys):
    assert main(["envs", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    rows = {r["id"]: r for r in out["gymnasium_train"]}
    for env_id in BOX2D + MUJOCO:
        assert rows[env_id]["installed"], env_id
    assert rows["LunarLander-v3"]["description"] == "Gymnasium Box2D"
    assert rows["HalfCheetah-v5"]["description"] == "Gymnasium MuJoCo"
    assert "(6,)" in rows["HalfCheetah-v5"]["action_space"]


@pytest.mark.parametrize("env_id", BOX2D + MUJOCO)
def test_the_envs_step_with_their_published_spaces(env_id):
    """The shapes the RL-Zoo and SB3 tables were measured on (Gymnasium's docs)."""
    shapes = {
        "LunarLander-v3": ((8,), 4),
        "LunarLanderContinuous-v3": ((8,), (2,)),
        "BipedalWalker-v3": ((24,), (4,)),
        "HalfCheetah-v5": ((17,), (6,)),
        "Hopper-v5": ((11,), (3,)),
        "Walker2d-v5": ((17,), (6,)),
        "Ant-v5": ((105,), (8,)),
    }
    env = make_env(env_id)
    obs, _ = env.reset(seed=0)
    obs_shape, act = shapes[env_id]
    assert obs.shape == obs_shape
    if isinstance(act, int):
        assert env.action_space.n == act
    else:
        assert env.action_space.shape == act
    obs2, r, *_ = env.step(env.action_space.sample())
    assert obs2.shape == obs_shape and np.isfinite(r)
    env.close()


@pytest.mark.parametrize(
    "algo, env_id, settings",
    [
        ("dqn", "LunarLander-v3", {"learning_starts": 100, "batch_size": 32}),
        ("ppo", "LunarLanderContinuous-v3", {"n_steps": 64, "batch_size": 32, "n_epochs": 1}),
        ("td3", "BipedalWalker-v3", {"learning_starts": 100, "net_arch": [32, 32]}),
        ("sac", "HalfCheetah-v5", {"learning_starts": 100, "net_arch": [32, 32]}),
        ("td3", "Hopper-v5", {"learning_starts": 100, "net_arch": [32, 32]}),
        ("ppo", "Walker2d-v5", {"num_envs": 2, "n_steps": 64, "batch_size": 64, "n_epochs": 1}),
        ("sac", "Ant-v5", {"learning_starts": 100, "net_arch": [32, 32]}),
    ],
)
def test_one_short_run_of_each_family(tmp_path, algo, env_id, settings):
    s = tdlab.train(
        algo,
        env_id,
        steps=256,
        overrides=[f"{k}={json.dumps(v)}" for k, v in settings.items()],
        eval_episodes=1,
        run_dir=tmp_path / "run",
        plots=False,
        progress=False,
    )
    assert s["steps"] >= 256 and np.isfinite(s["final_eval"]["mean"])
    assert (tmp_path / "run" / "checkpoints" / "last.npz").is_file()


def test_train_on_mujoco_through_the_command_line(capsys, tmp_path):
    argv = ["train", "sac", "Hopper-v5", "--steps", "200", "--eval-episodes", "1"]
    code = main([*argv, "--set", "learning_starts=50", "--run-dir", str(tmp_path / "r"), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert json.loads(out)["env"] == "Hopper-v5"


@pytest.mark.parametrize(
    "module, env_id, extra",
    [("mujoco", "HalfCheetah-v5", "mujoco"), ("Box2D", "LunarLander-v3", "box2d")],
)
def test_a_missing_engine_is_one_sentence_with_the_install_command(
    monkeypatch, capsys, tmp_path, module, env_id, extra
):
    monkeypatch.setitem(sys.modules, module, None)  # as if not installed
    with pytest.raises(MissingDependencyError) as e:
        make_env(env_id)
    assert str(e.value) == (
        f"{env_id} needs {'MuJoCo' if extra == 'mujoco' else 'Box2D'}, which is not installed; "
        f"install it with pip install 'tdlab[{extra}]'."
    )
    code = main(["train", "ppo", env_id, "--steps", "10", "--run-dir", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert f"pip install 'tdlab[{extra}]'" in err


def test_mujoco_warnings_go_to_the_log_not_to_stdout_or_the_working_folder(
    tmp_path, monkeypatch, capfd
):
    """MuJoCo 4 warns about Gymnasium's XML (``settotalmass``) on every env made; by default
    it prints that to stdout and appends it to ./MUJOCO_LOG.TXT."""
    monkeypatch.chdir(tmp_path)
    for env_id in ("HalfCheetah-v5", "Ant-v5"):
        make_env(env_id).close()
    out, _ = capfd.readouterr()
    assert "settotalmass" not in out
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


def test_env_copies_route_mujoco_warnings_in_a_fresh_process(tmp_path):
    """A deep agent's env copies are made again from the spec, in a worker process with
    ``vectorization = "async"`` (a fresh interpreter under the spawn or forkserver start
    methods): the copy installs the routing itself, before the engine first warns."""
    import subprocess

    script = (
        "import gymnasium as gym, types, tdlab\n"
        "from tdlab.deep.common import _copy_env\n"
        "env = _copy_env(types.SimpleNamespace(spec=gym.spec('HalfCheetah-v5')))\n"
        "print('made', env.spec.id)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    assert "made HalfCheetah-v5" in out.stdout
    assert "settotalmass" not in out.stdout + out.stderr
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
