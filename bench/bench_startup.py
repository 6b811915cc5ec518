"""Whole-process start-up of ``seta run``: a second (cached) run against the import floor of its own dependencies.

The floor is a fresh interpreter that only imports numpy, scipy.linalg, scipy.optimize and matplotlib.pyplot (the
Agg backend, as ``seta run`` uses); the measured command is ``seta run --out DIR --quiet`` on the embedded default
scene with every FE result in the cache (one warm-up run fills it). Each repeat runs the two one after the other and
takes their ratio, of wall time and of CPU time (user + system: less sensitive to the other jobs on a shared
machine); the figures are the median ratios. The uncached time (a fresh
cache: the coupled calibration and the model error computed) is measured ``--uncached`` times.

Both sides run with compiled bytecode, as an installed package does: the children write and read it under a
temporary ``PYTHONPYCACHEPREFIX`` (filled by an untimed run of each) even where the environment sets
``PYTHONDONTWRITEBYTECODE`` (which would make every run compile the project's modules again, while the
libraries of the floor keep the bytecode of their installation). ``--as-environment`` keeps the environment's
setting instead.

    python bench/bench_startup.py [--repeats 7] [--uncached 1] [--json docs/bench/startup.json] [--as-environment]
                                  [--cache DIR]

Target (issue 10 item 5): the cached run within 1.3x of the floor.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import Parser, at_least  # noqa: E402

FLOOR = "import numpy, scipy.linalg, scipy.optimize, matplotlib.pyplot"


def _seconds(cmd, env) -> tuple[float, float]:
    """Wall time and CPU time (user + system, of the child) of one run of ``cmd``."""
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def run(repeats: int, uncached: int, as_environment: bool = False, cache: str | None = None) -> dict:
    tmp = tempfile.mkdtemp(prefix="seta-startup-")
    env = dict(os.environ, MPLBACKEND="Agg")
    if not as_environment:  # compiled bytecode on both sides (module docstring)
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = os.path.join(tmp, "pycache")
    load_before = list(os.getloadavg())
    try:
        out = os.path.join(tmp, "out")
        exe = os.path.join(os.path.dirname(sys.executable), "seta")  # the console script a user runs
        seta = ([exe] if os.path.exists(exe) else [sys.executable, "-m", "calibration.cli"]) + ["run", "--out", out,
                                                                                               "--quiet"]
        if cache is not None:  # FE results from this folder (filled by the first run if they are not there)
            seta += ["--cache", cache]
        floor = [sys.executable, "-c", FLOOR]
        _seconds(floor, env)  # untimed: compiles the floor's modules into the bytecode prefix
        cold = []
        for i in range(max(uncached, 1)):  # a fresh output folder and cache each time; the last fills the cache
            shutil.rmtree(out, ignore_errors=True)
            cold.append(_seconds(seta, env)[0])
        _seconds(seta, env)  # untimed: the first cached run (a cache entry or two written on first use)
        rows = []
        for _ in range(repeats):
            f, f_cpu = _seconds(floor, env)
            s, s_cpu = _seconds(seta, env)
            rows.append((f, s, s / f, f_cpu, s_cpu, s_cpu / f_cpu))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return {"floor_s": statistics.median(r[0] for r in rows), "cached_run_s": statistics.median(r[1] for r in rows),
            "ratio": statistics.median(r[2] for r in rows), "ratios": [r[2] for r in rows],
            "floor_cpu_s": statistics.median(r[3] for r in rows), "cached_run_cpu_s": statistics.median(r[4] for r in rows),
            "ratio_cpu": statistics.median(r[5] for r in rows), "ratios_cpu": [r[5] for r in rows],
            "uncached_run_s": cold if uncached else [], "repeats": repeats, "floor": FLOOR,
            "python": platform.python_version(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "load_average_before": load_before, "load_average": list(os.getloadavg()),
            "bytecode": "as in the environment" if as_environment else "compiled once, PYTHONPYCACHEPREFIX"}


def main(argv=None):
    ap = Parser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=at_least(1), default=7)
    ap.add_argument("--uncached", type=at_least(0), default=1, help="uncached runs to time (0: one, untimed, to fill the cache)")
    ap.add_argument("--json", default=None, help="also write the results to this JSON file")
    ap.add_argument("--cache", default=None, metavar="DIR",
                    help="the FE cache of the measured runs (default: a fresh one, OUT/.cache); with it, no uncached "
                         "run is timed")
    ap.add_argument("--as-environment", action="store_true",
                    help="keep the environment's bytecode setting (PYTHONDONTWRITEBYTECODE) for the children")
    args = ap.parse_args(argv)
    if args.cache is not None and args.uncached:
        ap.error("--uncached needs a fresh cache: give --uncached 0 with --cache")
    res = run(args.repeats, args.uncached, args.as_environment, args.cache)
    print(f"import floor ({FLOOR}): {res['floor_s']:.2f} s")
    print(f"seta run, cached: {res['cached_run_s']:.2f} s; ratio to the floor, median of {args.repeats} pairs: "
          f"{res['ratio']:.2f} (range {min(res['ratios']):.2f}-{max(res['ratios']):.2f}; target 1.3)")
    print(f"CPU time (user + system): floor {res['floor_cpu_s']:.2f} s, seta run cached {res['cached_run_cpu_s']:.2f} s, "
          f"ratio {res['ratio_cpu']:.2f} (range {min(res['ratios_cpu']):.2f}-{max(res['ratios_cpu']):.2f})")
    if res["uncached_run_s"]:
        print("seta run, uncached: " + ", ".join(f"{t:.1f} s" for t in res["uncached_run_s"]))
    print(f"load average {res['load_average_before'][0]:.1f} before, {res['load_average'][0]:.1f} after; "
          f"bytecode {res['bytecode']}")
    if args.json:
        sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        from common.io import write_text

        write_text(args.json, json.dumps(res, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
