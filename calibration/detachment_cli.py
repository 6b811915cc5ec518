"""``seta detachment``: the 2-D continuum adhesion region of a scene's seta (issue 5).

Registered through :func:`add_parsers` (listed in ``calibration/cli.py``'s ``_COMMAND_MODULES``). The scene
needs ``[seta]`` (``section = "rectangle"``) and ``[contact]``; an optional ``[continuum]`` table sets the
interface, pad, root and mesh (:mod:`fem.continuum.tables`). It lives in calibration/ because it joins both
ends of the pipeline: the rays pass through points of the calibrated two-spring region (:mod:`reduced`), the
boundary points come from the 2-D model (:mod:`fem.continuum`).
"""
from __future__ import annotations

import sys
import time

from common.io import json_text, write_text


def add_parsers(sub) -> None:
    """Register the ``detachment`` sub-command."""
    p = sub.add_parser("detachment", help="2-D continuum adhesion region from the pad's contact stress",
                       description="Boundary of the adhesion region of SCENE.toml's seta computed with the 2-D "
                                   "continuum model (pad on a cohesive interface), along rays in (f_t, f_n).")
    p.add_argument("scene", metavar="SCENE.toml")
    p.add_argument("--rays", type=int, default=48, help="boundary points (default 48)")
    p.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    p.add_argument("--rtol", type=float, default=1e-4, help="relative bracket width per point (default 1e-4)")
    p.add_argument("--csv", metavar="FILE", default=None, help="write f_t, f_n, status per ray")
    p.add_argument("--vtk", metavar="DIR", default=None,
                   help="also write a .pvd series along the ray (f_t, f_n) ~ (1, 1) up to detachment")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_detachment)


def run_detachment(args) -> int:
    from common.toml import read_toml
    from fem.continuum.detachment import adhesion_region
    from fem.continuum.tables import continuum_from_table
    from fem.tables import load_scene_tables
    from reduced.metrics import ray_targets, reduced_polygon

    from .model_error import reduced_models

    if args.rays < 3:
        raise ValueError(f"--rays = {args.rays}: must be >= 3")
    seta, contact = load_scene_tables(args.scene)
    table = read_toml(args.scene).get("continuum", {})
    setup = continuum_from_table(table, seta, contact, str(args.scene))
    models, _ = reduced_models(seta, contact)
    poly = reduced_polygon(models["two-spring + extension"].adhesion_region(n=200, f_n_min=-0.5))
    print(f"seta detachment: {args.rays} rays on {args.workers} worker(s) (about 0.3 s per ray and worker at the "
          "default mesh)...", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    region = adhesion_region(setup, ray_targets(poly, args.rays), rtol=args.rtol, workers=args.workers)
    print(f"seta detachment: done in {time.perf_counter() - t0:.1f} s; {region.statuses.count('detached')} of "
          f"{args.rays} rays detached", file=sys.stderr, flush=True)
    if args.csv:  # every ray, with its status: only "detached" rows are boundary points
        rows = ["f_t,f_n,status"] + [f"{ft:.8g},{fn:.8g},{r.status}" for r, ft, fn in zip(region.rays, region.f_t,
                                                                                           region.f_n)]
        write_text(args.csv, "\n".join(rows) + "\n")
    if args.vtk:
        from fem.continuum.model import ContinuumModel
        from fem.continuum.vtk import ray_path, write_series

        model = ContinuumModel(setup)
        print(f"wrote {write_series(model, ray_path(model, (1.0, 1.0)), args.vtk, 'ray')}")
    out = {"f_t": region.f_t.tolist(), "f_n": region.f_n.tolist(), "status": list(region.statuses),
           "failed": [r.message for r in region.rays if r.status == "failed"]}
    if args.json:
        print(json_text(out, indent=None))
    else:
        print(f"{'f_t':>12} {'f_n':>12}  status")
        for ft, fn, st in zip(out["f_t"], out["f_n"], out["status"]):
            print(f"{ft:12.6f} {fn:12.6f}  {st}")
        for msg in out["failed"]:
            print(f"failed ray: {msg}")
    return 0
