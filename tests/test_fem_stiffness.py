"""Linear and large-deflection stiffnesses (issue 3, items 4, 5 and 7) against closed forms and quadrature."""
import dataclasses
import math

import numpy as np
import pytest

from fem import Contact, Seta, stiffness, stiffness_path
from fem.reference import shoot, unit_load_compliance
from fem.stiffnesses import compliance_to_stiffness

FIVE = ("K_f", "K_m", "K_c", "K_g", "K_t")
GRADED = Seta(modulus=(1.6e9, 1.2e9))  # tapered (4.2 -> 1.68 um) and graded 60 deg arc


def _reference(seta):
    return compliance_to_stiffness(unit_load_compliance(seta), seta.chord_length)


def test_straight_uniform_cantilever_closed_forms():
    # Timoshenko cantilever (e.g. Gere & Timoshenko, Mechanics of Materials): tip compliance
    # v = P L^3/3EI + P L/kGA + M L^2/2EI, rotation = P L^2/2EI + M L/EI, extension T L/EA
    seta = Seta(shape="straight", diameter=4.2e-6)
    L, EI, EA, GA = seta.length, seta.EI(0)[0], seta.EA(0)[0], seta.GA(0)[0]
    k = stiffness(seta, order=2, n_elements=4)  # polynomial exact for a uniform straight beam
    C11 = L**3 / (3 * EI) + L / GA
    rtol = 1e-10
    assert k.K_t == pytest.approx(EA / L, rel=rtol)
    assert k.K_f == pytest.approx(L**2 / C11, rel=rtol)
    assert k.beta_f == pytest.approx(L**3 / (2 * EI) / C11, rel=rtol)
    assert k.K_m == pytest.approx(2 * EI / L, rel=rtol)
    assert k.beta_m == pytest.approx(2.0, rel=rtol)
    assert k.eta == pytest.approx(1.0, rel=1e-9)  # docs/model.md: straight uniform beam gives eta = 1
    # Euler-Bernoulli limit of docs/model.md: K_f -> 3EI/L, beta_f -> 3/2 (shear share here ~0.1 %)
    assert k.K_f == pytest.approx(3 * EI / L, rel=2e-3) and k.beta_f == pytest.approx(1.5, rel=2e-3)
    assert abs(k.couplings["tension_force"]) < 1e-12 and abs(k.couplings["tension_moment"]) < 1e-12


def test_uniform_arc_castigliano_and_moment_invariants():
    seta = Seta(diameter=4.2e-6)
    k = stiffness(seta, order=3, n_elements=16)
    ref = _reference(seta)
    for name in FIVE + ("beta_f", "beta_m"):
        assert getattr(k, name) == pytest.approx(ref[name], rel=1e-9), name
    # docs/model.md: any uniform circular arc has beta_m = 2, K_m = 2EI/L (arc length), eta = 1
    assert k.beta_m == pytest.approx(2.0, rel=1e-9)
    assert k.K_m == pytest.approx(2 * seta.EI(0)[0] / seta.length, rel=1e-9)
    assert k.eta == pytest.approx(1.0, rel=1e-8)
    np.testing.assert_allclose(k.compliance, unit_load_compliance(seta), rtol=1e-9)


def test_tapered_graded_arc_to_1e6_with_few_elements():
    k = stiffness(GRADED, order=3, n_elements=12)
    ref = _reference(GRADED)
    for name in FIVE:
        assert getattr(k, name) == pytest.approx(ref[name], rel=1e-6), name


@pytest.mark.parametrize("order, ns, rate", [(1, (40, 80, 160), 2.0), (2, (8, 16, 32), 4.0), (3, (8, 16, 32), 6.0)])
def test_convergence_rates(order, ns, rate):
    # reduced-integration Lagrange elements: tip compliance error ~ h^(2 p) on the tapered arc
    ref = _reference(GRADED)
    errs = [max(abs(getattr(stiffness(GRADED, order=order, n_elements=n), k) / ref[k] - 1) for k in FIVE) for n in ns]
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(rates > rate - 0.4), (errs, rates)


def test_guided_solve_and_maxwell_betti():
    k = stiffness(GRADED, order=3, n_elements=16)
    assert k.K_c_direct == pytest.approx(k.K_c, rel=1e-9)
    assert k.K_g_direct == pytest.approx(k.K_g, rel=1e-9)
    assert k.symmetry_error < 1e-9
    # docs/model.md: Maxwell-Betti gives K_m beta_f = K_f and eta = 1 / (beta_m - 1)
    assert k.K_m * k.beta_f == pytest.approx(k.K_f, rel=1e-9)
    assert k.eta == pytest.approx(1.0 / (k.beta_m - 1.0), rel=1e-9)
    assert k.beta_m > k.beta_f > 1.0  # thesis Sec. 3.4.1


def test_dimensionless_scales():
    k = stiffness(GRADED, order=3, n_elements=12)
    c = Contact(sigma_ad=2e6, pad_width=10e-6, pad_depth=4e-6)
    d = k.dimensionless(c)
    F, L0 = 2e6 * 10e-6 * 4e-6, GRADED.chord_length
    assert d["k_c"] == pytest.approx(k.K_c / (L0 * F))
    assert d["k_t"] == pytest.approx(k.K_t * L0 / F)
    assert d["lam"] == pytest.approx(L0 / 10e-6) and d["theta0_deg"] == pytest.approx(45.0)
    assert d["eta"] == k.eta
    assert set(d) == {"k_f", "k_m", "k_c", "k_g", "k_t", "eta", "lam", "theta0_deg"}


@pytest.mark.parametrize(
    "seta",
    [
        Seta(modulus=lambda s: 1.6e9 * 1000.0 ** (-s / 110e-6)),  # E falls 1000x root -> tip
        Seta(length=110e-6, diameter=0.11e-6),  # L/d = 1000
        Seta(length=12.6e-6, diameter=4.2e-6),  # L/d = 3: shear matters
        Seta(shape="points", points=[(0, 0), (1, 0.25), (2, 0.3), (3, 0.1), (4, -0.4)], diameter=(4e-6, 2e-6)),
    ],
    ids=["E-1000x", "L/d=1000", "L/d=3", "spline"],
)
def test_extreme_geometries_against_unit_load(seta):
    k = stiffness(seta, order=3, n_elements=32)
    ref = _reference(seta)
    for name in FIVE:
        assert getattr(k, name) == pytest.approx(ref[name], rel=1e-6), name


def test_shear_share_of_thick_seta():
    # L/d = 3: the shear term 3EI/(kGA L^2) = 6 % of the bending compliance lowers K_f below 3EI/L by as much
    thick = Seta(shape="straight", length=12.6e-6, diameter=4.2e-6)  # uniform
    k = stiffness(thick, order=2, n_elements=4)
    L, EI = thick.length, thick.EI(0)[0]
    assert k.K_f == pytest.approx(3 * EI / L / (1 + 3 * EI / (thick.GA(0)[0] * L**2)), rel=1e-10)
    assert k.K_f < 0.95 * 3 * EI / L


def test_nearly_straight_arc_and_extreme_angles():
    straight = stiffness(Seta(shape="straight"), order=3, n_elements=16)
    near = stiffness(Seta(arc_angle=1e-7), order=3, n_elements=16)
    for name in FIVE:
        assert getattr(near, name) == pytest.approx(getattr(straight, name), rel=1e-6), name
    # the chord-frame stiffnesses do not depend on the canting angle (a rigid rotation): 1 deg and 89 deg
    base = stiffness(GRADED, order=3, n_elements=12)
    for deg in (1.0, 89.0):
        k = stiffness(dataclasses.replace(GRADED, chord_angle=math.radians(deg)), order=3, n_elements=12)
        for name in FIVE + ("beta_f", "beta_m", "eta"):
            assert getattr(k, name) == pytest.approx(getattr(base, name), rel=1e-9), (deg, name)


def test_stiffness_input_errors():
    with pytest.raises(ValueError, match="order"):
        stiffness(GRADED, order=9)
    with pytest.raises(ValueError, match="case"):
        stiffness_path(GRADED, "twist", [1e-7])
    with pytest.raises(ValueError, match="levels"):
        stiffness_path(GRADED, "force", [0.0, 1e-7])


def test_path_small_load_limit_is_linear():
    k = stiffness(GRADED, order=3, n_elements=12)
    small = 1e-6  # a millionth of the load that rotates the chord by ~1 rad
    P = small * k.K_f / GRADED.chord_length
    for case, lin, load in (("force", k.K_f, P), ("moment", k.K_m, small * k.K_m), ("tension", k.K_t, P)):
        p = stiffness_path(GRADED, case, [load, -load], order=3, n_elements=12)
        np.testing.assert_allclose(p.secant, lin, rtol=1e-4, err_msg=case)
        np.testing.assert_allclose(p.tangent, lin, rtol=1e-4, err_msg=case)
    g = stiffness_path(GRADED, "guided", [P], order=3, n_elements=12)
    assert g.secant_c[0] == pytest.approx(k.K_c, rel=1e-4) and g.secant_g[0] == pytest.approx(k.K_g, rel=1e-4)


def test_guided_path_equilibrium_and_tangent():
    # large deflection, guided tip: M_g = M_F - M_c at every level; the tangent is d M / d dtheta
    k = stiffness(GRADED, order=3, n_elements=12)
    P1 = 0.5 * (k.K_c + k.K_g) / GRADED.chord_length  # about 0.5 rad of chord rotation, linearly
    h = 1e-4 * P1
    levels = [-P1, 0.5 * P1, P1 - h, P1, P1 + h]
    p = stiffness_path(GRADED, "guided", levels, order=3, n_elements=12)
    np.testing.assert_allclose(p.M_g, p.M_F - p.M_c, rtol=1e-8)
    i = list(p.levels).index(P1)
    fd_c = (p.M_c[i + 1] - p.M_c[i - 1]) / (p.dtheta[i + 1] - p.dtheta[i - 1])
    fd_g = (p.M_g[i + 1] - p.M_g[i - 1]) / (p.dtheta[i + 1] - p.dtheta[i - 1])
    assert p.tangent_c[i] == pytest.approx(fd_c, rel=1e-6)
    assert p.tangent_g[i] == pytest.approx(fd_g, rel=1e-6)
    assert abs(p.secant_c[i] / k.K_c - 1) > 1e-3  # large deflection: nonlinear, not the linear value
    assert p.dtheta[0] < 0 < p.dtheta[-1]


def test_force_path_matches_shooting_reference():
    # the real (tapered, curved) seta at a large load: FE against the ODE shooting of the same beam
    k = stiffness(GRADED, order=3, n_elements=12)
    P = 0.8 * k.K_f / GRADED.chord_length
    p = stiffness_path(GRADED, "force", [P], order=3, n_elements=24, steps=2)
    th = GRADED.chord_angle
    ref = shoot(GRADED, P * np.array([-math.sin(th), -math.cos(th)]))
    r0 = GRADED.position(np.array([0.0, GRADED.length]))
    d = r0[:, 0] - (r0[:, 1] + ref.tip_displacement)
    dtheta_ref = math.atan2(d[1], -d[0]) - th
    assert p.dtheta[0] == pytest.approx(dtheta_ref, rel=1e-7)
    assert p.tip_rotation[0] == pytest.approx(-ref.tip_rotation, rel=1e-7)
    # the support moment on the beam is minus the moment the beam transmits into the root section
    assert p.M_g[0] == pytest.approx(-ref.root_moment, rel=1e-7)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=15, deadline=None)
@given(
    arc=st.floats(-150.0, 150.0), theta0=st.floats(1.0, 89.0), d_root=st.floats(1e-6, 6e-6),
    taper=st.floats(0.4, 1.5), e_ratio=st.floats(0.1, 10.0), length=st.floats(20e-6, 200e-6),
)
def test_properties_of_random_arcs(arc, theta0, d_root, taper, e_ratio, length):
    # for any arc: Maxwell-Betti symmetry, the guided solve equals the two-spring formulas, eta = 1/(beta_m - 1),
    # a positive definite compliance, and agreement with the unit-load integrals
    seta = Seta(arc_angle=math.radians(arc), chord_angle=math.radians(theta0), length=length,
                diameter=(d_root, taper * d_root), modulus=(1.6e9, 1.6e9 * e_ratio))
    k = stiffness(seta, order=4, n_elements=12)
    assert k.symmetry_error < 1e-8
    assert k.K_c_direct == pytest.approx(k.K_c, rel=1e-7)
    assert k.K_g_direct == pytest.approx(k.K_g, rel=1e-7)
    assert k.eta == pytest.approx(1.0 / (k.beta_m - 1.0), rel=1e-7)
    assert np.all(np.linalg.eigvalsh(k.compliance / np.sqrt(np.outer(np.diag(k.compliance), np.diag(k.compliance)))) > 0)
    ref = _reference(seta)
    for name in FIVE:
        assert getattr(k, name) == pytest.approx(ref[name], rel=1e-5), name


@pytest.mark.parametrize("deg", [10.0, 60.0, 120.0, 215.0])
def test_uniform_arc_against_closed_form_castigliano(deg):
    # closed-form Castigliano (N, V, M terms; fem.reference.uniform_arc_compliance), independent of quadrature
    from fem.reference import uniform_arc_compliance

    seta = Seta(diameter=4.2e-6, arc_angle=math.radians(deg))
    R = seta.length / seta.arc_angle
    C = uniform_arc_compliance(R, seta.arc_angle, seta.EA(0)[0], seta.GA(0)[0], seta.EI(0)[0])
    np.testing.assert_allclose(C, unit_load_compliance(seta), rtol=1e-11)  # the two references agree
    k = stiffness(seta, order=3, n_elements=24)
    ref = compliance_to_stiffness(C, seta.chord_length)
    for name in FIVE + ("beta_f", "beta_m"):
        assert getattr(k, name) == pytest.approx(ref[name], rel=1e-8), name
    np.testing.assert_allclose(k.compliance, C, rtol=1e-8)


def test_default_settings_hold_1e7_on_a_very_slender_seta():
    """L/d = 1000 at the default order and mesh, against the unit-load integrals (fem.reference)."""
    from fem.reference import unit_load_compliance
    from fem.stiffnesses import compliance_to_stiffness

    s = Seta(shape="straight", length=110e-6, diameter=110e-9, modulus=1.6e9, chord_angle=math.radians(30))
    ref = compliance_to_stiffness(unit_load_compliance(s), s.chord_length)
    k = stiffness(s)
    for name in ("K_f", "K_m", "K_c", "K_g", "K_t"):
        assert getattr(k, name) == pytest.approx(ref[name], rel=1e-7), name


# ---- error estimates and the adaptive default (issue 11 item 1) ----------------------------------------------------
from fem.stiffnesses import ESTIMATED  # noqa: E402


def _actual_errors(k, ref):
    return {n: abs(getattr(k, n) / ref[n] - 1.0) for n in ESTIMATED}


@pytest.mark.parametrize("taper", [1.0, 0.1, 0.01, 0.001])
def test_adaptive_default_holds_its_tolerance_over_the_taper_family(taper):
    """Tapered, graded arc, tip/root diameter 1 -> 0.001 (EI at the tip 1e-12 of the root's): every quantity within
    the default tol = 1e-6 of the Castigliano integrals (quad_vec to 1e-13), and the estimate is an upper bound.
    A uniform P2 x 32 mesh was off by 2.1 % in K_c at taper 0.05 and by x93 at 0.001."""
    seta = GRADED.with_taper(taper)
    k = stiffness(seta)
    actual = _actual_errors(k, _reference(seta))
    assert k.mesh == "graded" and k.tol == 1e-6 and k.error <= 1e-6
    assert max(actual.values()) <= 1e-6
    # the estimate bounds the error quantity by quantity, to the reference's own round-off (~1e-10 here)
    for n in ESTIMATED:
        assert actual[n] <= k.errors[n] + 1e-9, (n, actual[n], k.errors[n])


def test_fixed_mesh_estimate_flags_a_bad_mesh():
    """The issue's case: P2 x 32 uniform at taper 0.05 gives K_c wrong by ~2 %; the estimate says so (same order,
    and above the truth), where before the number came with no warning."""
    seta = GRADED.with_taper(0.05)
    k = stiffness(seta, order=2, n_elements=32)
    actual = _actual_errors(k, _reference(seta))
    assert k.mesh == "uniform" and k.tol is None
    assert actual["K_c"] > 1e-2  # the defect being flagged
    assert actual["K_c"] <= k.errors["K_c"] <= 10 * actual["K_c"]


def test_estimate_converges_at_the_element_rate():
    """P3 on graded meshes: error and estimate both fall by ~2^6 per halving of h (the estimate assumes 2^5)."""
    seta = GRADED.with_taper(0.1)
    ref = _reference(seta)
    from fem.clamped import graded_nodes
    from fem.stiffnesses import _estimate, _linear
    from fem.clamped import make_model

    sols = [_linear(seta, make_model(seta, 3, nodes=graded_nodes(seta, n))) for n in (8, 16, 32)]
    errs = [max(abs(s["values"][q] / ref[q] - 1) for q in ESTIMATED) for s in sols]
    assert np.all(np.log2(np.array(errs[:-1]) / errs[1:]) > 5.0), errs
    est = _estimate(sols, [8, 16, 32], 3)
    assert errs[2] <= max(est.values()) <= 4 * errs[2]


def test_unreachable_tolerance_is_refused_with_the_quantity_named():
    from fem.errors import ToleranceError

    with pytest.raises(ToleranceError, match=r"estimated relative error of \w+ .* tol = 1e-13.*max_elements = 32"):
        stiffness(GRADED.with_taper(0.01), tol=1e-13, max_elements=32)
    with pytest.raises(ValueError, match="tol"):
        stiffness(GRADED, tol=0.0)


def test_stiffness_json_shows_the_estimate_beside_the_values():
    d = stiffness(GRADED).as_dict()
    assert set(d["relative_error_estimate"]) == set(ESTIMATED)
    assert d["mesh"] == "graded" and d["tol"] == 1e-6 and max(d["relative_error_estimate"].values()) <= 1e-6
