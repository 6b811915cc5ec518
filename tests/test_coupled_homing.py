"""The coupled region's ray polygon (reduced/coupled_region.py): the uniform rays and the rays that home in on the
tongue's tip searched with one Newton pass (``_homed_rays``) against the definition they must reproduce — the
uniform search first, then one round of 128 rays over the two gaps either side of the uniform ray with the largest
``f_n`` (``_home_in_on_top``), each ray on its own — and the rows' interval tuples built on first use."""
import math

import numpy as np
import pytest

import reduced.coupled_region as cr
import reduced.coupled_search as cs
from coupled_reference import analytic_model

#: each ray's load is at or just above its crossing, within 1e-11 of it (the search's RTOL), in either pass
RTOL = 2e-11


@pytest.fixture(scope="module")
def analytic():
    return analytic_model(48, sectors=((100, 140, 0.05, "fold"), (-100, -60, 0.3, "window"), (150, 170, 0.05, "failed")))


def _sequential(model, rays):
    phi = np.linspace(-math.pi, math.pi, rays, endpoint=False)
    return cr._home_in_on_top(model, phi, *model.boundary_along(phi), rounds=1, per_round=cr.HOMING_RAYS)


def _assert_same_polygon(model, rays):
    phi, r, status = _sequential(model, rays)
    poly, st = cr.ray_polygon(model, rays)
    assert poly.shape == (rays + 128, 2)
    np.testing.assert_array_equal(st, status)
    np.testing.assert_allclose(np.hypot(poly[:, 0], poly[:, 1]), r, rtol=RTOL, atol=0)
    np.testing.assert_allclose(np.arctan2(poly[:, 1], poly[:, 0]), phi, rtol=0, atol=1e-14)


@pytest.mark.parametrize("rays", [720, 100, 17])
def test_joint_homing_gives_the_rays_of_the_sequential_definition(analytic, rays):
    _assert_same_polygon(analytic, rays)


def test_joint_homing_searches_afresh_where_the_estimate_misses_the_top(analytic, monkeypatch):
    """An estimate that puts the top on the wrong ray (the first one): the homing rays are those around the top of
    the detachment loads all the same."""
    def wrong(self):
        out = np.zeros(self.found.size)
        out[0] = 1e3
        return out
    monkeypatch.setattr(cs.Brackets, "estimate", wrong)
    _assert_same_polygon(analytic, 720)


def test_joint_pass_equals_separate_passes(analytic):
    """first_detachments of two searches together: the same statuses and loads (to the search's tolerance) as
    each search on its own, including rays that never detach."""
    a = analytic._search(np.linspace(-math.pi, math.pi, 300, endpoint=False))
    b = analytic._search(np.linspace(-2.0, -1.0, 50))
    joint = cs.first_detachments([a.brackets(), b.brackets()])
    for search, (r, found, sign) in zip((a, b), joint):
        r0, found0, sign0 = search.first_detachment()
        np.testing.assert_array_equal(found, found0)
        np.testing.assert_array_equal(sign, sign0)
        assert np.array_equal(np.isinf(r), np.isinf(r0)) and not found.all()
        np.testing.assert_allclose(r[found], r0[found], rtol=RTOL, atol=0)


def test_row_intervals_are_a_tuple_of_tuples_built_on_first_read(analytic):
    """A region whose rows are cut more than twice: its intervals are built when first read (a RowIntervals until
    then) and are from then on the tuple of per-row tuples of (lo, hi): a tuple to isinstance, +, json."""
    import json

    region = analytic.adhesion_region(n=300)
    assert isinstance(region.__dict__["_intervals"], cr.RowIntervals)
    iv = region.intervals
    assert type(iv) is tuple and region.intervals is iv and len(iv) == region.f_n.size
    assert iv + () == iv and () + iv == iv and json.loads(json.dumps(iv)) == [[list(a) for a in row] for row in iv]
    assert any(len(row) > 1 for row in iv)
    for row, lo, hi, fn in zip(iv, region.f_t_min, region.f_t_max, region.f_n):
        if not row:
            assert np.isnan(lo) and np.isnan(hi)
            continue
        assert row[0][0] == lo and row[-1][1] == hi and all(a <= b for a, b in row), fn
        assert all(type(x) is float for a in row for x in a)


def test_row_intervals_are_what_the_region_held_when_it_was_made(analytic):
    """They keep copies of the rows' edges: writing the region's arrays before the intervals are first read does not
    change them (they had read the region's own arrays lazily), and what they keep is read-only."""
    import copy
    import pickle

    region = analytic.adhesion_region(n=300)
    lazy = region.__dict__["_intervals"]
    assert not np.shares_memory(lazy._lo, region.f_t_min) and not lazy._lo.flags.writeable
    k = int(np.flatnonzero(np.isfinite(region.f_t_min))[0])
    expect = (float(region.f_t_min[k]), float(region.f_t_max[k]))
    # a pickle and a deep copy made before the first read build the same tuple
    twins = [pickle.loads(pickle.dumps(region)), copy.deepcopy(region)]
    region.f_t_min[k] = 123.0
    assert region.intervals[k][0] == expect and region.intervals[k][-1][1] == expect[1]
    for twin in twins:
        assert twin.intervals[k][0] == expect


def test_a_padded_seta_keeps_its_two_homing_rounds_of_64(analytic):
    """reduced.PaddedSeta has its own searches: its ray polygon is its uniform rays and then two rounds of 64 homing
    rays (those of its published regions), as before the coupled seta's homing became one round of 128."""
    from reduced.padded import PaddedSeta

    padded = PaddedSeta(analytic)
    poly, status = cr.ray_polygon(padded, 100)
    phi = np.linspace(-math.pi, math.pi, 100, endpoint=False)
    expect_phi, expect_r, expect_status = cr._home_in_on_top(padded, phi, *padded.boundary_along(phi), rounds=2,
                                                            per_round=64)
    assert poly.shape == (228, 2)
    np.testing.assert_array_equal(status, expect_status)
    np.testing.assert_allclose(np.hypot(poly[:, 0], poly[:, 1]), expect_r, rtol=1e-15, atol=0)  # (the polygon's rounding)


def test_the_linear_coupled_beam_keeps_two_homing_rounds_of_64(analytic):
    """Only a tabulated seta homes in with one round of 128: the linear coupled guided beam (``CoupledSeta.linear``,
    no table: ``_splines`` is None) keeps the uniform rays and then two rounds of 64, as its published regions."""
    lin = analytic.linear
    phi = np.linspace(-math.pi, math.pi, 720, endpoint=False)
    phi, r, status = cr._home_in_on_top(lin, phi, *lin.boundary_along(phi), rounds=2, per_round=64)
    poly, st = cr.ray_polygon(lin, 720)
    np.testing.assert_array_equal(st, status)
    np.testing.assert_array_equal(np.arctan2(poly[:, 1], poly[:, 0]), np.arctan2(r * np.sin(phi), r * np.cos(phi)))
    np.testing.assert_allclose(np.hypot(poly[:, 0], poly[:, 1]), r, rtol=1e-15, atol=0)


@pytest.mark.filterwarnings("error")
def test_a_ray_along_f_t_without_a_crossing_warns_nothing():
    """The uniform ray at phi = 0 of a seta whose rays there end before the pad lets go (a 'window' sector): its
    estimate is inf and inf x sin(0) had reached the user as a RuntimeWarning (the tip-spring default seta)."""
    model = analytic_model(48, sectors=((-12, 12, 0.05, "window"),))
    first = model._search(np.linspace(-math.pi, math.pi, 720, endpoint=False)).brackets()
    assert np.isinf(first.estimate()[360])  # (the ray at phi = 0 has no bracket: the case)
    region = model.adhesion_region(n=400)
    assert region.open_min.any() or region.open_max.any()


@pytest.mark.filterwarnings("error")
def test_rows_that_cross_an_edge_to_infinity_are_open_there():
    """The linear coupled beam's rays that never detach end at infinity (status 'window'): a row crossing an edge to
    such a vertex has that side open and NaN (the crossings are then sorted whole, _scan_rows' second path), the
    finite sides above ``f_n = -5`` on the closed-form boundary ``a . f = -+(1 - f_n) / (6 lam)`` (the rays' loads lie
    on those lines, and so do the chords; lower, a chord between two rays whose loads run off towards the open side,
    33 and 6.7 at f_n = -30, cuts inside), and the division by the infinite edge warns nothing."""
    lin = analytic_model(48).linear
    region = lin.adhesion_region(n=2000, f_n_min=-100.0)
    poly, _ = lin._polygons[720]
    assert not np.all(np.isfinite(poly))
    a, lam, f_n = lin.moment_gain, lin.lam, region.f_n
    m_star = (1.0 - f_n) / (6.0 * lam)
    for side, sign, flag in ((region.f_t_min, 1.0, region.open_min), (region.f_t_max, -1.0, region.open_max)):
        line = (sign * m_star - a[1] * f_n) / a[0]
        ok = np.isfinite(side) & ~flag & (f_n < 1) & (f_n > -5.0)
        assert ok.sum() > 50 and (flag & np.isnan(side)).sum() > 100
        np.testing.assert_allclose(side[ok], line[ok], rtol=1e-9, atol=1e-12)
    assert not region.closed
