"""Exporting a run's policy network (TorchScript, ONNX) and recording videos of a run.

Oracles: the agent's own network (``agent.q_values``) and greedy actions
(``agent.act``) on observations from the env; ``tdlab eval``'s returns for the
same seeds; the frame count of the written file read back by its decoder; the
CLI's output contract (one JSON object on stdout, one ``tdlab: error:`` line and
exit code 2 for bad input).
"""

from __future__ import annotations

import json
import sys
import types
import warnings
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")

import tdlab  # noqa: E402  (after the importorskip)
from tdlab.cli import main  # noqa: E402
from tdlab.errors import ConfigError, MissingDependencyError  # noqa: E402
from tdlab.run import export  # noqa: E402
from tdlab.run.export import ExportError, export_run, record_video  # noqa: E402
from tdlab.run.harness import evaluate_run, load_run  # noqa: E402


# ---------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def dqn_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    run_dir = tmp_path_factory.mktemp("export") / "dqn"
    tdlab.train(
        "dqn",
        "CartPole-v1",
        steps=600,
        run_dir=run_dir,
        overrides=["learning_starts=100"],
        plots=False,
        progress=False,
    )
    return run_dir


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    run_dir = tmp_path_factory.mktemp("export") / "grid"
    tdlab.train("q-learning", "tdlab/GridWorld-v0", episodes=100, run_dir=run_dir, progress=False)
    return run_dir


def observations(n: int = 64, seed: int = 123) -> np.ndarray:
    """``n`` CartPole observations from resets and random-action steps."""
    import gymnasium as gym

    env = gym.make("CartPole-v1")
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    rows = []
    while len(rows) < n:
        rows.append(obs)
        obs, _, term, trunc, _ = env.step(env.action_space.sample())
        if term or trunc:
            obs, _ = env.reset()
    env.close()
    return np.stack(rows).astype(np.float32)


def cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


# ---------------------------------------------------------------------- TorchScript
def test_torchscript_export_reproduces_the_network(dqn_run, tmp_path):
    path = tmp_path / "q.pt"
    out = export_run(dqn_run, torchscript=path)
    assert out["torchscript"]["path"] == str(path) and path.stat().st_size > 0
    assert out["onnx"] is None
    assert out["input"]["shape"] == ["batch", 4] and out["input"]["dtype"] == "float32"
    assert out["output"]["shape"] == ["batch", 2] and out["output"]["name"] == "q_values"
    assert "argmax" in out["output"]["meaning"]
    assert out["torchscript"]["max_abs_error"] <= 1e-5
    assert out["torchscript"]["greedy_agreement"] == 1.0
    assert [p.name for p in tmp_path.iterdir()] == ["q.pt"]  # no temp file left

    _, agent, _ = load_run(dqn_run)
    obs = observations()
    with warnings.catch_warnings():  # torch >= 2.10 deprecates TorchScript
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = torch.jit.load(str(path))
    with torch.inference_mode():
        got = loaded(torch.from_numpy(obs)).numpy()
        one = loaded(torch.from_numpy(obs[:1])).numpy()  # the batch axis is dynamic
    np.testing.assert_allclose(got, agent.q_values(obs), atol=1e-5, rtol=0)
    np.testing.assert_allclose(one, agent.q_values(obs[:1]), atol=1e-5, rtol=0)
    assert got.argmax(axis=1).tolist() == [agent.act(o) for o in obs]


def test_a_bad_export_is_caught_by_the_parity_check(dqn_run, tmp_path, monkeypatch):
    real = export._torchscript_bytes

    def off_by_a_bit(module, example):  # module is export's own copy of the network
        with torch.no_grad():
            for p in module.parameters():
                p.add_(1e-2)
        return real(module, example)

    monkeypatch.setattr(export, "_torchscript_bytes", off_by_a_bit)
    (tmp_path / "q.pt").write_bytes(b"an older export")
    with pytest.raises(ExportError, match="does not reproduce the network"):
        export_run(dqn_run, torchscript=tmp_path / "q.pt")
    assert [p.name for p in tmp_path.iterdir()] == ["q.pt"]  # no temp file left
    assert (tmp_path / "q.pt").read_bytes() == b"an older export"  # and the old one untouched


# ---------------------------------------------------------------------- ONNX
def test_onnx_export_runs_in_onnxruntime(dqn_run, tmp_path):
    pytest.importorskip("onnx")
    ort = pytest.importorskip("onnxruntime")
    path = tmp_path / "q.onnx"
    out = export_run(dqn_run, onnx=path)
    entry = out["onnx"]
    assert entry["max_abs_error"] <= 1e-5 and entry["greedy_agreement"] == 1.0
    assert entry["opset"] >= 13

    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    (inp,) = session.get_inputs()
    assert inp.name == "obs" and isinstance(inp.shape[0], str) and inp.shape[1] == 4
    _, agent, _ = load_run(dqn_run)
    obs = observations()
    for batch in (obs, obs[:1]):
        (got,) = session.run(["q_values"], {"obs": batch})
        np.testing.assert_allclose(got, agent.q_values(batch), atol=1e-5, rtol=0)
    (got,) = session.run(None, {"obs": obs})
    assert got.argmax(axis=1).tolist() == [agent.act(o) for o in obs]


def test_onnx_without_the_extra_says_how_to_install_it(dqn_run, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "onnx", None)  # `import onnx` fails
    with pytest.raises(MissingDependencyError, match=r"tdlab\[export\]"):
        export_run(dqn_run, onnx=tmp_path / "q.onnx")
    assert not (tmp_path / "q.onnx").exists()


# ---------------------------------------------------------------------- CLI
def test_cli_export_prints_one_json_object(dqn_run, tmp_path, capsys):
    args = ["export", dqn_run, "--torchscript", tmp_path / "q.pt"]
    try:
        import onnx  # noqa: F401

        args += ["--onnx", tmp_path / "q.onnx"]
    except ModuleNotFoundError:
        pass
    code, out, err = cli(capsys, *args, "--json")
    assert code == 0, err
    data = json.loads(out)  # the whole of stdout is one JSON object
    assert data["algo"] == "dqn" and data["torchscript"]["path"] == str(tmp_path / "q.pt")
    assert (tmp_path / "q.pt").stat().st_size > 0

    code, out, err = cli(capsys, "export", dqn_run, "--torchscript", tmp_path / "q2.pt")
    assert code == 0, err
    assert "TorchScript" in out and "argmax" in out


def test_cli_export_needs_a_format(dqn_run, capsys):
    code, out, err = cli(capsys, "export", dqn_run)
    assert code == 2 and out == ""
    assert err.startswith("tdlab: error: export needs --onnx FILE and/or --torchscript FILE")


def test_export_of_a_tabular_run_is_one_sentence(tmp_path, capsys):
    run_dir = tmp_path / "chain"
    tdlab.train("q-learning", "tdlab/Chain-v0", episodes=20, run_dir=run_dir, progress=False)
    with pytest.raises(ConfigError, match="tabular runs have no network"):
        export_run(run_dir, torchscript=tmp_path / "q.pt")
    code, out, err = cli(capsys, "export", run_dir, "--torchscript", tmp_path / "q.pt")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "greedy table in" in err and "checkpoints/last.npz" in err
    assert not (tmp_path / "q.pt").exists()


def test_export_refuses_bad_paths_and_structured_observations(dqn_run, tmp_path):
    with pytest.raises(ConfigError, match="needs a file"):
        export_run(dqn_run)
    with pytest.raises(ConfigError, match="different files"):
        export_run(dqn_run, onnx=tmp_path / "m", torchscript=tmp_path / "m")
    with pytest.raises(ConfigError, match="is a folder"):
        export_run(dqn_run, torchscript=tmp_path)

    from gymnasium import spaces

    from tdlab.deep.common import ObsPacker

    space = spaces.Dict({"pos": spaces.Box(-1, 1, (2,)), "room": spaces.Discrete(3)})
    agent = types.SimpleNamespace(
        policy_module=lambda: None, runner=types.SimpleNamespace(packer=ObsPacker(space))
    )
    cfg = types.SimpleNamespace(algo="dqn", env="tdlab/Rooms-v0")
    with pytest.raises(ConfigError, match="does not support Dict or Tuple"):
        export._check_exportable(cfg, agent, "run", "last")


# ---------------------------------------------------------------------- video
def test_gif_of_a_tabular_run(grid_run, tmp_path):
    from PIL import Image

    path = tmp_path / "grid.gif"
    out = record_video(grid_run, path, episodes=2)
    assert path.stat().st_size > 0 and [p.name for p in tmp_path.iterdir()] == ["grid.gif"]
    assert out["frames"] == sum(out["lengths"]) + 2  # a reset frame, then one per step
    assert out["return"] == pytest.approx(np.mean(out["returns"]))
    with Image.open(path) as im:
        assert im.size == (128, 96)
        total_ms = 0
        for i in range(im.n_frames):  # identical consecutive frames are merged, durations added
            im.seek(i)
            total_ms += im.info["duration"]
    assert total_ms == out["frames"] * round(1000 / out["fps"])


def test_mp4_of_a_tabular_run_has_every_frame(grid_run, tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    path = tmp_path / "grid.mp4"
    out = record_video(grid_run, path)
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(path))
    assert frames == out["frames"] == out["lengths"][0] + 1


def test_mp4_of_a_dqn_run_replays_the_evaluation_episodes(dqn_run, tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    pytest.importorskip("pygame")  # CartPole's renderer
    path = tmp_path / "sub" / "cartpole.mp4"
    out = record_video(dqn_run, path, episodes=2, seed=5)
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(path))
    assert frames == out["frames"] == sum(out["lengths"]) + 2
    assert out["fps"] == 50
    ev = evaluate_run(dqn_run, episodes=2, seed=5)
    assert out["return"] == pytest.approx(ev["mean"])  # the same seeds, the same episodes


def test_cli_eval_video(grid_run, tmp_path, capsys):
    code, out, err = cli(capsys, "eval", grid_run, "--video", tmp_path / "v.gif", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["path"] == str(tmp_path / "v.gif") and data["episodes"] == 1
    code, out, err = cli(
        capsys, "eval", grid_run, "--video", tmp_path / "v2.gif", "--episodes", "2"
    )
    assert code == 0, err
    assert "2 greedy episodes" in out and (tmp_path / "v2.gif").stat().st_size > 0


def test_video_errors(grid_run, tmp_path, monkeypatch, capsys):
    code, out, err = cli(capsys, "eval", grid_run, "--video", tmp_path / "v.avi")
    assert code == 2 and "must end in .mp4 or .gif" in err
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    with pytest.raises(MissingDependencyError, match=r"tdlab\[video\]"):
        record_video(grid_run, tmp_path / "v.mp4")
    with pytest.raises(ConfigError, match="run must be"):
        record_video(grid_run, tmp_path / "v.gif", run=3)
    assert list(tmp_path.iterdir()) == []
