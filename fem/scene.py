"""Parse the ``[seta]`` and ``[contact]`` tables of a scene file (issue 3, item 9).

Degrees in TOML (``*_deg`` keys), radians in the dataclasses.  Every error names the key and
the source (file name) so that a user can find the line to fix.
"""
from __future__ import annotations

import math
from typing import Any

from .seta import SECTIONS, SHAPES, Contact, Seta

_SETA_KEYS = {
    "shape", "length", "arc_angle_deg", "chord_angle_deg", "points", "section", "diameter",
    "depth", "height", "modulus", "poisson", "shear_coefficient",
}
_CONTACT_KEYS = {"sigma_ad", "pad_width", "pad_depth"}


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _number(table: dict, key: str, where: str) -> float:
    v = table[key]
    if not _is_number(v):
        raise ValueError(f"{where}: key {key!r} = {v!r}: must be a number")
    return float(v)


def _profile(table: dict, key: str, where: str):
    v = table[key]
    if _is_number(v):
        return float(v)
    if isinstance(v, list) and len(v) == 2 and all(_is_number(x) for x in v):
        return (float(v[0]), float(v[1]))
    raise ValueError(f"{where}: key {key!r} = {v!r}: must be a number or [root, tip] (two numbers)")


def _require(table: dict, keys, where: str) -> None:
    missing = [k for k in keys if k not in table]
    if missing:
        raise ValueError(f"{where}: missing required key(s) {', '.join(repr(k) for k in missing)}")


def _unknown(table: dict, allowed: set, where: str) -> None:
    extra = sorted(set(table) - allowed)
    if extra:
        raise ValueError(
            f"{where}: unknown key(s) {', '.join(repr(k) for k in extra)}; allowed: {', '.join(sorted(allowed))}"
        )


def seta_from_table(table: dict, source: str) -> Seta:
    """Build a :class:`~fem.seta.Seta` from a scene's ``[seta]`` table.

    Parameters
    ----------
    table : dict
        The parsed TOML table (``arc_angle_deg`` and ``chord_angle_deg`` in degrees).
    source : str
        Where the table came from (file name), quoted in error messages.

    Raises
    ------
    ValueError
        Unknown keys, wrong types, missing required values or values out of range, naming the key and source.
    """
    where = f"{source}: [seta]"
    if not isinstance(table, dict):
        raise ValueError(f"{where}: must be a table, got {type(table).__name__}")
    _unknown(table, _SETA_KEYS, where)
    _require(table, ("shape", "length", "chord_angle_deg", "section", "modulus", "poisson"), where)
    shape, section = table["shape"], table["section"]
    if shape not in SHAPES:
        raise ValueError(f"{where}: key 'shape' = {shape!r}: must be one of {', '.join(SHAPES)}")
    if section not in SECTIONS:
        raise ValueError(f"{where}: key 'section' = {section!r}: must be one of {', '.join(SECTIONS)}")
    kw: dict[str, Any] = dict(
        shape=shape,
        section=section,
        length=_number(table, "length", where),
        chord_angle=math.radians(_number(table, "chord_angle_deg", where)),
        modulus=_profile(table, "modulus", where),
        poisson=_number(table, "poisson", where),
    )
    if shape == "arc":
        _require(table, ("arc_angle_deg",), where)
        kw["arc_angle"] = math.radians(_number(table, "arc_angle_deg", where))
    elif "arc_angle_deg" in table:
        raise ValueError(f"{where}: key 'arc_angle_deg' is only allowed with shape = \"arc\" (shape = {shape!r})")
    if shape == "points":
        _require(table, ("points",), where)
        pts = table["points"]
        if not (isinstance(pts, list) and all(isinstance(p, list) and len(p) == 2 and all(map(_is_number, p)) for p in pts)):
            raise ValueError(f"{where}: key 'points' must be a list of [x, y] number pairs")
        kw["points"] = tuple((float(p[0]), float(p[1])) for p in pts)
    elif "points" in table:
        raise ValueError(f"{where}: key 'points' is only allowed with shape = \"points\" (shape = {shape!r})")
    if section == "circle":
        _require(table, ("diameter",), where)
        for k in ("depth", "height"):
            if k in table:
                raise ValueError(f"{where}: key {k!r} is only allowed with section = \"rectangle\"")
        kw["diameter"] = _profile(table, "diameter", where)
    else:
        _require(table, ("depth", "height"), where)
        if "diameter" in table:
            raise ValueError(f"{where}: key 'diameter' is only allowed with section = \"circle\"")
        kw["depth"] = _profile(table, "depth", where)
        kw["height"] = _profile(table, "height", where)
        kw["diameter"] = None
    if "shear_coefficient" in table:
        kw["shear_coefficient"] = _number(table, "shear_coefficient", where)
    try:
        return Seta(**kw)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from exc


def contact_from_table(table: dict, source: str) -> Contact:
    """Build a :class:`~fem.seta.Contact` from a scene's ``[contact]`` table (all three keys required)."""
    where = f"{source}: [contact]"
    if not isinstance(table, dict):
        raise ValueError(f"{where}: must be a table, got {type(table).__name__}")
    _unknown(table, _CONTACT_KEYS, where)
    _require(table, ("sigma_ad", "pad_width", "pad_depth"), where)
    kw = {k: _number(table, k, where) for k in ("sigma_ad", "pad_width", "pad_depth")}
    try:
        return Contact(**kw)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from exc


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


def load_scene_tables(path, *, require_contact: bool = True) -> tuple[Seta, Contact | None]:
    """Read a scene TOML file and return its ``(Seta, Contact)``; other tables are ignored.

    ``require_contact=False`` returns ``None`` for a missing ``[contact]`` table (``seta solve`` needs none).
    """
    source = str(path)
    data = read_toml(path)
    if "seta" not in data:
        raise ValueError(f"{source}: no [seta] table")
    seta = seta_from_table(data["seta"], source)
    if "contact" not in data:
        if require_contact:
            raise ValueError(f"{source}: no [contact] table")
        return seta, None
    return seta, contact_from_table(data["contact"], source)
