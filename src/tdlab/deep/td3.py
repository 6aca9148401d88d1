"""Twin delayed deep deterministic policy gradient (TD3) for continuous (Box) actions.

Paper: Fujimoto, van Hoof & Meger (2018), "Addressing Function Approximation Error
in Actor-Critic Methods" (ICML), Algorithm 1, and the authors' reference code
(sfujimoto/TD3). Hyperparameter names and defaults follow Stable-Baselines3's TD3,
so RL-Zoo configs carry over.

The three changes TD3 makes to DDPG, and the other details that change results:

* **Clipped double Q-learning**: two critics (one stacked
  :class:`~tdlab.deep.sac.TwinQ` module, as SAC's), each regressed on the same target
  ``y = r + gamma (1 - terminated) min_i Q'_i(s', a~)`` taken from the *target*
  critics; the critic loss is the sum of the two mean squared errors (the authors'
  and SB3's).
* **Target policy smoothing**: ``a~ = clip(mu'(s') + clip(eps, -c, c), -1, 1)`` with
  ``eps ~ N(0, target_policy_noise^2)`` and ``c = target_noise_clip``, from the
  target actor ``mu'`` (:func:`smoothed_target_action`).
* **Delayed policy updates**: the actor and all target networks change only on every
  ``policy_delay``-th critic update (counted over the whole run, so updates 2, 4, ...
  with the default 2, as SB3's ``_n_updates % policy_delay == 0``). The actor step
  maximizes ``Q_1(s, mu(s))`` (the first critic only) against the critics just
  updated; its backward pass stops at the actor's parameters. Then both the critic
  and the actor targets move ``tau`` of the way to the online networks (Polyak).
* **The squashed action space is the one learned in**: the actor is ``mu(s) =
  tanh(MLP(s))`` in ``[-1, 1]^A`` (SB3's actor; the authors' is ``max_action *
  tanh``), replay stores actions there, and the env sees ``low + (a + 1) (high -
  low) / 2``. So both noises are fractions of the half-range of every action
  dimension: 0.2 and 0.5 mean what the paper's do for a symmetric box (the authors
  scale them by ``max_action``; SB3 adds them in its scaled space, as here).
* **Exploration**: ``a = clip(mu(s) + N(0, action_noise^2), -1, 1)`` in the squashed
  space (SB3's ``NormalActionNoise`` added to the scaled action; the paper's
  ``N(0, 0.1)``). SB3's default is no noise, the RL-Zoo's Pendulum setting and the
  paper's 0.1, tdlab's default. The first ``learning_starts`` env steps act
  uniformly at random in the box (the authors' ``start_timesteps``; no noise added).
* **Time limits**: truncated transitions bootstrap from the final observation;
  terminated ones do not (``live_discount`` of :func:`tdlab.deep.offpolicy.batch_tensors`).

The env-step bookkeeping (``learning_starts``, ``train_freq``, ``gradient_steps``),
burst sampling, loss checks, the Polyak step and the replay and RNG parts of the
checkpoint are :mod:`tdlab.deep.offpolicy`'s, shared with DQN and SAC. Speed: a
burst's replay samples are gathered in one indexing operation and its smoothing
noise drawn in one call; both critics run as one batched module, the actor loss
evaluates ``Q_1`` alone, the Polyak step is one fused ``lerp`` over the actor and
the critics, and losses stay on the device until the periodic NaN/inf check.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable, Sequence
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
)
from tdlab.errors import ConfigError, MissingDependencyError

try:
    import torch
    from torch import nn
except ModuleNotFoundError as e:  # the deep extra is optional; say how to get it
    raise MissingDependencyError(
        "tdlab.deep.td3 needs PyTorch; install the deep extra: pip install 'tdlab[deep]'."
    ) from e

from tdlab.deep.sac import TwinQ

#: The exploration noises of :class:`TD3Config` (``noise_type``).
NOISE_TYPES = ("normal", "ornstein-uhlenbeck")


@dataclasses.dataclass
class TD3Config:
    """Hyperparameters of :class:`TD3` (Stable-Baselines3 names and defaults).

    Attributes:
        learning_rate: Adam step size of the actor and the critics, > 0.
        buffer_size: replay capacity in transitions.
        learning_starts: env steps of uniformly random actions before the first update.
        batch_size: transitions per gradient step.
        tau: Polyak coefficient of the target actor and critics in (0, 1]; 1 is a hard copy.
        gamma: discount factor in [0, 1].
        train_freq: vector env steps between bursts of updates.
        gradient_steps: updates per burst (-1: as many as env steps collected since the last).
        policy_delay: critic updates per actor (and target) update, counted over the run.
        target_policy_noise: standard deviation of the target policy smoothing noise, as a
            fraction of each action dimension's half-range, >= 0.
        target_noise_clip: the smoothing noise is clipped to ``+-target_noise_clip``, >= 0.
        action_noise: standard deviation of the Gaussian exploration noise added to the
            actor's action, as a fraction of the half-range, >= 0 (0: none, SB3's default;
            the paper and RL-Zoo's ``noise_std`` use 0.1).
        noise_type: "normal" (independent Gaussian noise every step, the paper's) or
            "ornstein-uhlenbeck" (noise correlated in time, as DDPG's and RL-Zoo's
            MountainCarContinuous setting: ``x <- x - noise_theta x dt + action_noise
            sqrt(dt) N(0, 1)`` per env, reset to 0 when its episode ends; SB3's
            ``OrnsteinUhlenbeckActionNoise`` with its defaults theta 0.15, dt 0.01).
        noise_theta: the Ornstein-Uhlenbeck process's mean reversion rate, > 0.
        noise_dt: the Ornstein-Uhlenbeck process's time step, > 0.
        net_arch: hidden layer sizes of the actor and of each critic.
        activation: hidden activation ("relu", "tanh", ...).
        max_grad_norm: gradient norm clip of the actor and of the critics, > 0
            (``inf``: no clipping, as SB3's TD3).
        num_envs: copies of the env stepped together.
        vectorization: "sync" (one process) or "async" (a process per env).
        device: "cpu", "cuda", "cuda:N", "mps" or "auto".
        torch_threads: torch intra-op threads (0: torch's default; 1 is fastest for
            small networks on a 2-core machine).
    """

    learning_rate: float = 1e-3
    buffer_size: int = 1_000_000
    learning_starts: int = 100
    batch_size: int = 256
    tau: float = 0.005
    gamma: float = 0.99
    train_freq: int = 1
    gradient_steps: int = 1
    policy_delay: int = 2
    target_policy_noise: float = 0.2
    target_noise_clip: float = 0.5
    action_noise: float = 0.1
    noise_type: str = "normal"
    noise_theta: float = 0.15
    noise_dt: float = 1e-2
    net_arch: list[int] = dataclasses.field(default_factory=lambda: [400, 300])
    activation: str = "relu"
    max_grad_norm: float = math.inf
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
        check_positive("policy_delay", self.policy_delay, integer=True)
        for name in ("target_policy_noise", "target_noise_clip", "action_noise"):
            setattr(self, name, check_positive(name, getattr(self, name), allow_zero=True))
        check_choice("noise_type", self.noise_type, NOISE_TYPES)
        check_positive("noise_theta", self.noise_theta)
        check_positive("noise_dt", self.noise_dt)
        if self.noise_type == "normal" and (self.noise_theta, self.noise_dt) != (0.15, 1e-2):
            warnings.warn(
                "noise_theta and noise_dt only matter with noise_type = 'ornstein-uhlenbeck'; "
                "this TD3 adds white Gaussian noise.",
                stacklevel=3,
            )
        self.net_arch = check_hidden("net_arch", self.net_arch)
        common.check_clip("max_grad_norm", self.max_grad_norm)
        check_positive("num_envs", self.num_envs, integer=True)
        if self.buffer_size < self.num_envs:
            raise ConfigError(
                f"buffer_size = {self.buffer_size} must be at least num_envs = {self.num_envs}."
            )
        check_choice("vectorization", self.vectorization, ("sync", "async"))
        check_positive("torch_threads", self.torch_threads, integer=True, allow_zero=True)


# ---------------------------------------------------------------------- math
def smoothed_target_action(
    mu: torch.Tensor, noise: torch.Tensor, sigma: float, noise_clip: float
) -> torch.Tensor:
    """Target policy smoothing: ``clip(mu + clip(sigma * noise, -c, c), -1, 1)``.

    Args:
        mu: the target actor's squashed actions ``(B, A)`` in ``[-1, 1]``.
        noise: standard normal ``(B, A)``.
        sigma: the noise's standard deviation (``target_policy_noise``).
        noise_clip: ``c`` (``target_noise_clip``).

    >>> mu = torch.tensor([[0.0, 0.9, -0.9]])
    >>> smoothed_target_action(mu, torch.tensor([[1.0, 5.0, -5.0]]), 0.2, 0.5).tolist()
    [[0.20000000298023224, 1.0, -1.0]]
    """
    eps = (sigma * noise).clamp(-noise_clip, noise_clip)
    return (mu + eps).clamp(-1.0, 1.0)


# ---------------------------------------------------------------------- networks
class DeterministicActor(nn.Module):
    """``mu(s) = tanh(Linear(MLP(s)))`` in ``[-1, 1]^A`` (SB3's TD3 actor, PyTorch's init)."""

    def __init__(
        self, observation_space: Any, action_dim: int, hidden: Sequence[int], activation: str
    ) -> None:
        super().__init__()
        from tdlab.deep.nets import make_encoder

        self.encoder = make_encoder(observation_space, hidden, activation)
        self.head = nn.Linear(self.encoder.out_dim, int(action_dim))

    def forward(self, obs: Any) -> torch.Tensor:
        """``(B, A)`` squashed actions."""
        return torch.tanh(self.head(self.encoder(obs)))


class EnvUnitsPolicy(nn.Module):
    """Observations to the actor's action in the env's units: ``loc + scale mu(s)``.

    Output ``(B, *action_shape)``; what :meth:`TD3.act` computes and what
    :meth:`TD3.policy_module` hands to export.
    """

    loc: torch.Tensor
    scale: torch.Tensor

    def __init__(self, actor: nn.Module, box: offpolicy.BoxActions) -> None:
        super().__init__()
        self.actor = actor
        self.register_buffer("loc", torch.as_tensor(box.loc, dtype=torch.float32))
        self.register_buffer("scale", torch.as_tensor(box.scale, dtype=torch.float32))
        self.shape = box.shape

    def forward(self, obs: Any) -> torch.Tensor:
        return (self.loc + self.scale * self.actor(obs)).reshape(-1, *self.shape)


# ---------------------------------------------------------------------- the learner
class TD3:
    """A TD3 learner for one Gymnasium env (copied ``num_envs`` times).

    Args:
        env: a Gymnasium env with a bounded Box action space (or a same-step-autoreset VectorEnv).
        config: the hyperparameters.
        seed: seeds the network initialisation, noises, replay sampling and env resets.

    >>> import tdlab
    >>> agent = tdlab.make_agent("td3", "Pendulum-v1", learning_starts=50, batch_size=32,
    ...                          net_arch=[16], seed=0)
    >>> _ = agent.learn(total_steps=100)
    >>> a = agent.act(agent.env.reset(seed=0)[0])
    >>> agent.steps, agent.updates, a.shape, a.dtype, bool(-2 <= a[0] <= 2)
    (100, 51, (1,), dtype('float32'), True)
    """

    kind = "episodic"
    #: What the exported policy_module() outputs (tdlab export says so).
    policy_output = "the deterministic action, the actor's tanh output rescaled to the bounds"
    runs = 1

    def __init__(self, env: Any, config: TD3Config, seed: int = 0, name: str = "td3") -> None:
        from tdlab.deep.replay import ReplayBuffer

        common.set_torch_threads(config.torch_threads or None)
        self.name = name
        self.env = env
        self.config = c = config
        self.seed = int(seed)
        self.gamma = float(c.gamma)
        self.action_space = offpolicy.box_action_space(env, name)
        self.box = offpolicy.BoxActions(self.action_space)
        self.action_dim = A = self.box.dim
        self.device = common.resolve_device(c.device)
        self.runner = VecRunner(env, c.num_envs, self.seed, c.vectorization)
        self.obs_space = self.runner.venv.single_observation_space
        packer = self.runner.packer
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(int(np.random.SeedSequence([self.seed, 0x7D30]).generate_state(1)[0]))
            self.actor = DeterministicActor(self.obs_space, A, c.net_arch, c.activation)
            self.actor_target = DeterministicActor(self.obs_space, A, c.net_arch, c.activation)
            self.q = TwinQ(self.obs_space, A, c.net_arch, c.activation)
            self.q_target = TwinQ(self.obs_space, A, c.net_arch, c.activation)
        for m in (self.actor, self.actor_target, self.q, self.q_target):
            m.to(self.device)
        for online, target in ((self.actor, self.actor_target), (self.q, self.q_target)):
            target.load_state_dict(online.state_dict())
            target.requires_grad_(False)
        self.policy = EnvUnitsPolicy(self.actor, self.box).to(self.device)
        self._q_params: list[torch.Tensor] = list(self.q.parameters())
        self._pi_params: list[torch.Tensor] = list(self.actor.parameters())
        self.q_optimizer = common.adam(self._q_params, c.learning_rate, self.device)
        self.pi_optimizer = common.adam(self._pi_params, c.learning_rate, self.device)
        # the critic and actor targets move together, on actor-update steps only
        self._polyak = offpolicy.Polyak(
            [self.q, self.actor], [self.q_target, self.actor_target], c.tau
        )
        self.rng = np.random.default_rng(np.random.SeedSequence([self.seed, 0x7D31]))
        # the Ornstein-Uhlenbeck processes' values: one per env for training (zero at the
        # start, at each episode's end and after a load, whose episodes restart), and act()'s
        # own with its own generator, so that acting never changes learning
        self._ou = np.zeros((self.runner.n, A))
        self._act_ou = np.zeros((1, A))
        self._act_rng = np.random.default_rng(np.random.SeedSequence([self.seed, 0x7D33]))
        self.gen = torch.Generator(device=self.device)
        self.gen.manual_seed(int(np.random.SeedSequence([self.seed, 0x7D32]).generate_state(1)[0]))
        self.buffer = ReplayBuffer(
            c.buffer_size, packer.shape, packer.dtype, (A,), np.float32, self.runner.n
        )
        self.core = offpolicy.OffPolicyCore(
            self.runner,
            self.buffer,
            self.rng,
            self.device,
            learning_starts=c.learning_starts,
            train_freq=c.train_freq,
            gradient_steps=c.gradient_steps,
            batch_size=c.batch_size,
            gen=self.gen,
        )
        self.watch = offpolicy.LossWatch(
            {"critic_loss": "loss", "actor_loss": "loss", "grad_norm": "gradient"}
        )
        self.clock = offpolicy.PhaseClock()
        self.horizon: int | None = None
        self.train_seconds = 0.0
        self.last_losses: dict[str, float] = {}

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
        """Critic updates so far (the actor has had ``updates // policy_delay``)."""
        return self.core.updates

    @property
    def vector_steps(self) -> int:
        return self.core.vector_steps

    def set_horizon(self, total_steps: int) -> None:
        """The run's planned length (TD3 has no schedule that spans it; kept for the record)."""
        self.horizon = int(total_steps)

    @property
    def progress_stats(self) -> dict[str, float]:
        return dict(self.last_losses)

    # -- acting -------------------------------------------------------------------
    def to_env_action(self, squashed: np.ndarray) -> np.ndarray:
        """Squashed actions ``(B, A)`` in ``[-1, 1]`` as env actions ``(B, *shape)`` in its dtype."""
        return self.box.to_env(squashed)

    def _actor_actions(self, packed: np.ndarray) -> np.ndarray:
        """``mu(s)`` of a batch of packed observations, ``(B, A)`` squashed, as numpy."""
        with torch.inference_mode():
            return self.actor(self.runner.packer.to_tensor(packed, self.device)).cpu().numpy()

    def _explore(
        self, mu: np.ndarray, rng: np.random.Generator | None = None, ou: np.ndarray | None = None
    ) -> np.ndarray:
        """``clip(mu + noise, -1, 1)``: Gaussian ``N(0, action_noise^2)``, or the next value
        of each row's Ornstein-Uhlenbeck process (``noise_type``; ``ou`` ``(B, A)`` is
        advanced in place); ``mu`` without noise. ``rng`` and ``ou`` default to training's.

        During the ``learning_starts`` warm-up the actions are uniform and the processes do
        not move (SB3 adds its noise to the random warm-up actions too, so its process is
        already running at the first policy step; with the default warm-up of 100 steps
        against a mixing time of ``1 / (theta dt)`` = 667 steps the difference is small).
        """
        c = self.config
        sigma = c.action_noise
        if sigma == 0:
            return mu
        rng = self.rng if rng is None else rng
        if c.noise_type == "normal":
            return np.clip(mu + rng.normal(0.0, sigma, mu.shape), -1.0, 1.0)
        x = self._ou if ou is None else ou
        x += -c.noise_theta * x * c.noise_dt + sigma * math.sqrt(c.noise_dt) * rng.normal(
            0.0, 1.0, mu.shape
        )
        return np.clip(mu + x, -1.0, 1.0)

    def act(self, obs: Any, deterministic: bool = True) -> np.ndarray:
        """The action for one observation: ``mu(s)`` rescaled, or with exploration noise."""
        batch = offpolicy.add_batch_axis(obs)
        x = self.runner.packer.to_tensor(self.runner.packer.pack(batch), self.device)
        with torch.inference_mode():
            mu = self.actor(x).cpu().numpy().astype(np.float64)
        if deterministic:
            return self.to_env_action(mu)[0]
        return self.to_env_action(self._explore(mu, self._act_rng, self._act_ou))[0]

    def policy_module(self) -> nn.Module:
        """The network mapping a batch of observations to deterministic env actions (export)."""
        return self.policy

    def q_values(self, obs: Any, action: Any) -> np.ndarray:
        """``(2, B)`` critic values of observations and env actions (leading batch axis)."""
        packer = self.runner.packer
        squashed = torch.as_tensor(self.box.to_squashed(action))
        with torch.inference_mode():
            q = self.q(packer.to_tensor(packer.pack(obs), self.device), squashed.to(self.device))
        return q.cpu().numpy()

    # -- learning -----------------------------------------------------------------
    def learn(
        self,
        total_steps: int | None = None,
        episodes: int | None = None,
        callback: Callable[[Any, np.ndarray], bool | None] | None = None,
    ) -> TD3:
        """Train to ``total_steps`` env steps or ``episodes`` finished episodes (totals).

        ``callback(agent, rows)`` follows every vector step that finished episodes
        (rows as in metrics.csv) and the end of the call (empty rows); returning
        False stops after that step. The next call continues where this one stopped.
        """
        common.drive(
            self, total_steps, episodes, callback, self._env_step, finish=self._check_losses
        )
        return self

    def _env_step(self, wall0: float) -> np.ndarray:
        c, runner = self.config, self.runner
        obs = runner.obs
        assert obs is not None
        if self.core.warming_up:
            squashed = self.rng.uniform(-1.0, 1.0, (runner.n, self.action_dim))
        else:
            mu = self._actor_actions(obs)
            if not np.isfinite(mu).all():  # name the loss that caused it, if one did
                self._check_losses()
                raise NonFiniteError("action", self.steps)
            squashed = self._explore(mu.astype(np.float64))
        squashed = squashed.astype(np.float32)
        _, reward, term, trunc, real_next, _, rows = runner.step(
            self.to_env_action(squashed), wall0
        )
        self._ou[np.asarray(term) | np.asarray(trunc)] = 0.0  # a finished episode's restarts
        self.buffer.add(obs, squashed, reward, real_next, term, trunc, c.gamma, check=False)
        g = self.core.stored()
        if g:
            self._train(g)
        return rows

    def batch_tensors(self, data: dict[str, np.ndarray]) -> dict[str, Any]:
        """Replayed arrays as tensors (:func:`tdlab.deep.offpolicy.batch_tensors`)."""
        return offpolicy.batch_tensors(data, self.runner.packer, self.device)

    def _train(self, gradient_steps: int) -> None:
        """``gradient_steps`` updates on uniformly replayed batches."""
        B = self.config.batch_size
        t = self.core.burst(gradient_steps)
        noise = torch.randn(
            (gradient_steps, B, self.action_dim), generator=self.gen, device=self.device
        )
        for k in range(gradient_steps):
            self._update(self.core.batch(t, k, gradient_steps), noise[k])
        if self.watch.pending >= offpolicy.CHECK_EVERY:
            self._check_losses()

    def targets(self, t: dict[str, Any], noise: torch.Tensor) -> torch.Tensor:
        """Clipped double-Q targets ``r + live_discount * min_i Q'_i(s', a~)``.

        ``a~`` is :func:`smoothed_target_action` of the target actor at ``s'``; ``noise``
        is standard normal ``(B, A)``.
        """
        c = self.config
        with torch.no_grad():
            next_a = smoothed_target_action(
                self.actor_target(t["next_obs"]), noise, c.target_policy_noise, c.target_noise_clip
            )
            next_q = self.q_target(t["next_obs"], next_a).amin(0)
            return t["reward"] + t["live_discount"] * next_q

    def _update(self, t: dict[str, Any], noise: torch.Tensor) -> None:
        """One critic step; on every ``policy_delay``-th, an actor step and the Polyak step.

        ``self.clock`` (:class:`~tdlab.deep.offpolicy.PhaseClock`) times the phases when
        enabled: ``target``, ``critic`` (loss, backward, Adam), ``actor`` (loss, backward,
        Adam) and ``polyak``.
        """
        c, core, clock = self.config, self.core, self.clock
        clip = math.isfinite(c.max_grad_norm)
        clock.start()
        y = self.targets(t, noise)
        clock.mark("target")
        # critics: MSE_1 + MSE_2 (the authors' and SB3's sum)
        q_loss = (self.q(t["obs"], t["action"]) - y).square().mean(1).sum()
        self.q_optimizer.zero_grad(set_to_none=True)
        q_loss.backward()
        if clip:
            self.watch.add(core.updates + 1, grad_norm=self._clip(self._q_params))
        self.q_optimizer.step()
        core.updates += 1
        self.watch.add(core.updates, critic_loss=q_loss.detach())
        clock.mark("critic")
        if core.updates % c.policy_delay:
            return
        # delayed actor step against the updated first critic, then all targets move
        pi_loss = -self.q.one(t["obs"], self.actor(t["obs"])).mean()
        self.pi_optimizer.zero_grad(set_to_none=True)
        pi_loss.backward(inputs=self._pi_params)
        if clip:
            self.watch.add(core.updates, grad_norm=self._clip(self._pi_params))
        self.pi_optimizer.step()
        clock.mark("actor")
        self._polyak()
        self.watch.add(core.updates, actor_loss=pi_loss.detach())
        clock.mark("polyak")

    def _clip(self, params: list[Any]) -> torch.Tensor:
        return torch.nn.utils.clip_grad_norm_(params, self.config.max_grad_norm, foreach=True)

    def _check_losses(self) -> None:
        """Raise :class:`NonFiniteError` if a loss (or gradient norm) since the last check was NaN/inf."""
        means = self.watch.check(self.steps)
        if means is not None:
            self.last_losses = {**self.last_losses, **means}

    # -- state ----------------------------------------------------------------------
    def modules(self) -> dict[str, Any]:
        return {
            "actor": self.actor,
            "actor_target": self.actor_target,
            "q": self.q,
            "q_target": self.q_target,
        }

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume: weights (safetensors bytes), optimizers, replay, RNGs."""
        self._check_losses()
        return {
            "algo": self.name,
            "config": dataclasses.asdict(self.config),
            "seed": self.seed,
            "weights": common.module_bytes(self.modules()),
            "optimizers": {
                "q": common.optimizer_state(self.q_optimizer),
                "pi": common.optimizer_state(self.pi_optimizer),
            },
            **self.core.state_dict(
                horizon=self.horizon,
                train_seconds=self.train_seconds,
                last_losses=dict(self.last_losses),
            ),
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore :meth:`state_dict` (episodes in flight restart: see :mod:`tdlab.deep.common`)."""
        common.check_algo(d, self.name)
        common.load_module_bytes(d["weights"], self.modules())
        common.load_optimizer_state(self.q_optimizer, d["optimizers"]["q"])
        common.load_optimizer_state(self.pi_optimizer, d["optimizers"]["pi"])
        k = self.core.load_state_dict(d)
        self.horizon = None if k["horizon"] is None else int(k["horizon"])
        self.train_seconds = float(k["train_seconds"])
        self.last_losses = {str(n): float(v) for n, v in dict(k["last_losses"]).items()}
        self.watch.clear()
        self._ou[:] = 0.0  # the episodes restart, and so do their noise processes

    def close(self) -> None:
        self.runner.close()


# ---------------------------------------------------------------------- registry hooks
def config_class(name: str) -> type:
    return TD3Config


def build(
    name: str, env: Any, config: TD3Config, runs: int = 1, seed: int = 0, batched: Any = None
) -> TD3:
    if runs != 1:
        raise ConfigError(
            f"{name} learns one run at a time; use --runs 1 (run seeds side by side with "
            "tdlab sweep, or several --seed values)."
        )
    return TD3(env, config, seed=seed, name=name)
