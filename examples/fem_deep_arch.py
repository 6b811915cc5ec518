"""DaDeppo & Schmidt (1975) deep circular arch: 215 deg, clamped at one end, hinged at the other, crown point load.

Reference: D. A. DaDeppo and R. Schmidt, "Instability of clamped-hinged circular arches subjected to a point
load", J. Appl. Mech. 42 (1975) 894-896: limit load ``P R^2 / EI = 8.97`` for the inextensible arch (issue 3,
item 5, quotes the same value).  The beam here is almost inextensible and shear-rigid (``EA R^2/EI = GA R^2/EI =
1e7``).  The limit point is reached by Riks arc-length path following, past it the load falls (snap-through,
then snap-back on the way down); the example also checks that the reactions balance the load.

``err``: relative difference of the computed limit load from 8.97 (the literature's own rounding and its
inextensible model leave a few 1e-3; the test allows 1 %).
"""
import math

import numpy as np

from fem import Seta
from fem.beam import BeamModel
from fem.beamspec import BeamSpec
from fem.path import Problem, follow

REFERENCE = 8.97  # P R^2 / EI, DaDeppo & Schmidt 1975
ANGLE = math.radians(215.0)


def arch_problem(n_elements: int = 40, order: int = 2):
    """The arch (R = 1, EI = 1) as a path-following problem: crown load -1 (internal units EI / L^2)."""
    R = 1.0
    L = R * ANGLE
    # chord along the surface (theta0 = 0): root at (-L0, 0), the arch rises from the root and lands at the origin
    geom = Seta(shape="arc", length=L, chord_angle=0.0, arc_angle=ANGLE, diameter=0.01, modulus=1.0)
    spec = BeamSpec(geom, EI_=1.0, EA_=1e7, GA_=1e7)
    model = BeamModel(spec, order=order, n_elements=n_elements)
    F = np.zeros(model.n)
    F[model.vertex_dofs(0.5 * L)[1]] = -1.0  # downward at the crown (n_elements even: a vertex there)
    fixed = np.concatenate([model.vertex_dofs(0.0), model.vertex_dofs(L)[:2]])  # clamped root, pinned tip
    return model, Problem(model, fixed, F)


def arch_path(n_elements: int = 40, order: int = 2, stop_fraction: float = 0.6):
    """Follow the path past the limit point; return (P R^2/EI along the path, crown deflection / R, result, model,
    problem)."""
    model, problem = arch_problem(n_elements, order)
    crown = model.vertex_dofs(0.5 * model.L)
    to_PR2 = model.F0  # P R^2 / EI per unit load factor (R = 1, EI = 1)
    peak = [0.0]

    def stop(lam, U):
        peak[0] = max(peak[0], lam)
        return lam < stop_fraction * peak[0]

    res = follow(problem, None, steps=20, method="arc", arc_length=0.05, stop=stop, max_steps=600)
    lam = np.array(res.lam) * to_PR2
    w = np.array([-U[crown[1]] for U in res.U]) * model.L
    return lam, w, res, model, problem


lam, crown_deflection, result, model, problem = arch_path()
limits = [e for e in result.events if e.kind == "limit point"]
limit_load = limits[0].load_factor * model.F0 if limits else float("nan")
err = abs(limit_load / REFERENCE - 1.0)
# reactions balance the applied load at the last state: the two vertical support reactions carry P
_R = model.internal_force(result.U[-1]) - result.lam[-1] * problem.F
_vertical = _R[model.vertex_dofs(0.0)[1]] + _R[model.vertex_dofs(model.L)[1]]
balance = abs(_vertical - result.lam[-1]) / result.lam[-1]

if __name__ == "__main__":
    import matplotlib.pyplot as plt
    from _output import parser, run

    args = parser("fem_deep_arch", "Deep circular arch: limit load against DaDeppo & Schmidt (1975)").parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    print(f"limit load P R^2/EI = {limit_load:.5f} (DaDeppo & Schmidt 1975: {REFERENCE}), rel. diff {err:.2e}")
    plt.plot(crown_deflection, lam, ".-")
    plt.xlabel("crown deflection / R")
    plt.ylabel("P R^2 / EI")
    run("examples/fem_deep_arch.py", plt.savefig, args.out / "fem_deep_arch.png", dpi=120)
    print(f"wrote {args.out / 'fem_deep_arch.png'}")
