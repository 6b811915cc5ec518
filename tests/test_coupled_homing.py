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
    return cr._home_in_on_top(model, phi, *model.boundary_along(phi))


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


def test_row_intervals_are_the_tuple_of_tuples(analytic):
    """A region whose rows are cut more than twice: its intervals index, iterate, compare and hash as the tuple
    of per-row tuples of (lo, hi) they stand for."""
    region = analytic.adhesion_region(n=300)
    iv = region.intervals
    assert isinstance(iv, cr.RowIntervals) and len(iv) == region.f_n.size
    plain = tuple(iv)
    assert iv == plain and plain == iv and hash(iv) == hash(plain) and iv[3] == plain[3] and iv[-2:] == plain[-2:]
    assert any(len(row) > 1 for row in plain)
    for row, lo, hi, fn in zip(plain, region.f_t_min, region.f_t_max, region.f_n):
        if not row:
            assert np.isnan(lo) and np.isnan(hi)
            continue
        assert row[0][0] == lo and row[-1][1] == hi and all(a <= b for a, b in row), fn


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
