"""Making environments by id with one-sentence errors (shared by the harness and the CLI).

:func:`make_env` is ``gymnasium.make(env_id, **env_kwargs)`` that turns
Gymnasium's and the constructors' exceptions into a :class:`~tdlab.errors.TdlabError`
naming the id, the kwarg and what would be valid. Two things differ from a plain
``gymnasium.make``:

* The time limit follows the env's kwargs where the env class says how
  (a static ``time_limit_for(kwargs)``, e.g. a grid world's map: ``--set
  env.map=windy`` on ``tdlab/GridWorld-v0`` drops the 4x3 world's 100 steps), and
  ``env.max_episode_steps=N`` (or ``none``) sets it for any env.
* A kwarg whose constructor parameter has a simple type (annotated, or by its
  default) must have that type: ``--set env.is_slippery=maybe`` is refused in
  one sentence instead of reaching FrozenLake as a truthy string.
"""

from __future__ import annotations

import re
from typing import Any

from tdlab.envs.engine_log import route_mujoco_warnings
from tdlab.errors import (
    ConfigError,
    MissingDependencyError,
    TdlabError,
    UnknownNameError,
    suggest,
)


def _gym() -> Any:
    import gymnasium as gym

    import tdlab.envs  # noqa: F401  (registers the tdlab/... ids)

    return gym


def tdlab_ids() -> list[str]:
    """The ids tdlab registers with Gymnasium."""
    gym = _gym()
    import tdlab.envs as envs

    ids = getattr(envs, "TDLAB_ENV_IDS", None)
    if ids is None:
        ids = [k for k in gym.registry if k.startswith("tdlab/")]
    return list(ids)


#: Gymnasium's toy-text ids with an exact model: a published transition table, or
#: (Blackjack) one tdlab builds (:mod:`tdlab.envs.blackjack`).
TOY_TEXT_SOLVABLE = (
    "FrozenLake-v1",
    "FrozenLake8x8-v1",
    "CliffWalking-v1",
    "CliffWalkingSlippery-v1",
    "Blackjack-v1",
)


def toy_text_ids() -> list[str]:
    """Gymnasium's toy-text ids that ``solve`` accepts, as registered in this Gymnasium."""
    gym = _gym()
    ids = [k for k in TOY_TEXT_SOLVABLE if k in gym.registry]
    taxis = [(int(m.group(1)), k) for k in gym.registry if (m := re.fullmatch(r"Taxi-v(\d+)", k))]
    if taxis:
        ids.append(max(taxis)[1])
    return ids


#: Gymnasium's env families ``tdlab train`` takes: family -> (name, module it needs, install hint).
GYMNASIUM_FAMILIES: dict[str, tuple[str, str | None, str | None]] = {
    "classic_control": ("classic control", None, None),
    "toy_text": ("toy text", None, None),
    "box2d": ("Box2D", "Box2D", "pip install 'tdlab[box2d]'"),
    "mujoco": ("MuJoCo", "mujoco", "pip install 'tdlab[mujoco]'"),
}


def _family(spec: Any) -> str | None:
    """The :data:`GYMNASIUM_FAMILIES` key of a registered Gymnasium env (None for others)."""
    ep = getattr(spec, "entry_point", None)
    m = re.match(r"gymnasium\.envs\.(\w+)\.", ep) if isinstance(ep, str) else None
    return m.group(1) if m is not None and m.group(1) in GYMNASIUM_FAMILIES else None


def missing_extra(env_id: str, spec: Any) -> MissingDependencyError | None:
    """The one-sentence error for a Box2D or MuJoCo env whose engine is not installed
    (None when it is, or for any other env), so that Gymnasium's import machinery never
    gets to raise its own."""
    import importlib.util

    family = _family(spec)
    if family is None:
        return None
    name, needs, hint = GYMNASIUM_FAMILIES[family]
    if needs is None:
        return None
    try:
        found = importlib.util.find_spec(needs) is not None
    except (ImportError, ValueError):  # a module set to None in sys.modules, or broken
        found = False
    if found:
        return None
    return MissingDependencyError(
        f"{env_id} needs {name}, which is not installed; install it with {hint}."
    )


def gymnasium_train_ids() -> list[dict[str, Any]]:
    """Gymnasium's own envs for ``tdlab train``: the newest version of each, by family.

    Only the families of :data:`GYMNASIUM_FAMILIES` (plain Gymnasium envs, not the
    functional ``phys2d``/``tabular`` ones or the old mujoco-py versions), in registry
    order. Each entry: ``id``, ``family``, ``installed`` (whether the module the family
    needs imports) and ``install`` (the hint where it does not). Any other registered
    id works with ``tdlab train`` too.
    """
    import importlib.util

    gym = _gym()
    newest: dict[str, tuple[int, str, str]] = {}
    for env_id, spec in gym.registry.items():
        family = _family(spec)
        if family is None or spec.namespace:
            continue
        version = spec.version if spec.version is not None else -1
        if spec.name not in newest or version > newest[spec.name][0]:
            newest[spec.name] = (version, env_id, family)
    out = []
    for _, env_id, family in newest.values():
        name, needs, hint = GYMNASIUM_FAMILIES[family]
        installed = needs is None or importlib.util.find_spec(needs) is not None
        out.append(
            {
                "id": env_id,
                "family": name,
                "installed": installed,
                "install": None if installed else hint,
            }
        )
    return out


def unknown_env(env_id: str) -> UnknownNameError:
    """The error for an id Gymnasium does not know, with the closest known id."""
    gym = _gym()
    known = [*tdlab_ids(), *toy_text_ids()]
    everything = [*known, *(k for k in gym.registry if k not in known)]
    lower = {k.lower(): k for k in everything}
    if env_id.lower() in lower:
        hint = f" Did you mean '{lower[env_id.lower()]}'?"
    elif f"tdlab/{env_id}" in gym.registry:
        hint = f" Did you mean 'tdlab/{env_id}'?"
    else:
        hint = suggest(env_id, known) or suggest(env_id, everything)
    return UnknownNameError(
        f"unknown environment {env_id!r}.{hint} Run `tdlab envs` to list the environments "
        f"`tdlab solve` and `tdlab train` accept."
    )


def accepted_kwargs(env_id: str) -> list[str]:
    """The keyword arguments of an env's constructor (empty if unknown)."""
    import inspect

    gym = _gym()
    try:
        spec = gym.spec(env_id)
        creator = spec.entry_point
        if isinstance(creator, str):
            from gymnasium.envs.registration import load_env_creator

            creator = load_env_creator(creator)
        params = inspect.signature(creator).parameters.values()
    except Exception:  # a best-effort hint; the error itself is raised by the caller
        return []
    kinds = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    return [p.name for p in params if p.kind in kinds and p.name != "self"]


#: The env kwarg that sets the ``TimeLimit`` (``gymnasium.make``'s, not the constructor's).
TIME_LIMIT_KWARG = "max_episode_steps"

#: Values of ``env.max_episode_steps`` that mean "no time limit" (TOML has no null).
NO_LIMIT = (None, "none")


def _spec_and_creator(env_id: str) -> tuple[Any, Any]:
    """The registered spec of ``env_id`` and its loaded entry point (None where unknown)."""
    gym = _gym()
    try:
        spec = gym.spec(env_id)
    except Exception:  # a "module:Id" id or an unknown one: gym.make reports it
        return None, None
    creator = spec.entry_point
    if isinstance(creator, str):
        from gymnasium.envs.registration import load_env_creator

        try:
            creator = load_env_creator(creator)
        except Exception:  # gym.make raises the import error with its own message
            creator = None
    return spec, creator


def _constructor_params(creator: Any) -> dict[str, Any]:
    import inspect

    try:
        return dict(inspect.signature(creator).parameters)
    except (TypeError, ValueError):
        return {}


def _time_limit(env_id: str, spec: Any, creator: Any, kwargs: dict[str, Any]) -> Any:
    """The time limit to make ``env_id`` with (popping ``max_episode_steps`` from ``kwargs``).

    Returns the spec's own limit when nothing changes it.
    """
    own = spec.max_episode_steps
    if TIME_LIMIT_KWARG in kwargs and TIME_LIMIT_KWARG not in _constructor_params(creator):
        value = kwargs.pop(TIME_LIMIT_KWARG)
        if value in NO_LIMIT:
            return None
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ConfigError(
                f"{env_id}: {TIME_LIMIT_KWARG} (from --set env.{TIME_LIMIT_KWARG}=...) must be a "
                f"positive integer or none (no time limit), got {value!r}."
            )
        return int(value)
    hook = getattr(creator, "time_limit_for", None)
    if callable(hook):
        try:
            return hook({**spec.kwargs, **kwargs})
        except Exception:  # a bad kwarg: the constructor says what is wrong with it
            return own
    return own


#: The simple types a constructor's kwarg can be checked against, by name.
_SIMPLE_TYPES: dict[str, type] = {"bool": bool, "int": int, "float": float, "str": str}
_TYPE_WORDS = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}


def _annotation_types(annotation: Any) -> set[Any] | None:
    """The simple types (and None) an annotation allows, or None if it is not that simple.

    Handles real annotations (``bool``, ``str | None``) and the strings of modules
    with postponed annotations (``"float | None"``).
    """
    import inspect
    import types
    import typing

    if annotation is inspect.Parameter.empty:
        return None
    if isinstance(annotation, str):
        parts = [part.strip() for part in annotation.split("|")]
    elif isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        parts = [a if a is not type(None) else "None" for a in typing.get_args(annotation)]
    else:
        parts = [annotation]
    allowed: set[Any] = set()
    for part in parts:
        if part in ("None", None):
            allowed.add(None)
        elif isinstance(part, str) and part in _SIMPLE_TYPES:
            allowed.add(_SIMPLE_TYPES[part])
        elif part in _TYPE_WORDS:
            allowed.add(part)
        else:
            return None  # Sequence[int], a class, ...: not ours to judge
    return allowed


def _fits(value: Any, allowed: set[Any]) -> bool:
    import numpy as np

    if value is None:
        return None in allowed
    if isinstance(value, (bool, np.bool_)):
        return bool in allowed
    if isinstance(value, (int, np.integer)):
        return int in allowed or float in allowed  # an int where a float is expected is fine
    if isinstance(value, (float, np.floating)):
        return float in allowed
    if isinstance(value, str):
        return str in allowed
    return False


def check_kwarg_types(env_id: str, creator: Any, kwargs: dict[str, Any]) -> None:
    """Refuse a kwarg whose value does not have the type the env's constructor declares.

    The expected type comes from the parameter's annotation where it is made of
    ``bool``, ``int``, ``float``, ``str`` and ``None``, else from the type of its
    default (an int default takes any number, a None default anything). Other
    annotations (``Sequence[int]``, classes) are left to the constructor.

    >>> from tdlab.envs.toy import ChainEnv
    >>> check_kwarg_types("tdlab/Chain-v0", ChainEnv, {"length": 8, "slip": 0})
    >>> check_kwarg_types("tdlab/Chain-v0", ChainEnv, {"slip": "high"})
    Traceback (most recent call last):
    ...
    tdlab.errors.ConfigError: tdlab/Chain-v0: slip (from --set env.slip=...) must be a number, got the string 'high'.

    Raises:
        ConfigError: naming the env, the kwarg, the value and the expected type.
    """
    import inspect

    params = _constructor_params(creator)
    for name, value in kwargs.items():
        param = params.get(name)
        if param is None:
            continue  # unknown kwargs: gym.make's TypeError names them
        allowed = _annotation_types(param.annotation)
        if allowed is None:
            default = param.default
            if default is inspect.Parameter.empty or default is None:
                continue
            kind = type(default)
            if kind not in _TYPE_WORDS:
                continue
            # An int default of an unannotated kwarg often stands for a number (goal_velocity=0).
            allowed = {int, float} if kind is int else {kind}
        if _fits(value, allowed):
            continue
        words = [_TYPE_WORDS[t] for t in (bool, int, float, str) if t in allowed]
        if int in allowed and float in allowed:
            words.remove("an integer")
        expected = " or ".join(words) + (", or null" if None in allowed else "")
        got = {bool: "the boolean", int: "the integer", float: "the number", str: "the string"}
        what = next((w for t, w in got.items() if type(value) is t), f"a {type(value).__name__}")
        raise ConfigError(
            f"{env_id}: {name} (from --set env.{name}=...) must be {expected}, got {what} {value!r}."
        )


def make_run_env(cfg: Any) -> Any:
    """The env of a run config: its id, kwargs and domain randomization (``[randomize]``,
    ``randomize_context``)."""
    return make_env(cfg.env, cfg.env_kwargs, cfg.randomize, bool(cfg.randomize_context))


def make_env(
    env_id: str,
    env_kwargs: dict[str, Any] | None = None,
    randomize: dict[str, Any] | None = None,
    context: bool = False,
) -> Any:
    """``gymnasium.make(env_id, **env_kwargs)`` with one-sentence errors.

    With ``randomize`` (parameter name -> range text, a run config's
    ``[randomize]`` table) the env is wrapped in
    :class:`tdlab.envs.randomize.DomainRandomization`, which draws those
    physical parameters anew before every episode; the wrapper is part of
    the env's spec, so vector-env copies made from it are randomized too.
    ``context`` appends the draw to the observation (``append_context``).

    The ``TimeLimit`` is the env's own unless its class defines a static
    ``time_limit_for(kwargs)`` (the grid worlds: the map's limit, see
    :func:`tdlab.envs.gridworld.map_time_limit`) or ``env_kwargs`` holds
    ``max_episode_steps`` (a positive integer, or None / ``"none"`` for no limit),
    which goes to ``gymnasium.make`` unless the constructor takes a kwarg of that name.
    The made env's ``spec.max_episode_steps`` is the limit applied, so an env
    rebuilt from its spec gets it too. Each kwarg's type is checked against the
    constructor's signature first (:func:`check_kwarg_types`).

    Raises:
        UnknownNameError: for an id Gymnasium does not know (with a suggestion).
        ConfigError: for a kwarg the env does not take or a value it rejects.
    """
    gym = _gym()
    kwargs = dict(env_kwargs or {})
    if ":" not in env_id and env_id not in gym.registry:
        raise unknown_env(env_id)
    missing = missing_extra(env_id, gym.registry.get(env_id))
    if missing is not None:
        raise missing
    if _family(gym.registry.get(env_id)) == "mujoco":
        route_mujoco_warnings()
    spec, creator = _spec_and_creator(env_id)
    target: Any = env_id
    if spec is not None:
        limit = _time_limit(env_id, spec, creator, kwargs)
        if creator is not None:
            check_kwarg_types(env_id, creator, kwargs)
        if limit != spec.max_episode_steps:
            import dataclasses

            target = dataclasses.replace(spec, max_episode_steps=limit)
    try:
        env = gym.make(target, **kwargs)
    except TdlabError as e:
        raise type(e)(f"{env_id}: {first_line(e)}") from e
    except TypeError as e:
        m = re.search(r"unexpected keyword argument '([^']+)'", str(e))
        if m is None:
            raise ConfigError(
                f"cannot make {env_id} with {kwargs_text(kwargs)}: {first_line(e)}"
            ) from e
        bad = m.group(1)
        accepted = [k for k in accepted_kwargs(env_id) if k != "render_mode"]
        takes = f"; it takes {', '.join(accepted)}" if accepted else ""
        raise ConfigError(
            f"{env_id} has no keyword argument {bad!r} (from --set env.{bad}=...){takes}."
            f"{suggest(bad, accepted)}"
        ) from e
    except gym.error.DependencyNotInstalled as e:
        raise MissingDependencyError(
            f"{env_id} needs a package that is not installed: {first_line(e).rstrip('.')}."
        ) from e
    except gym.error.Error as e:
        raise UnknownNameError(first_line(e)) from e
    except (ValueError, KeyError, AssertionError) as e:
        what = f"{type(e).__name__} {e}" if isinstance(e, KeyError) else first_line(e)
        raise ConfigError(f"cannot make {env_id} with {kwargs_text(kwargs)}: {what}.") from e
    except ModuleNotFoundError as e:
        raise UnknownNameError(
            f"cannot import the module of {env_id!r}: {str(e).rstrip('.')}."
        ) from e
    if randomize:
        from tdlab.envs.randomize import DomainRandomization

        env = DomainRandomization(env, dict(randomize), append_context=context)
    return env


def kwargs_text(kwargs: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in kwargs.items()) or "no kwargs"


def first_line(e: BaseException) -> str:
    """The first line of an exception's message (its type's name if it has none)."""
    text = str(e).strip().splitlines()
    return text[0] if text else type(e).__name__


def time_limit_of(env: Any) -> int | None:
    """The ``TimeLimit`` of a made env (its episodes' most steps), or None."""
    spec_limit = getattr(getattr(env, "spec", None), "max_episode_steps", None)
    e = env
    while e is not None:
        steps = getattr(e, "_max_episode_steps", None)
        if type(e).__name__ == "TimeLimit" and steps is not None:
            return int(steps)
        e = getattr(e, "env", None)
    return int(spec_limit) if spec_limit is not None else None
