"""RL-Zoo hyperparameter files as tdlab settings (the library side of ``tdlab train --zoo``).

RL Baselines3 Zoo (Raffin, "RL Baselines3 Zoo", 2020,
https://github.com/DLR-RM/rl-baselines3-zoo) keeps one YAML file per algorithm,
``hyperparams/ALGO.yml``, holding one entry of Stable-Baselines3 keyword arguments
per Gymnasium id; the ``rl-zoo3`` package ships these files. :func:`zoo_config`
reads one entry and translates it to tdlab's names, which are Stable-Baselines3's
for most keys anyway. The package is never imported (that would import
Stable-Baselines3): its folder is found with :func:`importlib.util.find_spec`, so
``pip install --no-deps rl-zoo3`` is enough. An explicit ``path`` (the YAML file,
or a folder holding ``ALGO.yml``) works without the package.

Nothing in a zoo file is evaluated. The files hold Python expressions as strings
(``policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh)"``); RL-Zoo
``eval``\\ s them, tdlab reads them with :func:`parse_literal`, a parser of
literals (numbers, strings, True / False / None, lists, tuples, dicts,
``dict(...)`` with literal keyword arguments and the ``nn.ReLU``-style activation
names) that refuses everything else.

The keys of ``dqn.yml``, ``ppo.yml``, ``a2c.yml``, ``sac.yml`` and ``td3.yml``
(rl-zoo3 2.9.2) and what tdlab makes of them:

==========================  ==================  =============================================
zoo key                     algorithms          tdlab
==========================  ==================  =============================================
n_timesteps                 all                 :attr:`ZooConfig.steps` (``!!float 1e6`` -> 1000000)
n_envs                      all                 ``num_envs`` (a hyperparameter, and
                                                :attr:`ZooConfig.num_envs`)
policy                      all                 MlpPolicy, CnnPolicy, MultiInputPolicy: nothing
                                                to set (tdlab picks the network from the
                                                observation space); any other: a warning
learning_rate               all                 ``learning_rate``; ``lin_X``: X with
                                                ``lr_schedule = "linear"`` (ppo, a2c); dqn, sac
                                                and td3 have no schedule: X constant + a warning
gamma                       all                 ``gamma``
batch_size                  dqn ppo sac td3     ``batch_size``
buffer_size, learning_      dqn sac td3         same names
starts, tau, gradient_steps
train_freq                  dqn sac td3         ``train_freq``; ``[N, "step"]``: N;
                                                ``[N, "episode"]``: a warning, not set
target_update_interval      dqn sac             same name (SAC: counted over the run, see
                                                :class:`~tdlab.deep.sac.SACConfig`)
exploration_fraction,       dqn                 same names
exploration_initial_eps,
exploration_final_eps,
max_grad_norm
n_steps, gae_lambda,        ppo a2c             same names
ent_coef, vf_coef,
max_grad_norm,
normalize_advantage
n_epochs, target_kl         ppo                 same names
clip_range, clip_range_vf   ppo                 same names; ``lin_X``: X with
                                                ``clip_schedule = "linear"`` (which anneals
                                                both, so a constant clip_range_vf beside a
                                                linear clip_range gets a warning)
use_rms_prop                a2c                 ``use_rms_prop``
ent_coef, target_entropy    sac                 same names (``"auto"``, ``"auto_0.1"``, a number)
use_sde, sde_sample_freq,   sac                 same names (gSDE, :class:`~tdlab.deep.sac.SACConfig`);
use_sde_at_warmup                               elsewhere: a warning each
policy_delay, target_       td3                 same names
policy_noise, target_
noise_clip
noise_type, noise_std       td3                 ``action_noise = noise_std`` for ``normal``
                                                (tdlab scales it by the action half-range,
                                                RL-Zoo does not: equal for actions in [-1, 1]);
                                                ``ornstein-uhlenbeck``: ``noise_type`` too;
                                                no noise_type: ``action_noise = 0``, as RL-Zoo
                                                runs it; elsewhere: a warning
normalize                   ppo a2c             ``norm_obs`` / ``norm_reward`` (True: both; a
                                                dict or its string: its norm_obs, norm_reward,
                                                clip_obs, clip_reward, VecNormalize's default
                                                True for a missing one); dqn, sac, td3 have no
                                                normalizer: a warning. Also
                                                :attr:`ZooConfig.norm_obs` / ``norm_reward``
policy_kwargs               all                 ``net_arch`` (ppo, a2c: a list or
                                                ``dict(pi=..., vf=...)``; dqn, sac, td3: a list,
                                                or ``dict(pi=L, qf=L)`` with equal L),
                                                ``activation_fn`` -> ``activation``,
                                                ``log_std_init`` and ``ortho_init`` (ppo, a2c);
                                                ``log_std_init`` and ``use_expln`` (sac: gSDE's);
                                                any other key: a warning ``policy_kwargs.KEY``
env_kwargs                  (other zoo files)   :attr:`ZooConfig.env_kwargs`
env_wrapper                 all                 :attr:`ZooConfig.env_wrapper` + a warning (not
                                                applied)
frame_stack, vec_env_       all                 a warning each
wrapper, optimize_memory_
usage, replay_buffer_class,
replay_buffer_kwargs,
callback, monitor_kwargs
any other key               all                 a warning
==========================  ==================  =============================================

Lookup: the entry named ``env_id``; else, for an Atari id (``...NoFrameskip-v4``,
``ALE/...``), the file's ``atari`` entry; else the same env at another version
(RL-Zoo 2.9.2 lists ``HalfCheetah-v4``; ``HalfCheetah-v5`` reads it), with a
warning. Unlike RL-Zoo's ``train.py``, an env with no entry is an error, not the
file's ``default`` entry (which only sets ``n_timesteps: 1e6``).

>>> from pathlib import Path
>>> import tempfile
>>> folder = Path(tempfile.mkdtemp())
>>> _ = (folder / "ppo.yml").write_text(
...     "CartPole-v1:\\n  n_envs: 8\\n  n_timesteps: !!float 1e5\\n"
...     "  learning_rate: lin_0.001\\n  frame_stack: 4\\n"
... )
>>> z = zoo_config("ppo", "CartPole-v1", path=folder)
>>> z.steps, z.hyperparameters
(100000, {'num_envs': 8, 'learning_rate': 0.001, 'lr_schedule': 'linear'})
>>> z.warnings
['frame_stack = 4: tdlab does not stack frames; ignored.']
"""

from __future__ import annotations

import ast
import dataclasses
import importlib.util
import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from tdlab.errors import ConfigError, MissingDependencyError, suggest
from tdlab.run.config import RunConfig

#: The tdlab algorithms RL-Zoo has files for (its file names are the same).
ZOO_ALGOS = ("dqn", "ppo", "a2c", "sac", "td3")

#: Zoo keys copied under the same name, per algorithm (learning_rate, gamma and
#: n_envs are handled for all of them).
_SAME_NAME: dict[str, tuple[str, ...]] = {
    "dqn": (
        "batch_size",
        "buffer_size",
        "learning_starts",
        "tau",
        "train_freq",
        "gradient_steps",
        "target_update_interval",
        "exploration_fraction",
        "exploration_initial_eps",
        "exploration_final_eps",
        "max_grad_norm",
    ),
    "ppo": (
        "n_steps",
        "batch_size",
        "n_epochs",
        "gae_lambda",
        "clip_range",
        "clip_range_vf",
        "normalize_advantage",
        "ent_coef",
        "vf_coef",
        "max_grad_norm",
        "target_kl",
    ),
    "a2c": (
        "n_steps",
        "gae_lambda",
        "ent_coef",
        "vf_coef",
        "max_grad_norm",
        "use_rms_prop",
        "normalize_advantage",
    ),
    "sac": (
        "batch_size",
        "buffer_size",
        "learning_starts",
        "tau",
        "train_freq",
        "gradient_steps",
        "ent_coef",
        "target_update_interval",
        "target_entropy",
        "use_sde",
        "sde_sample_freq",
        "use_sde_at_warmup",
    ),
    "td3": (
        "batch_size",
        "buffer_size",
        "learning_starts",
        "tau",
        "train_freq",
        "gradient_steps",
        "policy_delay",
        "target_policy_noise",
        "target_noise_clip",
    ),
}

_INT_KEYS = frozenset(
    {
        "sde_sample_freq",
        "n_envs",
        "n_timesteps",
        "batch_size",
        "buffer_size",
        "learning_starts",
        "train_freq",
        "gradient_steps",
        "target_update_interval",
        "n_steps",
        "n_epochs",
        "policy_delay",
    }
)
_BOOL_KEYS = frozenset({"normalize_advantage", "use_rms_prop", "use_sde", "use_sde_at_warmup"})
#: Keys that may be None (no clipping / no early stop / -dim(A)).
_OPTIONAL_KEYS = frozenset({"clip_range_vf", "target_kl", "target_entropy"})
#: Keys that are a number or a string tdlab reads itself (SAC's "auto" / "auto_0.1").
_NUMBER_OR_TEXT = frozenset({"ent_coef", "target_entropy"})

#: Policies tdlab needs nothing for: it picks the network from the observation space.
_KNOWN_POLICIES = ("MlpPolicy", "CnnPolicy", "MultiInputPolicy")

_NO_SDE = "tdlab has generalized state-dependent exploration (gSDE) for sac only"
#: Why tdlab leaves a key out (each gets one warning).
_UNSUPPORTED: dict[str, str] = {
    "env_wrapper": "tdlab does not apply RL-Zoo's env wrappers (ZooConfig.env_wrapper has them)",
    "vec_env_wrapper": "tdlab does not apply RL-Zoo's vector env wrappers",
    "frame_stack": "tdlab does not stack frames",
    "use_sde": _NO_SDE,
    "sde_sample_freq": _NO_SDE,
    "use_sde_at_warmup": _NO_SDE,
    "optimize_memory_usage": "tdlab's replay buffer has no memory-optimized mode",
    "replay_buffer_class": "tdlab's agents use their own replay buffer",
    "replay_buffer_kwargs": "tdlab's agents use their own replay buffer",
    "callback": "tdlab does not run RL-Zoo callbacks",
    "monitor_kwargs": "tdlab records episodes itself",
}

#: torch activation class names -> tdlab's activation names (tdlab.deep.nets).
ACTIVATIONS: dict[str, str] = {
    "ReLU": "relu",
    "Tanh": "tanh",
    "ELU": "elu",
    "GELU": "gelu",
    "SiLU": "silu",
    "LeakyReLU": "leaky_relu",
}

#: Bare names RL-Zoo files use that the literal parser accepts as opaque symbols
#: (tdlab has no use for them, so the key holding one gets a warning).
_SYMBOLS = ("RMSpropTFLike",)


@dataclasses.dataclass(frozen=True)
class Activation:
    """An activation read from a zoo expression (``nn.Tanh`` -> ``Activation("tanh")``)."""

    name: str


@dataclasses.dataclass(frozen=True)
class Symbol:
    """A known bare name from a zoo expression that tdlab does not use (``RMSpropTFLike``)."""

    name: str

    def __repr__(self) -> str:
        return self.name


@dataclasses.dataclass
class ZooConfig:
    """One RL-Zoo entry in tdlab's names.

    Attributes:
        algo: tdlab's algorithm name (the zoo file's name).
        env: the env id asked for.
        entry: the zoo entry read (``env``, another version of it, or ``atari``).
        hyperparameters: fields of the algorithm's config dataclass, ready for
            ``make_agent`` / ``RunConfig.hyperparameters`` (``num_envs`` and, for ppo
            and a2c, ``norm_obs`` / ``norm_reward`` included when the entry sets them).
        steps: the entry's ``n_timesteps`` as an int (None if it has none).
        num_envs: the entry's ``n_envs`` (1 if it has none).
        norm_obs: the entry's ``normalize`` asks for observation normalization.
        norm_reward: the entry's ``normalize`` asks for reward scaling.
        env_kwargs: the entry's ``env_kwargs`` (keyword arguments of ``gymnasium.make``).
        env_wrapper: the entry's ``env_wrapper`` as written (None if none); not applied.
        warnings: one sentence per key tdlab does not use or uses differently.
        source: the YAML file read.
        raw: the entry as the file has it (merge keys resolved).
    """

    algo: str
    env: str
    entry: str
    hyperparameters: dict[str, Any]
    steps: int | None
    num_envs: int
    norm_obs: bool
    norm_reward: bool
    env_kwargs: dict[str, Any]
    env_wrapper: Any
    warnings: list[str]
    source: Path
    raw: dict[str, Any]

    def run_config(self, **overrides: Any) -> RunConfig:
        """A :class:`~tdlab.run.config.RunConfig` of this entry (``overrides``: other fields)."""
        fields: dict[str, Any] = {
            "algo": self.algo,
            "env": self.env,
            "env_kwargs": dict(self.env_kwargs),
            "hyperparameters": dict(self.hyperparameters),
            "steps": self.steps,
        }
        fields.update(overrides)
        return RunConfig(**fields)


# ---------------------------------------------------------------------- the literal parser
def parse_literal(text: str, what: str = "the expression") -> Any:
    """Read a zoo expression string as a literal, never evaluating it.

    Accepted: numbers (and their sign), strings, True / False / None, lists, tuples,
    ``{...}`` dicts with literal keys, ``dict(key=literal, ...)``, the activation
    classes ``nn.X`` / ``th.nn.X`` / ``torch.nn.X`` for X in :data:`ACTIVATIONS`
    (read as :class:`Activation`), and the bare names in ``_SYMBOLS`` (read as
    :class:`Symbol`). Anything else (another call, name or attribute, a lambda,
    an operator) is a :class:`~tdlab.errors.ConfigError` naming ``what`` and the
    part refused.

    >>> parse_literal("dict(net_arch=dict(pi=[64], vf=[64]), activation_fn=nn.ReLU, log_std_init=-2)")
    {'net_arch': {'pi': [64], 'vf': [64]}, 'activation_fn': Activation(name='relu'), 'log_std_init': -2}
    >>> parse_literal("{'norm_obs': True, 'norm_reward': False}")
    {'norm_obs': True, 'norm_reward': False}
    """
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError:
        raise ConfigError(
            f"{what} {text!r} is not a Python literal expression; write e.g. "
            "dict(net_arch=[64, 64], activation_fn=nn.Tanh)."
        ) from None
    return _literal(tree.body, text, what)


def _refuse(node: ast.AST, text: str, what: str) -> ConfigError:
    part = ast.get_source_segment(text.strip(), node) or type(node).__name__
    return ConfigError(
        f"{what} {text!r} holds {part!r}, which tdlab's literal parser does not read (it "
        "takes numbers, strings, True/False/None, lists, dicts, dict(...) of those and "
        f"nn.{'/'.join(ACTIVATIONS)}); tdlab never evaluates zoo files."
    )


def _literal(node: ast.AST, text: str, what: str) -> Any:
    if isinstance(node, ast.Constant) and (
        node.value is None or isinstance(node.value, (bool, int, float, str))
    ):
        return node.value
    if (
        isinstance(node, ast.UnaryOp)
        and isinstance(node.op, (ast.USub, ast.UAdd))
        and isinstance(node.operand, ast.Constant)
        and isinstance(node.operand.value, (int, float))
        and not isinstance(node.operand.value, bool)
    ):
        value = node.operand.value
        return -value if isinstance(node.op, ast.USub) else value
    if isinstance(node, (ast.List, ast.Tuple)):
        return [_literal(e, text, what) for e in node.elts]
    if isinstance(node, ast.Dict):
        out: dict[Any, Any] = {}
        for k, v in zip(node.keys, node.values, strict=True):
            if k is None:  # {**other}
                raise _refuse(v, text, what)
            key = _literal(k, text, what)
            if not isinstance(key, (str, int, float)) or isinstance(key, bool):
                raise _refuse(k, text, what)
            out[key] = _literal(v, text, what)
        return out
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id == "dict"
        and not node.args
    ):
        out = {}
        for kw in node.keywords:
            if kw.arg is None:  # dict(**other)
                raise _refuse(kw.value, text, what)
            out[kw.arg] = _literal(kw.value, text, what)
        return out
    if isinstance(node, ast.Attribute) and node.attr in ACTIVATIONS:
        owner = _dotted(node.value)
        if owner in ("nn", "th.nn", "torch.nn"):
            return Activation(ACTIVATIONS[node.attr])
    if isinstance(node, ast.Name) and node.id in _SYMBOLS:
        return Symbol(node.id)
    raise _refuse(node, text, what)


def _dotted(node: ast.AST) -> str | None:
    """``a.b.c`` for a chain of names and attributes, else None."""
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        head = _dotted(node.value)
        return None if head is None else f"{head}.{node.attr}"
    return None


# ---------------------------------------------------------------------- finding and reading
def zoo_folder() -> Path:
    """The ``hyperparams`` folder of the installed ``rl-zoo3`` package (not imported).

    Raises :class:`~tdlab.errors.MissingDependencyError` with the install command when
    the package is not installed.
    """
    spec = importlib.util.find_spec("rl_zoo3")
    locations = list(spec.submodule_search_locations or []) if spec is not None else []
    for where in locations:
        folder = Path(where) / "hyperparams"
        if folder.is_dir():
            return folder
    raise MissingDependencyError(
        "--zoo reads RL-Zoo's hyperparameter files from the rl-zoo3 package, which is not "
        "installed; install it with pip install --no-deps rl-zoo3 (tdlab reads only its YAML "
        "files), or pass the file's path."
    )


def zoo_file(algo: str, path: str | Path | None = None) -> Path:
    """The YAML file for ``algo``: ``path`` itself, ``path/ALGO.yml``, or the package's."""
    if algo not in ZOO_ALGOS:
        raise ConfigError(
            f"RL-Zoo hyperparameters can be read for {', '.join(ZOO_ALGOS)}, not {algo!r}."
            f"{suggest(algo, ZOO_ALGOS)}"
        )
    if path is None:
        return zoo_folder() / f"{algo}.yml"
    p = Path(path)
    return p / f"{algo}.yml" if p.is_dir() else p


def _load_yaml(file: Path) -> dict[str, Any]:
    try:
        import yaml
    except ImportError as e:
        raise MissingDependencyError(
            "--zoo needs PyYAML to read RL-Zoo's files; install it with pip install pyyaml."
        ) from e
    try:
        text = file.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"RL-Zoo hyperparameter file {file} does not exist.") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(
            f"cannot read RL-Zoo hyperparameter file {file}: {getattr(e, 'strerror', None) or e}."
        ) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        where = getattr(e, "problem_mark", None)
        line = f" (line {where.line + 1})" if where is not None else ""
        raise ConfigError(
            f"RL-Zoo hyperparameter file {file} is not valid YAML{line}: "
            f"{getattr(e, 'problem', None) or e}."
        ) from None
    if not isinstance(data, dict):
        raise ConfigError(
            f"RL-Zoo hyperparameter file {file} holds {type(data).__name__}, not a table of "
            "env id -> hyperparameters."
        )
    return data


_ATARI = re.compile(r"(NoFrameskip-v\d+$)|(^ALE/)")
_VERSION = re.compile(r"^(?P<name>.+)-v(?P<version>\d+)$")


def _find_entry(data: Mapping[str, Any], env_id: str, algo: str, file: Path) -> tuple[str, str]:
    """The entry's name in ``data`` and a warning ('' if none) for ``env_id``."""
    if env_id in data:
        return env_id, ""
    if _ATARI.search(env_id) and "atari" in data:
        return "atari", f"RL-Zoo has no {env_id} entry for {algo}; using its 'atari' entry."
    envs = [k for k in data if isinstance(k, str) and k not in ("default", "atari")]
    m = _VERSION.match(env_id)
    if m:
        others = []
        for k in envs:
            mk = _VERSION.match(k)
            if mk and mk["name"] == m["name"]:
                others.append((int(mk["version"]), k))
        if others:
            entry = max(others)[1]
            return entry, (
                f"RL-Zoo has no {env_id} entry for {algo}; using its {entry} hyperparameters."
            )
    raise ConfigError(
        f"RL-Zoo's {file.name} ({file}) has no entry for {env_id!r}; its envs are "
        f"{', '.join(envs) or 'none'}.{suggest(env_id, envs)}"
    )


def zoo_config(algo: str, env_id: str, path: str | Path | None = None) -> ZooConfig:
    """Read RL-Zoo's hyperparameters for ``algo`` on ``env_id`` in tdlab's names.

    Args:
        algo: one of :data:`ZOO_ALGOS`.
        env_id: the Gymnasium id (see the module docstring for how an entry is found).
        path: the zoo YAML file, or a folder holding ``ALGO.yml``; None: the installed
            ``rl-zoo3`` package's ``hyperparams`` folder.

    Returns:
        A :class:`ZooConfig`; what tdlab cannot use is in its ``warnings``, one
        sentence per key (see the module docstring's table).

    Raises:
        ConfigError: an unknown algorithm, a missing or unreadable file, no entry for
            ``env_id``, or a value tdlab cannot read (one sentence naming it).
        MissingDependencyError: ``path`` is None and rl-zoo3 is not installed.
    """
    file = zoo_file(algo, path)
    data = _load_yaml(file)
    entry, note = _find_entry(data, env_id, algo, file)
    raw = data[entry]
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise ConfigError(
            f"RL-Zoo's {file.name} entry {entry!r} is {raw!r}, not a table of hyperparameters."
        )
    return _translate(algo, env_id, entry, dict(raw), file, [note] if note else [])


# ---------------------------------------------------------------------- translation
class _Entry:
    """Reading state of one entry: where it is from (for messages) and the warnings so far."""

    def __init__(self, algo: str, entry: str, file: Path, warnings: list[str]) -> None:
        self.algo, self.entry, self.file = algo, entry, file
        self.warnings = warnings

    def where(self, key: str) -> str:
        return f"RL-Zoo's {self.algo} {self.entry} {key}"

    def warn(self, key: str, value: Any, reason: str) -> None:
        self.warnings.append(f"{key} = {value!r}: {reason}; ignored.")

    def int_(self, key: str, value: Any) -> int:
        number = self.number(key, value)
        if not float(number).is_integer():
            raise ConfigError(f"{self.where(key)} is {value!r}; it must be a whole number.")
        return int(number)

    def number(self, key: str, value: Any) -> float | int:
        if isinstance(value, str):  # PyYAML reads 1e-4 (no dot) as a string
            try:
                value = float(value)
            except ValueError:
                pass
        if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
            raise ConfigError(f"{self.where(key)} is {value!r}; it must be a number.")
        return value

    def schedule(self, key: str, value: Any) -> tuple[float, bool]:
        """A number or ``lin_X``: (X, True for linear)."""
        if isinstance(value, str) and value.startswith("lin_"):
            return float(self.number(key, value[4:])), True
        if isinstance(value, str) and "_" in value:
            raise ConfigError(
                f"{self.where(key)} is {value!r}; tdlab reads a number or lin_X (linear to 0)."
            )
        return float(self.number(key, value)), False

    def value(self, key: str, value: Any) -> Any:
        """A same-name key's value in the type tdlab's config expects."""
        if value is None and key in _OPTIONAL_KEYS:
            return None
        if key in _INT_KEYS:
            return self.int_(key, value)
        if key in _BOOL_KEYS:
            if not isinstance(value, bool):
                raise ConfigError(f"{self.where(key)} is {value!r}; it must be true or false.")
            return value
        if key in _NUMBER_OR_TEXT and isinstance(value, str):
            try:
                return float(value)
            except ValueError:
                return value  # "auto", "auto_0.1": SACConfig validates it
        return float(self.number(key, value))

    def literal(self, key: str, value: Any) -> Any:
        """A value that may be a Python-expression string (policy_kwargs, normalize)."""
        if isinstance(value, str):
            return parse_literal(value, what=self.where(key))
        return value


def _translate(
    algo: str, env_id: str, entry: str, raw: dict[str, Any], file: Path, warnings: list[str]
) -> ZooConfig:
    e = _Entry(algo, entry, file, warnings)
    hyper: dict[str, Any] = {}
    steps: int | None = None
    num_envs = 1
    norm_obs = norm_reward = False
    env_kwargs: dict[str, Any] = {}
    env_wrapper: Any = None
    same = _SAME_NAME[algo]
    on_policy = algo in ("ppo", "a2c")
    schedules: dict[str, bool] = {}

    for key, value in raw.items():
        key = str(key)
        if key == "n_timesteps":
            steps = e.int_(key, value)
        elif key == "n_envs":
            num_envs = e.int_(key, value)
            hyper["num_envs"] = num_envs
        elif key == "policy":
            if value not in _KNOWN_POLICIES:
                e.warn(key, value, f"tdlab builds its own networks ({', '.join(_KNOWN_POLICIES)})")
        elif key == "gamma":
            hyper["gamma"] = float(e.number(key, value))
        elif key in ("learning_rate", "clip_range", "clip_range_vf") and (
            key == "learning_rate" or key in same
        ):
            if value is None:
                hyper[key] = None
                continue
            x, linear = e.schedule(key, value)
            hyper[key] = x
            schedules[key] = linear
            if linear and key == "learning_rate" and not on_policy:
                e.warnings.append(
                    f"learning_rate = {value!r}: tdlab's {algo} has no learning-rate schedule; "
                    f"using a constant {x:g}."
                )
        elif key == "train_freq" and key in same and isinstance(value, (list, tuple)):
            if len(value) == 2 and value[1] == "step":
                hyper[key] = e.int_(key, value[0])
            else:
                e.warn(key, value, "tdlab counts train_freq in env steps only")
        elif key in same:
            hyper[key] = e.value(key, value)
        elif key == "normalize":
            obs, rew, extra = _normalize(e, value)
            norm_obs, norm_reward = obs, rew
            if on_policy:
                hyper["norm_obs"], hyper["norm_reward"] = obs, rew
                hyper.update(extra)
            elif obs or rew:
                e.warn(key, value, f"tdlab's {algo} has no observation or reward normalizer")
        elif key in ("noise_type", "noise_std"):
            if algo != "td3":
                e.warn(key, value, f"tdlab's {algo} takes no action noise")
        elif key == "policy_kwargs":
            _policy_kwargs(e, e.literal(key, value), hyper, on_policy)
        elif key == "env_kwargs":
            kwargs = e.literal(key, value)
            if not isinstance(kwargs, dict):
                raise ConfigError(f"{e.where(key)} is {value!r}; it must be a table.")
            env_kwargs = {str(k): v for k, v in kwargs.items()}
        elif key == "env_wrapper":
            env_wrapper = value
            e.warn(key, value, _UNSUPPORTED[key])
        elif key in _UNSUPPORTED:
            e.warn(key, value, _UNSUPPORTED[key])
        else:
            e.warn(key, value, f"not a hyperparameter of tdlab's {algo}")

    if algo == "td3":
        _td3_noise(e, raw, hyper)
    if schedules.get("learning_rate") and on_policy:
        hyper["lr_schedule"] = "linear"
    if algo == "ppo" and (schedules.get("clip_range") or schedules.get("clip_range_vf")):
        hyper["clip_schedule"] = "linear"
        if "clip_range_vf" in schedules and schedules["clip_range_vf"] != schedules.get(
            "clip_range", False
        ):
            e.warnings.append(
                "clip_range / clip_range_vf: tdlab's clip_schedule anneals both together, so "
                "both are linear here although the zoo anneals only one."
            )
    return ZooConfig(
        algo=algo,
        env=env_id,
        entry=entry,
        hyperparameters=hyper,
        steps=steps,
        num_envs=num_envs,
        norm_obs=norm_obs,
        norm_reward=norm_reward,
        env_kwargs=env_kwargs,
        env_wrapper=env_wrapper,
        warnings=e.warnings,
        source=file,
        raw=raw,
    )


def _normalize(e: _Entry, value: Any) -> tuple[bool, bool, dict[str, Any]]:
    """``normalize`` -> (norm_obs, norm_reward, {clip_obs, clip_reward} as given)."""
    v = e.literal("normalize", value)
    if isinstance(v, bool):
        return v, v, {}
    if not isinstance(v, dict):
        raise ConfigError(
            f"{e.where('normalize')} is {value!r}; it must be true, false or a dict of "
            "VecNormalize arguments."
        )
    flags = []
    for name in ("norm_obs", "norm_reward"):
        flag = v.get(name, True)  # VecNormalize's defaults
        if not isinstance(flag, bool):
            raise ConfigError(
                f"{e.where('normalize')} {name} is {flag!r}; it must be True or False."
            )
        flags.append(flag)
    extra = {}
    for name, x in v.items():
        if name in ("clip_obs", "clip_reward"):
            extra[name] = float(e.number(f"normalize {name}", x))
        elif name == "gamma":
            pass  # RL-Zoo overwrites it with the algorithm's gamma, as tdlab does
        elif name not in ("norm_obs", "norm_reward"):
            e.warn(f"normalize.{name}", x, "tdlab's normalizer has no such option")
    return flags[0], flags[1], extra


def _policy_kwargs(e: _Entry, kwargs: Any, hyper: dict[str, Any], on_policy: bool) -> None:
    if not isinstance(kwargs, dict):
        raise ConfigError(f"{e.where('policy_kwargs')} is {kwargs!r}; it must be dict(...).")
    for name, v in kwargs.items():
        key = f"policy_kwargs.{name}"
        if name == "net_arch":
            arch = _net_arch(e, v, on_policy)
            if arch is None:
                e.warn(key, v, f"tdlab's {e.algo} takes one list of hidden sizes")
            else:
                hyper["net_arch"] = arch
        elif name == "activation_fn":
            if not isinstance(v, Activation):
                raise ConfigError(
                    f"{e.where(key)} is {v!r}; it must be one of "
                    f"{', '.join('nn.' + a for a in ACTIVATIONS)}."
                )
            hyper["activation"] = v.name
        elif name == "log_std_init" and (on_policy or e.algo == "sac"):  # sac: gSDE's
            hyper["log_std_init"] = float(e.number(key, v))
        elif (name == "ortho_init" and on_policy) or (name == "use_expln" and e.algo == "sac"):
            if not isinstance(v, bool):
                raise ConfigError(f"{e.where(key)} is {v!r}; it must be True or False.")
            hyper[name] = v
        elif name == "n_critics" and e.algo in ("sac", "td3") and v == 2:
            pass  # tdlab's twin critics
        elif name == "log_std_init":
            e.warn(key, v, f"tdlab's {e.algo} has no state-independent log std (gSDE's)")
        else:
            e.warn(key, v, f"tdlab's {e.algo} has no such network option")


def _net_arch(e: _Entry, v: Any, on_policy: bool) -> Any:
    """tdlab's net_arch for a zoo one, or None when tdlab's algorithm cannot take it."""
    where = e.where("policy_kwargs.net_arch")

    def sizes(x: Any) -> list[int]:
        if not isinstance(x, list):
            raise ConfigError(f"{where} has {x!r}; hidden sizes are a list of whole numbers.")
        return [e.int_("policy_kwargs.net_arch", s) for s in x]

    if isinstance(v, list):
        return sizes(v)
    if not isinstance(v, dict):
        raise ConfigError(f"{where} is {v!r}; it must be a list or dict(pi=[...], vf=[...]).")
    if on_policy and set(v) == {"pi", "vf"}:
        return {"pi": sizes(v["pi"]), "vf": sizes(v["vf"])}
    if not on_policy and e.algo != "dqn" and set(v) == {"pi", "qf"}:
        pi, qf = sizes(v["pi"]), sizes(v["qf"])
        return pi if pi == qf else None
    return None


def _td3_noise(e: _Entry, raw: Mapping[str, Any], hyper: dict[str, Any]) -> None:
    """RL-Zoo's noise_type / noise_std as TD3's action_noise (none given: no noise)."""
    kind = raw.get("noise_type")
    std = raw.get("noise_std")
    if kind is None:
        if std is not None:
            e.warn("noise_std", std, "RL-Zoo adds no noise without a noise_type")
        hyper["action_noise"] = 0.0
        return
    if std is None:
        raise ConfigError(f"{e.where('noise_type')} is {kind!r} without a noise_std.")
    x = float(e.number("noise_std", std))
    kind_text = str(kind).strip()
    if "ornstein-uhlenbeck" in kind_text:
        hyper["noise_type"] = "ornstein-uhlenbeck"  # SB3's theta 0.15 and dt 0.01: tdlab's too
    elif "normal" not in kind_text:
        raise ConfigError(
            f"{e.where('noise_type')} is {kind!r}; RL-Zoo knows 'normal' and 'ornstein-uhlenbeck'."
        )
    hyper["action_noise"] = x
