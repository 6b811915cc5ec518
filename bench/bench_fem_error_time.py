"""Error against wall time of the fem beam, per element order and mesh size; OpenSeesPy on the same elastica.

Two problems (issue 3, item 6):

1. the five linear stiffnesses ``K_f, K_m, K_c, K_g, K_t`` of the tapered, graded 60 deg arc
   (``Seta(modulus=(1.6e9, 1.2e9))``) against the unit-load (Castigliano) integrals by adaptive quadrature;
   the time is the whole ``fem.stiffness`` call (model set-up, one factorisation, three solves, guided solve);
2. the elastica ``P L^2/EI = 5`` at the seta's slenderness (``EA L^2/EI = 1.097e4``, shear-rigid), against the
   shooting solution of the same extensible beam (``fem.reference.shoot``); the time is the whole ``fem.solve``
   call.  OpenSeesPy (``elasticBeamColumn`` + ``geomTransf Corotational``, ``NewtonLineSearch``, 2 load
   steps, the fastest settings found here) solves the same problem; its time includes building
   the model.

Times are medians over ``--repeats`` runs in this process.  Writes ``docs/bench/fem_error_time.{md,json,png}``.
Run: ``/tmp/venv/bin/python bench/bench_fem_error_time.py`` (OpenSeesPy is a benchmark-only dependency).
"""
from __future__ import annotations

import json
import math
import os
import sys

import numpy as np
from peers import ALPHA, EA_RATIO, load_opensees, opensees_elastica
from timing import Parser, at_least, timed

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(os.path.dirname(HERE), "docs", "bench")
FIVE = ("K_f", "K_m", "K_c", "K_g", "K_t")


def stiffness_rows(repeats):
    from fem import Seta, stiffness
    from fem.reference import unit_load_compliance
    from fem.stiffnesses import compliance_to_stiffness

    seta = Seta(modulus=(1.6e9, 1.2e9))
    ref = compliance_to_stiffness(unit_load_compliance(seta), seta.chord_length)
    rows = []
    for order, ns in ((1, (50, 100, 200, 400, 800)), (2, (4, 8, 16, 32, 64)), (3, (4, 6, 8, 12, 16, 24)),
                      (4, (2, 4, 6, 8, 12))):
        for n in ns:
            t, k = timed(lambda: stiffness(seta, order=order, n_elements=n), repeats)
            err = max(abs(getattr(k, name) / ref[name] - 1.0) for name in FIVE)
            rows.append(dict(problem="stiffness", code="fem", order=order, n=n, error=err, seconds=t))
    return rows


def _elastica_spec():
    from fem import Seta
    from fem.beamspec import BeamSpec

    geom = Seta(shape="straight", length=1.0, chord_angle=0.0, diameter=0.01, modulus=1.0)
    return BeamSpec(geom, EI_=1.0, EA_=EA_RATIO, GA_=1e8)  # shear deflection 7e-8 of the total (OpenSees is Euler-Bernoulli)


def elastica_reference():
    from fem.reference import shoot

    return shoot(_elastica_spec(), [0.0, -ALPHA], guess=-1.2).tip_displacement


def elastica_rows(repeats, ref):
    from fem import solve

    spec = _elastica_spec()
    rows = []
    for order, ns in ((1, (16, 32, 64, 128, 256)), (2, (4, 8, 16, 32, 64)), (3, (2, 4, 6, 8, 12, 16)),
                      (4, (2, 3, 4, 6, 8))):
        for n in ns:
            t, sol = timed(lambda: solve(spec, shear=ALPHA, steps=1, order=order, n_elements=n), repeats)
            err = float(np.linalg.norm(sol.tip_displacement - ref) / np.linalg.norm(ref))
            rows.append(dict(problem="elastica", code="fem", order=order, n=n, error=err, seconds=t,
                             steps=len(sol.log) - 1, iterations=sum(r.iterations for r in sol.log)))
    return rows


def opensees_solve(ops, n):
    """2 load steps, doubled until OpenSees converges (plain stepping fails for fine meshes)."""
    steps = 2
    while steps <= 256:
        u = opensees_elastica(ops, n, steps)
        if u is not None:
            return u, steps
        steps *= 2
    raise RuntimeError(f"OpenSees did not converge with n = {n} even with {steps // 2} steps")


def opensees_rows(repeats, ref):
    ops = load_opensees()
    if ops is None:
        return []
    rows = []
    for n in (32, 64, 128, 256, 334, 512):
        _, steps = opensees_solve(ops, n)  # find the number of steps first, then time that setting
        t, u = timed(lambda: opensees_elastica(ops, n, steps), repeats)
        err = float(np.linalg.norm(u - ref) / np.linalg.norm(ref))
        rows.append(dict(problem="elastica", code="opensees", order=1, n=n, error=err, seconds=t, steps=steps))
    ops.wipe()
    return rows


def time_at_error(rows, target):
    """Smallest time reaching ``error <= target``, log-log interpolated between the bracketing runs."""
    pts = sorted((r["seconds"], r["error"]) for r in rows)
    best = None
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if e0 > target >= e1:
            a = math.log(target / e0) / math.log(e1 / e0)
            t = math.exp(math.log(t0) + a * (math.log(t1) - math.log(t0)))
            best = t if best is None else min(best, t)
    hits = [t for t, e in pts if e <= target]
    if hits:
        best = min(hits) if best is None else min(best, min(hits))
    return best


def write(rows, repeats):
    os.makedirs(OUT, exist_ok=True)
    target = 1e-6
    summary = {}
    for prob in ("stiffness", "elastica"):
        for order in (1, 2, 3, 4):
            sel = [r for r in rows if r["problem"] == prob and r["code"] == "fem" and r["order"] == order]
            summary[f"{prob}/fem/P{order}"] = time_at_error(sel, target)
    sel = [r for r in rows if r["code"] == "opensees"]
    summary["elastica/opensees"] = time_at_error(sel, target) if sel else None
    fem_best = min((v for k, v in summary.items() if k.startswith("elastica/fem") and v), default=None)
    ratio = (summary["elastica/opensees"] / fem_best) if (fem_best and summary["elastica/opensees"]) else None
    data = {"rows": rows, "time_at_1e-6": summary, "opensees_over_fem_at_1e-6": ratio, "repeats": repeats,
            "python": sys.version.split()[0]}
    _atomic(os.path.join(OUT, "fem_error_time.json"), json.dumps(data, indent=1))
    lines = ["# fem: error against wall time", "",
             f"Medians over {repeats} runs, one process; `python bench/bench_fem_error_time.py`.", "",
             "| problem | code | order | elements | relative error | time (ms) |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['problem']} | {r['code']} | {r['order']} | {r['n']} | {r['error']:.2e} | "
                     f"{r['seconds'] * 1e3:.2f} |")
    lines += ["", "Time to reach 1e-6 relative error (log-log interpolation between runs):", ""]
    for k, v in summary.items():
        lines.append(f"- {k}: " + (f"{v * 1e3:.2f} ms" if v else "not reached"))
    if ratio:
        lines.append(f"- OpenSeesPy / fem (best order) at 1e-6, elastica: {ratio:.1f}x")
    _atomic(os.path.join(OUT, "fem_error_time.md"), "\n".join(lines) + "\n")
    plot(rows)
    return data


def _atomic(path, text):
    from common.io import write_text

    write_text(path, text)


def plot(rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, prob, title in ((axes[0], "stiffness", "five stiffnesses, tapered arc"),
                            (axes[1], "elastica", "elastica P L$^2$/EI = 5, EA L$^2$/EI = 1.1e4")):
        for order in (1, 2, 3, 4):
            sel = [r for r in rows if r["problem"] == prob and r["code"] == "fem" and r["order"] == order]
            if sel:
                ax.loglog([r["seconds"] for r in sel], [r["error"] for r in sel], "o-", label=f"fem P{order}")
        sel = [r for r in rows if r["problem"] == prob and r["code"] == "opensees"]
        if sel:
            ax.loglog([r["seconds"] for r in sel], [r["error"] for r in sel], "s--k", label="OpenSeesPy corotational")
        ax.axhline(1e-6, color="grey", lw=0.8)
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())  # decade labels only (no overlap)
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("relative error")
        ax.set_title(title)
        ax.legend()
    fig.tight_layout()
    from common.io import atomic

    atomic(os.path.join(OUT, "fem_error_time.png"), lambda tmp: fig.savefig(tmp, dpi=110, format="png"))


def main(argv=None):
    p = Parser(description=__doc__.split("\n")[0])
    p.add_argument("--repeats", type=at_least(1), default=7)
    args = p.parse_args(argv)
    # warm-up: imports and first-call costs are not part of any timing
    stiffness_rows(1)
    ref = elastica_reference()
    rows = stiffness_rows(args.repeats) + elastica_rows(args.repeats, ref) + opensees_rows(args.repeats, ref)
    data = write(rows, args.repeats)
    for k, v in data["time_at_1e-6"].items():
        print(f"{k:24s} " + (f"{v * 1e3:8.2f} ms" if v else "not reached"))
    if data["opensees_over_fem_at_1e-6"]:
        print(f"OpenSeesPy / fem at 1e-6 (elastica): {data['opensees_over_fem_at_1e-6']:.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
