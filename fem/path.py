"""Newton's method and load-path following (adaptive load control, Riks arc-length) for any :class:`PathProblem`
(residual and factorised tangent with its determinant sign); :class:`Problem` is the beam's.

Loads are dead: ``F_ext = lam * F_ref``; prescribed displacements are ``U[fixed] = lam * g[fixed]``.
Every converged state is checked for the sign of the tangent determinant (of the constrained
system); a change of sign between two states is reported as an instability event (limit point when
the load factor turns back, bifurcation otherwise).  A step that fails is halved; a step below the
minimum raises :class:`~fem.errors.ConvergenceError` with the load factor reached.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .beam import BeamModel, Constraints, band_to_sparse
from .errors import ConvergenceError


#: a load step whose Newton solution is farther than JUMP x (predictor increment) from its predictor is refused
JUMP = 2.0

#: a Newton iteration whose correction is not below CONTRACTION x the previous one counts as wandering: a step
#: that wanders more than ``Settings.step_iter`` times is refused.  Iterations that contract are not counted: on
#: stiff problems (EA L^2/EI = 1e10, 1024 elements) the linear solve carries a relative error of a few per cent
#: (condition number ~1e16), Newton then converges linearly at that rate, and the iteration count alone depended
#: on round-off (468 assemblies instead of 37 after a change of summation order in the assembly)
CONTRACTION = 0.5

#: relative residual above which a Newton iterate is followed by the (u, v) relaxation (see Problem.relax_displacements)
RELAX_ABOVE = 1e-2


@dataclass(frozen=True)
class StepRecord:
    """One converged load step."""

    step: int
    load_factor: float
    iterations: int
    residual: float  # final ||R_free||_inf / force scale
    det_sign: int
    increment: float  # load-factor increment (load control) or arc length (arc-length)
    method: str  # "load" | "arc"


@dataclass(frozen=True)
class Event:
    """A sign change of the tangent determinant between two converged states."""

    kind: str  # "limit point" | "bifurcation"
    load_factor: float  # estimate: extremum of a parabola through three states (limit point), midpoint (bifurcation)
    between: tuple  # (lam_before, lam_after)
    step: int


@dataclass
class PathResult:
    """States along the path (internal units); built by :func:`follow`, read by the public result classes."""

    U: list = field(default_factory=list)
    lam: list = field(default_factory=list)
    dU_dlam: list = field(default_factory=list)  # tangent dU/dlam at each state
    log: list = field(default_factory=list)
    events: list = field(default_factory=list)
    notes: list = field(default_factory=list)


class _Failed(Exception):
    """Newton did not converge (internal; turned into a smaller step or a ConvergenceError)."""


@dataclass(frozen=True)
class Newton:
    """A converged Newton solve: the state, iterations, final relative residual, the tangent at the state in
    band storage when the last residual check assembled it (else None), the iterations that did not contract
    the correction by :data:`CONTRACTION` (``wandering``), and the load factor (arc-length corrector)."""

    U: np.ndarray
    iterations: int
    residual: float
    ab: np.ndarray | None
    wandering: int
    lam: float | None = None
    fint: np.ndarray | None = None  # internal forces at U, when ab is given


@dataclass(frozen=True)
class Settings:
    """Path-following controls.

    Parameters
    ----------
    rtol, atol : float
        Residual tolerance relative to the force scale (applied loads or internal forces), and absolute
        (internal units, forces in ``EI(0)/L^2``).
    utol : float
        Converged also when the Newton correction is below ``utol`` times the state (max norms).
    max_iter : int
        Newton iterations per step before the step counts as failed.
    min_step : float
        Smallest load-factor increment (load control) or arc length relative to the first one.
    grow : float
        Step growth factor after a fast (<= 4 iterations) step.
    step_iter : int
        A load-control step whose Newton iteration fails more than this many times to contract its correction
        (by :data:`CONTRACTION`) is refused and halved: a Newton iteration that wanders that long can settle on
        another branch.  Contracting iterations do not count (their number depends on round-off on stiff
        problems, not on the step).
    bracket : float
        A load-control step across which the tangent determinant changes sign is halved until it is at most
        ``bracket`` times the nominal step (the change then either disappears — the big step had jumped to
        another branch — or is located to that size and reported as an event).
    """

    rtol: float = 1e-10
    atol: float = 1e-13
    utol: float = 1e-11
    max_iter: int = 30
    min_step: float = 1e-5
    grow: float = 1.5
    step_iter: int = 6
    bracket: float = 1e-3

    def __post_init__(self):
        for name in ("rtol", "min_step", "bracket"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be > 0")
        for name in ("atol", "utol"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be >= 0")
        if self.max_iter < 1:
            raise ValueError(f"max_iter = {self.max_iter!r}: must be >= 1")
        if self.step_iter < 1:
            raise ValueError(f"step_iter = {self.step_iter!r}: must be >= 1")
        if not self.grow >= 1.0:
            raise ValueError(f"grow = {self.grow!r}: must be >= 1")


class Factorisation(Protocol):
    """A factorised tangent: solves with it, and the sign of its determinant (+1 on the stable side)."""

    det_sign: int

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``K^-1 b`` for b of shape (n,) or (n, k)."""


class PathProblem(Protocol):
    """What the path follower needs from a discretised problem (issue 8 item 4); :class:`Problem` is the beam's.

    The residual is ``R(U, lam) = f_int(U) - lam F`` with the rows of the prescribed unknowns zeroed; prescribed
    unknowns take ``lam g_fixed``.  :func:`newton`, :func:`arc_corrector`, :func:`tangent`, :func:`follow` and
    :func:`follow_load` use nothing else.

    Attributes
    ----------
    n : int
        Unknowns.
    free : (n,) bool
        Unknowns that are not prescribed.
    F : (n,) array
        Reference load (``-dR/dlam`` on the free rows).
    g_fixed : (n,) array
        Prescribed values per unit load factor (0 on the free unknowns).
    settings : Settings
    """

    n: int
    free: np.ndarray
    F: np.ndarray
    g_fixed: np.ndarray
    settings: Settings

    def linearise(self, U: np.ndarray, lam: float):
        """``(R, converged, relative residual, tangent, f_int)`` at ``(U, lam)``; the tangent in the problem's own
        storage (it is only handed back to :meth:`factorise` and :meth:`load_rate`)."""

    def factorise(self, tangent) -> Factorisation:
        """Factorisation of the constrained tangent; raises ``np.linalg.LinAlgError`` if it is singular."""

    def load_rate(self, tangent) -> np.ndarray:
        """Right-hand side of ``K dU/dlam = rhs``: ``F`` minus the tangent times ``g_fixed`` on the free rows,
        ``g_fixed`` on the prescribed ones."""

    def floor(self, U: np.ndarray) -> float:
        """Round-off level of ``|R|`` at ``U`` (absolute): below it, the size of the correction decides."""

    def relax(self, U: np.ndarray, lam: float) -> np.ndarray:
        """An improved iterate (a partial minimisation; the identity is allowed), applied while the relative
        residual exceeds :data:`RELAX_ABOVE`."""


def _small(problem: PathProblem, step: float, U) -> bool:
    """Newton correction (max norm) below ``utol`` relative to the state (the state's error after applying it)."""
    return step <= problem.settings.utol * float(np.abs(U).max()) + 1e-300


def _linearised(problem: PathProblem, U, lam):
    R, ok, res, K, fint = problem.linearise(U, lam)
    if not np.all(np.isfinite(R)):
        raise _Failed("non-finite residual")
    return R, ok, res, K, fint


def _factorised(problem: PathProblem, K, it, res):
    """The factorised tangent for iteration ``it``; a failed step if iterations ran out or diverged."""
    if it == problem.settings.max_iter or res > 1e6:
        raise _Failed(f"residual {res:.3g} after {it} iterations")
    try:
        return problem.factorise(K)
    except np.linalg.LinAlgError as exc:
        raise _Failed(str(exc)) from exc


def newton(problem: PathProblem, U, lam) -> Newton:
    """Newton at a fixed load factor from U (prescribed values already set); one linearisation per iteration.

    Raises ``_Failed`` when the iterations run out or diverge."""
    s = problem.settings
    prev, wandering = math.inf, 0
    for it in range(s.max_iter + 1):
        R, ok, res, K, fint = _linearised(problem, U, lam)
        if ok:
            return Newton(U, it, res, K, wandering, fint=fint)
        fac = _factorised(problem, K, it, res)
        Un = U - fac.solve(R)
        if res > RELAX_ABOVE:
            Un = problem.relax(Un, lam)
        step = float(np.abs(Un - U).max())
        wandering += step > CONTRACTION * prev
        prev, U = step, Un
        if _small(problem, step, U) and np.abs(R).max() <= problem.floor(U):
            # the residual sits at its round-off floor (~ eps GA |U| / h, large for slender beams): the
            # correction is what measures the error that is left
            return Newton(U, it + 1, res, None, wandering)
    raise _Failed("unreachable")


def arc_corrector(problem: PathProblem, U, lam, dU_p, dlam_p, psi=0.0) -> Newton:
    """Riks normal-plane corrector: iterate on (U, lam) keeping the correction normal to the predictor."""
    s = problem.settings
    prev, wandering = math.inf, 0
    for it in range(s.max_iter + 1):
        R, ok, res, K, fint = _linearised(problem, U, lam)
        if ok and it > 0:
            return Newton(U, it, res, K, wandering, lam, fint=fint)
        fac = _factorised(problem, K, it, res)
        sol = fac.solve(np.column_stack([-R, np.where(problem.free, problem.F, 0.0)]))
        dR, dT = sol[:, 0], sol[:, 1]
        den = dU_p @ dT + psi**2 * dlam_p
        if den == 0.0:
            raise _Failed("arc-length constraint degenerate")
        dl = -(dU_p @ dR) / den
        U = U + dR + dl * dT
        lam = lam + dl
        step = float(np.abs(dR + dl * dT).max())
        wandering += step > CONTRACTION * prev
        prev = step
        if (it > 0 and _small(problem, step, U) and abs(dl) <= s.utol * abs(lam)
                and np.abs(R).max() <= problem.floor(U)):
            return Newton(U, it + 1, res, None, wandering, lam)
    raise _Failed("unreachable")


def tangent(problem: PathProblem, U, K=None, lam: float = 0.0):
    """``(factorisation, dU/dlam, tangent)`` at ``U``; ``K``: the tangent at ``U`` if already linearised
    (:func:`newton` returns it), else linearised here at ``(U, lam)``."""
    if K is None:
        K = problem.linearise(U, lam)[3]
    fac = problem.factorise(K)
    return fac, fac.solve(problem.load_rate(K)), K


class Problem:
    """The beam as a :class:`PathProblem`: a model with its constraints, reference load and prescribed
    displacements; the tangent is LAPACK band storage."""

    def __init__(self, model: BeamModel, fixed, F_ref: np.ndarray, g: np.ndarray | None = None,
                 settings: Settings = Settings()):
        self.model, self.cons = model, Constraints(model, fixed)
        self.n = model.n
        self.free = self.cons.free
        self.F = np.asarray(F_ref, dtype=float)
        self.g = np.zeros(model.n) if g is None else np.asarray(g, dtype=float)
        self.g_fixed = np.where(self.cons.free, 0.0, self.g)
        self.settings = settings
        # round-off floor of the residual: the strains carry an absolute error ~ eps |U| / h (differences of
        # nodal values), times the largest section stiffness (internal units)
        S = model.sections
        self._stiff = np.finfo(float).eps * max(S.EA.max(), S.GA.max(), S.EI.max())
        self._h_min = float(np.diff(model.vertex_s).min())
        self._uv = None

    def loaded(self, F_ref: np.ndarray) -> "Problem":
        """The same model and constraints under another reference load (a shallow copy)."""
        self._relax_constraints()  # built once, shared by the copies
        other = copy.copy(self)
        other.F = np.asarray(F_ref, dtype=float)
        return other

    # ---- the PathProblem protocol -------------------------------------------------------------------------
    def linearise(self, U, lam):
        """Residual, whether it meets the tolerance, its relative size, the tangent (band) and the internal forces,
        from one assembly."""
        fint, ab = self.model.assemble(U)
        R = fint - lam * self.F
        R[~self.free] = 0.0
        ok, res = self.converged(R, lam, fint)
        return R, ok, res, ab, fint

    def factorise(self, ab):
        return self.cons.factorise(ab)

    def load_rate(self, ab) -> np.ndarray:
        rhs = self.F.copy()
        if np.any(self.g_fixed):
            rhs -= band_to_sparse(self.model, ab) @ self.g_fixed
        rhs[~self.free] = self.g_fixed[~self.free]
        return rhs

    def floor(self, U) -> float:
        """Round-off level of the residual at state U (absolute, internal units)."""
        return 100.0 * self._stiff * max(1.0, float(np.abs(U).max()) / self._h_min)

    def relax(self, U, lam):
        return self.relax_displacements(U, lam)

    # ---- beam specifics and the generic steps as methods -----------------------------------------------------
    def residual(self, U, lam):
        fint = self.model.internal_force(U)
        R = fint - lam * self.F
        R[~self.cons.free] = 0.0
        return R, fint

    def scale(self, lam, fint) -> float:
        return max(np.abs(lam * self.F).max(), np.abs(fint).max(), 1e-300)

    def converged(self, R, lam, fint) -> tuple[bool, float]:
        res = float(np.abs(R).max())
        sc = self.scale(lam, fint)
        return res <= self.settings.rtol * sc + self.settings.atol, res / sc

    def tangent(self, U, ab=None):
        """Factorised constrained tangent at U and dU/dlam (the tangent predictor); :func:`tangent`."""
        return tangent(self, U, ab)

    def newton(self, U, lam) -> Newton:
        """:func:`newton` on this problem."""
        return newton(self, U, lam)

    def arc_corrector(self, U, lam, dU_p, dlam_p, psi=0.0) -> Newton:
        """:func:`arc_corrector` on this problem."""
        return arc_corrector(self, U, lam, dU_p, dlam_p, psi)

    def relax_displacements(self, U, lam):
        """Minimise the energy over the displacements (u, v) with the rotations held, in one linear solve.

        For fixed rotations ``phi`` the strains are affine in ``u'`` (``eps = -2 sin^2(phi/2) + u'.t``,
        ``gam = -sin(phi) + u'.n``), so the energy is quadratic in (u, v) and one Newton step on that block is
        exact.  Applied to a load-step predictor it removes the axial and shear strains that a linear(ised)
        extrapolation of a large rotation creates: with ``EA, GA >> EI/L^2`` those make the full Newton
        iteration wander (plain Newton diverges at the seta's slenderness, measured here).
        """
        uv = self._relax_constraints()
        fint, ab = self.model.assemble(U)
        R = fint - lam * self.F
        R[~uv.free] = 0.0
        try:
            return U - uv.factorise(ab).solve(R)
        except np.linalg.LinAlgError:
            return U

    def _relax_constraints(self) -> Constraints:
        """The constraints of :meth:`relax_displacements`: the problem's, and every rotation held."""
        if self._uv is None:
            phi = np.arange(2, self.model.n, 3)
            self._uv = Constraints(self.model, np.concatenate([self.cons.fixed, phi]))
        return self._uv


def record_step(result: PathResult, U, lam, dv, fac, it, res, inc, method):
    """Append a converged state to ``result`` (its log line and, at a change of the tangent's determinant sign,
    the classified event); ``fac`` is the factorised tangent, ``dv`` the tangent direction ``dU/dlam``."""
    k = len(result.log)
    result.U.append(U)
    result.lam.append(lam)
    result.dU_dlam.append(dv)
    result.log.append(StepRecord(k, float(lam), int(it), float(res), int(fac.det_sign), float(inc), method))
    if k >= 1 and result.log[k - 1].det_sign != fac.det_sign:
        result.events.append(_classify(result, k))


def _classify(result: PathResult, k: int) -> Event:
    """Limit point if dU/dlam flipped its orientation along the path (dlam/ds = 0), else bifurcation."""
    dU = result.U[k] - result.U[k - 1]
    lam0, lam1 = result.lam[k - 1], result.lam[k]
    if (result.dU_dlam[k - 1] @ dU) * (result.dU_dlam[k] @ dU) < 0:
        # parabola through the last three states in path coordinate, its extremum is the limit load
        est = max(lam0, lam1, key=abs)
        if k >= 2:
            sp = np.array([0.0, np.linalg.norm(result.U[k - 1] - result.U[k - 2]), 0.0])
            sp[2] = sp[1] + np.linalg.norm(dU)
            c = np.polyfit(sp, result.lam[k - 2:k + 1], 2)
            if c[0] != 0.0:
                x = -c[1] / (2 * c[0])
                if sp[0] <= x <= sp[2]:
                    est = float(np.polyval(c, x))
        return Event("limit point", float(est), (float(lam0), float(lam1)), k)
    return Event("bifurcation", float(0.5 * (lam0 + lam1)), (float(lam0), float(lam1)), k)


def follow(problem: PathProblem, lam_end: float | None = 1.0, steps: int = 1, method: str = "auto",
           max_steps: int = 2000, stop=None, arc_length: float | None = None) -> PathResult:
    """Follow the equilibrium path from the unloaded state.

    Parameters
    ----------
    problem : PathProblem
    lam_end : float or None
        Load factor to reach (the last state is exactly there); ``None``: run until ``stop`` or ``max_steps``.
    steps : int
        Initial number of load steps to ``lam_end`` (the step adapts; it never grows past lam_end/steps).
    method : {"auto", "load", "arc"}
        "load": load control only; "arc": Riks arc-length; "auto": load control, switching to arc-length
        from the last converged state when a load step cannot converge (a limit point).
    stop : callable (lam, U) -> bool, optional
        Ends the path (arc-length) after the state where it returns True.
    arc_length : float or None
        Initial arc length (internal units) for the arc-length method; default from the first load step.
    max_steps : int
        Most converged states along the path (arc-length); more raises ConvergenceError.

    Raises
    ------
    ConvergenceError
        The path could not be followed to ``lam_end`` (carries the last converged load factor).
    """
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 1:
        raise ValueError(f"steps = {steps!r}: must be an integer >= 1")
    if method not in ("auto", "load", "arc"):
        raise ValueError(f"method = {method!r}: must be 'auto', 'load' or 'arc'")
    if lam_end is None and method != "arc":
        raise ValueError("lam_end = None needs method = 'arc'")
    result = PathResult()
    U = np.zeros(problem.n)
    fac, v, _ = tangent(problem, U)
    record_step(result, U, 0.0, v, fac, 0, 0.0, 0.0, "load")
    if method in ("load", "auto"):
        # in "auto" mode a limit point is handed to the arc-length method early (a step 1e-3 of the nominal one)
        ok = follow_load(problem, result, lam_end, steps,
                          min_step=problem.settings.min_step if method == "load" else max(1e-3, problem.settings.min_step))
        if ok:
            return result
        if method == "load":
            raise ConvergenceError(
                f"load control: the load step fell below {problem.settings.min_step:g} x the initial step "
                f"after {len(result.log) - 1} steps", result.lam[-1])
        result.notes.append(
            f"load control stopped at load factor {result.lam[-1]:.6g} (limit point?); continued by arc-length"
        )
    # spherical arc length in displacement units: the load factor counts with the weight psi = |dU/dlam| at
    # zero load, so that neither term dominates (Crisfield 1981)
    psi = float(np.linalg.norm(result.dU_dlam[0]))
    target = 1.0 if lam_end is None else lam_end
    nominal = math.sqrt(2.0) * abs(target / steps) * psi  # the arc length of one nominal load step
    dl0 = arc_length
    if dl0 is None:
        if len(result.lam) >= 2:  # continue with the size of the last load step
            dl0 = math.hypot(np.linalg.norm(result.U[-1] - result.U[-2]), psi * (result.lam[-1] - result.lam[-2]))
        else:
            dl0 = nominal
    _follow_arc(problem, result, lam_end, dl0, max_steps, stop, psi, 4.0 * max(dl0, nominal))
    return result


def follow_load(problem: PathProblem, result: PathResult, lam_end: float, steps: int, min_step: float | None = None) -> bool:
    """Continue ``result`` under load control from its last state to ``lam_end`` in ``steps`` steps (halved on
    failure down to ``min_step``); False if it could not get there (the states reached stay recorded)."""
    s = problem.settings
    min_step = s.min_step if min_step is None else min_step
    dmax = (lam_end - result.lam[-1]) / steps
    if dmax == 0.0:
        return True
    dlam = dmax
    free = problem.free
    while True:
        lam, U, v = result.lam[-1], result.U[-1], result.dU_dlam[-1]
        if abs(lam - lam_end) <= 1e-14 * max(1.0, abs(lam_end)):
            return True
        if abs(dlam) > abs(lam_end - lam):
            dlam = lam_end - lam
        Up = U + dlam * v
        Up[~free] = (lam + dlam) * problem.g_fixed[~free]
        try:
            Up = problem.relax(Up, lam + dlam)
            nw = newton(problem, Up, lam + dlam)
            Un, it, res = nw.U, nw.iterations, nw.residual
            if np.abs(Un - Up).max() > JUMP * np.abs(Up - U).max():
                # Newton landed far from the predicted state: possibly on another branch past a limit point
                # (a snap that must not be jumped silently); retry with a smaller step
                raise _Failed("converged far from the predictor")
            if nw.wandering > s.step_iter:
                raise _Failed(f"{nw.wandering} of {it} Newton iterations did not contract: the step is too large "
                              "to trust the branch")
            fac, vn, _ = tangent(problem, Un, nw.ab)
            if fac.det_sign != result.log[-1].det_sign and abs(dlam) > s.bracket * abs(dmax):
                # the stability changed across the step: bracket the change (a big step can jump branches)
                raise _Failed("tangent determinant changed sign across the step")
        except (_Failed, np.linalg.LinAlgError):
            dlam *= 0.5
            if abs(dlam) < min_step * abs(dmax):
                return False
            continue
        lam_new = lam + dlam if abs(lam + dlam - lam_end) > 1e-14 * max(1, abs(lam_end)) else lam_end
        record_step(result, Un, lam_new, vn, fac, it, res, dlam, "load")
        if it <= 4:
            dlam = math.copysign(min(abs(dlam) * s.grow, abs(dmax)), dmax)
        if len(result.log) > 100000:
            raise ConvergenceError("too many load steps", lam)


def _follow_arc(problem, result, lam_end, dl0, max_steps, stop, psi, dl_max):
    s = problem.settings
    dl = dl0
    free = problem.free
    direction = 1.0
    prev_dU, prev_dlam = None, None
    if len(result.lam) >= 2:
        prev_dU, prev_dlam = result.U[-1] - result.U[-2], result.lam[-1] - result.lam[-2]
    while len(result.log) < max_steps:
        lam, U, v = result.lam[-1], result.U[-1], result.dU_dlam[-1]
        # predictor along the tangent, oriented like the previous increment (Crisfield 1981)
        v = np.where(free, v, 0.0)
        dlam_p = dl / math.sqrt(float(v @ v) + psi**2)
        if prev_dU is not None:
            direction = 1.0 if (v @ prev_dU + psi**2 * prev_dlam) >= 0 else -1.0
        dlam_p *= direction
        dU_p = dlam_p * v
        try:
            nw = arc_corrector(problem, U + dU_p, lam + dlam_p, dU_p, dlam_p, psi)
            Un, lamn, it, res = nw.U, nw.lam, nw.iterations, nw.residual
            if np.abs(Un - U - dU_p).max() > JUMP * np.abs(dU_p).max():
                raise _Failed("the corrector left the neighbourhood of the predictor")
            fac, vn, _ = tangent(problem, Un, nw.ab)
        except (_Failed, np.linalg.LinAlgError):
            dl *= 0.5
            if dl < s.min_step * dl0:
                raise ConvergenceError(
                    f"arc-length step fell below {s.min_step:g} x the initial one at step {len(result.log)}", lam
                ) from None
            continue
        if lam_end is not None and (lam - lam_end) * (lamn - lam_end) <= 0 and lamn != lam:
            # crossed the target: finish with Newton at exactly lam_end from the interpolated state
            a = (lam_end - lam) / (lamn - lam)
            Ui = U + a * (Un - U)
            try:
                nf = newton(problem, Ui, lam_end)
                Uf, itf, resf = nf.U, nf.iterations, nf.residual
                if np.abs(Uf - Ui).max() > JUMP * np.abs(Un - U).max():
                    raise _Failed("the final correction left the path")  # landed on another branch
                facf, vf, _ = tangent(problem, Uf, nf.ab)
            except (_Failed, np.linalg.LinAlgError):
                dl *= 0.5
                if dl < s.min_step * dl0:
                    raise ConvergenceError(f"could not land on the target load factor {lam_end:g}", lam) from None
                continue
            record_step(result, Uf, lam_end, vf, facf, itf, resf, dl * a, "arc")
            return
        record_step(result, Un, lamn, vn, fac, it, res, dl, "arc")
        prev_dU, prev_dlam = Un - U, lamn - lam
        if stop is not None and stop(lamn, Un):
            return
        if it <= 5:  # Newton with the consistent tangent: 4-6 iterations is the normal, fast rate
            dl = min(dl * s.grow, dl_max)
        elif it > 8:
            dl *= 0.7
    if lam_end is not None or stop is not None:
        raise ConvergenceError(f"path following used max_steps = {max_steps} steps", result.lam[-1])
