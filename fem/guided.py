"""The guided seta along a proportional load path, state by state: :func:`guided_path`.

The root is clamped and the tip guided (its rotation held, the pad parallel to the surface); dead tip loads grow
proportionally from zero by the load control of :mod:`fem.path`. Each converged state records what the reduced
models are built from: the pad moment (the reaction at the held tip rotation, from the residual — nodally exact,
unlike the bending moment of the field at the tip) and the tip displacement.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .clamped import make_model, root_dofs, tip_load_vector
from .path import Problem, Settings, follow


@lru_cache(maxsize=8)
def _model(seta, order: int, n_elements: int | None):
    """The beam model of a seta, built once for the many paths a calibration follows (bases and index maps are the
    cost of a model; a path only reads it)."""
    return make_model(seta, order, n_elements)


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
                n_elements: int | None = None, settings: Settings = Settings()) -> GuidedPath:
    """Follow the guided seta from zero to the tip loads ``tension`` (N, along the chord) and ``shear`` (N, raising
    the seta) in ``steps`` load steps (halved by the path control where needed).

    Raises
    ------
    fem.ConvergenceError
        The path could not be followed to the full load (carries the load factor reached).
    """
    model = _model(seta, order, n_elements)
    tipd = model.vertex_dofs(seta.length)
    problem = Problem(model, np.concatenate([root_dofs(model), tipd[2:]]),
                      tip_load_vector(model, seta, tension, shear, 0.0), settings=settings)
    path = follow(problem, 1.0, steps=steps, method="load")
    lam = np.array(path.lam, dtype=float)
    moment = np.array([(model.internal_force(U) - s * problem.F)[tipd[2]] for U, s in zip(path.U, lam)]) * model.M0
    disp = np.array([[U[tipd[0]], U[tipd[1]]] for U in path.U]) * model.L
    signs = np.array([r.det_sign for r in path.log], dtype=int)
    return GuidedPath(lam, moment, disp, signs, tuple(path.events))
