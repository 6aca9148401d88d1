"""The experiment harness: :func:`train` runs one configured experiment into a run directory.

A run directory holds (see ARCHITECTURE.md, "Command line" and "Runs, files and safety")::

    config.toml          the run's config; `tdlab train --config` takes it back
    metrics.csv          one row per finished episode (bandits: one per step)
    eval.csv             one row per evaluation: step, mean, std, episodes (then
                         the mean of each episode metric the env reports in
                         info["metrics"]; see tdlab.run.evaluate)
    checkpoints/last.npz the latest checkpoint (best.npz: the best evaluation's)
    plots/               learning_curve.png, value_map.png, epsilon.png
    summary.json         written last: the run's numbers

How the loop is cut into chunks: training stops only where the agent's own
interface says stopping is exact, i.e. ``learn(total_steps=k)`` chunks in
steps mode and the callback returning False in episodes mode (a tabular
agent stops right after that step, and ``learn`` continues exactly where it
stopped). Between chunks the harness evaluates, checkpoints and flushes
metrics, so none of that changes what is learned, and the evaluation and
checkpoint points are a function of the trajectory alone.

Resume guarantee: a run killed at any instant and continued with ``--resume``
finishes with the same metrics.csv (wall_s aside), eval.csv and summary
numbers (wall-clock fields aside) as an uninterrupted run, because

* a checkpoint holds the agent's whole state (tables, counters, the episode
  log, env and every RNG state) plus the harness's (evaluation schedule and
  rows, best evaluation, time spent);
* ``--resume`` rewrites metrics.csv and eval.csv atomically from the
  checkpoint, dropping rows written after it (and any torn last line);
* evaluation draws from a generator seeded by (seed, step), never from
  training's generators.

An extendable run (:attr:`Experiment.extendable`: game runs) may also be
lengthened, finished or not: ``--resume DIR --episodes N`` with N above the
configured count rewrites config.toml and trains on to N, exactly as a run
configured with N from the start would have.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import math
import os
import re
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from tdlab.errors import ConfigError, MDPError, TdlabError
from tdlab.run.checkpoint import checkpoint_bytes, load_checkpoint
from tdlab.run.config import (
    DEFAULT_BANDIT_STEPS,
    DEFAULT_DEEP_STEPS,
    DEFAULT_EPISODES,
    RunConfig,
    check_keys,
    parse_overrides,
    read_config_file,
    resolved_hyperparameters,
)
from tdlab.run.envs import make_run_env, time_limit_of
from tdlab.run.evaluate import EvalResult, evaluate_agent
from tdlab.run.files import (
    BANDIT_FIELDS,
    EPISODE_FIELDS,
    EVAL_FIELDS,
    Appender,
    atomic_write_bytes,
    atomic_write_text,
    bandit_rows_text,
    episode_rows_text,
    eval_rows_text,
    header,
    jsonable,
)
from tdlab.run.progress import NullProgress, RichProgress

log = logging.getLogger("tdlab.run")

#: Checkpoints per run when ``checkpoint_every`` is not given.
CHECKPOINTS_PER_RUN = 10
#: Periodic evaluations per run when ``--target-return`` needs them and no ``--eval-freq`` is given.
EVALS_PER_RUN = 20
#: Default ``eval_freq`` in episodes mode (where the run's length in steps is not known ahead).
DEFAULT_EVAL_FREQ_EPISODES_MODE = 1000
#: Seconds between metrics.csv flushes while a chunk trains (flushes also end every chunk).
FLUSH_EVERY_S = 2.0
#: Fields of the summary that measure wall-clock time (they differ between identical runs).
TIME_FIELDS = ("wall_s", "train_s", "eval_s", "time_to_target_s")


@dataclasses.dataclass
class HarnessState:
    """The harness's part of a checkpoint: schedules, evaluations and time spent."""

    next_eval: int | None = None
    next_ckpt_step: int | None = None
    next_ckpt_count: int | None = None
    evals: list[dict[str, Any]] = dataclasses.field(default_factory=list)
    best_mean: float | None = None
    best_step: int | None = None
    eval_s: float = 0.0
    wall_s: float = 0.0
    target_step: int | None = None
    target_train_s: float | None = None
    done: bool = False

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> HarnessState:
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})


class _Interrupted(Exception):
    """Raised by the testing hook ``_stop_after_steps`` to leave a run as a crash would."""


# ---------------------------------------------------------------------- public API
def train(
    algo: str | None = None,
    env_id: str | None = None,
    *,
    steps: int | None = None,
    episodes: int | None = None,
    seed: int | None = None,
    runs: int | None = None,
    config: str | os.PathLike[str] | dict[str, Any] | None = None,
    overrides: list[str] | None = None,
    randomize: list[str] | dict[str, Any] | None = None,
    randomize_context: bool | None = None,
    preset: str | None = None,
    zoo: bool | str | os.PathLike[str] | None = None,
    run_dir: str | os.PathLike[str] | None = None,
    resume: str | os.PathLike[str] | None = None,
    target_return: float | None = None,
    eval_freq: int | None = None,
    eval_episodes: int | None = None,
    checkpoint_every: int | None = None,
    progress: bool | None = None,
    batched: bool | None = None,
    plots: bool = True,
    tensorboard: bool = False,
    _stop_after_steps: int | None = None,
) -> dict[str, Any]:
    """Train ``algo`` on ``env_id`` into a run directory and return the summary.

    Args:
        algo: the algorithm's kebab-case name (``tdlab algos`` lists them).
        env_id: a Gymnasium id, e.g. ``tdlab/CliffWalking-v0``.
        steps: train every run this many steps (exclusive with ``episodes``).
        episodes: train every run this many episodes (default 500; bandits
            take ``steps``, default 1000).
        seed: the experiment's seed (default 0); run seeds derive from it.
        runs: independent runs learned at once (default 1).
        config: a run config (TOML file path or dict, the format of config.toml);
            explicit arguments override it and ``overrides`` override both.
        overrides: ``"key=value"`` (hyperparameter) or ``"env.key=value"``
            (env kwarg) strings, as ``--set`` takes them.
        randomize: domain randomization of the env's physics: ``"NAME=LOW:HIGH[:log]"``
            strings (as ``--randomize`` takes them) or a dict name -> range text;
            they join the config's ``[randomize]`` table (see
            :class:`tdlab.envs.randomize.DomainRandomization`).
        randomize_context: append the drawn values to the observation (a
            context-aware policy); needs ``randomize``.
        preset: a tuned preset (:mod:`tdlab.presets`) as the bottom layer of the
            config: its name (``ALGO/ENV_ID``, or the env id alone), ``"auto"``
            (the preset of ``algo`` on ``env_id`` if tdlab has one; what ``tdlab
            train`` passes), or ``"none"``. None (the default here): only the one a
            ``config`` names in its ``preset`` key. ``config.toml`` records it.
        zoo: take the bottom layer from RL-Zoo's hyperparameter file instead
            (:func:`tdlab.run.zoo.zoo_config`): True for the installed ``rl-zoo3``
            package's, or a path to the YAML file or its folder; one warning line
            per key tdlab does not use. Excludes ``preset``.
        run_dir: where to write the run (default ``runs/ALGO_ENV_TIMESTAMP``);
            it must not hold files yet.
        resume: a run directory to continue from its last checkpoint, to the
            same target; other arguments may be left out (given ones must agree).
        target_return: stop at the first evaluation whose mean return reaches it.
        eval_freq: evaluate every this many steps (default: only at the end, or
            about 20 times a run with ``target_return``).
        eval_episodes: greedy episodes per run and evaluation (default 10).
        checkpoint_every: checkpoint every this many steps (default about 10
            times a run, and at every evaluation).
        progress: show a rich progress bar on stderr (default: when stderr is a terminal).
        batched: force (True) or forbid (False) the vectorized model sampler.
        plots: draw plots/ at the end (False saves ~0.5 s a run, e.g. in sweeps;
            ``tdlab plot DIR`` draws the learning curve later from metrics.csv).
        tensorboard: also write TensorBoard event files to ``RUN_DIR/tensorboard``
            (episode returns, evaluations, the agent's loss and epsilon); needs the
            tensorboard package. metrics.csv is written either way.

    Returns:
        The summary (also written to ``summary.json``): algo, env, steps,
        episodes, wall_s, train_s, eval_s, final_eval {mean, std, episodes},
        time_to_target_s, steps_to_target, run_dir, and more (``exact`` for
        finite envs: greedy start value vs the DP optimum; ``final_eval.metrics``
        and ``final_eval.metrics_std``, key -> mean and std over the episodes,
        when the env reports episode metrics in ``info["metrics"]``).

    Raises:
        TdlabError: bad input, in one sentence (unknown algorithm or env,
            hyperparameter out of range, run dir in use, damaged checkpoint...).

    >>> import tempfile, tdlab
    >>> s = tdlab.train("q-learning", "tdlab/Chain-v0", episodes=50, runs=2,
    ...                 run_dir=tempfile.mkdtemp() + "/run", overrides=["alpha=0.5"])
    >>> s["final_eval"]["episodes"], s["exact"]["runs_optimal"]
    (20, 2)
    """
    explicit = {
        "algo": algo,
        "env": env_id,
        "seed": seed,
        "runs": runs,
        "steps": steps,
        "episodes": episodes,
        "eval_freq": eval_freq,
        "eval_episodes": eval_episodes,
        "target_return": target_return,
        "checkpoint_every": checkpoint_every,
        "batched": batched,
        "randomize_context": randomize_context,
    }
    if resume is not None:
        used = (preset not in (None, "auto")) or zoo not in (None, False)
        if config is not None or overrides or randomize or run_dir is not None or used:
            flags = (
                ("--config", config is not None),
                ("--set", overrides),
                ("--randomize", randomize),
                ("--preset", preset not in (None, "auto")),
                ("--zoo", zoo not in (None, False)),
            )
            given = next((flag for flag, used in flags if used), "--run-dir")
            raise ConfigError(
                f"--resume continues {resume} with the config it started with; drop {given} "
                f"(to change a run, start a new one with --config {Path(resume) / 'config.toml'})."
            )
        exp = Experiment.resume(Path(resume), explicit, progress)
    else:
        cfg = resolve_config(explicit, config, overrides or [], randomize, preset, zoo)
        exp = experiment_class(cfg).fresh(cfg, run_dir, progress)
        if cfg.preset is not None:
            log.info(_preset_note(cfg.preset))
    exp.draw = bool(plots)
    try:
        if tensorboard:
            exp.open_tensorboard()
        return exp.run(_stop_after_steps)
    except FloatingPointError as e:  # the deep agents' NaN/inf guard (NonFiniteError)
        last = exp.dir / "checkpoints" / "last.npz"
        good = (
            f"the last good checkpoint is {last} (resume with --resume {exp.dir} after fixing "
            "the cause, e.g. a lower learning_rate)"
            if last.is_file()
            else "no checkpoint had been written yet"
        )
        raise TdlabError(f"{str(e).rstrip('.')}; {good}.") from e
    except _Interrupted:
        return {"interrupted": True, "steps": int(exp.agent.steps), "run_dir": str(exp.dir)}
    except KeyboardInterrupt:
        log.warning(
            f"interrupted at step {exp.agent.steps}; continue from the last checkpoint with "
            f"`tdlab train --resume {exp.dir}`"
        )
        raise
    finally:
        exp.close()


def resolve_config(
    explicit: dict[str, Any],
    config: Any,
    overrides: list[str],
    randomize: list[str] | dict[str, Any] | None = None,
    preset: str | None = None,
    zoo: bool | str | os.PathLike[str] | None = None,
) -> RunConfig:
    """Merge a preset (or an RL-Zoo entry), a config file (or dict), explicit arguments,
    ``--set`` overrides and ``--randomize`` ranges into a RunConfig (in that order, each
    over the one before; see :func:`train` for ``preset`` and ``zoo``)."""
    if config is None:
        base: dict[str, Any] = {}
    elif isinstance(config, dict):
        check_keys(config, "the config")
        base = dict(config)
    else:
        base = read_config_file(config)
    given = {k: v for k, v in explicit.items() if v is not None}
    bottom = _bottom_layer(base, given, preset, zoo, config is not None)
    if bottom:
        if "steps" in base or "episodes" in base:  # the file's target replaces the preset's
            bottom.pop("steps", None)
            bottom.pop("episodes", None)
        for table in ("env_kwargs", "hyperparameters", "randomize"):
            if table in bottom:
                base[table] = {**bottom.pop(table), **dict(base.get(table) or {})}
        base = {**bottom, **base}
    if "steps" in given or "episodes" in given:  # an explicit target replaces the file's
        base.pop("steps", None)
        base.pop("episodes", None)
    merged = {**base, **given}
    env_kwargs, hyper = parse_overrides(overrides)
    merged["env_kwargs"] = {**dict(base.get("env_kwargs") or {}), **env_kwargs}
    merged["hyperparameters"] = {**dict(base.get("hyperparameters") or {}), **hyper}
    if randomize:
        merged["randomize"] = {**dict(base.get("randomize") or {}), **randomize_table(randomize)}
    if "algo" not in merged or "env" not in merged:
        what = "an algorithm" if "algo" not in merged else "an environment id"
        raise ConfigError(
            f"train needs {what}: tdlab train ALGO ENV_ID (or algo and env in --config FILE, "
            f"or --resume DIR)."
        )
    return RunConfig.from_dict(merged)


def _bottom_layer(
    base: dict[str, Any],
    given: dict[str, Any],
    preset: str | None,
    zoo: bool | str | os.PathLike[str] | None,
    has_file: bool,
) -> dict[str, Any]:
    """The preset's (or the zoo entry's) run config keys for the run ``base`` and ``given``
    describe; sets ``base["preset"]`` to the preset applied. Empty when there is none."""
    from tdlab import presets

    algo = given.get("algo", base.get("algo"))
    env = given.get("env", base.get("env"))
    if zoo not in (None, False):
        if preset not in (None, presets.AUTO, presets.NONE):
            raise ConfigError(
                f"--zoo and --preset {preset} both give the run's base settings; use one."
            )
        base.pop("preset", None)
        return _zoo_layer(algo, env, None if zoo is True else zoo)  # type: ignore[arg-type]
    return _preset_layer(base, algo, env, preset, has_file)


def _zoo_layer(algo: Any, env: Any, path: str | Path | None) -> dict[str, Any]:
    """RL-Zoo's entry for ``algo`` on ``env`` (from ``path``, or the installed rl-zoo3) as
    run config keys; its unsupported keys are logged as warnings, one line each."""
    if algo is None or env is None:
        raise ConfigError("--zoo needs ALGO and ENV_ID to find the RL-Zoo entry.")
    from tdlab.run.zoo import zoo_config

    z = zoo_config(str(algo), str(env), path)
    for warning in z.warnings:
        log.warning(f"--zoo: {warning}")
    log.info(
        f"RL-Zoo settings of {z.algo} on {z.entry} ({z.source}): "
        f"{len(z.hyperparameters)} hyperparameter{'s' if len(z.hyperparameters) != 1 else ''}"
        + (f", {z.steps:,} steps" if z.steps else "")
    )
    out: dict[str, Any] = {"hyperparameters": dict(z.hyperparameters)}
    if z.env_kwargs:
        out["env_kwargs"] = dict(z.env_kwargs)
    if z.steps:
        out["steps"] = z.steps
    return out


def _preset_layer(
    base: dict[str, Any], algo: Any, env: Any, preset: str | None, has_file: bool
) -> dict[str, Any]:
    """The preset's run config keys: the one named (``preset``), the one a config file
    names (``has_file``, ``preset`` unset or auto), or the pair's own (auto); none for
    ``none``. Sets ``base["preset"]`` (and a missing ALGO/ENV) from the preset applied."""
    from tdlab import presets

    named = base.get("preset")
    if preset is None or (preset == presets.AUTO and has_file):
        preset = named  # a config file applies the preset it names, and only that one
    elif preset == presets.AUTO:
        found = presets.preset_for(str(algo), str(env)) if algo and env else None
        preset = found.name if found is not None else None
    if preset is None or preset == presets.NONE:
        base.pop("preset", None)
        return {}
    p = presets.get_preset(str(preset), None if algo is None else str(algo))
    base["preset"] = p.name
    if algo is None:
        base["algo"] = p.algo
    if env is None:
        base["env"] = p.env
    layer = p.run_config()
    del layer["algo"], layer["env"]
    return layer


def _preset_note(name: str) -> str:
    """The one line that says a run started from a preset (logged once the run exists, so
    that a bad input's error is never preceded by it)."""
    from tdlab.presets import get_preset

    p = get_preset(name)
    parts = [f"{p.steps:,} steps"] if p.steps else []
    if p.target_return is not None:
        parts.append(f"stop at an eval mean >= {p.target_return:g}")
    parts.append(f"{len(p.hyperparameters)} tuned hyperparameters")
    return (
        f"preset {p.name}: {', '.join(parts)} (`tdlab presets {p.name}` shows them; "
        f"--preset none for the library defaults)"
    )


def randomize_table(items: list[str] | dict[str, Any]) -> dict[str, str]:
    """``--randomize NAME=RANGE`` strings (or a dict) as a ``[randomize]`` table of range texts."""
    from tdlab.envs.randomize import parse_param

    if isinstance(items, dict):  # RunConfig checks and canonicalises the range texts
        return {str(k): str(v) for k, v in items.items()}
    return dict((name, str(dist)) for name, dist in map(parse_param, items))


def experiment_class(cfg: RunConfig) -> type[Experiment]:
    """:class:`Experiment`, :class:`tdlab.run.marl.MarlExperiment` for multi-agent runs,
    :class:`tdlab.run.games.GamesExperiment` for two-player game runs (alphazero), or
    :class:`tdlab.run.linear.LinearExperiment` for the linear learners."""
    from tdlab.run import games, linear, marl

    if games.is_games_config(cfg):
        return games.games_experiment_class(Experiment)  # type: ignore[no-any-return]
    if linear.is_linear_config(cfg):
        return linear.linear_experiment_class(Experiment)  # type: ignore[no-any-return]
    return marl.marl_experiment_class(Experiment) if marl.is_marl_config(cfg) else Experiment


# ---------------------------------------------------------------------- the experiment
#: The run config keys that say how long a run is (``--resume DIR --episodes N`` may raise
#: them for an :attr:`Experiment.extendable` run).
LENGTH_KEYS = ("steps", "episodes")


def _same_run_config(saved: Any, cfg: RunConfig, extendable: bool) -> bool:
    """Whether a checkpoint's ``run_config`` is the run's config: equal, or for an extendable
    run equal but for a length key that the config raised (an extension whose call was killed
    before its first checkpoint)."""
    now = json.loads(json.dumps(cfg.to_dict()))
    if saved == now:
        return True
    if not extendable or not isinstance(saved, dict) or saved.keys() != now.keys():
        return False
    for key in now:
        if saved[key] == now[key]:
            continue
        if key not in LENGTH_KEYS or saved[key] is None or now[key] is None:
            return False
        if now[key] < saved[key]:
            return False
    return True


class Experiment:
    """One run directory being trained: config, env, agent, files and schedules."""

    #: What the testing hook ``_stop_after_steps`` raises (subclasses raise it too).
    Interrupted = _Interrupted
    #: Whether ``--resume DIR --episodes N`` (or ``--steps N``) may lengthen a run, finished
    #: or not: only where nothing in training looks at the run's length, so that the longer
    #: run is exactly the one configured that long from the start. Game runs (AlphaZero) are;
    #: the others are not, since schedules such as DQN's exploration fraction scale with it.
    extendable = False

    def __init__(self, cfg: RunConfig, progress: bool | None) -> None:
        self.t0 = time.perf_counter()
        self.notes: list[str] = []  # logged once the run directory exists (not before an error)
        info = self._algo_info(cfg)
        self.family = info.family
        # Validate the hyperparameters before making the env (cheaper, clearer errors first).
        self._check_hyperparameters(cfg)
        if self.family == "bandit":
            if cfg.episodes is not None:
                raise ConfigError(
                    f"{cfg.algo} is a bandit algorithm and bandits have no episodes; give "
                    f"--steps N instead of --episodes."
                )
            for key, flag in (("eval_freq", "--eval-freq"), ("target_return", "--target-return")):
                if getattr(cfg, key) is not None:
                    raise ConfigError(
                        f"{flag} applies to episodic runs; a bandit run ({cfg.algo}) is scored "
                        f"by its reward per step in metrics.csv."
                    )
            if cfg.steps is None:
                cfg.steps = DEFAULT_BANDIT_STEPS
                self.notes.append(f"training {cfg.steps} steps (the default; set --steps N)")
        elif cfg.steps is None and cfg.episodes is None and self.family == "deep":
            cfg.steps = DEFAULT_DEEP_STEPS
            self.notes.append(f"training {cfg.steps} steps (the default; set --steps N)")
        elif cfg.steps is None and cfg.episodes is None:
            cfg.episodes = DEFAULT_EPISODES
            self.notes.append(
                f"training {cfg.episodes} episodes per run (the default; set --episodes N)"
            )
        if self.family == "prediction" and cfg.target_return is not None:
            raise ConfigError(
                f"{cfg.algo} learns the values of a fixed policy, so its returns do not improve; "
                f"--target-return applies to control algorithms."
            )
        self.env, self.agent = self._build(cfg)
        if cfg.steps is not None and hasattr(self.agent, "set_horizon"):
            self.agent.set_horizon(cfg.steps)  # schedules that span the run (epsilon, beta, lr)
        self.kind = getattr(self.agent, "kind", None) or (
            "bandit" if self.family == "bandit" else "episodic"
        )
        cfg.hyperparameters = self._resolved_hyperparameters(cfg)
        self.cfg = cfg
        self.can_eval = self.kind == "episodic" and self.family != "prediction"
        if self.family == "prediction" and cfg.eval_freq is not None:
            self.notes.append(
                f"{cfg.algo} evaluates a fixed policy, so there are no greedy evaluations; "
                f"summary.json's exact holds the error of its V against the true one"
            )
        self.eval_freq = cfg.eval_freq
        if self.eval_freq is None and cfg.target_return is not None:
            self.eval_freq = (
                max(1, cfg.steps // EVALS_PER_RUN)
                if cfg.steps is not None
                else DEFAULT_EVAL_FREQ_EPISODES_MODE
            )
            self.notes.append(
                f"evaluating every {self.eval_freq} steps for --target-return (set --eval-freq)"
            )
        self.state = HarnessState()
        self.dir = Path()
        self.metrics: Appender | None = None
        self.evalfile: Appender | None = None
        self._buffer: list[np.ndarray] = []
        self._written = 0
        self._last_flush = time.perf_counter()
        self._prior_wall = 0.0
        self._warned_truncation = False
        self.draw = True
        self.tb: Any = None
        show = sys.stderr.isatty() if progress is None else bool(progress)
        self.progress = RichProgress(f"{cfg.algo}") if show else NullProgress()

    # -- what a subclass (tdlab.run.marl.MarlExperiment) replaces ----------------------
    def _algo_info(self, cfg: RunConfig) -> Any:
        from tdlab.agents import algorithm_info

        return algorithm_info(cfg.algo)

    def _check_hyperparameters(self, cfg: RunConfig) -> None:
        from tdlab.agents import make_config

        make_config(cfg.algo, **cfg.hyperparameters)

    def _build(self, cfg: RunConfig) -> tuple[Any, Any]:
        """The env and the agent of the run."""
        from tdlab.agents import make_agent

        env = make_run_env(cfg)
        _check_env_fits(cfg, self.family, env)
        agent = make_agent(
            cfg.algo,
            env,
            runs=cfg.runs,
            seed=cfg.seed,
            batched=cfg.batched,
            **cfg.hyperparameters,
        )
        return env, agent

    def _resolved_hyperparameters(self, cfg: RunConfig) -> dict[str, Any]:
        return resolved_hyperparameters(cfg.algo, self.agent.config, cfg.hyperparameters)

    def _metrics_fields(self) -> tuple[str, ...]:
        return BANDIT_FIELDS if self.kind == "bandit" else EPISODE_FIELDS

    def _extra_meta(self) -> dict[str, Any]:
        """More of the harness's state for the checkpoint's meta (JSON)."""
        return {}

    def _load_extra_meta(self, meta: dict[str, Any]) -> None:
        """Restore what :meth:`_extra_meta` saved (on ``--resume``)."""

    @classmethod
    def _check_resumable(cls, cfg: RunConfig, run_dir: Path) -> None:
        """Raise one sentence if runs of ``cfg`` cannot be resumed at all."""

    # -- construction ---------------------------------------------------------------
    @classmethod
    def fresh(
        cls, cfg: RunConfig, run_dir: str | os.PathLike[str] | None, progress: bool | None
    ) -> Experiment:
        exp = cls(cfg, progress)
        exp.dir = _new_run_dir(run_dir, cfg)
        (exp.dir / "checkpoints").mkdir(exist_ok=True)
        (exp.dir / "plots").mkdir(exist_ok=True)
        atomic_write_text(exp.dir / "config.toml", cfg.to_toml())
        atomic_write_text(exp.dir / "metrics.csv", header(exp._metrics_fields()))
        atomic_write_text(exp.dir / "eval.csv", header(EVAL_FIELDS))
        exp._init_schedules()
        exp._open_files()
        for note in [f"run directory {exp.dir}", *exp.notes]:
            log.info(note)
        return exp

    @classmethod
    def resume(cls, run_dir: Path, explicit: dict[str, Any], progress: bool | None) -> Experiment:
        cfg_path = run_dir / "config.toml"
        if not run_dir.is_dir():
            raise ConfigError(f"cannot resume {run_dir}: no such run directory.")
        if not cfg_path.is_file():
            raise ConfigError(
                f"cannot resume {run_dir}: it is not a tdlab run directory (no config.toml)."
            )
        cfg = RunConfig.from_dict(read_config_file(cfg_path), source=str(cfg_path))
        klass = experiment_class(cfg)
        extend: dict[str, int] = {}
        for key, value in explicit.items():
            if key in LENGTH_KEYS and value is not None and getattr(cfg, key) != value:
                configured = getattr(cfg, key)
                if klass.extendable and configured is not None and value > configured:
                    extend[key] = int(value)
                    continue
                flag = "--" + key
                if klass.extendable:
                    raise ConfigError(
                        f"{run_dir} was configured with {key} = {configured!r}; --resume with "
                        f"{flag} extends a run, so give {flag} larger than {configured!r} "
                        f"(or drop it)."
                    )
                raise ConfigError(
                    f"{run_dir} was configured with {key} = {configured!r}, but {flag} gives "
                    f"{value!r}; a {cfg.algo} run cannot be lengthened on --resume (its "
                    f"schedules depend on the run's length), so drop {flag} or start a new run."
                )
            if value is not None and getattr(cfg, key) != value:
                flag = {"algo": "ALGO", "env": "ENV_ID"}.get(key, "--" + key.replace("_", "-"))
                raise ConfigError(
                    f"{run_dir} was configured with {key} = {getattr(cfg, key)!r}, but {flag} "
                    f"gives {value!r}; --resume continues a run as configured (drop {flag})."
                )
        klass._check_resumable(cfg, run_dir)
        last = run_dir / "checkpoints" / "last.npz"
        if not last.is_file():
            raise ConfigError(
                f"cannot resume {run_dir}: it has no checkpoint ({last}); the run stopped before "
                f"its first one, so start it again with --config {cfg_path}."
            )
        state, meta = load_checkpoint(last)
        saved = meta.get("run_config")
        if not _same_run_config(saved, cfg, klass.extendable):
            raise ConfigError(
                f"{cfg_path} differs from the config in {last} (it was edited after the run "
                f"started); restore it, or start a new run with --config."
            )
        exp = klass(cfg, progress)
        exp.dir = run_dir
        try:
            exp.agent.load_state_dict(state)
        except (KeyError, TypeError, ValueError, IndexError) as e:
            if isinstance(e, TdlabError):
                raise ConfigError(f"cannot resume from {last}: {e}") from e
            raise ConfigError(
                f"cannot resume from {last}: its state does not fit a {cfg.algo} agent "
                f"({type(e).__name__}: {e})."
            ) from e
        exp.state = HarnessState.from_dict(meta.get("harness", {}))
        exp._prior_wall = float(exp.state.wall_s)
        exp._load_extra_meta(meta)
        if extend:
            for key, value in extend.items():
                setattr(cfg, key, value)
            atomic_write_text(cfg_path, cfg.to_toml())
            log.info(f"extending {run_dir} to {', '.join(f'{k} = {v}' for k, v in extend.items())}")
        if (
            extend
            or (saved or {}).get("episodes") != cfg.episodes
            or (saved or {}).get("steps") != cfg.steps
        ):
            exp.state.done = False  # lengthened (now, or by a call killed before its checkpoint)
        exp._rewrite_files()
        exp._open_files()
        log.info(f"resuming {run_dir} at step {exp.agent.steps}")
        return exp

    def _init_schedules(self) -> None:
        cfg, st = self.cfg, self.state
        st.next_eval = self.eval_freq if self.can_eval and self.eval_freq else None
        if cfg.checkpoint_every is not None:
            st.next_ckpt_step = cfg.checkpoint_every
        elif cfg.steps is not None:
            st.next_ckpt_step = self._ckpt_every_steps()
        else:  # episodes mode: count finished episodes, over all runs
            st.next_ckpt_count = self._ckpt_every_count()

    def _ckpt_every_steps(self) -> int:
        if self.cfg.checkpoint_every is not None:
            return self.cfg.checkpoint_every
        assert self.cfg.steps is not None
        return max(1, math.ceil(self.cfg.steps / CHECKPOINTS_PER_RUN))

    def _ckpt_every_count(self) -> int:
        assert self.cfg.episodes is not None
        return max(1, math.ceil(self.cfg.runs * self.cfg.episodes / CHECKPOINTS_PER_RUN))

    def _open_files(self) -> None:
        self.metrics = Appender(self.dir / "metrics.csv")
        self.evalfile = Appender(self.dir / "eval.csv")
        self._written = self._rows_in_agent()

    def _rows_in_agent(self) -> int:
        return int(self.agent.steps) if self.kind == "bandit" else int(self.agent.log.count)

    def _rewrite_files(self) -> None:
        """Make metrics.csv and eval.csv hold exactly the checkpoint's rows (atomic rewrites)."""
        if self.kind == "bandit":
            c = self.agent.curves()
            text = header(BANDIT_FIELDS) + bandit_rows_text(
                c["step"], c["mean_reward"], c["optimal_fraction"]
            )
        else:
            text = header(EPISODE_FIELDS) + episode_rows_text(self.agent.log.array())
        atomic_write_text(self.dir / "metrics.csv", text)
        atomic_write_text(self.dir / "eval.csv", _eval_text(self.state.evals))

    def open_tensorboard(self) -> None:
        try:
            from torch.utils.tensorboard import SummaryWriter
        except (ModuleNotFoundError, ImportError) as e:
            from tdlab.errors import MissingDependencyError

            raise MissingDependencyError(
                "--tensorboard needs torch and the tensorboard package; install them with "
                "pip install 'tdlab[deep,tensorboard]' (metrics.csv is written without them)."
            ) from e
        self.tb = SummaryWriter(log_dir=str(self.dir / "tensorboard"))

    def _tb_rows(self, rows: np.ndarray) -> None:
        tb = self.tb
        for r in rows:
            tb.add_scalar("episode/return", float(r[3]), int(r[2]))
            tb.add_scalar("episode/length", float(r[4]), int(r[2]))
        stats = getattr(self.agent, "progress_stats", None) or {}
        for key, value in stats.items():
            tb.add_scalar(f"train/{key}", float(value), int(self.agent.steps))

    def close(self) -> None:
        if self.tb is not None:
            self.tb.close()
            self.tb = None
        self.progress.close()
        closer = getattr(getattr(self, "agent", None), "close", None)
        if closer is not None:
            closer()
        for f in (self.metrics, self.evalfile):
            if f is not None:
                f.close()

    # -- the loop ---------------------------------------------------------------------
    def run(self, stop_after: int | None = None) -> dict[str, Any]:
        cfg, agent = self.cfg, self.agent
        if self.kind == "bandit":
            assert cfg.steps is not None
            self.progress.start(cfg.steps, agent.steps, "steps")
        elif cfg.steps is not None:
            self.progress.start(cfg.steps, agent.steps, "steps")
        else:
            assert cfg.episodes is not None
            self.progress.start(cfg.runs * cfg.episodes, agent.log.count, "episodes")
        while not self._finished():
            if stop_after is not None and agent.steps >= stop_after:
                self._flush()
                raise _Interrupted
            self._chunk(stop_after)
            self._flush()
            self._between_chunks()
        self.progress.close()
        return self._finish()

    def _finished(self) -> bool:
        st, cfg, agent = self.state, self.cfg, self.agent
        if st.done or st.target_step is not None:
            return True
        if cfg.steps is not None:
            return agent.steps >= cfg.steps
        assert cfg.episodes is not None
        return bool(np.min(agent.episodes) >= cfg.episodes)

    def _chunk(self, stop_after: int | None) -> None:
        """Train up to the next evaluation or checkpoint point (or the end)."""
        st, cfg, agent = self.state, self.cfg, self.agent
        step_points = [p for p in (st.next_eval, st.next_ckpt_step, stop_after) if p is not None]
        from tdlab.tabular.core import TabularAgent

        if isinstance(agent, TabularAgent):
            # The compiled engine pauses exactly at the next evaluation or checkpoint and
            # reports whole chunks of episodes, instead of stopping after every episode.
            agent.learn(
                total_steps=cfg.steps,
                episodes=cfg.episodes,
                callback=self._episode_callback(None, None),
                until_step=min((p for p in step_points if p > agent.steps), default=None),
                until_count=st.next_ckpt_count if cfg.steps is None else None,
                callback_per_chunk=True,
            )
            return
        if cfg.steps is not None:
            upto = min([cfg.steps, *(p for p in step_points if p > agent.steps)])
            if self.kind == "bandit":
                agent.learn(total_steps=upto, callback=self._bandit_callback)
            else:
                agent.learn(total_steps=upto, callback=self._episode_callback(None, None))
            return
        stop_step = min(step_points) if step_points else None
        agent.learn(
            episodes=cfg.episodes,
            callback=self._episode_callback(stop_step, st.next_ckpt_count),
        )

    def _episode_callback(self, stop_step: int | None, stop_count: int | None) -> Any:
        buffer, progress = self._buffer, self.progress

        def callback(agent: Any, rows: np.ndarray) -> bool | None:
            if not rows.size:
                return None
            buffer.append(rows)
            progress.episodes(agent, rows)
            if time.perf_counter() - self._last_flush > FLUSH_EVERY_S:
                self._flush()
            if stop_step is not None and agent.steps >= stop_step:
                return False
            if stop_count is not None and agent.log.count >= stop_count:
                return False
            return None

        return callback

    def _bandit_callback(self, agent: Any, step: int) -> None:
        self.progress.steps(agent)
        if time.perf_counter() - self._last_flush > FLUSH_EVERY_S:
            self._flush()

    def _flush(self) -> None:
        """Append the rows finished since the last flush to metrics.csv."""
        assert self.metrics is not None
        self._last_flush = time.perf_counter()
        if self.kind == "bandit":
            n = int(self.agent.steps)
            if n > self._written:
                c = self.agent.curves()
                sl = slice(self._written, n)
                self.metrics.write(
                    bandit_rows_text(c["step"][sl], c["mean_reward"][sl], c["optimal_fraction"][sl])
                )
                self._written = n
            return
        if self._buffer:
            rows = np.concatenate(self._buffer)
            self._buffer.clear()
            self.metrics.write(episode_rows_text(rows))
            self._written += rows.shape[0]
            if self.tb is not None:
                self._tb_rows(rows)

    def _between_chunks(self) -> None:
        st, agent = self.state, self.agent
        ev = None
        if st.next_eval is not None and agent.steps >= st.next_eval:
            ev = self._evaluate()
            assert self.eval_freq is not None
            st.next_eval = (agent.steps // self.eval_freq + 1) * self.eval_freq
            target = self.cfg.target_return
            if target is not None and ev.mean >= target and st.target_step is None:
                st.target_step = int(agent.steps)
                st.target_train_s = float(agent.train_seconds)
                log.info(
                    f"target return {target:g} reached at step {agent.steps} "
                    f"(eval mean {ev.mean:.4g})"
                )
        due = ev is not None
        if st.next_ckpt_step is not None and agent.steps >= st.next_ckpt_step:
            every = self._ckpt_every_steps()
            st.next_ckpt_step = (agent.steps // every + 1) * every
            due = True
        if st.next_ckpt_count is not None and agent.log.count >= st.next_ckpt_count:
            every = self._ckpt_every_count()
            st.next_ckpt_count = (agent.log.count // every + 1) * every
            due = True
        if due:
            self._checkpoint(best=ev is not None and self._is_best(ev))

    # -- evaluation and checkpoints -----------------------------------------------------
    def _evaluate(self) -> EvalResult:
        cfg = self.cfg
        ev = evaluate_agent(
            self.agent,
            cfg.eval_episodes,
            cfg.seed,
            int(self.agent.steps),
            make_env=lambda: make_run_env(cfg),
        )
        row = ev.row()
        row["train_s"] = float(self.agent.train_seconds)
        if self.tb is not None:
            self.tb.add_scalar("eval/mean", row["mean"], row["step"])
            self.tb.add_scalar("eval/std", row["std"], row["step"])
        self.state.evals.append(row)
        self.state.eval_s += ev.seconds
        assert self.evalfile is not None
        if any("metrics" in e for e in self.state.evals):
            # The env reports episode metrics: eval.csv gains a column per key, so it is
            # rewritten whole (a few rows), as a multi-agent run's is.
            atomic_write_text(self.dir / "eval.csv", _eval_text(self.state.evals))
        else:
            self.evalfile.write(eval_rows_text([row]))
        if row["cut"] and not self._warned_truncation:
            # Only tdlab's own step cap is worth a warning; an env's time limit is a normal end.
            self._warned_truncation = True
            log.warning(
                f"{row['cut']} of {row['episodes']} evaluation episodes at step "
                f"{row['step']} did not end within {int(ev.lengths.max())} steps (a greedy "
                f"policy walking in circles); their returns are cut there"
            )
        return ev

    def _is_best(self, ev: EvalResult) -> bool:
        st = self.state
        if st.best_mean is None or ev.mean > st.best_mean:
            st.best_mean, st.best_step = ev.mean, int(ev.step)
            return True
        return False

    def _checkpoint(self, best: bool = False) -> None:
        if self._written != self._rows_in_agent():  # every finished row is on disk first
            raise RuntimeError(
                f"metrics.csv holds {self._written} rows but the agent has {self._rows_in_agent()}"
            )
        assert self.metrics is not None and self.evalfile is not None
        self.metrics.sync()
        self.evalfile.sync()
        self.state.wall_s = self._wall()
        meta = {
            "harness": dataclasses.asdict(self.state),
            "run_config": json.loads(json.dumps(self.cfg.to_dict())),
            "kind": self.kind,
            "tdlab_version": _version(),
            **self._extra_meta(),
        }
        data = checkpoint_bytes(self.agent.state_dict(), meta)
        atomic_write_bytes(self.dir / "checkpoints" / "last.npz", data)
        if best:
            atomic_write_bytes(self.dir / "checkpoints" / "best.npz", data)

    def _wall(self) -> float:
        return self._prior_wall + (time.perf_counter() - self.t0)

    # -- the end ------------------------------------------------------------------------
    def _finish(self) -> dict[str, Any]:
        st, agent = self.state, self.agent
        final = None
        if self.can_eval:
            if not st.evals or st.evals[-1]["step"] != agent.steps:
                ev = self._evaluate()
                best = self._is_best(ev)
            else:
                best = st.best_step == st.evals[-1]["step"]
            final = st.evals[-1]
        else:
            best = False
        st.done = True
        self._checkpoint(best=best)
        dp = _dp_solution(agent, self.family)
        plots = self._plots(dp) if self.draw else {}
        summary = self._summary(final, dp, plots)
        atomic_write_text(self.dir / "summary.json", json.dumps(jsonable(summary), indent=2) + "\n")
        return summary

    def _plots(self, dp: Any) -> dict[str, str]:
        from tdlab.run import plotting

        cfg, agent, out = self.cfg, self.agent, self.dir / "plots"
        title = f"{cfg.algo} on {cfg.env}"
        made: dict[str, str] = {}
        jobs = [
            (
                "learning_curve",
                lambda: plotting.agent_learning_curve(
                    agent, self.kind, cfg.algo, cfg.env, out / "learning_curve.png"
                ),
            ),
            (
                "value_map",
                lambda: plotting.agent_value_map(
                    agent, dp, title, out / "value_map.png", self.family == "prediction"
                ),
            ),
            ("epsilon", lambda: plotting.agent_epsilon(agent, self.kind, out / "epsilon.png")),
        ]
        for name, job in jobs:
            try:
                path = job()
            except Exception as e:  # a picture must never cost a finished run its summary
                log.warning(f"could not draw plots/{name}.png: {type(e).__name__}: {e}")
                continue
            if path is not None:
                made[name] = str(path)
        return made

    def _summary(
        self, final: dict[str, Any] | None, dp: Any, plots: dict[str, str]
    ) -> dict[str, Any]:
        cfg, st, agent = self.cfg, self.state, self.agent
        episodes = None if self.kind == "bandit" else int(np.sum(agent.episodes))
        limit = time_limit_of(self.env)
        out: dict[str, Any] = {
            "algo": cfg.algo,
            "env": cfg.env,
            "env_kwargs": cfg.env_kwargs,
            "hyperparameters": cfg.hyperparameters,
            "seed": cfg.seed,
            "runs": cfg.runs,
            "steps": int(agent.steps),
            "episodes": episodes,
            "episodes_per_run": None if episodes is None else episodes / cfg.runs,
            "time_limit": limit,
            "train_truncated": None
            if episodes is None
            else training_truncations(agent.log.array(), limit),
            "wall_s": self._wall(),
            "train_s": float(agent.train_seconds),
            "eval_s": float(st.eval_s),
            "final_eval": None
            if final is None
            else {
                "mean": final["mean"],
                "std": final["std"],
                "episodes": final["episodes"],
                "truncated": final["truncated"],
                "cut": final.get("cut", 0),
                "step": final["step"],
                # The env's episode metrics (info["metrics"]), when it reports any.
                **{k: final[k] for k in ("metrics", "metrics_std") if k in final},
            },
            "best_eval": None
            if st.best_step is None
            else {"step": st.best_step, "mean": st.best_mean},
            "evaluations": len(st.evals),
            "target_return": cfg.target_return,
            "time_to_target_s": st.target_train_s,
            "steps_to_target": st.target_step,
            "exact": None
            if self.kind != "episodic"
            else _exact_prediction(agent, dp)
            if self.family == "prediction"
            else _exact(agent, dp),
            "run_dir": str(self.dir),
            "checkpoint": str(self.dir / "checkpoints" / "last.npz"),
            "plots": plots,
        }
        if self.kind == "bandit":
            out["bandit"] = _bandit_numbers(agent)
        return out


# ---------------------------------------------------------------------- helpers
def _eval_text(evals: list[dict[str, Any]]) -> str:
    """eval.csv: step, mean, std, episodes, then the mean of each episode metric the env reports."""
    from tdlab.run.marl import eval_text

    return eval_text(evals)


def training_truncations(rows: np.ndarray, limit: int | None) -> int:
    """How many finished training episodes ran into the time limit ``limit``.

    An episode that reached ``limit`` steps was stopped by the ``TimeLimit`` unless its
    last step also happened to end the MDP; the episode log does not keep that flag,
    so such a rare episode is counted too (an upper bound that is exact whenever no
    episode terminates on exactly its ``limit``-th step). With no limit, 0.

    Args:
        rows: the episode log, shape ``(n, 6)`` (run, episode, step, return, length, wall_s).
        limit: the env's ``max_episode_steps``, or None.

    >>> rows = np.array([[0, 0, 5, -5.0, 5, 0.0], [0, 1, 105, -100.0, 100, 0.0]])
    >>> training_truncations(rows, 100), training_truncations(rows, None)
    (1, 0)
    """
    if limit is None or rows.shape[0] == 0:
        return 0
    return int(np.count_nonzero(rows[:, 4] >= limit))


def _check_env_fits(cfg: RunConfig, family: str, env: Any) -> None:
    from tdlab.envs.bandit import BanditEnv

    if family != "bandit" and isinstance(getattr(env, "unwrapped", env), BanditEnv):
        raise ConfigError(
            f"{cfg.env} is a bandit (one state, no episodes); train a bandit algorithm on it "
            f"(epsilon-greedy, ucb, thompson, gradient-bandit), not {cfg.algo}."
        )


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9.-]+", "-", text).strip("-") or "env"


def _new_run_dir(run_dir: str | os.PathLike[str] | None, cfg: RunConfig) -> Path:
    if run_dir is None:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        base = Path("runs") / f"{cfg.algo}_{_slug(cfg.env)}_{stamp}"
        path, k = base, 1
        while path.exists():
            k += 1
            path = base.with_name(f"{base.name}-{k}")
    else:
        path = Path(run_dir)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"--run-dir {path} is a file; give a new or empty folder.")
    if path.is_dir() and any(path.iterdir()):
        if (path / "config.toml").exists():
            raise ConfigError(
                f"{path} already holds a run; continue it with --resume {path}, or choose "
                f"another --run-dir."
            )
        raise ConfigError(f"--run-dir {path} is not empty; give a new or empty folder.")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ConfigError(f"cannot create the run directory {path}: {e.strerror or e}.") from e
    return path


def _dp_solution(agent: Any, family: str = "control") -> Any:
    """The DP optimum of the agent's finite env at its gamma (None without a model).

    For a prediction method, the exact values ``V^pi`` of the policy it evaluates instead.
    """
    mdp = getattr(agent, "mdp", None)
    if mdp is None:
        return None
    from tdlab.mdp import solve
    from tdlab.mdp.solvers import evaluate_policy

    try:
        model = mdp.with_gamma(agent.gamma)
        if family == "prediction":
            probs = getattr(getattr(agent.algo, "policy", None), "probs", None)
            return None if probs is None else evaluate_policy(model, probs)
        try:
            return solve(model, "policy-iteration")
        except (MDPError, ConfigError):
            return solve(model, "value-iteration")
    except (MDPError, ConfigError) as e:
        log.info(f"no DP optimum for this env at gamma {agent.gamma:g}: {e}")
        return None


def _exact(agent: Any, dp: Any) -> dict[str, Any] | None:
    """Greedy start values by DP (per run: mean, optimal count) against the optimal start value."""
    if dp is None or not hasattr(agent, "exact_greedy_values"):
        return None
    try:
        values = agent.exact_greedy_values()
    except (MDPError, ConfigError, NotImplementedError, AttributeError):
        return None
    if values is None:
        return None
    from tdlab.tabular.core import time_limit

    mdp = agent.mdp
    optimal = float(mdp.start @ dp.V)
    values = np.asarray(values, dtype=float)
    finite = values[np.isfinite(values)]
    tol = 1e-6 * max(1.0, abs(optimal))
    return {
        "gamma": float(agent.gamma),
        "optimal_start_value": optimal,
        "greedy_start_value": float(finite.mean()) if finite.size else None,
        "runs_optimal": int(np.sum(np.abs(values - optimal) <= tol)),
        "runs_improper": int(np.sum(~np.isfinite(values))),
        "time_limit": time_limit(agent.env),
    }


def _exact_prediction(agent: Any, dp: Any) -> dict[str, Any] | None:
    """How far the learned V is from the true ``V^pi`` (by DP) of the evaluated policy."""
    values = getattr(getattr(agent, "algo", None), "values", None)
    if dp is None or values is None:
        return None
    V = np.asarray(values(), dtype=float)
    live = ~agent.mdp.terminal
    err = np.sqrt(np.mean((V[:, live] - dp.V[live]) ** 2, axis=1))
    return {
        "gamma": float(agent.gamma),
        "true_start_value": float(agent.mdp.start @ dp.V),
        "estimated_start_value": float(np.mean(V @ agent.mdp.start)),
        "rms_error": float(np.mean(err)),
        "rms_error_note": "root-mean-square error of V over non-terminal states, mean over runs",
    }


def _bandit_numbers(agent: Any) -> dict[str, Any]:
    c = agent.curves()
    T = int(c["step"].size)
    tail = slice(max(0, T - max(1, T // 10)), T)
    opt = c["optimal_fraction"]
    return {
        "mean_reward": float(np.mean(c["mean_reward"])) if T else None,
        "final_mean_reward": float(np.mean(c["mean_reward"][tail])) if T else None,
        "final_optimal_fraction": float(np.mean(opt[tail]))
        if T and np.isfinite(opt).all()
        else None,
        "regret": float(c["regret"][-1]) if T and np.isfinite(c["regret"][-1]) else None,
        "last_fraction": "final_* average the last 10% of steps",
    }


def _version() -> str:
    from tdlab import __version__

    return __version__


def load_run(
    run_dir: str | os.PathLike[str], checkpoint: str = "last"
) -> tuple[RunConfig, Any, dict[str, Any]]:
    """Rebuild the agent of a run directory from a checkpoint: ``(config, agent, meta)``.

    Args:
        run_dir: the run directory.
        checkpoint: ``"last"`` or ``"best"``.
    """
    from tdlab.agents import make_agent

    p = Path(run_dir)
    cfg_path = p / "config.toml"
    if not cfg_path.is_file():
        raise ConfigError(f"{p} is not a tdlab run directory (it has no config.toml).")
    cfg = RunConfig.from_dict(read_config_file(cfg_path), source=str(cfg_path))
    path = p / "checkpoints" / f"{checkpoint}.npz"
    if not path.is_file():
        extra = " (best.npz exists only for runs with evaluations)" if checkpoint == "best" else ""
        raise ConfigError(f"{p} has no checkpoint {path}{extra}.")
    state, meta = load_checkpoint(path)
    env = make_run_env(cfg)
    agent = make_agent(
        cfg.algo, env, runs=cfg.runs, seed=cfg.seed, batched=cfg.batched, **cfg.hyperparameters
    )
    try:
        agent.load_state_dict(state)
    except (KeyError, TypeError, ValueError, IndexError) as e:
        raise ConfigError(f"cannot load {path} into a {cfg.algo} agent: {e}") from e
    return cfg, agent, meta


def evaluate_run(
    run_dir: str | os.PathLike[str],
    episodes: int | None = None,
    checkpoint: str = "last",
    seed: int | None = None,
) -> dict[str, Any]:
    """Score a saved run's greedy policies: ``episodes`` per run (default: the run's eval_episodes).

    With the defaults this reproduces the run's final evaluation exactly
    (same seed, same step).
    """
    from tdlab.run import games, linear, marl

    p = Path(run_dir)
    if (p / "config.toml").is_file():
        mcfg = RunConfig.from_dict(read_config_file(p / "config.toml"))
        if games.is_games_config(mcfg):
            return games.evaluate_run(p, episodes, checkpoint, seed)
        if linear.is_linear_config(mcfg):
            return linear.evaluate_run(p, mcfg, checkpoint, episodes, seed)
        if marl.is_marl_config(mcfg):
            path = p / "checkpoints" / f"{checkpoint}.npz"
            if not path.is_file():
                raise ConfigError(f"{p} has no checkpoint {path} (iql runs write none).")
            state, _ = load_checkpoint(path)
            n = mcfg.eval_episodes if episodes is None else episodes
            if isinstance(n, bool) or not isinstance(n, int) or n < 1:
                raise ConfigError(f"--episodes must be a positive integer, got {n!r}.")
            return marl.evaluate_run(
                mcfg, state, run_dir, n, checkpoint, mcfg.seed if seed is None else seed
            )
    cfg, agent, meta = load_run(run_dir, checkpoint)
    kind = getattr(agent, "kind", None) or meta.get("kind", "episodic")
    if kind == "bandit":
        raise ConfigError(
            f"{run_dir} is a bandit run; it has no episodes to evaluate (its metrics.csv holds "
            f"the reward per step)."
        )
    n = cfg.eval_episodes if episodes is None else episodes
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ConfigError(f"--episodes must be a positive integer, got {n!r}.")
    ev = evaluate_agent(
        agent,
        n,
        cfg.seed if seed is None else seed,
        int(agent.steps),
        make_env=lambda: make_run_env(cfg),
    )
    return {
        "run_dir": str(run_dir),
        "algo": cfg.algo,
        "env": cfg.env,
        "checkpoint": checkpoint,
        "step": int(agent.steps),
        "runs": cfg.runs,
        "episodes_per_run": n,
        **{k: v for k, v in ev.row().items() if k != "step"},
        "run_means": ev.run_means().tolist(),
        "eval_s": ev.seconds,
    }
