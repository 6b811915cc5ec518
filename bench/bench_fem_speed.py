"""Benchmark: the beam's speed against independent references measured in the same run (issue 10 items 1, 2, 6).

Run: ``python bench/bench_fem_speed.py [--repeats 21] [--scan]``. Writes ``docs/bench/fem_speed.{md,json}``.

1. **Stiffnesses** of the tapered, graded default arc (``Seta(modulus=(1.6e9, 1.2e9))``) to 1e-6 with their error
   estimate (``fem.stiffness`` default: adaptive, graded meshes) against the same chord-frame compliance by the
   unit-load (Castigliano) integrals written independently here: ``scipy.integrate.quad_vec`` to ``epsrel = 1e-8``,
   and a vectorised composite 10-point Gauss rule (8 panels).  Interleaved, median of the pairwise ratios.
2. **Elastica** ``P L^2/EI = 5`` at ``EA L^2/EI = 1.1e4`` to 1e-6 on the tip (``fem.solve``, P4 x 3 and other
   meshes) against OpenSeesPy at its cheapest setting that reaches 1e-6 (``--scan``: algorithms, systems, tests
   and step counts; the scan is printed and written to ``docs/bench/opensees_scan.md``).
3. **Stiff path**: EA = GA = 1e10 EI/L^2, 1024 P2 elements, the same tip force: assemblies and time.
4. **Scaling**: one large-deflection solve (the elastica, P2) for 8 to 1024 elements, with the fitted exponent
   of time against elements (the banded solve is linear).
"""
from __future__ import annotations

import itertools
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from peers import ALPHA, EA_RATIO, load_opensees, opensees_elastica
from timing import Parser, at_least, timed

OUT = Path(__file__).resolve().parents[1] / "docs" / "bench"


# ---- 1. stiffnesses ------------------------------------------------------------------------------------------
def castigliano_integrand(seta):
    """The unit-load integrand ``(N_i N_j / EA + V_i V_j / GA + M_i M_j / EI)`` over s, vectorised: f(s) -> (9, k)."""
    from fem.seta import chord_frame

    e_c, e_p = chord_frame(seta)
    r_tip = seta.position(np.array([seta.length]))[:, 0]
    F = np.array([e_c, e_p, [0.0, 0.0]])  # (3 loads, 2)
    Mt = np.array([0.0, 0.0, -1.0])  # CCW tip moment of each unit load

    def f(s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        psi = seta.tangent_angle(s)
        t = np.stack([np.cos(psi), np.sin(psi)])  # (2, k)
        n = np.stack([-np.sin(psi), np.cos(psi)])
        d = r_tip[:, None] - seta.position(s)  # (2, k)
        N, V = F @ t, F @ n  # (3, k)
        M = Mt[:, None] + d[0][None, :] * F[:, 1:2] - d[1][None, :] * F[:, 0:1]
        out = (N[:, None] * N[None, :] / seta.EA(s) + V[:, None] * V[None, :] / seta.GA(s)
               + M[:, None] * M[None, :] / seta.EI(s))  # (3, 3, k)
        return out.reshape(9, -1)

    return f


def quad_compliance(seta, epsrel=1e-8):
    from scipy.integrate import quad_vec

    f = castigliano_integrand(seta)
    C, _ = quad_vec(lambda s: f(s)[:, 0], 0.0, seta.length, epsrel=epsrel, epsabs=0.0, norm="max")
    return C.reshape(3, 3)


def gauss_compliance(seta, panels=8, points=10):
    x, w = np.polynomial.legendre.leggauss(points)
    edges = np.linspace(0.0, seta.length, panels + 1)
    h = np.diff(edges)
    s = (edges[:-1, None] + 0.5 * h[:, None] * (x[None, :] + 1.0)).ravel()
    ws = (0.5 * h[:, None] * w[None, :]).ravel()
    return (castigliano_integrand(seta)(s) @ ws).reshape(3, 3)


def bench_stiffness(repeats):
    from fem import Seta, stiffness
    from fem.reference import unit_load_compliance
    from fem.stiffnesses import ESTIMATED, compliance_to_stiffness

    seta = Seta(modulus=(1.6e9, 1.2e9))
    L0 = seta.chord_length
    ref = compliance_to_stiffness(unit_load_compliance(seta), L0)

    def err(vals):
        return max(abs(vals[k] / ref[k] - 1.0) for k in ESTIMATED)

    cases = {
        "fem.stiffness (adaptive, 1e-6, with estimate)": lambda: stiffness(seta),
        "quad_vec Castigliano, epsrel 1e-8": lambda: quad_compliance(seta),
        "10-point Gauss Castigliano, 8 panels": lambda: gauss_compliance(seta),
    }
    for f in cases.values():
        f()
    times = {k: [] for k in cases}
    for _ in range(repeats):
        for k, f in cases.items():  # interleaved
            t0 = time.perf_counter()
            f()
            times[k].append(time.perf_counter() - t0)
    k = stiffness(seta)
    errors = {
        "fem.stiffness (adaptive, 1e-6, with estimate)": err({q: getattr(k, q) for q in ESTIMATED}),
        "quad_vec Castigliano, epsrel 1e-8": err(compliance_to_stiffness(quad_compliance(seta), L0)),
        "10-point Gauss Castigliano, 8 panels": err(compliance_to_stiffness(gauss_compliance(seta), L0)),
    }
    base = "quad_vec Castigliano, epsrel 1e-8"
    rows = []
    for name in cases:
        ratios = [a / b for a, b in zip(times[name], times[base])]
        rows.append(dict(case=name, median_ms=1e3 * statistics.median(times[name]), ratio=statistics.median(ratios),
                         error=errors[name]))
    return rows, dict(n_elements=k.n_elements, estimate=k.error)


# ---- 2. elastica ---------------------------------------------------------------------------------------------------
def _elastica_spec():
    from fem import Seta
    from fem.beamspec import BeamSpec

    geom = Seta(shape="straight", length=1.0, chord_angle=0.0, diameter=0.01, modulus=1.0)
    return BeamSpec(geom, EI_=1.0, EA_=EA_RATIO, GA_=1e8)


def elastica_reference():
    from fem.reference import shoot

    return shoot(_elastica_spec(), [0.0, -ALPHA], guess=-1.2).tip_displacement


ALGORITHMS = ("Newton", "NewtonLineSearch", "ModifiedNewton", "KrylovNewton")
#: FullGeneral is left out: 38 s for one solve at 334 elements (dense)
SYSTEMS = ("BandGeneral", "BandSPD", "ProfileSPD", "UmfPack", "SparseSYM")
TESTS = (("NormDispIncr", 1e-12), ("NormDispIncr", 1e-8), ("EnergyIncr", 1e-20), ("EnergyIncr", 1e-14),
         ("NormUnbalance", 1e-8))
STEPS = (1, 2, 4)


def opensees_error(ops, ref, n):
    """Discretisation error of n elements (line-search Newton, tight test; more steps until it converges)."""
    for steps in (2, 4, 8, 16):
        u = opensees_elastica(ops, n, steps, "NewtonLineSearch", "BandGeneral", "NormDispIncr", 1e-12)
        if u is not None:
            return float(np.linalg.norm(u - ref) / np.linalg.norm(ref))
    return None


def opensees_mesh(ops, ref, target=1e-6):
    """Fewest elements reaching ``target`` on the tip (bisection; the discretisation error falls as 1/n^2)."""
    lo, hi = 64, 1024
    while hi - lo > 1:
        mid = (lo + hi) // 2
        e = opensees_error(ops, ref, mid)
        if e is not None and e <= target:
            hi = mid
        else:
            lo = mid
    return hi


def opensees_scan(ops, ref, repeats):
    """Every setting on the fewest elements that reach 1e-6 (and 10 % more): time and error of each."""
    n0 = opensees_mesh(ops, ref)
    rows = []
    for n in (n0, int(1.1 * n0)):
        for alg, sys_, (test, tol), steps in itertools.product(ALGORITHMS, SYSTEMS, TESTS, STEPS):
            def run():
                return opensees_elastica(ops, n, steps, alg, sys_, test, tol)

            row = dict(n=n, algorithm=alg, system=sys_, test=f"{test} {tol:g}", steps=steps, error=None, seconds=None)
            try:
                u = run()
            except Exception:  # an unsupported combination in this build
                u = None
            if u is not None:
                t, u = timed(run, repeats)
                row.update(error=float(np.linalg.norm(u - ref) / np.linalg.norm(ref)), seconds=t)
            rows.append(row)
    ops.wipe()
    return rows


def bench_elastica(repeats, scan):
    from fem import solve

    ref = elastica_reference()
    spec = _elastica_spec()
    fem_rows = []
    for order, ns in ((2, (16, 24, 32)), (3, (4, 6, 8)), (4, (2, 3, 4)), (5, (2, 3)), (6, (1, 2))):
        for n in ns:
            solve(spec, shear=ALPHA, steps=1, order=order, n_elements=n)
            t, sol = timed(lambda: solve(spec, shear=ALPHA, steps=1, order=order, n_elements=n), repeats)
            fem_rows.append(dict(order=order, n=n, seconds=t, steps=len(sol.log) - 1,
                                 error=float(np.linalg.norm(sol.tip_displacement - ref) / np.linalg.norm(ref))))
    ops = load_opensees()
    scan_rows = opensees_scan(ops, ref, max(3, repeats // 4)) if (ops is not None and scan) else []
    return fem_rows, scan_rows, ops


def _test(label):
    name, tol = label.split()
    return name, float(tol)


def best(rows, target=1e-6):
    ok = [r for r in rows if r["error"] is not None and r["error"] <= target]
    return min(ok, key=lambda r: r["seconds"]) if ok else None


def interleaved(fem_fn, ops_fn, repeats):
    """Median of pairwise time ratios fem/OpenSees, and each median."""
    tf, to = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fem_fn()
        tf.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ops_fn()
        to.append(time.perf_counter() - t0)
    return statistics.median([a / b for a, b in zip(tf, to)]), statistics.median(tf), statistics.median(to)


# ---- 3. stiff path and 4. scaling -------------------------------------------------------------------------------
def count_assemblies(fn):
    import fem.beam as fb

    orig = fb.BeamModel.assemble
    n = {"a": 0}

    def wrapped(self, U, tangent=True):
        n["a"] += 1
        return orig(self, U, tangent)

    fb.BeamModel.assemble = wrapped
    try:
        t0 = time.perf_counter()
        out = fn()
        return n["a"], time.perf_counter() - t0, out
    finally:
        fb.BeamModel.assemble = orig


def bench_stiff():
    from fem import Seta, solve
    from fem.beamspec import BeamSpec

    geom = Seta(shape="straight", length=1.0, chord_angle=0.0, diameter=0.01, modulus=1.0)
    spec = BeamSpec(geom, EI_=1.0, EA_=1e10, GA_=1e10)
    rows = []
    for order in (1, 2):
        a, t, sol = count_assemblies(lambda: solve(spec, shear=ALPHA, steps=1, order=order, n_elements=1024))
        rows.append(dict(order=order, n=1024, assemblies=a, seconds=t, steps=len(sol.log) - 1))
    return rows


def bench_scaling(repeats):
    from fem import solve

    spec = _elastica_spec()
    rows = []
    for n in (8, 16, 32, 64, 128, 256, 512, 1024):
        t, _ = timed(lambda: solve(spec, shear=ALPHA, steps=1, order=2, n_elements=n), repeats)
        rows.append(dict(n=n, seconds=t))
    x, y = np.log([r["n"] for r in rows[3:]]), np.log([r["seconds"] for r in rows[3:]])
    slope = float(np.polyfit(x, y, 1)[0])
    return rows, slope


def main(argv=None):
    p = Parser(description=__doc__.split("\n")[0])
    p.add_argument("--repeats", type=at_least(1), default=21)
    p.add_argument("--scan", action="store_true", help="scan OpenSeesPy's settings (slow: ~5 minutes)")
    args = p.parse_args(argv)
    from common.io import json_text, write_text

    st_rows, st_info = bench_stiffness(args.repeats)
    fem_rows, scan_rows, ops = bench_elastica(args.repeats, args.scan)
    stiff_rows = bench_stiff()
    scale_rows, slope = bench_scaling(max(3, args.repeats // 3))
    lines = [f"Generated by `python bench/bench_fem_speed.py --repeats {args.repeats}"
             + (" --scan" if args.scan else "") + f"` on {time.strftime('%Y-%m-%d %H:%M')}.", "",
             "## Stiffnesses of the tapered default arc (interleaved; ratio: median of pairwise ratios to quad_vec)", "",
             "| case | median (ms) | ratio | largest relative error (8 quantities) |", "|---|---:|---:|---:|"]
    lines += [f"| {r['case']} | {r['median_ms']:.3f} | {r['ratio']:.2f} | {r['error']:.1e} |" for r in st_rows]
    lines += ["", f"fem.stiffness: {st_info['n_elements']} graded P3 elements, estimated error "
              f"{st_info['estimate']:.1e}.", ""]
    data = {"stiffness": st_rows, "stiffness_info": st_info, "fem_elastica": fem_rows, "opensees_scan": scan_rows,
            "stiff_path": stiff_rows, "scaling": scale_rows, "scaling_exponent": slope}
    fb = best(fem_rows)
    lines += ["## Elastica P L^2/EI = 5, 1e-6 on the tip", "", "| code | setting | elements | error | median (ms) |",
              "|---|---|---:|---:|---:|"]
    lines += [f"| fem | P{r['order']} | {r['n']} | {r['error']:.1e} | {1e3 * r['seconds']:.2f} |" for r in fem_rows]
    if scan_rows:
        ob = best(scan_rows)
        ok = sorted((r for r in scan_rows if r["error"] is not None and r["error"] <= 1e-6), key=lambda r: r["seconds"])
        lines += [f"| OpenSeesPy | {r['algorithm']}, {r['system']}, {r['test']}, {r['steps']} step(s) | {r['n']} | "
                  f"{r['error']:.1e} | {1e3 * r['seconds']:.2f} |" for r in ok[:8]]
        failed = sum(r["error"] is None for r in scan_rows)
        lines += ["", f"OpenSeesPy scan: {len(scan_rows)} runs ({len(ALGORITHMS)} algorithms, {len(SYSTEMS)} systems, "
                  f"{len(TESTS)} tests with tolerances, steps {STEPS}, on the fewest elements that reach 1e-6 and 10 % "
                  f"more); {failed} did not converge or are not in this build; the 8 fastest that reach 1e-6 above."]
        if fb and ob:
            ratio, tf, to = interleaved(
                lambda: __import__("fem").solve(_elastica_spec(), shear=ALPHA, steps=1, order=fb["order"],
                                                n_elements=fb["n"]),
                lambda: opensees_elastica(ops, ob["n"], ob["steps"], ob["algorithm"], ob["system"],
                                          *_test(ob["test"])),
                args.repeats)
            data["interleaved"] = dict(fem=fb, opensees=ob, ratio=ratio, fem_s=tf, opensees_s=to)
            lines += ["", f"Best of each, interleaved ({args.repeats} pairs): fem P{fb['order']} x {fb['n']} "
                      f"{1e3 * tf:.2f} ms, OpenSeesPy ({ob['algorithm']}, {ob['system']}, {ob['test']}, "
                      f"{ob['steps']} step(s), {ob['n']} elements) {1e3 * to:.2f} ms: ratio fem/OpenSeesPy "
                      f"**{ratio:.2f}** (median of pairwise ratios)."]
        scan_md = ["| elements | algorithm | system | test | steps | error | median (ms) |", "|---:|---|---|---|---:|---:|---:|"]
        scan_md += [f"| {r['n']} | {r['algorithm']} | {r['system']} | {r['test']} | {r['steps']} | "
                    + (f"{r['error']:.1e} | {1e3 * r['seconds']:.2f} |" if r["error"] is not None else "failed | |")
                    for r in scan_rows]
        write_text(OUT / "opensees_scan.md", "Generated by `python bench/bench_fem_speed.py --scan` on "
                   f"{time.strftime('%Y-%m-%d')}.\n\n" + "\n".join(scan_md) + "\n")
    lines += ["", "## Stiff path: EA = GA = 1e10 EI/L^2, 1024 elements, P L^2/EI = 5", "",
              "| order | assemblies | load steps | time (s) |", "|---:|---:|---:|---:|"]
    lines += [f"| P{r['order']} | {r['assemblies']} | {r['steps']} | {r['seconds']:.3f} |" for r in stiff_rows]
    lines += ["", "## Scaling: elastica, P2, one load step", "", "| elements | median (ms) |", "|---:|---:|"]
    lines += [f"| {r['n']} | {1e3 * r['seconds']:.2f} |" for r in scale_rows]
    lines += ["", f"Fitted exponent of time against elements (64-1024): {slope:.2f} (banded solve: 1)."]
    md = "\n".join(lines) + "\n"
    OUT.mkdir(parents=True, exist_ok=True)
    write_text(OUT / "fem_speed.md", md)
    write_text(OUT / "fem_speed.json", json_text(data, indent=1))
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
