"""The on-policy core PPO and A2C share, and the harness protocol of PPO, A2C and REINFORCE.

* :class:`OnPolicyCore` is the rollout loop PPO and A2C share: collect
  ``n_steps`` vector steps with one batched actor pass per step (all envs at
  once), then evaluate the whole rollout's values and log-probabilities in one
  pass, bootstrap, compute GAE and hand the flat batch to the algorithm's update.
* :class:`OnPolicyAgent` wraps it in the harness protocol (``learn``, ``act``,
  ``state_dict``); :func:`build_agent` is what the registry calls.
* The config checks every on-policy config shares (:func:`check_shared`,
  :func:`check_network`), the learning-rate schedule (:func:`annealed`) and the
  losses as functions of tensors (:func:`policy_gradient_loss`,
  :func:`clipped_surrogate`, :func:`value_loss`).

The pieces live in files named for them: :mod:`tdlab.deep.rollout` (the vector-env
runners and the preallocated rollout storage), :mod:`tdlab.deep.returns` (GAE),
:mod:`tdlab.deep.distributions` (the Categorical, MultiDiscrete and Gaussian
action heads), :mod:`tdlab.deep.normalize` (VecNormalize-style normalizers),
:mod:`tdlab.deep.actor_critic` (the network) and :mod:`tdlab.deep.ray_rollouts`
(``rollout_workers = K``: rollouts collected by Ray actors).

Time limits (Gymnasium's contract): ``terminated`` ends the MDP, so nothing is
bootstrapped; ``truncated`` is a time limit outside it, so the return continues
with ``gamma * V(final observation)``. With same-step autoreset the final
observation comes from ``VecRunner.step``'s ``real_next_obs``; it is kept and
valued with the rest of the rollout. With next-step autoreset the final
observation *is* the next observation, so its value is the next step's value,
and the step that resets the env (whose action the env ignores) is left out of
training.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from tdlab.deep import common
from tdlab.deep.common import NonFiniteError, check_positive
from tdlab.errors import ConfigError, MissingDependencyError

try:
    import torch
    from torch import nn
except ModuleNotFoundError as e:  # the deep extra is optional; say how to get it
    raise MissingDependencyError(
        "tdlab's on-policy agents need PyTorch; install the deep extra: pip install 'tdlab[deep]'."
    ) from e

# After the torch check, so that a missing torch gets the sentence above.
from tdlab.deep.actor_critic import (  # noqa: E402
    ActorCritic,
    ExportedPolicy,
    act_one,
    arch_of,
    check_net_arch,
    fix_mask,
    packer_tensor,
)
from tdlab.deep.distributions import action_spec  # noqa: E402
from tdlab.deep.nets import activation  # noqa: E402
from tdlab.deep.normalize import ObsNormalizer, RewardNormalizer  # noqa: E402
from tdlab.deep.ray_rollouts import RemoteRollouts  # noqa: E402
from tdlab.deep.returns import gae  # noqa: E402
from tdlab.deep.rollout import (  # noqa: E402
    VECTORIZATIONS,
    Batch,
    NextStepRunner,
    RolloutStorage,
    env_has_masks,
    make_runner,
)


# ---------------------------------------------------------------------- config checks
def check_bool(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ConfigError(f"{name} must be true or false, got {value!r}.")
    return bool(value)


def check_network(c: Any) -> None:
    """The checks of the network and runtime fields every on-policy config has."""
    c.net_arch = check_net_arch(c.net_arch)
    activation(c.activation)
    check_bool("ortho_init", c.ortho_init)
    if isinstance(c.log_std_init, bool) or not isinstance(
        c.log_std_init, (int, float, np.integer, np.floating)
    ):
        raise ConfigError(f"log_std_init must be a number, got {c.log_std_init!r}.")
    if not -20.0 <= float(c.log_std_init) <= 2.0:
        raise ConfigError(f"log_std_init must lie in [-20, 2], got {c.log_std_init!r}.")
    check_positive("num_envs", c.num_envs, integer=True)
    common.check_choice("vectorization", c.vectorization, VECTORIZATIONS)
    check_positive("torch_threads", c.torch_threads, integer=True, allow_zero=True)


def check_shared(c: Any) -> None:
    """The checks of the fields PPO and A2C share (each names the field and the valid range)."""
    check_positive("learning_rate", c.learning_rate)
    check_positive("n_steps", c.n_steps, integer=True)
    common.check_fraction("gamma", c.gamma)
    common.check_fraction("gae_lambda", c.gae_lambda)
    check_positive("ent_coef", c.ent_coef, allow_zero=True)
    check_positive("vf_coef", c.vf_coef, allow_zero=True)
    common.check_clip("max_grad_norm", c.max_grad_norm)
    check_bool("normalize_advantage", c.normalize_advantage)
    common.check_choice("lr_schedule", c.lr_schedule, ("constant", "linear"))
    check_bool("norm_obs", c.norm_obs)
    check_bool("norm_reward", c.norm_reward)
    check_positive("clip_obs", c.clip_obs)
    check_positive("clip_reward", c.clip_reward)
    check_network(c)
    check_rollout_workers(c)


def check_rollout_workers(c: Any) -> None:
    """``rollout_workers`` (0: local rollouts; K: K Ray actors) and ``ray_address``."""
    check_positive("rollout_workers", c.rollout_workers, integer=True, allow_zero=True)
    if c.ray_address is not None and not isinstance(c.ray_address, str):
        raise ConfigError(
            f"ray_address must be a string (HOST:PORT or auto), got {c.ray_address!r}."
        )
    if c.rollout_workers and (c.norm_obs or c.norm_reward):
        raise ConfigError(
            "rollout_workers > 0 does not support norm_obs or norm_reward yet (the running "
            "statistics live in the learner); set them to false or use rollout_workers = 0."
        )


# ---------------------------------------------------------------------- schedules
def annealed(value: float, schedule: str, progress: float) -> float:
    """``value`` under a schedule at ``progress`` (fraction of the run done, 0 to 1).

    ``"constant"`` keeps it; ``"linear"`` decays it to 0 at the end of the run (as
    RL-Zoo's ``lin_0.001``: ``value * (1 - progress)``).

    >>> annealed(1e-3, "linear", 0.25), annealed(0.2, "constant", 0.9)
    (0.00075, 0.2)
    """
    if schedule == "constant":
        return float(value)
    return common.linear_schedule(float(value), 0.0, 1.0, progress)


# ---------------------------------------------------------------------- the rollout loop
class OnPolicyCore:
    """The rollout loop of PPO and A2C: envs, policy, normalizers, storage, counters.

    The algorithm hands :meth:`stepper` its update, ``update(batch) -> stats``,
    which runs every ``n_steps`` vector steps on the flat :class:`Batch`; the
    step function it returns drives :func:`~tdlab.deep.common.drive`, the learn
    loop all deep agents share.

    Args:
        env: the env (or a VectorEnv) to learn on.
        config: the algorithm's config (the shared fields: ``n_steps``, ``num_envs``,
            ``vectorization``, ``gamma``, ``gae_lambda``, normalizers, network, device).
        seed: seeds the network init, action sampling, minibatches and env resets.
        name: the algorithm's name (for messages and checkpoints).
    """

    def __init__(self, env: Any, config: Any, seed: int, name: str) -> None:
        c = config
        common.set_torch_threads(c.torch_threads or None)
        self.name = name
        self.env = env
        self.config = c
        self.seed = int(seed)
        self.device = common.resolve_device(c.device)
        self.spec = action_spec(env, name, c.log_std_init)
        #: Remote rollouts (tdlab.deep.ray_rollouts): K Ray actors collect whole rollouts;
        #: the runner is then a RemoteRollouts, with the counters and log of a VecRunner.
        self.remote = int(getattr(c, "rollout_workers", 0) or 0) > 0
        if self.remote:
            # The actors each run a local core of this class (RemoteRollouts does not
            # import this module: no circle).
            self.runner: Any = RemoteRollouts(env, c, self.seed, name, type(self))
            self.next_step = self.runner.next_step
        else:
            self.runner = make_runner(env, c.num_envs, self.seed, c.vectorization)
            self.next_step = isinstance(self.runner, NextStepRunner)
        self.n = self.runner.n
        packer = self.runner.packer
        self.obs_norm: ObsNormalizer | None = None
        if c.norm_obs:
            if packer.structured or packer.dtype != np.float32:
                raise ConfigError(
                    f"norm_obs normalizes vector (float Box) observations; {common.env_id(env)} "
                    f"has {packer.space}; set norm_obs = false."
                )
            self.obs_norm = ObsNormalizer(packer.shape, c.clip_obs)
        self.rew_norm = RewardNormalizer(self.n, c.gamma, c.clip_reward) if c.norm_reward else None
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(int(np.random.SeedSequence([self.seed, 0xAC]).generate_state(1)[0]))
            self.policy = ActorCritic(
                packer,
                self.spec,
                arch_of(c.net_arch),
                c.activation,
                c.ortho_init,
                # A centralized critic's own columns (tdlab.marl's MAPPO sets them).
                slices=getattr(c, "input_slices", None),
            )
        self.policy.to(self.device)
        self.gen = torch.Generator(device=self.device)
        self.gen.manual_seed(int(np.random.SeedSequence([self.seed, 0xAD]).generate_state(1)[0]))
        self.rng = np.random.default_rng(np.random.SeedSequence([self.seed, 0xAE]))
        masks = self.spec.mask_width > 0 and env_has_masks(self.runner)
        self.mask_dim: int | None = self.spec.mask_width if masks else None
        self.storage = RolloutStorage(
            c.n_steps, self.n, packer.shape, packer.dtype, self.spec, masks
        )
        self.pos = 0
        self.horizon: int | None = None
        self.rollouts = 0
        self.train_seconds = 0.0
        self.stats: dict[str, float] = {}
        #: Whether the update needs the acting policy's log-probabilities (PPO's ratio;
        #: A2C's loss needs only the values).
        self.needs_logp = True
        #: Seconds spent in each phase (for benchmarks): env, inference, update.
        self.timing = {"env": 0.0, "policy": 0.0, "update": 0.0}
        self.time_phases = False

    # -- schedules -------------------------------------------------------------------
    def progress(self) -> float:
        """The fraction of the run done (steps / horizon), for annealed schedules."""
        if self.horizon is None:
            return 0.0
        return min(1.0, self.runner.steps / max(1, self.horizon))

    def need_horizon(self, what: str) -> None:
        if self.horizon is None:
            raise ConfigError(
                f"{self.name}'s linear {what} spans the run's length; train with --steps N "
                f"(or use the constant schedule)."
            )

    # -- acting ------------------------------------------------------------------------
    def act(self, obs: Any, deterministic: bool = True, action_mask: Any = None) -> Any:
        return act_one(
            self.policy,
            self.spec,
            self.runner.packer,
            self.obs_norm,
            self.device,
            self.gen,
            obs,
            deterministic,
            action_mask if self.mask_dim is not None else None,
        )

    def policy_module(self) -> nn.Module:
        return ExportedPolicy(
            self.policy, None if self.obs_norm is None else self.obs_norm.module().to(self.device)
        )

    # -- the loop ----------------------------------------------------------------------
    def stepper(self, update: Callable[[Batch], dict[str, Any]]) -> Callable[[float], np.ndarray]:
        """``step(wall0) -> rows`` for :func:`~tdlab.deep.common.drive`: one vector step, and
        the update when it completes the rollout."""
        timed = self.time_phases
        T = self.storage.T
        if self.remote:
            return self._remote_stepper(update)

        def step(wall0: float) -> np.ndarray:
            t = self.pos
            if timed:
                t0 = time.perf_counter()
                a = self._policy_step(t)
                t1 = time.perf_counter()
                rows = self._env_step(t, a, wall0)
                self.timing["policy"] += t1 - t0
                self.timing["env"] += time.perf_counter() - t1
            else:
                rows = self._env_step(t, self._policy_step(t), wall0)
            self.pos = t + 1
            if self.pos == T:
                t0 = time.perf_counter()
                self._finish_rollout(update)
                self.timing["update"] += time.perf_counter() - t0
            return rows

        return step

    def _remote_stepper(
        self, update: Callable[[Batch], dict[str, Any]]
    ) -> Callable[[float], np.ndarray]:
        """With ``rollout_workers > 0`` one "step" is a whole rollout: the actors collect it
        with the current weights, then the learner computes GAE and updates as locally. So
        ``learn`` stops at rollout boundaries (it may pass ``total_steps`` by up to one
        rollout), and the callback sees a rollout's finished episodes at once."""

        def step(wall0: float) -> np.ndarray:
            t0 = time.perf_counter()
            rows, next_value = self.runner.collect(
                self.policy, self.storage, wall0, self.needs_logp
            )
            t1 = time.perf_counter()
            self.timing["env"] += t1 - t0
            self._finish_rollout(update, next_value)
            self.timing["update"] += time.perf_counter() - t1
            return rows  # type: ignore[no-any-return]

        return step

    def on_reset(self) -> None:
        """The envs were reset (first call, or after a load): a new rollout begins."""
        self.pos = 0
        if self.rew_norm is not None:
            self.rew_norm.reset()

    def _policy_step(self, t: int) -> np.ndarray:
        """Act on the current observations: one actor pass for all envs; write obs and actions."""
        st, runner = self.storage, self.runner
        obs = runner.obs
        if self.obs_norm is not None:
            obs = self.obs_norm(obs, update=True)
        st.obs_np[t] = obs
        x = st.obs[t] if self.device.type == "cpu" else st.obs[t].to(self.device)
        mask = None
        if st.masks_np is not None:
            m = runner.mask
            st.masks_np[t] = True if m is None else fix_mask(m)
            mask = st.masks[t] if self.device.type == "cpu" else st.masks[t].to(self.device)  # type: ignore[index]
        with torch.inference_mode():
            action = self.spec.head.draw(self.policy.actor(x), self.gen, mask)
        a = action.numpy() if self.device.type == "cpu" else action.cpu().numpy()
        st.actions_np[t] = a
        return a

    def _env_step(self, t: int, a: np.ndarray, wall0: float) -> np.ndarray:
        """Step the envs with actions ``a`` and write the transition at row ``t``."""
        st, runner = self.storage, self.runner
        out = runner.step(self.spec.to_env(a), wall0)
        _, reward, term, trunc, extra, _, rows = out
        valid = extra if self.next_step else None
        if self.rew_norm is not None:
            reward = self.rew_norm(reward, term | trunc, valid)
        st.rewards_np[t] = reward
        st.terminated_np[t] = term
        st.truncated_np[t] = trunc
        if self.next_step:
            st.valid_np[t] = valid
        elif trunc.any():  # keep the final observation (real_next_obs) to bootstrap from
            idx = np.flatnonzero(trunc)
            final = extra[idx]
            st.final_obs_np[t, idx] = final if self.obs_norm is None else self.obs_norm(final)
        return rows

    def _finish_rollout(
        self, update: Callable[[Batch], dict[str, Any]], next_value: np.ndarray | None = None
    ) -> None:
        """Evaluate the rollout, bootstrap, compute GAE, flatten the valid samples, update.

        A remote rollout arrives evaluated and bootstrapped (``values``, ``logp`` and
        ``truncated_value`` filled by the actors, :meth:`_bootstrap`) with its
        ``next_value``; only GAE and the update run here.
        """
        st, c = self.storage, self.config
        if next_value is None:
            next_value = self._bootstrap()
        adv, ret = gae(
            st.rewards_np,
            st.values_np,
            st.terminated_np,
            st.truncated_np,
            next_value,
            c.gamma,
            c.gae_lambda,
            st.truncated_value_np,
        )
        batch = self._flat(adv, ret)
        self.pos = 0
        self.rollouts += 1
        if batch.size == 0:
            return
        self.stats = update(batch)

    def _bootstrap(self) -> np.ndarray:
        """Fill ``values``, ``logp`` and ``truncated_value``; return ``V(next obs)`` ``(N,)``."""
        st = self.storage
        obs = self.runner.obs
        if self.obs_norm is not None:
            obs = self.obs_norm(obs)
        self._evaluate_rollout()
        with torch.inference_mode():
            next_value = self.policy.critic(packer_tensor(obs, self.device)).cpu().numpy()
            if self.next_step:  # the final observation is the next step's observation
                st.truncated_value_np[:-1] = st.values_np[1:]
                st.truncated_value_np[-1] = next_value
            elif st.truncated_np.any():
                where = torch.from_numpy(st.truncated_np)
                final = st.final_obs[where].to(self.device)
                st.truncated_value[where] = self.policy.critic(final).cpu()
        return next_value  # type: ignore[no-any-return]

    def _evaluate_rollout(self, chunk: int = 4096) -> None:
        """``values`` (and ``logp``) of the whole rollout, in passes of ``chunk`` samples."""
        st = self.storage
        M = st.T * st.N
        obs = st.obs.reshape(M, *st.obs.shape[2:])
        actions = st.actions.reshape(M, *st.actions.shape[2:])
        masks = None if st.masks is None else st.masks.reshape(M, -1)
        logp, values = st.logp.view(M), st.values.view(M)
        dev = self.device
        with torch.inference_mode():
            for lo in range(0, M, chunk):
                sl = slice(lo, min(M, lo + chunk))
                if not self.needs_logp:
                    values[sl] = self.policy.critic(obs[sl].to(dev)).cpu()
                    continue
                m = None if masks is None else masks[sl].to(dev)
                params, v = self.policy(obs[sl].to(dev))
                lp, _ = self.spec.head.log_prob_entropy(params, actions[sl].to(dev), m, False)
                logp[sl] = lp.cpu()
                values[sl] = v.cpu()

    def _flat(self, adv: np.ndarray, ret: np.ndarray) -> Batch:
        st, dev = self.storage, self.device
        M = st.T * st.N

        def flat(t: torch.Tensor) -> torch.Tensor:
            return t.reshape(M, *t.shape[2:])

        parts = [
            flat(st.obs),
            flat(st.actions),
            flat(st.logp),
            flat(st.values),
            torch.from_numpy(adv.astype(np.float32)).reshape(M),
            torch.from_numpy(ret.astype(np.float32)).reshape(M),
        ]
        masks = None if st.masks is None else flat(st.masks)
        if self.next_step and not st.valid_np.all():
            keep = torch.from_numpy(np.flatnonzero(st.valid_np.reshape(M)))
            parts = [p[keep] for p in parts]
            masks = None if masks is None else masks[keep]
        if dev.type != "cpu":
            parts = [p.to(dev) for p in parts]
            masks = None if masks is None else masks.to(dev)
        obs, actions, logp, values, adv_t, ret_t = parts
        return Batch(obs, actions, logp, values, adv_t, ret_t, masks)

    # -- state -------------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """The shared state: normalizers, RNGs, counters, runner (weights: by the algorithm)."""
        return {
            "obs_norm": None if self.obs_norm is None else self.obs_norm.rms.state_dict(),
            "rew_norm": None if self.rew_norm is None else self.rew_norm.rms.state_dict(),
            "rng": self.rng.bit_generator.state,
            "torch_rng": common.torch_rng_state(self.gen),
            "runner": self.runner.state_dict(),
            "counters": {
                "horizon": self.horizon,
                "rollouts": self.rollouts,
                "train_seconds": self.train_seconds,
                "stats": dict(self.stats),
            },
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        pairs = (
            ("obs_norm", "norm_obs", self.obs_norm),
            ("rew_norm", "norm_reward", self.rew_norm),
        )
        for key, field, norm in pairs:
            saved = d.get(key)
            if (saved is None) != (norm is None):
                raise ConfigError(
                    f"the checkpoint was trained with {field} = {str(saved is not None).lower()}, "
                    f"this agent has {field} = {str(norm is not None).lower()}; load it with the "
                    f"run's own config."
                )
            if norm is not None and saved is not None:
                norm.rms.load_state_dict(saved)
        self.rng.bit_generator.state = d["rng"]
        common.set_torch_rng_state(self.gen, d["torch_rng"])
        self.runner.load_state_dict(d["runner"])
        k = d["counters"]
        self.horizon = None if k["horizon"] is None else int(k["horizon"])
        self.rollouts = int(k["rollouts"])
        self.train_seconds = float(k["train_seconds"])
        self.stats = {str(a): float(b) for a, b in dict(k["stats"]).items()}
        self.pos = 0  # a partly filled rollout is not saved; it restarts with the envs

    def close(self) -> None:
        self.runner.close()


# ---------------------------------------------------------------------- the agent protocol
class OnPolicyAgent:
    """The harness protocol of the rollout agents (PPO, A2C), around an :class:`OnPolicyCore`.

    A subclass builds its optimizer in ``__init__`` and defines ``_update(batch) ->
    stats``; everything else (``learn``, ``act``, the counters, ``state_dict``,
    ``policy_module``) is here, the same for both.
    """

    kind = "episodic"
    runs = 1
    #: Config fields holding a schedule that needs the run's length when "linear".
    schedules: tuple[str, ...] = ("lr_schedule",)
    optimizer: Any

    def __init__(self, env: Any, config: Any, seed: int, name: str) -> None:
        self.core = core = OnPolicyCore(env, config, seed, name)
        self.name = name
        self.env = env
        self.config = config
        self.seed = int(seed)
        self.gamma = float(config.gamma)
        self.runner = core.runner
        self.policy = core.policy
        self.mask_dim = core.mask_dim
        self._params = list(self.policy.parameters())
        self.updates = 0

    # -- the harness's view ---------------------------------------------------------
    @property
    def steps(self) -> int:
        return int(self.runner.steps)

    @property
    def episodes(self) -> np.ndarray:
        return self.runner.episodes

    @property
    def log(self) -> Any:
        return self.runner.log

    @property
    def train_seconds(self) -> float:
        return self.core.train_seconds

    @train_seconds.setter
    def train_seconds(self, value: float) -> None:
        self.core.train_seconds = float(value)

    @property
    def horizon(self) -> int | None:
        return self.core.horizon

    def set_horizon(self, total_steps: int) -> None:
        """The run's planned length, which the linear schedules span."""
        self.core.horizon = int(total_steps)

    #: The statistics the progress bar shows (``train_stats`` has them all).
    progress_keys: tuple[str, ...] = ("loss", "entropy")

    @property
    def progress_stats(self) -> dict[str, float]:
        """A few numbers of the last update for the progress bar (see ``train_stats``)."""
        stats = self.core.stats
        return {k: stats[k] for k in self.progress_keys if k in stats}

    @property
    def train_stats(self) -> dict[str, float]:
        """Every statistic of the last update: losses, entropy, KL, clip fraction, lr, ..."""
        return dict(self.core.stats)

    # -- acting -------------------------------------------------------------------
    def act(self, obs: Any, deterministic: bool = True, action_mask: Any = None) -> Any:
        """The action for one observation, as the env takes it: the mode (argmax, or the
        Gaussian mean clipped to the Box) when ``deterministic``, else a sample."""
        return self.core.act(obs, deterministic, action_mask)

    # -- learning -----------------------------------------------------------------
    def learn(
        self,
        total_steps: int | None = None,
        episodes: int | None = None,
        callback: Callable[[Any, np.ndarray], bool | None] | None = None,
    ) -> Any:
        """Train to ``total_steps`` env steps or ``episodes`` finished episodes (totals).

        ``callback(agent, rows)`` follows every vector step that finished episodes
        (rows as in metrics.csv) and the end of the call (empty rows); returning
        False stops after that step. The next call continues where this one
        stopped, in the middle of a rollout if need be, so ``learn(total_steps=k)``
        in chunks learns exactly what one call would.
        """
        if total_steps is None and self.core.horizon is None:
            for field in self.schedules:
                if getattr(self.config, field) == "linear":
                    self.core.need_horizon(field)
        step = self.core.stepper(self._update)
        return common.drive(self, total_steps, episodes, callback, step, self.core.on_reset)

    def _update(self, batch: Batch) -> dict[str, Any]:
        raise NotImplementedError

    # -- state ----------------------------------------------------------------------
    def modules(self) -> dict[str, Any]:
        return {"policy": self.policy}

    def policy_module(self) -> nn.Module:
        """Raw packed observations to logits or Gaussian means: normalization + the actor.

        The greedy action is the argmax of the logits (per component for
        MultiDiscrete), or the mean clipped to the Box bounds.
        """
        return self.core.policy_module()

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume: weights, optimizer, normalizer statistics, RNGs,
        counters. A rollout being filled is not saved: after a load the envs reset and a
        new rollout begins (see :mod:`tdlab.deep.common` on episodes in flight)."""
        return {
            "algo": self.name,
            "config": dataclasses.asdict(self.config),
            "seed": self.seed,
            "weights": common.module_bytes(self.modules()),
            "optimizer": common.optimizer_state(self.optimizer),
            "core": self.core.state_dict(),
            "updates": self.updates,
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore :meth:`state_dict`."""
        common.check_algo(d, self.name)
        common.load_module_bytes(d["weights"], self.modules())
        common.load_optimizer_state(self.optimizer, d["optimizer"])
        self.core.load_state_dict(d["core"])
        self.updates = int(d["updates"])

    def close(self) -> None:
        self.core.close()


def build_agent(cls: type, name: str, env: Any, config: Any, runs: int, seed: int) -> Any:
    """The registry's ``build``: one run at a time."""
    if runs != 1:
        raise ConfigError(
            f"{name} learns one run at a time; use --runs 1 (run seeds side by side with "
            "tdlab sweep, or several --seed values)."
        )
    return cls(env, config, seed=seed, name=name)


# ---------------------------------------------------------------------- losses
def policy_gradient_loss(logp: torch.Tensor, advantages: torch.Tensor) -> torch.Tensor:
    """The vanilla policy-gradient loss ``-mean(A * log pi(a|s))`` (A2C, REINFORCE)."""
    return -(advantages * logp).mean()


def clipped_surrogate(
    logp: torch.Tensor, old_logp: torch.Tensor, advantages: torch.Tensor, clip: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """PPO's clipped surrogate loss and the probability ratio (Schulman et al. 2017, eq. 7).

    ``-mean(min(r A, clip(r, 1 - eps, 1 + eps) A))`` with ``r = exp(logp - old_logp)``.
    At ``r = 1`` its gradient is the vanilla policy gradient's (``grad r = grad log pi``).
    """
    ratio = torch.exp(logp - old_logp)
    surr = torch.minimum(advantages * ratio, advantages * ratio.clamp(1.0 - clip, 1.0 + clip))
    return -surr.mean(), ratio


def value_loss(
    values: torch.Tensor,
    returns: torch.Tensor,
    old_values: torch.Tensor | None = None,
    clip: float | None = None,
) -> torch.Tensor:
    """``mean((R - V)^2)``; with ``clip``, V is kept within ``clip`` of the old value (SB3's rule)."""
    if clip is not None and old_values is not None:
        values = old_values + (values - old_values).clamp(-clip, clip)
    return (returns - values).square().mean()


def finite_or_raise(
    values: dict[str, torch.Tensor], step: int, what: str = "loss"
) -> dict[str, float]:
    """Host floats of device scalars (one sync); NonFiniteError if a loss or gradient is not finite."""
    if not values:
        return {}
    keys = list(values)
    stacked = torch.stack([values[k].detach().float().reshape(()) for k in keys]).cpu().numpy()
    out = {k: float(v) for k, v in zip(keys, stacked, strict=True)}
    for k in ("loss", "grad_norm"):
        if k in out and not math.isfinite(out[k]):
            raise NonFiniteError("gradient" if k == "grad_norm" else what, step)
    return out


def explained_variance(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """``1 - Var[target - pred] / Var[target]`` (NaN when the target is constant)."""
    var = target.var(unbiased=False)
    return 1.0 - (target - pred).var(unbiased=False) / var


def warn_batch(batch_size: int, rollout: int, name: str) -> None:
    if batch_size > rollout:
        warnings.warn(
            f"{name}: batch_size = {batch_size} exceeds the rollout of {rollout} samples "
            f"(n_steps x num_envs); each epoch is one minibatch of the whole rollout.",
            stacklevel=3,
        )
