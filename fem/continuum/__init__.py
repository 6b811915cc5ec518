"""2-D continuum model of a seta and its pad, with detachment from the pad's contact stress.

Public API: :class:`ArcStrip` (a centreline stand-in for ``fem.Seta``), :class:`MeshSpec`,
:class:`PadContact`, :class:`Interface`, :class:`ContinuumSetup`, :class:`ContinuumModel`,
:class:`Equilibrium`, :class:`ConvergenceError`; :class:`MicroSeta` and :func:`micro_contact`
adapt an SI ``fem.Seta`` / ``fem.Contact``; regions in :mod:`fem.continuum.detachment`.

Each name is imported from its module on first use, so ``from fem.continuum import MeshSpec`` loads the mesh
description only, not the model and its assembly.
"""
from __future__ import annotations

import importlib

#: public name -> the module of this package that defines it
_WHERE = {
    "ArcStrip": "geometry", "MeshSpec": "mesh", "PadContact": "model", "Interface": "cohesive",
    "ContinuumSetup": "model", "ContinuumModel": "model", "Equilibrium": "model", "ConvergenceError": "errors",
    "MicroSeta": "units", "micro_contact": "units",
}

__all__ = ["ArcStrip", "MeshSpec", "PadContact", "Interface", "ContinuumSetup",
           "ContinuumModel", "Equilibrium", "ConvergenceError", "MicroSeta", "micro_contact"]


def __getattr__(name):
    if name in _WHERE:
        value = getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
        globals()[name] = value  # looked up once
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
