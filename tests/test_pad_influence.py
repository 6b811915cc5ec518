"""The 2-D model's linear response at the strip's junction with its pad (fem/continuum/influence.py) and the padded
seta built on it (calibration.pad.matched_padded_seta): identities in the linear limit, equilibrium, convergence
with the mesh, and the padded seta against a coarse 2-D region at equal mesh and criterion."""
import math

import numpy as np
import pytest

from fem import Contact, Seta
from fem.continuum import ContinuumModel, ContinuumSetup, MeshSpec, MicroSeta, micro_contact
from fem.continuum.influence import LinearPad, linear_pad

COARSE = MeshSpec(20, 2, 2)


def _strip(h):
    return Seta(section="rectangle", depth=4.2e-6, height=h), Contact()


def _setup(seta, contact, mesh=COARSE, measure="averaged"):
    return ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=mesh, measure=measure)


def _directions(n=16):
    th = np.linspace(-math.pi, math.pi, n, endpoint=False) + 0.05
    return np.column_stack([np.cos(th), np.sin(th)])


@pytest.mark.parametrize("h", [4.2e-6, 8.4e-6])
def test_the_free_root_solves_recombine_into_the_fixed_root_models_own_linear_response(h):
    """The fixed root (phi = 0) is the Schur complement of the free-root solves: the traction, the root displacement
    and the criterion's rate must equal the fixed-root model's own ``dz/df`` at zero load to solver precision
    (1e-12 measured; 1e-8 allowed: two factorisations of different matrices)."""
    seta, contact = _strip(h)
    lp = linear_pad(_setup(seta, contact))
    model = ContinuumModel(_setup(seta, contact))
    dz = model.zero_state().dz_df
    sigma_fixed, _ = model.pad_tractions(dz)
    q = np.column_stack([np.eye(2), lp.moment_gain])  # junction loads (f_t, f_n, m_c) per unit f_t, f_n
    sigma = q @ lp.sigma
    np.testing.assert_allclose(sigma, sigma_fixed, atol=1e-8 * np.abs(sigma_fixed).max())
    L0 = lp.chord_length
    u = np.stack([-dz[:, model.n_free], dz[:, model.n_free + 1]]) / L0  # columns: per unit f_t, f_n
    np.testing.assert_allclose(lp.compliance, u, rtol=1e-8)
    for d in _directions(8):
        assert lp.criterion_rate(d) == pytest.approx(model.criterion_rate_at_zero(d), rel=1e-8)


def test_the_traction_balances_the_junction_loads():
    """Per unit junction load the interface tractions have the force and the moment about the tip of that load
    (equilibrium of the whole free-root body), per unit depth and sigma_ad w: per unit f_n a normal resultant 1,
    per unit f_t a shear resultant k_s u_x of -1 (the pad slides toward -x), per unit m_c a moment
    about the tip of -L0 (m_c > 0 lifts the proximal edge); the others vanish (to 1e-8: the solves' round-off,
    2e-10 measured)."""
    from fem.continuum.cohesive import PadTrace

    seta, contact = _strip(4.2e-6)
    setup = _setup(seta, contact)
    lp = linear_pad(setup)
    trace = PadTrace(np.arange(lp.x.size), lp.x)
    sad, w, tp, L0 = setup.contact.sigma_ad, setup.contact.pad_width, setup.contact.pad_thickness, lp.chord_length
    F = np.array([trace.resultants(s)[0] for s in lp.sigma]) / (sad * w)
    T = np.array([trace.resultants(t)[0] for t in lp.tau]) / (sad * w)
    M = np.array([trace.resultants(s)[1] + tp * trace.resultants(t)[0] for s, t in zip(lp.sigma, lp.tau)])
    np.testing.assert_allclose(F, [0, 1, 0], atol=1e-8)
    np.testing.assert_allclose(T, [-1, 0, 0], atol=1e-8)
    np.testing.assert_allclose(M / (sad * w * L0), [0, 0, -1], atol=1e-8)
    # symmetric compliance (Maxwell-Betti), positive rotational compliance
    assert abs(lp.compliance[0, 1] - lp.compliance[1, 0]) < 1e-12 * np.abs(lp.compliance).max()
    assert lp.rotational_compliance > 0
    # the JSON round trip is exact
    again = LinearPad.from_dict(lp.as_dict())
    np.testing.assert_array_equal(again.means, lp.means)
    assert again.rotational_compliance == lp.rotational_compliance


def test_the_influence_functions_converge_with_the_mesh():
    """The criterion's rate over 32 directions, the moment gain and the rotational compliance on the graded meshes
    10f x f + f, f = 2, 4, 8: the changes shrink at an order above 1.2 (measured 1.5-2 for the rate on the
    default strip, 2.1 for the compliance; docs/detachment.md §2 gives 2.1 for the detachment load) and f = 8
    is within 1 % of f = 4 in the rate (0.69 % measured)."""
    seta, contact = _strip(4.2e-6)
    d = _directions(32)
    out = []
    for f in (2, 4, 8):
        lp = linear_pad(_setup(seta, contact, MeshSpec(10 * f, f, f)))
        out.append((np.array([lp.criterion_rate(x) for x in d]), lp.moment_gain, lp.rotational_compliance))
    for k in range(3):
        a, b, c = (np.atleast_1d(o[k]) for o in out)
        d1, d2 = np.max(np.abs(b - a)) / np.abs(c).max(), np.max(np.abs(c - b)) / np.abs(c).max()
        assert math.log2(d1 / d2) > 1.2, (k, d1, d2)
    assert np.max(np.abs(out[2][0] - out[1][0])) / out[2][0].max() < 0.01


@pytest.fixture(scope="module")
def linear_setae():
    """Linear coupled setae (the guided beam's exact linear limit, no table) with their pad geometry and linear pad."""
    from calibration.coupled import linear_guided
    from calibration.pad import pad_geometry
    from fem import stiffness
    from reduced import CoupledSeta

    out = []
    for h in (4.2e-6, 8.4e-6, 2.1e-6):
        seta, contact = _strip(h)
        C, a = linear_guided(stiffness(seta).compliance, seta.theta0, seta.chord_length, contact.force_scale)
        out.append((seta, contact, CoupledSeta(seta.theta0, seta.chord_length / contact.pad_width, C, a),
                    pad_geometry(seta, contact), linear_pad(_setup(seta, contact))))
    return out


@pytest.mark.parametrize("measure", ["averaged", "peak", "eq2"])
def test_the_matched_padded_seta_is_the_2d_model_in_the_linear_limit(linear_setae, measure):
    """On three setae the padded linear coupled seta's criterion along 16 directions, its pad moment and its root
    displacement equal the 2-D model's linear response (the fixed-root model's criterion_rate_at_zero, dz/df) at
    the same mesh and measure: to 1e-8 (round-off of the two solves, and the criterion's rate taken at t = 1e-7).
    The closed-form Winkler pad misses the averaged rate by 1-11 % (docs/detachment.md §6.2): the test tells."""
    from calibration.pad import matched_padded_seta, padded_seta

    d = _directions()
    t = 1e-7
    for seta, contact, lin, geo, lp in linear_setae:
        model = ContinuumModel(_setup(seta, contact, measure=measure))
        ref = np.array([model.criterion_rate_at_zero(x) for x in d])
        padded = matched_padded_seta(lin, geo, lp, measure, tol=0.0)
        got = padded.criterion(t * d[:, 0], t * d[:, 1]) / t
        np.testing.assert_allclose(got, ref, rtol=1e-8, atol=1e-8 * ref.max())
        r = padded.response(d[:, 0], d[:, 1])
        dz = model.zero_state().dz_df
        np.testing.assert_allclose(np.stack([r["u_t"], r["u_n"]]),
                                   (np.stack([-dz[:, model.n_free], dz[:, model.n_free + 1]]) / lp.chord_length) @ d.T,
                                   rtol=1e-8)
        if measure == "averaged":
            old = padded_seta(lin, geo, measure).criterion(t * d[:, 0], t * d[:, 1]) / t
            assert np.max(np.abs(old - ref)) / ref.max() > 1e-3


def test_fewer_forms_keep_the_criterion_within_their_bound(linear_setae):
    """reduced.pad.InfluenceCriterion with tol > 0 drops forms within tol max|A| of the segment between kept
    neighbours: on 20,000 random junction loads the criterion is never above the exact one and never below it by more
    than tol max|A| |q| (the bound of its docstring), and the default keeps a third of the windows or fewer."""
    from reduced.pad import InfluenceCriterion

    rng = np.random.default_rng(5)
    for _, _, _, _, lp in linear_setae:
        exact = InfluenceCriterion(lp.means, 0.0)
        q = rng.normal(size=(3, 20000)) * np.array([[0.3], [0.3], [0.02]])
        bound = np.abs(lp.means).max() * np.linalg.norm(q, axis=0)
        for tol in (1e-5, 1e-3):
            fewer = InfluenceCriterion(lp.means, tol)
            gap = exact(*q) - fewer(*q)
            assert gap.min() >= -1e-13 and np.all(gap <= tol * bound * (1 + 1e-9)), (tol, gap.max())
        assert InfluenceCriterion(lp.means).forms.shape[0] <= lp.means.shape[1] / 3


def test_bad_input_is_refused_in_one_line(linear_setae):
    from reduced.pad import InfluenceCriterion
    from reduced.padded import Junction, PaddedSeta

    _, _, lin, geo, lp = linear_setae[0]
    with pytest.raises(ValueError, match=r"^means: expected finite values of shape \(3, k >= 1\), got \(2, 5\)"):
        InfluenceCriterion(np.zeros((2, 5)))
    with pytest.raises(ValueError, match=r"^tol: expected a finite number in \[0, 1\), got -1"):
        InfluenceCriterion(lp.means, -1.0)
    with pytest.raises(ValueError, match=r"^rotational_compliance: expected a number > 0, got -1"):
        Junction(lp.moment_gain, lp.compliance, -1.0)
    with pytest.raises(ValueError, match=r"^compliance: expected a positive definite matrix"):
        Junction(lp.moment_gain, -np.eye(2), 1.0)
    junction = Junction(lp.moment_gain, lp.compliance, lp.rotational_compliance)
    with pytest.raises(ValueError, match=r"^tip_stiffness: expected inf with a junction"):
        PaddedSeta(lin, None, 1.0, geo.tip_compliance, junction=junction)
    with pytest.raises(ValueError, match=r"^tip_compliance: expected a number > 0 with a junction"):
        PaddedSeta(lin, None, junction=junction)
    with pytest.raises(ValueError, match=r"^junction: expected a Junction or None, got 'dict'"):
        PaddedSeta(lin, None, tip_compliance=1.0, junction={})


def _tip_compliance_closed_form(seta):
    """The rotational compliance of the root-clamped seta under a tip moment, ``int_0^L ds / EI(s)`` (rad / (N m)):
    the moment is the same at every section and there is no force, so each section turns by ``M ds / EI``
    (Timoshenko & Gere, *Mechanics of Materials*: the moment-area theorem), whatever the arc's shape. Integrated by
    scipy's quad."""
    from scipy.integrate import quad

    value, _ = quad(lambda s: 1.0 / float(seta.EI(np.array([s]))[0]), 0.0, float(seta.length), epsabs=0.0,
                    epsrel=1e-13, limit=200)
    return value


def test_a_table_flag_that_does_not_match_is_refused_in_one_line(linear_setae):
    """matched_padded_seta's carries_junction flag (the table carries the junction) against what the coupled seta's table
    records (``source["tip_spring"]``), and its inputs."""
    from calibration.coupled import CoupledSettings
    from calibration.pad import junction_settings, matched_padded_seta
    from reduced import CoupledSeta

    (seta, contact, lin, geo, lp), (_, _, _, _, other) = linear_setae[:2]
    k = junction_settings(seta, contact, lp).tip_spring
    tipped = CoupledSeta(lin.theta0, lin.lam, lin.compliance, lin.moment_gain,
                         source={"tip_spring": {"stiffness": k, "rotational_compliance": lp.rotational_compliance}})
    with pytest.raises(ValueError, match=r"^carries_junction: expected False for a coupled seta calibrated without "
                                         r"the junction .*, got True$"):
        matched_padded_seta(lin, geo, lp, carries_junction=True)
    with pytest.raises(ValueError, match=r"^carries_junction: expected True for a coupled seta calibrated with the "
                                         r"junction"):
        matched_padded_seta(tipped, geo, lp)
    with pytest.raises(ValueError, match=r"^linear.rotational_compliance: expected the .* the coupled seta's table "
                                         r"carries"):
        matched_padded_seta(tipped, geo, other, carries_junction=True)
    with pytest.raises(ValueError, match=r"^tip_spring: expected a number > 0, got -1"):
        CoupledSettings(tip_spring=-1.0)
    with pytest.raises(ValueError, match=r"^settings: expected a calibration.coupled.CoupledSettings, got 'dict'$"):
        junction_settings(seta, contact, lp, {})
    with pytest.raises(ValueError, match=r"^linear: expected a fem.continuum.influence.LinearPad"):
        junction_settings(seta, contact, None)
    with pytest.raises(ValueError, match=r"^coupled: expected a reduced.CoupledSeta, got 'NoneType'$"):
        matched_padded_seta(None, geo, lp)


def test_the_matched_padded_seta_keeps_work_equal_to_stored_energy(linear_setae):
    """Along a stuck path the work equals the stored energy (the junction's extra compliance C_2 - C is symmetric, so
    u stays the gradient of W*: 1e-6, the trapezoid's error on 2000 samples), and the pad lets go where the 2-D
    junction's criterion reaches 1."""
    from calibration.pad import matched_padded_seta

    _, _, lin, geo, lp = linear_setae[0]
    padded = matched_padded_seta(lin, geo, lp)
    path = padded.load_path([[0.01, 0.005], [0.0, 0.3]], n=2000)
    k = int(np.flatnonzero(path.stuck)[-1])
    assert path.work[k] == pytest.approx(path.energy[k], rel=1e-6)
    assert padded.criterion(*path.detach_load) == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_allclose(padded.extra_compliance, padded.extra_compliance.T, atol=1e-15)


def test_the_tip_spring_is_the_junction_in_series_with_its_own_seta(linear_setae):
    """calibration.pad.junction_settings: ``k = L0 sigma_ad w b / (c_r - S_aa)`` on the table's mesh, so that the beam's linear tip
    compliance with the spring is the 2-D level's c_r (to round-off, and to 1e-9 with the closed form ``int ds / EI``
    for the seta's own), and its linear root compliance and pad moment
    are the 2-D junction's to the strip-against-beam difference (measured 0.24-0.71 % and 0.06-0.39 % on these
    strips): well inside the 5 % by which another seta's junction is told from the seta's own."""
    from calibration.coupled import CoupledSettings, linear_guided
    from calibration.pad import junction_settings
    from fem import stiffness
    from reduced.padded import JUNCTION_TOL, Junction, junction_mismatch

    for seta, contact, _, _, lp in linear_setae:
        L0, Fu = seta.chord_length, contact.force_scale
        settings = junction_settings(seta, contact, lp, CoupledSettings(n_elements=8))
        S = np.array(stiffness(seta, order=3, n_elements=8).compliance)
        S[2, 2] += 1.0 / settings.tip_spring
        assert S[2, 2] * L0 * Fu == pytest.approx(lp.rotational_compliance, rel=1e-12)
        # and against the closed form int ds / EI of the uniform strip (the P3 beam is exact on it): the spring is
        # the junction's compliance beyond the seta's own, independent of the mesh
        exact = _tip_compliance_closed_form(seta) + 1.0 / settings.tip_spring
        assert exact * L0 * Fu == pytest.approx(lp.rotational_compliance, rel=1e-9)
        C, a = linear_guided(S, seta.theta0, L0, Fu)
        d_c, d_a = junction_mismatch(C, a, 0.0, 1.0, Junction(lp.moment_gain, lp.compliance,
                                                                lp.rotational_compliance))
        assert max(d_c, d_a) < 0.01 < JUNCTION_TOL, (d_c, d_a)


def test_another_setas_junction_is_refused_in_one_line(linear_setae):
    """The strips have the same angle and chord, so nothing but the junction's response tells them apart: another
    seta's junction gives a spring (the slender strip's c_r is 8x the default strip's S_aa: accepted before, and a
    padded seta with rho = 1 on it) but its linear response is 25 % and more off (it is refused), and a table
    calibrated by hand with that spring is refused by the padded seta too."""
    from calibration.coupled import linear_guided
    from calibration.pad import junction_settings, matched_padded_seta
    from fem import stiffness
    from reduced import CoupledSeta

    (seta, contact, _, geo, lp), (_, _, _, _, stubby), (_, _, _, _, slender) = linear_setae
    with pytest.raises(ValueError, match=r"^linear: expected the 2-D junction of this seta and contact "
                                         r"\(linear_pad_response\(seta, contact, ...\)\), its root compliance .* "
                                         r"another seta's, or a 2-D mesh too coarse for the strip\?\), got "
                                         r"'a LinearPad'$"):
        junction_settings(seta, contact, slender)
    with pytest.raises(ValueError, match=r"^linear.rotational_compliance: expected more than the beam's own"):
        junction_settings(seta, contact, stubby)  # stiffer than the beam: no spring takes compliance away
    with pytest.raises(ValueError, match=r"^seta: expected a fem.Seta, got 'NoneType'$"):
        junction_settings(None, contact, lp)
    with pytest.raises(ValueError, match=r"^contact: expected a fem.Contact, got 'NoneType'$"):
        junction_settings(seta, None, lp)
    # the spring of the slender strip's c_r on the default strip, by hand, and its linear table
    L0, Fu = seta.chord_length, contact.force_scale
    S = np.array(stiffness(seta, order=3, n_elements=8).compliance)
    k = 1.0 / (slender.rotational_compliance / (L0 * Fu) - S[2, 2])
    S[2, 2] += 1.0 / k
    C, a = linear_guided(S, seta.theta0, L0, Fu)
    table = CoupledSeta(seta.theta0, L0 / contact.pad_width, C, a,
                        source={"tip_spring": {"stiffness": k, "rotational_compliance": S[2, 2] * L0 * Fu}})
    with pytest.raises(ValueError, match=r"^junction: expected the linear response of this seta on its pad"):
        matched_padded_seta(table, geo, slender, carries_junction=True)


def test_a_junction_on_the_coarsest_2d_mesh_is_told_from_the_setas_own():
    """On the coarsest mesh the 2-D model takes (4 x 1 + 1, MeshSpec's minimum) the strip is not resolved: its
    junction's linear response is 8.2 % off the beam's with the spring (default strip; 2.1 % on 8 x 1 + 1, 0.24 % on
    20 x 2 + 2), and junction_settings says so in one line instead of building on it."""
    from calibration.pad import junction_settings, linear_pad_response

    seta, contact = _strip(4.2e-6)
    assert junction_settings(seta, contact, linear_pad_response(seta, contact, (8, 1, 1))).tip_spring > 0
    with pytest.raises(ValueError, match=r"^linear: expected the 2-D junction of this seta and contact .* \(they are "
                                         r"8\.\d% and 1\.\d% off: another seta's, or a 2-D mesh too coarse"):
        junction_settings(seta, contact, linear_pad_response(seta, contact, (4, 1, 1)))
