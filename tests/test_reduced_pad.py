"""The pad on its Winkler layer (reduced/pad.py, reduced/padded.py, calibration/pad.py): closed forms, limits,
equilibrium, and the padded reduced seta against the 2-D contact-stress model on a coarse mesh."""
import math

import numpy as np
import pytest

from reduced.pad import HetenyiPad, PadCriterion, WinklerPad

W, TP, E, KN = 11.0, 1.1, 1600.0, 50.0  # the 2-D level's defaults (µm, MPa, MPa/µm)
FOOT = (-2.1757, 2.1741)  # the fem/ default strip's footprint (µm)


def test_rigid_pad_is_eq2_exactly():
    rng = np.random.default_rng(1)
    ft, fn, m = rng.normal(size=(3, 200))
    for pad in (HetenyiPad(W, TP, math.inf, KN, FOOT), WinklerPad(W, TP, math.inf, KN, FOOT)):
        peak = PadCriterion(pad, 10.0, measure="peak")
        np.testing.assert_allclose(peak(ft, fn, m), fn + 60.0 * np.abs(m), rtol=1e-14, atol=1e-14)
        # the mean over the window next to the edge of a linear traction: Eq. 2 with the moment arm w/2 - ell/2
        avg = PadCriterion(pad, 10.0, lever=0.01)
        np.testing.assert_allclose(avg(ft, fn, m), fn + 60.0 * (1 - 1 / 20) * np.abs(m - 0.01 * ft), rtol=1e-12)


def test_stiff_pad_tends_to_eq2_at_the_rate_of_its_flexibility():
    # the pad's flexibility is k_n w^4 / D ~ 1/E: the criterion's departure from Eq. 2 falls like 1/E
    fn, m = np.array([0.3, 0.0, 0.5]), np.array([0.0, 0.01, -0.02])
    err = []
    for scale in (1e3, 1e4, 1e5):
        c = PadCriterion(HetenyiPad(W, TP, E * scale, KN, FOOT), 10.0, measure="peak")
        err.append(np.max(np.abs(c(0.0, fn, m) - (fn + 60 * np.abs(m)))))
    rates = np.log10(np.array(err[:-1]) / np.array(err[1:]))
    assert np.all(np.abs(rates - 1.0) < 0.05), rates


def test_hetenyi_infinite_beam_limits():
    # a pad many bending lengths long with a footprint of 1e-4 of them: Hetényi's infinite beam under a point force,
    # sigma(0) = P beta / 2, and under a moment, footprint rotation theta = Q beta^3 / k
    pad = HetenyiPad(200.0, TP, E, KN, (-1e-4, 1e-4))
    b = pad.beta
    assert pad.influence(0.0)[0] == pytest.approx(b / 2, rel=1e-4)
    assert pad.rotational_stiffness() == pytest.approx(KN / b ** 3, rel=1e-3)
    # the deflection under a point force: (P beta / 2k) e^{-beta x} (cos beta x + sin beta x)
    x = np.linspace(0.5, 8.0, 7)
    np.testing.assert_allclose(pad.influence(x)[0], b / 2 * np.exp(-b * x) * (np.cos(b * x) + np.sin(b * x)),
                               rtol=1e-3, atol=1e-6 * b)


@pytest.mark.parametrize("foot", [FOOT, (-5.5, 1.0), (-0.7, 0.75)])
def test_finite_elements_converge_to_hetenyi_at_second_order(foot):
    # the FE pad with no shear strain, its plane section bonded to the footprint and no top-face bonding is
    # Hetényi's finite beam with a rigid footprint: an independent solver of the same problem
    ref = HetenyiPad(W, TP, E, KN, foot)
    x = np.linspace(-W / 2, W / 2, 801)
    g = ref.influence(x)
    err = []
    for n in (50, 100, 200, 400):
        fe = WinklerPad(W, TP, E, KN, foot, shear=False, bonded_top=False, elements=n)
        err.append(np.max(np.abs(fe.influence(x) - g), axis=1) / np.max(np.abs(g), axis=1))
    err = np.array(err)
    rates = np.log2(err[:-1] / err[1:])
    assert np.all(rates > 1.8), rates
    assert np.all(err[-1] < 2e-4), err[-1]
    assert WinklerPad(W, TP, E, KN, foot, shear=False, bonded_top=False, elements=400).rotational_stiffness() == \
        pytest.approx(ref.rotational_stiffness(), rel=2e-4)


@pytest.mark.parametrize("pad", [HetenyiPad(W, TP, E, KN, FOOT), WinklerPad(W, TP, E, KN, FOOT, joint=380.0),
                                 WinklerPad(W, TP, E, KN, (-5.5, -1.0), joint=100.0)])
def test_traction_balances_the_pad_loads(pad):
    x = np.linspace(-W / 2, W / 2, 400001)
    g = pad.influence(x)
    trap = lambda y: float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))  # noqa: E731
    # per unit P: resultant 1, moment 0; per unit Q: resultant 0, moment 1
    np.testing.assert_allclose([trap(g[0]), trap(x * g[0]), trap(g[1]), trap(x * g[1])], [1, 0, 0, 1], atol=1e-6)
    np.testing.assert_allclose(pad.cumulative(W / 2), [1.0, 0.0], atol=1e-9)
    # and the traction under combined loads is their superposition
    np.testing.assert_allclose(pad.traction(x[::1000], 2.0, -3.0), 2 * g[0, ::1000] - 3 * g[1, ::1000], rtol=1e-12)


def test_the_tip_spring_enters_the_linear_seta_exactly():
    # the guided seta with a rotational spring at its tip is the Schur complement of the 3x3 compliance with the
    # spring's compliance added to S_aa: PaddedSeta's linear part must equal it
    from calibration.coupled import linear_guided
    from reduced import CoupledSeta
    from reduced.padded import PaddedSeta

    rng = np.random.default_rng(3)
    A = rng.normal(size=(3, 3))
    S = A @ A.T + 3 * np.eye(3)
    theta0, L0, Fu, K = 0.8, 1.0e-4, 4.4e-5, 0.7
    C, a = linear_guided(S, theta0, L0, Fu)
    S2 = S.copy()
    S2[2, 2] += 1.0 / (K * L0 * Fu)
    C2, a2 = linear_guided(S2, theta0, L0, Fu)
    padded = PaddedSeta(CoupledSeta(theta0, 10.0, C, a), None, K, S[2, 2] * L0 * Fu)
    f = rng.normal(size=(2, 5))
    r = padded.response(*f)
    np.testing.assert_allclose(r["m_c"], a2 @ f, rtol=1e-12)
    np.testing.assert_allclose(np.stack([r["u_t"], r["u_n"]]), C2 @ f, rtol=1e-12)
    np.testing.assert_allclose(r["w"], 0.5 * np.sum(f * (C2 @ f), axis=0), rtol=1e-12)
    # without the spring and with Eq. 2, the padded seta is the coupled seta
    plain = PaddedSeta(CoupledSeta(theta0, 10.0, C, a))
    phi = np.linspace(-3, 3, 13)
    np.testing.assert_allclose(plain.detachment_along(phi)[0], CoupledSeta(theta0, 10.0, C, a).detachment_along(phi)[0],
                               rtol=1e-9)


@pytest.fixture(scope="module")
def default_strip():
    from calibration.coupled import linear_guided
    from calibration.pad import pad_geometry
    from fem import Contact, Seta, stiffness
    from reduced import CoupledSeta

    seta, contact = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6), Contact()
    C, a = linear_guided(stiffness(seta).compliance, seta.theta0, seta.chord_length, contact.force_scale)
    return seta, contact, CoupledSeta(seta.theta0, seta.chord_length / contact.pad_width, C, a), \
        pad_geometry(seta, contact)


@pytest.mark.parametrize("measure, tol", [("averaged", 0.05), ("eq2", 0.02)])
def test_padded_criterion_matches_the_2d_models_linear_response(default_strip, measure, tol):
    """The criterion's rate at zero load along 16 load directions: the padded linear coupled seta against the 2-D
    model (mesh 40 x 4 + 4, a few tenths of a second) at the same criterion, as a fraction of the largest rate.

    Tolerance: the mesh (40 x 4 + 4 is about 1 % from its limit, docs/detachment.md) plus the pad model's own error
    against 2-D tractions (3.5 % measured here for the averaged criterion, 1.1 % at Eq. 2, where only the tip spring
    matters). Eq. 2 on the rigid pad misses by 15 % (averaged) and the seta without the tip spring by 6 % (eq2):
    the test fails on either."""
    from calibration.pad import padded_seta
    from fem.continuum import ContinuumModel, ContinuumSetup, MeshSpec, MicroSeta, micro_contact

    seta, contact, lin, geo = default_strip
    model = ContinuumModel(ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=MeshSpec(40, 4, 4),
                                          measure=measure))
    th = np.linspace(-math.pi, math.pi, 16, endpoint=False)
    d = np.column_stack([np.cos(th), np.sin(th)])
    ref = np.array([model.criterion_rate_at_zero(x) for x in d])
    t = 1e-6

    def error(m):
        return np.max(np.abs(m.criterion(t * d[:, 0], t * d[:, 1]) / t - ref)) / ref.max()

    assert error(padded_seta(lin, geo, measure)) < tol
    assert error(lin) > 2 * tol  # Eq. 2 about the tip, tip held: the test can tell
    if measure == "eq2":
        assert error(padded_seta(lin, geo, measure, tip_spring=False)) > 2 * tol


def test_padded_region_scans_and_bad_input_is_refused(default_strip):
    from calibration.pad import padded_seta
    from reduced.padded import PaddedSeta

    seta, contact, lin, geo = default_strip
    padded = padded_seta(lin, geo, "averaged")
    from reduced.metrics import compare_regions, reduced_polygon

    # the thin pad concentrates the traction: its region is smaller than the rigid pad's (Eq. 2, the same seta) and
    # lies mostly inside it (the tip spring widens it a little along the zero-moment line)
    m = compare_regions(reduced_polygon(padded.adhesion_region(n=200, rays=128)),
                        reduced_polygon(lin.adhesion_region(n=200, rays=128)))
    assert 0.3 < m["area_ratio"] < 0.9 and m["iou"] > 0.95 * m["area_ratio"]
    phi = np.linspace(-3, 3, 7)
    r, status = padded.detachment_along(phi)
    assert np.all(status == "detached")
    np.testing.assert_allclose(padded.criterion(r * np.cos(phi), r * np.sin(phi)), 1.0, rtol=1e-9)
    with pytest.raises(ValueError, match=r"^footprint: expected .*, got"):
        WinklerPad(W, TP, E, KN, (1.0, -1.0))
    with pytest.raises(ValueError, match=r"^k_n: expected a number > 0, got -1"):
        HetenyiPad(W, TP, E, -1.0, FOOT)
    with pytest.raises(ValueError, match=r"^measure: expected one of averaged, peak, got 'mean'"):
        PadCriterion(HetenyiPad(W, TP, E, KN, FOOT), 10.0, measure="mean")
    with pytest.raises(ValueError, match=r"^tip_compliance: expected .*, got 0.0"):
        PaddedSeta(lin, None, 1.0, 0.0)
    with pytest.raises(ValueError, match=r"^seta: expected a CoupledSeta, got 'dict'"):
        PaddedSeta({})
    with pytest.raises(ValueError, match=r"^measure: expected one of averaged, peak, eq2, got 'x'"):
        padded_seta(lin, geo, "x")


def test_padded_region_against_a_coarse_2d_region():
    """Detachment loads of the padded coupled seta against the 2-D model's default (averaged) criterion on 12 rays of
    a coarse mesh (20 x 2 + 2), slender strip (h = 2.1 µm); the coupled setae calibrated from the beam on the same 12
    directions (the table's rays: no interpolation in angle, so no refinement is needed; 48 rays give the same
    errors to 1e-4), 2-4 s each.

    * On the 2-D level's own linear junction solved on the same mesh, with the junction's rotational compliance
      as a spring at the guided tip (calibration.pad.junction_settings), the linear limit is the 2-D model's and
      the large-rotation response the beam's with the junction in series: largest relative difference below 0.012
      and mean below 0.005 (measured 0.0083 and 0.0036). Carried by a soft tip of the seta instead (retired since,
      docs/reduced.md) it was farther, the more the longer the tip: one element of 16, 0.0251 and 0.0058, of 64,
      0.0135 and 0.0042 (measured, not asserted: each was a calibration on that many elements).
    * The same junction with the guided seta's remainder scaled by rho instead (measured 0.039 and 0.017) fails
      that bound and passes 0.06 / 0.022; with the linear seta (no remainder) it is off by up to a factor of 6.
    * The closed-form Winkler pad: largest 0.15 and mean 0.06 (measured 0.120 and 0.034; the coarse mesh is 4-7 %
      from its limit in IoU, docs/detachment.md §6). The rigid pad (Eq. 2, the coupled seta alone) is off by a
      factor of about 2 on this seta: the test fails on it."""
    from calibration.coupled import CoupledSettings, calibrate_coupled
    from calibration.pad import junction_settings, matched_padded_seta, pad_geometry, padded_seta
    from fem import Contact, Seta
    from fem.continuum import ContinuumSetup, MeshSpec, MicroSeta, micro_contact
    from fem.continuum.detachment import adhesion_region
    from fem.continuum.influence import linear_pad

    seta, contact = Seta(section="rectangle", depth=4.2e-6, height=2.1e-6), Contact()
    settings = CoupledSettings(rays=12, max_rays=12)
    th = np.linspace(-math.pi, math.pi, settings.rays, endpoint=False)  # calibrate_coupled's first rays
    setup = ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=MeshSpec(20, 2, 2))
    fe = adhesion_region(setup, np.column_stack([np.cos(th), np.sin(th)]), workers=1)
    assert all(r.status == "detached" for r in fe.rays)
    ref = np.array([r.t for r in fe.rays])
    coupled = calibrate_coupled(seta, contact, settings)
    geo = pad_geometry(seta, contact)
    lp = linear_pad(setup)

    def error(model):
        r, status = model.detachment_along(th)
        assert np.all(status == "detached")
        return np.abs(r / ref - 1)

    sprung = calibrate_coupled(seta, contact, junction_settings(seta, contact, lp, settings))
    # the table's linear tip compliance is the junction's (the spring in series with the beam's own S_aa), and the
    # beam resolves it (the spring has no length): its discretisation error, 8 against 16 elements, 1.5e-6 measured
    assert sprung.source["tip_spring"]["rotational_compliance"] == pytest.approx(lp.rotational_compliance, rel=1e-12)
    assert sprung.table.error["fe_criterion"] < 1e-5
    padded = matched_padded_seta(sprung, geo, lp, "averaged", carries_junction=True)
    assert padded.rho == pytest.approx(1.0, rel=1e-12)
    err = error(padded)
    assert err.max() < 0.012 and err.mean() < 0.005, err
    err = error(matched_padded_seta(coupled, geo, lp, "averaged"))
    assert err.max() > 0.03 and err.max() < 0.06 and err.mean() < 0.022, err
    assert error(matched_padded_seta(coupled.linear, geo, lp, "averaged")).max() > 0.5
    err = error(padded_seta(coupled, geo, "averaged"))
    assert err.max() < 0.15 and err.mean() < 0.06, err
    assert np.max(np.abs(coupled.detachment_along(th)[0] / ref - 1)) > 0.5


def test_padded_seta_paths_and_energy(default_strip):
    """Along a stuck path the work equals the stored energy (the tip spring's quadratic keeps u = grad W*), the pad
    lets go where the padded criterion reaches 1, and the state is the coupled seta's with the spring."""
    from calibration.pad import padded_seta

    _, _, lin, geo = default_strip
    padded = padded_seta(lin, geo, "averaged")
    path = padded.load_path([[0.01, 0.005], [0.0, 0.3]], n=2000)
    k = int(np.flatnonzero(path.stuck)[-1])
    assert path.work[k] == pytest.approx(path.energy[k], rel=1e-6)
    assert padded.criterion(*path.detach_load) == pytest.approx(1.0, abs=1e-6)
    e = padded.equilibrium([0.01, 0.02], [0.0, 0.01])
    np.testing.assert_allclose(e.m_c, padded.response([0.01, 0.02], [0.0, 0.01])["m_c"], rtol=1e-12)
    assert np.all(e.stuck) and not padded.equilibrium(0.0, 0.99).stuck
    emap = padded.energy_map(np.linspace(-0.01, 0.01, 3), np.linspace(0.0, 0.01, 2))
    assert emap.energy.shape == (2, 3) and np.all(emap.energy >= 0)
