"""Where MuJoCo's engine warnings go: tdlab's log, each distinct text once per process.

By default the engine prints every warning to stdout and appends it to
``MUJOCO_LOG.TXT`` in the working directory, which litters a user's folder and a
``--json`` stdout. MuJoCo 4 warns, on every env made, that Gymnasium's own XML uses
the deprecated ``settotalmass`` compiler attribute: that one goes to the debug log
(it is Gymnasium's to fix, and the model compiles the same); others are warnings.

Both the harness's :func:`tdlab.run.envs.make_env` and the deep agents' env copies
(made again from the spec, in a worker process too with ``vectorization = "async"``)
call :func:`route_mujoco_warnings`; in a worker, whose logging is not configured,
Python's last-resort handler prints warnings (not debug lines) to stderr.
"""

from __future__ import annotations

import logging
import re
from typing import Any

#: MuJoCo warnings already reported (each distinct text once per process).
_SEEN: set[str] = set()
_installed = False


def is_mujoco_spec(spec: Any) -> bool:
    """Whether a Gymnasium env spec is one of Gymnasium's MuJoCo envs."""
    ep = getattr(spec, "entry_point", None)
    return isinstance(ep, str) and re.match(r"gymnasium\.envs\.mujoco\.", ep) is not None


def route_mujoco_warnings() -> None:
    """Install the handler (once per process; nothing when MuJoCo is not installed)."""
    global _installed
    if _installed:
        return
    try:
        import mujoco
    except ImportError:
        return
    setter = getattr(mujoco, "set_mju_user_warning", None)
    if setter is None:
        return
    logger = logging.getLogger("tdlab.run")

    def on_warning(msg: str) -> None:
        text = str(msg).strip()
        if text in _SEEN:
            return
        _SEEN.add(text)
        level = logging.DEBUG if "settotalmass" in text else logging.WARNING
        logger.log(level, f"MuJoCo: {text}")

    setter(on_warning)
    _installed = True
