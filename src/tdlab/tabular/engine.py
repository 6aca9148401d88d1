"""The Python side of the compiled tabular engine: one base class every tabular algorithm extends.

An algorithm keeps its per-run state (tables, traces, buffers) in a
``NamedTuple`` of arrays whose class names the algorithm's numba kernels (see
the hooks in :mod:`tdlab.tabular.kernels`). :class:`KernelAlgorithm` then gives
:class:`~tdlab.tabular.core.TabularAgent` everything it calls:

* on a model batch, :meth:`~KernelAlgorithm.model_chunk`: one call of
  :func:`tdlab.tabular.kernels.model_chunk` advances every run by a chunk of
  steps (sampling, learning, episode bookkeeping, resets);
* on Gymnasium envs, ``start`` / ``step`` / ``end`` / ``start_states``: one
  kernel call each for all runs, and :meth:`~KernelAlgorithm.single_stepper`
  for the one-run loop (a call of the compiled entry point with the constant
  arguments bound).

Both paths run the same kernels on the same random streams, so a model run and
the generic Python loop over the numpy sampler take exactly the same steps
(``tests/test_tabular.py`` holds every algorithm to that).

A subclass defines ``make_state()`` (the kernel state over its arrays),
``greedy_q()``, ``tables()`` / ``load_tables()`` (in place: the kernel state
holds the arrays), and, where its buffers can fill, ``grow()``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tdlab.errors import call_kernel
from tdlab.explore import Constant, parse_schedule
from tdlab.tabular import kernels


class KernelAlgorithm:
    """Base of the tabular algorithms: schedules, kernel state and the engine's entry points.

    Args:
        name: the algorithm's registry name.
        config: its config dataclass; ``alpha``, ``epsilon`` and
            ``schedule_unit`` are read when present (a missing or None alpha
            or epsilon is a constant 0 the algorithm does not use).
    """

    @property
    def compiled(self) -> bool:
        """Whether TabularAgent runs the compiled loops (else its generic Python loop).

        True unless ``step`` was replaced on the instance: a wrapper (the tests
        that record every step to replay the book's pseudocode) must be called
        at every step, which only the generic loop does. The kernels and their
        draws are the same either way.
        """
        return "step" not in self.__dict__

    def __init__(self, name: str, config: Any) -> None:
        self.name = name
        self.config = config
        alpha, epsilon = getattr(config, "alpha", None), getattr(config, "epsilon", None)
        self.alpha = parse_schedule(0.0 if alpha is None else alpha, "alpha")
        self.epsilon = parse_schedule(0.0 if epsilon is None else epsilon, "epsilon")
        # The kernels read both schedules from one array: alpha at 0..3, epsilon at 4..7.
        self.sched = np.array(
            kernels.schedule_params(self.alpha) + kernels.schedule_params(self.epsilon)
        )
        self.per_episode = getattr(config, "schedule_unit", "episode") == "episode"

    # -- set-up ------------------------------------------------------------------
    def setup(self, agent: Any) -> None:
        self.agent = agent
        self.gamma = float(agent.gamma)
        self.runs = np.arange(agent.runs, dtype=np.int64)
        self._constants: dict[int, np.ndarray] = {}
        self._out = np.zeros(agent.runs, dtype=np.int64)
        self._starts = np.zeros(agent.runs, dtype=np.int64)
        self.allocate(agent)
        self.kstate = self.make_state()

    def allocate(self, agent: Any) -> None:
        """Make the algorithm's arrays (tables, traces, buffers)."""
        raise NotImplementedError

    def make_state(self) -> Any:
        """The kernel state (a NamedTuple of the arrays made by :meth:`allocate`)."""
        raise NotImplementedError

    def grow(self) -> None:
        """Enlarge buffers that filled up (``room_kernel`` said no), then remake the state."""
        raise NotImplementedError(f"{self.name} has no buffers to grow")

    def new_q(self, fill: float) -> np.ndarray:
        """``(R, S, A)`` filled with ``fill``, zero at the model's terminal states (S&B: Q(terminal) = 0)."""
        ag = self.agent
        Q = np.full((ag.runs, ag.num_states, ag.num_actions), float(fill))
        if ag.mdp is not None:
            Q[:, ag.mdp.terminal, :] = 0.0
        return Q

    def new_v(self, fill: float) -> np.ndarray:
        """``(R, S)`` filled with ``fill``, zero at the model's terminal states."""
        ag = self.agent
        V = np.full((ag.runs, ag.num_states), float(fill))
        if ag.mdp is not None:
            V[:, ag.mdp.terminal] = 0.0
        return V

    # -- schedules ---------------------------------------------------------------
    def current_epsilon(self) -> np.ndarray:
        """Epsilon of each run now, shape ``(R,)``."""
        return self._per_run(self.epsilon)

    def current_alpha(self) -> np.ndarray:
        """Alpha of each run now, shape ``(R,)``."""
        return self._per_run(self.alpha)

    def _per_run(self, sched: Any) -> np.ndarray:
        if isinstance(sched, Constant):
            # One array per constant, made once: this runs at every step on Gymnasium envs.
            arr = self._constants.get(id(sched))
            if arr is None:
                arr = self._constants[id(sched)] = np.full(self.runs.size, sched.value)
            return arr
        # The kernels' own formula (kernels.schedule_values), not explore's numpy one: NumPy's
        # vectorized power can differ from libm's by an ulp, and both loops must agree.
        unit = "episode" if self.per_episode else "step"
        off = 0 if sched is self.alpha else 4
        out = np.empty(self.runs.size)
        kernels.schedule_values(self.sched, off, self.agent.counter(unit), out)
        return out

    # -- the hooks TabularAgent calls on Gymnasium envs ----------------------------
    def start_states(self, idx: np.ndarray) -> np.ndarray | None:
        """Start states the algorithm picks for runs ``idx`` (exploring starts), or None."""
        if getattr(type(self.kstate), "start_state_kernel", None) is None:
            return None
        idx = _int64(idx)
        out = self._starts[: idx.size].copy()
        chosen = _call(kernels.start_states_of, self.kstate, idx, self.agent.kernel_rng, out)
        return out if chosen else None

    def start(self, idx: np.ndarray, s: np.ndarray) -> np.ndarray:
        out = self._out.copy()
        idx = _int64(idx)
        _call(
            kernels.start_runs,
            self.kstate,
            idx,
            _int64(s),
            self.current_epsilon(),
            self.agent.kernel_rng,
            out,
        )
        return out[idx]

    def step(self, s, a, r, s2, terminated, truncated, active) -> np.ndarray:  # type: ignore[no-untyped-def]
        a2 = self._out.copy()
        _call(
            kernels.step_runs,
            self.kstate,
            _int64(s),
            _int64(a),
            r if r.dtype == np.float64 else r.astype(np.float64),
            _int64(s2),
            _bool(terminated),
            _bool(truncated),
            _bool(active),
            self.current_alpha(),
            self.current_epsilon(),
            self.gamma,
            self.agent.kernel_rng,
            a2,
        )
        return a2

    def end(self, idx: np.ndarray) -> None:
        if getattr(type(self.kstate), "end_kernel", None) is None:
            return
        _call(
            kernels.end_runs,
            self.kstate,
            _int64(idx),
            self.current_alpha(),
            self.current_epsilon(),
            self.gamma,
            self.agent.kernel_rng,
        )

    def ensure_room(self) -> None:
        """Grow the buffers when the next step would not fit (the Gymnasium loops call this)."""
        room = getattr(type(self.kstate), "room_kernel", None)
        if room is not None and not room(self.kstate):
            self.grow()

    def step_one(self, s: int, a: int, r: float, s2: int, terminated: bool, truncated: bool) -> int:
        """:meth:`step` for a single run, from and to Python numbers (the same draws)."""
        return int(
            _call(
                kernels.step_one,
                self.kstate,
                s,
                a,
                r,
                s2,
                terminated,
                truncated,
                float(self.current_alpha()[0]),
                float(self.current_epsilon()[0]),
                self.gamma,
                self.agent.kernel_rng,
            )
        )

    def single_stepper(self) -> Any:
        """A fast ``f(s, a, r, s2, terminated, truncated) -> a2`` for one run.

        Valid until the RNG syncs or the buffers grow. With constant alpha and
        epsilon it calls the compiled kernel's entry point with every other
        argument bound (half the cost of numba's dispatch, which matters when
        the env's step is all the rest); otherwise it is :meth:`step_one`.
        """
        if not (isinstance(self.alpha, Constant) and isinstance(self.epsilon, Constant)):
            return self.step_one
        from numba import typeof

        algo, g = self.kstate, self.gamma
        alpha, eps = float(self.alpha.value), float(self.epsilon.value)
        st = self.agent.kernel_rng
        sig = tuple(typeof(x) for x in (algo, 0, 0, 0.0, 0, False, False, alpha, eps, g, st))
        if sig not in kernels.step_one.overloads:
            _call(kernels.step_one.compile, sig)  # compiles (or loads from the cache); runs nothing
        entry = kernels.step_one.overloads[sig].entry_point  # type: ignore[attr-defined]

        def stepper(s: int, a: int, r: float, s2: int, terminated: bool, truncated: bool) -> int:
            return entry(algo, s, a, r, s2, terminated, truncated, alpha, eps, g, st)  # type: ignore[no-any-return]

        return stepper

    # -- the model engine ----------------------------------------------------------
    def model_chunk(self, m: Any, env_rng: np.ndarray, chunk: Any) -> tuple[int, int]:
        """Advance every run by up to ``chunk.step_limit`` steps on the model ``m`` (one kernel call)."""
        ag = self.agent
        return _call(  # type: ignore[no-any-return]
            kernels.model_chunk,
            self.kstate,
            m.arrays,
            self.gamma,
            self.sched,
            self.per_episode,
            m.s,
            chunk.a,
            m.t,
            ag.episodes,
            ag.ep_return,
            ag.ep_length,
            ag.run_steps,
            env_rng,
            ag.kernel_rng,
            ag.steps,
            chunk.step_limit,
            chunk.target_eps,
            chunk.episode_limit,
            chunk.rows,
            chunk.err,
        )


def _int64(x: np.ndarray) -> np.ndarray:
    return x if x.dtype == np.int64 and x.flags.c_contiguous else np.ascontiguousarray(x, np.int64)


def _bool(x: np.ndarray) -> np.ndarray:
    return x if x.dtype == np.bool_ and x.flags.c_contiguous else np.ascontiguousarray(x, np.bool_)


def _call(kernel: Any, *args: Any) -> Any:
    return call_kernel(kernel, *args, family="tabular")
