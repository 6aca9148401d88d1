"""``tdlab presets``: the tuned presets ``tdlab train`` starts from, and one in full."""

from __future__ import annotations

import argparse
import re
import sys
from typing import Any

from tdlab.cli.common import print_json


def add_parser(sub: Any) -> None:
    """The ``presets`` subcommand."""
    p = sub.add_parser(
        "presets",
        help="list the tuned presets train starts from (or show one)",
        description="List tdlab's tuned presets: per algorithm and env id, the settings "
        "`tdlab train ALGO ENV_ID` starts from, with the published score each was checked "
        "against. With NAME (ALGO/ENV_ID), print that preset as a run config.",
    )
    p.add_argument("name", nargs="?", metavar="NAME", help="a preset to show (ALGO/ENV_ID)")
    p.add_argument("--algo", default=None, metavar="ALGO", help="only this algorithm's presets")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_presets)


def _row(p: Any) -> dict[str, Any]:
    return {
        "name": p.name,
        "algo": p.algo,
        "env": p.env,
        "steps": p.steps,
        "target_return": p.target_return,
        "reference": dict(p.reference) if p.reference else None,
        "about": p.about,
        "checked": p.checked,
        "config": p.run_config(),
    }


_SCALAR_ARRAY = re.compile(r"\[\n((?:[ \t]+[^\n\[\]{}]*,\n)+)\]")


def inline_arrays(text: str) -> str:
    r"""TOML text with each array of scalars on one line (tomli_w writes one element per
    line): ``net_arch = [64, 64]``. Arrays holding arrays or tables are left as they are.

    >>> inline_arrays("a = [\n    64,\n    64,\n]\nb = 1\n")
    'a = [64, 64]\nb = 1\n'
    """

    def one_line(m: re.Match[str]) -> str:
        items = [line.strip()[:-1] for line in m.group(1).splitlines()]
        return "[" + ", ".join(items) + "]"

    return _SCALAR_ARRAY.sub(one_line, text)


def cmd_presets(args: argparse.Namespace) -> int:
    """``tdlab presets [NAME]``: the presets, or one of them as a run config."""
    from tdlab import presets

    if args.name is not None:
        p = presets.get_preset(args.name, args.algo)
        if args.json:
            print_json(_row(p))
            return 0
        import tomli_w

        from tdlab.run.config import RUN_KEYS

        config = p.run_config()
        config["preset"] = p.name
        ordered = {k: config[k] for k in RUN_KEYS if k in config}
        print(f"# {p.name}: {p.about}")
        if p.reference_text():
            print(f"# published: {p.reference_text()}")
        if p.checked:
            print(f"# checked: {p.checked}")
        print(f"# train with it: tdlab train {p.algo} {p.env}")
        print(inline_arrays(tomli_w.dumps(ordered)), end="")
        return 0
    rows = [p for p in presets.all_presets().values() if args.algo in (None, p.algo)]
    if args.algo is not None and not rows:
        from tdlab.errors import UnknownNameError

        algos = sorted({p.algo for p in presets.all_presets().values()})
        raise UnknownNameError(
            f"no presets for {args.algo!r}; algorithms with presets: {', '.join(algos)}."
        )
    if args.json:
        print_json({"presets": [_row(p) for p in rows]})
        return 0
    from rich import box
    from rich.console import Console
    from rich.table import Table

    from tdlab import display

    table = Table(
        title="tdlab presets (tdlab train ALGO ENV_ID starts from these)",
        header_style="bold",
        title_justify="left",
        box=box.SIMPLE_HEAD,
    )
    for col in ("name", "steps", "target", "published score"):
        table.add_column(col, no_wrap=True)
    for p in rows:
        table.add_row(
            p.name,
            f"{p.steps:,}" if p.steps else "-",
            f"{p.target_return:g}" if p.target_return is not None else "-",
            p.reference_text() or "- (none published)",
        )
    console = Console(file=sys.stdout, highlight=False)
    display.print_wide(console, table)
    console.print(
        "Show one and what tdlab measured with it: tdlab presets NAME. Train without: "
        "tdlab train ALGO ENV_ID --preset none"
    )
    return 0
