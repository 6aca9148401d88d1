"""A batched binary sum tree (with a parallel min tree) for prioritized replay.

Layout: the tree lives in one preallocated float64 array of length ``2 * P``
where ``P`` is the smallest power of two ``>= capacity``. Node 1 is the root,
node ``i`` has children ``2i`` and ``2i + 1``, and leaf ``j`` (a transition's
priority) is node ``P + j``; node 0 and the padding leaves ``capacity..P-1``
stay unused at priority 0. Because every leaf sits at the same depth, a batch
of updates or look-ups walks the tree one level at a time with one numpy
operation per level: ``O(log P)`` numpy calls per batch, not per element.

Parents are always *recomputed* from their two children, never incremented, so
the tree is a pure function of its leaves: no floating-point drift accumulates
over millions of updates, duplicate indices in a batch are harmless, and
rebuilding from saved leaves gives bit-identical sums.

A second array of the same layout holds minima, with ``+inf`` at leaves never
written, so :meth:`SumTree.min` over the filled leaves is an ``O(1)`` read of
its root (prioritized replay needs it to normalize importance weights).

>>> tree = SumTree(4)
>>> tree.update([0, 1, 2, 3], [1.0, 2.0, 3.0, 4.0])
>>> tree.total(), tree.min()
(10.0, 1.0)
>>> tree.find([0.0, 0.99, 1.0, 2.5, 9.99]).tolist()  # prefix sums 1, 3, 6, 10
[0, 0, 1, 1, 3]
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tdlab.errors import ConfigError


def _check_capacity(capacity: Any, name: str = "capacity") -> int:
    if isinstance(capacity, bool) or not isinstance(capacity, (int, np.integer)) or capacity < 1:
        raise ConfigError(f"{name} must be a positive integer, got {capacity!r}.")
    return int(capacity)


class SumTree:
    """Leaf priorities with ``O(log n)`` batched update, prefix-sum search and minimum.

    Args:
        capacity: number of leaves (transitions); a positive integer.

    Attributes:
        capacity: the number of leaves.
    """

    def __init__(self, capacity: int) -> None:
        self.capacity = _check_capacity(capacity)
        self._leaf0 = 1 << (self.capacity - 1).bit_length()  # P, a power of two >= capacity
        self._depth = self._leaf0.bit_length() - 1  # levels between root and leaves
        self._sum = np.zeros(2 * self._leaf0, dtype=np.float64)
        self._min = np.full(2 * self._leaf0, np.inf, dtype=np.float64)

    # ------------------------------------------------------------------ queries
    def total(self) -> float:
        """The sum of all leaf priorities (0.0 for an empty tree)."""
        return float(self._sum[1])

    def min(self) -> float:
        """The smallest priority among the leaves written so far (``inf`` if none was).

        Leaves never written count as empty, not as priority 0, because a
        parallel min tree initialised to ``+inf`` is kept next to the sum tree.
        """
        return float(self._min[1])

    def get(self, indices: Any) -> np.ndarray:
        """The priorities of the given leaves, shape of ``indices`` (0.0 where never written)."""
        idx = self._check_indices(indices)
        return self._sum[idx + self._leaf0]

    def nbytes(self) -> int:
        """Bytes held by the two tree arrays."""
        return int(self._sum.nbytes + self._min.nbytes)

    # ------------------------------------------------------------------ updates
    def update(self, indices: Any, priorities: Any) -> None:
        """Set leaf priorities for a batch, then recompute their ancestors level by level.

        Args:
            indices: leaf indices, ints in ``[0, capacity)``, any shape; duplicates allowed,
                the last occurrence wins (as if the updates were applied in order).
            priorities: finite positive numbers, same shape as ``indices``.

        Raises:
            ConfigError: an index out of range, mismatched shapes, or a priority that is
                not finite and > 0 (naming the first bad one).
        """
        idx = self._check_indices(indices).ravel()
        pr = np.asarray(priorities, dtype=np.float64)
        if pr.shape != np.shape(indices):
            raise ConfigError(
                f"priorities must have the shape of indices {np.shape(indices)}, got {pr.shape}."
            )
        pr = pr.ravel()
        bad = ~(np.isfinite(pr) & (pr > 0))
        if bad.any():
            k = int(np.argmax(bad))
            raise ConfigError(
                f"priorities must be finite and > 0, got {float(pr[k])!r} at position {k} "
                f"(leaf index {int(idx[k])})."
            )
        if idx.size == 0:
            return
        # numpy leaves the winner of duplicate fancy-index writes unspecified, so keep
        # the last occurrence of each index explicitly.
        _, first_in_reversed = np.unique(idx[::-1], return_index=True)
        keep = idx.size - 1 - first_in_reversed
        nodes = idx[keep] + self._leaf0  # sorted, unique
        self._sum[nodes] = pr[keep]
        self._min[nodes] = pr[keep]
        while nodes[0] > 1:
            nodes = np.unique(nodes >> 1)
            left = nodes << 1
            self._sum[nodes] = self._sum[left] + self._sum[left + 1]
            self._min[nodes] = np.minimum(self._min[left], self._min[left + 1])

    def clear(self) -> None:
        """Forget every priority."""
        self._sum.fill(0.0)
        self._min.fill(np.inf)

    # ------------------------------------------------------------------ search / sampling
    def find(self, values: Any) -> np.ndarray:
        """Leaf index ``i`` with ``cumsum[i-1] <= v < cumsum[i]`` for each prefix-sum value ``v``.

        This is ``np.searchsorted(np.cumsum(leaves), v, side="right")`` in
        ``O(log n)`` per value, descending all values together level by level. A
        value equal to the total (or rounding past a boundary) still lands on a
        leaf with positive priority: the descent only enters non-empty subtrees.

        Args:
            values: floats in ``[0, total()]``, any shape.

        Returns:
            int64 leaf indices, shape of ``values``.

        Raises:
            ConfigError: the tree is empty, or a value is outside ``[0, total()]``.
        """
        v = np.array(values, dtype=np.float64)  # a copy: it is updated in place below
        total = self.total()
        if not total > 0:
            raise ConfigError("cannot search an empty sum tree; update some priorities first.")
        bad = ~((v >= 0) & (v <= total))
        if bad.any():
            k = int(np.argmax(bad.ravel()))
            raise ConfigError(
                f"find values must lie in [0, total={total!r}], got {float(v.ravel()[k])!r} at position {k}."
            )
        node = np.ones(v.shape, dtype=np.int64)
        for _ in range(self._depth):
            left = node << 1
            left_sum = self._sum[left]
            go_right = (v >= left_sum) & (self._sum[left + 1] > 0)
            v -= np.where(go_right, left_sum, 0.0)
            node = left + go_right
        return node - self._leaf0

    def stratified_sample(self, batch_size: int, rng: np.random.Generator) -> np.ndarray:
        """Sample ``batch_size`` leaves with probability proportional to priority, stratified.

        ``[0, total)`` is cut into ``batch_size`` equal segments and one value is drawn
        uniformly in each (Schaul et al. 2016, "Prioritized Experience Replay",
        appendix B.2.1), which lowers the variance of a batch against independent draws
        while keeping each draw's marginal proportional to priority.

        >>> tree = SumTree(3)
        >>> tree.update([0, 2], [1.0, 3.0])
        >>> sorted(set(tree.stratified_sample(64, np.random.default_rng(0)).tolist()))
        [0, 2]
        """
        batch_size = _check_capacity(batch_size, "batch_size")
        total = self.total()
        if not total > 0:
            raise ConfigError("cannot sample from an empty sum tree; update some priorities first.")
        segment = total / batch_size
        values = (np.arange(batch_size) + rng.random(batch_size)) * segment
        # (B - 1 + u) * (total / B) can round one ulp past total.
        return self.find(np.minimum(values, total))

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict[str, Any]:
        """The leaf priorities (a copy); the inner nodes are rebuilt from them on load."""
        return {"priorities": self._sum[self._leaf0 : self._leaf0 + self.capacity].copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore leaf priorities saved by :meth:`state_dict` and rebuild both trees.

        Raises:
            ConfigError: the saved priorities have the wrong shape or a negative or
                non-finite entry.
        """
        pr = np.asarray(state["priorities"], dtype=np.float64)
        if pr.shape != (self.capacity,):
            raise ConfigError(
                f"saved priorities have shape {pr.shape}, expected ({self.capacity},)."
            )
        if not (np.isfinite(pr).all() and (pr >= 0).all()):
            raise ConfigError("saved priorities must be finite and >= 0.")
        self.clear()
        written = pr > 0
        self._sum[self._leaf0 : self._leaf0 + self.capacity] = pr
        self._min[self._leaf0 : self._leaf0 + self.capacity] = np.where(written, pr, np.inf)
        lo = self._leaf0
        while lo > 1:  # rebuild every inner level from the one below, bottom up
            hi, lo = lo, lo >> 1
            self._sum[lo:hi] = self._sum[2 * lo : 2 * hi : 2] + self._sum[2 * lo + 1 : 2 * hi : 2]
            self._min[lo:hi] = np.minimum(
                self._min[2 * lo : 2 * hi : 2], self._min[2 * lo + 1 : 2 * hi : 2]
            )

    # ------------------------------------------------------------------ helpers
    def _check_indices(self, indices: Any) -> np.ndarray:
        idx = np.asarray(indices)
        if idx.size == 0:
            return idx.astype(np.int64)
        if not np.issubdtype(idx.dtype, np.integer):
            raise ConfigError(f"leaf indices must be integers, got dtype {idx.dtype}.")
        bad = (idx < 0) | (idx >= self.capacity)
        if bad.any():
            k = int(np.argmax(bad.ravel()))
            raise ConfigError(
                f"leaf index {int(idx.ravel()[k])} at position {k} is outside [0, {self.capacity})."
            )
        return idx.astype(np.int64, copy=False)
