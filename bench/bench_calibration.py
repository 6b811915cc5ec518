"""Benchmarks of the calibration pipeline (medians over repeated runs; ratios against a baseline of the same run).

1. The main job's computation on the default scene: cold (no cache) against warm (FE results from the cache).
2. A 36-point sweep: one process (baseline) against all cores.

``python bench/bench_calibration.py [--repeat N]``; prints a Markdown table.
"""
import dataclasses
import os
import tempfile

from timing import Parser, at_least, median_time


def main() -> None:
    ap = Parser()
    ap.add_argument("--repeat", type=at_least(1), default=5)
    args = ap.parse_args()
    from calibration.cache import Cache
    from calibration.pipeline import compute
    from calibration.scene import default_scene
    from calibration.sweep import run_sweep

    scene = default_scene()
    compute(scene)  # warm-up: imports, first-call costs
    with tempfile.TemporaryDirectory() as tmp:
        cold = median_time(lambda: compute(scene, cache=Cache(None)), args.repeat, warmup=False)
        compute(scene, cache=Cache(tmp))
        warm = median_time(lambda: compute(scene, cache=Cache(tmp)), args.repeat, warmup=False)
        fe_only = dataclasses.replace(scene, outputs=("stiffness", "fit"))
        fe_cold = median_time(lambda: compute(fe_only, cache=Cache(None)), args.repeat, warmup=False)
        fe_warm = median_time(lambda: compute(fe_only, cache=Cache(tmp)), args.repeat, warmup=False)
    from calibration.scene import default_scene_text, parse_scene_text

    # 36 points on a fine mesh (P2 x 128) with 400 normal-load samples per region: ~50 ms of work per point
    text = default_scene_text().replace("elements = 32", "elements = 128").replace("n = 200", "n = 400") + \
        "\n[sweep.taper]\nstart = 0.3\nstop = 1.0\nn = 6\n[sweep.arc_angle_deg]\nstart = 0.0\nstop = 90.0\nn = 6\n"
    sweep_scene = parse_scene_text(text, "bench")
    cores = os.cpu_count() or 1

    def sweep(workers):
        with tempfile.TemporaryDirectory() as tmp:
            run_sweep(sweep_scene, tmp, workers=workers)

    serial = median_time(lambda: sweep(1), args.repeat, warmup=False)
    pooled = median_time(lambda: sweep(cores), args.repeat, warmup=False)
    print(f"| case (median of {args.repeat}) | time (s) | ratio to baseline |")
    print("|---|---|---|")
    print(f"| default scene, all outputs, no cache (baseline) | {cold:.3f} | 1 |")
    print(f"| default scene, all outputs, warm cache | {warm:.3f} | {warm / cold:.2f} |")
    print(f"| stiffness + Eq. 5 fit only, no cache (baseline) | {fe_cold:.4f} | 1 |")
    print(f"| stiffness + Eq. 5 fit only, warm cache | {fe_warm:.4f} | {fe_warm / fe_cold:.2f} |")
    print(f"| 36-point sweep, 1 process (baseline) | {serial:.3f} | 1 |")
    print(f"| 36-point sweep, {cores} processes | {pooled:.3f} | {pooled / serial:.2f} |")


if __name__ == "__main__":
    main()
