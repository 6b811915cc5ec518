"""The coupled region's rays: adaptive (the default) against the 720 uniform + 128 homing rays used before, both
against a dense sampling of the same model, over the family of bench_coupled.py.

For each seta: the coupled seta calibrated as in ``bench_coupled.py``; its region's ray polygon by

* the adaptive rays (:func:`reduced.coupled_region.adaptive_polygon`): rays, the stated sampling error;
* 720 uniform rays + 128 homing on the tongue's tip (:func:`reduced.coupled_region.ray_polygon`, ``rays=720``);
* the reference: 23,040 uniform rays offset half a step (never on a tabulated ray) + 3 x 64 homing;

and IoU (:func:`reduced.metrics.compare_regions`, 4,000 lines) and the largest boundary distance (symmetric
Hausdorff, edges sampled every 5e-5) of each against the reference and of the adaptive against the 720 + 128, in the
window ``-0.5 <= f_n <= 1``.

    python bench/bench_coupled_rays.py [--only NAME ...] [--out DIR]

writes ``coupled_rays.json`` and ``coupled_rays.md`` under ``DIR`` (default ``./seta-out/bench``).
"""
from __future__ import annotations

import math

import numpy as np

from bench_coupled import family_member, run_family
from reduced.metrics import boundary_distance


def _dense(model, n=23040):
    from reduced.coupled_region import _home_in_on_top

    phi = -math.pi + (np.arange(n) + 0.5) * 2 * math.pi / n
    r, status = model.boundary_along(phi)
    phi, r, status = _home_in_on_top(model, phi, r, status, rounds=3, per_round=64)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi)])


def measure(name, arc, taper, slenderness, theta0) -> dict:
    from calibration.coupled import CoupledSettings, calibrate_coupled
    from reduced.coupled_region import adaptive_polygon, ray_polygon
    from reduced.metrics import compare_regions

    seta, contact = family_member(arc, taper, slenderness, theta0)
    model = calibrate_coupled(seta, contact, CoupledSettings())
    new, _, info = adaptive_polygon(model)
    old, _ = ray_polygon(model, 720)
    ref = _dense(model)

    def fin(p):
        return p[np.all(np.isfinite(p), axis=1)]

    def cmp(a, b):
        return {"iou": float(compare_regions(fin(a), fin(b), f_n_min=-0.5, n_lines=4000)["iou"]),
                "distance": boundary_distance(a, b)}
    return {"name": name, "adaptive_rays": info["rays"], "sampling_error": info["error"],
            "adaptive vs reference": cmp(new, ref), "720 + 128 vs reference": cmp(old, ref),
            "adaptive vs 720 + 128": cmp(new, old)}


def markdown(rows) -> str:
    lines = ["| seta | adaptive rays | stated sampling error | IoU adaptive | dist adaptive | IoU 720 + 128 | "
             "dist 720 + 128 | IoU adaptive vs 720 + 128 | dist adaptive vs 720 + 128 |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        a, o, ao = r["adaptive vs reference"], r["720 + 128 vs reference"], r["adaptive vs 720 + 128"]
        lines.append(f"| {r['name']} | {r['adaptive_rays']} | {r['sampling_error']:.1e} | {a['iou']:.5f} | "
                     f"{a['distance']:.1e} | {o['iou']:.5f} | {o['distance']:.1e} | {ao['iou']:.5f} | "
                     f"{ao['distance']:.1e} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    return run_family(argv, __doc__.splitlines()[0], "coupled_rays", measure, markdown, date_format="%Y-%m-%d %H:%M UTC")

if __name__ == "__main__":
    raise SystemExit(main())
