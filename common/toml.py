"""Scene files: reading TOML and typed values from its tables.

Every error is a ``ValueError`` that names where the value came from (``"scene.toml: [fe]"``), the key, the
value and what is allowed, so that a user can find the line to fix.
"""
from __future__ import annotations

import math
from typing import Any


def is_number(v: Any) -> bool:
    """True for an int or float that is not a bool (TOML's numbers)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_keys(table: Any, allowed: set, where: str) -> dict:
    """``table`` itself, after checking that it is a table with no key outside ``allowed``."""
    if not isinstance(table, dict):
        raise ValueError(f"{where}: must be a table, got {type(table).__name__}")
    extra = sorted(set(table) - allowed)
    if extra:
        raise ValueError(f"{where}: unknown key(s) {', '.join(map(repr, extra))}; allowed: {', '.join(sorted(allowed))}")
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
    if integer and not (isinstance(v, int) and not isinstance(v, bool)):
        raise ValueError(f"{where}: key {key!r} = {v!r}: must be an integer")
    if not is_number(v) or not math.isfinite(v):
        raise ValueError(f"{where}: key {key!r} = {v!r}: must be a finite number")
    if v < lo or v > hi or (lo_open and v == lo):
        raise ValueError(f"{where}: key {key!r} = {v!r}: must be in {'(' if lo_open else '['}{lo:g}, {hi:g}]")
    return int(v) if integer else float(v)


def get_pair(table: dict, key: str, where: str, default, *, integer=False) -> tuple:
    """``table[key]`` as a tuple of two numbers (integers with ``integer``), or ``default`` if absent."""
    if key not in table:
        return default
    v = table[key]
    ok = isinstance(v, list) and len(v) == 2 and all(
        (isinstance(x, int) and not isinstance(x, bool)) if integer else is_number(x) for x in v)
    if not ok:
        kind = "integers" if integer else "numbers"
        raise ValueError(f"{where}: key {key!r} = {v!r}: must be a list of two {kind}")
    return tuple(int(x) if integer else float(x) for x in v)


def get_names(table: dict, key: str, where: str, allowed: tuple, default: tuple) -> tuple:
    """``table[key]`` as a tuple of distinct names from ``allowed`` (first occurrence kept), or ``default``."""
    if key not in table:
        return default
    v = table[key]
    if not (isinstance(v, list) and all(isinstance(x, str) for x in v)):
        raise ValueError(f"{where}: key {key!r} = {v!r}: must be a list of strings from {', '.join(allowed)}")
    bad = [x for x in v if x not in allowed]
    if bad:
        raise ValueError(f"{where}: key {key!r}: unknown value(s) {', '.join(map(repr, bad))}; allowed: "
                         f"{', '.join(allowed)}")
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
