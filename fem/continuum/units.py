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


@dataclass(frozen=True)
class MicroSeta:
    """An SI seta seen in µm and MPa (duck type of :class:`~fem.continuum.geometry.ArcStrip`).

    Parameters
    ----------
    seta : fem.Seta
        With ``section="rectangle"`` (the strip's in-plane height is ``thickness(s)``).
    """

    seta: object

    def __post_init__(self):
        if getattr(self.seta, "section", "rectangle") != "rectangle":
            raise ValueError(f"seta.section = {self.seta.section!r}, allowed 'rectangle' for the 2-D strip")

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
        return np.asarray(self.seta.thickness(np.asarray(s, dtype=float) / MICRO)) * MICRO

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
