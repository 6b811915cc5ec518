"""Speed of the setal array (reduced.array.drive): N setae x the backing's steps, vectorised over setae, against
the same setae driven one at a time (a one-seta array each), measured in the same run.

Target (issue 13): 10,000 setae x 1,000 backing steps in under 10 s on one core. The array is the default tokay
array (``calibration/default_array_scene.toml``: scattered length, canting and curvature, FE-calibrated two-spring
setae, a self-affine surface, friction) with N setae; the path is its main path (preload, drag, pull, release).
The baseline drives ``--subset`` of the setae one by one over the same path and scales its time by N / subset.
Memory: the peak of ``tracemalloc`` during ``drive`` (no snapshots) over N.

    python bench/bench_array.py [--setae 10000] [--steps 1000] [--repeat 3] [--json docs/bench/array.json]
        [--png docs/bench/array_scaling.png]
"""
from __future__ import annotations

import dataclasses
import json
import platform
import sys
import time
import tracemalloc

import numpy as np

from calibration.array import array_spec, build_array, main_vertices, make_surface, polyline
from calibration.scene import default_array_scene
from common.io import write_text
from reduced.array import SetalArray, TwoSpringSetae, drive
from timing import Parser, at_least, median_time


def setup(n: int, steps: int):
    scene = default_array_scene()
    spec = dataclasses.replace(array_spec(scene.array, scene.source), setae=n, steps=steps)
    arr, _ = build_array(scene, spec)
    return arr, make_surface(spec, arr), polyline(main_vertices(spec), steps)[0]


def one(arr: SetalArray, i: int) -> SetalArray:
    s = arr.setae
    setae = TwoSpringSetae(*(np.atleast_1d(getattr(s, k)[i]) for k in ("theta0", "lam", "k_c", "k_g", "k_t")))
    return SetalArray(setae, arr.length[i:i + 1], arr.root_s[i:i + 1], arr.force_scale, arr.area / arr.n, arr.friction)


def main(argv=None) -> int:
    p = Parser(description=__doc__.splitlines()[0])
    p.add_argument("--setae", type=at_least(1), default=10_000)
    p.add_argument("--steps", type=at_least(1), default=1000)
    p.add_argument("--repeat", type=at_least(1), default=3)
    p.add_argument("--subset", type=at_least(1), default=20, help="setae driven one by one for the baseline")
    p.add_argument("--scaling", type=at_least(1), nargs="*", default=[1000, 3000, 10000, 30000])
    p.add_argument("--json", default=None)
    p.add_argument("--png", default=None)
    a = p.parse_args(argv)
    arr, surf, path = setup(a.setae, a.steps)
    t_arr = median_time(lambda: drive(arr, surf, path), repeat=a.repeat)
    run = drive(arr, surf, path)
    sub = np.linspace(0, arr.n - 1, a.subset).astype(int)
    t_sub = median_time(lambda: [drive(one(arr, i), surf, path) for i in sub], repeat=1)
    t_loop = t_sub * arr.n / a.subset
    tracemalloc.start()
    drive(arr, surf, path)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    scaling = []
    for n in a.scaling:
        arr_n, surf_n, path_n = setup(n, a.steps)
        scaling.append((n, median_time(lambda: drive(arr_n, surf_n, path_n), repeat=1)))
    out = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "python": sys.version.split()[0],
           "machine": platform.machine(), "setae": arr.n, "steps": len(path) - 1, "repeat": a.repeat,
           "array_s": t_arr, "one_by_one_s_scaled": t_loop, "one_by_one_subset": a.subset, "ratio": t_loop / t_arr,
           "peak_bytes_per_seta": peak / arr.n, "attached_max": float(run.attached.max()),
           "sliding_max": float(run.sliding.max()), "target_s": 10.0, "scaling": scaling}
    print(json.dumps(out, indent=2))
    if a.json:
        write_text(a.json, json.dumps(out, indent=2) + "\n")
    if a.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from common.io import atomic

        fig, ax = plt.subplots(figsize=(5.5, 4))
        ns, ts = zip(*scaling)
        ax.loglog(ns, ts, "o-", label=f"drive, {len(path) - 1} steps")
        ax.loglog(ns, np.array(ns) * t_sub / a.subset, "--", label="one seta at a time (scaled)")
        ax.axhline(10.0, color="k", lw=0.8, ls=":", label="target 10 s at 10,000")
        ax.set_xlabel("setae")
        ax.set_ylabel("time (s)")
        ax.legend()
        ax.set_title("setal array: default tokay array, main path")
        fig.tight_layout()
        atomic(a.png, lambda q: fig.savefig(q, dpi=100, format="png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
