"""Detachment along a load ray and the FE adhesion region.

Along a ray ``f = t d`` (``d`` a unit direction in the dimensionless ``(f_t, f_n)`` plane) the seta
is loaded proportionally from zero; it detaches at the smallest ``t`` where the detachment
measure (:mod:`fem.continuum.cohesive`) reaches ``sigma_ad``. The measure is monotone in ``t`` only
up to a point (bending relieves the contact moment, and in compression it can fall again), so the
ray is first **marched** in steps of at most ``max_step`` times the expected detachment load,
checking the measure at each converged step, and only then is the first crossing **bracketed** and
refined (:func:`_refine`: the first root of the cubic Hermite interpolant of the measure, whose load
derivative every converged state carries, then one trial placed to close the bracket), every trial
restarting from the nearest converged state of the ray. The expected load comes from the
neighbouring ray (continuation) or, for the first ray, from the linear response at zero load.

The region's boundary is found ray by ray; the rays are split into contiguous chunks, one per
worker process (``concurrent.futures.ProcessPoolExecutor``), each chunk continued ray to ray (the
previous ray's detachment load sets the marching steps, its converged states Newton's first iterates).
"""
from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..rays import FERegion, RayResult
from .errors import ConvergenceError
from .model import ContinuumModel, ContinuumSetup


@dataclass(frozen=True, eq=False)
class _Point:
    """A converged point of a ray: magnitude, ``g = criterion - 1``, ``dg/dt`` (None if unknown)."""

    t: float
    g: float
    dg: float | None


def _hermite_root(a: _Point, b: _Point) -> float | None:
    """Smallest root in ``(a.t, b.t)`` of the cubic Hermite interpolant of ``g``, or None."""
    h = b.t - a.t
    p0, p1, m0, m1 = a.g, b.g, a.dg * h, b.dg * h
    # p(s) = c3 s^3 + c2 s^2 + c1 s + c0 on s in [0, 1]
    c3 = 2 * p0 - 2 * p1 + m0 + m1
    c2 = -3 * p0 + 3 * p1 - 2 * m0 - m1
    roots = np.roots([c3, c2, m0, p0]) if abs(c3) > 0 or abs(c2) > 0 else np.roots([m0, p0])
    real = np.sort([r.real for r in roots if abs(r.imag) <= 1e-12 * max(1.0, abs(r.real)) and 0 < r.real < 1])
    return float(a.t + h * real[0]) if real.size else None


def _refine(a: _Point, b: _Point, evaluate, rtol: float, max_evals: int = 40):
    """Shrink the bracket ``g(a.t) < 0 <= g(b.t)`` to ``b.t - a.t <= rtol b.t``; returns ``(t_lo, t_hi)``.

    Each trial point is the first root of the cubic Hermite interpolant of ``g`` on the bracket
    (regula falsi when a derivative is missing), kept inside the middle 98 % of the bracket. Once
    the estimate lies within ``0.45 rtol t`` of a bracket end, the trial is placed ``0.9 rtol t`` from
    that end, past the estimate, so that one more solve closes the bracket.

    Raises ConvergenceError if the bracket is still wider than ``rtol`` after ``max_evals`` evaluations.
    """
    side = 0  # Illinois bookkeeping for the regula falsi fallback
    ga, gb = a.g, b.g
    for k in range(max_evals + 1):
        w = b.t - a.t
        if w <= rtol * b.t:
            return a.t, b.t
        if k == max_evals:
            raise ConvergenceError(f"detachment load: the bracket [{a.t:.6g}, {b.t:.6g}] is still wider than rtol = "
                                   f"{rtol:g} after {max_evals} evaluations", load_reached=(0.0, 0.0))
        est = _hermite_root(a, b) if (a.dg is not None and b.dg is not None and side == 0) else None
        if est is None:
            est = b.t - gb * w / (gb - ga)
        est = min(max(est, a.t), b.t)
        near = a if est - a.t <= b.t - est else b
        gap = 0.45 * rtol * b.t
        if abs(est - near.t) < gap and 2 * gap < w:  # close the bracket from the near end, past the estimate
            t = near.t + (2 * gap if near is a else -2 * gap)
        else:
            t = min(max(est, a.t + 0.01 * w), b.t - 0.01 * w)
        p = evaluate(t)
        if p.g < 0:
            a, ga = p, p.g
            if side == -1:
                gb *= 0.5
            side = -1 if side != 0 or est is None else 0
        else:
            b, gb = p, p.g
            if side == 1:
                ga *= 0.5
            side = 1 if side != 0 or est is None else 0


def detach_along(model: ContinuumModel, direction, t_guess: float | None = None,
                 t_max: float = 50.0, rtol: float = 1e-4, max_step: float = 0.3,
                 neighbour=None) -> RayResult:
    """Smallest load magnitude along ``direction`` at which the pad detaches.

    Parameters
    ----------
    model : ContinuumModel
    direction : array_like, shape (2,)
        ``(d_t, d_n)``, normalised here.
    t_guess : float, optional
        Expected detachment magnitude (e.g. the neighbouring ray's); default the linear estimate.
    t_max : float
        Largest magnitude tried; a ray still stuck there is ``"open"``.
    rtol : float
        Relative width of the final bracket, in (0, 0.1].
    max_step : float
        Largest marching step as a fraction of ``t_guess``, in (0, 1].
    neighbour : sequence of Equilibrium, optional
        Converged states of a neighbouring ray (as :func:`detach_with_states` returns them). Until
        this ray has two converged states (and so a quadratic predictor of its own), a solve whose
        load is nearer to one of them than to this ray's state starts Newton's iterations from that
        state's tangent prediction; the load path itself stays on this ray.

    Returns
    -------
    RayResult
    """
    return detach_with_states(model, direction, t_guess, t_max, rtol, max_step, neighbour)[0]


def detach_with_states(model: ContinuumModel, direction, t_guess: float | None = None,
                       t_max: float = 50.0, rtol: float = 1e-4, max_step: float = 0.3, neighbour=None):
    """:func:`detach_along`, also returning the ray's converged states in order of load (tuple of Equilibrium)."""
    d = np.asarray(direction, dtype=float).reshape(2)
    norm = float(np.hypot(*d))
    if not norm > 0:
        raise ValueError(f"direction = {direction!r}, allowed a non-zero 2-vector")
    if not 0 < rtol <= 0.1:
        raise ValueError(f"rtol = {rtol!r}, allowed in (0, 0.1]")
    if not 0 < max_step <= 1:
        raise ValueError(f"max_step = {max_step!r}, allowed in (0, 1]")
    if not t_max > 0:
        raise ValueError(f"t_max = {t_max!r}, allowed > 0")
    d = d / norm
    solves = 0
    states = {0.0: model.zero_state()}
    rate0 = model.criterion_rate_at_zero(d)
    neighbour = [s for s in (neighbour or ()) if s.dz_df is not None]

    def first_iterate(t, start_t):
        """Newton's first iterate for the solve at ``t`` from the state at ``start_t``."""
        f = t * d
        own = abs(t - start_t)
        guess = None
        others = [k for k in states if k != start_t]
        sa = states[start_t]
        if others and sa.dz_df is not None:
            # quadratic through this ray's two nearest states, tangent at the start
            b = min(others, key=lambda k: abs(k - t))
            h = b - start_t
            slope = d @ sa.dz_df
            curv = (states[b].z - sa.z - slope * h) / h**2
            guess = sa.z + slope * (t - start_t) + curv * (t - start_t) ** 2
        if neighbour and guess is None:  # this ray's curvature is not known yet
            dist = [np.hypot(s.f_t - f[0], s.f_n - f[1]) for s in neighbour]
            k = int(np.argmin(dist))
            if dist[k] < own:
                s = neighbour[k]
                guess = s.z + (f - np.array([s.f_t, s.f_n])) @ s.dz_df
        return guess

    def at(t):
        nonlocal solves
        solves += 1
        start_t = min(states, key=lambda k: abs(k - t))  # the nearest converged state of this ray
        s = model.solve(*(t * d), steps=1, start=states[start_t], guess=first_iterate(t, start_t))
        states[t] = s
        dg = None if s.criterion_gradient is None else float(d @ s.criterion_gradient)
        return _Point(t, s.criterion - 1.0, dg)

    def result(t, bracket, status, message=""):
        kept = tuple(states[k] for k in sorted(states) if k > 0)
        return RayResult(tuple(map(float, d)), t, bracket, status, message, solves), kept

    cap = np.inf
    if t_guess is None:
        t_guess = min(t_max, 1.0 / rate0) if rate0 > 0 else t_max
        # the linear estimate knows nothing of buckling: when it predicts a large load (a load
        # along the chord), march in steps of at most a tenth of the pull-off force so that
        # Newton's method is not asked to jump toward a limit point from afar
        cap = 0.1
    t_guess = float(np.clip(t_guess, 1e-6, t_max))
    lo = _Point(0.0, -1.0, rate0)
    step = min(max_step * t_guess, cap)
    try:
        while True:
            hi = at(min(lo.t + step, t_max))
            if hi.g >= 0:
                break
            if hi.t >= t_max:
                return result(t_max, (t_max, np.inf), "open")
            # aim the next step just past the predicted crossing (Newton on g), within limits
            slope = hi.dg if hi.dg is not None else (hi.g - lo.g) / (hi.t - lo.t)
            guess = hi.t - hi.g / slope if slope > 0 else hi.t + step
            step = float(np.clip(1.03 * (guess - hi.t), min(0.05 * t_guess, cap),
                                 min(max_step * max(t_guess, hi.t), cap)))
            lo = hi
        t_lo, t_hi = _refine(lo, hi, at, rtol)
    except ConvergenceError as exc:
        reached = float(np.hypot(*exc.load_reached))
        return result(reached, (np.nan, np.nan), "failed", str(exc))
    return result(0.5 * (t_lo + t_hi), (float(t_lo), float(t_hi)), "detached")


def ray_directions(n: int, aspect: float = 1.0, offset: float = 0.5) -> np.ndarray:
    """``n`` unit directions, uniform in angle in the plane ``(f_t / aspect, f_n)``; shape (n, 2).

    A region elongated along ``f_t`` by about ``aspect`` is then sampled evenly along its boundary.
    """
    if int(n) != n or n < 3:
        raise ValueError(f"n = {n!r}, allowed an integer >= 3")
    if not aspect > 0:
        raise ValueError(f"aspect = {aspect!r}, allowed > 0")
    a = 2 * np.pi * (np.arange(n) + offset) / n
    d = np.column_stack([aspect * np.cos(a), np.sin(a)])
    return d / np.hypot(d[:, 0], d[:, 1])[:, None]


_MODELS: dict = {}


def _chunk(setup: ContinuumSetup, directions, t_max, rtol, hints=None):
    """Rays of one worker, continued from ray to ray (the model is built once per process).

    ``hints`` (one expected load or None per ray), if given, replace the previous ray's load as each ray's
    ``t_guess``; the previous ray's states still seed Newton when it is within 0.1 rad of the ray."""
    key = repr(setup)
    model = _MODELS.get(key)
    if model is None:
        _MODELS.clear()  # keep one model per process: a sweep over setups must not pile them up
        model = _MODELS.setdefault(key, ContinuumModel(setup))
    out, guess, previous, last = [], None, (), None
    for i, d in enumerate(directions):
        near = last is None or np.arccos(np.clip(np.dot(d, last) / np.hypot(*d) / np.hypot(*last), -1, 1)) < 0.1
        if hints is not None:
            guess = hints[i]
        r, previous = detach_with_states(model, d, t_guess=guess, t_max=t_max, rtol=rtol,
                                         neighbour=previous if near else ())
        guess, last = (r.t if r.status == "detached" else None), np.asarray(d, dtype=float)
        out.append(r)  # the states stay in the worker
    return out


def adhesion_region(setup: ContinuumSetup, directions, t_max: float = 50.0, rtol: float = 1e-4,
                    workers: int = 2, pool=None) -> FERegion:
    """FE adhesion region along the given rays, in parallel over ``workers`` processes.

    Parameters
    ----------
    setup : ContinuumSetup
    directions : array_like, shape (n, 2)
        Ray directions, e.g. from :func:`ray_directions`, ordered by angle (continuation works
        from each ray to the next within a worker's chunk).
    t_max : float
        Load-magnitude cap per ray.
    rtol : float
        Relative bracket width of each boundary point.
    workers : int
        Processes (1 runs in this process).
    pool : concurrent.futures.Executor, optional
        Worker processes to use, e.g. one kept across several calls on parts of a region: each process
        builds the model once and keeps it for the calls after. Default: a pool of ``workers`` for this call.
    """
    directions = np.asarray(directions, dtype=float)
    if directions.ndim != 2 or directions.shape[1] != 2:
        raise ValueError(f"directions.shape = {directions.shape}, expected (n, 2)")
    if int(workers) != workers or workers < 1:
        raise ValueError(f"workers = {workers!r}, allowed an integer >= 1")
    chunks = [c for c in np.array_split(directions, workers) if len(c)]
    n = len(chunks)
    if pool is not None:
        results = list(pool.map(_chunk, [setup] * n, chunks, [t_max] * n, [rtol] * n))
    elif workers == 1:
        results = [_chunk(setup, c, t_max, rtol) for c in chunks]
    else:
        with ProcessPoolExecutor(max_workers=workers) as own:
            results = list(own.map(_chunk, [setup] * n, chunks, [t_max] * n, [rtol] * n))
    return FERegion.from_rays(r for chunk in results for r in chunk)


def adaptive_region(setup: ContinuumSetup, directions=None, t_max: float = 50.0, rtol: float = 1e-4,
                    workers: int = 2, **adaptive):
    """The FE adhesion region with rays added where neighbours disagree (:func:`fem.rays.adaptive_rays`).

    Each level's new rays (bisections in angle) start from the expected load of their two known neighbours
    (the geometric mean of their detachment loads, or the one that detached); the worker processes, and the
    model each builds, are kept from level to level.

    Parameters
    ----------
    setup : ContinuumSetup
    directions : array_like, shape (n, 2), optional
        First level (e.g. the 48 rays of ``calibration.model_error``); default :func:`fem.rays.adaptive_rays`'s.
    t_max, rtol, workers
        As :func:`adhesion_region`.
    **adaptive
        ``n_initial``, ``load_tol``, ``tol``, ``max_rays``, ``min_angle`` of :func:`fem.rays.adaptive_rays`.

    Returns
    -------
    fem.rays.AdaptiveRays
        With the ray count, the area and its sampling uncertainty (``area_change``, ``iou_change``).
    """
    from ..rays import adaptive_rays

    if int(workers) != workers or workers < 1:
        raise ValueError(f"workers = {workers!r}, allowed an integer >= 1")
    known_angle, known_t = [], []  # detached rays so far

    def hints_for(theta):
        if not known_angle:
            return [None] * len(theta)
        a = np.asarray(known_angle)
        t = np.asarray(known_t)
        order = np.argsort(a)
        a, t = a[order], t[order]
        k = np.searchsorted(a, theta)
        lo, hi = t[(k - 1) % a.size], t[k % a.size]
        return [float(np.sqrt(x * y)) for x, y in zip(lo, hi)]

    def detach(d, pool):
        d = np.asarray(d, dtype=float)
        theta = np.arctan2(d[:, 1], d[:, 0])
        order = np.argsort(theta)
        hints = hints_for(theta[order])
        parts = [(c, [hints[i] for i in idx]) for c, idx in
                 zip(np.array_split(d[order], workers), np.array_split(np.arange(d.shape[0]), workers)) if len(c)]
        if pool is None:
            results = [_chunk(setup, c, t_max, rtol, h) for c, h in parts]
        else:
            results = list(pool.map(_chunk, [setup] * len(parts), [c for c, _ in parts], [t_max] * len(parts),
                                    [rtol] * len(parts), [h for _, h in parts]))
        rays = [r for chunk in results for r in chunk]
        out = [None] * len(rays)
        for i, r in zip(order, rays):
            out[i] = r
            if r.status == "detached":
                known_angle.append(float(np.arctan2(r.direction[1], r.direction[0])))
                known_t.append(r.t)
        return FERegion.from_rays(out)

    if workers == 1:
        return adaptive_rays(lambda d: detach(d, None), directions, **adaptive)
    with ProcessPoolExecutor(max_workers=workers) as pool:
        return adaptive_rays(lambda d: detach(d, pool), directions, **adaptive)
