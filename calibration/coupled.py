"""Calibration of :class:`reduced.CoupledSeta` from the large-deflection beam (docs/reduced.md, "The coupled seta").

Two FE products go in:

* the **linear guided beam**, from the chord-frame tip compliance of :func:`fem.stiffness` (the tip rotation held
  at zero: ``M = -(C_aT T + C_aP P) / C_aa``, the Schur complement for the displacements), which fixes the
  model's linear limit exactly;
* **guided-tip load rays**: the beam with its root clamped and its tip guided, loaded proportionally from zero
  along directions of the ``(f_t, f_n)`` plane, each followed by :func:`fem.guided.guided_path` until the pad has
  let go (``margin`` times past the first crossing of the criterion ``f_n + 6 lam |m_c| = 1``, and past its
  neighbours'), the window ``f_n_min <= f_n <= 1.05`` is left, the seta lies flat or the beam meets a limit point.
  Their states give the remainders of :class:`reduced.coupled.ResponseTable`, ray by ray.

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
               margin: float = 1.3, keep_to: float = 0.0) -> RayStates:
    """Follow the guided beam along ``f = r (cos phi, sin phi)`` from 0 to ``r_max`` in ``steps`` load steps.

    The states are kept up to the larger of ``keep_to`` and ``margin`` times the load at which the criterion
    first reaches 1 (end 'detached'), else to ``r_max`` (end 'window'). A limit point or bifurcation ends the ray
    before it ('fold'), a chord angle outside ``(0, pi)`` ('inadmissible'), a solver failure at the last
    converged load ('failed').
    """
    from fem import ConvergenceError
    from fem.guided import guided_path
    from fem.seta import root_load_to_chord

    Fu, L0 = contact.force_scale, seta.chord_length
    lam = L0 / contact.pad_width
    T, P = root_load_to_chord(seta, r_max * math.cos(phi) * Fu, r_max * math.sin(phi) * Fu)
    end = "window"
    try:
        path = guided_path(seta, T, P, steps=steps, order=order, n_elements=n_elements)
        # the first 4 % of the ray in 4 steps of its own: the table's O(r^2) remainders need states near zero load
        start = guided_path(seta, _NEAR_ZERO * T, _NEAR_ZERO * P, steps=4, order=order, n_elements=n_elements)
    except ConvergenceError as exc:
        # the beam stopped on the way: the ray ends just short of where it stopped ('failed'), or, if it stopped
        # in its first 5 %, is tried again ten times shorter (a ray that cannot be loaded at all is an error)
        reached = max(float(exc.load_factor), 0.0)
        if r_max < 1e-6:
            raise ConvergenceError(f"guided beam along the load direction {math.degrees(phi):.4g} deg: {exc}",
                                   reached) from exc
        shorter = 0.98 * reached * r_max if reached > 0.05 else 0.1 * r_max
        ray = guided_ray(seta, contact, phi, shorter, steps=steps, order=order, n_elements=n_elements,
                         margin=margin, keep_to=keep_to)
        return ray if ray.end == "detached" else replace(ray, end="failed")
    early = path.load_factor > _NEAR_ZERO * (1 + 1e-9)
    lf = np.concatenate([_NEAR_ZERO * start.load_factor, path.load_factor[early]])
    keep = np.ones(lf.size, bool)
    events = start.events or path.events
    if events:
        keep = lf < (_NEAR_ZERO if start.events else 1.0) * events[0].between[1]
        end = "fold"
    m_c = np.concatenate([start.pad_moment, path.pad_moment[early]]) / (L0 * Fu)
    r = lf * r_max
    disp = np.vstack([start.tip_displacement, path.tip_displacement[early]])
    u_t, u_n = disp[:, 0] / L0, -disp[:, 1] / L0
    theta = np.arctan2(math.sin(seta.theta0) + u_n, math.cos(seta.theta0) + u_t)
    bad = (theta <= 0) | (theta >= math.pi)
    if bad.any():
        keep &= np.arange(lf.size) < np.argmax(bad)
        end = "inadmissible"
    crit = r * math.sin(phi) + 6 * lam * np.abs(m_c)
    over = np.flatnonzero((crit >= 1.0) & keep)
    if over.size:
        keep &= r <= max(margin * r[over[0]], keep_to) * (1 + 1e-12)
        end = "detached"
    return RayStates(float(phi), r[keep], m_c[keep], u_t[keep], u_n[keep], end)


def complementary_energy(r: np.ndarray, u_r: np.ndarray) -> np.ndarray:
    """``W*(r) = int_0^r u . phi_hat dr'`` along a ray from the radial displacement samples (cubic spline
    quadrature: fourth order in the step)."""
    from scipy.interpolate import CubicSpline

    if r.size < 3:
        return np.concatenate([[0.0], np.cumsum(0.5 * (u_r[1:] + u_r[:-1]) * np.diff(r))])
    spline = CubicSpline(r, u_r)
    return np.array([spline.integrate(0.0, x) for x in r])


def ray_grid(r_end: float, r_scale: float, n: int) -> np.ndarray:
    """``n`` magnitudes from 0 to ``r_end``, uniform in ``asinh(r / r_scale)``: fine where the response bends."""
    return r_scale * np.sinh(np.linspace(0.0, math.asinh(r_end / r_scale), n))


class RayFit:
    """One ray's remainders as smooth functions of ``r`` (cubic splines through the beam's states)."""

    def __init__(self, ray: RayStates, C: np.ndarray, a: np.ndarray):
        from scipy.interpolate import CubicSpline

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
        flat = ((1, 0.0), "not-a-knot")
        self.dm = CubicSpline(r, ray.m_c - r * float(a @ e), bc_type=flat)
        rr = np.where(r > 0, r, 1.0)
        g = np.where(r > 0, (w - 0.5 * r * r * ece) / rr, 0.0)
        self.gw = CubicSpline(r, g, bc_type=flat)
        self.gw_r = CubicSpline(r, np.where(r > 0, (u_r - r * ece - g) / rr, 0.0))
        self.gw_p = CubicSpline(r, u_p - r * ecp, bc_type=flat)

    def covers(self, r) -> np.ndarray:
        return np.asarray(r) <= self.r_end * (1 + 1e-12)


def _phi_slopes(phis, fits, grids, j):
    """``d(dm)/d(phi)`` on ray ``j``'s grid from its neighbours (three-point, non-uniform; one-sided where a
    neighbour does not reach; 0 where neither does)."""
    n = len(phis)
    r = grids[j]
    lo, hi = fits[j - 1], fits[(j + 1) % n]
    h1 = (phis[j] - phis[j - 1]) % (2 * math.pi)
    h2 = (phis[(j + 1) % n] - phis[j]) % (2 * math.pi)
    f0 = fits[j].dm(r)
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
    crit = ray.r * math.sin(ray.phi) + 6.0 * lam * np.abs(ray.m_c)
    over = np.flatnonzero(crit >= 1.0)
    if over.size == 0:
        return math.inf
    k = int(over[0])
    if k == 0:
        return 0.0
    c0, c1 = crit[k - 1], crit[k]
    return float(ray.r[k - 1] + (1.0 - c0) / (c1 - c0) * (ray.r[k] - ray.r[k - 1]))


def _follow(seta, contact, phi, settings, lam, C, a, keep_to=0.0):
    """One tabulated ray: from a first guess of its reach (4x the linear detachment load), doubled until the pad
    lets go, the window is left or the beam stops."""
    e = np.array([math.cos(phi), math.sin(phi)])
    r_win = window_radius(phi, settings.f_n_min, settings.r_cap)
    denom = e[1] + 6.0 * lam * abs(a @ e)
    r_lin = 1.0 / denom if denom > 0 else r_win
    r_max = min(r_win, max(4.0 * r_lin, settings.margin * keep_to, 0.05))
    for _ in range(8):
        ray = guided_ray(seta, contact, phi, r_max, steps=settings.steps, order=settings.order,
                         n_elements=settings.n_elements, margin=settings.margin, keep_to=keep_to)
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


def _table(rays: list, C, a, settings, lam):
    """The :class:`reduced.coupled.ResponseTable` of the rays (sorted by direction)."""
    from reduced.coupled import ResponseTable

    r_scale = settings.r_scale or 0.25 * min(first_crossing(r, lam) for r in rays)
    fits = [RayFit(ray, C, a) for ray in rays]
    phis = [ray.phi for ray in rays]
    grids = [ray_grid(f.r_end, r_scale, settings.n_r) for f in fits]
    fields = {
        "gw": [f.gw(g) for f, g in zip(fits, grids)],
        "gw_s": [f.gw_r(g) * np.sqrt(g * g + r_scale ** 2) for f, g in zip(fits, grids)],
        "gw_p": [f.gw_p(g) for f, g in zip(fits, grids)],
        "dm": [f.dm(g) for f, g in zip(fits, grids)],
        "dm_p": [_phi_slopes(phis, fits, grids, j) for j in range(len(rays))],
    }
    return ResponseTable(np.array(phis), np.array([f.r_end for f in fits]),
                         *(np.array(fields[k]) for k in ("gw", "gw_s", "gw_p", "dm", "dm_p")),
                         tuple(r.end for r in rays), r_scale)


def _check(model, ray: RayStates, lam: float) -> dict:
    """Errors of ``model`` on a held-out FE ray, over its stuck states: criterion, root displacement (``L0``) and
    the relative error of where the ray stops being stuck (its detachment, or the fold or inadmissible state
    that ends it; the last 20 % before such an end, where the response runs away, are left out of the first two)."""
    r_det = first_crossing(ray, lam)
    r_stop = r_det if math.isfinite(r_det) else float(ray.r[-1])
    upto = ray.r <= r_stop * (1.0 if math.isfinite(r_det) else 0.8)
    ft, fn = ray.r[upto] * math.cos(ray.phi), ray.r[upto] * math.sin(ray.phi)
    resp = model.response(ft, fn)
    ok = resp["covered"]
    d_crit = 6.0 * lam * np.abs(resp["m_c"] - ray.m_c[upto])[ok]
    d_u = np.hypot(resp["u_t"] - ray.u_t[upto], resp["u_n"] - ray.u_n[upto])[ok]
    r_model = float(model.boundary_along(np.array([ray.phi]))[0][0])
    return {"criterion": float(d_crit.max()) if d_crit.size else 0.0,
            "u": float(d_u.max()) if d_u.size else 0.0, "boundary": abs(r_model - r_stop) / r_stop,
            "stops": "detached" if math.isfinite(r_det) else ray.end}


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
    C, a = linear_guided(st.compliance, seta.theta0, L0, Fu)
    phis = list(np.linspace(-math.pi, math.pi, settings.rays, endpoint=False))
    rays = {p: _follow(seta, contact, p, settings, lam, C, a) for p in phis}
    checked, n_fe = {}, len(rays)
    while True:
        _cover_neighbours(rays, seta, contact, settings, lam, C, a)
        model = CoupledSeta(seta.theta0, lam, C, a, _table([rays[p] for p in sorted(rays)], C, a, settings, lam),
                            {"f_n_min": settings.f_n_min})
        keys = sorted(rays)
        pairs = list(zip(keys, keys[1:] + [keys[0] + 2 * math.pi]))
        mids = {math.atan2(math.sin(0.5 * (p + q)), math.cos(0.5 * (p + q))): q - p for p, q in pairs}
        for m in mids:
            if m not in checked:
                checked[m] = _follow(seta, contact, m, settings, lam, C, a)
                n_fe += 1
        errors = {m: _check(model, checked[m], lam) for m in mids}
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
             **_discretisation_error(rays, seta, contact, settings, lam, C, a)}
    table = replace(model.table, error=error)
    n_fe += 2
    source = {"f_n_min": settings.f_n_min, "rays": len(rays), "fe_rays": n_fe, "steps": settings.steps,
              "order": settings.order, "n_elements": settings.n_elements, "seconds": time.perf_counter() - t0}
    return CoupledSeta(seta.theta0, lam, C, a, table, source)


def _discretisation_error(rays: dict, seta, contact, settings, lam, C, a) -> dict:
    """The beam's own discretisation error: the rays with the largest and the smallest detachment load again on
    twice the elements, compared on their stuck states (criterion ``6 lam |dm_c|`` and displacement, ``L0``)."""
    loads = {p: first_crossing(r, lam) for p, r in rays.items()}
    finite = [p for p in loads if math.isfinite(loads[p])]
    if not finite:
        return {"fe_criterion": math.nan, "fe_u": math.nan}
    picks = {max(finite, key=loads.get), min(finite, key=loads.get)}
    fine = replace(settings, n_elements=2 * (settings.n_elements or 8))
    crit, du = 0.0, 0.0
    for p in picks:
        ray = rays[p]
        ref = _follow(seta, contact, p, fine, lam, C, a, keep_to=float(ray.r[-1]))
        # the same load steps on both meshes where neither path control halved one: compare those states
        i, j = np.nonzero(np.isclose(ray.r[:, None], ref.r[None, :], rtol=1e-12, atol=0.0) &
                          (ray.r[:, None] <= loads[p]))
        if i.size:
            crit = max(crit, float(np.abs(6.0 * lam * (ray.m_c[i] - ref.m_c[j])).max()))
            du = max(du, float(np.hypot(ray.u_t[i] - ref.u_t[j], ray.u_n[i] - ref.u_n[j]).max()))
    return {"fe_criterion": crit, "fe_u": du, "fe_elements": [settings.n_elements, fine.n_elements]}


def _cover_neighbours(rays: dict, seta, contact, settings, lam, C, a):
    """Recompute rays that stop short of ``margin`` x a neighbour's detachment load: a query between two rays is
    covered only as far as both reach."""
    keys = sorted(rays)
    r_det = {p: first_crossing(rays[p], lam) for p in keys}
    for i, p in enumerate(keys):
        ray = rays[p]
        if ray.end != "detached":
            continue
        need = settings.margin * max(r for r in (r_det[keys[i - 1]], r_det[p], r_det[keys[(i + 1) % len(keys)]])
                                     if math.isfinite(r))
        need = min(need, window_radius(p, settings.f_n_min, settings.r_cap))
        if ray.r[-1] < need * (1 - 1e-9):
            rays[p] = _follow(seta, contact, p, settings, lam, C, a, keep_to=need)
