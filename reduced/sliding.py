"""The sliding limit on the reduced models: which mechanism bounds the stuck loads where (peel or slide).

A pad stays in place while it neither peels (Eq. 2-3, the model's own criterion) nor slides
(:class:`common.friction.FrictionLaw`, ``|f_t| <= mu (a - f_n)``). The sliding limit depends on the current load
only, and the set it allows is convex and holds zero load, so along a proportional path from zero the pad first
lets go at the smaller of the two limits: the region with sliding is the model's adhesion region cut by the
friction band, and each side of each row is labelled with the mechanism that bounds it. This composes with any
:class:`reduced.AdhesionRegion` (every reduced model's, the coupled seta's included) through its public
attributes; :func:`limited_rays` does the same for a ray-by-ray boundary (``CoupledSeta.boundary_along``).

Under load control a pad that reaches the limit slides without bound (quasi-statically the load cannot pass it),
so :func:`slide_onset` reports where a load path reaches it; the work sliding dissipates is defined under
displacement control, where the pad slides by as much as the limit requires (:mod:`reduced.array`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from common.friction import FrictionLaw


@dataclass(frozen=True)
class SlidingRegion:
    """The stuck loads with the sliding limit, sampled at the rows of the peel region.

    Attributes
    ----------
    f_n : (n,) normal loads (the peel region's rows)
    f_t_min, f_t_max : (n,) envelope of the stuck tangential loads (NaN where a side has no bound)
    bound_min, bound_max : (n,) object arrays, 'peel' or 'slide' (the mechanism bounding that side; '' where
        the row holds no stuck load or the side is unbounded)
    intervals : per row, the stuck ``(f_t_lo, f_t_hi)`` intervals
    open_min, open_max : (n,) the side is unbounded (open in the peel region and no sliding limit there)
    law : the friction law
    peel : the region without sliding (:class:`reduced.AdhesionRegion`)
    uncertified : the peel region lacks a boundary point (not an open side) on some row ``0 <= f_n < 1``
    """

    f_n: np.ndarray
    f_t_min: np.ndarray
    f_t_max: np.ndarray
    bound_min: np.ndarray
    bound_max: np.ndarray
    intervals: tuple = field(repr=False)
    open_min: np.ndarray = field(repr=False)
    open_max: np.ndarray = field(repr=False)
    law: FrictionLaw = field(repr=False)
    peel: object = field(repr=False)
    uncertified: bool = False

    @property
    def closed(self) -> bool:
        """True if no side below ``f_n = 1`` is unbounded and the peel region certifies a boundary point (or an
        open side, which sliding may bound) on both sides of every row ``0 <= f_n < 1`` (its own rule,
        :attr:`reduced.AdhesionRegion.closed`)."""
        return not bool(np.any((self.open_min | self.open_max)[self.f_n < 1])) and not self.uncertified

    @property
    def area(self) -> float:
        """Area (trapezoidal in ``f_n``, as :attr:`reduced.AdhesionRegion.area`); ``inf`` if not closed."""
        if not self.closed:
            return math.inf
        width = np.array([sum(hi - lo for lo, hi in iv) for iv in self.intervals])
        return float(0.5 * np.sum((width[1:] + width[:-1]) * np.diff(self.f_n)))

    def slide_fraction(self) -> float:
        """Fraction of the bounded sides (both sides of every row with stuck loads) that sliding bounds."""
        labels = np.concatenate([self.bound_min, self.bound_max])
        bounded = labels != ""
        return float(np.mean(labels[bounded] == "slide")) if bounded.any() else math.nan

    def rows(self) -> list:
        """One dict per row (``f_n``, ``f_t_min``, ``f_t_max``, ``bound_min``, ``bound_max``) for CSV or JSON."""
        return [{"f_n": float(a), "f_t_min": float(b), "f_t_max": float(c), "bound_min": str(d), "bound_max": str(e)}
                for a, b, c, d, e in zip(self.f_n, self.f_t_min, self.f_t_max, self.bound_min, self.bound_max)]


def _row_intervals(region, i) -> list:
    """Row ``i``'s stuck intervals of the peel region: an open side as an infinite end, a side without a boundary
    point (not open: the region does not certify it) as NaN."""
    lo_open, hi_open = bool(region.open_min[i]), bool(region.open_max[i])
    if region.intervals and region.intervals[i]:
        iv = [list(x) for x in region.intervals[i]]
    elif np.isfinite(region.f_t_min[i]) or np.isfinite(region.f_t_max[i]) or lo_open or hi_open:
        iv = [[float(region.f_t_min[i]), float(region.f_t_max[i])]]
    else:
        return []
    if lo_open:
        iv[0][0] = -math.inf
    if hi_open:
        iv[-1][1] = math.inf
    return iv


def _clip(a, b, s):
    """An interval ``[a, b]`` (NaN: an end not known) cut by ``[-s, s]``: ``(lo, hi, label_lo, label_hi)`` or None
    if nothing is left."""
    lo = a if math.isnan(a) else max(a, -s)
    hi = b if math.isnan(b) else min(b, s)
    if lo > hi:
        return None
    label = lambda x, y: "" if math.isnan(x) else ("slide" if x != y else "peel")  # noqa: E731
    return lo, hi, label(lo, a), label(hi, b)


def sliding_region(region, law: FrictionLaw) -> SlidingRegion:
    """The adhesion region ``region`` cut by the sliding limit of ``law``, each side labelled 'peel' or 'slide'.

    Parameters
    ----------
    region : reduced.AdhesionRegion
        Any reduced model's region (``model.adhesion_region(...)``).
    law : common.friction.FrictionLaw
        ``FrictionLaw()`` (no sliding) returns the same bounds, all labelled 'peel'.
    """
    if not isinstance(law, FrictionLaw):
        raise TypeError(f"law: expected a common.friction.FrictionLaw, got {type(law).__name__}")
    f_n = np.asarray(region.f_n, dtype=float)
    s = law.limit(f_n)
    n = f_n.size
    lo, hi = np.full(n, np.nan), np.full(n, np.nan)
    b_lo, b_hi = np.full(n, "", dtype=object), np.full(n, "", dtype=object)
    o_lo, o_hi = np.zeros(n, bool), np.zeros(n, bool)
    intervals = []
    for i in range(n):
        kept = [c for c in (_clip(a, b, float(s[i])) for a, b in _row_intervals(region, i)) if c is not None]
        intervals.append(tuple((float(a), float(b)) for a, b, _, _ in kept))
        if kept:
            lo[i], hi[i] = kept[0][0], kept[-1][1]
            b_lo[i], b_hi[i] = kept[0][2], kept[-1][3]
            o_lo[i], o_hi[i] = lo[i] == -math.inf, hi[i] == math.inf
            if o_lo[i]:
                lo[i], b_lo[i] = np.nan, ""
            if o_hi[i]:
                hi[i], b_hi[i] = np.nan, ""
    # a side the peel region leaves without a boundary point (not open) stays uncertified
    part = (f_n >= 0) & (f_n < 1)
    p_lo, p_hi = np.asarray(region.f_t_min, float), np.asarray(region.f_t_max, float)
    missing = part & ~region.empty & ((~np.isfinite(p_lo) & ~region.open_min) | (~np.isfinite(p_hi) & ~region.open_max))
    return SlidingRegion(f_n, lo, hi, b_lo, b_hi, tuple(intervals), o_lo, o_hi, law, region,
                         bool(np.any(missing)))


def limited_rays(phi, r_peel, law: FrictionLaw):
    """The first loss of contact along rays ``f = r (cos phi, sin phi)`` with the sliding limit: ``(r, mechanism)``
    with ``r = min(r_peel, r_slide)`` and mechanism 'peel' or 'slide' ('' where neither limit is reached:
    ``r = inf``). ``r_peel`` is the peel boundary along the same rays (e.g. ``CoupledSeta.boundary_along``)."""
    phi = np.asarray(phi, dtype=float)
    r_peel = np.broadcast_to(np.asarray(r_peel, dtype=float), phi.shape)
    r_slide = law.along(np.cos(phi), np.sin(phi))
    r = np.minimum(r_peel, r_slide)
    mech = np.where(r_slide < r_peel, "slide", np.where(np.isfinite(r_peel), "peel", "")).astype(object)
    return r, mech


@dataclass(frozen=True)
class SlideOnset:
    """Where a load path first reaches the sliding limit: path parameter ``t`` (NaN if never) and the load there."""

    t: float
    load: tuple


def slide_onset(path, law: FrictionLaw) -> SlideOnset:
    """First point of a load path (:class:`reduced.LoadPath`, loads piecewise linear in ``t`` between samples)
    where ``|f_t| = mu (a - f_n)``, solved exactly on the sample interval where it is crossed."""
    ft, fn, t = (np.asarray(getattr(path, k), dtype=float) for k in ("f_t", "f_n", "t"))
    if not law.active:
        return SlideOnset(math.nan, (math.nan, math.nan))
    g = np.abs(ft) - law.limit(fn)
    over = np.flatnonzero(g > 0)
    if over.size == 0:
        return SlideOnset(math.nan, (math.nan, math.nan))
    k = int(over[0])
    if k == 0:
        return SlideOnset(float(t[0]), (float(ft[0]), float(fn[0])))
    # on the sample interval the load is linear, |f_t| - limit is piecewise linear: bisect it to round-off
    a, b = 0.0, 1.0
    for _ in range(60):
        m = 0.5 * (a + b)
        fm_t, fm_n = ft[k - 1] + m * (ft[k] - ft[k - 1]), fn[k - 1] + m * (fn[k] - fn[k - 1])
        if abs(fm_t) - float(law.limit(fm_n)) > 0:
            b = m
        else:
            a = m
    x = 0.5 * (a + b)
    return SlideOnset(float(t[k - 1] + x * (t[k] - t[k - 1])),
                      (float(ft[k - 1] + x * (ft[k] - ft[k - 1])), float(fn[k - 1] + x * (fn[k] - fn[k - 1]))))
