"""The seta's statics as small pure functions on numpy arrays (conventions of docs/model.md).

All quantities are dimensionless: loads ``f = F / (sigma_ad w b)``, moments
``m = M / (L0 sigma_ad w b)``, stiffnesses ``k = K / (L0 sigma_ad w b)``, ``k_t = K_t L0 / (sigma_ad w b)``.
``theta`` is the current chord angle from the surface (rad), ``theta0`` its unloaded value.
Every function broadcasts over its array arguments.
"""
from __future__ import annotations

import numpy as np


def load_moment(f_t, f_n, theta, eps=0.0):
    """Bending moment of the tip loads about the root, ``M_F = (1 + eps)(f_n cos theta - f_t sin theta)``.

    Positive ``M_F`` raises the seta (docs/model.md, "Sign of the bending"; thesis Eq. 6 and 9 with the
    physical sign).
    """
    return (1.0 + eps) * (f_n * np.cos(theta) - f_t * np.sin(theta))


def axial_load(f_t, f_n, theta):
    """Load component along the chord, tension positive: ``f_t cos theta + f_n sin theta`` (Eq. 10)."""
    return f_t * np.cos(theta) + f_n * np.sin(theta)


def chord_strain(f_t, f_n, theta, k_t):
    """Chord strain ``eps = (f_t cos theta + f_n sin theta) / k_t`` (Eq. 10); zero for ``k_t = inf``."""
    return axial_load(f_t, f_n, theta) / k_t


def root_displacement(theta, eps, theta0):
    """Root displacements conjugate to ``(f_t, f_n)``: ``u_t = (1+eps) cos theta - cos theta0``,
    ``u_n = (1+eps) sin theta - sin theta0`` (docs/model.md, "Energy and work"); ``u_t > 0`` is proximal."""
    return (1.0 + eps) * np.cos(theta) - np.cos(theta0), (1.0 + eps) * np.sin(theta) - np.sin(theta0)


def moment_limit(f_n, lam):
    """Largest contact moment the pad carries at normal load ``f_n``: ``(1 - f_n) / (6 lam)`` (Eq. 3).

    Negative where ``f_n > 1``: no moment, not even zero, keeps the pad stuck there.
    """
    return (1.0 - f_n) / (6.0 * lam)


def is_stuck(f_n, m_c, lam):
    """The contact criterion of Eq. 2-3: stuck iff ``f_n + 6 lam |m_c| <= 1``.

    ``f_n >= 1`` is never stuck, even with ``m_c = 0`` (docs/model.md: a valid load that never sticks),
    because a pad pulled at exactly its pull-off force has no margin left.
    """
    return (f_n + 6.0 * lam * np.abs(m_c) <= 1.0) & (f_n < 1.0)
