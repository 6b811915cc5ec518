"""The guided seta along proportional load paths, state by state: one path (:func:`guided_path`) or a fan of them
followed together (:func:`guided_fan`).

The root is clamped and the tip guided (its rotation held, the pad parallel to the surface); dead tip loads grow
proportionally from zero by the load control of :mod:`fem.path`. Each converged state records what the reduced
models are built from: the pad moment (the reaction at the held tip rotation, from the residual — nodally exact,
unlike the bending moment of the field at the tip) and the tip displacement.

``tip_spring`` (N m/rad) joins the tip to the pad by a rotational spring instead (a junction of finite rotational
stiffness, e.g. a compliant pad): the tip rotation is free, the spring's energy ``k phi_tip^2 / 2`` is added to the
beam's, and the pad moment is the spring's, ``-k phi_tip``. The spring has no length, so the beam is not changed:
its linear guided compliance is the beam's with ``1/k`` added in series to the tip rotation (``S_aa + 1/k``).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from common import validate

from .beam import Cholesky, Constraints
from .clamped import make_model, root_dofs, tip_load_vector
from .errors import ConvergenceError
from .path import CONTRACTION, JUMP, RELAX_ABOVE, PathResult, Problem, Settings, StepRecord, follow, follow_load


class SprungModel:
    """A :class:`fem.beam.BeamModel` with a linear spring on one dof: energy ``k U[dof]^2 / 2`` (internal units)
    added to the beam's. Everything else is the beam's (attributes are looked up on ``model``)."""

    def __init__(self, model, dof: int, k: float):
        self.model, self.dof, self.k = model, int(dof), float(k)
        self._diag = int(model.band_flat_index(np.array(self.dof), np.array(self.dof)))

    def __getattr__(self, name):
        if name == "model":  # not set yet (a copy or an unpickling builds the object without __init__)
            raise AttributeError(name)
        return getattr(self.model, name)

    def energy(self, U):
        return self.model.energy(U) + 0.5 * self.k * float(U[self.dof]) ** 2

    def assemble(self, U, tangent: bool = True):
        r, ab = self.model.assemble(U, tangent)
        r[self.dof] += self.k * U[self.dof]
        if ab is not None:
            ab[self.model.kl + self.model.ku, self.dof] += self.k
        return r, ab

    def internal_force(self, U):
        return self.assemble(U, tangent=False)[0]

    def assemble_many(self, U):
        r, ab = self.model.assemble_many(U)
        r[:, self.dof] += self.k * U[:, self.dof]
        ab[:, self._diag] += self.k
        return r, ab


def _check_tip_spring(tip_spring):
    """None (the tip rotation held) or the spring's stiffness (N m/rad), finite and > 0."""
    return None if tip_spring is None else validate.positive("tip_spring (N m/rad; None holds the tip)", tip_spring)


@lru_cache(maxsize=8)
def _model(seta, order: int, n_elements: int | None, tip_spring: float | None = None):
    """The beam model of a seta, built once for the many paths a calibration follows (bases and index maps are the
    cost of a model; a path only reads it); with the tip spring (N m/rad) on the tip rotation where given."""
    model = make_model(seta, order, n_elements)
    if tip_spring is None:
        return model
    return SprungModel(model, model.vertex_dofs(seta.length)[2], tip_spring / model.M0)


def _held(model, seta) -> np.ndarray:
    """The constrained dofs: the root's three, and the tip rotation unless a spring carries it."""
    tipd = model.vertex_dofs(seta.length)
    return root_dofs(model) if isinstance(model, SprungModel) else np.concatenate([root_dofs(model), tipd[2:]])


def _pad_moments(model, seta, U, fint, lamF):
    """The support's moment on the tip (internal units), counter-clockwise, for states ``U`` (..., n): the reaction
    at the held tip rotation, or the spring's moment ``-k phi_tip``."""
    t = model.vertex_dofs(seta.length)[2]
    if isinstance(model, SprungModel):
        return -model.k * U[..., t]
    return fint[..., t] - lamF[..., t]


@dataclass(frozen=True)
class GuidedPath:
    """Converged states of the guided seta along ``lam (T, P)``, ``0 <= lam <= 1`` (SI units).

    ``load_factor`` (k,); ``pad_moment`` (k,) N m, the support's moment on the tip, counter-clockwise (the
    reaction :func:`fem.solve` reports as ``reactions["tip"]["moment"]``); ``tip_displacement`` (k, 2) m, surface
    and normal axes; ``det_sign`` (k,) sign of the constrained tangent's determinant; ``events`` the determinant
    sign changes met (``fem.path.Event``).
    """

    load_factor: np.ndarray
    pad_moment: np.ndarray
    tip_displacement: np.ndarray
    det_sign: np.ndarray
    events: tuple


def guided_path(seta, tension: float, shear: float, *, steps: int = 20, order: int = 3,
                n_elements: int | None = None, settings: Settings = Settings(),
                tip_spring: float | None = None) -> GuidedPath:
    """Follow the guided seta from zero to the tip loads ``tension`` (N, along the chord) and ``shear`` (N, raising
    the seta) in ``steps`` load steps (halved by the path control where needed). ``tip_spring`` (N m/rad): the
    tip joined to the pad by a rotational spring (module docstring) instead of its rotation held.

    Raises
    ------
    fem.ConvergenceError
        The path could not be followed to the full load (carries the load factor reached).
    """
    model = _model(seta, order, n_elements, _check_tip_spring(tip_spring))
    tipd = model.vertex_dofs(seta.length)
    problem = Problem(model, _held(model, seta), tip_load_vector(model, seta, tension, shear, 0.0), settings=settings)
    path = follow(problem, 1.0, steps=steps, method="load")
    lam = np.array(path.lam, dtype=float)
    moment = np.array([_pad_moments(model, seta, U, model.internal_force(U), s * problem.F)
                       for U, s in zip(path.U, lam)]) * model.M0
    disp = np.array([[U[tipd[0]], U[tipd[1]]] for U in path.U]) * model.L
    signs = np.array([r.det_sign for r in path.log], dtype=int)
    return GuidedPath(lam, moment, disp, signs, tuple(path.events))


def _safely_definite(f) -> bool:
    """Whether a factorised tangent is a Cholesky factor whose smallest pivot is not small (1e-6 of the largest,
    squared): positive definite with a margin, so that a state within a Newton correction of it is too."""
    if not isinstance(f, Cholesky):
        return False
    d = np.abs(f.c[-1])  # the diagonal of the upper factor
    return float(d.min()) ** 2 > 1e-6 * float(d.max()) ** 2


@dataclass(frozen=True)
class FanState:
    """Where a ray of :func:`guided_fan` stopped (internal units): the state ``U`` at load factor ``lam``, its
    tangent predictor ``V`` and the state before (``U1`` at ``lam1``, if any), to continue the ray from."""

    U: np.ndarray
    V: np.ndarray
    lam: float
    U1: np.ndarray | None = None
    lam1: float = 0.0


@dataclass(frozen=True)
class FanRay:
    """One ray of :func:`guided_fan`: the converged states (as :class:`GuidedPath`; its ``events`` the change of
    stability that ended it, if one did) or, in ``refused``, why it could not be followed (to be followed from
    zero by :func:`guided_path` instead); ``state``: where it stopped."""

    path: GuidedPath | None
    refused: str = ""
    state: FanState | None = None


def guided_fan(seta, tension, shear, load_factors, *, order: int = 3, n_elements: int | None = None,
               stop=None, start=None, settings: Settings = Settings(), tip_spring: float | None = None) -> list:
    """Many proportional load rays of the guided seta at once, each on its own load-factor grid.

    The load-control steps of :func:`fem.path.follow` — a predictor (the tangent, quadratic with the state before),
    the displacement relaxation of the predictor, Newton with one assembly per iteration, the same convergence
    tests and step refusals (a Newton that runs out, wanders, lands far from its predictor, or a sign change of
    the tangent's determinant) — done for all rays together, so that the assembly is one set of sparse products
    for the whole fan and only the banded factorisation is per ray. A step that one-ray path control would halve
    is handed to it (:func:`fem.path.follow_load` from the ray's state, which also brackets a change of
    stability; that ends the ray, with the event in its path); a ray it cannot take further is refused
    (``FanRay.refused``).

    Parameters
    ----------
    seta : fem.Seta
    tension, shear : (B,) N, the tip loads at load factor 1 of each ray (chord frame, :func:`guided_path`)
    load_factors : (B, K) increasing positive load factors of each ray's states (``nan`` after a ray's last)
    stop : callable ``(rays, load_factor, pad_moment, tip_displacement) -> done`` or None
        Called after every step with the indices (m,) of the rays still going and their new state (SI); rays
        for which it returns True end there.
    start : list of (FanState or None), or None
        Rays to continue from where an earlier fan on the same seta and loads stopped (their ``load_factors``
        are the ones after it); the others start from zero load.
    tip_spring : float or None
        N m/rad: the tip joined to the pad by a rotational spring (module docstring); None holds its rotation.

    Returns
    -------
    list of FanRay, one per ray (with the state at zero load first, as :func:`guided_path`, on the rays that
    start there; the new states only on the others).
    """

    T = np.atleast_1d(np.asarray(tension, dtype=float))
    P = np.atleast_1d(np.asarray(shear, dtype=float))
    grid = np.atleast_2d(np.asarray(load_factors, dtype=float))
    B, K = grid.shape
    if T.shape != (B,) or P.shape != (B,):
        raise ValueError(f"tension, shear: expected one value per row of load_factors ({B}), got {T.size} and "
                         f"{P.size}")
    model = _model(seta, order, n_elements, _check_tip_spring(tip_spring))
    n, tipd = model.n, model.vertex_dofs(seta.length)
    fixed = _held(model, seta)
    cons = Constraints(model, fixed)
    uv = Constraints(model, np.concatenate([fixed, np.arange(2, n, 3)]))
    free = cons.free
    held = np.flatnonzero(~free)
    F = np.stack([tip_load_vector(model, seta, t, p, 0.0) for t, p in zip(T, P)])  # (B, n)
    F_free = np.where(free, F, 0.0)  # the load on the free dofs: the tangent predictor's right-hand side
    S = model.sections
    stiff = np.finfo(float).eps * max(S.EA.max(), S.GA.max(), S.EI.max())
    h_min = float(np.diff(model.vertex_s).min())

    def relaxed(U, lam_n, Fg):
        """The displacements of the states ``U`` relaxed with the rotations held
        (:meth:`fem.path.Problem.relax_displacements`)."""
        r, ab = model.assemble_many(U)
        R = np.where(uv.free, r - lam_n[:, None] * Fg, 0.0)
        out = U.copy()
        for i, f in enumerate(uv.factorise_many(ab)):
            if f is not None:
                out[i] -= f.solve(R[i])
        return out

    r0, ab0 = model.assemble_many(np.zeros((1, n)))
    f0 = cons.factorise_many(ab0)[0]
    V = f0.solve(np.where(free, F, 0.0).T).T.copy()  # dU/dlam at zero load, (B, n)
    U, lam, sign = np.zeros((B, n)), np.zeros(B), np.full(B, f0.det_sign)
    U1, lam1, has1 = np.zeros((B, n)), np.zeros(B), np.zeros(B, bool)  # the state before, for the predictor
    records = []  # (rays, load factors, pad moments, tip displacements, stability signs) of each accepted step
    last_m, last_u = np.zeros(B), np.zeros((B, 2))  # each ray's last recorded pad moment and tip displacement
    at_zero = np.ones(B, bool)  # the rays that start at zero load (their zero state is recorded first)
    for b, st in enumerate(start or ()):
        if st is not None:
            U[b], V[b], lam[b] = st.U, st.V, st.lam
            if st.U1 is not None:
                U1[b], lam1[b], has1[b] = st.U1, st.lam1, True
            at_zero[b] = False
    refused = [""] * B
    events = [()] * B

    def attempt(rows, lam_n):
        """One load step of the rays ``rows`` to ``lam_n`` from their current states: predictor, relaxation,
        Newton and the step refusals of :func:`fem.path.follow_load`. Returns the new states, internal forces,
        why each step is refused ('' where it is not) and the factorised tangents (the last Newton
        iteration's)."""
        Fg = F[rows]
        h = (lam_n - lam[rows])[:, None]
        Up = U[rows] + h * V[rows]
        h1 = (lam[rows] - lam1[rows])[:, None]
        # quadratic predictor (the tangent at this state and the state before), unless the state before is much
        # closer than the step (after a short path-control substep the curvature estimate is round-off)
        q = has1[rows] & (np.abs(h[:, 0]) <= 10.0 * np.abs(h1[:, 0]))
        if q.any():
            c = (U1[rows] - U[rows] + h1 * V[rows]) / np.where(h1 != 0, h1, 1.0) ** 2
            Up[q] += (h * h * c)[q]
        Up[:, held] = 0.0
        Up = relaxed(Up, lam_n, Fg)
        m = rows.size
        Un, prev = Up.copy(), np.full(m, np.inf)
        wander = np.zeros(m, int)
        todo = np.ones(m, bool)
        fint = np.zeros_like(Un)
        have_force = np.zeros(m, bool)
        failed = np.zeros(m, bool)
        last = [None] * m  # the last Newton iteration's factorised tangent
        for it in range(settings.max_iter + 1):
            idx = np.flatnonzero(todo)
            if idx.size == 0:
                break
            r, ab = model.assemble_many(Un[idx])
            load = lam_n[idx, None] * Fg[idx]
            R = r - load
            R[:, held] = 0.0
            res = np.abs(R).max(axis=1)
            scale = np.maximum(np.maximum(np.abs(load).max(axis=1), np.abs(r).max(axis=1)), 1e-300)
            ok = res <= settings.rtol * scale + settings.atol
            fint[idx[ok]], have_force[idx[ok]] = r[ok], True
            todo[idx[ok]] = False
            bad = ~ok & ((it == settings.max_iter) | ~(res / scale <= 1e6))  # diverged or not finite
            failed[idx[bad]], todo[idx[bad]] = True, False
            step_on = np.flatnonzero(~ok & ~bad)
            at = idx[step_on]
            new = Un[at].copy()
            for q, (jj, f) in enumerate(zip(step_on, cons.factorise_many(ab[step_on]))):
                if f is None:
                    failed[at[q]], todo[at[q]] = True, False
                else:
                    new[q] -= f.solve(R[jj])
                    last[at[q]] = f
            far = res[step_on] / scale[step_on] > RELAX_ABOVE
            if far.any():
                new[far] = relaxed(new[far], lam_n[at[far]], Fg[at[far]])
            live = ~failed[at]
            at, new, res_at = at[live], new[live], res[step_on][live]
            step = np.abs(new - Un[at]).max(axis=1)
            wander[at] += step > CONTRACTION * prev[at]
            prev[at], Un[at] = step, new
            big = np.abs(new).max(axis=1)
            # converged at the residual's round-off floor (its internal force is assembled below)
            floor = 100.0 * stiff * np.maximum(1.0, big / h_min)
            todo[at[(step <= settings.utol * big + 1e-300) & (res_at <= floor)]] = False
        else:
            failed |= todo
        why = np.where(failed, "Newton did not converge", "").astype(object)
        jump = np.abs(Un - Up).max(axis=1) > JUMP * np.abs(Up - U[rows]).max(axis=1)
        why = np.where(~failed & jump, "converged far from the predictor", why)
        why = np.where(~failed & ~jump & (wander > settings.step_iter), "Newton iterations did not contract", why)
        late = np.flatnonzero((why == "") & ~have_force)
        if late.size:
            fint[late] = model.assemble_many(Un[late])[0]
        # the stability and the tangent predictor from the last Newton iteration's tangent (within that iteration's
        # correction of the converged state); at the converged state where Newton took no iteration, or where that
        # tangent was not positive definite or nearly singular (a change of stability may lie within the correction)
        fresh = np.flatnonzero((why == "") & np.array([f is None or not _safely_definite(f) for f in last]))
        if fresh.size:  # the converged states' tangents (assembled again: they are rarely needed)
            for i, f in zip(fresh, cons.factorise_many(model.assemble_many(Un[fresh])[1])):
                last[i] = f
        for i in np.flatnonzero(why == ""):
            if last[i] is None:
                why[i] = "singular tangent"
            elif last[i].det_sign != sign[rows[i]]:
                why[i] = "tangent determinant changed sign"
        return Un, fint, why, last

    def accept(rows, lam_n, Un, fint, facs):
        """Make the new states the rays' current ones and record them; returns their pad moments and tip
        displacements (SI)."""
        for i, b in enumerate(rows):
            if facs[i] is not None:
                V[b] = facs[i].solve(F_free[b])
        U1[rows], lam1[rows], has1[rows] = U[rows], lam[rows], True
        U[rows], lam[rows] = Un, lam_n
        moment = _pad_moments(model, seta, Un, fint, lam_n[:, None] * F[rows]) * model.M0
        disp = Un[:, tipd[:2]] * model.L
        rows = np.asarray(rows)
        records.append((rows.copy(), np.array(lam_n, dtype=float), moment, disp, sign[rows].copy()))
        last_m[rows], last_u[rows] = moment, disp
        return moment, disp

    def path_control(b, target):
        """Ray ``b``'s step to ``target`` by the path control of one ray (:func:`fem.path.follow_load`, which
        halves the step where needed and brackets a change of stability), from the ray's current state; the
        states it passes are recorded. Returns '' when it got there (or met a change of stability, which ends the
        ray: ``events[b]``), else why not."""
        problem = Problem(model, fixed, F[b], settings=settings)
        result = PathResult(U=[U[b].copy()], lam=[float(lam[b])], dU_dlam=[V[b].copy()],
                            log=[StepRecord(0, float(lam[b]), 0, 0.0, int(sign[b]), 0.0, "load")])
        try:
            ok = follow_load(problem, result, float(target), 1)
        except ConvergenceError as exc:
            return str(exc)
        rows = np.array([b])
        for Uk, lk, vk, rec in zip(result.U[1:], result.lam[1:], result.dU_dlam[1:], result.log[1:]):
            if rec.det_sign != sign[b]:
                break  # past a change of stability: the ray ends before it
            fint = model.internal_force(Uk)
            accept(rows, np.array([lk]), Uk[None], fint[None], [None])
            V[b] = vk
        if result.events:
            events[b] = (result.events[0],)
            return ""
        return "" if ok else f"path control stopped at load factor {result.lam[-1]:.6g}"

    going = np.arange(B)
    for k in range(K):
        going = going[np.isfinite(grid[going, k])]
        if going.size == 0:
            break
        lam_n = grid[going, k]
        going_all = going
        Un, fint, why, facs = attempt(going, lam_n)
        keep = why == ""
        g = going[keep]
        moment, disp = accept(g, lam_n[keep], Un[keep], fint[keep], [f for f, kp in zip(facs, keep) if kp])
        done = np.zeros(g.size, bool) if stop is None else np.asarray(stop(g, lam_n[keep], moment, disp), bool)
        going = g[~done]
        hard = []
        for i in np.flatnonzero(~keep):  # a step to be halved (or a change of stability): one-ray path control
            b = going_all[i]
            why_b = path_control(b, lam_n[i])
            if why_b:
                refused[b] = f"step to load factor {lam_n[i]:.6g}: {why[i]}; then {why_b}"
            elif not events[b]:
                hard.append(b)
        if hard:
            hard = np.array(hard)
            moment, disp = last_m[hard], last_u[hard]
            done = np.zeros(hard.size, bool) if stop is None else np.asarray(stop(hard, lam[hard], moment, disp), bool)
            going = np.sort(np.concatenate([going, hard[~done]]))
    # each ray's recorded states in the order they were accepted, after its zero state where it starts there
    ray_of = np.concatenate([r[0] for r in records] + [np.zeros(0, int)])
    order = np.argsort(ray_of, kind="stable")
    cuts = np.cumsum(np.bincount(ray_of, minlength=B))[:-1]
    zero = (np.zeros(1), np.zeros(1), np.zeros((1, 2)), np.full(1, f0.det_sign, dtype=int))
    empty = (np.zeros(0), np.zeros(0), np.zeros((0, 2)), np.zeros(0, int))
    per = [np.split(np.concatenate([r[k + 1] for r in records] + [e])[order], cuts) for k, e in enumerate(empty)]
    lam_b, m_b, u_b, s_b = ([np.concatenate([z, p[b]]) if at_zero[b] else p[b] for b in range(B)]
                            for z, p in zip(zero, per))
    return [FanRay(None, refused[b]) if refused[b] else
            FanRay(GuidedPath(lam_b[b], m_b[b], u_b[b].reshape(-1, 2), s_b[b].astype(int), events[b]), "",
                   FanState(U[b].copy(), V[b].copy(), float(lam[b]), U1[b].copy() if has1[b] else None,
                            float(lam1[b])))
            for b in range(B)]
