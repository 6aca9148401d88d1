"""tdlab.run.zoo: RL-Zoo hyperparameter entries in tdlab's names (issue 17, --zoo).

The fixtures in tests/data/zoo are hand-written in the shape of RL-Zoo's
hyperparams/ALGO.yml files; the last test reads the real files when the rl-zoo3
package is installed.
"""

from __future__ import annotations

import dataclasses
import importlib.util
from pathlib import Path

import pytest

from tdlab.errors import ConfigError, MissingDependencyError
from tdlab.run import zoo
from tdlab.run.config import RunConfig
from tdlab.run.zoo import Activation, parse_literal, zoo_config

DATA = Path(__file__).parent / "data" / "zoo"


def keys(warnings: list[str]) -> list[str]:
    """The key each warning names (the text before ' = ')."""
    return [w.split(" = ")[0] for w in warnings]


# ---------------------------------------------------------------------- mapping, per algorithm
def test_ppo_entry_maps_every_key() -> None:
    z = zoo_config("ppo", "Toy-v1", path=DATA)
    assert z.steps == 100_000 and isinstance(z.steps, int)
    assert z.num_envs == 8
    assert (z.norm_obs, z.norm_reward) == (True, False)
    assert z.hyperparameters == {
        "num_envs": 8,
        "n_steps": 32,
        "batch_size": 256,
        "gae_lambda": 0.8,
        "gamma": 0.98,
        "n_epochs": 20,
        "ent_coef": 0.0,
        "vf_coef": 1.0,
        "max_grad_norm": 0.9,
        "learning_rate": 1e-3,
        "clip_range": 0.2,
        "norm_obs": True,
        "norm_reward": False,
        "log_std_init": -2.0,
        "ortho_init": False,
        "activation": "relu",
        "net_arch": {"pi": [256, 256], "vf": [128]},
        "lr_schedule": "linear",
        "clip_schedule": "linear",
    }
    assert z.env_wrapper == [{"some.wrappers.Wrapper": {"horizon": 2}}]
    # One warning per unsupported key, in the file's order, each naming the key.
    assert keys(z.warnings) == [
        "frame_stack",
        "env_wrapper",
        "use_sde",
        "sde_sample_freq",
        "secret_sauce",
    ]
    assert all(w.endswith("ignored.") and "\n" not in w for w in z.warnings)
    assert z.entry == "Toy-v1" and z.source == DATA / "ppo.yml"


def test_constant_values_and_bool_normalize() -> None:
    z = zoo_config("ppo", "Plain-v0", path=DATA)
    assert z.steps == 20_000
    assert z.hyperparameters == {
        "learning_rate": 3e-4,
        "clip_range": 0.1,
        "norm_obs": True,
        "norm_reward": True,
        "net_arch": [64, 64],
        "activation": "tanh",
    }
    assert z.warnings == [] and z.num_envs == 1


def test_normalize_dict_string_fills_vecnormalize_defaults() -> None:
    z = zoo_config("ppo", "NormDict-v0", path=DATA)
    # norm_reward is missing: VecNormalize's default True; gamma is the algorithm's.
    assert z.hyperparameters == {"norm_obs": False, "norm_reward": True, "clip_reward": 5.0}
    assert keys(z.warnings) == ["normalize.epsilon"]


def test_yaml_merge_keys() -> None:
    z = zoo_config("ppo", "Derived-v4", path=DATA)
    assert z.steps == 2_000_000
    assert z.hyperparameters == {"norm_obs": True, "norm_reward": True, "gamma": 0.9999}


def test_custom_policy_warns() -> None:
    z = zoo_config("ppo", "Custom-v0", path=DATA)
    assert keys(z.warnings) == ["policy"]
    assert z.hyperparameters == {"learning_rate": 3e-4}


def test_clip_schedule_anneals_both() -> None:
    z = zoo_config("ppo", "VfOnly-v0", path=DATA)
    assert z.hyperparameters["clip_schedule"] == "linear"
    assert z.hyperparameters["clip_range_vf"] == 0.2
    assert "lr_schedule" not in z.hyperparameters
    assert len(z.warnings) == 1 and z.warnings[0].startswith("clip_range / clip_range_vf")


def test_dqn_entry() -> None:
    z = zoo_config("dqn", "Toy-v1", path=DATA)
    assert z.steps == 50_000
    assert z.hyperparameters == {
        "learning_rate": 1e-4,  # PyYAML reads an unquoted 1e-4 as a string
        "batch_size": 64,
        "buffer_size": 100_000,
        "learning_starts": 1000,
        "gamma": 0.99,
        "target_update_interval": 10,
        "train_freq": 256,
        "gradient_steps": -1,
        "exploration_fraction": 0.16,
        "exploration_final_eps": 0.04,
        "net_arch": [256, 256],
    }
    assert isinstance(z.hyperparameters["buffer_size"], int)
    assert keys(z.warnings) == ["optimize_memory_usage", "normalize"]
    assert z.norm_obs and z.norm_reward  # recorded, though DQN has no normalizer


def test_sac_entry() -> None:
    z = zoo_config("sac", "Toy-v4", path=DATA)
    assert z.hyperparameters == {
        "learning_rate": 7.3e-4,
        "buffer_size": 50_000,
        "batch_size": 512,
        "ent_coef": "auto_0.1",
        "train_freq": 4,
        "gradient_steps": 32,
        "gamma": 0.9999,
        "tau": 0.01,
        "learning_starts": 0,
        "use_sde": True,
        "log_std_init": -3.67,
        "net_arch": [64, 64],
        "use_expln": True,
    }
    assert keys(z.warnings) == ["learning_rate", "normalize"]
    assert "no learning-rate schedule" in z.warnings[0] and "0.00073" in z.warnings[0]
    assert "lr_schedule" not in z.hyperparameters


def test_gsde_keys_map_for_sac_and_warn_elsewhere(tmp_path) -> None:
    """use_sde, sde_sample_freq, use_sde_at_warmup and policy_kwargs' log_std_init and
    use_expln are SACConfig's (gSDE); PPO and TD3 have no gSDE: a warning each."""
    entry = (
        "Sde-v0:\n  use_sde: True\n  sde_sample_freq: 8\n  use_sde_at_warmup: True\n"
        '  policy_kwargs: "dict(log_std_init=-2, use_expln=False)"\n'
    )
    for algo in ("sac", "ppo", "td3"):
        (tmp_path / f"{algo}.yml").write_text(entry)
    z = zoo_config("sac", "Sde-v0", path=tmp_path)
    assert z.hyperparameters == {
        "use_sde": True,
        "sde_sample_freq": 8,
        "use_sde_at_warmup": True,
        "log_std_init": -2.0,
        "use_expln": False,
    }
    assert z.warnings == []
    pytest.importorskip("torch")
    from tdlab.deep.sac import SACConfig

    c = SACConfig(**z.hyperparameters)
    assert (c.use_sde, c.sde_sample_freq, c.use_sde_at_warmup) == (True, 8, True)
    ppo = zoo_config("ppo", "Sde-v0", path=tmp_path)
    assert keys(ppo.warnings) == [
        "use_sde",
        "sde_sample_freq",
        "use_sde_at_warmup",
        "policy_kwargs.use_expln",
    ]
    assert "gSDE) for sac only" in ppo.warnings[0]
    td3 = zoo_config("td3", "Sde-v0", path=tmp_path)
    assert keys(td3.warnings)[:3] == ["use_sde", "sde_sample_freq", "use_sde_at_warmup"]
    assert "policy_kwargs.log_std_init" in keys(td3.warnings)
    (tmp_path / "sac.yml").write_text("Bad-v0:\n  sde_sample_freq: 2.5\n")
    with pytest.raises(ConfigError, match="sde_sample_freq"):
        zoo_config("sac", "Bad-v0", path=tmp_path)


def test_sac_episode_train_freq_and_unequal_net_arch() -> None:
    z = zoo_config("sac", "Episode-v0", path=DATA)
    assert z.hyperparameters == {}
    assert keys(z.warnings) == [
        "train_freq",
        "policy_kwargs.net_arch",
        "replay_buffer_class",
        "replay_buffer_kwargs",
    ]


def test_td3_noise() -> None:
    z = zoo_config("td3", "Normal-v0", path=DATA)
    assert z.hyperparameters == {
        "learning_rate": 1e-3,
        "net_arch": [400, 300],
        "policy_delay": 2,
        "target_policy_noise": 0.2,
        "target_noise_clip": 0.5,
        "action_noise": 0.1,
    }
    assert z.warnings == [] and z.steps == 300_000
    ou = zoo_config("td3", "OU-v0", path=DATA)
    assert ou.hyperparameters == {"action_noise": 0.5, "noise_type": "ornstein-uhlenbeck"}
    assert ou.warnings == []
    # No noise_type: RL-Zoo (SB3's TD3) explores with no action noise, so tdlab's 0.1 default is off.
    assert zoo_config("td3", "Quiet-v0", path=DATA).hyperparameters == {
        "learning_starts": 10_000,
        "action_noise": 0.0,
    }


def test_a2c_entry() -> None:
    z = zoo_config("a2c", "Toy-v3", path=DATA)
    assert z.steps == 5_000_000 and z.num_envs == 16
    assert z.hyperparameters == {
        "norm_obs": True,
        "norm_reward": True,
        "num_envs": 16,
        "ent_coef": 0.0,
        "max_grad_norm": 0.5,
        "n_steps": 8,
        "gae_lambda": 0.9,
        "vf_coef": 0.4,
        "gamma": 0.99,
        "use_rms_prop": True,
        "normalize_advantage": False,
        "learning_rate": 7e-4,
        "log_std_init": -2.0,
        "ortho_init": False,
        "lr_schedule": "linear",
    }
    assert keys(z.warnings) == ["use_sde", "clip_range"]


def test_hyperparameters_build_tdlab_configs() -> None:
    """Every fixture entry's hyperparameters are valid fields of tdlab's config dataclass."""
    pytest.importorskip("torch")
    from tdlab.deep.a2c import A2CConfig
    from tdlab.deep.dqn import DQNConfig
    from tdlab.deep.ppo import PPOConfig
    from tdlab.deep.sac import SACConfig
    from tdlab.deep.td3 import TD3Config

    configs = {
        "dqn": DQNConfig,
        "ppo": PPOConfig,
        "a2c": A2CConfig,
        "sac": SACConfig,
        "td3": TD3Config,
    }
    import yaml

    built = 0
    for algo, cls in configs.items():
        names = {f.name for f in dataclasses.fields(cls)}
        assert set(zoo._SAME_NAME[algo]) <= names, algo
        for entry in yaml.safe_load((DATA / f"{algo}.yml").read_text()):
            try:
                z = zoo_config(algo, entry, path=DATA)
            except ConfigError:
                continue  # the refusal fixtures
            config = cls(**z.hyperparameters)
            for k, v in z.hyperparameters.items():
                assert getattr(config, k) == v, (algo, entry, k)
            built += 1
    assert built == 16  # the 6 refusal entries of ppo.yml left out


def test_run_config() -> None:
    z = zoo_config("ppo", "Plain-v0", path=DATA)
    rc = z.run_config(seed=3)
    assert isinstance(rc, RunConfig)
    assert (rc.algo, rc.env, rc.steps, rc.seed) == ("ppo", "Plain-v0", 20_000, 3)
    assert rc.hyperparameters == z.hyperparameters
    assert "lr_schedule" not in rc.to_toml() and "net_arch = [" in rc.to_toml()


# ---------------------------------------------------------------------- finding the entry
def test_other_version_and_atari_entries() -> None:
    z = zoo_config("ppo", "Toy-v5", path=DATA)
    assert z.entry == "Toy-v1" and z.env == "Toy-v5" and z.steps == 100_000
    assert z.warnings[0] == "RL-Zoo has no Toy-v5 entry for ppo; using its Toy-v1 hyperparameters."
    a = zoo_config("ppo", "ALE/Pong-v5", path=DATA)
    assert a.entry == "atari" and a.hyperparameters["lr_schedule"] == "linear"
    assert keys(a.warnings[1:]) == ["env_wrapper", "frame_stack"]
    assert zoo_config("ppo", "PongNoFrameskip-v4", path=DATA).entry == "atari"


def test_pair_not_in_file() -> None:
    with pytest.raises(ConfigError) as err:
        zoo_config("ppo", "Tyo-v1", path=DATA)
    message = str(err.value)
    assert "no entry for 'Tyo-v1'" in message and "Plain-v0" in message
    assert "Did you mean 'Toy-v1'?" in message
    assert "default" not in message.split("its envs are")[1]  # not offered as an env
    # dqn.yml has no Toy-v2 but has Toy-v1: that is another version, so it reads.
    with pytest.raises(ConfigError, match="no entry for 'Other-v0'"):
        zoo_config("dqn", "Other-v0", path=DATA)


def test_missing_file_and_unknown_algo(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="does not exist"):
        zoo_config("ppo", "Toy-v1", path=tmp_path)
    with pytest.raises(ConfigError, match="does not exist"):
        zoo_config("ppo", "Toy-v1", path=tmp_path / "nope.yml")
    with pytest.raises(ConfigError, match="not 'qrdqn'"):
        zoo_config("qrdqn", "Toy-v1", path=DATA)
    (tmp_path / "ppo.yml").write_text("Toy-v1: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        zoo_config("ppo", "Toy-v1", path=tmp_path)


def test_no_package_names_the_install_command(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(importlib.util, "find_spec", lambda name: None)
    with pytest.raises(MissingDependencyError, match="pip install --no-deps rl-zoo3"):
        zoo_config("ppo", "CartPole-v1")


# ---------------------------------------------------------------------- literal parsing
def test_parse_literal_accepts_zoo_expressions() -> None:
    text = (
        "dict(log_std_init=-2.7, ortho_init=False, activation_fn=th.nn.GELU, "
        "net_arch=dict(pi=[256], vf=[256]), )"
    )
    assert parse_literal(text) == {
        "log_std_init": -2.7,
        "ortho_init": False,
        "activation_fn": Activation("gelu"),
        "net_arch": {"pi": [256], "vf": [256]},
    }
    assert parse_literal("{'a': (1, +2), 'b': None, 'c': 'x'}") == {
        "a": [1, 2],
        "b": None,
        "c": "x",
    }
    assert parse_literal("torch.nn.LeakyReLU") == Activation("leaky_relu")


@pytest.mark.parametrize(
    ("text", "part"),
    [
        ("__import__('os')", "__import__('os')"),
        ("dict(net_arch=foo())", "foo()"),
        ("dict(activation_fn=lambda x: x)", "lambda x: x"),
        ("nn.Module", "nn.Module"),
        ("os.path", "os.path"),
        ("dict(**other)", "other"),
        ("dict([('a', 1)])", "dict([('a', 1)])"),
        ("1 + 2", "1 + 2"),
        ("nn.ReLU()", "nn.ReLU()"),
        ("[x]", "x"),
        ("-True", "-True"),
    ],
)
def test_parse_literal_refuses(text: str, part: str) -> None:
    with pytest.raises(ConfigError) as err:
        parse_literal(text, what="policy_kwargs")
    message = str(err.value)
    assert f"holds {part!r}" in message and "never evaluates" in message
    assert message.count(". ") == 0 and message.endswith(".")  # one sentence


def test_zoo_file_refusals_execute_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    for entry, culprit in [
        ("Import-v0", "__import__"),
        ("Call-v0", "foo()"),
        ("Lambda-v0", "lambda"),
        ("Module-v0", "nn.Module"),
    ]:
        with pytest.raises(ConfigError, match=r"RL-Zoo's ppo .*policy_kwargs") as err:
            zoo_config("ppo", entry, path=DATA)
        assert culprit in str(err.value) and entry in str(err.value)
    assert not (tmp_path / "ZOO_MARKER").exists()


def test_bad_values() -> None:
    with pytest.raises(ConfigError, match="'exp_0.001'; tdlab reads a number or lin_X"):
        zoo_config("ppo", "BadSchedule-v0", path=DATA)
    with pytest.raises(ConfigError, match="n_steps is 12.5; it must be a whole number"):
        zoo_config("ppo", "BadNumber-v0", path=DATA)


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("lin_0.0003", (3e-4, True)),
        ("lin_1e-3", (1e-3, True)),
        (0.01, (0.01, False)),
        ("2e-4", (2e-4, False)),
    ],
)
def test_schedules(value: object, expected: tuple[float, bool]) -> None:
    e = zoo._Entry("ppo", "Toy-v1", DATA / "ppo.yml", [])
    x, linear = e.schedule("learning_rate", value)
    assert linear is expected[1] and x == pytest.approx(expected[0], rel=1e-12)


# ---------------------------------------------------------------------- the real zoo
@pytest.mark.skipif(importlib.util.find_spec("rl_zoo3") is None, reason="rl-zoo3 is not installed")
def test_real_zoo_cartpole() -> None:
    d = zoo_config("dqn", "CartPole-v1")
    assert d.source.name == "dqn.yml" and d.source.parent.name == "hyperparams"
    assert d.steps == 50_000
    h = d.hyperparameters
    assert (h["learning_rate"], h["batch_size"], h["buffer_size"]) == (2.3e-3, 64, 100_000)
    assert (h["train_freq"], h["gradient_steps"], h["target_update_interval"]) == (256, 128, 10)
    assert (h["exploration_fraction"], h["exploration_final_eps"]) == (0.16, 0.04)
    assert h["net_arch"] == [256, 256] and d.warnings == []
    p = zoo_config("ppo", "CartPole-v1")
    assert p.steps == 100_000 and p.num_envs == 8
    h = p.hyperparameters
    assert (h["n_steps"], h["batch_size"], h["n_epochs"], h["gae_lambda"]) == (32, 256, 20, 0.8)
    assert (h["learning_rate"], h["lr_schedule"]) == (1e-3, "linear")
    assert (h["clip_range"], h["clip_schedule"]) == (0.2, "linear")
    assert p.warnings == []
