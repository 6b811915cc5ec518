"""The single-torsional-spring seta of the heuristic model (thesis Sec. 3.3.2, Eq. 4-5, with the
physical sign of docs/model.md): ``k_nl(dtheta) dtheta = M_F``, ``m_c = M_F``, no extension, root moment 0
(the heuristic seta's root is free to rotate)."""
from __future__ import annotations

import math
from dataclasses import dataclass

from common import validate
from ._base import SetaModel
from .spring_laws import CubicSpring, LinearSpring


@dataclass(frozen=True)
class SpringSeta(SetaModel):
    """A seta bending about a torsional spring at its root.

    Parameters
    ----------
    theta0 : canting angle, rad, in (0, pi/2]
    lam : aspect ratio ``L0 / w`` > 0
    k : dimensionless stiffness ``K / (L0 sigma_ad w b)``: a number > 0 (linear spring) or a triple
        ``(k1, k2, k3)`` of Eq. 5, ``k_nl = k1 + k2 (dtheta/theta0) + k3 (dtheta/theta0)^2``, with
        ``k1, k3 >= 0`` and ``k1 + |k2| + k3 > 0``. With ``k2 != 0`` the moment–rotation curve can fold.

    Notes
    -----
    ``dtheta > 0`` raises the seta (docs/model.md), so positive ``k2`` stiffens a rising seta; the thesis,
    whose Eq. 4 has the opposite sign, words the same term for a seta "bent down".
    """

    theta0: float
    lam: float
    k: object

    def __post_init__(self):
        object.__setattr__(self, "theta0", validate.canting_angle(self.theta0))
        object.__setattr__(self, "lam", validate.positive("lam", self.lam))
        if isinstance(self.k, (tuple, list)):
            if len(self.k) != 3:
                raise validate.expected("k", "a number or a triple (k1, k2, k3)", self.k)
            k1 = validate.real("k1", self.k[0])
            k2 = validate.real("k2", self.k[1])
            k3 = validate.real("k3", self.k[2])
            if k1 < 0 or k3 < 0:
                raise validate.expected("k", "k1 >= 0 and k3 >= 0 (else a non-positive stiffness at small or large "
                                        "rotation)", self.k)
            if k1 == 0 and k3 == 0:
                raise validate.expected("k", "k1 > 0 or k3 > 0 (else no stiffness at all)", self.k)
            object.__setattr__(self, "k", (k1, k2, k3))
        else:
            object.__setattr__(self, "k", validate.positive("k", self.k))

    @property
    def linear(self) -> bool:
        """True for a linear spring (a number ``k``, or ``k2 = k3 = 0``)."""
        return not isinstance(self.k, tuple) or (self.k[1] == 0 and self.k[2] == 0)

    @property
    def stiffness(self) -> float:
        """Total linear stiffness (``k``, or ``k1``); NaN for a nonlinear spring."""
        if not isinstance(self.k, tuple):
            return self.k
        return self.k[0] if self.linear else math.nan

    @property
    def spring_law(self):
        """``k dtheta``, or Eq. 5's cubic law."""
        if self.linear:
            return LinearSpring(self.stiffness)
        return CubicSpring(*self.k, theta0=self.theta0)
