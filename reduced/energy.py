"""Energy maps (thesis Fig. 3.7): stored elastic energy over a grid of tip loads, with the stuck mask
and the root displacements whose contours show paths of zero work by ``f_t`` (constant ``u_t``) or by
``f_n`` (constant ``u_n``)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class EnergyMap:
    """Fields on the grid ``f_n`` (rows) x ``f_t`` (columns); every 2-D array has shape ``(len(f_n), len(f_t))``.

    Attributes
    ----------
    f_t, f_n : 1-D grid axes
    energy : stored energy, units of ``sigma_ad w b L0`` (NaN where no admissible equilibrium)
    stuck : pad stuck
    u_t, u_n : root displacements, units of ``L0``
    dtheta : chord rotation, rad
    stable : state stable
    snapped : radial loading to the point passed a fold
    """

    f_t: np.ndarray
    f_n: np.ndarray
    energy: np.ndarray
    stuck: np.ndarray
    u_t: np.ndarray
    u_n: np.ndarray
    dtheta: np.ndarray
    stable: np.ndarray
    snapped: np.ndarray


def energy_map(model, f_t, f_n) -> EnergyMap:
    """Evaluate ``model.equilibrium`` on the grid spanned by the 1-D arrays ``f_t`` and ``f_n``."""
    f_t = np.asarray(f_t, dtype=float)
    f_n = np.asarray(f_n, dtype=float)
    for name, a in (("f_t", f_t), ("f_n", f_n)):
        if a.ndim != 1 or a.size < 2:
            raise ValueError(f"{name}: expected a 1-D grid axis with >= 2 values, got shape {a.shape}")
    e = model.equilibrium(f_t[None, :], f_n[:, None])
    return EnergyMap(f_t, f_n, e.energy, e.stuck, e.u_t, e.u_n, e.dtheta, e.stable, e.snapped)
