"""Machinery shared by the seta models: equilibrium, energy maps and load paths on top of each
model's spring law (``reduced.branch``), so that each model file only states its mechanics."""
from __future__ import annotations

import math

import numpy as np

from common import validate
from .branch import radial_branch
from .equilibrium import Equilibrium
from .mechanics import chord_strain, is_stuck, root_displacement


class SetaModel:
    """Base of the flexible models; subclasses are frozen dataclasses with ``theta0`` and ``lam`` and
    define ``_spring`` (the moment–rotation law ``g``), ``_k_t`` and ``_share`` (``m_c = share * g``)."""

    theta0: float
    lam: float

    # --- the mechanics each model states ---------------------------------------------------------
    @property
    def _k_t(self) -> float:
        return math.inf

    @property
    def _share(self) -> float:
        return 1.0

    # --- equilibrium -----------------------------------------------------------------------------
    def equilibrium(self, f_t, f_n) -> Equilibrium:
        """State reached by loading proportionally from zero to ``(f_t, f_n)``.

        Parameters
        ----------
        f_t, f_n : array_like, broadcastable; dimensionless tangential (positive proximal) and normal
            (positive pulling off) tip loads, finite.

        Returns
        -------
        Equilibrium
            Arrays of the broadcast shape. Loads with no admissible equilibrium (the seta would lie on
            the surface or fold over) have NaN state and ``stuck = False``; loads whose path from zero
            snapped are flagged in ``snapped`` with the first fold in ``snap_load/snap_from/snap_to``.
        """
        ft, fn = validate.loads(f_t, f_n)
        branch = radial_branch(self._spring, self.theta0, ft, fn, self._k_t)
        shape = ft.shape
        return self._state(ft, fn, branch.dtheta.reshape(shape), branch.tangent.reshape(shape),
                           branch.snapped.reshape(shape), branch.snap_load.reshape(shape),
                           branch.snap_from.reshape(shape), branch.snap_to.reshape(shape),
                           branch.bifurcated.reshape(shape))

    def _state(self, ft, fn, dtheta, tangent, snapped, snap_load, snap_from, snap_to,
               bifurcated=None) -> Equilibrium:
        """Every derived field from the chord rotation."""
        theta = self.theta0 + dtheta
        eps = chord_strain(ft, fn, theta, self._k_t) if math.isfinite(self._k_t) else np.zeros_like(theta)
        g = self._spring.moment(dtheta)
        m_c = self._share * g
        m_g = g - m_c
        energy = self._spring.energy(dtheta)
        if math.isfinite(self._k_t):
            energy = energy + 0.5 * self._k_t * eps * eps
        u_t, u_n = root_displacement(theta, eps, self.theta0)
        # an equilibrium needs a chord angle in (0, pi) (the solver's range) and a chord of positive length
        with np.errstate(invalid="ignore"):
            admissible = np.isfinite(dtheta) & (1.0 + eps > 0)
        stuck = admissible & is_stuck(fn, np.nan_to_num(m_c, nan=np.inf), self.lam)
        keep = np.where(admissible, 1.0, np.nan)  # NaN out the fields of inadmissible states
        return Equilibrium(ft, fn, dtheta * keep, eps * keep, m_c * keep, m_g * keep, energy * keep, u_t * keep,
                           u_n * keep,
                           stuck, admissible & (tangent > 0), admissible, snapped, snap_load,
                           snap_from, snap_to, np.zeros(ft.shape, bool) if bifurcated is None else bifurcated)

    # --- maps and paths --------------------------------------------------------------------------
    def energy_map(self, f_t, f_n):
        """Stored energy on the grid ``f_t`` x ``f_n`` (1-D arrays; the map has shape ``(len(f_n), len(f_t))``).

        Returns an :class:`reduced.energy.EnergyMap` with the stuck mask and the ``u_t``, ``u_n`` fields
        whose contours are Fig. 3.7's dashed lines.
        """
        from .energy import energy_map

        return energy_map(self, f_t, f_n)

    def load_path(self, points, n: int = 200):
        """Follow a polyline load path from zero; see :func:`reduced.path.follow`."""
        from .path import follow

        return follow(self, points, n)

    def adhesion_region(self, n: int = 400, f_n_min: float = -0.5):
        """Adhesion region sampled at ``n`` normal loads from ``f_n_min`` to 1; see :mod:`reduced.region`."""
        from .region import adhesion_region

        return adhesion_region(self, n=n, f_n_min=f_n_min)
