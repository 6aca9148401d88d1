"""Team metrics of one episode, from SUMO's tripinfo output.

SUMO writes one ``<tripinfo>`` element per vehicle that reached its
destination (``--tripinfo-output``). Per trip it records, among others:

* ``duration``: arrival minus departure time, in seconds (the trip time);
* ``timeLoss``: the time lost against driving the route at the desired speed
  (slowing for junctions, queueing, red lights);
* ``departDelay``: how long the vehicle waited to be inserted after its
  scheduled departure (insertion is blocked while the entry lane is full);
* ``waitingTime``: the seconds it spent at a speed below 0.1 m/s.

The metrics follow RESCO (Ault & Sharon 2021, *Reinforcement Learning
Benchmarks for Traffic Signal Control*, NeurIPS Datasets and Benchmarks):
the delay of a trip is ``timeLoss + departDelay``, so a controller that keeps
vehicles out of the net by blocking the entries is not rewarded for it. The
means are over completed trips only; the vehicles still driving or still
waiting to enter at the end of the episode are counted separately
(``vehicles_in_net``, ``vehicles_waiting_to_enter``), so a controller that
strands traffic shows up there.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

METRIC_NAMES = (
    "mean_delay",
    "mean_waiting_time",
    "mean_trip_time",
    "throughput",
    "vehicles_in_net",
    "vehicles_waiting_to_enter",
)


def read_tripinfo(path: str | Path) -> list[dict[str, float]]:
    """The completed trips of a tripinfo file: per trip its ``duration``, ``timeLoss``,
    ``departDelay``, ``waitingTime`` and ``routeLength`` as floats.

    A file cut short (a simulation that died before closing it) yields the trips
    written so far.
    """
    keys = ("duration", "timeLoss", "departDelay", "waitingTime", "routeLength")
    trips = []
    try:
        for _, elem in ET.iterparse(str(path), events=("end",)):
            if elem.tag == "tripinfo":
                trips.append({k: float(elem.get(k, "nan")) for k in keys})
                elem.clear()
    except ET.ParseError:
        pass  # a truncated file: keep the trips before the cut
    return trips


def episode_metrics(
    trips: list[dict[str, float]], vehicles_in_net: int, vehicles_waiting_to_enter: int
) -> dict[str, float]:
    """The team metrics of an episode (see the module docstring); the means are NaN without trips."""

    def mean(values: list[float]) -> float:
        return math.fsum(values) / len(values) if values else math.nan

    return {
        "mean_delay": mean([t["timeLoss"] + t["departDelay"] for t in trips]),
        "mean_waiting_time": mean([t["waitingTime"] for t in trips]),
        "mean_trip_time": mean([t["duration"] for t in trips]),
        "throughput": float(len(trips)),
        "vehicles_in_net": float(vehicles_in_net),
        "vehicles_waiting_to_enter": float(vehicles_waiting_to_enter),
    }
