"""Quasi-static load paths: the state followed along a polyline in ``(f_t, f_n)`` from zero load, the
work the loads do, the energy stored at the end and where the pad lets go (thesis Fig. 3.7, Cases 1-3)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from common import validate
from .branch import first_root_from, residual
from .errors import NoEquilibriumError

#: a rotation jump (rad) between path samples that makes the load step be halved ...
_SNAP_JUMP = 0.02
#: ... and, if it survives this many halvings, is reported as a snap
_SNAP_DEPTH = 12


@dataclass(frozen=True)
class LoadPath:
    """The state along a sampled load path.

    Attributes
    ----------
    f_t, f_n : (m,) loads at the samples; the path starts at zero load
    t : (m,) path parameter: vertex ``i`` of the polyline is at ``t = i``
    dtheta, eps, m_c, energy, u_t, u_n, stuck, stable : (m,) the state at each sample (see ``Equilibrium``)
    work : (m,) work ``int f_t du_t + f_n du_n`` done by the loads from zero up to each sample (trapezoidal)
    detach_t : path parameter where the pad first lets go (``f_n + 6 lam |m_c| = 1``, located by bisection
        to 1e-10 in ``t``); NaN if it stays stuck
    detach_load : ``(f_t, f_n)`` at that point (NaN pair if none)
    snaps : tuple of ``(t, dtheta_before, dtheta_after)`` for each snap between samples
    """

    f_t: np.ndarray
    f_n: np.ndarray
    t: np.ndarray
    dtheta: np.ndarray
    eps: np.ndarray
    m_c: np.ndarray
    energy: np.ndarray
    u_t: np.ndarray
    u_n: np.ndarray
    stuck: np.ndarray
    stable: np.ndarray
    work: np.ndarray
    detach_t: float
    detach_load: tuple
    snaps: tuple

    @property
    def final_energy(self) -> float:
        """Energy stored at the end of the path."""
        return float(self.energy[-1])

    @property
    def total_work(self) -> float:
        """Work done by the loads over the whole path."""
        return float(self.work[-1])


def _vertices(points) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 1:
        raise ValueError(f"points: expected an (m, 2) array of (f_t, f_n) vertices, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("points: expected finite vertices, got NaN or inf")
    if not np.allclose(p[0], 0.0):
        p = np.vstack([[0.0, 0.0], p])
    return p


def follow(model, points, n: int = 200) -> LoadPath:
    """Follow ``model`` along the polyline through ``points`` (``(m, 2)`` of ``(f_t, f_n)``), starting at
    zero load (prepended if the first vertex is not the origin), with ``n`` samples per segment.

    The state is continued from sample to sample (the first equilibrium met from the previous state),
    so a nonlinear spring follows its branch through the path and a fold shows up as a snap in ``snaps``.

    Raises
    ------
    ValueError
        Bad ``points`` or ``n``.
    reduced.errors.NoEquilibriumError
        The path leaves the admissible states (chord angle in ``(0, pi)``, chord strain above -1); the message
        says where.
    """
    n = validate.count("n", n, 1)
    verts = _vertices(points)
    t = np.concatenate([np.linspace(i, i + 1, n + 1)[:-1] for i in range(len(verts) - 1)] + [[len(verts) - 1.0]])
    loads = _at(verts, t)
    x = np.zeros(t.size)
    snaps = []
    for k in range(1, t.size):
        x[k], found = _continue(model, x[k - 1], (t[k - 1], loads[k - 1]), (t[k], loads[k]))
        snaps += found
        if not math.isfinite(x[k]):
            raise NoEquilibriumError(
                f"the load path leaves the admissible chord angles (0, pi) near t = {t[k]:.6g}, "
                f"(f_t, f_n) = ({loads[k, 0]:.6g}, {loads[k, 1]:.6g}): the seta would lie flat or fold over"
            )
    state = _states(model, loads, x)
    bad = np.flatnonzero(~state.admissible)
    if bad.size:
        k = int(bad[0])
        raise NoEquilibriumError(
            f"the chord strain reaches -1 near t = {t[k]:.6g}, (f_t, f_n) = ({loads[k, 0]:.6g}, {loads[k, 1]:.6g}): "
            f"the compressive load exceeds the tensile stiffness k_t = {model.tensile_stiffness:g}")
    du_t, du_n = np.diff(state.u_t), np.diff(state.u_n)
    fm = 0.5 * (loads[1:] + loads[:-1])
    work = np.concatenate([[0.0], np.cumsum(fm[:, 0] * du_t + fm[:, 1] * du_n)])
    detach_t, detach_load = _detachment(model, verts, t, x, state.stuck)
    return LoadPath(loads[:, 0], loads[:, 1], t, state.dtheta, state.eps, state.m_c, state.energy, state.u_t,
                    state.u_n, state.stuck, state.stable, work, detach_t, detach_load, tuple(snaps))


def _states(model, loads, x):
    """The continued states at ``loads`` ``(m, 2)`` with chord rotations ``x`` (their real tangent decides
    ``stable``)."""
    if math.isinf(model.stiffness):
        return model.equilibrium(loads[:, 0], loads[:, 1])
    _, tangent = residual(x, loads[:, 0], loads[:, 1], model.theta0, model.tensile_stiffness, model.spring_law)
    nan = np.full(x.size, np.nan)
    return model._state(loads[:, 0], loads[:, 1], x, tangent, np.zeros(x.size, bool), nan, nan, nan)


def _at(verts, t):
    """Loads at path parameters ``t`` on the polyline."""
    i = np.minimum(np.floor(t).astype(int), len(verts) - 2)
    w = (t - i)[:, None]
    return (1 - w) * verts[i] + w * verts[i + 1]


def _step(model, x_prev, load):
    """The state after moving the load to ``load`` from an equilibrium at rotation ``x_prev``."""
    if math.isinf(model.stiffness):
        return 0.0
    return first_root_from(model.spring_law, model.theta0, load[0], load[1], model.tensile_stiffness, x_prev)


def _continue(model, x0, start, end, depth=0):
    """The state at ``end = (t, load)`` continued from the equilibrium ``x0`` at ``start``, with the load step
    halved wherever the rotation jumps by more than ``_SNAP_JUMP``; a jump that survives
    ``_SNAP_DEPTH`` halvings (1/4096 of a sample step) is a snap: the branch ended there.
    Returns ``(x, snaps)`` with ``snaps`` a list of ``(t, dtheta_before, dtheta_after)``."""
    x1 = _step(model, x0, end[1])
    if not math.isfinite(x1) or abs(x1 - x0) < _SNAP_JUMP:
        return x1, []
    if depth >= _SNAP_DEPTH:
        return x1, [(float(end[0]), float(x0), float(x1))]
    mid = (0.5 * (start[0] + end[0]), 0.5 * (start[1] + end[1]))
    xm, first = _continue(model, x0, start, mid, depth + 1)
    if not math.isfinite(xm):
        return xm, first
    x1, second = _continue(model, xm, mid, end, depth + 1)
    return x1, first + second


def _detachment(model, verts, t, x, stuck):
    """First loss of contact along the path, refined by bisection in ``t`` on the continued state."""
    lost = np.flatnonzero(~stuck)
    if lost.size == 0:
        return math.nan, (math.nan, math.nan)
    k = int(lost[0])
    if k == 0:
        return 0.0, (0.0, 0.0)
    a, b = t[k - 1], t[k]
    xa = x[k - 1]
    for _ in range(60):
        m = 0.5 * (a + b)
        load = _at(verts, np.array([m]))[0]
        xm = _step(model, xa, load)
        e = _states(model, load[None, :], np.array([xm]))
        if bool(np.asarray(e.stuck).ravel()[0]):
            a, xa = m, xm
        else:
            b = m
        if b - a < 1e-10:
            break
    load = _at(verts, np.array([0.5 * (a + b)]))[0]
    return float(0.5 * (a + b)), (float(load[0]), float(load[1]))
