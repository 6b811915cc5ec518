"""How the reduced level's cost grows with the size of what is asked (issue 10 item 6): region rows 1e2-1e5 and
energy maps 64^2-2048^2, for the thesis's two springs and the coupled seta, with the fitted exponent of
``time ~ size^p`` beside the expected one.

    python bench/bench_scaling.py [--repeat 5] [--out DIR]

writes ``scaling.json`` and ``scaling.md`` under ``DIR`` (default ``./seta-out/bench``). The coupled seta is the
default seta of ``bench_coupled.py`` (calibrated once, a second or two). Expected exponents: region rows 1 (each
row is a scan line of a fixed polygon; the two springs solve each row), map points 1 (pointwise); below a few
thousand points the fixed cost of a call (the coupled region's rays, numpy's per-call overhead) dominates and the
slope is lower.
"""
from __future__ import annotations

import json
import math
import os
import sys

import numpy as np

from common.io import write_text
from timing import Parser, at_least, median_time

ROWS = (100, 1000, 10_000, 100_000)
MAPS = (64, 128, 256, 512, 1024, 2048)


def fitted_exponent(sizes, times) -> float:
    """Least-squares slope of log(time) against log(size) over the two largest decades measured."""
    x, y = np.log(np.asarray(sizes, float)), np.log(np.asarray(times, float))
    keep = x >= x.max() - math.log(100.0) - 1e-9
    return float(np.polyfit(x[keep], y[keep], 1)[0])


def measure(repeat: int) -> dict:
    sys.path.insert(0, os.path.dirname(__file__))
    from bench_coupled import family_member
    from calibration.calibrate import calibrate
    from calibration.coupled import calibrate_coupled
    from fem import stiffness
    from reduced import GeckoSeta
    from reduced.coupled import CoupledSeta

    seta, contact = family_member(60, 0.4, 26, 45)
    coupled = calibrate_coupled(seta, contact)
    gecko = calibrate(stiffness(seta), contact).gecko()
    inext = GeckoSeta(gecko.theta0, gecko.lam, gecko.k_c, eta=gecko.eta)

    def fresh():
        return CoupledSeta(coupled.theta0, coupled.lam, coupled.compliance, coupled.moment_gain, coupled.table,
                           coupled.source)

    out = {"rows": list(ROWS), "maps": list(MAPS), "cases": {}}
    cases = {
        "coupled region, new model": lambda n: fresh().adhesion_region(n=n),
        "coupled region, polygon known": lambda n: coupled.adhesion_region(n=n),
        "two springs inextensible region": lambda n: inext.adhesion_region(n=n),
        "two springs + extension region": lambda n: gecko.adhesion_region(n=n),
    }
    for name, fn in cases.items():
        sizes = ROWS if "extension" not in name else ROWS[:3]  # ~50 ms per 2,000 rows: 1e5 rows would take seconds
        times = [median_time(lambda: fn(n), repeat if n <= 10_000 else max(1, repeat // 2)) for n in sizes]
        out["cases"][name] = {"sizes": list(sizes), "seconds": times, "exponent": fitted_exponent(sizes, times),
                              "expected": 1.0}
        print(f"{name}: " + ", ".join(f"{n}: {1e3 * t:.3g} ms" for n, t in zip(sizes, times)), file=sys.stderr)

    def grid(m):
        return np.linspace(-0.5, 2.0, m), np.linspace(-0.5, 1.0, m)

    maps = {"coupled energy map": (coupled, MAPS[:5]), "two springs inextensible energy map": (inext, MAPS)}
    for name, (model, sizes) in maps.items():
        times = [median_time(lambda: model.energy_map(*grid(m)), repeat if m <= 512 else 1) for m in sizes]
        pts = [m * m for m in sizes]
        out["cases"][name] = {"sizes": pts, "seconds": times, "exponent": fitted_exponent(pts, times),
                              "expected": 1.0}
        print(f"{name}: " + ", ".join(f"{m}^2: {1e3 * t:.3g} ms" for m, t in zip(sizes, times)), file=sys.stderr)
    return out


def markdown(res: dict) -> str:
    lines = ["| case | sizes | times (ms) | fitted exponent (two largest decades) | expected |", "|---|---|---|---:|---:|"]
    for name, c in res["cases"].items():
        lines.append(f"| {name} | {', '.join(f'{s:.3g}' for s in c['sizes'])} | "
                     f"{', '.join(f'{1e3 * t:.3g}' for t in c['seconds'])} | {c['exponent']:.2f} | "
                     f"{c['expected']:g} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = Parser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=at_least(1), default=5, help="timed calls per size (fewer for the largest)")
    ap.add_argument("--out", default="seta-out/bench", help="folder for scaling.json and scaling.md")
    args = ap.parse_args(argv)
    res = measure(args.repeat)
    os.makedirs(args.out, exist_ok=True)
    write_text(os.path.join(args.out, "scaling.json"), json.dumps(res, indent=1))
    write_text(os.path.join(args.out, "scaling.md"), markdown(res))
    print(markdown(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
