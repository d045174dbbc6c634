"""Checking and converting numpy input before it reaches C.

The library is float32 and int32 inside.  Every array argument goes
through one of these: the shape is checked against what the call means (a
(3, 3, 2) array is not 6 rays), the dtype must be numeric of the right kind
(real numbers for coordinates, integers for indices; never bool, complex,
object or strings), float64 and integer coordinates are converted to
float32 (rounded to nearest), and the result is C-contiguous, so its
pointer can go straight to C.  Each refusal is a ValueError (DtypeError,
both a TypeError and a ValueError, for a wrong kind of dtype) that names
the argument, the shape or dtype expected and the one given.
"""
from typing import Any, Optional, Tuple

import numpy as np

FLOAT = np.float32


class DtypeError(TypeError, ValueError):
    """An array of a dtype the call does not take.  Both a TypeError (what
    the array checks raised first) and a ValueError (what a bad argument
    raises everywhere else), so either `except` catches it."""


def _name_dtype(a: np.ndarray) -> str:
    return "%s array of shape %s" % (a.dtype, a.shape)


def _asarray(x: Any, what: str) -> np.ndarray:
    try:
        a = np.asarray(x)
    except Exception as e:  # ragged lists and the like
        raise ValueError("%s: not a regular array (ragged or mixed sequence): %s"
                         % (what, e)) from None
    if a.dtype == object:
        raise ValueError("%s: expected numbers, got a ragged or non-numeric sequence" % what)
    return a


def real(x: Any, what: str) -> np.ndarray:
    """x as a float32 array of the same shape; refuses non-real dtypes."""
    a = _asarray(x, what)
    if a.dtype.kind not in "fiu":
        raise DtypeError("%s: expected real numbers (float or int), got dtype %s" % (what, a.dtype))
    return np.ascontiguousarray(a, dtype=FLOAT)


def vectors(x: Any, what: str, n: Optional[int] = None) -> np.ndarray:
    """A (..., 3) float32 array of 3-vectors (points, directions, colours).
    n, if given, is the exact number of vectors wanted ((n, 3))."""
    a = real(x, what)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError("%s: expected an array of 3-vectors, shape (..., 3), got shape %s"
                         % (what, a.shape))
    if n is not None and a.shape != (n, 3):
        raise ValueError("%s: expected shape (%d, 3), got %s" % (what, n, a.shape))
    return a


def points2d(x: Any, what: str) -> np.ndarray:
    """An (n, 3) float32 array (vertices, normals): exactly two dimensions."""
    a = real(x, what)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError("%s: expected shape (n, 3), got %s" % (what, a.shape))
    return a


def indices(x: Any, what: str, count: int, width: int = 3) -> np.ndarray:
    """An (m, width) int32 array of indices into `count` items (faces into
    vertices); every index must be in 0..count-1."""
    a = _asarray(x, what)
    if a.dtype.kind not in "iu":
        raise DtypeError("%s: expected an integer array, got dtype %s" % (what, a.dtype))
    if a.ndim != 2 or a.shape[1] != width:
        raise ValueError("%s: expected shape (m, %d), got %s" % (what, width, a.shape))
    if a.size and (a.min() < 0 or a.max() >= count):
        raise ValueError("%s: indices must be in 0..%d, got %d..%d"
                         % (what, count - 1, a.min(), a.max()))
    return np.ascontiguousarray(a, dtype=np.int32)


def ids(x: Any, what: str) -> np.ndarray:
    """A 1-d int32 array of object ids (a group's members) from integers
    only: a float id (1.7, or 2.0) would be truncated or guessed and a
    bool is not an id, so both raise DtypeError; an empty sequence gives
    an empty array (the call itself says what it thinks of that)."""
    if isinstance(x, (str, bytes)) or is_bool(x):
        raise DtypeError("%s: expected a sequence of integer ids, got %r" % (what, x))
    if isinstance(x, (list, tuple)):
        if not x:
            return np.zeros(0, dtype=np.int32)
        bad = [e for e in x if is_bool(e) or not isinstance(e, (int, np.integer))]
        if bad:
            raise DtypeError("%s: ids must be integers, got %r (%s)" % (what, bad[0], type(bad[0]).__name__))
    a = _asarray(x, what)
    if a.dtype.kind not in "iu":
        raise DtypeError("%s: ids must be integers, got dtype %s" % (what, a.dtype))
    if a.ndim != 1:
        raise ValueError("%s: expected a sequence of ids, shape (n,), got %s" % (what, a.shape))
    if a.size and (a.min() < -2 ** 31 or a.max() >= 2 ** 31):
        raise ValueError("%s: ids must fit in int32, got %d..%d" % (what, a.min(), a.max()))
    return np.ascontiguousarray(a, dtype=np.int32)


def is_bool(x: Any) -> bool:
    """True for Python and numpy bools (True is an int to Python, so a
    check for numbers lets it through)."""
    return isinstance(x, (bool, np.bool_))


def per_item(x: Any, what: str, n: int, dtype=FLOAT) -> np.ndarray:
    """A length-n array from a scalar (repeated) or a length-n sequence
    (radii, material ids)."""
    a = _asarray(x, what)
    if a.dtype.kind not in ("fiu" if dtype == FLOAT else "iu"):
        raise DtypeError("%s: expected %s, got dtype %s"
                        % (what, "real numbers" if dtype == FLOAT else "integers", a.dtype))
    if a.ndim == 0:
        return np.full(n, a, dtype=dtype)
    if a.shape != (n,):
        raise ValueError("%s: expected a scalar or shape (%d,), got %s" % (what, n, a.shape))
    return np.ascontiguousarray(a, dtype=dtype)


def rays(origins: Any, directions: Any) -> Tuple[np.ndarray, np.ndarray, Tuple[int, ...]]:
    """(origins, directions, batch shape): two (..., 3) arrays broadcast
    against each other (one origin for many directions is fine), flattened
    to (n, 3) float32."""
    o = vectors(origins, "origins")
    d = vectors(directions, "directions")
    try:
        shape = np.broadcast_shapes(o.shape, d.shape)
    except ValueError:
        raise ValueError("origins %s and directions %s do not broadcast to one batch of rays"
                         % (o.shape, d.shape)) from None
    o = np.ascontiguousarray(np.broadcast_to(o, shape)).reshape(-1, 3)
    d = np.ascontiguousarray(np.broadcast_to(d, shape)).reshape(-1, 3)
    return o, d, shape[:-1]


def image(x: Any, what: str = "image") -> np.ndarray:
    """An (H, W, 3) float32 linear image from (H, W, 3) or grey (H, W)
    real numbers.  uint8 is refused here: see image.py, which reads it as
    8-bit sRGB."""
    a = real(x, what)
    if a.ndim == 2:
        a = np.repeat(a[:, :, None], 3, axis=2)
    if a.ndim != 3 or a.shape[2] != 3:
        hint = " (drop alpha: img[..., :3])" if a.ndim == 3 and a.shape[2] == 4 else ""
        raise ValueError("%s: expected shape (H, W, 3) or (H, W), got %s%s" % (what, a.shape, hint))
    if a.shape[0] < 1 or a.shape[1] < 1:
        raise ValueError("%s: empty image, shape %s" % (what, a.shape))
    return np.ascontiguousarray(a)


def texture_pixels(x: Any, what: str = "add_texture: pixels") -> np.ndarray:
    """An (H, W, C) texture array, C in 1..4, of one of the two formats the
    library reads: uint8 (8-bit codes) or float32 (linear); float64 is
    converted to float32.  Every other dtype is refused rather than
    guessed at: uint16 or int codes have no known scale (65535? 4095?),
    bool, complex, object and strings are not pixel values."""
    a = _asarray(x, what)
    if a.dtype == np.float64:
        a = a.astype(FLOAT)
    elif a.dtype not in (np.uint8, FLOAT):
        raise DtypeError("%s: dtype %s is not accepted; expected uint8 (8-bit codes), float32 "
                         "(linear) or float64 (converted to float32)%s"
                         % (what, a.dtype, " -- scale integer codes yourself, e.g. "
                            "(a / 65535).astype(np.float32)" if a.dtype.kind in "iu" else ""))
    if a.ndim == 2:
        a = a[:, :, None]
    if a.ndim != 3:
        raise ValueError("%s: expected shape (H, W) or (H, W, C), got %s" % (what, a.shape))
    return np.ascontiguousarray(a)
