"""Centreline of a planar seta strip: a stand-in for ``fem.Seta`` with the same duck type.

The continuum mesher (:mod:`fem.continuum.mesh`) needs only ``length``, ``position(s)``,
``tangent_angle(s)`` and ``thickness(s)`` (and optionally ``modulus_at(s)``, ``poisson``,
``depth``, ``chord_length``), so it accepts a ``fem.Seta`` with ``section="rectangle"`` as well
as the :class:`ArcStrip` defined here. Conventions (docs/model.md): seta frame with the tip
at the origin, x along the surface, y normal to it; ``s = 0`` at the root, ``s = length`` at the
tip; the chord from tip to root makes the angle ``theta0`` with the surface, so the root is at
``L0 (-cos theta0, sin theta0)``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from ..seta import Centreline


@runtime_checkable
class Strip(Centreline, Protocol):
    """What the continuum mesher reads (module docstring): the centreline and the in-plane thickness along it,
    shape (len(s),). :class:`ArcStrip` and :class:`~fem.continuum.units.MicroSeta` (a rectangle ``fem.Seta``)."""

    def thickness(self, s) -> np.ndarray:
        """In-plane thickness ``h(s)``."""


@dataclass(frozen=True)
class ArcStrip:
    """A uniform rectangular strip whose centreline is a circular arc (or a straight line).

    Parameters
    ----------
    chord_length : float
        Tip-to-root chord length ``L0`` (length unit, e.g. µm).
    chord_angle : float
        Canting angle ``theta0`` of the chord to the surface (rad), in (0, pi/2].
    arc_angle : float
        Total turning of the tangent from root to tip (rad); 0 is straight. Positive values bend
        the strip so that its middle bulges away from the surface (concave toward the surface
        along the chord's outward normal), the shape of the seta in thesis Fig. 3.1(a).
    height : float
        In-plane thickness ``h`` of the strip (length unit).
    depth : float
        Out-of-plane depth ``b`` (length unit); the plane-stress thickness.
    modulus : float
        Young's modulus (stress unit, e.g. MPa).
    poisson : float
        Poisson's ratio, in [0, 0.5).
    """

    chord_length: float = 110.0
    chord_angle: float = np.pi / 4
    arc_angle: float = 0.0
    height: float = 4.2
    depth: float = 4.2
    modulus: float = 1600.0
    poisson: float = 0.3

    def __post_init__(self):
        checks = (
            ("chord_length", self.chord_length, self.chord_length > 0, "> 0"),
            ("chord_angle", self.chord_angle, 0 < self.chord_angle <= np.pi / 2, "in (0, pi/2]"),
            ("arc_angle", self.arc_angle, abs(self.arc_angle) < np.pi, "in (-pi, pi)"),
            ("height", self.height, 0 < self.height < self.chord_length, "in (0, chord_length)"),
            ("depth", self.depth, self.depth > 0, "> 0"),
            ("modulus", self.modulus, self.modulus > 0, "> 0"),
            ("poisson", self.poisson, 0 <= self.poisson < 0.5, "in [0, 0.5)"),
        )
        for name, value, ok, allowed in checks:
            if not (np.isfinite(value) and ok):
                raise ValueError(f"ArcStrip: {name} = {value!r}, allowed {allowed}")

    @property
    def theta0(self) -> float:
        """Chord angle to the surface (rad)."""
        return float(self.chord_angle)

    @property
    def length(self) -> float:
        """Arc length ``L`` of the centreline: ``L0 (alpha/2) / sin(alpha/2)``."""
        half = 0.5 * self.arc_angle
        return float(self.chord_length if half == 0 else self.chord_length * half / np.sin(half))

    def tangent_angle(self, s) -> np.ndarray:
        """Angle of the unit tangent (root toward tip) to the x axis (rad), shape of ``s``.

        The tangent at mid-arc is parallel to the chord, whose direction root -> tip is
        ``-theta0``; the tangent turns uniformly by ``-arc_angle`` along the arc.
        """
        s = np.asarray(s, dtype=float)
        return -self.theta0 + self.arc_angle * (0.5 - s / self.length)

    def position(self, s) -> np.ndarray:
        """Centreline point at arc length ``s`` (from the root), shape ``(2, n)``; tip at the origin."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        L = self.length
        psi, psi_tip = self.tangent_angle(s), self.tangent_angle(L)
        if self.arc_angle == 0:
            return np.vstack([(s - L) * np.cos(psi_tip), (s - L) * np.sin(psi_tip)])
        kappa = -self.arc_angle / L  # d psi / d s
        return np.vstack([
            (np.sin(psi) - np.sin(psi_tip)) / kappa,
            -(np.cos(psi) - np.cos(psi_tip)) / kappa,
        ])

    def thickness(self, s) -> np.ndarray:
        """In-plane thickness ``h(s)`` (uniform), shape of ``s``."""
        return np.full(np.shape(s), float(self.height))

    def area(self, s) -> np.ndarray:
        """Section area ``h b`` (uniform), shape of ``s``."""
        return np.full(np.shape(s), float(self.height * self.depth))

    def modulus_at(self, s) -> np.ndarray:
        """Young's modulus along the strip (uniform), shape of ``s``."""
        return np.full(np.shape(s), float(self.modulus))
