"""Learned traffic signals on the shipped 2x2 SUMO grid against the fixed-time program and max-pressure.

The issue's result, as a test: IPPO trained for 20 simulated hours (about a
minute here) cuts the mean delay per trip of the fixed-time program by at
least 40% and is at least as good as max-pressure, on three held-out demand
seeds of one simulated hour each. Measured with these seeds: fixed-time 45.3 s,
max-pressure 26.2 s, IPPO 22.6 s (-50%); ``benchmarks/traffic_signals.py`` prints
the whole table (IDQN -51%, longest-queue-first -55%).
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("torch")
pytest.importorskip("libsumo")

import tdlab  # noqa: E402
from tdlab.envs.multiagent import make_parallel, play_episodes  # noqa: E402
from tdlab.envs.traffic.controllers import FixedTimeController, MaxPressureController  # noqa: E402

SEEDS = (1001, 1002, 1003)


def _env():
    return make_parallel("tdlab/TrafficSignals-v0", num_seconds=3600)


def _delay(act) -> float:
    """The mean delay per trip over the held-out seeds, each a fresh episode."""
    return float(np.mean([m["mean_delay"] for m in play_episodes(act, _env, SEEDS)["metrics"]]))


@pytest.mark.slow
def test_ippo_cuts_the_fixed_time_delay_by_40_percent_and_matches_max_pressure():
    def controller(cls):
        state = {}

        def act(env, obs, infos):  # one controller; it notices new episodes itself
            if "c" not in state:
                state["c"] = cls(env)
                state["c"].reset()
            return state["c"].act(env)

        return act

    fixed = _delay(controller(FixedTimeController))
    pressure = _delay(controller(MaxPressureController))
    agent = tdlab.make_agent(
        "ippo",
        _env,
        seed=0,
        n_steps=256,
        batch_size=256,
        n_epochs=4,
    )
    agent.learn(total_steps=20 * 720 * agent.n_agents)  # 20 simulated hours of 5 s decisions
    learned = _delay(lambda env, o, i: agent.act_all(o, i))
    assert learned <= 0.6 * fixed, (learned, fixed)
    assert learned <= pressure, (learned, pressure)
