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

The 1-D level is :class:`fem.beampad.BeamPad`, the 2-D level :func:`fem.continuum.detachment.adhesion_region`;
the region metrics (area ratio, intersection over union, largest boundary distance) are :mod:`reduced.metrics`.
This module only runs the hierarchy for one seta and tabulates it.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from reduced.metrics import compare_regions, ray_targets, reduced_polygon


def reduced_models(seta, contact, order: int = 3, n_elements: int | None = None) -> tuple[dict, dict]:
    """The reduced models of the hierarchy, keyed by name, all from one :func:`calibration.calibrate.calibrate` of
    the seta's FE stiffnesses at element ``order`` and ``n_elements`` (a scene's ``[fe]``; the defaults are
    ``fem.stiffness``'s); also the dimensionless stiffnesses."""
    from fem import stiffness
    from reduced import GeckoSeta, RigidSeta, SpringSeta

    from .calibrate import calibrate

    stiff = stiffness(seta, order=order, n_elements=n_elements)
    cal = calibrate(stiff, contact)
    return {
        "rigid": RigidSeta(cal.theta0, cal.lam),
        "single spring (k = k_f)": SpringSeta(cal.theta0, cal.lam, cal.k_f),
        "two-spring": GeckoSeta(cal.theta0, cal.lam, cal.k_c, k_g=cal.k_g),  # inextensible
        "two-spring + extension": cal.gecko(),
    }, stiff.dimensionless(contact)


@dataclass(frozen=True, eq=False)
class HierarchyRow:
    """One model of the hierarchy: its region polygon, wall time and errors against the reference."""

    name: str
    polygon: np.ndarray = field(repr=False)
    seconds: float
    metrics: dict = field(default_factory=dict)


def hierarchy(seta, contact, meshes, n_rays: int = 48, f_n_min: float = -0.5, workers: int = 2,
              with_beam: bool = True, n_reduced: int = 200, order: int = 3, n_elements: int | None = None):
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
    order, n_elements : int
        The beam discretisation that calibrates the reduced models (:func:`reduced_models`).

    Returns
    -------
    rows : list of HierarchyRow
    info : dict
        Dimensionless stiffnesses and the settings used.
    """
    from fem.beampad import BeamPad
    from fem.continuum import ContinuumSetup, MicroSeta, micro_contact
    from fem.continuum.detachment import adhesion_region

    models, dims = reduced_models(seta, contact, order, n_elements)
    found = []  # (name, polygon, seconds, notes) — the metrics need the last (reference) polygon first
    for name, model in models.items():
        t0 = time.perf_counter()
        region = model.adhesion_region(n=n_reduced, f_n_min=f_n_min)
        found.append((name, reduced_polygon(region), time.perf_counter() - t0, {}))
    directions = ray_targets(found[-1][1], n_rays)
    if with_beam:
        t0 = time.perf_counter()
        beam = BeamPad(seta, contact).adhesion_region(directions, workers=workers)
        found.append(("1-D beam + pad", beam.polygon(), time.perf_counter() - t0, _ray_notes(beam)))
    for spec in meshes:
        setup = ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=spec)
        t0 = time.perf_counter()
        fe = adhesion_region(setup, directions, workers=workers)
        label = f"2-D {spec.n_along}x{spec.n_across}+{spec.n_pad}"
        found.append((label, fe.polygon(), time.perf_counter() - t0, _ray_notes(fe)))
    ref = found[-1][1]
    rows = [HierarchyRow(name, poly, sec, {**notes, **compare_regions(poly, ref, f_n_min)})
            for name, poly, sec, notes in found]
    info = {k: float(v) for k, v in dims.items()}
    info.update(n_rays=n_rays, f_n_min=f_n_min, workers=workers)
    return rows, info


def _ray_notes(region) -> dict:
    """Rays of an FE region that gave no boundary point: solver stops and rays still stuck at the cap."""
    return {"rays_failed": region.statuses.count("failed"), "rays_open": region.statuses.count("open")}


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
