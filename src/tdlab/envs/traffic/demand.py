"""Traffic demand: seeded Poisson arrivals at every entry of a net, written as a SUMO ``.rou.xml``.

Vehicles enter at each *entry* (an edge nothing leads into: the roads attached
at a grid's boundary) as a Poisson process of ``rate`` vehicles per hour.
With ``profile="rush"`` the process is non-homogeneous: its rate is
``rate * m(t)`` with the bell-shaped rush-hour multiplier

    m(t) = 1 + (peak_factor - 1) * exp(-((t - peak_time) / peak_width)**2 / 2),

so demand rises from ``rate`` to ``peak_factor * rate`` at ``peak_time`` and
falls back. Arrivals are drawn by thinning (Lewis & Shedler 1979): candidates
from a homogeneous process at the peak rate, each kept with probability
``m(t) / max m``. Each vehicle drives to an *exit* (an edge that leads
nowhere) drawn uniformly among those other than the one straight back where
it came from, along the shortest path (sumolib's Dijkstra).

Everything is drawn from one ``numpy.random.Generator(seed)``, so a seed fixes
the demand exactly; held-out demand is just another seed.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tdlab.errors import ConfigError

PROFILES = ("flat", "rush")


@dataclass(frozen=True)
class PoissonDemand:
    """Poisson arrivals per entry of a net.

    Attributes:
        rate: vehicles per hour at every entry, or a mapping from entry edge id to
            its rate (entries it leaves out get no traffic). Each rate must be >= 0.
        duration: seconds of simulated time over which vehicles depart.
        profile: ``"flat"`` (constant rate) or ``"rush"`` (the bell-shaped peak above).
        peak_factor: the rush-hour rate at its peak, as a multiple of ``rate`` (>= 1).
        peak_time: when the peak is, in seconds (default: half of ``duration``).
        peak_width: the peak's standard deviation in seconds (default: ``duration / 6``).
        vtype: attributes of SUMO's ``<vType>`` for every vehicle (Krauss car-following;
            ``sigma`` is the driver imperfection, 0 for deterministic driving).
    """

    rate: float | Mapping[str, float] = 400.0
    duration: float = 3600.0
    profile: str = "flat"
    peak_factor: float = 2.0
    peak_time: float | None = None
    peak_width: float | None = None
    vtype: Mapping[str, Any] = field(
        default_factory=lambda: {
            "accel": 2.6,
            "decel": 4.5,
            "sigma": 0.5,
            "length": 5.0,
            "minGap": 2.5,
        }
    )

    def __post_init__(self) -> None:
        rates = (
            self.rate.items() if isinstance(self.rate, Mapping) else [("every entry", self.rate)]
        )
        for where, r in rates:
            if (
                not isinstance(r, (int, float))
                or isinstance(r, bool)
                or not math.isfinite(r)
                or r < 0
            ):
                raise ConfigError(
                    f"demand rate {r!r} vehicles/hour for {where} is invalid; rates must be finite "
                    "numbers >= 0 (0 turns an entry off)."
                )
        if not self.duration > 0:
            raise ConfigError(
                f"demand duration={self.duration!r} must be a positive number of seconds."
            )
        if self.profile not in PROFILES:
            raise ConfigError(
                f"demand profile={self.profile!r} is not known; use one of {', '.join(PROFILES)}."
            )
        if not self.peak_factor >= 1:
            raise ConfigError(f"peak_factor={self.peak_factor!r} must be >= 1 (1 means no peak).")
        if self.peak_width is not None and not self.peak_width > 0:
            raise ConfigError(
                f"peak_width={self.peak_width!r} must be a positive number of seconds."
            )

    def multiplier(self, t: np.ndarray) -> np.ndarray:
        """The rate multiplier ``m(t)`` at times ``t`` (seconds); all ones for the flat profile."""
        t = np.asarray(t, dtype=float)
        if self.profile == "flat":
            return np.ones_like(t)
        mu = self.duration / 2 if self.peak_time is None else self.peak_time
        sd = self.duration / 6 if self.peak_width is None else self.peak_width
        return 1.0 + (self.peak_factor - 1.0) * np.exp(-0.5 * ((t - mu) / sd) ** 2)

    def departures(self, rate: float, rng: np.random.Generator) -> np.ndarray:
        """Sorted departure times (seconds) of one entry's Poisson process at ``rate`` vehicles/hour."""
        peak = rate / 3600.0 * (self.peak_factor if self.profile == "rush" else 1.0)
        if peak <= 0:
            return np.empty(0)
        n = rng.poisson(peak * self.duration)
        times = np.sort(rng.uniform(0.0, self.duration, size=n))
        if self.profile == "flat":
            return times
        keep = rng.uniform(size=n) * self.peak_factor < self.multiplier(times)  # thinning
        return times[keep]


def entries_and_exits(net: Any) -> tuple[list[Any], list[Any]]:
    """The edges traffic can enter by (nothing leads in) and leave by (they lead nowhere)."""
    edges = [e for e in net.getEdges() if e.getFunction() != "internal" and e.allows("passenger")]
    entries = [e for e in edges if not e.getIncoming()]
    exits = [e for e in edges if not e.getOutgoing()]
    return entries, exits


def write_routes(
    net_file: str | Path,
    route_file: str | Path,
    demand: PoissonDemand | None = None,
    seed: int = 0,
    *,
    net: Any = None,
) -> Path:
    """Draw ``demand`` on the net of ``net_file`` with ``seed`` and write it to ``route_file``.

    ``net``: the net of ``net_file`` already read by sumolib (saves reading it again).

    Returns:
        ``route_file``, as a :class:`~pathlib.Path`.

    Raises:
        ConfigError: for a rate given for an edge that is not an entry, or a net without
            entries and exits.
    """
    from tdlab.envs.traffic.nets import read_net

    demand = PoissonDemand() if demand is None else demand
    net = read_net(net_file) if net is None else net
    entries, exits = entries_and_exits(net)
    if not entries or not exits:
        raise ConfigError(
            f"{str(net_file)!r} has no entry or no exit edges (edges nothing leads into / that lead "
            "nowhere); attach roads at the boundary (netgenerate --grid.attach-length)."
        )
    entry_ids = [e.getID() for e in entries]
    if isinstance(demand.rate, Mapping):
        unknown = sorted(set(demand.rate) - set(entry_ids))
        if unknown:
            raise ConfigError(
                f"demand rate given for {unknown[0]!r}, which is not an entry of {str(net_file)!r}; "
                f"the entries are {', '.join(entry_ids)}."
            )
        rates = {e: float(demand.rate.get(e, 0.0)) for e in entry_ids}
    else:
        rates = dict.fromkeys(entry_ids, float(demand.rate))

    rng = np.random.default_rng(seed)
    routes: dict[tuple[str, str], tuple[str, ...]] = {}
    vehicles: list[tuple[float, str, str]] = []  # (depart, from, to)
    for entry in entries:
        # Every exit but the one back towards where the vehicle came from.
        options = [x for x in exits if x.getToNode() is not entry.getFromNode()]
        reachable = []
        for x in options:
            key = (entry.getID(), x.getID())
            if key not in routes:
                path, _ = net.getShortestPath(entry, x, vClass="passenger")
                if path is None:
                    continue
                routes[key] = tuple(e.getID() for e in path)
            reachable.append(x.getID())
        if not reachable:
            continue
        times = demand.departures(rates[entry.getID()], rng)
        picks = rng.integers(len(reachable), size=len(times))
        vehicles += [
            (float(t), entry.getID(), reachable[k]) for t, k in zip(times, picks, strict=True)
        ]
    vehicles.sort(key=lambda v: v[0])

    root = ET.Element("routes")
    vtype = {"id": "car", "vClass": "passenger", **{k: str(v) for k, v in demand.vtype.items()}}
    ET.SubElement(root, "vType", vtype)
    used = sorted({(f, t) for _, f, t in vehicles})
    route_ids = {key: f"r_{key[0]}_{key[1]}" for key in used}
    for key in used:
        ET.SubElement(root, "route", {"id": route_ids[key], "edges": " ".join(routes[key])})
    for i, (t, f, to) in enumerate(vehicles):
        ET.SubElement(
            root,
            "vehicle",
            {
                "id": f"v{i}",
                "type": "car",
                "route": route_ids[(f, to)],
                "depart": f"{t:.2f}",
                "departLane": "best",
                "departSpeed": "max",
            },
        )
    ET.indent(root)
    route_file = Path(route_file)
    comment = (
        f"<!-- tdlab Poisson demand: seed {seed}, {len(vehicles)} vehicles, rate {dict(sorted(rates.items()))} "
        f"veh/h, duration {demand.duration:g} s, profile {demand.profile} -->\n"
    )
    with open(route_file, "w", encoding="utf-8") as out:
        out.write('<?xml version="1.0" encoding="UTF-8"?>\n' + comment)
        out.write(ET.tostring(root, encoding="unicode"))
        out.write("\n")
    return route_file


def write_shipped(folder: str | Path | None = None) -> list[Path]:
    """Regenerate the shipped nets and their one-hour route files (demand seed 0) in ``folder``."""
    from tdlab.envs.traffic.nets import DATA, SHIPPED, generate_grid

    folder = Path(DATA if folder is None else folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, (rows, cols, rate, profile) in SHIPPED.items():
        net_file = generate_grid(folder / f"{name}.net.xml", rows, cols)
        route_file = write_routes(
            net_file, folder / f"{name}.rou.xml", PoissonDemand(rate=rate, profile=profile), seed=0
        )
        written += [net_file, route_file]
    return written


if __name__ == "__main__":  # pragma: no cover - the maintainers' regeneration script
    for p in write_shipped():
        print(p)
