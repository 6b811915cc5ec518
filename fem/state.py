"""The fields along the seta at one converged load step (:class:`State`), as :func:`fem.solve` returns them.

In a module of its own, without the solver: a cached run that reads states back (the deformed shapes of
``seta run``) needs the class, not the assembly and path-following code of :mod:`fem.solver`, which re-exports it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class State:
    """Fields along the arc length at one converged load step (SI units, shapes (n,) or (2, n)).

    ``rotation`` is the section rotation, counter-clockwise (rad); ``bending_moment`` ``M = EI (curvature -
    reference curvature)`` counter-clockwise; ``curvature`` the current one (1/m); ``fibre_stress_top`` /
    ``_bottom`` the extreme-fibre axial stress on the ``+n`` / ``-n`` side, ``N/A -/+ M (h/2)/I`` (Pa).
    """

    load_factor: float
    s: np.ndarray
    position: np.ndarray
    displacement: np.ndarray
    rotation: np.ndarray
    axial_force: np.ndarray
    shear_force: np.ndarray
    bending_moment: np.ndarray
    curvature: np.ndarray
    axial_strain: np.ndarray
    shear_strain: np.ndarray
    fibre_stress_top: np.ndarray
    fibre_stress_bottom: np.ndarray
    thickness: np.ndarray
    section_angle: np.ndarray
