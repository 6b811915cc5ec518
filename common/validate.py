"""Validation of user input at the boundary, in one message style (meshio's): every failure is a ``ValueError``
that names the parameter, states what is allowed and shows what was given::

    lam: expected a number > 0, got -1.0
    scene.toml: [fe]: key 'order': expected an integer in [1, 8], got 9

:func:`expected` makes that message; the checks below use it and return the converted value.
"""
from __future__ import annotations

import math

import numpy as np


def expected(name: str, allowed: str, got) -> ValueError:
    """The error ``"{name}: expected {allowed}, got {got!r}"`` (raise it)."""
    return ValueError(f"{name}: expected {allowed}, got {got!r}")


def _is_real(value) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float, np.integer, np.floating))


def real(name: str, value, *, allow_inf: bool = False) -> float:
    """A real number (``bool`` excluded), finite unless ``allow_inf``."""
    allowed = "a number (inf allowed)" if allow_inf else "a finite number"
    if not _is_real(value):
        raise expected(name, allowed, value)
    v = float(value)
    if math.isnan(v) or (math.isinf(v) and not allow_inf):
        raise expected(name, allowed, value)
    return v


def positive(name: str, value, *, allow_inf: bool = False) -> float:
    """A finite (or, with ``allow_inf``, infinite) strictly positive number."""
    v = real(name, value, allow_inf=allow_inf)
    if not v > 0:
        raise expected(name, "a number > 0" + (" (inf allowed)" if allow_inf else ""), value)
    return v


def interval(lo: float, hi: float, lo_open: bool = False, hi_open: bool = False) -> str:
    """``"(0, 1]"``-style text of an interval."""
    return f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


def number(name: str, value, lo: float = -math.inf, hi: float = math.inf, *, lo_open: bool = False,
           hi_open: bool = False) -> float:
    """A finite number in the interval from ``lo`` to ``hi`` (ends included unless ``lo_open`` / ``hi_open``)."""
    allowed = f"a finite number in {interval(lo, hi, lo_open, hi_open)}"
    if not _is_real(value) or not math.isfinite(float(value)):
        raise expected(name, allowed, value)
    v = float(value)
    if v < lo or v > hi or (lo_open and v == lo) or (hi_open and v == hi):
        raise expected(name, allowed, value)
    return v


def count(name: str, value, minimum: int, maximum: int | None = None) -> int:
    """An integer ``>= minimum`` (and ``<= maximum`` if given); ``bool`` and floats are refused."""
    allowed = f"an integer >= {minimum}" if maximum is None else f"an integer in [{minimum}, {maximum}]"
    if (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum
            or (maximum is not None and value > maximum)):
        raise expected(name, allowed, value)
    return int(value)


def flag(name: str, value) -> bool:
    """A boolean (TOML ``true`` / ``false``)."""
    if not isinstance(value, bool):
        raise expected(name, "true or false", value)
    return value


def one_of(name: str, value, allowed) -> str:
    """One of the names in ``allowed``."""
    if value not in allowed:
        raise expected(name, "one of " + ", ".join(map(str, allowed)), value)
    return value


def canting_angle(value) -> float:
    """theta0 in (0, pi/2], radians."""
    v = real("theta0", value)
    if not 0.0 < v <= math.pi / 2:
        raise ValueError(f"theta0: expected radians in (0, pi/2] (the chord angle of the seta from the surface), "
                         f"got {value!r} rad ({math.degrees(v):.6g} deg)")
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
            raise expected(name, "real numbers or arrays of them", value) from None
    try:
        ft, fn = np.broadcast_arrays(*arrays)
    except ValueError as exc:
        raise ValueError(
            f"f_t with shape {np.shape(f_t)} and f_n with shape {np.shape(f_n)} do not broadcast"
        ) from exc
    for name, arr in (("f_t", ft), ("f_n", fn)):
        if not np.all(np.isfinite(arr)):
            bad = arr[~np.isfinite(arr)].ravel()[0]
            raise ValueError(f"{name}: expected finite numbers, got an entry {bad!r}")
    return ft, fn
