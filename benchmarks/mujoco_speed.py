"""Training speed on HalfCheetah-v5: tdlab against Stable-Baselines3 (SAC, TD3, PPO), one process.

This measures the engine, not the tuning: both libraries train with the same
hyperparameters, the RL-Zoo's HalfCheetah entries (``hyperparams/sac.yml``,
``td3.yml`` and ``ppo.yml``, key ``HalfCheetah-v4``, read from the installed
``rl-zoo3`` through :func:`tdlab.run.zoo.zoo_config`), with two changes made for
both alike:

* SAC and TD3: ``learning_starts`` 1,000 instead of 10,000, so the timed window
  (``--window`` env steps, 2,000 by default, right after the warm-up, which is not
  timed) is all training: one gradient step per env step.
* PPO: 16 envs instead of the zoo's 1 (stepped in one process by both: tdlab's
  ``sync`` vector env, SB3's ``DummyVecEnv``), timed over ``--rollouts`` whole
  rollouts of 512 x 16 steps from the start (each followed by its 20 epochs of
  128 minibatches of 64).

Every contender runs with one torch thread (``torch.set_num_threads(1)``; tdlab's
``torch_threads = 1``), on the CPU, seeds alternating (tdlab s0, SB3 s0, tdlab s1,
...) so a change in the shared machine's load hits both alike; the 1-minute load
average is recorded with every row (``os.getloadavg``). Reported: env steps per
second of wall time in the window, the ratio tdlab / SB3, and where the time goes
(env steps, action inference, replay writes, updates; for tdlab's off-policy
updates, their phases from :class:`tdlab.deep.offpolicy.PhaseClock`).

The FLOP arithmetic (:func:`sac_flops`, :func:`td3_flops`) counts the matrix
products of one update (forward and backward, multiply-adds x 2) as each library
computes them, so the achieved GFLOP/s of each is ``FLOPs x updates / update
seconds``; :func:`gemm_peak` measures one thread's rate on a 256 x 256 x 256 product,
the ceiling for both.

Run: ``python benchmarks/mujoco_speed.py [sac td3 ppo] [--seeds 2] [--quick]
[--json FILE]`` (needs ``pip install 'tdlab[mujoco]' stable-baselines3 rl-zoo3``).
Defaults take about 8 minutes on a 2-core machine; ``--quick`` about one.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from _sb3 import SB3_DEFAULTS, Timers, sb3_offpolicy_model  # noqa: E402  (benchmarks/_sb3.py)

import tdlab  # noqa: E402
from tdlab.run.zoo import zoo_config  # noqa: E402

ENV = "HalfCheetah-v5"
ZOO_ENTRY = "HalfCheetah-v4"  # the zoo's MuJoCo entries are for the v4 envs
LEARNING_STARTS = 1000
PPO_ENVS = 16
OBS_DIM, ACT_DIM = 17, 6  # HalfCheetah-v5


def settings(algo: str) -> dict[str, Any]:
    """tdlab's hyperparameters for ``algo``: the zoo entry over SB3's defaults, plus our two changes."""
    zoo = dict(zoo_config(algo, ZOO_ENTRY).hyperparameters)
    if algo == "sac":
        return {**SB3_DEFAULTS["sac"], **zoo, "learning_starts": LEARNING_STARTS}
    if algo == "td3":
        return {**SB3_DEFAULTS["td3"], **zoo, "learning_starts": LEARNING_STARTS}
    return {**zoo, "num_envs": PPO_ENVS, "vectorization": "sync"}


def load() -> float:
    return round(os.getloadavg()[0], 2)


# ---------------------------------------------------------------------- FLOPs
def _mlp_macs(dims: list[int]) -> list[int]:
    """Multiply-adds per sample of each layer of an MLP with layer sizes ``dims``."""
    return [a * b for a, b in zip(dims[:-1], dims[1:], strict=True)]


def _backward_macs(layers: list[int], weights: bool, input_grad: bool) -> int:
    """Multiply-adds per sample of an MLP's backward pass.

    Each layer's weight gradient costs as much as its forward product, and so does the
    gradient of its input; the first layer's input gradient is needed only when the
    input itself needs one (the action in an actor loss).
    """
    w = sum(layers) if weights else 0
    x = sum(layers[1:]) + (layers[0] if input_grad else 0)
    return w + x


def sac_flops(hidden: list[int], batch: int, obs: int = OBS_DIM, act: int = ACT_DIM) -> dict:
    """FLOPs (2 x multiply-adds) of one SAC update's matrix products, by part and library.

    Parts: the target (actor at s', both target critics), the critic step (both critics
    forward and backward), the actor's sample at s (forward) and the actor step (both
    critics forward at (s, pi(s)), their backward to the action, the actor's backward).
    SB3's actor step also computes the critics' weight gradients (its ``actor_loss
    .backward()`` reaches every parameter; they are zeroed before the next critic step);
    tdlab's stops at the actor, and with :meth:`~tdlab.deep.sac.TwinQ.min_value` pushes
    each row back through its smaller critic only.
    """
    pi = _mlp_macs([obs, *hidden, 2 * act])
    q = _mlp_macs([obs + act, *hidden, 1])
    F = 2 * batch
    target = F * (sum(pi) + 2 * sum(q))
    critic = F * 2 * (sum(q) + _backward_macs(q, weights=True, input_grad=False))
    policy = F * sum(pi)
    actor_bwd = F * _backward_macs(pi, weights=True, input_grad=False)
    actor_q_fwd = F * 2 * sum(q)
    # SB3: both critics' weight and input gradients (autograd's first-layer input gradient
    # has every column of [features, action]); tdlab: one critic per row, action columns only
    sb3_actor = actor_q_fwd + F * 2 * (sum(q) + sum(q)) + actor_bwd
    tdlab_actor = actor_q_fwd + F * (sum(q[1:]) + q[0] * act // (obs + act)) + actor_bwd
    common = target + critic + policy
    return {
        "target": target,
        "critic": critic,
        "policy": policy,
        "actor_sb3": sb3_actor,
        "actor_tdlab": tdlab_actor,
        "sb3": common + sb3_actor,
        "tdlab": common + tdlab_actor,
    }


def td3_flops(
    hidden: list[int], batch: int, policy_delay: int, obs: int = OBS_DIM, act: int = ACT_DIM
) -> dict:
    """FLOPs of one TD3 update's matrix products (the actor step averaged over ``policy_delay``).

    Both libraries evaluate ``Q_1`` alone in the actor loss; SB3's backward also computes
    ``Q_1``'s weight gradients, tdlab's stops at the actor.
    """
    mu = _mlp_macs([obs, *hidden, act])
    q = _mlp_macs([obs + act, *hidden, 1])
    F = 2 * batch
    target = F * (sum(mu) + 2 * sum(q))
    critic = F * 2 * (sum(q) + _backward_macs(q, weights=True, input_grad=False))
    # Q_1's input gradients (autograd's first layer: every column of [features, action])
    actor_common = F * (sum(mu) + sum(q) + sum(q) + _backward_macs(mu, True, False))
    sb3_actor = (actor_common + F * sum(q)) / policy_delay
    tdlab_actor = actor_common / policy_delay
    return {
        "target": target,
        "critic": critic,
        "actor_sb3": sb3_actor,
        "actor_tdlab": tdlab_actor,
        "sb3": target + critic + sb3_actor,
        "tdlab": target + critic + tdlab_actor,
    }


def gemm_peak(seconds: float = 1.0) -> float:
    """GFLOP/s of one thread on a 256 x 256 x 256 float32 matrix product (median of 5)."""
    import torch

    a, b = torch.randn(256, 256), torch.randn(256, 256)
    rates = []
    for _ in range(5):
        for _ in range(20):
            a @ b
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds / 5:
            a @ b
            n += 1
        rates.append(2 * 256**3 * n / (time.perf_counter() - t0) / 1e9)
    return float(np.median(rates))


# ---------------------------------------------------------------------- off-policy
def tdlab_offpolicy(algo: str, seed: int, window: int) -> dict:
    """tdlab: warm up untimed, then time ``window`` env steps with one update each."""
    hyper = settings(algo)
    agent = tdlab.make_agent(algo, ENV, seed=seed, **hyper)
    agent.learn(total_steps=LEARNING_STARTS)  # random actions; one update at the last step
    timers = Timers()
    agent.runner.step = timers.wrap("env", agent.runner.step)
    act = "_sample_squashed" if algo == "sac" else "_actor_actions"
    setattr(agent, act, timers.wrap("act", getattr(agent, act)))
    agent.buffer.add = timers.wrap("replay", agent.buffer.add)
    agent._train = timers.wrap("update", agent._train)
    agent.clock.enabled = True
    updates0, l0 = agent.updates, load()
    t0, c0 = time.perf_counter(), time.process_time()
    agent.learn(total_steps=LEARNING_STARTS + window)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    updates = agent.updates - updates0
    agent.close()
    return {
        "algo": algo,
        "who": "tdlab",
        "seed": seed,
        "steps": window,
        "updates": updates,
        "wall_s": wall,
        "cpu_s": cpu,
        "steps_per_s": window / wall,
        "load": [l0, load()],
        **{f"{k}_s": v for k, v in timers.spent.items()},
        "phases_ms": {k: 1e3 * v / updates for k, v in agent.clock.timing.items()},
    }


def sb3_offpolicy(algo: str, seed: int, window: int) -> dict:
    """SB3: the same warm-up and window; ``learn`` twice, the second one timed."""
    model = sb3_offpolicy_model(algo, ENV, settings(algo), seed)
    model.learn(total_timesteps=LEARNING_STARTS)  # SB3 trains once num_timesteps > learning_starts
    timers = Timers()
    venv = model.get_env()
    assert venv is not None
    venv.step = timers.wrap("env", venv.step)  # type: ignore[method-assign]
    model._sample_action = timers.wrap("act", model._sample_action)  # type: ignore[method-assign]
    model._store_transition = timers.wrap("replay", model._store_transition)  # type: ignore[method-assign]
    model.train = timers.wrap("update", model.train)  # type: ignore[method-assign]
    updates0, l0 = model._n_updates, load()
    t0, c0 = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=window, reset_num_timesteps=False)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {
        "algo": algo,
        "who": "sb3",
        "seed": seed,
        "steps": window,
        "updates": int(model._n_updates - updates0),
        "wall_s": wall,
        "cpu_s": cpu,
        "steps_per_s": window / wall,
        "load": [l0, load()],
        **{f"{k}_s": v for k, v in timers.spent.items()},
    }


# ---------------------------------------------------------------------- PPO
def tdlab_ppo(seed: int, rollouts: int) -> dict:
    hyper = settings("ppo")
    steps = rollouts * hyper["n_steps"] * PPO_ENVS
    agent = tdlab.make_agent("ppo", ENV, seed=seed, **hyper)
    agent.set_horizon(steps)
    agent.core.time_phases = True
    l0 = load()
    t0, c0 = time.perf_counter(), time.process_time()
    agent.learn(total_steps=steps)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    t = dict(agent.core.timing)
    agent.close()
    return {
        "algo": "ppo",
        "who": "tdlab",
        "seed": seed,
        "steps": agent.steps,
        "wall_s": wall,
        "cpu_s": cpu,
        "steps_per_s": agent.steps / wall,
        "load": [l0, load()],
        "env_s": t["env"],
        "act_s": t["policy"],
        "update_s": t["update"],
    }


def sb3_ppo(seed: int, rollouts: int) -> dict:
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    torch.set_num_threads(1)
    h = settings("ppo")
    steps = rollouts * h["n_steps"] * PPO_ENVS
    venv = VecNormalize(
        make_vec_env(ENV, n_envs=PPO_ENVS, seed=seed),
        norm_obs=h["norm_obs"],
        norm_reward=h["norm_reward"],
        gamma=h["gamma"],  # RL-Zoo passes the algorithm's gamma to VecNormalize
    )
    activation = {"relu": torch.nn.ReLU, "tanh": torch.nn.Tanh}[h["activation"]]
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=h["n_steps"],
        batch_size=h["batch_size"],
        n_epochs=h["n_epochs"],
        gamma=h["gamma"],
        gae_lambda=h["gae_lambda"],
        learning_rate=h["learning_rate"],
        ent_coef=h["ent_coef"],
        vf_coef=h["vf_coef"],
        clip_range=h["clip_range"],
        max_grad_norm=h["max_grad_norm"],
        policy_kwargs={
            "log_std_init": h["log_std_init"],
            "ortho_init": h["ortho_init"],
            "activation_fn": activation,
            "net_arch": h["net_arch"],
        },
        seed=seed,
        device="cpu",
        verbose=0,
    )
    timers = Timers()
    env = model.get_env()
    assert env is not None
    env.step = timers.wrap("env", env.step)  # type: ignore[method-assign]
    model.policy.forward = timers.wrap("act", model.policy.forward)  # type: ignore[method-assign]
    model.train = timers.wrap("update", model.train)  # type: ignore[method-assign]
    l0 = load()
    t0, c0 = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=steps)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {
        "algo": "ppo",
        "who": "sb3",
        "seed": seed,
        "steps": int(model.num_timesteps),
        "wall_s": wall,
        "cpu_s": cpu,
        "steps_per_s": model.num_timesteps / wall,
        "load": [l0, load()],
        **{f"{k}_s": v for k, v in timers.spent.items()},
    }


# ---------------------------------------------------------------------- report
def summarize(rows: list[dict], peak: float) -> dict:
    out: dict[str, Any] = {}
    for algo in dict.fromkeys(r["algo"] for r in rows):
        s: dict[str, Any] = {}
        for who in ("tdlab", "sb3"):
            rs = [r for r in rows if r["algo"] == algo and r["who"] == who]
            if not rs:
                continue
            wall = sum(r["wall_s"] for r in rs)
            d: dict[str, Any] = {
                "steps_per_s": sum(r["steps"] for r in rs) / wall,
                "per_seed": [round(r["steps_per_s"], 1) for r in rs],
                "steps_per_cpu_s": sum(r["steps"] for r in rs) / sum(r["cpu_s"] for r in rs),
                "cpu_share": sum(r["cpu_s"] for r in rs) / wall,
                "load": [min(min(r["load"]) for r in rs), max(max(r["load"]) for r in rs)],
            }
            for part in ("env", "act", "replay", "update"):
                if f"{part}_s" in rs[0]:
                    d[f"{part}_share"] = sum(r[f"{part}_s"] for r in rs) / wall
            d["other_share"] = 1 - sum(
                v for k, v in d.items() if k.endswith("_share") and k != "cpu_share"
            )
            if algo in ("sac", "td3"):
                updates = sum(r["updates"] for r in rs)
                upd_s = sum(r["update_s"] for r in rs)
                h = settings(algo)
                f = (
                    sac_flops(h["net_arch"], h["batch_size"])
                    if algo == "sac"
                    else td3_flops(h["net_arch"], h["batch_size"], h["policy_delay"])
                )
                d["update_ms"] = 1e3 * upd_s / updates
                d["mflop_per_update"] = f[who] / 1e6
                d["gflops_in_updates"] = f[who] * updates / upd_s / 1e9
                d["bound_update_ms_at_peak"] = 1e3 * f[who] / (peak * 1e9)
                if who == "tdlab":
                    phases: dict[str, float] = {}
                    for r in rs:
                        for k, v in r["phases_ms"].items():
                            phases[k] = phases.get(k, 0.0) + v / len(rs)
                    d["phases_ms"] = phases
            s[who] = d
        if "tdlab" in s and "sb3" in s:
            s["ratio"] = s["tdlab"]["steps_per_s"] / s["sb3"]["steps_per_s"]
            s["cpu_ratio"] = s["tdlab"]["steps_per_cpu_s"] / s["sb3"]["steps_per_cpu_s"]
        out[algo] = s
    return out


def print_report(summary: dict, peak: float) -> None:
    print(
        f"HalfCheetah-v5, one torch thread each; one-thread GEMM peak (256^3): {peak:.0f} GFLOP/s"
    )
    print(
        f"{'algo':<5} {'tdlab steps/s':>14} {'sb3 steps/s':>12} {'ratio':>6}   "
        "tdlab time: update env act replay other | sb3 time: update env act replay other"
    )

    def shares(d: dict) -> str:
        return " ".join(
            f"{d.get(k + '_share', 0):.0%}" for k in ("update", "env", "act", "replay", "other")
        )

    for algo, s in summary.items():
        t, b = s.get("tdlab"), s.get("sb3")
        print(
            f"{algo:<5} {t['steps_per_s'] if t else float('nan'):>14,.1f} "
            f"{b['steps_per_s'] if b else float('nan'):>12,.1f} {s.get('ratio', float('nan')):>6.2f}   "
            f"{shares(t) if t else '-'} | {shares(b) if b else '-'}"
        )
    print("(steps/s of wall time in the timed window; the ratio is tdlab / sb3)")
    for algo, s in summary.items():
        loads = [d["load"] for who in ("tdlab", "sb3") if (d := s.get(who))]
        lo, hi = min(x[0] for x in loads), max(x[1] for x in loads)
        line = f"{algo}: 1-minute load average {lo:g}-{hi:g}"
        if "cpu_ratio" in s:
            line += (
                f"; per CPU second tdlab {s['tdlab']['steps_per_cpu_s']:,.1f}, sb3 "
                f"{s['sb3']['steps_per_cpu_s']:,.1f} steps, ratio {s['cpu_ratio']:.2f}"
            )
        print(line)
    for algo, s in summary.items():
        if algo not in ("sac", "td3"):
            continue
        for who in ("tdlab", "sb3"):
            d = s.get(who)
            if d is None:
                continue
            print(
                f"{algo} {who}: update {d['update_ms']:.2f} ms, {d['mflop_per_update']:.0f} MFLOP "
                f"of matrix products -> {d['gflops_in_updates']:.1f} GFLOP/s; at the GEMM peak "
                f"it would take {d['bound_update_ms_at_peak']:.2f} ms"
            )
            if "phases_ms" in d:
                print(
                    "  tdlab update phases (ms): "
                    + ", ".join(f"{k} {v:.2f}" for k, v in d["phases_ms"].items())
                )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("algos", nargs="*", help="any of sac, td3, ppo (default: all three)")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--window", type=int, default=2000, help="timed env steps (sac, td3)")
    ap.add_argument("--rollouts", type=int, default=2, help="timed rollouts (ppo)")
    ap.add_argument("--quick", action="store_true", help="1 seed, 300 steps, 1 rollout")
    ap.add_argument("--no-sb3", action="store_true", help="tdlab rows only")
    ap.add_argument("--json", default=None, help="write rows and summary to this file")
    ap.add_argument(
        "--from-json", default=None, help="print the report of a saved run again (no training)"
    )
    args = ap.parse_args()
    if args.from_json:
        saved = json.loads(Path(args.from_json).read_text())
        peak = saved["meta"]["gemm_peak_gflops"]
        print_report(summarize(saved["rows"], peak), peak)
        return
    args.algos = args.algos or ["sac", "td3", "ppo"]
    if bad := sorted(set(args.algos) - {"sac", "td3", "ppo"}):
        ap.error(f"unknown algorithm {bad[0]!r}; choose from sac, td3, ppo")
    if args.quick:
        args.seeds, args.window, args.rollouts = 1, 300, 1
    import torch

    torch.set_num_threads(1)
    have_sb3 = not args.no_sb3
    if have_sb3:
        try:
            import stable_baselines3  # noqa: F401
        except ModuleNotFoundError:
            have_sb3 = False
            print("stable-baselines3 is not installed: measuring tdlab only", file=sys.stderr)
    peak = gemm_peak()
    rows: list[dict] = []
    for algo in args.algos:
        for seed in range(args.seeds):  # alternating, so load changes hit both alike
            contenders = [("tdlab", seed)] + ([("sb3", seed)] if have_sb3 else [])
            for who, s in contenders:
                if algo == "ppo":
                    row = (tdlab_ppo if who == "tdlab" else sb3_ppo)(s, args.rollouts)
                else:
                    fn = tdlab_offpolicy if who == "tdlab" else sb3_offpolicy
                    row = fn(algo, s, args.window)
                rows.append(row)
                print(
                    f"{algo} {who} seed {s}: {row['steps_per_s']:.1f} steps/s "
                    f"({row['steps']} steps in {row['wall_s']:.1f} s, load {row['load']})",
                    file=sys.stderr,
                )
    summary = summarize(rows, peak)
    print_report(summary, peak)
    if args.json:
        meta = {
            "env": ENV,
            "torch_threads": 1,
            "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
            "torch": torch.__version__,
            "gemm_peak_gflops": peak,
            "settings": {a: settings(a) for a in args.algos},
            "window": args.window,
            "rollouts": args.rollouts,
            "seeds": args.seeds,
        }
        Path(args.json).write_text(
            json.dumps({"meta": meta, "summary": summary, "rows": rows}, indent=2) + "\n"
        )


if __name__ == "__main__":
    main()
