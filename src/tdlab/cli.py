"""tdlab's command line: ``tdlab envs`` and ``tdlab solve``.

Argument parsing and output only; the work is done by :mod:`tdlab.mdp` (exact
DP), :mod:`tdlab.display` (rich tables) and :mod:`tdlab.plots` (PNGs).

Output contract: pretty tables go to stdout; with ``--json`` stdout holds
exactly one JSON object and notes go to stderr. Bad input stops with one line
``tdlab: error: ...`` on stderr and exit code 2, never a traceback.

Examples::

    tdlab envs
    tdlab solve tdlab/GridWorld-v0
    tdlab solve tdlab/GridWorld-v0 --set env.map=cliff --method policy-iteration
    tdlab solve FrozenLake-v1 --gamma 0.95 --trace --plot frozen.png
    tdlab solve FrozenLake-v1 --horizon 100 --json
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from collections.abc import Sequence
from typing import Any

import numpy as np

from tdlab.errors import ConfigError, TdlabError, UnknownNameError, suggest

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
    return parser


def parse_value(raw: str) -> Any:
    """A ``--set`` value: a JSON or TOML literal when it parses as one, else the string.

    >>> parse_value("0.2"), parse_value("true"), parse_value("[0,0,1]"), parse_value("cliff")
    (0.2, True, [0, 0, 1], 'cliff')
    >>> parse_value("'4x3'"), parse_value("null") is None
    ('4x3', True)
    """
    text = raw.strip()
    try:
        return json.loads(text)
    except ValueError:
        pass
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib  # type: ignore[no-redef]
    try:
        value = tomllib.loads(f"v = {text}")["v"]
    except (tomllib.TOMLDecodeError, KeyError):
        return raw
    # TOML dates and times are not values any tdlab option takes.
    if isinstance(value, (bool, int, float, str, list, dict)):
        return value
    return raw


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
def _gym() -> Any:
    import gymnasium as gym

    import tdlab.envs  # noqa: F401  (registers the tdlab/... ids)

    return gym


def tdlab_ids() -> list[str]:
    """The ids tdlab registers with Gymnasium."""
    gym = _gym()
    import tdlab.envs as envs

    ids = getattr(envs, "TDLAB_ENV_IDS", None)
    if ids is None:
        ids = [k for k in gym.registry if k.startswith("tdlab/")]
    return list(ids)


def toy_text_ids() -> list[str]:
    """Gymnasium's toy-text ids that ``solve`` accepts, as registered in this Gymnasium."""
    gym = _gym()
    ids = [k for k in ("FrozenLake-v1", "FrozenLake8x8-v1", "CliffWalking-v1") if k in gym.registry]
    taxis = [(int(m.group(1)), k) for k in gym.registry if (m := re.fullmatch(r"Taxi-v(\d+)", k))]
    if taxis:
        ids.append(max(taxis)[1])
    return ids


def _unknown_env(env_id: str) -> UnknownNameError:
    gym = _gym()
    known = [*tdlab_ids(), *toy_text_ids()]
    everything = [*known, *(k for k in gym.registry if k not in known)]
    lower = {k.lower(): k for k in everything}
    if env_id.lower() in lower:
        hint = f" Did you mean '{lower[env_id.lower()]}'?"
    elif f"tdlab/{env_id}" in gym.registry:
        hint = f" Did you mean 'tdlab/{env_id}'?"
    else:
        hint = suggest(env_id, known) or suggest(env_id, everything)
    return UnknownNameError(
        f"unknown environment {env_id!r}.{hint} Run `tdlab envs` to list the environments "
        f"`tdlab solve` accepts."
    )


def _accepted_kwargs(env_id: str) -> list[str]:
    """The keyword arguments of an env's constructor (empty if unknown)."""
    import inspect

    gym = _gym()
    try:
        spec = gym.spec(env_id)
        creator = spec.entry_point
        if isinstance(creator, str):
            from gymnasium.envs.registration import load_env_creator

            creator = load_env_creator(creator)
        params = inspect.signature(creator).parameters.values()
    except Exception:  # a best-effort hint; the error itself is raised by the caller
        return []
    kinds = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    return [p.name for p in params if p.kind in kinds and p.name != "self"]


def make_env(env_id: str, env_kwargs: dict[str, Any] | None = None) -> Any:
    """``gymnasium.make(env_id, **env_kwargs)`` with one-sentence errors.

    Raises:
        UnknownNameError: for an id Gymnasium does not know (with a suggestion).
        ConfigError: for a kwarg the env does not take or a value it rejects.
    """
    gym = _gym()
    kwargs = dict(env_kwargs or {})
    if ":" not in env_id and env_id not in gym.registry:
        raise _unknown_env(env_id)
    try:
        return gym.make(env_id, **kwargs)
    except TdlabError as e:
        raise type(e)(f"{env_id}: {_first_line(e)}") from e
    except TypeError as e:
        m = re.search(r"unexpected keyword argument '([^']+)'", str(e))
        if m is None:
            raise ConfigError(
                f"cannot make {env_id} with {_kwargs_text(kwargs)}: {_first_line(e)}"
            ) from e
        bad = m.group(1)
        accepted = [k for k in _accepted_kwargs(env_id) if k != "render_mode"]
        takes = f"; it takes {', '.join(accepted)}" if accepted else ""
        raise ConfigError(
            f"{env_id} has no keyword argument {bad!r} (from --set env.{bad}=...){takes}."
            f"{suggest(bad, accepted)}"
        ) from e
    except gym.error.Error as e:
        raise UnknownNameError(_first_line(e)) from e
    except (ValueError, KeyError, AssertionError) as e:
        what = f"{type(e).__name__} {e}" if isinstance(e, KeyError) else _first_line(e)
        raise ConfigError(f"cannot make {env_id} with {_kwargs_text(kwargs)}: {what}.") from e
    except ModuleNotFoundError as e:
        raise UnknownNameError(
            f"cannot import the module of {env_id!r}: {str(e).rstrip('.')}."
        ) from e


def _kwargs_text(kwargs: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in kwargs.items()) or "no kwargs"


def _first_line(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return text[0] if text else type(e).__name__


def time_limit_of(env: Any) -> int | None:
    """The ``TimeLimit`` of a made env (its episodes' most steps), or None."""
    spec_limit = getattr(getattr(env, "spec", None), "max_episode_steps", None)
    e = env
    while e is not None:
        steps = getattr(e, "_max_episode_steps", None)
        if type(e).__name__ == "TimeLimit" and steps is not None:
            return int(steps)
        e = getattr(e, "env", None)
    return int(spec_limit) if spec_limit is not None else None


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

    console = Console(file=sys.stdout, highlight=False)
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
            out["trace"] = [_jsonable(rec) for rec in trace]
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


# ---------------------------------------------------------------------- output
def _jsonable(x: Any) -> Any:
    """Arrays to lists, numpy scalars to Python, non-finite floats to None (valid JSON)."""
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return _jsonable(x.item())
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _print_json(obj: dict[str, Any]) -> None:
    sys.stdout.write(json.dumps(_jsonable(obj), allow_nan=False) + "\n")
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
