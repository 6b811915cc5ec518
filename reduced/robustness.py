"""Robustness of adhesion (thesis Fig. 3.2b): the radius of the largest circle inside the region's
``f_n >= 0`` part.

The region at each sampled ``f_n`` is an interval ``[f_t_min, f_t_max]``, so the polygon is monotone in
``f_n`` and the inside test is an interpolation. A **convex** polygon (the usual case: every region of the
thesis figures) has its largest inscribed circle at the Chebyshev centre, the solution of the linear
programme ``max r`` subject to ``n_i . c + r <= n_i . a_i`` for every edge (outward unit normal ``n_i``),
solved exactly by HiGHS. Otherwise the circle is found by the cell-subdivision method of
*polylabel* (Garcia-Castellanos & Lombardo 2007; Mapbox 2016), vectorised over each generation of cells:
a cell of half-size ``h`` whose centre lies at signed distance ``d`` can hold no circle larger than
``d + h sqrt(2)``, so cells that cannot beat the best centre by 1e-2 of the best radius so far are dropped.
The centre is then polished by Nelder–Mead on the distance to the boundary segments near it, to ``tol``.
The result is optimal for the sampled polygon; the polygon approximates the region to ``O(df_n^2)``.
"""
from __future__ import annotations

import numpy as np


def _segments(f_n, lo, hi):
    """Boundary segments ``(m, 2, 2)`` of the monotone polygon, the bottom edge at ``f_n[0]`` included."""
    left = np.column_stack([lo, f_n])
    right = np.column_stack([hi, f_n])[::-1]
    ring = np.vstack([left, right, left[:1]])
    return np.stack([ring[:-1], ring[1:]], axis=1)


def _hole_trapezoids(f_n, gaps):
    """Trapezoids ``(m, 4, 2)`` (corners ``(f_t, f_n)``: bottom-left, bottom-right, top-right, top-left) that
    join each gap ``(a, b)`` between stuck intervals at one ``f_n`` to each overlapping gap at the next; a
    gap with no partner above or below is a flat trapezoid (a segment)."""
    traps = []
    for i, (g0, g1) in enumerate(zip(gaps[:-1], gaps[1:])):
        for a0, b0 in g0:
            for a1, b1 in g1:
                if a1 < b0 and a0 < b1:
                    traps.append([[a0, f_n[i]], [b0, f_n[i]], [b1, f_n[i + 1]], [a1, f_n[i + 1]]])
    for i, g in enumerate(gaps):
        for a, b in g:
            traps.append([[a, f_n[i]], [b, f_n[i]], [b, f_n[i]], [a, f_n[i]]])
    return np.array(traps, dtype=float).reshape(-1, 4, 2)


def _in_trapezoids(pts, traps):
    """True for each point ``(k, 2)`` inside some trapezoid of :func:`_hole_trapezoids`."""
    if traps.size == 0:
        return np.zeros(len(pts), dtype=bool)
    x, y = pts[:, 0, None], pts[:, 1, None]
    y0, y1 = traps[None, :, 0, 1], traps[None, :, 2, 1]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(y1 > y0, (y - y0) / (y1 - y0), 0.0)
    left = traps[None, :, 0, 0] + t * (traps[None, :, 3, 0] - traps[None, :, 0, 0])
    right = traps[None, :, 1, 0] + t * (traps[None, :, 2, 0] - traps[None, :, 1, 0])
    return np.any((y >= y0) & (y <= y1) & (x > left) & (x < right), axis=1)


def _trapezoid_segments(traps):
    """The edges ``(4 m, 2, 2)`` of the trapezoids."""
    return np.stack([traps, np.roll(traps, -1, axis=1)], axis=2).reshape(-1, 2, 2)


def _signed_distance(pts, seg, f_n, lo, hi, holes=None):
    """Distance from each point ``(k, 2)`` (as ``(f_t, f_n)``) to the polygon (minus the ``holes``
    trapezoids, whose edges ``seg`` must include), negative outside."""
    a = seg[None, :, 0, :]
    ab = seg[None, :, 1, :] - a
    ap = pts[:, None, :] - a
    t = np.clip(np.sum(ap * ab, axis=2) / np.maximum(np.sum(ab * ab, axis=2), 1e-300), 0.0, 1.0)
    d = np.sqrt(np.min(np.sum((ap - t[..., None] * ab) ** 2, axis=2), axis=1))
    y = pts[:, 1]
    inside = (y >= f_n[0]) & (y <= f_n[-1])
    inside &= (pts[:, 0] >= np.interp(y, f_n, lo)) & (pts[:, 0] <= np.interp(y, f_n, hi))
    if holes is not None:
        inside &= ~_in_trapezoids(pts, holes)
    return np.where(inside, d, -d)


def _convex(seg, tol=1e-12) -> bool:
    """True if the closed ring of segments turns one way only (collinear runs allowed)."""
    e = seg[:, 1] - seg[:, 0]
    e = e[np.hypot(e[:, 0], e[:, 1]) > 0]
    cross = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    return bool(np.all(cross <= tol) or np.all(cross >= -tol))


def _chebyshev_centre(seg):
    """Largest inscribed circle of a convex polygon by linear programming."""
    from scipy.optimize import linprog

    a = seg[:, 0]
    e = seg[:, 1] - a
    length = np.hypot(e[:, 0], e[:, 1])
    keep = length > 0
    a, e, length = a[keep], e[keep], length[keep]
    normal = np.column_stack([e[:, 1], -e[:, 0]]) / length[:, None]
    ring = np.vstack([a, a[:1]])
    area2 = np.sum(ring[:-1, 0] * ring[1:, 1] - ring[1:, 0] * ring[:-1, 1])
    if area2 < 0:  # clockwise ring: (e_y, -e_x) points inward
        normal = -normal
    a_ub = np.column_stack([normal, np.ones(len(length))])
    b_ub = np.sum(normal * a, axis=1)
    res = linprog([0.0, 0.0, -1.0], A_ub=a_ub, b_ub=b_ub, bounds=[(None, None), (None, None), (0, None)],
                  method="highs")
    if res.status != 0:
        raise RuntimeError(f"robustness LP failed: {res.message}")
    return float(res.x[2]), (float(res.x[0]), float(res.x[1]))


def _within(seg, pts, reach):
    """Segments that can be nearer than ``reach`` to some point of the bounding box of ``pts``."""
    c = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    half = 0.5 * float(np.hypot(*(pts.max(axis=0) - pts.min(axis=0))))
    length = np.hypot(*(seg[:, 1] - seg[:, 0]).T)
    d_end = np.minimum(np.hypot(*(seg[:, 0] - c).T), np.hypot(*(seg[:, 1] - c).T))
    return seg[d_end - length <= reach + half]


def largest_inscribed_circle(f_n, f_t_min, f_t_max, tol: float = 1e-7, gaps=None):
    """Radius and centre ``(f_t, f_n)`` of the largest circle inside the sampled region.

    Parameters
    ----------
    f_n : (n,) ascending normal loads (the ``f_n >= 0`` samples)
    f_t_min, f_t_max : (n,) the envelope of the stuck loads at each ``f_n``
    tol : absolute tolerance on the radius
    gaps : optional, per ``f_n`` a sequence of ``(a, b)``: loads inside the envelope that do not stick (the
        gaps between several stuck intervals); the circle avoids them (the trapezoids of
        :func:`_hole_trapezoids` joining gaps at consecutive ``f_n``)

    Returns
    -------
    (radius, (f_t, f_n)); ``(0.0, (nan, nan))`` for an empty or degenerate region.
    """
    f_n = np.asarray(f_n, dtype=float)
    lo = np.asarray(f_t_min, dtype=float)
    hi = np.asarray(f_t_max, dtype=float)
    if f_n.size < 2 or not np.any(hi > lo):
        return 0.0, (float("nan"), float("nan"))
    seg = _segments(f_n, lo, hi)
    holes = None
    if gaps is not None and any(len(g) for g in gaps):
        holes = _hole_trapezoids(f_n, gaps)
        seg = np.concatenate([seg, _trapezoid_segments(holes)])
    elif _convex(seg):
        return _chebyshev_centre(seg)
    x0, x1 = float(np.min(lo)), float(np.max(hi))
    y0, y1 = float(f_n[0]), float(f_n[-1])
    size = min(x1 - x0, y1 - y0)
    h = 0.5 * max(x1 - x0, y1 - y0) / 16
    xs = np.arange(x0 + h, x1 + h, 2 * h)
    ys = np.arange(y0 + h, y1 + h, 2 * h)
    cells = np.column_stack([g.ravel() for g in np.meshgrid(xs, ys)])
    # start from the middle of the widest interval
    k = int(np.argmax(hi - lo))
    best_pt = np.array([0.5 * (lo[k] + hi[k]), f_n[k]])
    best = float(_signed_distance(best_pt[None], seg, f_n, lo, hi, holes)[0])
    near = seg
    while cells.size and h > 0.25e-2 * max(best, 1e-12 * size):
        d = _signed_distance(cells, near, f_n, lo, hi, holes)
        j = int(np.argmax(d))
        if d[j] > best:
            best, best_pt = float(d[j]), cells[j].copy()
        alive = d + h * np.sqrt(2.0) > best * (1 + 1e-2)
        c = cells[alive]
        if c.size:
            near = _within(seg, c, float(np.max(d[alive])) + 2 * h * np.sqrt(2.0))
        h *= 0.5
        offs = np.array([[-h, -h], [h, -h], [-h, h], [h, h]])
        cells = (c[:, None, :] + offs[None, :, :]).reshape(-1, 2)
    if best <= 0:
        return 0.0, (float("nan"), float("nan"))
    return _polish(best_pt, best, seg, f_n, lo, hi, tol, holes)


def _polish(pt, r, seg, f_n, lo, hi, tol, holes=None):
    """Nelder–Mead on the distance to the boundary, restarted (with a fresh simplex, re-centred, on the
    segments within reach) until a restart gains less than ``tol``: NM alone stalls on the kinks of a
    max-min function."""
    from scipy.optimize import minimize

    p, best = np.asarray(pt, float), r
    scale = 2e-2 * r
    for _ in range(12):
        centre = p.copy()
        near = _within(seg, centre[None], 2.0 * best + 1e-12)

        def neg(q):
            if np.hypot(*(q - centre)) > best:  # outside the ball where ``near`` is complete
                return 0.0
            return -float(_signed_distance(q[None], near, f_n, lo, hi, holes)[0])

        res = minimize(neg, p, method="Nelder-Mead",
                       options={"xatol": tol, "fatol": 0.1 * tol,
                                "initial_simplex": p + scale * np.array([[0, 0], [1, 0], [0, 1]])})
        gain = -res.fun - best
        if gain > 0:
            p, best = res.x, -res.fun
        if gain < tol:
            break
        scale = max(0.3 * scale, 10 * tol)
    # the distance to *all* segments at the polished centre is the answer
    d = float(_signed_distance(p[None], seg, f_n, lo, hi, holes)[0])
    return max(d, 0.0), (float(p[0]), float(p[1]))
