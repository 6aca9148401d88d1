"""Multi-agent runs in the harness: PettingZoo envs by id, the marl learners and the controllers.

``tdlab train ippo tdlab/TrafficSignals-v0 --steps N`` (and ``mappo``,
``idqn``, ``iql``), and ``tdlab train max-pressure tdlab/TrafficSignals-v0
--episodes 2`` (the non-learning controllers ``fixed-time``,
``max-pressure``, ``longest-queue-first``, ``random``), go through the same
:class:`~tdlab.run.harness.Experiment` loop as every other run:
:class:`MarlExperiment` only replaces how the env and agent are built, what
the files hold, and how an evaluation is played. A run directory holds::

    config.toml   as for every run (env kwargs such as env.num_seconds under [env_kwargs])
    metrics.csv   the learner's own episode rows (run, episode, step, return,
                  length, wall_s) and ``agent``: the index of the row's agent in
                  the env's possible_agents (summary.json's ``agents`` names them;
                  -1 where the learner's log could not tell)
    team.csv      one row per finished env episode: run (0), episode (env episodes
                  in the order they finished), step (the learner's step count then),
                  return (the team's: the sum of its agents' returns), length (env
                  steps), wall_s, copy (which env copy), then the env's own team
                  metrics of that episode (TrafficSignals: mean_delay,
                  mean_waiting_time, mean_trip_time, throughput, vehicles_in_net,
                  vehicles_waiting_to_enter; Warehouse: deliveries)
    eval.csv      step, mean, std, episodes (team returns of deterministic episodes
                  played through ``agent.act_all`` on a fresh parallel env), then
                  the means of the env's team metrics over those episodes
    checkpoints/  the agent's state_dict and the team books (not for iql)
    plots/        learning_curve.png: the team return per env episode
    summary.json  the run's numbers, with ``agents``, ``env_steps``, ``team`` and
                  ``final_eval.metrics``

Team metrics are the numbers an env reports at an episode's end: the
``"metrics"`` dict of an agent's last ``info`` (TrafficSignals) and that info's
other numeric scalars (Warehouse's ``deliveries``). Each env is wrapped in a
:class:`TeamRecorder` that keeps them as episodes end, so they survive the
autoreset that follows; with ``vectorization = "async"`` the env copies live in
other processes, out of reach, and team.csv then has the team returns without
the env's metrics (eval.csv has them either way).

Per-agent identity comes from the learner's runner: right after a vector step
that finished episodes, the finished rows are those the runner marked (a
next-step runner's ``valid`` is ``~done``; a same-step runner zeroes their
``ep_length``), in row order, as the log's rows are; row ``r`` is agent
``r % n_agents`` of copy ``r // n_agents``. iql's log rows carry the agent as
their run already.

Steps: ``ippo``, ``mappo`` and ``idqn`` count agent transitions (agents x env
steps; summary.json's ``env_steps`` is the env's); ``iql`` and the controllers
count env steps. ``--episodes N`` counts the learner's episodes, which for the
deep learners are per agent (``N / agents`` env episodes); controllers and iql
count env episodes.

The controllers do not learn: each "training" episode of a controller is one
episode on demand seed ``seed + k`` and its evaluation is those episodes (one
eval.csv row at the end). iql cannot be checkpointed mid-episode (its
PettingZoo env's state cannot be saved), so an iql run writes no checkpoints and
refuses ``--resume`` and ``--checkpoint-every``.
"""

from __future__ import annotations

import dataclasses
import functools
import logging
import math
import time
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np

from tdlab.envs.multiagent import play_episodes, team_metrics
from tdlab.errors import ConfigError
from tdlab.run.config import RunConfig
from tdlab.run.evaluate import EvalResult, eval_rng
from tdlab.run.files import EPISODE_FIELDS, EVAL_FIELDS, atomic_write_text, header

log = logging.getLogger("tdlab.run")

#: The non-learning traffic-signal controllers (tdlab.envs.traffic.controllers.CONTROLLERS).
CONTROLLER_NAMES = ("fixed-time", "max-pressure", "longest-queue-first", "random")
#: Controllers that read SUMO's state, so they run on the traffic env only.
TRAFFIC_ONLY = ("fixed-time", "max-pressure", "longest-queue-first")
TRAFFIC_ID = "tdlab/TrafficSignals-v0"
#: metrics.csv columns of a multi-agent run: the learner's episode rows and the agent index.
MARL_EPISODE_FIELDS = (*EPISODE_FIELDS, "agent")
#: The first columns of team.csv (the env's metrics follow).
TEAM_FIELDS = (*EPISODE_FIELDS, "copy")


def _multiagent_ids() -> tuple[str, ...]:
    from tdlab.envs.multiagent import MULTIAGENT_ENV_IDS

    return MULTIAGENT_ENV_IDS


def _family(algo: str) -> str | None:
    from tdlab.agents import ALGORITHMS

    info = ALGORITHMS.get(algo)
    if info is not None:
        return info.family
    return "controller" if algo in CONTROLLER_NAMES else None


def is_marl_config(cfg: RunConfig) -> bool:
    """Whether the run is multi-agent: a multi-agent env id, a marl learner or a controller."""
    from tdlab.envs.multiagent import is_multiagent_id

    return is_multiagent_id(cfg.env) or _family(cfg.algo) in ("marl", "controller")


def _marl_names() -> str:
    from tdlab.agents import ALGORITHMS

    return ", ".join(n for n, i in ALGORITHMS.items() if i.family == "marl")


def check_pairing(algo: str, env_id: str) -> str:
    """The family of ``algo`` ("marl" or "controller"), or one sentence on why it cannot train on ``env_id``."""
    from tdlab.agents import algorithm_info
    from tdlab.envs.multiagent import is_multiagent_id

    family = _family(algo)
    ids = ", ".join(_multiagent_ids())
    if family is None:
        algorithm_info(algo)  # the unknown-algorithm sentence, with the known names
    if not is_multiagent_id(env_id):
        what = "a controller" if family == "controller" else "a multi-agent algorithm"
        raise ConfigError(
            f"{algo} is {what} and trains on tdlab's multi-agent envs ({ids}); {env_id} is not "
            f"one of them (single-agent Gymnasium envs take the other algorithms, e.g. ppo or dqn)."
        )
    if family not in ("marl", "controller"):
        raise ConfigError(
            f"{algo} is a single-agent algorithm, but {env_id} is a multi-agent env; train "
            f"{_marl_names()} or a controller ({', '.join(CONTROLLER_NAMES)}) on it."
        )
    if algo in TRAFFIC_ONLY and env_id != TRAFFIC_ID:
        raise ConfigError(
            f"{algo} reads SUMO's queues and signal programs, so it runs on {TRAFFIC_ID} only; "
            f"on {env_id} compare with the random controller."
        )
    assert family is not None
    return family


# ---------------------------------------------------------------------- team metrics
def _team_recorder_class() -> type:
    from pettingzoo.utils.wrappers import BaseParallelWrapper

    class TeamRecorder(BaseParallelWrapper):  # type: ignore[misc]
        """A ParallelEnv unchanged, keeping each finished episode's team metrics in ``finished``."""

        def __init__(self, env: Any) -> None:
            super().__init__(env)
            self.finished: deque[dict[str, float]] = deque()

        def step(self, actions: Any) -> Any:
            out = self.env.step(actions)
            if not self.env.agents:
                self.finished.append(team_metrics(out[4]))
            return out

    return TeamRecorder


def TeamRecorder(env: Any) -> Any:  # noqa: N802 (a class made on first use: pettingzoo is an extra)
    """Wrap a ParallelEnv in the recorder of its episodes' team metrics."""
    return _team_recorder_class()(env)


def env_factory(env_id: str, env_kwargs: dict[str, Any]) -> Any:
    """A function making the run's parallel env (recorded), with one sentence for bad kwargs."""
    from tdlab.envs.multiagent import make_parallel

    def make() -> Any:
        try:
            env = make_parallel(env_id, **env_kwargs)
        except TypeError as e:
            given = ", ".join(sorted(env_kwargs)) or "none"
            raise ConfigError(
                f"{env_id} does not take the env kwargs given (--set env.KEY=VALUE: {given}): {e}."
            ) from e
        return TeamRecorder(env)

    return make


# ---------------------------------------------------------------------- the controllers
@dataclasses.dataclass
class ControllerConfig:
    """A controller has no hyperparameters; the random one draws from its run's seed."""


class ControllerRunner:
    """A non-learning controller with the harness's agent interface (``learn``, logs, state).

    Every episode ``k`` runs on demand seed ``seed + k`` (the random controller
    draws from ``numpy.random.default_rng([seed, k])``), so a resumed run plays
    the same episodes. One row per agent per episode goes to :attr:`log`.
    """

    kind = "episodic"

    def __init__(self, name: str, make_env: Any, seed: int = 0) -> None:
        from tdlab.envs.traffic.controllers import CONTROLLERS
        from tdlab.episodes import EpisodeLog

        self.name = name
        self.config = ControllerConfig()
        self.seed = int(seed)
        self.recorder = make_env()
        self.env = self.recorder.env
        self.agent_names = list(self.env.possible_agents)
        self.n_agents = len(self.agent_names)
        self.controller = CONTROLLERS[name](self.env)
        self.steps = 0
        self.episodes = np.zeros(1, dtype=np.int64)
        self.log = EpisodeLog()
        self.train_seconds = 0.0

    @property
    def env_steps(self) -> int:
        return self.steps

    def _episode(self, wall0: float) -> np.ndarray:
        k = int(self.episodes[0])
        if self.name == "random":
            self.controller._rng = np.random.default_rng([self.seed, k])
        env, names = self.recorder, self.agent_names
        env.reset(seed=self.seed + k)
        self.controller.reset()
        ret = np.zeros(self.n_agents)
        length = np.zeros(self.n_agents, dtype=np.int64)
        while env.agents:
            live = [names.index(a) for a in env.agents]
            _, rewards, _, _, _ = env.step(self.controller.act(self.env))
            for i in live:
                ret[i] += float(rewards.get(names[i], 0.0))
                length[i] += 1
            self.steps += 1
        n = self.n_agents
        start = int(self.log.count)
        rows = np.column_stack(
            [
                np.zeros(n),
                start + np.arange(n),
                np.full(n, self.steps),
                ret,
                length,
                np.full(n, time.perf_counter() - wall0),
            ]
        )
        self.log.append(rows)
        self.episodes[0] += 1
        return rows

    def learn(
        self, total_steps: int | None = None, episodes: int | None = None, callback: Any = None
    ) -> ControllerRunner:
        """Play whole episodes until ``total_steps`` env steps or ``episodes`` episodes."""
        t0 = time.perf_counter()
        wall0 = t0 - self.train_seconds
        try:
            while True:
                if total_steps is not None and self.steps >= total_steps:
                    break
                if episodes is not None and int(self.episodes[0]) >= episodes:
                    break
                rows = self._episode(wall0)
                if callback is not None and callback(self, rows) is False:
                    break
        finally:
            self.train_seconds += time.perf_counter() - t0
        if callback is not None:
            callback(self, np.zeros((0, 6)))
        return self

    def act_env(self, env: Any) -> dict[str, int]:
        return {k: int(v) for k, v in self.controller.act(env).items()}

    def state_dict(self) -> dict[str, Any]:
        return {
            "steps": self.steps,
            "episodes": self.episodes.copy(),
            "log": self.log.array().copy(),
            "train_seconds": self.train_seconds,
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        from tdlab.episodes import EpisodeLog

        self.steps = int(d["steps"])
        self.episodes = np.asarray(d["episodes"], dtype=np.int64).reshape(1).copy()
        self.log = EpisodeLog()
        self.log.append(np.asarray(d["log"], dtype=float).reshape(-1, 6))
        self.train_seconds = float(d["train_seconds"])

    def close(self) -> None:
        self.recorder.close()


def config_class(name: str) -> type:
    """Registry hook: a controller's (empty) config."""
    return ControllerConfig


def build(
    name: str,
    env: Any,
    config: Any = None,
    runs: int = 1,
    seed: int = 0,
    batched: Any = None,
    env_kwargs: dict[str, Any] | None = None,
) -> ControllerRunner:
    """Registry hook: a controller on ``env`` (a multi-agent id, or a function making the env)."""
    if runs != 1:
        raise ConfigError(f"{name} is one deterministic controller; use --runs 1.")
    make = env_factory(env, dict(env_kwargs or {})) if isinstance(env, str) else env
    return ControllerRunner(name, make, seed)


# ---------------------------------------------------------------------- the team books
class TeamBooks:
    """Per-agent identity of the learner's rows and the team rows of finished env episodes."""

    def __init__(self, n_agents: int, recorders: list[Any] | None) -> None:
        self.n_agents = int(n_agents)
        self.recorders = recorders  # one per copy, or None (out of reach)
        self.agent_col: list[int] = []
        self.team: list[dict[str, float]] = []
        self.pending: dict[int, dict[int, tuple[float, int]]] = {}
        self.written = 0  # team rows on disk

    def state(self) -> dict[str, Any]:
        return {"agent_col": list(self.agent_col), "team": [dict(r) for r in self.team]}

    def load(self, d: dict[str, Any]) -> None:
        self.agent_col = [int(x) for x in d.get("agent_col", [])]
        self.team = [dict(r) for r in d.get("team", [])]
        self.pending = {}  # the episodes in flight at the checkpoint are not in it

    def row_ids(self, agent: Any, rows: np.ndarray) -> np.ndarray | None:
        """The row (copy * n_agents + agent) of each of ``rows``, or None if unknown."""
        if isinstance(agent, ControllerRunner):
            return np.arange(rows.shape[0])
        runner = getattr(agent, "runner", None)
        if runner is None:  # iql: the runs are the agents
            return rows[:, 0].astype(np.int64)
        valid = getattr(runner, "valid", None)
        done = ~np.asarray(valid, dtype=bool) if valid is not None else runner.ep_length == 0
        ids = np.flatnonzero(done)
        return ids if ids.size == rows.shape[0] else None

    def on_rows(self, agent: Any, rows: np.ndarray) -> None:
        ids = self.row_ids(agent, rows)
        if ids is None:
            self.agent_col.extend([-1] * rows.shape[0])
            return
        n = self.n_agents
        self.agent_col.extend(int(i % n) for i in ids)
        for r, i in zip(rows, ids, strict=True):
            copy = int(i // n)
            book = self.pending.setdefault(copy, {})
            book[int(i % n)] = (float(r[3]), int(r[4]))
            if len(book) == n:
                self._team_row(copy, book, r)
                del self.pending[copy]

    def _team_row(self, copy: int, book: dict[int, tuple[float, int]], r: np.ndarray) -> None:
        metrics: dict[str, float] = {}
        if self.recorders is not None and copy < len(self.recorders):
            q = self.recorders[copy].finished
            if q:
                metrics = q.popleft()
        self.team.append(
            {
                "run": 0,
                "episode": len(self.team),
                "step": float(r[2]),
                "return": float(sum(v[0] for v in book.values())),
                "length": float(max(v[1] for v in book.values())),
                "wall_s": float(r[5]),
                "copy": copy,
                **metrics,
            }
        )

    def keys(self) -> list[str]:
        """The metric columns of team.csv: those of the first team row, then any new ones."""
        keys: list[str] = []
        for row in self.team:
            keys.extend(k for k in row if k not in TEAM_FIELDS and k not in keys)
        return keys

    def team_text(self, rows: list[dict[str, float]], keys: list[str]) -> str:
        return "".join(
            ",".join(
                _num(row.get(k, math.nan)) if k not in ("wall_s",) else f"{row[k]:.6f}"
                for k in (*TEAM_FIELDS, *keys)
            )
            + "\n"
            for row in rows
        )


def _num(x: float) -> str:
    f = float(x)
    if not math.isfinite(f):
        return "nan"
    return str(int(f)) if f.is_integer() and abs(f) < 2**53 else repr(f)


def metrics_rows_text(rows: np.ndarray, agents: list[int]) -> str:
    """metrics.csv lines of a multi-agent run: the episode rows and the agent column."""
    from tdlab.run.files import episode_rows_text

    lines = episode_rows_text(rows).splitlines()
    return "".join(f"{line},{a}\n" for line, a in zip(lines, agents, strict=True))


def eval_text(evals: list[dict[str, Any]]) -> str:
    """eval.csv of a multi-agent run: EVAL_FIELDS, then the mean of every team metric."""
    keys: list[str] = []
    for e in evals:
        keys.extend(k for k in e.get("metrics", {}) if k not in keys)
    body = "".join(
        ",".join(
            [
                str(int(e["step"])),
                _num(e["mean"]),
                _num(e["std"]),
                str(int(e["episodes"])),
                *(_num(e.get("metrics", {}).get(k, math.nan)) for k in keys),
            ]
        )
        + "\n"
        for e in evals
    )
    return header((*EVAL_FIELDS, *keys)) + body


# ---------------------------------------------------------------------- evaluation
def mean_metrics(rows: list[dict[str, float]]) -> dict[str, float]:
    """The mean of each metric over the rows that have it."""
    keys: list[str] = []
    for r in rows:
        keys.extend(k for k in r if k not in keys)
    return {k: float(np.mean([r[k] for r in rows if k in r])) for k in keys}


def eval_seeds(seed: int, step: int, episodes: int) -> list[int]:
    """The env seeds of the evaluation at ``step`` (from :func:`~tdlab.run.evaluate.eval_rng`)."""
    return [int(x) for x in eval_rng(seed, step).integers(0, 2**31 - 1, size=episodes)]


# ---------------------------------------------------------------------- the experiment
@functools.cache
def marl_experiment_class(base: Any) -> Any:
    """:class:`MarlExperiment` over the harness's ``Experiment`` ``base``.

    The harness passes its class in (this module never imports the harness, so there
    is no import circle).
    """

    class MarlExperiment(base):  # type: ignore[valid-type,misc]
        """:class:`~tdlab.run.harness.Experiment` for PettingZoo envs (see the module docstring)."""

        books: TeamBooks

        def _algo_info(self, cfg: RunConfig) -> Any:
            from tdlab.agents import ALGORITHMS, AlgoInfo

            family = check_pairing(cfg.algo, cfg.env)
            self.controller = family == "controller"
            if self.controller:
                if cfg.runs != 1:
                    raise ConfigError(f"{cfg.algo} is one deterministic controller; use --runs 1.")
                for key, flag in (
                    ("eval_freq", "--eval-freq"),
                    ("target_return", "--target-return"),
                ):
                    if getattr(cfg, key) is not None:
                        raise ConfigError(
                            f"{flag} applies to learners; {cfg.algo} does not learn, so its "
                            f"evaluation is its own episodes."
                        )
            self.checkpoints = cfg.algo != "iql"
            if not self.checkpoints and cfg.checkpoint_every is not None:
                raise ConfigError(
                    "iql runs cannot be checkpointed (its PettingZoo env's state cannot be saved "
                    "mid-episode); drop --checkpoint-every, or train idqn or ippo, which can."
                )
            info = ALGORITHMS.get(cfg.algo)
            if info is None:
                info = AlgoInfo(cfg.algo, "controller", __name__, "build", "controller")
            return info

        def _check_hyperparameters(self, cfg: RunConfig) -> None:
            if self.controller:
                if cfg.hyperparameters:
                    raise ConfigError(
                        f"{cfg.algo} is a controller without hyperparameters; drop --set "
                        f"{sorted(cfg.hyperparameters)[0]}=... (env kwargs go as --set env.KEY=VALUE)."
                    )
                return
            super()._check_hyperparameters(cfg)

        def _build(self, cfg: RunConfig) -> tuple[Any, Any]:
            from tdlab.agents import make_agent

            make = env_factory(cfg.env, cfg.env_kwargs)
            self._make_env = make
            recorders: list[Any] | None
            if self.controller:
                agent: Any = ControllerRunner(cfg.algo, make, cfg.seed)
                recorders = [agent.recorder]
            else:
                agent = make_agent(
                    cfg.algo,
                    make,
                    runs=cfg.runs,
                    seed=cfg.seed,
                    batched=cfg.batched,
                    **cfg.hyperparameters,
                )
                recorders = _recorders(agent)
            self.agent_names = list(agent.agent_names)
            self.books = TeamBooks(len(self.agent_names), recorders)
            if recorders is None:
                self.notes.append(
                    "the env copies run in other processes (vectorization = 'async'), so team.csv "
                    "holds team returns without the env's metrics (eval.csv has them)"
                )
            return None, agent

        def _resolved_hyperparameters(self, cfg: RunConfig) -> dict[str, Any]:
            return {} if self.controller else super()._resolved_hyperparameters(cfg)

        def _metrics_fields(self) -> tuple[str, ...]:
            return MARL_EPISODE_FIELDS

        def _extra_meta(self) -> dict[str, Any]:
            return {"marl": self.books.state()}

        def _load_extra_meta(self, meta: dict[str, Any]) -> None:
            self.books.load(meta.get("marl", {}))
            log_rows = int(self.agent.log.count)
            if len(self.books.agent_col) != log_rows:
                raise ConfigError(
                    f"the checkpoint's team books hold {len(self.books.agent_col)} rows but its "
                    f"agent's log {log_rows}; the checkpoint is damaged."
                )

        @classmethod
        def _check_resumable(cls, cfg: RunConfig, run_dir: Path) -> None:
            if cfg.algo == "iql":
                raise ConfigError(
                    f"cannot resume {run_dir}: iql runs write no checkpoints (its PettingZoo env's "
                    f"state cannot be saved mid-episode); start it again, or train idqn or ippo."
                )

        # -- files -------------------------------------------------------------------------
        def _open_files(self) -> None:
            super()._open_files()
            self.can_eval = not self.controller

        def _team_path(self) -> Path:
            return self.dir / "team.csv"

        def _write_team(self, rewrite: bool = False) -> None:
            books = self.books
            keys = books.keys()
            if rewrite or books.written == 0 or getattr(self, "_team_keys", None) != keys:
                if books.team or rewrite:
                    text = header((*TEAM_FIELDS, *keys)) + books.team_text(books.team, keys)
                    atomic_write_text(self._team_path(), text)
                books.written = len(books.team)
                self._team_keys = keys
                return
            new = books.team[books.written :]
            if new:
                with open(self._team_path(), "a", encoding="utf-8") as f:
                    f.write(books.team_text(new, keys))
                books.written = len(books.team)

        def _rewrite_files(self) -> None:
            text = header(MARL_EPISODE_FIELDS) + metrics_rows_text(
                self.agent.log.array(), self.books.agent_col
            )
            atomic_write_text(self.dir / "metrics.csv", text)
            atomic_write_text(self.dir / "eval.csv", eval_text(self.state.evals))
            self._write_team(rewrite=True)

        def _episode_callback(self, stop_step: int | None, stop_count: int | None) -> Any:
            base = super()._episode_callback(stop_step, stop_count)
            books = self.books

            def callback(agent: Any, rows: np.ndarray) -> bool | None:
                if rows.size:
                    books.on_rows(agent, rows)
                return base(agent, rows)  # type: ignore[no-any-return]

            return callback

        def _flush(self) -> None:
            assert self.metrics is not None
            self._last_flush = time.perf_counter()
            if self._buffer:
                rows = np.concatenate(self._buffer)
                self._buffer.clear()
                agents = self.books.agent_col[self._written : self._written + rows.shape[0]]
                self.metrics.write(metrics_rows_text(rows, agents))
                self._written += rows.shape[0]
                if self.tb is not None:
                    self._tb_rows(rows)
            self._write_team()

        def _checkpoint(self, best: bool = False) -> None:
            if self.checkpoints:
                super()._checkpoint(best)
                return
            assert self.metrics is not None and self.evalfile is not None
            self.metrics.sync()
            self.evalfile.sync()
            self.state.wall_s = self._wall()

        # -- evaluation ----------------------------------------------------------------------
        def _act(self) -> Any:
            agent = self.agent
            if self.controller:
                return lambda env, obs, infos: agent.act_env(env.env)
            return lambda env, obs, infos: agent.act_all(obs, infos, True)

        def _evaluate(self) -> EvalResult:
            cfg = self.cfg
            t0 = time.perf_counter()
            seeds = eval_seeds(cfg.seed, int(self.agent.steps), cfg.eval_episodes)
            out = play_episodes(self._act(), self._make_env, seeds)
            ev = EvalResult(
                step=int(self.agent.steps),
                returns=out["team"],
                lengths=out["lengths"],
                truncated=out["truncated"],
                runs=1,
                seconds=time.perf_counter() - t0,
            )
            row = ev.row()
            row["train_s"] = float(self.agent.train_seconds)
            row["metrics"] = mean_metrics(out["metrics"])
            self._add_eval(row, ev.seconds)
            return ev

        def _add_eval(self, row: dict[str, Any], seconds: float) -> None:
            if self.tb is not None:
                self.tb.add_scalar("eval/mean", row["mean"], row["step"])
                self.tb.add_scalar("eval/std", row["std"], row["step"])
            self.state.evals.append(row)
            self.state.eval_s += seconds
            atomic_write_text(self.dir / "eval.csv", eval_text(self.state.evals))

        def _controller_eval(self) -> None:
            """A controller's evaluation: its own episodes (team returns and metrics)."""
            team = self.books.team
            if not team:
                return
            rets = np.array([r["return"] for r in team])
            cut = len(team)  # each controller episode ran to the env's horizon (or its end)
            row = {
                "step": int(self.agent.steps),
                "mean": float(rets.mean()),
                "std": float(rets.std()),
                "episodes": len(team),
                "truncated": cut,
                "cut": 0,
                "train_s": float(self.agent.train_seconds),
                "metrics": mean_metrics(
                    [{k: v for k, v in r.items() if k not in TEAM_FIELDS} for r in team]
                ),
            }
            self._add_eval(row, 0.0)

        # -- the end ------------------------------------------------------------------------
        def _finish(self) -> dict[str, Any]:
            if self.controller and not (
                self.state.evals and self.state.evals[-1]["step"] == self.agent.steps
            ):
                self._controller_eval()
            return super()._finish()

        def _plots(self, dp: Any) -> dict[str, str]:
            from tdlab import plots

            cfg, out = self.cfg, self.dir / "plots"
            team = self.books.team
            if not team:
                return {}
            ret = np.array([[r["return"] for r in team]])
            length = np.array([[r["length"] for r in team]])
            try:
                path = plots.plot_learning_curves(
                    [{"label": cfg.algo, "returns": ret, "lengths": length}],
                    out / "learning_curve.png",
                    title=f"{cfg.algo} on {cfg.env} (team return per env episode)",
                )
            except Exception as e:  # a picture must never cost a finished run its summary
                log.warning(f"could not draw plots/learning_curve.png: {type(e).__name__}: {e}")
                return {}
            return {"learning_curve": str(path)}

        def _summary(
            self, final: dict[str, Any] | None, dp: Any, plots: dict[str, str]
        ) -> dict[str, Any]:
            if self.controller and final is None and self.state.evals:
                final = self.state.evals[-1]
            s = super()._summary(final, None, plots)
            agent = self.agent
            s["exact"] = None
            s["agents"] = list(self.agent_names)
            s["env_steps"] = int(getattr(agent, "env_steps", agent.steps))
            s["steps_count"] = (
                "env steps" if self.controller or cfg_is_iql(self.cfg) else "agent transitions"
            )
            team = self.books.team
            s["team"] = {
                "episodes": len(team),
                "mean_return": float(np.mean([r["return"] for r in team])) if team else None,
                "last_return": team[-1]["return"] if team else None,
            }
            if final is not None and s.get("final_eval") is not None:
                s["final_eval"]["metrics"] = final.get("metrics", {})
            if not self.checkpoints:
                s["checkpoint"] = None
            if self.controller:
                s["controller"] = True
            return s

        def close(self) -> None:
            super().close()
            batch = getattr(getattr(self, "agent", None), "batch", None)
            env = getattr(batch, "env", None)
            if env is not None and hasattr(env, "close"):
                env.close()

    return MarlExperiment


def cfg_is_iql(cfg: RunConfig) -> bool:
    return cfg.algo == "iql"


def _recorders(agent: Any) -> list[Any] | None:
    """The TeamRecorder of every env copy of a marl learner, or None when they are out of reach."""
    batch = getattr(agent, "batch", None)
    if batch is not None:  # iql: one env in this process
        return [batch.env]
    rows = getattr(agent, "rows", None)
    venv = getattr(rows, "venv", None)
    envs = getattr(venv, "envs", None)
    if envs is None:
        return None
    return [e.env for e in envs]  # FlatAgents.env: the recorded parallel env


def evaluate_run(
    cfg: RunConfig, state: dict[str, Any], run_dir: Any, episodes: int, checkpoint: str, seed: int
) -> dict[str, Any]:
    """``tdlab eval DIR`` of a multi-agent run: its checkpointed agent on fresh env episodes."""
    from tdlab.agents import make_agent

    if _family(cfg.algo) == "controller":
        raise ConfigError(
            f"{run_dir} is a {cfg.algo} run, a controller that does not learn; its eval.csv "
            f"already holds its episodes (train it again with more --episodes for more)."
        )
    make = env_factory(cfg.env, cfg.env_kwargs)
    agent = make_agent(cfg.algo, make, runs=cfg.runs, seed=cfg.seed, **cfg.hyperparameters)
    try:
        try:
            agent.load_state_dict(state)
        except (KeyError, TypeError, ValueError, IndexError) as e:
            raise ConfigError(f"cannot load {checkpoint}.npz into a {cfg.algo} agent: {e}") from e
        step = int(agent.steps)
        t0 = time.perf_counter()
        out = play_episodes(
            lambda env, obs, infos: agent.act_all(obs, infos, True),
            make,
            eval_seeds(seed, step, episodes),
        )
    finally:
        agent.close()
    team = out["team"]
    return {
        "run_dir": str(run_dir),
        "algo": cfg.algo,
        "env": cfg.env,
        "checkpoint": checkpoint,
        "step": step,
        "runs": 1,
        "episodes_per_run": episodes,
        "mean": float(team.mean()),
        "std": float(team.std()),
        "episodes": int(team.size),
        "truncated": int(out["truncated"].sum()),
        "cut": 0,
        "run_means": [float(team.mean())],
        "metrics": mean_metrics(out["metrics"]),
        "eval_s": time.perf_counter() - t0,
    }
