"""Rigid-pad limit: Eq. 2 (linear traction) and the rigid seta's Eq. 3 wedge are exact.

A very stiff seta and pad on a compliant, uniform interface, loaded at a small adhesive stress
(so that the interface opening sigma_ad / k_n is 4e-5 µm and the whole body's rigid rotation on the
springs is negligible): the pad stays flat, the traction is linear in x, and with a free root the
contact moment is the statics of Eq. 1 about the pad's underside (lever arm L0 sin(theta) + t_p
for F_t). Hence detachment along any ray at ``t = 1 / (d_n + 6 lam |m_c(d)|)`` (thesis Eq. 3).
"""
import numpy as np
import pytest

from fem.continuum import ArcStrip, ContinuumModel, ContinuumSetup, MeshSpec, PadContact
from fem.continuum.detachment import detach_along

E = 1600.0
THETA = np.radians(45.0)


@pytest.fixture(scope="module")
def rigid():
    seta = ArcStrip(chord_angle=THETA, modulus=1e3 * E)
    contact = PadContact(pad_modulus=1e5 * E, pad_thickness=3.0, sigma_ad=2e-3)
    return ContinuumModel(ContinuumSetup(seta, contact=contact, root="free", measure="peak",
                                         mesh=MeshSpec(20, 2, 2)))


def test_traction_is_linear_and_peak_is_eq2(rigid):
    s = rigid.solve(2e-4, 1e-4)
    F, M = rigid.interface_resultants(s)
    c = rigid.setup.contact
    b = rigid.geometry.pad_depth
    eq2 = (F / c.pad_width + 6 * abs(M) / c.pad_width**2) / b / c.sigma_ad  # Eq. 2 / sigma_ad
    # pad flexibility k_n w^4 / (E_p t_p^3) = 1.7e-4 bends the trace by ~1e-5 of its peak
    np.testing.assert_allclose(s.peak, eq2, rtol=2e-5)
    x, sig = rigid.traction(s)
    line = np.polyval(np.polyfit(x, sig, 1), x)
    assert np.abs(line - sig).max() < 2e-5 * np.abs(sig).max()


@pytest.mark.parametrize("direction", [(1, 0), (0, 1), (-1, 0), (0, -1), (1, 2), (2, 1), (1, 1)])
def test_detachment_load_is_rigid_wedge_eq3(rigid, direction):
    d = np.asarray(direction, float) / np.hypot(*direction)
    seta, c = rigid.setup.seta, rigid.setup.contact
    L0, tp = seta.chord_length, c.pad_thickness
    lam = L0 / c.pad_width
    m_c = d[0] * (np.sin(THETA) + tp / L0) - d[1] * np.cos(THETA)  # Eq. 1 about the underside
    t_ref = 1.0 / (d[1] + 6 * lam * abs(m_c))
    r = detach_along(rigid, d, rtol=1e-6)
    assert r.status == "detached"
    # (1, 1) nearly cancels the moment (m_c ~ t_p / L0), so residual deformation weighs 10x more
    tol = 5e-4 if direction == (1, 1) else 5e-5
    np.testing.assert_allclose(r.t, t_ref, rtol=tol)


@pytest.fixture(scope="module")
def rigid_eq2(rigid):
    import dataclasses

    return ContinuumModel(dataclasses.replace(rigid.setup, measure="eq2"))


@pytest.mark.parametrize("direction", [(1, 0), (0, 1), (-1, 2), (2, 1)])
def test_eq2_measure_takes_moments_about_the_tip(rigid_eq2, direction):
    """measure="eq2": Eq. 3 with the lever arm L0 sin(theta) of the 1-D level (no t_p: moments about the tip)."""
    d = np.asarray(direction, float) / np.hypot(*direction)
    seta, c = rigid_eq2.setup.seta, rigid_eq2.setup.contact
    lam = seta.chord_length / c.pad_width
    m_c = d[0] * np.sin(THETA) - d[1] * np.cos(THETA)
    r = detach_along(rigid_eq2, d, rtol=1e-6)
    assert r.status == "detached"
    np.testing.assert_allclose(r.t, 1.0 / (d[1] + 6 * lam * abs(m_c)), rtol=5e-5)
