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


def _scan(poly: np.ndarray, y: float) -> np.ndarray:
    """Sorted x of the crossings of the polygon with the line f_n = y (even-odd rule), (2k,)."""
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    hit = (y0 <= y) != (y1 <= y)
    xs = x0[hit] + (y - y0[hit]) * (x1[hit] - x0[hit]) / (y1[hit] - y0[hit])
    return np.sort(xs)


def _overlap(a: np.ndarray, b: np.ndarray) -> float:
    """Total length of the intersection of two sorted interval lists given as flat crossing arrays."""
    total = 0.0
    for i in range(0, a.size - 1, 2):
        for j in range(0, b.size - 1, 2):
            total += max(0.0, min(a[i + 1], b[j + 1]) - max(a[i], b[j]))
    return total


def _boundary_points(poly: np.ndarray, per_edge: int = 20) -> np.ndarray:
    a, b = poly, np.roll(poly, -1, axis=0)
    s = np.linspace(0.0, 1.0, per_edge, endpoint=False)
    return (a[:, None, :] + s[None, :, None] * (b - a)[:, None, :]).reshape(-1, 2)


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
    area_a = area_b = inter = 0.0
    for y in ys:
        xa, xb = _scan(poly_a, y), _scan(poly_b, y)
        la = float(np.sum(xa[1::2] - xa[0::2])) if xa.size else 0.0
        lb = float(np.sum(xb[1::2] - xb[0::2])) if xb.size else 0.0
        area_a, area_b = area_a + la * dy, area_b + lb * dy
        inter += _overlap(xa, xb) * dy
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
