"""The equilibrium state of a seta under given tip loads: the result type shared by every model."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Equilibrium:
    """State of the seta at loads ``(f_t, f_n)``; every array has the broadcast shape of the loads.

    Attributes
    ----------
    f_t, f_n : the loads (dimensionless, docs/model.md)
    dtheta : chord rotation, rad, positive when the seta rises (NaN where no admissible equilibrium)
    eps : chord strain
    m_c, m_g : contact (pad) and root moments, in units of ``L0 sigma_ad w b``
    energy : stored elastic energy, in units of ``sigma_ad w b L0``
    u_t, u_n : root displacements conjugate to ``f_t, f_n``, in units of ``L0``
    stuck : the contact criterion ``f_n + 6 lam |m_c| <= 1`` holds (and ``f_n < 1``)
    stable : the state is a strict minimum of the potential (``dR/d dtheta > 0``)
    admissible : an equilibrium with chord angle in ``(0, pi)`` exists on the branch from zero load
    snapped : radial loading from zero to this load passed a fold (a snap-through)
    snap_load : load factor ``s`` of the first fold on the radial path (NaN if none)
    snap_from, snap_to : chord rotation before and after that snap, rad (NaN if none)
    bifurcated : the load lies along the chord (to round-off) beyond the buckling load of the straight seta:
        it buckled, and to the side the round-off chose (``dtheta > 0`` for an exactly aligned load)
    """

    f_t: np.ndarray
    f_n: np.ndarray
    dtheta: np.ndarray
    eps: np.ndarray
    m_c: np.ndarray
    m_g: np.ndarray
    energy: np.ndarray
    u_t: np.ndarray
    u_n: np.ndarray
    stuck: np.ndarray
    stable: np.ndarray
    admissible: np.ndarray
    snapped: np.ndarray
    snap_load: np.ndarray
    snap_from: np.ndarray
    snap_to: np.ndarray
    bifurcated: np.ndarray
