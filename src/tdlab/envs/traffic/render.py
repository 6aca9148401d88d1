"""A matplotlib picture of a SUMO net: the roads, each signal's lights and the queues.

The geometry comes from the net file through sumolib (lane shapes in metres).
Roads are drawn once, as a grey background; each frame adds, per controlled
lane, a dot at its stop line in the colour of its light (green, yellow, red:
a lane with several links shows the most permissive one) and a bar back from
the stop line as long as its queue (halting vehicles x 7.5 m), in dark red.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tdlab.envs.traffic.nets import Junction

COLOURS = {"G": "#1a9641", "g": "#74c476", "y": "#fdae61", "Y": "#fdae61", "u": "#fdae61"}
RED = "#d7191c"
QUEUE = "#67000d"
VEHICLE_SPACE = 7.5


def _rank(light: str) -> int:
    """How permissive a SUMO light is: green, minor green, yellow, anything else (red)."""
    return {"G": 0, "g": 1, "y": 2, "Y": 2, "u": 2}.get(light, 3)


def _back_along(shape: list[tuple[float, float]], distance: float) -> list[tuple[float, float]]:
    """The part of polyline ``shape`` within ``distance`` metres of its end, from the end backwards."""
    points = [shape[-1]]
    left = distance
    for (x1, y1), (x0, y0) in zip(shape[::-1][:-1], shape[::-1][1:], strict=True):
        seg = float(np.hypot(x1 - x0, y1 - y0))
        if seg >= left:
            f = left / seg if seg > 0 else 0.0
            points.append((x1 + (x0 - x1) * f, y1 + (y0 - y1) * f))
            return points
        points.append((x0, y0))
        left -= seg
    return points


class NetDrawing:
    """Draws one net repeatedly (the background is built once)."""

    def __init__(
        self, net: Any, junctions: dict[str, Junction], size: float = 6.0, dpi: int = 80
    ) -> None:
        import matplotlib

        matplotlib.use("Agg", force=False)
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.collections import LineCollection
        from matplotlib.figure import Figure

        self._LineCollection = LineCollection
        self.fig = Figure(figsize=(size, size), dpi=dpi)
        self._canvas = FigureCanvasAgg(self.fig)
        self.ax = self.fig.add_axes((0.02, 0.02, 0.96, 0.92))
        self.ax.set_aspect("equal")
        self.ax.set_axis_off()
        roads = [lane.getShape() for edge in net.getEdges() for lane in edge.getLanes()]
        self.ax.add_collection(LineCollection(roads, colors="#bbbbbb", linewidths=1.0, zorder=1))
        (x0, y0), (x1, y1) = net.getBBoxXY()
        pad = 0.03 * max(x1 - x0, y1 - y0, 1.0)
        self.ax.set_xlim(x0 - pad, x1 + pad)
        self.ax.set_ylim(y0 - pad, y1 + pad)
        self._shapes = {}
        self._junctions = junctions
        for j in junctions.values():
            for lane in j.in_lanes:
                self._shapes[lane] = net.getLane(lane).getShape()
        self._artists: list[Any] = []
        self._title = self.ax.set_title("", fontsize=9)

    def draw(self, states: dict[str, str], halting: dict[str, int], title: str = "") -> np.ndarray:
        """The frame for the signal ``states`` (per junction) and ``halting`` counts (per lane)."""
        for artist in self._artists:
            artist.remove()
        self._artists = []
        bars, points, colours = [], [], []
        for a, j in self._junctions.items():
            state = states[a]
            best: dict[int, str] = {}  # per in-lane: its most permissive light
            for k, i, _ in j.links:
                c = state[k] if k < len(state) else "r"
                if i not in best or _rank(c) < _rank(best[i]):
                    best[i] = c
            for i, lane in enumerate(j.in_lanes):
                shape = self._shapes[lane]
                points.append(shape[-1])
                colours.append(COLOURS.get(best.get(i, "r"), RED))
                q = halting.get(lane, 0)
                if q > 0:
                    bars.append(_back_along(shape, q * VEHICLE_SPACE))
        if bars:
            lc = self._LineCollection(bars, colors=QUEUE, linewidths=3.0, zorder=2)
            self.ax.add_collection(lc)
            self._artists.append(lc)
        if points:
            xy = np.asarray(points)
            self._artists.append(self.ax.scatter(xy[:, 0], xy[:, 1], s=12, c=colours, zorder=3))
        self._title.set_text(title)
        self._canvas.draw()
        rgba = np.asarray(self._canvas.buffer_rgba())
        return np.ascontiguousarray(rgba[:, :, :3])

    def close(self) -> None:
        self.fig.clear()
