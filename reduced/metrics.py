"""Adhesion regions compared: polygons in the dimensionless load plane ``(f_t, f_n)`` and their metrics.

Within the window ``f_n_min <= f_n <= 1``: area ratio, intersection over union (scan-line integration of the
polygons' interval sets, exact up to the ``n_lines`` sampling in ``f_n``) and the largest boundary distance
(symmetric Hausdorff distance between the boundaries inside the window). Any region given as a polygon can be
compared: a reduced :class:`~reduced.region.AdhesionRegion` (:func:`reduced_polygon`) or an FE region's points.
"""
from __future__ import annotations

import numpy as np

from common import validate


def reduced_polygon(region) -> np.ndarray:
    """Boundary of a reduced ``AdhesionRegion`` as (n, 2) ``(f_t, f_n)``, not closed: up the max side, down the
    min side (:meth:`reduced.AdhesionRegion.polygon` traversed the other way)."""
    return region.polygon()[:-1][::-1]


def _scan_lines(poly: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Sorted x of the crossings of the polygon with each line f_n = y (even-odd rule), ``(len(ys), k)`` padded
    with ``inf`` (k the most crossings of any line, even)."""
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    y = ys[:, None]
    hit = (y0 <= y) != (y1 <= y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = np.where(hit, x0 + (y - y0) * (x1 - x0) / (y1 - y0), np.inf)
    k = int(hit.sum(axis=1).max()) if hit.size else 0
    return np.sort(xs, axis=1)[:, :k]


def _lengths(x: np.ndarray) -> np.ndarray:
    """Per scan line, the total length of its intervals ``[x0, x1], [x2, x3], ...`` (inf-padded rows)."""
    lo, hi = x[:, 0::2], x[:, 1::2]
    ok = np.isfinite(lo) & np.isfinite(hi)
    with np.errstate(invalid="ignore"):
        return np.sum(np.where(ok, hi - lo, 0.0), axis=1)


def _overlaps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per scan line, the total length of the intersection of two interval lists (inf-padded rows)."""
    a_lo, a_hi, b_lo, b_hi = a[:, 0::2, None], a[:, 1::2, None], b[:, None, 0::2], b[:, None, 1::2]
    with np.errstate(invalid="ignore"):
        o = np.minimum(a_hi, b_hi) - np.maximum(a_lo, b_lo)
    ok = np.isfinite(a_lo) & np.isfinite(a_hi) & np.isfinite(b_lo) & np.isfinite(b_hi)
    return np.sum(np.where(ok & (o > 0), o, 0.0), axis=(1, 2))


def _boundary_points(poly: np.ndarray, per_edge: int = 20) -> np.ndarray:
    a, b = poly, np.roll(poly, -1, axis=0)
    s = np.linspace(0.0, 1.0, per_edge, endpoint=False)
    return (a[:, None, :] + s[None, :, None] * (b - a)[:, None, :]).reshape(-1, 2)


def boundary_distance(poly_a: np.ndarray, poly_b: np.ndarray, f_n_min: float = -0.5, step: float = 5e-5) -> float:
    """Symmetric Hausdorff distance between two closed polygons' boundaries in the window ``f_n_min <= f_n <= 1``,
    each edge sampled every ``step`` (to ``step / 2``; :func:`compare_regions` samples 20 points per edge, coarse on
    a polygon with long edges). Non-finite vertices are dropped."""
    from scipy.spatial import cKDTree

    def dense(p):
        p = p[np.all(np.isfinite(p), axis=1)]
        q = np.roll(p, -1, axis=0)
        k = np.maximum(1, np.ceil(np.hypot(*(q - p).T) / step).astype(int))
        i = np.repeat(np.arange(len(p)), k)
        t = (np.arange(k.sum()) - np.repeat(np.cumsum(k) - k, k)) / np.repeat(k, k)
        pts = p[i] + t[:, None] * (q - p)[i]
        return pts[(pts[:, 1] >= f_n_min) & (pts[:, 1] <= 1.0)]

    da, db = dense(poly_a), dense(poly_b)
    return float(max(cKDTree(db).query(da)[0].max(), cKDTree(da).query(db)[0].max()))


def compare_regions(poly_a: np.ndarray, poly_b: np.ndarray, f_n_min: float = -0.5,
                    n_lines: int = 2000) -> dict:
    """Area of each, area ratio ``A/B``, intersection over union and largest boundary distance.

    Parameters
    ----------
    poly_a, poly_b : ndarray, shape (n, 2)
        Closed boundaries ``(f_t, f_n)``.
    f_n_min : float
        Lower end of the window (the upper end is ``f_n = 1``, where every region closes).
    n_lines : int
        Scan lines in ``f_n`` (midpoint rule).
    """
    from scipy.spatial import cKDTree

    f_n_min = validate.number("f_n_min", f_n_min, hi=1.0, hi_open=True)
    n_lines = validate.count("n_lines", n_lines, 1)
    ys = f_n_min + (np.arange(n_lines) + 0.5) * (1.0 - f_n_min) / n_lines
    dy = (1.0 - f_n_min) / n_lines
    xa, xb = _scan_lines(np.asarray(poly_a, float), ys), _scan_lines(np.asarray(poly_b, float), ys)
    area_a, area_b = float(np.sum(_lengths(xa)) * dy), float(np.sum(_lengths(xb)) * dy)
    inter = float(np.sum(_overlaps(xa, xb)) * dy) if xa.shape[1] and xb.shape[1] else 0.0
    union = area_a + area_b - inter
    pa, pb = _boundary_points(poly_a), _boundary_points(poly_b)
    pa = pa[(pa[:, 1] >= f_n_min) & (pa[:, 1] <= 1.0)]
    pb = pb[(pb[:, 1] >= f_n_min) & (pb[:, 1] <= 1.0)]
    d_ab = cKDTree(pb).query(pa)[0].max() if len(pa) and len(pb) else np.nan
    d_ba = cKDTree(pa).query(pb)[0].max() if len(pa) and len(pb) else np.nan
    return {"area": area_a, "area_ref": area_b, "area_ratio": area_a / area_b if area_b else np.nan,
            "iou": inter / union if union else np.nan, "max_distance": float(max(d_ab, d_ba))}


def ray_targets(poly: np.ndarray, n: int) -> np.ndarray:
    """``n`` unit ray directions through points evenly spaced along a polygon's perimeter, by angle."""
    closed = np.vstack([poly, poly[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    q = (np.arange(n) + 0.5) / n * s[-1]
    pts = np.column_stack([np.interp(q, s, closed[:, 0]), np.interp(q, s, closed[:, 1])])
    d = pts / np.hypot(pts[:, 0], pts[:, 1])[:, None]
    return d[np.argsort(np.arctan2(d[:, 1], d[:, 0]))]


def ray_crossings(poly: np.ndarray, directions) -> np.ndarray:
    """Load magnitude ``t`` at which each ray ``f = t d`` from zero load first meets the polygon's boundary.

    Parameters
    ----------
    poly : ndarray, shape (m, 2)
        A closed boundary ``(f_t, f_n)`` (not repeated at the end), any orientation.
    directions : array_like, shape (k, 2)
        Ray directions (any length; ``t`` is in units of ``|d|``).

    Returns
    -------
    ndarray, shape (k,)
        The smallest ``t > 0`` where ``t d`` lies on an edge (``inf`` where the ray meets none): the boundary
        point along the ray, as an FE level finds its first detachment along the same ray.
    """
    d = np.asarray(directions, dtype=float).reshape(-1, 2)
    p0 = np.asarray(poly, dtype=float).reshape(-1, 2)
    if p0.shape[0] < 2:
        return np.full(d.shape[0], np.inf)
    e = np.roll(p0, -1, axis=0) - p0
    # t d = p0 + u e:  t = (p0 x e) / (d x e),  u = (p0 x d) / (d x e)
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    p_e = p0[:, 0] * e[:, 1] - p0[:, 1] * e[:, 0]
    p_d = p0[None, :, 0] * d[:, None, 1] - p0[None, :, 1] * d[:, None, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = p_e[None, :] / den
        u = p_d / den
    hit = (den != 0) & (t > 0) & (u >= 0) & (u <= 1)
    return np.min(np.where(hit, t, np.inf), axis=1)
