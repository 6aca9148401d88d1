"""The multi-robot warehouse (rware) as a PettingZoo ``ParallelEnv``: ``tdlab/Warehouse-v0``.

The robotic warehouse of Papoudakis, Christianos, Schäfer and Albrecht (2021),
"Benchmarking Multi-Agent Deep Reinforcement Learning Algorithms in
Cooperative Tasks" (NeurIPS Datasets and Benchmarks; section 3 and appendix C
describe the task), is the chapter's GreyOrange case: robots on a grid fetch
requested shelves, carry them to a goal cell at the bottom edge, and carry
them back to an empty shelf cell. ``rware`` (MIT, on the package registry)
implements it as one Gymnasium env whose spaces are ``Tuple``s with one entry
per robot; :class:`WarehouseEnv` is a thin adapter that gives it the
PettingZoo parallel API, so that independent and centralized-critic learners
see it like every other multi-agent env of tdlab.

>>> from tdlab.envs.warehouse import WarehouseEnv
>>> env = WarehouseEnv(layout="tiny-2ag")
>>> obs, infos = env.reset(seed=0)
>>> env.agents, obs["robot_0"].shape, env.state().shape
(['robot_0', 'robot_1'], (71,), (142,))
"""

from __future__ import annotations

import os
import re
import sys
from typing import Any

import gymnasium as gym
import numpy as np
import rware  # noqa: F401  (importing rware registers its layouts with Gymnasium)
from gymnasium import spaces
from pettingzoo import ParallelEnv
from rware.warehouse import RewardType, Warehouse

from tdlab.envs._checks import check_bool, check_int
from tdlab.errors import ConfigError, UnknownNameError, suggest

#: rware's registered difficulty suffixes and their request-queue factors
#: (``request_queue_size = int(n_agents * factor)``, as in ``rware/__init__.py``).
DIFFICULTIES: dict[str, float] = {"easy": 2.0, "normal": 1.0, "hard": 0.5}

#: The reward types of rware (``rware.warehouse.RewardType``), by tdlab name.
REWARD_TYPES: dict[str, RewardType] = {
    "individual": RewardType.INDIVIDUAL,
    "global": RewardType.GLOBAL,
    "two-stage": RewardType.TWO_STAGE,
}

_LAYOUT_ID = re.compile(r"^rware-([a-z]+)-(\d+)ag(?:-(easy|hard))?-v2$")


def _registered_layouts() -> dict[str, str]:
    """Short layout name ("tiny-2ag", "small-4ag-hard") -> rware's Gymnasium id, from the registry."""
    layouts = {}
    for env_id in gym.registry:
        m = _LAYOUT_ID.match(env_id)
        if m:
            size, n, diff = m.groups()
            layouts[f"{size}-{n}ag" + (f"-{diff}" if diff else "")] = env_id
    return layouts


#: Short layout name -> rware id: every flat-observation layout rware 2.0 registers
#: (``rware-{tiny,small,medium,large}-{1..19}ag[-easy|-hard]-v2``).
LAYOUTS: dict[str, str] = _registered_layouts()


def _layouts_sentence() -> str:
    """The valid layouts in a few words, read from :data:`LAYOUTS`."""
    sizes: dict[str, set[int]] = {}
    for name in LAYOUTS:
        size, n = name.split("-")[:2]
        sizes.setdefault(size, set()).add(int(n[:-2]))
    counts = sorted(set.union(*sizes.values())) if sizes else []
    span = f"{counts[0]}..{counts[-1]}" if counts else "none"
    return (
        f"SIZE-Nag with SIZE in {', '.join(sizes)} and N in {span}, optionally followed by "
        "-easy or -hard (e.g. 'tiny-2ag', 'tiny-4ag', 'small-4ag-hard'), or rware's own id "
        "such as 'rware-tiny-2ag-v2'"
    )


def resolve_layout(layout: Any) -> tuple[str, str]:
    """``(short name, rware id)`` of a layout given by short name or by rware id.

    >>> resolve_layout("tiny-2ag")
    ('tiny-2ag', 'rware-tiny-2ag-v2')

    Raises:
        ConfigError: for a layout rware does not register, naming the valid ones.
    """
    if isinstance(layout, str):
        if layout in LAYOUTS:
            return layout, LAYOUTS[layout]
        for name, env_id in LAYOUTS.items():
            if layout == env_id:
                return name, env_id
    raise ConfigError(
        f"unknown rware layout {layout!r}; the valid layouts are {_layouts_sentence()}."
        f"{suggest(str(layout), LAYOUTS)}"
    )


class WarehouseEnv(ParallelEnv):
    """Robots fetch requested shelves and deliver them to the goal cells (rware, Papoudakis et al. 2021).

    ## Description
    A grid of shelf blocks separated by corridors ("highways"), with two goal
    cells in the middle of the bottom row. At any time ``request_queue_size``
    shelves are requested. A robot delivers one by driving under it, loading
    it (``TOGGLE_LOAD``), carrying it along the corridors to a goal cell (a
    loaded robot cannot pass under other shelves) and being there at the end
    of a step; rware then replaces the delivered shelf in the queue by a
    uniformly drawn unrequested one. The delivered shelf stays on the robot,
    which should put it back on any free shelf cell (off the highway) before
    fetching the next. Moves are resolved jointly: robots that would collide
    stay (rware solves this on the graph of requested moves). Rewards are
    sparse, which is what makes the task hard for independent learners.

    The layouts are rware's registered ones (``tiny``: 1 x 3 shelf blocks,
    ``small``: 2 x 3, ``medium``: 2 x 5, ``large``: 3 x 5, each block 8 shelves
    high; ``N ag`` robots). The benchmark paper's tasks are ``tiny-2ag``,
    ``tiny-4ag`` and ``small-4ag`` at the default difficulty; "easy" doubles
    and "hard" halves the number of requested shelves.

    ## Agents
    ``robot_0 ... robot_{N-1}``, rware's agents in order (its ids ``1..N``).

    ## Observation space
    Per robot, rware's flattened local view: ``Box(-inf, inf, (D,), float32)``
    with ``D = 8 + 7 (2 s + 1)^2`` for sensor range ``s`` (71 for ``s = 1``):
    its own x and y (grid cells, or in ``[0, 1]`` with
    ``normalised_coordinates=True``), a carrying flag, its direction one-hot and
    an on-highway flag, then for each cell of the ``(2 s + 1)^2`` window around
    it: a robot there, that robot's direction one-hot (``[1, 0, 0, 0]`` when
    none), a shelf there, and whether that shelf is requested.

    ## Global state
    :meth:`state` is the concatenation of every robot's observation in agent
    order, ``Box(-inf, inf, (N D,), float32)`` (:attr:`state_space`): what a
    centralized critic (MAPPO) sees.

    ## Action space
    Per robot, ``Discrete(5)``: 0 no-op, 1 forward, 2 turn left, 3 turn right,
    4 toggle load (pick up the shelf under the robot, or put the carried one
    down, which only works off the highway). rware has no action mask (every
    action is always legal; an impossible one acts as a no-op), so
    ``infos[agent]`` carries no ``"action_mask"``.

    ## Rewards
    ``reward_type="individual"`` (the paper's and rware's default): +1 to the
    robot that delivers a requested shelf. ``"global"``: +1 to every robot per
    delivery. ``"two-stage"``: +0.5 to the delivering robot, and +0.5 more when
    it puts that shelf back down.

    ## Team metric: deliveries
    :attr:`deliveries` (also ``infos[agent]["deliveries"]`` for every agent) is
    the number of requested shelves delivered so far this episode. rware does
    not count them itself, so the adapter derives them from its rewards, which
    is exact by rware 2.0's ``Warehouse.step``: under individual rewards each
    delivery adds exactly 1 to exactly one robot and nothing else pays, so the
    deliveries are the sum of the rewards; under global rewards each delivery
    adds 1 to every robot, so they are any one robot's reward; under
    two-stage rewards a robot's reward is ``0.5 (d + b)`` with ``d`` its
    deliveries and ``b`` whether it put a delivered shelf back this step,
    which is read off rware's ``has_delivered`` flag (True before the step,
    False after it). The dynamics do not depend on the reward type, so one seed
    and one action sequence deliver the same number under all three (a test
    checks this).

    ## Episode end
    rware has no terminal state (a delivered request is always replaced). Its
    episode ends after ``max_steps`` steps (500 by default, as registered and in
    the paper), or after ``max_inactivity_steps`` steps without a delivery when
    that is set. rware 2.0 reports that end as ``terminated=True,
    truncated=False``; both are time limits outside the task, so the adapter
    reports them as truncations (Gymnasium's contract: learners bootstrap) for
    every robot, ``terminations`` are always False, and :attr:`agents` is empty
    after the last step, as PettingZoo expects.

    ## Rendering
    ``render_mode="rgb_array"`` returns rware's picture of the grid as an
    ``(H, W, 3)`` uint8 array. rware draws through a pyglet window, which on
    Linux needs an X display (a desktop, or a virtual one:
    ``xvfb-run python ...``); without ``DISPLAY`` the constructor raises one
    ConfigError sentence saying so rather than failing at the first frame.

    ## Seeding
    ``reset(seed=s)`` seeds rware's generator (robot positions and directions,
    the requests and their replacements). ``reset()`` without a seed continues
    the previous stream.

    Args:
        layout: rware layout, a short name (``"tiny-2ag"``, ``"tiny-4ag"``,
            ``"small-4ag"``, ``"medium-6ag-hard"``, ...) or rware's id
            (``"rware-tiny-2ag-v2"``).
        difficulty: ``"easy"``, ``"normal"`` or ``"hard"`` (request queue of
            2, 1 or 0.5 times the number of robots, as rware registers them);
            None takes the layout name's suffix, or ``"normal"``.
        request_queue_size: number of shelves requested at once; overrides
            ``difficulty`` when given. At least 1 and less than the number of
            shelves (rware draws each new request among the unrequested ones).
        max_steps: steps per episode (rware's default 500).
        max_inactivity_steps: end the episode after this many steps without a
            delivery; None (the default, as registered) never does.
        reward_type: ``"individual"``, ``"global"`` or ``"two-stage"``.
        sensor_range: how many cells a robot sees in each direction (1 as
            registered: a 3 x 3 window).
        normalised_coordinates: observe the robot's own position in ``[0, 1]``
            instead of in grid cells.
        render_mode: None or ``"rgb_array"``.
    """

    metadata = {
        "name": "tdlab/Warehouse-v0",
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        layout: str = "tiny-2ag",
        *,
        difficulty: str | None = None,
        request_queue_size: int | None = None,
        max_steps: int = 500,
        max_inactivity_steps: int | None = None,
        reward_type: str = "individual",
        sensor_range: int = 1,
        normalised_coordinates: bool = False,
        render_mode: str | None = None,
    ) -> None:
        self.layout, self.rware_id = resolve_layout(layout)
        suffix = self.layout.split("-")[2] if self.layout.count("-") == 2 else "normal"
        if difficulty is None:
            difficulty = suffix
        elif difficulty not in DIFFICULTIES:
            raise ConfigError(
                f"difficulty must be one of {', '.join(DIFFICULTIES)} (or None), got {difficulty!r}."
            )
        elif suffix != "normal" and difficulty != suffix:
            raise ConfigError(
                f"difficulty={difficulty!r} contradicts layout {self.layout!r} (which is {suffix}); "
                "give the difficulty in one place."
            )
        if reward_type not in REWARD_TYPES:
            raise ConfigError(
                f"reward_type must be one of {', '.join(REWARD_TYPES)}, got {reward_type!r}."
            )
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode must be None or 'rgb_array', got {render_mode!r}.")
        if (
            render_mode == "rgb_array"
            and sys.platform.startswith("linux")
            and not os.environ.get("DISPLAY")
        ):
            raise ConfigError(
                "render_mode='rgb_array' needs an X display, because rware draws through a pyglet "
                "window: DISPLAY is not set, so run under a desktop or a virtual display "
                "(xvfb-run python ...), or leave render_mode=None."
            )

        kwargs = dict(gym.registry[self.rware_id].kwargs)
        n_agents = int(kwargs["n_agents"])
        self.difficulty = difficulty
        if request_queue_size is None:
            request_queue_size = max(1, int(n_agents * DIFFICULTIES[difficulty]))
        request_queue_size = check_int("request_queue_size", request_queue_size, 1)
        self.max_steps = check_int("max_steps", max_steps, 1)
        self.max_inactivity_steps = (
            None
            if max_inactivity_steps is None
            else check_int("max_inactivity_steps", max_inactivity_steps, 1)
        )
        self.reward_type = reward_type
        self.sensor_range = check_int("sensor_range", sensor_range, 1)
        kwargs.update(
            max_steps=self.max_steps,
            max_inactivity_steps=self.max_inactivity_steps,
            reward_type=REWARD_TYPES[reward_type],
            sensor_range=self.sensor_range,
            request_queue_size=request_queue_size,
            normalised_coordinates=check_bool("normalised_coordinates", normalised_coordinates),
        )
        self._env = Warehouse(**kwargs)
        # rware draws each replacement request among the unrequested shelves, so at least
        # one shelf must stay unrequested.
        n_shelves = int(np.sum(self._env.highways == 0))
        self.request_queue_size = check_int(
            "request_queue_size", request_queue_size, 1, n_shelves - 1
        )
        self.render_mode = render_mode
        self._env.render_mode = None  # rware's "human" window is never opened by the adapter

        self.possible_agents = [f"robot_{i}" for i in range(n_agents)]
        self.agents: list[str] = []
        self._obs_spaces = {
            a: self._env.observation_space[i] for i, a in enumerate(self.possible_agents)
        }
        self._act_spaces = {
            a: self._env.action_space[i] for i, a in enumerate(self.possible_agents)
        }
        self.observation_spaces = dict(self._obs_spaces)
        self.action_spaces = dict(self._act_spaces)
        dim = sum(int(np.prod(s.shape)) for s in self._obs_spaces.values())
        self.state_space = spaces.Box(-np.inf, np.inf, (dim,), np.float32)
        self._obs: tuple[np.ndarray, ...] = tuple(
            np.zeros(s.shape, np.float32) for s in self._obs_spaces.values()
        )
        #: Requested shelves delivered so far this episode (the team metric).
        self.deliveries = 0
        #: Steps taken this episode.
        self.steps = 0

    # -- spaces --------------------------------------------------------------------------------
    # PettingZoo wants the very same space object on every call (for seeding); the
    # dicts hand out the one built at construction.
    def observation_space(self, agent: str) -> gym.Space:
        """Robot ``agent``'s observation space (rware's ``Box`` for it)."""
        return self._space(self._obs_spaces, agent)

    def action_space(self, agent: str) -> gym.Space:
        """Robot ``agent``'s action space, ``Discrete(5)``."""
        return self._space(self._act_spaces, agent)

    def _space(self, table: dict[str, gym.Space], agent: str) -> gym.Space:
        try:
            return table[agent]
        except KeyError:
            raise UnknownNameError(
                f"unknown agent {agent!r}; this warehouse has {', '.join(self.possible_agents)}."
            ) from None

    # -- API -----------------------------------------------------------------------------------
    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start an episode; ``seed`` seeds rware's generator."""
        obs, _ = self._env.reset(seed=seed)
        self._obs = obs
        self.agents = list(self.possible_agents)
        self.deliveries = 0
        self.steps = 0
        return dict(zip(self.agents, obs, strict=True)), {a: {"deliveries": 0} for a in self.agents}

    def step(
        self, actions: dict[str, Any]
    ) -> tuple[
        dict[str, np.ndarray],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:
        """Apply one action per live robot; returns PettingZoo's five per-agent dicts."""
        if not self.agents:
            raise gym.error.ResetNeeded(
                "call reset() before step() on WarehouseEnv (the episode has ended or not begun)."
            )
        try:
            joint = [int(actions[a]) for a in self.agents]
        except KeyError:
            missing = [a for a in self.agents if a not in actions]
            raise ConfigError(
                f"step() needs an action for every live robot; missing {', '.join(missing)}."
            ) from None
        except (TypeError, ValueError):
            raise ConfigError(
                f"actions must be integers in [0, 5) (rware's Discrete(5)), got {actions!r}."
            ) from None
        for a, u in zip(self.agents, joint, strict=True):
            if not 0 <= u < 5:
                raise ConfigError(
                    f"action of {a} must be an integer in [0, 5), got {actions[a]!r}."
                )

        env = self._env
        two_stage = self.reward_type == "two-stage"
        if two_stage:
            had_delivered = [r.has_delivered for r in env.agents]
        obs, rewards, done, truncated, _ = env.step(joint)
        self._obs = obs
        self.steps += 1
        if self.reward_type == "individual":
            delivered = round(sum(rewards))
        elif self.reward_type == "global":
            delivered = round(rewards[0])
        else:
            returned = sum(
                h and not r.has_delivered for h, r in zip(had_delivered, env.agents, strict=True)
            )
            delivered = round(2.0 * sum(rewards) - returned)
        self.deliveries += delivered

        agents = self.agents
        over = bool(done or truncated)
        observations = dict(zip(agents, obs, strict=True))
        reward = {a: float(r) for a, r in zip(agents, rewards, strict=True)}
        terminations = dict.fromkeys(agents, False)
        truncations = dict.fromkeys(agents, over)
        infos = {a: {"deliveries": self.deliveries} for a in agents}
        if over:
            self.agents = []
        return observations, reward, terminations, truncations, infos

    def state(self) -> np.ndarray:
        """Every robot's last observation, concatenated in agent order: shape ``state_space.shape``."""
        return np.concatenate(self._obs).astype(np.float32, copy=False)

    def render(self) -> np.ndarray | None:
        """rware's picture of the grid, ``(H, W, 3)`` uint8, under ``render_mode="rgb_array"``."""
        if self.render_mode is None:
            gym.logger.warn(
                "WarehouseEnv.render() was called with render_mode=None; nothing drawn."
            )
            return None
        try:
            return self._env.render(mode="rgb_array")
        except Exception as err:  # pyglet's display and GL errors share no base class
            if type(err).__module__.startswith("pyglet"):
                raise ConfigError(
                    f"rware could not draw the warehouse through pyglet ({type(err).__name__}: "
                    f"{err}); it needs a working X display (try xvfb-run)."
                ) from err
            raise

    def close(self) -> None:
        """Close rware's window, if one was opened."""
        self._env.close()
