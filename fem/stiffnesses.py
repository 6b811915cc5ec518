"""Seta stiffnesses from the curved beam (docs/model.md, "Stiffnesses from the curved beam"; thesis Sec. 3.4.1).

Linear: one factorisation of the tangent at the unloaded state, three right-hand sides (tension ``T``,
perpendicular force ``P``, moment ``M``) give the 3x3 chord-frame tip compliance ``C``; with
``q = (dl, d_p, alpha) = C (T, P, M)`` (``d_p = L0 dtheta`` in the linear limit)::

    K_t = 1 / C00          K_f = L0^2 / C11        beta_f = L0 C21 / C11
    K_m = L0 / C12         beta_m = L0 C22 / C12
    k_c = k_m beta_f / (beta_m - beta_f)      k_g = (k_f beta_m - k_m beta_f) / (beta_m - beta_f)   (thesis, Sec. 3.4.1)

A second factorisation with the tip rotation held gives ``K_c``, ``K_g`` directly from the reactions.
Large deflection: :func:`stiffness_path` gives secant and tangent values along a load path.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .errors import ConvergenceError
from .seta import chord_frame

# The solver modules (beam, clamped, path) are imported inside the functions that solve, so that the result types
# (Stiffness, StiffnessPath), which a cached run decodes, come without the assembly code.


@dataclass(frozen=True)
class Stiffness:
    """Linear stiffnesses of a root-clamped seta, chord frame (units: N m/rad for K_f, K_m, K_c, K_g; N/m for K_t).

    ``compliance`` maps ``(T [N], P [N], M [N m])`` to ``(dl [m], d_p [m], alpha [rad])`` (see module docstring);
    ``couplings`` are its off-diagonal terms relative to the diagonal, ``C_ij / sqrt(C_ii C_jj)``;
    ``symmetry_error`` is ``max |C_ij - C_ji| / sqrt(C_ii C_jj)`` (Maxwell-Betti: zero up to round-off).
    ``errors``: a-posteriori estimate of the relative discretisation error of each of :data:`ESTIMATED`, from
    solves on meshes a half and a quarter as fine (Richardson with the observed rate, bounded by one order below
    the elements' ``h^(2 order)``: :func:`_estimate`); ``tol``: the tolerance the adaptive default met (None for a fixed mesh); ``mesh``: "graded"
    (:func:`fem.clamped.graded_nodes`, the adaptive default) or "uniform".
    """

    K_f: float
    K_m: float
    K_c: float
    K_g: float
    K_t: float
    beta_f: float
    beta_m: float
    eta: float
    compliance: np.ndarray
    couplings: dict
    K_c_direct: float
    K_g_direct: float
    symmetry_error: float
    seconds: float
    chord_length: float
    theta0: float
    order: int
    n_elements: int
    errors: dict
    tol: float | None
    mesh: str

    @property
    def error(self) -> float:
        """The largest estimated relative error over :data:`ESTIMATED`."""
        return max(self.errors.values())

    def dimensionless(self, contact) -> dict:
        """docs/model.md scales: ``k = K / (L0 sigma_ad w b)``, ``k_t = K_t L0 / (sigma_ad w b)``, ``lam = L0 / w``."""
        F = contact.sigma_ad * contact.pad_width * contact.pad_depth
        L0 = self.chord_length
        return {k: float(v) for k, v in {
            "k_f": self.K_f / (L0 * F), "k_m": self.K_m / (L0 * F), "k_c": self.K_c / (L0 * F),
            "k_g": self.K_g / (L0 * F), "k_t": self.K_t * L0 / F, "eta": self.eta,
            "lam": L0 / contact.pad_width, "theta0_deg": math.degrees(self.theta0),
        }.items()}

    def as_dict(self, contact=None) -> dict:
        """JSON-ready dictionary (the ``seta stiffness --json`` object)."""
        d = {k: float(getattr(self, k)) for k in (
            "K_f", "K_m", "K_c", "K_g", "K_t", "beta_f", "beta_m", "eta", "K_c_direct", "K_g_direct",
            "symmetry_error", "seconds", "chord_length")}
        d["compliance"] = self.compliance.tolist()
        d["compliance_units"] = "(dl [m], d_p [m], alpha [rad]) = C (T [N], P [N], M [N m])"
        d["couplings"] = {k: float(v) for k, v in self.couplings.items()}
        d["order"], d["n_elements"], d["mesh"], d["tol"] = self.order, self.n_elements, self.mesh, self.tol
        d["relative_error_estimate"] = {k: float(v) for k, v in self.errors.items()}
        if contact is not None:
            d["dimensionless"] = self.dimensionless(contact)
        return d


def two_spring(K_f: float, K_m: float, beta_f: float, beta_m: float) -> tuple[float, float]:
    """``(k_c, k_g)`` of the equivalent two-torsional-spring system (thesis Sec. 3.4.1)."""
    den = beta_m - beta_f
    if den == 0.0:
        raise ValueError(f"beta_m = beta_f = {beta_m!r}: the two-spring mapping is singular")
    return K_m * beta_f / den, (K_f * beta_m - K_m * beta_f) / den


def compliance_to_stiffness(C: np.ndarray, L0: float) -> dict:
    """The stiffness definitions of docs/model.md from the chord-frame compliance (module docstring)."""
    K_f = L0**2 / C[1, 1]
    beta_f = L0 * C[2, 1] / C[1, 1]
    K_m = L0 / C[1, 2]
    beta_m = L0 * C[2, 2] / C[1, 2]
    K_c, K_g = two_spring(K_f, K_m, beta_f, beta_m)
    return dict(K_t=1.0 / C[0, 0], K_f=K_f, K_m=K_m, beta_f=beta_f, beta_m=beta_m, K_c=K_c, K_g=K_g, eta=K_c / K_g)


#: the quantities whose discretisation error is estimated (and held to ``tol``)
ESTIMATED = ("K_f", "K_m", "K_c", "K_g", "K_t", "beta_f", "beta_m", "eta")
#: first mesh of the adaptive default, per order (then doubled)
START_ELEMENTS = {1: 32, 2: 8, 3: 4, 4: 2}


def stiffness(seta, *, order: int = 3, n_elements: int | None = None, tol: float = 1e-6,
              max_elements: int = 1024) -> Stiffness:
    """Linear stiffnesses of the root-clamped seta (see :class:`Stiffness`), each with an error estimate.

    Parameters
    ----------
    seta : Seta or BeamSpec
    order : int
        Element order, 1..8. P3 (the default) converges as h^6; P2's round-off grows with refinement on slender
        setae (1.9e-5 at 128 elements, L/d = 1000).
    n_elements : int or None
        ``None`` (default): adaptive, on meshes graded toward where the section or the shape changes fast
        (:func:`fem.clamped.graded_nodes`), doubled from :data:`START_ELEMENTS` until the estimated relative
        error of every quantity in :data:`ESTIMATED` (from the last three meshes, :func:`_estimate`) is below
        ``tol``. An integer: that many uniform elements, the estimate from solves on a half and a quarter as
        many (on 2 for a single element).
    tol : float
        Relative tolerance of the adaptive default (> 0).
    max_elements : int
        Resource cap of the adaptive default.

    Raises
    ------
    fem.errors.ToleranceError
        The adaptive default did not reach ``tol`` within ``max_elements`` (names the quantity and the estimate).
    """
    import skfem  # noqa: F401 - imported before the clock starts: ``seconds`` excludes imports

    from .clamped import graded_nodes, make_model
    from .errors import ToleranceError

    if isinstance(tol, bool) or not isinstance(tol, (int, float)) or not (math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol = {tol!r}: expected a finite number > 0")
    if isinstance(max_elements, bool) or not isinstance(max_elements, (int, np.integer)) or max_elements < 2:
        raise ValueError(f"max_elements = {max_elements!r}: expected an integer >= 2")
    t0 = time.perf_counter()
    order = int(order)
    if n_elements is not None:
        n = int(n_elements)
        if n == 1:  # the only finer mesh: its difference is the error of the single element, to ~1/2^(2p)
            fine = _linear(seta, make_model(seta, order, 1))
            other = _linear(seta, make_model(seta, order, 2))
            est = {k: _rel(abs(fine["values"][k] - other["values"][k]), fine["values"][k]) for k in ESTIMATED}
            return _result(fine, est, None, "uniform", t0)
        sizes = sorted({max(1, n // 4), n // 2, n})
        levels = [_linear(seta, make_model(seta, order, m)) for m in sizes]
        return _result(levels[-1], _estimate(levels, sizes, order), None, "uniform", t0)
    n = START_ELEMENTS.get(order, 4)
    sizes, levels = [], []
    est = None
    while True:
        sizes.append(n)
        levels.append(_linear(seta, make_model(seta, order, nodes=graded_nodes(seta, n))))
        if len(levels) >= 3:  # three meshes: the observed convergence rate is part of the estimate
            est = _estimate(levels[-3:], sizes[-3:], order)
            if max(est.values()) <= tol:
                return _result(levels[-1], est, float(tol), "graded", t0)
        if 2 * n > max_elements:
            if est is None:
                raise ToleranceError(f"stiffness: max_elements = {max_elements} leaves no room for the three meshes "
                                     f"the error estimate needs (the finest has {n} P{order} elements)")
            worst = max(est, key=est.get)
            raise ToleranceError(
                f"stiffness: the estimated relative error of {worst} is {est[worst]:.2g} at {n} P{order} "
                f"elements, above tol = {tol:g}, and max_elements = {max_elements} would be exceeded "
                "(raise the cap, loosen tol, or change the order)")
        n *= 2


def _rel(e: float, value: float) -> float:
    return float(e / abs(value)) if value != 0 else math.inf


def _estimate(levels: list, sizes: list, order: int) -> dict:
    """Relative error of the finest of two or three solves (coarse to fine, element counts ``sizes``).

    Reduced-integration P``order`` elements converge as ``h^(2 order)``; with the last change ``d1`` and, on three
    meshes, the one before, ``d2``, the observed ratio is ``q = d2 / d1``.  The estimate is Richardson's
    ``d1 / (A - 1)`` with ``A = rho^(2 order - 1)`` (``rho`` the last refinement ratio; one order below the
    theory, measured ratios approach 2^6 from below on P3) when ``q >= A``; ``d1 / (q - 1)`` when the meshes
    converge slower than that but at least at half the order (pre-asymptotic); otherwise the last changes
    themselves, ``max(d1, d2)`` — a mesh that does not resolve the seta, where no rate is claimed (P2 x 32
    uniform at taper 0.01: K_c 127 % off, estimated 56 %; the adaptive default never stops there)."""
    rho = sizes[-1] / sizes[-2]
    A = rho ** (2 * order - 1)
    half = rho ** order
    fine, mid = levels[-1]["values"], levels[-2]["values"]
    coarse = levels[-3]["values"] if len(levels) >= 3 else None
    out = {}
    for k in ESTIMATED:
        d1 = abs(fine[k] - mid[k])
        if coarse is None:
            e = d1 / (A - 1.0)
        else:
            d2 = abs(mid[k] - coarse[k])
            q = d2 / d1 if d1 > 0 else math.inf
            if q >= A:
                e = d1 / (A - 1.0)
            elif q >= half:
                e = d1 / (q - 1.0)
            else:
                e = max(d1, d2)
        out[k] = _rel(e, fine[k])
    return out


def _linear(seta, model) -> dict:
    """The linear solve: compliance, stiffnesses, guided-tip reactions (module docstring)."""
    from .beam import Constraints
    from .clamped import band_row_dot, root_dofs, tip_load_vector

    L, F0, M0 = model.L, model.F0, model.M0
    L0 = seta.chord_length
    e_c, e_p = chord_frame(seta)
    _, ab = model.assemble(np.zeros(model.n))
    tip = model.vertex_dofs(seta.length)
    root = root_dofs(model)
    fac = Constraints(model, root).factorise(ab)
    rhs = np.column_stack([tip_load_vector(model, seta, *x) for x in ((F0, 0, 0), (0, F0, 0), (0, 0, M0))])
    X = fac.solve(rhs)  # unit internal loads
    u = X[tip[:2]] * L  # (2, 3) m per internal unit load
    q = np.vstack([e_c @ u, e_p @ u, -X[tip[2]]])
    C = q / np.array([F0, F0, M0])[None, :]
    diag = np.sqrt(np.abs(np.diag(C)))
    rel = np.abs(C - C.T) / np.outer(diag, diag)
    Cs = 0.5 * (C + C.T)
    vals = compliance_to_stiffness(Cs, L0)
    # guided tip (pad parallel to the surface): tip rotation held, force P perpendicular to the chord
    Ug = Constraints(model, np.concatenate([root, tip[2:]])).factorise(ab).solve(rhs[:, 1])
    dtheta = float(e_p @ (Ug[tip[:2]] * L)) / L0
    M_c = band_row_dot(model, ab, int(tip[2]), Ug) * M0  # CCW reaction of the pad on the tip
    M_g = band_row_dot(model, ab, int(root[2]), Ug) * M0  # CCW reaction at the root
    couplings = {
        "tension_force": Cs[0, 1] / (diag[0] * diag[1]),
        "tension_moment": Cs[0, 2] / (diag[0] * diag[2]),
        "force_moment": Cs[1, 2] / (diag[1] * diag[2]),
    }
    return dict(values=vals, compliance=Cs, couplings=couplings, K_c_direct=M_c / dtheta, K_g_direct=M_g / dtheta,
                symmetry_error=float(rel.max()), chord_length=L0, theta0=seta.chord_angle, order=model.order,
                n_elements=model.n_elements)


def _result(sol: dict, errors: dict, tol, mesh: str, t0: float) -> Stiffness:
    sol = dict(sol)
    vals = sol.pop("values")
    return Stiffness(**vals, **sol, errors=errors, tol=tol, mesh=mesh, seconds=time.perf_counter() - t0)


CASES = ("force", "moment", "tension", "guided")


@dataclass(frozen=True)
class StiffnessPath:
    """Secant and tangent stiffnesses along a large-deflection load path (arrays, one entry per level).

    ``levels``: load (N for "force", "tension", "guided"; N m for "moment"), chord frame, seta sense.
    ``dtheta``: chord rotation (rad, > 0 raises); ``tip_rotation``: seta-sense tip-section rotation (rad);
    ``chord_strain``: change of chord length / L0.  ``M_g``: root moment, ``M_c``: pad (tip) moment (guided
    only; 0 otherwise), ``M_F``: moment of the tip force about the root in the deformed configuration
    (``M_g = M_F - M_c`` for the guided tip, ``M_g = M_F`` + applied moment otherwise), all N m, raising sense.
    ``secant``/``tangent``: for "force" ``M_g / dtheta``, for "moment" ``M / dtheta``, for "tension"
    ``T / (l - L0)`` (N/m), for "guided" ``M_F / dtheta``; ``secant_c``/``secant_g`` (and tangent) split
    the guided case into ``M_c / dtheta`` and ``M_g / dtheta`` (NaN for the other cases).
    ``det_sign``: sign of the tangent determinant at each level; ``events``: instabilities met on the way.
    """

    case: str
    levels: np.ndarray
    dtheta: np.ndarray
    tip_rotation: np.ndarray
    chord_strain: np.ndarray
    M_g: np.ndarray
    M_c: np.ndarray
    M_F: np.ndarray
    secant: np.ndarray
    tangent: np.ndarray
    secant_c: np.ndarray
    secant_g: np.ndarray
    tangent_c: np.ndarray
    tangent_g: np.ndarray
    det_sign: np.ndarray
    events: tuple = field(default=())


def stiffness_path(seta, case: str, levels, *, order: int = 2, n_elements: int | None = None,
                   steps: int = 1, settings=None) -> StiffnessPath:
    """Large-deflection secant and tangent stiffnesses at the given load levels (load control from zero).

    Parameters
    ----------
    seta : Seta or BeamSpec
    case : {"force", "moment", "tension", "guided"}
        "guided": tip rotation held at 0, force ``P`` perpendicular to the chord (dead, fixed direction).
    levels : sequence of float
        Load levels (N or N m), nonzero; negative and positive levels are reached on separate paths from zero.
    steps : int
        Initial load steps between consecutive levels (adaptive).
    settings : fem.path.Settings or None
        Path-following settings (``None``: the defaults, ``Settings()``).
    """
    from .clamped import make_model, root_dofs, tip_load_vector
    from .path import PathResult, Problem, Settings, follow_load, record_step

    settings = Settings() if settings is None else settings
    if case not in CASES:
        raise ValueError(f"case = {case!r}: must be one of {CASES}")
    lv = np.asarray(levels, dtype=float).ravel()
    if lv.size == 0 or np.any(lv == 0) or not np.all(np.isfinite(lv)):
        raise ValueError(f"levels = {levels!r}: need finite, nonzero load levels")
    model = make_model(seta, order, n_elements)
    F0, M0 = model.F0, model.M0
    tip, root = model.vertex_dofs(seta.length), root_dofs(model)
    unit = {"force": (0, F0, 0), "moment": (0, 0, M0), "tension": (F0, 0, 0), "guided": (0, F0, 0)}[case]
    F_ref = tip_load_vector(model, seta, *unit)
    fixed = np.concatenate([root, tip[2:]]) if case == "guided" else root
    problem = Problem(model, fixed, F_ref, settings=settings)
    scale = M0 if case == "moment" else F0
    e_c, e_p = chord_frame(seta)
    F_unit = (e_p if case in ("force", "guided") else e_c) if case != "moment" else np.zeros(2)
    rows = {}
    events = []
    for sign in (-1.0, 1.0):
        sel = np.sort(lv[np.sign(lv) == sign] * sign) * sign  # from zero outward
        if sel.size == 0:
            continue
        res = PathResult()  # one path from zero outward; follow_load continues it level by level
        fac, v, _ = problem.tangent(np.zeros(model.n))
        record_step(res, np.zeros(model.n), 0.0, v, fac, 0, 0.0, 0.0, "load")
        for level in sel:
            lam = level / scale
            if not follow_load(problem, res, lam, steps):
                reached = res.lam[-1] * scale
                unit_name = "N m" if case == "moment" else "N"
                raise ConvergenceError(f"{case} path: load control stopped at {reached:.6g} {unit_name}, before the "
                                       f"level {level:g} {unit_name}", reached / level)
            U, dv = res.U[-1], res.dU_dlam[-1]
            rows[level] = _path_row(model, seta, problem, case, lam, U, dv, F_unit, tip, root)
        events += [dict(kind=e.kind, level=e.load_factor * scale) for e in res.events]
    keys = sorted(rows)
    cols = {k: np.array([rows[x][k] for x in keys]) for k in rows[keys[0]]}
    return StiffnessPath(case=case, levels=np.array(keys), events=tuple(events), **cols)


def _path_row(model, seta, problem, case, lam, U, dv, F_unit, tip, root) -> dict:
    from .clamped import band_row_dot, tip_kinematics

    L, F0, M0, L0 = model.L, model.F0, model.M0, seta.chord_length
    kin = tip_kinematics(model, seta, U)
    scale = M0 if case == "moment" else F0
    load = lam * scale
    dth = kin["chord_angle"] - seta.chord_angle
    dth = math.atan2(math.sin(dth), math.cos(dth))
    # d(chord angle)/dlam from the tangent dU/dlam: theta = atan2(Y, X), X = -(root - tip)_x, Y = (root - tip)_y
    r0 = seta.position(np.array([0.0, seta.length]))
    d = r0[:, 0] - (r0[:, 1] + kin["tip_displacement"])
    X, Y = -d[0], d[1]
    dT = np.array([dv[tip[0]], dv[tip[1]]]) * L
    dth_dlam = (X * (-dT[1]) - Y * dT[0]) / (X * X + Y * Y)
    _, ab = model.assemble(U)
    # reactions (CCW, N m) and their rates: residual rows of the unconstrained system at the held dofs
    fint = model.internal_force(U)
    M_g = float(fint[root[2]]) * M0
    dM_g = band_row_dot(model, ab, int(root[2]), dv) * M0
    if case == "guided":
        M_c = float(fint[tip[2]]) * M0
        dM_c = band_row_dot(model, ab, int(tip[2]), dv) * M0
    else:
        M_c, dM_c = 0.0, 0.0
    # moment of the tip force about the root, raising (clockwise) sense: -(tip - root) x F
    rel = -d
    F = F_unit * load
    M_F = -(rel[0] * F[1] - rel[1] * F[0])
    dM_F = -(rel[0] * F_unit[1] - rel[1] * F_unit[0]) * scale - (dT[0] * F[1] - dT[1] * F[0])
    chord_strain = kin["chord_length"] / L0 - 1.0
    nan = float("nan")
    out = dict(dtheta=dth, tip_rotation=kin["tip_rotation"], chord_strain=chord_strain, M_g=M_g, M_c=M_c, M_F=M_F,
               secant_c=nan, secant_g=nan, tangent_c=nan, tangent_g=nan, det_sign=problem.cons.factorise(ab).det_sign)
    if case == "force":
        out.update(secant=M_g / dth, tangent=dM_g / dth_dlam)
    elif case == "moment":
        out.update(secant=load / dth, tangent=scale / dth_dlam)
    elif case == "tension":
        dl = kin["chord_length"] - L0
        ddl = (-d @ dT) / np.linalg.norm(d)
        out.update(secant=load / dl, tangent=scale / ddl)
    else:
        out.update(secant=M_F / dth, tangent=dM_F / dth_dlam, secant_c=M_c / dth, secant_g=M_g / dth,
                   tangent_c=dM_c / dth_dlam, tangent_g=dM_g / dth_dlam)
    return out
