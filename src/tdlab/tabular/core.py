"""The machinery every tabular learner shares: batched envs, the step loop, logs, state.

A tabular learner runs ``R`` independent runs at once. Its tables carry a
leading run axis (``Q`` has shape ``(R, S, A)``) and every update is one numpy
expression over the runs, so a 2,000-run textbook experiment costs about as
many Python steps as a single run.

Two env batches feed it the same way (``reset(idx)``, ``step(actions)``):

* :class:`ModelBatch` samples all ``R`` copies from the env's exact
  :class:`~tdlab.mdp.FiniteMDP` with one vectorized draw per step (used
  whenever the env publishes its model);
* :class:`GymBatch` steps ``R`` ordinary Gymnasium envs one after another
  (any env with a finite observation space: ``Discrete``, or ``Tuple``,
  ``Dict``, ``MultiDiscrete`` and ``MultiBinary`` of finite parts, numbered by
  :class:`~tdlab.envs.spaces.FiniteIndex`; Blackjack's ``(13, 2, 1)`` is state 291).

Both honour the env's ``TimeLimit``: hitting it sets ``truncated`` (the learner
bootstraps), reaching a terminal state sets ``terminated`` (it does not).

An algorithm plugs into :class:`TabularAgent` through three hooks:

* ``start(idx, s) -> a``: first actions of new episodes of runs ``idx``;
* ``step(s, a, r, s2, terminated, truncated, active) -> a2``: learn from one
  transition of every run (only where ``active``) and return the next actions;
* ``end(idx)``: episodes of runs ``idx`` just ended (Monte Carlo updates, trace resets).

An algorithm may also define ``start_states(idx) -> states`` to pick the start
states of new episodes itself (Monte Carlo with exploring starts; it needs the
model batch, which can put a run in any state).

A *compiled* algorithm (``compiled = True``: the one-step TD control family)
draws its random numbers through :attr:`TabularAgent.kernel_rng`, and on a
model batch it also defines ``model_chunk(model, env_rng, chunk)``, which runs
the whole loop above (sampling, learning, episode bookkeeping, resets) for a
chunk of steps in one call of a numba kernel (:mod:`tdlab.tabular.kernels`).
Python keeps the chunk boundaries: the step or episode target, and with a
callback one chunk per step that finished episodes, so the callback sees
exactly what it sees on the Python loop. The kernels draw NumPy's own PCG64
streams of the agent's and the batch's Generators, so the numbers, the
checkpoints and a resume are the same whichever loop ran.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any, ClassVar, Protocol

import numpy as np

from tdlab.envs.base import env_name
from tdlab.episodes import EpisodeLog
from tdlab.errors import ConfigError
from tdlab.mdp.finite import FiniteMDP, sample_start, sample_transitions
from tdlab.validate import check_gamma, check_positive_int


# ---------------------------------------------------------------------- env batches
def env_default_gamma(env: Any) -> float | None:
    """The textbook gamma an env declares, or tdlab knows for it (Blackjack: 1), if any."""
    from tdlab.mdp.convert import known_default_gamma

    g = getattr(getattr(env, "unwrapped", env), "default_gamma", None)
    if g is None:
        g = known_default_gamma(env)
    return None if g is None else float(g)


def time_limit(env: Any) -> int | None:
    """``max_episode_steps`` of the env's spec (Gymnasium's TimeLimit), if any."""
    spec = getattr(env, "spec", None)
    steps = getattr(spec, "max_episode_steps", None)
    return None if steps is None else int(steps)


class ModelBatch:
    """``R`` copies of a finite MDP, stepped together by one vectorized sampler.

    Args:
        mdp: the exact model.
        runs: number of copies ``R``.
        rng: source of all randomness of the batch.
        max_steps: episode length at which episodes are truncated (a TimeLimit).
    """

    def __init__(
        self, mdp: FiniteMDP, runs: int, rng: np.random.Generator, max_steps: int | None = None
    ) -> None:
        self.mdp = mdp
        self.runs = runs
        self.rng = rng
        self.max_steps = max_steps
        self.num_states = mdp.num_states
        self.num_actions = mdp.num_actions
        self.s = np.zeros(runs, dtype=np.int64)
        self.t = np.zeros(runs, dtype=np.int64)

    def reset(self, idx: np.ndarray, states: np.ndarray | None = None) -> np.ndarray:
        """Start new episodes for runs ``idx`` (optionally in given states); returns their states."""
        idx = np.asarray(idx, dtype=np.int64)
        if states is None:
            states = sample_start(self.mdp, self.rng, idx.size)
        self.s[idx] = states
        self.t[idx] = 0
        return self.s[idx].copy()

    def step(
        self, actions: np.ndarray, active: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Step every run (or only the ``active`` ones: the others stay put, reward 0)."""
        if active is None or active.all():
            s2, r = sample_transitions(self.mdp, self.s, actions, self.rng)
            self.t += 1
        else:
            s2 = self.s.copy()
            r = np.zeros(self.runs)
            s2[active], r[active] = sample_transitions(
                self.mdp, self.s[active], actions[active], self.rng
            )
            self.t += active
        self.s = s2
        terminated = self.mdp.terminal[s2]
        truncated = (
            ~terminated & (self.t >= self.max_steps)
            if self.max_steps
            else np.zeros(self.runs, bool)
        )
        if active is not None:
            terminated &= active
            truncated &= active
        return s2.copy(), r, terminated, truncated

    @property
    def can_choose_start(self) -> bool:
        return True

    def state_dict(self) -> dict[str, Any]:
        return {"s": self.s.copy(), "t": self.t.copy(), "rng": self.rng.bit_generator.state}

    def load_state_dict(self, d: dict[str, Any]) -> None:
        self.s = np.asarray(d["s"], dtype=np.int64).copy()
        self.t = np.asarray(d["t"], dtype=np.int64).copy()
        self.rng.bit_generator.state = d["rng"]


class GymBatch:
    """``R`` Gymnasium envs with finite observations, stepped one after another.

    Each env is seeded once from the run's seed and then reset without a seed,
    so every run is an ordinary Gymnasium run. Observations become state
    indices through :class:`~tdlab.envs.spaces.FiniteIndex`. For a flattened
    (non-``Discrete``) space one more index, ``index.size``, stands for "the
    episode is over": such an env's last observation may repeat a live state
    (Blackjack shows the unchanged hand after a stick), and the learners treat
    the state a step terminates in as worth 0, which must not be a live one.
    """

    def __init__(self, make_env: Callable[[], Any], runs: int, seeds: list[int]) -> None:
        self.envs = [make_env() for _ in range(runs)]
        env = self.envs[0]
        self.index = observation_index(env)
        self.action_count = action_count(env)
        self.runs = runs
        self.end_state = None if self.index.discrete else self.index.size
        self.num_states = self.index.size + (0 if self.index.discrete else 1)
        self.num_actions = self.action_count
        self.seeds = list(seeds)
        self.seeded = np.zeros(runs, dtype=bool)
        self.s = np.zeros(runs, dtype=np.int64)

    def reset(self, idx: np.ndarray, states: np.ndarray | None = None) -> np.ndarray:
        if states is not None:
            raise ConfigError(
                "starting episodes in chosen states (exploring starts, start_state) needs the "
                "env's exact model; this batch steps Gymnasium envs (no model, or batched=False)."
            )
        out = []
        for i in np.asarray(idx, dtype=np.int64):
            seed = None if self.seeded[i] else int(self.seeds[i])
            obs, _ = self.envs[i].reset(seed=seed)
            self.seeded[i] = True
            self.s[i] = self.index.index(obs)
            out.append(int(self.s[i]))
        return np.asarray(out, dtype=np.int64)

    def step(
        self, actions: np.ndarray, active: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Step every env (or only the ``active`` ones: the others stay put, reward 0)."""
        R = self.runs
        s2 = self.s.copy()
        r = np.zeros(R)
        term = np.zeros(R, dtype=bool)
        trunc = np.zeros(R, dtype=bool)
        for i, env in enumerate(self.envs):
            if active is not None and not active[i]:
                continue
            obs, rew, te, tr, _ = env.step(int(actions[i]))
            s2[i], r[i], term[i], trunc[i] = (
                self.end_state if te and self.end_state is not None else self.index.index(obs),
                float(rew),
                bool(te),
                bool(tr) and not bool(te),
            )
        self.s = s2.copy()
        return s2, r, term, trunc

    @property
    def can_choose_start(self) -> bool:
        return False

    def state_dict(self) -> dict[str, Any]:
        envs = []
        for env in self.envs:
            base = env.unwrapped
            if not hasattr(base, "s"):
                raise ConfigError(
                    f"{env_name(env)} keeps state tdlab cannot save, so a run on it cannot be checkpointed mid-episode."
                )
            envs.append(
                {
                    "s": int(base.s),
                    "rng": base.np_random.bit_generator.state,
                    "elapsed": _elapsed(env),
                }
            )
        return {"s": self.s.copy(), "seeded": self.seeded.copy(), "envs": envs}

    def load_state_dict(self, d: dict[str, Any]) -> None:
        self.s = np.asarray(d["s"], dtype=np.int64).copy()
        self.seeded = np.asarray(d["seeded"], dtype=bool).copy()
        for env, e in zip(self.envs, d["envs"], strict=True):
            env.reset(seed=0)  # make the env usable, then overwrite its state
            env.unwrapped.s = int(e["s"])
            env.unwrapped.np_random.bit_generator.state = e["rng"]
            _set_elapsed(env, e["elapsed"])


def observation_index(env: Any) -> Any:
    """The :class:`~tdlab.envs.spaces.FiniteIndex` of ``env``'s observations, or one clear error."""
    from tdlab.envs.spaces import FiniteIndex

    space = env.observation_space
    try:
        return FiniteIndex(space)
    except ConfigError as e:
        if "too many" in str(e):
            raise
        raise ConfigError(
            f"tabular methods need a Discrete observation space or another finite one "
            f"(MultiDiscrete, MultiBinary, or a Tuple or Dict of finite spaces); "
            f"{env_name(env)} has {space}. For continuous observations use a deep agent "
            f"(dqn or ppo; `tdlab algos` lists the spaces each takes), or discretize them "
            f"into a Discrete space with a Gymnasium ObservationWrapper."
        ) from None


def action_count(env: Any) -> int:
    """Number of actions of ``env``'s ``Discrete`` action space, or one clear error."""
    from gymnasium import spaces

    space = env.action_space
    if not isinstance(space, spaces.Discrete) or int(space.start) != 0:
        raise ConfigError(
            f"tabular methods need a Discrete action space starting at 0; {env_name(env)} has "
            f"{space}. For Box or MultiDiscrete actions use a deep agent (ppo, a2c or sac)."
        )
    return int(space.n)


def _elapsed(env: Any) -> int | None:
    while hasattr(env, "env"):
        if hasattr(env, "_elapsed_steps"):
            return int(env._elapsed_steps)
        env = env.env
    return None


def _set_elapsed(env: Any, value: int | None) -> None:
    while hasattr(env, "env"):
        if hasattr(env, "_elapsed_steps") and value is not None:
            env._elapsed_steps = value
            return
        env = env.env


class EnvBatch(Protocol):
    runs: int
    num_states: int
    num_actions: int

    def reset(self, idx: np.ndarray, states: np.ndarray | None = None) -> np.ndarray: ...
    def step(
        self, actions: np.ndarray, active: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]: ...
    def state_dict(self) -> dict[str, Any]: ...
    def load_state_dict(self, d: dict[str, Any]) -> None: ...


def make_batch(
    env: Any, runs: int, seed: int, batched: bool | None = None
) -> tuple[EnvBatch, FiniteMDP | None]:
    """The fastest batch for ``env``: the model sampler when it has a model, else Gymnasium.

    Args:
        env: a Gymnasium env (its spec is used to make more copies on the Gymnasium path).
        runs: number of runs ``R``.
        seed: the experiment's seed; run seeds are derived with ``np.random.SeedSequence``.
        batched: force (True) or forbid (False) the model sampler; None picks.

    Returns:
        ``(batch, mdp)`` where ``mdp`` is the exact model or None.
    """
    from tdlab.errors import MDPError
    from tdlab.mdp import from_env

    mdp = None
    try:
        mdp = from_env(env, gamma=env_default_gamma(env) or 0.99)
    except MDPError:
        if batched:
            raise
    ss = np.random.SeedSequence(seed)
    if mdp is not None and batched is not False:
        return ModelBatch(mdp, runs, np.random.default_rng(ss.spawn(1)[0]), time_limit(env)), mdp
    seeds = [int(s.generate_state(1)[0]) for s in ss.spawn(runs)]
    spec = getattr(env, "spec", None)
    if spec is None:
        if runs != 1:
            raise ConfigError(
                "several runs on an env without a Gymnasium spec need an env id; pass an id or use runs=1."
            )
        batch = GymBatch(lambda: env, 1, seeds)
        return batch, mdp if mdp is not None and mdp.num_states == batch.num_states else None
    import gymnasium as gym

    batch = GymBatch(lambda: gym.make(spec), runs, seeds)
    # A model whose states are not the observations' indices cannot score this batch's tables.
    return batch, mdp if mdp is not None and mdp.num_states == batch.num_states else None


# ---------------------------------------------------------------------- config
@dataclasses.dataclass
class TabularConfig:
    """Hyperparameters shared by the tabular learners (textbook names).

    Attributes:
        gamma: discount factor in [0, 1]; None takes the env's textbook value
            (``default_gamma``), or 0.99 for envs that declare none.
        alpha: step size in (0, 1], a number or a schedule string
            (``"linear:0.5:0.05:1000"``, ``"exp:0.5:0.999:0.01"``).
        epsilon: exploration rate of epsilon-greedy in [0, 1], a number or schedule.
        schedule_unit: whether schedules count ``"episode"`` or ``"step"``.
        q_init: initial value of every table entry (optimism encourages exploration).
    """

    gamma: float | None = None
    alpha: float | str = 0.1
    epsilon: float | str = 0.1
    schedule_unit: str = "episode"
    q_init: float = 0.0

    #: True in subclasses where ``alpha = None`` is legal (it means sample averages).
    alpha_may_be_none: ClassVar[bool] = False

    def __post_init__(self) -> None:
        from tdlab.explore import parse_schedule

        self.gamma = check_gamma(self.gamma)
        if not (self.alpha is None and self.alpha_may_be_none):
            check_step_size("alpha", self.alpha)
        parse_schedule(self.epsilon, "epsilon", 0.0, 1.0)
        check_schedule_unit(self.schedule_unit)
        if not np.isfinite(self.q_init):
            raise ConfigError(f"q_init must be a finite number, got {self.q_init!r}.")


def _bounds(s: Any) -> list[float]:
    from tdlab.explore import _extremes

    return _extremes(s)


def check_step_size(name: str, spec: Any) -> Any:
    """Validate a step size (a number or schedule string) whose values lie in (0, 1]."""
    from tdlab.explore import parse_schedule

    sched = parse_schedule(spec, name)
    if min(_bounds(sched)) <= 0 or max(_bounds(sched)) > 1:
        raise ConfigError(f"{name} must lie in (0, 1], got {spec!r}.")
    return spec


def check_schedule_unit(unit: Any) -> str:
    if unit not in ("episode", "step"):
        raise ConfigError(f"schedule_unit must be 'episode' or 'step', got {unit!r}.")
    return str(unit)


# ---------------------------------------------------------------------- algorithm protocol
class Algorithm(Protocol):
    """What :class:`TabularAgent` needs from an update rule."""

    name: str
    config: Any

    def setup(self, agent: TabularAgent) -> None: ...
    def start(self, idx: np.ndarray, s: np.ndarray) -> np.ndarray: ...
    def step(
        self,
        s: np.ndarray,
        a: np.ndarray,
        r: np.ndarray,
        s2: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
        active: np.ndarray,
    ) -> np.ndarray: ...
    def end(self, idx: np.ndarray) -> None: ...
    def tables(self) -> dict[str, np.ndarray]: ...
    def load_tables(self, d: dict[str, np.ndarray]) -> None: ...
    def greedy_q(self) -> np.ndarray: ...


# ---------------------------------------------------------------------- the agent
class TabularAgent:
    """A tabular learner over ``R`` runs: the loop, the counters and the state.

    Use :func:`tdlab.make_agent` rather than building one directly.

    ``batch`` (an :class:`EnvBatch`) replaces the batch made from ``env``: the
    multi-agent learners make each agent of one env a run (:mod:`tdlab.marl.iql`).

    Attributes:
        batch: the env batch the runs step in.
        mdp: the env's exact model, or None.
        algo: the update rule.
        steps: transitions taken by each run so far (the same for all runs).
        episodes: finished episodes per run, shape ``(R,)``.
        log: the finished episodes.
    """

    def __init__(
        self,
        env: Any,
        algo: Algorithm,
        runs: int = 1,
        seed: int = 0,
        batched: bool | None = None,
        batch: EnvBatch | None = None,
    ) -> None:
        self.env = env
        self.runs = check_positive_int("runs", runs)
        self.seed = int(seed)
        if batch is None:
            self.batch, self.mdp = make_batch(env, self.runs, self.seed, batched)
        else:  # a batch of the caller's (tdlab.marl's agents of one env as runs)
            self.batch, self.mdp = batch, None
        self.num_states = self.batch.num_states
        self.num_actions = self.batch.num_actions
        cfg_gamma = getattr(algo.config, "gamma", None)
        self.gamma = float(cfg_gamma) if cfg_gamma is not None else (env_default_gamma(env) or 0.99)
        self.rng = np.random.default_rng(np.random.SeedSequence(self.seed).spawn(2)[1])
        self.algo = algo
        self.steps = 0
        self.episodes = np.zeros(self.runs, dtype=np.int64)
        self.ep_return = np.zeros(self.runs)
        self.ep_length = np.zeros(self.runs, dtype=np.int64)
        self.run_steps = np.zeros(self.runs, dtype=np.int64)
        self.log = EpisodeLog()
        self.train_seconds = 0.0
        self._s: np.ndarray | None = None
        self._a: np.ndarray | None = None
        self._obs_index: Any = None  # FiniteIndex of the observations, built when first needed
        # Live kernel copy of self.rng's state while compiled code draws from it (None:
        # the Generator is up to date). See kernel_rng and _sync_rng.
        self._krng: np.ndarray | None = None
        self._model: _ModelArrays | None = None
        algo.setup(self)

    @property
    def name(self) -> str:
        return self.algo.name

    @property
    def config(self) -> Any:
        return self.algo.config

    # -- schedules -------------------------------------------------------------
    def counter(self, unit: str) -> np.ndarray:
        """Per-run counter that schedules read: finished episodes or steps taken."""
        return (
            self.episodes.astype(float)
            if unit == "episode"
            else np.full(self.runs, float(self.steps))
        )

    # -- the kernels' RNG ---------------------------------------------------------
    @property
    def kernel_rng(self) -> np.ndarray:
        """The state of :attr:`rng` as the kernels advance it (``uint64[6]``, PCG64)."""
        if self._krng is None:
            from tdlab.tabular.kernels import rng_state

            self._krng = rng_state(self.rng)
        return self._krng

    def _sync_rng(self) -> None:
        """Write the kernels' copy of the RNG state back into :attr:`rng`."""
        if self._krng is not None:
            from tdlab.tabular.kernels import set_rng_state

            set_rng_state(self.rng, self._krng)
            self._krng = None

    # -- the loop --------------------------------------------------------------
    def learn(
        self,
        total_steps: int | None = None,
        episodes: int | None = None,
        callback: Callable[[TabularAgent, np.ndarray], bool | None] | None = None,
        until_step: int | None = None,
        until_count: int | None = None,
        callback_per_chunk: bool = False,
    ) -> TabularAgent:
        """Train until every run has ``episodes`` episodes, or ``total_steps`` steps.

        Both targets are totals (so a resumed agent trains up to the same
        target). With ``episodes``, a run that is done stops learning while
        the others finish. ``callback(agent, rows)`` is called after each step
        that finished episodes (rows as in :class:`EpisodeLog`) and when the
        loop ends (empty rows); returning False (or ``np.False_``; None goes on) stops
        the loop after that step.

        ``until_step`` and ``until_count`` pause the loop early, for a caller
        that evaluates or checkpoints there: on a model batch exactly when
        :attr:`steps` reaches ``until_step`` or the log holds ``until_count``
        episodes; on Gymnasium envs after the first step that finished
        episodes at or past them. With ``callback_per_chunk`` the compiled
        engine calls ``callback`` once per kernel call with all the episodes
        it finished (a progress bar needs no more), instead of after every
        step that finished one.
        """
        if (total_steps is None) == (episodes is None):
            raise ConfigError("learn needs exactly one of total_steps or episodes.")
        target_steps = (
            None if total_steps is None else check_positive_int("total_steps", total_steps)
        )
        target_eps = None if episodes is None else check_positive_int("episodes", episodes)
        if getattr(self.algo, "compiled", False) and isinstance(self.batch, ModelBatch):
            return self._learn_model(
                target_steps, target_eps, callback, until_step, until_count, callback_per_chunk
            )
        if until_step is not None or until_count is not None:
            callback = _pausing(callback, until_step, until_count)
        try:
            if getattr(self.algo, "compiled", False) and isinstance(self.batch, GymBatch):
                return self._learn_gym(target_steps, target_eps, callback)
            return self._learn_python(target_steps, target_eps, callback)
        finally:
            self._sync_rng()

    def _learn_python(
        self,
        target_steps: int | None,
        target_eps: int | None,
        callback: Callable[[TabularAgent, np.ndarray], bool | None] | None,
    ) -> TabularAgent:
        """The step loop in Python: the envs (or the numpy model sampler) step, the algorithm learns."""
        t_start = time.perf_counter()
        wall0 = t_start - self.train_seconds
        all_runs = np.arange(self.runs)
        all_active = np.ones(self.runs, dtype=bool)
        if self._s is None:
            s = self._reset(all_runs)
            self._s = s
            self._a = self.algo.start(all_runs, s)
        s, a = self._s, self._a
        assert a is not None
        stop = False
        while not stop:
            if target_steps is not None:
                if self.steps >= target_steps:
                    break
                active = all_active
                partial = False
            else:
                assert target_eps is not None  # exactly one of the two targets is set
                active = self.episodes < target_eps
                if not active.any():
                    break
                partial = not active.all()
            ensure_room = getattr(self.algo, "ensure_room", None)
            if ensure_room is not None:
                ensure_room()
            # Runs that reached their episode target wait at the start of their
            # next episode: no env step, no learning, no RNG drawn for them by the env.
            s2, r, term, trunc = self.batch.step(a, active if partial else None)
            a2 = self.algo.step(s, a, r, s2, term, trunc, active)
            if partial:
                a2 = np.where(active, a2, a)
            self.steps += 1
            self.run_steps += active
            self.ep_return += r
            self.ep_length += active
            done = term | trunc
            rows = np.zeros((0, 6))
            if done.any():
                idx = np.flatnonzero(done)
                fin = idx[active[idx]]
                if fin.size:
                    now = time.perf_counter() - wall0
                    rows = np.column_stack(
                        [
                            fin,
                            self.episodes[fin],
                            self.run_steps[fin],
                            self.ep_return[fin],
                            self.ep_length[fin],
                            np.full(fin.size, now),
                        ]
                    )
                    self.log.append(rows)
                    self.episodes[fin] += 1
                self.algo.end(idx)
                self.ep_return[idx] = 0.0
                self.ep_length[idx] = 0
                s2 = s2.copy()
                a2 = np.asarray(a2).copy()
                s2[idx] = self._reset(idx)
                a2[idx] = self.algo.start(idx, s2[idx])
            s, a = s2, a2
            self._s, self._a = s, a
            if callback is not None and rows.size:
                self._sync_rng()
                if _stops(callback(self, rows)):
                    stop = True
        self.train_seconds += time.perf_counter() - t_start
        self._sync_rng()
        if callback is not None:
            callback(self, np.zeros((0, 6)))
        return self

    def _learn_gym(
        self,
        target_steps: int | None,
        target_eps: int | None,
        callback: Callable[[TabularAgent, np.ndarray], bool | None] | None,
    ) -> TabularAgent:
        """The loop of :meth:`_learn_python` for a compiled algorithm on Gymnasium envs.

        The same steps and draws, with the per-step numpy bookkeeping cut to a
        few in-place operations: the env's own ``step`` should be the cost.
        """
        batch = self.batch
        assert isinstance(batch, GymBatch)
        R = self.runs
        t_start = time.perf_counter()
        wall0 = t_start - self.train_seconds
        if self._s is None:
            s0 = self._reset(np.arange(R))
            self._s = s0
            self._a = self.algo.start(np.arange(R), s0)
        s = np.array(self._s, dtype=np.int64)
        a = np.array(self._a, dtype=np.int64)
        s2, r = s.copy(), np.zeros(R)
        term, trunc = np.zeros(R, dtype=bool), np.zeros(R, dtype=bool)
        active = np.ones(R, dtype=bool)
        envs, index, end = batch.envs, batch.index, batch.end_state
        if R == 1:
            return self._learn_gym_single(s, a, target_steps, target_eps, callback, t_start)
        while True:
            partial = False
            if target_steps is not None:
                if self.steps >= target_steps:
                    break
            else:
                assert target_eps is not None
                np.less(self.episodes, target_eps, out=active)
                if not active.any():
                    break
                partial = not active.all()
            self.algo.ensure_room()  # type: ignore[attr-defined]
            any_done = False
            for i in range(R):
                if partial and not active[i]:  # waits at the start of its next episode
                    s2[i], r[i], term[i], trunc[i] = s[i], 0.0, False, False
                    continue
                obs, rew, te, tr, _ = envs[i].step(int(a[i]))
                s2[i] = end if te and end is not None else index.index(obs)
                r[i], term[i], trunc[i] = float(rew), bool(te), bool(tr) and not bool(te)
                any_done = any_done or bool(te) or bool(tr)
            batch.s[:] = s2
            a2 = self.algo.step(s, a, r, s2, term, trunc, active)
            if partial:
                a2 = np.where(active, a2, a)
            self.steps += 1
            self.run_steps += active
            self.ep_return += r
            self.ep_length += active
            rows = None
            s[:] = s2
            if any_done:
                idx = np.flatnonzero(term | trunc)
                now = time.perf_counter() - wall0
                rows = np.column_stack(
                    [
                        idx,
                        self.episodes[idx],
                        self.run_steps[idx],
                        self.ep_return[idx],
                        self.ep_length[idx],
                        np.full(idx.size, now),
                    ]
                ).astype(float)
                self.log.append(rows)
                self.episodes[idx] += 1
                self.algo.end(idx)
                self.ep_return[idx] = 0.0
                self.ep_length[idx] = 0
                s[idx] = self._reset(idx)
                a2[idx] = self.algo.start(idx, s[idx])
            a = a2
            self._s, self._a = s.copy(), a.copy()
            if callback is not None and rows is not None:
                self._sync_rng()
                if _stops(callback(self, rows)):
                    break
        self.train_seconds += time.perf_counter() - t_start
        self._sync_rng()
        if callback is not None:
            callback(self, np.zeros((0, 6)))
        return self

    def _learn_gym_single(
        self,
        s: np.ndarray,
        a: np.ndarray,
        target_steps: int | None,
        target_eps: int | None,
        callback: Callable[[TabularAgent, np.ndarray], bool | None] | None,
        t_start: float,
    ) -> TabularAgent:
        """:meth:`_learn_gym` for one run: the counters live in Python numbers between episodes."""
        batch = self.batch
        assert isinstance(batch, GymBatch)
        wall0 = t_start - self.train_seconds
        env, index, end = batch.envs[0], batch.index, batch.end_state
        algo = self.algo
        step_one = algo.single_stepper()  # type: ignore[attr-defined]
        room = getattr(type(algo.kstate), "room_kernel", None)  # type: ignore[attr-defined]
        has_end = getattr(type(algo.kstate), "end_kernel", None) is not None  # type: ignore[attr-defined]
        off = int(index.starts[0]) if index.discrete else None
        ret, length, run_steps = (
            float(self.ep_return[0]),
            int(self.ep_length[0]),
            int(self.run_steps[0]),
        )
        big = np.iinfo(np.int64).max
        step_goal = target_steps if target_steps is not None else big
        eps_goal = target_eps if target_eps is not None else big
        # Python numbers in the loop: a numpy scalar read or write costs more than the kernel call.
        aa, ss, steps, episodes = int(a[0]), int(s[0]), self.steps, int(self.episodes[0])
        try:
            while steps < step_goal and episodes < eps_goal:
                if room is not None and not room(algo.kstate):  # type: ignore[attr-defined]
                    algo.grow()  # type: ignore[attr-defined]
                    step_one = algo.single_stepper()  # type: ignore[attr-defined]
                obs, rew, te, tr, _ = env.step(aa)
                # A Discrete observation is its own index (less its start): no per-step call.
                s2 = (
                    end
                    if te and end is not None
                    else int(obs) - off
                    if off is not None
                    else index.index(obs)
                )
                rew = float(rew)
                aa = step_one(ss, aa, rew, s2, bool(te), bool(tr) and not bool(te))
                steps += 1
                run_steps += 1
                ret += rew
                length += 1
                ss = s2
                if te or tr:
                    s[0] = ss
                    rows = np.array(
                        [
                            [
                                0,
                                self.episodes[0],
                                run_steps,
                                ret,
                                length,
                                time.perf_counter() - wall0,
                            ]
                        ],
                        dtype=float,
                    )
                    self.log.append(rows)
                    episodes += 1
                    self.episodes[0] = episodes
                    ret, length = 0.0, 0
                    if has_end:
                        self.steps, self.run_steps[0] = steps, run_steps
                        algo.end(np.zeros(1, dtype=np.int64))
                    ss = s[0] = self._reset(np.zeros(1, dtype=np.int64))[0]
                    aa = int(self.algo.start(np.zeros(1, dtype=np.int64), s)[0])
                    if callback is not None:
                        self.steps, self.run_steps[0] = steps, run_steps
                        self.ep_return[0], self.ep_length[0] = ret, length
                        self._s, self._a = s.copy(), np.array([aa], dtype=np.int64)
                        self._sync_rng()
                        if _stops(callback(self, rows)):
                            break
                        step_one = algo.single_stepper()  # type: ignore[attr-defined]
        finally:
            s[0] = batch.s[0] = ss
            self.steps, self.run_steps[0] = steps, run_steps
            self.ep_return[0], self.ep_length[0] = ret, length
            self._s, self._a = s.copy(), np.array([aa], dtype=np.int64)
            self.train_seconds += time.perf_counter() - t_start
            self._sync_rng()
        if callback is not None:
            callback(self, np.zeros((0, 6)))
        return self

    def _learn_model(
        self,
        target_steps: int | None,
        target_eps: int | None,
        callback: Callable[[TabularAgent, np.ndarray], bool | None] | None,
        until_step: int | None = None,
        until_count: int | None = None,
        per_chunk: bool = False,
    ) -> TabularAgent:
        """The step loop of a compiled algorithm on a model batch: one kernel call per chunk."""
        from tdlab.errors import MDPError
        from tdlab.tabular.kernels import rng_state, set_rng_state

        batch = self.batch
        assert isinstance(batch, ModelBatch)
        t_start = time.perf_counter()
        wall0 = t_start - self.train_seconds
        if self._s is None:
            s = self._reset(np.arange(self.runs))
            self._a = self.algo.start(np.arange(self.runs), s)
        if self._model is None:
            self._model = _ModelArrays(batch)
        chunk = _Chunk(self.runs, np.ascontiguousarray(self._a, dtype=np.int64))
        per_episode_calls = callback is not None and not per_chunk
        chunk.target_eps = -1 if target_eps is None else target_eps
        env_rng = rng_state(batch.rng)
        self._model.s = batch.s = np.ascontiguousarray(batch.s, dtype=np.int64)
        self._model.t = batch.t = np.ascontiguousarray(batch.t, dtype=np.int64)

        def sync() -> None:
            set_rng_state(batch.rng, env_rng)
            self._sync_rng()
            self._s, self._a = batch.s.copy(), chunk.a.copy()

        try:
            while True:
                if target_steps is not None:
                    chunk.step_limit = target_steps - self.steps
                    if chunk.step_limit <= 0:
                        break
                else:
                    assert target_eps is not None
                    if not (self.episodes < target_eps).any():
                        break
                    chunk.step_limit = np.iinfo(np.int64).max // 2
                if until_step is not None:
                    if self.steps >= until_step:
                        break
                    chunk.step_limit = min(chunk.step_limit, until_step - self.steps)
                if per_chunk:  # a callback per chunk: keep chunks short enough for a progress bar
                    chunk.step_limit = min(chunk.step_limit, max(1, _Chunk.RUN_STEPS // self.runs))
                chunk.episode_limit = 1 if per_episode_calls else chunk.rows.shape[0]
                if until_count is not None:
                    if self.log.count >= until_count:
                        break
                    chunk.episode_limit = min(chunk.episode_limit, until_count - self.log.count)
                taken, n = self.algo.model_chunk(self._model, env_rng, chunk)  # type: ignore[attr-defined]
                self.steps += int(taken)
                if chunk.err[0] == 2:  # the algorithm's buffers are full: grow them, go on
                    chunk.err[0] = 0
                    self.algo.grow()  # type: ignore[attr-defined]
                elif chunk.err[0]:
                    raise MDPError(
                        f"cannot sample a transition from state {int(chunk.err[1])} under action "
                        f"{int(chunk.err[2])}: its row of P is empty (a terminal state)."
                    )
                rows = np.zeros((0, 6))
                if n:
                    rows = np.empty((n, 6))
                    rows[:, :5] = chunk.rows[:n]
                    rows[:, 5] = time.perf_counter() - wall0
                    self.log.append(rows)
                if callback is not None and n:
                    sync()
                    if _stops(callback(self, rows)):
                        break
        finally:
            sync()
            self.train_seconds += time.perf_counter() - t_start
        if callback is not None:
            callback(self, np.zeros((0, 6)))
        return self

    def _reset(self, idx: np.ndarray) -> np.ndarray:
        """Start new episodes of runs ``idx``, in states the algorithm picks if it wants to.

        An algorithm with a ``start_states(idx)`` method (exploring starts) chooses
        them; otherwise the env's start distribution does.
        """
        chooser = getattr(self.algo, "start_states", None)
        states = None if chooser is None else chooser(idx)
        return self.batch.reset(idx) if states is None else self.batch.reset(idx, states)

    # -- acting ----------------------------------------------------------------
    def greedy_policy(self) -> np.ndarray:
        """Greedy action per state and run, shape ``(R, S)``; ties to the lowest action."""
        return np.argmax(self.algo.greedy_q(), axis=-1)

    def act(self, obs: Any, deterministic: bool = True, run: int = 0) -> int:
        """The action of run ``run`` in state ``obs`` (greedy, or the behaviour policy)."""
        s = self.state_of(obs)
        if deterministic:
            return int(self.greedy_policy()[run, s])
        from tdlab.explore import epsilon_greedy

        self._sync_rng()
        Q = self.algo.greedy_q()[run, s][None]
        eps = getattr(self.algo, "current_epsilon", lambda: np.zeros(self.runs))()[run]
        return int(epsilon_greedy(Q, eps, self.rng)[0])

    def state_of(self, obs: Any) -> int:
        """The table row of an observation of the env (a tuple for Blackjack) or of a state index.

        Raises:
            ConfigError: if ``obs`` is neither a point of the observation space nor a state index.
        """
        if self._obs_index is None:
            try:
                self._obs_index = observation_index(self.env)
            except ConfigError:
                self._obs_index = False  # no finite space: observations are state indices
        if self._obs_index is not False and not (
            self._obs_index.discrete and isinstance(self.batch, ModelBatch)
        ):
            return int(self._obs_index.index(obs))
        if isinstance(obs, (bool, np.bool_)) or not isinstance(obs, (int, np.integer)):
            raise ConfigError(
                f"obs must be a state index in [0, {self.num_states - 1}], got {obs!r}."
            )
        s = int(obs)
        if not 0 <= s < self.num_states:
            raise ConfigError(
                f"obs must be a state index in [0, {self.num_states - 1}], got {obs!r}."
            )
        return s

    def exact_greedy_values(self) -> np.ndarray | None:
        """``V^pi(start)`` of each run's greedy policy, computed exactly by DP (finite envs only)."""
        if self.mdp is None:
            return None
        from tdlab.errors import MDPError
        from tdlab.mdp.solvers import start_value

        try:
            mdp = self.mdp.with_gamma(self.gamma)
        except MDPError:  # gamma 1 and some state can never terminate
            return None
        out = np.empty(self.runs)
        for r, pol in enumerate(self.greedy_policy()):  # loop over runs; DP itself is vectorized
            try:
                out[r] = start_value(mdp, pol)
            except MDPError:
                out[r] = np.nan
        return out

    # -- state -----------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume exactly: tables, counters, env and RNG states."""
        self._sync_rng()
        return {
            "algo": self.algo.name,
            "config": dataclasses.asdict(self.algo.config),
            "runs": self.runs,
            "seed": self.seed,
            "tables": {k: v.copy() for k, v in self.algo.tables().items()},
            "counters": {
                "steps": self.steps,
                "episodes": self.episodes.copy(),
                "ep_return": self.ep_return.copy(),
                "ep_length": self.ep_length.copy(),
                "run_steps": self.run_steps.copy(),
                "train_seconds": self.train_seconds,
                "log_rows": self.log.count,
            },
            "loop": None
            if self._s is None
            else {"s": self._s.copy(), "a": np.asarray(self._a).copy()},
            "rng": self.rng.bit_generator.state,
            "env": self.batch.state_dict(),
            "log": self.log.array().copy(),
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`; the algorithm and run count must match."""
        if d["algo"] != self.algo.name or int(d["runs"]) != self.runs:
            raise ConfigError(
                f"this checkpoint is of {d['algo']} with {d['runs']} runs; the agent is {self.algo.name} with {self.runs} runs."
            )
        self.algo.load_tables({k: np.asarray(v) for k, v in d["tables"].items()})
        c = d["counters"]
        self.steps = int(c["steps"])
        self.episodes = np.asarray(c["episodes"], dtype=np.int64).copy()
        self.ep_return = np.asarray(c["ep_return"], dtype=float).copy()
        self.ep_length = np.asarray(c["ep_length"], dtype=np.int64).copy()
        self.run_steps = np.asarray(c["run_steps"], dtype=np.int64).copy()
        self.train_seconds = float(c["train_seconds"])
        loop = d.get("loop")
        if loop is None:
            self._s = self._a = None
        else:
            self._s = np.asarray(loop["s"], dtype=np.int64).copy()
            self._a = np.asarray(loop["a"], dtype=np.int64).copy()
        self._krng = None
        self.rng.bit_generator.state = d["rng"]
        self.batch.load_state_dict(d["env"])
        self.log = EpisodeLog()
        self.log.append(np.asarray(d["log"], dtype=float).reshape(-1, 6))


def _stops(ret: Any) -> bool:
    """Whether a callback's return value stops the loop: False (NumPy's too), not None."""
    return ret is not None and not bool(ret)


def _pausing(
    callback: Callable[[TabularAgent, np.ndarray], bool | None] | None,
    until_step: int | None,
    until_count: int | None,
) -> Callable[[TabularAgent, np.ndarray], bool | None]:
    """``callback`` that also stops the loop once ``until_step`` / ``until_count`` is reached."""

    def wrapped(agent: TabularAgent, rows: np.ndarray) -> bool | None:
        out = None if callback is None else callback(agent, rows)
        if rows.size and (
            (until_step is not None and agent.steps >= until_step)
            or (until_count is not None and agent.log.count >= until_count)
        ):
            return False
        return out

    return wrapped


# ---------------------------------------------------------------------- kernel inputs
class _ModelArrays:
    """A model batch's FiniteMDP as the kernels read it: its sampler's CSR tables, float64/int64.

    ``arrays`` is the :class:`~tdlab.tabular.kernels.KModel` the engine
    (:func:`tdlab.tabular.kernels.model_chunk`) samples from; ``s`` and ``t``
    are the batch's state and time arrays.
    """

    def __init__(self, batch: ModelBatch) -> None:
        from tdlab.mdp.finite import _Sampler
        from tdlab.tabular.kernels import KModel

        mdp = batch.mdp
        sm = mdp.__dict__.get("_sampler_cache")
        if sm is None:
            sm = _Sampler(mdp)
            mdp.__dict__["_sampler_cache"] = sm

        # Writable C-contiguous copies: one array type per field, so one compiled engine.
        def f64(x: Any) -> np.ndarray:
            return np.array(x, dtype=np.float64, order="C")

        def i64(x: Any) -> np.ndarray:
            return np.array(x, dtype=np.int64, order="C")

        S, A = mdp.num_states, mdp.num_actions
        padded = np.zeros((0, 0)) if sm.padded is None else f64(sm.padded)
        row_lo = i64(sm.indptr[:-1])
        support = np.flatnonzero(mdp.start > 0)
        self.arrays = KModel(
            padded,
            row_lo,
            f64(sm.cum),
            f64(sm.row_base),
            f64(sm.row_total),
            i64(sm.row_last),
            np.array(sm.empty, dtype=np.bool_, order="C"),
            i64(sm.indices64),
            np.zeros(0) if sm.reward is None else f64(sm.reward),
            f64(np.broadcast_to(mdp.R_sa, (A, S))),
            np.zeros((0, 0)) if mdp.reward_std is None else f64(mdp.reward_std),
            np.array(mdp.terminal, dtype=np.bool_, order="C"),
            f64(np.cumsum(mdp.start)),
            int(support[0]) if support.size == 1 else -1,
            int(batch.max_steps or 0),
        )
        self.s = batch.s
        self.t = batch.t


class _Chunk:
    """The Python side of one kernel call: its limits and its output buffers."""

    #: Rows of finished episodes one call may write (at least one step's worth of runs).
    ROWS = 65_536
    #: Run-steps of one call when a callback follows every call (about 20-50 ms).
    RUN_STEPS = 2_000_000

    def __init__(self, runs: int, a: np.ndarray) -> None:
        self.a = a
        self.rows = np.zeros((max(self.ROWS, 4 * runs), 5))
        self.err = np.zeros(3, dtype=np.int64)
        self.step_limit = 0
        self.target_eps = -1
        self.episode_limit = 1
