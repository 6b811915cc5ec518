"""A beam given directly by its stiffnesses: a Seta's centreline with EA, GA, EI overridden.

Validation cases (the elastica, the deep arch) need stiffness ratios no physical section has
(an almost inextensible, shear-rigid beam); this wrapper keeps the Seta's geometry and replaces its
section stiffnesses.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .seta import Seta, _as_profile, _eval_profile


@dataclass(frozen=True)
class BeamSpec:
    """Centreline of ``seta`` with prescribed stiffnesses.

    Parameters
    ----------
    seta : Seta
        Geometry (and thickness, for output).
    EI_ : float, (root, tip) or callable of s
        Bending stiffness (N m^2); read it back through the method ``EI(s)`` (the trailing underscore keeps the
        field from hiding the method of the :class:`~fem.seta.BeamSeta` protocol).
    EA_, GA_ : float, (root, tip), callable of s or None
        Axial and shear stiffness (N); ``None`` keeps the seta's value (methods ``EA(s)``, ``GA(s)``).
    """

    seta: Seta
    EI_: Any
    EA_: Any = None
    GA_: Any = None

    def __post_init__(self):
        L = self.seta.length
        object.__setattr__(self, "EI_", _as_profile("EI", self.EI_, L))
        for name in ("EA_", "GA_"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _as_profile(name[:2], getattr(self, name), L))

    def __getattr__(self, name):
        # geometry and everything else comes from the seta
        return getattr(self.seta, name)

    def EI(self, s) -> np.ndarray:
        return _eval_profile(self.EI_, np.atleast_1d(np.asarray(s, float)), self.seta.length)

    def EA(self, s) -> np.ndarray:
        if self.EA_ is None:
            return self.seta.EA(s)
        return _eval_profile(self.EA_, np.atleast_1d(np.asarray(s, float)), self.seta.length)

    def GA(self, s) -> np.ndarray:
        if self.GA_ is None:
            return self.seta.GA(s)
        return _eval_profile(self.GA_, np.atleast_1d(np.asarray(s, float)), self.seta.length)
