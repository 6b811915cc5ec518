"""A sweep: how the taper and the arc angle of a seta set eta, k_c, k_t, the region's area and its robustness.

``python examples/calibrate_sweep.py [--out DIR]`` (default ``./seta-out/calibrate_sweep``) runs a 6 x 4 grid on all cores with the coupled reduced seta's region
(the default model, about 1 s of FE rays a point, the two-spring region beside it); ``sweep(out, n_taper, n_arc,
model="two-springs")`` is what ``tests/test_calibration_examples.py`` runs at small size.
"""
from calibration.scene import default_scene_text, parse_scene
from calibration.sweep import run_sweep
from common.toml import loads_toml

def scene(n_taper: int = 6, n_arc: int = 4, region_n: int = 100, model: str = "coupled"):
    """The default scene's seta and pad (calibration/default_scene.toml) with a taper x arc-angle sweep of the
    region of ``model`` (``"coupled"`` or ``"two-springs"``)."""
    default = loads_toml(default_scene_text(), "default_scene.toml")
    return parse_scene({"seta": default["seta"], "contact": default["contact"], "fe": {"elements": 16},
                        "region": {"n": region_n},
                        "sweep": {"model": model, "taper": {"start": 0.15, "stop": 1.0, "n": n_taper},
                                  "arc_angle_deg": {"start": 0.0, "stop": 90.0, "n": n_arc}}}, "calibrate_sweep.py")


def sweep(out, n_taper: int = 6, n_arc: int = 4, region_n: int = 100, workers=None, model: str = "coupled"):
    """Run the taper x arc-angle sweep into ``out``; returns the :class:`calibration.sweep.SweepResult`."""
    return run_sweep(scene(n_taper, n_arc, region_n, model), out, workers=workers)


if __name__ == "__main__":
    from _output import parser, run

    args = parser("calibrate_sweep", __doc__.splitlines()[0]).parse_args()
    res = run("examples/calibrate_sweep.py", sweep, args.out)
    print(f"{res.n_points} points, {res.n_resumed} resumed; figure: {res.files['figure']}")
    for p in res.points:
        print(", ".join(f"{k} = {v:.4g}" for k, v in p.items() if isinstance(v, float)))
