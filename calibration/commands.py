"""``seta run``, ``seta calibrate``, ``seta sweep``, ``seta design``: the calibration sub-commands.

Registered by ``calibration/cli.py`` through :func:`add_parsers`. Bad input raises ``ValueError`` (the shell
prints it and exits with 2). This module is the only calibration module that prints; progress goes to stderr.
"""
from __future__ import annotations

import math
import sys
import time

from common.io import json_text


def add_parsers(sub) -> None:
    """Register the calibration sub-commands on an ``argparse`` sub-parser set."""
    r = sub.add_parser("run", help="the main job: FE-calibrated adhesion region, energy map, shapes and report",
                       description="Run a calibration scene (default: the embedded tokay seta) and write the summary "
                                   "JSON, stiffness table, regions, energy map, robustness, ParaView .pvd of the "
                                   "deformed shapes and report into the output folder.")
    r.add_argument("scene", nargs="?", default=None, metavar="SCENE.toml", help="scene file (default: embedded)")
    r.add_argument("--out", default="seta-out", help="output folder (default ./seta-out)")
    r.add_argument("--cache", default=None, metavar="DIR", help="FE cache folder (default OUT/.cache)")
    r.add_argument("--quiet", action="store_true", help="no progress on stderr")
    r.set_defaults(func=run_main)

    c = sub.add_parser("calibrate", help="FE stiffnesses and the reduced parameters of a scene's seta",
                       description="FE stiffnesses (the keys of `seta stiffness --json`) and the reduced two-spring, "
                                   "single-spring and Eq. 5 parameters of the seta of SCENE.toml.")
    c.add_argument("scene", nargs="?", default=None, metavar="SCENE.toml", help="scene file (default: embedded)")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.add_argument("--no-fit", action="store_true", help="skip the large-deflection Eq. 5 fit")
    c.add_argument("--cache", default=None, metavar="DIR", help="FE cache folder (default: none)")
    c.set_defaults(func=run_calibrate)

    s = sub.add_parser("sweep", help="sweep geometry/material parameters: maps of eta, k_c, k_t, area, robustness",
                       description="Run the [sweep] of SCENE.toml on all local cores (or a Dask cluster with "
                                   "--scheduler); an interrupted sweep resumes from the points it finished.")
    s.add_argument("scene", metavar="SCENE.toml")
    s.add_argument("--out", default="seta-sweep", help="output folder (default ./seta-sweep)")
    s.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    s.add_argument("--scheduler", default=None, metavar="ADDRESS", help="Dask distributed scheduler address")
    s.add_argument("--quiet", action="store_true", help="no progress on stderr")
    s.set_defaults(func=run_sweep)

    e = sub.add_parser("scene", help="write the embedded default scene (commented TOML) to edit",
                       description="Write the default scene of `seta run` — a tokay seta, every value with its "
                                   "source — as a commented TOML file to edit and pass to any command that takes "
                                   "SCENE.toml (docs/calibration.md). Without --out it is printed.")
    e.add_argument("--out", default=None, metavar="FILE", help="write it to FILE instead of printing it")
    e.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    e.add_argument("--array", action="store_true", help="the default scene of `seta array` instead (a setal array)")
    e.set_defaults(func=run_scene)

    d = sub.add_parser("design", help="inverse design: the geometry within bounds that reaches target parameters",
                       description="Solve the [design] of SCENE.toml: find the geometry within the given bounds whose "
                                   "calibrated reduced parameters reach the targets.")
    d.add_argument("scene", metavar="SCENE.toml")
    d.add_argument("--json", action="store_true", help="print one JSON object")
    d.add_argument("--out", default=None, help="also write design.json into this folder")
    d.set_defaults(func=run_design)


def _scene(path):
    from .scene import default_scene, load_scene

    return default_scene() if path is None else load_scene(path)


def run_main(args) -> int:
    from .pipeline import run

    from common.paths import writable_folder
    from common.progress import StepProgress

    scene = _scene(args.scene)
    writable_folder(args.out)
    t0 = time.perf_counter()
    if not args.quiet:
        print(f"seta run: {scene.source} -> {args.out}", file=sys.stderr, flush=True)
    progress = StepProgress(args.quiet)
    try:
        res, files = run(scene, args.out, cache_dir=args.cache, progress=progress, detail=progress.detail)
    finally:
        progress.close()
    dt = time.perf_counter() - t0
    print(f"seta run: {scene.source}  ({dt:.1f} s; steps: {', '.join(res.computed)})")
    for line in result_lines(res):
        print(line)
    if res.model_error is not None:
        me = res.model_error
        print("  model error wall times" + (" (from the cache: those of the run that computed them)" if me.cached
                                            else "") + ": " + ", ".join(f"{r.name} {r.seconds:.2g} s" for r in me.rows))
    if res.cache_hits:
        print("  reused cached FE work: " + ", ".join(f"{k} {v}" for k, v in res.cache_hits.items()))
    for kind, reasons in res.cache_rejected.items():
        print(f"seta run: cache entry '{kind}' not used ({reasons[0]}): recomputed", file=sys.stderr)
    warnings = _summary_warnings(files)
    if warnings:
        print(f"  validity warnings: {len(warnings)} (the report's summary lists them)")
    if "report_md" in files:
        print(f"  report: {files['report_html']}")
    print(f"  summary: {files['summary']}")
    import json

    with open(files["summary"], encoding="utf-8") as fh:
        for w in json.load(fh).get("warnings", []):  # the validity flags of summary.json, one line each
            print(f"seta run: warning: {w}", file=sys.stderr)
    return 0


def _summary_warnings(files) -> list:
    """The validity warnings summary.json carries (empty if it has none or cannot be read)."""
    import json

    try:
        with open(files["summary"], encoding="utf-8") as fh:
            return list(json.load(fh).get("warnings") or [])
    except (OSError, ValueError, KeyError):
        return []


def result_lines(res) -> list:
    """What ``seta run`` prints about its results (the lines docs/calibration.md shows; tests/test_docs.py)."""
    scene, lines = res.scene, []
    if res.calibration is not None:
        c = res.calibration
        lines.append(f"  reduced: theta0 = {math.degrees(c.theta0):.4g} deg, lam = {c.lam:.4g}, k_c = {c.k_c:.4g}, "
                     f"k_g = {c.k_g:.4g}, eta = {c.eta:.4g}, k_t = {c.k_t:.4g}, single spring k = {c.k_single:.4g}")
    if res.fit is not None:
        f = res.fit
        lines.append(f"  Eq. 5 fit: k1 = {f.k1:.4g}, k2 = {f.k2:.4g}, k3 = {f.k3:.4g} (rms error {f.rms_error:.2%})")
    for name, r in res.regions.items():
        rob = f", robustness {r.robustness:.4g}" if scene.wants("robustness") else ""
        lines.append(f"  region {name:9s}: area {r.area:.4g}{rob}")
    if res.model_error is not None:
        lines += model_error_lines(res.model_error)
    main = run_main_region(res)
    if main is not None:
        how = (f"closest to {main['against']} in this run, IoU {main['iou']:.3f}" if "iou" in main else main["basis"])
        lines.append(f"  main region: {main['model']} ({how})")
    return lines


def run_main_region(res):
    """:func:`calibration.report.main_region` of a run's results (``None`` without a calibrated region)."""
    from .report import main_region

    fd = None
    if res.model_error is not None:
        me = res.model_error
        fd = {"reference": me.rows[-1].name, "rays": me.info.get("n_rays"),
              "models": {r.name: {"iou": r.metrics.get("iou")} for r in me.rows}}
    regions = {k: r for k, r in res.regions.items() if k in res.scene.calibrated}
    return main_region(regions, fd)


def model_error_lines(me) -> list:
    """The model-error lines of ``seta run``: each model's IoU with the 1-D beam + pad and with the 2-D reference,
    each with the error bar of the level it is measured against (no wall times: these lines are compared with
    docs/calibration.md; the times are in the report and summary.json)."""
    from .model_error import row_ious

    info = me.info
    out = [f"  model error on {info.get('n_rays')} rays (the same for every level), IoU against the FE levels:"]
    width = max(len(r.name) for r in me.rows)
    for r in me.rows:
        out.append(f"    {r.name:{width}s}: " + ", ".join(row_ious(r, info, me.rows[-1].name)))
    return out


def calibrate_dict(scene, *, fit: bool = True, cache=None) -> dict:
    """The ``seta calibrate --json`` object: the ``seta stiffness --json`` keys plus ``reduced`` (and ``fit``)."""
    from .cache import Cache
    from .calibrate import calibrate, fit_from_path
    from .pipeline import fe_guided_path, fe_stiffness
    from .report import stiffness_dict

    if scene.contact is None:
        raise ValueError(f"{scene.source}: no [contact] table (the dimensionless parameters need it)")
    cache = cache if cache is not None else Cache(None)
    k = fe_stiffness(scene, cache)
    d = stiffness_dict(k, scene.contact)
    cal = calibrate(k, scene.contact)
    d["reduced"] = cal.as_dict()
    if fit:
        f = fit_from_path(fe_guided_path(scene, k, cache), k, scene.contact)
        d["fit"] = {key: v for key, v in f.as_dict().items() if key not in ("dtheta", "m_F")}
    return d


def run_scene(args) -> int:
    """``seta scene``: the embedded default scene's text, printed or written (never over a file unasked)."""
    import os

    from common.io import write_text
    from common.paths import writable_file

    from .scene import default_scene_text

    if getattr(args, "array", False):
        from .scene import default_array_scene_text

        text = default_array_scene_text()
    else:
        text = default_scene_text()
    if args.out is None:
        sys.stdout.write(text)
        return 0
    if os.path.exists(args.out) and not args.force:
        raise ValueError(f"--out = {args.out!r}: the file exists; expected a new file name (or --force)")
    print(f"wrote {write_text(writable_file(args.out), text)}")
    return 0


def run_calibrate(args) -> int:
    from .cache import Cache

    scene = _scene(args.scene)
    d = calibrate_dict(scene, fit=not args.no_fit, cache=Cache(args.cache))
    if args.json:
        print(json_text(d))
        return 0
    r = d["reduced"]
    print(f"seta calibrate: {scene.source}")
    print(f"  K_f = {d['K_f']:.6e}, K_m = {d['K_m']:.6e}, K_c = {d['K_c']:.6e}, K_g = {d['K_g']:.6e} N m/rad, "
          f"K_t = {d['K_t']:.6e} N/m")
    print(f"  beta_f = {d['beta_f']:.6g}, beta_m = {d['beta_m']:.6g}")
    print(f"  reduced: theta0 = {r['theta0_deg']:.4g} deg, lam = {r['lam']:.4g}, k_c = {r['k_c']:.6g}, "
          f"k_g = {r['k_g']:.6g}, eta = {r['eta']:.6g}, k_t = {r['k_t']:.6g}, single spring k = {r['k_single']:.6g}")
    if "fit" in d:
        f = d["fit"]
        print(f"  Eq. 5: k1 = {f['k1']:.6g}, k2 = {f['k2']:.6g}, k3 = {f['k3']:.6g}, rms error {f['rms_error']:.2%}, "
              f"max {f['max_error']:.2%}")
    print("  neglected couplings: " + ", ".join(f"{k} = {v:+.4f}" for k, v in r["couplings"].items()))
    return 0


def run_sweep(args) -> int:
    from .sweep import run_sweep as sweep

    from common.paths import writable_folder
    from common.progress import Progress

    scene = _scene(args.scene)
    writable_folder(args.out)
    prog = Progress(args.quiet, after=0.0)
    res = sweep(scene, args.out, workers=args.workers, scheduler=args.scheduler, progress=prog)
    print(f"seta sweep: {scene.source}  {res.n_points} points ({res.n_resumed} resumed, {res.n_computed} computed, "
          f"{res.n_failed} failed) -> {args.out}")
    for k, v in res.files.items():
        print(f"  {k}: {v}")
    for reason in res.rejected:
        print(f"seta sweep: point file {reason}: computed again", file=sys.stderr)
    return 0


def run_design(args) -> int:
    from .design import design_from_scene

    scene = _scene(args.scene)
    res = design_from_scene(scene)
    d = res.as_dict()
    if args.out:
        import os

        from common.io import write_text


        d["file"] = write_text(os.path.join(args.out, "design.json"), json_text(d))
    if args.json:
        print(json_text(d))
        return 0
    print(f"seta design: {scene.source}  ({'feasible' if res.feasible else 'NOT feasible'}, {res.evaluations} "
          f"FE evaluations)")
    for k, v in res.parameters.items():
        print(f"  {k} = {v:.6g}")
    for k, v in res.achieved.items():
        t = res.targets.get(k)
        extra = f" (target {t:.6g}, rel. error {abs(v - t) / abs(t):.2e})" if t is not None else ""
        print(f"  achieved {k} = {v:.6g}{extra}")
    return 0
