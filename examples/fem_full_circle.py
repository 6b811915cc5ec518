"""A tip moment ``M L / EI = 2 pi`` rolls a straight cantilever into a full circle: the tip returns to the root.

Exact: under a pure end moment the axial and shear forces vanish, the curvature is ``M/EI`` everywhere,
so the centreline is a circle of circumference L (e.g. Mattiasson 1981; Simo & Vu-Quoc 1986, Sec. 7).
``err``: distance tip -> root after the full load, divided by L (P2, 16 elements, 8 load steps).
"""
import math

import numpy as np

from fem import Seta, solve
from fem.beamspec import BeamSpec


def full_circle(order: int = 2, n_elements: int = 16, steps: int = 8):
    geom = Seta(shape="straight", length=1.0, chord_angle=0.0, diameter=0.01, modulus=1.0)
    spec = BeamSpec(geom, EI_=1.0, EA_=1e4, GA_=1e4)
    return solve(spec, moment=2.0 * math.pi, steps=steps, order=order, n_elements=n_elements)


solution = full_circle()
_tip = solution.states[-1].position[:, -1]
_root = solution.states[-1].position[:, 0]
err = float(np.linalg.norm(_tip - _root))
rotation_err = abs(solution.tip_rotation - 2.0 * math.pi)

if __name__ == "__main__":
    from _output import parser, run

    args = parser("fem_full_circle", __doc__.splitlines()[0]).parse_args()
    print("tip-root distance / L", err, "tip rotation - 2 pi", rotation_err)
    args.out.mkdir(parents=True, exist_ok=True)
    print(f"wrote {run('examples/fem_full_circle.py', solution.plot, args.out / 'fem_full_circle.png')}")
