"""Non-learning signal controllers for :class:`~tdlab.envs.traffic.env.TrafficSignalsEnv`.

Each is a plain class with ``act(env) -> {agent: green phase}`` (a harness
calls ``env.step(controller.act(env))``) and ``reset()``. They read the env's
SUMO state through its documented methods (:meth:`~TrafficSignalsEnv.lane_counts`,
:attr:`~TrafficSignalsEnv.junctions`, :meth:`~TrafficSignalsEnv.current_green`,
:meth:`~TrafficSignalsEnv.green_time`, :attr:`~TrafficSignalsEnv.sim_time`), and go through
the same env mechanics as a learner: the env's yellow transitions, min green
and max green apply to them too, so all controllers are compared on equal
terms.

>>> from tdlab.envs.traffic.controllers import CONTROLLERS
>>> sorted(CONTROLLERS)
['fixed-time', 'longest-queue-first', 'max-pressure', 'random']
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def _best(j: Any, score: Any) -> int:
    """The green phase of junction ``j`` with the highest ``score(phase)``; ties go to the lowest index."""
    return int(np.argmax([score(p) for p in range(j.num_greens)]))


class FixedTimeController:
    """SUMO's fixed-time program: each junction cycles through the net program's greens.

    The cycle is the net's own (``Junction.cycle``, from the ``<tlLogic>``
    that ``netgenerate``/``netconvert`` wrote, a Webster-style pretimed plan):
    every green phase in program order, held for its programmed green plus
    the transition phases that follow it, rounded to whole decision steps
    (at least one). The env's yellow replaces the program's, so the cycle
    length is kept: the shipped grids' 33 + 3 s through and 6 + 3 s left-turn
    slots become 7 and 2 steps of 5 s (90 s cycle). All junctions start the
    cycle together (netgenerate writes offset 0).
    """

    name = "fixed-time"

    def __init__(self, env: Any | None = None) -> None:
        self._pos: dict[str, int] = {}
        self._held: dict[str, int] = {}
        self._last_time = math.inf

    def reset(self) -> None:
        self._pos, self._held, self._last_time = {}, {}, math.inf

    def act(self, env: Any) -> dict[str, int]:
        if env.sim_time < self._last_time:  # a new episode
            self.reset()
        self._last_time = env.sim_time
        actions = {}
        for a in env.agents:
            cycle = env.junctions[a].cycle
            steps = [max(1, round(d / env.delta_time)) for _, d in cycle]
            pos = self._pos.get(a, 0)
            held = self._held.get(a, 0)
            # Advance once the slot is used up and the env lets the junction switch.
            if held >= steps[pos] and env.green_time(a) >= env.min_green:
                pos, held = (pos + 1) % len(cycle), 0
            self._pos[a], self._held[a] = pos, held + 1
            actions[a] = cycle[pos][0]
        return actions


class MaxPressureController:
    """Max-pressure (Varaiya 2013, *Max pressure control of a network of signalized
    intersections*, Transportation Research Part C 36): show the green with the most pressure.

    The pressure of a green phase is the sum, over the links it gives green
    (``G`` or ``g``), of the vehicles on the link's incoming lane minus those
    on its outgoing lane (Varaiya's weight with the turning ratios folded into
    the per-link lanes). Varaiya proves that this rule stabilises every demand
    any controller can stabilise; it needs no training and no parameters.
    """

    name = "max-pressure"

    def __init__(self, env: Any | None = None) -> None:
        pass

    def reset(self) -> None:
        pass

    def act(self, env: Any) -> dict[str, int]:
        counts = env.lane_counts()
        actions = {}
        for a in env.agents:
            j = env.junctions[a]
            state_len = len(j.green_states[0])
            links = [(k, i, o) for k, i, o in j.links if k < state_len]
            diff = [counts[j.in_lanes[i]][0] - counts[j.out_lanes[o]][0] for _, i, o in links]

            def pressure(p: int, j: Any = j, links: list = links, diff: list = diff) -> float:
                state = j.green_states[p]
                return float(
                    sum(d for (k, _, _), d in zip(links, diff, strict=True) if state[k] in "Gg")
                )

            actions[a] = _best(j, pressure)
        return actions


class LongestQueueFirstController:
    """Longest-queue-first (the LQF scheduling of Wunderlich, Liu, Elhanany & Urbanik 2008,
    *A Novel Signal-Scheduling Algorithm With Quality-of-Service Provisioning for an Isolated
    Intersection*, IEEE Trans. ITS 9(3)): show the green serving the most halting vehicles.

    The queue of a green phase is the number of halting vehicles (speed < 0.1
    m/s) on the incoming lanes that have at least one green link in it.
    Unlike max-pressure it ignores the downstream lanes, so it can send
    vehicles into a full block.
    """

    name = "longest-queue-first"

    def __init__(self, env: Any | None = None) -> None:
        pass

    def reset(self) -> None:
        pass

    def act(self, env: Any) -> dict[str, int]:
        counts = env.lane_counts()
        actions = {}
        for a in env.agents:
            j = env.junctions[a]

            def queue(p: int, j: Any = j) -> float:
                return float(sum(counts[j.in_lanes[i]][1] for i in j.green_lanes(p)))

            actions[a] = _best(j, queue)
        return actions


class RandomController:
    """A uniformly random green phase per junction and step (the floor every controller must beat).

    Draws from its own ``numpy.random.Generator(seed)``.
    """

    name = "random"

    def __init__(self, env: Any | None = None, seed: int | None = 0) -> None:
        self.seed = seed
        self._rng = np.random.default_rng(seed)

    def reset(self) -> None:
        pass

    def act(self, env: Any) -> dict[str, int]:
        return {a: int(self._rng.integers(env.action_space(a).n)) for a in env.agents}


#: The controllers by name (kebab-case, as the harness names algorithms).
CONTROLLERS: dict[str, type] = {
    "fixed-time": FixedTimeController,
    "max-pressure": MaxPressureController,
    "longest-queue-first": LongestQueueFirstController,
    "random": RandomController,
}


def run_episode(env: Any, controller: Any, seed: int | None = None) -> dict[str, float]:
    """Run one episode of ``env`` under ``controller`` and return its team metrics."""
    env.reset(seed=seed)
    controller.reset()
    while env.agents:
        env.step(controller.act(env))
    return env.metrics()
