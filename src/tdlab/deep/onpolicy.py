"""What the on-policy agents share (PPO, A2C, REINFORCE): rollouts, GAE, policies, normalizers.

* :func:`make_runner` builds the vector env and its :class:`~tdlab.deep.common.VecRunner`;
  ``vectorization="vector"`` takes the env's own batched implementation
  (Gymnasium's ``vector_entry_point``, e.g. the numpy CartPole that steps all
  copies in one call), which autoresets on the *next* step, so it is driven by a
  :class:`NextStepRunner` instead.
* :class:`RolloutStorage` holds one rollout as preallocated torch tensors of
  shape ``(T, N, ...)`` (``T = n_steps`` vector steps, ``N`` envs), with numpy
  views of the same memory, so the env loop writes without copies or dicts.
* :func:`gae` is generalized advantage estimation (Schulman et al. 2016) as a pure
  function of ``(T, N)`` arrays with the time-limit bootstrap rule spelled out.
* :class:`ActorCritic` is the policy: an encoder and head per network (pi and vf,
  separate, as in Stable-Baselines3), with a Categorical, MultiDiscrete or
  diagonal Gaussian (state-independent log-std) action head and action masks.
* :class:`RunningMeanStd`, :class:`ObsNormalizer`, :class:`RewardNormalizer`:
  the running statistics of Stable-Baselines3's ``VecNormalize``, kept by the
  agent (saved in its state_dict, used when acting and in the exported module).
* :class:`OnPolicyCore` is the rollout loop PPO and A2C share: collect
  ``n_steps`` vector steps with one batched actor pass per step (all envs at
  once), then evaluate the whole rollout's values and log-probabilities in one
  pass, bootstrap, compute GAE and hand the flat batch to the algorithm's update;
  :class:`OnPolicyAgent` wraps it in the harness protocol.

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
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from tdlab.deep import common
from tdlab.deep.common import (
    EpisodeBooks,
    NonFiniteError,
    ObsPacker,
    VecRunner,
    check_positive,
)
from tdlab.errors import ConfigError, MissingDependencyError
from tdlab.tabular.core import EpisodeLog

try:
    import torch
    from torch import nn
except ModuleNotFoundError as e:  # the deep extra is optional; say how to get it
    raise MissingDependencyError(
        "tdlab's on-policy agents need PyTorch; install the deep extra: pip install 'tdlab[deep]'."
    ) from e

from tdlab.deep.nets import _ortho_init, activation, make_encoder  # noqa: E402

#: Logit given to illegal actions: finite, so ``0 * log p`` stays 0 in the entropy.
MASKED_LOGIT = -1e9
_LOG_2PI = math.log(2.0 * math.pi)
_NO_ROWS = np.zeros((0, 6))


# ---------------------------------------------------------------------- config checks
def check_net_arch(value: Any) -> list[int] | dict[str, list[int]]:
    """A valid ``net_arch``: hidden sizes for both networks, or a ``{pi, vf}`` table of them.

    >>> check_net_arch([64, 64]), check_net_arch({"pi": [32], "vf": [128, 128]})
    ([64, 64], {'pi': [32], 'vf': [128, 128]})
    """
    if isinstance(value, dict):
        if set(value) != {"pi", "vf"}:
            raise ConfigError(
                f"net_arch as a table needs exactly the keys pi and vf (like {{pi = [64, 64], "
                f"vf = [64, 64]}}), got {value!r}."
            )
        return {k: common.check_hidden(f"net_arch.{k}", value[k]) for k in ("pi", "vf")}
    return common.check_hidden("net_arch", value)


def arch_of(net_arch: list[int] | dict[str, list[int]]) -> dict[str, list[int]]:
    """``net_arch`` as ``{"pi": [...], "vf": [...]}`` (a list means the same for both)."""
    if isinstance(net_arch, dict):
        return {"pi": list(net_arch["pi"]), "vf": list(net_arch["vf"])}
    return {"pi": list(net_arch), "vf": list(net_arch)}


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


#: ``vectorization`` values: one process, a process per env, or the env's own batched code.
VECTORIZATIONS = ("sync", "async", "vector")


# ---------------------------------------------------------------------- envs and runners
def make_runner(env: Any, num_envs: int, seed: int, vectorization: str = "sync") -> Any:
    """The runner for ``num_envs`` copies of ``env``: a VecRunner, or a NextStepRunner.

    ``vectorization="vector"`` makes ``gymnasium.make_vec(env.spec, num_envs,
    vectorization_mode="vector_entry_point")``: the env's own batched implementation
    (numpy CartPole steps 64 copies in about the time a SyncVectorEnv takes for 3). A VectorEnv passed as ``env`` is used as it is, in either
    autoreset mode (same-step or next-step); ``num_envs`` is then ignored.
    """
    import gymnasium as gym
    from gymnasium.vector import AutoresetMode, VectorEnv

    venv: Any = env if isinstance(env, VectorEnv) else None
    if venv is None and vectorization == "vector":
        spec = getattr(env, "spec", None)
        if spec is None or spec.vector_entry_point is None:
            raise ConfigError(
                f"vectorization = 'vector' needs an env with its own batched implementation "
                f"(a Gymnasium vector_entry_point, like CartPole-v1's); {common.env_id(env)} has "
                f"none, so use vectorization = 'sync' or 'async'."
            )
        try:
            venv = gym.make_vec(spec, num_envs=num_envs, vectorization_mode="vector_entry_point")
        except (gym.error.Error, TypeError) as e:
            raise ConfigError(
                f"cannot make the batched {spec.id} ({e}); use vectorization = 'sync'."
            ) from e
    if venv is not None and venv.metadata.get("autoreset_mode") == AutoresetMode.NEXT_STEP:
        return NextStepRunner(venv, seed)
    return VecRunner(venv if venv is not None else env, num_envs, seed, vectorization)


class NextStepRunner(EpisodeBooks):
    """The :class:`~tdlab.deep.common.VecRunner` interface for a next-step-autoreset vector env.

    Under ``AutoresetMode.NEXT_STEP`` the step that ends an episode returns the
    *final* observation, and the env's next step ignores the action, resets, and
    returns the first observation with reward 0. That reset step is not a
    transition: :meth:`step` reports it in ``valid`` (False), counts neither its
    step nor its reward, and the learner leaves it out of training. ``steps``
    therefore counts real transitions only.

    Attributes are VecRunner's: ``venv``, ``n``, ``packer``, ``obs``, ``mask``,
    ``steps``, ``episodes``, ``log``; plus ``valid``, the envs whose next step is a
    real transition.
    """

    def __init__(self, venv: Any, seed: int) -> None:
        self.seed = int(seed)
        self.venv = venv
        self.n = int(venv.num_envs)
        self.packer = ObsPacker(venv.single_observation_space)
        self.steps = 0
        self.episodes = np.zeros(1, dtype=np.int64)
        self.log = EpisodeLog()
        self.ep_return = np.zeros(self.n)
        self.ep_length = np.zeros(self.n, dtype=np.int64)
        self.obs: np.ndarray | None = None
        self.mask: np.ndarray | None = None
        self.has_mask = False
        self.valid = np.ones(self.n, dtype=bool)
        self._all_valid = True
        self._check_obs = self.packer.dtype != np.uint8

    def reset(self) -> np.ndarray:
        """Reset every env with one seed derived from ``(seed, steps)`` (a batched env takes one)."""
        ss = np.random.SeedSequence([self.seed, 0xE5E7, self.steps])
        obs, info = self.venv.reset(seed=int(ss.generate_state(1, dtype=np.uint32)[0]))
        self.obs = self.packer.pack(obs)
        self.mask = self._mask(info)
        self.ep_return[:] = 0.0
        self.ep_length[:] = 0
        self.valid = np.ones(self.n, dtype=bool)
        self._all_valid = True
        self._guard(self.obs, "observation (from reset)")
        return self.obs

    def _mask(self, info: dict[str, Any]) -> np.ndarray | None:
        m = info.get("action_mask")
        if m is None:
            return None
        self.has_mask = True
        return np.asarray(m).astype(bool).reshape(self.n, -1)

    def _guard(self, obs: np.ndarray, what: str) -> None:
        if self._check_obs and not np.isfinite(obs).all():
            env = int(np.flatnonzero(~np.isfinite(obs.reshape(self.n, -1)).all(axis=1))[0])
            raise NonFiniteError(what, self.steps, f"env {env}")

    def step(
        self, actions: np.ndarray, train_wall0: float
    ) -> tuple[
        np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray | None, np.ndarray
    ]:
        """One vector step.

        Returns:
            ``(obs, reward, terminated, truncated, valid, mask, rows)``: the next
            observations (final ones where episodes just ended), the transition's
            reward and flags (all zero where not ``valid``), which envs made a real
            transition, the masks of ``obs`` and the rows of the finished episodes.
        """
        valid = self.valid
        all_valid = self._all_valid
        obs, reward, term, trunc, info = self.venv.step(actions)
        reward = np.asarray(reward, dtype=np.float64)
        term = np.asarray(term, dtype=bool)
        trunc = np.asarray(trunc, dtype=bool) & ~term
        if all_valid:
            self.steps += self.n
        else:  # the reset steps: no reward, no end, no step counted
            reward = np.where(valid, reward, 0.0)
            term &= valid
            trunc &= valid
            self.steps += int(valid.sum())
        if not np.isfinite(reward).all():
            env = int(np.flatnonzero(~np.isfinite(reward))[0])
            raise NonFiniteError("reward", self.steps, f"env {env}: {reward[env]!r}")
        packed = self.packer.pack(obs)
        self._guard(packed, "observation")
        self.mask = self._mask(info)
        self.ep_return += reward
        self.ep_length += valid
        done = term | trunc
        rows = _NO_ROWS
        if done.any():
            idx = np.flatnonzero(done)
            k = idx.size
            rows = np.column_stack(
                [
                    np.zeros(k),
                    self.episodes[0] + np.arange(k),
                    np.full(k, self.steps),
                    self.ep_return[idx],
                    self.ep_length[idx],
                    np.full(k, time.perf_counter() - train_wall0),
                ]
            )
            self.log.append(rows)
            self.episodes[0] += k
            self.ep_return[idx] = 0.0
            self.ep_length[idx] = 0
            self.valid = ~done
            self._all_valid = False
        elif not all_valid:
            self.valid = np.ones(self.n, dtype=bool)
            self._all_valid = True
        self.obs = packed
        return packed, reward, term, trunc, valid, self.mask, rows

    def close(self) -> None:
        self.venv.close()


def env_has_masks(runner: Any) -> bool:
    """Whether the runner's env reports ``info["action_mask"]`` (resets it if it has not yet)."""
    if runner.obs is None:
        runner.reset()
    return bool(runner.has_mask)


# ---------------------------------------------------------------------- GAE
def gae(
    rewards: Any,
    values: Any,
    terminated: Any,
    truncated: Any,
    next_value: Any,
    gamma: float,
    lam: float,
    truncated_value: Any = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Generalized advantage estimates and returns of a ``(T, N)`` rollout (Schulman et al. 2016).

    Args:
        rewards: ``r_t``, shape ``(T, N)`` (step ``t`` of env ``n``).
        values: ``V(s_t)``, shape ``(T, N)``.
        terminated: ``(T, N)`` bools: the MDP ended after step ``t`` (no bootstrap).
        truncated: ``(T, N)`` bools: a time limit cut the episode after step ``t``.
        next_value: ``V(s_T)``, shape ``(N,)``: the value of the observation after the
            last step (where step ``T - 1`` did not end the episode).
        gamma: discount factor.
        lam: the GAE lambda (1: Monte Carlo returns minus values; 0: one-step TD errors).
        truncated_value: ``(T, N)``: ``V(final observation)`` where ``truncated`` (the
            rest is ignored); needed when any step is truncated.

    Returns:
        ``(advantages, returns)``, both ``(T, N)`` float64, ``returns = advantages + values``.

    The bootstrap rule: the value after step ``t`` is 0 if ``terminated[t]``,
    ``truncated_value[t]`` if ``truncated[t]``, and otherwise ``values[t + 1]``
    (``next_value`` for the last step). With ``delta_t = r_t + gamma * next - V(s_t)``,
    ``A_t = delta_t + gamma * lam * A_{t+1}``, where the sum stops at every episode end
    (``terminated or truncated``).

    >>> r = np.ones((3, 1)); v = np.zeros((3, 1)); no = np.zeros((3, 1), bool)
    >>> adv, ret = gae(r, v, no, no, np.zeros(1), gamma=0.5, lam=1.0)
    >>> ret[:, 0].tolist()  # 1 + 0.5 + 0.25, 1 + 0.5, 1
    [1.75, 1.5, 1.0]
    """
    r = _np64(rewards)
    v = _np64(values)
    term = _np_bool(terminated)
    trunc = _np_bool(truncated) & ~term
    T = r.shape[0]
    if v.shape != r.shape or term.shape != r.shape or trunc.shape != r.shape:
        raise ValueError(
            f"gae needs rewards, values, terminated and truncated of one shape (T, N); got "
            f"{r.shape}, {v.shape}, {term.shape}, {trunc.shape}."
        )
    nxt = np.empty_like(v)
    nxt[:-1] = v[1:]
    nxt[T - 1] = _np64(next_value).reshape(r.shape[1:])
    nxt[term] = 0.0
    if trunc.any():
        if truncated_value is None:
            raise ValueError("gae: some steps are truncated but no truncated_value was given.")
        tv = _np64(truncated_value)
        nxt[trunc] = tv[trunc]
    deltas = r + gamma * nxt - v
    carry = (gamma * lam) * (~(term | trunc))
    adv = np.empty_like(v)
    last = np.zeros(r.shape[1:])
    for t in range(T - 1, -1, -1):
        last = deltas[t] + carry[t] * last
        adv[t] = last
    return adv, adv + v


def _np64(x: Any) -> np.ndarray:
    if isinstance(x, torch.Tensor):
        x = x.detach().cpu().numpy()
    return np.asarray(x, dtype=np.float64)


def _np_bool(x: Any) -> np.ndarray:
    if isinstance(x, torch.Tensor):
        x = x.detach().cpu().numpy()
    return np.asarray(x, dtype=bool)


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


# ---------------------------------------------------------------------- normalizers
class RunningMeanStd:
    """Running mean and variance of a stream of batches (Chan et al.'s parallel update).

    The statistics are float64 numpy arrays; :meth:`state_dict` carries them.

    >>> rms = RunningMeanStd((2,), epsilon=0.0)
    >>> rms.update(np.array([[1.0, 10.0], [3.0, 30.0]]))
    >>> rms.mean.round(3).tolist(), rms.var.round(2).tolist()
    ([2.0, 20.0], [1.0, 100.0])
    """

    def __init__(self, shape: tuple[int, ...] = (), epsilon: float = 1e-4) -> None:
        self.mean = np.zeros(shape, dtype=np.float64)
        self.var = np.ones(shape, dtype=np.float64)
        self.count = float(epsilon)  # a tiny prior count, as SB3's VecNormalize

    def update(self, x: np.ndarray) -> None:
        """Fold in a batch ``x`` of shape ``(B, *shape)``."""
        b = x.shape[0]
        if b == 0:
            return
        x = np.asarray(x, dtype=np.float64)
        bmean = x.mean(axis=0)
        bvar = x.var(axis=0)
        delta = bmean - self.mean
        tot = self.count + b
        self.mean = self.mean + delta * (b / tot)
        m2 = self.var * self.count + bvar * b + delta * delta * (self.count * b / tot)
        self.var = m2 / tot
        self.count = tot

    def state_dict(self) -> dict[str, Any]:
        return {"mean": self.mean.copy(), "var": self.var.copy(), "count": self.count}

    def load_state_dict(self, d: dict[str, Any]) -> None:
        mean = np.asarray(d["mean"], dtype=np.float64)
        if mean.shape != self.mean.shape:
            raise ConfigError(
                f"the checkpoint's normalizer statistics have shape {mean.shape}, this agent's "
                f"{self.mean.shape}; was it trained on another env?"
            )
        self.mean = mean.copy()
        self.var = np.asarray(d["var"], dtype=np.float64).reshape(mean.shape).copy()
        self.count = float(d["count"])


class ObsNormalizer:
    """``clip((obs - mean) / sqrt(var + eps), -clip, clip)`` with running statistics.

    Statistics are updated from the observations training acts on; acting
    (evaluation) and the exported module use them frozen.
    """

    def __init__(self, shape: tuple[int, ...], clip: float, epsilon: float = 1e-8) -> None:
        self.rms = RunningMeanStd(shape)
        self.clip = float(clip)
        self.epsilon = float(epsilon)

    def __call__(self, obs: np.ndarray, update: bool = False) -> np.ndarray:
        if update:
            self.rms.update(obs)
        z = (obs - self.rms.mean) / np.sqrt(self.rms.var + self.epsilon)
        return np.clip(z, -self.clip, self.clip).astype(np.float32)

    def module(self) -> nn.Module:
        """The current (frozen) normalization as a torch module, for export."""
        scale = 1.0 / np.sqrt(self.rms.var + self.epsilon)
        return Normalize(self.rms.mean, scale, self.clip)


class Normalize(nn.Module):
    """``clamp((x - mean) * scale, -clip, clip)`` with fixed buffers (the exported normalizer)."""

    mean: torch.Tensor
    scale: torch.Tensor

    def __init__(self, mean: np.ndarray, scale: np.ndarray, clip: float) -> None:
        super().__init__()
        self.register_buffer("mean", torch.as_tensor(mean, dtype=torch.float32))
        self.register_buffer("scale", torch.as_tensor(scale, dtype=torch.float32))
        self.clip = float(clip)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return ((x.float() - self.mean) * self.scale).clamp(-self.clip, self.clip)


class RewardNormalizer:
    """Rewards divided by the running std of the discounted return (SB3's ``VecNormalize``).

    Each env's discounted return ``ret = gamma * ret + r`` (reset at episode ends)
    feeds the statistics; rewards are scaled by ``1 / sqrt(var + eps)`` and
    clipped to ``[-clip, clip]``. The mean is not subtracted (it would change the
    problem: a constant shift of rewards changes which policies are optimal in
    episodic tasks).
    """

    def __init__(self, n: int, gamma: float, clip: float, epsilon: float = 1e-8) -> None:
        self.rms = RunningMeanStd(())
        self.ret = np.zeros(n)
        self.gamma = float(gamma)
        self.clip = float(clip)
        self.epsilon = float(epsilon)

    def __call__(self, reward: np.ndarray, done: np.ndarray, valid: Any = None) -> np.ndarray:
        live = slice(None) if valid is None else valid
        self.ret[live] = self.ret[live] * self.gamma + reward[live]
        self.rms.update(self.ret[live])
        self.ret[done] = 0.0
        return np.clip(reward / np.sqrt(self.rms.var + self.epsilon), -self.clip, self.clip)

    def reset(self) -> None:
        self.ret[:] = 0.0


# ---------------------------------------------------------------------- action heads
class CategoricalHead(nn.Module):
    """A Discrete action: logits ``(B, n)``; illegal actions (mask False) get ~zero probability."""

    def __init__(self, n: int) -> None:
        super().__init__()
        self.out_dim = int(n)

    def _logits(self, logits: torch.Tensor, mask: torch.Tensor | None) -> torch.Tensor:
        return logits if mask is None else logits.masked_fill(~mask, MASKED_LOGIT)

    def sample(
        self, logits: torch.Tensor, gen: torch.Generator, mask: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """``(actions (B,), log-probabilities (B,))`` drawn with ``gen``."""
        lsm = torch.log_softmax(self._logits(logits, mask), dim=-1)
        a = _inverse_cdf(lsm.exp(), gen)
        return a.squeeze(1), lsm.gather(1, a).squeeze(1)

    def draw(
        self, logits: torch.Tensor, gen: torch.Generator, mask: torch.Tensor | None = None
    ) -> torch.Tensor:
        """Actions ``(B,)`` only (the rollout's log-probabilities come in one pass later)."""
        return _inverse_cdf(torch.softmax(self._logits(logits, mask), dim=-1), gen).squeeze(1)

    def log_prob_entropy(
        self,
        logits: torch.Tensor,
        actions: torch.Tensor,
        mask: torch.Tensor | None = None,
        entropy: bool = True,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """``(log pi(a|s), entropy or None)``, each ``(B,)``."""
        lsm = torch.log_softmax(self._logits(logits, mask), dim=-1)
        logp = lsm.gather(1, actions.long().view(-1, 1)).squeeze(1)
        return logp, (-(lsm.exp() * lsm).sum(-1) if entropy else None)

    def mode(self, logits: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        return self._logits(logits, mask).argmax(dim=-1)


def _inverse_cdf(probs: torch.Tensor, gen: torch.Generator) -> torch.Tensor:
    """One draw per row of ``probs`` ``(B, n)`` as ``(B, 1)`` indices (a few elementwise ops:
    faster than ``torch.multinomial`` for small batches).

    ``u`` is uniform on ``[0, total)`` with ``total`` the row's cumulative sum, so the
    draw is the first index whose cumulative sum exceeds ``u``: never one of
    probability 0 (a masked action), even where float sums fall short of 1.
    """
    c = probs.cumsum(-1)
    u = torch.rand((probs.shape[0], 1), generator=gen, device=probs.device, dtype=probs.dtype)
    return (c <= u * c[:, -1:]).sum(-1, keepdim=True)


class MultiCategoricalHead(nn.Module):
    """A MultiDiscrete action: one Categorical per component, logits concatenated ``(B, sum(nvec))``.

    Masks are the components' masks concatenated (width ``sum(nvec)``).
    """

    def __init__(self, nvec: Sequence[int]) -> None:
        super().__init__()
        self.nvec = [int(n) for n in nvec]
        self.out_dim = sum(self.nvec)
        self.equal = len(set(self.nvec)) == 1  # one reshape instead of a split

    def _lsm(self, logits: torch.Tensor, mask: torch.Tensor | None) -> list[torch.Tensor]:
        if mask is not None:
            logits = logits.masked_fill(~mask, MASKED_LOGIT)
        if self.equal:
            b = logits.shape[0]
            return [torch.log_softmax(logits.view(b, len(self.nvec), self.nvec[0]), dim=-1)]
        return [torch.log_softmax(x, dim=-1) for x in torch.split(logits, self.nvec, dim=-1)]

    def sample(
        self, logits: torch.Tensor, gen: torch.Generator, mask: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        parts = self._lsm(logits, mask)
        b = logits.shape[0]
        if self.equal:
            lsm = parts[0]
            k, n = lsm.shape[1], lsm.shape[2]
            a = _inverse_cdf(lsm.exp().view(b * k, n), gen).view(b, k)
            return a, lsm.gather(2, a.unsqueeze(2)).squeeze(2).sum(1)
        acts = [_inverse_cdf(p.exp(), gen) for p in parts]
        logp = torch.stack([p.gather(1, a).squeeze(1) for p, a in zip(parts, acts, strict=True)])
        return torch.cat(acts, dim=1), logp.sum(0)

    def draw(
        self, logits: torch.Tensor, gen: torch.Generator, mask: torch.Tensor | None = None
    ) -> torch.Tensor:
        return self.sample(logits, gen, mask)[0]

    def log_prob_entropy(
        self,
        logits: torch.Tensor,
        actions: torch.Tensor,
        mask: torch.Tensor | None = None,
        entropy: bool = True,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """``(log pi(a|s), entropy or None)``, each ``(B,)``, summed over the components."""
        parts = self._lsm(logits, mask)
        actions = actions.long()
        if self.equal:
            lsm = parts[0]
            logp = lsm.gather(2, actions.unsqueeze(2)).squeeze(2).sum(1)
            return logp, (-(lsm.exp() * lsm).sum((1, 2)) if entropy else None)
        logp = torch.stack(
            [p.gather(1, actions[:, i : i + 1]).squeeze(1) for i, p in enumerate(parts)]
        ).sum(0)
        if not entropy:
            return logp, None
        return logp, torch.stack([-(p.exp() * p).sum(-1) for p in parts]).sum(0)

    def mode(self, logits: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        parts = self._lsm(logits, mask)
        if self.equal:
            return parts[0].argmax(-1)
        return torch.stack([p.argmax(-1) for p in parts], 1)


class GaussianHead(nn.Module):
    """A Box action: a diagonal Gaussian, mean ``(B, d)`` from the network, log-std a parameter.

    The log-std does not depend on the state (as in Schulman et al. 2017 and SB3).
    Samples are unbounded; the agent clips them to the Box before the env sees them
    and trains on the unclipped sample (SB3's convention).
    """

    def __init__(self, dim: int, log_std_init: float = 0.0) -> None:
        super().__init__()
        self.out_dim = int(dim)
        self.log_std = nn.Parameter(torch.full((self.out_dim,), float(log_std_init)))

    def sample(
        self, mean: torch.Tensor, gen: torch.Generator, mask: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        noise = torch.randn(mean.shape, generator=gen, device=mean.device, dtype=mean.dtype)
        a = mean + noise * self.log_std.exp()
        logp = (-0.5 * noise.square() - self.log_std).sum(-1) - 0.5 * _LOG_2PI * self.out_dim
        return a, logp

    def draw(
        self, mean: torch.Tensor, gen: torch.Generator, mask: torch.Tensor | None = None
    ) -> torch.Tensor:
        noise = torch.randn(mean.shape, generator=gen, device=mean.device, dtype=mean.dtype)
        return mean + noise * self.log_std.exp()

    def log_prob_entropy(
        self,
        mean: torch.Tensor,
        actions: torch.Tensor,
        mask: torch.Tensor | None = None,
        entropy: bool = True,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """``(log pi(a|s), entropy or None)``, each ``(B,)``, summed over the dimensions."""
        z = (actions - mean) * torch.exp(-self.log_std)
        logp = (-0.5 * z.square() - self.log_std).sum(-1) - 0.5 * _LOG_2PI * self.out_dim
        if not entropy:
            return logp, None
        ent = (self.log_std.sum() + 0.5 * (1.0 + _LOG_2PI) * self.out_dim).expand(mean.shape[0])
        return logp, ent

    def mode(self, mean: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        return mean


@dataclasses.dataclass
class ActionSpec:
    """How actions of an env's action space are drawn, stored and handed to the env.

    Attributes:
        kind: ``"discrete"``, ``"multidiscrete"`` or ``"box"``.
        shape: one stored action's shape (``()``, ``(K,)`` or ``(d,)``).
        dtype: the stored dtype (int64 for discrete kinds, float32 for Box).
        mask_width: the width of an action mask (``n`` or ``sum(nvec)``; 0 for Box).
        offset: the space's ``start`` (added before the env sees a discrete action).
        low, high: the Box bounds actions are clipped to (None where unbounded).
    """

    kind: str
    shape: tuple[int, ...]
    dtype: Any
    mask_width: int
    head: Any
    offset: Any = 0
    low: np.ndarray | None = None
    high: np.ndarray | None = None

    def to_env(self, actions: np.ndarray) -> np.ndarray:
        """Stored actions ``(B, *shape)`` as the env takes them (shifted or clipped)."""
        if self.kind == "box":
            if self.low is not None:
                return np.clip(actions, self.low, self.high)
            return actions
        if np.any(self.offset):
            return actions + self.offset
        return actions


def action_spec(env: Any, algo: str, log_std_init: float = 0.0) -> ActionSpec:
    """The :class:`ActionSpec` of ``env``'s action space, or a one-sentence ConfigError."""
    from gymnasium import spaces

    space = common.single_action_space(env)
    if isinstance(space, spaces.Discrete):
        n = int(space.n)
        return ActionSpec("discrete", (), np.int64, n, CategoricalHead(n), int(space.start))
    if isinstance(space, spaces.MultiDiscrete) and np.asarray(space.nvec).ndim == 1:
        nvec = [int(v) for v in np.asarray(space.nvec)]
        start = np.asarray(space.start, dtype=np.int64)
        return ActionSpec(
            "multidiscrete", (len(nvec),), np.int64, sum(nvec), MultiCategoricalHead(nvec), start
        )
    if isinstance(space, spaces.Box) and len(space.shape) == 1:
        low = np.asarray(space.low, dtype=np.float32)
        high = np.asarray(space.high, dtype=np.float32)
        bounded = bool(np.all(np.isfinite(low)) and np.all(np.isfinite(high)))
        return ActionSpec(
            "box",
            (int(space.shape[0]),),
            np.float32,
            0,
            GaussianHead(int(space.shape[0]), log_std_init),
            0,
            low if bounded else None,
            high if bounded else None,
        )
    raise ConfigError(
        f"{algo} takes Discrete, MultiDiscrete or 1-D Box actions; {common.env_id(env)} has "
        f"{space}; flatten or wrap its action space into one of those."
    )


# ---------------------------------------------------------------------- the policy
class ActorCritic(nn.Module):
    """A policy network and a value network over (normalized, packed) observations.

    Each network is :func:`~tdlab.deep.nets.make_encoder`'s encoder (an MLP for
    vectors, the Nature CNN for images) with its own linear head: the policy's
    outputs the action distribution's parameters (logits, or the Gaussian mean),
    the value head ``V(s)``. With ``ortho`` the hidden layers get orthogonal init
    with gain ``sqrt(2)``, the policy head 0.01 and the value head 1 (the
    implementation detail of OpenAI Baselines that SB3 and CleanRL keep).

    Input: a packed observation batch ``(B, *packer.shape)`` (the rows of
    :class:`~tdlab.deep.common.ObsPacker`); Dict and Tuple rows are split back into
    their leaves here, so storage and export see one tensor.
    """

    def __init__(
        self,
        packer: ObsPacker,
        spec: ActionSpec,
        net_arch: dict[str, list[int]],
        activation: str = "tanh",
        ortho: bool = True,
        critic: bool = True,
    ) -> None:
        super().__init__()
        self.packer = packer
        space = packer.space
        self.pi_encoder = make_encoder(space, net_arch["pi"], activation, ortho)
        self.pi_head = nn.Linear(self.pi_encoder.out_dim, spec.head.out_dim)
        self.head = spec.head
        self.vf_encoder: nn.Module | None = None
        self.vf_head: nn.Module | None = None
        if critic:
            self.vf_encoder = make_encoder(space, net_arch["vf"], activation, ortho)
            self.vf_head = nn.Linear(self.vf_encoder.out_dim, 1)
        if ortho:
            _ortho_init(self.pi_head, 0.01)
            if self.vf_head is not None:
                _ortho_init(self.vf_head, 1.0)

        # Vector observations: the MLPs as plain (Linear, activation function) chains, called
        # without nn.Module's per-call machinery (about a third of a small forward's time).
        self._pi_chain = _chain(self.pi_encoder, self.pi_head)
        self._vf_chain = (
            _chain(self.vf_encoder, self.vf_head) if self.vf_encoder is not None else None
        )

    def _input(self, x: torch.Tensor) -> Any:
        if not self.packer.structured:
            return x
        return _unpack_tensor(self.packer, x)

    def actor(self, x: torch.Tensor) -> torch.Tensor:
        """The action distribution's parameters: logits ``(B, n)`` / ``(B, sum nvec)``, or means."""
        if self._pi_chain is not None:
            return _run_chain(self._pi_chain, x)
        return self.pi_head(self.pi_encoder(self._input(x)))

    def critic(self, x: torch.Tensor) -> torch.Tensor:
        """``V(s)``, shape ``(B,)``."""
        if self._vf_chain is not None:
            return _run_chain(self._vf_chain, x).squeeze(-1)
        assert self.vf_encoder is not None and self.vf_head is not None
        return self.vf_head(self.vf_encoder(self._input(x))).squeeze(-1)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``(distribution parameters, V(s))`` of a batch."""
        if self._pi_chain is not None and self._vf_chain is not None:
            return _run_chain(self._pi_chain, x), _run_chain(self._vf_chain, x).squeeze(-1)
        inp = self._input(x)
        assert self.vf_encoder is not None and self.vf_head is not None
        return (
            self.pi_head(self.pi_encoder(inp)),
            self.vf_head(self.vf_encoder(inp)).squeeze(-1),
        )


_ACT_FUNCTIONS: dict[type, Callable[[torch.Tensor], torch.Tensor]] = {
    nn.Tanh: torch.tanh,
    nn.ReLU: torch.relu,
}


def _chain(encoder: Any, head: Any) -> list[tuple[nn.Linear, Any]] | None:
    """An encoder's MLP and a head as ``[(Linear, activation function or None), ...]``.

    None where the encoder is not a plain MLP on a float vector (images, one-hot
    inputs, Dict observations): those take the modules' own forward.
    """
    if getattr(encoder, "kind", None) not in ("box", "multibinary"):
        return None
    layers = list(encoder.torso) if encoder.torso is not None else []
    chain: list[tuple[nn.Linear, Any]] = []
    for layer in layers:
        if isinstance(layer, nn.Linear):
            chain.append((layer, None))
        elif chain and chain[-1][1] is None:
            fn = _ACT_FUNCTIONS.get(type(layer), layer)
            chain[-1] = (chain[-1][0], fn)
        else:
            return None
    chain.append((head, None))
    return chain


def _run_chain(chain: list[tuple[nn.Linear, Any]], x: torch.Tensor) -> torch.Tensor:
    h = x.reshape(x.shape[0], -1) if x.dim() != 2 else x
    if h.dtype != torch.float32:
        h = h.float()
    for layer, fn in chain:
        h = torch.nn.functional.linear(h, layer.weight, layer.bias)
        if fn is not None:
            h = fn(h)
    return h


def _unpack_tensor(packer: ObsPacker, x: torch.Tensor) -> Any:
    """Packed rows ``(B, width)`` back into the space's dict / tuple of tensors."""
    from gymnasium import spaces

    b = x.shape[0]
    flat: dict[tuple[Any, ...], torch.Tensor] = {}
    for (path, sp, shape, _), lo, hi in zip(
        packer.leaves, packer.offsets[:-1], packer.offsets[1:], strict=True
    ):
        part = x[:, int(lo) : int(hi)].reshape(b, *shape)
        if isinstance(sp, (spaces.Discrete, spaces.MultiDiscrete)):
            part = part.long()
        elif isinstance(sp, spaces.Box) and np.dtype(sp.dtype) == np.uint8:
            part = part.to(torch.uint8)
        flat[path] = part

    def nest(space: Any, path: tuple[Any, ...]) -> Any:
        if isinstance(space, spaces.Dict):
            return {k: nest(space.spaces[k], (*path, k)) for k in space.spaces}
        if isinstance(space, spaces.Tuple):
            return tuple(nest(s, (*path, i)) for i, s in enumerate(space.spaces))
        return flat[path]

    return nest(packer.space, ())


class ExportedPolicy(nn.Module):
    """What ``policy_module()`` exports: observation normalization (if any), then the actor.

    Maps packed observations ``(B, *obs_shape)`` to logits (discrete actions: the
    greedy action is their argmax, per component for MultiDiscrete) or to the
    Gaussian mean (Box actions; the agent clips it to the bounds).
    """

    def __init__(self, policy: ActorCritic, normalize: nn.Module | None) -> None:
        super().__init__()
        self.normalize = normalize if normalize is not None else nn.Identity()
        self.policy = policy

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.policy.actor(self.normalize(x))


def act_one(
    policy: ActorCritic,
    spec: ActionSpec,
    packer: ObsPacker,
    obs_norm: ObsNormalizer | None,
    device: Any,
    gen: torch.Generator,
    obs: Any,
    deterministic: bool,
    action_mask: Any,
) -> Any:
    """The action of one observation as the env takes it (int, or an array)."""
    batch = _add_batch_axis(obs)
    rows = packer.pack(batch)
    if obs_norm is not None:
        rows = obs_norm(rows)
    x = packer_tensor(rows, device)
    mask = None
    if action_mask is not None and spec.mask_width:
        m = np.asarray(action_mask, dtype=bool).reshape(1, -1)
        mask = torch.from_numpy(fix_mask(m)).to(device)
    with torch.inference_mode():
        params = policy.actor(x)
        if deterministic:
            a = spec.head.mode(params, mask)
        else:
            a, _ = spec.head.sample(params, gen, mask)
    out = spec.to_env(a.cpu().numpy())[0]
    return int(out) if spec.kind == "discrete" else out


def packer_tensor(rows: np.ndarray, device: Any) -> torch.Tensor:
    """Packed rows as one tensor (float64 as float32) on ``device``."""
    t = torch.from_numpy(np.ascontiguousarray(rows))
    if t.dtype == torch.float64:
        t = t.float()
    return t if device.type == "cpu" else t.to(device)


def fix_mask(m: np.ndarray) -> np.ndarray:
    """Rows with no legal action are taken as all legal (the env's actions are then all alike)."""
    empty = ~m.any(axis=1)
    if empty.any():
        m = m.copy()
        m[empty] = True
    return m


def _add_batch_axis(obs: Any) -> Any:
    if isinstance(obs, dict):
        return {k: _add_batch_axis(v) for k, v in obs.items()}
    if isinstance(obs, tuple):
        return tuple(_add_batch_axis(v) for v in obs)
    return np.asarray(obs)[None]


# ---------------------------------------------------------------------- rollout storage
class RolloutStorage:
    """One rollout of ``T`` vector steps of ``N`` envs, preallocated.

    Every field is a CPU torch tensor of shape ``(T, N, ...)`` with a numpy view
    of the same memory (``*_np``), so the env loop writes numpy results in place
    and the update reads tensors without a copy.

    Attributes:
        obs: normalized packed observations ``(T, N, *obs_shape)``.
        actions: stored actions ``(T, N, *action_shape)`` (unclipped for Box).
        logp: their log-probabilities under the acting policy ``(T, N)``.
        values: ``V(s_t)`` ``(T, N)``.

    The env loop writes observations, actions, rewards and flags; ``logp`` and
    ``values`` are filled when the rollout is complete, by one forward pass over
    all ``T * N`` observations (the policy does not change during a rollout, so
    this is what per-step passes would give, at a fraction of the cost).
        rewards: (normalized) rewards ``(T, N)``.
        terminated, truncated: episode ends after step ``t`` ``(T, N)``.
        truncated_value: ``V(final obs)`` where truncated ``(T, N)``.
        final_obs: the (normalized) final observations where truncated ``(T, N, *obs_shape)``.
        valid: real transitions ``(T, N)`` (False for next-step autoreset's reset steps).
        masks: legal actions ``(T, N, mask_width)``, or None without masks.
    """

    def __init__(
        self,
        T: int,
        N: int,
        obs_shape: tuple[int, ...],
        obs_dtype: Any,
        spec: ActionSpec,
        masks: bool,
    ) -> None:
        self.T, self.N = int(T), int(N)
        tdt = torch.uint8 if np.dtype(obs_dtype) == np.uint8 else torch.float32

        def alloc(shape: tuple[int, ...], dtype: Any) -> tuple[torch.Tensor, np.ndarray]:
            t = torch.zeros((self.T, self.N, *shape), dtype=dtype)
            return t, t.numpy()

        self.obs, self.obs_np = alloc(tuple(obs_shape), tdt)
        adt = torch.float32 if spec.kind == "box" else torch.int64
        self.actions, self.actions_np = alloc(spec.shape, adt)
        self.logp, self.logp_np = alloc((), torch.float32)
        self.values, self.values_np = alloc((), torch.float32)
        self.rewards, self.rewards_np = alloc((), torch.float32)
        self.terminated, self.terminated_np = alloc((), torch.bool)
        self.truncated, self.truncated_np = alloc((), torch.bool)
        self.truncated_value, self.truncated_value_np = alloc((), torch.float32)
        self.final_obs, self.final_obs_np = alloc(tuple(obs_shape), tdt)
        self.valid, self.valid_np = alloc((), torch.bool)
        self.valid_np[:] = True
        self.masks: torch.Tensor | None = None
        self.masks_np: np.ndarray | None = None
        if masks:
            self.masks, self.masks_np = alloc((spec.mask_width,), torch.bool)
            self.masks_np[:] = True


@dataclasses.dataclass
class Batch:
    """A rollout flattened to its ``M`` valid samples (tensors on the learner's device).

    On a CPU device the tensors may be views of the :class:`RolloutStorage`: they are
    valid during the update, until the env loop writes the next rollout.
    """

    obs: torch.Tensor
    actions: torch.Tensor
    logp: torch.Tensor
    values: torch.Tensor
    advantages: torch.Tensor
    returns: torch.Tensor
    masks: torch.Tensor | None

    @property
    def size(self) -> int:
        return int(self.advantages.shape[0])

    def take(self, idx: torch.Tensor) -> Batch:
        return Batch(
            self.obs[idx],
            self.actions[idx],
            self.logp[idx],
            self.values[idx],
            self.advantages[idx],
            self.returns[idx],
            None if self.masks is None else self.masks[idx],
        )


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
        #: Remote rollouts (tdlab.distributed.rollouts): K Ray actors collect whole rollouts;
        #: the runner is then a RemoteRollouts, with the counters and log of a VecRunner.
        self.remote = int(getattr(c, "rollout_workers", 0) or 0) > 0
        if self.remote:
            from tdlab.distributed.rollouts import RemoteRollouts

            self.runner: Any = RemoteRollouts(env, c, self.seed, name)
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
                packer, self.spec, arch_of(c.net_arch), c.activation, c.ortho_init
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
