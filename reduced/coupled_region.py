"""Regions and load paths of :class:`reduced.CoupledSeta`: the first detachment along rays, scanned into rows,
and the state followed along a polyline (the state is elastic and path-independent inside the table, so a path
is the state at each sample; what depends on the path is where the pad first lets go)."""
from __future__ import annotations

import math
from collections import Counter

import numpy as np

from common import validate as _validate
from .errors import NoEquilibriumError
from .path import LoadPath, _at, _vertices
from .coupled_search import first_detachments
from .region import AdhesionRegion, LazyIntervals, normal_load_samples

_METHOD = ("first detachment along {rays} load rays on the tabulated guided-beam response (false position to 1e-12"
           "); rows are scan lines of that polygon{notes}")

_ADAPTIVE = ("first detachment along {rays} load rays placed adaptively on the tabulated guided-beam response ({seeds} "
             "either side of and between its tabulated rays, {levels} refinement levels; Newton to 1e-11); boundary "
             "sampling error <= {err:.1e} (estimated chord error of the polygon; its last level moved the boundary by "
             "{moved:.1e} and the area by {darea:.1e} relative); each ray beside a tabulated ray that ends 'inadmissible' "
             "ends at its first inadmissible load; rows are scan lines of that polygon{notes}")

#: the boundary's sampling tolerance in load units (``sigma_ad w b``): a gap between two rays is cut while the
#: polygon's estimated chord error across it exceeds this
RAY_TOL = 3e-5

#: smallest angle between two rays (rad): a jump of the boundary or a change of a ray's end is located to this
MIN_GAP = 1e-5

#: the most parts a gap is cut into at one level (a jump, a change of status or of the pad moment's sign: this
#: many; a smooth gap by the square root of its estimated error over the tolerance)
MAX_SPLIT = 32

#: refinement levels after the seeds (one detachment search each)
LEVELS = 2

#: neighbouring rays whose boundary loads differ by more than this fraction are a jump (no curvature estimate)
JUMP = 0.2

#: the seeds' largest angle between two rays (rad), and their offset either side of a tabulated ray
SEED_GAP = math.radians(4.0)
_JOINT = 1e-7

#: seeds of a model without a table (uniform in angle)
SEED_RAYS = 180


def _seeds(model):
    """First directions (sorted in ``[-pi, pi)``) and the table's own rays there (the joints of the interpolant):
    a ray just either side of every tabulated ray (the response is smooth between two tabulated rays; at one, only
    continuous in slope, and its reach jumps) and a few inside each bracket."""
    table = getattr(model, "table", None)
    if table is None:
        return -math.pi + (np.arange(SEED_RAYS) + 0.5) * 2.0 * math.pi / SEED_RAYS, np.empty(0)
    phi = table.phi
    width = np.diff(np.append(phi, phi[0] + 2.0 * math.pi))
    parts = np.maximum(2, np.ceil(width / SEED_GAP).astype(int))
    cnt = parts - 1
    j = np.repeat(np.arange(phi.size), cnt)
    frac = (np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt) + 1) / np.repeat(parts, cnt)
    seeds = np.concatenate([phi[j] + frac * width[j], phi - _JOINT, phi + _JOINT])
    return np.sort(_wrap(seeds)), np.sort(_wrap(phi))


def _wrap(phi):
    return np.mod(phi + math.pi, 2.0 * math.pi) - math.pi


def _signed_boundary(model, phi):
    """``(r, status, sign of the pad moment at the detachment)`` along ``phi``."""
    if hasattr(model, "_boundary"):
        return model._boundary(phi)
    r, status = model.boundary_along(phi)
    sign = np.zeros(phi.size)
    ok = (status == "detached") & np.isfinite(r)
    if ok.any():
        rr = r[ok] * (1.0 - 1e-12)
        sign[ok] = np.sign(model._response(rr * np.cos(phi[ok]), rr * np.sin(phi[ok]))["m_c"])
    return r, status, sign


def _gaps(phi, r, status, sign, joints, tol):
    """Per gap ``k`` (from ray ``k`` to ray ``k + 1``, cyclic): its width, how many parts to cut it into (0: none)
    and its estimated chord error (NaN for a gap across a jump or a change of status or sign, whose error is its
    edge's length)."""
    n = phi.size
    nxt = np.r_[1:n, 0]
    prv = np.r_[n - 1, 0:n - 1]
    gap = np.mod(phi[nxt] - phi, 2.0 * math.pi)
    x, y = r * np.cos(phi), r * np.sin(phi)
    r1 = r[nxt]
    fin = np.isfinite(r) & np.isfinite(r1)
    with np.errstate(invalid="ignore"):
        jump = ~fin | (np.abs(r - r1) > JUMP * np.maximum(r, r1))
    disc = jump | (status != status[nxt]) | (sign != sign[nxt])
    # a gap across a tabulated ray (the two rays either side of it): no curvature across, never cut
    j2 = np.concatenate([joints, joints + 2.0 * math.pi])
    joint = np.searchsorted(j2, phi + gap, "left") > np.searchsorted(j2, phi, "right")
    apart = disc | joint
    # chord error from the second difference of three rays on one smooth piece: a vertex at distance dev from the
    # chord of its neighbours (spans h_l, h_r) has curvature 2 dev / (h_l h_r) in angle, a gap of width h an error
    # curvature h^2 / 8
    ex, ey = x[nxt] - x[prv], y[nxt] - y[prv]
    with np.errstate(invalid="ignore", divide="ignore"):
        dev = np.abs(ex * (y - y[prv]) - ey * (x - x[prv])) / np.hypot(ex, ey)
        curv = np.where(~apart & ~apart[prv] & np.isfinite(dev), dev / (4.0 * gap[prv] * gap), 0.0)
    est = np.maximum(curv, curv[nxt]) * gap * gap
    edge = np.hypot(x[nxt] - x, y[nxt] - y)
    cut_disc = disc & ~joint & (gap > MIN_GAP) & ~(edge <= tol)
    cut_smooth = ~apart & (est > tol) & (gap > MIN_GAP)
    with np.errstate(invalid="ignore"):
        parts = np.where(cut_disc, MAX_SPLIT,
                         np.where(cut_smooth, np.clip(np.ceil(np.sqrt(est / tol)), 2, MAX_SPLIT), 0)).astype(int)
    # across a jump or a change of status or sign the boundary lies in the gap's sector between the two loads: the
    # edge is within the gap's arc of it (and within its own length)
    located = np.fmin(edge, np.fmax(r, r1) * gap)
    err = np.where(disc & ~joint, np.where(fin, located, np.inf), np.where(joint, 0.0, est))
    return gap, parts, err


def adaptive_polygon(model, tol: float = RAY_TOL):
    """Boundary ``(m, 2)`` of ``(f_t, f_n)`` from rays placed adaptively, each ray's status, and what the sampling
    says of its own error (``rays``, ``seeds``, ``levels``, ``error``: the largest estimated chord error left,
    ``moved``: the largest distance of the last level's boundary points from the polygon before them,
    ``area_change``: the relative change of the area over the last level).

    Seeds (:func:`_seeds`), then up to :data:`LEVELS` levels, each one detachment search along all the new rays:
    a gap between two rays whose statuses, pad-moment signs (the tongue's tip lies between) or boundary loads
    (a jump) differ is cut into :data:`MAX_SPLIT` parts until its edge is shorter than ``tol`` or its angle below
    :data:`MIN_GAP`; a smooth gap is cut where its chord error, estimated from the second difference at its ends,
    exceeds ``tol``."""
    phi, joints = _seeds(model)
    seeds = phi.size
    r, status, sign = _signed_boundary(model, phi)
    moved, area_change, levels = 0.0, 0.0, 0
    for _ in range(LEVELS):
        gap, parts, err = _gaps(phi, r, status, sign, joints, tol)
        k = np.flatnonzero(parts)
        if k.size == 0:
            break
        cnt = parts[k] - 1
        start = np.repeat(k, cnt)
        frac = (np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt) + 1) / np.repeat(parts[k], cnt)
        new = _wrap(phi[start] + frac * gap[start])
        rn, sn, gn = _signed_boundary(model, new)
        # what the level changed: the new points' distance from the edge they were placed on, and the area
        moved = _distance_from_edges(phi, r, start, new, rn)
        area_before = _area(phi, r)
        phi, r, status, sign = (np.concatenate(v) for v in ((phi, new), (r, rn), (status, sn), (sign, gn)))
        order = np.argsort(phi, kind="stable")
        phi, r, status, sign = phi[order], r[order], status[order], sign[order]
        area = _area(phi, r)
        area_change = abs(area - area_before) / area if area > 0 else 0.0
        levels += 1
    _, parts, err = _gaps(phi, r, status, sign, joints, tol)
    poly = np.column_stack([r * np.cos(phi), r * np.sin(phi)])
    return poly, status, {"rays": int(phi.size), "seeds": int(seeds), "levels": levels,
                          "error": float(np.max(err)) if err.size else 0.0, "moved": float(moved),
                          "area_change": float(area_change), "unconverged": int(np.count_nonzero(parts))}


def _distance_from_edges(phi, r, start, new, rn):
    """Largest distance of the new boundary points (at ``new``, ``rn``) from the edge of the old polygon (rays
    ``phi``, ``r``) that their gap ``start`` spanned (0 where a point or the edge is not finite)."""
    n = phi.size
    a = np.column_stack([r[start] * np.cos(phi[start]), r[start] * np.sin(phi[start])])
    j = (start + 1) % n
    b = np.column_stack([r[j] * np.cos(phi[j]), r[j] * np.sin(phi[j])])
    p = np.column_stack([rn * np.cos(new), rn * np.sin(new)])
    e = b - a
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.clip(np.sum((p - a) * e, axis=1) / np.sum(e * e, axis=1), 0.0, 1.0)
        d = np.hypot(*(p - a - t[:, None] * e).T)
    d = d[np.isfinite(d)]
    return float(d.max()) if d.size else 0.0


def _area(phi, r):
    """Area of the star polygon through the finite boundary points (shoelace)."""
    ok = np.isfinite(r)
    x, y = r[ok] * np.cos(phi[ok]), r[ok] * np.sin(phi[ok])
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))) if x.size > 2 else 0.0


#: the rays of a tabulated seta's one homing round (:func:`_homed_rays`)
HOMING_RAYS = 128


def ray_polygon(model, rays: int) -> tuple[np.ndarray, np.ndarray]:
    """Boundary ``(m, 2)`` of ``(f_t, f_n)`` from ``rays`` uniform directions, plus rays that home in on the top of
    the region (its tongue along the line where the pad moment vanishes, whose tip reaches ``f_n = 1``), and each
    ray's status.

    A ray on which the pad does not let go within the computed part contributes the last computed load (the
    polygon is then uncertified there: its status says why)."""
    phi = np.linspace(-math.pi, math.pi, rays, endpoint=False)
    if getattr(model, "_splines", None) is not None:  # a tabulated CoupledSeta
        phi, r_det, status = _homed_rays(model, phi, HOMING_RAYS)
    else:
        # the linear coupled beam, and models with their own searches (reduced.PaddedSeta): the uniform rays and
        # then the homing ones; the padded seta keeps the two rounds of 64 of its published regions
        r_det, status = model.boundary_along(phi)
        phi, r_det, status = _home_in_on_top(model, phi, r_det, status, rounds=2, per_round=64)
    return np.column_stack([r_det * np.cos(phi), r_det * np.sin(phi)]), status


def _homed_rays(model, phi, per_round: int):
    """The rays ``phi`` and those of :func:`_home_in_on_top` (one round of ``per_round``), their boundary loads and
    statuses, with one Newton pass for both sets: the homing rays are placed around the uniform ray whose scan
    bracket (by false position) has the largest ``f_n`` and refined with the uniform rays; where the detachment
    loads put the top on another uniform ray (a near tie of the estimates), the rays around that one are searched
    afresh. So the same rays and statuses as the uniform search followed by :func:`_home_in_on_top`, and each
    load within the search's tolerance of its crossing either way (a pass stops on the slowest ray, so the two
    differ by up to that tolerance, 1e-11 relative), except that a ray beside a tabulated ray that ends
    'inadmissible' is not checked for an earlier inadmissible load (:meth:`reduced.CoupledSeta._admissible_part`:
    it would add a fifth to the first region's time; the region's method says so)."""
    search = model._search(phi)
    first = search.brackets()
    with np.errstate(invalid="ignore"):  # (inf x 0: a ray along f_t without a crossing, masked below)
        f_n = first.estimate() * np.sin(phi)
    k_est = int(np.argmax(np.where(np.isfinite(f_n), f_n, -np.inf)))
    home = model._search(_homing_rays(phi, k_est, per_round)) if first.size else None
    both = first_detachments([first] if home is None else [first, home.brackets()])
    r_det, status, _ = model._outcome(search, *both[0], admissible=False)
    f = np.where(status == "detached", r_det * np.sin(phi), -np.inf)
    k = int(np.argmax(f))
    if not np.isfinite(f[k]):
        return phi, r_det, status
    if home is None or k != k_est:  # the estimate missed the top: home in on the one found
        home = model._search(_homing_rays(phi, k, per_round))
        both = [None, home.first_detachment()]
    r_h, status_h, _ = model._outcome(home, *both[1], admissible=False)
    return _merged(phi, r_det, status, [home.phi], [r_h], [status_h])


def _homing_rays(phi, k: int, count: int):
    """``count`` rays evenly inside the two gaps of the uniform rays ``phi`` either side of ray ``k``."""
    step = phi[1] - phi[0]
    lo, hi = phi[k] - step, phi[k] + step
    return lo + np.arange(1, count + 1) * ((hi - lo) / (count + 1))  # linspace(lo, hi, count + 2)[1:-1]


def _merged(phi, r_det, status, extra_phi, extra_r, extra_s):
    """The rays ``phi`` and the extra rays, with their loads and statuses, in order of direction from -pi."""
    phi, r_det, status = (np.concatenate([a, *b]) for a, b in ((phi, extra_phi), (r_det, extra_r), (status, extra_s)))
    order = np.argsort(np.mod(phi + math.pi, 2 * math.pi))
    return phi[order], r_det[order], status[order]


def _home_in_on_top(model, phi, r_det, status, rounds: int, per_round: int):
    """Add rays around the boundary point of largest ``f_n`` (``rounds`` zooms of ``per_round`` rays each, over
    the two ray gaps either side of it): the tongue's tip is narrower than any uniform ray spacing.

    A tabulated seta's one round of :data:`HOMING_RAYS` (a spacing of 1/129 of the uniform rays' around the tip;
    :func:`_homed_rays`) places the tip within 3e-5 of ``f_n = 1`` on the default seta; two rounds of 64 (the linear
    coupled beam's and the padded seta's) within 1.2e-6, at twice the searches' fixed cost, and the same IoU
    against a dense sampling to 1e-6 (docs/reduced.md). The rows between the top and ``f_n = 1``: the tip's rays
    (:class:`_TipLadder`)."""
    extra_phi, extra_r, extra_s = [], [], []
    f_n = np.where(status == "detached", r_det * np.sin(phi), -np.inf)
    k = int(np.argmax(f_n))
    if not np.isfinite(f_n[k]):
        return phi, r_det, status
    around, at = phi, k
    for _ in range(rounds):
        p = _homing_rays(around, at, per_round)
        r, st = model.boundary_along(p)
        extra_phi.append(p), extra_r.append(r), extra_s.append(st)
        f = np.where(st == "detached", r * np.sin(p), -np.inf)
        around, at = p, int(np.argmax(f))
    return _merged(phi, r_det, status, extra_phi, extra_r, extra_s)


#: most rays that refine the tongue's tip of one polygon (each one detachment search, placed only while a row lies
#: between the polygon's top and the bound of the tip: Illinois false position on the signed gap converges in 2-5 on
#: the family's setae)
TIP_STEPS = 24

#: the bound of the tip above the higher of its two rays is this many times the steeper side's slope in ``f_n`` per
#: radian times the angle between them (the tongue's sides are straight to first order near the tip: 1 would do)
TIP_SLOPE_SAFETY = 2.0


class _TipLadder:
    """The rays that refine the tongue's tip of a ray polygon, in the order they are searched (each depends on the
    last), and after each how high the boundary between them may reach.

    The tip lies between two adjacent detached rays whose pad moments at detachment have opposite signs (for Eq. 2
    it reaches ``f_n = 1`` on the ray where the moment vanishes; any crossing there is a corner of the boundary
    that the polygon's chord cuts off). Along the rays between them ``g = sign(m_c) (1 - f_n)`` at detachment
    changes sign (for Eq. 2, ``6 lam m_c``: smooth through the tip), so the rays step by Illinois false position on
    ``g``. After each ray: ``top``, the highest detachment load's ``f_n``, and ``bound``, the most the boundary between
    the bracket's two rays can reach (``f_n = 1``, since no load at ``f_n >= 1`` sticks, or, once the bracket is
    narrow, the higher end plus :data:`TIP_SLOPE_SAFETY` times the steeper side's slope times its angle).

    Deterministic: the ``k``-th ray is the same whatever rows asked for it, so a region uses the first rays its rows
    need and its result does not depend on which regions came before."""

    def __init__(self, model, poly, status):
        self.model, self.phi, self.r, self.status = model, [], [], []
        self.steps_done = False
        y = poly[:, 1]
        det = (status == "detached") & np.isfinite(y)
        f = np.where(det, y, -np.inf)
        k = int(np.argmax(f)) if f.size else 0
        self.pair = None
        self.bounds = [(float(f[k]), float(f[k]), float(f[k]))] if f.size else [(-math.inf,) * 3]
        n = poly.shape[0]
        if not f.size or not np.isfinite(f[k]) or n < 4:
            return
        near = np.array([(k - 2) % n, (k - 1) % n, k, (k + 1) % n, (k + 2) % n])
        sign = _vertex_signs(model, poly[near])
        angle = np.arctan2(poly[near, 1], poly[near, 0])
        cand = [c for c in (1, 3) if det[near[c]] and sign[c] * sign[2] < 0]
        if not cand:
            return  # no sign change beside the top: a smooth top, or one cut by a fold (the rows above are empty)
        c = max(cand, key=lambda i: y[near[i]])
        outer_k, outer_j = 4 - c, 2 * c - 2  # the top's other neighbour, and the far neighbour of j
        slopes = []
        for a, b in ((2, outer_k), (c, outer_j)):
            d = abs(math.remainder(angle[a] - angle[b], 2.0 * math.pi))
            if det[near[b]] and d > 0:
                slopes.append(abs(y[near[a]] - y[near[b]]) / d)
        self.slope = TIP_SLOPE_SAFETY * max(slopes) if slopes else math.inf
        phi_k = float(angle[2])
        phi_j = phi_k + math.remainder(float(angle[c]) - phi_k, 2.0 * math.pi)
        self.pair = (int(near[2]), int(near[c]))
        # bracket ends: (angle, g, f_n), unwrapped about the top's angle
        self.a = (phi_k, sign[2] * (1.0 - y[near[2]]), float(y[near[2]]))
        self.b = (phi_j, sign[c] * (1.0 - y[near[c]]), float(y[near[c]]))
        self.kept = 0
        self.bounds = [self._state(float(y[near[2]]))]

    def _state(self, top):
        """``(top, low, bound)``: the highest detachment load's ``f_n``, the lower of the bracket's two ends (the
        rows between are cut by an edge from the higher end across the tip: off by up to the tongue's width at the
        higher end) and the bound."""
        width = abs(self.b[0] - self.a[0])
        reach = max(self.a[2], self.b[2]) + self.slope * width
        bound = max(top, min(1.0, reach)) if math.isfinite(reach) else max(top, 1.0)
        return top, min(self.a[2], self.b[2]), bound

    def _step(self):
        (pa, ga, ya), (pb, gb, yb) = self.a, self.b
        x = pb - gb * (pb - pa) / (gb - ga) if gb != ga else 0.5 * (pa + pb)
        if not (min(pa, pb) < x < max(pa, pb)):
            x = 0.5 * (pa + pb)
        if not (min(pa, pb) < x < max(pa, pb)):  # the bracket is down to rounding
            self.steps_done = True
            return
        r, st, sg = _signed_boundary(self.model, np.array([_wrap(x)]))
        r, st, sg = float(r[0]), st[0], float(sg[0])
        self.phi.append(_wrap(x)), self.r.append(r), self.status.append(st)
        top = self.bounds[-1][0]
        if st != "detached" or not math.isfinite(r):
            self.steps_done = True  # the tip cannot be refined further: its bound stays
            self.bounds.append(self.bounds[-1])
            return
        y = r * math.sin(x)
        top = max(top, y)
        if sg == 0.0:  # the pad moment vanishes at this detachment: the tip itself
            self.a = self.b = (x, 0.0, y)
            self.steps_done = True
        else:
            g = sg * (1.0 - y)
            if (g > 0) == (ga > 0):  # Illinois: an end kept twice in a row counts half
                self.a = (x, g, y)
                self.b = (pb, 0.5 * gb if self.kept == -1 else gb, yb)
                self.kept = -1
            else:
                self.b = (x, g, y)
                self.a = (pa, 0.5 * ga if self.kept == 1 else ga, ya)
                self.kept = 1
        self.bounds.append(self._state(top))

    def rays_for(self, f_n):
        """How many of the refinement rays the rows ``f_n`` need (the fewest after which no row lies above the lower
        end of the tip's bracket and below its bound, searching more as needed, at most :data:`TIP_STEPS`), and
        ``(top, low, bound)`` after them."""
        m = 0
        while True:
            top, low, bound = self.bounds[m]
            if self.pair is None or not np.any((f_n > low) & (f_n < bound)):
                return m, top, low, bound
            if m + 1 >= len(self.bounds):
                if self.steps_done or len(self.phi) >= TIP_STEPS:
                    return m, top, low, bound
                self._step()
                if m + 1 >= len(self.bounds):
                    return m, top, low, bound
            m += 1

    def polygon(self, poly, status, m: int):
        """``poly`` and ``status`` with the first ``m`` refinement rays' loads inserted between the tip's two rays."""
        if m == 0:
            return poly, status
        k, j = self.pair
        n = poly.shape[0]
        first = k if (k + 1) % n == j else j  # the pair is (first, first + 1) cyclically
        phi0 = math.atan2(poly[first, 1], poly[first, 0])
        phi, r, st = np.array(self.phi[:m]), np.array(self.r[:m]), np.array(self.status[:m], dtype=object)
        order = np.argsort(np.mod(phi - phi0, 2.0 * math.pi))
        phi, r, st = phi[order], r[order], st[order]
        extra = np.column_stack([r * np.cos(phi), r * np.sin(phi)])
        return (np.concatenate([poly[:first + 1], extra, poly[first + 1:]]),
                np.concatenate([status[:first + 1], st, status[first + 1:]]))


def _vertex_signs(model, pts):
    """The sign of the pad moment at polygon vertices (loads at or just above their crossing), taken a hair inside
    (as :func:`_signed_boundary`; 0 where not finite)."""
    ok = np.all(np.isfinite(pts), axis=1)
    out = np.zeros(pts.shape[0])
    if ok.any():
        p = pts[ok] * (1.0 - 1e-12)
        out[ok] = np.sign(model._response(p[:, 0], p[:, 1])["m_c"])
    return out


def _crossings(poly: np.ndarray, f_n: np.ndarray):
    """Crossings of the closed polygon with the lines ``f_n = y`` (``f_n`` ascending), even-odd rule: the row
    index, ``x`` and polygon edge of every crossing, in the order of the edges (each edge's rows ascending)."""
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.concatenate([x0[1:], x0[:1]]), np.concatenate([y0[1:], y0[:1]])
    # an edge crosses the rows with min(y0, y1) <= y < max(y0, y1): a contiguous range of the sorted rows
    i0 = np.searchsorted(f_n, np.minimum(y0, y1), side="left")
    i1 = np.searchsorted(f_n, np.maximum(y0, y1), side="left")
    count = np.maximum(i1 - i0, 0)
    edge = np.repeat(np.arange(poly.shape[0]), count)
    start = np.repeat(i0 - np.concatenate([[0], np.cumsum(count)[:-1]]), count)
    row = start + np.arange(edge.size)
    y = f_n[row]
    with np.errstate(invalid="ignore"):  # (an edge to a vertex at infinity, the linear model's open sides: NaN)
        x = x0[edge] + (y - y0[edge]) * (x1[edge] - x0[edge]) / (y1[edge] - y0[edge])
    return row, x, edge


def _scan_rows(poly: np.ndarray, f_n: np.ndarray):
    """The polygon's crossings with the rows ``f_n`` (:func:`_crossings`) per row: their number, the smallest and
    the largest ``x`` with the edge of each (the first edge among equal smallest, the last among equal largest:
    the crossings sorted by row and then ``x``, stably) and, for the rows with more than two crossings, the
    sorted ``x`` of each (a dict row -> (k,) array).

    Without a sort where every crossing is finite (a reduction per row; only the rows cut more than twice are
    sorted); a polygon with non-finite vertices (the linear model's open sides) is sorted whole."""
    row, x, edge = _crossings(poly, f_n)
    n = f_n.size
    count = np.bincount(row, minlength=n)
    if not np.all(np.isfinite(x)):
        order = np.lexsort((x, row))
        row, x, edge = row[order], x[order], edge[order]
        first = np.minimum(np.concatenate([[0], np.cumsum(count)[:-1]]), max(x.size - 1, 0))
        last = np.maximum(np.cumsum(count) - 1, 0)
        if x.size == 0:
            return count, np.full(n, np.nan), np.full(n, np.nan), np.zeros(n, np.intp), np.zeros(n, np.intp), {}
        multi = {int(i): x[first[i]:last[i] + 1] for i in np.flatnonzero(count > 2)}
        return count, x[first], x[last], edge[first], edge[last], multi
    lo, hi = np.full(n, np.inf), np.full(n, -np.inf)
    np.minimum.at(lo, row, x)
    np.maximum.at(hi, row, x)
    e_lo, e_hi = np.full(n, poly.shape[0]), np.full(n, -1)
    at_lo, at_hi = x == lo[row], x == hi[row]
    np.minimum.at(e_lo, row[at_lo], edge[at_lo])
    np.maximum.at(e_hi, row[at_hi], edge[at_hi])
    none = count == 0
    lo[none], hi[none], e_lo[none], e_hi[none] = np.nan, np.nan, 0, 0
    multi = {}
    cut = count[row] > 2
    if cut.any():
        r, xs = row[cut], x[cut]
        order = np.lexsort((xs, r))
        r, xs = r[order], xs[order]
        bounds = np.flatnonzero(np.diff(r)) + 1
        multi = {int(rr[0]): xx for rr, xx in zip(np.split(r, bounds), np.split(xs, bounds))}
    return count, lo, hi, e_lo, e_hi, multi


class RowIntervals(LazyIntervals):
    """The stuck intervals of each row of a ray polygon's region, built when :attr:`reduced.AdhesionRegion.intervals`
    is first read (that attribute is then the tuple, one per row, of its ``(f_t_lo, f_t_hi)`` intervals: ``((lo,
    hi),)`` on a row with one interval, ``()`` on a row with none, the sorted crossings paired on a row cut more than
    twice). Some 2,000 rows are ~8,000 Python objects: 0.56 ms, 8.5 % of the default seta's first region (measured
    2026-12-24), and only the area, the robustness and the exports read them. It keeps copies of the rows' edges:
    what it builds is what the region held when it was made."""

    __slots__ = ("_lo", "_hi", "_multi")

    def __init__(self, lo, hi, multi):
        self._lo, self._hi, self._multi = np.array(lo, dtype=float), np.array(hi, dtype=float), dict(multi)
        for a in (self._lo, self._hi, *self._multi.values()):
            a.setflags(write=False)

    def build(self) -> tuple:
        rows = list(zip(zip(self._lo.tolist(), self._hi.tolist())))  # ((lo, hi),) per row
        for i in np.flatnonzero(np.isnan(self._lo)).tolist():
            rows[i] = ()
        for i, xs in self._multi.items():
            rows[i] = tuple(zip(xs[0::2].tolist(), xs[1::2].tolist()))
        return tuple(rows)

    def __getstate__(self):
        return self._lo, self._hi, self._multi

    def __setstate__(self, state):
        self._lo, self._hi, self._multi = state
        for a in (self._lo, self._hi, *self._multi.values()):
            a.setflags(write=False)


def region_from_rays(model, n: int, f_n_min: float, rays: int | str | None = None) -> AdhesionRegion:
    """The :class:`reduced.AdhesionRegion` of ``model`` from the first detachment along rays: placed adaptively
    (:func:`adaptive_polygon`) when ``rays`` is None or ``"adaptive"``, else ``rays`` uniform directions and the rays that home in on
    the tongue's tip (:func:`ray_polygon`)."""
    _validate.number("f_n_min", f_n_min, -100.0, 1.0, hi_open=True)
    window = model.source.get("f_n_min") if model.table is not None else None
    if window is not None and f_n_min < window - 1e-12:
        raise _validate.expected("f_n_min", f"a number >= {window:g}, the lowest normal load this CoupledSeta was "
                                 "tabulated for (calibrate it with a lower f_n_min)", f_n_min)
    rays = None if rays == "adaptive" else rays
    key = "adaptive" if rays is None else rays
    if key not in model._polygons:  # the polygon depends on the model and the rays only: kept for reuse
        if rays is None:
            poly, status, info = adaptive_polygon(model)
        else:
            (poly, status), info = ray_polygon(model, rays), None
        poly.setflags(write=False)
        status.setflags(write=False)
        model._polygons[key] = (poly, status) if info is None else (poly, status, info)
    poly, status = model._polygons[key][:2]
    info = model._polygons[key][2] if rays is None else None
    f_n = normal_load_samples(n, f_n_min)
    # the tongue's tip lies between two rays, higher than both (a corner the chord cuts off): while a row lies
    # between the polygon's top and where the tip may reach, rays refine it (:class:`_TipLadder`, kept with the
    # polygon); rows left there are uncertified, not empty
    tip_note, tip_open = "", np.zeros(f_n.shape, dtype=bool)
    y = poly[:, 1]
    fin = np.isfinite(y)
    top0 = -np.inf
    if fin.any():  # the highest detachment (the highest vertex, unless another status tops it)
        i = int(np.argmax(np.where(fin, y, -np.inf)))
        top0 = y[i] if status[i] == "detached" else np.max(np.where((status == "detached") & fin, y, -np.inf))
    if np.any((f_n > top0) & (f_n < 1.0)):
        ladder = model._polygons.get(("tip", key))
        if ladder is None:
            ladder = model._polygons[("tip", key)] = _TipLadder(model, poly, status)
        m, top, low, bound = ladder.rays_for(f_n)
        if ladder.pair is not None:
            poly, status = ladder.polygon(poly, status, m)
            tip_open = (f_n > top) & (f_n < bound)
            tip_note = (f"; the tongue's tip refined by {m} rays: its two sides' rays reach f_n = {low:.10f} and "
                        f"{top:.10f}, the boundary between them at most {bound:.10f}")
            rough = int(np.count_nonzero((f_n > low) & (f_n <= top)))
            if rough:
                tip_note += (f"; {rough} rows between the first two cut by one edge across the tip (off by up to the "
                             "tongue's width there)")
            if tip_open.any():
                tip_note += f"; uncertified: {int(tip_open.sum())} rows above them"
    # a ray that ends in a fold (the seta snaps) or lies flat ends the stuck states reached from zero: a boundary,
    # as the two-spring regions' collapse side; one that ran out of table or failed leaves the region uncertified
    tally = Counter(status.tolist())  # (one pass over the object array where a comparison per status is several)
    uncertified = np.zeros(status.shape, dtype=bool)
    for s in ("window", "failed"):
        if tally[s]:
            uncertified |= status == s
    count, x_lo, x_hi, edge_lo, edge_hi, multi = _scan_rows(poly, f_n)
    ok = (count >= 2) & (f_n < 1.0)
    lo = np.where(ok, x_lo, np.nan)
    hi = np.where(ok, x_hi, np.nan)
    edge_bad = uncertified | np.concatenate([uncertified[1:], uncertified[:1]])  # an edge touching an uncertified vertex
    open_lo = ok & edge_bad[edge_lo]
    open_hi = ok & edge_bad[edge_hi]
    many = ok & (count > 2)
    # a row cut into several stuck intervals: list them all (one interval elsewhere)
    intervals = RowIntervals(lo, hi, {i: multi[i] for i in np.flatnonzero(many).tolist()}) if many.any() else ()
    dth_lo, dth_hi = np.split(_rotation(model, np.concatenate([lo, hi]), np.concatenate([f_n, f_n])), 2)
    counts = {s: tally[s] for s in sorted(tally) if s != "detached"}
    words = {"inadmissible": "the seta lies flat before its pad lets go", "fold": "the seta snaps first",
             "window": "uncertified: beyond the table", "failed": "uncertified: the beam failed"}
    count_rays = status.size
    notes = "".join(f"; {v} of {count_rays} rays end '{k}' ({words[k]})" for k, v in counts.items()) + tip_note
    if info is None:
        sp = getattr(model, "_splines", None)
        if sp is not None and counts.get("inadmissible") and sp.flat_end.any():
            notes += ("; rays beside a tabulated ray that ends 'inadmissible' end at its reach or their detachment, "
                      "not checked for an earlier inadmissible load of the interpolated response (boundary_along "
                      "and rays='adaptive' are; docs/reduced.md)")
        method = _METHOD.format(rays=rays, notes=notes)
    else:
        method = _ADAPTIVE.format(rays=count_rays, seeds=info["seeds"], levels=info["levels"], err=info["error"],
                                  moved=info["moved"], darea=info["area_change"], notes=notes)
    # a row the closed polygon does not cross lies wholly outside it: no stuck load there (the top of a region
    # whose tongue ends below f_n = 1), not a missing boundary point
    empty = (count == 0) & (f_n < 1.0) & ~_beyond_uncertified(poly, uncertified, f_n) & ~tip_open
    return AdhesionRegion(f_n, lo, hi, dth_lo, dth_hi, method, model, intervals, open_lo, open_hi, empty)


def _beyond_uncertified(poly, uncertified, f_n):
    """Rows an uncertified vertex may reach: its ray stopped while stuck, so the boundary lies farther out along it,
    and a vertex at ``y > 0`` may reach the rows above it, one at ``y < 0`` those below (a vertex is ``r (cos phi,
    sin phi)``). Such rows are not known empty however the polygon crosses them."""
    y = poly[:, 1][uncertified]
    up, down = y[y > 0], y[y < 0]
    out = np.zeros(f_n.shape, dtype=bool)
    if up.size:
        out |= f_n > up.min()
    if down.size:
        out |= f_n < down.max()
    return out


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
