"""What the side-by-side benchmarks share: SB3's defaults and model set-up, its
evaluate-and-stop callback, timers, table cells.

The callback evaluates a Stable-Baselines3 model exactly as tdlab's harness
evaluates a tdlab run (``evaluate_gym`` with the episode seeds of
``eval_rng(seed, step)``), at every multiple of ``eval_freq`` env steps, stops
training at the first evaluation whose mean reaches ``target``, and keeps the
evaluation time out of the training clock.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from tdlab.run.evaluate import eval_rng, evaluate_gym

#: Stable-Baselines3's SAC and TD3 defaults under tdlab's names, written out so that a
#: benchmark hands both libraries every value explicitly (SB3 2.x ``SAC.__init__`` /
#: ``TD3.__init__``; ``net_arch`` is the policy's default for both actor and critics).
#: A benchmark's own settings (an RL-Zoo entry) go on top: ``{**SB3_DEFAULTS[algo], **zoo}``.
SB3_DEFAULTS: dict[str, dict[str, Any]] = {
    "sac": {
        "learning_rate": 3e-4,
        "buffer_size": 1_000_000,
        "learning_starts": 100,
        "batch_size": 256,
        "tau": 0.005,
        "gamma": 0.99,
        "train_freq": 1,
        "gradient_steps": 1,
        "ent_coef": "auto",
        "target_update_interval": 1,
        "net_arch": [256, 256],
    },
    "td3": {
        "learning_rate": 1e-3,
        "buffer_size": 1_000_000,
        "learning_starts": 100,
        "batch_size": 256,
        "tau": 0.005,
        "gamma": 0.99,
        "train_freq": 1,
        "gradient_steps": 1,
        "policy_delay": 2,
        "target_policy_noise": 0.2,
        "target_noise_clip": 0.5,
        "action_noise": 0.0,  # SB3: none (tdlab's default is 0.1)
        "net_arch": [400, 300],
    },
}


def sb3_offpolicy_model(algo: str, env: Any, hyper: dict[str, Any], seed: int) -> Any:
    """An SB3 SAC or TD3 model on ``env`` (an id or an env) from tdlab-named settings.

    ``net_arch`` becomes ``policy_kwargs``; TD3's ``action_noise`` (a standard deviation
    as a fraction of the half-range, tdlab's convention) becomes SB3's
    ``NormalActionNoise``, or with ``noise_type = "ornstein-uhlenbeck"`` its
    ``OrnsteinUhlenbeckActionNoise`` (``noise_theta``, ``noise_dt``); 0 is none. One
    torch thread and the CPU, as tdlab's side runs.
    """
    import gymnasium as gym
    import torch
    from stable_baselines3 import SAC, TD3
    from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

    torch.set_num_threads(1)
    hyper = dict(hyper)
    arch = hyper.pop("net_arch")
    env = gym.make(env) if isinstance(env, str) else env
    if algo == "td3":
        n = int(np.prod(env.action_space.shape))
        sigma = float(hyper.pop("action_noise", 0.0))
        kind = hyper.pop("noise_type", "normal")
        theta, dt = hyper.pop("noise_theta", 0.15), hyper.pop("noise_dt", 1e-2)
        zero, scale = np.zeros(n), sigma * np.ones(n)
        if sigma == 0:
            hyper["action_noise"] = None
        elif kind == "normal":
            hyper["action_noise"] = NormalActionNoise(zero, scale)
        else:
            hyper["action_noise"] = OrnsteinUhlenbeckActionNoise(zero, scale, theta=theta, dt=dt)
    cls = {"sac": SAC, "td3": TD3}[algo]
    return cls(
        "MlpPolicy",
        env,
        policy_kwargs={"net_arch": arch},
        seed=seed,
        device="cpu",
        verbose=0,
        **hyper,
    )


def eval_stop(
    env_id: str,
    seed: int,
    eval_freq: int,
    episodes: int,
    target: float,
    max_steps: int,
    cast: Callable[[Any], Any] = lambda a: a,
) -> Any:
    """A fresh SB3 callback; after ``learn`` its ``hit`` is ``(steps, train_s)`` or None.

    ``cast`` turns ``model.predict``'s action into what the env takes (``int`` for
    Discrete spaces). ``t0`` is reset by :meth:`start` right before ``learn``.
    """
    import gymnasium as gym
    from stable_baselines3.common.callbacks import BaseCallback

    class EvalStop(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.next, self.eval_s = eval_freq, 0.0
            self.hit: tuple[int, float] | None = None
            self.t0 = time.perf_counter()

        def start(self) -> None:
            self.t0 = time.perf_counter()

        def _on_step(self) -> bool:
            n = self.num_timesteps
            if n < self.next:  # with several envs, n moves by more than 1 per call
                return True
            self.next += eval_freq
            t = time.perf_counter()
            model = self.model

            def act(run: int, obs: np.ndarray, info: dict) -> Any:
                return cast(model.predict(obs, deterministic=True)[0])

            G, _, _ = evaluate_gym(
                lambda: gym.make(env_id), act, 1, episodes, eval_rng(seed, n), max_steps
            )
            self.eval_s += time.perf_counter() - t
            if G.mean() >= target:
                self.hit = (n, time.perf_counter() - self.t0 - self.eval_s)
                return False
            return True

    return EvalStop()


class Timers:
    """Seconds spent inside wrapped callables, by name (where a training loop's time goes)."""

    def __init__(self) -> None:
        self.spent: dict[str, float] = {}

    def wrap(self, name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        self.spent.setdefault(name, 0.0)

        def timed(*args: Any, **kwargs: Any) -> Any:
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.spent[name] += time.perf_counter() - t

        return timed

    def shares(self, train_s: float) -> dict[str, float]:
        return {f"{k}_share": v / train_s for k, v in self.spent.items()}


def span(xs: list, fmt: str) -> str:
    """``median (min-max)`` of the values, formatted; ``-`` when there are none."""
    if not xs:
        return "-"
    return f"{fmt.format(np.median(xs))} ({fmt.format(min(xs))}-{fmt.format(max(xs))})"


def run_to_target(
    model: Any,
    env_id: str,
    seed: int,
    *,
    eval_freq: int,
    episodes: int,
    target: float,
    budget: int,
    max_steps: int,
    who: str,
    cast: Callable[[Any], Any] = lambda a: a,
) -> dict[str, Any]:
    """Train an SB3 model to ``target`` (or ``budget`` steps) with :func:`eval_stop`'s
    evaluations, timing its updates, its action sampling and the env apart.

    Returns the row the side-by-side tables print: steps and training seconds to the
    target (None if missed), training seconds (evaluations excluded), steps per second,
    and each timed part's share of the training time. ``cast`` as :func:`eval_stop`'s.
    """
    timers = Timers()
    model.train = timers.wrap("update", model.train)
    model._sample_action = timers.wrap("act", model._sample_action)
    venv = model.get_env()
    assert venv is not None
    venv.step = timers.wrap("env", venv.step)
    cb = eval_stop(env_id, seed, eval_freq, episodes, target, max_steps, cast)
    cb.start()
    t0 = cb.t0
    model.learn(total_timesteps=budget, callback=cb)
    train_s = time.perf_counter() - t0 - cb.eval_s
    return {
        "who": who,
        "seed": seed,
        "steps_to_target": None if cb.hit is None else cb.hit[0],
        "time_to_target_s": None if cb.hit is None else cb.hit[1],
        "train_s": train_s,
        "steps": int(model.num_timesteps),
        "steps_per_s": model.num_timesteps / train_s,
        **timers.shares(train_s),
    }
