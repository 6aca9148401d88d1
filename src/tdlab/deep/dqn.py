"""Deep Q-networks: DQN and its family on one switchboard.

Papers and what each switch does:

* DQN (Mnih et al. 2015, Nature): experience replay, a target network copied
  every ``target_update_interval`` env steps, epsilon-greedy exploration decayed
  linearly over ``exploration_fraction`` of training, Huber loss and gradient
  clipping. ``tau < 1`` makes the copy a Polyak average (Lillicrap et al. 2016).
* Double DQN (van Hasselt, Guez & Silver 2016), ``double=True``: the online net
  picks ``argmax_a Q(s', a)`` and the target net values it.
* Dueling networks (Wang et al. 2016), ``dueling=True``: ``Q = V + A - mean(A)``.
* Prioritized replay (Schaul et al. 2016), ``prioritized=True``: proportional
  priorities on a sum tree, importance-sampling weights with beta annealed to 1.
* n-step returns (Sutton 1988; Hessel et al. 2018), ``n_step > 1``: targets
  ``sum_k gamma^k r_{t+k} + gamma^n max_a Q'(s_{t+n}, a)``, cut at episode ends.
* Action masks: when the env reports ``info["action_mask"]``, exploration draws
  only legal actions, the greedy action is the best legal one, and the target's
  max runs over the legal actions of ``s'`` only.

Details that change results (all as in Stable-Baselines3's DQN, whose
hyperparameter names and defaults this follows, so RL-Zoo configs carry over):
``train_freq`` and ``target_update_interval`` count env steps per env (vector
steps); ``gradient_steps`` updates follow every ``train_freq`` vector steps once
``learning_starts`` env steps are stored; the target net is updated between
bursts of gradient steps, never inside one. Truncated transitions bootstrap from
the final observation; terminated ones do not.

The env-step bookkeeping, burst sampling, loss checks, Polyak step and the replay
and RNG parts of the checkpoint are :mod:`tdlab.deep.offpolicy`'s, shared with SAC
and TD3; this module holds the Q-network, exploration and the TD targets.

Speed: a burst of ``gradient_steps`` updates draws all its sample indices at
once, gathers them from the preallocated buffer in one indexing operation, and,
for plain DQN without prioritization, computes every update's target with a
single forward pass of the (fixed) target network. Losses and gradient norms
stay on the device until the burst ends, when one check guards against
non-finite values. Exploration steps skip the network when every env explores.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from tdlab.deep import common, offpolicy
from tdlab.deep.common import (
    NonFiniteError,
    VecRunner,
    check_choice,
    check_fraction,
    check_hidden,
    check_positive,
    require_torch,
)
from tdlab.errors import ConfigError


@dataclasses.dataclass
class DQNConfig:
    """Hyperparameters of :class:`DQN` (Stable-Baselines3 names and defaults).

    Attributes:
        learning_rate: Adam step size, > 0.
        buffer_size: replay capacity in transitions.
        learning_starts: env steps collected before the first update.
        batch_size: transitions per gradient step.
        tau: target update coefficient in (0, 1]; 1 is a hard copy.
        gamma: discount factor in [0, 1].
        train_freq: vector env steps between bursts of updates.
        gradient_steps: updates per burst (-1: as many as env steps collected since the last).
        target_update_interval: env steps between target updates.
        exploration_fraction: fraction of training over which epsilon decays linearly.
        exploration_initial_eps: epsilon at the start.
        exploration_final_eps: epsilon after the decay.
        exploration_decay: if set, epsilon decays multiplicatively by this factor per
            env step after ``learning_starts`` (the textbook chapter's 0.995) instead
            of linearly, down to ``exploration_final_eps``.
        max_grad_norm: gradient norm clip, > 0 (``inf``: no clipping).
        loss: "huber" (smooth L1, as in the Nature paper's clipped error) or "mse".
        net_arch: hidden layer sizes of the Q-network.
        activation: hidden activation ("relu", "tanh", ...).
        double: Double DQN targets.
        dueling: dueling network head.
        prioritized: prioritized experience replay.
        per_alpha: prioritization exponent in [0, 1].
        per_beta0: initial importance-sampling exponent in [0, 1] (annealed to 1).
        per_eps: added to |TD error| before prioritizing, > 0.
        n_step: steps per return in the target.
        num_envs: copies of the env stepped together.
        vectorization: "sync" (one process) or "async" (a process per env).
        device: "cpu", "cuda", "cuda:N", "mps" or "auto".
        torch_threads: torch intra-op threads (0: torch's default; 1 is fastest for
            small networks on a 2-core machine).
    """

    learning_rate: float = 1e-4
    buffer_size: int = 1_000_000
    learning_starts: int = 100
    batch_size: int = 32
    tau: float = 1.0
    gamma: float = 0.99
    train_freq: int = 4
    gradient_steps: int = 1
    target_update_interval: int = 10_000
    exploration_fraction: float = 0.1
    exploration_initial_eps: float = 1.0
    exploration_final_eps: float = 0.05
    exploration_decay: float | None = None
    max_grad_norm: float = 10.0
    loss: str = "huber"
    net_arch: list[int] = dataclasses.field(default_factory=lambda: [64, 64])
    activation: str = "relu"
    double: bool = False
    dueling: bool = False
    prioritized: bool = False
    per_alpha: float = 0.6
    per_beta0: float = 0.4
    per_eps: float = 1e-6
    n_step: int = 1
    num_envs: int = 1
    vectorization: str = "sync"
    device: str = "cpu"
    torch_threads: int = 1

    def __post_init__(self) -> None:
        check_positive("learning_rate", self.learning_rate)
        check_positive("buffer_size", self.buffer_size, integer=True)
        check_positive("learning_starts", self.learning_starts, integer=True, allow_zero=True)
        check_positive("batch_size", self.batch_size, integer=True)
        check_fraction("tau", self.tau, open_low=True)
        check_fraction("gamma", self.gamma)
        check_positive("train_freq", self.train_freq, integer=True)
        if self.gradient_steps != -1:
            check_positive("gradient_steps", self.gradient_steps, integer=True)
        check_positive("target_update_interval", self.target_update_interval, integer=True)
        check_fraction("exploration_fraction", self.exploration_fraction)
        check_fraction("exploration_initial_eps", self.exploration_initial_eps)
        check_fraction("exploration_final_eps", self.exploration_final_eps)
        if self.exploration_decay is not None:
            check_fraction("exploration_decay", self.exploration_decay, open_low=True)
        common.check_clip("max_grad_norm", self.max_grad_norm)
        check_choice("loss", self.loss, ("huber", "mse"))
        self.net_arch = check_hidden("net_arch", self.net_arch)
        for name in ("double", "dueling", "prioritized"):
            if not isinstance(getattr(self, name), bool):
                raise ConfigError(f"{name} must be true or false, got {getattr(self, name)!r}.")
        check_fraction("per_alpha", self.per_alpha)
        check_fraction("per_beta0", self.per_beta0)
        check_positive("per_eps", self.per_eps)
        check_positive("n_step", self.n_step, integer=True)
        check_positive("num_envs", self.num_envs, integer=True)
        if self.buffer_size < self.num_envs:
            raise ConfigError(
                f"buffer_size = {self.buffer_size} must be at least num_envs = {self.num_envs}."
            )
        check_choice("vectorization", self.vectorization, ("sync", "async"))
        check_positive("torch_threads", self.torch_threads, integer=True, allow_zero=True)


class DQN:
    """A DQN learner for one Gymnasium env (copied ``num_envs`` times).

    Args:
        env: a Gymnasium env with a Discrete action space (or a same-step-autoreset VectorEnv).
        config: the hyperparameters.
        seed: seeds the network initialisation, exploration, replay sampling and env resets.

    >>> import tdlab
    >>> agent = tdlab.make_agent("dqn", "CartPole-v1", learning_starts=50, seed=0)
    >>> _ = agent.learn(total_steps=200)
    >>> agent.steps, agent.act(agent.env.reset(seed=0)[0]) in (0, 1)
    (200, True)
    """

    kind = "episodic"
    runs = 1

    def __init__(self, env: Any, config: DQNConfig, seed: int = 0, name: str = "dqn") -> None:
        torch = require_torch()
        from tdlab.deep.nets import QNetwork
        from tdlab.deep.replay import NStepAccumulator, PrioritizedReplayBuffer, ReplayBuffer

        common.set_torch_threads(config.torch_threads or None)
        self.name = name
        self.env = env
        self.config = c = config
        self.seed = int(seed)
        self.gamma = float(c.gamma)
        self.n_actions = common.discrete_actions(env, name)
        self.device = common.resolve_device(c.device)
        self.runner = VecRunner(env, c.num_envs, self.seed, c.vectorization, self.n_actions)
        self.obs_space = self.runner.venv.single_observation_space
        packer = self.runner.packer
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(np.random.SeedSequence([self.seed, 0xD0]).generate_state(1)[0])
            self.q = QNetwork(
                self.obs_space, self.n_actions, c.net_arch, c.activation, dueling=c.dueling
            ).to(self.device)
            self.q_target = QNetwork(
                self.obs_space, self.n_actions, c.net_arch, c.activation, dueling=c.dueling
            ).to(self.device)
        self.q_target.load_state_dict(self.q.state_dict())
        self.q_target.requires_grad_(False)
        self._params = list(self.q.parameters())
        self.optimizer = common.adam(self._params, c.learning_rate, self.device)
        self._polyak = offpolicy.Polyak(self.q, self.q_target, c.tau)
        self.rng = np.random.default_rng(np.random.SeedSequence([self.seed, 0xD1]))
        self.mask_dim = self.n_actions if _env_has_masks(env) else None
        buf_args = (
            c.buffer_size,
            packer.shape,
            packer.dtype,
            (),
            np.int64,
            self.runner.n,
            self.mask_dim,
        )
        self.buffer: Any = (
            PrioritizedReplayBuffer(
                *buf_args, alpha=c.per_alpha, beta0=c.per_beta0, beta_steps=1, eps=c.per_eps
            )
            if c.prioritized
            else ReplayBuffer(*buf_args)
        )
        self.nstep = NStepAccumulator(c.n_step, c.gamma, self.runner.n) if c.n_step > 1 else None
        logging.getLogger("tdlab.run").info(self.buffer.describe())
        self.core = offpolicy.OffPolicyCore(
            self.runner,
            self.buffer,
            self.rng,
            self.device,
            learning_starts=c.learning_starts,
            train_freq=c.train_freq,
            gradient_steps=c.gradient_steps,
            batch_size=c.batch_size,
        )
        watched = {"loss": "loss"}
        if math.isfinite(c.max_grad_norm):
            watched["grad_norm"] = "gradient"
        self.watch = offpolicy.LossWatch(watched)
        self.horizon: int | None = None
        self.train_seconds = 0.0
        self.last_loss: float | None = None
        #: Compute a burst's targets in one pass when they cannot change inside it (plain
        #: DQN, uniform replay); False takes the update-by-update path (for tests).
        self.batch_targets = True

    # -- the harness's view ---------------------------------------------------------
    @property
    def steps(self) -> int:
        return self.runner.steps

    @property
    def episodes(self) -> np.ndarray:
        return self.runner.episodes

    @property
    def log(self) -> Any:
        return self.runner.log

    @property
    def updates(self) -> int:
        return self.core.updates

    @property
    def vector_steps(self) -> int:
        return self.core.vector_steps

    def set_horizon(self, total_steps: int) -> None:
        """The run's planned length, which the linear epsilon and beta schedules span."""
        self.horizon = int(total_steps)
        if self.config.prioritized:
            self.buffer.beta_steps = max(1, self.horizon)

    def epsilon(self, steps: int | None = None) -> float:
        """Exploration rate after ``steps`` env steps (default: now)."""
        c = self.config
        t = self.steps if steps is None else steps
        if c.exploration_decay is not None:
            k = max(0, t - c.learning_starts)
            return max(c.exploration_final_eps, c.exploration_initial_eps * c.exploration_decay**k)
        if self.horizon is None:
            raise ConfigError(
                "dqn's linear epsilon schedule spans the run's length; train with --steps N "
                "(or set exploration_decay for a per-step decay)."
            )
        return common.linear_schedule(
            c.exploration_initial_eps,
            c.exploration_final_eps,
            c.exploration_fraction,
            t / max(1, self.horizon),
        )

    @property
    def progress_stats(self) -> dict[str, float]:
        out = {"eps": self.epsilon()} if self.horizon or self.config.exploration_decay else {}
        if self.last_loss is not None:
            out["loss"] = self.last_loss
        return out

    # -- acting -------------------------------------------------------------------
    def q_values(self, obs: Any) -> np.ndarray:
        """Q-values of a batch of observations (leading batch axis), shape ``(B, A)``."""
        torch = require_torch()
        packed = self.runner.packer.pack(obs)
        with torch.inference_mode():
            q = self.q(self.runner.packer.to_tensor(packed, self.device))
        return q.cpu().numpy()

    def act(self, obs: Any, deterministic: bool = True, action_mask: Any = None) -> int:
        """The greedy (or epsilon-greedy) action for one observation."""
        batch = offpolicy.add_batch_axis(obs)
        mask = None if action_mask is None else np.asarray(action_mask, dtype=bool)[None]
        eps = 0.0 if deterministic else self.epsilon()
        return int(self._actions(self.runner.packer.pack(batch), mask, eps)[0])

    def _actions(self, packed: np.ndarray, mask: np.ndarray | None, eps: float) -> np.ndarray:
        torch = require_torch()
        n = packed.shape[0]
        explore: Any = (self.rng.random(n) < eps) if eps > 0 else np.zeros(n, dtype=bool)
        explore = np.asarray(explore, dtype=bool)
        actions = np.empty(n, dtype=np.int64)
        if explore.any():
            if mask is None:
                actions[explore] = self.rng.integers(0, self.n_actions, int(explore.sum()))
            else:
                actions[explore] = _random_legal(mask[explore], self.rng)
        if not explore.all():
            greedy = ~explore
            with torch.inference_mode():
                q = self.q(self.runner.packer.to_tensor(packed[greedy], self.device))
                if mask is not None:
                    q = q.masked_fill(~torch.from_numpy(mask[greedy]).to(self.device), -math.inf)
                actions[greedy] = q.argmax(dim=1).cpu().numpy()
        return actions

    # -- learning -----------------------------------------------------------------
    def learn(
        self,
        total_steps: int | None = None,
        episodes: int | None = None,
        callback: Callable[[Any, np.ndarray], bool | None] | None = None,
    ) -> DQN:
        """Train to ``total_steps`` env steps or ``episodes`` finished episodes (totals).

        ``callback(agent, rows)`` follows every vector step that finished episodes
        (rows as in metrics.csv) and the end of the call (empty rows); returning
        False stops after that step. The next call continues where this one stopped.
        """
        nstep = self.nstep
        common.drive(
            self,
            total_steps,
            episodes,
            callback,
            self._env_step,
            on_reset=None if nstep is None else nstep.reset,
        )
        return self

    def _env_step(self, wall0: float) -> np.ndarray:
        c, runner = self.config, self.runner
        obs, mask = runner.obs, runner.mask
        assert obs is not None
        actions = self._actions(obs, mask, self.epsilon())
        _, reward, term, trunc, real_next, next_mask, rows = runner.step(actions, wall0)
        if self.mask_dim is None:
            next_mask = None
        elif next_mask is None:
            next_mask = np.ones((runner.n, self.n_actions), dtype=bool)
        if self.nstep is None:
            extra = {} if next_mask is None else {"next_mask": next_mask}
            self.buffer.add(
                obs, actions, reward, real_next, term, trunc, c.gamma, check=False, **extra
            )
        else:
            out = self.nstep.push(obs, actions, reward, real_next, term, trunc, next_mask=next_mask)
            if out["reward"].size:
                self.buffer.add(**out, check=False)
        g = self.core.stored()
        if g:
            self._train(g)
        # between bursts, never inside one; counted in vector steps, as SB3
        if self.core.vector_steps % max(c.target_update_interval // runner.n, 1) == 0:
            self._polyak()
        return rows

    def _train(self, gradient_steps: int) -> None:
        """``gradient_steps`` updates on replayed batches (the target net fixed throughout)."""
        torch = require_torch()
        c, core = self.config, self.core
        F = torch.nn.functional
        packer, dev = self.runner.packer, self.device
        B = c.batch_size
        per = c.prioritized
        batched_targets = self.batch_targets and not (per or c.double)
        if not per:
            tensors = core.burst(gradient_steps)
            if batched_targets:
                with torch.no_grad():
                    all_targets = self._targets(tensors)
        for k in range(gradient_steps):
            if per:
                data = self.buffer.sample(B, self.rng, self.steps)
                t = offpolicy.batch_tensors(data, packer, dev)
                weights = torch.from_numpy(data["weights"]).to(dev)
            else:
                t = core.batch(tensors, k, gradient_steps)
                weights = None
            if batched_targets:
                target = all_targets[k * B : (k + 1) * B]
            else:
                with torch.no_grad():
                    target = self._targets(t)
            q = self.q(t["obs"]).gather(1, t["action"][:, None]).squeeze(1)
            if c.loss == "huber":
                per_sample = F.smooth_l1_loss(q, target, reduction="none")
            else:
                per_sample = F.mse_loss(q, target, reduction="none")
            loss = per_sample.mean() if weights is None else (weights * per_sample).mean()
            self.optimizer.zero_grad(set_to_none=True)
            loss.backward()
            core.updates += 1
            if math.isfinite(c.max_grad_norm):
                norm = torch.nn.utils.clip_grad_norm_(self._params, c.max_grad_norm, foreach=True)
                self.watch.add(core.updates, grad_norm=norm)
            self.optimizer.step()
            self.watch.add(core.updates, loss=loss.detach())
            if per:
                td = (q.detach() - target).abs().cpu().numpy()
                if not np.isfinite(td).all():
                    raise NonFiniteError("TD error", self.steps, f"update {core.updates}")
                self.buffer.update_priorities(data["indices"], td)
        means = self.watch.check(self.steps)  # once per burst: one host sync
        if means is not None:
            self.last_loss = means["loss"]

    def _targets(self, t: dict[str, Any]) -> Any:
        """``r + discount * (1 - terminated) * Q'(s', a*)`` (a* by the target or, double, the online net)."""
        torch = require_torch()
        next_q = self.q_target(t["next_obs"])
        mask = t.get("next_mask")
        if self.config.double:
            online = self.q(t["next_obs"])
            if mask is not None:
                online = online.masked_fill(~mask, -math.inf)
            best = next_q.gather(1, online.argmax(dim=1, keepdim=True)).squeeze(1)
        else:
            if mask is not None:
                next_q = next_q.masked_fill(~mask, -math.inf)
            best = next_q.max(dim=1).values
        if mask is not None:  # a state with no legal action has no future value
            best = torch.where(mask.any(dim=1), best, torch.zeros_like(best))
        return t["reward"] + t["live_discount"] * best

    # -- state ----------------------------------------------------------------------
    def modules(self) -> dict[str, Any]:
        return {"q": self.q, "q_target": self.q_target}

    def policy_module(self) -> Any:
        """The network that maps a batch of observations to Q-values (for export)."""
        return self.q

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume: weights (safetensors bytes), optimizer, replay, RNGs."""
        return {
            "algo": self.name,
            "config": dataclasses.asdict(self.config),
            "seed": self.seed,
            "weights": common.module_bytes(self.modules()),
            "optimizer": common.optimizer_state(self.optimizer),
            **self.core.state_dict(
                horizon=self.horizon, train_seconds=self.train_seconds, last_loss=self.last_loss
            ),
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore :meth:`state_dict` (episodes in flight restart: see :mod:`tdlab.deep.common`)."""
        common.check_algo(d, self.name)
        common.load_module_bytes(d["weights"], self.modules())
        common.load_optimizer_state(self.optimizer, d["optimizer"])
        k = self.core.load_state_dict(d)
        self.horizon = None if k["horizon"] is None else int(k["horizon"])
        if self.horizon is not None:
            self.set_horizon(self.horizon)
        self.train_seconds = float(k["train_seconds"])
        self.last_loss = None if k["last_loss"] is None else float(k["last_loss"])
        self.watch.clear()
        if self.nstep is not None:
            self.nstep.reset()

    def close(self) -> None:
        self.runner.close()


# ---------------------------------------------------------------------- helpers
def _env_has_masks(env: Any) -> bool:
    """Whether the env reports ``info["action_mask"]`` (looked up once, on a throwaway reset)."""
    declared = getattr(env, "has_action_masks", None)  # a vector env that says so (tdlab.marl)
    if declared is not None:
        return bool(declared)
    try:
        probe = common._copy_env(env)
        _, info = probe.reset(seed=0)
        probe.close()
    except Exception:  # an env that cannot be copied: assume no masks
        return False
    return isinstance(info, dict) and "action_mask" in info


def _random_legal(mask: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A uniformly random legal action per row of ``mask`` (any action where none is legal)."""
    mask = np.where(mask.any(axis=1, keepdims=True), mask, True)
    u = rng.random(mask.shape[0]) * mask.sum(axis=1)
    return np.argmax(np.cumsum(mask, axis=1) > u[:, None], axis=1)


# ---------------------------------------------------------------------- registry hooks
def config_class(name: str) -> type:
    return DQNConfig


def build(
    name: str, env: Any, config: DQNConfig, runs: int = 1, seed: int = 0, batched: Any = None
) -> DQN:
    if runs != 1:
        raise ConfigError(
            f"{name} learns one run at a time; use --runs 1 (run seeds side by side with "
            "tdlab sweep, or several --seed values)."
        )
    return DQN(env, config, seed=seed, name=name)
