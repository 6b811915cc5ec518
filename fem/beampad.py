"""The 1-D middle level of the detachment models: the fem/ Reissner beam with a rigid pad.

The seta's root is clamped and its tip guided (the pad kept parallel to the surface); it is loaded by the
surface's reaction, and the pad detaches by Eq. 2 with the beam's tip moment and normal force (large
deflection and all couplings kept, the pad rigid). Its neighbour one level up is :mod:`fem.continuum.detachment`
(pad compliance, cohesive interface); one level down are the reduced models (:mod:`reduced`).

How a ray is followed (:meth:`BeamPad.ray`): the load ``(f_t, f_n) = t d`` grows along the unit direction ``d``
by load-controlled continuation from zero (tangent predictor, the (u, v) relaxation of
:meth:`fem.path.Problem.relax_displacements`, Newton), with the step aimed at the crossing that the criterion
``c(t) = f_n + 6 lam |m_c| - 1`` and its path derivative ``dc/dt`` predict; the first step comes from the
neighbouring ray's detachment load (warm start from ray to ray) or from the linear response.  The first
converged state with ``c >= 0`` brackets the detachment; it is located in the bracket by Newton steps on
``c(t)`` (derivative from the path tangent ``dU/dt``), each a Newton-corrected state from a cubic Hermite
predictor, safeguarded by bisection.  A change of the tangent determinant's sign between two states is located
by bisection too: before the pad lets go it ends the ray as ``"unstable"`` (the first limit point or bifurcation
on the path, where the guided beam cannot be loaded further along a stable path).

One linear solve of this beam costs ~0.1 ms, so a region of 48 rays is a few hundred Newton iterations (the
benchmark is ``bench/bench_beampad.py``).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from common import validate

from .errors import ConvergenceError
from .rays import FERegion, RayResult
from .seta import chord_angle, root_load_to_chord

#: statuses of a ray: the pad let go; no detachment up to ``t_max``; the path met a limit point or bifurcation
#: (tangent determinant sign change) first; the seta lay flat first (only with ``BeamPad(flat_end=True)``); the
#: solver could not follow the path
STATUSES = ("detached", "open", "unstable", "flat", "failed")


@dataclass(frozen=True, eq=False)
class Ray:
    """One ray of the beam + pad level and the converged states it passed (dimensionless, docs/model.md scales).

    ``load``: ``t`` at detachment (``(f_t, f_n) = t direction``) or where the seta lies flat (``"flat"``), else
    NaN;
    ``loads`` (k,): ``t`` of every converged state on the path in the order they were computed (the bracketing
    and refining states last; sort by ``loads`` for a path plot); ``pad_moment`` (k,): ``m_c = M_c / (L0 F)``,
    the pad's moment on the seta tip (counter-clockwise); ``criterion`` (k,): ``f_n + 6 lam |m_c|`` (detached
    at 1); ``root_displacement`` (k, 2): root displacement relative to the pad, surface/normal axes, in units
    of ``L0``; ``det_sign`` (k,): sign of the constrained tangent's determinant (+1 stable);
    ``bracket``: ``(t_lo, t_hi)``, stuck at ``t_lo`` and detached at ``t_hi`` (``"detached"``), the loads between
    which the determinant changed sign (``"unstable"``), the chord angle left ``(0, pi)`` (``"flat"``),
    ``(t_max, inf)`` (``"open"``), NaN (``"failed"``);
    ``iterations``: Newton iterations spent on the ray; ``load_error``: with ``error_estimate=True``, the estimated
    relative discretisation error of ``load`` (:meth:`BeamPad.load_error`), else NaN.
    """

    direction: np.ndarray
    status: str
    load: float
    loads: np.ndarray = field(repr=False)
    pad_moment: np.ndarray = field(repr=False)
    criterion: np.ndarray = field(repr=False)
    root_displacement: np.ndarray = field(repr=False)
    det_sign: np.ndarray = field(repr=False)
    bracket: tuple = (math.nan, math.nan)
    iterations: int = 0
    message: str = ""
    load_error: float = math.nan

    @property
    def point(self) -> np.ndarray:
        """The boundary point ``(f_t, f_n)`` (2,), NaN unless detached or flat."""
        return self.load * np.asarray(self.direction)

    def result(self) -> RayResult:
        """The ray as the FE levels' common :class:`fem.rays.RayResult` (``"unstable"`` becomes ``"failed"``, the
        reason in the message; ``t`` of a failed ray is the largest load solved)."""
        direction = tuple(float(x) for x in self.direction)
        if self.status in ("detached", "flat"):
            return RayResult(direction, self.load, self.bracket, self.status, self.message, solves=len(self.loads))
        if self.status == "open":
            return RayResult(direction, self.bracket[0], self.bracket, "open", solves=len(self.loads))
        reached = float(np.max(self.loads[self.det_sign == self.det_sign[0]]))
        return RayResult(direction, reached, (math.nan, math.nan), "failed", f"{self.status}: {self.message}",
                         len(self.loads))


class _Failed(Exception):
    pass


@dataclass
class _State:
    t: float
    U: np.ndarray
    v: np.ndarray  # dU/dt
    c: float  # criterion - 1
    dc: float  # dc/dt along the path
    m_c: float
    det: int
    fac: object = field(repr=False, default=None)
    flat: bool = False  # the chord angle is outside (0, pi) (computed with BeamPad(flat_end=True) only)


@dataclass(frozen=True)
class BeamPad:
    """The 1-D middle level: the fem/ beam, tip guided, detachment from Eq. 2 with its tip moment.

    Parameters
    ----------
    seta : fem.Seta or BeamSpec
    contact : fem.Contact
    steps : int
        Load steps of :meth:`criterion`'s solve from zero (2 gave the same boundary to 5 digits at 1.5x the time;
        the solver halves steps itself).
    order, n_elements : int
        Discretisation of the beam along the rays.  P3 x 12 holds the criterion to ~1e-7 of its value at the
        detachment loads of the default seta against P2 x 128 (:meth:`criterion`'s; measured).
    flat_end : bool
        End a ray where the seta lies flat before the pad lets go: the chord angle (tip -> root,
        :func:`fem.seta.chord_angle`) leaves ``(0, pi)``, status ``"flat"``, its load located to ``rtol``. The
        reduced models end their admissible loads there (docs/reduced.md); the beam has no surface to stop it,
        so without this (the default) it goes on through the surface to a detachment further out.
    """

    seta: object
    contact: object
    steps: int = 1
    order: int = 3
    n_elements: int = 12
    flat_end: bool = False

    def __post_init__(self):
        if isinstance(self.order, bool) or not isinstance(self.order, (int, np.integer)) or not 1 <= self.order <= 8:
            raise ValueError(f"order = {self.order!r}: expected an integer in [1, 8]")
        validate.count("n_elements", self.n_elements, 1)
        validate.count("steps", self.steps, 1)
        validate.flag("flat_end", self.flat_end)

    # ---- a single state, from zero (the reference evaluation) ------------------------------------------------
    def criterion(self, f_t: float, f_n: float) -> float:
        """``f_n + 6 lam |m_c|`` at the load ``(f_t, f_n)`` (detached when >= 1), by one solve from zero load
        with :func:`fem.solve` (P2 x 128, load control): an evaluation independent of the ray continuation.

        Raises fem.ConvergenceError where the beam cannot be loaded there along a stable path."""
        from .solver import solve

        Fu = self.contact.force_scale
        # the surface's force on the tip is -(root load) = (F_t, -F_n), in the chord frame
        tension, shear = root_load_to_chord(self.seta, f_t * Fu, f_n * Fu)
        # load control only: a limit point or a bifurcation on the way is a failed ray, not a state to pass
        sol = solve(self.seta, tension=tension, shear=shear, tip="guided", steps=self.steps, method="load")
        if sol.events:
            e = sol.events[0]
            raise ConvergenceError(f"beam + pad at (f_t, f_n) = ({f_t:.6g}, {f_n:.6g}): the guided beam passed a "
                                   f"{e.kind} at load factor {e.load_factor:.6g} before the pad let go", e.load_factor)
        L0 = self.seta.chord_length
        lam = L0 / self.contact.pad_width
        m_c = sol.reactions["tip"]["moment"] / (L0 * Fu)
        return f_n + 6.0 * lam * abs(m_c)

    # ---- rays by continuation ----------------------------------------------------------------------------------
    @cached_property
    def _engine(self) -> "_RayEngine":
        return _RayEngine(self)

    def ray(self, direction, hint: float | None = None, t_max: float = 20.0, rtol: float = 1e-6,
            error_estimate: bool = False) -> Ray:
        """Follow the ray ``(f_t, f_n) = t direction`` from zero to detachment (see the module docstring).

        Parameters
        ----------
        direction : (2,) array
            Direction in ``(f_t, f_n)``; normalised here.
        hint : float or None
            Expected detachment load ``t`` (a neighbouring ray's), for the first step; None: the nearest ray
            already solved by this instance, else the linear estimate.
        t_max : float
            Largest load ``|f|`` followed; a ray that has not detached there is ``"open"``.
        rtol : float
            Relative tolerance on the detachment load ``t``.
        error_estimate : bool
            Also follow the ray on twice the elements and set ``Ray.load_error`` (:meth:`load_error`).
        """
        d = np.asarray(direction, dtype=float)
        if d.shape != (2,) or not np.all(np.isfinite(d)) or not np.hypot(*d) > 0:
            raise ValueError(f"direction = {direction!r}: expected 2 finite numbers, not both 0")
        if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not 1e-12 <= rtol < 0.1:
            raise ValueError(f"rtol = {rtol!r}: expected a number in [1e-12, 0.1)")
        if isinstance(t_max, bool) or not isinstance(t_max, (int, float)) or not (math.isfinite(t_max) and t_max > 0):
            raise ValueError(f"t_max = {t_max!r}: expected a finite number > 0")
        d = d / np.hypot(*d)
        if hint is None:
            hint = self._engine.nearest_load(d)
        ray = self._engine.ray(d, hint, float(t_max), rtol)
        if error_estimate and ray.status == "detached":
            ray = dataclasses.replace(ray, load_error=self.load_error(ray, rtol))
        return ray

    def load_error(self, ray: Ray, rtol: float = 1e-6) -> float:
        """Estimated relative discretisation error of a detached ray's load: the same ray followed on twice the
        elements (warm-started at the load found), Richardson one order below the elements' ``h^(2 order)``,
        ``|t_2n - t_n| q / (q - 1)`` with ``q = 2^(2 order - 1)``. The root tolerance ``rtol`` is the floor."""
        fine = self._refined.ray(ray.direction, ray.load, rtol=rtol)
        if fine.status != "detached":
            return math.inf
        q = 2.0 ** (2 * self.order - 1)
        return max(abs(fine.load - ray.load) * q / (q - 1.0) / ray.load, rtol)

    @cached_property
    def _refined(self) -> "BeamPad":
        return dataclasses.replace(self, n_elements=2 * self.n_elements)

    def rays(self, directions, t_max: float = 20.0, rtol: float = 1e-6) -> tuple:
        """:meth:`ray` along each direction (n, 2), in order, each warm-started from the nearest (in angle) ray
        already detached on this instance (its detachment load sets the first step)."""
        return tuple(self.ray(d, None, t_max, rtol) for d in np.asarray(directions, dtype=float).reshape(-1, 2))

    def adhesion_region(self, directions, t_max: float = 20.0, rtol: float = 1e-6, workers: int = 1) -> FERegion:
        """The adhesion region along the rays; the interface of :func:`fem.continuum.detachment.adhesion_region`.

        Parameters
        ----------
        directions : array_like, shape (n, 2)
            Ray directions ``(d_t, d_n)``, ordered by angle (e.g. :func:`reduced.metrics.ray_targets`); used as given.
        t_max : float
            Load-magnitude cap per ray: a ray still stuck there is ``"open"``.
        rtol : float
            Relative tolerance of each detachment magnitude.
        workers : int
            Processes (1 runs in this process; rarely worth more: 48 rays take a fraction of a second).

        Returns
        -------
        FERegion
            A ray is ``"failed"`` where the beam cannot be loaded along a stable path (a limit point or a
            bifurcation before the pad lets go: :meth:`ray` says ``"unstable"``; or a solver stop), with the
            largest load solved and the reason in its message.
        """
        directions = np.asarray(directions, dtype=float)
        if directions.ndim != 2 or directions.shape[1] != 2:
            raise ValueError(f"directions: expected shape (n, 2), got {directions.shape}")
        workers = validate.count("workers", workers, 1)
        chunks = [c for c in np.array_split(directions, workers) if len(c)]
        if len(chunks) <= 1:
            return FERegion.from_rays(r.result() for r in self.rays(directions, t_max, rtol))
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=len(chunks)) as pool:
            parts = pool.map(_results, [self] * len(chunks), chunks, [t_max] * len(chunks), [rtol] * len(chunks))
            return FERegion.from_rays(r for part in parts for r in part)


def _results(pad: BeamPad, directions, t_max, rtol) -> list:
    return [r.result() for r in pad.rays(directions, t_max, rtol)]


class _RayEngine:
    """The discretised guided beam shared by every ray: model, constraints, unit loads, the unloaded tangent."""

    #: first step as a fraction of the expected detachment load
    FIRST_STEP = 0.9
    #: the step aims this far past the crossing predicted from (c, dc/dt), so that one step brackets it
    OVERSHOOT = 1.1
    #: relative load bracket to which a determinant sign change is located
    BRACKET = 1e-3
    #: largest load step, as a fraction of the Euler load of the guided column, pi^2 min(EI) / L^2 in units of
    #: the force scale: a step that passed two critical loads would leave the determinant's sign unchanged
    #: (the straight guided column's next one is 4 times the first)
    STEP_CAP = 0.5

    def __init__(self, pad: BeamPad):
        from .clamped import make_model, root_dofs, tip_load_vector
        from .path import Problem

        seta, contact = pad.seta, pad.contact
        self.pad = pad
        m = make_model(seta, pad.order, pad.n_elements)
        self.model = m
        tip = m.vertex_dofs(seta.length)
        self.tip = tip
        self.i_mc = int(tip[2])
        L0 = seta.chord_length
        self.L0 = L0
        self.lam = L0 / contact.pad_width
        self.mc_scale = m.M0 / (L0 * contact.force_scale)
        EI_min = float(np.min(m.sections.EI)) * m.F0  # N: internal EI (units EI(0)) times EI(0) / L^2
        self.step_cap = self.STEP_CAP * math.pi**2 * EI_min / contact.force_scale
        Fu = contact.force_scale
        self.unit = [tip_load_vector(m, seta, *root_load_to_chord(seta, e[0] * Fu, e[1] * Fu), 0.0)
                     for e in ((1.0, 0.0), (0.0, 1.0))]  # the tip loads of f_t = 1 and of f_n = 1
        self.problem = Problem(m, np.concatenate([root_dofs(m), tip[2:]]), self.unit[1])
        fac, _, ab = self.problem.tangent(np.zeros(m.n))
        self.fac0, self.ab0 = fac, ab
        self.v0 = [fac.solve(f) for f in self.unit]  # dU/df_t, dU/df_n at zero load
        self._known = ([], [])  # angles and detachment loads of the rays followed so far

    def nearest_load(self, d) -> float | None:
        """Detachment load of the detached ray nearest in angle to ``d`` among those followed so far."""
        angles, loads = self._known
        if not angles:
            return None
        gap = np.abs((np.array(angles) - math.atan2(d[1], d[0]) + math.pi) % (2.0 * math.pi) - math.pi)
        return loads[int(np.argmin(gap))]

    # ---- states ----------------------------------------------------------------------------------------------
    def _state(self, problem, t, U, fint, ab, d) -> _State:
        from .clamped import band_row_dot

        fac, v, _ = problem.tangent(U, ab)
        m_c = float(fint[self.i_mc]) * self.mc_scale
        dm = band_row_dot(self.model, ab, self.i_mc, v) * self.mc_scale  # reaction row of K times dU/dt
        c = t * d[1] + 6.0 * self.lam * abs(m_c) - 1.0
        dc = d[1] + 6.0 * self.lam * math.copysign(1.0, m_c) * dm
        flat = False
        if self.pad.flat_end:
            theta = float(chord_angle(self.pad.seta, U[self.tip[:2]] * self.model.L))
            flat = not 0.0 < theta < math.pi
        return _State(t, U, v, c, dc, m_c, int(fac.det_sign), fac, flat)

    def _solve(self, problem, t, Up, ref: _State, d, relax=True) -> tuple[_State, int]:
        """Newton-corrected state at load ``t`` from the predictor ``Up``; ``ref`` is the converged state the
        predictor came from (a correction much larger than the predicted increment is refused)."""
        from .path import JUMP, _Failed as _PathFailed

        try:
            if relax:
                Up = problem.relax_displacements(Up, t)
            nw = problem.newton(Up, t)
            if nw.wandering > problem.settings.step_iter:
                raise _Failed("Newton wandered")
            if np.abs(nw.U - Up).max() > JUMP * max(np.abs(Up - ref.U).max(), 1e-300):
                raise _Failed("converged far from the predictor")
            U, fint, ab = nw.U, nw.fint, nw.ab
            if ab is None:
                fint, ab = self.model.assemble(U)
            return self._state(problem, t, U, fint, ab, d), nw.iterations
        except (_PathFailed, np.linalg.LinAlgError) as exc:
            raise _Failed(str(exc)) from exc

    @staticmethod
    def _peak(a: _State, b: _State) -> float | None:
        """Load in (a.t, b.t) where the cubic Hermite interpolant of ``c`` peaks at or above 0, else None."""
        h = b.t - a.t
        p0, p1, m0, m1 = a.c, b.c, h * a.dc, h * b.dc
        # p(x) = p0 + m0 x + (3(p1 - p0) - 2 m0 - m1) x^2 + (2(p0 - p1) + m0 + m1) x^3 on x in [0, 1]
        c2, c3 = 3.0 * (p1 - p0) - 2.0 * m0 - m1, 2.0 * (p0 - p1) + m0 + m1
        roots = np.roots([3.0 * c3, 2.0 * c2, m0]) if (c3 or c2) else np.array([])
        xs = [float(x.real) for x in np.atleast_1d(roots) if abs(x.imag) < 1e-12 and 0.0 < x.real < 1.0]
        best = max(xs, key=lambda x: p0 + m0 * x + c2 * x * x + c3 * x**3, default=None)
        if best is None or p0 + m0 * best + c2 * best**2 + c3 * best**3 < 0.0:
            return None
        return a.t + best * h

    @staticmethod
    def _hermite(a: _State, b: _State, t: float) -> np.ndarray:
        """Cubic Hermite interpolation of the state between two converged states with their tangents."""
        h = b.t - a.t
        s = (t - a.t) / h
        return ((2 * s**3 - 3 * s**2 + 1) * a.U + (s**3 - 2 * s**2 + s) * h * a.v
                + (-2 * s**3 + 3 * s**2) * b.U + (s**3 - s**2) * h * b.v)

    # ---- one ray -----------------------------------------------------------------------------------------------
    def ray(self, d: np.ndarray, hint, t_max, rtol) -> Ray:
        problem = self.problem.loaded(d[0] * self.unit[0] + d[1] * self.unit[1])
        v0 = d[0] * self.v0[0] + d[1] * self.v0[1]
        fint0 = np.zeros(self.model.n)
        s0 = self._state(problem, 0.0, np.zeros(self.model.n), fint0, self.ab0, d)
        s0.v = v0
        states = [s0]
        work = {"iterations": 0}
        status, load, bracket, message = "failed", math.nan, (math.nan, math.nan), ""
        try:
            status, load, bracket = self._follow(problem, d, hint, t_max, rtol, states, work)
        except _Failed as exc:
            message = f"the path could not be followed past t = {max(s.t for s in states):.6g}: {exc}"
        if status == "open":
            message = f"no detachment up to |f| = {t_max:g}"
        elif status == "unstable":
            message = (f"tangent determinant changed sign between t = {bracket[0]:.6g} and {bracket[1]:.6g} "
                       "(limit point or bifurcation) before the pad let go")
        elif status == "flat":
            message = (f"the seta lay flat (chord angle out of (0, pi)) between t = {bracket[0]:.6g} and "
                       f"{bracket[1]:.6g} before the pad let go")
        if status == "detached":
            self._known[0].append(math.atan2(d[1], d[0]))
            self._known[1].append(float(load))
        return self._record(d, status, load, states, work["iterations"], bracket, message)

    def _record(self, d, status, load, states, iterations, bracket, message) -> Ray:
        tip = self.tip
        L = self.model.L
        return Ray(
            direction=d.copy(), status=status, load=float(load),
            loads=np.array([s.t for s in states]),
            pad_moment=np.array([s.m_c for s in states]),
            criterion=np.array([s.c + 1.0 for s in states]),
            root_displacement=np.array([-s.U[tip[:2]] * L / self.L0 for s in states]).reshape(-1, 2),
            det_sign=np.array([s.det for s in states], dtype=int),
            bracket=tuple(float(x) for x in bracket), iterations=int(iterations), message=message,
        )

    def _follow(self, problem, d, hint, t_max, rtol, states, work) -> tuple:
        """Continuation from zero; returns ``(status, load, bracket)`` (see :class:`Ray`)."""
        a = states[0]
        cap = self.step_cap
        t_lin = 1.0 / a.dc if a.dc > 0 else cap
        expected = hint if (hint is not None and math.isfinite(hint) and hint > 0) else t_lin
        dt = min(self.FIRST_STEP * expected, cap, t_max)
        dt_min = 1e-6 * dt
        while True:
            dt = min(dt, cap)
            tn = min(a.t + dt, t_max)
            try:
                b, its = self._solve(problem, tn, a.U + (tn - a.t) * a.v, a, d)
            except _Failed:
                dt *= 0.5
                if dt < dt_min:
                    raise
                continue
            work["iterations"] += its
            states.append(b)
            if b.flat:  # first: a step past the flat load may also pass a change of stability (_flattening sorts)
                return self._flattening(problem, d, a, b, rtol, states, work)
            if b.det != a.det:
                return self._instability(problem, d, a, b, rtol, states, work)
            if b.c < 0.0:
                # the criterion may have crossed and come back inside the step: look where the cubic through
                # (c, dc/dt) at both ends peaks, and solve there if it reaches 0
                t_peak = self._peak(a, b)
                if t_peak is not None:
                    m, its = self._solve(problem, t_peak, self._hermite(a, b, t_peak), a, d, relax=False)
                    work["iterations"] += its
                    states.append(m)
                    if m.det != a.det:
                        return self._instability(problem, d, a, m, rtol, states, work)
                    if m.c >= 0.0:
                        return self._refine(problem, d, a, m, rtol, states, work)
            if b.c >= 0.0:
                return self._refine(problem, d, a, b, rtol, states, work)
            if b.t >= t_max:
                return "open", math.nan, (t_max, math.inf)
            # aim past the crossing that (c, dc/dt) predict; grow otherwise
            step = b.t - a.t
            if b.dc > 0:
                dt = min(max(self.OVERSHOOT * (-b.c / b.dc), 0.02 * b.t), 2.0 * step)
            else:
                dt = 1.5 * step
            if its > 5:
                dt = min(dt, step)
            a = b

    def _refine(self, problem, d, a: _State, b: _State, rtol, states, work) -> tuple:
        """Detachment load in the bracket ``a.c < 0 <= b.c`` by safeguarded Newton steps on ``c(t)``; returns
        ``(status, load, bracket)``."""
        for _ in range(60):
            if b.t - a.t <= rtol * b.t:
                break
            if b.dc > 0 and abs(b.c / b.dc) <= rtol * b.t and a.t < b.t - b.c / b.dc:
                return "detached", b.t - b.c / b.dc, (a.t, b.t)
            t = None
            for s in (b, a):  # Newton from either end; bisection if both leave the bracket
                if s.dc > 0:
                    x = s.t - s.c / s.dc
                    if a.t < x < b.t:
                        t = x
                        break
            newton_step = t is not None
            if t is None:
                t = 0.5 * (a.t + b.t)
            s, its = self._solve(problem, t, self._hermite(a, b, t), a if t - a.t < b.t - t else b, d, relax=False)
            work["iterations"] += its
            states.append(s)
            if s.det != a.det:  # two sign changes inside the bracket: the first one may come before the crossing
                return self._instability(problem, d, a, s, rtol, states, work)
            if s.c >= 0.0:
                b = s
            else:
                a = s
            x = s.t - s.c / s.dc if s.dc > 0 else math.nan
            if newton_step and abs(s.t - x) <= rtol * s.t and a.t < x <= b.t:
                # the next Newton correction is below the tolerance: its own error is of its square
                return "detached", x, (a.t, b.t)
        x = b.t - b.c / b.dc if b.dc > 0 else b.t
        return "detached", (x if a.t < x <= b.t else b.t), (a.t, b.t)

    def _flattening(self, problem, d, a: _State, b: _State, rtol, states, work):
        """Locate where the chord angle leaves ``(0, pi)`` between ``a`` (upright, stuck) and ``b`` (flat) by
        bisection to ``rtol``; a detachment or a change of stability found before it ends the ray instead."""
        while b.t - a.t > rtol * b.t:
            t = 0.5 * (a.t + b.t)
            s, its = self._solve(problem, t, self._hermite(a, b, t), a, d, relax=False)
            work["iterations"] += its
            states.append(s)
            if s.det != a.det:
                return self._instability(problem, d, a, s, rtol, states, work)
            if s.flat:
                b = s
            elif s.c >= 0.0:
                return self._refine(problem, d, a, s, rtol, states, work)
            else:
                a = s
        return "flat", 0.5 * (a.t + b.t), (float(a.t), float(b.t))

    def _instability(self, problem, d, a: _State, b: _State, rtol, states, work):
        """Locate a determinant sign change between ``a`` (stable side) and ``b`` by bisection; if the criterion
        crosses before it, the ray detached."""
        while b.t - a.t > self.BRACKET * b.t:
            t = 0.5 * (a.t + b.t)
            s, its = self._solve(problem, t, self._hermite(a, b, t), a, d, relax=False)
            work["iterations"] += its
            states.append(s)
            if s.det == a.det:
                if s.flat:  # the seta lies flat before the change of stability
                    return self._flattening(problem, d, a, s, rtol, states, work)
                if s.c >= 0.0:
                    return self._refine(problem, d, a, s, rtol, states, work)
                a = s
            else:
                b = s
        return "unstable", math.nan, (float(a.t), float(b.t))
