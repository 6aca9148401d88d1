"""Soft actor-critic for continuous (Box) actions.

Paper: Haarnoja, Zhou, Abbeel & Levine (2018), "Soft Actor-Critic: Off-Policy
Maximum Entropy Deep Reinforcement Learning with a Stochastic Actor", and
Haarnoja et al. (2018), "Soft Actor-Critic Algorithms and Applications" (the
automatic temperature). Hyperparameter names and defaults follow
Stable-Baselines3's SAC, so RL-Zoo configs carry over.

The pieces and the details that change results:

* **Twin critics, clipped double Q** (Fujimoto et al. 2018): two Q-networks on
  ``[features(s), a]``; the target takes the smaller of the two *target* critics'
  values. Both critics live in one :class:`TwinQ` module whose weights are stacked
  ``(2, in, out)``, so one ``baddbmm`` per hidden layer evaluates both (the same
  functions as two separate MLPs, half the kernel launches).
* **Polyak targets**: after every ``target_update_interval``-th gradient step the
  target critics move ``tau`` of the way to the online ones (one fused ``lerp``).
* **Tanh-squashed Gaussian actor**: ``u ~ N(mu(s), sigma(s))``, ``a = tanh(u)`` in
  ``[-1, 1]``, rescaled to the env's bounds as ``low + (a + 1) (high - low) / 2``.
  ``log sigma`` is clamped to ``[-20, 2]`` (as SB3). The log-density of ``a`` is
  ``log N(u) - sum_i log(1 - tanh(u_i)^2)``, with the correction written as
  ``2 (log 2 - u - softplus(-2u))``, exact and stable for large ``|u|`` (SB3
  uses ``log(1 - a^2 + 1e-6)``, which caps the correction near saturation). :func:`squashed_log_prob` is that formula, with the rescale's
  constant ``log((high - low) / 2)`` when asked.
* **The squashed action space is the one learned in**: replay stores ``a`` in
  ``[-1, 1]``, the critics take it, and entropies (hence the default target entropy
  ``-dim(A)``) are measured there, as in SB3 and the authors' code; the env sees the
  rescaled action only.
* **Automatic temperature**: ``alpha = exp(log_alpha)`` minimizes
  ``-log_alpha * (log pi(a|s) + target_entropy)`` (alpha grows while the policy's
  entropy is below the target). Every loss of an update uses the alpha from before
  that update (SB3's order), so the temperature loss shares one backward pass and
  one Adam with the actor (Adam is elementwise: the same steps as a separate Adam).
* **Update order, as SB3**: critic step (targets from the current actor and target
  critics, with ``- alpha log pi(a'|s')``), then the actor step against the
  *updated* critics (``alpha log pi - min_i Q_i``), then the Polyak step. The actor's
  backward pass stops at the actor's parameters (no critic weight gradients).
* **Time limits**: truncated transitions bootstrap from the final observation
  (:meth:`~tdlab.deep.common.VecRunner.step`'s ``real_next_obs``); terminated ones do
  not. Pendulum-v1 only ever truncates, so every one of its transitions bootstraps.
* **Warm-up**: the first ``learning_starts`` env steps act uniformly at random in
  the action box (SB3 samples the action space); gradient steps start once that
  many transitions are stored, ``gradient_steps`` every ``train_freq`` vector steps.
* **gSDE** (``use_sde``; Raffin, Kober & Stulp 2021, "Smooth Exploration for Robotic
  Reinforcement Learning", arXiv:2005.05719, as SB3's SAC defines it): :class:`GSDEActor`.
  The noise is ``z(s) @ theta`` with ``z`` the actor's last hidden features and
  ``theta ~ N(0, std^2)`` an ``(F, A)`` exploration matrix per env, drawn at the start
  of every burst of ``train_freq`` steps (and every ``sde_sample_freq`` steps inside it,
  SB3's ``collect_rollouts``) and kept in checkpoints; ``std`` is ``exp`` (or
  :func:`expln`) of a learned ``log_std`` matrix (not clamped, as SB3), the mean is
  clipped to ``[-2, 2]``, and ``log pi`` is that of ``u ~ N(mean, (z^2) @ (std^2) +
  1e-6)`` squashed. Each update draws one fresh matrix for the whole batch, used by the
  actor's reparameterized sample (so ``log_std`` gets its gradient through it) and by
  the target's sample at ``s'`` (SB3's ``reset_noise`` per gradient step). The features
  ``z`` are not detached (SB3's SAC sets ``learn_features=True``). Warm-up stays uniform
  unless ``use_sde_at_warmup``.

The env-step bookkeeping, burst sampling, loss checks, the Polyak step and the replay
and RNG parts of the checkpoint are :mod:`tdlab.deep.offpolicy`'s, shared with DQN
and TD3; this module holds the networks, the losses and the targets.

Speed: one torch thread, fused Adam, both critics in one batched module whose width-1
output layer avoids the CPU's slow batched products of width 1 (:class:`_Head`), the
actor's backward pass pruned to the actor and, through the minimum of the critics, to
the critic that attains it (:meth:`TwinQ.min_value`), one fused Polyak ``lerp``, a
burst's replay samples gathered in one indexing operation and its Gaussian noise drawn
in one call; losses are accumulated on the device and checked for NaN/inf every
:data:`CHECK_EVERY` updates and at the end of every :meth:`SAC.learn` call, so a
checkpoint never holds unchecked weights. Measured on HalfCheetah-v5 with SB3's 256-256
networks and batch 256 (2-core AMD EPYC, one thread, ``benchmarks/mujoco_speed.py``):
an update's matrix products are 543 MFLOP (SB3's are 655: its actor step also computes
the critics' weight gradients and pushes every row back through both critics), it takes
about 12-13 ms on a quiet machine where SB3's takes about 18 ms, and 6.4 ms is what its
products alone would take at one thread's peak on a 256 x 256 x 256 product (~85
GFLOP/s); updates are about 94% of the training time, env steps and actions 2% each.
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
from tdlab.validate import check_bool, check_finite

try:
    import torch
    import torch.nn.functional as F
    from torch import nn
except ModuleNotFoundError as e:  # the deep extra is optional; say how to get it
    raise MissingDependencyError(
        "tdlab.deep.sac needs PyTorch; install the deep extra: pip install 'tdlab[deep]'."
    ) from e

#: Bounds of the actor's ``log sigma`` (those of SB3 and the authors' code).
LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0
#: Updates between two checks of the accumulated losses for NaN/inf.
CHECK_EVERY = offpolicy.CHECK_EVERY
#: Kept importable from here (TD3 shares it).
box_action_space = offpolicy.box_action_space
#: gSDE's floor on the noise variance (SB3's ``StateDependentNoiseDistribution`` epsilon).
SDE_EPS = 1e-6
#: gSDE actor's mean bound: ``mu`` is clipped to ``[-2, 2]`` (SB3's ``clip_mean`` Hardtanh).
SDE_CLIP_MEAN = 2.0
_LOG2 = math.log(2.0)
_HALF_LOG_2PI = 0.5 * math.log(2.0 * math.pi)


@dataclasses.dataclass
class SACConfig:
    """Hyperparameters of :class:`SAC` (Stable-Baselines3 names and defaults).

    Attributes:
        learning_rate: Adam step size of the actor, the critics and the temperature, > 0.
        buffer_size: replay capacity in transitions.
        learning_starts: env steps of uniformly random actions before the first update.
        batch_size: transitions per gradient step.
        tau: Polyak coefficient of the target critics in (0, 1]; 1 is a hard copy.
        gamma: discount factor in [0, 1].
        train_freq: vector env steps between bursts of updates.
        gradient_steps: updates per burst (-1: as many as env steps collected since the last).
        ent_coef: the temperature alpha: "auto" (learned, starting at 1), "auto_X"
            (learned, starting at X > 0), or a fixed number > 0.
        target_update_interval: gradient steps between Polyak updates of the target critics,
            counted over the whole run (SB3 counts inside each burst of ``gradient_steps``,
            so with one gradient step per burst it updates after every step whatever this is).
        target_entropy: the entropy the learned temperature aims at (in the squashed
            ``[-1, 1]`` action space); None (or "auto") means ``-dim(A)``.
        net_arch: hidden layer sizes of the actor and of each critic.
        activation: hidden activation ("relu", "tanh", ...).
        max_grad_norm: gradient norm clip of the actor and of the critics, > 0
            (``inf``: no clipping, as SB3's SAC).
        num_envs: copies of the env stepped together.
        vectorization: "sync" (one process) or "async" (a process per env).
        device: "cpu", "cuda", "cuda:N", "mps" or "auto".
        torch_threads: torch intra-op threads (0: torch's default; 1 is fastest for
            small networks on a 2-core machine).
        use_sde: explore with generalized state-dependent exploration (gSDE; Raffin, Kober
            & Stulp 2021) instead of independent Gaussian noise at every step: the noise is
            ``z(s) @ theta``, linear in the actor's last hidden features ``z(s)``, with an
            exploration matrix ``theta`` held fixed between resamples.
        sde_sample_freq: with ``use_sde``, the exploration matrices are drawn at the start
            of each burst of ``train_freq`` vector env steps and, when this is >= 1, every
            that many steps inside the burst (the count restarts with each burst, as SB3's
            ``collect_rollouts``); -1 (SB3's default): only at the start of each burst.
        log_std_init: with ``use_sde``, the initial value of every entry of the learned
            ``log_std`` matrix (features x actions); unused without gSDE.
        use_expln: with ``use_sde``, the std is ``expln(log_std)`` (``exp(x)`` for x <= 0,
            ``log1p(x) + 1`` above, which grows slowly) instead of ``exp(log_std)``.
        use_sde_at_warmup: with ``use_sde``, act with gSDE during the first
            ``learning_starts`` steps instead of uniformly at random.
    """

    learning_rate: float = 3e-4
    buffer_size: int = 1_000_000
    learning_starts: int = 100
    batch_size: int = 256
    tau: float = 0.005
    gamma: float = 0.99
    train_freq: int = 1
    gradient_steps: int = 1
    ent_coef: str | float = "auto"
    target_update_interval: int = 1
    target_entropy: float | None = None
    net_arch: list[int] = dataclasses.field(default_factory=lambda: [256, 256])
    activation: str = "relu"
    max_grad_norm: float = math.inf
    num_envs: int = 1
    vectorization: str = "sync"
    device: str = "cpu"
    torch_threads: int = 1
    use_sde: bool = False
    sde_sample_freq: int = -1
    log_std_init: float = -3.0
    use_expln: bool = False
    use_sde_at_warmup: bool = False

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
        _ent_coef(self.ent_coef)  # raises for a bad value
        check_positive("target_update_interval", self.target_update_interval, integer=True)
        if self.target_entropy == "auto":  # SB3's spelling of the default
            self.target_entropy = None
        if self.target_entropy is not None:
            t = self.target_entropy
            if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t):
                raise ConfigError(
                    f"target_entropy must be a finite number (or 'auto' for -dim(A)), got {t!r}."
                )
            self.target_entropy = float(t)
        self.net_arch = check_hidden("net_arch", self.net_arch)
        common.check_clip("max_grad_norm", self.max_grad_norm)
        check_positive("num_envs", self.num_envs, integer=True)
        if self.buffer_size < self.num_envs:
            raise ConfigError(
                f"buffer_size = {self.buffer_size} must be at least num_envs = {self.num_envs}."
            )
        check_choice("vectorization", self.vectorization, ("sync", "async"))
        check_positive("torch_threads", self.torch_threads, integer=True, allow_zero=True)
        for flag in ("use_sde", "use_expln", "use_sde_at_warmup"):
            setattr(self, flag, check_bool(flag, getattr(self, flag)))
        f = self.sde_sample_freq
        if isinstance(f, bool) or not isinstance(f, (int, np.integer)) or not (f == -1 or f >= 1):
            raise ConfigError(
                f"sde_sample_freq must be a whole number >= 1 (steps between draws of the "
                f"exploration matrix) or -1 (one draw per burst of train_freq steps), got {f!r}."
            )
        self.sde_sample_freq = int(f)
        self.log_std_init = check_finite("log_std_init", self.log_std_init)
        if not self.use_sde:
            unused = [
                k
                for k, default in (
                    ("sde_sample_freq", -1),
                    ("log_std_init", -3.0),
                    ("use_expln", False),
                    ("use_sde_at_warmup", False),
                )
                if getattr(self, k) != default
            ]
            if unused:
                warnings.warn(
                    f"{', '.join(unused)} only matter{'s' if len(unused) == 1 else ''} with "
                    f"use_sde = true (gSDE); this SAC explores with white Gaussian noise.",
                    stacklevel=3,
                )


def _ent_coef(value: Any) -> tuple[bool, float]:
    """``(learned, initial alpha)`` of an ``ent_coef`` setting, or a one-sentence ConfigError."""
    hint = "'auto', 'auto_X' with X > 0 (a learned alpha starting at X) or a number > 0"
    if isinstance(value, str):
        if value == "auto":
            return True, 1.0
        if value.startswith("auto_"):
            try:
                init = float(value[5:])
            except ValueError:
                init = math.nan
            if math.isfinite(init) and init > 0:
                return True, init
        raise ConfigError(f"ent_coef must be {hint}, got {value!r}.")
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ConfigError(f"ent_coef must be {hint}, got {value!r}.")
    if not (math.isfinite(float(value)) and value > 0):
        raise ConfigError(f"ent_coef must be {hint}, got {value!r}.")
    return False, float(value)


# ---------------------------------------------------------------------- math
def squashed_log_prob(
    u: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor, scale: Any = None
) -> torch.Tensor:
    """Log-density of ``a = loc + scale * tanh(u)`` where ``u ~ N(mean, exp(log_std))``.

    By the change of variables, ``log p(a) = log N(u) - sum_i log |da_i/du_i|`` with
    ``log(da_i/du_i) = log(scale_i) + log(1 - tanh(u_i)^2)`` and
    ``log(1 - tanh(x)^2) = 2 (log 2 - x - softplus(-2x))`` (exact; stable for large ``|x|``).

    Args:
        u: pre-squash samples ``(B, A)``.
        mean, log_std: the Gaussian's parameters ``(B, A)``.
        scale: the rescale's half-ranges ``(A,)`` (``(high - low) / 2``); None for the
            squashed ``[-1, 1]`` action itself (what SAC's entropy terms use).

    Returns:
        ``(B,)`` log-densities (the ``loc`` shift does not change a density).

    >>> u = torch.zeros(1, 1)
    >>> round(float(squashed_log_prob(u, u, u)), 4)  # N(0; 0, 1) at tanh'(0) = 1
    -0.9189
    """
    z = (u - mean) * torch.exp(-log_std)
    log_n = -0.5 * z.square() - log_std - _HALF_LOG_2PI
    log_det = 2.0 * (_LOG2 - u - F.softplus(-2.0 * u))
    out = (log_n - log_det).sum(-1)
    if scale is not None:
        out = out - torch.log(torch.as_tensor(scale, dtype=u.dtype)).sum()
    return out


def expln(x: torch.Tensor) -> torch.Tensor:
    """gSDE's positive map of ``log_std``: ``exp(x)`` for ``x <= 0``, ``log1p(x) + 1`` above.

    Continuous with slope 1 at 0, it keeps the std above zero like ``exp`` but grows only
    logarithmically for ``x > 0`` (Raffin, Kober & Stulp 2021, arXiv:2005.05719; SB3's
    ``use_expln``). Each branch sees only its own side of 0, so neither overflows and the
    gradient stays finite everywhere.

    >>> expln(torch.tensor([-1.0, 0.0, math.e - 1.0])).tolist()
    [0.3678794503211975, 1.0, 2.0]
    """
    return torch.where(x <= 0, torch.exp(x.clamp(max=0.0)), torch.log1p(x.clamp(min=0.0)) + 1.0)


def sde_variance(z: torch.Tensor, std: torch.Tensor) -> torch.Tensor:
    """The variance ``(z^2) @ (std^2) + SDE_EPS`` of gSDE's noise ``z @ theta``.

    With ``theta_ij ~ N(0, std_ij^2)`` independent, ``(z @ theta)_j = sum_i z_i theta_ij``
    is Gaussian with variance ``sum_i z_i^2 std_ij^2``; :data:`SDE_EPS` keeps it above 0
    where the features vanish (as SB3's ``StateDependentNoiseDistribution``).

    Args:
        z: features ``(B, F)``.
        std: the exploration matrix's element-wise std ``(F, A)``.

    Returns:
        ``(B, A)`` variances.
    """
    return z.square() @ std.square() + SDE_EPS


def gsde_log_prob(
    u: torch.Tensor, mean: torch.Tensor, z: torch.Tensor, std: torch.Tensor
) -> torch.Tensor:
    """Log-density of ``a = tanh(u)`` where ``u ~ N(mean, sde_variance(z, std))`` (gSDE's).

    The squashed density of :func:`squashed_log_prob` with ``sigma^2`` the variance of
    the state-dependent noise (:func:`sde_variance`); shapes ``u, mean (B, A)``,
    ``z (B, F)``, ``std (F, A)``; returns ``(B,)``.
    """
    return squashed_log_prob(u, mean, 0.5 * torch.log(sde_variance(z, std)))


# ---------------------------------------------------------------------- networks
class TwinQ(nn.Module):
    """``n`` critics ``Q_i(s, a)``, each an MLP on ``[features(s), a]``, evaluated together.

    Layer ``k`` of all critics is one weight ``(n, in_k, out_k)`` and bias ``(n, 1, out_k)``,
    initialized as ``nn.Linear`` would each critic's layer (uniform in
    ``+-1/sqrt(in_k)``), so the module computes exactly ``n`` independent MLPs with one
    batched matmul per layer. Observations pass through a parameter-free flattening
    encoder (:func:`~tdlab.deep.nets.make_encoder` with no hidden layers; for images the
    critics share one Nature CNN, as in SB3).

    >>> from gymnasium import spaces
    >>> q = TwinQ(spaces.Box(-1, 1, (3,)), action_dim=1, hidden=[8, 8])
    >>> q(torch.zeros(5, 3), torch.zeros(5, 1)).shape
    torch.Size([2, 5])
    """

    def __init__(
        self,
        observation_space: Any,
        action_dim: int,
        hidden: Sequence[int] = (256, 256),
        activation: str = "relu",
        n: int = 2,
    ) -> None:
        super().__init__()
        from tdlab.deep.nets import activation as activation_class
        from tdlab.deep.nets import make_encoder

        self.n = int(n)
        self.encoder = make_encoder(observation_space, [], activation)
        dims = [self.encoder.out_dim + int(action_dim), *hidden, 1]
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        for d_in, d_out in zip(dims[:-1], dims[1:], strict=True):
            bound = 1.0 / math.sqrt(d_in)
            self.weights.append(
                nn.Parameter(torch.empty(self.n, d_in, d_out).uniform_(-bound, bound))
            )
            self.biases.append(nn.Parameter(torch.empty(self.n, 1, d_out).uniform_(-bound, bound)))
        self.act = activation_class(activation)()

    def forward(self, obs: Any, action: torch.Tensor) -> torch.Tensor:
        """``(n, B)`` values of a batch of observations and ``(B, A)`` squashed actions."""
        x = torch.cat([self.encoder(obs), action], 1)
        h = x.unsqueeze(0).expand(self.n, -1, -1)
        last = len(self.weights) - 1
        for k in range(last):
            h = self.act(torch.baddbmm(self.biases[k], h, self.weights[k]))
        return _Head.apply(h, self.weights[last], self.biases[last])

    def min_value(self, obs: Any, action: torch.Tensor) -> torch.Tensor:
        """``(B,)`` values ``min_i Q_i(s, a)``, differentiable in ``action`` only.

        The value of ``forward(obs, action).amin(0)``; what differs is the backward pass,
        which is the one SAC's actor step needs. The gradient of a minimum is the
        gradient of the critic that attains it, so each row is backpropagated through its
        smaller critic alone, half the rows autograd would push through each critic, and
        only to the action (the critics' weights and the observation features are
        constants here: the actor step updates neither). On an exact tie between the
        critics the first one takes the whole gradient (autograd's ``amin`` would split
        it evenly). With a non-ReLU activation, or off the CPU (where the rows' split
        would cost a host synchronisation and the saved products matter less), this is
        ``forward(obs, action).amin(0)`` and its autograd backward.

        >>> from gymnasium import spaces
        >>> q = TwinQ(spaces.Box(-1, 1, (3,)), action_dim=2, hidden=[8, 8])
        >>> obs, a = torch.randn(64, 3), torch.randn(64, 2, requires_grad=True)
        >>> (g,) = torch.autograd.grad(q(obs, a).amin(0).sum(), a)
        >>> b = a.detach().requires_grad_(True)
        >>> v = q.min_value(obs, b)
        >>> torch.allclose(v, q(obs, a).amin(0)), torch.allclose(torch.autograd.grad(v.sum(), b)[0], g)
        (True, True)
        """
        if not isinstance(self.act, nn.ReLU) or action.device.type != "cpu":
            return self(obs, action).amin(0)
        with torch.no_grad():
            feats = self.encoder(obs)
        return _MinQ.apply(action, feats, *self.weights, *self.biases)

    def one(self, obs: Any, action: torch.Tensor, i: int = 0) -> torch.Tensor:
        """``(B,)`` values of critic ``i`` alone (TD3's actor loss uses ``Q_1`` only).

        The same function as ``forward(obs, action)[i]`` at ``1/n`` of the cost.
        """
        h = torch.cat([self.encoder(obs), action], 1)
        last = len(self.weights) - 1
        for k, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            h = torch.addmm(b[i], h, w[i])
            if k < last:
                h = self.act(h)
        return h.squeeze(-1)


def _head(h: torch.Tensor, w: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """``(n, B)`` outputs ``h[i] @ w[i] + b[i]`` of the critics' width-1 output layer."""
    return torch.stack([torch.addmm(b[i], h[i], w[i]) for i in range(h.shape[0])]).squeeze(-1)


class _Head(torch.autograd.Function):
    """The critics' output layer, ``(n, B, d) -> (n, B)``, without batched products of width 1.

    ``apply(h, w, b)`` with ``w`` ``(n, d, 1)`` and ``b`` ``(n, 1, 1)``: ``h[i] @ w[i] + b[i]``,
    the function ``baddbmm(b, h, w).squeeze(-1)`` computes. A batched matrix product whose
    output width (forward) or inner size (the input gradient ``g w^T``) is 1 is a slow
    path on the CPU (measured 4-10x slower than the same products as below, ~1 ms of a
    SAC update at 256-256 and batch 256), so the forward pass runs one ``addmm`` per
    critic, the input gradient is a broadcast product and the weight gradient a batched
    product of height 1 (``g^T h``), the shape the fast path takes.

    >>> h = torch.randn(2, 5, 4, requires_grad=True)
    >>> w, b = torch.randn(2, 4, 1, requires_grad=True), torch.randn(2, 1, 1, requires_grad=True)
    >>> ours = torch.autograd.grad(_Head.apply(h, w, b).square().sum(), (h, w, b))
    >>> ref = torch.autograd.grad(torch.baddbmm(b, h, w).squeeze(-1).square().sum(), (h, w, b))
    >>> all(torch.allclose(x, y, atol=1e-6) for x, y in zip(ours, ref))
    True
    """

    @staticmethod
    def forward(ctx: Any, h: torch.Tensor, w: torch.Tensor, b: torch.Tensor) -> Any:
        ctx.save_for_backward(h, w)
        return _head(h, w, b)

    @staticmethod
    def backward(ctx: Any, grad: torch.Tensor) -> Any:
        h, w = ctx.saved_tensors
        gh = gw = gb = None
        if ctx.needs_input_grad[0]:
            gh = grad.unsqueeze(-1) * w.transpose(1, 2)
        if ctx.needs_input_grad[1]:
            gw = torch.bmm(grad.unsqueeze(1), h).transpose(1, 2)
        if ctx.needs_input_grad[2]:
            gb = grad.sum(1).view(-1, 1, 1)
        return gh, gw, gb


class _MinQ(torch.autograd.Function):
    """``min_i Q_i`` of ReLU critics with the backward pass of :meth:`TwinQ.min_value`.

    ``apply(action, feats, *weights, *biases)``: the stacked layers of :class:`TwinQ`;
    only ``action`` gets a gradient.
    """

    @staticmethod
    def forward(ctx: Any, action: torch.Tensor, feats: torch.Tensor, *params: torch.Tensor) -> Any:
        L = len(params) // 2
        weights, biases = params[:L], params[L:]
        n = weights[0].shape[0]
        h = torch.cat([feats, action], 1).unsqueeze(0).expand(n, -1, -1)
        hidden = []  # each hidden layer's ReLU output: where it is > 0, the slope is 1
        for k in range(L - 1):
            h = torch.baddbmm(biases[k], h, weights[k]).relu_()
            hidden.append(h)
        q, which = _head(h, weights[-1], biases[-1]).min(0)
        ctx.action_dim = action.shape[1]
        ctx.save_for_backward(which, *hidden, *weights)
        return q

    @staticmethod
    def backward(ctx: Any, grad: torch.Tensor) -> Any:
        which, *saved = ctx.saved_tensors
        L = (len(saved) + 1) // 2
        hidden, weights = saved[: L - 1], saved[L - 1 :]
        A = ctx.action_dim
        out = grad.new_zeros(grad.shape[0], A)
        for i in range(weights[0].shape[0]):
            rows = (which == i).nonzero().squeeze(1)
            if rows.numel() == 0:
                continue
            g = grad[rows].unsqueeze(1)  # d loss / d Q_i on the rows where Q_i is the min
            for k in range(L - 1, -1, -1):
                w = weights[k][i] if k else weights[0][i, -A:]  # the action's rows of layer 1
                g = g @ w.T
                if k:  # ReLU's backward: keep g where the layer's output was > 0
                    g = torch.ops.aten.threshold_backward(g, hidden[k - 1][i, rows], 0.0)
            out[rows] = g
        return (out, None, *([None] * (2 * L)))


class SquashedGaussianActor(nn.Module):
    """``s -> (mu, log sigma)`` of the pre-squash Gaussian: encoder MLP, then one Linear ``2A``.

    One head of width ``2A`` is SB3's two heads (``mu`` and ``log_std``) side by side:
    the same functions and initialization, one matmul.
    """

    def __init__(
        self, observation_space: Any, action_dim: int, hidden: Sequence[int], activation: str
    ) -> None:
        super().__init__()
        from tdlab.deep.nets import make_encoder

        self.action_dim = int(action_dim)
        self.encoder = make_encoder(observation_space, hidden, activation)
        self.head = nn.Linear(self.encoder.out_dim, 2 * self.action_dim)

    def forward(self, obs: Any) -> tuple[torch.Tensor, torch.Tensor]:
        """``(mean, log_std)``, each ``(B, A)``; ``log_std`` clamped to ``[-20, 2]``."""
        mean, log_std = self.head(self.encoder(obs)).chunk(2, dim=-1)
        return mean, log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)

    def sample(self, obs: Any, noise: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Reparameterized ``(a, log pi(a|s))``: ``a = tanh(mu + sigma * noise)`` in ``[-1, 1]``.

        ``noise`` is standard normal ``(B, A)``; the log-density is
        :func:`squashed_log_prob` of the squashed action, computed from ``noise`` directly.
        """
        mean, log_std = self(obs)
        u = mean + torch.exp(log_std) * noise
        log_n = -0.5 * noise.square() - log_std - _HALF_LOG_2PI
        log_det = 2.0 * (_LOG2 - u - F.softplus(-2.0 * u))
        return torch.tanh(u), (log_n - log_det).sum(-1)


class GSDEActor(nn.Module):
    """The actor of SAC with gSDE (Raffin, Kober & Stulp 2021, arXiv:2005.05719; SB3's SAC).

    ``z(s)`` are the encoder MLP's last hidden features ``(B, F)``; the mean is
    ``hardtanh(Linear(z), -2, 2)`` (:data:`SDE_CLIP_MEAN`) and ``log_std`` is a learned
    ``(F, A)`` matrix (SB3's ``full_std``) initialized to ``log_std_init``, with
    ``std = exp(log_std)`` or :func:`expln`. An exploration matrix ``theta`` ``(F, A)``
    has entries ``theta_ij ~ N(0, std_ij^2)``; the pre-squash action is
    ``u = mean + z @ theta`` and the action ``tanh(u)``, so between two draws of
    ``theta`` the action is a deterministic, smooth function of the state. Its density
    given ``s`` is that of ``u ~ N(mean, (z^2) @ (std^2))`` (:func:`gsde_log_prob`).

    The features are learned through the noise and its variance too (SB3's SAC builds
    its gSDE distribution with ``learn_features=True``; its on-policy agents do not).
    """

    def __init__(
        self,
        observation_space: Any,
        action_dim: int,
        hidden: Sequence[int],
        activation: str,
        log_std_init: float = -3.0,
        use_expln: bool = False,
    ) -> None:
        super().__init__()
        from tdlab.deep.nets import make_encoder

        self.action_dim = int(action_dim)
        self.encoder = make_encoder(observation_space, hidden, activation)
        self.feature_dim = int(self.encoder.out_dim)
        self.mu = nn.Linear(self.feature_dim, self.action_dim)
        self.log_std = nn.Parameter(torch.full((self.feature_dim, self.action_dim), log_std_init))
        self.use_expln = bool(use_expln)

    def std(self) -> torch.Tensor:
        """``(F, A)`` element-wise std of the exploration matrix."""
        return expln(self.log_std) if self.use_expln else torch.exp(self.log_std)

    def features(self, obs: Any) -> tuple[torch.Tensor, torch.Tensor]:
        """``(z, mean)``: features ``(B, F)`` and the clipped mean ``(B, A)``."""
        z = self.encoder(obs)
        return z, F.hardtanh(self.mu(z), -SDE_CLIP_MEAN, SDE_CLIP_MEAN)

    def forward(self, obs: Any) -> tuple[torch.Tensor, torch.Tensor]:
        """``(mean, z)``; the deterministic action is ``tanh(mean)``."""
        z, mean = self.features(obs)
        return mean, z

    def sample(self, obs: Any, eps: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Reparameterized ``(a, log pi(a|s))`` with one exploration matrix for the batch.

        ``eps`` is standard normal with ``F * A`` entries; ``theta = eps * std`` (so the
        gradient reaches ``log_std`` through the sample), ``a = tanh(mean + z @ theta)``,
        and the log-density is :func:`gsde_log_prob`.
        """
        z, mean = self.features(obs)
        std = self.std()
        u = mean + z @ (eps.reshape(std.shape) * std)
        return torch.tanh(u), gsde_log_prob(u, mean, z, std)

    def explore(self, obs: Any, theta: torch.Tensor) -> torch.Tensor:
        """Squashed actions ``(B, A)`` of rows ``obs`` each with its own matrix ``theta[b]``."""
        z, mean = self.features(obs)
        return torch.tanh(mean + torch.bmm(z.unsqueeze(1), theta).squeeze(1))


class DeterministicPolicy(nn.Module):
    """Observations to the actor's deterministic action in the env's units: ``loc + scale tanh(mu)``.

    Output ``(B, *action_shape)``; what :meth:`SAC.act` computes with
    ``deterministic=True`` and what :meth:`SAC.policy_module` hands to export.
    """

    loc: torch.Tensor
    scale: torch.Tensor

    def __init__(self, actor: nn.Module, low: np.ndarray, high: np.ndarray, shape: Sequence[int]):
        super().__init__()
        self.actor = actor
        lo = np.asarray(low, dtype=np.float64).ravel()
        hi = np.asarray(high, dtype=np.float64).ravel()
        self.register_buffer("loc", torch.as_tensor((hi + lo) / 2, dtype=torch.float32))
        self.register_buffer("scale", torch.as_tensor((hi - lo) / 2, dtype=torch.float32))
        self.shape = tuple(int(d) for d in shape)

    def forward(self, obs: Any) -> torch.Tensor:
        mean, _ = self.actor(obs)
        return (self.loc + self.scale * torch.tanh(mean)).reshape(-1, *self.shape)


# ---------------------------------------------------------------------- the learner
class SAC:
    """A soft actor-critic learner for one Gymnasium env (copied ``num_envs`` times).

    Args:
        env: a Gymnasium env with a bounded Box action space (or a same-step-autoreset VectorEnv).
        config: the hyperparameters.
        seed: seeds the network initialisation, action noise, replay sampling and env resets.

    >>> import tdlab
    >>> agent = tdlab.make_agent("sac", "Pendulum-v1", learning_starts=50, batch_size=32,
    ...                          net_arch=[16], seed=0)
    >>> _ = agent.learn(total_steps=100)
    >>> a = agent.act(agent.env.reset(seed=0)[0])
    >>> agent.steps, a.shape, a.dtype, bool(-2 <= a[0] <= 2)
    (100, (1,), dtype('float32'), True)
    """

    kind = "episodic"
    #: What the exported policy_module() outputs (tdlab export says so).
    policy_output = "the deterministic action, tanh of the mean rescaled to the action space bounds"
    runs = 1

    def __init__(self, env: Any, config: SACConfig, seed: int = 0, name: str = "sac") -> None:
        from tdlab.deep.replay import ReplayBuffer

        common.set_torch_threads(config.torch_threads or None)
        self.name = name
        self.env = env
        self.config = c = config
        self.seed = int(seed)
        self.gamma = float(c.gamma)
        space = box_action_space(env, name)
        self.action_space = space
        self.box = offpolicy.BoxActions(space)
        self.action_shape = self.box.shape
        self.action_dim = A = self.box.dim
        self.action_dtype = self.box.dtype
        low, high = self.box.low, self.box.high
        self.device = common.resolve_device(c.device)
        self.runner = VecRunner(env, c.num_envs, self.seed, c.vectorization)
        self.obs_space = self.runner.venv.single_observation_space
        packer = self.runner.packer
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(int(np.random.SeedSequence([self.seed, 0x5AC0]).generate_state(1)[0]))
            self.actor: SquashedGaussianActor | GSDEActor
            if c.use_sde:
                self.actor = GSDEActor(
                    self.obs_space, A, c.net_arch, c.activation, c.log_std_init, c.use_expln
                )
            else:
                self.actor = SquashedGaussianActor(self.obs_space, A, c.net_arch, c.activation)
            self.q = TwinQ(self.obs_space, A, c.net_arch, c.activation)
            self.q_target = TwinQ(self.obs_space, A, c.net_arch, c.activation)
        self.actor.to(self.device)
        self.q.to(self.device)
        self.q_target.to(self.device)
        self.q_target.load_state_dict(self.q.state_dict())
        self.q_target.requires_grad_(False)
        self.policy = DeterministicPolicy(self.actor, low, high, self.action_shape).to(self.device)
        self.learn_alpha, alpha0 = _ent_coef(c.ent_coef)
        self.target_entropy = -float(A) if c.target_entropy is None else float(c.target_entropy)
        self.log_alpha = torch.tensor(math.log(alpha0), device=self.device)
        self._q_params: list[torch.Tensor] = list(self.q.parameters())
        self._actor_params: list[torch.Tensor] = list(self.actor.parameters())
        self._pi_params = list(self._actor_params)  # the actor's Adam also steps log_alpha
        if self.learn_alpha:
            self.log_alpha.requires_grad_(True)
            self._pi_params.append(self.log_alpha)
        self.q_optimizer = common.adam(self._q_params, c.learning_rate, self.device)
        self.pi_optimizer = common.adam(self._pi_params, c.learning_rate, self.device)
        self._polyak = offpolicy.Polyak(self.q, self.q_target, c.tau)
        self.rng = np.random.default_rng(np.random.SeedSequence([self.seed, 0x5AC1]))
        self.gen = torch.Generator(device=self.device)
        self.gen.manual_seed(int(np.random.SeedSequence([self.seed, 0x5AC2]).generate_state(1)[0]))
        # act(deterministic=False) draws from its own generator: acting never changes learning
        self._act_gen = torch.Generator(device=self.device)
        self._act_gen.manual_seed(
            int(np.random.SeedSequence([self.seed, 0x5AC3]).generate_state(1)[0])
        )
        #: gSDE's exploration matrices, one per env ``(n, F, A)`` (None without gSDE)
        self.sde_theta: torch.Tensor | None = None
        if c.use_sde:
            self.resample_sde()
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
        return self.core.updates

    @property
    def vector_steps(self) -> int:
        return self.core.vector_steps

    def set_horizon(self, total_steps: int) -> None:
        """The run's planned length (SAC has no schedule that spans it; kept for the record)."""
        self.horizon = int(total_steps)

    @property
    def alpha(self) -> float:
        """The current temperature ``exp(log_alpha)``."""
        return float(self.log_alpha.detach().exp())

    @property
    def progress_stats(self) -> dict[str, float]:
        return {"alpha": self.alpha, **self.last_losses}

    # -- acting -------------------------------------------------------------------
    def to_env_action(self, squashed: np.ndarray) -> np.ndarray:
        """Squashed actions ``(B, A)`` in ``[-1, 1]`` as env actions ``(B, *shape)`` in its dtype."""
        return self.box.to_env(squashed)

    def act(self, obs: Any, deterministic: bool = True) -> np.ndarray:
        """The action for one observation: ``tanh(mu)`` rescaled, or a sample from the policy."""
        batch = offpolicy.add_batch_axis(obs)
        x = self.runner.packer.to_tensor(self.runner.packer.pack(batch), self.device)
        with torch.inference_mode():
            if deterministic:
                mean, _ = self.actor(x)
                squashed = torch.tanh(mean)
            else:
                squashed = self._sample_squashed(x, self._act_gen)
        return self.to_env_action(squashed.cpu().numpy())[0]

    def resample_sde(self) -> None:
        """Draw new gSDE exploration matrices, ``theta_ij ~ N(0, std_ij^2)``, one per env."""
        actor = self.actor
        assert isinstance(actor, GSDEActor)
        with torch.no_grad():
            std = actor.std()
            eps = torch.randn((self.runner.n, *std.shape), generator=self.gen, device=self.device)
            self.sde_theta = eps * std

    def _sample_squashed(self, x: Any, gen: torch.Generator | None = None) -> torch.Tensor:
        """Exploratory squashed actions: gSDE's (env ``b``'s matrix for row ``b``) or Gaussian
        (noise from ``gen``, by default training's generator)."""
        if isinstance(self.actor, GSDEActor):
            theta = self.sde_theta
            assert theta is not None
            return self.actor.explore(x, theta[: x.shape[0]])  # act(): one row, env 0's
        mean, log_std = self.actor(x)
        noise = torch.randn(
            mean.shape, generator=self.gen if gen is None else gen, device=self.device
        )
        return torch.tanh(mean + torch.exp(log_std) * noise)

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
    ) -> SAC:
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
        if c.use_sde:
            # SB3's collect_rollouts: new matrices at the start of each burst of train_freq
            # steps and, with sde_sample_freq > 0, every sde_sample_freq steps inside it
            i = self.core.vector_steps % c.train_freq
            if i == 0 or (c.sde_sample_freq > 0 and i % c.sde_sample_freq == 0):
                self.resample_sde()
        if self.core.warming_up and not (c.use_sde and c.use_sde_at_warmup):
            squashed = self.rng.uniform(-1.0, 1.0, (runner.n, self.action_dim))
        else:
            with torch.inference_mode():
                x = runner.packer.to_tensor(obs, self.device)
                squashed = self._sample_squashed(x).cpu().numpy()
            if not np.isfinite(squashed).all():  # name the loss that caused it, if one did
                self._check_losses()
                raise NonFiniteError("action", self.steps)
        _, reward, term, trunc, real_next, _, rows = runner.step(
            self.to_env_action(squashed), wall0
        )
        self.buffer.add(obs, squashed, reward, real_next, term, trunc, c.gamma, check=False)
        g = self.core.stored()
        if g:
            self._train(g)
        return rows

    def batch_tensors(self, data: dict[str, np.ndarray]) -> dict[str, Any]:
        """Replayed arrays as tensors (:func:`tdlab.deep.offpolicy.batch_tensors`).

        ``live_discount`` is ``discount * (1 - terminated)``: a truncated transition keeps
        its discount (it bootstraps from its stored final observation); a terminated one
        gets 0.
        """
        return offpolicy.batch_tensors(data, self.runner.packer, self.device)

    def _train(self, gradient_steps: int) -> None:
        """``gradient_steps`` updates on uniformly replayed batches."""
        B = self.config.batch_size
        t = self.core.burst(gradient_steps)
        # white noise: one draw per row, for the actor's sample and for the target's; gSDE:
        # one fresh exploration matrix per update shared by both (SB3's reset_noise in train)
        if isinstance(self.actor, GSDEActor):
            shape: tuple[int, ...] = (1, self.actor.feature_dim, self.action_dim)
        else:
            shape = (2, B, self.action_dim)
        noise = torch.randn((gradient_steps, *shape), generator=self.gen, device=self.device)
        for k in range(gradient_steps):
            self._update(self.core.batch(t, k, gradient_steps), noise[k])
        if self.watch.pending >= CHECK_EVERY:
            self._check_losses()

    def targets(self, t: dict[str, Any], noise: torch.Tensor, alpha: torch.Tensor) -> torch.Tensor:
        """Soft TD targets ``r + live_discount * (min_i Q'_i(s', a') - alpha log pi(a'|s'))``.

        ``a' = tanh(mu(s') + sigma(s') noise)`` from the current actor; ``noise`` is ``(B, A)``
        (with gSDE: ``a' = tanh(mu(s') + z(s') @ (noise * std))``, ``noise`` ``(F, A)``).
        """
        with torch.no_grad():
            next_a, next_logp = self.actor.sample(t["next_obs"], noise)
            next_q = self.q_target(t["next_obs"], next_a).amin(0)
            return t["reward"] + t["live_discount"] * (next_q - alpha * next_logp)

    def _update(self, t: dict[str, Any], noise: torch.Tensor) -> None:
        """One gradient step of the critics, the actor and the temperature, then Polyak.

        ``self.clock`` (:class:`~tdlab.deep.offpolicy.PhaseClock`) times the phases when
        enabled: ``policy`` (the actor's sample at ``s``), ``target``, ``critic`` (loss,
        backward, Adam), ``actor`` (actor and temperature: loss, backward, Adam), ``polyak``.
        """
        c, clock = self.config, self.clock
        clip = math.isfinite(c.max_grad_norm)
        clock.start()
        alpha = self.log_alpha.detach().exp()  # every loss uses the alpha from before the step
        pi_a, logp = self.actor.sample(t["obs"], noise[0])
        clock.mark("policy")
        y = self.targets(t, noise[-1], alpha)
        clock.mark("target")
        # critics: 0.5 * (MSE_1 + MSE_2), SB3's loss, is the mean over both critics' errors
        q_loss = (self.q(t["obs"], t["action"]) - y).square().mean()
        self.q_optimizer.zero_grad(set_to_none=True)
        q_loss.backward()
        norm = self._clip(self._q_params) if clip else None
        self.q_optimizer.step()
        clock.mark("critic")
        # actor (against the updated critics) and temperature, one backward pass; the
        # critics' part of it runs each row through its smaller critic only (min_value)
        pi_loss = (alpha * logp - self.q.min_value(t["obs"], pi_a)).mean()
        loss = pi_loss
        if self.learn_alpha:
            loss = loss - (self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.pi_optimizer.zero_grad(set_to_none=True)
        loss.backward(inputs=self._pi_params)
        if norm is not None:  # the temperature is not clipped
            norm = norm + self._clip(self._actor_params)
        self.pi_optimizer.step()
        clock.mark("actor")
        self.core.updates += 1
        if self.core.updates % c.target_update_interval == 0:
            self._polyak()
        clock.mark("polyak")
        # kept on the device (no host sync here), checked every CHECK_EVERY updates
        self.watch.add(self.core.updates, critic_loss=q_loss.detach(), actor_loss=pi_loss.detach())
        if norm is not None:
            self.watch.add(self.core.updates, grad_norm=norm)

    def _clip(self, params: list[Any]) -> torch.Tensor:
        return torch.nn.utils.clip_grad_norm_(params, self.config.max_grad_norm, foreach=True)

    def _check_losses(self) -> None:
        """Raise :class:`NonFiniteError` if a loss (or gradient norm) since the last check was NaN/inf."""
        means = self.watch.check(self.steps)
        if means is not None:
            self.last_losses = means

    # -- state ----------------------------------------------------------------------
    def modules(self) -> dict[str, Any]:
        return {"actor": self.actor, "q": self.q, "q_target": self.q_target}

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume: weights (safetensors bytes), optimizers, replay, RNGs."""
        self._check_losses()
        return {
            "algo": self.name,
            "config": dataclasses.asdict(self.config),
            "seed": self.seed,
            "weights": common.module_bytes(self.modules()),
            "log_alpha": np.float64(self.log_alpha.detach().cpu()),
            **(
                {"sde_theta": self.sde_theta.detach().cpu().numpy().copy()}
                if self.sde_theta is not None
                else {}
            ),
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
        with torch.no_grad():
            self.log_alpha.fill_(float(d["log_alpha"]))
        if self.sde_theta is not None:
            theta = d.get("sde_theta")
            shape = tuple(self.sde_theta.shape)
            if theta is None or tuple(np.shape(theta)) != shape:
                got = "none" if theta is None else f"shape {tuple(np.shape(theta))}"
                raise ConfigError(
                    f"the checkpoint's gSDE exploration matrices ({got}) do not fit this "
                    f"learner's {shape}; resume it with the use_sde, net_arch and num_envs "
                    f"it was saved with."
                )
            self.sde_theta = torch.as_tensor(np.asarray(theta, np.float32), device=self.device)
        common.load_optimizer_state(self.q_optimizer, d["optimizers"]["q"])
        common.load_optimizer_state(self.pi_optimizer, d["optimizers"]["pi"])
        k = self.core.load_state_dict(d)
        self.horizon = None if k["horizon"] is None else int(k["horizon"])
        self.train_seconds = float(k["train_seconds"])
        self.last_losses = {str(n): float(v) for n, v in dict(k["last_losses"]).items()}
        self.watch.clear()

    def close(self) -> None:
        self.runner.close()


# ---------------------------------------------------------------------- registry hooks
def config_class(name: str) -> type:
    return SACConfig


def build(
    name: str, env: Any, config: SACConfig, runs: int = 1, seed: int = 0, batched: Any = None
) -> SAC:
    if runs != 1:
        raise ConfigError(
            f"{name} learns one run at a time; use --runs 1 (run seeds side by side with "
            "tdlab sweep, or several --seed values)."
        )
    return SAC(env, config, seed=seed, name=name)
