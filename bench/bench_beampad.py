"""Benchmark: the 1-D beam + rigid pad region (48 rays, one core) by ray continuation, against the previous method.

Run: ``python bench/bench_beampad.py [--repeats 7] [--baseline-rays 6]``. Prints a markdown table and writes it
with the raw numbers to ``docs/bench/beampad.{md,json}``.

* Seta: ``fem.Seta`` rectangle 4.2 x 4.2 µm, the fem/ defaults otherwise; ``fem.Contact`` defaults (the detachment
  comparison's default seta); 48 rays through points evenly spaced on the two-spring + extension region's boundary.
* ``fem.beampad.BeamPad.rays``: continuation along each ray (P3 x 12), wall time of the whole region including the
  model set-up (imports excluded), median of ``--repeats``.
* Baseline, same run: the previous implementation, every criterion evaluation a fresh large-deflection solve from
  zero load (``BeamPad.criterion``, P2 x 128, load control), marching in steps of 0.3 x the neighbouring ray's
  detachment load, then ``brentq`` to ``rtol = 1e-4``; timed on ``--baseline-rays`` of the 48 rays (spread over
  the region) and scaled to 48.  Its detachment loads are compared with the continuation's on those rays.
* Floor: 48 linear solves of the same discretised beam (one factorisation of the unloaded tangent each).
* Adaptive rays: :func:`fem.rays.adaptive_rays` from the same 48 rays (1 % on area and IoU), its ray count, area
  and sampling uncertainty, and wall time.
"""
from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import Parser, at_least  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "docs" / "bench"


def _previous_ray(pad, d, guess, rtol=1e-4, t_max=20.0):
    """One ray of the previous implementation (fresh solves from zero, marching, brentq); None if no crossing."""
    from scipy.optimize import brentq

    def g(t):
        return pad.criterion(t * d[0], t * d[1]) - 1.0

    if guess is None:
        guess = 1e-3 / (g(1e-3) + 1.0)
    lo, step = 0.0, 0.3 * guess
    while lo < t_max:
        hi = min(lo + step, t_max)
        if g(hi) >= 0:
            return brentq(g, lo, hi, rtol=rtol, xtol=1e-12) if lo > 0 else brentq(g, 1e-9 * hi, hi, rtol=rtol)
        lo = hi
    return None


def main(argv=None) -> dict:
    import numpy as np

    from calibration.model_error import reduced_models
    from common.io import json_text, write_text
    from fem.rays import adaptive_rays
    from fem import Contact, Seta
    from fem.beampad import BeamPad
    from reduced.metrics import ray_targets, reduced_polygon

    p = Parser(description=__doc__.split("\n")[0])
    p.add_argument("--repeats", type=at_least(1), default=7)
    p.add_argument("--baseline-rays", type=at_least(1), default=6)
    args = p.parse_args(argv)
    seta, contact = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6), Contact()
    models, _ = reduced_models(seta, contact)
    directions = ray_targets(reduced_polygon(models["two-spring + extension"].adhesion_region(
        n=200, f_n_min=-0.5)), 48)
    BeamPad(seta, contact).rays(directions[:1])  # imports and first calls outside the clock

    def continuation():
        t0 = time.perf_counter()
        rays = BeamPad(seta, contact).rays(directions)
        return time.perf_counter() - t0, rays

    def floor():
        from fem.clamped import make_model, root_dofs
        from fem.path import Problem

        t0 = time.perf_counter()
        m = make_model(seta, 3, 12)
        tip = m.vertex_dofs(seta.length)
        problem = Problem(m, np.concatenate([root_dofs(m), tip[2:]]), np.zeros(m.n))
        for _ in directions:
            problem.tangent(np.zeros(m.n))
        return time.perf_counter() - t0

    runs = [continuation() for _ in range(args.repeats)]
    floors = [floor() for _ in range(args.repeats)]
    rays = runs[-1][1]
    t_new = statistics.median(t for t, _ in runs)
    t_floor = statistics.median(floors)
    # the baseline on a subset, each ray warm-started like before (the previous ray's load as the guess)
    pad = BeamPad(seta, contact)
    pick = np.linspace(0, len(directions) - 1, args.baseline_rays).round().astype(int)
    t0 = time.perf_counter()
    previous = [_previous_ray(pad, directions[i], rays[i - 1].load if i else None) for i in pick]
    t_old = (time.perf_counter() - t0) * len(directions) / len(pick)
    diffs = [abs(rays[i].load / t - 1.0) for i, t in zip(pick, previous) if t is not None]
    t0 = time.perf_counter()
    adaptive = adaptive_rays(BeamPad(seta, contact).adhesion_region, directions)
    t_adapt = time.perf_counter() - t0
    iterations = sum(r.iterations for r in rays)
    states = sum(len(r.loads) for r in rays)
    data = {
        "date": time.strftime("%Y-%m-%d"), "repeats": args.repeats, "rays": len(directions),
        "continuation_s": t_new, "continuation_runs_s": [t for t, _ in runs],
        "previous_s_scaled": t_old, "previous_rays_timed": len(pick), "ratio_previous_over_new": t_old / t_new,
        "floor_48_linear_solves_s": t_floor, "ratio_new_over_floor": t_new / t_floor,
        "newton_iterations": iterations, "states": states,
        "statuses": {s: [r.status for r in rays].count(s) for s in {r.status for r in rays}},
        "largest_relative_difference_to_previous": max(diffs) if diffs else None,
        "adaptive": {"rays": adaptive.n_rays, "area": adaptive.area, "area_change": adaptive.area_change,
                     "iou_change": adaptive.iou_change, "converged": adaptive.converged, "seconds": t_adapt},
    }
    lines = [
        "| case | median wall time | ratio to the previous method |",
        "|---|---:|---:|",
        f"| 1-D beam + pad, 48 rays, continuation (P3 x 12), 1 core | {t_new:.3f} s | {t_new / t_old:.4f} |",
        f"| previous: fresh solve per evaluation (P2 x 128) + brentq, 1 core (scaled from {len(pick)} rays) | "
        f"{t_old:.2f} s | 1 |",
        f"| floor: 48 linear solves of the same beam | {t_floor * 1e3:.1f} ms | {t_floor / t_old:.5f} |",
        f"| adaptive rays from the 48 (1 % on area and IoU): {adaptive.n_rays} rays | {t_adapt:.2f} s | |",
        "",
        f"Continuation: {states} converged states and {iterations} Newton iterations for the 48 rays; statuses "
        f"{data['statuses']}. Largest relative difference of the detachment loads from the previous method on "
        f"the {len(pick)} rays timed: {data['largest_relative_difference_to_previous']:.1e} (its root tolerance "
        f"1e-4). Adaptive region: area {adaptive.area:.4f} (48 rays: "
        f"{levels_area(adaptive):.4f}), sampling uncertainty {100 * adaptive.area_change:.2f} % in area, "
        f"{100 * adaptive.iou_change:.2f} % in IoU.",
    ]
    md = "\n".join(lines)
    OUT.mkdir(parents=True, exist_ok=True)
    write_text(OUT / "beampad.md", "Generated by `python bench/bench_beampad.py` on " + data["date"] + ".\n\n"
               + md + "\n")
    write_text(OUT / "beampad.json", json_text(data, indent=1))
    print(md)
    return data


def levels_area(adaptive) -> float:
    return adaptive.levels[0][1]


if __name__ == "__main__":
    main(sys.argv[1:])
    sys.exit(0)
