"""Network builders: shapes per space, uint8 scaling, dueling identity, orthogonal init, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.vector.utils import batch_space

from tdlab.errors import ConfigError

torch = pytest.importorskip("torch")

from tdlab.deep.nets import (  # noqa: E402  (after the importorskip)
    NatureCNN,
    QNetwork,
    activation,
    flat_obs_dim,
    is_image_space,
    make_encoder,
    mlp,
    obs_to_tensor,
)

B = 3


@pytest.fixture(autouse=True)
def _seed() -> None:
    torch.manual_seed(0)


def _batch(space: spaces.Space, seed: int = 0) -> object:
    """A numpy batch of B samples with a leading batch axis (nested for Dict and Tuple)."""
    batched = batch_space(space, B)
    batched.seed(seed)
    return batched.sample()


IMAGE_84 = spaces.Box(0, 255, (3, 84, 84), np.uint8)
IMAGE_64 = spaces.Box(0, 255, (4, 64, 64), np.uint8)


# ---------------------------------------------------------------------- encoders and Q shapes
@pytest.mark.parametrize(
    ("space", "hidden", "out_dim"),
    [
        (spaces.Box(-1, 1, (4,), np.float32), (64, 64), 64),
        (spaces.Box(-1, 1, (2, 3), np.float64), (16,), 16),
        (spaces.Box(-1, 1, (2, 3), np.float32), (), 6),
        (IMAGE_84, (64, 64), 512),
        (IMAGE_64, (), 512),
        (spaces.Discrete(5, start=-2), (8,), 8),
        (spaces.Discrete(5), (), 5),
        (spaces.MultiBinary(7), (), 7),
        (spaces.MultiDiscrete([3, 2, 4]), (), 9),
        (spaces.Dict({"image": IMAGE_84, "vec": spaces.Box(-1, 1, (5,))}), (32,), 512 + 32),
        (spaces.Tuple((spaces.Discrete(3), spaces.Box(-1, 1, (2,)))), (), 5),
    ],
)
def test_encoder_and_qnetwork_shapes(space: spaces.Space, hidden: tuple, out_dim: int) -> None:
    obs = obs_to_tensor(_batch(space), space, "cpu")
    enc = make_encoder(space, hidden)
    assert enc.out_dim == out_dim
    assert enc(obs).shape == (B, out_dim)
    for dueling in (False, True):
        q = QNetwork(space, 6, hidden, dueling=dueling)
        assert q(obs).shape == (B, 6)


def test_vector_qnetwork_is_mlp_then_head() -> None:
    q = QNetwork(spaces.Box(-1, 1, (4,)), 2, hidden=(32, 16))
    linears = [m for m in q.modules() if isinstance(m, torch.nn.Linear)]
    assert [(m.in_features, m.out_features) for m in linears] == [(4, 32), (32, 16), (16, 2)]


def test_one_hot_encodings_without_hidden() -> None:
    md = spaces.MultiDiscrete([3, 2], start=[1, -1])
    enc = make_encoder(md, hidden=[])
    out = enc(obs_to_tensor(np.array([[1, -1], [3, 0]]), md))
    assert out.tolist() == [[1, 0, 0, 1, 0], [0, 0, 1, 0, 1]]
    assert flat_obs_dim(md) == 5


def test_dict_features_are_concatenated_in_sorted_key_order() -> None:
    space = spaces.Dict({"b": spaces.Discrete(2), "a": spaces.Discrete(3)})
    enc = make_encoder(space, hidden=[])
    out = enc({"b": torch.tensor([1]), "a": torch.tensor([0])})
    assert enc.keys == ["a", "b"]
    assert out.tolist() == [[1, 0, 0, 0, 1]]


def test_obs_to_tensor_dtypes_and_no_copy() -> None:
    box = np.zeros((B, 4), np.float32)
    t = obs_to_tensor(box, spaces.Box(-1, 1, (4,)))
    assert t.dtype == torch.float32 and np.shares_memory(t.numpy(), box)
    img = np.zeros((B, *IMAGE_64.shape), np.uint8)
    t = obs_to_tensor(img, IMAGE_64)
    assert t.dtype == torch.uint8 and np.shares_memory(t.numpy(), img)
    assert obs_to_tensor(np.zeros((B, 4)), spaces.Box(-1, 1, (4,))).dtype == torch.float32
    assert obs_to_tensor(np.array([0, 1]), spaces.Discrete(2)).dtype == torch.int64
    nested = spaces.Dict({"t": spaces.Tuple((spaces.Discrete(2), IMAGE_64))})
    out = obs_to_tensor(_batch(nested), nested)
    assert isinstance(out, dict) and isinstance(out["t"], tuple)
    assert [x.dtype for x in out["t"]] == [torch.int64, torch.uint8]


# ---------------------------------------------------------------------- images
def test_nature_cnn_scales_uint8_inside_forward() -> None:
    cnn = NatureCNN((4, 64, 64))
    x = torch.randint(0, 256, (2, 4, 64, 64), dtype=torch.uint8)
    torch.testing.assert_close(cnn(x), cnn(x.float() / 255.0))
    assert not torch.allclose(cnn(x), cnn(x.float()))  # float input is not rescaled


def test_nature_cnn_layers_and_odd_sizes() -> None:
    cnn = NatureCNN((4, 84, 84))
    convs = [m for m in cnn.modules() if isinstance(m, torch.nn.Conv2d)]
    assert [(m.out_channels, m.kernel_size, m.stride) for m in convs] == [
        (32, (8, 8), (4, 4)),
        (64, (4, 4), (2, 2)),
        (64, (3, 3), (1, 1)),
    ]
    assert cnn.fc[0].in_features == 64 * 7 * 7  # the paper's 7x7x64 for 84x84 frames
    for h, w in [(36, 36), (37, 100)]:
        assert NatureCNN((1, h, w))(torch.zeros(1, 1, h, w)).shape == (1, 512)


def test_image_space_heuristic() -> None:
    assert is_image_space(IMAGE_84) and is_image_space(IMAGE_64)
    assert not is_image_space(spaces.Box(0, 255, (84, 84, 3), np.uint8))  # channel-last
    assert not is_image_space(spaces.Box(0, 1, (3, 84, 84), np.uint8))  # not 0..255
    assert not is_image_space(spaces.Box(0, 255, (84, 84), np.uint8))
    assert not is_image_space(spaces.Discrete(3))


def test_channel_last_uint8_image_warns_and_gets_an_mlp() -> None:
    with pytest.warns(UserWarning, match="channel-last"):
        enc = make_encoder(spaces.Box(0, 255, (40, 40, 3), np.uint8), hidden=[8])
    assert enc.kind == "box"


# ---------------------------------------------------------------------- dueling and init
def test_dueling_mean_over_actions_is_the_value() -> None:
    q = QNetwork(spaces.Box(-1, 1, (4,)), 5, hidden=(16,), dueling=True)
    obs = torch.randn(8, 4)
    features = q.encoder(obs)
    values = q.value_stream(features)
    out = q(obs)
    torch.testing.assert_close(out.mean(dim=1, keepdim=True), values)
    with torch.no_grad():  # a constant on V shifts every action's Q by that constant
        q.value_stream[-1].bias += 2.5
    torch.testing.assert_close(q(obs), out + 2.5)


def test_orthogonal_init_rows_are_orthogonal_with_the_gain() -> None:
    net = mlp(256, [128, 64], 4, activation="tanh", out_gain=0.01, ortho=True)
    linears = [m for m in net if isinstance(m, torch.nn.Linear)]
    for layer, gain in zip(linears, [math.sqrt(2), math.sqrt(2), 0.01], strict=True):
        w = layer.weight.detach().double()
        eye = torch.eye(w.shape[0], dtype=torch.float64)
        torch.testing.assert_close(w @ w.T, gain**2 * eye, atol=1e-6, rtol=0)
        assert torch.count_nonzero(layer.bias) == 0
    assert isinstance(net[1], torch.nn.Tanh)


def test_mlp_without_out_dim_ends_in_activation_and_empty_is_identity() -> None:
    net = mlp(3, [5], None)
    assert isinstance(net[-1], torch.nn.ReLU)
    assert len(mlp(3, [], None)) == 0


# ---------------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "space",
    [
        spaces.Text(5),
        spaces.Graph(spaces.Box(-1, 1, (2,)), None),
        spaces.Sequence(spaces.Discrete(2)),
    ],
)
def test_unsupported_spaces_name_the_space(space: spaces.Space) -> None:
    with pytest.raises(ConfigError, match=f"{type(space).__name__}.*supported"):
        make_encoder(space)
    with pytest.raises(ConfigError, match="supported"):
        make_encoder(spaces.Dict({"ok": spaces.Discrete(2), "bad": space}))


def test_too_small_images_and_bad_arguments() -> None:
    with pytest.raises(ConfigError, match="35 x 84 is too small.*at least 36"):
        make_encoder(spaces.Box(0, 255, (3, 35, 84), np.uint8))
    with pytest.raises(ConfigError, match="unknown activation 'rleu'.*relu.*Did you mean 'relu'"):
        activation("rleu")
    with pytest.raises(ConfigError, match="unknown activation"):
        QNetwork(spaces.Box(-1, 1, (4,)), 2, activation="sigmoid")
    with pytest.raises(ConfigError, match=r"hidden\[1\] must be a positive int, got 0"):
        mlp(4, [8, 0], 2)
    with pytest.raises(ConfigError, match="n_actions must be a positive int"):
        QNetwork(spaces.Box(-1, 1, (4,)), 0)
    with pytest.raises(ConfigError, match="out_gain"):
        mlp(4, [8], 2, out_gain=0.01)
    with pytest.raises(ConfigError, match="empty observation space"):
        make_encoder(spaces.Dict({}))
