"""Equilibrium of the reduced models: balance, limits and folds (docs/model.md, thesis Eq. 4-10)."""
import math
import subprocess
import sys

import numpy as np
import pytest

from reduced import GeckoSeta, RigidSeta, SpringSeta
from reduced.mechanics import load_moment

TH0 = math.pi / 4
LOADS = np.meshgrid(np.linspace(-0.5, 2.0, 41), np.linspace(-0.3, 1.0, 37))


def _moment_balance(model, e):
    """|g(dtheta) - M_F| at every admissible state."""
    theta = model.theta0 + e.dtheta
    mf = load_moment(e.f_t, e.f_n, theta, e.eps)
    g = model.spring_law.moment(e.dtheta)
    return np.abs(g - mf)[e.admissible]


@pytest.mark.parametrize("model", [
    SpringSeta(TH0, 10, 0.0375),
    SpringSeta(TH0, 10, (0.0375, 1.0, 1.0)),
    SpringSeta(TH0, 10, (0.0, 0.0, 1.0)),
    GeckoSeta(TH0, 10, 0.0375, eta=0.1, k_t=5),
    GeckoSeta(TH0, 10, 0.0375, eta=0.1),
])
def test_states_balance_the_moment(model):
    e = model.equilibrium(*LOADS)
    assert e.dtheta.shape == LOADS[0].shape
    assert e.admissible.mean() > 0.5
    np.testing.assert_allclose(_moment_balance(model, e), 0.0, atol=1e-12)  # Newton to 1e-13 rad


def test_extension_and_partition_of_the_two_spring_model():
    m = GeckoSeta(TH0, 10, 0.0375, eta=0.1, k_t=5)
    e = m.equilibrium(*LOADS)
    theta = TH0 + e.dtheta
    ok = e.admissible
    # Eq. 10
    np.testing.assert_allclose(e.eps[ok], ((e.f_t * np.cos(theta) + e.f_n * np.sin(theta)) / 5)[ok], rtol=1e-14)
    # docs/model.md: m_c = k_c dtheta, m_g = k_g dtheta, so m_c = eta/(1+eta) M_F
    np.testing.assert_allclose(e.m_c[ok], (0.0375 * e.dtheta)[ok], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(e.m_g[ok], (0.375 * e.dtheta)[ok], rtol=1e-12, atol=1e-15)
    mf = load_moment(e.f_t, e.f_n, theta, e.eps)
    np.testing.assert_allclose(e.m_c[ok], (0.1 / 1.1 * mf)[ok], rtol=1e-9, atol=1e-13)
    # energy 1/2 (k_c + k_g) dtheta^2 + 1/2 k_t eps^2
    u = 0.5 * 0.4125 * e.dtheta**2 + 0.5 * 5 * e.eps**2
    np.testing.assert_allclose(e.energy[ok], u[ok], rtol=1e-14)


def test_a_dominant_normal_load_raises_the_seta_and_a_tangential_one_flattens_it():
    """docs/model.md: the seta bends to relieve the moment."""
    m = SpringSeta(TH0, 10, 0.0375)
    up = m.equilibrium(0.0, 0.5)
    down = m.equilibrium(0.5, 0.0)
    assert up.dtheta > 0 and down.dtheta < 0
    assert up.stable and down.stable
    # and the relieved moment is smaller than the rigid seta's
    assert abs(up.m_c) < abs(RigidSeta(TH0, 10).equilibrium(0.0, 0.5).m_c)


def test_zero_moment_load_leaves_the_seta_straight():
    """Loads along the chord (F_n / F_t = tan theta0, Takahashi) carry no moment."""
    f = np.linspace(0, 0.9, 7)
    for m in (SpringSeta(TH0, 10, 0.0375), GeckoSeta(TH0, 10, 0.0375, eta=0.1, k_t=5)):
        e = m.equilibrium(f * math.cos(TH0), f * math.sin(TH0))
        np.testing.assert_allclose(e.dtheta, 0.0, atol=1e-14)
        np.testing.assert_allclose(e.m_c, 0.0, atol=1e-14)
        assert np.all(e.stuck[f < 1])


def test_small_load_matches_the_linearised_spring():
    """dtheta ~ M_F(theta0) / (k + f_t cos theta0 + f_n sin theta0) to second order in the load."""
    m = SpringSeta(TH0, 10, 0.0375)
    for s in (1e-3, 1e-4):
        ft, fn = 0.3 * s, 0.8 * s
        mf0 = fn * math.cos(TH0) - ft * math.sin(TH0)
        lin = mf0 / (0.0375 + ft * math.cos(TH0) + fn * math.sin(TH0))
        assert abs(m.equilibrium(ft, fn).dtheta - lin) < 50 * s**2


def test_stiff_spring_tends_to_the_rigid_seta_at_rate_one_over_k():
    ft, fn = np.meshgrid(np.linspace(-0.2, 1.0, 9), np.linspace(0, 0.9, 7))
    rigid = RigidSeta(TH0, 10).equilibrium(ft, fn).m_c
    errs = [np.max(np.abs(SpringSeta(TH0, 10, k).equilibrium(ft, fn).m_c - rigid)) for k in (1e2, 1e3, 1e4)]
    rates = np.log10(np.array(errs[:-1]) / np.array(errs[1:]))
    np.testing.assert_allclose(rates, 1.0, atol=0.05)


def test_two_springs_with_a_vanishing_root_spring_are_the_single_spring():
    ft, fn = LOADS
    single = SpringSeta(TH0, 10, 0.0375).equilibrium(ft, fn)
    gecko = GeckoSeta(TH0, 10, 0.0375, k_g=1e-10).equilibrium(ft, fn)
    ok = single.admissible & gecko.admissible
    assert ok.mean() > 0.5
    np.testing.assert_allclose(gecko.dtheta[ok], single.dtheta[ok], rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(gecko.m_c[ok], single.m_c[ok], rtol=1e-7, atol=1e-9)


def test_huge_tensile_stiffness_is_the_inextensible_model():
    ft, fn = LOADS
    a = GeckoSeta(TH0, 10, 0.0375, eta=0.1).equilibrium(ft, fn)
    b = GeckoSeta(TH0, 10, 0.0375, eta=0.1, k_t=1e9).equilibrium(ft, fn)
    ok = a.admissible & b.admissible
    np.testing.assert_allclose(b.dtheta[ok], a.dtheta[ok], atol=1e-7)
    assert np.max(np.abs(b.eps[ok])) < 1e-8 and np.all(a.eps[ok] == 0)


def test_fig_3_4a_spring_folds_and_the_snap_is_reported():
    """k1 = 0.0375, k2 = k3 = 1: g' < 0 for -0.508 < dtheta < -0.0152 (roots of k1 + 2 k2 x/theta0 +
    3 k3 x^2/theta0^2), so a flattening load snaps; the state after the snap is on the far branch."""
    m = SpringSeta(TH0, 10, (0.0375, 1.0, 1.0))
    e = m.equilibrium(np.array([0.3, 0.01]), np.array([0.0, 0.05]))
    assert e.snapped[0] and not e.snapped[1]
    assert e.stable[0]
    # the fold: dR/dx = g'(x) + s p(theta) = 0 at the load factor where the path turns
    from reduced.branch import residual

    x, s = e.snap_from[0], e.snap_load[0]
    r, slope = residual(x, 0.3, 0.0, TH0, math.inf, m.spring_law, s=s)
    assert 0 < s < 1 and abs(r) < 1e-12 and abs(slope) < 1e-6
    assert e.snap_to[0] < -0.5 and e.dtheta[0] <= e.snap_to[0] + 1e-12


def test_loads_that_flatten_the_seta_have_no_admissible_state():
    m = SpringSeta(TH0, 10, 0.0375)
    e = m.equilibrium(0.0, -0.3)  # pushing a very soft seta into the surface
    assert not e.admissible and not e.stuck and math.isnan(e.dtheta)


def test_import_reduced_stays_light():
    code = ("import sys, reduced; bad = [m for m in ('matplotlib', 'pyvista', 'skfem', 'meshio') "
            "if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_load_along_the_chord_past_buckling_is_reported_as_a_bifurcation():
    """theta0 = 90 deg, f_n = -0.6 > K = 0.4125 in compression: the straight seta buckles; which side it goes
    to is set by round-off (cos(pi/2) = 6e-17), so the state says so instead of passing for a plain branch."""
    m = GeckoSeta(math.pi / 2, 10, 0.0375, eta=0.1)
    e = m.equilibrium(np.array([0.0, 0.0, -1e-3]), np.array([-0.6, -0.3, -0.6]))
    assert e.bifurcated.tolist() == [True, False, False]  # below buckling, or with a real imperfection: no
    assert abs(e.dtheta[0]) > 1.0 and e.stable[0]  # buckled far, on a stable branch
    assert e.dtheta[1] == pytest.approx(0.0, abs=1e-12)  # below the buckling load the seta stays straight
    # the buckled state balances the moment
    np.testing.assert_allclose(_moment_balance(m, e), 0.0, atol=1e-12)
