"""What every deep agent shares: the vector-env loop, observation packing, torch state, guards.

The pieces, each used by every algorithm module (``dqn``, ``ppo``, ...):

* :class:`VecRunner` owns the Gymnasium vector env (``num_envs`` copies, sync or
  async, same-step autoreset), the current observations, episode bookkeeping
  (the :class:`~tdlab.episodes.EpisodeLog` the harness writes to
  metrics.csv), and the non-finite guard on observations and rewards. Its
  :meth:`VecRunner.step` returns the *real* next observation of every env (the
  final one where an episode just ended), so replay and bootstrapping see
  exactly what Gymnasium reported: ``terminated`` ends the MDP (no bootstrap),
  ``truncated`` is a time limit outside it (bootstrap from the final obs).
* :class:`ObsPacker` stores Box, Discrete, Dict and Tuple observations as one
  flat numpy array per transition (for the replay buffer) and unpacks a batch
  into the tensors the network's encoder expects.
* :func:`module_bytes` / :func:`load_module_bytes` carry network weights as
  safetensors bytes; :func:`optimizer_state` / :func:`load_optimizer_state`
  carry an optimizer's state as numpy arrays and JSON, so checkpoints load
  without executing code (no pickle, no ``torch.load``).
* :class:`NonFiniteError` is what the NaN/inf guard raises: one sentence with
  the step and the quantity; the harness adds the last good checkpoint.

Resume semantics of deep agents: a checkpoint holds the networks, optimizer,
replay buffer, schedules, counters and every RNG state. Episodes in flight at
the checkpoint are not saved (a general Gymnasium env cannot be serialized);
after a resume the envs are reset with a seed derived from ``(seed, step)`` and
learning continues from the saved learner state.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from tdlab import validate
from tdlab.episodes import EpisodeLog
from tdlab.errors import ConfigError, MissingDependencyError, TdlabError


def require_torch() -> Any:
    """Import torch, or raise one sentence saying how to install the ``deep`` extra."""
    try:
        import torch
    except ModuleNotFoundError as e:
        raise MissingDependencyError(
            "deep agents need PyTorch; install the deep extra: pip install 'tdlab[deep]' "
            "(here: pip install -c constraints.txt -e '.[deep]')."
        ) from e
    return torch


class NonFiniteError(TdlabError, FloatingPointError):
    """A NaN or infinity appeared in an observation, reward, loss or gradient."""

    def __init__(self, quantity: str, step: int, detail: str = "") -> None:
        self.quantity, self.step = quantity, int(step)
        extra = f" ({detail})" if detail else ""
        super().__init__(f"non-finite {quantity} at step {step}{extra}; training stopped.")


# ---------------------------------------------------------------------- config checks
def check_positive(name: str, value: Any, integer: bool = False, allow_zero: bool = False) -> Any:
    """``value`` if it is a positive (or non-negative) number, else a one-sentence ConfigError."""
    kind = "integer" if integer else "number"
    ok_type = (
        isinstance(value, (int, np.integer))
        if integer
        else isinstance(value, (int, float, np.integer, np.floating))
    )
    if isinstance(value, bool) or not ok_type or not np.isfinite(float(value)):
        raise ConfigError(f"{name} must be a finite {kind}, got {value!r}.")
    if value < 0 or (value == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise ConfigError(f"{name} must be {bound}, got {value!r}.")
    return int(value) if integer else float(value)


#: ``value`` in [0, 1] (or (0, 1]); the check tabular agents use too (:mod:`tdlab.validate`).
check_fraction = validate.check_unit_interval


def check_clip(name: str, value: Any) -> float:
    """A gradient-clip threshold: a number > 0, where ``inf`` switches clipping off."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ConfigError(f"{name} must be a number > 0 (inf: no clipping), got {value!r}.")
    if not value > 0:
        raise ConfigError(f"{name} must be > 0 (inf: no clipping), got {value!r}.")
    return float(value)


#: ``value`` one of ``choices`` (:mod:`tdlab.validate`; it suggests a close match).
check_choice = validate.check_choice


def check_hidden(name: str, value: Any) -> list[int]:
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        value = [int(value)]
    if not isinstance(value, (list, tuple)) or not all(
        isinstance(v, (int, np.integer)) and not isinstance(v, bool) and v > 0 for v in value
    ):
        raise ConfigError(
            f"{name} must be a list of positive layer sizes like [64, 64], got {value!r}."
        )
    return [int(v) for v in value]


def space_text(space: Any) -> str:
    return str(space)


def discrete_actions(env: Any, algo: str, suggestion: str = "sac or ppo") -> int:
    """The number of actions of a Discrete action space, or a one-sentence error."""
    from gymnasium import spaces

    space = single_action_space(env)
    if not isinstance(space, spaces.Discrete):
        raise ConfigError(
            f"{algo} needs a Discrete action space; {env_id(env)} has {space}. For continuous "
            f"actions use {suggestion}."
        )
    if int(space.start) != 0:
        raise ConfigError(
            f"{algo} needs actions numbered from 0; {env_id(env)} has {space} (start "
            f"{int(space.start)}); wrap it to shift the actions."
        )
    return int(space.n)


def single_action_space(env: Any) -> Any:
    return getattr(env, "single_action_space", None) or env.action_space


def single_observation_space(env: Any) -> Any:
    return getattr(env, "single_observation_space", None) or env.observation_space


def env_id(env: Any) -> str:
    spec = getattr(env, "spec", None)
    return str(spec.id) if spec is not None and spec.id else type(env).__name__


# ---------------------------------------------------------------------- observations
class ObsPacker:
    """Flatten observations of any supported space into rows of one array, and back.

    A Box keeps its dtype (uint8 frames stay uint8) and shape; a Discrete is one
    integer column; Dict and Tuple spaces concatenate their leaves (Dict keys in
    sorted order). Packed storage dtype is uint8 when every leaf fits uint8
    (images and small Discretes), else float32.

    >>> from gymnasium import spaces
    >>> p = ObsPacker(spaces.Dict({"pos": spaces.Box(-1, 1, (2,)), "room": spaces.Discrete(3)}))
    >>> rows = p.pack({"pos": np.array([[0.5, -0.5]]), "room": np.array([2])})
    >>> rows.tolist(), p.width
    ([[0.5, -0.5, 2.0]], 3)
    >>> {k: v.tolist() for k, v in p.unpack_numpy(rows).items()}
    {'pos': [[0.5, -0.5]], 'room': [2]}
    """

    def __init__(self, space: Any) -> None:
        from gymnasium import spaces

        self.space = space
        self.leaves: list[tuple[tuple[Any, ...], Any, tuple[int, ...], np.dtype[Any]]] = []

        def walk(sp: Any, path: tuple[Any, ...]) -> None:
            if isinstance(sp, spaces.Dict):
                for k in sorted(sp.spaces):
                    walk(sp.spaces[k], (*path, k))
            elif isinstance(sp, spaces.Tuple):
                for i, s in enumerate(sp.spaces):
                    walk(s, (*path, i))
            elif isinstance(sp, spaces.Box):
                self.leaves.append((path, sp, tuple(sp.shape), np.dtype(sp.dtype)))
            elif isinstance(sp, spaces.Discrete):
                self.leaves.append((path, sp, (), np.dtype(np.int64)))
            elif isinstance(sp, (spaces.MultiDiscrete, spaces.MultiBinary)):
                self.leaves.append((path, sp, tuple(sp.shape), np.dtype(np.int64)))
            else:
                raise ConfigError(
                    f"observations of type {type(sp).__name__} ({sp}) are not supported by "
                    "tdlab's deep agents; they take Box, Discrete, MultiDiscrete, MultiBinary, "
                    "and Dict or Tuple spaces of those."
                )

        walk(space, ())
        self.sizes = [int(np.prod(shape)) if shape else 1 for _, _, shape, _ in self.leaves]
        self.offsets = np.concatenate([[0], np.cumsum(self.sizes)]).astype(int)
        self.width = int(self.offsets[-1])
        self.structured = not (len(self.leaves) == 1 and self.leaves[0][0] == ())

        def fits_uint8(sp: Any, dtype: np.dtype[Any]) -> bool:
            if isinstance(sp, spaces.Box):
                return dtype == np.uint8
            if isinstance(sp, spaces.Discrete):
                return int(sp.start) >= 0 and int(sp.start + sp.n) <= 256
            if isinstance(sp, spaces.MultiBinary):
                return True
            return bool(np.all(np.asarray(sp.nvec) <= 256))

        self.dtype = (
            np.dtype(np.uint8)
            if all(fits_uint8(sp, dt) for _, sp, _, dt in self.leaves)
            else np.dtype(np.float32)
        )
        # A single Box leaf is stored in its own shape (no flatten/reshape per batch).
        if not self.structured and self.leaves[0][2]:
            self.shape: tuple[int, ...] = self.leaves[0][2]
            self.dtype = (
                self.leaves[0][3] if self.leaves[0][3] == np.uint8 else np.dtype(np.float32)
            )
        else:
            self.shape = (self.width,)

    def _leaf(self, obs: Any, path: tuple[Any, ...]) -> np.ndarray:
        for k in path:
            obs = obs[k]
        return np.asarray(obs)

    def pack(self, obs: Any) -> np.ndarray:
        """A batch of observations (leading axis ``B``) as a ``(B, *shape)`` array."""
        if not self.structured:
            a = np.asarray(obs)
            if a.dtype != self.dtype:
                a = a.astype(self.dtype)
            return a.reshape(a.shape[0], *self.shape)
        parts = [self._leaf(obs, path) for path, *_ in self.leaves]
        B = parts[0].shape[0]
        out = np.empty((B, self.width), dtype=self.dtype)
        for part, lo, hi in zip(parts, self.offsets[:-1], self.offsets[1:], strict=True):
            out[:, lo:hi] = part.reshape(B, -1)
        return out

    def unpack_numpy(self, rows: np.ndarray) -> Any:
        """Packed rows back to the space's structure (numpy arrays with a batch axis)."""
        if not self.structured:
            return rows
        B = rows.shape[0]
        flat: dict[tuple[Any, ...], np.ndarray] = {}
        for (path, _, shape, dtype), lo, hi in zip(
            self.leaves, self.offsets[:-1], self.offsets[1:], strict=True
        ):
            flat[path] = rows[:, lo:hi].reshape(B, *shape).astype(dtype, copy=False)
        return _nest(self.space, (), flat)

    def to_tensor(self, rows: np.ndarray, device: Any) -> Any:
        """Packed rows as the tensors (or dict/tuple of tensors) the encoder takes."""
        torch = require_torch()
        if not self.structured:
            t = torch.from_numpy(np.ascontiguousarray(rows))
            if t.dtype == torch.float64:
                t = t.float()
            return t if str(device) == "cpu" else t.to(device, non_blocking=True)

        def conv(a: np.ndarray) -> Any:
            t = torch.from_numpy(np.ascontiguousarray(a))
            if t.dtype == torch.float64:
                t = t.float()
            return t.to(device, non_blocking=True)

        tree = self.unpack_numpy(rows)
        return _map_tree(tree, conv)


def _nest(space: Any, path: tuple[Any, ...], flat: dict[tuple[Any, ...], np.ndarray]) -> Any:
    from gymnasium import spaces

    if isinstance(space, spaces.Dict):
        return {k: _nest(space.spaces[k], (*path, k), flat) for k in space.spaces}
    if isinstance(space, spaces.Tuple):
        return tuple(_nest(s, (*path, i), flat) for i, s in enumerate(space.spaces))
    return flat[path]


def _map_tree(tree: Any, fn: Callable[[np.ndarray], Any]) -> Any:
    if isinstance(tree, dict):
        return {k: _map_tree(v, fn) for k, v in tree.items()}
    if isinstance(tree, tuple):
        return tuple(_map_tree(v, fn) for v in tree)
    return fn(tree)


# ---------------------------------------------------------------------- the vector env loop
def make_vector_env(env: Any, num_envs: int, vectorization: str = "sync") -> Any:
    """``num_envs`` copies of ``env`` as a Gymnasium vector env with same-step autoreset.

    Copies are made from the env's spec (its id and kwargs), so a tdlab env
    with ``--set env.key=value`` kwargs is copied with them. A VectorEnv is taken
    as it is (it must use same-step autoreset).
    """
    from gymnasium.vector import AsyncVectorEnv, AutoresetMode, SyncVectorEnv, VectorEnv

    if isinstance(env, VectorEnv):
        mode = env.metadata.get("autoreset_mode")
        if mode is not None and mode != AutoresetMode.SAME_STEP:
            raise ConfigError(
                f"deep agents take vector envs with autoreset_mode=SAME_STEP; this one uses "
                f"{mode}; build it with autoreset_mode=gymnasium.vector.AutoresetMode.SAME_STEP."
            )
        return env
    if num_envs == 1 and vectorization == "sync":
        fns: list[Callable[[], Any]] = [lambda: env]  # the env itself, wrappers and all
    else:
        fns = [lambda: _copy_env(env) for _ in range(num_envs)]
    if vectorization == "async":
        return AsyncVectorEnv(fns, autoreset_mode=AutoresetMode.SAME_STEP)
    return SyncVectorEnv(fns, autoreset_mode=AutoresetMode.SAME_STEP)


def _copy_env(env: Any) -> Any:
    """A new env like ``env``: made again from its spec, or else a deep copy."""
    import copy

    import gymnasium as gym

    from tdlab.envs.engine_log import is_mujoco_spec, route_mujoco_warnings

    spec = getattr(env, "spec", None)
    if spec is not None:
        if is_mujoco_spec(spec):  # also in an async worker process
            route_mujoco_warnings()
        try:
            return gym.make(spec)
        except Exception:  # a spec that cannot be remade (wrappers added by hand)
            pass
    return copy.deepcopy(env)


class EpisodeBooks:
    """The counters every runner keeps, and their part of a checkpoint.

    ``steps`` (env steps), ``episodes`` (finished, shape ``(1,)``) and ``log``
    (the :class:`~tdlab.episodes.EpisodeLog`). Loading clears ``obs``:
    episodes in flight are not saved, so the envs are reset on the next learn.
    """

    steps: int
    episodes: np.ndarray
    log: EpisodeLog
    obs: Any

    def recent_return(self, k: int = 20) -> float | None:
        a = self.log.array()
        return None if a.shape[0] == 0 else float(np.mean(a[-k:, 3]))

    def state_dict(self) -> dict[str, Any]:
        return {
            "steps": self.steps,
            "episodes": self.episodes.copy(),
            "log": self.log.array().copy(),
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        self.steps = int(d["steps"])
        self.episodes = np.asarray(d["episodes"], dtype=np.int64).reshape(1).copy()
        self.log = EpisodeLog()
        self.log.append(np.asarray(d["log"], dtype=float).reshape(-1, 6))
        self.obs = None


class VecRunner(EpisodeBooks):
    """Steps a vector env for a learner and keeps the episode books.

    Attributes:
        venv: the vector env; ``n`` its number of copies.
        obs: the current observations, packed (``(n, *packer.shape)``).
        mask: the current legal-action masks ``(n, A)`` (all True without ``info["action_mask"]``).
        steps: env steps so far, counted per env transition (``n`` per vector step).
        episodes: finished episodes, shape ``(1,)`` (all envs are one run).
        log: the finished episodes (rows: run, episode, step, return, length, wall_s).
    """

    def __init__(
        self,
        env: Any,
        num_envs: int,
        seed: int,
        vectorization: str = "sync",
        n_actions: int | None = None,
    ) -> None:
        self.seed = int(seed)
        self.venv = make_vector_env(env, num_envs, vectorization)
        self.n = int(self.venv.num_envs)
        self.packer = ObsPacker(self.venv.single_observation_space)
        self.n_actions = n_actions
        self.steps = 0
        self.episodes = np.zeros(1, dtype=np.int64)
        self.log = EpisodeLog()
        self.ep_return = np.zeros(self.n)
        self.ep_length = np.zeros(self.n, dtype=np.int64)
        self.obs: np.ndarray | None = None
        self.mask: np.ndarray | None = None
        self.has_mask = False
        self._check_obs = self.packer.dtype != np.uint8
        self.wall0 = time.perf_counter()

    def reset(self) -> np.ndarray:
        """Reset every env with seeds derived from ``(seed, steps)``; drops episodes in flight."""
        ss = np.random.SeedSequence([self.seed, 0xE5E7, self.steps])
        seeds = [int(s) for s in ss.generate_state(self.n, dtype=np.uint32)]
        obs, info = self.venv.reset(seed=seeds)
        self.obs = self.packer.pack(obs)
        self.mask = self._mask(info)
        self.ep_return[:] = 0.0
        self.ep_length[:] = 0
        self._guard_obs(self.obs, "observation (from reset)")
        return self.obs

    def _mask(self, info: dict[str, Any]) -> np.ndarray | None:
        m = info.get("action_mask")
        if m is None:
            return None
        self.has_mask = True
        m = np.asarray(m).astype(bool).reshape(self.n, -1)
        return m

    def _guard_obs(self, obs: np.ndarray, what: str) -> None:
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
            ``(obs, reward, terminated, truncated, real_next_obs, next_mask, rows)``:
            the observations to act on next (reset ones where episodes ended), the
            transition's reward and flags, the real next observations (final ones where
            episodes ended), their action masks (None without masks) and the rows of
            the episodes that finished.
        """
        assert self.obs is not None
        obs, reward, term, trunc, info = self.venv.step(actions)
        reward = np.asarray(reward, dtype=np.float64)
        term = np.asarray(term, dtype=bool)
        trunc = np.asarray(trunc, dtype=bool) & ~term
        self.steps += self.n
        if not np.isfinite(reward).all():
            env = int(np.flatnonzero(~np.isfinite(reward))[0])
            raise NonFiniteError("reward", self.steps, f"env {env}: {reward[env]!r}")
        packed = self.packer.pack(obs)
        self._guard_obs(packed, "observation")
        mask = self._mask(info)
        done = term | trunc
        real_next = packed
        next_mask = mask
        rows = _NO_ROWS
        self.ep_return += reward
        self.ep_length += 1
        if done.any():
            idx = np.flatnonzero(done)
            final = info["final_obs"]
            real_next = packed.copy()
            finals = self.packer.pack(_stack_final(final, idx, self.venv.single_observation_space))
            self._guard_obs_rows(finals)
            real_next[idx] = finals
            if mask is not None:
                next_mask = mask.copy()
                finfo = info.get("final_info", {})
                fm = finfo.get("action_mask") if isinstance(finfo, dict) else None
                if fm is not None:
                    fm = np.asarray(fm).astype(bool).reshape(self.n, -1)
                    next_mask[idx] = fm[idx]
            now = time.perf_counter() - train_wall0
            k = idx.size
            rows = np.column_stack(
                [
                    np.zeros(k),
                    self.episodes[0] + np.arange(k),
                    np.full(k, self.steps),
                    self.ep_return[idx],
                    self.ep_length[idx],
                    np.full(k, now),
                ]
            )
            self.log.append(rows)
            self.episodes[0] += k
            self.ep_return[idx] = 0.0
            self.ep_length[idx] = 0
        self.obs = packed
        self.mask = mask
        return packed, reward, term, trunc, real_next, next_mask, rows

    def _guard_obs_rows(self, rows: np.ndarray) -> None:
        if self._check_obs and not np.isfinite(rows).all():
            raise NonFiniteError("observation (final)", self.steps)

    def close(self) -> None:
        self.venv.close()


_NO_ROWS = np.zeros((0, 6))


def _stack_final(final: Any, idx: np.ndarray, space: Any) -> Any:
    """The final observations of envs ``idx`` (an object array, or a dict of them) stacked."""
    if isinstance(final, dict):
        return {k: _stack_final(final[k], idx, space[k]) for k in final}
    if isinstance(final, tuple):
        return tuple(_stack_final(f, idx, space[i]) for i, f in enumerate(final))
    items = [final[i] for i in idx]
    if items and isinstance(items[0], dict):
        return {k: np.stack([it[k] for it in items]) for k in items[0]}
    if items and isinstance(items[0], tuple):
        return tuple(np.stack([it[j] for it in items]) for j in range(len(items[0])))
    return np.stack([np.asarray(x) for x in items])


def drive(
    agent: Any,
    total_steps: int | None,
    episodes: int | None,
    callback: Callable[[Any, np.ndarray], bool | None] | None,
    step: Callable[[float], np.ndarray],
    on_reset: Callable[[], None] | None = None,
    finish: Callable[[], None] | None = None,
) -> Any:
    """The ``learn`` loop every deep agent shares: step until a total is reached.

    Args:
        agent: has ``runner`` (a :class:`VecRunner`), ``horizon``, ``set_horizon``
            and ``train_seconds``.
        total_steps: train until this many env steps in all (sets the horizon
            if none was set), or
        episodes: until this many finished episodes in all.
        callback: ``callback(agent, rows)`` after every vector step that finished
            episodes (rows as in metrics.csv) and once at the end with empty rows;
            returning False stops after that step, and the next call continues.
        step: ``step(wall0) -> rows``, one vector step of the agent (acting,
            storing, learning); ``wall0`` is the perf-counter origin of wall_s.
        on_reset: called after the envs are reset (the first call, or after a resume).
        finish: called once the loop ends (before the time is booked).
    """
    if (total_steps is None) == (episodes is None):
        raise ConfigError("learn needs exactly one of total_steps or episodes.")
    if total_steps is not None:
        check_positive("total_steps", total_steps, integer=True)
        if agent.horizon is None:
            agent.set_horizon(total_steps)
    else:
        check_positive("episodes", episodes, integer=True)
    runner = agent.runner
    t_start = time.perf_counter()
    wall0 = t_start - agent.train_seconds
    if runner.obs is None:
        runner.reset()
        if on_reset is not None:
            on_reset()
    try:
        while True:
            if total_steps is not None and runner.steps >= total_steps:
                break
            if episodes is not None and int(runner.episodes[0]) >= episodes:
                break
            rows = step(wall0)
            if callback is not None and rows.size and callback(agent, rows) is False:
                break
        if finish is not None:
            finish()
    finally:
        agent.train_seconds += time.perf_counter() - t_start
    if callback is not None:
        callback(agent, np.zeros((0, 6)))
    return agent


# ---------------------------------------------------------------------- torch state
def set_torch_threads(n: int | None) -> None:
    """Use ``n`` intra-op threads (None leaves torch's default)."""
    if n is not None:
        torch = require_torch()
        if torch.get_num_threads() != n:
            torch.set_num_threads(int(n))


def resolve_device(name: str) -> Any:
    """A torch device from ``"cpu"``, ``"cuda"``, ``"cuda:1"``, ``"mps"`` or ``"auto"``."""
    torch = require_torch()
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    try:
        dev = torch.device(name)
    except (RuntimeError, TypeError) as e:
        raise ConfigError(
            f"device must be 'cpu', 'cuda', 'cuda:N', 'mps' or 'auto', got {name!r}."
        ) from e
    if dev.type == "cuda" and not torch.cuda.is_available():
        raise ConfigError(
            f"device {name!r} was asked for but this torch has no CUDA device "
            f"(torch {torch.__version__}); use device='cpu'."
        )
    if dev.type == "mps" and not torch.backends.mps.is_available():
        raise ConfigError(f"device {name!r} was asked for but MPS is not available; use 'cpu'.")
    return dev


def adam(params: Any, lr: float, device: Any, eps: float = 1e-8) -> Any:
    """Adam, with the fused kernel where torch has one for the device (about 2x faster per
    step for small networks on a CPU; the same algorithm)."""
    torch = require_torch()
    params = list(params)
    try:
        return torch.optim.Adam(params, lr=lr, eps=eps, fused=True)
    except (RuntimeError, TypeError, ValueError):  # no fused kernel for this device/dtype
        return torch.optim.Adam(params, lr=lr, eps=eps)


def module_bytes(modules: dict[str, Any]) -> np.ndarray:
    """The weights of named modules as safetensors bytes (a uint8 array)."""
    from safetensors.torch import save

    tensors = {
        f"{name}.{k}": v.detach().cpu().contiguous()
        for name, m in modules.items()
        for k, v in m.state_dict().items()
    }
    return np.frombuffer(save(tensors), dtype=np.uint8).copy()


def load_module_bytes(data: np.ndarray, modules: dict[str, Any], what: str = "checkpoint") -> None:
    """Load safetensors bytes from :func:`module_bytes` into the named modules (strictly)."""
    from safetensors.torch import load

    try:
        tensors = load(np.asarray(data, dtype=np.uint8).tobytes())
    except Exception as e:  # safetensors raises its own error types for bad bytes
        raise ConfigError(f"the network weights in the {what} cannot be read ({e}).") from e
    for name, m in modules.items():
        prefix = name + "."
        sd = {k[len(prefix) :]: v for k, v in tensors.items() if k.startswith(prefix)}
        try:
            m.load_state_dict(sd, strict=True)
        except RuntimeError as e:
            first = str(e).strip().splitlines()[0]
            raise ConfigError(
                f"the {what}'s weights for {name!r} do not fit this network ({first}); was it "
                "trained with other network settings?"
            ) from e


def optimizer_state(opt: Any) -> dict[str, Any]:
    """An optimizer's state dict as numpy arrays and JSON-able values."""
    sd = opt.state_dict()
    state = {
        str(k): {
            n: (v.detach().cpu().numpy().copy() if hasattr(v, "detach") else v)
            for n, v in s.items()
        }
        for k, s in sd["state"].items()
    }
    groups = [
        {k: (list(v) if isinstance(v, tuple) else v) for k, v in g.items()}
        for g in sd["param_groups"]
    ]
    return {"state": state, "param_groups": groups}


def load_optimizer_state(opt: Any, d: dict[str, Any]) -> None:
    torch = require_torch()
    ref = opt.state_dict()
    groups = []
    for g, ref_g in zip(d["param_groups"], ref["param_groups"], strict=True):
        g = dict(g)
        for k, v in ref_g.items():
            if isinstance(v, tuple) and k in g:
                g[k] = tuple(g[k])
        groups.append(g)
    state = {
        int(k): {
            n: (torch.tensor(np.asarray(v)) if isinstance(v, np.ndarray) else v)
            for n, v in s.items()
        }
        for k, s in d["state"].items()
    }
    try:
        opt.load_state_dict({"state": state, "param_groups": groups})
    except (ValueError, KeyError) as e:
        raise ConfigError(f"the checkpoint's optimizer state does not fit ({e}).") from e


def torch_rng_state(gen: Any) -> np.ndarray:
    return gen.get_state().numpy().copy()


def set_torch_rng_state(gen: Any, state: Any) -> None:
    torch = require_torch()
    gen.set_state(torch.from_numpy(np.asarray(state, dtype=np.uint8).copy()))


def config_dict(config: Any) -> dict[str, Any]:
    return dataclasses.asdict(config)


def check_algo(d: dict[str, Any], name: str) -> None:
    """Raise one sentence if a state dict belongs to another algorithm."""
    got = d.get("algo") if isinstance(d, dict) else None
    if got != name:
        raise ConfigError(
            f"this checkpoint is of {got!r}, not {name!r}; load it with the algorithm that "
            f"wrote it (its run directory's config.toml names it)."
        )


def linear_schedule(start: float, end: float, fraction: float, progress: float) -> float:
    """``start`` moving linearly to ``end`` over the first ``fraction`` of training, then flat."""
    if fraction <= 0:
        return end
    t = min(1.0, max(0.0, progress) / fraction)
    return start + t * (end - start)
