"""Detachment along a load ray and the FE adhesion region.

Along a ray ``f = t d`` (``d`` a unit direction in the dimensionless ``(f_t, f_n)`` plane) the seta
is loaded proportionally from zero; it detaches at the smallest ``t`` where the detachment
measure (:mod:`fem.continuum.cohesive`) reaches ``sigma_ad``. The measure is monotone in ``t`` only
up to a point (bending relieves the contact moment, and in compression it can fall again), so the
ray is first **marched** in steps of at most ``max_step`` times the expected detachment load,
checking the measure at each converged step, and only then is the first crossing **bracketed** and
refined by the Illinois (modified regula falsi) method, every trial restarting from the
converged state at the lower end of the bracket. The expected load comes from the neighbouring
ray (continuation) or, for the first ray, from the linear response at a small load.

The region's boundary is found ray by ray; the rays are split into contiguous chunks, one per
worker process (``concurrent.futures.ProcessPoolExecutor``), each chunk continued ray to ray.
"""
from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
import numpy as np

from ..rays import FERegion, RayResult
from .errors import ConvergenceError
from .model import ContinuumModel, ContinuumSetup


def _illinois(g_lo, g_hi, lo, hi, evaluate, rtol, max_evals=40):
    """First root of ``g`` in ``[lo, hi]`` with ``g(lo) < 0 <= g(hi)``; returns the final bracket.

    Raises ConvergenceError if the bracket is still wider than ``rtol`` after ``max_evals`` evaluations."""
    side = 0
    for _ in range(max_evals + 1):
        if hi - lo <= rtol * hi:
            return lo, hi
        if _ == max_evals:
            raise ConvergenceError(f"detachment load: the bracket [{lo:.6g}, {hi:.6g}] is still wider than rtol = "
                                   f"{rtol:g} after {max_evals} evaluations", load_reached=(0.0, 0.0))
        t = hi - g_hi * (hi - lo) / (g_hi - g_lo)
        t = min(max(t, lo + 0.01 * (hi - lo)), hi - 0.01 * (hi - lo))
        g = evaluate(t)
        if g < 0:
            lo, g_lo = t, g
            if side == -1:
                g_hi *= 0.5
            side = -1
        else:
            hi, g_hi = t, g
            if side == 1:
                g_lo *= 0.5
            side = 1


def detach_along(model: ContinuumModel, direction, t_guess: float | None = None,
                 t_max: float = 50.0, rtol: float = 1e-4, max_step: float = 0.3) -> RayResult:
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

    Returns
    -------
    RayResult
    """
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

    def at(t, start_t):
        nonlocal solves
        solves += 1
        s = model.solve(*(t * d), steps=1, start=states[start_t])
        states[t] = s
        return s.criterion - 1.0

    cap = np.inf
    if t_guess is None:
        t0 = 1e-3
        c0 = at(t0, 0.0) + 1.0
        t_guess = min(t_max, t0 / c0) if c0 > 0 else t_max
        # the linear estimate knows nothing of buckling: when it predicts a large load (a load
        # along the chord), march in steps of at most a tenth of the pull-off force so that
        # Newton's method is not asked to jump toward a limit point from afar
        cap = 0.1
    t_guess = float(np.clip(t_guess, 1e-6, t_max))
    lo, g_lo = 0.0, -1.0
    step = min(max_step * t_guess, cap)
    try:
        while True:
            hi = min(lo + step, t_max)
            g_hi = at(hi, lo)
            if g_hi >= 0:
                break
            if hi >= t_max:
                return RayResult(tuple(map(float, d)), t_max, (t_max, np.inf), "open", solves=solves)
            # aim the next step at the linear extrapolation of the crossing, within limits
            slope = (g_hi - g_lo) / (hi - lo)
            guess = hi - g_hi / slope if slope > 0 else hi + step
            step = float(np.clip(1.1 * (guess - hi), min(0.05 * t_guess, cap),
                                 min(max_step * max(t_guess, hi), cap)))
            lo, g_lo = hi, g_hi
        lo, hi = _illinois(g_lo, g_hi, lo, hi, lambda t: at(t, max(k for k in states if k < t)), rtol)
    except ConvergenceError as exc:
        reached = float(np.hypot(*exc.load_reached))
        return RayResult(tuple(map(float, d)), reached, (np.nan, np.nan), "failed", str(exc), solves)
    return RayResult(tuple(map(float, d)), 0.5 * (lo + hi), (float(lo), float(hi)), "detached", solves=solves)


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


def _chunk(setup: ContinuumSetup, directions, t_max, rtol):
    """Rays of one worker, continued from ray to ray (the model is built once per process)."""
    key = repr(setup)
    model = _MODELS.get(key)
    if model is None:
        _MODELS.clear()  # keep one model per process: a sweep over setups must not pile them up
        model = _MODELS.setdefault(key, ContinuumModel(setup))
    out, guess = [], None
    for d in directions:
        r = detach_along(model, d, t_guess=guess, t_max=t_max, rtol=rtol)
        guess = r.t if r.status == "detached" else None
        out.append(r)
    return out


def adhesion_region(setup: ContinuumSetup, directions, t_max: float = 50.0, rtol: float = 1e-4,
                    workers: int = 2) -> FERegion:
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
    """
    directions = np.asarray(directions, dtype=float)
    if directions.ndim != 2 or directions.shape[1] != 2:
        raise ValueError(f"directions.shape = {directions.shape}, expected (n, 2)")
    if int(workers) != workers or workers < 1:
        raise ValueError(f"workers = {workers!r}, allowed an integer >= 1")
    chunks = [c for c in np.array_split(directions, workers) if len(c)]
    if workers == 1:
        results = [_chunk(setup, c, t_max, rtol) for c in chunks]
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            results = list(pool.map(_chunk, [setup] * len(chunks), chunks,
                                    [t_max] * len(chunks), [rtol] * len(chunks)))
    return FERegion.from_rays(r for chunk in results for r in chunk)
