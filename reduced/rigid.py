"""The rigid seta (thesis Sec. 3.3.1): no bending, ``dtheta = 0``; the region is the slender wedge
``|f_n cos theta0 - f_t sin theta0| <= (1 - f_n) / (6 lam)`` (Eq. 1-3)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from common import validate
from ._base import SetaModel
from .equilibrium import Equilibrium
from .mechanics import is_stuck, load_moment


@dataclass(frozen=True)
class RigidSeta(SetaModel):
    """A seta that does not bend or stretch.

    Parameters
    ----------
    theta0 : canting angle, rad, in (0, pi/2]
    lam : aspect ratio ``L0 / w`` > 0
    """

    theta0: float
    lam: float

    def __post_init__(self):
        object.__setattr__(self, "theta0", validate.canting_angle(self.theta0))
        object.__setattr__(self, "lam", validate.positive("lam", self.lam))

    #: total angular stiffness (infinite) and share of the bending moment the pad carries
    stiffness = math.inf
    pad_share = 1.0

    def equilibrium(self, f_t, f_n) -> Equilibrium:
        """The state at ``(f_t, f_n)``: ``m_c = f_n cos theta0 - f_t sin theta0`` (Eq. 1 with the
        physical sign), no rotation, no strain, no stored energy; always stable."""
        ft, fn = validate.loads(f_t, f_n)
        zero = np.zeros_like(ft)
        m_c = load_moment(ft, fn, self.theta0)
        nan = np.full_like(ft, np.nan)
        false = np.zeros(ft.shape, dtype=bool)
        return Equilibrium(ft, fn, zero, zero, m_c, zero, zero, zero, zero, is_stuck(fn, m_c, self.lam),
                           ~false, ~false, false, nan, nan, nan, false)
