"""Experience replay for off-policy deep agents: ring buffer, n-step returns, prioritized replay.

Everything here is numpy only (no torch), vectorized over a batch of
transitions, and takes its randomness from an explicit ``np.random.Generator``.

Pieces and how they fit together (the DQN loop of issue 4)::

    acc = NStepAccumulator(n=3, gamma=0.99, n_envs=env.num_envs)
    buf = ReplayBuffer(100_000, env.single_observation_space.shape, np.uint8,
                       n_envs=env.num_envs)
    ...
    buf.add(**acc.push(obs, action, reward, real_next_obs, terminated, truncated))
    batch = buf.sample(32, rng)
    target = batch["reward"] + batch["discount"] * (1 - batch["terminated"]) * max_q_next

Every stored transition carries its own ``discount`` (``gamma ** m`` for an
``m``-step return), so one target formula serves 1-step and n-step replay and
the shorter returns cut off by an episode end. ``terminated`` (the MDP ended:
do not bootstrap) and ``truncated`` (a time limit outside the MDP: bootstrap
from the final observation) are stored separately, as Gymnasium reports them.

Observations are stored twice (``obs`` and ``next_obs``). That doubles the
memory for image observations (2 x 28 KiB per Atari transition); storing frames
once and rebuilding ``next_obs`` from the following slot is future work.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from tdlab.deep.sumtree import SumTree, _check_capacity
from tdlab.errors import ConfigError

#: The arrays of one stored transition, in ``add`` order.
FIELDS = ("obs", "action", "reward", "next_obs", "terminated", "truncated", "discount")


def _shape(shape: int | Sequence[int], name: str) -> tuple[int, ...]:
    dims = (shape,) if isinstance(shape, (int, np.integer)) else tuple(shape)
    if not all(
        isinstance(d, (int, np.integer)) and not isinstance(d, bool) and d >= 0 for d in dims
    ):
        raise ConfigError(f"{name} must be a tuple of non-negative ints, got {shape!r}.")
    return tuple(int(d) for d in dims)


def _unit_interval(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
        raise ConfigError(f"{name} must be a number in [0, 1], got {value!r}.")
    if not 0.0 <= float(value) <= 1.0:
        raise ConfigError(f"{name} must lie in [0, 1], got {value!r}.")
    return float(value)


def _human_bytes(n: int) -> str:
    size = float(n)
    for unit in ("B", "KiB", "MiB", "GiB"):
        if size < 1024 or unit == "GiB":
            return f"{size:.0f} {unit}" if unit == "B" else f"{size:.1f} {unit}"
        size /= 1024
    raise AssertionError("unreachable")


def _first_bad(mask: np.ndarray) -> int:
    return int(np.argmax(np.ravel(mask)))


# ---------------------------------------------------------------------- uniform replay
class ReplayBuffer:
    """A preallocated ring buffer of transitions, sampled uniformly.

    Args:
        capacity: the most transitions kept; older ones are overwritten first.
        obs_shape: shape of one observation (``env.single_observation_space.shape``).
        obs_dtype: storage dtype of observations (``np.uint8`` for frames).
        action_shape: shape of one action; ``()`` for discrete actions.
        action_dtype: storage dtype of actions.
        n_envs: number of vector-env copies; a vector step adds ``n_envs`` transitions
            at once, so ``capacity`` must be at least ``n_envs``.

    Storage per slot: ``obs`` and ``next_obs`` (``obs_shape``, ``obs_dtype``),
    ``action``, ``reward`` and ``discount`` (float32), ``terminated`` and
    ``truncated`` (bool). Arrays are allocated in full up front (the OS may
    commit the pages lazily, as they are first written); :meth:`describe` says
    how much that is before training starts.

    >>> buf = ReplayBuffer(3, obs_shape=(2,), obs_dtype=np.float32, n_envs=2)
    >>> obs = np.zeros((2, 2))
    >>> for t in range(2):  # 4 transitions into 3 slots: the first is overwritten
    ...     _ = buf.add(obs + t, [0, 1], [1.0, 2.0], obs + t + 1, [False, True], [False, False], 0.99)
    >>> len(buf), buf.pos, buf.state_dict()["obs"][:, 0].tolist()
    (3, 1, [1.0, 0.0, 1.0])
    >>> print(ReplayBuffer(100_000, (84, 84, 4), np.uint8).describe())
    ReplayBuffer: capacity 100,000 (n_envs 1), obs (84, 84, 4) uint8 stored twice (obs and next_obs), action () int64; 5.3 GiB preallocated (55.1 KiB per transition).
    """

    def __init__(
        self,
        capacity: int,
        obs_shape: int | Sequence[int],
        obs_dtype: npt.DTypeLike,
        action_shape: int | Sequence[int] = (),
        action_dtype: npt.DTypeLike = np.int64,
        n_envs: int = 1,
        mask_dim: int | None = None,
    ) -> None:
        self.capacity = _check_capacity(capacity)
        self.n_envs = _check_capacity(n_envs, "n_envs")
        if self.capacity < self.n_envs:
            raise ConfigError(
                f"capacity = {self.capacity} must be at least n_envs = {self.n_envs} "
                "(one vector step adds n_envs transitions)."
            )
        self.obs_shape = _shape(obs_shape, "obs_shape")
        self.action_shape = _shape(action_shape, "action_shape")
        c = self.capacity
        self._data: dict[str, np.ndarray] = {
            "obs": np.zeros((c, *self.obs_shape), dtype=obs_dtype),
            "action": np.zeros((c, *self.action_shape), dtype=action_dtype),
            "reward": np.zeros(c, dtype=np.float32),
            "next_obs": np.zeros((c, *self.obs_shape), dtype=obs_dtype),
            "terminated": np.zeros(c, dtype=bool),
            "truncated": np.zeros(c, dtype=bool),
            "discount": np.zeros(c, dtype=np.float32),
        }
        # Legal actions in next_obs (``info["action_mask"]``), for the max of a masked target.
        self.mask_dim = None if mask_dim is None else _check_capacity(mask_dim, "mask_dim")
        if self.mask_dim is not None:
            self._data["next_mask"] = np.zeros((c, self.mask_dim), dtype=bool)
        self.pos = 0  # the slot the next transition goes to
        self.size = 0  # how many slots hold a transition

    def __len__(self) -> int:
        return self.size

    # ------------------------------------------------------------------ sizes
    def memory_bytes(self) -> int:
        """Bytes held by the preallocated arrays."""
        return int(sum(a.nbytes for a in self._data.values()))

    def describe(self) -> str:
        """One line saying what is stored and how much memory it takes."""
        obs, act = self._data["obs"], self._data["action"]
        total = self.memory_bytes()
        return (
            f"ReplayBuffer: capacity {self.capacity:,} (n_envs {self.n_envs}), obs "
            f"{self.obs_shape} {obs.dtype} stored twice (obs and next_obs), action "
            f"{self.action_shape} {act.dtype}; {_human_bytes(total)} preallocated "
            f"({_human_bytes(total // self.capacity)} per transition)."
        )

    # ------------------------------------------------------------------ writing
    def add(
        self,
        obs: Any,
        action: Any,
        reward: Any,
        next_obs: Any,
        terminated: Any,
        truncated: Any,
        discount: Any,
        next_mask: Any = None,
        check: bool = True,
    ) -> np.ndarray:
        """Store a batch of ``B`` transitions (one vector-env step has ``B = n_envs``).

        Args:
            obs: ``(B, *obs_shape)`` observations the actions were taken in.
            action: ``(B, *action_shape)``.
            reward: ``(B,)`` finite rewards (for n-step transitions, the discounted sum).
            next_obs: ``(B, *obs_shape)``: the *real* next observations; for an episode
                that just ended this is the final observation, not the reset one.
            terminated: ``(B,)`` bools: the MDP ended (the target does not bootstrap).
            truncated: ``(B,)`` bools: cut by a time limit (the target still bootstraps).
            discount: ``(B,)`` or a scalar in ``[0, 1]``: what multiplies the bootstrap
                value, ``gamma`` for 1-step transitions, ``gamma ** m`` for m-step ones.
            next_mask: ``(B, mask_dim)`` bools, the legal actions in ``next_obs``; required
                when the buffer was made with ``mask_dim`` and refused otherwise.
            check: validate shapes and values (a caller that produced the arrays itself,
                such as an agent's own loop, may skip it).

        Returns:
            int64 ``(B,)``: the slots written (prioritized replay sets their priorities).

        Raises:
            ConfigError: a shape that does not match, a non-finite reward, a discount
                outside ``[0, 1]``, or more transitions than ``capacity`` at once.
        """
        if not check:
            return self._write(
                obs, action, reward, next_obs, terminated, truncated, discount, next_mask
            )
        obs, next_obs = np.asarray(obs), np.asarray(next_obs)
        batch = obs.shape[0] if obs.ndim == len(self.obs_shape) + 1 else -1
        for name, arr in (("obs", obs), ("next_obs", next_obs)):
            if arr.shape[1:] != self.obs_shape or arr.ndim != len(self.obs_shape) + 1:
                raise ConfigError(
                    f"{name} must have shape (B, *obs_shape) = (B, {', '.join(map(str, self.obs_shape))}), "
                    f"got {arr.shape}."
                )
        if next_obs.shape[0] != batch:
            raise ConfigError(f"next_obs has {next_obs.shape[0]} rows but obs has {batch}.")
        if batch > self.capacity:
            raise ConfigError(
                f"cannot add {batch} transitions at once to a buffer of capacity {self.capacity}."
            )
        action = np.asarray(action)
        if action.shape != (batch, *self.action_shape):
            raise ConfigError(
                f"action must have shape {(batch, *self.action_shape)}, got {action.shape}."
            )
        vectors = {}
        for name, value in (
            ("reward", reward),
            ("terminated", terminated),
            ("truncated", truncated),
        ):
            arr = np.asarray(value)
            if arr.shape != (batch,):
                raise ConfigError(f"{name} must have shape ({batch},), got {arr.shape}.")
            vectors[name] = arr
        disc = np.broadcast_to(np.asarray(discount, dtype=np.float64), (batch,))
        reward_f = vectors["reward"].astype(np.float64)
        if not np.isfinite(reward_f).all():
            k = _first_bad(~np.isfinite(reward_f))
            raise ConfigError(f"reward must be finite, got {float(reward_f[k])!r} at position {k}.")
        bad = ~((disc >= 0) & (disc <= 1))
        if bad.any():
            k = _first_bad(bad)
            raise ConfigError(
                f"discount must lie in [0, 1], got {float(disc[k])!r} at position {k}."
            )

        if (next_mask is None) != (self.mask_dim is None):
            raise ConfigError(
                "next_mask must be given exactly when the buffer stores masks "
                f"(mask_dim = {self.mask_dim})."
            )
        if next_mask is not None:
            next_mask = np.asarray(next_mask, dtype=bool)
            if next_mask.shape != (batch, self.mask_dim):
                raise ConfigError(
                    f"next_mask must have shape {(batch, self.mask_dim)}, got {next_mask.shape}."
                )
        return self._write(
            obs,
            action,
            reward_f,
            next_obs,
            vectors["terminated"],
            vectors["truncated"],
            disc,
            next_mask,
        )

    def _write(
        self,
        obs: Any,
        action: Any,
        reward: Any,
        next_obs: Any,
        terminated: Any,
        truncated: Any,
        discount: Any,
        next_mask: Any,
    ) -> np.ndarray:
        batch = len(obs)
        if self.pos + batch <= self.capacity:  # the usual case: one contiguous slice
            idx: Any = slice(self.pos, self.pos + batch)
            slots = np.arange(self.pos, self.pos + batch)
        else:
            slots = (self.pos + np.arange(batch)) % self.capacity
            idx = slots
        d = self._data
        if next_mask is not None:
            d["next_mask"][idx] = next_mask
        d["obs"][idx] = obs
        d["action"][idx] = action
        d["reward"][idx] = reward
        d["next_obs"][idx] = next_obs
        d["terminated"][idx] = terminated
        d["truncated"][idx] = truncated
        d["discount"][idx] = discount
        self.pos = (self.pos + batch) % self.capacity
        self.size = min(self.size + batch, self.capacity)
        return slots

    # ------------------------------------------------------------------ reading
    def sample(self, batch_size: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
        """A uniform random batch (with replacement) as a dict of arrays (copies).

        Keys: the :data:`FIELDS` plus ``"indices"`` (the slots drawn), each with a leading
        ``batch_size`` axis.

        Raises:
            ConfigError: the buffer is empty or ``batch_size`` is not a positive int.
        """
        batch_size = _check_capacity(batch_size, "batch_size")
        if self.size == 0:
            raise ConfigError("cannot sample from an empty replay buffer; add transitions first.")
        return self.gather(rng.integers(0, self.size, size=batch_size))

    def gather(self, indices: np.ndarray) -> dict[str, np.ndarray]:
        """The transitions in the given slots, as :meth:`sample` returns them."""
        out = {name: arr[indices] for name, arr in self._data.items()}
        out["indices"] = np.asarray(indices, dtype=np.int64)
        return out

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict[str, Any]:
        """The filled part of every array (copies) plus ``capacity``, ``pos`` and ``size``.

        Plain numpy arrays and ints only, so ``np.savez`` stores it and
        ``np.load(..., allow_pickle=False)`` reads it back without running code.
        """
        state: dict[str, Any] = {name: arr[: self.size].copy() for name, arr in self._data.items()}
        state.update(capacity=self.capacity, pos=self.pos, size=self.size)
        return state

    def load_state_dict(self, state: Any) -> None:
        """Restore what :meth:`state_dict` returned (or an ``np.load`` of its ``.npz``).

        Raises:
            ConfigError: a missing key, or sizes or shapes that do not fit this buffer.
        """
        missing = [k for k in (*FIELDS, "capacity", "pos", "size") if k not in state]
        if missing:
            raise ConfigError(f"replay buffer state is missing {missing}.")
        capacity, pos, size = (int(np.asarray(state[k])) for k in ("capacity", "pos", "size"))
        if capacity != self.capacity:
            raise ConfigError(
                f"saved replay buffer has capacity {capacity}, this one has {self.capacity}."
            )
        if not (
            0 <= size <= capacity and 0 <= pos < capacity and (size == capacity or pos == size)
        ):
            raise ConfigError(
                f"saved replay buffer has inconsistent pos = {pos}, size = {size} "
                f"for capacity {capacity}."
            )
        names = [*FIELDS, *(["next_mask"] if self.mask_dim is not None else [])]
        if "next_mask" in names and "next_mask" not in state:
            raise ConfigError("replay buffer state is missing ['next_mask'].")
        arrays = {name: np.asarray(state[name]) for name in names}
        for name, arr in arrays.items():
            want = (size, *self._data[name].shape[1:])
            if arr.shape != want:
                raise ConfigError(
                    f"saved replay field {name!r} has shape {arr.shape}, expected {want}."
                )
        for name, arr in arrays.items():
            self._data[name][:size] = arr
            self._data[name][size:] = 0
        self.pos, self.size = pos, size


# ---------------------------------------------------------------------- n-step returns
class NStepAccumulator:
    """Turn a stream of 1-step vector-env transitions into n-step transitions.

    For each env, the transition starting at time ``t`` becomes
    ``(obs_t, a_t, R, next_obs_{t+m}, terminated, truncated, discount)`` with
    ``R = sum_{k<m} gamma^k r_{t+k}`` and ``discount = gamma^m``, where ``m = n``
    unless the episode ends first. At an episode end every pending transition of
    that env is flushed with the steps it has: if ``terminated`` it does not
    bootstrap (``terminated=True``); if only ``truncated`` it bootstraps from the
    final observation with ``gamma^m`` (``terminated=False``). Envs are
    independent; the arithmetic is vectorized over envs.

    Args:
        n: steps per return (``n = 1`` gives plain 1-step transitions with discount gamma).
        gamma: discount factor in ``[0, 1]``.
        n_envs: number of vector-env copies.

    >>> acc = NStepAccumulator(n=2, gamma=0.9)
    >>> step = lambda t, r, term: acc.push([[t]], [0], [r], [[t + 1]], [term], [False])
    >>> len(step(0, 1.0, False)["reward"])  # one step pending, nothing to emit yet
    0
    >>> out = step(1, 2.0, False)
    >>> out["obs"].tolist(), out["reward"].round(4).tolist(), out["discount"].round(4).tolist()
    ([[0]], [2.8], [0.81])
    >>> out = step(2, 3.0, True)  # terminated: flush both pending, no bootstrap
    >>> out["obs"].tolist(), out["reward"].round(4).tolist(), out["terminated"].tolist()
    ([[1], [2]], [4.7, 3.0], [True, True])
    """

    def __init__(self, n: int, gamma: float, n_envs: int = 1) -> None:
        self.n = _check_capacity(n, "n")
        self.gamma = _unit_interval(gamma, "gamma")
        self.n_envs = _check_capacity(n_envs, "n_envs")
        self._count = np.zeros(self.n_envs, dtype=np.int64)  # pending steps per env
        self._rew = np.zeros((self.n_envs, self.n), dtype=np.float64)
        # Windows of pending (obs, action), oldest first; allocated on the first push,
        # once the observation and action shapes and dtypes are known.
        self._obs: np.ndarray | None = None
        self._act: np.ndarray | None = None

    @property
    def pending(self) -> np.ndarray:
        """How many steps each env has waiting for their n-step return, ``(n_envs,)``."""
        return self._count.copy()

    def reset(self) -> None:
        """Drop every pending partial transition (e.g. when the envs are reset by hand)."""
        self._count[:] = 0

    def push(
        self,
        obs: Any,
        action: Any,
        reward: Any,
        next_obs: Any,
        terminated: Any,
        truncated: Any,
        mask: Any = None,
        next_mask: Any = None,
    ) -> dict[str, np.ndarray]:
        """Add one vector-env step; return the n-step transitions it completes.

        Args:
            obs, action, next_obs: ``(n_envs, ...)`` arrays; ``next_obs`` must be the real
                next observation (the final one where an episode just ended, e.g.
                ``info["final_obs"]`` under Gymnasium's same-step autoreset).
            reward, terminated, truncated: ``(n_envs,)``.
            mask: optional ``(n_envs,)`` bools; envs where it is False are skipped. Under
                Gymnasium's next-step autoreset, pass ``~done_last_step`` to drop the
                step from a final observation to the reset one.
            next_mask: optional ``(n_envs, A)`` legal actions in ``next_obs``; passed
                through as ``next_mask`` of the completed transitions.

        Returns:
            A dict with the :data:`FIELDS` keys (``reward`` and ``discount`` in float64),
            each with a leading axis of the number of completed transitions (0 or more, ordered by env, then by start time),
            ready for ``ReplayBuffer.add(**out)``.

        Raises:
            ConfigError: arrays whose leading axis is not ``n_envs``, or whose shapes
                change between calls.
        """
        n, n_envs = self.n, self.n_envs
        obs, action, next_obs = np.asarray(obs), np.asarray(action), np.asarray(next_obs)
        reward = np.asarray(reward, dtype=np.float64)
        terminated = np.asarray(terminated, dtype=bool)
        truncated = np.asarray(truncated, dtype=bool)
        live = np.ones(n_envs, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        for name, arr in (
            ("obs", obs),
            ("action", action),
            ("next_obs", next_obs),
            ("reward", reward),
            ("terminated", terminated),
            ("truncated", truncated),
            ("mask", live),
        ):
            if arr.ndim == 0 or arr.shape[0] != n_envs:
                raise ConfigError(
                    f"{name} must have a leading axis of n_envs = {n_envs}, got shape {arr.shape}."
                )
        if self._obs is None or self._act is None:
            self._obs = np.zeros((n_envs, n, *obs.shape[1:]), dtype=obs.dtype)
            self._act = np.zeros((n_envs, n, *action.shape[1:]), dtype=action.dtype)
        elif obs.shape[1:] != self._obs.shape[2:] or action.shape[1:] != self._act.shape[2:]:
            raise ConfigError(
                f"obs/action shapes changed from {self._obs.shape[2:]}/{self._act.shape[2:]} "
                f"to {obs.shape[1:]}/{action.shape[1:]} between pushes."
            )
        if next_obs.shape != obs.shape:
            raise ConfigError(f"next_obs has shape {next_obs.shape} but obs has {obs.shape}.")

        # Append this step to each live env's window.
        envs = np.flatnonzero(live)
        slot = self._count[envs]
        self._obs[envs, slot] = obs[envs]
        self._act[envs, slot] = action[envs]
        self._rew[envs, slot] = reward[envs]
        self._count[envs] += 1

        done = live & (terminated | truncated)
        full = live & ~done & (self._count == n)
        # G[e, j] = sum_{j <= k < count[e]} gamma^(k-j) r[e, k]: the return from each
        # window start to the newest step, by a backward recursion over the n slots.
        valid = np.arange(n)[None, :] < self._count[:, None]
        G = np.zeros((n_envs, n))
        g = np.zeros(n_envs)
        for k in range(n - 1, -1, -1):
            g = np.where(valid[:, k], self._rew[:, k] + self.gamma * g, 0.0)
            G[:, k] = g
        # A finished episode flushes its whole window; a full window emits its oldest step.
        emit = (done[:, None] & valid) | (full[:, None] & (np.arange(n) == 0)[None, :])
        env_i, start = np.nonzero(emit)
        steps = self._count[env_i] - start
        out = {
            "obs": self._obs[env_i, start],
            "action": self._act[env_i, start],
            "reward": G[env_i, start],
            "next_obs": next_obs[env_i],
            "terminated": terminated[env_i],
            "truncated": truncated[env_i],
            "discount": self.gamma ** steps.astype(np.float64),
        }
        if next_mask is not None:
            out["next_mask"] = np.asarray(next_mask, dtype=bool)[env_i]

        self._count[done] = 0
        if full.any():  # slide full windows left by one step
            self._obs[full, :-1] = self._obs[full, 1:]
            self._act[full, :-1] = self._act[full, 1:]
            self._rew[full, :-1] = self._rew[full, 1:]
            self._count[full] = n - 1
        return out


# ---------------------------------------------------------------------- prioritized replay
class PrioritizedReplayBuffer:
    """Proportional prioritized replay (Schaul et al. 2016) over a :class:`ReplayBuffer`.

    Transition ``i`` is drawn with probability ``P(i) = p_i / sum_k p_k`` where
    ``p_i = (|delta_i| + eps) ** alpha`` is set from its last TD error; a new
    transition gets the largest ``p`` seen so far, so it is replayed at least
    once soon. Draws are stratified over ``[0, sum p)``. The bias this causes is
    corrected by importance-sampling weights ``w_i = (N P(i)) ** -beta / max_j w_j``
    with ``N`` the filled size; the maximum weight belongs to the smallest
    priority, so ``w_i = (p_i / p_min) ** -beta`` and the largest weight is 1.
    ``beta`` grows linearly from ``beta0`` to 1 over ``beta_steps``.

    Args:
        capacity, obs_shape, obs_dtype, action_shape, action_dtype, n_envs: as for
            :class:`ReplayBuffer`.
        alpha: how strongly priorities skew sampling, in ``[0, 1]`` (0 = uniform).
        beta0: importance-sampling exponent at step 0, in ``[0, 1]``.
        beta_steps: steps over which beta reaches 1 (usually the training length).
        eps: added to ``|delta|`` so no transition gets priority 0; > 0.

    >>> per = PrioritizedReplayBuffer(4, (1,), np.float32, alpha=1.0, beta0=0.5, beta_steps=10)
    >>> _ = per.add(np.zeros((4, 1)), [0, 1, 2, 3], np.zeros(4), np.zeros((4, 1)),
    ...             np.zeros(4, bool), np.zeros(4, bool), 0.99)
    >>> per.update_priorities(np.arange(4), np.array([1.0, 1.0, 4.0, 4.0]) - 1e-6)
    >>> batch = per.sample(4, np.random.default_rng(0), step=0)
    >>> batch["indices"].tolist(), batch["weights"].round(3).tolist()
    ([1, 2, 2, 3], [1.0, 0.5, 0.5, 0.5])
    """

    def __init__(
        self,
        capacity: int,
        obs_shape: int | Sequence[int],
        obs_dtype: npt.DTypeLike,
        action_shape: int | Sequence[int] = (),
        action_dtype: npt.DTypeLike = np.int64,
        n_envs: int = 1,
        mask_dim: int | None = None,
        *,
        alpha: float = 0.6,
        beta0: float = 0.4,
        beta_steps: int = 100_000,
        eps: float = 1e-6,
    ) -> None:
        self.alpha = _unit_interval(alpha, "alpha")
        self.beta0 = _unit_interval(beta0, "beta0")
        self.beta_steps = _check_capacity(beta_steps, "beta_steps")
        if isinstance(eps, bool) or not isinstance(eps, (int, float)) or not 0 < eps < np.inf:
            raise ConfigError(f"eps must be a finite number > 0, got {eps!r}.")
        self.eps = float(eps)
        self.buffer = ReplayBuffer(
            capacity, obs_shape, obs_dtype, action_shape, action_dtype, n_envs, mask_dim
        )
        self.capacity = self.buffer.capacity
        self.tree = SumTree(self.capacity)
        self.max_priority = 1.0  # in p units (already raised to alpha)

    def __len__(self) -> int:
        return len(self.buffer)

    def memory_bytes(self) -> int:
        """Bytes held by the transition arrays and the two trees."""
        return self.buffer.memory_bytes() + self.tree.nbytes()

    def describe(self) -> str:
        """As :meth:`ReplayBuffer.describe`, plus the prioritization settings."""
        return (
            f"Prioritized{self.buffer.describe()[:-1]}, plus {_human_bytes(self.tree.nbytes())} "
            f"of sum/min trees; alpha {self.alpha:g}, beta {self.beta0:g} -> 1 over "
            f"{self.beta_steps:,} steps."
        )

    def beta(self, step: int) -> float:
        """The importance-sampling exponent at ``step``: linear from beta0 to 1, then 1.

        >>> per = PrioritizedReplayBuffer(2, (), np.float32, beta0=0.4, beta_steps=100)
        >>> per.beta(0), per.beta(50), per.beta(100), per.beta(10**6)
        (0.4, 0.7, 1.0, 1.0)
        """
        if isinstance(step, bool) or not isinstance(step, (int, np.integer)) or step < 0:
            raise ConfigError(f"step must be a non-negative integer, got {step!r}.")
        frac = min(int(step) / self.beta_steps, 1.0)
        return self.beta0 + frac * (1.0 - self.beta0)

    def add(self, *transition: Any, **kw: Any) -> np.ndarray:
        """Store a batch as :meth:`ReplayBuffer.add` does, at the largest priority so far."""
        idx = self.buffer.add(*transition, **kw)
        self.tree.update(idx, np.full(idx.shape, self.max_priority))
        return idx

    def sample(self, batch_size: int, rng: np.random.Generator, step: int) -> dict[str, np.ndarray]:
        """A stratified prioritized batch; as :meth:`ReplayBuffer.sample` plus ``"weights"``.

        ``weights`` (float32, ``(batch_size,)``) multiply the per-sample loss; ``indices``
        go back to :meth:`update_priorities` with the new TD errors.

        Raises:
            ConfigError: the buffer is empty, or a bad ``batch_size`` or ``step``.
        """
        if len(self) == 0:
            raise ConfigError("cannot sample from an empty replay buffer; add transitions first.")
        beta = self.beta(step)
        idx = self.tree.stratified_sample(batch_size, rng)
        batch = self.buffer.gather(idx)
        # (N P(i))^-beta / (N P_min)^-beta: N and the total cancel.
        batch["weights"] = ((self.tree.get(idx) / self.tree.min()) ** -beta).astype(np.float32)
        return batch

    def update_priorities(self, indices: Any, td_errors: Any) -> None:
        """Set ``p = (|delta| + eps) ** alpha`` for sampled slots (the last duplicate wins).

        Raises:
            ConfigError: shapes differ, a TD error is not finite (naming the first), or an
                index is outside the filled part of the buffer.
        """
        idx = np.asarray(indices)
        delta = np.asarray(td_errors, dtype=np.float64)
        if delta.shape != idx.shape:
            raise ConfigError(
                f"td_errors must have the shape of indices {idx.shape}, got {delta.shape}."
            )
        if not np.isfinite(delta).all():
            k = _first_bad(~np.isfinite(delta))
            raise ConfigError(
                f"td_errors must be finite, got {float(delta.ravel()[k])!r} at position {k} "
                f"(index {int(idx.ravel()[k])})."
            )
        if idx.size and (idx.min() < 0 or idx.max() >= len(self)):
            raise ConfigError(
                f"indices must lie in the filled part [0, {len(self)}) of the buffer, "
                f"got {int(idx.min())}..{int(idx.max())}."
            )
        p = (np.abs(delta) + self.eps) ** self.alpha
        self.tree.update(idx, p)
        if p.size:
            self.max_priority = max(self.max_priority, float(p.max()))

    def state_dict(self) -> dict[str, Any]:
        """The buffer's state plus ``priorities`` (every leaf) and ``max_priority``."""
        state = self.buffer.state_dict()
        state["priorities"] = self.tree.state_dict()["priorities"]
        state["max_priority"] = self.max_priority
        return state

    def load_state_dict(self, state: Any) -> None:
        """Restore what :meth:`state_dict` returned (or an ``np.load`` of its ``.npz``).

        Raises:
            ConfigError: the buffer state does not fit, or the priorities do not match the
                filled slots (positive exactly on ``[0, size)``).
        """
        for key in ("priorities", "max_priority"):
            if key not in state:
                raise ConfigError(f"prioritized replay state is missing {key!r}.")
        pr = np.asarray(state["priorities"], dtype=np.float64)
        size = int(np.asarray(state.get("size", -1)))
        if pr.shape != (self.capacity,) or not ((pr[:size] > 0).all() and (pr[size:] == 0).all()):
            raise ConfigError(
                f"saved priorities must have shape ({self.capacity},), be > 0 on the "
                f"{size} filled slots and 0 elsewhere."
            )
        self.buffer.load_state_dict(state)
        self.tree.load_state_dict({"priorities": pr})
        self.max_priority = float(np.asarray(state["max_priority"]))
