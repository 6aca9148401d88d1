"""Network builders shared by the deep agents: MLPs, the Nature DQN torso, encoders, Q-networks.

One place builds the function approximators, so DQN now and PPO, SAC and A2C later
read the same code:

* :func:`mlp`: ``Linear`` + activation layers, optionally with the orthogonal
  initialization PPO implementations use (gain ``sqrt(2)`` on hidden layers, a chosen
  gain on the output layer, zero biases).
* :class:`NatureCNN`: the convolutional torso of Mnih et al. (2015), "Human-level
  control through deep reinforcement learning", for channel-first images.
* :func:`make_encoder`: an :class:`Encoder` for any Box, Discrete, MultiBinary or
  MultiDiscrete observation space, and Dict / Tuple spaces of those.
* :class:`QNetwork`: encoder plus a linear head, or the dueling head of Wang et al.
  (2016), "Dueling Network Architectures for Deep Reinforcement Learning".
* :func:`obs_to_tensor`: a numpy observation batch to the tensors an encoder takes.

Every module takes and returns batches with a leading batch axis ``B``. uint8 images
stay uint8 up to the network, which scales them by ``1 / 255`` inside ``forward``, so
replay buffers and host-to-device copies move a quarter of the bytes.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from tdlab.errors import ConfigError, MissingDependencyError, suggest

try:
    import torch
    import torch.nn.functional as F
    from torch import nn
except ModuleNotFoundError as e:  # the deep extra is optional; say how to get it
    raise MissingDependencyError(
        "tdlab.deep.nets needs PyTorch; install the deep extra: pip install 'tdlab[deep]'."
    ) from e

#: A batch of observations as tensors: one tensor, or a dict / tuple of them (nested).
ObsTensor = torch.Tensor | dict[str, Any] | tuple[Any, ...]

_ACTIVATIONS: dict[str, type[nn.Module]] = {
    "relu": nn.ReLU,
    "tanh": nn.Tanh,
    "elu": nn.ELU,
    "gelu": nn.GELU,
    "silu": nn.SiLU,
    "leaky_relu": nn.LeakyReLU,
}

#: The smallest image side the Nature CNN's three convolutions leave at least 1 pixel of.
MIN_IMAGE_SIDE = 36

_SUPPORTED = "Box, Discrete, MultiBinary, MultiDiscrete, and Dict or Tuple spaces of those"


def activation(name: str) -> type[nn.Module]:
    """The activation module class called ``name``.

    >>> activation("tanh")
    <class 'torch.nn.modules.activation.Tanh'>

    Raises:
        ConfigError: ``name`` is not one of ``relu, tanh, elu, gelu, silu, leaky_relu``.
    """
    if name not in _ACTIVATIONS:
        raise ConfigError(
            f"unknown activation {name!r}; choose one of {', '.join(_ACTIVATIONS)}."
            + suggest(str(name), _ACTIVATIONS)
        )
    return _ACTIVATIONS[name]


_activation = activation


def _positive_int(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ConfigError(f"{name} must be a positive int, got {value!r}.")
    return int(value)


def _ortho_init(layer: nn.Module, gain: float) -> None:
    assert isinstance(layer, (nn.Linear, nn.Conv2d))
    nn.init.orthogonal_(layer.weight, gain=gain)
    if layer.bias is not None:
        nn.init.zeros_(layer.bias)


def mlp(
    in_dim: int,
    hidden: Sequence[int],
    out_dim: int | None,
    activation: str = "relu",
    out_gain: float | None = None,
    ortho: bool = False,
) -> nn.Sequential:
    """A multilayer perceptron: ``(Linear, activation)`` per hidden size, then a final Linear.

    Args:
        in_dim: input features.
        hidden: hidden layer widths, in order; may be empty.
        out_dim: width of a final Linear without activation, or None for none (the
            output is then the last hidden layer's activation, or the input if
            ``hidden`` is empty).
        activation: an activation name (see :func:`activation`).
        out_gain: gain of the output layer's orthogonal init (CleanRL's PPO uses 0.01
            for the policy, 1.0 for the value); None means 1.0. Needs ``ortho`` and
            ``out_dim``.
        ortho: orthogonal weights (gain ``sqrt(2)`` for hidden layers) and zero biases,
            instead of PyTorch's default uniform init.

    >>> mlp(4, [8], 2)
    Sequential(
      (0): Linear(in_features=4, out_features=8, bias=True)
      (1): ReLU()
      (2): Linear(in_features=8, out_features=2, bias=True)
    )

    Raises:
        ConfigError: a width that is not a positive int, an unknown activation, or
            ``out_gain`` without ``ortho`` and ``out_dim``.
    """
    act = _activation(activation)  # the argument shadows the function's name
    in_dim = _positive_int(in_dim, "in_dim")
    widths = [_positive_int(h, f"hidden[{i}]") for i, h in enumerate(hidden)]
    if out_dim is not None:
        out_dim = _positive_int(out_dim, "out_dim")
    if out_gain is not None and not (ortho and out_dim is not None):
        raise ConfigError(
            f"out_gain = {out_gain!r} only applies with ortho=True and an out_dim, "
            f"got ortho={ortho} and out_dim={out_dim}."
        )
    layers: list[nn.Module] = []
    for width in widths:
        linear = nn.Linear(in_dim, width)
        if ortho:
            _ortho_init(linear, math.sqrt(2.0))
        layers += [linear, act()]
        in_dim = width
    if out_dim is not None:
        head = nn.Linear(in_dim, out_dim)
        if ortho:
            _ortho_init(head, 1.0 if out_gain is None else float(out_gain))
        layers.append(head)
    return nn.Sequential(*layers)


class NatureCNN(nn.Module):
    """The Nature DQN torso: 32 8x8/4, 64 4x4/2, 64 3x3/1 convolutions, then Linear 512, ReLU.

    Takes channel-first images ``(B, C, H, W)`` with ``H, W >= 36``. uint8 input is
    converted to float and divided by 255 inside :meth:`forward`; float input is used
    as is (it is taken to be already in ``[0, 1]``). The flatten size is found by a
    dummy forward pass at construction, so any image size works, not only 84 x 84.

    Args:
        obs_shape: ``(C, H, W)`` of one observation.
        features: width of the final Linear layer (``out_dim``).
        ortho: orthogonal init with gain ``sqrt(2)`` and zero biases (as in PPO on Atari).

    Attributes:
        out_dim: features per observation (``features``).

    >>> NatureCNN((4, 84, 84))(torch.zeros(2, 4, 84, 84, dtype=torch.uint8)).shape
    torch.Size([2, 512])

    Raises:
        ConfigError: ``obs_shape`` is not 3 positive ints, or ``H`` or ``W`` is below 36.
    """

    def __init__(self, obs_shape: Sequence[int], features: int = 512, ortho: bool = False) -> None:
        super().__init__()
        shape = tuple(obs_shape)
        if len(shape) != 3:
            raise ConfigError(
                f"NatureCNN needs a channel-first image shape (C, H, W), got {shape!r}."
            )
        c, h, w = (_positive_int(d, "obs_shape entries") for d in shape)
        if min(h, w) < MIN_IMAGE_SIDE:
            raise ConfigError(
                f"image {h} x {w} is too small for NatureCNN; both sides must be at least "
                f"{MIN_IMAGE_SIDE} (resize it, e.g. with gymnasium.wrappers.ResizeObservation)."
            )
        self.out_dim = _positive_int(features, "features")
        self.conv = nn.Sequential(
            nn.Conv2d(c, 32, kernel_size=8, stride=4),
            nn.ReLU(),
            nn.Conv2d(32, 64, kernel_size=4, stride=2),
            nn.ReLU(),
            nn.Conv2d(64, 64, kernel_size=3, stride=1),
            nn.ReLU(),
            nn.Flatten(),
        )
        with torch.no_grad():
            n_flat = int(self.conv(torch.zeros(1, c, h, w)).shape[1])
        self.fc = nn.Sequential(nn.Linear(n_flat, self.out_dim), nn.ReLU())
        if ortho:
            for layer in (*self.conv, *self.fc):
                if isinstance(layer, (nn.Conv2d, nn.Linear)):
                    _ortho_init(layer, math.sqrt(2.0))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """``(B, C, H, W)`` images (uint8 in ``0..255`` or float in ``[0, 1]``) to ``(B, out_dim)``."""
        if x.dtype == torch.uint8:
            x = x.float() / 255.0
        return self.fc(self.conv(x))


def is_image_space(space: gym.Space[Any]) -> bool:
    """Whether ``space`` holds channel-first uint8 images: a Box ``(C, H, W)`` over ``0..255``.

    Channel-first means ``C <= 4`` or ``C`` smaller than both ``H`` and ``W`` (the
    heuristic Stable-Baselines3 uses), so frame stacks ``(4, 84, 84)`` count and a
    channel-last ``(84, 84, 3)`` does not.

    >>> is_image_space(spaces.Box(0, 255, (4, 84, 84), np.uint8))
    True
    >>> is_image_space(spaces.Box(0.0, 1.0, (4, 84, 84), np.float32))
    False
    """
    if not isinstance(space, spaces.Box) or space.dtype != np.uint8 or len(space.shape) != 3:
        return False
    if not (np.all(space.low == 0) and np.all(space.high == 255)):
        return False
    c, h, w = space.shape
    return c <= 4 or (c < h and c < w)


def flat_obs_dim(space: gym.Space[Any]) -> int:
    """Length of the flat float vector an observation becomes before an MLP.

    Box and MultiBinary: the number of entries; Discrete: ``n`` (one-hot);
    MultiDiscrete: ``sum(nvec)`` (one-hot per component); Dict and Tuple: the sum over
    their parts.

    >>> flat_obs_dim(spaces.Dict({"pos": spaces.Box(-1, 1, (2, 3)), "room": spaces.Discrete(5)}))
    11

    Raises:
        ConfigError: a space of another kind (Text, Graph, Sequence, ...).
    """
    if isinstance(space, (spaces.Box, spaces.MultiBinary)):
        return math.prod(space.shape)
    if isinstance(space, spaces.Discrete):
        return int(space.n)
    if isinstance(space, spaces.MultiDiscrete):
        return int(np.sum(space.nvec))
    if isinstance(space, spaces.Dict):
        return sum(flat_obs_dim(s) for s in space.spaces.values())
    if isinstance(space, spaces.Tuple):
        return sum(flat_obs_dim(s) for s in space.spaces)
    raise ConfigError(f"cannot encode observation space {space!r}; supported are {_SUPPORTED}.")


class Encoder(nn.Module):
    """Observation batch to a feature batch ``(B, out_dim)``; build it with :func:`make_encoder`.

    Attributes:
        out_dim: features per observation.
        in_dim: flat input size of a vector leaf (:func:`flat_obs_dim`); 0 otherwise.
        kind: ``"box"``, ``"image"``, ``"discrete"``, ``"multibinary"``,
            ``"multidiscrete"``, ``"dict"`` or ``"tuple"``.
        torso: the MLP or :class:`NatureCNN` (empty ``Sequential`` for an empty MLP);
            None for Dict and Tuple, whose parts are in ``parts``.
        keys: the Dict keys in the (sorted) order their features are concatenated.
    """

    out_dim: int
    start: torch.Tensor  # Discrete: the space's first value (a buffer, so it follows .to())
    shift: torch.Tensor  # MultiDiscrete: offset - start of each component (a buffer)

    def __init__(
        self,
        observation_space: gym.Space[Any],
        hidden: Sequence[int] = (64, 64),
        activation: str = "relu",
        ortho: bool = False,
    ) -> None:
        super().__init__()
        space = observation_space
        self.observation_space = space
        self.keys: list[str] = []
        self.in_dim = 0
        self.torso: nn.Module | None = None
        self.parts = nn.ModuleList()
        if isinstance(space, (spaces.Dict, spaces.Tuple)):
            if len(space.spaces) == 0:
                raise ConfigError(f"cannot encode the empty observation space {space!r}.")
            if isinstance(space, spaces.Dict):
                self.kind = "dict"
                self.keys = sorted(space.spaces)
                subspaces = [space.spaces[k] for k in self.keys]
            else:
                self.kind = "tuple"
                subspaces = list(space.spaces)
            parts = [Encoder(s, hidden, activation, ortho) for s in subspaces]
            self.parts.extend(parts)
            self.out_dim = sum(p.out_dim for p in parts)
            return
        if is_image_space(space):
            assert isinstance(space, spaces.Box)
            self.kind = "image"
            self.torso = NatureCNN(space.shape, ortho=ortho)
            self.out_dim = self.torso.out_dim
            return
        self.in_dim = in_dim = flat_obs_dim(space)  # raises for unsupported spaces
        if isinstance(space, spaces.Box):
            self.kind = "box"
            if space.dtype == np.uint8 and len(space.shape) == 3:
                warnings.warn(
                    f"observation space {space} looks like a channel-last or unscaled image; "
                    "it gets an MLP on raw values. Transpose it to (C, H, W) over 0..255 "
                    "for the CNN.",
                    stacklevel=3,
                )
        elif isinstance(space, spaces.Discrete):
            self.kind = "discrete"
            self.n = int(space.n)
            self.register_buffer("start", torch.tensor(int(space.start)))
        elif isinstance(space, spaces.MultiBinary):
            self.kind = "multibinary"
        else:
            assert isinstance(space, spaces.MultiDiscrete)
            self.kind = "multidiscrete"
            nvec = np.asarray(space.nvec, dtype=np.int64).ravel()
            offsets = np.concatenate([[0], np.cumsum(nvec)[:-1]])
            # x - start + offset is the position of each component's 1 in the concatenation.
            shift = offsets - np.asarray(space.start, dtype=np.int64).ravel()
            self.register_buffer("shift", torch.as_tensor(shift))
        self.torso = mlp(in_dim, hidden, None, activation, ortho=ortho)
        self.out_dim = int(hidden[-1]) if len(hidden) else in_dim

    def _flat(self, x: torch.Tensor) -> torch.Tensor:
        """Flat float32 ``(B, flat_obs_dim)`` input of a vector leaf."""
        b = x.shape[0]
        if self.kind == "discrete":
            return F.one_hot((x.reshape(b) - self.start).long(), self.n).float()
        if self.kind == "multidiscrete":
            index = x.reshape(b, -1).long() + self.shift
            out = torch.zeros(b, self.in_dim, device=x.device)
            return out.scatter_(1, index, 1.0)
        return x.reshape(b, -1).float()

    def forward(self, obs: ObsTensor) -> torch.Tensor:
        """Encode a batch: a tensor, a dict of tensors (Dict) or a tuple of tensors (Tuple)."""
        if self.kind == "dict":
            assert isinstance(obs, dict)
            return torch.cat([p(obs[k]) for k, p in zip(self.keys, self.parts, strict=True)], 1)
        if self.kind == "tuple":
            assert isinstance(obs, (tuple, list))
            return torch.cat([p(o) for o, p in zip(obs, self.parts, strict=True)], 1)
        assert isinstance(obs, torch.Tensor) and self.torso is not None
        x = obs if self.kind == "image" else self._flat(obs)
        return self.torso(x)


def make_encoder(
    observation_space: gym.Space[Any],
    hidden: Sequence[int] = (64, 64),
    activation: str = "relu",
    ortho: bool = False,
) -> Encoder:
    """An :class:`Encoder` for ``observation_space``.

    * Box vectors (any shape, flattened), MultiBinary (as floats), Discrete (one-hot)
      and MultiDiscrete (one-hot per component, concatenated): an MLP with the
      ``hidden`` widths, ``out_dim = hidden[-1]``; empty ``hidden`` means just the flat
      input (``out_dim = flat_obs_dim(space)``).
    * Channel-first uint8 images (:func:`is_image_space`): a :class:`NatureCNN`
      (``out_dim = 512``; ``hidden`` is not used).
    * Dict: one encoder per key as above, features concatenated in sorted key order;
      Tuple: the same per index.

    >>> enc = make_encoder(spaces.Discrete(3), hidden=[])
    >>> enc.out_dim, enc(torch.tensor([2, 0])).tolist()
    (3, [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])

    Raises:
        ConfigError: an unsupported space (Text, Graph, Sequence, ...), an image that
            is too small, a bad width or an unknown activation.
    """
    return Encoder(observation_space, hidden, activation, ortho)


class QNetwork(nn.Module):
    """Action values ``Q(s, .)``: an encoder, then a linear head or a dueling head.

    The encoder comes from :func:`make_encoder`; for vector observations its MLP *is*
    the hidden layers, so the plain network is ``MLP(hidden) -> Linear(n_actions)``.
    With ``dueling`` (Wang et al. 2016) the features feed two streams, each
    ``Linear(d, d) -> activation -> Linear(d, 1 or n_actions)`` with ``d`` the
    encoder's ``out_dim`` (``hidden[-1]`` for vectors, 512 for images, as in the
    paper), combined as ``Q = V + A - mean_a A`` so that ``V`` is identifiable: the mean
    of ``Q`` over actions is ``V``.

    Args:
        observation_space: the env's (single) observation space.
        n_actions: number of discrete actions.
        hidden: encoder MLP widths (vector observations only).
        activation: an activation name (see :func:`activation`).
        dueling: use the dueling head.

    >>> q = QNetwork(spaces.Box(-1, 1, (4,)), n_actions=2, dueling=True)
    >>> q(torch.zeros(3, 4)).shape
    torch.Size([3, 2])
    """

    def __init__(
        self,
        observation_space: gym.Space[Any],
        n_actions: int,
        hidden: Sequence[int] = (64, 64),
        activation: str = "relu",
        dueling: bool = False,
    ) -> None:
        super().__init__()
        self.n_actions = _positive_int(n_actions, "n_actions")
        self.dueling = bool(dueling)
        self.encoder = make_encoder(observation_space, hidden, activation)
        d = self.encoder.out_dim
        self.head: nn.Module | None = None
        self.value_stream: nn.Module | None = None
        self.advantage_stream: nn.Module | None = None
        if self.dueling:
            self.value_stream = mlp(d, [d], 1, activation)
            self.advantage_stream = mlp(d, [d], self.n_actions, activation)
        else:
            self.head = nn.Linear(d, self.n_actions)

    def forward(self, obs: ObsTensor) -> torch.Tensor:
        """``(B, n_actions)`` action values for a batch of observations."""
        features = self.encoder(obs)
        if self.head is not None:
            return self.head(features)
        assert self.value_stream is not None and self.advantage_stream is not None
        value = self.value_stream(features)
        advantage = self.advantage_stream(features)
        return value + advantage - advantage.mean(dim=1, keepdim=True)


def obs_to_tensor(obs: Any, space: gym.Space[Any], device: torch.device | str = "cpu") -> ObsTensor:
    """A numpy observation batch (leading batch axis) as the tensors an :class:`Encoder` takes.

    uint8 Boxes (images) stay uint8, other Boxes and MultiBinary become float32,
    Discrete and MultiDiscrete int64; Dict gives a dict and Tuple a tuple, recursively.
    Arrays that already have the target dtype are not copied on the CPU
    (``torch.as_tensor`` shares their memory).

    >>> obs_to_tensor(np.zeros((2, 3)), spaces.Box(-1, 1, (3,))).dtype
    torch.float32

    Raises:
        ConfigError: a space of a kind :func:`make_encoder` does not support.
    """
    if isinstance(space, spaces.Dict):
        return {k: obs_to_tensor(obs[k], s, device) for k, s in space.spaces.items()}
    if isinstance(space, spaces.Tuple):
        return tuple(obs_to_tensor(o, s, device) for o, s in zip(obs, space.spaces, strict=True))
    if isinstance(space, spaces.Box):
        dtype: type[np.generic] = np.uint8 if space.dtype == np.uint8 else np.float32
    elif isinstance(space, spaces.MultiBinary):
        dtype = np.float32
    elif isinstance(space, (spaces.Discrete, spaces.MultiDiscrete)):
        dtype = np.int64
    else:
        raise ConfigError(f"cannot encode observation space {space!r}; supported are {_SUPPORTED}.")
    return torch.as_tensor(np.asarray(obs, dtype=dtype), device=device)
