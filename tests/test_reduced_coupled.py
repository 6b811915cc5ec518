"""The coupled reduced seta (reduced/coupled.py) on closed forms: the linear coupled guided beam, and an analytic
nonlinear response tabulated the way the calibration tabulates the beam (so that the interpolation's error, its
rate and the energy identity can be checked against the exact fields)."""
import math

import numpy as np
import pytest

from calibration.coupled import CoupledSettings, RayStates, _table
from reduced import CoupledSeta
from reduced.coupled import ResponseTable
from reduced.metrics import boundary_distance

THETA0, LAM = math.radians(45.0), 10.0
C = np.array([[5.5, -4.1], [-4.1, 3.4]])  # the default seta's linear guided compliance, rounded (symmetric, SPD)
A = np.array([-0.208, 0.112])  # its pad moment per unit load
B = np.array([[2.0, 0.3], [0.3, 1.0]])


def exact(ft, fn):
    """An analytic guided response with the default seta's linear part: W* = f.Cf/2 - (f.Bf)^(3/2) / 3 (a
    stiffening seta), u = grad W*, and a pad moment with a quadratic and a cubic remainder."""
    q = B[0, 0] * ft * ft + 2 * B[0, 1] * ft * fn + B[1, 1] * fn * fn
    sq = np.sqrt(q)
    u_t = C[0, 0] * ft + C[0, 1] * fn - sq * (B[0, 0] * ft + B[0, 1] * fn)
    u_n = C[1, 0] * ft + C[1, 1] * fn - sq * (B[1, 0] * ft + B[1, 1] * fn)
    m_c = A[0] * ft + A[1] * fn + 0.01 * (ft * ft - 0.5 * ft * fn + 2 * fn * fn) - 0.004 * fn ** 3
    w = 0.5 * (ft * (C[0, 0] * ft + C[0, 1] * fn) + fn * (C[1, 0] * ft + C[1, 1] * fn)) - q ** 1.5 / 3
    return m_c, u_t, u_n, w


def analytic_model(n_rays: int, r_end=1.2, steps=40, n_r=40, sectors=()) -> CoupledSeta:
    """The analytic response tabulated on ``n_rays`` rays; ``sectors``: ``(lo_deg, hi_deg, r_end, end)``, rays in
    that sector end early for that reason (a fold, the window), as the beam's rays do."""
    rays = []
    for phi in np.linspace(-math.pi, math.pi, n_rays, endpoint=False):
        top, end = r_end, "detached"
        for lo, hi, r_stop, why in sectors:
            if lo <= math.degrees(phi) <= hi:
                top, end = r_stop, why
        r = np.linspace(0.0, top, steps + 1)
        m_c, u_t, u_n, _ = exact(r * math.cos(phi), r * math.sin(phi))
        rays.append(RayStates(float(phi), r, m_c, u_t, u_n, end))
    table = _table(rays, C, A, CoupledSettings(n_r=n_r, r_scale=0.05), LAM)
    return CoupledSeta(THETA0, LAM, C, A, table, {"f_n_min": -0.5})


@pytest.fixture(scope="module")
def model():
    return analytic_model(48)


def test_linear_coupled_seta_is_the_linear_guided_beam():
    lin = CoupledSeta(THETA0, LAM, C, A)
    ft, fn = np.array([0.03, -0.02, 0.005]), np.array([0.01, 0.04, -0.03])
    e = lin.equilibrium(ft, fn)
    np.testing.assert_allclose(e.m_c, A[0] * ft + A[1] * fn, rtol=1e-15)
    u = C @ np.vstack([ft, fn])
    np.testing.assert_allclose(e.u_t, u[0], rtol=1e-14)
    np.testing.assert_allclose(e.energy, 0.5 * (ft * u[0] + fn * u[1]), rtol=1e-13)  # U = f.Cf/2, exact
    # the region's boundary in closed form: r = 1 / (sin phi + 6 lam |a . e|)
    phi = np.linspace(-3, 3, 25)
    r, status = lin.detachment_along(phi)
    denom = np.sin(phi) + 6 * LAM * np.abs(A[0] * np.cos(phi) + A[1] * np.sin(phi))
    np.testing.assert_allclose(r, np.where(denom > 0, 1 / denom, np.inf), rtol=1e-15)


def test_exact_in_the_linear_limit(model):
    # the table holds only O(|f|^2) remainders: at |f| = 1e-9 the relative departure from (C, a) is O(1e-9)
    for phi in np.linspace(-3.1, 3.1, 13):
        ft, fn = 1e-9 * math.cos(phi), 1e-9 * math.sin(phi)
        resp = model.response(ft, fn)
        u = C @ [ft, fn]
        assert abs(resp["m_c"] - (A[0] * ft + A[1] * fn)) <= 1e-9 * np.linalg.norm(A) * 1e-9
        assert math.hypot(resp["u_t"] - u[0], resp["u_n"] - u[1]) <= 1e-8 * math.hypot(*u)


def test_interpolation_error_falls_at_third_order_or_better():
    # the cubic Hermite between rays: exact phi-derivatives for W*, finite-difference ones for m_c (order 3)
    rng = np.random.default_rng(1)
    r, phi = rng.uniform(0.05, 1.1, 400), rng.uniform(-math.pi, math.pi, 400)
    ft, fn = r * np.cos(phi), r * np.sin(phi)
    m_ex, ut_ex, un_ex, _ = exact(ft, fn)
    errs = []
    for n in (24, 48, 96):
        resp = analytic_model(n, n_r=160).response(ft, fn)
        errs.append((np.abs(resp["m_c"] - m_ex).max(), np.hypot(resp["u_t"] - ut_ex, resp["u_n"] - un_ex).max()))
    errs = np.array(errs)
    rates = np.log2(errs[:-1] / errs[1:])
    assert np.all(rates[:, 0] > 2.7), rates  # m_c
    assert np.all(rates[:, 1] > 2.7), rates  # u = grad W*
    assert errs[-1, 0] < 1e-5 and errs[-1, 1] < 1e-4


def test_stored_energy_equals_work_on_any_path_and_a_loop_does_none(model):
    # u is the gradient of the interpolated W*, so int f.du is path independent: the trapezoidal work
    # converges to U = f.u - W* at second order, and a closed loop does no work
    pts = [[0.02, 0.03], [-0.01, 0.05], [0.005, 0.06], [0.02, 0.04]]
    gaps = []
    for n in (50, 100, 200):
        path = model.load_path(pts, n=n)
        assert np.all(path.stuck)
        gaps.append(abs(path.total_work - path.final_energy))
    assert gaps[-1] < 1e-8 and math.log2(gaps[0] / gaps[1]) > 1.8 and math.log2(gaps[1] / gaps[2]) > 1.8
    loop = model.load_path([[0.02, 0.02], [-0.01, 0.04], [0.02, 0.02]], n=400)
    assert abs(loop.total_work - loop.work[np.searchsorted(loop.t, 1.0)]) < 1e-6  # back at the same load


def test_loads_beyond_the_table_are_not_computed(model):
    e = model.equilibrium(np.array([0.1, 2.0]), np.array([0.1, 0.0]))
    assert e.admissible.tolist() == [True, False]
    assert math.isnan(float(e.energy[1])) and not e.stuck[1]
    assert model.coverage(2.0, 0.0).item() == "detached"
    with pytest.raises(Exception, match="leaves the tabulated loads"):
        CoupledSeta(THETA0, 1e-3, C, A, model.table, model.source).load_path([[2.0, 0.0]], n=50)


def test_region_matches_the_exact_boundary(model):
    # the boundary of the analytic response by an independent root finder on the exact fields
    from scipy.optimize import brentq

    region = model.adhesion_region(n=200)
    assert region.closed
    phi = np.linspace(-math.pi, math.pi, 37)[:-1]
    r_model, status = model.detachment_along(phi)
    for p, rm in zip(phi, r_model):
        g = lambda r: r * math.sin(p) + 6 * LAM * abs(exact(r * math.cos(p), r * math.sin(p))[0]) - 1  # noqa: E731
        r_grid = np.linspace(1e-6, 1.2, 400)
        vals = np.array([g(x) for x in r_grid])
        if not np.any(vals >= 0):  # no release within the tabulated loads: the model must not claim one
            assert not np.isfinite(rm) or rm > 1.15
            continue
        k = int(np.argmax(vals >= 0))
        r_exact = brentq(g, r_grid[k - 1], r_grid[k], xtol=1e-14)
        # the exact criterion at the model's boundary: off by the interpolation error of 6 lam m_c only
        assert abs(g(rm)) < 1e-3 and abs(rm - r_exact) < 1e-3 * r_exact


def test_detachment_is_the_first_crossing_of_the_interpolated_criterion(model):
    # the refinement against an independent first-crossing search on the same interpolated criterion (a dense
    # scan, then bisection with brentq): the first crossing, to 1e-11, and never below it
    from scipy.optimize import brentq

    phi = np.linspace(-math.pi, math.pi, 181)[:-1]
    r_model, status = model.detachment_along(phi)
    reach, _ = model._splines.reach(phi)
    checked = 0
    for p, rm, top in zip(phi, r_model, reach):
        g = lambda r: model.criterion(r * math.cos(p), r * math.sin(p)) - 1.0  # noqa: E731
        r_grid = np.linspace(0.0, top, 4001)
        vals = g(r_grid)
        if not np.any(vals >= 0):
            assert not np.isfinite(rm)
            continue
        k = int(np.argmax(vals >= 0))
        first = brentq(lambda r: float(g(np.array(r))), r_grid[k - 1], r_grid[k], xtol=1e-15, rtol=1e-15)
        assert first * (1 - 1e-14) <= rm <= first * (1 + 1e-11), (p, rm, first)  # brentq: to 1e-15
        assert float(g(np.array(rm))) >= -1e-14
        checked += 1
    assert checked > 100


def test_region_polygon_is_kept_and_reused(model):
    a = model.adhesion_region(n=200)
    assert 720 in model._polygons and "720 load rays" in a.method
    poly, status = model._polygons[720]
    assert not poly.flags.writeable and not status.flags.writeable
    ad = model.adhesion_region(n=200, rays="adaptive")
    poly, status, info = model._polygons["adaptive"]
    assert not poly.flags.writeable and not status.flags.writeable and info["rays"] == len(status)
    assert f"{info['rays']} load rays placed adaptively" in ad.method
    b = model.adhesion_region(n=200)
    np.testing.assert_array_equal(a.f_t_min, b.f_t_min)
    np.testing.assert_array_equal(a.f_t_max, b.f_t_max)
    fresh = CoupledSeta(model.theta0, model.lam, model.compliance, model.moment_gain, model.table, model.source)
    assert not fresh._polygons
    np.testing.assert_array_equal(fresh.adhesion_region(n=200).f_t_max, a.f_t_max)
    c = model.adhesion_region(n=200, rays=360)  # another ray count is another polygon
    assert 360 in model._polygons and not np.array_equal(c.f_t_max, a.f_t_max, equal_nan=True)


def _dense_reference(model, n=5760):
    """An independent dense sampling of the same model's region: ``n`` uniform rays (offset half a step: never on a
    tabulated ray, where the reach is that ray's alone) and three rounds homing in on the tongue's tip."""
    from reduced.coupled_region import _home_in_on_top

    phi = -math.pi + (np.arange(n) + 0.5) * 2 * math.pi / n
    r, status = model.boundary_along(phi)
    phi, r, status = _home_in_on_top(model, phi, r, status, rounds=3, per_round=128)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi)]), status


@pytest.mark.parametrize("sectors", [(), ((-128.0, -112.0, 0.5, "window"), (-96.0, -88.0, 0.12, "fold"))],
                         ids=["all rays detach", "a window and a fold sector"])
def test_adaptive_rays_are_as_accurate_as_the_uniform_ones_with_fewer_rays(sectors):
    # against an independent dense sampling (5760 rays + the tip's homing) of the same model: the adaptive rays
    # (rays="adaptive") against the 720 uniform + 128 homing rays (the default)
    from reduced.coupled_region import ray_polygon
    from reduced.metrics import compare_regions

    m = analytic_model(48, sectors=sectors)
    fine, fine_status = _dense_reference(m)
    region = m.adhesion_region(n=400, rays="adaptive")
    poly, status, info = m._polygons["adaptive"]
    old, old_status = ray_polygon(m, 720)
    new_iou = compare_regions(poly, fine, n_lines=2000)["iou"]  # in the window -0.5 <= f_n <= 1, as the rows
    old_iou = compare_regions(old, fine, n_lines=2000)["iou"]
    new_d, old_d = boundary_distance(poly, fine), boundary_distance(old, fine)
    assert new_iou >= 0.9995 and new_d <= 1e-3, (new_iou, new_d)
    assert new_iou >= old_iou - 2e-5 and new_d <= old_d + 1e-4, (new_iou, old_iou, new_d, old_d)
    assert info["rays"] < 848 and info["unconverged"] <= 6
    # every way a ray ends is found, and the rows' uncertified sides (a 'window' ray on their edge) agree with the
    # dense sampling's to a row or two (where the sector's edge crosses a row)
    assert set(status.tolist()) == set(fine_status.tolist()) == set(old_status.tolist())
    dense = m.adhesion_region(n=400, rays=5760)
    for side in ("open_min", "open_max"):
        assert np.sum(getattr(region, side) != getattr(dense, side)) <= 2
    assert bool(np.any(region.open_min | region.open_max)) == ("window" in fine_status.tolist())
    # the region states its rays and its sampling error, and the error is not understated by more than the gap
    # to the dense sampling's own resolution
    assert f"{info['rays']} load rays placed adaptively" in region.method
    assert f"sampling error <= {info['error']:.1e}" in region.method
    assert info["error"] <= 2e-4


def test_region_sizes_are_capped_before_any_work(model):
    import tracemalloc

    tracemalloc.start()
    for kw, word in (({"n": 10 ** 7}, "n"), ({"rays": 10 ** 7}, "rays")):
        with pytest.raises(ValueError, match=rf"^{word}: expected .*got 10000000"):
            model.adhesion_region(**kw)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 1e6
    with pytest.raises(ValueError, match=r"^rays: expected an integer in \[16, 100000\] or 'adaptive', got 'dense'"):
        model.adhesion_region(rays="dense")


def test_bad_parameters_name_what_is_wrong():
    with pytest.raises(ValueError, match="symmetric"):
        CoupledSeta(THETA0, LAM, [[1.0, 0.5], [0.2, 1.0]], A)
    with pytest.raises(ValueError, match="positive definite"):
        CoupledSeta(THETA0, LAM, [[1.0, 2.0], [2.0, 1.0]], A)
    with pytest.raises(ValueError, match="moment_gain"):
        CoupledSeta(THETA0, LAM, C, [1.0])
    with pytest.raises(ValueError, match="theta0"):
        CoupledSeta(2.0, LAM, C, A)
    with pytest.raises(ValueError, match=r"gw: expected shape \(10, n_r >= 4\), got \(10, 3\)"):
        ResponseTable(np.linspace(0, 6, 10), np.ones(10), *(np.zeros((10, 3)),) * 5, ("detached",) * 10, 0.1)


def test_table_round_trips_through_json(model):
    import json

    d = json.loads(json.dumps(model.table.as_dict()))
    again = CoupledSeta(THETA0, LAM, C, A, ResponseTable.from_dict(d), model.source)
    ft, fn = np.array([0.1, -0.05]), np.array([0.2, -0.02])
    np.testing.assert_array_equal(again.criterion(ft, fn), model.criterion(ft, fn))
