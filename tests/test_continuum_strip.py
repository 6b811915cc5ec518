"""The equivalent strip of a circular, tapered, graded seta: beam stiffnesses matched along s, checked in 2-D."""
import math

import numpy as np

from fem import Seta
from fem.continuum import ContinuumModel, ContinuumSetup, Interface, MeshSpec, MicroSeta, PadContact
from fem.continuum.units import MEGA, MICRO

TAPERED = Seta(diameter=(4.2e-6, 1.68e-6), modulus=(1.6e9, 0.8e9))  # the default arc, also graded


def test_equivalent_strip_has_the_setas_EA_and_EI_along_s():
    strip = MicroSeta(TAPERED)
    s = np.linspace(0.0, TAPERED.length, 23)
    su = s * MICRO
    h, b, E = strip.thickness(su), strip.depth_at(su), strip.modulus_at(su)
    # MPa µm^2 = µN and MPa µm^4 = µN µm^2: 1e6 and 1e18 times the SI values
    np.testing.assert_allclose(E * h * b, TAPERED.EA(s) * 1e6, rtol=1e-13)
    np.testing.assert_allclose(E * b * h**3 / 12, TAPERED.EI(s) * 1e18, rtol=1e-13)
    np.testing.assert_allclose(E, TAPERED.modulus_at(s) * MEGA, rtol=1e-13)
    # the mesh gives every strip element the depth at its centre
    m = ContinuumModel(ContinuumSetup(strip, mesh=MeshSpec(8, 1, 1)))
    strip_depths = m.geometry.depth[~m.geometry.in_pad]
    assert strip_depths.max() <= strip.depth_at(0.0) and strip_depths.min() >= strip.depth_at(strip.length)


def test_rectangle_seta_is_meshed_as_it_is():
    rect = Seta(section="rectangle", depth=4.2e-6, height=(4.2e-6, 2.1e-6))
    s = np.array([0.0, 55e-6, 110e-6])
    np.testing.assert_allclose(MicroSeta(rect).thickness(s * MICRO), rect.thickness(s) * MICRO)
    np.testing.assert_allclose(MicroSeta(rect).depth_at(s * MICRO), 4.2)


def _tapered_cantilever(f):
    """A straight vertical tapered circular seta, its tip clamped in a (nearly) rigid pad, the root free."""
    seta = Seta(shape="straight", chord_angle=math.pi / 2, diameter=(4.2e-6, 1.68e-6), modulus=(1.6e9, 0.8e9))
    setup = ContinuumSetup(MicroSeta(seta), contact=PadContact(pad_modulus=1e7, pad_width=11.0, pad_depth=4.2),
                           interface=Interface(1e7, 1e7), root="free", mesh=MeshSpec(10 * f, f, f))
    return seta, ContinuumModel(setup)


def test_tapered_cantilever_deflection_is_the_beams():
    """Root deflection under a small transverse root load = int P s^2 / EI(s) ds + int P / (k G A(s)) ds.

    Reference: Timoshenko beam with the seta's own EI(s), EA(s) (taper 0.4, modulus halving toward the tip),
    integrated by scipy's quad (independent of the 2-D model); shear factor 5/6 of the strip's rectangle.
    """
    from scipy.integrate import quad
    from scipy.optimize import brentq

    deflections = []
    for f in (2, 4, 6):
        seta, m = _tapered_cantilever(f)
        st = m.solve(1e-4, 0.0)
        deflections.append(-(m.root_position(st) - m.geometry.root_centre)[0])
    P = 1e-4 * m.force_unit  # µN
    L = seta.length
    EI = lambda s: seta.EI(np.array([s]))[0] * 1e18  # noqa: E731 - µN µm^2, s in m
    GA = lambda s: 5 / 6 * seta.modulus_at(np.array([s]))[0] * MEGA / (2 * 1.3) * seta.area(np.array([s]))[0] * 1e12  # noqa: E731
    bend = quad(lambda s: (s * MICRO) ** 2 / EI(s), 0.0, L, epsabs=0, epsrel=1e-12)[0] * MICRO
    shear = quad(lambda s: 1.0 / GA(s), 0.0, L, epsabs=0, epsrel=1e-12)[0] * MICRO
    ref = P * (bend + shear)
    d = np.asarray(deflections)
    steps = np.abs(np.diff(d))
    h = np.array([1 / 2, 1 / 4, 1 / 6])  # element sizes relative to the f = 1 mesh
    ratio = lambda p: (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - steps[0] / steps[1]  # noqa: E731
    order = brentq(ratio, 0.5, 6.0)
    assert order > 1.5  # measured: 2.5
    limit = d[-1] + steps[1] * h[2] ** order / (h[1] ** order - h[2] ** order)  # Richardson
    # 2-D vs beam: O((h/L)^2) ~ 1e-3 (rigid root section, the clamp at the pad); measured -1.9e-3
    assert abs(limit / ref - 1) < 2.5e-3
    # the width-matched alternative (h = D, b = pi D / 4: EA right, EI 33 % high) would be 25 % stiff
    assert abs(limit / ref - 1) < 0.02 * (1 - (math.sqrt(3) / 2) ** 2)
