"""Regions and load paths of :class:`reduced.CoupledSeta`: the first detachment along rays, scanned into rows,
and the state followed along a polyline (the state is elastic and path-independent inside the table, so a path
is the state at each sample; what depends on the path is where the pad first lets go)."""
from __future__ import annotations

import math

import numpy as np

from common import validate as _validate
from .errors import NoEquilibriumError
from .path import LoadPath, _at, _vertices
from .region import AdhesionRegion, normal_load_samples

_METHOD = ("first detachment along {rays} load rays on the tabulated guided-beam response (false position to 1e-12"
           "); rows are scan lines of that polygon{notes}")


def ray_polygon(model, rays: int) -> tuple[np.ndarray, np.ndarray]:
    """Boundary ``(m, 2)`` of ``(f_t, f_n)`` from ``rays`` uniform directions, plus rays that home in on the top of
    the region (its tongue along the line where the pad moment vanishes, whose tip reaches ``f_n = 1``), and each
    ray's status.

    A ray on which the pad does not let go within the computed part contributes the last computed load (the
    polygon is then uncertified there: its status says why)."""
    phi = np.linspace(-math.pi, math.pi, rays, endpoint=False)
    r_det, status = model.boundary_along(phi)
    phi, r_det, status = _home_in_on_top(model, phi, r_det, status)
    return np.column_stack([r_det * np.cos(phi), r_det * np.sin(phi)]), status


def _home_in_on_top(model, phi, r_det, status, rounds: int = 2, per_round: int = 64):
    """Add rays around the boundary point of largest ``f_n`` (``rounds`` zooms of ``per_round`` rays each): the
    tongue's tip is narrower than any uniform ray spacing."""
    extra_phi, extra_r, extra_s = [phi], [r_det], [status]
    f_n = np.where(status == "detached", r_det * np.sin(phi), -np.inf)
    k = int(np.argmax(f_n))
    if not np.isfinite(f_n[k]):
        return phi, r_det, status
    step = phi[1] - phi[0]
    lo, hi = phi[k] - step, phi[k] + step
    for _ in range(rounds):
        p = np.linspace(lo, hi, per_round + 2)[1:-1]
        r, st = model.boundary_along(p)
        extra_phi.append(p), extra_r.append(r), extra_s.append(st)
        f = np.where(st == "detached", r * np.sin(p), -np.inf)
        j = int(np.argmax(f))
        d = p[1] - p[0]
        lo, hi = p[j] - d, p[j] + d
    phi, r_det, status = (np.concatenate(x) for x in (extra_phi, extra_r, extra_s))
    order = np.argsort(np.mod(phi + math.pi, 2 * math.pi))
    return phi[order], r_det[order], status[order]


def _scan_rows(poly: np.ndarray, f_n: np.ndarray):
    """Crossings of the closed polygon with the lines ``f_n = y`` (``f_n`` ascending), even-odd rule: the row
    index, ``x`` and polygon edge of every crossing, sorted by row and then ``x``."""
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    # an edge crosses the rows with min(y0, y1) <= y < max(y0, y1): a contiguous range of the sorted rows
    i0 = np.searchsorted(f_n, np.minimum(y0, y1), side="left")
    i1 = np.searchsorted(f_n, np.maximum(y0, y1), side="left")
    count = np.maximum(i1 - i0, 0)
    edge = np.repeat(np.arange(poly.shape[0]), count)
    start = np.repeat(i0 - np.concatenate([[0], np.cumsum(count)[:-1]]), count)
    row = start + np.arange(edge.size)
    y = f_n[row]
    x = x0[edge] + (y - y0[edge]) * (x1[edge] - x0[edge]) / (y1[edge] - y0[edge])
    order = np.lexsort((x, row))
    return row[order], x[order], edge[order]


def region_from_rays(model, n: int, f_n_min: float, rays: int) -> AdhesionRegion:
    """The :class:`reduced.AdhesionRegion` of ``model`` from the first detachment along ``rays`` directions."""
    _validate.number("f_n_min", f_n_min, -100.0, 1.0, hi_open=True)
    window = model.source.get("f_n_min") if model.table is not None else None
    if window is not None and f_n_min < window - 1e-12:
        raise _validate.expected("f_n_min", f"a number >= {window:g}, the lowest normal load this CoupledSeta was "
                                 "tabulated for (calibrate it with a lower f_n_min)", f_n_min)
    if rays not in model._polygons:  # the polygon depends on the model and the ray count only: kept for reuse
        poly, status = ray_polygon(model, rays)
        poly.setflags(write=False)
        status.setflags(write=False)
        model._polygons[rays] = poly, status
    poly, status = model._polygons[rays]
    # a ray that ends in a fold (the seta snaps) or lies flat ends the stuck states reached from zero: a boundary,
    # as the two-spring regions' collapse side; one that ran out of table or failed leaves the region uncertified
    uncertified = (status == "window") | (status == "failed")
    f_n = normal_load_samples(n, f_n_min)
    row, x, edge = _scan_rows(poly, f_n)
    rows = np.arange(f_n.size)
    first, end = np.searchsorted(row, rows, side="left"), np.searchsorted(row, rows, side="right")
    count = end - first
    ok = (count >= 2) & (f_n < 1.0)
    last = np.maximum(end - 1, 0)
    first_c = np.minimum(first, max(x.size - 1, 0))
    lo = np.where(ok, x[first_c] if x.size else np.nan, np.nan)
    hi = np.where(ok, x[last] if x.size else np.nan, np.nan)
    edge_bad = uncertified | np.roll(uncertified, -1)  # an edge touching an uncertified vertex
    open_lo = ok & (edge_bad[edge[first_c]] if x.size else False)
    open_hi = ok & (edge_bad[edge[last]] if x.size else False)
    intervals = ()
    many = ok & (count > 2)
    if many.any():  # a row cut into several stuck intervals: list them all (one interval elsewhere)
        rows_iv = [((a, b),) if k else () for a, b, k in zip(lo.tolist(), hi.tolist(), ok.tolist())]
        for i in np.flatnonzero(many):
            a, b = first[i], end[i]
            rows_iv[i] = tuple(zip(x[a:b:2].tolist(), x[a + 1:b:2].tolist()))
        intervals = tuple(rows_iv)
    dth_lo, dth_hi = np.split(_rotation(model, np.concatenate([lo, hi]), np.concatenate([f_n, f_n])), 2)
    counts = {s: int(np.sum(status == s)) for s in sorted(set(status.tolist())) if s != "detached"}
    words = {"inadmissible": "the seta lies flat before its pad lets go", "fold": "the seta snaps first",
             "window": "uncertified: beyond the table", "failed": "uncertified: the beam failed"}
    notes = "".join(f"; {v} of {rays} rays end '{k}' ({words[k]})" for k, v in counts.items())
    # a row the closed polygon does not cross lies wholly outside it: no stuck load there (the top of a region
    # whose tongue ends below f_n = 1), not a missing boundary point
    empty = (count == 0) & (f_n < 1.0)
    return AdhesionRegion(f_n, lo, hi, dth_lo, dth_hi, _METHOD.format(rays=rays, notes=notes), model, intervals,
                          open_lo, open_hi, empty)


def _rotation(model, f_t, f_n):
    """Chord rotation at loads (NaN where ``f_t`` is NaN or the load is not covered)."""
    ok = np.isfinite(f_t)
    out = np.full(f_t.shape, np.nan)
    if ok.any():
        u_t, u_n, covered = model._displacement(f_t[ok], f_n[ok])
        theta = np.arctan2(math.sin(model.theta0) + u_n, math.cos(model.theta0) + u_t)
        out[ok] = np.where(covered, theta - model.theta0, np.nan)
    return out


def follow(model, points, n: int = 200) -> LoadPath:
    """The state along the polyline ``points`` (``(m, 2)`` of ``(f_t, f_n)``) from zero, ``n`` samples per segment.

    The work is the trapezoidal ``int f . du``; the pad lets go where the criterion first reaches 1 along the
    path (bisection to 1e-10 in the path parameter). A path that leaves the tabulated loads while the pad is
    still stuck raises :class:`reduced.errors.NoEquilibriumError` naming where; after the pad let go, states
    beyond the table are NaN.
    """
    n = _validate.count("n", n, 1)
    verts = _vertices(points)
    t = np.concatenate([np.linspace(i, i + 1, n + 1)[:-1] for i in range(len(verts) - 1)] + [[len(verts) - 1.0]])
    loads = _at(verts, t)
    crit = model.criterion(loads[:, 0], loads[:, 1])
    e = model.equilibrium(loads[:, 0], loads[:, 1])
    lost = np.flatnonzero((crit >= 1.0) | (loads[:, 1] >= 1.0))
    k_lost = int(lost[0]) if lost.size else t.size
    bad = np.flatnonzero(~e.admissible[:k_lost])
    if bad.size:
        k = int(bad[0])
        why = model.coverage(loads[k, 0], loads[k, 1]).item() or "an inadmissible chord angle"
        raise NoEquilibriumError(f"the load path leaves the tabulated loads near t = {t[k]:.6g}, (f_t, f_n) = "
                                 f"({loads[k, 0]:.6g}, {loads[k, 1]:.6g}) while the pad is stuck (ray end: {why})")
    stuck = np.arange(t.size) < k_lost
    du_t, du_n = np.diff(e.u_t), np.diff(e.u_n)
    fm = 0.5 * (loads[1:] + loads[:-1])
    work = np.concatenate([[0.0], np.cumsum(fm[:, 0] * du_t + fm[:, 1] * du_n)])
    detach_t, detach_load = math.nan, (math.nan, math.nan)
    if lost.size:
        detach_t, detach_load = _bisect(model, verts, t, k_lost)
    return LoadPath(loads[:, 0], loads[:, 1], t, e.dtheta, e.eps, e.m_c, e.energy, e.u_t, e.u_n, stuck,
                    e.admissible, work, detach_t, detach_load, ())


def _bisect(model, verts, t, k):
    if k == 0:
        return 0.0, (0.0, 0.0)
    a, b = t[k - 1], t[k]
    while b - a > 1e-10:
        m = 0.5 * (a + b)
        load = _at(verts, np.array([m]))[0]
        if load[1] < 1.0 and model.criterion(load[0], load[1]) < 1.0:
            a = m
        else:
            b = m
    load = _at(verts, np.array([0.5 * (a + b)]))[0]
    return float(0.5 * (a + b)), (float(load[0]), float(load[1]))
