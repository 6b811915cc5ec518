"""Validation of user input at the boundary: every failure is a ``ValueError`` that names the
parameter, shows the value and states what is allowed."""
from __future__ import annotations

import math

import numpy as np


def positive(name: str, value, *, allow_inf: bool = False) -> float:
    """A finite (or, with ``allow_inf``, infinite) strictly positive number."""
    v = real(name, value, allow_inf=allow_inf)
    if not v > 0:
        raise ValueError(f"{name} = {value!r}, but it must be > 0")
    return v


def real(name: str, value, *, allow_inf: bool = False) -> float:
    """A real number (``bool`` excluded), finite unless ``allow_inf``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} = {value!r}, but it must be a real number")
    v = float(value)
    if math.isnan(v) or (math.isinf(v) and not allow_inf):
        allowed = "a number (inf allowed)" if allow_inf else "a finite number"
        raise ValueError(f"{name} = {value!r}, but it must be {allowed}")
    return v


def canting_angle(value) -> float:
    """theta0 in (0, pi/2], radians."""
    v = real("theta0", value)
    if not 0.0 < v <= math.pi / 2:
        raise ValueError(
            f"theta0 = {value!r} rad ({math.degrees(v):.6g} deg), but it must lie in (0, pi/2] "
            "(radians; the chord angle of the seta from the surface)"
        )
    return v


def loads(f_t, f_n) -> tuple[np.ndarray, np.ndarray]:
    """Broadcast two load arrays and reject NaN or infinite entries."""
    arrays = []
    for name, value in (("f_t", f_t), ("f_n", f_n)):
        try:
            a = np.asarray(value)
            if a.dtype.kind not in "biuf":
                raise TypeError
            arrays.append(a.astype(float))
        except (TypeError, ValueError):
            raise ValueError(f"{name} = {value!r}, but loads must be real numbers or arrays of them") from None
    try:
        ft, fn = np.broadcast_arrays(*arrays)
    except ValueError as exc:
        raise ValueError(
            f"f_t with shape {np.shape(f_t)} and f_n with shape {np.shape(f_n)} do not broadcast"
        ) from exc
    for name, arr in (("f_t", ft), ("f_n", fn)):
        if not np.all(np.isfinite(arr)):
            bad = arr[~np.isfinite(arr)].ravel()[0]
            raise ValueError(f"{name} contains {bad!r}, but loads must be finite numbers")
    return ft, fn


def count(name: str, value, minimum: int) -> int:
    """An integer >= minimum."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name} = {value!r}, but it must be an integer >= {minimum}")
    return int(value)
