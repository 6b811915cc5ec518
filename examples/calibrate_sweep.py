"""A sweep: how the taper and the arc angle of a seta set eta, k_c, k_t, the region's area and its robustness.

``python examples/calibrate_sweep.py [OUT]`` runs a 6 x 4 grid on all cores; ``sweep(out, n_taper, n_arc)`` is
what ``tests/test_calibration_examples.py`` runs at small size.
"""
import sys

from calibration.scene import parse_scene_text
from calibration.sweep import run_sweep

SCENE = """
[seta]
shape = "arc"
length = 110e-6
arc_angle_deg = 60.0
chord_angle_deg = 45.0
section = "circle"
diameter = [4.2e-6, 1.68e-6]
modulus = 1.6e9
poisson = 0.3
[contact]
sigma_ad = 1.0e6
pad_width = 10.5e-6
pad_depth = 4.2e-6
[fe]
elements = 16
[region]
n = {region_n}
[sweep.taper]
start = 0.15
stop = 1.0
n = {n_taper}
[sweep.arc_angle_deg]
start = 0.0
stop = 90.0
n = {n_arc}
"""


def sweep(out, n_taper: int = 6, n_arc: int = 4, region_n: int = 100, workers=None):
    """Run the taper x arc-angle sweep into ``out``; returns the :class:`calibration.sweep.SweepResult`."""
    text = SCENE.format(n_taper=n_taper, n_arc=n_arc, region_n=region_n)
    return run_sweep(parse_scene_text(text, "calibrate_sweep.py"), out, workers=workers)


if __name__ == "__main__":
    res = sweep(sys.argv[1] if len(sys.argv) > 1 else "seta-sweep")
    print(f"{res.n_points} points, {res.n_resumed} resumed; figure: {res.files['figure']}")
    for p in res.points:
        print(", ".join(f"{k} = {v:.4g}" for k, v in p.items() if isinstance(v, float)))
