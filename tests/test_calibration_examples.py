"""The calibration examples (issue 4, item 7) at small size: the main job's steps, a sweep, an inverse design."""

import pytest


def test_main_job_steps():
    import calibrate_main as ex

    cal, fit, gecko, thesis = ex.steps(elements=12, region_n=40)
    assert cal.eta == pytest.approx(1 / (cal.beta_m - 1), rel=1e-8)  # docs/model.md (Maxwell-Betti)
    assert fit.k1 == pytest.approx(cal.k_single, rel=5e-3) and fit.rms_error < 0.01  # cubic terms absorb large rotation
    assert gecko.area > 0 and thesis.area > 0
    res = ex.only_stiffness(elements=12)
    assert res.computed == ("stiffness",) and res.regions == {}


def test_sweep_example(tmp_path):
    import calibrate_sweep as ex

    res = ex.sweep(tmp_path, n_taper=2, n_arc=2, region_n=30, workers=1, model="two-springs")
    assert res.n_points == 4 and res.n_failed == 0
    assert res.maps["eta"][0, 0] < res.maps["eta"][1, 0]  # more taper (smaller tip) -> smaller eta
    assert (tmp_path / "sweep.png").is_file()


def test_design_example():
    import calibrate_design as ex

    keratin = ex.thesis_targets(elements=12, starts=1)
    assert not keratin.feasible  # eta = 0.1 with k_c = 0.0375 is out of reach at keratin's modulus
    free = ex.thesis_targets((0.5e9, 50e9), elements=12, starts=1)
    assert free.feasible and abs(free.rel_errors["eta"]) < 1e-3 and abs(free.rel_errors["k_c"]) < 1e-3
    # eta = 1/(beta_m - 1) = 0.1 needs beta_m = 11 (docs/model.md)
    assert free.achieved["beta_m"] == pytest.approx(11.0, rel=2e-3)  # eta met to 1e-3 -> beta_m to ~1e-3
