"""The tip-loaded elastica: a straight cantilever under a dead tip force perpendicular to it.

Reference: the inextensible closed form of Bisshopp & Drucker (Q. Appl. Math. 3 (1945) 272), elliptic
integrals evaluated by :func:`fem.reference.elastica_tip_load`; Mattiasson (Int. J. Numer. Meth. Eng. 17
(1981) 145, Table 1) prints the same numbers to 5 digits (``MATTIASSON`` below, for the printed digits).
The FE beam is made nearly inextensible and shear-rigid (``EA L^2/EI = GA L^2/EI = 1e8``: the extension
changes the tip by ~P/EA = 1e-7 L at most), so the closed form applies to about 1e-7.

``err``: the largest relative error of the tip displacements and rotation over ``P L^2/EI = 1, 2, 5, 10``.
"""
import numpy as np

from fem import Seta, solve
from fem.beamspec import BeamSpec
from fem.reference import elastica_tip_load

LOADS = (1.0, 2.0, 5.0, 10.0)
# Mattiasson 1981, Table 1: P L^2/EI -> (u/L, v/L, tip angle in rad), 5 printed digits
MATTIASSON = {1.0: (0.05643, 0.30172, 0.46135), 2.0: (0.16064, 0.49346, 0.78175),
              5.0: (0.38763, 0.71379, 1.21537), 10.0: (0.55500, 0.81061, 1.43029)}


def elastica(alpha: float, order: int = 3, n_elements: int = 16, stiff: float = 1e8, steps: int = 2):
    """FE tip (u/L, v/L, tip rotation) of the cantilever at ``alpha = P L^2 / EI`` (unit L and EI)."""
    geom = Seta(shape="straight", length=1.0, chord_angle=0.0, diameter=0.01, modulus=1.0)
    spec = BeamSpec(geom, EI_=1.0, EA_=stiff, GA_=stiff)
    # chord angle 0: the "raising" force e_p = (0, -1) is perpendicular to the beam; tip rotation is clockwise
    sol = solve(spec, shear=alpha, steps=steps, order=order, n_elements=n_elements)
    return -sol.tip_displacement[0], -sol.tip_displacement[1], sol.tip_rotation


def errors(order: int = 3, n_elements: int = 16) -> np.ndarray:
    out = []
    for a in LOADS:
        fe = np.array(elastica(a, order, n_elements))
        ref = np.array(elastica_tip_load(a))
        out.append(np.abs(fe - ref) / np.abs(ref))
    return np.array(out)


err = float(errors().max())

if __name__ == "__main__":
    for a in LOADS:
        print(a, elastica(a), elastica_tip_load(a), MATTIASSON[a])
    print("max relative error", err)
