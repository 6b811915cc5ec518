"""Scene files: reading TOML and typed values from its tables.

Every error is a ``ValueError`` that names where the value came from (``"scene.toml: [fe]"``) and the key, then
says what is allowed and what was given, in :mod:`common.validate`'s words
(``scene.toml: [fe]: key 'order': expected an integer in [1, 8], got 9``), so that a user can find the line to fix.
"""
from __future__ import annotations

import math
from typing import Any

from .validate import expected, interval


def is_number(v: Any) -> bool:
    """True for an int or float that is not a bool (TOML's numbers)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_keys(table: Any, allowed: set, where: str) -> dict:
    """``table`` itself, after checking that it is a table with no key outside ``allowed``."""
    if not isinstance(table, dict):
        raise ValueError(f"{where}: expected a table, got {type(table).__name__}")
    extra = sorted(set(table) - allowed)
    if extra:
        raise ValueError(f"{where}: expected keys from {', '.join(sorted(allowed))}; got unknown key(s) "
                         f"{', '.join(map(repr, extra))}")
    return table


def require(table: dict, keys, where: str) -> None:
    """Raise naming every key of ``keys`` missing from ``table``."""
    missing = [k for k in keys if k not in table]
    if missing:
        raise ValueError(f"{where}: missing required key(s) {', '.join(repr(k) for k in missing)}")


def get_number(table: dict, key: str, where: str, default=None, *, lo=-math.inf, hi=math.inf,
               integer: bool = False, lo_open: bool = False):
    """``table[key]`` as a number in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``), or ``default`` if absent.

    Raises ``ValueError`` naming ``where`` (file and table), the key, the value and the allowed range.
    """
    if key not in table:
        if default is None:
            raise ValueError(f"{where}: missing required key {key!r}")
        return default
    v = table[key]
    allowed = f"{'an integer' if integer else 'a finite number'} in {interval(lo, hi, lo_open)}"
    if integer and not (isinstance(v, int) and not isinstance(v, bool)):
        raise expected(f"{where}: key {key!r}", allowed, v)
    if not is_number(v) or not math.isfinite(v) or v < lo or v > hi or (lo_open and v == lo):
        raise expected(f"{where}: key {key!r}", allowed, v)
    return int(v) if integer else float(v)


def get_pair(table: dict, key: str, where: str, default, *, integer=False) -> tuple:
    """``table[key]`` as a tuple of two numbers (integers with ``integer``), or ``default`` if absent."""
    if key not in table:
        return default
    v = table[key]
    ok = isinstance(v, list) and len(v) == 2 and all(
        (isinstance(x, int) and not isinstance(x, bool)) if integer else is_number(x) for x in v)
    if not ok:
        raise expected(f"{where}: key {key!r}", f"a list of two {'integers' if integer else 'numbers'}", v)
    return tuple(int(x) if integer else float(x) for x in v)


def get_names(table: dict, key: str, where: str, allowed: tuple, default: tuple) -> tuple:
    """``table[key]`` as a tuple of distinct names from ``allowed`` (first occurrence kept), or ``default``."""
    if key not in table:
        return default
    v = table[key]
    if not (isinstance(v, list) and all(isinstance(x, str) for x in v)):
        raise expected(f"{where}: key {key!r}", f"a list of names from {', '.join(allowed)}", v)
    bad = [x for x in v if x not in allowed]
    if bad:
        raise ValueError(f"{where}: key {key!r}: expected names from {', '.join(allowed)}; got unknown value(s) "
                         f"{', '.join(map(repr, bad))}")
    return tuple(dict.fromkeys(v))


def _tomllib():
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10: the tomli backport (a dependency in pyproject.toml)
        import tomli as tomllib
    return tomllib


def loads_toml(text: str, source: str) -> dict:
    """Parse scene TOML text; a syntax error is a ``ValueError`` naming ``source``."""
    tomllib = _tomllib()
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{source}: not valid TOML: {exc}") from exc


def read_toml(path) -> dict:
    """Read a scene TOML file; a missing file, a folder or a syntax error is a ``ValueError`` naming it."""
    source = str(path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except FileNotFoundError as exc:
        raise ValueError(f"scene file {source!r} not found") from exc
    except IsADirectoryError as exc:
        raise ValueError(f"scene file {source!r} is a directory") from exc
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{source}: not UTF-8 text: {exc}") from exc
    return loads_toml(text, source)
