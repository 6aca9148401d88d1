"""Checkpoints: an agent's ``state_dict`` as one numpy ``.npz`` file that loads without pickle.

Format (``format = "tdlab-checkpoint"``, ``version = 1``):

* every numpy array (and numpy scalar) of the state is stored as its own
  member ``a0``, ``a1``, ... of the ``.npz``;
* the member ``__meta__`` is a ``uint8`` array holding UTF-8 JSON::

      {"format": "tdlab-checkpoint", "version": 1, "sha256": "...",
       "body": {"state": <the state tree>, "meta": <the harness's own state>}}

  where the state tree is the state_dict with each array replaced by
  ``{"__array__": i}`` (``{"__scalar__": i}`` for a numpy scalar), tuples as
  ``{"__tuple__": [...]}`` and dicts with non-string keys as
  ``{"__items__": [[key, value], ...]}``. Python ints of any size (RNG states),
  floats (``NaN`` and ``Infinity`` included), strings, bools and None are JSON.
* ``sha256`` covers the body's canonical JSON and every array's name, dtype,
  shape and bytes, so a flipped byte anywhere is caught even where the zip
  CRC would not be checked.

Loading uses ``np.load(allow_pickle=False)`` only: no code runs. A truncated,
tampered or foreign file raises :class:`CheckpointError`, one sentence naming
the file.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from tdlab.errors import ConfigError
from tdlab.run.files import atomic_write_bytes

FORMAT = "tdlab-checkpoint"
VERSION = 1
_META = "__meta__"
_TAGS = ("__array__", "__scalar__", "__tuple__", "__items__")


class CheckpointError(ConfigError):
    """A checkpoint file is missing, truncated, tampered with or not a tdlab checkpoint."""


# ---------------------------------------------------------------------- encoding
def _encode(x: Any, arrays: list[np.ndarray], path: str) -> Any:
    if isinstance(x, np.ndarray):
        if x.dtype.hasobject:
            raise ConfigError(
                f"cannot checkpoint {path}: an array of Python objects cannot be stored without pickle."
            )
        arrays.append(np.ascontiguousarray(x))
        return {"__array__": len(arrays) - 1}
    if isinstance(x, np.generic):
        arrays.append(np.asarray(x))
        return {"__scalar__": len(arrays) - 1}
    if isinstance(x, bool) or x is None or isinstance(x, (int, float, str)):
        return x
    if isinstance(x, dict):
        if all(isinstance(k, str) and k not in _TAGS for k in x):
            return {k: _encode(v, arrays, f"{path}.{k}") for k, v in x.items()}
        return {
            "__items__": [
                [_encode(k, arrays, path), _encode(v, arrays, f"{path}[{k!r}]")]
                for k, v in x.items()
            ]
        }
    if isinstance(x, tuple):
        return {"__tuple__": [_encode(v, arrays, f"{path}[{i}]") for i, v in enumerate(x)]}
    if isinstance(x, list):
        return [_encode(v, arrays, f"{path}[{i}]") for i, v in enumerate(x)]
    raise ConfigError(
        f"cannot checkpoint {path}: values of type {type(x).__name__} have no safe file format."
    )


def _decode(x: Any, arrays: dict[str, np.ndarray]) -> Any:
    if isinstance(x, list):
        return [_decode(v, arrays) for v in x]
    if not isinstance(x, dict):
        return x
    if len(x) == 1:
        ((key, value),) = x.items()
        if key == "__array__":
            return arrays[f"a{int(value)}"]
        if key == "__scalar__":
            return arrays[f"a{int(value)}"][()]
        if key == "__tuple__":
            return tuple(_decode(v, arrays) for v in value)
        if key == "__items__":
            return {_decode(k, arrays): _decode(v, arrays) for k, v in value}
    return {k: _decode(v, arrays) for k, v in x.items()}


def _digest(body_json: bytes, arrays: list[np.ndarray]) -> str:
    h = hashlib.sha256()
    h.update(body_json)
    for i, a in enumerate(arrays):
        h.update(f"\na{i}:{a.dtype.str}:{a.shape}\n".encode())
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def _canonical(body: Any) -> bytes:
    return json.dumps(body, sort_keys=True, separators=(",", ":")).encode("utf-8")


# ---------------------------------------------------------------------- save / load
def checkpoint_bytes(state: dict[str, Any], meta: dict[str, Any] | None = None) -> bytes:
    """The ``.npz`` bytes of a checkpoint of ``state`` (an agent's state_dict) and ``meta``."""
    arrays: list[np.ndarray] = []
    body = {"state": _encode(state, arrays, "state"), "meta": _encode(meta or {}, arrays, "meta")}
    body_json = _canonical(body)
    head = {"format": FORMAT, "version": VERSION, "sha256": _digest(body_json, arrays)}
    text = json.dumps({**head, "body": body}).encode("utf-8")
    buf = io.BytesIO()
    members = {f"a{i}": a for i, a in enumerate(arrays)}
    members[_META] = np.frombuffer(text, dtype=np.uint8)
    # numpy's default, spelled out so mypy sees **members cannot fill it (nothing is
    # pickled: _encode refuses object arrays).
    np.savez(buf, allow_pickle=True, **members)
    return buf.getvalue()


def save_checkpoint(
    path: str | os.PathLike[str], state: dict[str, Any], meta: dict[str, Any] | None = None
) -> Path:
    """Write a checkpoint atomically (temp file in the same folder, fsync, rename, fsync folder)."""
    return atomic_write_bytes(path, checkpoint_bytes(state, meta))


def load_checkpoint(path: str | os.PathLike[str]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Read a checkpoint: ``(state, meta)``; never unpickles.

    Raises:
        CheckpointError: if the file is missing, truncated, changed or not a tdlab checkpoint.
    """
    p = Path(path)
    if not p.is_file():
        raise CheckpointError(f"checkpoint {p} does not exist.")

    def damaged(reason: str) -> CheckpointError:
        return CheckpointError(
            f"checkpoint {p} is damaged or not a tdlab checkpoint ({reason.rstrip('.')}); "
            "resume from another checkpoint or start the run again."
        )

    try:
        with open(p, "rb") as f:
            if f.read(4) != b"PK\x03\x04":
                raise damaged("it is not an .npz archive")
        with np.load(p, allow_pickle=False) as z:
            names = set(z.files)
            if _META not in names:
                raise damaged(f"it has no {_META} entry")
            raw = z[_META]
            if raw.dtype != np.uint8 or raw.ndim != 1:
                raise damaged(f"its {_META} entry is not UTF-8 bytes")
            doc = json.loads(raw.tobytes().decode("utf-8"))
            if not isinstance(doc, dict) or doc.get("format") != FORMAT:
                raise damaged(f"its metadata is not a {FORMAT}")
            if doc.get("version") != VERSION:
                raise CheckpointError(
                    f"checkpoint {p} has format version {doc.get('version')!r}; this tdlab reads "
                    f"version {VERSION}."
                )
            expected = {f"a{i}" for i in range(len(names) - 1)}
            if names - {_META} != expected:
                raise damaged(f"its array entries are not a0..a{len(names) - 2}")
            ordered = [z[f"a{i}"] for i in range(len(expected))]
    except CheckpointError:
        raise
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile, UnicodeDecodeError) as e:
        reason = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise damaged(reason) from e
    body: Any = doc.get("body")  # untrusted JSON; a malformed tree is caught below
    if _digest(_canonical(body), ordered) != doc.get("sha256"):
        raise CheckpointError(
            f"checkpoint {p} fails its SHA-256 check: it was changed or damaged after it was "
            "written; resume from another checkpoint or start the run again."
        )
    arrays = {f"a{i}": a for i, a in enumerate(ordered)}
    try:
        return _decode(body["state"], arrays), _decode(body["meta"], arrays)
    except (KeyError, TypeError, ValueError) as e:
        raise damaged("its state tree is malformed") from e
