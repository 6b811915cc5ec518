"""Adhesion regions found ray by ray, the result shared by the FE detachment levels.

Along a ray ``f = t d`` in the dimensionless load plane ``(f_t, f_n)`` a model is loaded proportionally from zero
until the pad lets go. The 1-D beam + rigid pad (:meth:`fem.beampad.BeamPad.adhesion_region`) and the 2-D continuum
(:func:`fem.continuum.detachment.adhesion_region`) both answer with an :class:`FERegion` of :class:`RayResult` s, so
that the model hierarchy (``calibration.model_error``) treats them alike.

**Adaptive rays** (:func:`adaptive_rays`, issue 9 item 4): evenly spaced rays miss the thin "tongues" of a region
(along the line where the pad moment vanishes), so :func:`adaptive_rays` bisects the angle between neighbouring rays
whose detachment loads differ by more than ``load_tol`` (relative) or whose statuses differ, level after level, until the
region's area and its intersection over union with the previous level change by less than ``tol`` on two levels
in a row, and the rest of the geometric series through those two changes is below ``tol`` too.  That bound is the
region's own sampling uncertainty, reported beside it.

The level is given as a callable, so that any level can use the driver::

    detach(directions: (k, 2) array) -> FERegion, or (points: (k, 2) array, statuses: sequence of k str)

``points`` are the boundary points ``t d`` (NaN where the ray did not detach), ``statuses`` one word per ray,
``"detached"`` or ``"flat"`` (:data:`BOUNDARY`) for a boundary point (the others are the level's own: ``"open"``,
``"unstable"``, ``"failed"``, ...). The region's polygon joins the boundary points in angular order (the region is star-shaped about zero load along
the rays, so its area and IoU follow from the radius ``r(angle)`` of each polygon).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from common import validate

#: the statuses of a ray that end it on the region's boundary: the pad let go, or the seta lay flat before it did
#: (``fem.beampad.BeamPad(flat_end=True)``: where the reduced models' admissible loads end)
BOUNDARY = ("detached", "flat")


@dataclass(frozen=True)
class RayResult:
    """Detachment along one ray.

    Attributes
    ----------
    direction : tuple of float
        Unit direction ``(d_t, d_n)``.
    t : float
        Load magnitude at detachment (``"detached"``) or where the seta lay flat (``"flat"``), the cap ``t_max``
        (``"open"``: still stuck
        there) or the last converged magnitude (``"failed"``).
    bracket : tuple of float
        Final ``(t_lo, t_hi)``: stuck at ``t_lo``, detached (flat) at ``t_hi`` (``"detached"``, ``"flat"`` only).
    status : str
        ``"detached"``, ``"flat"``, ``"open"`` or ``"failed"``.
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
        Per ray: the boundary point of a ``"detached"`` or ``"flat"`` ray; the cap of an ``"open"`` one and the load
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
        """True if every ray ends on the boundary (the polygon then has a vertex on every ray)."""
        return all(r.status in BOUNDARY for r in self.rays)

    def polygon(self) -> np.ndarray:
        """Boundary polygon through the boundary rays' points (:data:`BOUNDARY`), shape (m, 2) as ``(f_t, f_n)``."""
        keep = np.array([r.status in BOUNDARY for r in self.rays], dtype=bool)
        return np.column_stack([self.f_t[keep], self.f_n[keep]])


#: samples in angle for the area and IoU of star-shaped polygons (midpoint rule; ~1e-5 relative on the regions)
N_ANGLES = 8192


@dataclass(frozen=True, eq=False)
class AdaptiveRays:
    """Result of :func:`adaptive_rays`: the rays sorted by angle in ``(-pi, pi]``.

    ``directions`` (n, 2) unit vectors; ``points`` (n, 2) boundary points (NaN unless detached); ``statuses``
    (n,); ``area`` of the polygon through the detached points; ``area_change`` (relative) and ``iou_change``
    (``1 - IoU``): the sampling uncertainty of the region, the larger of the changes over the last two levels and
    the rest of the geometric series through them; ``converged``: both below the tolerance, or no neighbouring
    rays left that disagree;
    ``levels``: ``(rays, area, area_change, iou_change)`` after each level.
    """

    directions: np.ndarray = field(repr=False)
    points: np.ndarray = field(repr=False)
    statuses: tuple = field(repr=False)
    area: float
    area_change: float
    iou_change: float
    converged: bool
    levels: tuple = field(repr=False)

    @property
    def n_rays(self) -> int:
        return len(self.statuses)

    def polygon(self) -> np.ndarray:
        """The boundary points (:data:`BOUNDARY`) in angular order, (m, 2), not closed."""
        ok = np.array([s in BOUNDARY for s in self.statuses], dtype=bool)
        return self.points[ok]

    def as_dict(self) -> dict:
        """JSON-ready summary."""
        return {"rays": self.n_rays, "area": self.area, "area_change": self.area_change,
                "iou_change": self.iou_change, "converged": self.converged,
                "levels": [list(x) for x in self.levels],
                "directions": self.directions.tolist(),
                "points": [[None if not math.isfinite(v) else float(v) for v in p] for p in self.points],
                "statuses": list(self.statuses)}


def _angles(d: np.ndarray) -> np.ndarray:
    return np.arctan2(d[:, 1], d[:, 0])


def star_radius(poly: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Radius ``r(theta)`` of a polygon star-shaped about the origin, vertices (m, 2) in angular order.

    On the edge from ``p_k`` to ``p_k+1`` that the direction ``u(theta)`` meets,
    ``r = (p_k x p_k+1) / (u x (p_k+1 - p_k))``.  Empty polygons have radius 0.
    """
    theta = np.asarray(theta, dtype=float)
    if len(poly) < 3:
        return np.zeros_like(theta)
    a = _angles(poly)
    order = np.argsort(a)
    p, a = poly[order], a[order]
    k = (np.searchsorted(a, theta, side="right") - 1) % len(p)  # edge k: from vertex k to k + 1 (cyclic)
    p0, p1 = p[k], p[(k + 1) % len(p)]
    e = p1 - p0
    u = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    num = p0[:, 0] * p1[:, 1] - p0[:, 1] * p1[:, 0]
    den = u[:, 0] * e[:, 1] - u[:, 1] * e[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = num / den
    return np.where(np.isfinite(r) & (r > 0), r, np.hypot(p0[:, 0], p0[:, 1]))


def star_metrics(poly_a: np.ndarray, poly_b: np.ndarray, n: int = N_ANGLES) -> tuple[float, float, float]:
    """Areas of two star-shaped polygons (about the origin) and their intersection over union.

    ``area = 1/2 int r^2 dtheta``; intersection and union from ``min`` and ``max`` of the two radii
    (both regions are star-shaped about the origin, so are their intersection and union).
    """
    th = -math.pi + (np.arange(n) + 0.5) * (2.0 * math.pi / n)
    ra, rb = star_radius(poly_a, th), star_radius(poly_b, th)
    w = 0.5 * (2.0 * math.pi / n)
    area_a, area_b = float(np.sum(ra * ra) * w), float(np.sum(rb * rb) * w)
    union = float(np.sum(np.maximum(ra, rb) ** 2) * w)
    inter = float(np.sum(np.minimum(ra, rb) ** 2) * w)
    return area_a, area_b, (inter / union if union > 0 else math.nan)


def _disagree(r0: float, r1: float, s0: str, s1: str, load_tol: float) -> bool:
    """Whether two neighbouring rays need a ray between them: their loads differ by more than ``load_tol`` where
    both are on the boundary (a detached ray beside a flat one is compared by load like two detached ones: the
    boundary is continuous where the seta lies flat as it lets go, and a jump between them shows in the loads),
    else their statuses differ."""
    if s0 in BOUNDARY and s1 in BOUNDARY:
        return abs(r0 - r1) > load_tol * max(r0, r1)
    return s0 != s1


def adaptive_rays(detach, directions=None, *, n_initial: int = 24, load_tol: float = 0.05, tol: float = 0.01,
                  max_rays: int = 512, min_angle: float = 2.0 * math.pi / 8192) -> AdaptiveRays:
    """Rays refined by bisection in angle until the region's area and IoU settle (module docstring).

    Parameters
    ----------
    detach : callable
        ``detach(directions (k, 2)) -> (points (k, 2), statuses (k,))``, or an :class:`FERegion` (e.g.
        ``lambda d: BeamPad(seta, contact).adhesion_region(d)`` or the 2-D level's ``adhesion_region``).
    directions : (n, 2) array or None
        First level; None: ``n_initial`` directions evenly spaced in angle.
    load_tol : float
        Neighbouring boundary rays (:data:`BOUNDARY`: detached or flat) whose loads ``|t|`` differ by more than this
        (relative) are bisected; so are neighbours of which only one is on the boundary, or of two other statuses.
    tol : float
        Stop when the sampling uncertainty of area and IoU (see :class:`AdaptiveRays`) is below it.
    max_rays : int
        Resource cap: the refinement stops (``converged = False``) before exceeding it.
    min_angle : float
        Angle (rad) below which a pair of rays is not bisected further (a status change is a jump).
    """
    for name, v in (("load_tol", load_tol), ("tol", tol), ("min_angle", min_angle)):
        validate.positive(name, v)
    validate.count("max_rays", max_rays, 3)
    if directions is None:
        validate.count("n_initial", n_initial, 3)
        th = -math.pi + (np.arange(n_initial) + 0.5) * 2.0 * math.pi / n_initial
        directions = np.column_stack([np.cos(th), np.sin(th)])
    d = np.asarray(directions, dtype=float).reshape(-1, 2)
    norms = np.hypot(d[:, 0], d[:, 1])
    if len(d) < 3 or not np.all(np.isfinite(d)) or not np.all(norms > 0):
        raise ValueError(f"directions: expected at least 3 finite, nonzero (f_t, f_n) directions, got {len(d)}")
    if len(d) > max_rays:
        raise ValueError(f"directions: {len(d)} rays, more than max_rays = {max_rays}")
    d = d / norms[:, None]
    pts, st = _evaluate(detach, d)
    levels = []
    area_change = iou_change = math.inf
    converged = False
    while True:
        order = np.argsort(_angles(d))
        d, pts, st = d[order], pts[order], [st[i] for i in order]
        poly = pts[np.array([s in BOUNDARY for s in st], dtype=bool)]
        area = star_metrics(poly, poly[:0])[0]
        if levels:
            levels.append((len(st), area, area_change, iou_change))
            if len(levels) >= 3 and max(_uncertainty(levels)) < tol:
                converged = True
                break
        else:
            levels.append((len(st), area, math.nan, math.nan))
        new = _bisections(d, pts, st, load_tol, min_angle)
        if not new:
            converged = True
            break
        if len(st) + len(new) > max_rays:
            break
        nd = np.array(new)
        npts, nst = _evaluate(detach, nd)
        d, pts, st = np.vstack([d, nd]), np.vstack([pts, npts]), st + nst
        ok = np.array([s in BOUNDARY for s in st], dtype=bool)
        a_new, a_old, iou = star_metrics(pts[ok], poly)
        area_change = abs(a_new - a_old) / a_new if a_new > 0 else (0.0 if a_old == 0 else math.inf)
        iou_change = 1.0 - iou if math.isfinite(iou) else (0.0 if a_new == a_old == 0 else math.inf)
    a_unc, i_unc = _uncertainty(levels) if len(levels) >= 3 else (math.inf, math.inf)
    if converged and len(levels) < 3 and len(levels) >= 2:  # nothing left to bisect after one level
        a_unc, i_unc = levels[-1][2], levels[-1][3]
    elif converged and len(levels) == 1:
        a_unc = i_unc = 0.0
    return AdaptiveRays(d, pts, tuple(st), float(area), float(a_unc), float(i_unc), converged, tuple(levels))


def _uncertainty(levels) -> tuple[float, float]:
    """Sampling uncertainty of area and IoU from the changes of the last two levels: the larger change, and the
    rest of a geometric series through them (refinement of a tongue converges linearly: changes of 0.9 % per
    level with 5 % still to come, measured on a Gaussian spike); one quiet level alone is not trusted (it
    stopped 2.4 % below the converged area of the 1-D beam + pad region: a tongue left as it was while
    another was refined)."""
    out = []
    for col in (2, 3):
        prev, last = levels[-2][col], levels[-1][col]
        if not (math.isfinite(prev) and math.isfinite(last)):
            out.append(math.inf)
            continue
        q = last / prev if prev > 0 else 0.0
        rest = last * q / (1.0 - q) if q < 1.0 else math.inf
        out.append(max(prev, last, rest))
    return out[0], out[1]


def _evaluate(detach, d: np.ndarray):
    out = detach(d)
    if isinstance(out, FERegion):
        pts, st = np.column_stack([out.f_t, out.f_n]), list(out.statuses)
        pts[np.array([s not in BOUNDARY for s in st], dtype=bool)] = np.nan
    else:
        pts, st = out
    pts = np.asarray(pts, dtype=float).reshape(-1, 2)
    st = [str(s) for s in st]
    if len(pts) != len(d) or len(st) != len(d):
        raise ValueError(f"detach returned {len(pts)} points and {len(st)} statuses for {len(d)} directions")
    return pts, st


def _bisections(d, pts, st, load_tol, min_angle) -> list:
    """Mid-angle directions between cyclic neighbours that disagree."""
    th = _angles(d)
    r = np.hypot(pts[:, 0], pts[:, 1])
    out = []
    for i in range(len(d)):
        j = (i + 1) % len(d)
        gap = (th[j] - th[i]) % (2.0 * math.pi)
        if gap <= min_angle or not _disagree(r[i], r[j], st[i], st[j], load_tol):
            continue
        m = th[i] + 0.5 * gap
        out.append((math.cos(m), math.sin(m)))
    return out
