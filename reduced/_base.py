"""Machinery shared by the seta models: equilibrium, energy maps and load paths on top of each
model's spring law (``reduced.branch``), so that each model file only states its mechanics."""
from __future__ import annotations

import math
from typing import Protocol, runtime_checkable

import numpy as np

from common import validate
from .branch import radial_branch
from .equilibrium import Equilibrium
from .mechanics import chord_strain, is_stuck, root_displacement
from .spring_laws import SpringLaw


@runtime_checkable
class FlexibleSeta(Protocol):
    """The contract between a flexible reduced model and the solvers that serve every model
    (:mod:`reduced.branch`, :mod:`reduced.path`, :mod:`reduced.region`, the equilibrium below)."""

    theta0: float  #: canting angle, rad
    lam: float  #: aspect ratio ``L0 / w``

    @property
    def spring_law(self) -> SpringLaw:
        """The moment–rotation law ``g(dtheta)`` resisting the chord rotation (``k dtheta`` for linear springs)."""

    @property
    def tensile_stiffness(self) -> float:
        """``k_t`` of the chord strain ``eps = (f_t cos theta + f_n sin theta) / k_t``; ``inf``: inextensible."""

    @property
    def pad_share(self) -> float:
        """The fraction of the bending moment carried at the pad, ``m_c = pad_share * g`` (1 with a free root)."""


class SetaModel:
    """Base of the flexible models (:class:`FlexibleSeta`); subclasses are frozen dataclasses with ``theta0`` and
    ``lam`` and define ``spring_law``; the defaults here are an inextensible seta with a free root."""

    theta0: float
    lam: float

    # --- the mechanics each model states ---------------------------------------------------------
    @property
    def tensile_stiffness(self) -> float:
        """``inf``: inextensible."""
        return math.inf

    @property
    def pad_share(self) -> float:
        """1: the whole moment at the pad (free root)."""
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
        branch = radial_branch(self.spring_law, self.theta0, ft, fn, self.tensile_stiffness)
        shape = ft.shape
        return self._state(ft, fn, branch.dtheta.reshape(shape), branch.tangent.reshape(shape),
                           branch.snapped.reshape(shape), branch.snap_load.reshape(shape),
                           branch.snap_from.reshape(shape), branch.snap_to.reshape(shape),
                           branch.bifurcated.reshape(shape))

    def _state(self, ft, fn, dtheta, tangent, snapped, snap_load, snap_from, snap_to,
               bifurcated=None) -> Equilibrium:
        """Every derived field from the chord rotation."""
        theta = self.theta0 + dtheta
        eps = chord_strain(ft, fn, theta, self.tensile_stiffness) if math.isfinite(self.tensile_stiffness) else np.zeros_like(theta)
        g = self.spring_law.moment(dtheta)
        m_c = self.pad_share * g
        m_g = g - m_c
        energy = self.spring_law.energy(dtheta)
        if math.isfinite(self.tensile_stiffness):
            energy = energy + 0.5 * self.tensile_stiffness * eps * eps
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
