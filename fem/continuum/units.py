"""Use a ``fem.Seta`` / ``fem.Contact`` (SI: m, Pa, N) in the continuum model (µm, MPa, µN).

The continuum model works in any consistent units but its defaults (``Interface``,
``PadContact``) are in µm and MPa; this adapter rescales an SI seta so that the same defaults
apply and the stiffness matrices stay well scaled (entries of order ``E b`` ~ 1e4 rather than 1e3 N/m
next to forces of order 1e-5 N).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MICRO = 1e6  # m -> µm
MEGA = 1e-6  # Pa -> MPa


#: in-plane thickness and depth of the equivalent strip of a solid circular section of diameter ``D``:
#: ``h = (sqrt 3 / 2) D`` and ``b = (pi / (2 sqrt 3)) D`` give ``E h b = E pi D^2 / 4 = EA`` and
#: ``E b h^3 / 12 = E pi D^4 / 64 = EI`` at every ``s``
CIRCLE_THICKNESS = np.sqrt(3.0) / 2.0
CIRCLE_DEPTH = np.pi / (2.0 * np.sqrt(3.0))


@dataclass(frozen=True)
class MicroSeta:
    """An SI seta seen in µm and MPa as a plane-stress strip (duck type of :class:`~fem.continuum.geometry.ArcStrip`).

    Parameters
    ----------
    seta : fem.Seta
        Any section. A rectangle is meshed as it is (in-plane height ``thickness(s)``, depth
        ``area / thickness``). A circle of diameter ``D(s)`` (tapered and graded as the seta is) becomes its
        **equivalent strip**: in-plane thickness ``h(s) = (sqrt 3 / 2) D(s)`` and depth
        ``b(s) = (pi / (2 sqrt 3)) D(s)``, the one rectangle with the seta's ``EA(s)`` and ``EI(s)`` at every
        ``s`` (``h b = pi D^2/4``, ``b h^3/12 = pi D^4/64``; the modulus ``E(s)`` is the seta's). Not matched:
        the shear stiffness (the rectangle's shear factor is 0.96 times the circle's at nu = 0.3, on a shear
        compliance of order ``(D/L)^2`` of the bending one), the extreme-fibre distance (``h/2 = 0.87 D/2``:
        bending stresses 13 % low) and the footprint on the pad (``h = 0.87 D`` wide).
        One depth for the whole seta cannot match both along a taper: ``EI = E b h^3/12`` then needs
        ``h ~ D^(4/3)``, so ``EA = E b h ~ D^(4/3)`` instead of ``D^2`` (off by the factor ``(D_tip/D_root)^(2/3)``
        between the ends, 0.54 at a taper of 0.4); the depth that varies with ``D`` avoids that.
    """

    seta: object

    def __post_init__(self):
        section = getattr(self.seta, "section", "rectangle")
        if section not in ("rectangle", "circle"):
            raise ValueError(f"seta.section = {section!r}, allowed 'rectangle' or 'circle' for the 2-D strip")

    @property
    def section(self) -> str:
        return getattr(self.seta, "section", "rectangle")

    @property
    def length(self) -> float:
        return float(self.seta.length) * MICRO

    @property
    def chord_length(self) -> float:
        return float(self.seta.chord_length) * MICRO

    @property
    def theta0(self) -> float:
        return float(self.seta.theta0)

    @property
    def poisson(self) -> float:
        return float(self.seta.poisson)

    def position(self, s):
        return np.asarray(self.seta.position(np.asarray(s, dtype=float) / MICRO)) * MICRO

    def tangent_angle(self, s):
        return np.asarray(self.seta.tangent_angle(np.asarray(s, dtype=float) / MICRO))

    def thickness(self, s):
        """In-plane thickness ``h(s)`` (µm): the rectangle's, or the circle's equivalent ``(sqrt 3/2) D(s)``."""
        h = np.asarray(self.seta.thickness(np.asarray(s, dtype=float) / MICRO)) * MICRO
        return CIRCLE_THICKNESS * h if self.section == "circle" else h

    def depth_at(self, s):
        """Out-of-plane depth ``b(s)`` (µm): ``area / thickness``, so ``h b`` is the seta's area."""
        return self.area(s) / self.thickness(s)

    def area(self, s):
        return np.asarray(self.seta.area(np.asarray(s, dtype=float) / MICRO)) * MICRO**2

    def modulus_at(self, s):
        return np.asarray(self.seta.modulus_at(np.asarray(s, dtype=float) / MICRO)) * MEGA


def micro_contact(contact, pad_thickness: float | None = None):
    """A :class:`~fem.continuum.model.PadContact` in µm/MPa from a ``fem.Contact`` (SI).

    ``pad_thickness`` (µm) defaults to ``w / 10``.
    """
    from .model import PadContact

    w = float(contact.pad_width) * MICRO
    return PadContact(sigma_ad=float(contact.sigma_ad) * MEGA, pad_width=w,
                      pad_thickness=0.1 * w if pad_thickness is None else pad_thickness,
                      pad_depth=float(contact.pad_depth) * MICRO)
