"""The coupled seta's calibration on the default scene against references measured in the same run (issue 9 item 6:
"its calibration (all FE work it needs) <= 1 s per seta").

The 1 s was written against the machine of 2026-12-15, so it is translated into a ratio against workloads whose
time on that machine is on record, run here interleaved with the calibration, repeat by repeat (medians of wall
time, ``perf_counter``, and of the process's CPU time, ``process_time``):

* ``calibration``: :func:`calibration.coupled.calibrate_coupled` of the default scene's seta and contact
  (``calibration.scene.default_scene``), its modulus 0.1 % higher at every repeat so that nothing is cached;
* ``two springs``: the inextensible two-spring region (2,000 rows) of the same seta, FE-calibrated
  (``calibration.calibrate``): 1.24 ms on 2026-12-15 20:33 UTC (load ~4), in the run where the calibration took
  0.92 s (docs/benchmarks.md, "Coupled seta speed");
* ``brentq loop``: bench_reduced's scalar ``scipy.optimize.brentq`` region (2,000 f_n, Fig. 3.7b seta), not this
  project's code: 23.4 ms on 2026-12-15 20:18 UTC (load 3-4);
* ``beam + pad``: the 1-D beam + rigid pad region of the default strip (rectangle 4.2 x 4.2 µm), 48 rays by
  continuation (``fem.beampad.BeamPad.rays``, P3 x 12; bench_beampad's first case), FE work of this project:
  0.183 s on 2026-12-15 18:56 UTC (load 5.1), 0.166 s at load 4.4 and 0.091 s at a lower load earlier that day;
* ``stiffness``: :func:`fem.stiffness` of the default seta (adaptive, P3), FE work with no time on record: its
  ratio is the figure to compare between runs.

For each reference with a time on record, ``k = (today) / (then)`` is the machine factor and ``calibration / k``
the calibration's time on the 2026-12-15 machine; the target is met where that is <= 1 s.

``--family``: the calibration of every seta of bench_coupled's family (``bench_coupled.FAMILY``) once, CPU and wall
time, its FE and tabulated rays and its stated errors (held-out criterion, the beam's discretisation), with the
references timed between the members (medians).

``python bench/bench_coupled_calibration.py [--repeat 5] [--family] [--json PATH]``
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import at_least  # noqa: E402

#: reference times on the 2026-12-15 machine (s, wall), with where they are recorded
ON_RECORD = {
    "two springs": (1.24e-3, "bench_coupled --speed, 2026-12-15 20:33 UTC, load ~4 (the calibration's 0.92 s run)"),
    "brentq loop": (23.4e-3, "bench_reduced, 2026-12-15 20:18 UTC, load 3-4"),
    "beam + pad": (0.183, "bench_beampad, 2026-12-15 18:56 UTC, load 5.1 (0.166 s at 4.4, 0.091 s lower)"),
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


def run(repeat: int) -> dict:
    load_start = os.getloadavg()
    items = workloads()
    wall, cpu = ({k: [] for k in items} for _ in range(2))
    source = None
    for i in range(repeat + 1):  # the first round warms up (imports, first calls) and is not counted
        for name, fn in items.items():
            t0, c0 = time.perf_counter(), time.process_time()
            out = fn()
            if i:
                wall[name].append(time.perf_counter() - t0)
                cpu[name].append(time.process_time() - c0)
            if name == "calibration":
                source = out.source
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
            row.update({"then_s": then, "then": where, "target_ratio": TARGET / then,
                        # the calibration on the 2026-12-15 machine: its time today over the machine factor
                        "calibration_then_wall_s": c_wall * then / w, "calibration_then_cpu_s": c_cpu * then / c})
        rows.append(row)
    return {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "repeat": repeat,
            "load_average_start_end": [load_start, os.getloadavg()],
            "calibration_wall_s": c_wall, "calibration_cpu_s": c_cpu,
            "calibration_runs_wall_s": wall["calibration"], "calibration_runs_cpu_s": cpu["calibration"],
            "fe_rays": source["fe_rays"], "table_rays": source["rays"], "references": rows}


def markdown(data: dict) -> str:
    lines = [f"Calibration of the default seta: {data['calibration_cpu_s']:.2f} s CPU, "
             f"{data['calibration_wall_s']:.2f} s wall (median of {data['repeat']}; {data['fe_rays']} FE rays, "
             f"{data['table_rays']} tabulated); load average {data['load_average_start_end']}.", "",
             "| reference (same run) | today: CPU; wall | on record (2026-12-15) | calibration / reference "
             "(CPU; wall) | target ratio | calibration on the 2026-12-15 machine (CPU; wall) |",
             "|---|---:|---|---:|---:|---:|"]
    for r in data["references"]:
        fmt = (lambda t: f"{1e3 * t:.2f} ms") if r["cpu_s"] < 1 else (lambda t: f"{t:.2f} s")
        then = f"{fmt(r['then_s'])}" if "then_s" in r else "-"
        target = f"<= {r['target_ratio']:.3g}" if "then_s" in r else "-"
        eq = (f"{r['calibration_then_cpu_s']:.2f} s; {r['calibration_then_wall_s']:.2f} s" if "then_s" in r else "-")
        lines.append(f"| {r['reference']} | {fmt(r['cpu_s'])}; {fmt(r['wall_s'])} | {then} | "
                     f"{r['ratio_cpu']:.3g}; {r['ratio_wall']:.3g} | {target} | {eq} |")
    return "\n".join(lines)


def family(repeat: int) -> dict:
    """Each family seta's calibration once (modulus 0.1 % off, nothing cached), the references of :func:`run`
    timed ``repeat`` times between the members; medians."""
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
    return {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "repeat": repeat,
            "load_average_start_end": [load_start, os.getloadavg()], "rows": rows,
            "references": {k: {"wall_s": w, "cpu_s": c, "then_s": ON_RECORD[k][0]} for k, (w, c) in med.items()}}


def family_markdown(data: dict) -> str:
    refs = data["references"]
    names = list(refs)
    head = " | ".join(f"on the 2026-12-15 machine by {k} (CPU)" for k in names)
    lines = [f"Load average {data['load_average_start_end']}; references (median of "
             f"{data['repeat'] * len(data['rows'])}, CPU; wall): " +
             "; ".join(f"{k} {1e3 * r['cpu_s']:.2f} ms; {1e3 * r['wall_s']:.2f} ms (2026-12-15: "
                       f"{1e3 * r['then_s']:.2f} ms)" for k, r in refs.items()), "",
             f"| seta | CPU; wall (s) | FE rays (tabulated) | held-out criterion error | beam discretisation | {head} |",
             "|---|---:|---:|---:|---:|" + "---:|" * len(names)]
    for r in data["rows"]:
        eq = " | ".join(f"{r['cpu_s'] * refs[k]['then_s'] / refs[k]['cpu_s']:.2f} s" for k in names)
        lines.append(f"| {r['seta']} | {r['cpu_s']:.2f}; {r['wall_s']:.2f} | {r['fe_rays']} ({r['table_rays']}) | "
                     f"{r['criterion']:.2g}{'' if r['converged'] else ' (not converged)'} | {r['fe_criterion']:.1e} | "
                     f"{eq} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=at_least(1), default=5)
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
