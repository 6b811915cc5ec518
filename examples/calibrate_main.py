"""The main job's steps as library calls: a tokay seta -> FE stiffnesses -> reduced parameters -> regions.

Run ``python examples/calibrate_main.py [--out DIR]`` (default ``./seta-out/calibrate_main``) for the full default
scene with every output (what ``seta run`` does); the functions below are what a calibration script calls, and ``tests/test_calibration_examples.py`` runs
them on a coarse mesh.
"""
import dataclasses
import math

from calibration.calibrate import calibrate, fit_from_path
from calibration.cache import Cache
from calibration.pipeline import compute, fe_guided_path, fe_stiffness, run
from calibration.scene import FESettings, default_scene


def steps(elements: int = 16, region_n: int = 60):
    """The pipeline step by step on the default seta; returns (calibration, Eq. 5 fit, gecko region, thesis region)."""
    scene = dataclasses.replace(default_scene(), fe=FESettings(elements=elements, fit_levels=4), region_n=region_n)
    cache = Cache(None)  # no cache: compute everything
    k = fe_stiffness(scene, cache)                        # fem.stiffness: K_f, K_m, K_c, K_g, K_t, beta_f, beta_m
    cal = calibrate(k, scene.contact)                      # -> k_c, k_g, eta, k_t, lam, theta0 (dimensionless)
    fit = fit_from_path(fe_guided_path(scene, k, cache), k, scene.contact)  # Eq. 5 on the large-deflection curve
    gecko = cal.gecko().adhesion_region(n=region_n, f_n_min=scene.f_n_min)
    thesis = scene.thesis.model().adhesion_region(n=region_n, f_n_min=scene.f_n_min)
    return cal, fit, gecko, thesis


def only_stiffness(elements: int = 16):
    """A scene that asks only for the stiffness table runs one FE step and no region."""
    scene = dataclasses.replace(default_scene(), outputs=("stiffness",), fe=FESettings(elements=elements))
    return compute(scene)


if __name__ == "__main__":
    from _output import parser
    from _output import run as guarded

    args = parser("calibrate_main", __doc__.splitlines()[0]).parse_args()
    cal, fit, gecko, thesis = guarded("examples/calibrate_main.py", steps)
    print(f"eta = {cal.eta:.4g}, k_c = {cal.k_c:.4g}, k_t = {cal.k_t:.4g}, theta0 = {math.degrees(cal.theta0):.3g} deg")
    print(f"Eq. 5: k1 = {fit.k1:.4g}, k2 = {fit.k2:.4g}, k3 = {fit.k3:.4g}, rms error {fit.rms_error:.2%}")
    print(f"area: calibrated {gecko.area:.4g}, thesis {thesis.area:.4g}; robustness {gecko.robustness:.4g}, "
          f"{thesis.robustness:.4g}")
    res, files = guarded("examples/calibrate_main.py", run, default_scene(), args.out)
    print(f"report: {files['report_html']}")
