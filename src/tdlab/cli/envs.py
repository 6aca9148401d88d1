"""``tdlab envs``: tdlab's environments, the Gymnasium ones ``solve`` accepts (finite, with an
exact model) and Gymnasium's classic control, toy-text, Box2D and MuJoCo envs for ``train``."""

from __future__ import annotations

import argparse
import re
import sys
from typing import Any

from tdlab.cli.common import print_json
from tdlab.errors import TdlabError
from tdlab.run.envs import gymnasium_train_ids, make_env, tdlab_ids, time_limit_of, toy_text_ids

#: Gymnasium's toy-text environments that publish an exact transition table.
#: Taxi's version is looked up in the installed Gymnasium (see :func:`toy_text_ids`).
TOY_TEXT_DESCRIPTIONS = {
    "FrozenLake-v1": "Gymnasium's 4x4 frozen lake: slippery ice, holes end the episode, +1 at the goal.",
    "FrozenLake8x8-v1": "Gymnasium's 8x8 frozen lake.",
    "CliffWalking-v1": "Gymnasium's 4x12 cliff walking: -1 per step, the cliff costs -100 and resets.",
    "CliffWalkingSlippery-v1": "Gymnasium's cliff walking, slippery: each move goes one of three ways.",
    "Blackjack-v1": "Gymnasium's blackjack (S&B Example 5.1); tdlab builds its exact model (infinite deck).",
    "Taxi": "Gymnasium's taxi: pick a passenger up and drop them off on a 5x5 grid (500 states).",
}


def add_parser(sub: Any) -> None:
    """The ``envs`` subcommand."""
    p_envs = sub.add_parser(
        "envs",
        help="list the environments (tdlab's, and the Gymnasium ones `solve` and `train` accept)",
        description="List tdlab's registered environments, the Gymnasium toy-text "
        "environments that `tdlab solve` can solve exactly, and Gymnasium's classic control, "
        "toy-text, Box2D and MuJoCo environments for `tdlab train` (any other registered "
        "Gymnasium id works with `tdlab train` too).",
    )
    p_envs.add_argument(
        "--json", action="store_true", help="print one JSON object instead of tables"
    )
    p_envs.set_defaults(func=cmd_envs)


#: The commands that take an env, by whether it has an exact finite model.
COMMANDS = {True: ["solve", "train"], False: ["train"]}

#: Where to find the ids the tables leave out.
MORE_IDS = (
    "Any other registered Gymnasium id works with `tdlab train` too; list them with "
    "python -c 'import gymnasium; gymnasium.pprint_registry()'."
)


def _has_model(base: Any) -> bool:
    """Whether ``solve`` can build the exact model of an (unwrapped) env."""
    if hasattr(base, "get_mdp") or isinstance(getattr(base, "P", None), dict):
        return True
    from tdlab.mdp.convert import known_default_gamma  # third-party envs tdlab models

    return known_default_gamma(base) is not None


def _env_row(env_id: str, description: str) -> dict[str, Any]:
    row: dict[str, Any] = {"id": env_id, "description": description}
    try:
        env = make_env(env_id)
    except TdlabError as e:
        row.update(
            finite=False, observation_space=None, action_space=None, error=str(e), commands=[]
        )
        return row
    try:
        finite = _has_model(env.unwrapped)
        row.update(
            finite=finite,
            observation_space=str(env.observation_space),
            action_space=str(env.action_space),
            max_episode_steps=time_limit_of(env),
            commands=COMMANDS[finite],
        )
    finally:
        env.close()
    return row


def _train_rows(skip: set[str]) -> list[dict[str, Any]]:
    """Rows of Gymnasium's own envs for ``train``; a family not installed says how to get it."""
    rows = []
    for entry in gymnasium_train_ids():
        if entry["id"] in skip:
            continue
        text = f"Gymnasium {entry['family']}"
        if not entry["installed"]:
            rows.append(
                {
                    "id": entry["id"],
                    "description": f"{text} (not installed: {entry['install']})",
                    "finite": None,
                    "observation_space": None,
                    "action_space": None,
                    "commands": ["train"],
                    "installed": False,
                }
            )
            continue
        row = _env_row(entry["id"], text)
        row["installed"] = "error" not in row
        rows.append(row)
    return rows


def _multiagent_rows() -> list[dict[str, Any]]:
    """tdlab's multi-agent ids with their one-line descriptions (nothing is imported or made)."""
    from tdlab.envs.multiagent import MULTIAGENT_ENV_IDS, describe

    return [
        {"id": i, "commands": ["train"], "multiagent": True, "description": describe(i)}
        for i in MULTIAGENT_ENV_IDS
    ]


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
    train_only = _train_rows({row["id"] for row in theirs})
    multi = _multiagent_rows()
    if args.json:
        print_json(
            {
                "tdlab": ours,
                "multiagent": multi,
                "gymnasium": theirs,
                "gymnasium_train": train_only,
                "more": MORE_IDS,
            }
        )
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
        (
            "More Gymnasium environments for `tdlab train` (deep agents; tabular ones on finite observations)",
            train_only,
        ),
    ):
        table = Table(title=title, header_style="bold", title_justify="left", box=box.SIMPLE_HEAD)
        table.add_column("id", no_wrap=True)
        table.add_column("finite", justify="center", no_wrap=True)
        table.add_column("commands", no_wrap=True)
        table.add_column("observations")
        table.add_column("actions")
        table.add_column("description", ratio=1)
        for row in rows:
            table.add_row(
                row["id"],
                {True: "yes", False: "no", None: "?"}[row["finite"]],
                ", ".join(row["commands"]),
                _short_space(row.get("observation_space")),
                _short_space(row.get("action_space")),
                escape(row["description"])
                if "error" not in row
                else f"[red]{escape(row['error'])}[/red]",
            )
        console.print(table)
    table = Table(
        title="Multi-agent environments (PettingZoo ParallelEnvs; the marl extra)",
        header_style="bold",
        title_justify="left",
        box=box.SIMPLE_HEAD,
    )
    table.add_column("id", no_wrap=True)
    table.add_column("commands", no_wrap=True)
    table.add_column("description", ratio=1)
    for row in multi:
        table.add_row(row["id"], ", ".join(row["commands"]), escape(row["description"]))
    console.print(table)
    console.print(
        "Solve a finite one exactly: tdlab solve ENV_ID  (tdlab solve --help for options)"
    )
    console.print(
        f"Train on any of them: tdlab train ALGO ENV_ID  (tdlab algos lists ALGO). {MORE_IDS}"
    )
    return 0
