"""The 2-D and 1-D levels agree where their contact laws coincide (rigid pad, held tip rotation).

fem/ default seta (arc 60°, rectangle 4.2 x 4.2 µm), small loads (linear regime). The 2-D pad is made
rigid (E_p = 1.6e11 MPa, 1e8 times the seta's modulus) on a stiff interface
(k_n = 5e4 MPa/µm: its rotational stiffness k_n b w^3 / 12 is 1e4 times the seta's K_c, so the tip
rotation is held as in the guided beam), and the pad's flexibility k_n w^4/(E_p t_p^3) is 3e-3: the
traction is linear and Eq. 2 applies in both models. What remains is the beam-vs-continuum difference
and the pad thickness, which lengthens the lever arm of F_t by t_p (the 2-D pad's underside is the surface).
"""
import dataclasses

import pytest

from fem.beampad import BeamPad
from fem import Contact, Seta
from fem.continuum import ContinuumModel, ContinuumSetup, Interface, MeshSpec, MicroSeta, micro_contact

SETA = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6)
CONTACT = Contact()


def _continuum(t_p):
    pad = dataclasses.replace(micro_contact(CONTACT, t_p), pad_modulus=1.6e11)
    return ContinuumModel(ContinuumSetup(MicroSeta(SETA), pad, Interface(5e4, 2e4), mesh=MeshSpec(60, 6, 6),
                                         measure="peak"))


@pytest.fixture(scope="module")
def models():
    return {t_p: _continuum(t_p) for t_p in (1.1, 0.55)}


def test_normal_load_criterion_agrees_with_beam(models):
    beam = BeamPad(SETA, CONTACT).criterion(0.0, 1e-3)
    two_d = models[0.55].solve(0.0, 1e-3).peak
    # measured 0.2 %: continuum vs Reissner beam of a curved strip at L/h = 26
    assert two_d == pytest.approx(beam, rel=5e-3)


def test_tangential_load_difference_is_the_pad_lever_arm(models):
    """Under F_t the 2-D criterion exceeds the beam's by about t_p / (L0 sin theta0) (1.5 % at 1.1 µm);
    halving t_p halves the difference."""
    beam = BeamPad(SETA, CONTACT).criterion(1e-3, 0.0)
    excess = {t_p: m.solve(1e-3, 0.0).peak / beam - 1 for t_p, m in models.items()}
    assert 0 < excess[0.55] < excess[1.1] < 0.04
    assert excess[1.1] / excess[0.55] == pytest.approx(2.0, rel=0.25)


@pytest.mark.parametrize("load", [(1e-3, 0.0), (0.0, 1e-3), (1e-3, 1e-3)])
def test_criterion_matched_2d_equals_beam(models, load):
    """With the 1-D level's criterion (Eq. 2 of the resultants, moment about the strip's tip) the pad lever arm
    drops out: the two levels agree to the continuum-vs-beam difference under any load, for either t_p."""
    beam = BeamPad(SETA, CONTACT).criterion(*load)
    for m in models.values():
        s = m.solve(*load)
        F, M = m.eq2_resultants(s)
        c, b = m.setup.contact, m.geometry.pad_depth
        eq2 = (F / (c.pad_width * b) + 6 * abs(M) / (c.pad_width**2 * b)) / c.sigma_ad
        assert eq2 == pytest.approx(beam, rel=5e-3)
