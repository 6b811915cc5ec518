"""FE stiffnesses -> reduced parameters and the Eq. 5 fit (issue 4, item 2), against closed forms."""
import math

import numpy as np
import pytest

from calibration.calibrate import calibrate, fit_eq5, fit_from_path, fit_levels
from fem import Contact, Seta, stiffness, stiffness_path
from fem.seta import cowper_shear_coefficient

E, NU, D, L = 1.6e9, 0.3, 2.0e-6, 110e-6
CONTACT = Contact(sigma_ad=1e6, pad_width=11e-6, pad_depth=4.2e-6)
STRAIGHT = Seta(shape="straight", length=L, chord_angle=math.radians(45), diameter=D, modulus=E, poisson=NU)


def closed_form_straight():
    """Uniform straight Timoshenko cantilever with a guided tip: both end moments are
    ``6 EI dtheta / (L (1 + Phi))``, ``Phi = 12 EI / (kappa G A L^2)`` (Przemieniecki, Theory of Matrix
    Structural Analysis, 1968, Sec. 5.4), so ``K_c = K_g = 6 EI / (L (1 + Phi))``; ``K_t = EA / L``."""
    A, I = math.pi * D**2 / 4, math.pi * D**4 / 64
    G = E / (2 * (1 + NU))
    phi = 12 * E * I / (cowper_shear_coefficient("circle", NU) * G * A * L**2)
    return 6 * E * I / (L * (1 + phi)), E * A / L


def test_straight_uniform_beam_two_springs_and_scales():
    K, K_t = closed_form_straight()
    cal = calibrate(stiffness(STRAIGHT, order=2, n_elements=32), CONTACT)
    F = CONTACT.force_scale
    tol = 1e-8  # P2, 32 elements: the straight uniform beam is exact up to round-off in the linear limit
    assert cal.k_c == pytest.approx(K / (L * F), rel=tol)
    assert cal.k_g == pytest.approx(K / (L * F), rel=tol)
    assert cal.eta == pytest.approx(1.0, rel=tol)  # docs/model.md: a straight uniform beam gives eta = 1
    assert cal.k_t == pytest.approx(K_t * L / F, rel=tol)  # k_t = K_t L0 / (sigma_ad w b)
    assert cal.lam == pytest.approx(L / CONTACT.pad_width, rel=1e-12)  # the chord of a straight beam: round-off
    assert cal.k_single == pytest.approx(cal.k_c + cal.k_g, rel=1e-14)  # one addition
    assert cal.gecko().eta == pytest.approx(cal.eta, rel=1e-14)  # eta -> k_g -> eta: one division each way
    assert cal.spring().k == pytest.approx(cal.k_single, rel=1e-15)  # the same number passed on


def test_eta_is_one_over_beta_m_minus_one_for_the_default_seta():
    # docs/model.md, Maxwell-Betti: K_m beta_f = K_f gives eta = 1 / (beta_m - 1) for any geometry
    cal = calibrate(stiffness(Seta(), order=2, n_elements=32), CONTACT)
    assert cal.eta == pytest.approx(1.0 / (cal.beta_m - 1.0), rel=1e-8)  # symmetric FE matrix: solver round-off
    assert set(cal.couplings) == {"tension_force", "tension_moment", "force_moment"}


def test_default_mesh_is_converged():
    # the default scene's P2 x 32 elements against P2 x 128 (the TOML comment claims ~1e-5)
    c32 = calibrate(stiffness(Seta(), order=2, n_elements=32), CONTACT)
    c128 = calibrate(stiffness(Seta(), order=2, n_elements=128), CONTACT)
    for k in ("k_c", "k_g", "k_t"):
        assert getattr(c32, k) == pytest.approx(getattr(c128, k), rel=1e-5)  # the TOML comment's claim, P2 convergence


def test_eq5_fit_recovers_a_known_cubic_exactly():
    theta0 = math.radians(45)
    th = np.linspace(-0.4, 0.4, 12)
    th = th[th != 0]
    x = th / theta0
    k = (0.0375, 1.0, 1.0)  # Fig. 3.4a's spring (docs/model.md)
    m = (k[0] + k[1] * x + k[2] * x * x) * th
    f = fit_eq5(th, m, theta0)
    assert (f.k1, f.k2, f.k3) == pytest.approx(k, rel=1e-9, abs=1e-12)  # an exact cubic: least squares to round-off
    assert f.rms_error < 1e-10 and f.max_error < 1e-10
    assert f.linear_rms_error > 0.05  # a linear spring cannot follow this curve
    assert f.spring(10.0).k == pytest.approx(k, rel=1e-9, abs=1e-12)  # the fitted triple passed on


def test_eq5_fit_respects_bounds_and_bad_input():
    th = np.linspace(0.05, 0.5, 8)
    f = fit_eq5(th, 0.1 * th - 2.0 * th**3, 1.0)  # softening: k3 would be negative
    assert f.k1 >= 0 and f.k3 >= 0
    with pytest.raises(ValueError, match="len"):
        fit_eq5([0.1, 0.2], [0.1, 0.2], 1.0)
    with pytest.raises(ValueError, match="theta0"):
        fit_eq5(th, th, -1.0)


def test_eq5_fit_to_fe_large_deflection_curve():
    """k1 of the fit is the linear guided-tip stiffness, and the fit beats a linear spring."""
    seta = Seta()
    k = stiffness(seta, order=2, n_elements=24)
    levels = fit_levels(k, 5, math.radians(25))
    path = stiffness_path(seta, "guided", levels, order=2, n_elements=24)
    f = fit_from_path(path, k, CONTACT)
    cal = calibrate(k, CONTACT)
    # linear limit of Eq. 5 is k1 = k_c + k_g; the rotations reach ~25 deg, so the cubic terms absorb the rest
    assert f.k1 == pytest.approx(cal.k_single, rel=2e-3)  # the cubic terms absorb the large-rotation part (~25 deg)
    assert f.rms_error < 0.01 and f.rms_error < 0.2 * f.linear_rms_error
    assert math.radians(15) < np.max(np.abs(f.dtheta)) < math.radians(40)


def test_calibration_rejects_a_seta_without_two_spring_equivalent():
    class Fake:
        beta_f, beta_m, theta0, couplings = 2.0, 1.5, 0.7, {}

        def dimensionless(self, contact):
            return dict(k_c=-0.1, k_g=0.2, k_t=1.0, k_f=0.1, k_m=0.1, eta=-0.5, lam=10.0)

    with pytest.raises(ValueError, match="k_c"):
        calibrate(Fake(), CONTACT)
