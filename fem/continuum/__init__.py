"""2-D continuum model of a seta and its pad, with detachment from the pad's contact stress.

Public API: :class:`ArcStrip` (a centreline stand-in for ``fem.Seta``), :class:`MeshSpec`,
:class:`PadContact`, :class:`Interface`, :class:`ContinuumSetup`, :class:`ContinuumModel`,
:class:`Equilibrium`, :class:`ConvergenceError`.
"""
from .cohesive import Interface
from .errors import ConvergenceError
from .geometry import ArcStrip
from .mesh import MeshSpec
from .model import ContinuumModel, ContinuumSetup, Equilibrium, PadContact

__all__ = ["ArcStrip", "MeshSpec", "PadContact", "Interface", "ContinuumSetup",
           "ContinuumModel", "Equilibrium", "ConvergenceError"]
