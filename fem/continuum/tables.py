"""Parse a scene's ``[continuum]`` table into a :class:`~fem.continuum.model.ContinuumSetup`.

Keys (SI like the rest of the scene; every one optional, defaults in brackets)::

    [continuum]
    k_n = 5.0e13             # interface normal stiffness per area, Pa/m   [5e13 = 50 MPa/µm]
    k_s = 2.0e13             # interface shear stiffness per area, Pa/m    [2e13]
    pad_thickness = 1.1e-6   # m                                           [w / 10]
    pad_modulus = 1.6e9      # Pa                                          [the seta's at the tip]
    root = "fixed"           # "fixed" (the foot keeps its orientation) or "free" (Sec. 3.3)
    measure = "averaged"     # "averaged" over averaging_length, "peak", or "eq2" (rigid-pad Eq. 2 of the resultants)
    averaging_length = 0.55e-6  # m                                        [w / 20]
    mesh = [60, 6, 6]        # n_along, n_across, n_pad
    corner_grading = 2.0     # radical grading exponent toward the strip–pad corners, 1..4
"""
from __future__ import annotations

from .cohesive import Interface
from .mesh import MeshSpec
from .model import ContinuumSetup
from .units import MEGA, MICRO, MicroSeta, micro_contact

_KEYS = {"k_n", "k_s", "pad_thickness", "pad_modulus", "root", "measure", "averaging_length", "mesh",
         "corner_grading"}


def _num(table, key, source):
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{source} [continuum]: key {key!r} = {v!r}: must be a number")
    return float(v)


def continuum_from_table(table: dict, seta, contact, source: str = "scene") -> ContinuumSetup:
    """Build the continuum setup of an SI ``fem.Seta`` / ``fem.Contact`` from a ``[continuum]`` table.

    Raises
    ------
    ValueError
        An unknown key or a bad value, naming the key and ``source``.
    """
    import dataclasses

    extra = sorted(set(table) - _KEYS)
    if extra:
        raise ValueError(f"{source} [continuum]: unknown key(s) {', '.join(map(repr, extra))}; "
                         f"allowed: {', '.join(sorted(_KEYS))}")
    pad = micro_contact(contact, _num(table, "pad_thickness", source) * MICRO if "pad_thickness" in table else None)
    if "pad_modulus" in table:
        pad = dataclasses.replace(pad, pad_modulus=_num(table, "pad_modulus", source) * MEGA)
    per_area = MEGA / MICRO  # Pa/m -> MPa/µm
    default = Interface()
    interface = Interface(k_n=_num(table, "k_n", source) * per_area if "k_n" in table else default.k_n,
                          k_s=_num(table, "k_s", source) * per_area if "k_s" in table else default.k_s)
    mesh = MeshSpec()
    if "mesh" in table:
        m = table["mesh"]
        if not (isinstance(m, list) and len(m) == 3 and all(isinstance(x, int) and not isinstance(x, bool) for x in m)):
            raise ValueError(f"{source} [continuum]: key 'mesh' = {m!r}: must be [n_along, n_across, n_pad] (integers)")
        mesh = MeshSpec(*m)
    if "corner_grading" in table:
        mesh = dataclasses.replace(mesh, corner_grading=_num(table, "corner_grading", source))
    ell = _num(table, "averaging_length", source) * MICRO if "averaging_length" in table else None
    try:
        return ContinuumSetup(MicroSeta(seta), pad, interface, mesh, root=table.get("root", "fixed"),
                              measure=table.get("measure", "averaged"), averaging_length=ell)
    except ValueError as exc:
        raise ValueError(f"{source} [continuum]: {exc}") from None
