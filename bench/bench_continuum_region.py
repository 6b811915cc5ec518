"""Benchmark: the 2-D adhesion region (48 rays, mesh (60, 6, 6)) against the solver it replaced, and its scaling.

Run from the repository root::

    python bench/bench_continuum_region.py [--repeats 3] [--baseline e465b1d] [--no-scaling]

Prints markdown tables and writes them to ``docs/bench/detachment_bench.md`` (plot of the scaling:
``docs/bench/continuum_scaling.png``).

* Region: ``fem.Seta`` rectangle 4.2 x 4.2 µm (the fem/ defaults otherwise), ``fem.Contact`` defaults, 48 rays
  through points evenly spaced on the two-spring region's boundary, ``MeshSpec(60, 6, 6)``, 2 worker processes.
* Baseline, measured in the same run and interleaved with this code's runs: the same region computed by the
  solver of commit ``--baseline`` (the code before issue 10: a fresh SuperLU ordering and factorisation at every
  Newton iteration, no predictor, Illinois bracketing), extracted with ``git archive`` into a temporary folder and
  run in a subprocess. The machine is shared and noisy: the median of the pairwise ratios is the figure.
  Both regions' brackets are compared (they must overlap: the same answers to the root tolerance).
* Linear algebra on the converged tangent of one state of that region (3954 unknowns): a fresh ``splu``
  (COLAMD, what the baseline did per Newton iteration), SuperLU with the ordering computed once
  (``permc_spec="NATURAL"``), and QDLDL's numerical refactorisation; the residual and the tangent assembly.
* Scaling: one Newton iteration (residual, tangent, factorisation) against 2-D unknowns 1e3–1e5; one ray's
  detachment against unknowns 1e3–3e4; the region against the ray count 6–192 (2 workers). Fitted exponent of
  ``time ~ size^p`` by least squares in log–log.
"""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from timing import Parser, at_least, median_time

ROOT = Path(__file__).resolve().parents[1]

_BASELINE_SCRIPT = r"""
import json, sys, time
import numpy as np
from fem import Contact, Seta
from fem.continuum import ContinuumSetup, MeshSpec, MicroSeta, micro_contact
from fem.continuum.detachment import adhesion_region
seta, contact = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6), Contact()
setup = ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=MeshSpec(60, 6, 6))
d = np.load(sys.argv[1])
t0 = time.perf_counter()
region = adhesion_region(setup, d, workers=2)
print(json.dumps({"seconds": time.perf_counter() - t0, "lo": [r.bracket[0] for r in region.rays],
                  "hi": [r.bracket[1] for r in region.rays], "status": list(region.statuses),
                  "solves": sum(r.solves for r in region.rays)}))
"""


def _default_case():
    from calibration.model_error import reduced_models
    from fem import Contact, Seta
    from fem.continuum import ContinuumSetup, MeshSpec, MicroSeta, micro_contact
    from reduced.metrics import ray_targets, reduced_polygon

    seta, contact = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6), Contact()
    models, _ = reduced_models(seta, contact)
    poly = reduced_polygon(models["two-spring + extension"].adhesion_region(n=200, f_n_min=-0.5))

    def setup(mesh=MeshSpec(60, 6, 6)):
        return ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=mesh)

    return setup, poly, ray_targets


def _baseline_tree(commit: str, folder: str) -> bool:
    """Extract ``commit``'s tree into ``folder``; False if git or the commit is not available."""
    try:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", commit], check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", folder], input=archive, check=True, capture_output=True)
    except (OSError, subprocess.CalledProcessError):
        return False
    return True


def _run_baseline(folder: str, directions_file: str) -> dict:
    env = dict(os.environ, PYTHONPATH=folder)
    out = subprocess.run([sys.executable, "-c", _BASELINE_SCRIPT, directions_file], cwd=folder, env=env,
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def _fit_exponent(x, y) -> float:
    import numpy as np

    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def region_table(repeats: int, baseline: str | None) -> tuple[list[str], dict]:
    import numpy as np

    from fem.continuum.detachment import adhesion_region

    setup, poly, ray_targets = _default_case()
    directions = ray_targets(poly, 48)
    s = setup()
    runs, base_runs, serial = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        have_base = baseline is not None and _baseline_tree(baseline, tmp)
        dfile = os.path.join(tmp, "directions.npy")
        np.save(dfile, directions)
        for _ in range(repeats):  # interleaved: new, baseline, new on one process
            t0 = time.perf_counter()
            region = adhesion_region(s, directions, workers=2)
            runs.append(time.perf_counter() - t0)
            if have_base:
                base_runs.append(_run_baseline(tmp, dfile))
            t0 = time.perf_counter()
            adhesion_region(s, directions, workers=1)
            serial.append(time.perf_counter() - t0)
    from fem.continuum import MeshSpec

    t0 = time.perf_counter()
    fine = adhesion_region(setup(MeshSpec(120, 12, 12)), directions, workers=2)
    t_fine = time.perf_counter() - t0
    both = np.array([a.status == b.status == "detached" for a, b in zip(region.rays, fine.rays)])
    tr, tf = np.array([r.t for r in region.rays]), np.array([r.t for r in fine.rays])
    mesh_change = float(np.max(np.abs(tr[both] - tf[both]) / tf[both]))
    med = statistics.median(runs)
    rows = ["| case | median wall time (s) | runs | ratio |", "|---|---:|---:|---:|"]
    info = {"seconds_2_workers": med, "seconds_1_worker": statistics.median(serial), "fine_seconds": t_fine,
            "mesh_change": mesh_change, "both_detached": int(both.sum()),
            "solves": sum(r.solves for r in region.rays), "load_average": os.getloadavg()}
    if have_base:
        bmed = statistics.median(b["seconds"] for b in base_runs)
        ratios = [a / b["seconds"] for a, b in zip(runs, base_runs)]
        lo = np.array([r.bracket[0] for r in region.rays])
        hi = np.array([r.bracket[1] for r in region.rays])
        blo, bhi = np.array(base_runs[-1]["lo"]), np.array(base_runs[-1]["hi"])
        ok = np.array([r.status == "detached" for r in region.rays]) & (np.array(base_runs[-1]["status"]) == "detached")
        overlap = bool(np.all((lo[ok] <= bhi[ok]) & (blo[ok] <= hi[ok])))
        t, tb = 0.5 * (lo + hi), 0.5 * (blo + bhi)
        info.update(baseline_seconds=bmed, ratio=statistics.median(ratios), brackets_overlap=overlap,
                    max_rel_difference=float(np.max(np.abs(t[ok] - tb[ok]) / tb[ok])), baseline_solves=base_runs[-1]["solves"],
                    same_status=list(region.statuses) == base_runs[-1]["status"])
        rows.append(f"| baseline: commit {baseline}, 2 workers | {bmed:.2f} | {repeats} | 1.00 |")
    ratio = f"{info['ratio']:.3f}" if have_base else "-"
    rows.append(f"| this code, 2 workers | {med:.2f} | {repeats} | {ratio} |")
    rows.append(f"| this code, 1 process | {info['seconds_1_worker']:.2f} | {repeats} | "
                f"{info['seconds_1_worker'] / info['baseline_seconds']:.3f} |" if have_base else
                f"| this code, 1 process | {info['seconds_1_worker']:.2f} | {repeats} | - |")
    rows.append(f"| reference mesh (120, 12, 12), this code, 2 workers | {t_fine:.2f} | 1 | - |")
    return rows, info


def linear_algebra_table(repeats: int) -> list[str]:
    import numpy as np
    from scipy.sparse.linalg import splu

    from fem.continuum import ContinuumModel
    from fem.continuum.sparse import FixedPattern, LDLFactor, LUFactor

    setup, poly, ray_targets = _default_case()
    m = ContinuumModel(setup(), linear_solver="ldl")
    d = ray_targets(poly, 48)[0]
    s = m.solve(*(0.05 * d))
    rz, cache = m._reduced_residual(s.z, (s.f_t, s.f_n))
    data_u = m._reduced_tangent(cache)
    # the same matrix on the full pattern (SuperLU) and unpermuted (what a fresh splu sees)
    full = FixedPattern.build(m.nz, *_pattern_pairs(m), "full", "MMD_AT_PLUS_A")
    A_perm = m.pattern.matrix(data_u)
    A = _symmetric_from_upper(A_perm, m.pattern.perm)
    r, c = A.nonzero()
    data_f = full.assemble(full.slots(r, c), np.asarray(A[r, c]).ravel())
    lu, ldl = LUFactor(full), LDLFactor(m.pattern)
    ldl.factorise(data_u)
    cases = [
        ("fresh splu (COLAMD ordering every time; the baseline)", lambda: splu(A.tocsc())),
        ("SuperLU, ordering computed once (NATURAL)", lambda: lu.factorise(data_f)),
        ("QDLDL refactorisation (default)", lambda: ldl.factorise(data_u)),
        ("residual assembly", lambda: m._reduced_residual(s.z, (s.f_t, s.f_n))),
        ("tangent assembly", lambda: m._reduced_tangent(cache)),
    ]
    times = {name: [] for name, _ in cases}
    for _ in range(max(repeats, 5)):  # interleaved
        for name, fn in cases:
            times[name].append(median_time(fn, 3, warmup=False))
    base = statistics.median(times[cases[0][0]])
    rows = [f"Matrix: the reduced tangent at f = 0.05 d on mesh (60, 6, 6), {m.nz} unknowns, {m.pattern.nnz} stored "
            "entries (upper triangle).", "", "| operation | median (ms) | ratio to a fresh splu |", "|---|---:|---:|"]
    for name, _ in cases:
        t = statistics.median(times[name])
        rows.append(f"| {name} | {1e3 * t:.2f} | {t / base:.2f} |")
    return rows


def _pattern_pairs(m):
    import numpy as np

    pat = m.pattern
    A = pat.matrix(np.ones(pat.nnz)).tocoo()
    return pat.perm[A.row], pat.perm[A.col]


def _symmetric_from_upper(A_perm, perm):
    import scipy.sparse as sp

    U = A_perm.tocoo()
    full = sp.coo_matrix((U.data, (perm[U.row], perm[U.col])), shape=U.shape).tocsc()
    return (full + full.T - sp.diags(full.diagonal())).tocsc()


def scaling_tables(repeats: int) -> tuple[list[str], dict]:

    from fem.continuum import ContinuumModel, MeshSpec
    from fem.continuum.detachment import adhesion_region, detach_along

    setup, poly, ray_targets = _default_case()
    d = ray_targets(poly, 48)[0]
    out = {"iteration": [], "ray": [], "rays": []}
    rows = ["| mesh | unknowns | one Newton iteration (ms) | one ray's detachment (s) |", "|---|---:|---:|---:|"]
    for f in (0.5, 1, 2, 3, 4, 5):
        spec = MeshSpec(int(60 * f), int(6 * f), int(6 * f))
        m = ContinuumModel(setup(spec))
        s = m.solve(*(0.02 * d))

        def iteration():
            rz, cache = m._reduced_residual(s.z, (s.f_t, s.f_n))
            m._factor.factorise(m._reduced_tangent(cache))
            m._factor.solve(-rz)

        t_it = median_time(iteration, repeats, warmup=False)
        out["iteration"].append((m.nz, t_it))
        t_ray = None
        if m.nz <= 3.5e4:
            t_ray = median_time(lambda: detach_along(m, d), 1, warmup=False)
            out["ray"].append((m.nz, t_ray))
        rows.append(f"| ({spec.n_along}, {spec.n_across}, {spec.n_pad}) | {m.nz} | {1e3 * t_it:.1f} | "
                    + (f"{t_ray:.2f} |" if t_ray is not None else "- |"))
    p_it = _fit_exponent(*zip(*out["iteration"]))
    p_ray = _fit_exponent(*zip(*out["ray"]))
    rows += ["", f"Fitted exponents (time ~ unknowns^p): one Newton iteration p = {p_it:.2f}; one ray p = {p_ray:.2f} "
             "(a 2-D sparse factorisation with a nested-dissection-like ordering: about 1.5; assembly: 1).", ""]
    rows += ["| rays | region, 2 workers (s) | load steps |", "|---:|---:|---:|"]
    for n in (6, 12, 24, 48, 96, 192):
        t0 = time.perf_counter()
        region = adhesion_region(setup(), ray_targets(poly, n), workers=2)
        t = time.perf_counter() - t0
        out["rays"].append((n, t))
        rows.append(f"| {n} | {t:.2f} | {sum(r.solves for r in region.rays)} |")
    p_rays = _fit_exponent(*zip(*out["rays"][2:]))
    rows += ["", f"Fitted exponent over 24–192 rays: p = {p_rays:.2f} (expected 1; below 24 rays the fixed cost of "
             "the two worker processes, each building the model, dominates)."]
    out["exponents"] = {"iteration": p_it, "ray": p_ray, "rays": p_rays}
    return rows, out


def _plot(scaling: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from common.io import write_bytes

    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    for key, label in (("iteration", "one Newton iteration"), ("ray", "one ray's detachment")):
        x, y = zip(*scaling[key])
        a.loglog(x, y, "o-", label=f"{label}, p = {scaling['exponents'][key]:.2f}")
    a.set_xlabel("2-D unknowns")
    a.set_ylabel("wall time (s)")
    a.legend(fontsize=8)
    x, y = zip(*scaling["rays"])
    b.loglog(x, y, "o-", label=f"region, 2 workers, p = {scaling['exponents']['rays']:.2f} (24-192)")
    b.set_xlabel("rays")
    b.legend(fontsize=8)
    fig.tight_layout()
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    write_bytes(path, buf.getvalue())


def main(argv=None) -> str:
    ap = Parser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=at_least(1), default=3)
    ap.add_argument("--baseline", default="e465b1d", help="commit of the previous solver ('' to skip)")
    ap.add_argument("--no-scaling", action="store_true")
    args = ap.parse_args(argv)
    from common.io import write_text

    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    region_rows, info = region_table(args.repeats, args.baseline or None)
    text = [f"Generated by `python bench/bench_continuum_region.py --repeats {args.repeats}` on {date} "
            f"(2 cores shared with other jobs; load average at the end {info['load_average'][0]:.1f}).", "",
            "## Region: 48 rays, mesh (60, 6, 6)", ""] + region_rows + [""]
    if "ratio" in info:
        text.append(f"Same answers: every bracket overlaps the baseline's: {info['brackets_overlap']}; largest relative "
                    f"difference of the 48 detachment loads {info['max_rel_difference']:.1e} (root tolerance 1e-4); "
                    f"same status on every ray: {info['same_status']}. Load steps: {info['solves']} "
                    f"(baseline {info['baseline_solves']}).")
    text += ["", f"Mesh accuracy: the largest relative change of the 48 detachment loads from (60, 6, 6) to (120, 12, 12) "
             f"is {100 * info['mesh_change']:.2f} % ({info['both_detached']} rays detached in both)."]
    text += ["", "## Linear algebra per Newton iteration", ""] + linear_algebra_table(args.repeats)
    if not args.no_scaling:
        rows, scaling = scaling_tables(args.repeats)
        text += ["", "## Scaling", ""] + rows
        _plot(scaling, ROOT / "docs" / "bench" / "continuum_scaling.png")
        text += ["", "![scaling](continuum_scaling.png)"]
    out = "\n".join(text) + "\n"
    print(out)
    write_text(ROOT / "docs" / "bench" / "detachment_bench.md", out)
    return out


if __name__ == "__main__":
    main()
