"""tdlab's command line: ``envs``, ``solve``, ``algos``, ``train``, ``eval`` and ``plot``.

Argument parsing and output only; the work is done by :mod:`tdlab.mdp` (exact
DP), :mod:`tdlab.run` (the experiment harness: run directories, evaluation,
checkpoints, resume, learning curves), :mod:`tdlab.display` (rich tables) and
:mod:`tdlab.plots` (PNGs).

Output contract: pretty tables go to stdout; with ``--json`` stdout holds
exactly one JSON object and notes go to stderr. Bad input stops with one line
``tdlab: error: ...`` on stderr and exit code 2, never a traceback.

Examples::

    tdlab envs
    tdlab solve tdlab/GridWorld-v0
    tdlab solve tdlab/GridWorld-v0 --set env.map=cliff --method policy-iteration
    tdlab solve FrozenLake-v1 --gamma 0.95 --trace --plot frozen.png
    tdlab solve FrozenLake-v1 --horizon 100 --json
    tdlab algos
    tdlab train q-learning tdlab/CliffWalking-v0 --episodes 300 --runs 20 --run-dir runs/q
    tdlab train sarsa tdlab/CliffWalking-v0 --episodes 300 --runs 20 --set alpha=0.5 --run-dir runs/s
    tdlab plot runs/q runs/s --out cliff.png
    tdlab train --resume runs/q
    tdlab eval runs/q --episodes 100 --json
    tdlab eval runs/q --video cliff.gif
    tdlab train dqn CartPole-v1 --steps 50000 --run-dir runs/dqn
    tdlab export runs/dqn --onnx cartpole.onnx --torchscript cartpole.pt
    tdlab train ucb tdlab/Bandit-v0 --runs 2000 --steps 1000
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import math
import os
import re
import sys
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

from tdlab.errors import ConfigError, TdlabError, suggest
from tdlab.run import envs as _envs
from tdlab.run.config import parse_value
from tdlab.run.envs import make_env, tdlab_ids, time_limit_of, toy_text_ids
from tdlab.run.files import jsonable

#: Gymnasium's toy-text environments that publish an exact transition table.
#: Taxi's version is looked up in the installed Gymnasium (see :func:`toy_text_ids`).
TOY_TEXT_DESCRIPTIONS = {
    "FrozenLake-v1": "Gymnasium's 4x4 frozen lake: slippery ice, holes end the episode, +1 at the goal.",
    "FrozenLake8x8-v1": "Gymnasium's 8x8 frozen lake.",
    "CliffWalking-v1": "Gymnasium's 4x12 cliff walking: -1 per step, the cliff costs -100 and resets.",
    "Taxi": "Gymnasium's taxi: pick a passenger up and drop them off on a 5x5 grid (500 states).",
}

#: Methods of ``--method`` (the solvers of :data:`tdlab.mdp.SOLVERS`).
METHODS = ("value-iteration", "gauss-seidel", "policy-iteration", "modified-policy-iteration")

#: Solver options ``--set KEY=VALUE`` accepts (without the ``env.`` prefix) and their types.
SOLVER_OPTIONS: dict[str, type] = {
    "tol": float,
    "max_iter": int,
    "m": int,
    "blocks": int,
    "evaluation": str,
}

EXIT_USAGE = 2


# ---------------------------------------------------------------------- parsing
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``tdlab`` and its subcommands."""
    parser = argparse.ArgumentParser(
        prog="tdlab",
        description="Reinforcement learning from the Bellman equations to deep agents.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p_envs = sub.add_parser(
        "envs",
        help="list the environments (tdlab's and the Gymnasium ones `solve` accepts)",
        description="List tdlab's registered environments and the Gymnasium toy-text "
        "environments that `tdlab solve` can solve exactly.",
    )
    p_envs.add_argument(
        "--json", action="store_true", help="print one JSON object instead of tables"
    )
    p_envs.set_defaults(func=cmd_envs)

    p_solve = sub.add_parser(
        "solve",
        help="solve a finite environment exactly by dynamic programming",
        description="Solve a finite environment's exact MDP by dynamic programming and "
        "show its optimal values and greedy policy.",
        epilog=(
            "--set KEY=VALUE (repeatable): env.KEY sets an environment kwarg, e.g. "
            "env.map=cliff, env.slip=0.2, env.wind=[0,0,1,1,0], env.max_episode_steps=50. "
            "A KEY without 'env.' is a solver option: tol, max_iter, m (evaluation sweeps "
            "of modified-policy-iteration), blocks (gauss-seidel), evaluation "
            "(policy-iteration: exact|iterative), or gamma (same as --gamma). Values are "
            "read as JSON/TOML literals when they parse (numbers, true/false, lists, "
            "quoted strings) and as plain strings otherwise."
        ),
    )
    p_solve.add_argument(
        "env_id", metavar="ENV_ID", help="a Gymnasium id, e.g. tdlab/GridWorld-v0 or FrozenLake-v1"
    )
    p_solve.add_argument(
        "--method",
        choices=METHODS,
        default=None,
        help="DP method (default value-iteration)",
    )
    p_solve.add_argument(
        "--gamma",
        type=float,
        default=None,
        help="discount factor (default: the env's default_gamma)",
    )
    p_solve.add_argument(
        "--tol",
        type=float,
        default=None,
        help="accuracy: the greedy policy is within TOL of optimal (default 1e-6; "
        "policy-iteration is exact and ignores it)",
    )
    p_solve.add_argument(
        "--horizon",
        type=int,
        default=None,
        metavar="H",
        help="solve the H-step finite-horizon problem by backward induction instead",
    )
    p_solve.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="env.KEY=VALUE sets an env kwarg; KEY=VALUE a solver option (see below)",
    )
    p_solve.add_argument(
        "--plot", metavar="FILE", default=None, help="write a PNG of the values and policy"
    )
    p_solve.add_argument(
        "--trace", action="store_true", help="show every sweep (values, greedy actions, residual)"
    )
    p_solve.add_argument(
        "--json", action="store_true", help="print one JSON object instead of tables"
    )
    p_solve.set_defaults(func=cmd_solve)
    _add_run_commands(sub)
    _add_export_command(sub)
    _add_sweep_commands(sub)
    return parser


def _add_run_commands(sub: Any) -> None:
    """The ``algos``, ``train``, ``eval`` and ``plot`` subcommands."""
    p_algos = sub.add_parser(
        "algos",
        help="list the algorithms train accepts",
        description="List the registered algorithms with their family and a one-line summary.",
    )
    p_algos.add_argument("--json", action="store_true", help="print one JSON object")
    p_algos.set_defaults(func=cmd_algos)

    p_train = sub.add_parser(
        "train",
        help="train an agent into a run directory (metrics, evals, checkpoints, plots)",
        description="Train ALGO on ENV_ID and write a run directory: config.toml, "
        "metrics.csv, eval.csv, checkpoints/, plots/ and summary.json.",
        epilog=(
            "--set KEY=VALUE (repeatable): KEY=VALUE sets a hyperparameter (alpha, gamma, "
            "epsilon, schedule_unit, q_init, c, ...; schedules like epsilon=exp:1:0.99:0.01), "
            "env.KEY=VALUE an environment kwarg (env.map=cliff, env.slip=0.1). Values are read "
            "as JSON/TOML literals when they parse. --config FILE takes a run's config.toml "
            "(explicit flags override it, --set overrides both). --resume DIR continues a run "
            "from its last checkpoint to the same target (ALGO and ENV_ID may be left out)."
        ),
    )
    p_train.add_argument("algo", nargs="?", metavar="ALGO", help="algorithm (tdlab algos)")
    p_train.add_argument("env_id", nargs="?", metavar="ENV_ID", help="a Gymnasium id")
    target = p_train.add_mutually_exclusive_group()
    target.add_argument("--steps", type=int, default=None, metavar="N", help="steps per run")
    target.add_argument(
        "--episodes", type=int, default=None, metavar="N", help="episodes per run (default 500)"
    )
    p_train.add_argument("--seed", type=int, default=None, metavar="S", help="seed (default 0)")
    p_train.add_argument(
        "--runs", type=int, default=None, metavar="N", help="independent runs (default 1)"
    )
    p_train.add_argument(
        "--num-envs",
        type=int,
        default=None,
        metavar="N",
        help="parallel envs per run (deep agents; tabular and bandit agents take 1)",
    )
    p_train.add_argument(
        "--device",
        default=None,
        metavar="DEV",
        help="torch device for deep agents: cpu (default), cuda, cuda:N, mps or auto",
    )
    p_train.add_argument("--config", default=None, metavar="FILE.toml", help="a run config")
    p_train.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a hyperparameter, or env.KEY=VALUE an env kwarg (see below)",
    )
    p_train.add_argument("--run-dir", default=None, metavar="DIR", help="where to write the run")
    p_train.add_argument("--resume", default=None, metavar="DIR", help="continue a run")
    p_train.add_argument(
        "--target-return",
        type=float,
        default=None,
        metavar="R",
        help="stop at the first evaluation whose mean return is >= R",
    )
    p_train.add_argument(
        "--eval-freq", type=int, default=None, metavar="STEPS", help="evaluate every STEPS steps"
    )
    p_train.add_argument(
        "--eval-episodes",
        type=int,
        default=None,
        metavar="N",
        help="greedy episodes per run and evaluation (default 10)",
    )
    p_train.add_argument(
        "--checkpoint-every",
        type=int,
        default=None,
        metavar="STEPS",
        help="checkpoint every STEPS steps (default about 10 per run, and at every evaluation)",
    )
    p_train.add_argument(
        "--no-plots", action="store_true", help="skip plots/ (tdlab plot DIR draws them later)"
    )
    p_train.add_argument(
        "--tensorboard",
        action="store_true",
        help="also write TensorBoard event files to RUN_DIR/tensorboard (needs tensorboard)",
    )
    p_train.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p_train.set_defaults(func=cmd_train)

    p_eval = sub.add_parser(
        "eval",
        help="score a run's saved greedy policies",
        description="Run N deterministic (greedy) episodes of every run's saved policy and "
        "report the mean and standard deviation of the return.",
    )
    p_eval.add_argument("run_dir", metavar="RUN_DIR")
    p_eval.add_argument(
        "--episodes",
        type=int,
        default=None,
        metavar="N",
        help="episodes per run (default: the run's)",
    )
    p_eval.add_argument(
        "--checkpoint", choices=("last", "best"), default="last", help="which checkpoint"
    )
    p_eval.add_argument("--seed", type=int, default=None, metavar="S", help="evaluation seed")
    p_eval.add_argument(
        "--video",
        default=None,
        metavar="FILE",
        help="record greedy episodes (--episodes N, default 1) of run 0 to FILE (.mp4 or .gif) "
        "instead of scoring; prints their returns (.mp4 needs pip install 'tdlab[video]')",
    )
    p_eval.add_argument("--json", action="store_true", help="print one JSON object")
    p_eval.set_defaults(func=cmd_eval)

    p_plot = sub.add_parser(
        "plot",
        help="draw the learning curves of one or more runs",
        description="Draw the learning curves of run directories, overlaid and labelled by "
        "algorithm (mean over runs with a 95%% band).",
    )
    p_plot.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    p_plot.add_argument(
        "--out",
        default=None,
        metavar="FILE",
        help="output PNG (default: RUN_DIR/plots/learning_curve.png for one run, "
        "learning_curves.png for several)",
    )
    p_plot.add_argument(
        "--smooth", type=int, default=None, metavar="W", help="moving-average window"
    )
    p_plot.add_argument("--json", action="store_true", help="print one JSON object")
    p_plot.set_defaults(func=cmd_plot)


def parse_sets(items: Sequence[str]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Split ``--set`` items into env kwargs (``env.KEY``) and solver options (``KEY``).

    Raises:
        ConfigError: for an item without ``=``, an empty key, or an unknown or
            mistyped solver option.

    >>> parse_sets(["env.map=cliff", "env.slip=0.1", "max_iter=50"])
    ({'map': 'cliff', 'slip': 0.1}, {'max_iter': 50})
    """
    env_kwargs: dict[str, Any] = {}
    options: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(
                f"--set {item!r} is not KEY=VALUE; write e.g. --set env.slip=0.2 "
                f"(an environment kwarg) or --set max_iter=500 (a solver option)."
            )
        key, _, raw = item.partition("=")
        key = key.strip()
        value = parse_value(raw)
        if key.startswith("env."):
            name = key[4:]
            if not name.isidentifier():
                raise ConfigError(f"--set {item!r}: {name!r} is not a valid keyword argument name.")
            env_kwargs[name] = value
            continue
        if not key:
            raise ConfigError(f"--set {item!r} has no key before '='.")
        if key == "gamma":
            options[key] = _typed("gamma", value, float)
            continue
        if key not in SOLVER_OPTIONS:
            raise ConfigError(
                f"unknown solver option {key!r} in --set {item!r}; solver options are "
                f"{', '.join(SOLVER_OPTIONS)} and gamma, and environment kwargs take the "
                f"'env.' prefix (--set env.{key}=...).{suggest(key, [*SOLVER_OPTIONS, 'gamma'])}"
            )
        options[key] = _typed(key, value, SOLVER_OPTIONS[key])
    return env_kwargs, options


def _typed(key: str, value: Any, kind: type) -> Any:
    """Check a solver option's type (ints stay ints, numbers are floats)."""
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
            raise ConfigError(f"solver option {key} must be an integer, got {value!r}.")
        return int(value)
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"solver option {key} must be a number, got {value!r}.")
        return float(value)
    if not isinstance(value, str):
        raise ConfigError(f"solver option {key} must be a string, got {value!r}.")
    return value


# ---------------------------------------------------------------------- environments
# make_env and its helpers live in tdlab.run.envs (the harness needs them too).
_gym = _envs._gym
_unknown_env = _envs.unknown_env
_accepted_kwargs = _envs.accepted_kwargs
_kwargs_text = _envs.kwargs_text
_first_line = _envs.first_line


# ---------------------------------------------------------------------- envs
def _env_row(env_id: str, description: str) -> dict[str, Any]:
    row: dict[str, Any] = {"id": env_id, "description": description}
    try:
        env = make_env(env_id)
    except TdlabError as e:
        row.update(finite=False, observation_space=None, action_space=None, error=str(e))
        return row
    try:
        base = env.unwrapped
        finite = hasattr(base, "get_mdp") or isinstance(getattr(base, "P", None), dict)
        row.update(
            finite=bool(finite),
            observation_space=str(env.observation_space),
            action_space=str(env.action_space),
            max_episode_steps=time_limit_of(env),
        )
    finally:
        env.close()
    return row


def _short_space(text: str | None) -> str:
    """``Box(low, high, (4,), float32)`` -> ``Box(4,) float32``; other spaces unchanged."""
    if not text:
        return "?"
    m = re.fullmatch(r"Box\(.*, (\([\d, ]*\)), (\w+)\)", text, flags=re.S)
    return f"Box{m.group(1)} {m.group(2)}" if m else text


def cmd_envs(args: argparse.Namespace) -> int:
    """``tdlab envs``: tdlab's environments and the Gymnasium ones ``solve`` accepts."""
    import tdlab.envs as envs

    descriptions = getattr(envs, "ENV_DESCRIPTIONS", {})
    ours = [_env_row(i, descriptions.get(i, "")) for i in tdlab_ids()]
    theirs = []
    for i in toy_text_ids():
        key = "Taxi" if i.startswith("Taxi-") else i
        theirs.append(_env_row(i, TOY_TEXT_DESCRIPTIONS.get(key, "")))
    if args.json:
        _print_json({"tdlab": ours, "gymnasium": theirs})
        return 0
    from rich import box
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    # A pipe gets rich's 80 columns by default, which folds the descriptions.
    console = Console(file=sys.stdout, highlight=False, width=None if sys.stdout.isatty() else 120)
    for title, rows in (
        ("tdlab environments", ours),
        ("Gymnasium toy-text environments `tdlab solve` accepts", theirs),
    ):
        table = Table(title=title, header_style="bold", title_justify="left", box=box.SIMPLE_HEAD)
        table.add_column("id", no_wrap=True)
        table.add_column("finite", justify="center", no_wrap=True)
        table.add_column("observations")
        table.add_column("actions")
        table.add_column("description", ratio=1)
        for row in rows:
            table.add_row(
                row["id"],
                "yes" if row["finite"] else "no",
                _short_space(row.get("observation_space")),
                _short_space(row.get("action_space")),
                escape(row["description"])
                if "error" not in row
                else f"[red]{escape(row['error'])}[/red]",
            )
        console.print(table)
    console.print(
        "Solve a finite one exactly: tdlab solve ENV_ID  (tdlab solve --help for options)"
    )
    return 0


# ---------------------------------------------------------------------- solve
def _note(msg: str) -> None:
    print(f"tdlab: note: {msg}", file=sys.stderr)


def _backward_trace(result: Any) -> list[dict[str, Any]]:
    """Backward induction as a trace: one record per step to go, like a VI sweep."""
    H = int(result.horizon)
    out = []
    for k in range(1, H + 1):
        t = H - k
        V = result.V_t[t]
        out.append(
            {
                "iteration": k,
                "V": V.copy(),
                "policy": result.policy_t[t].copy(),
                "residual": float(np.max(np.abs(V - result.V_t[t + 1]))) if V.size else 0.0,
            }
        )
    return out


def _time_limit_note(env_id: str, limit: int, horizon: int | None) -> str:
    base = f"{env_id}'s episodes are limited to {limit} steps (a TimeLimit)"
    if horizon is not None and horizon != limit:
        return f"{base}; this is the {horizon}-step optimum, and --horizon {limit} is the one that matches the simulator."
    return f"{base}, so the finite-horizon optimum with --horizon {limit} is the one that matches the simulator."


def cmd_solve(args: argparse.Namespace) -> int:
    """``tdlab solve``: exact DP on a finite environment's model."""
    from tdlab.gridinfo import action_names as get_action_names
    from tdlab.gridinfo import grid_info
    from tdlab.mdp import from_env, solve

    env_kwargs, options = parse_sets(args.set)
    gamma = args.gamma
    if "gamma" in options:
        set_gamma = options.pop("gamma")
        if gamma is not None and gamma != set_gamma:
            raise ConfigError(
                f"--gamma {gamma:g} and --set gamma={set_gamma:g} disagree; give one."
            )
        gamma = set_gamma
    if gamma is not None and not (math.isfinite(gamma) and 0.0 <= gamma <= 1.0):
        raise ConfigError(f"--gamma must be a number in [0, 1], got {gamma!r}.")
    if args.tol is not None:
        if "tol" in options and options["tol"] != args.tol:
            raise ConfigError(
                f"--tol {args.tol:g} and --set tol={options['tol']:g} disagree; give one."
            )
        options["tol"] = float(args.tol)
    method = args.method or "value-iteration"
    horizon = args.horizon
    if horizon is not None and horizon < 1:
        raise ConfigError(f"--horizon must be a positive integer, got {horizon}.")
    if method == "policy-iteration" and args.tol is not None and horizon is None:
        # --tol is generic; a `--set tol=` aimed at policy-iteration stays an error.
        _note("policy-iteration is exact (it stops when the policy is stable); --tol is not used.")
        options.pop("tol")
    if horizon is not None:
        ignored = [f"--method {args.method}"] if args.method else []
        ignored += [f"{k}" for k in options]
        if ignored:
            _note(f"--horizon solves by backward induction; {', '.join(ignored)} not used.")
        options = {}

    env = make_env(args.env_id, env_kwargs)
    try:
        mdp = from_env(env, gamma=gamma)
        names = get_action_names(env, mdp)
        grid = grid_info(env, mdp.num_states)
        limit = time_limit_of(env)
        result = (
            solve(mdp, method, horizon=horizon, trace=args.trace, **options)
            if horizon is None
            else solve(mdp, horizon=horizon)
        )
        trace = None
        if args.trace:
            trace = _backward_trace(result) if horizon is not None else list(result.trace or [])
        if limit is not None:
            _note(_time_limit_note(args.env_id, limit, horizon))
        plot_path = None
        title = f"{args.env_id}: {result.method}, gamma {mdp.gamma:g}"
        if horizon is not None:
            title += f", horizon {horizon}"
        if args.plot:
            from tdlab import plots

            try:
                if grid is not None:
                    plot_path = plots.plot_value_map(
                        result.V,
                        result.policy,
                        grid,
                        args.plot,
                        title=title,
                        action_names=names,
                        terminal=mdp.terminal,
                    )
                else:
                    plot_path = plots.plot_values_bar(
                        result.V, result.policy, mdp, args.plot, title=title, action_names=names
                    )
            except OSError as e:
                raise ConfigError(
                    f"cannot write the plot to {args.plot}: {e.strerror or e}."
                ) from e
    finally:
        env.close()

    info = result.to_dict()
    info["horizon"] = horizon
    if args.json:
        out: dict[str, Any] = {
            "env": args.env_id,
            "env_kwargs": env_kwargs,
            **info,
            "time_limit": limit,
            "num_states": mdp.num_states,
            "num_actions": mdp.num_actions,
            "state_names": list(mdp.state_names),
            "action_names": list(names),
            "terminal": np.flatnonzero(mdp.terminal).tolist(),
        }
        if grid is not None:
            out["grid"] = grid.to_dict()
        if trace is not None:
            out["trace"] = [jsonable(rec) for rec in trace]
        out["plot"] = None if plot_path is None else str(plot_path)
        _print_json(out)
        if plot_path is not None:
            _note(f"plot written to {plot_path}")
        return 0

    from rich.console import Console
    from rich.markup import escape

    from tdlab import display

    console = Console(file=sys.stdout, highlight=False)
    kw = ", ".join(f"{k}={v!r}" for k, v in env_kwargs.items())
    head = f"[bold]{escape(args.env_id)}[/bold]" + (f" ({escape(kw)})" if kw else "")
    console.print(
        f"{head}: {mdp.num_states} states, {mdp.num_actions} actions, gamma {mdp.gamma:g}"
        + (f", horizon {horizon}" if horizon is not None else ""),
        soft_wrap=True,
    )
    if trace is not None:
        label = (
            "steps to go"
            if horizon is not None
            else ("step" if method == "policy-iteration" else "sweep")
        )
        table = display.trace_table(
            trace,
            mdp.state_names,
            names,
            mdp.terminal,
            step_label=label,
            use_arrows=grid is not None,
        )
        display.print_wide(console, table)
    if grid is not None and not display.grid_fits(grid):
        _note(
            f"the {grid.n_rows}x{grid.n_cols} grid is too large to print; "
            f"--plot FILE draws it and --json lists every value."
        )
        table = display.value_table(
            result.V, result.policy, result.Q, mdp.state_names, names, mdp.terminal
        )
    elif grid is not None:
        table = display.value_grid(result.V, result.policy, grid, mdp.terminal, names)
    else:
        table = display.value_table(
            result.V, result.policy, result.Q, mdp.state_names, names, mdp.terminal
        )
    display.print_wide(console, table)
    console.print(display.summary_line(info), soft_wrap=True)
    if plot_path is not None:
        console.print(f"plot written to {plot_path}")
    return 0


# ---------------------------------------------------------------------- train, eval, plot
class _StderrHandler(logging.Handler):
    """Harness notes as ``tdlab: note: ...`` lines on the current sys.stderr."""

    def emit(self, record: logging.LogRecord) -> None:
        kind = "warning" if record.levelno >= logging.WARNING else "note"
        print(f"tdlab: {kind}: {record.getMessage()}", file=sys.stderr)


@contextlib.contextmanager
def _log_to_stderr() -> Iterator[None]:
    """Show the harness's notes on stderr for the length of one command."""
    logger = logging.getLogger("tdlab.run")
    handler = _StderrHandler()
    saved = (logger.level, logger.propagate)
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    logger.propagate = False
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(saved[0])
        logger.propagate = saved[1]


def _positive(flag: str, value: int | None) -> None:
    if value is not None and value < 1:
        raise ConfigError(f"{flag} must be a positive integer, got {value}.")


def cmd_algos(args: argparse.Namespace) -> int:
    """``tdlab algos``: the registered algorithms."""
    import importlib.util

    from tdlab.agents import ALGORITHMS

    rows: list[dict[str, Any]] = []
    for info in ALGORITHMS.values():
        try:
            available = importlib.util.find_spec(info.module) is not None
        except ModuleNotFoundError:
            available = False
        rows.append(
            {
                "name": info.name,
                "family": info.family,
                "summary": info.summary,
                "module": info.module,
                "available": available,
                "observations": list(info.observations),
                "actions": list(info.actions),
            }
        )
    if args.json:
        _print_json({"algorithms": rows})
        return 0
    from rich import box
    from rich.console import Console
    from rich.table import Table

    table = Table(
        title="tdlab algorithms", header_style="bold", title_justify="left", box=box.SIMPLE_HEAD
    )
    for col in ("name", "family", "summary"):
        table.add_column(col, no_wrap=col != "summary")
    for row in rows:
        style = "" if row["available"] else "dim"
        summary = row["summary"] + ("" if row["available"] else " (not installed yet)")
        table.add_row(row["name"], row["family"], summary, style=style)
    from tdlab import display

    console = Console(file=sys.stdout, highlight=False)
    display.print_wide(console, table)
    from tdlab.agents import SPACES

    matrix = Table(
        title="what each algorithm takes (observation spaces | action spaces)",
        header_style="bold",
        title_justify="left",
        box=box.SIMPLE_HEAD,
    )
    matrix.add_column("name", no_wrap=True)
    for space in SPACES:
        matrix.add_column(space, justify="center")
    for row in rows:
        cells = [
            " | ".join(
                (mark if space in row[key] else "-")
                for key, mark in (("observations", "obs"), ("actions", "act"))
            )
            for space in SPACES
        ]
        matrix.add_row(row["name"], *cells, style="" if row["available"] else "dim")
    display.print_wide(console, matrix)
    console.print("Train one: tdlab train ALGO ENV_ID  (tdlab train --help for options)")
    return 0


def _is_deep(args: argparse.Namespace) -> bool:
    """Whether the run being started or resumed uses a deep (torch or scikit-learn) agent."""
    from tdlab.agents import ALGORITHMS

    algo = args.algo
    if algo is None and args.config is not None:
        from tdlab.run.config import read_config_file

        algo = read_config_file(args.config).get("algo")
    info = ALGORITHMS.get(str(algo)) if algo is not None else None
    return info is not None and info.family == "deep"


def cmd_train(args: argparse.Namespace) -> int:
    """``tdlab train``: the harness (:func:`tdlab.run.train`) and its summary."""
    from tdlab.run.harness import train

    for flag in ("steps", "episodes", "runs", "eval_freq", "eval_episodes", "checkpoint_every"):
        _positive("--" + flag.replace("_", "-"), getattr(args, flag))
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed must be an integer >= 0, got {args.seed}.")
    overrides = list(args.set)
    deep = _is_deep(args)
    if args.num_envs is not None:
        _positive("--num-envs", args.num_envs)
        if deep:
            overrides.append(f"num_envs={args.num_envs}")
        elif args.num_envs != 1:
            raise ConfigError(
                f"--num-envs {args.num_envs}: tabular and bandit agents learn --runs R "
                f"independent runs at once instead of parallel envs; --num-envs applies to deep "
                f"agents."
            )
    if args.device is not None:
        if not deep:
            raise ConfigError(
                f"--device {args.device} applies to deep agents (dqn, ppo, ...); tabular and "
                "bandit agents run on numpy."
            )
        overrides.append(f"device={json.dumps(args.device)}")
    if args.target_return is not None and not math.isfinite(args.target_return):
        raise ConfigError(f"--target-return must be a finite number, got {args.target_return}.")
    if args.resume is None and (args.algo is None or args.env_id is None):
        if args.config is None:
            raise ConfigError(
                "train needs ALGO and ENV_ID (e.g. tdlab train q-learning tdlab/CliffWalking-v0), "
                "a --config FILE, or --resume DIR."
            )
    with _log_to_stderr():
        summary = train(
            args.algo,
            args.env_id,
            steps=args.steps,
            episodes=args.episodes,
            seed=args.seed,
            runs=args.runs,
            config=args.config,
            overrides=overrides,
            run_dir=args.run_dir,
            resume=args.resume,
            target_return=args.target_return,
            eval_freq=args.eval_freq,
            eval_episodes=args.eval_episodes,
            checkpoint_every=args.checkpoint_every,
            progress=False if args.json else None,
            plots=not args.no_plots,
            tensorboard=args.tensorboard,
        )
    if args.json:
        _print_json(summary)
        return 0
    _print_lines(_summary_lines(summary))
    return 0


def _fmt(x: float | None, digits: int = 4) -> str:
    return "n/a" if x is None else f"{x:.{digits}g}"


def _summary_lines(s: dict[str, Any]) -> list[tuple[str, str]]:
    runs = s["runs"]
    head = f"{s['runs']} run{'s' if runs != 1 else ''}, {s['steps']:,} steps per run"
    if s.get("episodes") is not None:
        head += f", {s['episodes_per_run']:g} episodes per run"
    lines = [("", f"{s['algo']} on {s['env']}: {head}")]
    fe = s.get("final_eval")
    if fe is not None:
        per = fe["episodes"] // max(runs, 1)
        text = (
            f"return {_fmt(fe['mean'])} ± {_fmt(fe['std'])} over {fe['episodes']} greedy "
            f"episodes ({per} per run)"
        )
        if fe.get("truncated"):
            text += f"; {fe['truncated']} did not end and were cut"
        lines.append(("final eval", text))
    if s.get("target_return") is not None:
        if s.get("steps_to_target") is not None:
            text = (
                f"{s['target_return']:g} reached at step {s['steps_to_target']:,} after "
                f"{s['time_to_target_s']:.3g} s of training"
            )
        else:
            text = f"{s['target_return']:g} not reached"
        lines.append(("target", text))
    ex = s.get("exact")
    if ex is not None and "rms_error" in ex:
        text = (
            f"RMS error of V {_fmt(ex['rms_error'])} (mean over runs); start value "
            f"{_fmt(ex['estimated_start_value'])} learned, {_fmt(ex['true_start_value'])} true (DP)"
        )
        lines.append(("exact", text))
    elif ex is not None:
        proper = runs - ex["runs_improper"]
        over = "mean over runs" if not ex["runs_improper"] else f"mean over the {proper} that end"
        text = f"greedy start value {_fmt(ex['greedy_start_value'])} ({over})"
        text += f", optimal {_fmt(ex['optimal_start_value'])} (DP, gamma {ex['gamma']:g}); "
        text += f"{ex['runs_optimal']} of {runs} run{'s' if runs != 1 else ''} optimal"
        if ex["runs_improper"]:
            text += f", {ex['runs_improper']} never reach a terminal state"
        lines.append(("exact", text))
    b = s.get("bandit")
    if b is not None:
        text = f"mean reward {_fmt(b['mean_reward'])} per step; last 10%: {_fmt(b['final_mean_reward'])}"
        if b.get("final_optimal_fraction") is not None:
            text += f", optimal action {100 * b['final_optimal_fraction']:.1f}%"
        if b.get("regret") is not None:
            text += f"; regret {_fmt(b['regret'])}"
        lines.append(("reward", text))
    lines.append(
        ("time", f"train {s['train_s']:.3g} s, eval {s['eval_s']:.3g} s, wall {s['wall_s']:.3g} s")
    )
    lines.append(("run dir", str(s["run_dir"])))
    return lines


def _print_lines(lines: list[tuple[str, str]]) -> None:
    """A headline, then ``key  value`` lines aligned (plain text: pipes and logs stay readable)."""
    print(lines[0][1])
    width = max((len(k) for k, _ in lines[1:]), default=0)
    for key, value in lines[1:]:
        print(f"  {key:<{width}}  {value}")


def cmd_eval(args: argparse.Namespace) -> int:
    """``tdlab eval``: greedy episodes of a saved run."""
    from tdlab.run.harness import evaluate_run

    if args.video is not None:
        return _eval_video(args)
    _positive("--episodes", args.episodes)
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed must be an integer >= 0, got {args.seed}.")
    with _log_to_stderr():
        out = evaluate_run(args.run_dir, args.episodes, args.checkpoint, args.seed)
    if args.json:
        _print_json(out)
        return 0
    runs = out["runs"]
    text = (
        f"return {_fmt(out['mean'])} ± {_fmt(out['std'])} over {out['episodes']} greedy episodes "
        f"({out['episodes_per_run']} per run × {runs} run{'s' if runs != 1 else ''})"
    )
    if out["truncated"]:
        text += f"; {out['truncated']} did not end and were cut"
    _print_lines(
        [
            (
                "",
                f"{out['algo']} on {out['env']}, step {out['step']:,} "
                f"(checkpoints/{out['checkpoint']}.npz)",
            ),
            ("eval", text),
            ("time", f"{out['eval_s']:.3g} s"),
        ]
    )
    return 0


def _eval_video(args: argparse.Namespace) -> int:
    """``tdlab eval RUN_DIR --video FILE``: record greedy episodes instead of scoring them."""
    from tdlab.run.export import record_video

    _positive("--episodes", args.episodes)
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed must be an integer >= 0, got {args.seed}.")
    with _log_to_stderr():
        out = record_video(
            args.run_dir,
            args.video,
            checkpoint=args.checkpoint,
            seed=args.seed,
            episodes=1 if args.episodes is None else args.episodes,
        )
    if args.json:
        _print_json(out)
        return 0
    n = out["episodes"]
    returns = ", ".join(_fmt(r) for r in out["returns"])
    text = f"{returns} (length {', '.join(str(k) for k in out['lengths'])})"
    if n > 1:
        text = f"mean {_fmt(out['return'])} over {n} greedy episodes: {text}"
    if out["truncated"]:
        text += f"; {out['truncated']} did not end and were cut"
    _print_lines(
        [
            (
                "",
                f"{out['algo']} on {out['env']}, step {out['step']:,} "
                f"(checkpoints/{out['checkpoint']}.npz)",
            ),
            (
                "video",
                f"{out['path']} ({out['frames']} frames at {out['fps']:g} fps, "
                f"{out['frames'] / out['fps']:.3g} s)",
            ),
            ("return", text),
        ]
    )
    return 0


def _add_export_command(sub: Any) -> None:
    """The ``export`` subcommand."""
    p_export = sub.add_parser(
        "export",
        help="export a deep run's policy network to ONNX and/or TorchScript",
        description="Write a deep run's policy network as an ONNX model and/or a TorchScript "
        "module with a dynamic batch axis, then load the file back and check that it gives the "
        "network's outputs on observations from the env.",
        epilog=(
            "The exported graph takes a float32 (uint8 for images) observation batch named "
            "'obs' of shape (batch, *obs_shape) and returns the network's output; for "
            "discrete-action agents that is Q-values (dqn) or action logits, and the greedy "
            "action is argmax of the output over its last axis. Tabular runs have no network "
            "(their policy is the greedy table in the checkpoint). --onnx needs "
            "pip install 'tdlab[export]'."
        ),
    )
    p_export.add_argument("run_dir", metavar="RUN_DIR")
    p_export.add_argument("--onnx", default=None, metavar="FILE", help="write an ONNX model")
    p_export.add_argument(
        "--torchscript", default=None, metavar="FILE", help="write a TorchScript module (.pt)"
    )
    p_export.add_argument(
        "--checkpoint", choices=("last", "best"), default="last", help="which checkpoint"
    )
    p_export.add_argument("--json", action="store_true", help="print one JSON object")
    p_export.set_defaults(func=cmd_export)


def cmd_export(args: argparse.Namespace) -> int:
    """``tdlab export``: a deep run's policy network as ONNX / TorchScript, parity-checked."""
    from tdlab.run.export import export_run

    if args.onnx is None and args.torchscript is None:
        raise ConfigError(
            "export needs --onnx FILE and/or --torchscript FILE (e.g. tdlab export RUN_DIR "
            "--onnx policy.onnx)."
        )
    with _log_to_stderr():
        out = export_run(
            args.run_dir, onnx=args.onnx, torchscript=args.torchscript, checkpoint=args.checkpoint
        )
    if args.json:
        _print_json(out)
        return 0
    i, o = out["input"], out["output"]

    def shape(s: list[Any]) -> str:
        return "(" + ", ".join(str(d) for d in s) + ")"

    lines = [
        (
            "",
            f"{out['algo']} on {out['env']}, step {out['step']:,} "
            f"(checkpoints/{out['checkpoint']}.npz)",
        ),
        ("input", f"{i['name']}: {i['dtype']} {shape(i['shape'])}"),
        ("output", f"{o['name']}: {o['dtype']} {shape(o['shape'])}, {o['meaning']}"),
    ]
    for fmt, label in (("torchscript", "TorchScript"), ("onnx", "ONNX")):
        e = out.get(fmt)
        if e is None:
            continue
        text = f"{e['path']} ({e['bytes'] / 1024:.1f} KiB"
        text += f", opset {e['opset']})" if fmt == "onnx" else ")"
        if e["max_abs_error"] is None:
            text += "; not checked (onnxruntime is not installed)"
        else:
            text += (
                f"; matches the network to {e['max_abs_error']:.2g} on "
                f"{out['parity_observations']} observations"
            )
        lines.append((label, text))
    _print_lines(lines)
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    """``tdlab plot``: learning curves of one or more run directories."""
    from pathlib import Path

    from tdlab.run.plotting import plot_runs

    _positive("--smooth", args.smooth)
    dirs = [Path(d) for d in args.run_dirs]
    if args.out is not None:
        out = Path(args.out)
    elif len(dirs) == 1:
        out = dirs[0] / "plots" / "learning_curve.png"
    else:
        out = Path("learning_curves.png")
    try:
        path, runs = plot_runs(dirs, out, smooth=args.smooth)
    except OSError as e:
        raise ConfigError(f"cannot write the plot to {out}: {e.strerror or e}.") from e
    if args.json:
        _print_json(
            {
                "plot": str(path),
                "runs": [
                    {
                        "run_dir": str(r.path),
                        "algo": r.config.algo,
                        "env": r.config.env,
                        "kind": r.kind,
                    }
                    for r in runs
                ],
            }
        )
        return 0
    print(f"plot written to {path}")
    return 0


# ---------------------------------------------------------------------- sweep, tune
def _add_sweep_commands(sub: Any) -> None:
    """The ``sweep`` and ``tune`` subcommands (the work is in :mod:`tdlab.distributed`)."""
    p_sweep = sub.add_parser(
        "sweep",
        help="run a grid or random search over a run config, times seeds",
        description="Run every config of a sweep file times its seeds, each trial a run "
        "directory under SWEEP_DIR/trials, and aggregate them: sweep.csv (one row per trial), "
        "sweep_summary.csv (mean and 95%% t interval per config), sweep.json, "
        "plots/sweep.png and plots/curves.png.",
        epilog=(
            "A sweep file is a run config (algo, env, episodes, [hyperparameters], ...) plus a "
            "[sweep] table: method = 'grid' with [sweep.grid] KEY = [values], or method = "
            "'random' with samples = N and [sweep.space] KEY = {low=..., high=..., log=true} "
            "or {choices=[...]}; seeds = N; metric = 'final_eval.mean' (a summary.json key "
            "path); mode = 'max' or 'min'. env.KEY keys are env kwargs. Running the same sweep "
            "again skips finished trials and resumes interrupted ones. Trials whose worker dies "
            "are run again (--max-retries). --ray-address needs pip install 'tdlab[ray]'. "
            "Example: examples/sweep_cliff.toml."
        ),
    )
    p_sweep.add_argument("sweep_file", metavar="CONFIG.toml", help="a sweep file")
    p_sweep.add_argument(
        "--seeds", type=int, default=None, metavar="N", help="seeds per config (overrides the file)"
    )
    p_sweep.add_argument(
        "--ray-address",
        default=None,
        metavar="ADDR",
        help="run trials as Ray tasks on the cluster at ADDR (HOST:PORT, auto, or local)",
    )
    p_sweep.add_argument(
        "--backend",
        choices=("pool", "ray", "serial"),
        default=None,
        help="where trials run without --ray-address: a local process pool (default), a local "
        "Ray instance, or this process",
    )
    p_sweep.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="parallel trials (pool processes or local Ray CPUs; default: the CPU count)",
    )
    p_sweep.add_argument(
        "--cpus-per-trial",
        type=float,
        default=1.0,
        metavar="C",
        help="CPUs a Ray task reserves (default 1)",
    )
    p_sweep.add_argument(
        "--max-retries",
        type=int,
        default=None,
        metavar="N",
        help="times a trial whose worker died is run again (default: the file's, or 2)",
    )
    p_sweep.add_argument(
        "--sweep-dir",
        default=None,
        metavar="DIR",
        help="where to write (default sweeps/NAME, NAME the file's stem)",
    )
    p_sweep.add_argument("--no-plots", action="store_true", help="skip plots/")
    p_sweep.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p_sweep.set_defaults(func=cmd_sweep)

    p_tune = sub.add_parser(
        "tune",
        help="optimise hyperparameters (Optuna, pruning bad trials; Ray Tune with --ray-address)",
        description="Search hyperparameters of ALGO on ENV_ID: every trial trains --seeds agents, "
        "evaluates them --evals times (the points where a trial below the median is pruned) and "
        "scores the final mean greedy return. Writes OUT/best.toml (a run config for tdlab "
        "train --config), OUT/trials.csv and OUT/tune.json.",
        epilog=(
            "The default space depends on the algorithm (tabular: alpha and epsilon log-uniform, "
            "plus n, lam or planning_steps where the algorithm has them; dqn: learning_rate, "
            "batch_size, train_freq, gradient_steps, target_update_interval, "
            "exploration_fraction, net_arch). --space FILE.toml replaces it: a [space] table of "
            "KEY = {low=..., high=..., log=true}, {low=..., high=..., int=true} or "
            "{choices=[...]}. Running the same command again continues the study in OUT. Needs "
            "pip install 'tdlab[tune]'; --ray-address also 'tdlab[ray]'."
        ),
    )
    p_tune.add_argument("algo", nargs="?", metavar="ALGO", help="algorithm (tdlab algos)")
    p_tune.add_argument("env_id", nargs="?", metavar="ENV_ID", help="a Gymnasium id")
    p_tune.add_argument(
        "--trials", type=int, default=20, metavar="N", help="trials to finish (default 20)"
    )
    p_tune.add_argument(
        "--seeds", type=int, default=2, metavar="N", help="agents (seeds) per trial (default 2)"
    )
    target = p_tune.add_mutually_exclusive_group()
    target.add_argument("--steps", type=int, default=None, metavar="N", help="steps per agent")
    target.add_argument(
        "--episodes", type=int, default=None, metavar="N", help="episodes per agent"
    )
    p_tune.add_argument(
        "--evals",
        type=int,
        default=5,
        metavar="K",
        help="evaluations per trial, where it may be pruned (default 5)",
    )
    p_tune.add_argument(
        "--eval-episodes",
        type=int,
        default=None,
        metavar="N",
        help="greedy episodes per evaluation (default 10)",
    )
    p_tune.add_argument("--space", default=None, metavar="FILE.toml", help="a search space")
    p_tune.add_argument(
        "--config", default=None, metavar="FILE.toml", help="a base run config (fixed settings)"
    )
    p_tune.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a fixed hyperparameter, or env.KEY=VALUE an env kwarg",
    )
    p_tune.add_argument(
        "--out", default=None, metavar="DIR", help="where to write (default tunes/ALGO_ENV)"
    )
    p_tune.add_argument(
        "--sampler-seed", type=int, default=0, metavar="S", help="seed of the sampler"
    )
    p_tune.add_argument(
        "--ray-address",
        default=None,
        metavar="ADDR",
        help="run the trials on Ray Tune at ADDR (HOST:PORT, auto, or local)",
    )
    p_tune.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p_tune.set_defaults(func=cmd_tune)


def cmd_sweep(args: argparse.Namespace) -> int:
    """``tdlab sweep``: :func:`tdlab.distributed.sweep.run_sweep` and its summary."""
    from tdlab.distributed.sweep import run_sweep

    for flag in ("seeds", "workers"):
        _positive("--" + flag, getattr(args, flag))
    if args.max_retries is not None and args.max_retries < 0:
        raise ConfigError(f"--max-retries must be an integer >= 0, got {args.max_retries}.")
    if args.ray_address is not None and args.backend not in (None, "ray"):
        raise ConfigError(
            f"--ray-address runs trials on Ray; drop --backend {args.backend} (or --ray-address)."
        )
    with _log_to_stderr():
        s = run_sweep(
            args.sweep_file,
            args.sweep_dir,
            seeds=args.seeds,
            backend=args.backend or ("ray" if args.ray_address else "pool"),
            ray_address=args.ray_address,
            workers=args.workers,
            max_retries=args.max_retries,
            cpus_per_trial=args.cpus_per_trial,
            plots=not args.no_plots,
        )
    if args.json:
        _print_json(s)
    else:
        lines = [
            (
                "",
                f"sweep {s['sweep']}: {s['configs']} configs x {len(s['seeds'])} "
                f"seed{'s' if len(s['seeds']) != 1 else ''}, "
                f"{s['finished']} of {s['trials']} trials finished",
            ),
            (
                "ran",
                f"{s['ran']} trials on {s['where']} in {s['run_s']:.3g} s"
                + (f" ({s['trials_per_s']:.3g} trials/s)" if s["trials_per_s"] else "")
                + (f"; {s['skipped']} finished before, skipped" if s["skipped"] else ""),
            ),
        ]
        best = s["best"]
        if best is not None:
            ci = best["ci95"]
            ci_text = (
                f", 95% CI [{_fmt(ci[0])}, {_fmt(ci[1])}]"
                if ci[0] is not None and math.isfinite(ci[0])
                else ""
            )
            params = " ".join(f"{k}={v}" for k, v in best["params"].items()) or "base"
            lines.append(
                ("best", f"{params}: {s['metric']} {_fmt(best['mean'])}{ci_text} (n={best['n']})")
            )
        if s["retried"]:
            lines.append(
                ("retried", ", ".join(f"{r['trial']} ({r['retries']}x)" for r in s["retried"]))
            )
        for f in s["failed"]:
            lines.append(("failed", f"{f['trial']}: {f['error']}"))
        lines.append(("sweep dir", s["sweep_dir"]))
        _print_lines(lines)
    return 1 if s["failed"] else 0


def cmd_tune(args: argparse.Namespace) -> int:
    """``tdlab tune``: :func:`tdlab.distributed.tune.tune` and its summary."""
    from tdlab.distributed.tune import tune

    for flag in ("trials", "seeds", "steps", "episodes", "evals", "eval_episodes"):
        _positive("--" + flag.replace("_", "-"), getattr(args, flag))
    with _log_to_stderr():
        s = tune(
            args.algo,
            args.env_id,
            trials=args.trials,
            seeds=args.seeds,
            steps=args.steps,
            episodes=args.episodes,
            evals=args.evals,
            eval_episodes=args.eval_episodes,
            space=args.space,
            config=args.config,
            overrides=list(args.set),
            out_dir=args.out,
            sampler_seed=args.sampler_seed,
            ray_address=args.ray_address,
        )
    if args.json:
        _print_json(s)
        return 0
    lines = [
        (
            "",
            f"tune {s['algo']} on {s['env']} ({s['engine']}): {s['trials']} trials, "
            f"{s['complete']} complete, {s['pruned']} pruned, {s['failed']} failed",
        )
    ]
    best = s["best"]
    if best is not None:
        params = " ".join(f"{k}={v}" for k, v in best["params"].items())
        lines.append(
            ("best", f"mean return {_fmt(best['value'])} over seeds {s['seeds']}: {params}")
        )
        lines.append(("config", f"{s['files']['best_toml']} (tdlab train --config FILE)"))
    lines.append(("time", f"{s['wall_s']:.3g} s"))
    lines.append(("out dir", s["out_dir"]))
    _print_lines(lines)
    return 0 if best is not None else 1


# ---------------------------------------------------------------------- output
def _print_json(obj: dict[str, Any]) -> None:
    sys.stdout.write(json.dumps(jsonable(obj), allow_nan=False) + "\n")
    sys.stdout.flush()


# ---------------------------------------------------------------------- entry point
def main(argv: list[str] | None = None) -> int:
    """Run ``tdlab`` with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help (0) or a usage error (2), already printed by argparse
        return e.code if isinstance(e.code, int) else (0 if e.code is None else EXIT_USAGE)
    try:
        return int(args.func(args))
    except TdlabError as e:
        print(f"tdlab: error: {_first_line(e)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("tdlab: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `tdlab solve ... | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except Exception as e:
        if os.environ.get("TDLAB_DEBUG"):
            raise
        print(
            f"tdlab: error: unexpected {type(e).__name__}: {_first_line(e)} "
            f"(set TDLAB_DEBUG=1 to see the traceback)",
            file=sys.stderr,
        )
        return 1


if __name__ == "__main__":
    sys.exit(main())
