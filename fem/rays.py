"""Adhesion regions found ray by ray, the result shared by the FE detachment levels.

Along a ray ``f = t d`` in the dimensionless load plane ``(f_t, f_n)`` a model is loaded proportionally from zero
until the pad lets go. The 1-D beam + rigid pad (:meth:`fem.beampad.BeamPad.adhesion_region`) and the 2-D continuum
(:func:`fem.continuum.detachment.adhesion_region`) both answer with an :class:`FERegion` of :class:`RayResult` s, so
that the model hierarchy (``calibration.model_error``) treats them alike.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class RayResult:
    """Detachment along one ray.

    Attributes
    ----------
    direction : tuple of float
        Unit direction ``(d_t, d_n)``.
    t : float
        Load magnitude at detachment (``"detached"``), the cap ``t_max`` (``"open"``: still stuck
        there) or the last converged magnitude (``"failed"``).
    bracket : tuple of float
        Final ``(t_lo, t_hi)``: stuck at ``t_lo``, detached at ``t_hi`` (``"detached"`` only).
    status : str
        ``"detached"``, ``"open"`` or ``"failed"``.
    message : str
        Why a ray failed (the solver's message with the load reached), else empty.
    solves : int
        Load steps solved (a cost measure).
    """

    direction: tuple
    t: float
    bracket: tuple
    status: str
    message: str = ""
    solves: int = 0

    @property
    def point(self) -> np.ndarray:
        """The boundary point ``t d``, shape (2,) as ``(f_t, f_n)``."""
        return self.t * np.asarray(self.direction)


@dataclass(frozen=True, eq=False)
class FERegion:
    """The FE adhesion region: boundary points along rays.

    Attributes
    ----------
    rays : tuple of RayResult
        In order of direction angle.
    f_t, f_n : ndarray, shape (n_rays,)
        Per ray: the boundary point of a ``"detached"`` ray; the cap of an ``"open"`` one and the load
        reached by a ``"failed"`` one (a solver stop, e.g. buckling) — neither is a boundary point, so
        :meth:`polygon` leaves them out.
    """

    rays: tuple
    f_t: np.ndarray = field(repr=False)
    f_n: np.ndarray = field(repr=False)

    @classmethod
    def from_rays(cls, rays) -> "FERegion":
        """The region of the given :class:`RayResult` s (in order of direction angle)."""
        rays = tuple(rays)
        pts = np.array([r.point for r in rays]).reshape(len(rays), 2)
        return cls(rays=rays, f_t=pts[:, 0], f_n=pts[:, 1])

    @property
    def statuses(self):
        return tuple(r.status for r in self.rays)

    @property
    def complete(self) -> bool:
        """True if every ray detached (the polygon then has a vertex on every ray)."""
        return all(r.status == "detached" for r in self.rays)

    def polygon(self) -> np.ndarray:
        """Boundary polygon through the detached rays' points, shape (n_detached, 2) as ``(f_t, f_n)``."""
        keep = np.array([r.status == "detached" for r in self.rays], dtype=bool)
        return np.column_stack([self.f_t[keep], self.f_n[keep]])
