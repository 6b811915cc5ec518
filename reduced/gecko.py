"""The two-torsional-spring gecko seta (thesis Sec. 3.4, Eq. 6-10 as corrected in docs/model.md):
``(k_c + k_g) dtheta = M_F``, ``m_c = k_c dtheta``, ``m_g = k_g dtheta``, ``eta = k_c / k_g`` so that
``m_c = eta / (1 + eta) M_F``, and chord strain ``eps = (f_t cos theta + f_n sin theta) / k_t``."""
from __future__ import annotations

import math
from dataclasses import dataclass

from common import validate
from ._base import SetaModel
from .spring_laws import LinearSpring


@dataclass(frozen=True)
class GeckoSeta(SetaModel):
    """A seta with a tip (pad) spring ``k_c``, a root spring ``k_g`` and tensile stiffness ``k_t``.

    Parameters
    ----------
    theta0 : canting angle, rad, in (0, pi/2]
    lam : aspect ratio ``L0 / w`` > 0
    k_c : tip spring ``K_c / (L0 sigma_ad w b)`` > 0
    eta, k_g : give exactly one: the stiffness ratio ``eta = k_c / k_g`` > 0, or the root spring ``k_g`` > 0
    k_t : tensile stiffness ``K_t L0 / (sigma_ad w b)`` > 0; ``inf`` (default) is inextensible

    Both ``eta`` and ``k_g`` are available after construction. A changed copy names which of the two
    stays fixed by clearing the other: ``dataclasses.replace(seta, k_c=0.075, k_g=None)`` keeps ``eta``
    (thesis Fig. 3.6c, blue), ``dataclasses.replace(seta, k_g=seta.k_g / 2, eta=None)`` keeps ``k_c`` (red).
    """

    theta0: float
    lam: float
    k_c: float
    eta: float | None = None
    k_g: float | None = None
    k_t: float = math.inf

    def __post_init__(self):
        object.__setattr__(self, "theta0", validate.canting_angle(self.theta0))
        object.__setattr__(self, "lam", validate.positive("lam", self.lam))
        object.__setattr__(self, "k_c", validate.positive("k_c", self.k_c))
        if (self.eta is None) == (self.k_g is None):
            raise ValueError(f"eta, k_g: expected exactly one of them, got eta = {self.eta!r}, k_g = {self.k_g!r}")
        if self.eta is not None:
            eta = validate.positive("eta", self.eta)
            object.__setattr__(self, "eta", eta)
            object.__setattr__(self, "k_g", self.k_c / eta)
        else:
            k_g = validate.positive("k_g", self.k_g)
            object.__setattr__(self, "k_g", k_g)
            object.__setattr__(self, "eta", self.k_c / k_g)
        object.__setattr__(self, "k_t", validate.positive("k_t", self.k_t, allow_inf=True))

    @property
    def stiffness(self) -> float:
        """Total angular stiffness ``k_c + k_g`` resisting the chord rotation."""
        return self.k_c + self.k_g

    @property
    def spring_law(self) -> LinearSpring:
        """``(k_c + k_g) dtheta``."""
        return LinearSpring(self.stiffness)

    @property
    def tensile_stiffness(self) -> float:
        """``k_t``."""
        return self.k_t

    @property
    def pad_share(self) -> float:
        """``eta / (1 + eta) = k_c / (k_c + k_g)``."""
        return self.eta / (1.0 + self.eta)
