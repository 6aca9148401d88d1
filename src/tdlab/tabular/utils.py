"""Small pieces the tabular learners share, and tools to look at what they learned.

Inspection:

* :func:`greedy_policy_from_q`: the greedy policy of an action-value table
  (ties to the lowest action, so the answer is deterministic);
* :func:`format_q_table`: a Q table as text, drawn on the grid for grid worlds;
* :func:`rms_error`: root-mean-square error of value estimates, per run.

The learners' shared pieces (schedules, table set-up) are
:class:`tdlab.tabular.engine.KernelAlgorithm`'s; the hyperparameter checks are
:mod:`tdlab.validate`'s.

>>> Q = np.array([[0.0, 1.0], [2.0, 2.0]])
>>> greedy_policy_from_q(Q).tolist()
[1, 0]
>>> round(rms_error(np.array([0.0, 1.0]), np.array([0.0, 0.0])), 4)
0.7071
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tdlab.errors import ConfigError


# ---------------------------------------------------------------------- inspection
def greedy_policy_from_q(Q: np.ndarray) -> np.ndarray:
    """Greedy action of every state: ``argmax_a Q(s, a)``, ties to the lowest action.

    Args:
        Q: action values, shape ``(S, A)`` or ``(R, S, A)``.

    Returns:
        Action indices of shape ``(S,)`` or ``(R, S)``.
    """
    Q = np.asarray(Q, dtype=float)
    if Q.ndim < 2:
        raise ConfigError(f"Q must have shape (S, A) or (R, S, A), got {Q.shape}.")
    return np.argmax(Q, axis=-1)


def rms_error(
    V_est: np.ndarray, V_true: np.ndarray, states: np.ndarray | None = None
) -> np.ndarray | float:
    """Root-mean-square error over states of value estimates against true values.

    Args:
        V_est: estimates, shape ``(S,)`` or ``(R, S)`` (one row per run).
        V_true: true values, shape ``(S,)``.
        states: the states to average over (indices or a boolean mask of shape
            ``(S,)``); all states when omitted. The textbook's random-walk plots
            average over the non-terminal states only.

    Returns:
        A float for ``(S,)`` estimates, else the per-run errors, shape ``(R,)``.
    """
    est = np.asarray(V_est, dtype=float)
    true = np.asarray(V_true, dtype=float)
    if true.ndim != 1 or est.shape[-1] != true.shape[0]:
        raise ConfigError(
            f"V_est must have shape (S,) or (R, S) matching V_true's (S,) = {true.shape}; got {est.shape}."
        )
    if states is not None:
        sel = np.asarray(states)
        sel = np.flatnonzero(sel) if sel.dtype == bool else sel.astype(np.int64)
        est, true = est[..., sel], true[sel]
    err = np.sqrt(np.mean((est - true) ** 2, axis=-1))
    return float(err) if np.ndim(err) == 0 else err


def format_q_table(Q: np.ndarray, env: Any, run: int = 0, precision: int = 2) -> str:
    """An action-value table as text.

    For grid worlds (tdlab's ``GridWorldEnv``, Gymnasium's ``FrozenLake`` and
    ``CliffWalking``) the table is drawn on the grid: each cell shows the
    arrow of its greedy action and ``max_a Q``; walls are ``#``, goals and
    holes their map letter. Any other env gets one row per state with every
    action's value and the greedy action's name.

    Args:
        Q: action values, shape ``(S, A)`` or ``(R, S, A)`` (then run ``run`` is shown).
        env: the env the table belongs to (for the layout and the names).
        run: which run of an ``(R, S, A)`` table to show.
        precision: decimals of the values.

    Returns:
        The table, lines separated by ``\\n``.
    """
    from tdlab.gridinfo import action_names, arrow, grid_info

    Q = np.asarray(Q, dtype=float)
    if Q.ndim == 3:
        Q = Q[run]
    if Q.ndim != 2:
        raise ConfigError(f"Q must have shape (S, A) or (R, S, A), got {Q.shape}.")
    S, A = Q.shape
    mdp = _model_or_none(env)
    if mdp is not None and mdp.num_states != S:  # a table of observations, not of model states
        mdp = None
    terminal = mdp.terminal if mdp is not None else np.zeros(S, dtype=bool)
    if mdp is not None:
        names_a = action_names(env, mdp)
        names_s = list(mdp.state_names)
    else:
        names_a, names_s = [f"a{i}" for i in range(A)], _state_names(env, S)
    best = greedy_policy_from_q(Q)
    value = Q.max(axis=1)
    grid = grid_info(env, num_states=S)
    if grid is not None:
        texts = [
            f"[{grid.char(*grid.cells[s])}]"
            if terminal[s]
            else f"{arrow(names_a[best[s]])} {value[s]:.{precision}f}"
            for s in range(S)
        ]
        width = max(len(text) for text in texts)
        table = [["#" * width] * grid.n_cols for _ in range(grid.n_rows)]
        for s, text in enumerate(texts):
            r, c = (int(x) for x in grid.cells[s])
            table[r][c] = text.center(width) if terminal[s] else text.rjust(width)
        return "\n".join(" ".join(row) for row in table)
    head = ["state", *names_a, "best"]
    rows = []
    for s in range(S):
        vals = [f"{q:.{precision}f}" for q in Q[s]]
        rows.append([names_s[s], *vals, "(terminal)" if terminal[s] else names_a[best[s]]])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *rows, strict=True)]
    lines = [
        "  ".join(
            str(x).ljust(w) if i in (0, len(head) - 1) else str(x).rjust(w)
            for i, (x, w) in enumerate(zip(line, widths, strict=True))
        ).rstrip()
        for line in [head, *rows]
    ]
    return "\n".join(lines)


def _state_names(env: Any, S: int) -> list[str]:
    """Names of table rows without a model: observations of a flattened space, e.g. ``(13, 2, 1)``.

    A table of a flattened space has one extra row, the end of an episode
    (see :class:`~tdlab.tabular.core.GymBatch`).
    """
    from tdlab.envs.spaces import FiniteIndex

    try:
        index = FiniteIndex(env.observation_space)
    except (ConfigError, AttributeError):
        return [str(s) for s in range(S)]
    if index.discrete or S > 100_000:
        return [str(s) for s in range(S)]
    names = [index.name(s) for s in range(min(S, index.size))]
    return names + ["(episode over)"] * (S - len(names))


def _model_or_none(env: Any) -> Any:
    from tdlab.errors import MDPError
    from tdlab.mdp import from_env

    try:
        return from_env(env)
    except (MDPError, TypeError, AttributeError):
        return None
