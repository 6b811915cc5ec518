"""The rows near the tongue's tip of the coupled regions (reduced/coupled_region.py, ``_TipLadder``): the tip lies
between two rays, higher than both, so rows between the polygon's top and ``f_n = 1`` hold stuck loads the polygon's
chord cuts off. They were flagged ``empty`` (the default seta, ``f_n_min = 0.99999``: 49 of 50 rows, area 0) until rays
refine the tip while a row lies there. Checked against the stuck intervals of the rows found through the public
``criterion`` and ``equilibrium`` alone (:func:`brute_rows`)."""
import math

import numpy as np
import pytest

import reduced.coupled_region as cr
from calibration.coupled import CoupledSettings, RayStates, _table
from reduced import CoupledSeta
from reduced.padded import PaddedSeta

THETA0, LAM = math.radians(45.0), 10.0
C = np.array([[5.5, -4.1], [-4.1, 3.4]])  # the default seta's linear guided compliance, rounded (SPD)
A = np.array([-0.208, 0.112])  # its pad moment per unit load: zero along atan2(0.208, 0.112) = 61.7 deg


def tabulated_linear(n_rays: int = 96, fold_at: float | None = None) -> CoupledSeta:
    """The linear coupled guided beam tabulated on ``n_rays`` rays as the calibration tabulates the beam (each ray to
    ``|f| = 1.5``, past its detachment): its tongue reaches ``f_n = 1`` at ``|f| = 1 / sin(61.7 deg)`` = 1.136, where
    the seta stands at 80 deg (admissible). With ``fold_at``, the rays within 8 deg of the zero-moment direction end
    in a fold at that magnitude (the tongue cut short)."""
    phi0 = math.atan2(-A[0], A[1])
    rays = []
    for phi in np.linspace(-math.pi, math.pi, n_rays, endpoint=False):
        near = fold_at is not None and abs(math.remainder(phi - phi0, 2 * math.pi)) < math.radians(8.0)
        r = np.linspace(0.0, fold_at if near else 1.5, 41)
        ft, fn = r * math.cos(phi), r * math.sin(phi)
        u = C @ np.vstack([ft, fn])
        rays.append(RayStates(float(phi), r, A[0] * ft + A[1] * fn, u[0], u[1], "fold" if near else "detached"))
    return CoupledSeta(THETA0, LAM, C, A, _table(rays, C, A, CoupledSettings(n_r=40, r_scale=0.05), LAM),
                       {"f_n_min": -0.5})


def _stuck(model, ft, fn, samples=48):
    """Stuck by the definition, through public methods only: admissible at the load, ``f_n < 1``, and the criterion
    below 1 at ``samples`` loads evenly along the proportional path from zero to it (near the tip the criterion
    rises along the path to its end: no crossing hides between the samples)."""
    t = np.linspace(0.0, 1.0, samples)[1:]
    crit = model.criterion(ft[:, None] * t, fn[:, None] * t)
    # (a padded seta's loads are admissible where its coupled seta's are: PaddedSeta.equilibrium, whose own stuck
    # flag would search each load's ray)
    admissible = getattr(model, "seta", model).equilibrium(ft, fn).admissible
    return (fn < 1.0) & admissible & np.all(crit < 1.0, axis=1)


def brute_rows(model, f_n, ft_lo, ft_hi, steps=40):
    """``(lo, hi, stuck)``: the stuck interval of each row ``f_n`` around its zero-moment load (bisected in ``f_t``
    from ``[ft_lo, ft_hi]`` on the sign of the public ``response``'s ``m_c``), its edges bisected ``steps`` times on
    :func:`_stuck` (NaN where the zero-moment load is not stuck)."""
    lo, hi = np.full(f_n.shape, float(ft_lo)), np.full(f_n.shape, float(ft_hi))
    s_lo = np.sign(model.response(lo, f_n)["m_c"])
    assert np.all(s_lo * np.sign(model.response(hi, f_n)["m_c"]) < 0)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        same = np.sign(model.response(mid, f_n)["m_c"]) == s_lo
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    f0 = 0.5 * (lo + hi)
    ok = _stuck(model, f0, f_n)
    edges = []
    for side in (-1.0, 1.0):
        w = 1e-3 * np.maximum(1.0 - f_n, 1e-12)
        for _ in range(60):
            far = _stuck(model, f0 + side * w, f_n)
            if not far.any():
                break
            w = np.where(far, 2.0 * w, w)
        a, b = f0.copy(), f0 + side * w  # a stuck, b not
        for _ in range(steps):
            mid = 0.5 * (a + b)
            s = _stuck(model, mid, f_n)
            a, b = np.where(s, mid, a), np.where(s, b, mid)
        edges.append(np.where(ok, 0.5 * (a + b), np.nan))
    return edges[0], edges[1], ok


def _check_rows(model, region, atol, area_rtol):
    """The region's rows below ``f_n = 1`` against :func:`brute_rows`: every row the brute force finds stuck loads on
    is neither empty nor NaN, its edges within ``atol`` of the brute force's, the area within ``area_rtol``."""
    f_n = region.f_n[:-1]
    top = region.f_t_min[np.isfinite(region.f_t_min)][-1]
    lo, hi, ok = brute_rows(model, f_n, top - 0.02, top + 0.02)
    assert ok.all()  # (the tongue holds stuck loads right up to f_n = 1 on these models)
    assert not region.empty[:-1].any()
    np.testing.assert_allclose(region.f_t_min[:-1], lo, rtol=0, atol=atol)
    np.testing.assert_allclose(region.f_t_max[:-1], hi, rtol=0, atol=atol)
    w = hi - lo
    area = 0.5 * np.sum((w[1:] + w[:-1]) * np.diff(f_n)) + 0.5 * w[-1] * (1.0 - f_n[-1])  # the last row to the apex
    assert region.area == pytest.approx(area, rel=area_rtol)
    assert "the tongue's tip refined by" in region.method and "rows above them" not in region.method


@pytest.fixture(scope="module")
def default_seta():
    """The default seta as `seta run` calibrates it (2-4 s: the reviewed case is this seta's own tip)."""
    from calibration.coupled import calibrate_coupled
    from calibration.scene import default_scene

    scene = default_scene()
    return calibrate_coupled(scene.seta, scene.contact)


@pytest.mark.parametrize("f_n_min, atol, area_rtol", [(0.99999, 2e-9, 5e-4), (0.999, 2e-8, 1e-4)])
def test_rows_near_the_default_setas_tip_hold_their_stuck_loads(default_seta, f_n_min, atol, area_rtol):
    """One homing round puts the default seta's top ray at f_n = 0.9999724: with ``f_n_min = 0.99999`` 49 of 50 rows
    came out empty (area 0), with 0.999 the area 0.8 % low. With the tip's rays the rows' edges are within the polygon's
    own sampling error of the brute force (the chords of the tongue's sides across the homing rays' 1.4e-4 rad:
    measured 8.8e-10 in the window of 1e-5, 8.1e-9 in that of 1e-3) and the area within 5e-4 (measured -9.7e-5, area
    4.8e-11) and 1e-4 (-1.6e-5)."""
    region = default_seta.adhesion_region(n=50, f_n_min=f_n_min)
    _check_rows(default_seta, region, atol, area_rtol)


@pytest.mark.parametrize("make", [tabulated_linear, lambda: tabulated_linear().linear,
                                  lambda: PaddedSeta(tabulated_linear())],
                         ids=["tabulated", "linear coupled beam", "padded (Eq. 2, rigid)"])
def test_rows_near_the_tip_hold_their_stuck_loads(make):
    """The same on a seta whose response is linear: tabulated, the linear coupled beam (no table, two homing rounds
    of 64) and the padded seta on it (its own searches): each had rows next to ``f_n = 1`` flagged empty."""
    model = make()
    for f_n_min in (0.99999, 0.999):
        _check_rows(model, model.adhesion_region(n=50, f_n_min=f_n_min), 1e-10, 1e-3)


def test_the_tip_rays_do_not_depend_on_which_regions_came_before():
    """The tip's rays are searched in one order and a region takes the first ones its rows need: a coarse region after
    a fine one equals the coarse region of a fresh model."""
    a, b = tabulated_linear(), tabulated_linear()
    a.adhesion_region(n=50, f_n_min=0.99999)
    after = a.adhesion_region(n=50, f_n_min=0.999)
    fresh = b.adhesion_region(n=50, f_n_min=0.999)
    np.testing.assert_array_equal(after.f_t_min, fresh.f_t_min)
    np.testing.assert_array_equal(after.f_t_max, fresh.f_t_max)
    assert after.method == fresh.method
    # a default region has no row above the top ray: no tip rays, the polygon as it was
    plain = b.adhesion_region(n=400)
    assert "tip refined" not in plain.method


def test_rows_the_tip_rays_could_not_reach_are_uncertified_not_empty(monkeypatch):
    """Without tip rays (their budget spent) the rows between the top ray and ``f_n = 1`` are not known to be empty:
    they are NaN, not ``empty``, the region is not closed and its method says how many rows are uncertified."""
    monkeypatch.setattr(cr, "TIP_STEPS", 0)
    region = tabulated_linear().adhesion_region(n=50, f_n_min=0.99999)
    above = np.isnan(region.f_t_min) & (region.f_n < 1)
    assert above.any() and not region.empty.any()
    assert not region.closed and math.isinf(region.area)
    assert f"uncertified: {int(above.sum())} rows above them" in region.method


def test_a_top_cut_by_folds_is_not_a_tip():
    """A tongue cut short by folds has no sign change of the pad moment beside its top: the rows above stay empty and
    no tip rays are searched (as tests/test_region_empty_rows.py)."""
    region = tabulated_linear(fold_at=0.6).adhesion_region(n=400, f_n_min=0.5)
    assert region.empty[(region.f_n > 0.6) & (region.f_n < 1)].all() and region.closed
    assert "tip refined" not in region.method


# --- the rays beside a tabulated ray that ends 'inadmissible' ------------------------------------------------------
def first_end(model, phi, samples=4000, steps=60):
    """The first end of the stuck states along each ray ``phi``, through public methods only: the first of
    ``samples`` loads uniform up to the ray's reach (``response``'s) where the criterion reaches 1, ``f_n`` reaches 1
    or the load is not admissible (covered, chord angle in ``(0, pi)`` from ``response``'s displacements, as
    ``equilibrium`` defines it), bisected ``steps`` times; the reach where none ends there."""
    c, s = np.cos(phi), np.sin(phi)
    reach = model.response(1e-9 * c, 1e-9 * s)["reach"]

    def ends(r):
        ft, fn = r * c[:, None] if r.ndim == 2 else r * c, r * s[:, None] if r.ndim == 2 else r * s
        res = model.response(ft, fn)
        theta = np.arctan2(math.sin(model.theta0) + res["u_n"], math.cos(model.theta0) + res["u_t"])
        admissible = res["covered"] & (theta > 0) & (theta < math.pi)
        return ~admissible | (model.criterion(ft, fn) >= 1.0) | (fn >= 1.0)

    grid = reach[:, None] * np.linspace(0.0, 1.0, samples + 1)[1:]
    e = ends(grid)
    found = e.any(axis=1)
    k = np.argmax(e, axis=1)
    rows = np.arange(phi.size)
    lo, hi = np.where(k > 0, grid[rows, np.maximum(k - 1, 0)], 0.0), grid[rows, k]
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        out = ends(mid)
        lo, hi = np.where(out, lo, mid), np.where(out, mid, hi)
    return np.where(found, hi, reach), found


def _beside_flat_rays(model, per_gap=6):
    """Directions inside the two gaps either side of every tabulated ray that ends 'inadmissible'."""
    t = model.table
    phi = np.append(t.phi, t.phi[0] + 2 * math.pi)
    frac = (np.arange(per_gap) + 0.5) / per_gap
    out = [phi[j] + frac * (phi[j + 1] - phi[j]) for j in range(t.phi.size)
           if "inadmissible" in (t.ends[j], t.ends[(j + 1) % t.phi.size])]
    return np.mod(np.concatenate(out) + math.pi, 2 * math.pi) - math.pi


def test_rays_beside_a_flat_tabulated_ray_end_where_equilibrium_says_inadmissible(default_seta):
    """Between a tabulated ray that ends 'inadmissible' and its neighbour the interpolated response may lie flat
    before the reach: at -2.19786 rad the region's ray had reached r = 0.10235 (the tabulated ray's end) where
    ``equilibrium`` is inadmissible from 0.09579 on (6.8 %). Each such ray of ``boundary_along`` (and of the
    adaptive rays) now ends at the first load that is detached or inadmissible through the public methods, to 1e-9."""
    phi = np.concatenate([[-2.19786], _beside_flat_rays(default_seta)])
    r, status = default_seta.boundary_along(phi)
    ref, found = first_end(default_seta, phi)
    reach = default_seta.response(1e-9 * np.cos(phi), 1e-9 * np.sin(phi))["reach"]
    early = found & (ref < 0.999 * reach)
    assert np.count_nonzero(early & (status == "inadmissible")) >= 4  # (ends inside the reach: the rays the region had run past)
    np.testing.assert_allclose(r, ref, rtol=1e-9, atol=0)
    assert r[0] == pytest.approx(0.09579, abs=1e-5) and status[0] == "inadmissible"
    # the adaptive rays' region no longer holds the load it had included; the default rays' region says it is
    # unchecked there
    assert "not checked for an earlier inadmissible load" in default_seta.adhesion_region(n=400).method
    region = default_seta.adhesion_region(n=2000, rays="adaptive")
    assert "not checked" not in region.method
    load = 0.1 * np.array([math.cos(-2.19786), math.sin(-2.19786)])
    i = int(np.argmin(np.abs(region.f_n - load[1])))
    assert not default_seta.equilibrium(load[0], region.f_n[i]).stuck
    rows = region.intervals[i] if region.intervals else ((region.f_t_min[i], region.f_t_max[i]),)
    assert not any(lo <= load[0] <= hi for lo, hi in rows)
