"""The on-policy agents' network: a policy and a value network, and what acts with it.

* :func:`check_net_arch` / :func:`arch_of`: ``net_arch`` as Stable-Baselines3 writes
  it (one list for both networks, or a ``{pi, vf}`` table).
* :class:`ActorCritic`: an encoder and head per network (pi and vf, separate, as in
  Stable-Baselines3), orthogonal init as in OpenAI Baselines, and for vector
  observations a plain (Linear, activation) chain that skips ``nn.Module``'s
  per-call overhead.
* :class:`ExportedPolicy`: observation normalization then the actor (what ONNX and
  TorchScript exports hold).
* :func:`act_one`: the action of one observation (``agent.act``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from torch import nn

from tdlab.deep import common
from tdlab.deep.common import ObsPacker
from tdlab.deep.distributions import ActionSpec
from tdlab.deep.nets import _ortho_init, make_encoder
from tdlab.deep.normalize import ObsNormalizer
from tdlab.errors import ConfigError


def check_net_arch(value: Any) -> list[int] | dict[str, list[int]]:
    """A valid ``net_arch``: hidden sizes for both networks, or a ``{pi, vf}`` table of them.

    >>> check_net_arch([64, 64]), check_net_arch({"pi": [32], "vf": [128, 128]})
    ([64, 64], {'pi': [32], 'vf': [128, 128]})
    """
    if isinstance(value, dict):
        if set(value) != {"pi", "vf"}:
            raise ConfigError(
                f"net_arch as a table needs exactly the keys pi and vf (like {{pi = [64, 64], "
                f"vf = [64, 64]}}), got {value!r}."
            )
        return {k: common.check_hidden(f"net_arch.{k}", value[k]) for k in ("pi", "vf")}
    return common.check_hidden("net_arch", value)


def arch_of(net_arch: list[int] | dict[str, list[int]]) -> dict[str, list[int]]:
    """``net_arch`` as ``{"pi": [...], "vf": [...]}`` (a list means the same for both)."""
    if isinstance(net_arch, dict):
        return {"pi": list(net_arch["pi"]), "vf": list(net_arch["vf"])}
    return {"pi": list(net_arch), "vf": list(net_arch)}


class ActorCritic(nn.Module):
    """A policy network and a value network over (normalized, packed) observations.

    Each network is :func:`~tdlab.deep.nets.make_encoder`'s encoder (an MLP for
    vectors, the Nature CNN for images) with its own linear head: the policy's
    outputs the action distribution's parameters (logits, or the Gaussian mean),
    the value head ``V(s)``. With ``ortho`` the hidden layers get orthogonal init
    with gain ``sqrt(2)``, the policy head 0.01 and the value head 1 (the
    implementation detail of OpenAI Baselines that SB3 and CleanRL keep).

    Input: a packed observation batch ``(B, *packer.shape)`` (the rows of
    :class:`~tdlab.deep.common.ObsPacker`); Dict and Tuple rows are split back into
    their leaves here, so storage and export see one tensor.

    ``slices = ((a, b), (c, d))`` (vector observations only) gives each network
    its own columns: the policy reads ``x[:, a:b]`` and the value network
    ``x[:, c:d]``. A centralized critic (MAPPO) is this: rows ``[own observation
    | agent id | global state]``, the actor on the first two, the critic on the
    last two (:mod:`tdlab.marl.vector`).
    """

    def __init__(
        self,
        packer: ObsPacker,
        spec: ActionSpec,
        net_arch: dict[str, list[int]],
        activation: str = "tanh",
        ortho: bool = True,
        critic: bool = True,
        slices: tuple[tuple[int, int], tuple[int, int]] | None = None,
    ) -> None:
        super().__init__()
        self.packer = packer
        space = packer.space
        pi_space = vf_space = space
        self.slices = None if slices is None else (tuple(slices[0]), tuple(slices[1]))
        if self.slices is not None:
            from gymnasium import spaces

            if packer.structured or len(packer.shape) != 1:
                raise ConfigError(f"input slices need vector observations, got {packer.space}.")
            width = packer.shape[0]
            for lo, hi in self.slices:
                if not 0 <= lo < hi <= width:
                    raise ConfigError(
                        f"input slice ({lo}, {hi}) does not fit observations of {width} columns."
                    )
            (a, b), (c, d) = self.slices
            pi_space = spaces.Box(-np.inf, np.inf, (b - a,), np.float32)
            vf_space = spaces.Box(-np.inf, np.inf, (d - c,), np.float32)
        self.pi_encoder = make_encoder(pi_space, net_arch["pi"], activation, ortho)
        self.pi_head = nn.Linear(self.pi_encoder.out_dim, spec.head.out_dim)
        self.head = spec.head
        self.vf_encoder: nn.Module | None = None
        self.vf_head: nn.Module | None = None
        if critic:
            self.vf_encoder = make_encoder(vf_space, net_arch["vf"], activation, ortho)
            self.vf_head = nn.Linear(self.vf_encoder.out_dim, 1)
        if ortho:
            _ortho_init(self.pi_head, 0.01)
            if self.vf_head is not None:
                _ortho_init(self.vf_head, 1.0)

        # Vector observations: the MLPs as plain (Linear, activation function) chains, called
        # without nn.Module's per-call machinery (about a third of a small forward's time).
        self._pi_chain = _chain(self.pi_encoder, self.pi_head)
        self._vf_chain = (
            _chain(self.vf_encoder, self.vf_head) if self.vf_encoder is not None else None
        )

    def _input(self, x: torch.Tensor) -> Any:
        if not self.packer.structured:
            return x
        return _unpack_tensor(self.packer, x)

    def _pi_x(self, x: torch.Tensor) -> torch.Tensor:
        return x if self.slices is None else x[..., self.slices[0][0] : self.slices[0][1]]

    def _vf_x(self, x: torch.Tensor) -> torch.Tensor:
        return x if self.slices is None else x[..., self.slices[1][0] : self.slices[1][1]]

    def actor(self, x: torch.Tensor) -> torch.Tensor:
        """The action distribution's parameters: logits ``(B, n)`` / ``(B, sum nvec)``, or means."""
        if self._pi_chain is not None:
            return _run_chain(self._pi_chain, self._pi_x(x))
        return self.pi_head(self.pi_encoder(self._input(self._pi_x(x))))

    def critic(self, x: torch.Tensor) -> torch.Tensor:
        """``V(s)``, shape ``(B,)``."""
        if self._vf_chain is not None:
            return _run_chain(self._vf_chain, self._vf_x(x)).squeeze(-1)
        assert self.vf_encoder is not None and self.vf_head is not None
        return self.vf_head(self.vf_encoder(self._input(self._vf_x(x)))).squeeze(-1)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``(distribution parameters, V(s))`` of a batch."""
        if self._pi_chain is not None and self._vf_chain is not None:
            return (
                _run_chain(self._pi_chain, self._pi_x(x)),
                _run_chain(self._vf_chain, self._vf_x(x)).squeeze(-1),
            )
        assert self.vf_encoder is not None and self.vf_head is not None
        if self.slices is not None:
            return self.actor(x), self.critic(x)
        inp = self._input(x)
        return (
            self.pi_head(self.pi_encoder(inp)),
            self.vf_head(self.vf_encoder(inp)).squeeze(-1),
        )


_ACT_FUNCTIONS: dict[type, Callable[[torch.Tensor], torch.Tensor]] = {
    nn.Tanh: torch.tanh,
    nn.ReLU: torch.relu,
}


def _chain(encoder: Any, head: Any) -> list[tuple[nn.Linear, Any]] | None:
    """An encoder's MLP and a head as ``[(Linear, activation function or None), ...]``.

    None where the encoder is not a plain MLP on a float vector (images, one-hot
    inputs, Dict observations): those take the modules' own forward.
    """
    if getattr(encoder, "kind", None) not in ("box", "multibinary"):
        return None
    layers = list(encoder.torso) if encoder.torso is not None else []
    chain: list[tuple[nn.Linear, Any]] = []
    for layer in layers:
        if isinstance(layer, nn.Linear):
            chain.append((layer, None))
        elif chain and chain[-1][1] is None:
            fn = _ACT_FUNCTIONS.get(type(layer), layer)
            chain[-1] = (chain[-1][0], fn)
        else:
            return None
    chain.append((head, None))
    return chain


def _run_chain(chain: list[tuple[nn.Linear, Any]], x: torch.Tensor) -> torch.Tensor:
    h = x.reshape(x.shape[0], -1) if x.dim() != 2 else x
    if h.dtype != torch.float32:
        h = h.float()
    for layer, fn in chain:
        h = torch.nn.functional.linear(h, layer.weight, layer.bias)
        if fn is not None:
            h = fn(h)
    return h


def _unpack_tensor(packer: ObsPacker, x: torch.Tensor) -> Any:
    """Packed rows ``(B, width)`` back into the space's dict / tuple of tensors."""
    from gymnasium import spaces

    b = x.shape[0]
    flat: dict[tuple[Any, ...], torch.Tensor] = {}
    for (path, sp, shape, _), lo, hi in zip(
        packer.leaves, packer.offsets[:-1], packer.offsets[1:], strict=True
    ):
        part = x[:, int(lo) : int(hi)].reshape(b, *shape)
        if isinstance(sp, (spaces.Discrete, spaces.MultiDiscrete)):
            part = part.long()
        elif isinstance(sp, spaces.Box) and np.dtype(sp.dtype) == np.uint8:
            part = part.to(torch.uint8)
        flat[path] = part

    def nest(space: Any, path: tuple[Any, ...]) -> Any:
        if isinstance(space, spaces.Dict):
            return {k: nest(space.spaces[k], (*path, k)) for k in space.spaces}
        if isinstance(space, spaces.Tuple):
            return tuple(nest(s, (*path, i)) for i, s in enumerate(space.spaces))
        return flat[path]

    return nest(packer.space, ())


class ExportedPolicy(nn.Module):
    """What ``policy_module()`` exports: observation normalization (if any), then the actor.

    Maps packed observations ``(B, *obs_shape)`` to logits (discrete actions: the
    greedy action is their argmax, per component for MultiDiscrete) or to the
    Gaussian mean (Box actions; the agent clips it to the bounds).
    """

    def __init__(self, policy: ActorCritic, normalize: nn.Module | None) -> None:
        super().__init__()
        self.normalize = normalize if normalize is not None else nn.Identity()
        self.policy = policy

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.policy.actor(self.normalize(x))


def act_one(
    policy: ActorCritic,
    spec: ActionSpec,
    packer: ObsPacker,
    obs_norm: ObsNormalizer | None,
    device: Any,
    gen: torch.Generator,
    obs: Any,
    deterministic: bool,
    action_mask: Any,
) -> Any:
    """The action of one observation as the env takes it (int, or an array)."""
    batch = _add_batch_axis(obs)
    rows = packer.pack(batch)
    if obs_norm is not None:
        rows = obs_norm(rows)
    x = packer_tensor(rows, device)
    mask = None
    if action_mask is not None and spec.mask_width:
        m = np.asarray(action_mask, dtype=bool).reshape(1, -1)
        mask = torch.from_numpy(fix_mask(m)).to(device)
    with torch.inference_mode():
        params = policy.actor(x)
        if deterministic:
            a = spec.head.mode(params, mask)
        else:
            a, _ = spec.head.sample(params, gen, mask)
    out = spec.to_env(a.cpu().numpy())[0]
    return int(out) if spec.kind == "discrete" else out


def packer_tensor(rows: np.ndarray, device: Any) -> torch.Tensor:
    """Packed rows as one tensor (float64 as float32) on ``device``."""
    t = torch.from_numpy(np.ascontiguousarray(rows))
    if t.dtype == torch.float64:
        t = t.float()
    return t if device.type == "cpu" else t.to(device)


def fix_mask(m: np.ndarray) -> np.ndarray:
    """Rows with no legal action are taken as all legal (the env's actions are then all alike)."""
    empty = ~m.any(axis=1)
    if empty.any():
        m = m.copy()
        m[empty] = True
    return m


def _add_batch_axis(obs: Any) -> Any:
    if isinstance(obs, dict):
        return {k: _add_batch_axis(v) for k, v in obs.items()}
    if isinstance(obs, tuple):
        return tuple(_add_batch_axis(v) for v in obs)
    return np.asarray(obs)[None]
