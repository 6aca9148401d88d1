"""NumPy's PCG64 stream and its draws in compiled code, on a copy of a Generator's state.

The kernels of the tabular engine and of the bandits draw from NumPy's own
``PCG64`` stream (O'Neill 2014, the XSL-RR 128/64 variant NumPy's
``default_rng`` uses), re-implemented here on a ``uint64[6]`` copy of the
generator's state ``[state_hi, state_lo, inc_hi, inc_lo, has_uint32,
uinteger]`` (:func:`rng_state`), with NumPy's algorithms for ``random()``
(53-bit doubles), ``integers(0, n)`` (Lemire's bounded 32-bit draw, Lemire
2019, with PCG64's buffered 32-bit half) and ``standard_normal()`` (its
256-layer ziggurat). So compiled code draws exactly the numbers the Generator
calls would, in the same order; the state goes back into the
``np.random.Generator`` afterwards (:func:`set_rng_state`), and checkpoints
keep holding ordinary Generator states. numba's own Generator support calls
through the bit generator for every draw; these inline into the kernels.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from numba.np.random import _constants as _zc

from tdlab import numba_cache
from tdlab.errors import ConfigError

# Before the kernels below are defined: stamp the compiled code's cache (see numba_cache).
numba_cache.install()

_M32 = np.uint64(0xFFFFFFFF)
_MUL_HI = np.uint64(0x2360ED051FC65DA4)
_MUL_LO = np.uint64(0x4385DF649FCCF645)
_U32 = np.uint64(32)
_U11 = np.uint64(11)
_U58 = np.uint64(58)
_U63 = np.uint64(63)
_ONE = np.uint64(1)
_ZERO = np.uint64(0)
_TWO53 = 1.0 / 9007199254740992.0
_U8 = np.uint64(8)
_U255 = np.uint64(255)
_M52 = np.uint64(0x000FFFFFFFFFFFFF)
# NumPy's ziggurat tables for the standard normal (numba keeps a copy for its Generator support).
_KI = np.asarray(_zc.ki_double, dtype=np.uint64)
_WI = np.asarray(_zc.wi_double, dtype=np.float64)
_FI = np.asarray(_zc.fi_double, dtype=np.float64)
_NOR_R = float(_zc.ziggurat_nor_r)
_NOR_INV_R = float(_zc.ziggurat_nor_inv_r)


# ---------------------------------------------------------------------- RNG state <-> Generator
def rng_state(gen: np.random.Generator) -> np.ndarray:
    """The ``uint64[6]`` kernel copy of a PCG64 Generator's state."""
    st = gen.bit_generator.state
    if st.get("bit_generator") != "PCG64":
        raise ConfigError(
            f"the tabular kernels draw from a PCG64 generator, got {st.get('bit_generator')!r}."
        )
    s, inc = int(st["state"]["state"]), int(st["state"]["inc"])
    m = (1 << 64) - 1
    return np.array(
        [s >> 64, s & m, inc >> 64, inc & m, int(st["has_uint32"]), int(st["uinteger"])],
        dtype=np.uint64,
    )


def set_rng_state(gen: np.random.Generator, arr: np.ndarray) -> None:
    """Write a kernel state (from :func:`rng_state`, advanced by kernels) back into ``gen``."""
    v = [int(x) for x in arr]
    gen.bit_generator.state = {
        "bit_generator": "PCG64",
        "state": {"state": (v[0] << 64) | v[1], "inc": (v[2] << 64) | v[3]},
        "has_uint32": v[4],
        "uinteger": v[5],
    }


# ---------------------------------------------------------------------- PCG64
@njit(cache=True)
def _mulhi(a: Any, b: Any) -> Any:
    # High 64 bits of the 128-bit product a*b, by 32-bit halves.
    a_lo, a_hi = a & _M32, a >> _U32
    b_lo, b_hi = b & _M32, b >> _U32
    t = a_lo * b_lo
    k = t >> _U32
    t = a_hi * b_lo + k
    w1, w2 = t & _M32, t >> _U32
    t = a_lo * b_hi + w1
    return a_hi * b_hi + w2 + (t >> _U32)


@njit(cache=True)
def next_uint64(st: np.ndarray) -> Any:
    """Advance the PCG64 state (128-bit LCG) and return its XSL-RR output."""
    hi, lo = st[0], st[1]
    new_lo = lo * _MUL_LO
    new_hi = _mulhi(lo, _MUL_LO) + hi * _MUL_LO + lo * _MUL_HI
    lo2 = new_lo + st[3]
    carry = _ONE if lo2 < new_lo else _ZERO
    hi2 = new_hi + st[2] + carry
    st[0], st[1] = hi2, lo2
    x = hi2 ^ lo2
    rot = hi2 >> _U58
    return (x >> rot) | (x << ((_ZERO - rot) & _U63))


@njit(cache=True)
def random(st: np.ndarray) -> float:
    """A double in [0, 1), as NumPy's ``Generator.random()``."""
    return float(next_uint64(st) >> _U11) * _TWO53


@njit(cache=True)
def _next_uint32(st: np.ndarray) -> Any:
    # PCG64 hands out the two halves of one 64-bit draw (NumPy's has_uint32 buffer).
    if st[4] != _ZERO:
        st[4] = _ZERO
        return st[5]
    nxt = next_uint64(st)
    st[4] = _ONE
    st[5] = nxt >> _U32
    return nxt & _M32


@njit(cache=True)
def integers(st: np.ndarray, n: int) -> int:
    """A uniform integer in [0, n), as NumPy's ``Generator.integers(0, n)`` for n <= 2**32."""
    rng = np.uint64(n - 1)
    if rng == _ZERO:
        return np.int64(0)
    excl = rng + _ONE
    m = _next_uint32(st) * excl
    leftover = m & _M32
    if leftover < excl:
        threshold = (_M32 - rng) % excl
        while leftover < threshold:
            m = _next_uint32(st) * excl
            leftover = m & _M32
    return np.int64(m >> _U32)


@njit(cache=True, inline="always")
def normal(st: np.ndarray) -> float:
    """A standard normal draw, as NumPy's ``Generator.standard_normal()`` (its ziggurat).

    The 256-layer ziggurat of NumPy's ``random_standard_normal`` (Marsaglia &
    Tsang 2000, with NumPy's tables, which numba ships for its own Generator
    support): one 64-bit draw gives the layer (8 bits), the sign (1) and a
    52-bit magnitude, accepted at once 99.3% of the time; the tail (layer 0)
    and the wedges draw doubles as NumPy does. One exit (breaks, not returns
    inside the loops): numba inlines this function, and its IR checks object
    to returns inside inlined loops.
    """
    x = 0.0
    while True:
        r = next_uint64(st)
        idx = r & _U255
        r >>= _U8
        rabs = (r >> _ONE) & _M52
        x = float(rabs) * _WI[idx]
        if (r & _ONE) != _ZERO:
            x = -x
        if rabs < _KI[idx]:
            break
        if idx == _ZERO:
            xx = 0.0
            while True:
                xx = -_NOR_INV_R * np.log1p(-random(st))
                yy = -np.log1p(-random(st))
                if yy + yy > xx * xx:
                    break
            x = -(_NOR_R + xx) if (rabs >> _U8) & _ONE else _NOR_R + xx
            break
        if (_FI[idx - 1] - _FI[idx]) * random(st) + _FI[idx] < np.exp(-0.5 * x * x):
            break
    return x
