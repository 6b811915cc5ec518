"""Speed of the reduced models against a plain scalar ``scipy.optimize.brentq`` loop, in the same run.

Targets (issue "reduced/"): a two-spring region with 2,000 f_n samples in under 2 ms; a 512 x 512 energy
map in under 0.3 s; robustness in under 5 ms. Medians over repeated runs; the machine is noisy, so the
ratio against the baseline measured in the same run is the figure to compare between runs.

    python bench/bench_reduced.py [--repeat 15] [--json docs/bench/reduced.json]
"""
from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time

import numpy as np
from scipy.optimize import brentq

from reduced import GeckoSeta
from common.io import write_text
from timing import Parser, at_least, median_time

MODEL = GeckoSeta(math.pi / 4, 10, 0.0375, eta=0.1, k_t=5)   # Fig. 3.7b parameters
INEXTENSIBLE = GeckoSeta(math.pi / 4, 10, 0.0375, eta=0.1)  # the same, k_t = inf
N_FN = 2000
GRID = 512


def brentq_region(model, f_n):
    """Baseline: for each f_n and side, the boundary rotation is known (m_c = +-m*), and brentq finds the
    f_t that balances the moment (Eq. 9-10) — the thesis's 'solve numerically for a given f_n'."""
    th0, lam, K, kt, share = model.theta0, model.lam, model.stiffness, model.k_t, model.eta / (1 + model.eta)
    out = np.empty((f_n.size, 2))
    for i, fn in enumerate(f_n):
        m_star = (1 - fn) / (6 * lam)
        for j, sign in enumerate((1.0, -1.0)):
            dth = sign * m_star / share / K
            th = th0 + dth

            def r(ft):
                eps = (ft * math.cos(th) + fn * math.sin(th)) / kt
                return K * dth - (1 + eps) * (fn * math.cos(th) - ft * math.sin(th))

            out[i, j] = brentq(r, -20.0, 20.0, xtol=1e-14) if r(-20.0) * r(20.0) < 0 else math.nan
    return out


def brentq_map(model, f_t, f_n):
    """Baseline for the map: one brentq per grid point on the rotation (bracket [-theta0, pi - theta0])."""
    th0, K, kt = model.theta0, model.stiffness, model.k_t
    out = np.full((f_n.size, f_t.size), np.nan)
    for i, fn in enumerate(f_n):
        for j, ft in enumerate(f_t):
            def r(x):
                th = th0 + x
                eps = (ft * math.cos(th) + fn * math.sin(th)) / kt
                return K * x - (1 + eps) * (fn * math.cos(th) - ft * math.sin(th))
            a, b = -th0 + 1e-9, math.pi - th0 - 1e-9
            if r(a) * r(b) < 0:
                out[i, j] = brentq(r, a, b, xtol=1e-13)
    return out


def run(repeat: int) -> dict:
    f_n = np.linspace(-0.5, 1.0, N_FN)
    ft_axis = np.linspace(-0.5, 2.5, GRID)
    fn_axis = np.linspace(-0.5, 1.0, GRID)
    region = MODEL.adhesion_region(n=N_FN)
    res = {
        "region_2000_s": median_time(lambda: MODEL.adhesion_region(n=N_FN), repeat),
        # the same seta inextensible (the closed form, no branch solves): the extensible region's cost over it
        "region_2000_inextensible_s": median_time(lambda: INEXTENSIBLE.adhesion_region(n=N_FN), repeat),
        "region_2000_brentq_s": median_time(lambda: brentq_region(MODEL, f_n), max(3, repeat // 5)),
        "robustness_s": median_time(_robustness_only, repeat),
        "energy_map_512_s": median_time(lambda: MODEL.energy_map(ft_axis, fn_axis), max(3, repeat // 3)),
    }
    # the brentq map baseline is slow: time a 64 x 64 corner of the same grid and scale by the point count
    sub_t, sub_n = ft_axis[::8], fn_axis[::8]
    t = median_time(lambda: brentq_map(MODEL, sub_t, sub_n), 3)
    res["energy_map_512_brentq_s_scaled"] = t * (GRID * GRID) / (sub_t.size * sub_n.size)
    # agreement of the fast boundary with the brentq one
    ref = brentq_region(MODEL, region.f_n)
    ok = np.isfinite(region.f_t_min) & np.isfinite(ref[:, 0])
    res["region_max_abs_diff_vs_brentq"] = float(np.max(np.abs(region.f_t_min[ok] - ref[ok, 0])))
    res["ratio_region"] = res["region_2000_brentq_s"] / res["region_2000_s"]
    res["ratio_extensible_over_inextensible"] = res["region_2000_s"] / res["region_2000_inextensible_s"]
    res["ratio_energy_map"] = res["energy_map_512_brentq_s_scaled"] / res["energy_map_512_s"]
    res["repeat"] = repeat
    res["python"] = platform.python_version()
    res["date"] = time.strftime("%Y-%m-%d")
    return res


_ROB_REGION = MODEL.adhesion_region(n=400)


def _robustness_only():
    """Robustness of a fresh region object each time (the cached value is not reused)."""
    from reduced.robustness import largest_inscribed_circle

    r = _ROB_REGION
    keep = (r.f_n >= 0) & np.isfinite(r.f_t_min)
    return largest_inscribed_circle(r.f_n[keep], r.f_t_min[keep], r.f_t_max[keep])


def main(argv=None):
    ap = Parser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=at_least(1), default=15)
    ap.add_argument("--json", default=None, help="also write the results to this JSON file")
    args = ap.parse_args(argv)
    res = run(args.repeat)
    rows = [("two-spring region, 2000 f_n", res["region_2000_s"], res["region_2000_brentq_s"], 2e-3),
            ("  the same, k_t = inf (closed form)", res["region_2000_inextensible_s"], None, 2e-3),
            ("energy map 512 x 512", res["energy_map_512_s"], res["energy_map_512_brentq_s_scaled"], 0.3),
            ("robustness (400-sample region)", res["robustness_s"], None, 5e-3)]
    print("| case | median | brentq baseline | ratio | target |")
    print("|---|---|---|---|---|")
    for name, t, base, target in rows:
        b = f"{base * 1e3:.1f} ms" if base else "-"
        r = f"{base / t:.2g}x" if base else "-"
        print(f"| {name} | {t * 1e3:.2f} ms | {b} | {r} | {target * 1e3:g} ms |")
    print(f"\nboundary agreement with brentq: max |df_t| = {res['region_max_abs_diff_vs_brentq']:.2e}")
    print(f"extensible region / inextensible region, same run: {res['ratio_extensible_over_inextensible']:.1f}x")
    if args.json:
        write_text(args.json, json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
