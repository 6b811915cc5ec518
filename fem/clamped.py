"""The root-clamped seta on the beam model: its discretisation (:func:`make_model`, :data:`DEFAULT_ELEMENTS`),
dead chord-frame tip loads, the root dofs, tip kinematics and reactions (docs/model.md sign conventions).

Chord frame: ``e_c = (cos theta0, -sin theta0)`` points from root to tip (tension ``T > 0`` stretches the
chord), ``e_p = (-sin theta0, -cos theta0)`` is the tip force ``P > 0`` that raises the seta (increases the
chord angle theta), and the seta-positive moment ``M > 0`` is clockwise (it also raises a straight seta).
The model's rotation ``phi`` is counter-clockwise, so the seta-sense tip rotation is ``-phi``.
"""
from __future__ import annotations

import numpy as np

from .beam import BeamModel, chord_angle_of
from .seta import chord_frame

#: default elements per order: about 1e-8 relative on the tapered default seta's stiffnesses (P1: ~6e-6;
#: bench/bench_fem_error_time.py measures the error of every order and mesh)
DEFAULT_ELEMENTS = {1: 1000, 2: 128, 3: 24, 4: 12}


def default_elements(order: int) -> int:
    return DEFAULT_ELEMENTS.get(order, 8)


def make_model(seta, order: int = 2, n_elements: int | None = None, nodes=None) -> BeamModel:
    return BeamModel(seta, order=order, n_elements=default_elements(order) if n_elements is None else n_elements,
                     nodes=nodes)


def graded_nodes(seta, n_elements: int, samples: int = 257) -> np.ndarray:
    """Mesh vertices (m), (n_elements + 1,), that equidistribute how fast the section and the shape change.

    The monitor is ``1/L + |d ln EI/ds| / 4 + |d ln EA/ds| / 2 + |d psi0/ds| / (2 pi)``: the first term keeps a
    uniform share, the next two are ``|d ln d/ds|`` for a solid section (``EI ~ d^4``, ``EA ~ d^2``), so a taper
    gets elements in proportion to the diameter near the tip (geometric toward a sharp one), the last one counts
    turns.  A uniform straight beam gets a uniform mesh.  Measured on the tapered default arc, taper 1 -> 0.001
    (P3): the stiffnesses converge as h^6 on these meshes from 8 elements on, against 4 orders of magnitude
    slower on uniform ones at taper 0.001 (29 x the stiffness at 32 uniform elements, 3e-5 graded).
    """
    L = float(seta.length)
    s = np.linspace(0.0, L, samples)
    # the monitor's integral over each sampling interval, from the differences of the logarithms
    dM = (np.diff(s) / L + 0.25 * np.abs(np.diff(np.log(seta.EI(s)))) + 0.5 * np.abs(np.diff(np.log(seta.EA(s))))
          + np.abs(np.diff(seta.tangent_angle(s))) / (2.0 * np.pi))
    M = np.concatenate([[0.0], np.cumsum(dM)])
    x = np.interp(np.linspace(0.0, M[-1], int(n_elements) + 1), M, s)
    x[0], x[-1] = 0.0, L
    return x


def tip_load_vector(model: BeamModel, seta, tension: float, shear: float, moment: float) -> np.ndarray:
    """Global load vector (internal units) of dead chord-frame tip loads ``T, P`` (N) and ``M`` (N m, clockwise)."""
    e_c, e_p = chord_frame(seta)
    F = (tension * e_c + shear * e_p) / model.F0
    f = np.zeros(model.n)
    d = model.vertex_dofs(seta.length)
    f[d[0]], f[d[1]], f[d[2]] = F[0], F[1], -moment / model.M0
    return f


def root_dofs(model: BeamModel) -> np.ndarray:
    """The three dofs (u, v, phi) of the root vertex, s = 0."""
    return model.vertex_dofs(0.0)


def tip_kinematics(model: BeamModel, seta, U: np.ndarray) -> dict:
    """Tip displacement (2,) m, seta-sense tip rotation (rad), chord angle (rad) and chord length (m)."""
    d = model.vertex_dofs(seta.length)
    L = model.L
    u = np.array([U[d[0]], U[d[1]]]) * L
    r0 = seta.position(np.array([0.0, seta.length]))
    root, tip = r0[:, 0], r0[:, 1] + u
    return {
        "tip_displacement": u,
        "tip_rotation": -float(U[d[2]]),
        "chord_angle": chord_angle_of(root, tip),
        "chord_length": float(np.linalg.norm(root - tip)),
    }


def band_row_dot(model: BeamModel, ab: np.ndarray, i: int, x: np.ndarray) -> float:
    """Row ``i`` of the (unconstrained) banded matrix times ``x``."""
    kl, ku, n = model.kl, model.ku, model.n
    j = np.arange(max(0, i - kl), min(n, i + ku + 1))
    return float(ab[kl + ku + i - j, j] @ x[j])

