"""The 1-D beam + rigid pad level by continuation along rays (fem.beampad)."""
import math

import numpy as np
import pytest

from fem import Contact, Seta
from fem.beampad import BeamPad

SETA = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6)  # the detachment comparison's default seta
CONTACT = Contact()


def _direction(deg):
    return np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg))])


def _first_crossing_previous(pad, d, rtol):
    """The previous implementation of a ray (until 2026-12-15): every point a fresh solve from zero load
    (``BeamPad.criterion``, P2 x 128), marching in steps of 0.3 x the linear estimate, then brentq."""
    from scipy.optimize import brentq

    def g(t):
        return pad.criterion(t * d[0], t * d[1]) - 1.0

    guess = 1e-3 / (g(1e-3) + 1.0)
    lo, step = 0.0, 0.3 * guess
    while lo < 20.0:
        hi = lo + step
        if g(hi) >= 0:
            return brentq(g, max(lo, 1e-9 * hi), hi, rtol=rtol, xtol=1e-14)
        lo = hi
    return None


@pytest.mark.parametrize("deg", [-153.6, -131.9, 68.3])
def test_ray_matches_the_previous_implementation(deg):
    """Same detachment load as fresh solves from zero + bracketing (the previous BeamPad) to its root tolerance.

    -131.9 deg: the criterion rises, falls (the pad moment changes sign) and rises again along the ray;
    68.3 deg: the first continuation step already overshoots the detachment."""
    pad = BeamPad(SETA, CONTACT)
    d = _direction(deg)
    ray = pad.ray(d)
    assert ray.status == "detached"
    reference = _first_crossing_previous(pad, d, rtol=1e-6)
    # P3 x 12 (the rays) against P2 x 128 (the fresh solves): ~1e-7 on the criterion, measured
    assert ray.load == pytest.approx(reference, rel=2e-6)


def test_ray_record_is_the_path_it_followed():
    pad = BeamPad(SETA, CONTACT)
    ray = pad.ray(_direction(-131.9))
    k = np.argsort(ray.loads)
    loads, crit = ray.loads[k], ray.criterion[k]
    assert loads[0] == 0.0 and crit[0] == 0.0 and np.all(ray.root_displacement[k[0]] == 0.0)
    assert np.all(ray.det_sign == 1)
    below = loads < ray.load * (1 - 1e-9)
    assert np.all(crit[below] < 1.0) and below.sum() >= 2
    assert crit[np.argmin(np.abs(loads - ray.load))] == pytest.approx(1.0, abs=1e-5)
    # a recorded state against a fresh solve from zero at the same load (P2 x 128): the criterion, and the
    # pad moment's magnitude (m_c = (criterion - f_n) / (6 lam))
    j = k[len(k) // 2]
    f = ray.loads[j] * ray.direction
    assert pad.criterion(*f) == pytest.approx(ray.criterion[j], rel=1e-6)
    lam = SETA.chord_length / CONTACT.pad_width
    assert abs(ray.pad_moment[j]) == pytest.approx((ray.criterion[j] - f[1]) / (6 * lam), rel=1e-12)


def test_adhesion_region_is_the_rays_results():
    pad = BeamPad(SETA, CONTACT)
    d = np.array([_direction(a) for a in (-150.0, 0.0, 60.0, 120.0)])
    region = pad.adhesion_region(d)
    rays = BeamPad(SETA, CONTACT).rays(d)
    assert region.statuses == tuple(r.status for r in rays) == ("detached",) * 4
    for res, ray in zip(region.rays, rays):
        assert res.t == pytest.approx(ray.load, rel=1e-9) and res.bracket[0] < res.t <= res.bracket[1]
        np.testing.assert_allclose(res.point / res.t, ray.direction, atol=1e-12)  # on its ray
        assert res.solves == len(ray.loads)


def test_straight_seta_buckles_before_the_pad_lets_go():
    """Straight seta pushed along its chord: the guided-clamped column buckles in sway (effective length L) at
    Euler's load pi^2 EI / L^2, lowered by shear to Engesser's P_e / (1 + P_e / GA) (Timoshenko & Gere,
    Theory of Elastic Stability, 1961, Sec. 2.16); the axial strain (P/EA = 1.2e-3) changes it at that order."""
    seta = Seta(shape="straight", arc_angle=0.0, section="rectangle", depth=4.2e-6, height=4.2e-6)
    pad = BeamPad(seta, CONTACT)
    ray = pad.ray(_direction(-135.0))  # the chord direction at theta0 = 45 deg, compressive
    assert ray.status == "unstable" and math.isnan(ray.load)
    s0 = np.array([0.0])
    P_e = math.pi**2 * seta.EI(s0)[0] / seta.length**2
    engesser = P_e / (1.0 + P_e / seta.GA(s0)[0]) / CONTACT.force_scale
    t_a, t_b = ray.bracket
    assert 0 < t_b - t_a <= 1e-3 * t_b
    assert engesser * (1 - 2e-3) < t_a < t_b < P_e / CONTACT.force_scale
    assert "determinant" in ray.message
    # in the region the ray is "failed" (the 2-D level's word), at the last stable load, and says why
    res = pad.adhesion_region(_direction(-135.0)[None, :]).rays[0]
    assert res.status == "failed" and res.t == pytest.approx(t_a, rel=1e-12) and "unstable" in res.message


def test_open_ray_when_the_load_range_ends_first():
    ray = BeamPad(SETA, CONTACT).ray(_direction(-131.9), t_max=0.05)
    assert ray.status == "open" and math.isnan(ray.load) and ray.loads.max() == pytest.approx(0.05)


@pytest.mark.parametrize("kwargs, word", [(dict(order=0), "order"), (dict(n_elements=0), "n_elements")])
def test_bad_settings(kwargs, word):
    with pytest.raises(ValueError, match=word):
        BeamPad(SETA, CONTACT, **kwargs)


def test_bad_direction():
    with pytest.raises(ValueError, match="direction"):
        BeamPad(SETA, CONTACT).ray([0.0, 0.0])
    with pytest.raises(ValueError, match="rtol"):
        BeamPad(SETA, CONTACT).ray([1.0, 0.0], rtol=0.5)
    with pytest.raises(ValueError, match="t_max"):
        BeamPad(SETA, CONTACT).ray([1.0, 0.0], t_max=-1.0)


def test_load_error_estimate_is_small_and_honest():
    """The default P3 x 12 is below the root tolerance (the estimate is floored at rtol = 1e-6; measured 3.7e-9
    against P3 x 48); on coarse meshes the estimate follows the error (P2 x 2 / 4 / 8 and P3 x 2 / 4: 1.00-1.07
    times the error against P3 x 48, measured)."""
    d = _direction(-131.9)
    assert BeamPad(SETA, CONTACT).ray(d, error_estimate=True).load_error == 1e-6
    fine = BeamPad(SETA, CONTACT, n_elements=48).ray(d)
    for order, n in ((2, 4), (3, 2)):
        coarse = BeamPad(SETA, CONTACT, order=order, n_elements=n).ray(d, error_estimate=True)
        actual = abs(coarse.load / fine.load - 1.0)
        assert actual > 1e-4  # a coarse mesh, its error well above the root tolerance
        assert actual <= coarse.load_error <= 1.5 * actual
