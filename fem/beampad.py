"""The 1-D middle level of the detachment models: the fem/ Reissner beam with a rigid pad.

The seta's root is clamped and its tip guided (the pad kept parallel to the surface); it is loaded by the
surface's reaction, and the pad detaches by Eq. 2 with the beam's tip moment and normal force (large
deflection and all couplings kept, the pad rigid). Its neighbour one level up is :mod:`fem.continuum.detachment`
(pad compliance, cohesive interface); one level down are the reduced models (:mod:`reduced`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from common import validate

from .errors import ConvergenceError
from .rays import FERegion, RayResult
from .seta import root_load_to_chord


def _first_crossing(g, t_guess, t_max=20.0, max_step=0.3, rtol=1e-4):
    """Smallest ``t > 0`` with ``g(t) >= 0`` (``g(0) < 0``), marching then bisecting.

    Returns ``(t, (lo, hi))`` with the marching step that holds the crossing, or None if there is none by ``t_max``.
    """
    from scipy.optimize import brentq

    lo, step = 0.0, max_step * t_guess
    while lo < t_max:
        hi = min(lo + step, t_max)
        if g(hi) >= 0:
            t = brentq(g, lo, hi, rtol=rtol, xtol=1e-12) if lo > 0 else brentq(g, 1e-9 * hi, hi, rtol=rtol)
            return t, (lo, hi)
        lo = hi
    return None


@dataclass(frozen=True)
class BeamPad:
    """The 1-D middle level: the fem/ beam, tip guided, detachment from Eq. 2 with its tip moment."""

    seta: object
    contact: object
    steps: int = 1  # 2 gave the same boundary to 5 digits at 1.5x the time; the solver halves steps itself

    def criterion(self, f_t: float, f_n: float) -> float:
        """``f_n + 6 lam |m_c|`` at the load ``(f_t, f_n)`` (detached when >= 1).

        Raises fem.ConvergenceError where the beam cannot be loaded there along a stable path."""
        from .solver import solve

        Fu = self.contact.force_scale
        # the surface's force on the tip is -(root load) = (F_t, -F_n), in the chord frame
        tension, shear = root_load_to_chord(self.seta, f_t * Fu, f_n * Fu)
        # load control only: a limit point or a bifurcation on the way is a failed ray, not a state to pass
        sol = solve(self.seta, tension=tension, shear=shear, tip="guided", steps=self.steps, method="load")
        if sol.events:
            e = sol.events[0]
            raise ConvergenceError(f"beam + pad at (f_t, f_n) = ({f_t:.6g}, {f_n:.6g}): the guided beam passed a "
                                   f"{e.kind} at load factor {e.load_factor:.6g} before the pad let go", e.load_factor)
        L0 = self.seta.chord_length
        lam = L0 / self.contact.pad_width
        m_c = sol.reactions["tip"]["moment"] / (L0 * Fu)
        return f_n + 6.0 * lam * abs(m_c)

    def adhesion_region(self, directions, t_max: float = 20.0, rtol: float = 1e-4, workers: int = 1) -> FERegion:
        """The adhesion region along the rays, in parallel over ``workers`` processes (each continues its guess
        from ray to ray); the interface of :func:`fem.continuum.detachment.adhesion_region`.

        Parameters
        ----------
        directions : array_like, shape (n, 2)
            Ray directions ``(d_t, d_n)``, ordered by angle (e.g. :func:`reduced.metrics.ray_targets`); used as given.
        t_max : float
            Load-magnitude cap per ray: a ray still stuck there is ``"open"``.
        rtol : float
            Relative tolerance of each detachment magnitude.
        workers : int
            Processes (1 runs in this process).

        Returns
        -------
        FERegion
            A ray is ``"failed"`` where the beam cannot be loaded along a stable path (a limit point or a
            bifurcation before the pad lets go, or a solver stop), with the largest magnitude solved.
        """
        directions = np.asarray(directions, dtype=float)
        if directions.ndim != 2 or directions.shape[1] != 2:
            raise ValueError(f"directions: expected shape (n, 2), got {directions.shape}")
        workers = validate.count("workers", workers, 1)
        chunks = [c for c in np.array_split(directions, workers) if len(c)]
        if len(chunks) == 1:
            rays = self._rays(chunks[0], t_max, rtol)
        else:
            from concurrent.futures import ProcessPoolExecutor

            with ProcessPoolExecutor(max_workers=len(chunks)) as pool:
                parts = pool.map(self._rays, chunks, [t_max] * len(chunks), [rtol] * len(chunks))
                rays = [r for part in parts for r in part]
        return FERegion.from_rays(rays)

    def _rays(self, directions, t_max, rtol) -> list:
        out, guess = [], None
        for d in directions:
            r = self._ray(d, guess, t_max, rtol)
            out.append(r)
            guess = r.t if r.status == "detached" else None
        return out

    def _ray(self, d, guess, t_max, rtol) -> RayResult:
        solved = []  # magnitudes at which the beam was solved

        def g(t):
            c = self.criterion(t * d[0], t * d[1])
            solved.append(t)
            return c - 1.0

        direction = tuple(map(float, d))
        try:
            if guess is None:
                c0 = g(1e-3) + 1.0
                guess = 1e-3 / c0
            found = _first_crossing(g, guess, t_max=t_max, rtol=rtol)
        except ConvergenceError as exc:
            return RayResult(direction, max(solved, default=0.0), (np.nan, np.nan), "failed", str(exc), len(solved))
        if found is None:
            return RayResult(direction, t_max, (t_max, np.inf), "open", solves=len(solved))
        t, bracket = found
        return RayResult(direction, t, bracket, "detached", solves=len(solved))
