"""Road networks: grids from SUMO's ``netgenerate``, the shipped nets, and reading a net's signals.

:func:`generate_grid` calls SUMO's own generator (``netgenerate --grid``) for a
``rows x cols`` grid of signalised junctions with roads attached at the
boundary, so that traffic enters and leaves through the fringe. Every approach
has ``lanes`` through lanes plus, by default, a dedicated left-turn lane over
the full block, which gives SUMO's usual four-phase program at every junction:
through-and-right for one axis, its protected left, then the same for the
other axis (yellow phases in between).

:func:`read_junctions` reads a net's signals through sumolib into
:class:`Junction` records: the controlled links, the incoming and outgoing
lanes, the *green phases* of the net's first program (the phases with at
least one green light and no yellow), and that program's cycle, which the
fixed-time controller replays.

The shipped nets (``grid2x2``, ``grid4x4``, in ``data/``) were made by
:func:`tdlab.envs.traffic.demand.write_shipped` (``python -m tdlab.envs.traffic.demand``), with routes from
:mod:`tdlab.envs.traffic.demand`.
"""

from __future__ import annotations

import subprocess
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tdlab.envs.traffic.sumo import INSTALL_HINT, sumo_binary, sumo_home
from tdlab.errors import ConfigError

DATA = Path(__file__).resolve().parent / "data"

#: The nets tdlab ships: name -> (rows, cols, demand in vehicles/hour per entry, profile).
SHIPPED: dict[str, tuple[int, int, float, str]] = {
    "grid2x2": (2, 2, 400.0, "flat"),
    "grid4x4": (4, 4, 300.0, "flat"),
}


def shipped_net(name: str = "grid2x2") -> tuple[Path, Path]:
    """The ``(net_file, route_file)`` of a shipped net (``"grid2x2"`` or ``"grid4x4"``)."""
    if name not in SHIPPED:
        raise ConfigError(f"there is no shipped net {name!r}; tdlab ships {', '.join(SHIPPED)}.")
    return DATA / f"{name}.net.xml", DATA / f"{name}.rou.xml"


def generate_grid(
    path: str | Path,
    rows: int,
    cols: int | None = None,
    *,
    length: float = 200.0,
    lanes: int = 2,
    left_turn_lanes: bool = True,
    speed: float = 13.89,
    attach: str = "xy",
) -> Path:
    """Write a ``rows x cols`` grid of signalised junctions to ``path`` with ``netgenerate``.

    Args:
        path: the ``.net.xml`` to write.
        rows, cols: junctions along y and x (``cols`` defaults to ``rows``); at least 1 each.
        length: block length in metres, also the length of the roads attached at the boundary.
        lanes: through lanes per approach.
        left_turn_lanes: add a dedicated left-turn lane per approach (the four-phase layout).
        speed: the speed limit in m/s (13.89 = 50 km/h).
        attach: the boundaries roads are attached at: ``"xy"`` (all four sides), ``"x"``
            (west and east only), ``"y"`` (south and north only); a side without them
            has junctions with three arms instead of four.

    Returns:
        ``path``, as a :class:`~pathlib.Path`.
    """
    cols = rows if cols is None else cols
    for name, value in (("rows", rows), ("cols", cols), ("lanes", lanes)):
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise ConfigError(
                f"{name}={value!r} is not a valid grid size; use a whole number >= 1."
            )
    for name, number in (("length", length), ("speed", speed)):
        if not number > 0:
            raise ConfigError(f"{name}={number!r} must be a positive number.")
    if attach not in ("xy", "x", "y"):
        raise ConfigError(f"attach={attach!r} is not valid; use 'xy', 'x' or 'y'.")
    path = Path(path)
    cmd = [
        sumo_binary("netgenerate"),
        "--grid",
        "--grid.x-number", str(cols),
        "--grid.y-number", str(rows),
        "--grid.length", str(length),
        "--grid.x-attach-length", str(length if "x" in attach else 0),
        "--grid.y-attach-length", str(length if "y" in attach else 0),
        # Every junction a signal; netgenerate drops the ones at the dead-end fringe by itself.
        "--default-junction-type", "traffic_light",
        "--default.lanenumber", str(lanes),
        "--default.speed", str(speed),
        "--no-turnarounds", "true",
        "--no-warnings", "true",
        "--output-file", str(path),
    ]  # fmt: skip
    if left_turn_lanes:
        # A turn lane longer than the block makes netgenerate widen the whole block.
        cmd += ["--turn-lanes", "1", "--turn-lanes.length", str(2 * length)]
    done = subprocess.run(cmd, capture_output=True, text=True, env=_env())
    if done.returncode != 0 or not path.exists():
        why = (done.stderr or done.stdout).strip().splitlines()
        raise ConfigError(
            f"netgenerate could not write {path}: {why[-1] if why else 'no message'}."
        )
    return path


def _env() -> dict[str, str]:
    import os

    sumo_home()
    return dict(os.environ)


@dataclass(frozen=True)
class Junction:
    """One signalised junction (a SUMO traffic-light id) as the env sees it.

    Attributes:
        id: the traffic light's id in the net.
        green_states: the net program's green phases, as SUMO signal strings
            (one character per controlled link: ``G``/``g`` green, ``r`` red, ...).
        cycle: the net program's cycle as ``(green phase index, seconds)``: each
            green with its own duration plus that of the transition phases after it.
        in_lanes: the incoming lanes the signal controls, in link order, each once.
        out_lanes: the lanes the controlled links lead to, each once.
        links: every controlled connection as ``(link index, index into in_lanes, index
            into out_lanes)``, sorted; the link index is the position of its light in a
            signal string (a light may control several connections, and an index no
            connection uses is simply absent).
        lane_lengths: length in metres of each lane in ``in_lanes + out_lanes``.
    """

    id: str
    green_states: tuple[str, ...]
    cycle: tuple[tuple[int, float], ...]
    in_lanes: tuple[str, ...]
    out_lanes: tuple[str, ...]
    links: tuple[tuple[int, int, int], ...]
    lane_lengths: tuple[float, ...]

    @property
    def num_greens(self) -> int:
        return len(self.green_states)

    def yellow_state(self, src: int, dst: int) -> str:
        """The transition from green ``src`` to green ``dst``: lights that turn red show yellow first."""
        a, b = self.green_states[src], self.green_states[dst]
        return "".join("y" if s in "Gg" and t not in "Gg" else s for s, t in zip(a, b, strict=True))

    def green_lanes(self, phase: int) -> tuple[int, ...]:
        """Indices into ``in_lanes`` with at least one green link in green phase ``phase``."""
        state = self.green_states[phase]
        return tuple(sorted({i for k, i, _ in self.links if k < len(state) and state[k] in "Gg"}))


def _is_green(state: str) -> bool:
    return any(c in "Gg" for c in state) and not any(c in "yYu" for c in state)


def read_net(net_file: str | Path) -> Any:
    """The sumolib net of ``net_file`` (with its signal programs), or one ConfigError sentence."""
    sumo_home()
    try:
        import sumolib
    except ImportError as e:
        raise ConfigError(f"SUMO's sumolib cannot be imported ({e}); {INSTALL_HINT}.") from None

    path = check_file(net_file, "net_file", ".net.xml")
    try:
        net = sumolib.net.readNet(str(path), withPrograms=True)
    except Exception as e:  # sumolib raises SAX errors, KeyErrors, ... on bad files
        raise ConfigError(
            f"net_file {str(net_file)!r} does not parse as a SUMO network ({_first_line(e)}); "
            "pass a .net.xml written by netconvert or netgenerate."
        ) from None
    if not net.getEdges():
        raise ConfigError(
            f"net_file {str(net_file)!r} has no edges; pass a .net.xml written by netconvert or netgenerate."
        )
    return net


def read_junctions(net: Any, net_file: str | Path = "the net") -> list[Junction]:
    """The signalised junctions of a sumolib ``net``, one :class:`Junction` each, sorted by id.

    Raises:
        ConfigError: when the net has no traffic light, or a traffic light has no green phase.
    """
    junctions = []
    for tls in sorted(net.getTrafficLights(), key=lambda t: t.getID()):
        programs = tls.getPrograms()
        connections = tls.getConnections()
        if not programs or not connections:
            continue
        program = programs[sorted(programs)[0]]
        phases = [(p.state, float(p.duration)) for p in program.getPhases()]
        greens: list[str] = []
        for state, _ in phases:
            if _is_green(state) and state not in greens:
                greens.append(state)
        if not greens:
            raise ConfigError(
                f"traffic light {tls.getID()!r} in {str(net_file)!r} has no green phase (no phase with a "
                "'G' or 'g' and no yellow); give its program a green phase, e.g. with "
                "netconvert --tls.rebuild."
            )
        # The cycle: each green phase with the transition phases that follow it.
        cycle: list[list[float]] = []
        for state, duration in phases:
            if _is_green(state):
                cycle.append([greens.index(state), duration])
            elif cycle:
                cycle[-1][1] += duration
        if phases and not _is_green(phases[0][0]):  # leading transitions belong to the last green
            lead = 0.0
            for state, duration in phases:
                if _is_green(state):
                    break
                lead += duration
            cycle[-1][1] += lead
        in_lanes: list[str] = []
        out_lanes: list[str] = []
        lengths: dict[str, float] = {}
        for in_lane, out_lane, _ in sorted(connections, key=lambda c: c[2]):
            for lane, bucket in ((in_lane, in_lanes), (out_lane, out_lanes)):
                if lane.getID() not in bucket:
                    bucket.append(lane.getID())
                    lengths[lane.getID()] = float(lane.getLength())
        links = sorted(
            (int(k), in_lanes.index(i.getID()), out_lanes.index(o.getID()))
            for i, o, k in connections
        )
        junctions.append(
            Junction(
                id=tls.getID(),
                green_states=tuple(greens),
                cycle=tuple((int(g), float(d)) for g, d in cycle),
                in_lanes=tuple(in_lanes),
                out_lanes=tuple(out_lanes),
                links=tuple(links),
                lane_lengths=tuple(lengths[lane] for lane in in_lanes + out_lanes),
            )
        )
    if not junctions:
        raise ConfigError(
            f"{str(net_file)!r} has no traffic light with a program; the env needs at least one "
            "signalised junction (netgenerate/netconvert --tls.guess or --default-junction-type traffic_light)."
        )
    return junctions


def check_file(path: str | Path, what: str, suffix: str) -> Path:
    """``path`` as a Path if it is an existing file, else one ConfigError sentence naming ``what``."""
    p = Path(path)
    if not p.is_file():
        where = "is a folder" if p.is_dir() else "does not exist"
        raise ConfigError(
            f"{what} {str(path)!r} {where}; pass the path of an existing SUMO {suffix} file."
        )
    return p


def check_routes(route_file: str | Path) -> Path:
    """``route_file`` if it exists and parses as a SUMO ``<routes>`` file, else one ConfigError sentence."""
    p = check_file(route_file, "route_file", ".rou.xml")
    try:
        root_tag = None
        for _, elem in ET.iterparse(p, events=("start",)):
            root_tag = elem.tag
            break
        ET.parse(p)
    except ET.ParseError as e:
        raise ConfigError(
            f"route_file {str(route_file)!r} does not parse as XML ({e}); pass a SUMO .rou.xml "
            "(e.g. one written by tdlab.envs.traffic.demand.write_routes)."
        ) from None
    if root_tag != "routes":
        raise ConfigError(
            f"route_file {str(route_file)!r} has root element <{root_tag}>, not <routes>; pass a SUMO .rou.xml."
        )
    return p


def _first_line(err: BaseException) -> str:
    text = str(err).strip()
    return text.splitlines()[0] if text else type(err).__name__
