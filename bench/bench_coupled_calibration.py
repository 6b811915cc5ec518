"""The coupled seta's calibration on the default scene against references measured in the same run (issue 9 item 6:
"its calibration (all FE work it needs) <= 1 s per seta").

The 1 s was written against the machine of 2026-12-15, where only wall times (``perf_counter``) were recorded. The
calibration and the references are run here interleaved, repeat by repeat (medians of wall time, ``perf_counter``,
and of the process's CPU time, ``process_time``):

* ``calibration``: :func:`calibration.coupled.calibrate_coupled` of the default scene's seta and contact
  (``calibration.scene.default_scene``, d = 4.2 µm), its modulus 0.1 % higher at every repeat so that nothing is
  cached (so the FE ray counts vary by a ray or two between repeats: their range is printed). The 0.92 s on record
  was bench_coupled's default seta (``bench_coupled.family_member(60, 0.4, 26, 45)``, d = 4.23 µm, 250 FE rays), a
  workload 1-3 % stiffer;
* ``two springs``: the inextensible two-spring region (2,000 rows) of the same seta, FE-calibrated
  (``calibration.calibrate``): 1.24 ms of wall time in ``bench_coupled --speed`` on 2026-12-15 20:33 UTC, load
  average ~4, the run in which the calibration took 0.92 s (docs/benchmarks.md, "Coupled seta speed"); the same
  as this region's quiet-machine time (issue 11's 1.24 ms);
* ``brentq loop``: bench_reduced's scalar ``scipy.optimize.brentq`` region (2,000 f_n, Fig. 3.7b seta), not this
  project's code: 23.4 ms on 2026-12-15 20:18 UTC (load 3-4);
* ``beam + pad``: the 1-D beam + rigid pad region of the default strip (rectangle 4.2 x 4.2 µm), 48 rays by
  continuation (``fem.beampad.BeamPad.rays``, P3 x 12; bench_beampad's first case), FE work of this project:
  0.183 s on 2026-12-15 18:56 UTC (load 5.1), 0.166 s at load 4.4 and 0.091 s at a lower load earlier that day;
* ``stiffness``: :func:`fem.stiffness` of the default seta (adaptive, P3), FE work with no time on record: its
  ratio is the figure to compare between runs.

**The calibration's time on the 2026-12-15 machine is an estimate, not a measurement**: for each reference with a
time on record, (calibration / reference, today) x (the reference's wall time on record), once with the ratio of
CPU times and once with the ratio of wall times, both in seconds of wall time on that machine. The references
disagree (by 2x in the runs so far: their machine factors depend on the workload), so the estimate is printed as
the range over them, with the reference docs/benchmarks.md ("Coupled seta calibration speed") trusts named: the
inextensible two-spring region, because the 2026-12-15 calibration code, run today, keeps its 2026-12-15 ratio to
that region (720 against 742); the other references are shown with their verdicts and why they are not used. The
target is met where the estimate is <= 1 s, i.e. where the ratio is <= 1 s / (the reference on record).

``--family``: the calibration of every seta of bench_coupled's family (``bench_coupled.FAMILY``) once, CPU and wall
time, its FE and tabulated rays and its stated errors (held-out criterion, the beam's discretisation), with the
references timed between the members (medians), and the same estimates per seta.

``python bench/bench_coupled_calibration.py [--repeat 5] [--family] [--json PATH]``
"""
from __future__ import annotations

import dataclasses
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import Parser, at_least  # noqa: E402

#: reference times on the 2026-12-15 machine (s of wall time, ``perf_counter``: no CPU time was recorded), with
#: where they are recorded
ON_RECORD = {
    "two springs": (1.24e-3, "bench_coupled --speed, 2026-12-15 20:33 UTC, load average ~4, the run of the "
                             "calibration's 0.92 s (the same as this region's quiet-machine 1.24 ms, issue 11)"),
    "brentq loop": (23.4e-3, "bench_reduced, 2026-12-15 20:18 UTC, load 3-4"),
    "beam + pad": (0.183, "bench_beampad, 2026-12-15 18:56 UTC, load 5.1 (0.166 s at 4.4, 0.091 s lower)"),
}
#: the reference the estimate is read through, and why (docs/benchmarks.md, "Coupled seta calibration speed")
TRUSTED = "two springs"
WHY = {
    "two springs": "trusted: the 2026-12-15 calibration code keeps its 2026-12-15 ratio to it today (720 against 742)",
    "brentq loop": "not used: scalar Python, relatively faster today (the 2026-12-15 calibration code's ratio to it "
                   "doubled, 77 against 39)",
    "beam + pad": "not used: this project's FE code, made faster since (by the calibration's speed-up too), and its "
                  "record scatters 2x with the load",
}
TARGET = 1.0  # s on the 2026-12-15 machine


def workloads():
    """The timed callables (name -> fn); the calibration's returns the model."""
    from bench_reduced import MODEL, brentq_region

    from calibration.calibrate import calibrate
    from calibration.coupled import calibrate_coupled
    from calibration.scene import default_scene
    from fem import Contact, Seta, stiffness
    from fem.beampad import BeamPad
    from calibration.model_error import reduced_models
    from reduced.metrics import ray_targets, reduced_polygon

    scene = default_scene()
    seta, contact = scene.seta, scene.contact
    gecko = calibrate(stiffness(seta), contact).gecko()
    inext = type(gecko)(gecko.theta0, gecko.lam, gecko.k_c, eta=gecko.eta)
    strip, strip_contact = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6), Contact()
    models, _ = reduced_models(strip, strip_contact)
    directions = ray_targets(reduced_polygon(models["two-spring + extension"].adhesion_region(
        n=200, f_n_min=-0.5)), 48)
    f_n = np.linspace(-0.5, 1.0, 2000)
    count = iter(range(1, 10 ** 6))

    def perturbed():
        return dataclasses.replace(seta, modulus=seta.modulus * (1.0 + 1e-3 * next(count)))

    return {
        "calibration": lambda: calibrate_coupled(perturbed(), contact),
        "two springs": lambda: inext.adhesion_region(n=2000),
        "brentq loop": lambda: brentq_region(MODEL, f_n),
        "beam + pad": lambda: BeamPad(strip, strip_contact).rays(directions),
        "stiffness": lambda: stiffness(perturbed()),
    }


def translate(c_cpu: float, c_wall: float, ref_cpu: float, ref_wall: float, record: float) -> dict:
    """The calibration's estimated wall time on the 2026-12-15 machine through one reference: its ratio to the
    reference today (CPU times, wall times) times the reference's wall time on record (s); the target ratio
    ``1 s / record`` and whether each ratio meets it."""
    ratio_cpu, ratio_wall = c_cpu / ref_cpu, c_wall / ref_wall
    return {"record_wall_s": record, "target_ratio": TARGET / record,
            "estimate_then_wall_s_by_cpu_ratio": ratio_cpu * record,
            "estimate_then_wall_s_by_wall_ratio": ratio_wall * record,
            "met_by_cpu_ratio": ratio_cpu * record <= TARGET, "met_by_wall_ratio": ratio_wall * record <= TARGET}


def estimate(rows: list) -> dict:
    """The estimate over the references with a time on record: its range and the trusted reference's value."""
    out = {"kind": "an estimate by translation through references timed in the same run, not a measurement",
           "unit": "s of wall time on the 2026-12-15 machine", "target_s": TARGET, "trusted_reference": TRUSTED}
    recorded = [r for r in rows if "record_wall_s" in r]
    for by in ("cpu", "wall"):
        values = [r[f"estimate_then_wall_s_by_{by}_ratio"] for r in recorded]
        out[f"range_by_{by}_ratio"] = [min(values), max(values)]
        trusted = next(r for r in recorded if r["reference"] == TRUSTED)
        out[f"trusted_by_{by}_ratio"] = trusted[f"estimate_then_wall_s_by_{by}_ratio"]
        out[f"trusted_met_by_{by}_ratio"] = trusted[f"met_by_{by}_ratio"]
    return out


def run(repeat: int) -> dict:
    load_start = os.getloadavg()
    items = workloads()
    wall, cpu = ({k: [] for k in items} for _ in range(2))
    fe_rays, table_rays = [], []
    for i in range(repeat + 1):  # the first round warms up (imports, first calls) and is not counted
        for name, fn in items.items():
            t0, c0 = time.perf_counter(), time.process_time()
            out = fn()
            if i:
                wall[name].append(time.perf_counter() - t0)
                cpu[name].append(time.process_time() - c0)
                if name == "calibration":
                    fe_rays.append(out.source["fe_rays"])
                    table_rays.append(out.source["rays"])
    med = {k: (float(np.median(wall[k])), float(np.median(cpu[k]))) for k in items}
    c_wall, c_cpu = med["calibration"]
    rows = []
    for name in items:
        if name == "calibration":
            continue
        w, c = med[name]
        row = {"reference": name, "wall_s": w, "cpu_s": c, "ratio_wall": c_wall / w, "ratio_cpu": c_cpu / c}
        if name in ON_RECORD:
            then, where = ON_RECORD[name]
            row.update({"record": where, "why": WHY[name], **translate(c_cpu, c_wall, c, w, then)})
        rows.append(row)
    return {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "repeat": repeat,
            "load_average_start_end": [load_start, os.getloadavg()],
            "calibration_wall_s": c_wall, "calibration_cpu_s": c_cpu,
            "calibration_runs_wall_s": wall["calibration"], "calibration_runs_cpu_s": cpu["calibration"],
            "fe_rays_per_repeat": fe_rays, "table_rays_per_repeat": table_rays, "references": rows,
            "estimate_on_2026_12_15": estimate(rows)}


def _span(values) -> str:
    lo, hi = min(values), max(values)
    return f"{lo}" if lo == hi else f"{lo}-{hi}"


def _load(data: dict) -> str:
    (start, *_), (end, *_) = data["load_average_start_end"]
    return f"load average {start:.1f} at the start, {end:.1f} at the end (1 min, {os.cpu_count()} cores)"


def _seconds(t: float) -> str:
    return f"{1e3 * t:.2f} ms" if t < 1 else f"{t:.2f} s"


def _verdict(met: bool) -> str:
    return "met" if met else "missed"


def _estimate_lines(est: dict, what: str) -> list:
    by_cpu, by_wall = est["range_by_cpu_ratio"], est["range_by_wall_ratio"]
    return [f"{what} on the 2026-12-15 machine, an ESTIMATE by translation (not measured; s of wall time there): "
            f"{by_cpu[0]:.2f}-{by_cpu[1]:.2f} s through the CPU-time ratios, {by_wall[0]:.2f}-{by_wall[1]:.2f} s "
            f"through the wall-time ratios, over the {len(ON_RECORD)} references with a time on record; through the "
            f"reference the docs trust ({est['trusted_reference']}): {est['trusted_by_cpu_ratio']:.2f} s "
            f"(CPU ratio; target {est['target_s']:g} s {_verdict(est['trusted_met_by_cpu_ratio'])}), "
            f"{est['trusted_by_wall_ratio']:.2f} s (wall ratio; {_verdict(est['trusted_met_by_wall_ratio'])})."]


def markdown(data: dict) -> str:
    lines = [f"Calibration of the default scene's seta: {data['calibration_cpu_s']:.2f} s CPU, "
             f"{data['calibration_wall_s']:.2f} s wall (median of {data['repeat']}; "
             f"{_span(data['fe_rays_per_repeat'])} FE rays, {_span(data['table_rays_per_repeat'])} tabulated, the "
             f"modulus 0.1 % up per repeat); {_load(data)}.", "",
             *_estimate_lines(data["estimate_on_2026_12_15"], "The calibration"), "",
             "| reference (same run) | today: CPU; wall | on record, 2026-12-15 (wall) | calibration / reference: "
             "CPU; wall | target ratio (1 s / record) | verdict: by CPU ratio; by wall ratio | estimate on the "
             "2026-12-15 machine (s of wall): CPU ratio x record; wall ratio x record | used? |",
             "|---|---:|---|---:|---:|---|---:|---|"]
    for r in data["references"]:
        recorded = "record_wall_s" in r
        then = _seconds(r["record_wall_s"]) if recorded else "-"
        target = f"<= {r['target_ratio']:.3g}" if recorded else "-"
        verdict = (f"{_verdict(r['met_by_cpu_ratio'])}; {_verdict(r['met_by_wall_ratio'])}" if recorded else "-")
        eq = (f"{r['estimate_then_wall_s_by_cpu_ratio']:.2f} s; {r['estimate_then_wall_s_by_wall_ratio']:.2f} s"
              if recorded else "-")
        why = r["why"] if recorded else "no time on record: compare its ratio between runs"
        lines.append(f"| {r['reference']} | {_seconds(r['cpu_s'])}; {_seconds(r['wall_s'])} | {then} | "
                     f"{r['ratio_cpu']:.3g}; {r['ratio_wall']:.3g} | {target} | {verdict} | {eq} | {why} |")
    return "\n".join(lines)


def family(repeat: int) -> dict:
    """Each family seta's calibration once (modulus 0.1 % off, nothing cached), the references of :func:`run`
    timed ``repeat`` times between the members; medians, and each seta's estimate on the 2026-12-15 machine."""
    from bench_coupled import FAMILY, family_member

    from calibration.coupled import calibrate_coupled

    load_start = os.getloadavg()
    items = workloads()
    refs = {k: fn for k, fn in items.items() if k in ON_RECORD}
    for fn in items.values():  # warm-up: imports, first calls
        fn()
    wall, cpu = ({k: [] for k in refs} for _ in range(2))
    rows = []
    for name, *member in FAMILY:
        for _ in range(repeat):
            for k, fn in refs.items():
                t0, c0 = time.perf_counter(), time.process_time()
                fn()
                wall[k].append(time.perf_counter() - t0)
                cpu[k].append(time.process_time() - c0)
        seta, contact = family_member(*member)
        seta = dataclasses.replace(seta, modulus=seta.modulus * 1.001)
        t0, c0 = time.perf_counter(), time.process_time()
        model = calibrate_coupled(seta, contact)
        w, c = time.perf_counter() - t0, time.process_time() - c0
        err = model.table.error
        rows.append({"seta": name, "wall_s": w, "cpu_s": c, "fe_rays": model.source["fe_rays"],
                     "table_rays": model.source["rays"], "criterion": err["criterion"],
                     "fe_criterion": err["fe_criterion"], "converged": err["converged"]})
        print(f"{name}: {c:.2f} s CPU, {w:.2f} s wall", file=sys.stderr, flush=True)
    med = {k: (float(np.median(wall[k])), float(np.median(cpu[k]))) for k in refs}
    references = {k: {"wall_s": w, "cpu_s": c, "record_wall_s": ON_RECORD[k][0], "record": ON_RECORD[k][1],
                      "why": WHY[k]} for k, (w, c) in med.items()}
    for row in rows:
        per = [{"reference": k, **translate(row["cpu_s"], row["wall_s"], r["cpu_s"], r["wall_s"], r["record_wall_s"])}
               for k, r in references.items()]
        row["by_reference"] = per
        row["estimate_on_2026_12_15"] = estimate(per)
    return {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "repeat": repeat,
            "load_average_start_end": [load_start, os.getloadavg()], "rows": rows, "references": references}


def family_markdown(data: dict) -> str:
    refs = data["references"]
    names = list(refs)
    head = " | ".join(f"{k}{' (trusted)' if k == TRUSTED else ''}" for k in names)
    lines = [f"{_load(data).capitalize()}; references (median of "
             f"{data['repeat'] * len(data['rows'])}, CPU; wall): " +
             "; ".join(f"{k} {_seconds(r['cpu_s'])}; {_seconds(r['wall_s'])} (2026-12-15, wall: "
                       f"{_seconds(r['record_wall_s'])})" for k, r in refs.items()), "",
             "The calibration times on the 2026-12-15 machine are ESTIMATES by translation (not measured; s of wall "
             "time there): each seta's CPU time over the reference's CPU time today, times the reference's wall time "
             f"on record. The docs read them through the reference '{TRUSTED}' (the inextensible two-spring region); "
             + "; ".join(f"{k}: {refs[k]['why']}" for k in names if k != TRUSTED) + ".", "",
             f"| seta | CPU; wall (s) | FE rays (tabulated) | held-out criterion error | beam discretisation | "
             f"estimate on the 2026-12-15 machine by the CPU ratio to: {head} | range |",
             "|---|---:|---:|---:|---:|" + "---:|" * (len(names) + 1)]
    for r in data["rows"]:
        eq = " | ".join(f"{p['estimate_then_wall_s_by_cpu_ratio']:.2f} s" for p in r["by_reference"])
        lo, hi = r["estimate_on_2026_12_15"]["range_by_cpu_ratio"]
        lines.append(f"| {r['seta']} | {r['cpu_s']:.2f}; {r['wall_s']:.2f} | {r['fe_rays']} ({r['table_rays']}) | "
                     f"{r['criterion']:.2g}{'' if r['converged'] else ' (not converged)'} | {r['fe_criterion']:.1e} | "
                     f"{eq} | {lo:.2f}-{hi:.2f} s |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = Parser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=at_least(1), default=5, help="timed repeats (medians)")
    ap.add_argument("--family", action="store_true", help="every family seta's calibration once")
    ap.add_argument("--json", default=None, help="also write the figures to this JSON file")
    args = ap.parse_args(argv)
    data = family(args.repeat) if args.family else run(args.repeat)
    if args.json:
        Path(args.json).write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    print(family_markdown(data) if args.family else markdown(data))
    return 0


if __name__ == "__main__":
    sys.exit(main())
