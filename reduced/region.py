"""Adhesion regions: the loads ``(f_t, f_n)`` that keep the pad stuck (thesis Fig. 3.2, 3.4, 3.6).

How the boundary is obtained
----------------------------
At a normal load ``f_n < 1`` the pad carries at most ``|m_c| = m* = (1 - f_n) / (6 lam)`` (Eq. 3).

* **Linear springs** (rigid, single linear spring, two springs): the boundary has ``m_c = +-m*``; the
  rotation follows explicitly, ``dtheta = m_c / (share K)``, and the tangential load from the moment balance
  ``(1 + eps)(f_n cos theta - f_t sin theta) = K dtheta`` — linear in ``f_t`` for ``k_t = inf``, a quadratic with
  extension (Eq. 9-10). No root-finding. Each boundary point is then certified to be the state reached from
  zero (:func:`reduced.branch.certified`, then 64 path samples for the few it cannot certify, then a re-solve on
  the branch; a point that is not the branch's state is dropped). ``m_c`` falls monotonically with ``f_t`` on a stable branch, so the stuck loads at each
  ``f_n`` are the interval between the two points.
* **Nonlinear spring** (Eq. 5): the candidates are the real roots of the cubic ``g(dtheta) = +-m*`` (each a
  closed-form load) together with the loads where radial loading ends exactly at a fold (the fold locus
  ``f_t = -sin(theta) g - cos(theta) g'``, ``f_n = cos(theta) g - sin(theta) g'``, solved for ``dtheta`` at each
  ``f_n`` by bracketing on a grid and bisection). Between consecutive candidates the stuck state is constant; it is
  evaluated on the branch from zero, so a region that a snap cuts into several intervals is reported as such.

A side with no boundary because the pad never reaches its limit before the seta lies flat (or stands over) is
**open** — the region is unbounded there — and is flagged (``open_min``, ``open_max``, ``closed``), with
``area = inf`` and ``robustness = NaN``; boundary points also need a chord of positive length, ``1 + eps > 0``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from common import validate
from .branch import certified, radial_branch, residual, sampled_first_root
from .mechanics import axial_load, moment_limit
from .spring_laws import CubicSpring

_LINEAR_METHOD = ("closed form: m_c = +-(1 - f_n)/(6 lam) gives dtheta explicitly, f_t from the {kind} "
                  "moment balance; every point certified on the branch from zero load")
_EXTENSIBLE_METHOD = ("candidates in closed form: both roots of the extensible moment balance (Eq. 10) at "
                      "m_c = +-(1 - f_n)/(6 lam), at the flat and the upright-over seta, the chord-collapse "
                      "load and the loads where the state is a double root (fold locus, a quartic); stuck "
                      "intervals between them evaluated on the branch from zero load")
_CUBIC_METHOD = ("cubic roots of g(dtheta) = +-(1 - f_n)/(6 lam) and the fold locus, each verified on the "
                 "branch from zero load; stuck intervals between them evaluated on that branch")


class LazyIntervals:
    """Rows' stuck intervals built on first use: :attr:`AdhesionRegion.intervals` holds one until it is first read
    and is then the tuple that :meth:`build` returns (a tuple from then on, for every reader)."""

    __slots__ = ()

    def build(self) -> tuple:
        raise NotImplementedError


class _Intervals:
    """The :attr:`AdhesionRegion.intervals` field: a tuple, stored as given, or a :class:`LazyIntervals` turned into
    its tuple when first read (the region stays frozen: the field cannot be set afterwards)."""

    def __get__(self, obj, objtype=None):
        if obj is None:
            return ()
        value = obj.__dict__.get("_intervals", ())
        if isinstance(value, LazyIntervals):
            value = obj.__dict__["_intervals"] = value.build()
        return value

    def __set__(self, obj, value):
        obj.__dict__["_intervals"] = () if isinstance(value, _Intervals) else value


@dataclass(frozen=True)
class AdhesionRegion:
    """The stuck set, sampled at normal loads ``f_n`` (ascending, from ``f_n_min`` to 1).

    Attributes
    ----------
    f_n : (n,) normal loads; ``f_n = 0`` is always a sample when ``f_n_min < 0``
    f_t_min, f_t_max : (n,) the interval of stuck tangential loads at each ``f_n`` (NaN where that side has no
        boundary); for a region with holes, the envelope of the intervals in ``intervals``
    dtheta_min, dtheta_max : (n,) chord rotation at those boundary points, rad
    open_min, open_max : (n,) True where that side has no boundary because the pad never reaches its moment
        limit: the seta lies flat (``f_t -> +inf``, ``open_max``) or stands over (``f_t -> -inf``, ``open_min``)
        first, and every load beyond stays stuck — the region is unbounded there
    intervals : per ``f_n``, the tuple of stuck ``(f_t_lo, f_t_hi)`` intervals
    method : how the boundary was obtained
    model : the seta model
    empty : (n,) True where the row is known to hold no stuck load (its NaN sides are not missing boundary points
        but an empty row: the closed boundary of a ray polygon passes below it); default all False
    """

    f_n: np.ndarray
    f_t_min: np.ndarray
    f_t_max: np.ndarray
    dtheta_min: np.ndarray
    dtheta_max: np.ndarray
    method: str
    model: object = field(repr=False)
    intervals: tuple = field(default=_Intervals(), repr=False)
    open_min: np.ndarray | None = field(default=None, repr=False)
    open_max: np.ndarray | None = field(default=None, repr=False)
    empty: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self):
        for name in ("open_min", "open_max", "empty"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.zeros(self.f_n.shape, dtype=bool))

    @property
    def closed(self) -> bool:
        """True if no side is open at any sampled ``f_n < 1`` (``open_min``, ``open_max``) and both boundary
        points exist at every sampled ``0 <= f_n < 1``.

        A boundary point is missing there when the pad would need a chord rotation outside ``0 < theta < pi`` or
        a chord of non-positive length to let go (the seta lies flat, stands over or its chord collapses first,
        e.g. when ``1/(6 lam k_c)``, the rotation at the ``f_n = 0`` boundary, exceeds ``theta0``), or when the
        boundary is not the state reached from zero (the radial branch snaps first). Either way the sampled
        points do not bound the region there: ``area`` is ``inf`` and ``robustness`` NaN (the sampled polygon
        would only give lower bounds). Below ``f_n = 0`` a row may rightly hold no stuck load at all (the
        compressed seta buckles: the bottom of thesis Fig. 3.6)."""
        flagged = bool(np.any((self.open_min | self.open_max)[self.f_n < 1]))
        return not flagged and not self._unbounded_above_zero

    @property
    def _unbounded_above_zero(self) -> bool:
        """True if a side is open or has no boundary point at some sampled ``0 <= f_n < 1`` (a row known to be
        empty has none and needs none)."""
        part = (self.f_n >= 0) & (self.f_n < 1)
        bounded = (np.isfinite(self.f_t_min) & np.isfinite(self.f_t_max) & ~self.open_min & ~self.open_max) | self.empty
        return not bool(np.all(bounded[part]))

    @cached_property
    def area(self) -> float:
        """Area of the sampled region (trapezoidal rule in ``f_n``; rows with no stuck load count 0);
        ``inf`` for an open region."""
        if not self.closed:
            return math.inf
        if self.intervals:
            width = np.array([sum(hi - lo for lo, hi in iv) for iv in self.intervals])
        else:
            width = np.nan_to_num(self.f_t_max - self.f_t_min)
        return float(0.5 * np.sum((width[1:] + width[:-1]) * np.diff(self.f_n)))

    @cached_property
    def _robust(self):
        from .robustness import largest_inscribed_circle

        if self.f_n[0] > 0:  # the definition needs the whole f_n >= 0 part: sample it afresh
            return self.model.adhesion_region(n=self.f_n.size, f_n_min=0.0)._robust
        if self._unbounded_above_zero:
            return math.nan, (math.nan, math.nan)
        keep = (self.f_n >= 0) & np.isfinite(self.f_t_min) & np.isfinite(self.f_t_max)
        gaps = None
        if self.intervals:  # loads inside the envelope that do not stick: the circle must avoid them
            gaps = [tuple((a[1], b[0]) for a, b in zip(iv[:-1], iv[1:]) if b[0] > a[1])
                    for iv, k in zip(self.intervals, keep) if k]
        return largest_inscribed_circle(self.f_n[keep], self.f_t_min[keep], self.f_t_max[keep], gaps=gaps)

    @property
    def robustness(self) -> float:
        """Radius of the largest circle inside the region's ``f_n >= 0`` part (Fig. 3.2b); computed on
        first access (from a fresh sampling from ``f_n = 0`` when ``f_n_min > 0``). NaN when that part is
        open or lacks a boundary point (see ``closed``): the sampled polygon does not hold the circle then."""
        return self._robust[0]

    @property
    def robustness_center(self) -> tuple[float, float]:
        """``(f_t, f_n)`` of that circle's centre."""
        return self._robust[1]

    @cached_property
    def max_rotation(self) -> float:
        """Largest ``|dtheta|`` (rad) over the boundary points — over the whole stuck set, since ``m_c`` is
        monotone in ``f_t`` on a stable branch. A check on the model's validity (a linear spring fitted for
        small rotations; the two-spring mapping of a beam)."""
        d = np.abs(np.concatenate([self.dtheta_min, self.dtheta_max]))
        return float(np.nanmax(d)) if np.isfinite(d).any() else math.nan

    @cached_property
    def max_strain(self) -> float:
        """Largest ``|eps|`` (chord strain) over the boundary points; 0 for inextensible models."""
        ok = np.isfinite(self.f_t_min) & np.isfinite(self.f_t_max)
        if not ok.any():
            return math.nan
        e = self.model.equilibrium(np.concatenate([self.f_t_min[ok], self.f_t_max[ok]]),
                                   np.concatenate([self.f_n[ok], self.f_n[ok]]))
        return float(np.nanmax(np.abs(e.eps))) if np.isfinite(e.eps).any() else math.nan

    def polygon(self) -> np.ndarray:
        """Closed boundary polyline ``(m, 2)`` of ``(f_t, f_n)``: up the left edge, down the right (rows with
        both boundary points only)."""
        ok = np.isfinite(self.f_t_min) & np.isfinite(self.f_t_max)
        left = np.column_stack([self.f_t_min[ok], self.f_n[ok]])
        right = np.column_stack([self.f_t_max[ok], self.f_n[ok]])[::-1]
        return np.vstack([left, right, left[:1]])


def normal_load_samples(n: int, f_n_min: float) -> np.ndarray:
    """``n`` evenly spaced normal loads from ``f_n_min`` to 1, with 0 added when it lies inside."""
    f_n = np.linspace(f_n_min, 1.0, n)
    if f_n_min < 0 and not np.any(f_n == 0):
        f_n = np.sort(np.append(f_n, 0.0))
    return f_n


#: the most normal-load samples of a region: about 2.2 kB each with its robustness (measured: 281 MB peak at 1e5),
#: so 1e6 stays near 2 GB; at 1e7 the robustness alone needed more than 10 GB
MAX_SAMPLES = 1_000_000


def adhesion_region(model, n: int = 400, f_n_min: float = -0.5) -> AdhesionRegion:
    """Adhesion region of ``model`` at ``n`` normal loads (3 to :data:`MAX_SAMPLES`) from ``f_n_min`` (< 1) to 1."""
    n = validate.count("n", n, 3, MAX_SAMPLES)
    f_n_min = validate.real("f_n_min", f_n_min)
    if not -100.0 <= f_n_min < 1:
        raise ValueError(f"f_n_min: expected a number in [-100, 1) (no load with f_n >= 1 sticks, and a pad pressed a "
                         f"hundred times its pull-off force is outside the model), got {f_n_min!r}")
    f_n = normal_load_samples(n, f_n_min)
    if isinstance(getattr(model, "spring_law", None), CubicSpring):
        return _cubic_region(model, f_n)
    return _linear_region(model, f_n)


def boundary_load(f_n, dtheta, moment, theta0, k_t):
    """Tangential load at which rotation ``dtheta`` balances ``moment`` (the spring's total ``g``) under
    normal load ``f_n``: the root of ``(1 + (f_t c + f_n s)/k_t)(f_n c - f_t s) = moment`` continuous with
    the inextensible ``f_t = (f_n c - moment)/s``; NaN where the quadratic has no real root."""
    theta = theta0 + dtheta
    c, s = np.cos(theta), np.sin(theta)
    if math.isinf(k_t):
        return (f_n * c - moment) / s
    qa = -c * s / k_t
    qb = -s * (1.0 + f_n * s / k_t) + f_n * c * c / k_t
    qc = f_n * c * (1.0 + f_n * s / k_t) - moment
    disc = qb * qb - 4.0 * qa * qc
    with np.errstate(invalid="ignore"):
        return np.where(disc >= 0, -2.0 * qc / (qb + np.copysign(np.sqrt(np.maximum(disc, 0)), qb)), np.nan)


def _linear_region(model, f_n) -> AdhesionRegion:
    if math.isfinite(model.tensile_stiffness) and math.isfinite(model.stiffness):
        return _extensible_region(model, f_n)
    m_star = moment_limit(f_n, model.lam)
    k_t = model.tensile_stiffness
    sides = []
    for sign in (1.0, -1.0):
        m_c = np.where(m_star >= 0, sign * m_star, np.nan)
        if math.isinf(model.stiffness):
            dtheta = np.zeros_like(f_n)
            moment = m_c
        else:
            moment = m_c / model.pad_share
            dtheta = moment / model.stiffness
        f_t = boundary_load(f_n, dtheta, moment, model.theta0, k_t)
        inside = (model.theta0 + dtheta > 0) & (model.theta0 + dtheta < math.pi)
        ok = np.isfinite(f_t) & inside
        with np.errstate(invalid="ignore"):  # the chord must keep a positive length: 1 + eps > 0
            ok &= 1.0 + axial_load(f_t, f_n, model.theta0 + dtheta) / k_t > 0
        if not math.isinf(model.stiffness):
            ok = _on_branch(model, f_t, f_n, dtheta, ok)
        is_open = _open_side(model, f_n, sign, ~inside & (m_star > 0))
        sides.append((np.where(ok, f_t, np.nan), np.where(ok, dtheta, np.nan), is_open))
    (lo, dlo, open_lo), (hi, dhi, open_hi) = sides
    kind = "linear (k_t = inf)" if math.isinf(k_t) else "quadratic (extension, Eq. 10)"
    if math.isinf(model.stiffness):
        kind = "linear rigid-wedge"
    return AdhesionRegion(f_n, lo, hi, dlo, dhi, _LINEAR_METHOD.format(kind=kind), model,
                          open_min=open_lo, open_max=open_hi)


def boundary_loads(f_n, dtheta, moment, theta0, k_t):
    """Both roots ``(2, ...)`` of the quadratic of :func:`boundary_load` in ``f_t`` (finite ``k_t``): every
    tangential load at which rotation ``dtheta`` balances ``moment``; NaN where a root is not real."""
    theta = theta0 + dtheta
    c, s = np.cos(theta), np.sin(theta)
    qa = -c * s / k_t
    qb = -s * (1.0 + f_n * s / k_t) + f_n * c * c / k_t
    qc = f_n * c * (1.0 + f_n * s / k_t) - moment
    disc = qb * qb - 4.0 * qa * qc
    with np.errstate(invalid="ignore", divide="ignore"):
        q = -0.5 * (qb + np.copysign(np.sqrt(np.maximum(disc, 0)), qb))
        r1 = np.where(qa != 0, q / qa, np.nan)
        r2 = qc / q
    real = disc >= 0
    return np.where(real, r1, np.nan), np.where(real, r2, np.nan)


def _extensible_region(model, f_n) -> AdhesionRegion:
    """Linear spring with finite ``k_t``: the stuck set at each ``f_n`` can end where the chord collapses
    (``1 + eps -> 0``, where ``dtheta -> 0`` and ``m_c -> 0``: a load component ``-k_t`` along the unloaded
    chord) and can have several intervals, so the boundary is found as the cubic one is: every load where the
    state can change its stuck status is a candidate (both roots of the moment balance at ``m_c = +-m*``, at
    the flat and the upright-over seta, and the collapse load), and the stuck state between consecutive
    candidates is evaluated on the branch from zero load."""
    k, share, theta0, k_t = model.stiffness, model.pad_share, model.theta0, model.tensile_stiffness
    m_star = moment_limit(f_n, model.lam)
    cand, cand_dth = [], []
    for dth in ([m_star / (share * k), -m_star / (share * k)]
                + [np.full(f_n.shape, -theta0), np.full(f_n.shape, math.pi - theta0)]):
        for ft in boundary_loads(f_n, dth, k * dth, theta0, k_t):
            cand.append(ft)
            cand_dth.append(dth)
    if math.cos(theta0) > 1e-12:  # the chord collapses at f_t cos(theta0) + f_n sin(theta0) = -k_t
        cand.append(-(k_t + f_n * math.sin(theta0)) / math.cos(theta0))
        cand_dth.append(np.zeros(f_n.shape))
    folds, fold_dth = _extensible_fold_locus(model, f_n)
    cand = np.column_stack(cand + folds)
    cand_dth = np.column_stack(cand_dth + fold_dth)
    return _intervals_region(model, f_n, cand, cand_dth, _EXTENSIBLE_METHOD)


def _stuck(model, f_t, f_n):
    """``model.equilibrium(f_t, f_n).stuck`` (flat arrays) for a linear spring with finite ``k_t``.

    Stuck means: the first root of ``R(.; 1)`` in the direction of motion lies within ``|dtheta| <= X* =
    m* / (pad_share k)`` (with a chord of positive length there). So it is decided by whether ``R`` has a root on
    the segment from 0 to ``d X*`` (clipped to the admissible chord angles): ``dR/dx = k + |f| cos psi + (|f|^2 / k_t)
    cos 2 psi`` (``psi = phi - theta``) is a quadratic in ``cos psi``, so its zeros — at most four per turn — are in
    closed form, ``R`` is monotone between them, and a root exists iff ``R`` changes sign (or vanishes) on one of
    those pieces. Where a root exists but may sit on a collapsed chord (``|f| >= k_t``), and for a straight state at
    zero rotation, :func:`reduced.branch.radial_branch` decides (so that every probe answers as
    ``equilibrium().stuck`` does, also where that solver misses a root within ``1e-4`` of the chord's collapse)."""
    spring, theta0, k_t, share, k = model.spring_law, model.theta0, model.tensile_stiffness, model.pad_share, \
        model.spring_law.k
    f_t, f_n = np.asarray(f_t, dtype=float), np.asarray(f_n, dtype=float)
    out = np.zeros(f_t.shape, dtype=bool)
    m_star = moment_limit(f_n, model.lam)
    r0, _ = residual(np.zeros_like(f_t), f_t, f_n, theta0, k_t, spring)
    fmag = np.hypot(f_t, f_n)
    d = np.where(r0 < 0, 1.0, -1.0)
    edge_lo, edge_hi = -theta0 * (1 - 1e-12), (math.pi - theta0) * (1 - 1e-12)  # the branch solver's range
    end = np.clip(d * np.where(m_star > 0, m_star / (share * k), 0.0), edge_lo, edge_hi)
    a, b = np.minimum(0.0, end), np.maximum(0.0, end)
    pts = np.sort(np.column_stack([a, _critical_rotations(f_t, f_n, theta0, k, k_t, a, b), b]), axis=1)  # NaN last
    r, _ = residual(pts, f_t[:, None], f_n[:, None], theta0, k_t, spring)
    valid = np.isfinite(pts)
    sg = np.sign(r)
    change = valid[:, 1:] & valid[:, :-1] & ((sg[:, 1:] != sg[:, :-1]) | (sg[:, 1:] == 0) | (sg[:, :-1] == 0))
    has_root = change.any(axis=1)
    ok = (r0 != 0) & (f_n < 1) & (m_star > 0) & (fmag > 0) & np.all(np.isfinite(r) | ~valid, axis=1)
    sure = ok & (~has_root | (fmag < k_t))  # below |f| = k_t the chord cannot collapse: 1 + eps >= 1 - |f|/k_t > 0
    out[sure] = has_root[sure]
    rest = np.flatnonzero(~sure)
    if rest.size:
        br = radial_branch(spring, theta0, f_t[rest], f_n[rest], k_t, watch_folds=False)
        out[rest] = model._state(f_t[rest], f_n[rest], br.dtheta, br.tangent, br.snapped, br.snap_load, br.snap_from,
                                 br.snap_to, br.bifurcated).stuck
    return out


def _critical_rotations(f_t, f_n, theta0, k, k_t, a, b):
    """The chord rotations strictly inside ``(a, b)`` where ``dR/dx = 0`` for a linear spring ``k`` (NaN-padded,
    ``(n, 4)``): ``cos psi`` solves ``(2 |f|^2 / k_t) c^2 + |f| c + k - |f|^2 / k_t = 0``, ``psi = +-acos c + 2 pi n``,
    ``dtheta = phi - psi - theta0``; ``(a, b)`` is shorter than a turn, so each family has at most one point in it."""
    f = np.hypot(f_t, f_n)
    A, B, C = 2.0 * f * f / k_t, f, k - f * f / k_t
    disc = B * B - 4.0 * A * C
    with np.errstate(invalid="ignore", divide="ignore"):
        q = -0.5 * (B + np.sqrt(disc))  # B >= 0: the root without cancellation, the other from Vieta
        c = np.column_stack([q / A, C / q])
    c = np.where((disc >= 0)[:, None] & (np.abs(c) <= 1), c, np.nan)
    psi = np.arccos(c)
    x0 = (np.arctan2(f_n, f_t) - theta0)[:, None] - np.concatenate([psi, -psi], axis=1)
    x = x0 + 2.0 * math.pi * np.ceil((a[:, None] - x0) / (2.0 * math.pi))
    return np.where((x > a[:, None]) & (x < b[:, None]), x, np.nan)


def _extensible_fold_locus(model, f_n, n_grid=1200, n_iter=16):
    """Loads at which the state at ``s = 1`` is a double root of ``R`` (``R = 0``, ``dR/dx = 0``): there the
    first root in the direction of motion jumps, and with it the stuck state. With ``u = p``, ``v = h`` the
    load components along and across the chord and ``w = 1 + u / k_t``, ``R = 0`` is ``v = g / w`` and
    ``dR/dx = 0`` becomes the quartic ``w^4 - w^3 + (g' / k_t) w^2 - g^2 / k_t^2 = 0``; each real root
    ``w > 0`` at rotation ``x`` is a point ``f_t = u cos theta - v sin theta``, ``f_n = u sin theta +
    v cos theta`` of the locus. Its branches (roots ranked by ``w``) are bracketed against each ``f_n`` on
    ``n_grid`` rotations and refined by regula falsi. Returns lists of ``(n,)`` arrays (NaN = none): loads, rotations."""
    spring, theta0, k_t = model.spring_law, model.theta0, model.tensile_stiffness

    def roots(x):
        """The quartic's real roots ``w > 0`` at each rotation, ranked (NaN = none): its companion eigenvalues."""
        g, dg = spring.moment(x), spring.tangent(x)
        comp = np.zeros(x.shape + (4, 4))
        comp[..., 0, :] = np.stack([np.ones_like(x), -dg / k_t, np.zeros_like(x), g * g / k_t**2], axis=-1)
        comp[..., 1, 0] = comp[..., 2, 1] = comp[..., 3, 2] = 1.0
        w = np.linalg.eigvals(comp)
        real = (np.abs(w.imag) <= 1e-9 * np.maximum(1.0, np.abs(w.real))) & (w.real > 0)
        w = np.sort(np.where(real, w.real, np.inf), axis=-1)
        return np.where(np.isinf(w), np.nan, w)

    def loads_at(x, w):
        u, v = k_t * (w - 1.0), spring.moment(x) / w
        th = theta0 + x
        return u * np.cos(th) - v * np.sin(th), u * np.sin(th) + v * np.cos(th)

    def branch_root(x, w_a, w_b, j):
        """Root ``j`` at rotations ``x`` inside grid segments whose ends have it at ``w_a``, ``w_b``: Newton on the
        quartic from the interpolated value (a few multiply-adds where the eigenvalues cost a 4 x 4 problem per
        point), the ranked eigenvalue where Newton leaves the segment's range or does not settle."""
        g, dg = spring.moment(x), spring.tangent(x)
        a, b = dg / k_t, g * g / k_t**2
        w = 0.5 * (w_a + w_b)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            for _ in range(6):
                step = (((w - 1.0) * w + a) * w * w - b) / (((4.0 * w - 3.0) * w + 2.0 * a) * w)
                w = w - step
        span = np.abs(w_b - w_a) + 1e-9 * np.abs(w_a)
        good = np.isfinite(w) & (np.abs(step) <= 1e-13 * np.abs(w)) & (w > 0) & \
            (w >= np.minimum(w_a, w_b) - span) & (w <= np.maximum(w_a, w_b) + span)
        bad = np.flatnonzero(~good)
        if bad.size:
            w[bad] = roots(x[bad])[:, j]
        return w

    x = np.linspace(-theta0, math.pi - theta0, n_grid)[1:-1]
    w_x = roots(x)
    n_roots = np.isfinite(w_x).sum(axis=1)
    # where the number of real roots changes inside a grid segment, the ranked roots jump there: the point is
    # located by bisection on the count and the grid gets a point on either side of it, so that every other
    # segment is a piece of one continuous root (its crossings then found by Newton on the quartic)
    jump = np.flatnonzero(n_roots[:-1] != n_roots[1:])
    if jump.size:
        a, b, n_a = x[jump], x[jump + 1], n_roots[jump]
        for _ in range(40):  # to 2.6e-3 / 2^40 rad
            mid = 0.5 * (a + b)
            left = np.isfinite(roots(mid)).sum(axis=1) == n_a
            a, b = np.where(left, mid, a), np.where(left, b, mid)
        new_x = np.concatenate([a, b])
        merged = np.argsort(np.concatenate([x, new_x]), kind="stable")
        x = np.concatenate([x, new_x])[merged]
        w_x = np.concatenate([w_x, roots(new_x)])[merged]
        n_roots = np.isfinite(w_x).sum(axis=1)
    ft_x, fn_x = loads_at(x[:, None], w_x)
    loads, rotations = [], []
    order = np.argsort(f_n, kind="stable")
    f_sorted = f_n[order]
    for j in range(4):
        # the levels each grid segment of this branch crosses (f_n between its ends), without a rows x grid array
        a, b = fn_x[:-1, j], fn_x[1:, j]
        # a segment across which the number of roots changes is no piece of one branch: root j there is another
        # root at each end (its f_n jumps across many levels, and regula falsi would close on the jump, which is
        # no fold and fails the check below)
        same = n_roots[:-1] == n_roots[1:]
        seg = np.flatnonzero(np.isfinite(a) & np.isfinite(b) & same)
        i0 = np.searchsorted(f_sorted, np.minimum(a[seg], b[seg]), side="left")
        i1 = np.searchsorted(f_sorted, np.maximum(a[seg], b[seg]), side="right")
        counts = i1 - i0
        if counts.sum() == 0:
            continue
        k = np.repeat(seg, counts)
        level = order[np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts) + np.repeat(i0, counts)]
        srt = np.argsort(level, kind="stable")
        level, k = level[srt], k[srt]
        lo, hi = x[k], x[k + 1]
        target = f_n[level]
        # regula falsi (Illinois) on the smooth f_n(x) of the branch, bisection where a root goes missing
        w_a, w_b = w_x[k, j], w_x[k + 1, j]
        f_lo, f_hi = fn_x[k, j] - target, fn_x[k + 1, j] - target
        side = np.zeros(level.size)
        for _ in range(n_iter):
            with np.errstate(invalid="ignore", divide="ignore"):
                xm = np.where(f_hi != f_lo, (lo * f_hi - hi * f_lo) / (f_hi - f_lo), 0.5 * (lo + hi))
            xm = np.where((xm > np.minimum(lo, hi)) & (xm < np.maximum(lo, hi)), xm, 0.5 * (lo + hi))
            fm = loads_at(xm, branch_root(xm, w_a, w_b, j))[1] - target
            missing = ~np.isfinite(fm)
            left = (np.sign(fm) == np.sign(f_lo)) | missing
            lo, f_lo = np.where(left, xm, lo), np.where(left, np.where(missing, f_lo, fm), f_lo)
            hi, f_hi = np.where(left, hi, xm), np.where(left, f_hi, fm)
            # Illinois: halve the value kept twice in a row on the same side
            f_hi = np.where(left & (side > 0), 0.5 * f_hi, f_hi)
            f_lo = np.where(~left & (side < 0), 0.5 * f_lo, f_lo)
            side = np.where(left, 1.0, -1.0)
        xm = np.where(np.abs(f_lo) < np.abs(f_hi), lo, hi)
        ftm = loads_at(xm, branch_root(xm, w_a, w_b, j))[0]
        # a sign change across a pole of f_n(x) (w -> 0) is no crossing: keep the points that are folds
        r, dr = residual(xm, ftm, target, theta0, k_t, spring)
        scale = 1.0 + np.hypot(ftm, target) ** 2 / k_t
        ftm = np.where((np.abs(r) <= 1e-8 * scale) & (np.abs(dr) <= 1e-6 * scale), ftm, np.nan)
        rank = np.arange(level.size) - np.searchsorted(level, level)
        for q in range(int(rank.max()) + 1):
            sel = rank == q
            col_ft, col_x = np.full(f_n.shape, np.nan), np.full(f_n.shape, np.nan)
            col_ft[level[sel]], col_x[level[sel]] = ftm[sel], xm[sel]
            loads.append(col_ft)
            rotations.append(col_x)
    return loads, rotations


def _intervals_region(model, f_n, cand, cand_dth, method) -> AdhesionRegion:
    """The region from candidate boundary loads ``cand`` ``(n, m)`` (NaN = none) with the chord rotation at
    each ``cand_dth``: the stuck state between consecutive candidates (and beyond the outermost: stuck there
    is an open side) on the branch from zero load, adjacent stuck intervals merged. Candidates beyond
    ``1e3 (1 + |f_n|)`` are dropped (the loads the open-side test of the other regions probes)."""
    n = f_n.size
    lo, hi = np.full(n, np.nan), np.full(n, np.nan)
    dlo, dhi = np.full(n, np.nan), np.full(n, np.nan)
    open_lo, open_hi = np.zeros(n, bool), np.zeros(n, bool)
    far = 1e3 * (1.0 + np.abs(f_n))
    # per row: the candidates sorted, duplicates dropped (the first one's rotation kept), packed to the left
    ok = np.isfinite(cand) & (np.abs(cand) < far[:, None]) & (f_n < 1)[:, None]
    order = np.argsort(np.where(ok, cand, np.inf), axis=1, kind="stable")
    c = np.take_along_axis(np.where(ok, cand, np.inf), order, axis=1)
    d = np.take_along_axis(cand_dth, order, axis=1)
    keep = np.isfinite(c)
    keep[:, 1:] &= c[:, 1:] != c[:, :-1]
    pack = np.argsort(~keep, axis=1, kind="stable")
    c, d, keep = (np.take_along_axis(x, pack, axis=1) for x in (c, d, keep))
    count = keep.sum(axis=1)
    width = int(count.max()) if n else 0
    c, d, keep = c[:, :width], d[:, :width], keep[:, :width]
    # probes: one unit (or half the load) beyond the outermost candidates, and the midpoints between them
    rows = np.arange(n)
    if width:
        first, last = c[:, 0], c[rows, np.maximum(count - 1, 0)]
        probe = np.full((n, width + 1), np.nan)
        with np.errstate(invalid="ignore"):  # rows without candidates (inf) are not probed
            probe[:, 0] = first - np.maximum(1.0, 0.5 * np.abs(first))
            probe[:, 1:width] = 0.5 * (c[:, 1:] + c[:, :-1])
            probe[rows, count] = last + np.maximum(1.0, 0.5 * np.abs(last))
        used = np.arange(width + 1)[None, :] <= count[:, None]
        used &= (count > 0)[:, None]
        stuck = np.zeros(probe.shape, dtype=bool)
        sel = np.nonzero(used)
        if sel[0].size:
            stuck[sel] = _stuck(model, probe[sel], f_n[sel[0]])
        # the stuck intervals (c[j-1], c[j]) for 1 <= j < count, adjacent ones merged: runs of stuck probes
        inner = stuck[:, 1:width] & (np.arange(1, width)[None, :] < count[:, None])
        prev = np.zeros_like(inner)
        prev[:, 1:] = inner[:, :-1]
        nxt = np.zeros_like(inner)
        nxt[:, :-1] = inner[:, 1:]
        r_s, j_s = np.nonzero(inner & ~prev)  # a run starts at interval j + 1: from c[j]
        r_e, j_e = np.nonzero(inner & ~nxt)  # and ends at interval j + 1: at c[j + 1]
        run_lo, run_hi = c[r_s, j_s].tolist(), c[r_e, j_e + 1].tolist()
        has = np.zeros(n, dtype=bool)
        has[r_s] = True
        first_run = np.unique(r_s, return_index=True)[1]
        last_run = np.unique(r_e[::-1], return_index=True)[1]
        last_run = r_e.size - 1 - last_run
        lo[has], dlo[has] = c[r_s[first_run], j_s[first_run]], d[r_s[first_run], j_s[first_run]]
        hi[has], dhi[has] = c[r_e[last_run], j_e[last_run] + 1], d[r_e[last_run], j_e[last_run] + 1]
        some = count > 0
        open_lo[some], open_hi[some] = stuck[some, 0], stuck[rows[some], count[some]]
        intervals = [()] * n
        for i, a, b in zip(r_s.tolist(), run_lo, run_hi):
            intervals[i] = intervals[i] + ((a, b),)
    else:
        intervals = [()] * n
    # f_n = 1 (m* = 0): the apex, where the region closes to the point of the m_c = 0 candidate that the
    # last stuck interval below it approaches (the convention of the closed-form regions)
    for i in np.flatnonzero((f_n >= 1) & (np.arange(n) > 0)):
        below = intervals[i - 1]
        zero = np.isfinite(cand[i]) & (cand_dth[i] == 0)
        c, d = cand[i][zero], cand_dth[i][zero]
        if below and c.size:
            mid = 0.5 * (below[0][0] + below[-1][1])
            j = int(np.argmin(np.abs(c - mid)))
            lo[i] = hi[i] = c[j]
            dlo[i] = dhi[i] = d[j]
    return AdhesionRegion(f_n, lo, hi, dlo, dhi, method, model, tuple(intervals),
                          open_min=open_lo, open_max=open_hi)


def _open_side(model, f_n, sign, beyond):
    """Where the boundary rotation lies beyond the flat (or upright-over) seta, is the side open? True if a
    far load on that side (``f_t = -+1e3 (1 + |f_n|)``) is still stuck: the pad never reaches its limit."""
    out = np.zeros(f_n.shape, dtype=bool)
    idx = np.flatnonzero(beyond)
    if idx.size:
        far = -sign * 1e3 * (1.0 + np.abs(f_n[idx]))
        out[idx] = model.equilibrium(far, f_n[idx]).stuck
    return out


def _on_branch(model, f_t, f_n, dtheta, ok):
    """Keep the boundary points that are the states reached from zero load (certified, else re-solved)."""
    spring, k_t = model.spring_law, model.tensile_stiffness
    lo, hi = np.minimum(0, dtheta), np.maximum(0, dtheta)
    ft, fn = np.nan_to_num(f_t), np.broadcast_to(f_n, f_t.shape)
    good = ok & certified(lo, hi, ft, fn, model.theta0, k_t, spring)
    # the branch leaves zero in the direction the residual pushes; a candidate behind it is not reached
    r0, _ = residual(np.zeros_like(ft), ft, fn, model.theta0, k_t, spring)
    ahead = (dtheta == 0) | (np.sign(dtheta) == -np.sign(r0))
    good &= ahead
    doubt = np.flatnonzero(ok & ~good & ahead)
    if doubt.size:  # the candidate is a root by construction: is it the first one, with no fold before it?
        first = sampled_first_root(dtheta[doubt], ft[doubt], fn[doubt], model.theta0, k_t, spring)
        good[doubt[first]] = True
        doubt = doubt[~first]
    if doubt.size:
        br = radial_branch(spring, model.theta0, ft[doubt], fn[doubt], k_t)
        same = np.abs(br.dtheta - dtheta[doubt]) < 1e-8
        good[doubt[same]] = True
    return good


def _cubic_region(model, f_n) -> AdhesionRegion:
    spring = model.spring_law
    lo = np.full(f_n.shape, np.nan)
    hi = np.full(f_n.shape, np.nan)
    dlo = np.full(f_n.shape, np.nan)
    dhi = np.full(f_n.shape, np.nan)
    open_lo = np.zeros(f_n.shape, dtype=bool)
    open_hi = np.zeros(f_n.shape, dtype=bool)
    cand_ft = _cubic_candidates(spring, model.theta0, model.lam, f_n)
    cand_ft = [np.concatenate([c, f]) for c, f in zip(cand_ft, _fold_locus(spring, model.theta0, f_n))]
    # the stuck state between consecutive candidates, all levels in one vectorised solve
    cands = [np.unique(c[np.isfinite(c)]) if fn < 1 else np.empty(0) for c, fn in zip(cand_ft, f_n)]
    far = 1e3 * (1.0 + np.abs(f_n))  # probes beyond the outermost candidates: stuck there = an open side
    mids = [np.concatenate([[c[0] - d], 0.5 * (c[1:] + c[:-1]), [c[-1] + d]]) if c.size else np.empty(0)
            for c, d in zip(cands, far)]
    level = np.concatenate([np.full(m.size, fn) for m, fn in zip(mids, f_n)])
    stuck_all = model.equilibrium(np.concatenate(mids), level).stuck if level.size else np.empty(0, bool)
    splits = np.cumsum([m.size for m in mids])[:-1]
    intervals = []
    for i, (c, stuck) in enumerate(zip(cands, np.split(stuck_all, splits))):
        iv = tuple((float(c[j - 1]), float(c[j])) for j in range(1, c.size) if stuck[j])
        intervals.append(iv)
        if iv:
            lo[i], hi[i] = iv[0][0], iv[-1][1]
        if c.size:  # stuck beyond the outermost candidate: that side is open
            open_lo[i], open_hi[i] = bool(stuck[0]), bool(stuck[-1])
    ends = np.isfinite(lo)
    if ends.any():
        e = model.equilibrium(np.concatenate([lo[ends], hi[ends]]), np.concatenate([f_n[ends], f_n[ends]]))
        dlo[ends], dhi[ends] = np.split(e.dtheta, 2)
    return AdhesionRegion(f_n, lo, hi, dlo, dhi, _CUBIC_METHOD, model, tuple(intervals),
                          open_min=open_lo, open_max=open_hi)


def _cubic_candidates(spring, theta0, lam, f_n):
    """Per ``f_n``, the tangential loads where ``g(dtheta) = +-m*`` on an admissible chord angle."""
    a3, a2, a1 = spring.k3 / theta0**2, spring.k2 / theta0, spring.k1
    out = []
    for fn, m in zip(f_n, moment_limit(f_n, lam)):
        fts = []
        for target in ((m, -m) if m > 0 else (0.0,) if m == 0 else ()):
            roots = np.roots([a3, a2, a1, -target]) if a3 else np.roots([a2, a1, -target])
            x = roots[np.abs(roots.imag) < 1e-12].real
            x = x[(theta0 + x > 0) & (theta0 + x < math.pi)]
            fts.append(boundary_load(fn, x, spring.moment(x), theta0, math.inf))
        out.append(np.concatenate(fts) if fts else np.empty(0))
    return out


def _fold_locus(spring, theta0, f_n, n_grid=4000, n_bisect=60):
    """Per ``f_n``, the tangential loads at which the state reached from zero sits exactly on a fold:
    ``R = 0`` and ``dR/dx = 0`` at ``s = 1`` give ``f_t = -sin(theta) g - cos(theta) g'`` and
    ``f_n = cos(theta) g - sin(theta) g'``; the rotation is bracketed on ``n_grid`` points and bisected."""
    def locus(x):
        th = theta0 + x
        g, dg = spring.moment(x), spring.tangent(x)
        return np.cos(th) * g - np.sin(th) * dg, -np.sin(th) * g - np.cos(th) * dg

    x = np.linspace(-theta0, math.pi - theta0, n_grid)[1:-1]
    fn_x, _ = locus(x)
    r = fn_x[None, :] - f_n[:, None]
    level, j = np.nonzero(np.sign(r[:, 1:]) != np.sign(r[:, :-1]))
    lo, hi = x[j], x[j + 1]
    target = f_n[level]
    s_lo = np.sign(r[level, j])
    for _ in range(n_bisect):
        mid = 0.5 * (lo + hi)
        below = np.sign(locus(mid)[0] - target) == s_lo
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    ft = locus(0.5 * (lo + hi))[1]
    return [ft[level == i] for i in range(f_n.size)]
