"""fem: the seta as a geometrically exact planar (Reissner) curved beam, discretised with scikit-fem.

Public API::

    from fem import Seta, Contact, seta_from_table, contact_from_table, load_scene_tables
    from fem import stiffness, stiffness_path, solve, ConvergenceError

The solver modules are imported on first use, so ``import fem`` stays light
(``fem.continuum``, a separate 2-D model, is not imported here).
"""
from __future__ import annotations

from .errors import ConvergenceError
from common.version import __version__  # noqa: F401 - the package version
from .tables import contact_from_table, load_scene_tables, seta_from_table
from .seta import Contact, Seta

_LAZY = {
    "stiffness": "fem.stiffnesses",
    "Stiffness": "fem.stiffnesses",
    "stiffness_path": "fem.stiffnesses",
    "StiffnessPath": "fem.stiffnesses",
    "solve": "fem.solver",
    "Solution": "fem.solver",
}

__all__ = [
    "Seta", "Contact", "seta_from_table", "contact_from_table", "load_scene_tables", "ConvergenceError",
    *_LAZY,
]


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'fem' has no attribute {name!r}")
