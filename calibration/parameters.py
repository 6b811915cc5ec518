"""The seta and pad parameters that a sweep (:mod:`calibration.sweep`) or a design (:mod:`calibration.design`)
varies: each name with its meaning, unit, allowed range and the changed copy of ``(seta, contact)`` it makes.

The copies themselves are the seta's (``Seta.with_taper()`` and its kin) or ``dataclasses.replace``; this table
only names them for the scene files.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Callable

from common import validate

_rep = dataclasses.replace


def _arc_angle(seta, contact, value):
    if seta.shape != "arc":
        raise ValueError(f"arc_angle_deg: expected shape = \"arc\", got shape = {seta.shape!r}")
    return _rep(seta, arc_angle=math.radians(value)), contact


@dataclass(frozen=True)
class Parameter:
    """One varied parameter: ``changed(seta, contact, value) -> (seta, contact)``."""

    meaning: str
    unit: str
    bounds: tuple
    changed: Callable = dataclasses.field(repr=False)


#: varied parameter -> its meaning, unit, allowed range and copy
PARAMETERS = {
    "length": Parameter("seta arc length", "m", (1e-7, 1e-2), lambda s, c, v: (_rep(s, length=v), c)),
    "arc_angle_deg": Parameter("tangent turn root -> tip", "deg", (-300.0, 300.0), _arc_angle),
    "theta0_deg": Parameter("canting (chord) angle theta0", "deg", (1.0, 90.0),
                            lambda s, c, v: (_rep(s, chord_angle=math.radians(v)), c)),
    "taper": Parameter("tip / root diameter (root diameter held)", "-", (0.05, 20.0),
                       lambda s, c, v: (s.with_taper(v), c)),
    "diameter": Parameter("root diameter (taper held)", "m", (1e-8, 1e-3),
                          lambda s, c, v: (s.with_root_diameter(v), c)),
    "modulus": Parameter("root modulus (modulus ratio held)", "Pa", (1e5, 1e12),
                         lambda s, c, v: (s.with_root_modulus(v), c)),
    "modulus_ratio": Parameter("tip / root modulus (modulus gradient; root modulus held)", "-", (0.01, 100.0),
                               lambda s, c, v: (s.with_modulus_ratio(v), c)),
    "pad_width": Parameter("pad width w", "m", (1e-8, 1e-3), lambda s, c, v: (s, _rep(c, pad_width=v))),
}


def changed(seta, contact, name: str, value: float):
    """``(seta, contact)`` with the parameter ``name`` (one of :data:`PARAMETERS`) set to ``value``.

    Raises ``ValueError`` for an unknown name, a value outside the parameter's range, or a seta that cannot take
    it (a taper of a rectangle section, an arc angle of a straight seta, a callable profile)."""
    validate.one_of("parameter", name, PARAMETERS)
    p = PARAMETERS[name]
    value = validate.number(f"{name} ({p.unit})", value, *p.bounds)
    try:
        return p.changed(seta, contact, value)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None
