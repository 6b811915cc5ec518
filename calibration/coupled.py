"""Calibration of :class:`reduced.CoupledSeta` from the large-deflection beam (docs/reduced.md, "The coupled seta").

Two FE products go in:

* the **linear guided beam**, from the chord-frame tip compliance of :func:`fem.stiffness` (the tip rotation held
  at zero: ``M = -(C_aT T + C_aP P) / C_aa``, the Schur complement for the displacements), which fixes the
  model's linear limit exactly;
* **guided-tip load rays**: the beam with its root clamped and its tip guided, loaded proportionally from zero
  along directions of the ``(f_t, f_n)`` plane, the rays of a round followed together by
  :func:`fem.guided.guided_fan` (:func:`_follow_many`; one ray by :func:`fem.guided.guided_path` where the fan
  cannot take it) until the pad has let go (``margin`` times past the first crossing of the criterion
  ``f_n + 6 lam |m_c| = 1``, and past its neighbours'), the window ``f_n_min <= f_n <= 1.05`` is left, the seta
  lies flat or the beam meets a limit point. Their states give the remainders of
  :class:`reduced.coupled.ResponseTable`, ray by ray.

A second set of rays halfway between the tabulated ones is *not* tabulated: the table is evaluated there and the
differences are the model's a-posteriori interpolation error; where it exceeds the tolerance the held-out ray joins
the table (and new ones are held out). ``table.error`` keeps the last held-out errors (criterion, displacement,
boundary) and the beam's own discretisation error (two rays again on twice the elements: ``fe_criterion``,
``fe_u``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np


#: fraction of each ray followed first on its own, so that the states near zero load are dense
_NEAR_ZERO = 0.04

#: fewest converged states a tabulated ray needs (its splines, and a resolved start)
_MIN_STATES = 8


@dataclass(frozen=True)
class RayStates:
    """Converged guided-beam states along one load ray (dimensionless, docs/model.md units).

    ``r`` (m,) load magnitudes from 0; ``m_c`` pad moment; ``u_t``, ``u_n`` root displacement; ``end`` why the ray
    stops (:data:`reduced.coupled.RAY_ENDS`)."""

    phi: float
    r: np.ndarray
    m_c: np.ndarray
    u_t: np.ndarray
    u_n: np.ndarray
    end: str


def linear_guided(compliance: np.ndarray, theta0: float, chord_length: float, force_scale: float):
    """The linear guided beam in the dimensionless load plane: ``u = C f`` and ``m_c = a . f``.

    Parameters
    ----------
    compliance : (3, 3) chord-frame tip compliance of :class:`fem.Stiffness` (``(dl, d_p, alpha) = C (T, P, M)``)
    theta0 : chord angle, rad; chord_length : m; force_scale : ``sigma_ad w b``, N

    Returns
    -------
    C : (2, 2) symmetric, units of ``L0`` per unit load; a : (2,), pad moment per unit load (units of ``L0``).
    """
    S = np.asarray(compliance, dtype=float)
    # tip rotation held: M = -(S_aT T + S_aP P)/S_aa; m_c (reduced sign) = -M / L0 per unit force
    g = S[2, :2] / S[2, 2]
    schur = S[:2, :2] - np.outer(S[:2, 2], S[2, :2]) / S[2, 2]
    c, s = math.cos(theta0), math.sin(theta0)
    R = np.array([[c, s], [-s, c]])  # (T, P) = R (f_t, f_n) Fu ; u = R^T (dl, d_p) / L0
    C = R.T @ schur @ R * force_scale / chord_length
    a = (g @ R) / chord_length
    return 0.5 * (C + C.T), a


def guided_ray(seta, contact, phi: float, r_max: float, *, steps: int, order: int, n_elements: int | None,
               margin: float = 1.3, keep_to: float = 0.0, tip_spring: float | None = None) -> RayStates:
    """Follow the guided beam along ``f = r (cos phi, sin phi)`` from 0 to ``r_max`` in ``steps`` load steps.

    The states are kept up to the larger of ``keep_to`` and ``margin`` times the load at which the criterion
    first reaches 1 (end 'detached'), else to ``r_max`` (end 'window'). A limit point or bifurcation ends the ray
    before it ('fold'), a chord angle outside ``(0, pi)`` ('inadmissible'), a solver failure at the last
    converged load ('failed'). ``tip_spring`` (N m/rad): the tip joined to the pad by a rotational spring
    (:func:`fem.guided.guided_path`).
    """
    from fem import ConvergenceError
    from fem.guided import guided_path
    from fem.seta import root_load_to_chord

    Fu = contact.force_scale
    T, P = root_load_to_chord(seta, r_max * math.cos(phi) * Fu, r_max * math.sin(phi) * Fu)
    end = "window"
    try:
        path = guided_path(seta, T, P, steps=steps, order=order, n_elements=n_elements, tip_spring=tip_spring)
        # the first 4 % of the ray in 4 steps of its own: the table's O(r^2) remainders need states near zero load
        start = guided_path(seta, _NEAR_ZERO * T, _NEAR_ZERO * P, steps=4, order=order, n_elements=n_elements,
                            tip_spring=tip_spring)
    except ConvergenceError as exc:
        # the beam stopped on the way: the ray ends just short of where it stopped ('failed'), or, if it stopped
        # in its first 5 %, is tried again ten times shorter (a ray that cannot be loaded at all is an error)
        reached = max(float(exc.load_factor), 0.0)
        if r_max < 1e-6:
            raise ConvergenceError(f"guided beam along the load direction {math.degrees(phi):.4g} deg: {exc}",
                                   reached) from exc
        shorter = 0.98 * reached * r_max if reached > 0.05 else 0.1 * r_max
        ray = guided_ray(seta, contact, phi, shorter, steps=steps, order=order, n_elements=n_elements,
                         margin=margin, keep_to=keep_to, tip_spring=tip_spring)
        return ray if ray.end == "detached" else replace(ray, end="failed")
    early = path.load_factor > _NEAR_ZERO * (1 + 1e-9)
    lf = np.concatenate([_NEAR_ZERO * start.load_factor, path.load_factor[early]])
    events = start.events or path.events
    fold_at = None
    if events:
        fold_at = (_NEAR_ZERO if start.events else 1.0) * events[0].between[1]
    return _ray_states(seta, contact, phi, lf * r_max, np.concatenate([start.pad_moment, path.pad_moment[early]]),
                       np.vstack([start.tip_displacement, path.tip_displacement[early]]), end, margin, keep_to,
                       None if fold_at is None else fold_at * r_max)


def _ray_states(seta, contact, phi, r, pad_moment, tip_displacement, end, margin, keep_to, fold_at=None):
    """The kept states of a ray from the beam's states (SI pad moment and tip displacement at the loads ``r``):
    up to a fold (states below ``fold_at``), a chord angle outside ``(0, pi)``, or ``margin`` times past the first
    state over the criterion (:func:`guided_ray`)."""
    L0, Fu = seta.chord_length, contact.force_scale
    lam = L0 / contact.pad_width
    keep = np.ones(r.size, bool)
    if fold_at is not None:
        keep = r < fold_at
        end = "fold"
    m_c = pad_moment / (L0 * Fu)
    u_t, u_n = tip_displacement[:, 0] / L0, -tip_displacement[:, 1] / L0
    bad = _flat(seta, tip_displacement)
    if bad.any():
        keep &= np.arange(r.size) < np.argmax(bad)
        end = "inadmissible"
    crit = _criterion(r, math.sin(phi), m_c, lam)
    over = np.flatnonzero((crit >= 1.0) & keep)
    if over.size:
        keep &= r <= _through(r, max(margin * r[over[0]], keep_to))
        end = "detached"
    return RayStates(float(phi), r[keep], m_c[keep], u_t[keep], u_n[keep], end)


def _criterion(r, sin_phi, m_c, lam: float):
    """Eq. 2 along a ray, ``f_n + 6 lam |m_c|`` with ``f_n = r sin phi`` (the pad lets go where it reaches 1)."""
    return r * sin_phi + 6.0 * lam * np.abs(m_c)


def _through(r: np.ndarray, bound: float) -> float:
    """The first of the loads ``r`` at or past ``bound`` (the last one if none is): states are kept through it, so
    that a ray kept to ``bound`` covers it."""
    past = np.flatnonzero(r >= bound * (1 - 1e-12))
    return float(r[past[0]] if past.size else r[-1])


def _knots(name: str, x) -> np.ndarray:
    """``x`` as a 1-D float array of at least two finite, strictly increasing knots; else one line naming ``name``
    and the first entry that is not (scipy's ``CubicSpline`` checks, which these pieces replace)."""
    x = np.asarray(x, dtype=float)
    # strictly increasing with finite ends is finite throughout (a comparison with NaN is false): one pass
    if x.ndim == 1 and x.size >= 2 and math.isfinite(x[0]) and math.isfinite(x[-1]) and (x[1:] > x[:-1]).all():
        return x
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"{name}: expected a 1-D array of at least 2 knots, got shape {x.shape}")
    if not np.isfinite(x).all():
        i = int(np.flatnonzero(~np.isfinite(x))[0])
        raise ValueError(f"{name}: expected finite knots, got {name}[{i}] = {float(x[i])!r}")
    i = int(np.flatnonzero(x[1:] <= x[:-1])[0])
    raise ValueError(f"{name}: expected strictly increasing knots, got {name}[{i + 1}] = {float(x[i + 1])!r} "
                     f"after {name}[{i}] = {float(x[i])!r}")


def _samples(name: str, y, n: int, ndim: int = 2) -> np.ndarray:
    """``y`` as a float array of ``ndim`` dimensions with ``n`` finite rows; else one line naming ``name``."""
    y = np.asarray(y, dtype=float)
    if y.ndim != ndim or y.shape[0] != n:
        want = "(n,)" if ndim == 1 else "(n, k)"
        raise ValueError(f"{name}: expected shape {want} with n = {n} (one row per knot), got shape {y.shape}")
    if not np.isfinite(y).all():
        i = np.argwhere(~np.isfinite(y))[0]
        raise ValueError(f"{name}: expected finite values, got {name}[{', '.join(map(str, i))}] = "
                         f"{float(y[tuple(i)])!r}")
    return y


def spline_slopes(x: np.ndarray, y: np.ndarray, flat_start: np.ndarray) -> np.ndarray:
    """Knot slopes (n, k) of the cubic interpolating splines through the columns of ``y`` (n, k) at the knots
    ``x`` (n,): not-a-knot at the end, and at the start too, or a zero first derivative where ``flat_start``
    (k,) is set. The same tridiagonal system as scipy's ``CubicSpline`` (``bc_type=((1, 0.0), 'not-a-knot')`` or
    ``'not-a-knot'``), solved once for all the columns that share a start condition; fewer than four knots are
    handed to ``CubicSpline`` itself (its special cases). Knots not strictly increasing or not finite, samples not
    finite or of another shape are refused in one line (``ValueError``), as ``CubicSpline`` refuses them."""
    x = _knots("x", x)
    y = _samples("y", y, x.size)
    return _slopes(x, y, _flat_start(flat_start, y.shape[1]))


def _flat_start(flat_start, k: int) -> np.ndarray:
    flat_start = np.asarray(flat_start)
    if flat_start.dtype != bool or flat_start.shape != (k,):
        raise ValueError(f"flat_start: expected {k} booleans (one per column of y), got {flat_start.dtype} of shape "
                         f"{flat_start.shape}")
    return flat_start


def _slopes(x: np.ndarray, y: np.ndarray, flat_start: np.ndarray) -> np.ndarray:
    """:func:`spline_slopes` of inputs it has checked."""
    from scipy.interpolate import CubicSpline
    from scipy.linalg import solve_banded

    n = x.size
    out = np.empty_like(y)
    if n < 4:
        for j in range(y.shape[1]):
            bc = ((1, 0.0), "not-a-knot") if flat_start[j] else "not-a-knot"
            out[:, j] = CubicSpline(x, y[:, j], bc_type=bc)(x, 1)
        return out
    dx = np.diff(x)[:, None]
    slope = np.diff(y, axis=0) / dx
    A = np.zeros((3, n))
    A[1, 1:-1] = 2.0 * (dx[:-1, 0] + dx[1:, 0])
    A[0, 2:] = dx[:-1, 0]
    A[-1, :-2] = dx[1:, 0]
    b = np.empty_like(y)
    b[1:-1] = 3.0 * (dx[1:] * slope[:-1] + dx[:-1] * slope[1:])
    d = x[-1] - x[-3]
    A[1, -1], A[-1, -2] = dx[-2, 0], d
    b[-1] = (dx[-1] ** 2 * slope[-2] + (2.0 * d + dx[-1]) * dx[-2] * slope[-1]) / d
    for flat in (False, True):
        cols = np.flatnonzero(flat_start == flat)
        if cols.size == 0:
            continue
        Ak, bk = A.copy(), b[:, cols].copy()
        if flat:
            Ak[1, 0], Ak[0, 1], bk[0] = 1.0, 0.0, 0.0
        else:
            d = x[2] - x[0]
            Ak[1, 0], Ak[0, 1] = dx[1, 0], d
            bk[0] = ((dx[0] + 2.0 * d) * dx[1] * slope[0, cols] + dx[0] ** 2 * slope[1, cols]) / d
        out[:, cols] = solve_banded((1, 1), Ak, bk, overwrite_ab=True, overwrite_b=True, check_finite=False)
    return out


class HermitePieces:
    """The piecewise cubic through the columns of ``y`` (n, k) with the knot slopes ``slopes`` (n, k) at the knots
    ``x`` (n,), strictly increasing: scipy's ``CubicHermiteSpline`` with the same coefficients, for all columns at
    once; the end pieces extend beyond the knots. ``self(q)`` has shape ``q.shape + (k,)`` (``(k,)`` for a number
    ``q``), as scipy's. Knots, values or slopes that scipy refuses are refused in one line (``ValueError``)."""

    def __init__(self, x: np.ndarray, y: np.ndarray, slopes: np.ndarray):
        x = _knots("x", x)
        y = _samples("y", y, x.size)
        s = np.asarray(slopes, dtype=float)
        if s.shape != y.shape:
            raise ValueError(f"slopes: expected the shape of y, {y.shape}, got shape {s.shape}")
        self._set(x, y, _samples("slopes", s, x.size))

    @classmethod
    def spline(cls, x: np.ndarray, y: np.ndarray, flat_start: np.ndarray) -> "HermitePieces":
        """The cubic interpolating splines of :func:`spline_slopes` (same arguments, checked once) as pieces."""
        x = _knots("x", x)
        y = _samples("y", y, x.size)
        return cls._checked(x, y, _slopes(x, y, _flat_start(flat_start, y.shape[1])))

    @classmethod
    def _checked(cls, x, y, s) -> "HermitePieces":
        pieces = cls.__new__(cls)
        pieces._set(x, y, s)
        return pieces

    def _set(self, x, y, s):
        self.x = x
        dx = np.diff(self.x)[:, None]
        slope = np.diff(y, axis=0) / dx
        t = (s[:-1] + s[1:] - 2.0 * slope) / dx
        # powers 3, 2, 1, 0 of the distance from each piece's left knot, (4, n - 1, k)
        self.c = np.stack([t / dx, (slope - s[:-1]) / dx - t, s[:-1], y[:-1]])

    def __call__(self, q) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        flat = q.reshape(-1)
        i = np.clip(np.searchsorted(self.x, flat, side="right") - 1, 0, self.x.size - 2)
        t = (flat - self.x[i])[:, None]
        c = self.c[:, i]
        return (((c[0] * t + c[1]) * t + c[2]) * t + c[3]).reshape(q.shape + (self.c.shape[2],))

    def _integral(self, i, t) -> np.ndarray:
        """``int`` of piece ``i`` (its own coefficients, continued past its ends) from its left knot over ``t``."""
        c = self.c[:, i]
        return (((c[0] * t / 4.0 + c[1] / 3.0) * t + c[2] / 2.0) * t + c[3]) * t

    def integral_at_knots(self) -> np.ndarray:
        """``int_{x_0}^{x_i}`` of each column at the knots, (n, k) (exact for the cubic pieces)."""
        h = np.diff(self.x)[:, None]
        pieces = self._integral(slice(None), h)
        return np.concatenate([np.zeros((1, self.c.shape[2])), np.cumsum(pieces, axis=0)])

    def integral_from_first_knot(self, q: float) -> np.ndarray:
        """``int_{x_0}^{q}`` of each column, (k,), for one number ``q`` anywhere (the end pieces continued)."""
        i = int(np.clip(np.searchsorted(self.x, q, side="right") - 1, 0, self.x.size - 2))
        return self.integral_at_knots()[i] + self._integral(i, q - self.x[i])


def complementary_energy(r: np.ndarray, u_r: np.ndarray) -> np.ndarray:
    """``W*(r) = int_0^r u . phi_hat dr'`` along a ray from the radial displacement samples ``u_r`` at the loads
    ``r`` (strictly increasing, at least two; from 0 in the calibration): the integral of their not-a-knot cubic
    spline (fourth order in the step), scipy's ``CubicSpline(r, u_r).antiderivative()`` taken from 0 wherever 0
    lies (before the samples, between them or after: the end pieces continued). Two samples: the line through
    them. Loads or samples that scipy refuses are refused in one line (``ValueError``)."""
    r = _knots("r", r)
    y = _samples("u_r", u_r, r.size, ndim=1)
    if r.size == 2:  # CubicSpline's line through the two samples; its integral from 0
        slope = (y[1] - y[0]) / (r[1] - r[0])
        return y[0] * r + 0.5 * slope * (r - r[0]) ** 2 - 0.5 * slope * r[0] ** 2
    y = y[:, None]
    pieces = HermitePieces._checked(r, y, _slopes(r, y, np.zeros(1, bool)))
    w = pieces.integral_at_knots()[:, 0]
    if r[0] != 0.0:  # from 0: the integral from the first knot to 0, on the piece that holds 0
        w = w - pieces.integral_from_first_knot(0.0)[0]
    return w


def ray_grid(r_end: float, r_scale: float, n: int) -> np.ndarray:
    """``n`` magnitudes from 0 to ``r_end``, uniform in ``asinh(r / r_scale)``: fine where the response bends."""
    return r_scale * np.sinh(np.linspace(0.0, math.asinh(r_end / r_scale), n))


class RayFit:
    """One ray's remainders as smooth functions of ``r`` (cubic splines through the beam's states, all four on one
    set of knots: :class:`HermitePieces`)."""

    #: the remainders' columns in :attr:`pieces`
    FIELDS = ("dm", "gw", "gw_r", "gw_p")

    def __init__(self, ray: RayStates, C: np.ndarray, a: np.ndarray):
        self.ray, self.r_end = ray, float(ray.r[-1])
        e = np.array([math.cos(ray.phi), math.sin(ray.phi)])
        p = np.array([-e[1], e[0]])
        r = ray.r
        u_r = ray.u_t * e[0] + ray.u_n * e[1]
        u_p = ray.u_t * p[0] + ray.u_n * p[1]
        w = complementary_energy(r, u_r)
        ece, ecp = float(e @ C @ e), float(e @ C @ p)
        # dm, g = dW / r (dW = W* - r^2 e.Ce/2) and g_phi = u . e_phi - r e.C e_phi are O(r^2): their splines start
        # with zero slope, so that no spurious linear term spoils the linear limit; g_r = (dW_r - g) / r is O(r)
        rr = np.where(r > 0, r, 1.0)
        g = np.where(r > 0, (w - 0.5 * r * r * ece) / rr, 0.0)
        y = np.stack([ray.m_c - r * float(a @ e), g, np.where(r > 0, (u_r - r * ece - g) / rr, 0.0),
                      u_p - r * ecp], axis=1)
        self.pieces = HermitePieces.spline(r, y, np.array([True, True, False, True]))

    def __call__(self, r) -> np.ndarray:
        """The remainders at the loads ``r`` (m,), (m, 4) in the order of :attr:`FIELDS`."""
        return self.pieces(r)

    def dm(self, r) -> np.ndarray:
        """The pad moment's remainder at the loads ``r`` (its shape; a number for a number)."""
        return self.pieces(r)[..., 0]

    def covers(self, r) -> np.ndarray:
        return np.asarray(r) <= self.r_end * (1 + 1e-12)


def _phi_slopes(phis, fits, grids, j, f0=None):
    """``d(dm)/d(phi)`` on ray ``j``'s grid from its neighbours (three-point, non-uniform; one-sided where a
    neighbour does not reach; 0 where neither does); ``f0``: ray ``j``'s own ``dm`` there, if known."""
    n = len(phis)
    r = grids[j]
    lo, hi = fits[j - 1], fits[(j + 1) % n]
    h1 = (phis[j] - phis[j - 1]) % (2 * math.pi)
    h2 = (phis[(j + 1) % n] - phis[j]) % (2 * math.pi)
    f0 = fits[j].dm(r) if f0 is None else f0
    fm, fp = lo.dm(np.minimum(r, lo.r_end)), hi.dm(np.minimum(r, hi.r_end))
    m_ok, p_ok = lo.covers(r), hi.covers(r)
    both = (-h2 / (h1 * (h1 + h2))) * fm + ((h2 - h1) / (h1 * h2)) * f0 + (h1 / (h2 * (h1 + h2))) * fp
    return np.where(m_ok & p_ok, both, np.where(p_ok, (fp - f0) / h2, np.where(m_ok, (f0 - fm) / h1, 0.0)))


@dataclass(frozen=True)
class CoupledSettings:
    """How :func:`calibrate_coupled` tabulates the beam.

    Parameters
    ----------
    rays : initial load directions (uniform); more are added where held-out rays disagree
    max_rays : most tabulated directions
    min_gap : narrowest angle between tabulated rays that is still bisected (rad)
    load_tol : neighbouring rays whose detachment loads differ by more than this (relative) are bisected too
    tol : largest allowed error of the criterion ``f_n + 6 lam |m_c|`` on a held-out ray, up to its detachment
    tol_u : largest allowed error of the root displacement there, units of ``L0`` (on rays that end in release;
        where a ray ends in a collapse or fold the displacement runs away and its error is reported, not chased)
    tol_boundary : largest allowed relative error of the load where a held-out ray stops being stuck
    steps : load steps per ray (the beam's own path control halves them where needed)
    margin : each ray is kept to ``margin`` times its own or its neighbours' detachment load
    n_r : radial grid points of the table; r_scale : radial stretch (``None``: from the linear limit)
    f_n_min : lowest normal load tabulated (the window is ``f_n_min <= f_n <= 1``); r_cap : largest load magnitude
    order, n_elements : the beam's element order and count (``None``: fem's default for the order)
    tip_spring : N m/rad, or None: the guided tip joined to the pad by a rotational spring of this stiffness
        (:func:`fem.guided.guided_fan`; a junction's compliance in series with the seta,
        :func:`calibration.pad.junction_settings`) instead of its rotation held; the linear limit is then the
        beam's 3x3 compliance with ``1/tip_spring`` added to its rotation entry
    """

    rays: int = 24
    max_rays: int = 160
    min_gap: float = math.radians(1.0)
    load_tol: float = 0.1
    tol: float = 0.01
    tol_u: float = 0.005
    tol_boundary: float = 0.01
    steps: int = 24
    margin: float = 1.3
    n_r: int = 40
    r_scale: float | None = None
    f_n_min: float = -0.5
    r_cap: float = 5.0
    order: int = 3
    n_elements: int | None = 8
    tip_spring: float | None = None

    def __post_init__(self):
        from common import validate

        validate.count("rays", self.rays, 8)
        validate.count("max_rays", self.max_rays, self.rays)
        validate.count("steps", self.steps, 4)
        validate.count("n_r", self.n_r, 8)
        validate.count("order", self.order, 1)
        if self.n_elements is not None:
            validate.count("n_elements", self.n_elements, 1)
        validate.positive("tol", self.tol)
        validate.positive("tol_u", self.tol_u)
        validate.positive("tol_boundary", self.tol_boundary)
        validate.positive("load_tol", self.load_tol)
        validate.number("margin", self.margin, 1.0)
        validate.number("f_n_min", self.f_n_min, -100.0, 1.0, hi_open=True)
        validate.positive("r_cap", self.r_cap)
        if self.r_scale is not None:
            validate.positive("r_scale", self.r_scale)
        if self.tip_spring is not None:
            validate.positive("tip_spring", self.tip_spring)


def window_radius(phi: float, f_n_min: float, r_cap: float) -> float:
    """Load magnitude at which the ray ``phi`` leaves ``f_n_min <= f_n <= 1.05`` (or ``r_cap``)."""
    s = math.sin(phi)
    if s > 1e-12:  # 5 % past f_n = 1, so that a load between two rays is covered up to f_n = 1 as well
        return min(1.05 / s, r_cap)
    if s < -1e-12:
        return min(f_n_min / s, r_cap)
    return r_cap


def first_crossing(ray: RayStates, lam: float) -> float:
    """Load magnitude where the criterion first reaches 1 on the ray's states (linear between states); inf if never."""
    crit = _criterion(ray.r, math.sin(ray.phi), ray.m_c, lam)
    over = np.flatnonzero(crit >= 1.0)
    if over.size == 0:
        return math.inf
    k = int(over[0])
    if k == 0:
        return 0.0
    c0, c1 = crit[k - 1], crit[k]
    return float(ray.r[k - 1] + (1.0 - c0) / (c1 - c0) * (ray.r[k] - ray.r[k - 1]))


def _first_reach(phi, settings, lam, a, keep_to=0.0):
    """The first guess of a ray's reach: 4x the linear detachment load (or the window's edge)."""
    e = np.array([math.cos(phi), math.sin(phi)])
    r_win = window_radius(phi, settings.f_n_min, settings.r_cap)
    denom = e[1] + 6.0 * lam * abs(a @ e)
    r_lin = 1.0 / denom if denom > 0 else r_win
    return min(r_win, max(4.0 * r_lin, settings.margin * keep_to, 0.05)), r_win


def _follow(seta, contact, phi, settings, lam, a, keep_to=0.0, margin=None):
    """One tabulated ray, path by path (:func:`guided_ray`): from a first guess of its reach (4x the linear
    detachment load), doubled until the pad lets go, the window is left or the beam stops. What
    :func:`_follow_many` falls back to for a ray on which a step had to be refused."""
    margin = settings.margin if margin is None else margin
    r_max, r_win = _first_reach(phi, settings, lam, a, keep_to)
    for _ in range(8):
        ray = guided_ray(seta, contact, phi, r_max, steps=settings.steps, order=settings.order,
                         n_elements=settings.n_elements, margin=margin, keep_to=keep_to,
                         tip_spring=settings.tip_spring)
        if ray.r.size < _MIN_STATES and ray.end != "window":
            # the ray ended (flat, folded, failed) within a step or two: follow it again, finer, to that end
            r_max = max(2.0 * float(ray.r[-1]), 0.1 * r_max)
            continue
        if ray.end != "window" or r_max >= r_win:
            return ray
        r_max = min(2.0 * r_max, r_win)
    if ray.r.size < _MIN_STATES:
        from fem import ConvergenceError

        raise ConvergenceError(f"guided beam along the load direction {math.degrees(phi):.4g} deg: it ends "
                               f"({ray.end}) within {ray.r[-1]:.3g} sigma_ad w b, too early to tabulate", 0.0)
    return ray


#: rays are followed this much farther than ``margin`` past their first state over the criterion (1 + the load
#: tolerance that the refinement leaves between neighbours), so that a query between two rays is covered without
#: a second path; the table keeps ``margin`` past a ray's own or its neighbours' detachment (:func:`_trim`)
def _reach(settings) -> float:
    return settings.margin * (1.0 + settings.load_tol)


def load_factor_grid(steps: int, top: float) -> np.ndarray:
    """Load factors of a ray followed to ``top`` (in units of its first reach): four states in the first
    :data:`_NEAR_ZERO`, ``steps`` uniform ones to 1 (:func:`guided_ray`'s states), then ``steps / 2`` per doubling
    of the load (the states of the ray followed again to twice its reach) up to ``top``."""
    parts = [_NEAR_ZERO * np.arange(1, 5) / 4.0, np.arange(1, steps + 1) / steps]
    h, at = 1.0 / steps, 1.0
    while at < top * (1 - 1e-12):
        h *= 2.0
        parts.append(at + h * np.arange(1, steps // 2 + 1))
        at = parts[-1][-1]
    lf = np.concatenate(parts)
    lf = lf[lf < top * (1 - 1e-12)]
    return np.concatenate([lf, [top]])


@dataclass(frozen=True)
class _Resumable:
    """A ray followed by the fan, to be continued: its first reach ``r_max``, load-factor grid, states so far
    (load factors, SI pad moments and tip displacements) and the fan's state where it stopped."""

    r_max: float
    grid: np.ndarray
    lf: np.ndarray
    moment: np.ndarray
    disp: np.ndarray
    state: object
    terminal: bool = False  # it ended at a change of stability or with the seta flat: nothing to continue


def _follow_many(seta, contact, phis, settings, lam, a, keep_to=None, memo=None, reach_of=None) -> dict:
    """Rays along ``phis`` (rad) followed together (:func:`fem.guided.guided_fan`), each to :func:`_reach` times
    past its detachment and at least ``keep_to`` (dict phi -> load), or out of the window or to its first
    inadmissible state; the same states as :func:`_follow` where the latter did not halve a step, with the load
    continued instead of followed again from zero where a ray outruns its first reach. A ray in ``memo`` (dict
    phi -> :class:`_Resumable`, filled here) is continued from where it stopped. A ray on which a step is refused
    (path control needed: a fold, a hard step) is followed by :func:`_follow` instead. ``reach_of`` (dict phi ->
    load) sets a ray's first reach, and so its load grid (another mesh's ray on the same grid). Returns
    phi -> :class:`RayStates` (kept to :func:`_reach`)."""
    from fem.guided import guided_fan
    from fem.seta import root_load_to_chord

    keep_to = keep_to or {}
    memo = {} if memo is None else memo
    L0, Fu = seta.chord_length, contact.force_scale
    reach = _reach(settings)
    out, fallback = {}, []
    pending = {}
    for p in phis:
        r_max, r_win = _first_reach(p, settings, lam, a, keep_to.get(p, 0.0))
        r_max = (reach_of or {}).get(p, r_max)
        pending[p] = memo.get(p) or _Resumable(r_max, load_factor_grid(settings.steps, r_win / r_max),
                                               np.zeros(0), np.zeros(0), np.zeros((0, 2)), None)
    for _ in range(8):
        if not pending:
            break
        ps = list(pending)
        res = [pending[p] for p in ps]
        r_max = np.array([q.r_max for q in res])
        rest = [q.grid if q.state is None else q.grid[q.grid > q.state.lam * (1 + 1e-12)] for q in res]
        G = np.full((len(ps), max(1, max(g.size for g in rest))), np.nan)
        for i, g in enumerate(rest):
            G[i, :g.size] = g
        T, P = np.transpose([root_load_to_chord(seta, r * math.cos(p) * Fu, r * math.sin(p) * Fu)
                             for p, r in zip(ps, r_max)])
        sin = np.sin(ps)
        over = np.full(len(ps), np.inf)
        for i, q in enumerate(res):  # a continued ray may have passed its detachment already
            crit = _criterion(q.lf * q.r_max, sin[i], q.moment / (L0 * Fu), lam)
            if (crit >= 1.0).any():
                over[i] = q.lf[np.argmax(crit >= 1.0)] * q.r_max
        need = np.array([keep_to.get(p, 0.0) for p in ps])

        def stop(g, lf, moment, disp):
            r = lf * r_max[g]
            crit = _criterion(r, sin[g], moment / (L0 * Fu), lam)
            over[g] = np.where((crit >= 1.0) & ~np.isfinite(over[g]), r, over[g])
            return _flat(seta, disp) | (r >= np.maximum(reach * over[g], need[g]) * (1 - 1e-12))

        fan = guided_fan(seta, T, P, G, order=settings.order, n_elements=settings.n_elements, stop=stop,
                         start=[q.state for q in res], tip_spring=settings.tip_spring)
        nxt = {}
        for i, (p, q, ray) in enumerate(zip(ps, res, fan)):
            if ray.path is None:
                memo.pop(p, None)
                fallback.append(p)
                continue
            done = _Resumable(q.r_max, q.grid, np.concatenate([q.lf, ray.path.load_factor]),
                              np.concatenate([q.moment, ray.path.pad_moment]),
                              np.vstack([q.disp, ray.path.tip_displacement]), ray.state)
            fold = ray.path.events[0].between[1] * q.r_max if ray.path.events else None
            st = _ray_states(seta, contact, p, done.lf * q.r_max, done.moment, done.disp, "window", reach, need[i],
                             fold)
            if st.r.size < _MIN_STATES and st.end != "window":
                # the ray ended (flat, failed) within a step or two: follow it again, finer, to that end
                r_new = max(2.0 * float(st.r[-1]), 0.1 * q.r_max)
                nxt[p] = _Resumable(r_new, load_factor_grid(settings.steps, q.grid[-1] * q.r_max / r_new),
                                    np.zeros(0), np.zeros(0), np.zeros((0, 2)), None)
            else:
                memo[p] = replace(done, terminal=bool(ray.path.events) or st.end == "inadmissible" or
                                  bool(np.any(_flat(seta, done.disp))))
                out[p] = st
        pending = nxt
    for p in list(pending) + fallback:
        memo.pop(p, None)
        out[p] = _follow(seta, contact, p, settings, lam, a, keep_to.get(p, 0.0), margin=reach)
    return out


def _flat(seta, disp: np.ndarray) -> np.ndarray:
    """Whether the chord angle at tip displacements ``disp`` (SI) is outside ``(0, pi)``: the seta lies flat
    (:func:`fem.seta.chord_angle`, the beam level's definition)."""
    from fem.seta import chord_angle

    th = chord_angle(seta, disp)
    return ~((0 < th) & (th < math.pi))


def _trim(ray: RayStates, lam: float, margin: float, keep_to: float = 0.0) -> RayStates:
    """A ray's states kept to ``margin`` times past its first state over the criterion, and at least to
    ``keep_to``."""
    if ray.end != "detached":
        return ray
    crit = _criterion(ray.r, math.sin(ray.phi), ray.m_c, lam)
    k = int(np.argmax(crit >= 1.0))
    keep = ray.r <= _through(ray.r, max(margin * ray.r[k], keep_to))
    return replace(ray, r=ray.r[keep], m_c=ray.m_c[keep], u_t=ray.u_t[keep], u_n=ray.u_n[keep])


def _trimmed(memo: dict, ray: RayStates, lam: float, margin: float, keep_to: float) -> RayStates:
    """:func:`_trim`, the same trimmed object again for the same ray and reach (so that its fit is reused)."""
    key = (id(ray), keep_to)
    if key not in memo or memo[key][0] is not ray:
        memo[key] = (ray, _trim(ray, lam, margin, keep_to))
    return memo[key][1]


def _table(rays: list, C, a, settings, lam, fits: dict | None = None):
    """The :class:`reduced.coupled.ResponseTable` of the rays (sorted by direction); ``fits`` keeps each ray's
    :class:`RayFit` from one refinement round to the next."""
    from reduced.coupled import ResponseTable

    r_scale = settings.r_scale or 0.25 * min(first_crossing(r, lam) for r in rays)
    fits = {} if fits is None else fits
    for ray in rays:
        if id(ray) not in fits or fits[id(ray)].ray is not ray:
            fits[id(ray)] = RayFit(ray, C, a)
    fits = [fits[id(ray)] for ray in rays]
    phis = [ray.phi for ray in rays]
    grids = [ray_grid(f.r_end, r_scale, settings.n_r) for f in fits]
    at = np.array([f(g) for f, g in zip(fits, grids)])  # (rays, n_r, 4): dm, gw, gw_r, gw_p on each grid
    G = np.array(grids)
    fields = {"gw": at[:, :, 1], "gw_s": at[:, :, 2] * np.sqrt(G * G + r_scale ** 2), "gw_p": at[:, :, 3],
              "dm": at[:, :, 0], "dm_p": [_phi_slopes(phis, fits, grids, j, at[j, :, 0]) for j in range(len(rays))]}
    return ResponseTable(np.array(phis), np.array([f.r_end for f in fits]),
                         *(np.array(fields[k]) for k in ("gw", "gw_s", "gw_p", "dm", "dm_p")),
                         tuple(r.end for r in rays), r_scale)


def _check(model, rays: list, lam: float) -> list:
    """Errors of ``model`` on held-out FE rays, over their stuck states: criterion, root displacement (``L0``) and
    the relative error of where each ray stops being stuck (its detachment, or the fold or inadmissible state
    that ends it; the last 20 % before such an end, where the response runs away, are left out of the first two).
    One evaluation of the model for all rays."""
    stops, parts = [], []
    for ray in rays:
        r_det = first_crossing(ray, lam)
        r_stop = r_det if math.isfinite(r_det) else float(ray.r[-1])
        stops.append((r_det, r_stop))
        parts.append(ray.r <= r_stop * (1.0 if math.isfinite(r_det) else 0.8))
    r = np.concatenate([ray.r[u] for ray, u in zip(rays, parts)])
    phi = np.concatenate([np.full(int(u.sum()), ray.phi) for ray, u in zip(rays, parts)])
    resp = model.response(r * np.cos(phi), r * np.sin(phi))
    r_model = model.boundary_along(np.array([ray.phi for ray in rays]))[0]
    out, at = [], 0
    for ray, u, (r_det, r_stop), rb in zip(rays, parts, stops, r_model):
        sl = slice(at, at + int(u.sum()))
        at = sl.stop
        ok = resp["covered"][sl]
        d_crit = 6.0 * lam * np.abs(resp["m_c"][sl] - ray.m_c[u])[ok]
        d_u = np.hypot(resp["u_t"][sl] - ray.u_t[u], resp["u_n"][sl] - ray.u_n[u])[ok]
        out.append({"criterion": float(d_crit.max()) if d_crit.size else 0.0,
                    "u": float(d_u.max()) if d_u.size else 0.0, "boundary": abs(float(rb) - r_stop) / r_stop,
                    "stops": "detached" if math.isfinite(r_det) else ray.end})
    return out


def calibrate_coupled(seta, contact, settings: CoupledSettings = CoupledSettings(), progress=None):
    """A :class:`reduced.CoupledSeta` for ``seta`` on the surface ``contact`` (module docstring).

    Parameters
    ----------
    seta : fem.Seta
    contact : fem.Contact
    settings : CoupledSettings
    progress : callable(str) or None
        Called with one line per refinement round.

    Returns
    -------
    reduced.CoupledSeta
        With ``table.error`` the held-out errors (largest criterion error, displacement error in ``L0``, relative
        boundary error; the unresolved gaps apart, with theirs) and the beam's discretisation error, and ``source``
        the FE settings, ray counts and seconds.
    """
    import time

    from fem import stiffness
    from reduced.coupled import CoupledSeta

    t0 = time.perf_counter()
    L0, Fu = seta.chord_length, contact.force_scale
    lam = L0 / contact.pad_width
    st = stiffness(seta, order=max(settings.order, 2), n_elements=settings.n_elements)
    S = np.array(st.compliance, dtype=float)
    if settings.tip_spring is not None:
        S[2, 2] += 1.0 / settings.tip_spring  # the spring in series with the tip's rotation
    C, a = linear_guided(S, seta.theta0, L0, Fu)
    phis = list(np.linspace(-math.pi, math.pi, settings.rays, endpoint=False))
    memo = {}  # phi -> where each ray stopped, to continue it
    # the first rays and the first held-out ones between them in one fan (a ray's states do not depend on the others
    # followed with it); the held-out directions as the loop below computes them
    first = _midpoints(phis)
    both = _follow_many(seta, contact, phis + list(first), settings, lam, a, memo=memo)
    rays = {p: both[p] for p in phis}
    checked, n_fe = {m: both[m] for m in first}, len(phis) + len(first)
    trimmed, fits = {}, {}
    while True:
        need, again = _cover_neighbours(rays, seta, contact, settings, lam, a, memo)
        n_fe += again
        kept = [_trimmed(trimmed, rays[p], lam, settings.margin, need[p]) for p in sorted(rays)]
        model = CoupledSeta(seta.theta0, lam, C, a, _table(kept, C, a, settings, lam, fits),
                            {"f_n_min": settings.f_n_min})
        keys = sorted(rays)
        mids = _midpoints(keys)
        new = [m for m in mids if m not in checked]
        checked.update(_follow_many(seta, contact, new, settings, lam, a, memo=memo))
        n_fe += len(new)
        errors = dict(zip(mids, _check(model, [checked[m] for m in mids], lam)))
        bad = [m for m in mids if errors[m]["criterion"] > settings.tol or errors[m]["boundary"] > settings.tol_boundary
               or (errors[m]["u"] > settings.tol_u and errors[m]["stops"] == "detached")]
        # a gap narrower than min_gap that still misses is a change of the response with direction that rays do
        # not resolve (the compressed seta buckling one way or the other): reported, not chased
        refine = [m for m in bad if mids[m] > settings.min_gap]
        # and where the two rays around a gap stop at loads that differ by more than load_tol, or stop for different
        # reasons: structure between them (a tongue) that their midpoint alone may not show
        stops = [(first_crossing(rays[p], lam), rays[p].end) for p in keys]
        for i, m in enumerate(mids):  # mids are in the order of the pairs (keys[i], keys[i + 1])
            (rp, ep), (rq, eq) = stops[i], stops[(i + 1) % len(keys)]
            jump = ep != eq or (math.isfinite(rp) and math.isfinite(rq) and abs(rp - rq) > settings.load_tol * min(rp, rq))
            if jump and mids[m] > settings.min_gap and m not in refine:
                refine.append(m)
        if progress:
            at = max(errors, key=lambda m: errors[m]["criterion"])
            progress(f"coupled seta: {len(rays)} rays tabulated, {len(mids)} held out ({n_fe} FE rays, "
                     f"{time.perf_counter() - t0:.1f} s), largest criterion error "
                     f"{errors[at]['criterion']:.2g} at {math.degrees(at):.1f} deg (tolerance {settings.tol:g}), "
                     f"largest displacement error {max(e['u'] for e in errors.values()):.2g} L0 "
                     f"({settings.tol_u:g}); {len(refine)} gaps to refine")
        if not refine or len(rays) + len(refine) > settings.max_rays:
            break
        for m in refine:
            rays[m] = checked.pop(m)
    # the gaps still missing: narrower than min_gap (or, if the ray cap ended the refinement, all of them)
    unresolved = sorted(bad)
    good = [e for m, e in errors.items() if m not in unresolved]
    worst = {k: max((e[k] for e in good), default=0.0) for k in ("criterion", "u", "boundary")}
    worst["u_where_released"] = max((e["u"] for e in good if e["stops"] == "detached"), default=0.0)
    error = {**worst, "held_out_rays": len(mids), "tol": settings.tol, "tol_u": settings.tol_u,
             "converged": not refine,
             "unresolved_deg": [round(math.degrees(m), 3) for m in unresolved],
             "unresolved_criterion": max((errors[m]["criterion"] for m in unresolved), default=0.0),
             "unresolved_boundary": max((errors[m]["boundary"] for m in unresolved), default=0.0),
             **_discretisation_error(kept, memo, seta, contact, settings, lam, a)}
    table = replace(model.table, error=error)
    n_fe += 2
    source = {"f_n_min": settings.f_n_min, "rays": len(rays), "fe_rays": n_fe, "steps": settings.steps,
              "order": settings.order, "n_elements": settings.n_elements, "seconds": time.perf_counter() - t0}
    if settings.tip_spring is not None:
        # what the padded seta checks its junction against: the rotational compliance in series, dimensionless
        source["tip_spring"] = {"stiffness": settings.tip_spring,
                                "rotational_compliance": float(S[2, 2]) * L0 * Fu}
    return CoupledSeta(seta.theta0, lam, C, a, table, source)


def _midpoints(phis) -> dict:
    """The directions halfway between neighbouring ones of ``phis`` (rad, around the circle) -> their gap, in the
    order of the sorted pairs: the held-out rays of a refinement round."""
    keys = sorted(phis)
    pairs = list(zip(keys, keys[1:] + [keys[0] + 2 * math.pi]))
    return {math.atan2(math.sin(0.5 * (p + q)), math.cos(0.5 * (p + q))): q - p for p, q in pairs}


def _discretisation_error(rays: list, memo: dict, seta, contact, settings, lam, a) -> dict:
    """The beam's own discretisation error: the rays with the largest and the smallest detachment load again on
    twice the elements, on the same load grid, compared on their common stuck states (criterion ``6 lam |dm_c|``
    and displacement, ``L0``). Fewer than three common states past zero load on a ray leave it unmeasured
    (``fe_unmeasured``)."""
    rays = {r.phi: r for r in rays}
    loads = {p: first_crossing(r, lam) for p, r in rays.items()}
    finite = [p for p in loads if math.isfinite(loads[p])]
    if not finite:
        return {"fe_criterion": math.nan, "fe_u": math.nan}
    picks = sorted({max(finite, key=loads.get), min(finite, key=loads.get)})
    fine = replace(settings, n_elements=2 * (settings.n_elements or 8))
    refs = _follow_many(seta, contact, picks, fine, lam, a, keep_to={p: float(rays[p].r[-1]) for p in picks},
                        reach_of={p: memo[p].r_max for p in picks if p in memo})
    crit, du, unmeasured = 0.0, 0.0, []
    for p in picks:
        ray, ref = rays[p], refs[p]
        # the same load steps on both meshes where neither path control halved one: compare those states
        i, j = np.nonzero(np.isclose(ray.r[:, None], ref.r[None, :], rtol=1e-12, atol=0.0) &
                          (ray.r[:, None] <= loads[p]) & (ray.r[:, None] > 0))
        if i.size < 3:
            unmeasured.append(round(math.degrees(p), 3))
            continue
        crit = max(crit, float(np.abs(6.0 * lam * (ray.m_c[i] - ref.m_c[j])).max()))
        du = max(du, float(np.hypot(ray.u_t[i] - ref.u_t[j], ray.u_n[i] - ref.u_n[j]).max()))
    if len(unmeasured) == len(picks):
        crit, du = math.nan, math.nan
    return {"fe_criterion": crit, "fe_u": du, "fe_elements": [settings.n_elements, fine.n_elements],
            "fe_unmeasured": unmeasured}


def _cover_neighbours(rays: dict, seta, contact, settings, lam, a, memo=None) -> tuple[dict, int]:
    """How far each ray must be kept (``margin`` x its own and its neighbours' detachment loads: a query between
    two rays is covered only as far as both reach), and the rays followed again because they stop short of that;
    returns (phi -> load, number of rays continued or followed again)."""
    keys = sorted(rays)
    r_det = {p: first_crossing(rays[p], lam) for p in keys}
    need, short = {}, []
    for i, p in enumerate(keys):
        need[p] = 0.0
        if rays[p].end != "detached":
            continue
        far = settings.margin * max(r for r in (r_det[keys[i - 1]], r_det[p], r_det[keys[(i + 1) % len(keys)]])
                                    if math.isfinite(r))
        need[p] = min(far, window_radius(p, settings.f_n_min, settings.r_cap))
        if rays[p].r[-1] < need[p] * (1 - 1e-9) and not (memo and p in memo and memo[p].terminal):
            short.append(p)
    rays.update(_follow_many(seta, contact, short, settings, lam, a, keep_to={p: need[p] for p in short}, memo=memo))
    return need, len(short)
