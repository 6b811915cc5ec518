"""Large-deflection equilibrium of the root-clamped seta under dead chord-frame tip loads: :func:`solve`."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .beam import BeamModel
from .clamped import make_model, root_dofs, tip_kinematics, tip_load_vector
from .path import Problem, Settings, follow
from .state import State  # the fields at one load step, in a module of its own (fem/state.py)

TIPS = ("free", "guided", "pinned")


@dataclass(frozen=True)
class Solution:
    """Result of :func:`solve` at the full load (the last state), with every converged step.

    ``chord_strain``: change of chord length / L0; ``chord_rotation``: change of the chord angle theta (rad,
    > 0: the seta rose; unwrapped along the path); ``tip_rotation``: tip-section rotation in the same
    (clockwise) sense; ``tip_displacement``: (2,) m, surface/normal axes.  ``reactions``: at the root
    ``force`` (2,) N and ``moment`` (N m, counter-clockwise) applied by the support to the beam, and the same
    at the tip for a guided or pinned tip.  ``log``: one :class:`fem.path.StepRecord` per step;
    ``events``: tangent-determinant sign changes (limit points, bifurcations); ``notes``: switches of method.
    ``warnings``: results outside the model's range of validity (:func:`validity_warnings`), one sentence each.
    ``errors``: with ``solve(..., error_estimate=True)``, the estimated error of the final state from a solve on
    twice the elements (``tip_displacement`` relative to L, ``tip_rotation`` and ``chord_rotation`` in rad); else
    empty.
    """

    chord_strain: float
    chord_rotation: float
    tip_rotation: float
    tip_displacement: np.ndarray
    reactions: dict
    states: tuple
    log: tuple
    events: tuple
    notes: tuple
    loads: dict
    seta: object = field(repr=False)
    warnings: tuple = ()
    errors: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """JSON-ready summary (the ``seta solve --json`` object)."""
        return {
            "chord_strain": self.chord_strain,
            "chord_rotation": self.chord_rotation,
            "tip_rotation": self.tip_rotation,
            "tip_displacement": [float(x) for x in self.tip_displacement],
            "loads": self.loads,
            "reactions": {k: {kk: (vv.tolist() if isinstance(vv, np.ndarray) else vv) for kk, vv in v.items()}
                          for k, v in self.reactions.items()},
            "steps": [
                {"step": r.step, "load_factor": r.load_factor, "iterations": r.iterations, "residual": r.residual,
                 "det_sign": r.det_sign, "method": r.method}
                for r in self.log
            ],
            "events": [{"kind": e.kind, "load_factor": e.load_factor, "between": list(e.between)} for e in self.events],
            "notes": list(self.notes),
            "warnings": list(self.warnings),
            "error_estimate": dict(self.errors),
        }

    def write_vtk(self, directory, *, pad_width: float | None = None) -> str:
        """The ParaView series of the path in ``directory`` (:mod:`fem.vtk`); returns the ``.pvd`` path.

        ``pad_width`` (m): of the drawn pad (default ``fem.Contact()``'s)."""
        from .vtk import write_series

        return write_series(self.states, self.seta, directory, pad_width=pad_width, loads=self.loads)

    def plot(self, path, *, steps=None) -> str:
        """Off-screen PNG of the deformed shapes (pyvista; matplotlib if rendering fails); returns the path."""
        from .vtk import plot_states

        return plot_states(self.states, path, steps=steps)


#: largest extreme-fibre strain |eps| + |kappa - kappa0| h/2 the model is meant for: the section law is linear in
#: the Reissner strains with the reference section's area and shear correction, a small-strain idealisation
STRAIN_LIMIT = 0.05
#: largest change of the section rotation within one element (rad) before the mesh is said not to resolve the
#: deformed shape (a 58-turn tip-moment coil on the default mesh was 1.4 % of L off in tip position). Measured on a
#: 3-turn coil of the default seta, P2: up to 8.1 / 3.3 / 1.8 / 0.92 / 0.46 rad per element gave tip errors of
#: 8e-2 / 9e-4 / 4e-5 / 2.3e-6 / 1.4e-7 L
ROTATION_PER_ELEMENT = 1.0


def validity_warnings(model: BeamModel, state: State) -> list:
    """Sentences for a state outside the model's range: strain beyond :data:`STRAIN_LIMIT`, rotation per element
    beyond :data:`ROTATION_PER_ELEMENT` (with the number of turns)."""
    out = []
    EI = model.seta.EI(state.s)
    fibre = np.abs(state.axial_strain) + np.abs(state.bending_moment / EI) * 0.5 * state.thickness
    shear = np.abs(state.shear_strain)
    worst = float(max(fibre.max(), shear.max()))
    if not math.isfinite(worst) or worst > STRAIN_LIMIT:
        i = int(np.argmax(np.maximum(fibre, shear)))
        out.append(f"strain {worst:.3g} at s = {state.s[i]:.4g} m (extreme fibre or shear) is beyond the model's "
                   f"small-strain range ({STRAIN_LIMIT:g}): the linear section law does not hold there")
    rot = state.rotation[::model.order]  # at the mesh vertices
    per = np.abs(np.diff(rot))
    if per.size and float(per.max()) > ROTATION_PER_ELEMENT:
        turns = float(np.ptp(state.rotation)) / (2.0 * math.pi)
        out.append(f"the section rotates by up to {per.max():.3g} rad within one element ({turns:.3g} turns along "
                   f"the seta, {model.n_elements} P{model.order} elements): the mesh does not resolve the shape "
                   f"(more than {ROTATION_PER_ELEMENT:g} rad per element); refine n_elements")
    return out


#: chord length / L0 below which the chord direction is not defined
CHORD_VANISHES = 1e-6


def solve(seta, tension: float = 0.0, shear: float = 0.0, moment: float = 0.0, *, steps: int = 10,
          tip: str = "free", tip_displacement=None, order: int = 2, n_elements: int | None = None,
          method: str = "auto", settings: Settings = Settings(), max_steps: int = 2000,
          allow_unstable: bool = False, error_estimate: bool = False) -> Solution:
    """Equilibrium of the root-clamped seta under dead tip loads, by load stepping from zero.

    Parameters
    ----------
    seta : Seta or BeamSpec
    tension, shear : float
        Tip force along the chord (``T > 0`` stretches) and perpendicular to it (``P > 0`` raises), N.
    moment : float
        Tip moment, N m, ``M > 0`` raises (clockwise in the seta frame).
    steps : int
        Initial number of load steps (adaptive: halved on failure, grown back after fast convergence).
    tip : {"free", "guided", "pinned"}
        Free; guided (tip rotation held, the pad parallel to the surface); pinned (tip position held).
    tip_displacement : (2,) array or None
        Prescribed tip displacement (m, seta frame) reached at the last step, instead of a tip force
        (``tension`` and ``shear`` must then be 0); the tip force is then a reaction.
    order, n_elements : int
        Element order and count (``None``: the default for the order).
    method : {"auto", "load", "arc"}
        Load control, arc-length, or load control with an arc-length fall-back at a limit point.
    allow_unstable : bool
        Return a final state whose tangent determinant has the other sign than the unloaded one (an unstable
        equilibrium past a bifurcation or limit point), with a warning; by default that is an error.
    error_estimate : bool
        Also solve on twice the elements and report the estimated error of the final tip displacement (relative to
        L), tip rotation and chord rotation (rad) in ``Solution.errors`` (:func:`_solution_errors`; about 3x the
        cost).

    Raises
    ------
    ValueError
        Bad input (names the parameter).
    fem.errors.ConvergenceError
        The path could not be followed to the full load (carries the load factor reached).
    fem.errors.UnstableError
        The final state is unstable and ``allow_unstable`` is False (carries the load factor of the first
        determinant sign change).
    """
    if tip not in TIPS:
        raise ValueError(f"tip = {tip!r}: must be one of {TIPS}")
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 1:
        raise ValueError(f"steps = {steps!r}: must be an integer >= 1")
    if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or max_steps < 1:
        raise ValueError(f"max_steps = {max_steps!r}: must be an integer >= 1")
    for name, v in (("tension", tension), ("shear", shear), ("moment", moment)):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not math.isfinite(v):
            raise ValueError(f"{name} = {v!r}: must be a finite number")
    # a load on a held degree of freedom would only become a reaction: refuse it rather than drop it
    if tip == "pinned" and (tension or shear):
        raise ValueError(f"tension = {tension!r}, shear = {shear!r} with tip = 'pinned': the tip position is "
                         "held, so a tip force would do nothing; use 0 (the tip force is the reaction)")
    if tip == "guided" and moment:
        raise ValueError(f"moment = {moment!r} with tip = 'guided': the tip rotation is held, so a tip moment "
                         "would do nothing; use 0 (the pad moment is the reaction)")
    model = make_model(seta, order, n_elements)
    root, tipd = root_dofs(model), model.vertex_dofs(seta.length)
    fixed = [root]
    g = np.zeros(model.n)
    if tip == "guided":
        fixed.append(tipd[2:])
    elif tip == "pinned":
        fixed.append(tipd[:2])
    if tip_displacement is not None:
        td = np.asarray(tip_displacement, dtype=float)
        if td.shape != (2,) or not np.all(np.isfinite(td)):
            raise ValueError(f"tip_displacement = {tip_displacement!r}: must be 2 finite numbers (m)")
        if tension or shear or tip == "pinned":
            raise ValueError("tip_displacement: give either a tip displacement or tip forces (tension/shear), "
                             "and not with tip = 'pinned'")
        fixed.append(tipd[:2])
        g[tipd[0]], g[tipd[1]] = td / model.L
    F = tip_load_vector(model, seta, tension, shear, moment)
    problem = Problem(model, np.concatenate(fixed), F, g, settings=settings)
    path = follow(problem, 1.0, steps=steps, method=method, max_steps=max_steps)
    states = tuple(_state(model, seta, U, lam) for U, lam in zip(path.U, path.lam))
    # chord rotation unwrapped along the path; undefined once the chord has (nearly) vanished
    kins = [tip_kinematics(model, seta, U) for U in path.U]
    th = np.array([k["chord_angle"] for k in kins])
    chord = np.array([k["chord_length"] for k in kins]) / seta.chord_length
    dth = np.unwrap(th) - seta.chord_angle
    kin = kins[-1]
    reactions = _reactions(model, problem, path.U[-1], root, tipd, tip, tip_displacement is not None)
    notes = list(path.notes)
    rotation = float(dth[-1])
    if chord[-1] < CHORD_VANISHES:
        notes.append(f"the chord has shrunk to {chord[-1]:.2e} L0 (the tip is back at the root): its direction, "
                     "and so chord_rotation, is undefined (NaN)")
        rotation = math.nan
    elif np.any(chord < CHORD_VANISHES):
        notes.append("the chord vanished along the path (the tip passed through the root): chord_rotation is "
                     "continued across that point by unwrapping, which is a convention, not a measurement")
    warnings = validity_warnings(model, states[-1])
    if path.log[-1].det_sign != path.log[0].det_sign:
        first = path.events[0] if path.events else None
        where = (f"the tangent determinant changed sign near load factor {first.load_factor:.6g} ({first.kind})"
                 if first else "the tangent determinant changed sign")
        if not allow_unstable:
            from .errors import UnstableError

            raise UnstableError(f"the final state is unstable: {where}; pass allow_unstable=True for the state on "
                                "the unstable branch", first.load_factor if first else path.lam[-1])
        warnings.insert(0, f"the final state is unstable (an equilibrium a small disturbance leaves): {where}")
    errors = {}
    if error_estimate:
        fine = solve(seta, tension, shear, moment, steps=steps, tip=tip, tip_displacement=tip_displacement,
                     order=order, n_elements=2 * model.n_elements, method=method, settings=settings,
                     max_steps=max_steps, allow_unstable=allow_unstable)
        errors = _solution_errors(model, seta, kin, rotation, fine)
    return Solution(
        chord_strain=kin["chord_length"] / seta.chord_length - 1.0,
        chord_rotation=rotation,
        tip_rotation=kin["tip_rotation"],
        tip_displacement=kin["tip_displacement"],
        reactions=reactions,
        states=states,
        log=tuple(path.log),
        events=tuple(path.events),
        notes=tuple(notes),
        loads={"tension": float(tension), "shear": float(shear), "moment": float(moment), "tip": tip},
        seta=seta,
        warnings=tuple(warnings),
        errors=errors,
    )


def _solution_errors(model: BeamModel, seta, kin: dict, chord_rotation: float, fine: "Solution") -> dict:
    """Error of this (coarser) solution from its differences to the solve on twice the elements, Richardson's
    ``|d| q / (q - 1)`` with ``q = 2^(2 order - 1)``: one order below the elements' ``h^(2 order)`` (a real seta under
    T, P, M converged at 2^3.3 per halving on P2 x 8, where the plain difference fell 10 % short of the error)."""
    q = 2.0 ** (2 * model.order - 1)
    f = q / (q - 1.0)
    return {
        "tip_displacement": f * float(np.linalg.norm(kin["tip_displacement"] - fine.tip_displacement) / seta.length),
        "tip_rotation": f * abs(kin["tip_rotation"] - fine.tip_rotation),
        "chord_rotation": f * abs(chord_rotation - fine.chord_rotation),
        "n_elements_compared": int(2 * model.n_elements),
    }


def _reactions(model: BeamModel, problem: Problem, U, root, tipd, tip, prescribed) -> dict:
    """Support reactions on the beam from the residual at the held dofs (SI)."""
    R = model.internal_force(U) - problem.F
    out = {"root": {"force": R[root[:2]] * model.F0, "moment": float(R[root[2]] * model.M0)}}
    if tip in ("guided", "pinned") or prescribed:
        t = {}
        if tip == "pinned" or prescribed:
            t["force"] = R[tipd[:2]] * model.F0
        if tip == "guided":
            t["moment"] = float(R[tipd[2]] * model.M0)
        out["tip"] = t
    return out


def _state(model: BeamModel, seta, U: np.ndarray, lam: float) -> State:
    f = model.fields(U)
    L, F0, M0 = model.L, model.F0, model.M0
    s = model.s_out * L
    A, I, h = seta.area(s), seta.inertia(s), seta.thickness(s)
    N, V, M = f["axial_force"] * F0, f["shear_force"] * F0, f["bending_moment"] * M0
    pos = f["position"] * L
    return State(
        load_factor=float(lam), s=s, position=pos, displacement=pos - model.r0_out * L,
        rotation=f["rotation"], axial_force=N, shear_force=V, bending_moment=M,
        curvature=seta.curvature(s) + f["curvature_change"] / L,
        axial_strain=f["axial_strain"], shear_strain=f["shear_strain"],
        fibre_stress_top=N / A - M * 0.5 * h / I, fibre_stress_bottom=N / A + M * 0.5 * h / I,
        thickness=h, section_angle=seta.tangent_angle(s) + f["rotation"],
    )
