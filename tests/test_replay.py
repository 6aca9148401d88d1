"""Replay machinery: sum tree, ring buffer, n-step returns, prioritized replay (numpy only)."""

from __future__ import annotations

import io

import numpy as np
import pytest
from scipy import stats

from tdlab.deep.replay import FIELDS, NStepAccumulator, PrioritizedReplayBuffer, ReplayBuffer
from tdlab.deep.sumtree import SumTree
from tdlab.errors import ConfigError


# ---------------------------------------------------------------------- sum tree
@pytest.mark.parametrize("capacity", [1, 5, 64, 1000])
def test_sumtree_total_after_batched_updates_with_duplicates(capacity: int) -> None:
    rng = np.random.default_rng(0)
    tree = SumTree(capacity)
    leaves = np.zeros(capacity)
    for _ in range(50):
        idx = rng.integers(0, capacity, size=rng.integers(1, 2 * capacity + 2))  # duplicates
        pr = rng.uniform(0.01, 10.0, size=idx.size)
        tree.update(idx, pr)
        for i, p in zip(idx, pr, strict=True):  # sequential oracle: the last write wins
            leaves[i] = p
        np.testing.assert_array_equal(tree.get(np.arange(capacity)), leaves)
        assert tree.total() == pytest.approx(leaves.sum(), rel=1e-12)
        assert tree.min() == leaves[leaves > 0].min()


def test_sumtree_parents_recomputed_not_incremented() -> None:
    tree = SumTree(4)
    tree.update([1, 1, 1], [5.0, 7.0, 2.0])
    assert tree.total() == 2.0
    tree.update([1], [3.0])
    assert tree.total() == 3.0
    assert tree.min() == 3.0  # unwritten leaves do not count as 0


@pytest.mark.parametrize("integer_priorities", [True, False])
def test_sumtree_find_matches_cumsum_searchsorted(integer_priorities: bool) -> None:
    rng = np.random.default_rng(1)
    capacity = 777
    tree = SumTree(capacity)
    filled = 600  # leave some leaves empty, as in a buffer not yet full
    pr = (
        rng.integers(1, 20, size=filled).astype(float)
        if integer_priorities
        else rng.random(filled) + 1e-3
    )
    tree.update(np.arange(filled), pr)
    csum = np.cumsum(pr)
    values = rng.uniform(0, tree.total(), size=20_000)
    if integer_priorities:  # hit the boundaries exactly too
        values = np.concatenate([values, csum[:-1], [0.0]])
    expected = np.searchsorted(csum, values, side="right")
    np.testing.assert_array_equal(tree.find(values), expected)
    # The very top lands on the last non-empty leaf, never on an empty one.
    assert tree.find([tree.total()]).tolist() == [filled - 1]


def test_sumtree_stratified_sampling_frequencies_match_priorities() -> None:
    rng = np.random.default_rng(2)
    pr = np.array([1.0, 2.0, 3.0, 4.0, 0.5, 9.5])
    tree = SumTree(8)
    tree.update(np.arange(pr.size), pr)
    draws = np.concatenate([tree.stratified_sample(32, rng) for _ in range(6250)])  # 200k
    counts = np.bincount(draws, minlength=8)
    assert counts[pr.size :].sum() == 0
    expected = draws.size * pr / pr.sum()
    assert stats.chisquare(counts[: pr.size], expected).pvalue > 1e-3
    np.testing.assert_allclose(counts[: pr.size] / draws.size, pr / pr.sum(), atol=3e-3)


def test_sumtree_state_dict_rebuild_is_exact() -> None:
    rng = np.random.default_rng(3)
    tree = SumTree(100)
    for _ in range(20):
        tree.update(rng.integers(0, 90, 30), rng.random(30) + 0.1)
    copy = SumTree(100)
    copy.load_state_dict(tree.state_dict())
    assert copy.total() == tree.total() and copy.min() == tree.min()
    values = rng.uniform(0, tree.total(), 1000)
    np.testing.assert_array_equal(copy.find(values), tree.find(values))


def test_sumtree_validation() -> None:
    with pytest.raises(ConfigError, match="capacity must be a positive integer, got 0"):
        SumTree(0)
    with pytest.raises(ConfigError, match="capacity must be a positive integer, got 2.5"):
        SumTree(2.5)  # type: ignore[arg-type]
    tree = SumTree(4)
    with pytest.raises(
        ConfigError, match=r"finite and > 0, got 0.0 at position 1 \(leaf index 3\)"
    ):
        tree.update([2, 3, 1], [1.0, 0.0, np.nan])
    with pytest.raises(ConfigError, match=r"got nan at position 0"):
        tree.update([0], [np.nan])
    with pytest.raises(ConfigError, match=r"leaf index 4 at position 1 is outside \[0, 4\)"):
        tree.update([0, 4], [1.0, 1.0])
    with pytest.raises(ConfigError, match="empty sum tree"):
        tree.stratified_sample(2, np.random.default_rng(0))
    tree.update([0], [1.0])
    with pytest.raises(ConfigError, match=r"must lie in \[0, total=1.0\], got 1.5"):
        tree.find([0.5, 1.5])


# ---------------------------------------------------------------------- ring buffer
def _fill(buf: ReplayBuffer, start: int, count: int) -> None:
    """Add transitions numbered start..start+count-1 one vector step (n_envs rows) at a time."""
    n = buf.n_envs
    for t in range(start, start + count, n):
        ids = np.arange(t, t + n, dtype=np.float32)
        buf.add(
            np.stack([ids, -ids], axis=1),
            ids.astype(np.int64) % 3,
            ids,
            np.stack([ids + 1, -ids - 1], axis=1),
            ids % 5 == 0,
            ids % 7 == 0,
            0.99,
        )


def test_ring_buffer_wraparound_keeps_latest() -> None:
    buf = ReplayBuffer(5, (2,), np.float32)
    _fill(buf, 0, 12)
    assert len(buf) == 5 and buf.pos == 12 % 5
    kept = sorted(buf.state_dict()["obs"][:, 0].tolist())
    assert kept == [7.0, 8.0, 9.0, 10.0, 11.0]
    batch = buf.sample(1000, np.random.default_rng(0))
    assert set(batch["obs"][:, 0].tolist()) == {7.0, 8.0, 9.0, 10.0, 11.0}
    # Each sampled row is one consistent transition.
    np.testing.assert_array_equal(batch["next_obs"][:, 0], batch["obs"][:, 0] + 1)
    np.testing.assert_array_equal(batch["reward"], batch["obs"][:, 0])
    np.testing.assert_array_equal(batch["terminated"], batch["obs"][:, 0] % 5 == 0)
    assert batch["reward"].dtype == np.float32 and batch["discount"].dtype == np.float32
    assert set(batch) == {*FIELDS, "indices"}


def test_vectorized_add_with_several_envs() -> None:
    buf = ReplayBuffer(10, (2,), np.float32, n_envs=4)
    _fill(buf, 0, 8)
    np.testing.assert_array_equal(buf.state_dict()["obs"][:, 0], np.arange(8))
    _fill(buf, 8, 4)  # wraps: slots 8, 9, 0, 1
    obs = buf.state_dict()["obs"][:, 0]
    np.testing.assert_array_equal(obs, [10, 11, 2, 3, 4, 5, 6, 7, 8, 9])
    assert buf.pos == 2 and len(buf) == 10
    assert "capacity 10 (n_envs 4)" in buf.describe()
    assert buf.memory_bytes() == 10 * (2 * 2 * 4 + 8 + 4 + 1 + 1 + 4)


def test_replay_state_dict_round_trip_through_npz() -> None:
    buf = ReplayBuffer(7, (2,), np.float32, n_envs=2)
    _fill(buf, 0, 10)
    f = io.BytesIO()
    np.savez(f, **buf.state_dict())
    f.seek(0)
    loaded = ReplayBuffer(7, (2,), np.float32, n_envs=2)
    with np.load(f, allow_pickle=False) as data:
        loaded.load_state_dict(data)
    assert (loaded.pos, loaded.size) == (buf.pos, buf.size)
    a = buf.sample(50, np.random.default_rng(4))
    b = loaded.sample(50, np.random.default_rng(4))
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    _fill(buf, 10, 2)
    _fill(loaded, 10, 2)
    for key, value in buf.state_dict().items():
        np.testing.assert_array_equal(loaded.state_dict()[key], value)


def test_replay_validation() -> None:
    with pytest.raises(ConfigError, match="capacity must be a positive integer"):
        ReplayBuffer(0, (2,), np.float32)
    with pytest.raises(ConfigError, match="capacity = 2 must be at least n_envs = 4"):
        ReplayBuffer(2, (2,), np.float32, n_envs=4)
    buf = ReplayBuffer(4, (2,), np.float32)
    with pytest.raises(ConfigError, match="empty replay buffer"):
        buf.sample(2, np.random.default_rng(0))
    ok = dict(
        obs=np.zeros((1, 2)),
        action=[0],
        reward=[0.0],
        next_obs=np.zeros((1, 2)),
        terminated=[False],
        truncated=[False],
        discount=0.9,
    )
    with pytest.raises(
        ConfigError, match=r"obs must have shape \(B, \*obs_shape\) = \(B, 2\), got \(2,\)"
    ):
        buf.add(**{**ok, "obs": np.zeros(2)})
    with pytest.raises(ConfigError, match="reward must be finite, got nan at position 0"):
        buf.add(**{**ok, "reward": [np.nan]})
    with pytest.raises(ConfigError, match=r"discount must lie in \[0, 1\], got 1.5"):
        buf.add(**{**ok, "discount": 1.5})
    with pytest.raises(ConfigError, match="saved replay buffer has capacity 4, this one has 5"):
        ReplayBuffer(5, (2,), np.float32).load_state_dict(buf.state_dict())


# ---------------------------------------------------------------------- n-step returns
def _episode(acc: NStepAccumulator, rewards: list[float], end: str) -> list[dict]:
    """Run one single-env episode s0, s1, ... with the given rewards; collect all outputs."""
    outs = []
    for t, r in enumerate(rewards):
        last = t == len(rewards) - 1
        out = acc.push(
            [[t]],
            [t],
            [r],
            [[t + 1]],
            [last and end == "terminated"],
            [last and end == "truncated"],
        )
        outs += [{k: v[i] for k, v in out.items()} for i in range(len(out["reward"]))]
    return outs


def test_nstep_hand_worked_terminated() -> None:
    outs = _episode(NStepAccumulator(n=2, gamma=0.9), [1.0, 2.0, 3.0], "terminated")
    got = [
        (
            int(o["obs"][0]),
            float(o["reward"]),
            int(o["next_obs"][0]),
            float(o["discount"]),
            bool(o["terminated"]),
        )
        for o in outs
    ]
    assert got == [
        (0, pytest.approx(1 + 0.9 * 2), 2, pytest.approx(0.81), False),
        (1, pytest.approx(2 + 0.9 * 3), 3, pytest.approx(0.81), True),
        (2, pytest.approx(3.0), 3, pytest.approx(0.9), True),  # shorter m, no bootstrap
    ]


def test_nstep_hand_worked_truncated_bootstraps_from_final_obs() -> None:
    acc = NStepAccumulator(n=3, gamma=0.9)
    outs = _episode(acc, [1.0, 2.0], "truncated")  # ends before n steps
    got = [
        (
            int(o["obs"][0]),
            float(o["reward"]),
            int(o["next_obs"][0]),
            float(o["discount"]),
            bool(o["terminated"]),
            bool(o["truncated"]),
        )
        for o in outs
    ]
    assert got == [
        (0, pytest.approx(1 + 0.9 * 2), 2, pytest.approx(0.81), False, True),
        (1, pytest.approx(2.0), 2, pytest.approx(0.9), False, True),
    ]
    assert acc.pending.tolist() == [0]
    # The next episode starts clean: nothing from the old one leaks in.
    out = acc.push([[10]], [0], [5.0], [[11]], [True], [False])
    assert out["obs"].tolist() == [[10]] and out["reward"].tolist() == [5.0]


def _oracle(trajs: list[list[tuple]], n: int, gamma: float) -> list[tuple]:
    """Per-env brute force: every (obs, R, next_obs, discount, terminated) of finished episodes."""
    rows = []
    for traj in trajs:
        episode: list[tuple] = []
        for step in traj:
            episode.append(step)
            obs, r, nxt, term, trunc = step
            if term or trunc:
                T = len(episode)
                for t in range(T):
                    m = min(n, T - t)
                    R = sum(gamma**k * episode[t + k][1] for k in range(m))
                    ends = t + m == T
                    rows.append(
                        (
                            episode[t][0],
                            round(R, 9),
                            episode[t + m - 1][2],
                            round(gamma**m, 9),
                            ends and term,
                        )
                    )
                episode = []
        for t in range(len(episode) - n + 1):  # unfinished episode: only full windows
            R = sum(gamma**k * episode[t + k][1] for k in range(n))
            rows.append(
                (episode[t][0], round(R, 9), episode[t + n - 1][2], round(gamma**n, 9), False)
            )
    return sorted(rows)


def test_nstep_matches_per_env_oracle_on_random_stream() -> None:
    rng = np.random.default_rng(5)
    n_envs, n, gamma = 3, 3, 0.8
    acc = NStepAccumulator(n, gamma, n_envs)
    trajs: list[list[tuple]] = [[] for _ in range(n_envs)]
    got = []
    next_id = 0
    for _ in range(300):
        obs = np.arange(next_id, next_id + n_envs)
        next_id += n_envs
        nxt = obs + 100_000
        rew = rng.integers(-3, 4, n_envs).astype(float)
        term = rng.random(n_envs) < 0.1
        trunc = rng.random(n_envs) < 0.1
        out = acc.push(obs[:, None], obs, rew, nxt[:, None], term, trunc)
        for e in range(n_envs):
            trajs[e].append((int(obs[e]), rew[e], int(nxt[e]), bool(term[e]), bool(trunc[e])))
        np.testing.assert_array_equal(out["action"], out["obs"][:, 0])
        got += [
            (int(o), round(float(R), 9), int(x), round(float(d), 9), bool(t))
            for o, R, x, d, t in zip(
                out["obs"][:, 0],
                out["reward"],
                out["next_obs"][:, 0],
                out["discount"],
                out["terminated"],
                strict=True,
            )
        ]
    assert sorted(got) == _oracle(trajs, n, gamma)


def test_nstep_mask_skips_envs_and_feeds_buffer() -> None:
    acc = NStepAccumulator(n=1, gamma=0.5, n_envs=2)
    out = acc.push(
        [[0], [1]],
        [0, 0],
        [1.0, 2.0],
        [[2], [3]],
        [False, False],
        [False, False],
        mask=[True, False],
    )
    assert out["obs"].tolist() == [[0]] and out["discount"].tolist() == [0.5]
    buf = ReplayBuffer(4, (1,), np.int64, n_envs=2)
    buf.add(**out)
    assert len(buf) == 1 and buf.state_dict()["discount"].tolist() == [0.5]


def test_nstep_validation() -> None:
    with pytest.raises(ConfigError, match="n must be a positive integer, got 0"):
        NStepAccumulator(0, 0.9)
    with pytest.raises(ConfigError, match=r"gamma must lie in \[0, 1\], got 1.5"):
        NStepAccumulator(3, 1.5)
    acc = NStepAccumulator(2, 0.9, n_envs=2)
    with pytest.raises(ConfigError, match="reward must have a leading axis of n_envs = 2"):
        acc.push(np.zeros((2, 1)), [0, 0], [1.0], np.zeros((2, 1)), [False] * 2, [False] * 2)


# ---------------------------------------------------------------------- prioritized replay
def _per(capacity: int = 8, **kw) -> PrioritizedReplayBuffer:
    per = PrioritizedReplayBuffer(capacity, (2,), np.float32, **kw)
    return per


def _add(per: PrioritizedReplayBuffer, count: int) -> None:
    ids = np.arange(count, dtype=np.float32)
    per.add(
        np.stack([ids, ids], 1),
        np.zeros(count, np.int64),
        ids,
        np.stack([ids, ids], 1),
        ids < 0,
        ids < 0,
        0.9,
    )


def test_per_importance_weights_hand_example() -> None:
    per = _per(4, alpha=0.5, beta0=0.4, beta_steps=100, eps=1e-6)
    _add(per, 4)
    # |delta| + eps = 1, 4, 9, 16, so p = 1, 2, 3, 4, P = p / 10, N = 4.
    per.update_priorities(np.arange(4), np.array([1.0, 4.0, 9.0, 16.0]) - 1e-6)
    np.testing.assert_allclose(per.tree.get(np.arange(4)), [1, 2, 3, 4])
    batch = per.sample(1000, np.random.default_rng(6), step=50)  # beta = 0.7
    P = np.array([1, 2, 3, 4]) / 10
    w = (4 * P) ** -0.7
    expected = w / w.max()
    np.testing.assert_allclose(batch["weights"], expected[batch["indices"]], rtol=1e-6)
    assert batch["weights"].max() == pytest.approx(1.0)
    assert batch["weights"].dtype == np.float32
    assert set(batch) == {*FIELDS, "indices", "weights"}


def test_per_new_transitions_get_max_priority_and_beta_endpoints() -> None:
    per = _per(8, beta0=0.4, beta_steps=1000)
    _add(per, 2)
    np.testing.assert_array_equal(per.tree.get([0, 1]), [1.0, 1.0])
    per.update_priorities(np.array([0]), np.array([10.0]))
    p0 = (10.0 + 1e-6) ** 0.6
    _add(per, 1)
    assert per.tree.get([2])[0] == pytest.approx(p0) == per.max_priority
    assert per.beta(0) == 0.4 and per.beta(500) == pytest.approx(0.7)
    assert per.beta(1000) == 1.0 and per.beta(5000) == 1.0


def test_per_update_priorities_changes_sampling_frequencies() -> None:
    rng = np.random.default_rng(7)
    per = _per(8, alpha=1.0)
    _add(per, 4)
    before = np.bincount(per.sample(40_000, rng, 0)["indices"], minlength=4) / 40_000
    np.testing.assert_allclose(before, 0.25, atol=0.01)
    per.update_priorities(np.array([0, 1, 2, 3]), np.array([7.0, 1.0, 1.0, 1.0]))
    after = np.bincount(per.sample(40_000, rng, 0)["indices"], minlength=4) / 40_000
    np.testing.assert_allclose(after, [0.7, 0.1, 0.1, 0.1], atol=0.01)


def test_per_state_dict_round_trip() -> None:
    per = _per(6, alpha=0.7)
    _add(per, 4)
    _add(per, 4)  # wraps
    per.update_priorities(np.array([1, 5, 5]), np.array([3.0, 0.5, 2.0]))
    f = io.BytesIO()
    np.savez(f, **per.state_dict())
    f.seek(0)
    loaded = _per(6, alpha=0.7)
    with np.load(f, allow_pickle=False) as data:
        loaded.load_state_dict(data)
    assert loaded.max_priority == per.max_priority and loaded.tree.total() == per.tree.total()
    a = per.sample(64, np.random.default_rng(8), 10)
    b = loaded.sample(64, np.random.default_rng(8), 10)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def test_per_validation() -> None:
    with pytest.raises(ConfigError, match=r"alpha must lie in \[0, 1\], got 1.5"):
        PrioritizedReplayBuffer(8, (2,), np.float32, alpha=1.5)
    with pytest.raises(ConfigError, match=r"beta0 must lie in \[0, 1\], got -0.1"):
        PrioritizedReplayBuffer(8, (2,), np.float32, beta0=-0.1)
    with pytest.raises(ConfigError, match="capacity must be a positive integer, got -3"):
        PrioritizedReplayBuffer(-3, (2,), np.float32)
    with pytest.raises(ConfigError, match="eps must be a finite number > 0, got 0"):
        PrioritizedReplayBuffer(8, (2,), np.float32, eps=0)
    per = _per(8)
    with pytest.raises(ConfigError, match="empty replay buffer"):
        per.sample(4, np.random.default_rng(0), 0)
    _add(per, 3)
    with pytest.raises(
        ConfigError, match=r"td_errors must be finite, got inf at position 1 \(index 2\)"
    ):
        per.update_priorities(np.array([0, 2]), np.array([1.0, np.inf]))
    with pytest.raises(ConfigError, match=r"filled part \[0, 3\)"):
        per.update_priorities(np.array([5]), np.array([1.0]))
    with pytest.raises(ConfigError, match="step must be a non-negative integer, got -1"):
        per.sample(4, np.random.default_rng(0), -1)
