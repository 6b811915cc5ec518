"""2-D continuum model of a seta and its pad, with detachment from the pad's contact stress.

Public API: :class:`ArcStrip` (a centreline stand-in for ``fem.Seta``), :class:`MeshSpec`,
:class:`PadContact`, :class:`Interface`, :class:`ContinuumSetup`, :class:`ContinuumModel`,
:class:`Equilibrium`, :class:`ConvergenceError`; :class:`MicroSeta` and :func:`micro_contact`
adapt an SI ``fem.Seta`` / ``fem.Contact``; regions in :mod:`fem.continuum.detachment`.
"""
from .cohesive import Interface
from .errors import ConvergenceError
from .geometry import ArcStrip
from .mesh import MeshSpec
from .model import ContinuumModel, ContinuumSetup, Equilibrium, PadContact
from .units import MicroSeta, micro_contact

__all__ = ["ArcStrip", "MeshSpec", "PadContact", "Interface", "ContinuumSetup",
           "ContinuumModel", "Equilibrium", "ConvergenceError", "MicroSeta", "micro_contact"]
