"""Inverse design (the thesis left it open): the geometry, within bounds, that reaches target reduced parameters.

A scene asks for it with::

    [design]
    objective = "targets"          # or "robustness" (maximise the two-spring region's robustness)
    tolerance = 0.01               # feasible iff every |achieved / target - 1| <= tolerance
    max_detach_energy = 0.01       # "robustness" only: keep a low-energy detachment path (see below)
    low_force = 0.5                # ... among the boundary loads with |f| <= low_force
    starts = 4                     # multi-start: number of starting points
    [design.targets]               # any of eta, k_c, k_g, k_t (dimensionless, > 0)
    eta = 0.1
    k_c = 0.0375
    [design.bounds]                # any of calibration.parameters.PARAMETERS: [low, high]
    taper = [0.05, 1.0]
    modulus = [0.5e9, 5e9]

"targets" solves the bounded nonlinear least-squares problem ``min sum_i log(achieved_i / target_i)^2`` over
the bounded parameters (scaled to [0, 1], logarithmically where a bound spans more than a factor 10), from
``starts`` points of a Halton sequence; the best solution is reported with its error, the bounds it presses
against and whether the targets are feasible. Each evaluation is one linear FE calibration (the scene's mesh).

"robustness" maximises the radius of the largest circle in the calibrated two-spring region (Fig. 3.2b) by L-BFGS-B
from each start. With ``max_detach_energy`` it keeps a low-energy detachment path (thesis Sec. 3.4, Fig. 3.7, "Case
2": the gecko walking needs a low-force, low-energy way to unstick): the *detachment energy* is the least stored
energy ``U / (sigma_ad w b L0)`` over the region's boundary loads with ``|f| <= low_force`` (our reading of the
thesis, which gives no formula), and designs above the limit are penalised by ``10 (U / U_max - 1)``; the result
says whether the limit holds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from common import validate
from fem.errors import ConvergenceError

from .calibrate import BUDGET_MODEL
from .parameters import PARAMETERS, changed

TARGETS = ("eta", "k_c", "k_g", "k_t")
OBJECTIVES = ("targets", "robustness")


@dataclass(frozen=True)
class DesignSpec:
    """Parsed ``[design]``: objective, targets ``{name: value}``, bounds ``{name: (lo, hi)}``, tolerance, starts."""

    objective: str
    targets: dict
    bounds: dict
    tolerance: float = 0.01
    starts: int = 4
    max_detach_energy: float | None = None
    low_force: float = 0.5

    def __post_init__(self):
        validate.one_of("objective", self.objective, OBJECTIVES)
        if not self.bounds:
            raise validate.expected("bounds", f"at least one parameter to design, from {', '.join(PARAMETERS)}",
                                    self.bounds)
        for k, (lo, hi) in self.bounds.items():
            validate.one_of("bounds: parameter", k, PARAMETERS)
            a, b = PARAMETERS[k].bounds
            if not (a <= lo < hi <= b):
                raise validate.expected(f"bounds: {k}", f"[low, high] with {a:g} <= low < high <= {b:g}", [lo, hi])
        for k, v in self.targets.items():
            validate.one_of("targets: target", k, TARGETS)
            validate.positive(f"targets: {k}", v)
        if self.objective == "targets" and not self.targets:
            raise ValueError("objective = 'targets' needs a [design.targets] table")
        validate.number("tolerance", self.tolerance, 0.0, 1.0, lo_open=True, hi_open=True)
        validate.count("starts", self.starts, 1, 64)
        if self.max_detach_energy is not None:
            validate.positive("max_detach_energy", self.max_detach_energy)
            if self.objective != "robustness":
                raise ValueError(f"max_detach_energy: expected only with objective = 'robustness', got objective = "
                                 f"{self.objective!r}")
        validate.number("low_force", self.low_force, 0.0, 2.0, lo_open=True)


def design_spec(scene) -> DesignSpec:
    """Parse the scene's ``[design]`` table; errors name the key and the file."""
    from common.toml import check_keys, get_number, is_number

    t = scene.design
    where = f"{scene.source}: [design]"
    check_keys(t, {"objective", "targets", "bounds", "tolerance", "starts", "max_detach_energy", "low_force"}, where)
    objective = t.get("objective", "targets")
    targets, bounds = {}, {}
    for name, store in (("targets", targets), ("bounds", bounds)):
        sub = t.get(name, {})
        if not isinstance(sub, dict):
            raise validate.expected(f"{where}: key {name!r}", "a table", t.get(name))
        for k, v in sub.items():
            if name == "targets":
                store[k] = get_number(sub, k, f"{where}.targets")
            else:
                if not (isinstance(v, list) and len(v) == 2 and all(is_number(x) for x in v)):
                    raise validate.expected(f"{where}.bounds: key {k!r}", "[low, high]", v)
                store[k] = (float(v[0]), float(v[1]))
    if scene.contact is None:
        raise ValueError(f"{scene.source}: a design needs a [contact] table")
    try:
        spec = DesignSpec(objective=objective if isinstance(objective, str) else repr(objective), targets=targets,
                          bounds=bounds, tolerance=get_number(t, "tolerance", where, 0.01),
                          starts=get_number(t, "starts", where, 4, integer=True, lo=1, hi=64),
                          max_detach_energy=(get_number(t, "max_detach_energy", where) if "max_detach_energy" in t
                                             else None),
                          low_force=get_number(t, "low_force", where, 0.5))
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from exc
    for k, (lo, _) in bounds.items():
        changed(scene.seta, scene.contact, k, lo)  # a parameter the seta cannot take fails now
    return spec


@dataclass(frozen=True)
class DesignResult:
    """Outcome of :func:`design`: the parameters found, what they achieve, and how close to the targets.

    ``rel_errors``: ``achieved / target - 1`` per target; ``feasible``: all within the tolerance;
    ``active_bounds``: parameters at (within 1e-6 of) a bound; ``evaluations``: FE calibrations run."""

    parameters: dict
    achieved: dict
    targets: dict
    rel_errors: dict
    feasible: bool
    active_bounds: dict
    evaluations: int
    objective: str
    message: str
    history: tuple = field(default=(), repr=False)

    def as_dict(self) -> dict:
        return {"objective": self.objective, "parameters": self.parameters, "achieved": self.achieved,
                "targets": self.targets, "rel_errors": self.rel_errors, "feasible": self.feasible,
                "active_bounds": self.active_bounds, "evaluations": self.evaluations, "message": self.message,
                "model": BUDGET_MODEL}


class _Problem:
    """Maps the unit cube to parameter values and evaluates the calibration (counting evaluations)."""

    def __init__(self, scene, spec: DesignSpec, robustness: bool):
        self.scene, self.spec, self.robustness = scene, spec, robustness
        self.names = tuple(spec.bounds)
        lo = np.array([spec.bounds[n][0] for n in self.names])
        hi = np.array([spec.bounds[n][1] for n in self.names])
        self.log = (lo > 0) & (hi / np.where(lo > 0, lo, 1) > 10)
        self.lo = np.where(self.log, np.log(np.where(lo > 0, lo, 1)), lo)
        self.hi = np.where(self.log, np.log(np.where(hi > 0, hi, 1)), hi)
        self.evaluations = 0
        self.history: list = []
        self.points: list = []  # the unit-cube point of each history entry

    def values(self, u) -> dict:
        x = self.lo + np.clip(u, 0, 1) * (self.hi - self.lo)
        x[self.log] = np.exp(x[self.log])  # only the log-scaled ones: exp of a raw 1e9 would overflow
        return {n: float(v) for n, v in zip(self.names, x)}

    def evaluate(self, u) -> dict:
        from fem import stiffness

        from .calibrate import calibrate

        seta, contact = self.scene.seta, self.scene.contact
        p = self.values(u)
        for n, v in p.items():
            seta, contact = changed(seta, contact, n, v)
        self.evaluations += 1
        cal = calibrate(stiffness(seta, order=self.scene.fe.order, n_elements=self.scene.fe.elements), contact)
        out = {"eta": cal.eta, "k_c": cal.k_c, "k_g": cal.k_g, "k_t": cal.k_t, "lam": cal.lam, "beta_m": cal.beta_m}
        if self.robustness:
            model = cal.gecko()
            region = model.adhesion_region(n=self.scene.region_n, f_n_min=self.scene.f_n_min)
            out["area"], out["robustness"] = float(region.area), float(region.robustness)
            out["detach_energy"] = detach_energy(model, region, self.spec.low_force)
            out["closed"] = region.closed
        self.history.append((p, out))
        self.points.append(np.array(u, dtype=float))
        return out


def detach_energy(model, region, low_force: float) -> float:
    """Least stored energy ``U / (sigma_ad w b L0)`` over the region's boundary loads with ``|f| <= low_force``
    (``inf`` if there is none): the cost of the cheapest low-force detachment (module docstring)."""
    poly = region.polygon()[:-1]
    near = poly[np.hypot(poly[:, 0], poly[:, 1]) <= low_force]
    if near.size == 0:
        return math.inf
    u = model.equilibrium(near[:, 0], near[:, 1]).energy
    return float(np.nanmin(u)) if np.isfinite(u).any() else math.inf


def _halton(n: int, d: int) -> np.ndarray:
    """First ``n`` points of the ``d``-dimensional Halton sequence in [0, 1)^d (bases 2, 3, 5, ...), the first
    point replaced by the cube's centre."""
    primes = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29][:d]
    pts = np.empty((n, d))
    for j, b in enumerate(primes):
        for i in range(n):
            f, r, k = 1.0, 0.0, i + 1
            while k > 0:
                f /= b
                r += f * (k % b)
                k //= b
            pts[i, j] = r
    pts[0] = 0.5
    return pts


def _robust_cost(out: dict, spec: DesignSpec) -> float:
    """-robustness, plus the penalty ``10 (U / U_max - 1)`` where the detachment energy exceeds its limit;
    +1 for a region open at some ``0 <= f_n < 1`` (its robustness is not meaningful, ``AdhesionRegion.closed``)."""
    if not out["closed"]:
        return 1.0
    cost = -out["robustness"]
    if spec.max_detach_energy is not None:
        excess = out["detach_energy"] / spec.max_detach_energy - 1.0
        cost += 10.0 * min(max(excess, 0.0), 1e3)
    return cost


def design(scene, spec: DesignSpec | None = None) -> DesignResult:
    """Solve the inverse design of ``scene`` (its ``[design]`` table, or ``spec``).

    Raises
    ------
    ValueError
        Bad specification (naming the key), or every start failing to calibrate.
    """
    from scipy.optimize import least_squares, minimize

    spec = spec if spec is not None else design_spec(scene)
    robust = spec.objective == "robustness"
    prob = _Problem(scene, spec, robust)
    names = tuple(spec.targets)
    target = np.array([spec.targets[n] for n in names])

    def cost_of(out):
        return _robust_cost(out, spec) if robust else float(np.sum(np.log([out[n] for n in names] / target) ** 2))

    best, best_cost = None, math.inf
    failures = []
    for u0 in _halton(spec.starts, len(prob.names)):
        try:
            if robust:
                r = minimize(lambda u: _robust_cost(prob.evaluate(u), spec), u0, method="L-BFGS-B",
                             bounds=[(0, 1)] * len(u0), options={"maxiter": 60, "eps": 1e-4})
                cost = float(r.fun)
            else:
                r = least_squares(lambda u: np.log([prob.evaluate(u)[n] for n in names] / target), u0,
                                  bounds=(0, 1), method="trf", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=200)
                cost = float(2 * r.cost)
        except (ValueError, ConvergenceError) as exc:  # no two-spring equivalent, or the FE solve failed
            failures.append(f"{type(exc).__name__}: {exc}")
            continue
        if cost < best_cost:
            best, best_cost = r.x, cost
    if best is None:
        raise ValueError(f"design: every start failed to calibrate; first error: {failures[0]}")
    # the answer is the best point evaluated, not the optimiser's last iterate: a finite-difference probe or
    # an earlier iterate can be better than where the optimiser stopped
    costs = [cost_of(out) for _, out in prob.history]
    i_best = int(np.nanargmin(costs)) if np.isfinite(costs).any() else len(costs) - 1
    best = np.clip(prob.points[i_best], 0, 1)
    params, achieved = prob.history[i_best]
    rel = {n: achieved[n] / spec.targets[n] - 1.0 for n in names}
    if robust:
        # the penalty lands on the limit from above: accept it within the relative tolerance
        feasible = achieved["closed"] and (spec.max_detach_energy is None
                                           or achieved["detach_energy"] <= spec.max_detach_energy * (1 + spec.tolerance))
    else:
        feasible = all(abs(v) <= spec.tolerance for v in rel.values())
    active = {}
    for n, ub in zip(prob.names, np.clip(best, 0, 1)):
        if ub < 1e-6:
            active[n] = "low"
        elif ub > 1 - 1e-6:
            active[n] = "high"
    if robust:
        msg = f"maximum robustness {achieved['robustness']:.6g} found (local optimiser, {spec.starts} starts)"
        if not achieved["closed"]:
            msg = "no design with a closed adhesion region found within the bounds"
        if spec.max_detach_energy is not None:
            msg += (f"; detachment energy {achieved['detach_energy']:.4g} "
                    f"{'within' if feasible else 'EXCEEDS'} the limit {spec.max_detach_energy:.4g}")
    elif feasible:
        msg = f"targets reached within {spec.tolerance:g} relative"
    else:
        worst = max(rel, key=lambda n: abs(rel[n]))
        msg = (f"targets NOT feasible within the bounds: closest point misses {worst} by {rel[worst]:+.3%}"
               + (f"; pressing against {active}" if active else ""))
    return DesignResult(parameters=params, achieved=achieved, targets=dict(spec.targets), rel_errors=rel,
                        feasible=feasible, active_bounds=active, evaluations=prob.evaluations,
                        objective=spec.objective, message=msg, history=tuple(prob.history))


def design_from_scene(scene) -> DesignResult:
    """:func:`design` of a scene that has a ``[design]`` table."""
    if scene.design is None:
        raise ValueError(f"{scene.source}: no [design] table")
    return design(scene)
