"""Multi-armed bandit learners: epsilon-greedy, UCB, Thompson sampling, gradient bandit.

Sutton & Barto (2018), chapter 2, and Thompson (1933):

* ``epsilon-greedy`` (S&B 2.2-2.6): action-value estimates ``Q(a)``, by sample
  averages ``Q += (R - Q) / N(a)`` (eq. 2.3) or with a constant step
  ``Q += alpha (R - Q)`` (eq. 2.5, for nonstationary problems); the greedy arm
  with probability ``1 - epsilon``, a uniformly random arm otherwise.
  ``epsilon = 0`` is the greedy method; ``q_init = 5`` with ``alpha = 0.1`` is
  the optimistic greedy method of Figure 2.3.
* ``ucb`` (Auer et al. 2002; S&B 2.7, eq. 2.10): the same estimates, and the arm
  maximizing ``Q(a) + c sqrt(ln t / N(a))``; untried arms go first.
* ``thompson`` (Thompson 1933): sample a mean for every arm from its posterior
  and pull the best sample. Gaussian likelihood with known noise (a Normal
  prior, a Normal posterior), or Bernoulli with Beta posteriors for 0/1 rewards.
* ``gradient-bandit`` (S&B 2.8, eq. 2.12): preferences ``H(a)``, the policy
  ``pi = softmax(H)``, and the stochastic gradient ascent step
  ``H += alpha (R - Rbar) (1[a = A] - pi)``.

Implementation details that matter:

* All ``R`` runs learn at once; every table has a leading run axis. The rules
  are compiled kernels (:mod:`tdlab.bandits.kernels`): on the tdlab testbed
  one call advances every run by a chunk of steps (Python only cuts the chunks
  at the callback points and keeps the curves); on other Gymnasium bandits the
  env steps in Python and the kernels select and update once per step.
* Greedy ties are broken uniformly at random while learning (so a greedy
  method with ``q_init = 0`` does not always start on arm 0); ``act`` with
  ``deterministic=True`` breaks them toward the lowest arm, so it is repeatable.
* With sample averages the first reward replaces ``q_init`` (``1 / N = 1``), so
  optimistic values only matter with a constant ``alpha``, as in the book.
* ``t`` in UCB's ``ln t`` is the current time step, counted from 1.
* The gradient bandit's baseline ``Rbar_t`` is the average of the rewards
  before step ``t``, with ``Rbar_1 = R_1`` (S&B p. 37), so the first step
  leaves ``H`` unchanged.
* Randomness: the testbed and the learner draw from separate generators
  derived from ``seed`` with ``np.random.SeedSequence``; with the same seed
  every algorithm faces the same problems and reward noise.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from tdlab.bandits.testbed import BanditBatch, Batch, make_batch
from tdlab.envs.base import env_name
from tdlab.errors import ConfigError
from tdlab.explore import Schedule, parse_schedule

Rows = slice | np.ndarray


# ---------------------------------------------------------------------- validation
def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ConfigError(f"{name} must be a number, got {value!r}.")
    x = float(value)
    if not math.isfinite(x):
        raise ConfigError(f"{name} must be a finite number, got {value!r}.")
    return x


def _step_size(name: str, value: Any, allow_none: bool) -> float | None:
    if value is None and allow_none:
        return None
    bad = (
        isinstance(value, bool)
        or not isinstance(value, (int, float, np.integer, np.floating))
        or not 0.0 < float(value) <= 1.0
    )
    if bad:
        extra = " or None for sample averages" if allow_none else ""
        raise ConfigError(f"{name} must lie in (0, 1]{extra}, got {value!r}.")
    return float(value)


def _positive(name: str, value: Any) -> float:
    x = _number(name, value)
    if x <= 0.0:
        raise ConfigError(f"{name} must be a number > 0, got {value!r}.")
    return x


def _positive_int(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ConfigError(f"{name} must be a positive integer, got {value!r}.")
    return int(value)


# ---------------------------------------------------------------------- configs
@dataclasses.dataclass
class EpsilonGreedyConfig:
    """Hyperparameters of ``epsilon-greedy`` (S&B 2.2-2.6).

    Attributes:
        epsilon: probability of pulling a uniformly random arm, in [0, 1]; a
            number or a schedule over steps (``"linear:1.0:0.01:500"``,
            ``"exp:1.0:0.99:0.01"``). 0 is the greedy method.
        alpha: constant step size in (0, 1] (weights recent rewards more, for
            nonstationary problems); None uses sample averages.
        q_init: initial estimate of every arm; optimistic values such as 5.0
            drive early exploration (S&B Figure 2.3, with a constant alpha).
    """

    epsilon: float | str = 0.1
    alpha: float | None = None
    q_init: float = 0.0

    def __post_init__(self) -> None:
        parse_schedule(self.epsilon, "epsilon", 0.0, 1.0)
        self.alpha = _step_size("alpha", self.alpha, allow_none=True)
        self.q_init = _number("q_init", self.q_init)


@dataclasses.dataclass
class UCBConfig:
    """Hyperparameters of ``ucb`` (S&B 2.7, eq. 2.10).

    Attributes:
        c: exploration weight of the bonus ``c sqrt(ln t / N(a))``, > 0 (the
            book's Figure 2.4 uses 2).
        alpha: constant step size in (0, 1]; None uses sample averages.
        q_init: initial estimate of every arm (each arm is pulled once before
            the bonus applies, so this matters only with a constant alpha).
    """

    c: float = 2.0
    alpha: float | None = None
    q_init: float = 0.0

    def __post_init__(self) -> None:
        self.c = _positive("c", self.c)
        self.alpha = _step_size("alpha", self.alpha, allow_none=True)
        self.q_init = _number("q_init", self.q_init)


LIKELIHOODS = ("gaussian", "bernoulli")


@dataclasses.dataclass
class ThompsonConfig:
    """Hyperparameters of ``thompson`` (Thompson 1933).

    Attributes:
        likelihood: ``"gaussian"`` (rewards with known noise ``noise_std``,
            a Normal prior on each arm's mean) or ``"bernoulli"`` (rewards in
            {0, 1}, a Beta prior on each arm's success probability).
        prior_mean: mean of the Normal prior on every arm's value (gaussian).
        prior_std: standard deviation of that prior, > 0 (gaussian). The
            testbed's true values are drawn from N(0, 1), the default prior.
        noise_std: the known reward noise, > 0 (gaussian); None reads the
            env's ``reward_std`` (1 when the env does not say).
        prior_alpha: Beta prior's pseudo-count of successes, > 0 (bernoulli).
        prior_beta: Beta prior's pseudo-count of failures, > 0 (bernoulli).
    """

    likelihood: str = "gaussian"
    prior_mean: float = 0.0
    prior_std: float = 1.0
    noise_std: float | None = None
    prior_alpha: float = 1.0
    prior_beta: float = 1.0

    def __post_init__(self) -> None:
        if self.likelihood not in LIKELIHOODS:
            raise ConfigError(
                f"likelihood must be one of {', '.join(LIKELIHOODS)}, got {self.likelihood!r}."
            )
        self.prior_mean = _number("prior_mean", self.prior_mean)
        self.prior_std = _positive("prior_std", self.prior_std)
        if self.noise_std is not None:
            self.noise_std = _positive("noise_std", self.noise_std)
        self.prior_alpha = _positive("prior_alpha", self.prior_alpha)
        self.prior_beta = _positive("prior_beta", self.prior_beta)


@dataclasses.dataclass
class GradientBanditConfig:
    """Hyperparameters of ``gradient-bandit`` (S&B 2.8).

    Attributes:
        alpha: step size of the preferences, > 0 (Figure 2.5 uses 0.1 and 0.4).
        baseline: subtract the average reward so far from each reward; without
            it learning is much slower when rewards are far from 0.
    """

    alpha: float = 0.1
    baseline: bool = True

    def __post_init__(self) -> None:
        self.alpha = _positive("alpha", self.alpha)
        if not isinstance(self.baseline, (bool, np.bool_)):
            raise ConfigError(f"baseline must be True or False, got {self.baseline!r}.")
        self.baseline = bool(self.baseline)


CONFIGS: dict[str, type] = {
    "epsilon-greedy": EpsilonGreedyConfig,
    "ucb": UCBConfig,
    "thompson": ThompsonConfig,
    "gradient-bandit": GradientBanditConfig,
}


# ---------------------------------------------------------------------- policies
def _kernels() -> Any:
    # numba is imported with the first bandit agent, not with tdlab or its registry.
    from tdlab.bandits import kernels

    return kernels


def _row_index(rows: Rows, runs: int) -> np.ndarray:
    """``rows`` (a slice or indices) as the int64 run indices the kernels take."""
    if isinstance(rows, slice):
        return np.arange(runs, dtype=np.int64)[rows]
    return np.asarray(rows, dtype=np.int64).reshape(-1)


class Policy(Protocol):
    """An algorithm's tables and its rules; all arrays have a leading run axis ``R``.

    ``t`` is the current time step, counted from 1; ``rows`` selects runs
    (``slice(None)`` for all of them). ``select`` and ``update`` take one step
    (the path of plain Gymnasium bandits); ``run`` advances every run on the
    vectorized testbed by a chunk of steps in one compiled call.
    """

    def select(self, rng: np.random.Generator, t: int, rows: Rows) -> np.ndarray: ...
    def update(self, actions: np.ndarray, rewards: np.ndarray, t: int) -> None: ...
    def run(
        self, rng: np.random.Generator, batch: BanditBatch, t0: int, out: tuple[np.ndarray, ...]
    ) -> None: ...
    def greedy(self, rows: Rows) -> np.ndarray: ...
    def tables(self) -> dict[str, np.ndarray]: ...
    def load_tables(self, d: dict[str, np.ndarray]) -> None: ...


def _testbed(batch: BanditBatch) -> tuple[Any, ...]:
    """The testbed's arguments of the fused kernels, in their order."""
    return (
        batch.q,
        batch.best,
        batch.optimal,
        batch.reward_std,
        batch.nonstationary,
        batch.walk_std,
        batch.rng,
    )


class ActionValues:
    """Estimates ``Q`` (R, k) and pull counts ``N`` (R, k), by sample average or constant step."""

    def __init__(self, runs: int, k: int, alpha: float | None = None, q_init: float = 0.0) -> None:
        self.alpha = alpha
        self.Q = np.full((runs, k), float(q_init))
        self.N = np.zeros((runs, k), dtype=np.int64)

    @property
    def step_size(self) -> float:
        """The kernels' ``alpha``: the constant step, or 0 for sample averages."""
        return 0.0 if self.alpha is None else float(self.alpha)

    def update(self, actions: np.ndarray, rewards: np.ndarray) -> None:
        K = _kernels()
        K.call(
            K.update_values,
            self.Q,
            self.N,
            np.asarray(actions, dtype=np.int64),
            np.asarray(rewards, dtype=np.float64),
            self.step_size,
        )

    def tables(self) -> dict[str, np.ndarray]:
        return {"Q": self.Q, "N": self.N}

    def load_tables(self, d: dict[str, np.ndarray]) -> None:
        self.Q[...] = d["Q"]
        self.N[...] = d["N"]


class ValuePolicy:
    """Action-value methods: epsilon-greedy (``c`` None) or UCB (exploration weight ``c``)."""

    def __init__(
        self, values: ActionValues, epsilon: Schedule | None = None, c: float | None = None
    ) -> None:
        if (epsilon is None) == (c is None):
            raise ConfigError(
                "a value policy needs exactly one of epsilon (epsilon-greedy) or c (ucb)."
            )
        self.values = values
        self.epsilon = epsilon
        self.c = 0.0 if c is None else float(c)

    def select(self, rng: np.random.Generator, t: int, rows: Rows) -> np.ndarray:
        K, Q = _kernels(), self.values.Q
        idx = _row_index(rows, Q.shape[0])
        out = np.empty(idx.size, dtype=np.int64)
        if self.epsilon is not None:
            eps = float(self.epsilon(t - 1))  # the schedule counts steps taken
            K.call(K.select_epsilon_greedy, Q, idx, eps, rng, out)
        else:
            K.call(K.select_ucb, Q, self.values.N, idx, int(t), self.c, rng, out)
        return out

    def update(self, actions: np.ndarray, rewards: np.ndarray, t: int) -> None:
        self.values.update(actions, rewards)

    def run(
        self, rng: np.random.Generator, batch: BanditBatch, t0: int, out: tuple[np.ndarray, ...]
    ) -> None:
        K, v = _kernels(), self.values
        if self.epsilon is not None:
            steps = np.arange(t0, t0 + out[0].size, dtype=float)
            eps = np.ascontiguousarray(self.epsilon(steps), dtype=np.float64)
            args = (v.Q, v.N, v.step_size, eps, rng, *_testbed(batch), *out)
            K.with_pcg_state(K.run_epsilon_greedy, *args)
        else:
            args = (v.Q, v.N, v.step_size, self.c, int(t0), rng)
            K.with_pcg_state(K.run_ucb, *args, *_testbed(batch), *out)

    def greedy(self, rows: Rows) -> np.ndarray:
        return np.argmax(self.values.Q[rows], axis=-1)

    def tables(self) -> dict[str, np.ndarray]:
        return self.values.tables()

    def load_tables(self, d: dict[str, np.ndarray]) -> None:
        self.values.load_tables(d)


class ThompsonPolicy:
    """Thompson sampling from Normal (known noise) or Beta posteriors."""

    def __init__(self, runs: int, k: int, config: ThompsonConfig, noise_std: float) -> None:
        self.config = config
        self.noise_std = noise_std
        self.bernoulli = config.likelihood == "bernoulli"
        # Gaussian: the sample mean and count are sufficient statistics of the posterior.
        self.values = ActionValues(runs, k)
        self.successes = np.zeros((runs, k))

    def _gaussian(self) -> tuple[float, float, float]:
        return float(self.noise_std), self.config.prior_mean, self.config.prior_std

    def posterior_mean(self, rows: Rows) -> np.ndarray:
        """The posterior mean of every arm's value, shape ``(R, k)`` (or the rows selected)."""
        c = self.config
        N = self.values.N[rows].astype(float)
        if self.bernoulli:
            s = self.successes[rows]
            return (s + c.prior_alpha) / (N + c.prior_alpha + c.prior_beta)
        K = _kernels()
        idx = _row_index(rows, self.values.Q.shape[0])
        out = np.empty((idx.size, self.values.Q.shape[1]))
        K.call(K.posterior_means, self.values.Q, self.values.N, idx, *self._gaussian(), out)
        return out

    def select(self, rng: np.random.Generator, t: int, rows: Rows) -> np.ndarray:
        K, c, v = _kernels(), self.config, self.values
        idx = _row_index(rows, v.Q.shape[0])
        out = np.empty(idx.size, dtype=np.int64)
        if self.bernoulli:
            args = (self.successes, v.N, idx, c.prior_alpha, c.prior_beta, rng, out)
            K.call(K.select_thompson_beta, *args)
        else:
            K.call(K.select_thompson_gaussian, v.Q, v.N, idx, *self._gaussian(), rng, out)
        return out

    def update(self, actions: np.ndarray, rewards: np.ndarray, t: int) -> None:
        if self.bernoulli:
            if not np.all((rewards == 0.0) | (rewards == 1.0)):
                bad = rewards[(rewards != 0.0) & (rewards != 1.0)][0]
                raise ConfigError(
                    f"thompson with likelihood='bernoulli' needs rewards in {{0, 1}}, but the env "
                    f"paid {float(bad)!r}; use likelihood='gaussian'."
                )
            self.successes[np.arange(actions.shape[0]), actions] += rewards
        self.values.update(actions, rewards)

    def run(
        self, rng: np.random.Generator, batch: BanditBatch, t0: int, out: tuple[np.ndarray, ...]
    ) -> None:
        if self.bernoulli:  # make_policy refuses this pairing; a guard, not a user path
            raise ConfigError(
                "thompson with likelihood='bernoulli' cannot run on the Gaussian testbed."
            )
        K, v = _kernels(), self.values
        args = (v.Q, v.N, *self._gaussian(), rng, *_testbed(batch), *out)
        K.with_pcg_state(K.run_thompson_gaussian, *args)

    def greedy(self, rows: Rows) -> np.ndarray:
        return np.argmax(self.posterior_mean(rows), axis=-1)

    def tables(self) -> dict[str, np.ndarray]:
        return {**self.values.tables(), "successes": self.successes}

    def load_tables(self, d: dict[str, np.ndarray]) -> None:
        self.values.load_tables(d)
        self.successes[...] = d["successes"]


class GradientPolicy:
    """Soft-max over preferences ``H`` learned by stochastic gradient ascent (S&B eq. 2.12)."""

    def __init__(self, runs: int, k: int, alpha: float, baseline: bool) -> None:
        self.alpha = alpha
        self.baseline = baseline
        self.H = np.zeros((runs, k))
        self.reward_mean = np.zeros(runs)  # Rbar: average of the rewards seen so far
        self.reward_count = np.zeros(1, dtype=np.int64)  # an array so it saves with the tables
        self._pi: np.ndarray | None = None  # pi_t of all runs, from select to update of a step

    def probs(self, rows: Rows) -> np.ndarray:
        """``pi_t(a) = exp H(a) / sum_b exp H(b)``, shape ``(R, k)`` (eq. 2.11)."""
        K = _kernels()
        idx = _row_index(rows, self.H.shape[0])
        pi = np.empty((idx.size, self.H.shape[1]))
        K.call(K.softmax_rows, self.H, idx, pi)
        return pi

    def select(self, rng: np.random.Generator, t: int, rows: Rows) -> np.ndarray:
        K = _kernels()
        idx = _row_index(rows, self.H.shape[0])
        pi = np.empty((idx.size, self.H.shape[1]))
        out = np.empty(idx.size, dtype=np.int64)
        K.call(K.select_gradient, self.H, idx, rng, pi, out)
        if isinstance(rows, slice):  # the learning step: keep pi_t for the update
            self._pi = pi
        return out

    def update(self, actions: np.ndarray, rewards: np.ndarray, t: int) -> None:
        K = _kernels()
        pi = self.probs(slice(None)) if self._pi is None else self._pi
        self._pi = None
        n = int(self.reward_count[0])
        K.call(
            K.update_gradient,
            self.H,
            pi,
            np.asarray(actions, dtype=np.int64),
            np.asarray(rewards, dtype=np.float64),
            float(self.alpha),
            bool(self.baseline),
            self.reward_mean,
            n,
        )
        self.reward_count[0] = n + 1

    def run(
        self, rng: np.random.Generator, batch: BanditBatch, t0: int, out: tuple[np.ndarray, ...]
    ) -> None:
        K, n = _kernels(), int(self.reward_count[0])
        args = (self.H, float(self.alpha), bool(self.baseline), self.reward_mean, n, rng)
        K.with_pcg_state(K.run_gradient, *args, *_testbed(batch), *out)
        self.reward_count[0] = n + out[0].size
        self._pi = None

    def greedy(self, rows: Rows) -> np.ndarray:
        return np.argmax(self.H[rows], axis=-1)

    def tables(self) -> dict[str, np.ndarray]:
        return {"H": self.H, "reward_mean": self.reward_mean, "reward_count": self.reward_count}

    def load_tables(self, d: dict[str, np.ndarray]) -> None:
        self.H[...] = d["H"]
        self._pi = None
        self.reward_mean[...] = np.asarray(d["reward_mean"], dtype=float)
        self.reward_count[...] = d["reward_count"]


def make_policy(name: str, config: Any, batch: Batch, env: Any) -> Policy:
    """The policy object of algorithm ``name`` for ``batch`` (R runs of k arms)."""
    R, k = batch.runs, batch.k
    if name == "epsilon-greedy":
        epsilon = parse_schedule(config.epsilon, "epsilon", 0.0, 1.0)
        return ValuePolicy(ActionValues(R, k, config.alpha, config.q_init), epsilon=epsilon)
    if name == "ucb":
        return ValuePolicy(ActionValues(R, k, config.alpha, config.q_init), c=config.c)
    if name == "thompson":
        noise = config.noise_std
        if config.likelihood == "bernoulli" and isinstance(batch, BanditBatch):
            raise ConfigError(
                f"thompson with likelihood='bernoulli' needs rewards in {{0, 1}}; {env_name(env)} "
                "pays Gaussian rewards N(q*(a), reward_std^2). Use likelihood='gaussian' (the default)."
            )
        if noise is None:
            noise = float(getattr(getattr(env, "unwrapped", env), "reward_std", 1.0))
            if config.likelihood == "gaussian" and noise <= 0.0:
                raise ConfigError(
                    f"thompson needs reward noise > 0, but {env_name(env)} has reward_std = {noise!r}; "
                    "set noise_std to a small positive number."
                )
        return ThompsonPolicy(R, k, config, noise)
    if name == "gradient-bandit":
        return GradientPolicy(R, k, config.alpha, config.baseline)
    raise ConfigError(f"{name!r} is not a bandit algorithm; use one of {', '.join(CONFIGS)}.")


# ---------------------------------------------------------------------- the agent
Callback = Callable[["BanditAgent", int], "bool | None"]


class BanditAgent:
    """A bandit learner over ``R`` independent runs: the loop, the curves and the state.

    Use :func:`tdlab.make_agent` rather than building one directly.

    Attributes:
        batch: the ``R`` bandit problems.
        policy: the algorithm's tables and rules.
        steps: pulls taken by every run so far.

    >>> import tdlab
    >>> agent = tdlab.make_agent("ucb", "tdlab/Bandit-v0", runs=50, seed=0)
    >>> c = agent.learn(total_steps=200).curves()
    >>> c["mean_reward"].shape, int(c["step"][-1])
    ((200,), 200)
    >>> bool(c["optimal_fraction"][-50:].mean() > 0.5)
    True
    """

    kind = "bandit"

    def __init__(
        self,
        name: str,
        env: Any,
        config: Any,
        runs: int = 1,
        seed: int = 0,
        batched: bool | None = None,
    ) -> None:
        self.name = name
        self.env = env
        self.config = config
        self.runs = _positive_int("runs", runs)
        self.seed = int(seed)
        env_ss, learn_ss, act_ss = np.random.SeedSequence(self.seed).spawn(3)
        self.batch = make_batch(env, self.runs, np.random.default_rng(env_ss), batched)
        self.num_actions = self.batch.k
        self.rng = np.random.default_rng(learn_ss)
        # act(deterministic=False) draws from its own generator so acting never changes learning.
        self.act_rng = np.random.default_rng(act_ss)
        self.policy = make_policy(name, config, self.batch, env)
        self.steps = 0
        self.train_seconds = 0.0
        self._reward = np.zeros(0)
        self._optimal = np.zeros(0)
        self._regret = np.zeros(0)

    # -- the loop --------------------------------------------------------------
    def learn(
        self,
        total_steps: int | None = None,
        episodes: int | None = None,
        callback: Callback | None = None,
        callback_every: int = 100,
    ) -> BanditAgent:
        """Pull arms in every run until ``total_steps`` steps in all.

        ``total_steps`` is a total, so a resumed or chunked agent reaches the
        same numbers as one call. ``callback(agent, step)`` is called after
        every ``callback_every``-th step and after the last one; returning
        False stops after that step.
        """
        if episodes is not None:
            raise ConfigError(
                "bandits have no episodes (a bandit has one state and never ends); "
                "use total_steps (--steps) instead."
            )
        if total_steps is None:
            raise ConfigError("learn needs total_steps, the number of pulls per run.")
        target = _positive_int("total_steps", total_steps)
        every = _positive_int("callback_every", callback_every)
        self._reserve(target)
        t0 = time.perf_counter()
        rng, batch, policy, R = self.rng, self.batch, self.policy, self.runs
        if isinstance(batch, BanditBatch):
            # The testbed: one compiled call per chunk, a chunk ending at each callback point.
            while self.steps < target:
                done, end = self.steps, target
                if callback is not None:
                    end = min(target, (done // every + 1) * every)
                out = (self._reward[done:end], self._optimal[done:end], self._regret[done:end])
                policy.run(rng, batch, done, out)
                self.steps = end
                if callback is not None and callback(self, end) is False:
                    break
            self.train_seconds += time.perf_counter() - t0
            return self
        all_rows = slice(None)
        while self.steps < target:
            t = self.steps + 1
            actions = policy.select(rng, t, all_rows)
            reward, regret, hit = batch.step(actions)
            policy.update(actions, reward, t)
            self._reward[t - 1] = reward.sum() / R
            self._optimal[t - 1] = hit.sum() / R
            self._regret[t - 1] = regret.sum() / R
            self.steps = t
            if callback is not None and (t % every == 0 or t == target):
                if callback(self, t) is False:
                    break
        self.train_seconds += time.perf_counter() - t0
        return self

    def _reserve(self, n: int) -> None:
        """Grow the per-step curve arrays to hold ``n`` steps."""
        if self._reward.size >= n:
            return

        def grow(a: np.ndarray) -> np.ndarray:
            out = np.zeros(n)
            out[: self.steps] = a[: self.steps]
            return out

        self._reward, self._optimal, self._regret = (
            grow(self._reward),
            grow(self._optimal),
            grow(self._regret),
        )

    def curves(self) -> dict[str, np.ndarray]:
        """Learning curves averaged over runs, each of shape ``(T,)`` for the ``T`` steps so far.

        Keys: ``step`` (1..T), ``mean_reward``, ``optimal_fraction`` (runs that
        pulled an optimal arm), ``regret`` (mean cumulative regret
        ``sum_t max q* - q*(A_t)``). Optimal fraction and regret are NaN on
        envs that do not report them.
        """
        T = self.steps
        return {
            "step": np.arange(1, T + 1),
            "mean_reward": self._reward[:T].copy(),
            "optimal_fraction": self._optimal[:T].copy(),
            "regret": np.cumsum(self._regret[:T]),
        }

    # -- acting ----------------------------------------------------------------
    def act(self, obs: Any = 0, deterministic: bool = True, run: int = 0) -> int:
        """The arm run ``run`` would pull now: greedy on its estimates, or sampled from its policy.

        ``deterministic=True`` returns the arm with the best estimate (value,
        posterior mean or preference; ties to the lowest arm). Otherwise the
        algorithm's own rule chooses (exploration included), with a generator
        of its own, so acting does not change what ``learn`` does next.
        """
        if isinstance(obs, bool) or not isinstance(obs, (int, np.integer)) or int(obs) != 0:
            raise ConfigError(f"a bandit has a single state, obs 0; got {obs!r}.")
        if isinstance(run, bool) or not isinstance(run, (int, np.integer)):
            raise ConfigError(f"run must be an integer in [0, {self.runs - 1}], got {run!r}.")
        if not 0 <= run < self.runs:
            raise ConfigError(f"run must be an integer in [0, {self.runs - 1}], got {run!r}.")
        rows = np.array([int(run)])
        if deterministic:
            return int(self.policy.greedy(rows)[0])
        return int(self.policy.select(self.act_rng, self.steps + 1, rows)[0])

    # -- state -----------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume exactly: tables, curves, testbed and RNG states."""
        T = self.steps
        return {
            "algo": self.name,
            "config": dataclasses.asdict(self.config),
            "runs": self.runs,
            "seed": self.seed,
            "steps": T,
            "train_seconds": self.train_seconds,
            "tables": {k: v.copy() for k, v in self.policy.tables().items()},
            "curves": {
                "mean_reward": self._reward[:T].copy(),
                "optimal_fraction": self._optimal[:T].copy(),
                "regret": self._regret[:T].copy(),
            },
            "rng": self.rng.bit_generator.state,
            "act_rng": self.act_rng.bit_generator.state,
            "env": self.batch.state_dict(),
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`; algorithm, config and run count must match."""
        if d["algo"] != self.name or int(d["runs"]) != self.runs:
            raise ConfigError(
                f"this checkpoint is of {d['algo']} with {d['runs']} runs; the agent is "
                f"{self.name} with {self.runs} runs."
            )
        # None-valued fields are compared as absent (TOML, for one, cannot store None).
        mine = {k: v for k, v in dataclasses.asdict(self.config).items() if v is not None}
        theirs = {k: v for k, v in dict(d["config"]).items() if v is not None}
        if theirs != mine:
            raise ConfigError(
                f"this checkpoint was made with {d['config']}; the agent has {mine}. "
                "Build the agent with the checkpoint's hyperparameters."
            )
        tables = self.policy.tables()
        for key, table in tables.items():
            got = np.asarray(d["tables"].get(key))
            if got.shape != table.shape:
                raise ConfigError(
                    f"checkpoint table {key!r} has shape {got.shape}; this agent's is {table.shape}."
                )
        self.batch.load_state_dict(d["env"])
        self.policy.load_tables({k: np.asarray(d["tables"][k]) for k in tables})
        T = int(d["steps"])
        self.steps = 0
        self._reward, self._optimal, self._regret = np.zeros(0), np.zeros(0), np.zeros(0)
        self._reserve(T)
        c = d["curves"]
        self._reward[:T] = np.asarray(c["mean_reward"], dtype=float)
        self._optimal[:T] = np.asarray(c["optimal_fraction"], dtype=float)
        self._regret[:T] = np.asarray(c["regret"], dtype=float)
        self.steps = T
        self.train_seconds = float(d["train_seconds"])
        self.rng.bit_generator.state = d["rng"]
        self.act_rng.bit_generator.state = d["act_rng"]


# ---------------------------------------------------------------------- registry hooks
def config_class(name: str) -> type:
    """The config dataclass of bandit algorithm ``name``."""
    if name not in CONFIGS:
        raise ConfigError(f"{name!r} is not a bandit algorithm; use one of {', '.join(CONFIGS)}.")
    return CONFIGS[name]


def build(
    name: str,
    env: Any,
    config: Any,
    runs: int = 1,
    seed: int = 0,
    batched: bool | None = None,
) -> BanditAgent:
    """The agent of :func:`tdlab.make_agent` for the bandit algorithms."""
    if not isinstance(config, config_class(name)):
        raise ConfigError(
            f"{name} needs a {config_class(name).__name__}, got {type(config).__name__}."
        )
    return BanditAgent(name, env, config, runs=runs, seed=seed, batched=batched)
