"""The coupled reduced seta against the 1-D beam + rigid pad level over a family of setae, and its speed.

For each seta of the family (arc angle 0-120 deg, taper 0.2-1, L/d 10-100, theta0 30-60 deg, straight ones
included) this measures, in the same run:

* the calibration of :class:`reduced.CoupledSeta` (:func:`calibration.coupled.calibrate_coupled`): seconds, FE rays,
  tabulated rays, its own held-out error estimate;
* the reference: the 1-D beam + rigid pad region by adaptive rays (:func:`fem.rays.adaptive_rays`), with its own
  sampling uncertainty;
* the coupled seta, the linear coupled guided beam and the thesis's two springs + extension (calibrated from the
  same beam) against it: IoU and largest boundary distance in the window ``-0.5 <= f_n <= 1``, on the reference's
  rays (the reduction's error alone) and, for the coupled seta, also on its own region;
* the same comparisons against a reference whose rays also end where the seta lies flat
  (``BeamPad(flat_end=True)``: the chord angle leaves ``(0, pi)``, where the reduced models' admissible loads end;
  the beam alone has no surface and goes on through it): the reduction's error at equal ends;
* region time (2,000 ``f_n`` rows) of the coupled seta against the two-spring region in the same run (median).

    python bench/bench_coupled.py [--only default] [--out DIR]
    python bench/bench_coupled.py --speed      # calibration and region times of the default seta only

writes ``coupled_family.json`` and ``coupled_family.md`` under ``DIR`` (default ``./seta-out/bench``); the finished
members and the references are kept in ``DIR/.bench_coupled`` so that a rerun resumes.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from common.io import write_text
from timing import median_time

#: (name, arc angle deg, tip/root taper, L / d_root, theta0 deg)
FAMILY = (
    ("straight uniform", 0, 1.0, 26, 45),
    ("straight tapered", 0, 0.4, 26, 45),
    ("arc 30", 30, 0.4, 26, 45),
    ("default (arc 60)", 60, 0.4, 26, 45),
    ("arc 90", 90, 0.4, 26, 45),
    ("arc 120", 120, 0.4, 26, 45),
    ("taper 0.2", 60, 0.2, 26, 45),
    ("uniform arc 60", 60, 1.0, 26, 45),
    ("stubby L/d 10", 60, 0.4, 10, 45),
    ("slender L/d 50", 60, 0.4, 50, 45),
    ("slender L/d 100", 30, 0.7, 100, 45),
    ("theta0 30", 60, 0.4, 26, 30),
    ("theta0 60", 60, 0.4, 26, 60),
)


def run_family(argv, description: str, stem: str, measure, markdown, date_format: str = "%Y-%m-%d") -> int:
    """The command line of a benchmark over :data:`FAMILY` (``--only``, ``--out``): ``measure(*member)`` per member
    (its time on stderr), then ``STEM.json`` (with the date and command) and ``STEM.md`` (``markdown(rows)``,
    also printed) in the output folder."""
    import os

    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--only", nargs="*", default=None, help="names (substrings) of family members to run")
    ap.add_argument("--out", default="seta-out/bench", help=f"folder for {stem}.json and .md")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for member in FAMILY:
        if args.only and not any(s in member[0] for s in args.only):
            continue
        t0 = time.perf_counter()
        rows.append(measure(*member))
        print(f"{member[0]}: {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    stamp = {"date": time.strftime(date_format, time.gmtime()),
             "command": f"python bench/bench_{stem}.py " + " ".join(argv or sys.argv[1:])}
    write_text(os.path.join(args.out, f"{stem}.json"), json.dumps({**stamp, "rows": rows}, indent=1))
    write_text(os.path.join(args.out, f"{stem}.md"), markdown(rows))
    print(markdown(rows))
    return 0


#: largest load magnitude followed on a reference ray (the coupled calibration's r_cap): a ray still stuck there is
#: "open" (only rays close to the surface's direction can get there: every other ray leaves the window first)
T_MAX = 5.0

#: resource cap of the reference's adaptive rays (its sampling uncertainty is reported beside it)
MAX_REFERENCE_RAYS = 256


def family_member(arc_deg, taper, slenderness, theta0_deg):
    """The seta and its pad: 110 um long, root diameter L / slenderness, keratin; pad w = L0 / 10, b = d_root,
    sigma_ad = 1 MPa (the default scene's choices, docs/model.md)."""
    from fem import Contact, Seta

    L = 110e-6
    d = L / slenderness
    shape = "straight" if arc_deg == 0 else "arc"
    seta = Seta(shape=shape, length=L, chord_angle=math.radians(theta0_deg), arc_angle=math.radians(arc_deg),
                diameter=(d, taper * d), modulus=1.6e9, poisson=0.3)
    return seta, Contact(sigma_ad=1.0e6, pad_width=seta.chord_length / 10.0, pad_depth=d)


def _on_rays(model, directions):
    """Boundary points of a reduced model on given rays (its last computed load where it does not let go)."""
    phi = np.arctan2(directions[:, 1], directions[:, 0])
    r, _ = model.boundary_along(phi)
    # a ray that never lets go (the linear model's open sides) ends where it leaves -0.5 <= f_n <= 1, |f_t| <= 5
    s, c = np.sin(phi), np.abs(np.cos(phi))
    with np.errstate(divide="ignore"):
        exit_ = np.minimum(np.where(s > 0, 1 / s, np.where(s < 0, -0.5 / s, np.inf)), np.where(c > 0, 5 / c, np.inf))
    return np.minimum(r, exit_)[:, None] * directions


def _reference(name, seta, contact, ref_dir, flat_end=False):
    """The 1-D beam + pad region by adaptive rays, stored under ``ref_dir`` (reused by a rerun: it does not depend
    on the reduced model); with ``flat_end`` its rays end where the seta lies flat, as the reduced models' do."""
    import os
    import pickle

    from fem.beampad import BeamPad
    from fem.rays import adaptive_rays

    stem = f"reference_{name.replace(' ', '_').replace('/', '')}" + ("_flat_end" if flat_end else "")
    path = os.path.join(ref_dir, f"{stem}.pickle") if ref_dir else None
    if path and os.path.exists(path):
        with open(path, "rb") as fh:
            return pickle.load(fh)
    t0 = time.perf_counter()
    pad = BeamPad(seta, contact, flat_end=flat_end)
    ref = adaptive_rays(lambda d: pad.adhesion_region(d, t_max=T_MAX), max_rays=MAX_REFERENCE_RAYS)
    out = (ref, time.perf_counter() - t0)
    if path:
        with open(path, "wb") as fh:
            pickle.dump(out, fh)
    return out


def measure(name, arc, taper, slenderness, theta0, repeat=9, ref_dir=None) -> dict:
    from calibration.calibrate import calibrate
    from calibration.coupled import CoupledSettings, calibrate_coupled
    from fem import stiffness
    from reduced.metrics import compare_regions, reduced_polygon

    seta, contact = family_member(arc, taper, slenderness, theta0)
    t0 = time.perf_counter()
    model = calibrate_coupled(seta, contact, CoupledSettings())
    t_cal = time.perf_counter() - t0
    ref, t_ref = _reference(name, seta, contact, ref_dir)
    ok = np.all(np.isfinite(ref.points), axis=1)
    gecko = calibrate(stiffness(seta), contact).gecko()
    row = {"name": name, "arc_deg": arc, "taper": taper, "L_over_d": slenderness, "theta0_deg": theta0,
           "eta": gecko.eta, "k_c": gecko.k_c, "k_t": gecko.k_t,
           "calibration_s": t_cal, "fe_rays": model.source["fe_rays"], "table_rays": model.source["rays"],
           "held_out": {k: model.table.error[k] for k in ("criterion", "boundary", "u_where_released")},
           "unresolved_deg": len(model.table.error["unresolved_deg"]),
           "reference_s": t_ref, "reference_rays": ref.n_rays, "reference_failed": int((~ok).sum()),
           "reference_uncertainty": max(ref.area_change, ref.iou_change), "reference_area": ref.area}
    if ok.sum() < 3:
        row["note"] = "reference region has fewer than 3 boundary points"
        return row
    pts = ref.points[ok]
    for label, m in (("coupled", model), ("linear coupled", model.linear)):
        own = _on_rays(m, ref.directions)[ok]
        row[label] = {k: float(v) for k, v in compare_regions(own, pts, f_n_min=-0.5).items()}
    # the two springs have no rays of their own: their region (400 rows) against the reference polygon
    row["two springs + extension"] = {k: float(v) for k, v in compare_regions(
        reduced_polygon(gecko.adhesion_region(n=400)), pts, f_n_min=-0.5).items()}
    row["coupled own rays"] = {k: float(v) for k, v in compare_regions(
        reduced_polygon(model.adhesion_region(n=400)), pts, f_n_min=-0.5).items()}
    # the same comparison on a reference whose rays also end where the seta lies flat (the reduced models' end of
    # admissible loads; the beam alone has no surface and goes on through it): the reduction's error at equal ends
    flat, t_flat = _reference(name, seta, contact, ref_dir, flat_end=True)
    ok_f = np.all(np.isfinite(flat.points), axis=1)
    row["flat-ended reference"] = {"reference_s": t_flat, "reference_rays": flat.n_rays,
                                   "flat_rays": sum(s == "flat" for s in flat.statuses),
                                   "reference_failed": int((~ok_f).sum()),
                                   "reference_uncertainty": max(flat.area_change, flat.iou_change),
                                   "reference_area": flat.area}
    if ok_f.sum() >= 3:
        pts_f = flat.points[ok_f]
        row["flat-ended reference"]["coupled"] = {k: float(v) for k, v in compare_regions(
            _on_rays(model, flat.directions)[ok_f], pts_f, f_n_min=-0.5).items()}
        row["flat-ended reference"]["two springs + extension"] = {k: float(v) for k, v in compare_regions(
            reduced_polygon(gecko.adhesion_region(n=400)), pts_f, f_n_min=-0.5).items()}
    row["region_ms"] = {"coupled": 1e3 * median_time(lambda: model.adhesion_region(n=2000), repeat),
                        "two springs": 1e3 * median_time(lambda: gecko.adhesion_region(n=2000), repeat)}
    return row


def markdown(rows) -> str:
    head = ("| seta | arc | taper | L/d | theta0 | eta | IoU coupled | dist coupled | IoU coupled (own rays) | "
            "IoU linear coupled | IoU two springs | reference rays (uncert.) | calibration s (FE rays) | "
            "IoU coupled, flat-ended ref. | dist coupled, flat-ended ref. | IoU two springs, flat-ended ref. | "
            "flat-ended ref. rays: flat (uncert.) |\n"
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    lines = [head]
    for r in rows:
        if "coupled" not in r:
            lines.append(f"| {r['name']} | {r['arc_deg']} | {r['taper']} | {r['L_over_d']} | {r['theta0_deg']} | "
                         f"{r['eta']:.3g} | {r.get('note', '')} | | | | | | | | | | |")
            continue
        c, lc, g, own = r["coupled"], r["linear coupled"], r["two springs + extension"], r["coupled own rays"]
        lines.append(
            f"| {r['name']} | {r['arc_deg']} | {r['taper']} | {r['L_over_d']} | {r['theta0_deg']} | {r['eta']:.3g} | "
            f"{c['iou']:.3f} | {c['max_distance']:.3f} | {own['iou']:.3f} | {lc['iou']:.3f} | {g['iou']:.3f} | "
            f"{r['reference_rays']} ({r['reference_uncertainty']:.1%}) | {r['calibration_s']:.1f} ({r['fe_rays']}) | "
            + _flat_columns(r.get("flat-ended reference")))
    return "\n".join(lines) + "\n"


def _flat_columns(f) -> str:
    if not f:
        return "| | | |"
    if "coupled" not in f:
        return f"fewer than 3 boundary points | | | {f['reference_rays']}: {f['flat_rays']} |"
    c, g = f["coupled"], f["two springs + extension"]
    return (f"{c['iou']:.3f} | {c['max_distance']:.3f} | {g['iou']:.3f} | "
            f"{f['reference_rays']}: {f['flat_rays']} ({f['reference_uncertainty']:.1%}) |")


def _one_by_one():
    """The calibration's rays followed one at a time by one-ray path control (:func:`calibration.coupled._follow`,
    the method before :func:`fem.guided.guided_fan`): the baseline of the calibration time."""
    import calibration.coupled as cc

    def follow_many(seta, contact, phis, settings, lam, a, keep_to=None, memo=None, reach_of=None):
        keep_to = keep_to or {}
        return {p: cc._follow(seta, contact, p, settings, lam, a, keep_to.get(p, 0.0), margin=cc._reach(settings))
                for p in phis}
    return follow_many


def speed(repeat: int = 31) -> dict:
    """Calibration and region times of the default seta, and the two-spring region's, in one run (medians).

    * calibration: the first one in the process (with the imports it triggers), the median of three more on setae
      1-3 % stiffer (nothing cached), and the same calibration with its rays followed one by one (baseline);
    * region, 2,000 rows: on a model whose ray polygon is not computed yet (the first region of a new model, with
      the default 720 + 128 uniform rays and with ``rays="adaptive"``) and on one that has it (any further region,
      robustness, another ``n``), with the inextensible two-spring region as the baseline: all alternate repeat by
      repeat; medians of wall and of CPU time;
    * the energy map and the two-spring region with extension (medians of wall time).
    """
    import dataclasses
    import os

    import calibration.coupled as cc
    from calibration.calibrate import calibrate
    from fem import stiffness
    from reduced.coupled import CoupledSeta

    load_at_start = os.getloadavg()
    seta, contact = family_member(60, 0.4, 26, 45)
    t0 = time.perf_counter()
    model = cc.calibrate_coupled(seta, contact)
    out = {"calibration, first in the process (s)": time.perf_counter() - t0, "fe_rays": model.source["fe_rays"],
           "table_rays": model.source["rays"]}
    warm, warm_cpu = [], []
    for k in range(3):
        other = dataclasses.replace(seta, modulus=seta.modulus * (1.01 + 0.01 * k))
        t0, c0 = time.perf_counter(), time.process_time()
        cc.calibrate_coupled(other, contact)
        warm.append(time.perf_counter() - t0)
        warm_cpu.append(time.process_time() - c0)
    out["calibration, median of 3 (s)"] = float(np.median(warm))
    out["calibration, median of 3 (s CPU)"] = float(np.median(warm_cpu))  # one process, no workers
    fast, cc._follow_many = cc._follow_many, _one_by_one()
    try:
        t0, c0 = time.perf_counter(), time.process_time()
        base = cc.calibrate_coupled(dataclasses.replace(seta, modulus=seta.modulus * 1.05), contact)
        out["calibration, rays one by one (s)"] = time.perf_counter() - t0
        out["calibration, rays one by one (s CPU)"] = time.process_time() - c0
        out["fe_rays one by one"] = base.source["fe_rays"]
    finally:
        cc._follow_many = fast
    out["calibration ratio to one by one"] = out["calibration, median of 3 (s)"] / out["calibration, rays one by one (s)"]
    out["calibration ratio to one by one (CPU)"] = (out["calibration, median of 3 (s CPU)"]
                                                    / out["calibration, rays one by one (s CPU)"])
    gecko = calibrate(stiffness(seta), contact).gecko()
    gecko_inext = type(gecko)(gecko.theta0, gecko.lam, gecko.k_c, eta=gecko.eta)

    def fresh(rays=None):
        m = CoupledSeta(model.theta0, model.lam, model.compliance, model.moment_gain, model.table, model.source)
        return m.adhesion_region(n=2000, rays=rays)

    region = model.adhesion_region(n=2000, rays="adaptive")
    _, status, info = model._polygons["adaptive"]
    out["adaptive rays"], out["adaptive sampling error"] = info["rays"], info["error"]
    # the regions and their baseline alternate repeat by repeat (a changing machine load falls on all alike); wall
    # time (perf_counter) and the process's CPU time (process_time, which a loaded machine's waits do not enter)
    first = "coupled region, 2000 rows, new model"
    items = {f"{first} (adaptive rays)": lambda: fresh("adaptive"),
             f"{first} (720 + 128 uniform rays, the default)": fresh,
             "coupled region, 2000 rows, polygon known": lambda: model.adhesion_region(n=2000),
             "coupled region, 200 rows, polygon known": lambda: model.adhesion_region(n=200),
             "two springs inextensible region, 2000 rows": lambda: gecko_inext.adhesion_region(n=2000)}
    wall, cpu = ({k: [] for k in items} for _ in range(2))
    for _ in range(repeat + 1):
        for k, fn in items.items():
            t0, c0 = time.perf_counter(), time.process_time()
            fn()
            wall[k].append(time.perf_counter() - t0)
            cpu[k].append(time.process_time() - c0)
    for k in items:  # the first call of each warms up
        out[k + " (ms)"] = 1e3 * float(np.median(wall[k][1:]))
        out[k + " (ms CPU)"] = 1e3 * float(np.median(cpu[k][1:]))
    for label, fn in (("coupled equilibrium, 121 x 81 energy map", lambda: model.energy_map(
                          np.linspace(-0.5, 2.0, 121), np.linspace(-0.5, 1.05, 81))),
                      ("two springs + extension region, 2000 rows", lambda: gecko.adhesion_region(n=2000))):
        out[label + " (ms)"] = 1e3 * median_time(fn, repeat)
    base = "two springs inextensible region, 2000 rows"
    for unit in ("ms", "ms CPU"):
        for label in ("adaptive rays", "720 + 128 uniform rays, the default"):
            out[f"new-model region ({label}) / two-spring inextensible region ({unit})"] = out[
                f"{first} ({label}) ({unit})"] / out[f"{base} ({unit})"]
        out[f"polygon-known region / two-spring inextensible region ({unit})"] = out[
            f"coupled region, 2000 rows, polygon known ({unit})"] / out[f"{base} ({unit})"]
    out["method"] = region.method
    out["load average at start, at end"] = [load_at_start, os.getloadavg()]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", action="store_true", help="only the default seta's calibration and region times")
    ap.add_argument("--only", nargs="*", default=None, help="names (substrings) of family members to run")
    ap.add_argument("--out", default="seta-out/bench", help="folder for coupled_family.json and .md")
    args = ap.parse_args(argv)
    import os

    if args.speed:
        print(json.dumps(speed(), indent=1))
        return 0

    os.makedirs(args.out, exist_ok=True)
    rows = []
    members = [m for m in FAMILY if not args.only or any(s in m[0] for s in args.only)]
    work = os.path.join(args.out, ".bench_coupled")  # each finished member and reference, so a stop loses one
    os.makedirs(work, exist_ok=True)
    partial = os.path.join(work, "coupled_family.partial.json")
    done = {}
    if os.path.exists(partial):
        with open(partial) as fh:
            done = {r["name"]: r for r in json.load(fh)}
    for k, member in enumerate(members):
        t0 = time.perf_counter()
        rows.append(done.get(member[0]) or measure(*member, ref_dir=work))
        write_text(partial, json.dumps(rows, indent=1))
        print(f"[{k + 1}/{len(members)}] {member[0]}: {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    stamp = {"date": time.strftime("%Y-%m-%d"), "command": "python bench/bench_coupled.py " + " ".join(argv or sys.argv[1:])}
    write_text(os.path.join(args.out, "coupled_family.json"), json.dumps({**stamp, "rows": rows}, indent=1))
    write_text(os.path.join(args.out, "coupled_family.md"), markdown(rows))
    print(markdown(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
