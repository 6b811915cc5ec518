"""How wrong the reduced model is: adhesion regions over the model hierarchy, compared.

The hierarchy, for one seta (``fem.Seta``, rectangle section) and its pad (``fem.Contact``):

* ``rigid`` — :class:`reduced.RigidSeta` (no bending);
* ``single spring (k = k_f)`` — :class:`reduced.SpringSeta` with ``k = k_f`` (root free, all the moment at
  the pad: the heuristic model of Sec. 3.3; ``k_f`` is the chord stiffness of the beam clamped at one
  end and loaded by a force at the other — not the calibration's ``k = k_c + k_g``, which reproduces the
  guided-pad chord rotation instead: two single-spring equivalents answer two questions, so each is named);
* ``two-spring`` — :class:`reduced.GeckoSeta` with ``k_c, eta`` from ``fem.stiffness`` (Eq. 6–8), inextensible;
* ``two-spring + extension`` — the same with ``k_t`` (Eq. 9–10);
* ``1-D beam + pad`` — the fem/ Reissner beam, root clamped, tip guided (the pad kept parallel to
  the surface), loaded by the surface's reaction; detachment from Eq. 2 with the beam's tip moment and
  normal force (large deflection and all couplings kept, rigid pad);
* ``2-D continuum`` — :mod:`fem.continuum` at several meshes (pad compliance, cohesive interface,
  traction from the interface), the finest being the reference.

Region metrics, within the window ``f_n_min <= f_n <= 1`` (dimensionless loads): area ratio,
intersection over union (scan-line integration of the polygons' interval sets, exact up to the
``n_lines`` sampling in ``f_n``), and the largest boundary distance (symmetric Hausdorff distance
between the boundaries inside the window).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

HIERARCHY = ("rigid", "single spring (k = k_f)", "two-spring", "two-spring + extension", "1-D beam + pad")


# ---------------------------------------------------------------------------- geometry of regions
def reduced_polygon(region) -> np.ndarray:
    """Boundary of a reduced ``AdhesionRegion`` as (n, 2) ``(f_t, f_n)``, not closed: up the max side, down the
    min side (:meth:`reduced.AdhesionRegion.polygon` traversed the other way)."""
    return region.polygon()[:-1][::-1]


def _scan(poly: np.ndarray, y: float) -> np.ndarray:
    """Sorted x of the crossings of the polygon with the line f_n = y (even-odd rule), (2k,)."""
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    hit = (y0 <= y) != (y1 <= y)
    xs = x0[hit] + (y - y0[hit]) * (x1[hit] - x0[hit]) / (y1[hit] - y0[hit])
    return np.sort(xs)


def _overlap(a: np.ndarray, b: np.ndarray) -> float:
    """Total length of the intersection of two sorted interval lists given as flat crossing arrays."""
    total = 0.0
    for i in range(0, a.size - 1, 2):
        for j in range(0, b.size - 1, 2):
            total += max(0.0, min(a[i + 1], b[j + 1]) - max(a[i], b[j]))
    return total


def _boundary_points(poly: np.ndarray, per_edge: int = 20) -> np.ndarray:
    a, b = poly, np.roll(poly, -1, axis=0)
    s = np.linspace(0.0, 1.0, per_edge, endpoint=False)
    return (a[:, None, :] + s[None, :, None] * (b - a)[:, None, :]).reshape(-1, 2)


def compare_regions(poly_a: np.ndarray, poly_b: np.ndarray, f_n_min: float = -0.5,
                    n_lines: int = 2000) -> dict:
    """Area of each, area ratio ``A/B``, intersection over union and largest boundary distance.

    Parameters
    ----------
    poly_a, poly_b : ndarray, shape (n, 2)
        Closed boundaries ``(f_t, f_n)``.
    f_n_min : float
        Lower end of the window (the upper end is ``f_n = 1``, where every region closes).
    n_lines : int
        Scan lines in ``f_n`` (midpoint rule).
    """
    from scipy.spatial import cKDTree

    if not (math.isfinite(f_n_min) and f_n_min < 1):
        raise ValueError(f"f_n_min = {f_n_min!r}, allowed a finite number < 1")
    if isinstance(n_lines, bool) or not isinstance(n_lines, (int, np.integer)) or n_lines < 1:
        raise ValueError(f"n_lines = {n_lines!r}, allowed an integer >= 1")
    ys = f_n_min + (np.arange(n_lines) + 0.5) * (1.0 - f_n_min) / n_lines
    dy = (1.0 - f_n_min) / n_lines
    area_a = area_b = inter = 0.0
    for y in ys:
        xa, xb = _scan(poly_a, y), _scan(poly_b, y)
        la = float(np.sum(xa[1::2] - xa[0::2])) if xa.size else 0.0
        lb = float(np.sum(xb[1::2] - xb[0::2])) if xb.size else 0.0
        area_a, area_b = area_a + la * dy, area_b + lb * dy
        inter += _overlap(xa, xb) * dy
    union = area_a + area_b - inter
    pa, pb = _boundary_points(poly_a), _boundary_points(poly_b)
    pa = pa[(pa[:, 1] >= f_n_min) & (pa[:, 1] <= 1.0)]
    pb = pb[(pb[:, 1] >= f_n_min) & (pb[:, 1] <= 1.0)]
    d_ab = cKDTree(pb).query(pa)[0].max() if len(pa) and len(pb) else np.nan
    d_ba = cKDTree(pa).query(pb)[0].max() if len(pa) and len(pb) else np.nan
    return {"area": area_a, "area_ref": area_b, "area_ratio": area_a / area_b if area_b else np.nan,
            "iou": inter / union if union else np.nan, "max_distance": float(max(d_ab, d_ba))}


def ray_targets(poly: np.ndarray, n: int) -> np.ndarray:
    """``n`` unit ray directions through points evenly spaced along a polygon's perimeter, by angle."""
    closed = np.vstack([poly, poly[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    q = (np.arange(n) + 0.5) / n * s[-1]
    pts = np.column_stack([np.interp(q, s, closed[:, 0]), np.interp(q, s, closed[:, 1])])
    d = pts / np.hypot(pts[:, 0], pts[:, 1])[:, None]
    return d[np.argsort(np.arctan2(d[:, 1], d[:, 0]))]


# ---------------------------------------------------------------------------- the models
def reduced_models(seta, contact) -> dict:
    """The reduced models calibrated from the same seta (``fem.stiffness``), keyed by hierarchy name."""
    from fem import stiffness
    from reduced import GeckoSeta, RigidSeta, SpringSeta

    d = stiffness(seta).dimensionless(contact)
    th, lam = float(np.radians(d["theta0_deg"])), float(d["lam"])
    return {
        "rigid": RigidSeta(th, lam),
        "single spring (k = k_f)": SpringSeta(th, lam, float(d["k_f"])),
        "two-spring": GeckoSeta(th, lam, float(d["k_c"]), eta=float(d["eta"])),
        "two-spring + extension": GeckoSeta(th, lam, float(d["k_c"]), eta=float(d["eta"]), k_t=float(d["k_t"])),
    }, d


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
        from fem import ConvergenceError, solve

        th, Fu = self.seta.theta0, self.contact.force_scale
        Ft, Fn = f_t * Fu, f_n * Fu
        # the surface's force on the tip is -(root load) = (F_t, -F_n), in the chord frame:
        tension = Ft * np.cos(th) + Fn * np.sin(th)
        shear = -Ft * np.sin(th) + Fn * np.cos(th)  # along (-sin, -cos): raises the seta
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
        from fem import ConvergenceError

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


@dataclass(frozen=True, eq=False)
class HierarchyRow:
    """One model of the hierarchy: its region polygon, wall time and errors against the reference."""

    name: str
    polygon: np.ndarray = field(repr=False)
    seconds: float
    metrics: dict = field(default_factory=dict)


def hierarchy(seta, contact, meshes, n_rays: int = 48, f_n_min: float = -0.5, workers: int = 2,
              with_beam: bool = True, n_reduced: int = 200):
    """Regions of every model for one seta, timed, with errors against the finest 2-D region.

    Parameters
    ----------
    seta : fem.Seta
        Rectangle section.
    contact : fem.Contact
    meshes : sequence of fem.continuum.MeshSpec
        2-D meshes, coarse to fine; the last is the reference.
    n_rays : int
        Boundary points of the ray-based regions (beam and continuum).
    f_n_min : float
        Lower end of the comparison window.
    workers : int
        Processes for the 2-D regions.

    Returns
    -------
    rows : list of HierarchyRow
    info : dict
        Dimensionless stiffnesses and the settings used.
    """
    from fem.continuum import ContinuumSetup, MicroSeta, micro_contact
    from fem.continuum.detachment import adhesion_region

    models, dims = reduced_models(seta, contact)
    found = []  # (name, polygon, seconds, notes) — the metrics need the last (reference) polygon first
    for name, model in models.items():
        t0 = time.perf_counter()
        region = model.adhesion_region(n=n_reduced, f_n_min=f_n_min)
        found.append((name, reduced_polygon(region), time.perf_counter() - t0, {}))
    directions = ray_targets(found[-1][1], n_rays)
    if with_beam:
        t0 = time.perf_counter()
        pts = BeamPad(seta, contact).region(directions, workers=workers)
        ok = np.all(np.isfinite(pts), axis=1)
        found.append(("1-D beam + pad", pts[ok], time.perf_counter() - t0, {"rays_failed": int((~ok).sum())}))
    for spec in meshes:
        setup = ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=spec)
        t0 = time.perf_counter()
        fe = adhesion_region(setup, directions, workers=workers)
        label = f"2-D {spec.n_along}x{spec.n_across}+{spec.n_pad}"
        status = fe.statuses
        found.append((label, fe.polygon(), time.perf_counter() - t0,
                      {"rays_failed": status.count("failed"), "rays_open": status.count("open")}))
    ref = found[-1][1]
    rows = [HierarchyRow(name, poly, sec, {**notes, **compare_regions(poly, ref, f_n_min)})
            for name, poly, sec, notes in found]
    info = {k: float(v) for k, v in dims.items()}
    info.update(n_rays=n_rays, f_n_min=f_n_min, workers=workers)
    return rows, info


def row_notes(metrics: dict) -> str:
    """Rays that did not give a boundary point (the region is then incomplete), in words."""
    bits = [f"{metrics[k]} rays {k[5:]}" for k in ("rays_failed", "rays_open") if metrics.get(k)]
    return "; ".join(bits) + (": region incomplete" if bits else "")


def markdown_table(rows, info: dict | None = None) -> str:
    """The error-against-run-time table of :func:`hierarchy`'s rows, as markdown (for reports)."""
    lines = ["| model | wall time (s) | area | area ratio | IoU | largest boundary distance | notes |",
             "|---|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        m = r.metrics
        lines.append(f"| {r.name} | {r.seconds:.3g} | {m['area']:.4f} | {m['area_ratio']:.3f} | {m['iou']:.3f} | "
                     f"{m['max_distance']:.4f} | {row_notes(m)} |")
    if info:
        lines.append("")
        lines.append(f"Reference: {rows[-1].name}; window f_n >= {info.get('f_n_min')}; "
                     f"k_c = {info.get('k_c', float('nan')):.4g}, eta = {info.get('eta', float('nan')):.3g}, "
                     f"k_t = {info.get('k_t', float('nan')):.4g}, lam = {info.get('lam', float('nan')):.4g}.")
    return "\n".join(lines)
