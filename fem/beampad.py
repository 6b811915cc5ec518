"""The 1-D middle level of the detachment models: the fem/ Reissner beam with a rigid pad.

The seta's root is clamped and its tip guided (the pad kept parallel to the surface); it is loaded by the
surface's reaction, and the pad detaches by Eq. 2 with the beam's tip moment and normal force (large
deflection and all couplings kept, the pad rigid). Its neighbour one level up is :mod:`fem.continuum.detachment`
(pad compliance, cohesive interface); one level down are the reduced models (:mod:`reduced`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ConvergenceError
from .seta import root_load_to_chord


def _first_crossing(g, t_guess, t_max=20.0, max_step=0.3, rtol=1e-4):
    """Smallest ``t > 0`` with ``g(t) >= 0`` (``g(0) < 0``), marching then bisecting; None if none by ``t_max``."""
    from scipy.optimize import brentq

    lo, step = 0.0, max_step * t_guess
    while lo < t_max:
        hi = min(lo + step, t_max)
        if g(hi) >= 0:
            return brentq(g, lo, hi, rtol=rtol, xtol=1e-12) if lo > 0 else brentq(g, 1e-9 * hi, hi, rtol=rtol)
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

    def region(self, directions, rtol=1e-4, workers: int = 1) -> np.ndarray:
        """Boundary points (n, 2) along the rays (NaN where the beam solver failed or no detachment), in
        parallel over ``workers`` processes (each continues its guess from ray to ray)."""
        directions = np.asarray(directions, dtype=float)
        if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
            raise ValueError(f"workers = {workers!r}, allowed an integer >= 1")
        chunks = [c for c in np.array_split(directions, workers) if len(c)]
        if len(chunks) == 1:
            return self._rays(chunks[0], rtol)
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=len(chunks)) as pool:
            parts = list(pool.map(self._rays, chunks, [rtol] * len(chunks)))
        return np.vstack(parts)

    def _rays(self, directions, rtol) -> np.ndarray:
        pts, guess = [], None
        for d in directions:
            g = lambda t: self.criterion(t * d[0], t * d[1]) - 1.0  # noqa: E731
            try:
                if guess is None:
                    c0 = g(1e-3) + 1.0
                    guess = 1e-3 / c0
                t = _first_crossing(g, guess, rtol=rtol)
            except ConvergenceError:
                t = None
            pts.append(np.full(2, np.nan) if t is None else t * np.asarray(d))
            guess = None if t is None else t
        return np.array(pts)
