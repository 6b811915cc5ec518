"""The coupled seta's detachment search (reduced/coupled_search.py) against an independent reference written for
this test: the same definition of the first detachment (the first of 20 magnitudes uniform in ``s = asinh(r /
r_s)`` up to the ray's reach where ``f_n + 6 lam |m_c| >= 1``, then the crossing inside that bracket), evaluated
through the model's public ``criterion``/``response``/``coverage`` (the Hermite-basis field evaluation, not the
power-basis pieces the search uses) and refined by plain bisection to 1e-14. Setae: an analytic response with
rays that end in a fold, the window and a failure, with a tangency of the ray to the boundary; and the default
seta calibrated coarsely from the beam."""
import math

import numpy as np
import pytest

import reduced.coupled_search as cs
from coupled_reference import BELOW, analytic_model, reference_boundary

#: the search returns a load at or just above the crossing, within 1e-11 of it (its RTOL), and the bisection's
#: bracket is 1e-14 wide: agreement to 2e-11 relative; the reference is below the search by at most rounding
RTOL = 2e-11

SECTORS = ((100, 140, 0.05, "fold"), (-100, -60, 0.3, "window"), (150, 170, 0.05, "failed"))


def assert_same_search(model, phi, rtol=RTOL):
    r, status, sign = model._boundary(phi, detached_only=True)
    r_lo, r_hi, ref_status, ref_sign = reference_boundary(model, phi)
    np.testing.assert_array_equal(status, ref_status)
    det = np.isfinite(r_hi)  # (a ray may end 'detached' past its table without detaching on it)
    assert np.all(np.isinf(r[~det]))
    # at or above the crossing (a stuck load lies below the value) to rounding, within rtol of it
    assert np.all(r[det] >= r_lo[det] * (1 - BELOW))
    np.testing.assert_allclose(r[det], r_hi[det], rtol=rtol, atol=0)
    np.testing.assert_array_equal(sign[det], ref_sign[det])
    return status


@pytest.fixture(scope="module")
def analytic():
    return analytic_model(48, sectors=SECTORS)


@pytest.fixture(scope="module")
def default_seta():
    """The default seta, tabulated on few rays (coarse and quick: 1-2 s; its rays end 'detached' or
    'inadmissible')."""
    from calibration.coupled import CoupledSettings, calibrate_coupled
    from fem import Contact, Seta

    seta = Seta(shape="arc", length=110e-6, chord_angle=math.radians(45), arc_angle=math.radians(60),
                diameter=(110e-6 / 26, 0.4 * 110e-6 / 26), modulus=1.6e9, poisson=0.3)
    return calibrate_coupled(seta, Contact(sigma_ad=1.0e6, pad_width=seta.chord_length / 10.0,
                                           pad_depth=110e-6 / 26), CoupledSettings(rays=12, max_rays=48))


def _directions(model, n=2000, seed=0):
    """``n`` uniform directions shifted at random, the tabulated rays themselves and 1e-13 either side of them
    (where the reach is the ray's own end)."""
    rng = np.random.default_rng(seed)
    phi = np.linspace(-math.pi, math.pi, n, endpoint=False) + rng.uniform(0, 2 * math.pi / n)
    t = model.table.phi
    return np.concatenate([phi, t, t - 1e-13, t + 1e-13])


def test_search_equals_the_reference_on_an_analytic_seta_with_fold_window_and_failed_rays(analytic):
    status = assert_same_search(analytic, _directions(analytic))
    assert {"detached", "fold", "window", "failed"} <= set(status.tolist())


def test_search_equals_the_reference_on_the_calibrated_default_seta(default_seta):
    status = assert_same_search(default_seta, _directions(default_seta))
    assert {"detached", "inadmissible"} <= set(status.tolist())


def test_safeguarded_search_alone_equals_the_reference(analytic, monkeypatch):
    """With a single Newton step no ray converges in the fast pass: every one goes through the safeguarded
    search from its bracket."""
    monkeypatch.setattr(cs, "NEWTON", 1)
    assert_same_search(analytic, _directions(analytic, 500, seed=1))


def test_rays_nearly_tangent_to_the_boundary_find_the_same_crossing(analytic):
    """Near -105 deg the analytic seta's boundary ends: one ray there touches the boundary (the criterion along it
    has a local maximum of exactly 1, near r = 0.8) and the rays beyond it never reach 1 within the table. Rays
    1e-4 to 1e-12 rad either side of that direction cross near the touching point or not at all; the search must
    agree with the reference on which, and where. The crossing of a nearly tangent ray is ill-conditioned (its
    two roots, sqrt(offset) apart, merge): 1e-8 relative there."""
    phi = np.radians(np.linspace(-106.0, -104.0, 401))
    r, _ = analytic.boundary_along(phi)
    k = int(np.flatnonzero(np.abs(np.diff(r)) > 0.2 * r[:-1])[0])
    a, b = phi[k], phi[k + 1]
    near = r[k] < r[k + 1]  # the near crossing lies on a's side
    for _ in range(60):  # the tangent direction, by bisection on which crossing a ray finds
        mid = 0.5 * (a + b)
        rm = analytic._boundary(np.array([mid]), detached_only=True)[0][0]
        if (rm < 0.5 * (r[k] + r[k + 1])) == near:
            a = mid
        else:
            b = mid
    offsets = 10.0 ** -np.arange(4, 13)
    rays = np.concatenate([a - offsets, b + offsets])
    assert_same_search(analytic, rays, rtol=1e-8)
    rr = analytic._boundary(rays, detached_only=True)[0]
    crossing = np.isfinite(rr)
    assert crossing.sum() == offsets.size and (crossing[:offsets.size].all() or crossing[offsets.size:].all())
    # all near the touching point (the crossing moves as the square root of the offset: 1 % at 1e-4 rad)
    np.testing.assert_allclose(rr[crossing], rr[crossing][-1], rtol=0.02)


def test_a_ray_that_never_detaches_gives_inf_and_its_end(analytic):
    """A ray on which the criterion stays below 1 up to its reach: ``inf`` and the end of the tabulated ray that
    sets the reach (its status), and :meth:`boundary_along` gives the reach itself."""
    phi = np.linspace(-math.pi, math.pi, 720, endpoint=False)
    c, s = np.cos(phi), np.sin(phi)
    r, status = analytic.detachment_along(phi)
    reach = analytic.response(1e-9 * c, 1e-9 * s)["reach"]
    never = np.isinf(r)
    assert {"fold", "window", "failed"} <= set(status[never].tolist())
    np.testing.assert_array_equal(status[never], analytic.coverage(2 * reach * c + c, 2 * reach * s + s)[never])
    assert np.all(analytic.criterion(reach[never] * c[never], reach[never] * s[never]) < 1.0)
    rb, sb = analytic.boundary_along(phi)
    np.testing.assert_array_equal(sb, status)
    np.testing.assert_array_equal(rb, np.where(never, reach, r))
