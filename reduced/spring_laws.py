"""Moment–rotation laws of the seta's bending, ``m = g(dtheta)``.

A spring law exposes its moment ``g``, tangent ``g'`` and energy ``G = int_0^dtheta g``, plus the three
bounds the branch solver uses to certify that a root is the first one and that no fold lies before it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class SpringLaw(Protocol):
    """What the branch solver (:mod:`reduced.branch`) needs of a moment–rotation law; ``x`` is the chord
    rotation ``dtheta`` (rad), a float or an array, and every method is elementwise."""

    def moment(self, x):
        """``g(x)``, dimensionless moment."""

    def tangent(self, x):
        """``g'(x)``."""

    def energy(self, x):
        """``G(x) = int_0^x g``."""

    def tangent_min(self, lo, hi):
        """A lower bound of ``g'`` on ``[lo, hi]`` (certifies that no fold lies in the interval)."""

    def rotation_bound(self, m):
        """Largest ``|x|`` with ``|g(x)| <= m`` (``inf`` when there is no cheap bound)."""

    def curvature_max(self, lo, hi):
        """An upper bound of ``|g''|`` on ``[lo, hi]`` (bounds how fast the residual can turn back to zero)."""


@dataclass(frozen=True)
class LinearSpring:
    """``g = k dtheta``."""

    k: float

    def moment(self, x):
        return self.k * x

    def tangent(self, x):
        return np.full_like(np.asarray(x, dtype=float), self.k)

    def energy(self, x):
        return 0.5 * self.k * x * x

    def tangent_min(self, lo, hi):
        """Lower bound of ``g'`` on ``[lo, hi]`` (exact here)."""
        return np.full_like(np.asarray(lo, dtype=float), self.k)

    def rotation_bound(self, m):
        """Largest ``|dtheta|`` with ``|g(dtheta)| <= m``."""
        return m / self.k

    def curvature_max(self, lo, hi):
        """``|g''| = 0``."""
        return np.zeros(np.broadcast(np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)).shape)


@dataclass(frozen=True)
class CubicSpring:
    """Thesis Eq. 5: ``g = k_nl(dtheta) dtheta`` with ``k_nl = k1 + k2 (dtheta/theta0) + k3 (dtheta/theta0)^2``."""

    k1: float
    k2: float
    k3: float
    theta0: float

    def moment(self, x):
        r = x / self.theta0
        return (self.k1 + self.k2 * r + self.k3 * r * r) * x

    def tangent(self, x):
        r = x / self.theta0
        return self.k1 + 2.0 * self.k2 * r + 3.0 * self.k3 * r * r

    def energy(self, x):
        r = x / self.theta0
        return (0.5 * self.k1 + self.k2 * r / 3.0 + 0.25 * self.k3 * r * r) * x * x

    def tangent_min(self, lo, hi):
        """Exact minimum of the quadratic ``g'`` on ``[lo, hi]``."""
        lo = np.asarray(lo, dtype=float)
        hi = np.asarray(hi, dtype=float)
        cands = [self.tangent(lo), self.tangent(hi)]
        if self.k3 > 0:
            xv = -self.k2 * self.theta0 / (3.0 * self.k3)
            inside = (lo <= xv) & (xv <= hi)
            cands.append(np.where(inside, self.tangent(xv), np.inf))
        return np.minimum.reduce(np.broadcast_arrays(*cands))

    def curvature_max(self, lo, hi):
        """Exact maximum of ``|g''| = |2 k2 / theta0 + 6 k3 x / theta0^2|`` on ``[lo, hi]`` (linear in ``x``: at an
        end)."""
        def g2(x):
            return np.abs(2.0 * self.k2 / self.theta0 + 6.0 * self.k3 * np.asarray(x, dtype=float) / self.theta0 ** 2)

        return np.maximum(g2(lo), g2(hi))

    def rotation_bound(self, m):
        """No cheap bound in general: the caller marches instead."""
        return np.full_like(np.asarray(m, dtype=float), np.inf)
