"""The finite Markov decision process ``(S, A, P, R, gamma)``.

A :class:`FiniteMDP` is the exact model every tdlab finite environment samples
from and every dynamic-programming solver reads. It stores the transition
probabilities once, stacked as one ``(A*S, S)`` matrix (dense for small models,
``scipy.sparse.csr_matrix`` otherwise), so that one Bellman backup over all
states and actions is a single matrix-vector product.

Conventions
-----------
* ``P[a, s, s2]`` is the probability of moving from ``s`` to ``s2`` under ``a``.
* ``R`` is the expected reward: shape ``(A, S)`` (``r(s, a)``) or ``(A, S, S)``
  (``r(s, a, s2)``, the reward of the transition; the expectation over ``s2`` is
  taken at construction).
* Terminal states are absorbing with value 0: solvers never bootstrap from them,
  whatever their rows of ``P`` say. A terminal state's rows may be all zeros.
* ``gamma = 1`` is allowed only when some terminal state is reachable from every
  state (a stochastic shortest-path problem); otherwise values can diverge and
  construction says which state cannot reach a terminal state.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, cast

import numpy as np
import scipy.sparse as sp
from scipy.sparse import csgraph

from tdlab.errors import MDPError

#: Rows of P must sum to 1 within this tolerance.
ROW_SUM_ATOL = 1e-8

#: Models with more states than this, or given sparse, are stored sparse.
DENSE_MAX_STATES = 512

ArrayLike = Any


def _as_action_list(x: ArrayLike, what: str) -> list[Any]:
    """Split ``x`` of shape (A, S, S) (dense array or list of matrices) per action."""
    if sp.issparse(x):
        raise MDPError(
            f"{what} is a single sparse matrix; give one (S, S) sparse matrix per action "
            f"(a list of length A) or a dense array of shape (A, S, S)."
        )
    if isinstance(x, (list, tuple)):
        return list(x)
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 3:
        raise MDPError(f"{what} must have shape (A, S, S), got an array of shape {arr.shape}.")
    return [arr[a] for a in range(arr.shape[0])]


class FiniteMDP:
    """A finite MDP with validated transition and reward tables.

    Args:
        P: transition probabilities, a dense array of shape ``(A, S, S)`` or a
            sequence of ``A`` matrices of shape ``(S, S)``, dense or scipy.sparse.
        R: expected rewards, shape ``(A, S)`` or ``(A, S, S)``; for the latter a
            sequence of ``A`` sparse ``(S, S)`` matrices is accepted too.
        gamma: discount factor in ``[0, 1]``.
        terminal: optional boolean mask of shape ``(S,)`` (or a list of state
            indices) of absorbing, zero-value states.
        start: optional start-state distribution of shape ``(S,)``; uniform over
            the non-terminal states when omitted.
        state_names: optional names of the ``S`` states.
        action_names: optional names of the ``A`` actions.

    Raises:
        MDPError: naming the state and action of the first invalid row, the
            mismatching shape, or why ``gamma`` is invalid.

    Example (the chapter's three-state MDP: from S2, Left reaches S1 for +1,
    Right reaches S3 for +10):

    >>> import numpy as np
    >>> P = np.zeros((2, 3, 3)); P[:, 0, 0] = P[:, 2, 2] = 1
    >>> P[0, 1, 0] = 1; P[1, 1, 2] = 1
    >>> R = np.zeros((2, 3)); R[0, 1] = 1; R[1, 1] = 10
    >>> mdp = FiniteMDP(P, R, gamma=0.9, terminal=[0, 2])
    >>> mdp.num_states, mdp.num_actions
    (3, 2)
    """

    def __init__(
        self,
        P: ArrayLike,
        R: ArrayLike,
        gamma: float,
        terminal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        state_names: Sequence[str] | None = None,
        action_names: Sequence[str] | None = None,
        reward_std: ArrayLike | None = None,
    ) -> None:
        # reward_std: optional (A, S) standard deviation of Gaussian noise the
        # sampler adds to rewards (their expectation, all DP sees, is unchanged).
        blocks = _as_action_list(P, "P")
        A = len(blocks)
        if A == 0:
            raise MDPError("P has no actions; it must have shape (A, S, S) with A >= 1.")
        shapes = {tuple(b.shape) for b in blocks}
        if len(shapes) != 1:
            raise MDPError(f"the per-action matrices of P have different shapes: {sorted(shapes)}.")
        shape = shapes.pop()
        if len(shape) != 2 or shape[0] != shape[1] or shape[0] == 0:
            raise MDPError(
                f"each action's transition matrix must be square (S, S) with S >= 1, got {shape}."
            )
        S = int(shape[0])
        self.num_states = S
        self.num_actions = A

        want_sparse = any(sp.issparse(b) for b in blocks) or S > DENSE_MAX_STATES
        if want_sparse:
            csr = sp.vstack([sp.csr_matrix(b, dtype=float) for b in blocks], format="csr")
            csr.sum_duplicates()
            stacked: np.ndarray | sp.csr_matrix = csr
        else:
            stacked = np.vstack(
                [np.asarray(b.toarray() if sp.issparse(b) else b, float) for b in blocks]
            )
        self._P = stacked  # (A*S, S); row a*S + s is P(. | s, a)

        self.terminal = self._terminal_mask(terminal, S)
        self._check_probabilities()
        self.R_sa = self._expected_reward(R)  # (A, S)
        self.R_full = self._transition_reward(R)  # None, or list of A (S, S) sparse/dense

        self.gamma = float(gamma)
        if not np.isfinite(self.gamma) or not 0.0 <= self.gamma <= 1.0:
            raise MDPError(f"gamma must be a number in [0, 1], got {gamma!r}.")

        self.reward_std = self._reward_std(reward_std)
        self.start = self._start_distribution(start)
        self.state_names = self._names(state_names, S, "state_names", "s")
        self.action_names = self._names(action_names, A, "action_names", "a")
        self._cannot_terminate: np.ndarray | None = None
        if self.gamma == 1.0:
            self.check_terminates()

    # ------------------------------------------------------------------ validation
    @staticmethod
    def _terminal_mask(terminal: ArrayLike | None, S: int) -> np.ndarray:
        if terminal is None:
            return np.zeros(S, dtype=bool)
        t = np.asarray(terminal)
        if t.dtype == bool:
            if t.shape != (S,):
                raise MDPError(f"terminal mask must have shape ({S},), got {t.shape}.")
            return t.copy()
        idx = t.astype(int).ravel()
        if idx.size and (idx.min() < 0 or idx.max() >= S):
            raise MDPError(f"terminal state indices must lie in [0, {S - 1}], got {idx.tolist()}.")
        mask = np.zeros(S, dtype=bool)
        mask[idx] = True
        return mask

    def _check_probabilities(self) -> None:
        A = self.num_actions
        P = self._P
        data = cast(sp.csr_matrix, P).data if sp.issparse(P) else P
        if not np.all(np.isfinite(data)):
            row = self._first_bad_row(lambda m: ~np.isfinite(m))
            raise MDPError(f"P holds a non-finite number in the row of {self._where(row)}.")
        if np.any(data < 0):
            row = self._first_bad_row(lambda m: m < 0)
            raise MDPError(f"P holds a negative probability in the row of {self._where(row)}.")
        sums = np.asarray(P.sum(axis=1)).ravel()
        ok = np.abs(sums - 1.0) <= ROW_SUM_ATOL
        # A terminal state's rows are never used; all-zero rows are fine there.
        ok |= np.tile(self.terminal, A) & (sums == 0.0)
        if not ok.all():
            row = int(np.flatnonzero(~ok)[0])
            raise MDPError(
                f"the row of P for {self._where(row)} sums to {sums[row]:.10g}; "
                f"every row P[a, s, :] must sum to 1."
            )

    def _first_bad_row(self, pred: Any) -> int:
        P = self._P
        if sp.issparse(P):
            bad = pred(P.data)
            rows = np.repeat(np.arange(P.shape[0]), np.diff(cast(sp.csr_matrix, P).indptr))
            return int(rows[np.flatnonzero(bad)[0]])
        return int(np.flatnonzero(pred(P).any(axis=1))[0])

    def _where(self, row: int) -> str:
        a, s = divmod(int(row), self.num_states)
        return f"state {s}, action {a}"

    def _expected_reward(self, R: ArrayLike) -> np.ndarray:
        S, A = self.num_states, self.num_actions
        if isinstance(R, (list, tuple)) or (not sp.issparse(R) and np.ndim(R) == 3):
            blocks = _as_action_list(R, "R")
            if len(blocks) != A or any(tuple(b.shape) != (S, S) for b in blocks):
                raise MDPError(
                    f"R of a transition must have shape (A, S, S) = ({A}, {S}, {S}); "
                    f"got {len(blocks)} matrices of shapes {sorted({tuple(b.shape) for b in blocks})}."
                )
            out = np.empty((A, S))
            P = self._P
            for a, b in enumerate(blocks):  # loop over actions only
                Pa = P[a * S : (a + 1) * S]
                if sp.issparse(Pa) or sp.issparse(b):
                    prod = sp.csr_matrix(Pa).multiply(sp.csr_matrix(b, dtype=float))
                    out[a] = np.asarray(prod.sum(axis=1)).ravel()
                else:
                    out[a] = (np.asarray(Pa) * np.asarray(b, float)).sum(axis=1)
        else:
            arr = np.asarray(R.toarray() if sp.issparse(R) else R, dtype=float)
            if arr.shape != (A, S):
                raise MDPError(
                    f"R must have shape (A, S) = ({A}, {S}) or (A, S, S) = ({A}, {S}, {S}), got {arr.shape}."
                )
            out = arr.copy()
        if not np.all(np.isfinite(out)):
            a, s = np.argwhere(~np.isfinite(out))[0]
            raise MDPError(f"R holds a non-finite reward for state {s}, action {a}.")
        return out

    def _transition_reward(self, R: ArrayLike) -> list[Any] | None:
        if isinstance(R, (list, tuple)) or (not sp.issparse(R) and np.ndim(R) == 3):
            blocks = _as_action_list(R, "R")
            return [
                sp.csr_matrix(b, dtype=float)
                if sp.issparse(b) or self.sparse
                else np.asarray(b, float)
                for b in blocks
            ]
        return None

    def _reward_std(self, std: ArrayLike | None) -> np.ndarray | None:
        if std is None:
            return None
        arr = np.broadcast_to(
            np.asarray(std, dtype=float), (self.num_actions, self.num_states)
        ).copy()
        if not np.all(np.isfinite(arr)) or np.any(arr < 0):
            raise MDPError(
                "reward_std must hold finite, non-negative standard deviations of shape (A, S)."
            )
        return arr

    def _start_distribution(self, start: ArrayLike | None) -> np.ndarray:
        S = self.num_states
        if start is None:
            if self.terminal.all():
                return np.full(S, 1.0 / S)
            d = (~self.terminal).astype(float)
            return d / d.sum()
        d = np.asarray(start, dtype=float)
        if d.shape == () and float(d).is_integer() and 0 <= int(d) < S:
            out = np.zeros(S)
            out[int(d)] = 1.0
            return out
        if d.shape != (S,):
            raise MDPError(
                f"start must be a state index or a distribution of shape ({S},), got shape {d.shape}."
            )
        if not np.all(np.isfinite(d)) or np.any(d < 0) or abs(d.sum() - 1.0) > ROW_SUM_ATOL:
            raise MDPError(
                "start must be a probability distribution over states (non-negative, summing to 1)."
            )
        return d.copy()

    @staticmethod
    def _names(names: Sequence[str] | None, n: int, what: str, prefix: str) -> list[str]:
        if names is None:
            return [f"{prefix}{i}" for i in range(n)]
        names = [str(x) for x in names]
        if len(names) != n:
            raise MDPError(f"{what} must hold {n} names, got {len(names)}.")
        return names

    def check_terminates(self, policy: np.ndarray | None = None) -> None:
        """Raise if some state cannot reach a terminal state (so values may diverge at gamma 1).

        Args:
            policy: optional ``(S,)`` deterministic or ``(S, A)`` stochastic policy;
                without it, any action may be taken (the model-level check).

        Raises:
            MDPError: naming the first state from which no terminal state is reachable.
        """
        bad = self.unable_to_terminate(policy)
        if bad.any():
            s = int(np.flatnonzero(bad)[0])
            who = "under this policy" if policy is not None else "under any policy"
            raise MDPError(
                f"gamma = 1 but no terminal state is reachable from state {s} "
                f"({self.state_names[s]}) {who}, so its value would diverge; "
                f"use gamma < 1 or make a terminal state reachable."
            )

    def unable_to_terminate(self, policy: np.ndarray | None = None) -> np.ndarray:
        """Boolean mask of the states from which no terminal state is reachable."""
        if policy is None:
            G = self.transition_graph()
        else:
            G = sp.csr_matrix(self.policy_matrix(policy) != 0, dtype=float)
        return ~np.isfinite(hops_to(G, self.terminal))

    # ------------------------------------------------------------------ access
    @property
    def sparse(self) -> bool:
        """Whether P is stored as a scipy.sparse matrix."""
        return sp.issparse(self._P)

    @property
    def P_stacked(self) -> np.ndarray | sp.csr_matrix:
        """P as one ``(A*S, S)`` matrix; row ``a*S + s`` is ``P(. | s, a)``."""
        return self._P

    def P(self, a: int) -> np.ndarray | sp.csr_matrix:
        """The ``(S, S)`` transition matrix of action ``a``."""
        S = self.num_states
        return self._P[a * S : (a + 1) * S]

    def dense_P(self) -> np.ndarray:
        """P as a dense ``(A, S, S)`` array (small models only)."""
        P = cast(sp.csr_matrix, self._P).toarray() if sp.issparse(self._P) else self._P
        return np.asarray(P).reshape(self.num_actions, self.num_states, self.num_states)

    @property
    def nnz(self) -> int:
        """Number of stored transition probabilities."""
        return (
            int(cast(sp.csr_matrix, self._P).nnz)
            if sp.issparse(self._P)
            else int(np.count_nonzero(self._P))
        )

    def transition_graph(self) -> sp.csr_matrix:
        """``(S, S)`` 0/1 matrix: ``s -> s2`` is possible under some action (terminal rows empty)."""
        S = self.num_states
        G = sp.csr_matrix(self._P, dtype=float)
        G = sp.csr_matrix(((G.data != 0).astype(float), G.indices, G.indptr), shape=G.shape)
        out = G[0:S]
        for a in range(1, self.num_actions):
            out = out + G[a * S : (a + 1) * S]
        out = sp.csr_matrix(out)
        out = sp.diags((~self.terminal).astype(float)) @ out
        return sp.csr_matrix(out)

    def policy_matrix(self, policy: np.ndarray) -> np.ndarray | sp.csr_matrix:
        """``P_pi`` of shape ``(S, S)`` for a deterministic ``(S,)`` or stochastic ``(S, A)`` policy."""
        pi = self.as_stochastic(policy)
        S, A = self.num_states, self.num_actions
        if self.sparse:
            out = sp.diags(pi[:, 0]) @ self._P[0:S]
            for a in range(1, A):
                out = out + sp.diags(pi[:, a]) @ self._P[a * S : (a + 1) * S]
            return sp.csr_matrix(out)
        P3 = self._P.reshape(A, S, S)
        return np.einsum("sa,ast->st", pi, P3)

    def as_stochastic(self, policy: ArrayLike) -> np.ndarray:
        """Validate a policy and return it as an ``(S, A)`` probability matrix."""
        S, A = self.num_states, self.num_actions
        pol = np.asarray(policy)
        if pol.ndim == 1:
            if pol.shape != (S,):
                raise MDPError(f"a deterministic policy must have shape ({S},), got {pol.shape}.")
            if not np.issubdtype(pol.dtype, np.integer):
                if not np.all(np.isfinite(pol)) or not np.all(pol == np.round(pol)):
                    raise MDPError("a deterministic policy must hold integer action indices.")
                pol = pol.astype(int)
            if pol.min() < 0 or pol.max() >= A:
                s = int(np.flatnonzero((pol < 0) | (pol >= A))[0])
                raise MDPError(
                    f"the policy picks action {pol[s]} in state {s}; actions are 0..{A - 1}."
                )
            out = np.zeros((S, A))
            out[np.arange(S), pol] = 1.0
            return out
        if pol.shape != (S, A):
            raise MDPError(
                f"a stochastic policy must have shape (S, A) = ({S}, {A}), got {pol.shape}."
            )
        pol = pol.astype(float)
        bad = (
            ~np.isfinite(pol).all(axis=1)
            | (pol < 0).any(axis=1)
            | (np.abs(pol.sum(axis=1) - 1) > 1e-8)
        )
        if bad.any():
            s = int(np.flatnonzero(bad)[0])
            raise MDPError(
                f"the policy's row for state {s} is not a probability distribution over the {A} actions."
            )
        return pol

    def reward_of(self, a: int, s: int, s_next: int) -> float:
        """Reward of the transition ``s --a--> s_next`` (what a sampler hands out)."""
        if self.R_full is None:
            return float(self.R_sa[a, s])
        block = self.R_full[a]
        return float(block[s, s_next])

    def with_gamma(self, gamma: float) -> FiniteMDP:
        """A copy of this MDP with another discount factor (P and R are shared)."""
        new = object.__new__(FiniteMDP)
        new.__dict__.update(self.__dict__)
        g = float(gamma)
        if not np.isfinite(g) or not 0.0 <= g <= 1.0:
            raise MDPError(f"gamma must be a number in [0, 1], got {gamma!r}.")
        new.gamma = g
        if g == 1.0:
            new.check_terminates()
        return new

    def __repr__(self) -> str:
        kind = "sparse" if self.sparse else "dense"
        return (
            f"FiniteMDP(states={self.num_states}, actions={self.num_actions}, gamma={self.gamma}, "
            f"terminal={int(self.terminal.sum())}, {kind}, nnz={self.nnz})"
        )


def hops_to(G: Any, targets: np.ndarray) -> np.ndarray:
    """Fewest edges of the graph ``G`` from each node to a node of ``targets``.

    Args:
        G: ``(n, n)`` adjacency matrix (nonzero = edge), dense or sparse.
        targets: boolean mask of shape ``(n,)``.

    Returns:
        Distances of shape ``(n,)``, ``inf`` where no target is reachable. One
        breadth-first search on the reversed graph from a virtual node joined
        to every target, so it costs O(edges).
    """
    n = G.shape[0]
    t = np.flatnonzero(targets)
    if t.size == 0:
        return np.full(n, np.inf)
    sink = sp.csr_matrix((np.ones(t.size), (t, np.zeros(t.size, int))), shape=(n, 1))
    full = sp.bmat(
        [[sp.csr_matrix(G, dtype=float), sink], [None, sp.csr_matrix((1, 1))]], format="csr"
    )
    return csgraph.shortest_path(full.T.tocsr(), unweighted=True, indices=n, directed=True)[:n]


class _Sampler:
    """Vectorized sampling of ``(next_state, reward)`` from a FiniteMDP's rows.

    The stacked P is kept as CSR with a global running sum of its data, so a batch
    of (state, action) pairs is sampled with one ``searchsorted`` and no Python loop.
    """

    #: Use the padded per-row table when no row has more successors than this.
    PADDED_MAX_SUCCESSORS = 16

    def __init__(self, mdp: FiniteMDP) -> None:
        csr = sp.csr_matrix(mdp.P_stacked, dtype=float, copy=True)  # never touch the model
        csr.sort_indices()
        csr.eliminate_zeros()
        self.indptr = csr.indptr
        self.indices = csr.indices
        self.data = csr.data
        self.cum = np.cumsum(csr.data)
        S = mdp.num_states
        if mdp.R_full is None:
            self.reward = None
        else:
            # Reward of every stored transition, aligned with csr.data.
            rows = np.repeat(np.arange(csr.shape[0]), np.diff(csr.indptr))
            a, s = np.divmod(rows, S)
            rew = np.empty(csr.nnz)
            for act in range(mdp.num_actions):  # loop over actions only
                m = a == act
                block = mdp.R_full[act]
                vals = block[s[m], csr.indices[m]]
                rew[m] = np.asarray(vals).ravel()
            self.reward = rew
        self.R_sa = mdp.R_sa
        self.S = S
        # Per row of the stacked P: running sum before it, its total, its last entry.
        lo, hi = self.indptr[:-1], self.indptr[1:]
        self.empty = hi == lo
        self.any_empty = bool(self.empty.any())
        self.row_base = np.where(lo > 0, self.cum[np.maximum(lo - 1, 0)], 0.0)
        self.row_total = np.where(self.empty, 0.0, self.cum[np.maximum(hi - 1, 0)] - self.row_base)
        self.row_last = np.maximum(hi - 1, 0).astype(np.int64)
        self.indices64 = self.indices.astype(np.int64)
        # Rows with few successors (grids, toy text) sample faster from a padded
        # (rows, k) table of within-row cumulative probabilities than by a binary
        # search over all of P: one gather and one comparison per draw.
        deg = hi - lo
        k = int(deg.max()) if deg.size else 0
        self.padded: np.ndarray | None = None
        if 0 < k <= self.PADDED_MAX_SUCCESSORS:
            rows = np.repeat(np.arange(deg.size), deg)
            within = np.arange(csr.nnz) - np.repeat(lo, deg)
            C = np.full((deg.size, k), 2.0)  # 2 > any u: never counted
            tot = np.where(self.row_total > 0, self.row_total, 1.0)
            C[rows, within] = (self.cum - np.repeat(self.row_base, deg)) / np.repeat(tot, deg)
            C[np.flatnonzero(deg > 0), deg[deg > 0] - 1] = 1.0  # exactly 1: u < 1 never passes it
            self.padded = C
            self.row_lo = lo.astype(np.int64)

    def sample(self, s: np.ndarray, a: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        row = a * self.S + s
        if self.any_empty and self.empty[row].any():
            bad = int(np.flatnonzero(self.empty[row])[0])
            raise MDPError(
                f"cannot sample a transition from state {int(s[bad])} under action {int(a[bad])}: "
                f"its row of P is empty (a terminal state)."
            )
        if self.padded is not None:
            pos = self.row_lo[row] + (self.padded[row] <= u[:, None]).sum(axis=1)
        else:
            target = u * self.row_total[row]
            target += self.row_base[row]
            pos = np.searchsorted(self.cum, target, side="right")
            # Rounding can land one past the row's last entry; never below its first.
            np.minimum(pos, self.row_last[row], out=pos)
        nxt = self.indices64[pos]
        rew = self.R_sa[a, s] if self.reward is None else self.reward[pos]
        self.last_prob = self.data[pos]
        return nxt, np.asarray(rew, dtype=float)


def sample_transitions(
    mdp: FiniteMDP, s: ArrayLike, a: ArrayLike, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Sample next states and rewards for a batch of ``(s, a)`` pairs.

    Args:
        mdp: the model.
        s: states, shape ``(N,)``.
        a: actions, shape ``(N,)``.
        rng: the source of randomness.

    Returns:
        ``(next_states, rewards)``, each of shape ``(N,)``.
    """
    sampler = mdp.__dict__.get("_sampler_cache")
    if sampler is None:
        sampler = _Sampler(mdp)
        mdp.__dict__["_sampler_cache"] = sampler
    s = np.asarray(s, dtype=np.int64)
    a = np.asarray(a, dtype=np.int64)
    nxt, rew = sampler.sample(s, a, rng.random(s.shape))
    if mdp.reward_std is not None:
        rew = rew + mdp.reward_std[a, s] * rng.standard_normal(s.shape)
    return nxt, rew


def sample_start(mdp: FiniteMDP, rng: np.random.Generator, size: int | None = None) -> np.ndarray:
    """Sample start states from ``mdp.start`` (one ``searchsorted``, cached cumulative sum)."""
    cum = mdp.__dict__.get("_start_cum")
    if cum is None:
        cum = np.cumsum(mdp.start)
        mdp.__dict__["_start_cum"] = cum
        support = np.flatnonzero(mdp.start > 0)
        mdp.__dict__["_start_only"] = int(support[0]) if support.size == 1 else None
    only = mdp.__dict__["_start_only"]
    if only is not None:  # a single start state needs no draw
        return np.full(1 if size is None else size, only, dtype=np.int64)
    u = rng.random(1 if size is None else size) * cum[-1]
    out = np.minimum(np.searchsorted(cum, u, side="right"), mdp.num_states - 1)
    return out.astype(np.int64)
