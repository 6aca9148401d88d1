"""TD prediction: learn ``V^pi`` of a fixed policy with TD(0), n-step TD and TD(lambda).

Sutton & Barto (2018):

* ``td0`` (Sutton 1988; S&B 6.1): ``V(S) += alpha [R + gamma V(S') - V(S)]``.
* ``n-step-td`` (S&B 7.1): the same toward the n-step return
  ``R_{t+1} + ... + gamma^{n-1} R_{t+n} + gamma^n V(S_{t+n})``; ``n = 1`` is TD(0)
  (with the same seed the two give identical tables: they draw the same actions).
* ``td-lambda`` (S&B 12.2, 12.5), the backward view with an eligibility trace
  ``z`` of shape ``(R, S)``, reset at the end of every episode:

  - ``accumulating``: ``z <- gamma lambda z``, ``z(S) += 1``, ``V += alpha delta z``;
  - ``replacing``: the same with ``z(S) = 1`` (Singh & Sutton 1996);
  - ``true-online`` (van Seijen & Sutton 2014; S&B 12.5 with one-hot features):
    the dutch trace ``z <- gamma lambda z + (1 - alpha gamma lambda z(S)) e_S`` and
    ``V += alpha (delta + V(S) - V_old) z - alpha (V(S) - V_old) e_S``, which
    reproduces the online lambda-return algorithm exactly.

The policy (config ``policy``) is ``"uniform"`` (every action equally likely),
an ``(S, A)`` table of probabilities, or an ``(S,)`` list of actions; terminal
states are never bootstrapped from, truncated ones (a TimeLimit) are.

Implementation details that matter:

* the step loop is compiled (the engine of :mod:`tdlab.tabular.engine`, the
  kernels :func:`_step` / :func:`_end` here): on an env that publishes its model
  one kernel call advances all ``R`` runs by a chunk of steps;
* the policy is sampled by inverse CDF on its running sums (:func:`sample_action`):
  per step, after the runs' updates, one uniform of the agent's RNG per run in
  run order; per new episode one per starting run. These are the draws of
  :meth:`FixedPolicy.sample`, so the three methods draw the same actions for a
  seed, and Monte Carlo prediction's numpy path draws them too;
* n-step TD keeps each run's last ``n + 1`` states and rewards in a circular
  buffer indexed by the episode's step modulo ``n + 1``; when an episode ends
  the pending updates are made in increasing ``tau``, each reading the table
  the previous one left, as in the book's loop;
* the traces are reset when an episode ends (terminated or truncated); a
  step of TD(lambda) costs ``O(S)`` per run (the decay of ``z`` and ``V += c z``).

``greedy_q()`` of a prediction agent is the one-step lookahead
``r(s, a) + gamma sum_s' P(s'|s, a) V(s')`` when the env publishes its model
(so ``greedy_policy()`` is the policy improvement step of the learned ``V``),
and zeros otherwise. ``act(obs, deterministic=False)`` is epsilon-greedy on it
with epsilon 0, i.e. greedy; to follow the evaluated policy use :meth:`FixedPolicy.sample`.

>>> import tdlab
>>> agent = tdlab.make_agent(
...     "td0", "tdlab/RandomWalk-v0", alpha="linear:0.1:0.01:500", v_init=0.5, runs=20, seed=0
... )
>>> V = agent.learn(episodes=600).algo.values().mean(axis=0)
>>> np.round(V[1:-1], 1).tolist()  # the true values are 1/6, 2/6, ..., 5/6
[0.2, 0.3, 0.5, 0.7, 0.8]
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from tdlab.errors import ConfigError
from tdlab.explore import sample_categorical
from tdlab.tabular import kernels
from tdlab.tabular.core import TabularAgent, check_schedule_unit, check_step_size
from tdlab.tabular.engine import KernelAlgorithm
from tdlab.validate import (
    check_choice,
    check_finite,
    check_gamma,
    check_positive_int,
    check_unit_interval,
)


# ---------------------------------------------------------------------- shared pieces
@dataclasses.dataclass
class PredictionConfig:
    """Hyperparameters of the prediction methods (textbook names).

    Attributes:
        gamma: discount factor in [0, 1]; None takes the env's textbook value
            (``default_gamma``), or 0.99 for envs that declare none.
        alpha: step size in (0, 1], a number or a schedule string
            (``"linear:0.5:0.05:1000"``, ``"exp:0.5:0.999:0.01"``).
        schedule_unit: whether schedules count ``"episode"`` or ``"step"``.
        policy: the policy evaluated: ``"uniform"``, an ``(S, A)`` table of
            action probabilities, or an ``(S,)`` list of actions.
        v_init: initial value of every non-terminal state (the textbook's
            random walk starts at 0.5).
    """

    gamma: float | None = None
    alpha: float | str = 0.1
    schedule_unit: str = "episode"
    policy: str | list[Any] = "uniform"
    v_init: float = 0.0

    def __post_init__(self) -> None:
        self.gamma = check_gamma(self.gamma)
        check_step_size("alpha", self.alpha)
        check_schedule_unit(self.schedule_unit)
        check_policy_spec(self.policy)
        self.v_init = check_finite("v_init", self.v_init)


def check_policy_spec(policy: Any) -> None:
    """Check what can be checked of a policy before the env's sizes are known."""
    if isinstance(policy, str):
        if policy != "uniform":
            raise ConfigError(
                f"policy must be 'uniform', an (S, A) table of probabilities or an (S,) list "
                f"of actions, got {policy!r}."
            )
        return
    arr = np.asarray(policy, dtype=object)
    if arr.ndim not in (1, 2) or arr.size == 0:
        raise ConfigError(
            f"policy must be 'uniform', an (S, A) table of probabilities or an (S,) list of "
            f"actions, got an array of shape {arr.shape}."
        )


def policy_table(policy: Any, num_states: int, num_actions: int) -> np.ndarray:
    """The policy as an ``(S, A)`` probability table, validated against the env's sizes."""
    S, A = num_states, num_actions
    if isinstance(policy, str):
        return np.full((S, A), 1.0 / A)
    try:
        arr = np.asarray(policy, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(
            "policy must hold numbers: an (S, A) table of probabilities or an (S,) list of actions."
        ) from None
    if arr.shape == (S,):
        if not np.all(arr == np.round(arr)) or arr.min() < 0 or arr.max() >= A:
            raise ConfigError(
                f"a policy given as a list of actions needs integers in [0, {A - 1}], got {arr.tolist()}."
            )
        out = np.zeros((S, A))
        out[np.arange(S), arr.astype(np.int64)] = 1.0
        return out
    if arr.shape != (S, A):
        raise ConfigError(
            f"policy must have shape (S, A) = ({S}, {A}) or (S,) = ({S},) for this env, got {arr.shape}."
        )
    bad = (
        ~np.isfinite(arr).all(axis=1) | (arr < 0).any(axis=1) | (np.abs(arr.sum(axis=1) - 1) > 1e-8)
    )
    if bad.any():
        s = int(np.flatnonzero(bad)[0])
        raise ConfigError(
            f"policy row {s} is not a probability distribution over the {A} actions: {arr[s].tolist()}."
        )
    return arr.copy()


class FixedPolicy:
    """The policy a prediction method evaluates: ``(S, A)`` probabilities, sampled per run."""

    def __init__(self, spec: Any, agent: TabularAgent) -> None:
        self.probs = policy_table(spec, agent.num_states, agent.num_actions)
        self.rng = agent.rng

    def sample(self, s: np.ndarray) -> np.ndarray:
        """One action per entry of ``s`` (states of the runs), drawn from ``pi(.|s)``."""
        return sample_categorical(self.probs[s], self.rng)


def lookahead_q(agent: TabularAgent, V: np.ndarray) -> np.ndarray:
    """``r(s, a) + gamma E[V(s')]`` for every run, shape ``(R, S, A)``; zeros without a model."""
    R, S, A = agent.runs, agent.num_states, agent.num_actions
    mdp = agent.mdp
    if mdp is None:
        return np.zeros((R, S, A))
    EV = np.asarray(mdp.P_stacked @ V.T).reshape(A, S, R)  # one product for all runs
    Q = (mdp.R_sa[:, :, None] + agent.gamma * EV).transpose(2, 1, 0)
    Q[:, mdp.terminal, :] = 0.0
    return np.ascontiguousarray(Q)


# ---------------------------------------------------------------------- configs
@dataclasses.dataclass
class NStepTDConfig(PredictionConfig):
    """n-step TD (see :class:`PredictionConfig` for the shared fields).

    Attributes:
        n: number of rewards before bootstrapping, a positive integer (1 is TD(0)).
    """

    n: int = 4

    def __post_init__(self) -> None:
        super().__post_init__()
        self.n = check_positive_int("n", self.n)


TRACE_KINDS = ("accumulating", "replacing", "true-online")


@dataclasses.dataclass
class TDLambdaConfig(PredictionConfig):
    """TD(lambda) (see :class:`PredictionConfig` for the shared fields).

    Attributes:
        lam: trace decay lambda in [0, 1] (0 is TD(0), 1 is like every-visit Monte Carlo).
        trace: ``"accumulating"``, ``"replacing"`` or ``"true-online"`` (dutch traces).
    """

    lam: float = 0.9
    trace: str = "accumulating"

    def __post_init__(self) -> None:
        super().__post_init__()
        self.lam = check_unit_interval("lam", self.lam)
        self.trace = check_choice("trace", self.trace, TRACE_KINDS)


# ---------------------------------------------------------------------- the kernels
#: Codes of the prediction kinds and trace kinds in the kernels.
TD0, NSTEP_TD, TD_LAMBDA = 0, 1, 2
ACCUMULATING, REPLACING, TRUE_ONLINE = 0, 1, 2
_KIND_CODE = {"td0": TD0, "n-step-td": NSTEP_TD, "td-lambda": TD_LAMBDA}
_TRACE_CODE = {"accumulating": ACCUMULATING, "replacing": REPLACING, "true-online": TRUE_ONLINE}


def policy_cdf(probs: np.ndarray) -> np.ndarray:
    """The running sums of an ``(S, A)`` policy table along its actions, for :func:`sample_action`.

    ``np.cumsum``, so a kernel searching them finds exactly the actions
    :func:`tdlab.explore.sample_categorical` draws from the same uniforms.
    """
    return np.ascontiguousarray(np.cumsum(np.asarray(probs, dtype=np.float64), axis=1))


@njit(cache=True)
def sample_action(cdf: np.ndarray, x: int, st: np.ndarray) -> int:
    """One action from ``pi(.|x)`` given by ``cdf = policy_cdf(probs)``: one uniform from ``st``.

    Inverse CDF as :func:`tdlab.explore.sample_categorical`: with ``u`` uniform
    in ``[0, cdf[x, -1])``, the number of running sums ``<= u`` (at most ``A - 1``).
    """
    A = cdf.shape[1]
    u = kernels.random(st) * cdf[x, A - 1]
    k = 0
    for b in range(A):
        k += cdf[x, b] <= u
    return min(k, A - 1)


class PredictionKernelState(NamedTuple):
    """The per-run state of TD(0), n-step TD and TD(lambda) in the compiled engine."""

    kind: int  # TD0, NSTEP_TD or TD_LAMBDA
    trace: int  # ACCUMULATING, REPLACING or TRUE_ONLINE (td-lambda)
    n: int  # n-step TD's n (1 otherwise)
    lam: float  # td-lambda's lambda (0 otherwise)
    V: np.ndarray  # (R, S)
    cdf: np.ndarray  # (S, A) running sums of the evaluated policy (policy_cdf)
    buf_S: np.ndarray  # (R, n + 1) n-step buffer: S_t at slot t % (n + 1)
    buf_A: np.ndarray  # (R, n + 1) A_t at slot t % (n + 1)
    buf_R: np.ndarray  # (R, n + 1) R_{t+1} at slot (t + 1) % (n + 1)
    buf_t: np.ndarray  # (R,) steps of each run's current episode
    z: np.ndarray  # (R, S) eligibility traces (td-lambda; (R, 0) otherwise)
    v_old: np.ndarray  # (R,) true online's V(S') of the last step


@njit(cache=True)
def _start(algo, idx, states, eps, st, out):  # type: ignore[no-untyped-def]
    for j in range(idx.size):
        out[idx[j]] = sample_action(algo.cdf, states[j], st)


@njit(cache=True)
def _nstep_update(algo, i, tau, count, boot, x2, alpha, gamma):  # type: ignore[no-untyped-def]
    # V(S_tau) toward sum_{k < count} gamma^k R_{tau+1+k} (+ gamma^count V(x2) where boot,
    # read now: an earlier update of this step may have moved it).
    size = algo.buf_S.shape[1]
    G = 0.0
    for k in range(count):
        G += gamma**k * algo.buf_R[i, (tau + 1 + k) % size]
    G += gamma**count * (algo.V[i, x2] if boot else 0.0)
    x = algo.buf_S[i, tau % size]
    algo.V[i, x] += alpha * (G - algo.V[i, x])


@njit(cache=True, inline="always")
def _step(algo, i, s, a, r, s2, term, trunc, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    V = algo.V
    S = V.shape[1]
    v2 = 0.0 if term else V[i, s2]
    if algo.kind == TD0:
        V[i, s] += alpha * (r + gamma * v2 - V[i, s])
    elif algo.kind == NSTEP_TD:
        n = algo.n
        size = algo.buf_S.shape[1]
        t = algo.buf_t[i]
        algo.buf_S[i, t % size] = s
        algo.buf_A[i, t % size] = a
        algo.buf_R[i, (t + 1) % size] = r
        T = algo.buf_t[i] = t + 1
        # The update whose n-th reward just arrived, then at the end of an
        # episode the shorter pending ones, in increasing tau (the book's order).
        if T >= n:
            _nstep_update(algo, i, T - n, n, not term, s2, alpha, gamma)
        if term or trunc:
            for count in range(n - 1, 0, -1):
                if T >= count:
                    _nstep_update(algo, i, T - count, count, trunc, s2, alpha, gamma)
    else:
        z = algo.z
        gl = gamma * algo.lam
        v = V[i, s]
        delta = r + gamma * v2 - v
        if algo.trace == TRUE_ONLINE:
            zs = z[i, s]  # z(S) before the decay
            for y in range(S):
                z[i, y] *= gl
            z[i, s] += 1.0 - alpha * gl * zs
            c = alpha * (delta + v - algo.v_old[i])
            for y in range(S):
                V[i, y] += c * z[i, y]
            V[i, s] -= alpha * (v - algo.v_old[i])
            algo.v_old[i] = v2
        else:
            for y in range(S):
                z[i, y] *= gl
            if algo.trace == ACCUMULATING:
                z[i, s] += 1.0
            else:
                z[i, s] = 1.0
            c = alpha * delta
            for y in range(S):
                V[i, y] += c * z[i, y]
    if term:  # a terminal state is worth 0 (matters when the model is unknown)
        V[i, s2] = 0.0
    return sample_action(algo.cdf, s2, st)


@njit(cache=True)
def _end(algo, idx, alpha, eps, gamma, st):  # type: ignore[no-untyped-def]
    for j in range(idx.size):
        i = idx[j]
        if algo.kind == NSTEP_TD:
            algo.buf_t[i] = 0
        elif algo.kind == TD_LAMBDA:
            for y in range(algo.z.shape[1]):
                algo.z[i, y] = 0.0
            algo.v_old[i] = 0.0


PredictionKernelState.start_kernel = _start  # type: ignore[attr-defined]
PredictionKernelState.step_kernel = _step  # type: ignore[attr-defined]
PredictionKernelState.end_kernel = _end  # type: ignore[attr-defined]


# ---------------------------------------------------------------------- the learner
class TDPrediction(KernelAlgorithm):
    """TD(0), n-step TD and TD(lambda), chosen by ``kind``, run by the compiled engine.

    One step of all runs is :func:`_step`: each active run's update, then one
    action per run (all runs, in run order) drawn from the policy in ``S'``
    with one uniform of the agent's RNG (:func:`sample_action`); a new
    episode's first action is one uniform per starting run. These are the
    draws of :meth:`FixedPolicy.sample`, so a seed gives the numbers it gave
    before the kernels. n-step TD keeps its last ``n + 1`` states and rewards
    per run in a circular buffer of its own (``buf_*``).

    Attributes:
        V: the learned values, ``(R, S)`` (also :meth:`values`).
        policy: the evaluated :class:`FixedPolicy` (``policy.probs``, ``(S, A)``).
        z, v_old: td-lambda's traces ``(R, S)`` and true online's last ``V(S')``.
    """

    KINDS = ("td0", "n-step-td", "td-lambda")

    def __init__(self, kind: str, config: PredictionConfig) -> None:
        super().__init__(kind, config)
        # Fields of the subclass configs (NStepTDConfig, TDLambdaConfig) where they apply.
        self.n = int(getattr(config, "n", 1))
        self.lam = float(getattr(config, "lam", 0.0))
        self.trace = str(getattr(config, "trace", "accumulating"))

    def allocate(self, agent: TabularAgent) -> None:
        R, S = agent.runs, agent.num_states
        self.policy = FixedPolicy(self.config.policy, agent)
        self.cdf = policy_cdf(self.policy.probs)
        self.V = self.new_v(self.config.v_init)
        size = self.n + 1 if self.name == "n-step-td" else 1
        self.buf_S = np.zeros((R, size), dtype=np.int64)
        self.buf_A = np.zeros((R, size), dtype=np.int64)
        self.buf_R = np.zeros((R, size))
        self.buf_t = np.zeros(R, dtype=np.int64)
        self.z = np.zeros((R, S if self.name == "td-lambda" else 0))
        self.v_old = np.zeros(R)

    def make_state(self) -> PredictionKernelState:
        return PredictionKernelState(
            _KIND_CODE[self.name],
            _TRACE_CODE[self.trace],
            self.n,
            self.lam,
            self.V,
            self.cdf,
            self.buf_S,
            self.buf_A,
            self.buf_R,
            self.buf_t,
            self.z,
            self.v_old,
        )

    # -- tables ------------------------------------------------------------------
    def values(self) -> np.ndarray:
        """The learned state values, shape ``(R, S)``."""
        return self.V

    def greedy_q(self) -> np.ndarray:
        return lookahead_q(self.agent, self.V)

    def tables(self) -> dict[str, np.ndarray]:
        out = {"V": self.V}
        if self.name == "n-step-td":  # the keys of the checkpoints before the kernels
            out.update(
                {
                    "nstep_S": self.buf_S,
                    "nstep_A": self.buf_A,
                    "nstep_R": self.buf_R,
                    "nstep_t": self.buf_t,
                }
            )
        if self.name == "td-lambda":
            out.update({"z": self.z, "v_old": self.v_old})
        return out

    def load_tables(self, d: dict[str, Any]) -> None:
        # In place: the kernel state holds these very arrays.
        for key, arr in self.tables().items():
            arr[...] = d[key]


def config_class(name: str) -> type:
    return {"td0": PredictionConfig, "n-step-td": NStepTDConfig, "td-lambda": TDLambdaConfig}[name]


def build(
    name: str,
    env: Any,
    config: PredictionConfig,
    runs: int = 1,
    seed: int = 0,
    batched: bool | None = None,
) -> TabularAgent:
    """The agent of :func:`tdlab.make_agent` for the algorithms of this module."""
    return TabularAgent(env, TDPrediction(name, config), runs=runs, seed=seed, batched=batched)
