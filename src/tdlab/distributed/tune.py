"""``tdlab tune``: hyperparameter optimisation with pruning, on Optuna locally or Ray Tune on a cluster.

Every trial draws hyperparameters from the search space and trains one agent
per seed (``seeds``, default 2: the same seeds for every trial, so trials are
compared on common random numbers). Training is cut into ``evals`` equal
chunks; after each, every agent is evaluated (``eval_episodes`` greedy
episodes, :func:`tdlab.run.evaluate.evaluate_agent`) and the mean return over
the seeds is reported as the trial's intermediate value. A trial whose value
falls below the median of earlier trials at the same point is pruned
(Optuna's MedianPruner; on Ray, Tune's MedianStoppingRule). The score of a
finished trial is its last value: the mean greedy return after all training.

Locally the study runs on Optuna's TPE sampler and is stored in
``OUT_DIR/study.db`` (SQLite), so running the same command again continues it
up to ``trials`` finished trials. With ``ray_address`` the trials are Ray Tune
trials (one CPU each, Optuna's sampler through ``OptunaSearch`` when Optuna is
installed, Tune's random search otherwise), results under ``OUT_DIR/ray_results``.

The output folder::

    best.toml    the best trial's run config: tdlab train --config OUT_DIR/best.toml
    trials.csv   one row per trial: number, state, value, the sampled values, evals, seconds
    tune.json    the summary: best value and parameters, counts of complete/pruned/failed

The default space per algorithm family is :data:`DEFAULT_SPACES` (keys the
algorithm does not have are left out); ``space`` (``--space FILE.toml``)
replaces it, in the format of a random sweep's ``[sweep.space]``.
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import io
import json
import logging
import math
import os
import re
import sys
import time
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from tdlab.distributed.space import Dimension, apply, format_value, parse_dimension, parse_space
from tdlab.errors import ConfigError, MissingDependencyError, TdlabError
from tdlab.run.config import RunConfig, read_config_file, tomllib
from tdlab.run.files import atomic_write_text, jsonable

log = logging.getLogger("tdlab.run.tune")  # under tdlab.run: the CLI shows its notes

#: Default search spaces (the ``[sweep.space]`` format), by algorithm or family.
DEFAULT_SPACES: dict[str, dict[str, Any]] = {
    "control": {
        "alpha": {"low": 0.01, "high": 1.0, "log": True},
        "epsilon": {"low": 0.01, "high": 0.3, "log": True},
        "n": {"choices": [1, 2, 4, 8]},
        "lam": {"low": 0.0, "high": 0.99},
        "planning_steps": {"low": 0, "high": 50, "int": True},
    },
    "dqn": {
        "learning_rate": {"low": 1e-5, "high": 1e-2, "log": True},
        "batch_size": {"choices": [32, 64, 128]},
        "train_freq": {"choices": [1, 4, 8]},
        "gradient_steps": {"low": 1, "high": 4, "int": True},
        "target_update_interval": {"choices": [250, 1000, 5000]},
        "exploration_fraction": {"low": 0.05, "high": 0.5},
        "net_arch": {"choices": [[64, 64], [128, 128], [256, 256]]},
    },
    "sac": {
        "learning_rate": {"low": 1e-5, "high": 3e-3, "log": True},
        "batch_size": {"choices": [64, 128, 256]},
        "tau": {"low": 0.001, "high": 0.05, "log": True},
        "gamma": {"choices": [0.95, 0.98, 0.99, 0.995]},
        "net_arch": {"choices": [[64, 64], [256, 256]]},
    },
    "fqi": {
        "iterations": {"low": 10, "high": 100, "int": True},
        "n_estimators": {"choices": [25, 50, 100]},
        "min_samples_leaf": {"low": 1, "high": 10, "int": True},
    },
    # Other deep agents (a2c, ppo, reinforce, ...): the fields they have of these.
    "deep": {
        "learning_rate": {"low": 1e-5, "high": 1e-2, "log": True},
        "gamma": {"choices": [0.95, 0.98, 0.99, 0.995]},
        "ent_coef": {"low": 1e-8, "high": 0.1, "log": True},
        "n_steps": {"choices": [8, 32, 128, 512]},
        "net_arch": {"choices": [[64, 64], [128, 128]]},
    },
}
DEFAULT_TRIALS = 20
DEFAULT_SEEDS = 2
DEFAULT_EVALS = 5
METRIC = "mean_return"


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9.-]+", "-", text).strip("-") or "env"


class _Pruned(Exception):
    """Raised inside an objective when the pruner stops a trial."""


def import_optuna() -> Any:
    """``import optuna``, or one sentence telling how to install it."""
    try:
        import optuna
    except ImportError as e:
        raise MissingDependencyError(
            "tdlab tune needs Optuna, which is not installed; install it with "
            "pip install 'tdlab[tune]'."
        ) from e
    return optuna


# ---------------------------------------------------------------------- the space
def default_space(algo: str) -> dict[str, Dimension]:
    """The default search space of ``algo``: its family's, limited to the fields it has."""
    from tdlab.agents import algorithm_info, config_class

    info = algorithm_info(algo)
    table = DEFAULT_SPACES.get(algo) or DEFAULT_SPACES.get(info.family)
    if table is None:
        raise ConfigError(
            f"tdlab tune has no default search space for {algo}; give --space FILE.toml."
        )
    fields = {f.name for f in dataclasses.fields(config_class(algo))}
    return {
        k: parse_dimension(k, v, f"the default space of {algo}", "space")
        for k, v in table.items()
        if k in fields
    }


def read_space(space: str | os.PathLike[str] | Mapping[str, Any]) -> dict[str, Dimension]:
    """A search space from a TOML file (a ``[space]`` table, or the dimensions at the top) or dict."""
    if isinstance(space, Mapping):
        table, source = space, "the search space"
    else:
        p = Path(space)
        source = f"space file {p}"
        try:
            table = tomllib.loads(p.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ConfigError(f"{source} does not exist.") from None
        except (OSError, UnicodeDecodeError) as e:
            raise ConfigError(f"cannot read {source}: {getattr(e, 'strerror', None) or e}.") from e
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"{source} is not valid TOML: {e}.") from e
    if "space" in table and isinstance(table["space"], Mapping):
        table = table["space"]
    elif "sweep" in table and isinstance(table["sweep"], Mapping) and "space" in table["sweep"]:
        table = table["sweep"]["space"]  # a random sweep's file works too
    return parse_space(table, source, "space")


def _check_space(base: RunConfig, dims: Mapping[str, Dimension]) -> None:
    """Each dimension's extremes (one at a time) must make a valid config: names and ranges."""
    from tdlab.agents import make_config
    from tdlab.run.envs import make_env

    for key, d in dims.items():
        ends = list(d.choices) if d.choices is not None else [d.low, d.high]
        for value in ends:
            if d.integer and value is not None:
                value = int(value)
            where = f"search space {key} = {format_value(value)}"
            try:
                cfg = RunConfig.from_dict(apply(base.to_dict(), {key: value}), source=where)
                make_config(cfg.algo, **cfg.hyperparameters)
                if key.startswith("env."):
                    make_env(cfg.env, cfg.env_kwargs).close()
            except TdlabError as e:
                raise type(e)(f"{where}: {e}") from e


# ---------------------------------------------------------------------- one trial
def score(
    base: RunConfig,
    params: Mapping[str, Any],
    seeds: list[int],
    evals: int,
    report: Callable[[int, float, int], bool] | None = None,
) -> float:
    """Train one agent per seed with ``params`` in ``evals`` chunks; return the final mean return.

    After chunk ``k`` (1-based), ``report(k, mean_return, steps)`` is called
    with the greedy return averaged over the seeds; if it returns True the
    trial is pruned (:class:`_Pruned` is raised).
    """
    from tdlab.agents import make_agent
    from tdlab.run.envs import make_env
    from tdlab.run.evaluate import evaluate_agent

    cfg = RunConfig.from_dict(apply(base.to_dict(), params))
    agents: list[Any] = []
    envs: list[Any] = []
    try:
        for s in seeds:
            env = make_env(cfg.env, cfg.env_kwargs)
            envs.append(env)
            agent = make_agent(
                cfg.algo, env, runs=cfg.runs, seed=s, batched=cfg.batched, **cfg.hyperparameters
            )
            if cfg.steps is not None and hasattr(agent, "set_horizon"):
                agent.set_horizon(cfg.steps)
            agents.append(agent)
        value = math.nan
        for k in range(1, evals + 1):
            means = []
            for s, agent in zip(seeds, agents, strict=True):
                if cfg.steps is not None:
                    agent.learn(total_steps=math.ceil(cfg.steps * k / evals))
                else:
                    assert cfg.episodes is not None
                    agent.learn(episodes=math.ceil(cfg.episodes * k / evals))
                ev = evaluate_agent(
                    agent,
                    cfg.eval_episodes,
                    s,
                    int(agent.steps),
                    make_env=lambda: make_env(cfg.env, cfg.env_kwargs),
                )
                means.append(ev.mean)
            value = float(sum(means) / len(means))
            steps = int(sum(int(a.steps) for a in agents) / len(agents))
            if report is not None and report(k, value, steps):
                raise _Pruned
        return value
    finally:
        for a in agents:
            close = getattr(a, "close", None)
            if close is not None:
                close()
        for e in envs:
            e.close()


# ---------------------------------------------------------------------- the study
def tune(
    algo: str | None = None,
    env_id: str | None = None,
    *,
    trials: int = DEFAULT_TRIALS,
    seeds: int = DEFAULT_SEEDS,
    steps: int | None = None,
    episodes: int | None = None,
    evals: int = DEFAULT_EVALS,
    eval_episodes: int | None = None,
    space: str | os.PathLike[str] | Mapping[str, Any] | None = None,
    config: str | os.PathLike[str] | dict[str, Any] | None = None,
    overrides: list[str] | None = None,
    out_dir: str | os.PathLike[str] | None = None,
    sampler_seed: int = 0,
    ray_address: str | None = None,
    workers: int | None = None,
) -> dict[str, Any]:
    """Search hyperparameters of ``algo`` on ``env_id``; write best.toml and trials.csv.

    Args:
        algo: the algorithm (or ``algo`` in ``config``).
        env_id: the env id (or ``env`` in ``config``).
        trials: trials to finish (complete or pruned), counting those of an earlier run
            of the same study in ``out_dir``.
        seeds: agents (seeds ``base, base + 1, ...``) trained and scored per trial.
        steps: training steps per agent (exclusive with ``episodes``).
        episodes: training episodes per agent (default as ``tdlab train``).
        evals: evaluations per trial, the points where it can be pruned.
        eval_episodes: greedy episodes per evaluation (default 10).
        space: a search space (file or dict) replacing the default one.
        config: a base run config (file or dict): env kwargs, fixed hyperparameters.
        overrides: ``--set`` items applied to the base config.
        out_dir: where to write (default ``tunes/ALGO_ENV``).
        sampler_seed: seed of the sampler.
        ray_address: run on Ray Tune at this address (``local`` for a local instance).
        workers: CPUs of a local Ray instance (default: the CPU count).

    Returns:
        The summary written to tune.json.
    """
    from tdlab.agents import algorithm_info
    from tdlab.run.config import DEFAULT_DEEP_STEPS, DEFAULT_EPISODES
    from tdlab.run.harness import resolve_config

    if ray_address is None:
        import_optuna()  # before any work: a missing extra is the first thing to say
    for name, value, low in (("--trials", trials, 1), ("--seeds", seeds, 1), ("--evals", evals, 1)):
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise ConfigError(f"{name} must be a positive integer, got {value!r}.")
    explicit = {
        "algo": algo,
        "env": env_id,
        "steps": steps,
        "episodes": episodes,
        "eval_episodes": eval_episodes,
    }
    if algo is None or env_id is None:
        given = (
            {}
            if config is None
            else (dict(config) if isinstance(config, Mapping) else read_config_file(Path(config)))
        )
        for key, arg in (("algo", "ALGO"), ("env", "ENV_ID")):
            if explicit[key] is None and key not in given:
                raise ConfigError(
                    f"tune needs {arg} (e.g. tdlab tune q-learning tdlab/CliffWalking-v0 --trials 20), "
                    f"or {key} in --config FILE."
                )
    base = resolve_config(explicit, config, overrides or [])
    info = algorithm_info(base.algo)
    if info.family in ("prediction", "bandit"):
        what = (
            "learns the values of a fixed policy, so it has no return to improve"
            if info.family == "prediction"
            else "is a bandit algorithm, scored by reward per step rather than greedy returns"
        )
        raise ConfigError(
            f"tdlab tune scores greedy evaluation returns, and {base.algo} {what}; sweep it with "
            f"tdlab sweep instead."
        )
    defaulted = base.steps is None and base.episodes is None
    if defaulted:
        if info.family == "deep":
            base.steps = DEFAULT_DEEP_STEPS
        else:
            base.episodes = DEFAULT_EPISODES
    dims = read_space(space) if space is not None else default_space(base.algo)
    if not dims:
        raise ConfigError(f"the search space of {base.algo} is empty; give --space FILE.toml.")
    _check_space(base, dims)
    if defaulted:  # said only once the input is known to be good
        log.info(
            f"training {base.steps or base.episodes} {'steps' if base.steps else 'episodes'} "
            f"per agent (the default; set --steps or --episodes)"
        )
    seed_list = list(range(base.seed, base.seed + seeds))
    out = Path(out_dir) if out_dir is not None else Path("tunes") / f"{base.algo}_{_slug(base.env)}"
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out} is a file; give a folder.")
    out.mkdir(parents=True, exist_ok=True)
    out = out.resolve()
    t0 = time.perf_counter()
    job = _Job(base, dims, seed_list, evals, trials, out)
    if ray_address is None:
        rows, best = _tune_optuna(job, sampler_seed)
        engine = "optuna"
    else:
        rows, best = _tune_ray(job, sampler_seed, ray_address, workers)
        engine = "ray-tune"
    return job.finish(rows, best, engine, time.perf_counter() - t0)


@dataclasses.dataclass
class _Job:
    base: RunConfig
    dims: dict[str, Dimension]
    seeds: list[int]
    evals: int
    trials: int
    out: Path

    def write_trials(self, rows: list[dict[str, Any]]) -> None:
        header = ["number", "state", "value", *self.dims, "evals", "seconds"]
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            cells = []
            for k in header:
                v = r["params"].get(k) if k in self.dims else r.get(k)
                if v is None or (isinstance(v, float) and not math.isfinite(v)):
                    cells.append("")
                elif k in self.dims:
                    cells.append(format_value(v))
                else:
                    cells.append(repr(v) if isinstance(v, float) else str(v))
            w.writerow(cells)
        atomic_write_text(self.out / "trials.csv", buf.getvalue())

    def best_config(self, params: Mapping[str, Any]) -> RunConfig:
        return RunConfig.from_dict(apply(self.base.to_dict(), params))

    def finish(
        self, rows: list[dict[str, Any]], best: dict[str, Any] | None, engine: str, wall_s: float
    ) -> dict[str, Any]:
        self.write_trials(rows)
        states = [r["state"] for r in rows]
        files = {"trials_csv": str(self.out / "trials.csv")}
        if best is not None:
            cfg = self.best_config(best["params"])
            head = (
                f"# Best of {len(rows)} trials of tdlab tune ({engine}): mean greedy return "
                f"{best['value']:.6g} over seeds {self.seeds} (trial {best['number']}).\n"
            )
            atomic_write_text(self.out / "best.toml", head + cfg.to_toml())
            files["best_toml"] = str(self.out / "best.toml")
        summary = {
            "algo": self.base.algo,
            "env": self.base.env,
            "engine": engine,
            "out_dir": str(self.out),
            "trials": len(rows),
            "complete": states.count("complete"),
            "pruned": states.count("pruned"),
            "failed": states.count("failed"),
            "seeds": self.seeds,
            "evals": self.evals,
            "steps": self.base.steps,
            "episodes": self.base.episodes,
            "space": {k: d.describe() for k, d in self.dims.items()},
            "best": best,
            "wall_s": wall_s,
            "files": files,
        }
        if any(r["state"] == "failed" for r in rows):
            summary["errors"] = [
                {"number": r["number"], "error": r.get("error")}
                for r in rows
                if r["state"] == "failed"
            ][:10]
        atomic_write_text(self.out / "tune.json", json.dumps(jsonable(summary), indent=2) + "\n")
        return summary


# ---------------------------------------------------------------------- Optuna
def _encode(d: Dimension) -> tuple[list[Any], bool]:
    """Categorical choices Optuna can store (None, bool, int, float, str): lists go as JSON."""
    plain = all(c is None or isinstance(c, (bool, int, float, str)) for c in d.choices or ())
    if plain:
        return list(d.choices or ()), False
    return [json.dumps(c) for c in d.choices or ()], True


def _suggest(trial: Any, dims: Mapping[str, Dimension]) -> dict[str, Any]:
    params: dict[str, Any] = {}
    for key, d in dims.items():
        if d.choices is not None:
            choices, encoded = _encode(d)
            v = trial.suggest_categorical(key, choices)
            params[key] = json.loads(v) if encoded else v
        elif d.integer:
            params[key] = trial.suggest_int(key, int(d.low or 0), int(d.high or 0), log=d.log)
        else:
            params[key] = trial.suggest_float(key, float(d.low or 0), float(d.high or 0), log=d.log)
    return params


def _tune_optuna(
    job: _Job, sampler_seed: int
) -> tuple[list[dict[str, Any]], dict[str, Any] | None]:
    optuna = import_optuna()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = f"sqlite:///{job.out / 'study.db'}"
    try:
        study = optuna.create_study(
            study_name="tdlab-tune",
            storage=storage,
            load_if_exists=True,
            direction="maximize",
            sampler=optuna.samplers.TPESampler(seed=sampler_seed),
            pruner=optuna.pruners.MedianPruner(n_startup_trials=3, n_warmup_steps=0),
        )
    except Exception as e:  # a study.db of another tool or version
        raise ConfigError(
            f"cannot open the study {job.out / 'study.db'}: {e}; give another --out."
        ) from e
    signature = json.dumps(
        jsonable(
            {
                "base": job.base.to_dict(),
                "space": {k: d.describe() for k, d in job.dims.items()},
                "seeds": job.seeds,
                "evals": job.evals,
            }
        ),
        sort_keys=True,
    )
    saved = study.user_attrs.get("signature")
    if saved is not None and saved != signature:
        raise ConfigError(
            f"{job.out} holds a study of another algorithm, env, space or seeds; give another "
            f"--out (or delete {job.out / 'study.db'})."
        )
    study.set_user_attr("signature", signature)
    TS = optuna.trial.TrialState
    done = sum(1 for t in study.trials if t.state in (TS.COMPLETE, TS.PRUNED))
    remaining = max(0, job.trials - done)
    if done:
        log.info(f"continuing the study in {job.out}: {done} trials finished before")

    def objective(trial: Any) -> float:
        params = _suggest(trial, job.dims)
        trial.set_user_attr("params", jsonable(params))

        def report(k: int, value: float, steps: int) -> bool:
            trial.report(value, k)
            trial.set_user_attr("evals", k)
            return bool(trial.should_prune())

        try:
            return score(job.base, params, job.seeds, job.evals, report)
        except _Pruned:
            raise optuna.TrialPruned() from None
        except (TdlabError, FloatingPointError) as e:
            trial.set_user_attr("error", str(e).splitlines()[0] if str(e) else type(e).__name__)
            raise

    def after(study: Any, frozen: Any) -> None:
        rows = _optuna_rows(optuna, study)
        job.write_trials(rows)
        r = next(r for r in rows if r["number"] == frozen.number)
        value = "" if r["value"] is None else f" {r['value']:.4g}"
        log.info(
            f"trial {frozen.number} {r['state']}{value} after {r['evals']} evals: "
            + " ".join(f"{k}={format_value(v)}" for k, v in r["params"].items())
        )

    if remaining:
        study.optimize(
            objective, n_trials=remaining, catch=(TdlabError, FloatingPointError), callbacks=[after]
        )
    rows = _optuna_rows(optuna, study)
    complete = [r for r in rows if r["state"] == "complete" and r["value"] is not None]
    best = max(complete, key=lambda r: r["value"]) if complete else None
    return rows, (None if best is None else {k: best[k] for k in ("number", "value", "params")})


def _optuna_rows(optuna: Any, study: Any) -> list[dict[str, Any]]:
    TS = optuna.trial.TrialState
    names = {TS.COMPLETE: "complete", TS.PRUNED: "pruned", TS.FAIL: "failed"}
    rows = []
    for t in study.trials:
        if t.state not in names:
            continue
        seconds = (
            (t.datetime_complete - t.datetime_start).total_seconds()
            if t.datetime_complete and t.datetime_start
            else None
        )
        value = (
            t.value
            if t.state == TS.COMPLETE
            else (
                t.intermediate_values[max(t.intermediate_values)] if t.intermediate_values else None
            )
        )
        rows.append(
            {
                "number": t.number,
                "state": names[t.state],
                "value": value,
                "params": t.user_attrs.get("params", dict(t.params)),
                "evals": t.user_attrs.get("evals", 0),
                "seconds": seconds,
                "error": t.user_attrs.get("error"),
            }
        )
    return rows


# ---------------------------------------------------------------------- Ray Tune
def _ray_space(tune_mod: Any, dims: Mapping[str, Dimension]) -> dict[str, Any]:
    space: dict[str, Any] = {}
    for key, d in dims.items():
        if d.choices is not None:
            choices, _ = _encode(d)  # JSON text for lists, decoded in the trainable
            space[key] = tune_mod.choice(choices)
        elif d.integer:
            ilo, ihi = int(d.low or 0), int(d.high or 0)
            space[key] = (
                tune_mod.lograndint(ilo, ihi + 1) if d.log else tune_mod.randint(ilo, ihi + 1)
            )
        else:
            lo, hi = float(d.low or 0), float(d.high or 0)
            space[key] = tune_mod.loguniform(lo, hi) if d.log else tune_mod.uniform(lo, hi)
    return space


def _decode(dims: Mapping[str, Dimension], config: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, d in dims.items():
        v = config[key]
        if d.choices is not None and _encode(d)[1]:
            v = json.loads(v)
        out[key] = v
    return out


def _tune_ray(
    job: _Job, sampler_seed: int, address: str, workers: int | None
) -> tuple[list[dict[str, Any]], dict[str, Any] | None]:
    # The old output engine honours verbose=0; the new one prints tables regardless.
    os.environ.setdefault("RAY_AIR_NEW_OUTPUT", "0")
    with contextlib.redirect_stdout(sys.stderr):  # Ray's notices and Tune's tables
        return _tune_ray_inner(job, sampler_seed, address, workers)


def _tune_ray_inner(
    job: _Job, sampler_seed: int, address: str, workers: int | None
) -> tuple[list[dict[str, Any]], dict[str, Any] | None]:
    from tdlab.distributed.executors import connect_ray

    ray, started = connect_ray(address, workers or os.cpu_count() or 1)
    try:
        try:
            from ray import tune as rtune
            from ray.tune.schedulers import MedianStoppingRule
        except ImportError as e:
            raise MissingDependencyError(
                "tdlab tune --ray-address needs Ray Tune, which is not installed; install it with "
                "pip install 'tdlab[ray,tune]'."
            ) from e
        try:
            from ray.tune.search.optuna import OptunaSearch

            search = OptunaSearch(metric=METRIC, mode="max", seed=sampler_seed)
        except ImportError:  # no optuna on this driver: Tune's random search
            search = None
        base, dims, seeds, evals = job.base, job.dims, job.seeds, job.evals

        def trainable(config: dict[str, Any]) -> None:
            params = _decode(dims, config)

            def report(k: int, value: float, steps: int) -> bool:
                rtune.report({METRIC: value, "evals": k, "steps": steps})
                return False  # Tune's scheduler stops the trial itself

            score(base, params, seeds, evals, report)

        tuner = rtune.Tuner(
            rtune.with_resources(trainable, {"cpu": 1}),
            param_space=_ray_space(rtune, dims),
            tune_config=rtune.TuneConfig(
                metric=METRIC,
                mode="max",
                num_samples=job.trials,
                search_alg=search,
                scheduler=MedianStoppingRule(
                    time_attr="training_iteration", grace_period=1, min_samples_required=3
                ),
            ),
            run_config=rtune.RunConfig(
                name="tdlab-tune", storage_path=str(job.out / "ray_results"), verbose=0
            ),
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # OptunaSearch re-reporting a step
            results = tuner.fit()
        rows: list[dict[str, Any]] = []
        r: Any
        for number in range(len(results)):
            r = results[number]
            m = r.metrics or {}
            k = int(m.get("evals", 0) or 0)
            state = "failed" if r.error is not None else "complete" if k >= evals else "pruned"
            rows.append(
                {
                    "number": number,
                    "state": state,
                    "value": m.get(METRIC),
                    "params": _decode(dims, r.config),
                    "evals": k,
                    "seconds": m.get("time_total_s"),
                    "error": None if r.error is None else str(r.error).splitlines()[0],
                }
            )
        job.write_trials(rows)
        complete = [r for r in rows if r["state"] == "complete" and r["value"] is not None]
        best = max(complete, key=lambda r: r["value"]) if complete else None
        return rows, (None if best is None else {k: best[k] for k in ("number", "value", "params")})
    finally:
        if started:
            ray.shutdown()
