"""Equilibrium of a one-degree-of-freedom seta on the branch reached from zero load.

The flexible models reduce to one scalar equation in the chord rotation ``x = dtheta``
(docs/model.md, "Sign of the bending"):

    R(x; s) = g(x) - (1 + eps) s h(theta),   theta = theta0 + x,   eps = s p(theta) / k_t,

with ``h = f_n cos theta - f_t sin theta``, ``p = f_t cos theta + f_n sin theta`` and ``g`` the spring law,
for proportional loading ``s (f_t, f_n)``, ``0 <= s <= 1``. Quasi-statically the rotation moves from
``x = 0`` toward the side where the load pushes it and stops at the first root of ``R(.; s)``; the state at
``s = 1`` is therefore the **first root of R(.; 1) in the direction of motion**, whatever folds the path had
(a fold makes the first root jump, which is the snap). The solver

1. certifies, where it can, that ``R`` is strictly increasing along the whole interval
   (``g' + min(0, p) - |f|^2 / k_t > 0``, a bound valid for every ``s <= 1``): then the root is unique,
   no fold is possible, and a bracketed Newton iteration finds it;
2. elsewhere marches in ``x`` with step ``step`` (default 0.01 rad) to bracket the first root, and watches
   the load factor ``q(x)`` at which ``x`` is an equilibrium: where ``q`` falls after rising, the path folds
   (a snap at load factor ``s_f``, from the fold to the first later ``x`` with ``q(x) = s_f``).
   Folds narrower than ``step`` can go unseen; the final state is exact regardless: a stride is never longer
   than the distance over which ``R`` provably keeps its sign (:func:`root_free_length`, from ``R``, ``dR/dx`` and
   a bound on ``|d2R/dx2|``), so no pair of close roots is stepped over, and where samples stand in for the
   march (:func:`sampled_first_root`) the same bound covers every gap between them.

A chord angle outside ``(0, pi)`` means the seta lies flat on the surface or folds over: such loads
have no admissible equilibrium and are flagged, not solved.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ReducedModelError
from .mechanics import axial_load

#: absolute tolerance of the chord rotation at a root, rad
XTOL = 1e-13
#: strides of a scalar load step before it gives up (it creeps, by the root-free length, only near a double root)
_MAX_STRIDES = 100_000


@dataclass(frozen=True)
class BranchState:
    """Chord rotation on the branch from zero (flat arrays, one entry per load).

    Attributes
    ----------
    dtheta : chord rotation, rad (NaN where not admissible)
    admissible : an equilibrium with ``0 < theta < pi`` exists on the branch
    tangent : ``dR/dx`` at the state; positive means stable
    snapped : the path from zero folded before reaching the load
    snap_load : load factor ``s`` at the first fold (NaN if none)
    snap_from, snap_to : chord rotation just before and just after the first snap (NaN if none)
    bifurcated : the load is aligned with the chord (to round-off) and the straight state is unstable: the
        seta buckled, and the side it went to was chosen by the round-off of the load, not by the mechanics
        (the side is ``dtheta > 0`` where the residual is exactly zero)
    """

    dtheta: np.ndarray
    admissible: np.ndarray
    tangent: np.ndarray
    snapped: np.ndarray
    snap_load: np.ndarray
    snap_from: np.ndarray
    snap_to: np.ndarray
    bifurcated: np.ndarray


def residual(x, f_t, f_n, theta0, k_t, spring, s=1.0):
    """``R(x; s)`` and ``dR/dx`` (see the module docstring)."""
    theta = theta0 + x
    c, sn = np.cos(theta), np.sin(theta)
    p = s * (f_t * c + f_n * sn)
    h = s * (f_n * c - f_t * sn)
    eps = p / k_t
    r = spring.moment(x) - (1.0 + eps) * h
    dr = spring.tangent(x) + (1.0 + eps) * p - h * h / k_t
    return r, dr


def load_factor(x, f_t, f_n, theta0, k_t, spring):
    """Load factor ``s >= 0`` at which rotation ``x`` is an equilibrium of radial loading; NaN if none."""
    theta = theta0 + x
    h = f_n * np.cos(theta) - f_t * np.sin(theta)
    p = axial_load(f_t, f_n, theta)
    g = spring.moment(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = h * h + 4.0 * h * p * g / k_t
        s = 2.0 * g / (h + np.sign(h) * np.sqrt(disc))
    return np.where((disc >= 0) & (s >= 0), s, np.nan)


def _min_cos(a, b):
    """Minimum of ``cos`` over ``[a, b]`` (arrays, ``a <= b``)."""
    k = np.ceil((a - np.pi) / (2 * np.pi))
    contains_pi = np.pi + 2 * np.pi * k <= b
    return np.where(contains_pi, -1.0, np.minimum(np.cos(a), np.cos(b)))


def certified(lo, hi, f_t, f_n, theta0, k_t, spring):
    """True where ``R(.; s)`` is strictly increasing on ``[lo, hi]`` for every ``s`` in ``[0, 1]``.

    With ``alpha = theta - atan2(f_n, f_t)``, ``dR/dx = g' + s |f| cos(alpha) + s^2 |f|^2 cos(2 alpha) / k_t``,
    bounded below by ``min g' + min(0, |f| min cos alpha) + min(0, |f|^2 min cos 2 alpha / k_t)``.
    """
    f = np.hypot(f_t, f_n)
    a0 = theta0 + lo - np.arctan2(f_n, f_t)
    a1 = theta0 + hi - np.arctan2(f_n, f_t)
    bound = (spring.tangent_min(lo, hi) + np.minimum(0.0, f * _min_cos(a0, a1))
             + np.minimum(0.0, f * f / k_t * _min_cos(2 * a0, 2 * a1)))
    return bound > 0


def _max_abs_sin(a, b):
    """Maximum of ``|sin|`` over ``[a, b]`` (arrays, ``a <= b``): 1 where the interval holds an odd multiple of
    ``pi/2``, else at an end."""
    k = np.ceil((a - 0.5 * np.pi) / np.pi)
    return np.where(0.5 * np.pi + np.pi * k <= b, 1.0, np.maximum(np.abs(np.sin(a)), np.abs(np.sin(b))))


def curvature_bound(lo, hi, f_t, f_n, k_t, spring, theta0=None):
    """An upper bound of ``|d2R/dx2|`` on ``[lo, hi]`` for ``s = 1``: with ``psi = atan2(f_n, f_t) - theta``,
    ``R = g - |f| sin psi - |f|^2 sin(2 psi) / (2 k_t)`` and ``R'' = g'' + |f| sin psi + 2 |f|^2 sin(2 psi) / k_t``,
    so ``|R''| <= max |g''| + |f| max |sin psi| + 2 |f|^2 max |sin 2 psi| / k_t``, the maxima over the interval
    (``theta0`` given) or 1 (``theta0 = None``, a bound for every interval). The local bound matters where ``R``
    nearly vanishes along a stretch (a load along the chord at the buckling load, ``R ~ x^3``): there the global
    one lets the march creep by strides ``~ x^2``, the local one by strides ``~ x``."""
    f = np.hypot(f_t, f_n)
    ext = 2.0 * f * f / k_t if math.isfinite(k_t) else 0.0
    if theta0 is None:
        return spring.curvature_max(lo, hi) + f + ext
    a = np.arctan2(f_n, f_t) - theta0 - np.asarray(hi, dtype=float)  # psi falls as x rises
    b = np.arctan2(f_n, f_t) - theta0 - np.asarray(lo, dtype=float)
    return spring.curvature_max(lo, hi) + f * _max_abs_sin(a, b) + ext * _max_abs_sin(2.0 * a, 2.0 * b)


def root_free_length(r, slope, curvature):
    """Distance ``t >= 0`` ahead over which a function cannot vanish, given its value ``r``, its slope along the
    direction of travel and a bound ``curvature`` of its second derivative: ``|R(t)| >= rho + sigma t - M t^2 / 2``
    with ``rho = |r|`` and ``sigma = sign(r) slope`` (at ``r = 0``, a simple root, it leaves zero at ``|slope|``),
    which stays positive for ``t`` below the positive root of that quadratic (``inf`` if there is none)."""
    rho = np.abs(r)
    sigma = np.where(r == 0, np.abs(slope), np.sign(r) * slope)
    m = np.broadcast_to(curvature, np.shape(rho))
    disc = np.sqrt(sigma * sigma + 2.0 * m * rho)
    with np.errstate(divide="ignore", invalid="ignore"):
        ahead = np.where(m > 0, (sigma + disc) / m, np.inf)  # sigma >= 0: no cancellation
        back = 2.0 * rho / (disc - sigma)  # sigma < 0: the same root, written without cancellation
    return np.where(sigma >= 0, ahead, back)


def sampled_first_root(x, f_t, f_n, theta0, k_t, spring, n=64):
    """True where ``x`` (a root of ``R(.; 1)``) is certified the first root on the way from 0, with no fold on
    the way to the resolution ``|x| / n``: on ``n + 1`` samples of ``[0, x]`` ``R`` keeps the sign it has at 0, the
    root-free lengths (:func:`root_free_length`) from the two ends of every gap between samples cover it, so no
    root hides between them, and the load factor ``q`` rises monotonically."""
    t = np.linspace(0.0, 1.0, n + 1)
    xs = x[:, None] * t[None, :]
    ft, fn = f_t[:, None], f_n[:, None]
    r, dr = residual(xs, ft, fn, theta0, k_t, spring)
    r[:, -1] = 0.0  # x is a root (to XTOL): the gap before it is covered from its end by the slope there
    r0 = r[:, 0]
    q = load_factor(xs[:, 1:-1], ft, fn, theta0, k_t, spring)
    same = np.all(np.sign(r[:, 1:-1]) == np.sign(r0)[:, None], axis=1)
    d = np.where(x < 0, -1.0, 1.0)[:, None]
    m = curvature_bound(np.minimum(0.0, x), np.maximum(0.0, x), f_t, f_n, k_t, spring)[:, None]
    gap = np.abs(x) / n
    with np.errstate(invalid="ignore"):
        covered = np.all(root_free_length(r[:, :-1], d * dr[:, :-1], m)
                         + root_free_length(r[:, 1:], -d * dr[:, 1:], m) > gap[:, None], axis=1)
        # inf - inf where no load factor exists; such rows fail anyway
        rising = np.all(np.diff(q, axis=1) > 0, axis=1) & np.all(np.isfinite(q), axis=1)
    return same & covered & rising


def bracketed_root(fun, a, b, ra, max_iter=200, x0=None):
    """Newton with bisection safeguard for roots of ``fun`` bracketed by ``[a, b]`` (any order).

    ``fun(x, idx)`` returns ``(R, dR)`` for the entries ``idx``; ``ra`` is ``R(a)``. Raises
    :class:`ReducedModelError` if the bracket does not close (it always does unless ``fun`` is not
    continuous). ``x0`` is an optional first iterate (the midpoint where it lies outside the bracket).
    """
    a = np.array(a, dtype=float)
    b = np.array(b, dtype=float)
    sa = np.sign(ra)
    x = 0.5 * (a + b)
    if x0 is not None:
        inside = (x0 - a) * (x0 - b) < 0
        x = np.where(inside, x0, x)
    out = x.copy()
    act = np.arange(x.size)
    for _ in range(max_iter):
        r, dr = fun(x[act], act)
        same = np.sign(r) == sa[act]
        a[act] = np.where(same, x[act], a[act])
        b[act] = np.where(same, b[act], x[act])
        with np.errstate(divide="ignore", invalid="ignore"):
            xn = x[act] - r / dr
        lo = np.minimum(a[act], b[act])
        hi = np.maximum(a[act], b[act])
        bad = ~((xn > lo) & (xn < hi))
        xn = np.where(bad, 0.5 * (lo + hi), xn)
        xn = np.where(r == 0, x[act], xn)  # an exact root stays put
        step = np.abs(xn - x[act])
        x[act] = xn
        done = (step < XTOL) | (hi - lo < XTOL)
        out[act[done]] = x[act[done]]
        act = act[~done]
        if act.size == 0:
            return out
    raise ReducedModelError(
        f"root refinement did not reach |d dtheta| < {XTOL} in {max_iter} iterations for "
        f"{act.size} load(s); first unconverged dtheta = {x[act[0]]!r}"
    )


def radial_branch(spring, theta0: float, f_t, f_n, k_t: float, step: float = 0.01,
                  watch_folds: bool = True) -> BranchState:
    """Solve every load of the flat arrays ``f_t, f_n`` on its branch from zero (module docstring).

    ``watch_folds=False`` is for callers that need the final state only (the adhesion regions): where the
    march cannot certify a stride it may still take it whole when it is shorter than the root-free length
    ahead (:func:`root_free_length`: no root inside). The final state is the same; folds passed inside such a
    stride go unrecorded (``snapped`` and the ``snap_*`` fields are then not reliable)."""
    f_t = np.asarray(f_t, dtype=float).ravel()
    f_n = np.asarray(f_n, dtype=float).ravel()
    n = f_t.size
    x_lo, x_hi = -theta0, math.pi - theta0
    r0, dr0 = residual(np.zeros(n), f_t, f_n, theta0, k_t, spring)
    # a load along the chord (to round-off) with the straight state unstable: a bifurcation, not a branch
    fmag = np.hypot(f_t, f_n)
    bifurcated = (np.abs(r0) <= 1e-12 * fmag * (1.0 + fmag / k_t)) & (dr0 <= 0)
    d = np.where(r0 < 0, 1.0, -1.0)
    d[bifurcated & (r0 == 0)] = 1.0
    dtheta = np.full(n, np.nan)
    straight = (r0 == 0) & ~bifurcated
    dtheta[straight] = 0.0
    todo = ~straight & ~bifurcated
    snapped = np.zeros(n, dtype=bool)
    snap_load = np.full(n, np.nan)
    snap_from = np.full(n, np.nan)
    snap_to = np.full(n, np.nan)
    # the end of the bracket [0, d B]: |g(x)| <= |M_F| <= (1 + |f|/k_t) |f|
    bound = spring.rotation_bound((1.0 + fmag / k_t) * fmag)
    edge = np.where(d > 0, x_hi, x_lo) * (1.0 - 1e-12)
    xb = np.where(np.abs(d * bound) < np.abs(edge), d * bound, edge)
    rb, _ = residual(xb, f_t, f_n, theta0, k_t, spring)
    # 1. any root in [0, xb] by bracketed Newton
    a = np.zeros(n)
    b = np.where(todo & (np.sign(rb) != np.sign(r0)), xb, np.nan)
    first = np.flatnonzero(np.isfinite(b))
    _solve_brackets(first, a, b, dtheta, spring, theta0, f_t, f_n, k_t)
    # 2. is it the first root, with no fold on the way? certificate, then samples
    x = dtheta[first]
    ok = certified(np.minimum(0, x), np.maximum(0, x), f_t[first], f_n[first], theta0, k_t, spring)
    doubt = first[~ok]
    if doubt.size:
        ok2 = sampled_first_root(dtheta[doubt], f_t[doubt], f_n[doubt], theta0, k_t, spring)
        doubt = doubt[~ok2]
    # 3. no sign change at xb (an even number of roots in between): the first sign change on samples
    nobr = np.flatnonzero(todo & ~np.isfinite(b))
    # ... unless R is certified monotone up to the edge: then there is no root at all (inadmissible)
    whole = certified(np.minimum(0, xb[nobr]), np.maximum(0, xb[nobr]), f_t[nobr], f_n[nobr], theta0, k_t, spring)
    none = nobr[whole & (np.abs(xb[nobr]) >= np.abs(edge[nobr]))]
    nobr = nobr[~np.isin(nobr, none)]
    if nobr.size:
        got = _sampled_bracket(nobr, xb, a, b, spring, theta0, f_t, f_n, k_t)
        _solve_brackets(got, a, b, dtheta, spring, theta0, f_t, f_n, k_t)
        ok3 = sampled_first_root(dtheta[got], f_t[got], f_n[got], theta0, k_t, spring)
        doubt = np.union1d(doubt, got[~ok3])
    # 4. march where no bracket was found or the root is in doubt
    marched = np.union1d(np.setdiff1d(np.flatnonzero(todo & ~np.isfinite(b)), none), doubt)
    marched = np.union1d(marched, np.flatnonzero(bifurcated))
    if marched.size:
        dtheta[marched] = np.nan
        a[marched] = 0.0
        b[marched] = np.nan
        _march(marched, a, b, d, spring, theta0, f_t, f_n, k_t, step, (x_lo, x_hi),
               snapped, snap_load, snap_from, snap_to, np.where(bifurcated, d * 1e-9, 0.0), watch_folds)
        _solve_brackets(marched[np.isfinite(b[marched])], a, b, dtheta, spring, theta0, f_t, f_n, k_t)
    _, tangent = residual(np.nan_to_num(dtheta), f_t, f_n, theta0, k_t, spring)
    admissible = np.isfinite(dtheta)
    return BranchState(dtheta, admissible, np.where(admissible, tangent, np.nan), snapped,
                       snap_load, snap_from, snap_to, bifurcated)


def _sampled_bracket(idx, xb, a, b, spring, theta0, f_t, f_n, k_t, n=64):
    """Bracket the first sign change of ``R(.; 1)`` on ``n`` samples of ``(0, xb]`` (in place in ``a, b``);
    returns the entries that got a bracket."""
    t = np.linspace(0.0, 1.0, n + 1)[1:]
    xs = xb[idx, None] * t[None, :]
    r, _ = residual(xs, f_t[idx, None], f_n[idx, None], theta0, k_t, spring)
    r0, _ = residual(np.zeros(idx.size), f_t[idx], f_n[idx], theta0, k_t, spring)
    change = np.sign(r) != np.sign(r0)[:, None]
    has = change.any(axis=1)
    j = np.argmax(change, axis=1)
    rows = np.flatnonzero(has)
    k = idx[rows]
    a[k] = np.where(j[rows] > 0, xs[rows, np.maximum(j[rows] - 1, 0)], 0.0)
    b[k] = xs[rows, j[rows]]
    return k


def _solve_brackets(idx, a, b, out, spring, theta0, f_t, f_n, k_t):
    """Refine the brackets ``[a, b]`` of the entries ``idx`` into ``out`` (in place)."""
    if idx.size == 0:
        return
    ra, dra = residual(a[idx], f_t[idx], f_n[idx], theta0, k_t, spring)

    def fun(x, sub):
        j = idx[sub]
        return residual(x, f_t[j], f_n[j], theta0, k_t, spring)

    with np.errstate(divide="ignore", invalid="ignore"):
        x0 = a[idx] - ra / dra  # one Newton step from the bracket's start
    out[idx] = bracketed_root(fun, a[idx], b[idx], ra, x0=x0)


def _march(idx, a, b, d, spring, theta0, f_t, f_n, k_t, step, x_range,
           snapped, snap_load, snap_from, snap_to, start, watch_folds=True):
    """Bracket the first root for the entries ``idx`` by marching; record the first fold (in place).

    The step adapts: a stride over which ``R`` is certified increasing (no fold, at most one root) is
    taken whole and doubled next time; a stride that fails the certificate is halved down to ``step``,
    and strides of at most ``step`` are then taken with the fold watch on ``q``. No stride is longer than the
    root-free length ahead of its start (:func:`root_free_length`) unless it is certified, so a pair of close
    roots is never stepped over: near a root that the march only touches the strides shrink toward it, and a
    root-free length below ``XTOL`` is that root. ``watch_folds=False`` takes every root-free stride whole.
    """
    x_lo, x_hi = x_range
    lo_edge, hi_edge = x_lo * (1 - 1e-12), x_hi * (1 - 1e-12)
    ft, fn, dd = f_t[idx], f_n[idx], d[idx]
    m = idx.size
    x_prev = start[idx].copy()  # a hair off the straight state where that is an (unstable) root
    r_prev, dr_prev = residual(x_prev, ft, fn, theta0, k_t, spring)
    curv = curvature_bound(np.full(m, lo_edge), np.full(m, hi_edge), ft, fn, k_t, spring)
    stride = np.full(m, 0.25)
    qmax = np.zeros(m)
    x_at_max = np.zeros(m)
    folded = np.zeros(m, dtype=bool)
    landed = np.zeros(m, dtype=bool)
    act = np.arange(m)
    max_iter = 64 * int(math.ceil((x_hi - x_lo) / step))
    for _ in range(max_iter):
        free = root_free_length(r_prev[act], dd[act] * dr_prev[act], curv[act])
        if not watch_folds:  # a stride with no root in it (a hair short of the bound, against its rounding)
            stride[act] = np.maximum(stride[act], np.minimum(0.99 * free, 1.0))
        xp = x_prev[act]
        x = np.clip(xp + dd[act] * stride[act], lo_edge, hi_edge)
        lo, hi = np.minimum(xp, x), np.maximum(xp, x)
        cert = certified(lo, hi, ft[act], fn[act], theta0, k_t, spring)
        # where that cuts an uncertified stride: the same length from the curvature bound on this stride alone
        # (it holds on any part of the stride)
        cut = np.flatnonzero(~cert & (hi - lo > free))
        if cut.size:
            j = act[cut]
            local = curvature_bound(lo[cut], hi[cut], ft[j], fn[j], k_t, spring, theta0)
            free[cut] = np.maximum(free[cut], np.minimum(root_free_length(r_prev[j], dd[j] * dr_prev[j], local),
                                                         hi[cut] - lo[cut]))
        ok = (cert | (np.abs(x - xp) <= free)) if not watch_folds else cert
        retry = ~ok & (stride[act] > step)
        stride[act[retry]] *= 0.5
        go = ~retry
        act_go = act[go]
        xp, x, free, cert = xp[go], x[go], free[go], cert[go]
        # an uncertified stride goes no farther than R provably keeps its sign; a root-free length below XTOL
        # is a root the march touches (a double root, or one closer than the tolerance)
        short = ~cert & (np.abs(x - xp) >= free)
        at_root = short & (free <= XTOL)
        x = np.where(short & ~at_root, np.clip(xp + dd[act_go] * free, lo_edge, hi_edge), x)
        x = np.where(at_root, xp, x)
        out = ((x == lo_edge) | (x == hi_edge)) & ~at_root
        r, dr = residual(x, ft[act_go], fn[act_go], theta0, k_t, spring)
        q = np.nan_to_num(load_factor(x, ft[act_go], fn[act_go], theta0, k_t, spring), nan=-np.inf)
        # first fold: q falls below its running maximum while that maximum is < 1
        crossed = (np.sign(r) != np.sign(r_prev[act_go])) | at_root
        newfold = ~folded[act_go] & ~crossed & (q < qmax[act_go]) & (qmax[act_go] < 1.0)
        if newfold.any():
            k = act_go[newfold]
            folded[k] = True
            snap_load[idx[k]] = qmax[k]
            snap_from[idx[k]] = x_at_max[k]
        # the state after the first snap: q climbs back to the fold's load factor
        back = folded[act_go] & ~landed[act_go] & (q >= snap_load[idx[act_go]])
        if back.any():
            k = act_go[back]
            landed[k] = True
            snap_to[idx[k]] = _refine_level(xp[back], x[back], snap_load[idx[k]], ft[k], fn[k],
                                             theta0, k_t, spring)
        rise = q > qmax[act_go]
        qmax[act_go] = np.where(rise, q, qmax[act_go])
        x_at_max[act_go] = np.where(rise, x, x_at_max[act_go])
        k = act_go[crossed]
        a[idx[k]] = xp[crossed]
        b[idx[k]] = x[crossed]
        r_prev[act_go] = r
        dr_prev[act_go] = dr
        x_prev[act_go] = x
        grow = ok[go] & ~short
        stride[act_go[grow]] = np.minimum(2.0 * stride[act_go[grow]], 1.0)
        finished = np.zeros(m, dtype=bool)
        finished[act_go[crossed | out]] = True
        act = act[~finished[act]]
        if act.size == 0:
            break
    else:
        raise ReducedModelError(f"march did not bracket {act.size} load(s) in {max_iter} strides")
    snapped[idx] = folded & np.isfinite(b[idx])
    lost = ~np.isfinite(b[idx])
    snap_load[idx[lost]] = np.nan
    k = idx[snapped[idx]]
    if k.size and watch_folds:  # the fold to better than the march's grid: the maximum of q around the grid's best point
        x_f, q_f = _refine_fold(snap_from[k], 2.0 * step, f_t[k], f_n[k], theta0, k_t, spring)
        # a refinement can only raise the grid's maximum (where q has no value around it, the grid's point stays)
        better = np.isfinite(q_f) & (q_f >= snap_load[k])
        snap_from[k] = np.where(better, x_f, snap_from[k])
        snap_load[k] = np.where(better, q_f, snap_load[k])
        # a fold at load factor >= 1 is not passed on the way to the load (round-off at a bifurcation): no snap
        past = k[snap_load[k] >= 1.0]
        snapped[past] = False
        snap_load[past] = snap_from[past] = snap_to[past] = np.nan


def _refine_fold(x, half, ft, fn, theta0, k_t, spring, n_iter=80):
    """Golden-section search for the maximum of the load factor ``q`` within ``x +- half`` (a fold is a
    maximum of ``q`` along the branch); returns the rotation and the load factor there."""
    inv = (math.sqrt(5.0) - 1.0) / 2.0

    def q(z):
        return np.nan_to_num(load_factor(z, ft, fn, theta0, k_t, spring), nan=-np.inf)

    a, b = x - half, x + half
    c, d = b - inv * (b - a), a + inv * (b - a)
    qc, qd = q(c), q(d)
    for _ in range(n_iter):
        left = qc > qd
        a, b = np.where(left, a, c), np.where(left, d, b)
        c, d = np.where(left, b - inv * (b - a), d), np.where(left, c, a + inv * (b - a))
        qc, qd = np.where(left, q(c), qd), np.where(left, qc, q(d))
    best = 0.5 * (a + b)
    return best, q(best)


def _refine_level(x0, x1, level, ft, fn, theta0, k_t, spring, n_iter=60):
    """Bisection for ``q(x) = level`` in ``[x0, x1]`` with ``q(x0) < level <= q(x1)``."""
    for _ in range(n_iter):
        xm = 0.5 * (x0 + x1)
        qm = np.nan_to_num(load_factor(xm, ft, fn, theta0, k_t, spring), nan=-np.inf)
        below = qm < level
        x0 = np.where(below, xm, x0)
        x1 = np.where(below, x1, xm)
    return 0.5 * (x0 + x1)


def first_root_from(spring, theta0: float, f_t: float, f_n: float, k_t: float, x0: float,
                    step: float = 0.01) -> float:
    """First root of ``R(.; 1)`` met moving from ``x0`` in the direction the residual pushes (scalar):
    the quasi-static state after a load increment from an equilibrium at ``x0``. NaN if the chord angle
    leaves ``(0, pi)`` first."""
    x_lo, x_hi = -theta0 * (1 - 1e-12), (math.pi - theta0) * (1 - 1e-12)
    r0, _ = residual(x0, f_t, f_n, theta0, k_t, spring)
    if r0 == 0:
        return float(x0)
    d = 1.0 if r0 < 0 else -1.0
    curv = float(curvature_bound(x_lo, x_hi, f_t, f_n, k_t, spring))
    x, r, stride = float(x0), float(r0), 0.05
    _, dr = residual(x, f_t, f_n, theta0, k_t, spring)
    for _ in range(_MAX_STRIDES):
        x1 = min(max(x + d * stride, x_lo), x_hi)
        cert = bool(certified(min(x, x1), max(x, x1), f_t, f_n, theta0, k_t, spring))
        if stride > step and not cert:
            stride *= 0.5
            continue
        if not cert:  # no farther than R provably keeps its sign (radial_branch's march does the same)
            local = curvature_bound(min(x, x1), max(x, x1), f_t, f_n, k_t, spring, theta0)
            free = max(float(root_free_length(r, d * dr, curv)),
                       min(float(root_free_length(r, d * dr, local)), abs(x1 - x)))
            if free <= XTOL:
                return x  # a root the path touches
            x1 = min(max(x + d * min(stride, free), x_lo), x_hi)
        r1, dr = residual(x1, f_t, f_n, theta0, k_t, spring)
        if np.sign(r1) != np.sign(r):
            def fun(xx, idx):
                return residual(xx, f_t, f_n, theta0, k_t, spring)
            return float(bracketed_root(fun, np.array([x]), np.array([x1]), np.array([r]))[0])
        if x1 in (x_lo, x_hi):
            return math.nan
        x, r, stride = x1, float(r1), min(2.0 * stride, 0.5)
    raise ReducedModelError(f"the load step to (f_t, f_n) = ({f_t:.6g}, {f_n:.6g}) from dtheta = {x0:.6g} did not bracket "
                            f"its first root in {_MAX_STRIDES} strides (stopped at dtheta = {x:.6g}, R = {r:.3g})")
