"""A setal array on rougher and rougher surfaces: how many setae attach after the preload, and the pull-off force.

The default tokay array (``calibration/default_array_scene.toml``: 400 setae of scattered length, canting and
curvature, two-spring setae FE-calibrated per seta, friction ``mu = 0.29``) on self-affine profiles (Hurst exponent
0.8) of growing RMS roughness, each driven along preload (20 µm), drag (10 µm) and a 300 µm pull at 60° (the default
array's best pull-off angle). The same setae (same seed) on every surface, and the same profile shape (same seed)
scaled to each RMS. Reported per RMS: the fraction of setae attached at the end of the preload, the effective modulus
along the normal there, and the largest force along the pull (docs/array.md).

    python examples/array_roughness.py [--out DIR] [--setae 400]

writes ``array_roughness.md`` (the table) into DIR; ``tests/test_array.py`` runs :func:`study` on 40 setae.
"""
import dataclasses
import math

import numpy as np

from calibration.array import array_spec, build_array, main_vertices, make_surface, polyline
from calibration.scene import default_array_scene
from reduced.array import drive, effective_modulus, tangent_stiffness

ANGLE = 60.0  # deg, the pull


def study(rms_um=(0.0, 0.5, 1.0, 2.0, 4.0, 8.0), setae: int = 400, steps: int = 1000) -> list:
    """One dict per RMS roughness (um): ``attached_after_preload``, ``E_vertical_Pa``, ``pull_off_N``."""
    scene = default_array_scene()
    base = dataclasses.replace(array_spec(scene.array, scene.source), setae=setae, steps=steps)
    arr, _ = build_array(scene, base)
    rows = []
    for rms in rms_um:
        spec = dataclasses.replace(base, surface="self-affine" if rms > 0 else "flat", rms_roughness_um=rms)
        surface = make_surface(spec, arr)
        pre, _ = polyline(main_vertices(spec, ANGLE, release=False)[:2], max(10, steps // 10))
        loaded = drive(arr, surface, pre)
        E = effective_modulus(tangent_stiffness(arr, loaded), arr, [0.0])[0]
        path, seg = polyline(main_vertices(spec, ANGLE, release=False), steps)
        run = drive(arr, surface, path)
        d = np.array([math.cos(math.radians(ANGLE)), math.sin(math.radians(ANGLE))])
        rows.append({"rms_um": rms, "attached_after_preload": float(loaded.attached[-1]), "E_vertical_Pa": float(E),
                     "pull_off_N": float(np.max(run.force[seg >= 2] @ d)),
                     "all_let_go": bool(run.attached[-1] == 0)})
    return rows


def table(rows) -> str:
    lines = ["| RMS roughness (µm) | attached after the preload | E_eff vertical (kPa) | pull-off at 60° (mN) |",
             "|---|---|---|---|"]
    lines += [f"| {r['rms_um']:g} | {r['attached_after_preload']:.3f} | {r['E_vertical_Pa'] / 1e3:.4g} | "
              f"{r['pull_off_N'] * 1e3:.4g}{'' if r['all_let_go'] else ' (still sliding)'} |" for r in rows]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    from _output import at_least, parser, run

    from common.io import write_text

    p = parser("array_roughness", __doc__.splitlines()[0])
    p.add_argument("--setae", type=at_least(1), default=400)
    args = p.parse_args()
    text = run("examples/array_roughness.py", lambda: table(study(setae=args.setae)))
    print(text, end="")
    print(f"wrote {run('examples/array_roughness.py', write_text, args.out / 'array_roughness.md', text)}")
