"""solve(): large deflection of the real seta, boundary conditions, extreme cases and errors (items 2, 3, 7, 8)."""
import math

import numpy as np
import pytest

from fem import ConvergenceError, Seta, solve
from fem.path import Settings
from fem.reference import shoot

SETA = Seta()  # docs/model.md default: tapered 60 deg arc, theta0 = 45 deg


def _e(th):
    return np.array([math.cos(th), -math.sin(th)]), np.array([-math.sin(th), -math.cos(th)])


def test_real_seta_large_deflection_matches_shooting():
    T, P, M = 4e-6, 6e-6, 5e-11
    sol = solve(SETA, tension=T, shear=P, moment=M, steps=4, order=3, n_elements=32)
    e_c, e_p = _e(SETA.chord_angle)
    ref = shoot(SETA, T * e_c + P * e_p, -M, guess=-0.5)
    np.testing.assert_allclose(sol.tip_displacement, ref.tip_displacement, rtol=0, atol=1e-7 * SETA.length)
    assert sol.tip_rotation == pytest.approx(-ref.tip_rotation, rel=1e-7)
    assert abs(sol.chord_rotation) > 0.3  # large: about 20 deg
    assert sol.reactions["root"]["moment"] == pytest.approx(-ref.root_moment, rel=1e-7)


def test_signs_of_the_cli_contract():
    # P > 0 and M > 0 raise the seta (theta grows), T > 0 stretches the chord
    assert solve(SETA, shear=1e-7, steps=1).chord_rotation > 0
    m = solve(SETA, moment=1e-12, steps=1)
    assert m.chord_rotation > 0 and m.tip_rotation > 0
    assert solve(SETA, tension=1e-7, steps=1).chord_strain > 0
    assert solve(SETA, tension=-1e-7, steps=1).chord_strain < 0


def test_guided_and_pinned_tips():
    g = solve(SETA, shear=5e-6, tip="guided", steps=2)
    assert g.tip_rotation == 0.0
    assert g.chord_rotation > 0
    # guided: the pad moment opposes the rotation it prevents; moments balance about the root
    assert g.reactions["tip"]["moment"] > 0
    p = solve(SETA, moment=1e-10, tip="pinned", steps=2)
    assert np.all(p.tip_displacement == 0.0) and abs(p.chord_rotation) < 1e-15
    np.testing.assert_allclose(p.reactions["tip"]["force"], -p.reactions["root"]["force"], rtol=1e-9)


def test_prescribed_tip_displacement_reproduces_the_force():
    P = 5e-6
    free = solve(SETA, shear=P, steps=3)
    d = solve(SETA, tip_displacement=free.tip_displacement, steps=3)
    np.testing.assert_allclose(d.tip_displacement, free.tip_displacement, rtol=1e-14)
    e_c, e_p = _e(SETA.chord_angle)
    # the support at the tip applies the force that produced that displacement
    np.testing.assert_allclose(d.reactions["tip"]["force"], P * e_p, rtol=1e-7, atol=1e-9 * P)
    assert d.chord_rotation == pytest.approx(free.chord_rotation, rel=1e-9)


def test_compression_past_buckling_reports_instability():
    # straight uniform cantilever, axial compression 1.5 x Euler's P_cr = pi^2 EI / (4 L^2)
    seta = Seta(shape="straight", diameter=4.2e-6)
    EI, L = seta.EI(0)[0], seta.length
    P_cr = math.pi**2 * EI / (4 * L**2)
    sol = solve(seta, tension=-1.5 * P_cr, steps=14, order=3, n_elements=16, allow_unstable=True)
    bif = [e for e in sol.events if e.kind == "bifurcation"]
    assert len(bif) == 1
    lo, hi = bif[0].between
    # the crossing is bracketed to ~1e-3 of the nominal step (Settings.bracket), around Engesser's
    # shear-corrected load P_E = P_cr / (1 + P_cr / kGA) (Timoshenko & Gere, Theory of Elastic Stability,
    # Sec. 2.17); the axial shortening moves it by O(P_cr / EA)
    assert hi - lo <= 2e-3 / 14
    P_E = P_cr / (1 + P_cr / seta.GA(0)[0])
    mid = 0.5 * (lo + hi) * 1.5 * P_cr
    assert abs(mid / P_E - 1) < 2 * P_cr / seta.EA(0)[0]
    assert sol.log[-1].det_sign != sol.log[0].det_sign  # the returned (straight) state is unstable
    assert sol.warnings and sol.warnings[0].startswith("the final state is unstable")
    assert sol.as_dict()["warnings"] == list(sol.warnings)
    # unless asked for, an unstable final state is an error, at the load factor of the sign change
    from fem.errors import UnstableError

    with pytest.raises(UnstableError, match="unstable.*allow_unstable") as info:
        solve(seta, tension=-1.5 * P_cr, steps=14, order=3, n_elements=16)
    assert lo <= info.value.load_factor <= hi


def test_strain_beyond_the_small_strain_range_is_flagged():
    """The issue's case: a tension of 1e3 N returned a chord strain of 45,000 with no note."""
    seta = Seta(shape="straight", diameter=4.2e-6)
    sol = solve(seta, tension=1e3, steps=1, order=2, n_elements=4)
    assert sol.chord_strain > 1e3
    assert any("small-strain range" in w for w in sol.warnings)
    small = solve(seta, tension=1e-6, steps=1, order=2, n_elements=4)
    assert small.warnings == ()


def test_a_coil_the_mesh_cannot_resolve_is_flagged():
    """Tip moment coiling the seta into 3 turns: 8 P2 elements turn by up to 8 rad each (tip 8 % of L off, flagged);
    96 elements by up to 0.92 rad (2e-6 L, not flagged)."""
    from scipy.integrate import quad

    flex = quad(lambda s: 1.0 / SETA.EI(np.array([s]))[0], 0, SETA.length, epsrel=1e-12)[0]
    M = 3 * 2 * math.pi / flex
    coarse = solve(SETA, moment=M, steps=8, order=2, n_elements=8, method="arc")
    assert any("does not resolve" in w and "turns" in w for w in coarse.warnings)
    fine = solve(SETA, moment=M, steps=8, order=2, n_elements=96, method="arc")
    assert not any("does not resolve" in w for w in fine.warnings)


def test_tapered_arc_tip_moment_beyond_full_turn():
    # pure moment: N = V = 0, curvature change M/EI(s) exactly; tip rotation M int ds/EI > 2 pi
    from scipy.integrate import quad, quad_vec

    seta = SETA
    flex = quad(lambda s: 1.0 / seta.EI(np.array([s]))[0], 0, seta.length, epsrel=1e-13)[0]
    M = 1.15 * 2 * math.pi / flex  # tip turns by 1.15 full turns
    sol = solve(seta, moment=M, steps=12, order=3, n_elements=48)
    assert sol.tip_rotation == pytest.approx(M * flex, rel=1e-9)
    assert sol.tip_rotation > 2 * math.pi

    def tangent(s):
        phi = -M * quad(lambda x: 1.0 / seta.EI(np.array([x]))[0], 0, s, epsrel=1e-13)[0]  # CCW
        psi = seta.tangent_angle(np.array([s]))[0] + phi
        return np.array([math.cos(psi), math.sin(psi)])

    chord = quad_vec(tangent, 0, seta.length, epsrel=1e-12)[0]
    tip = seta.position(np.array([0.0]))[:, 0] + chord
    np.testing.assert_allclose(sol.states[-1].position[:, -1], tip, atol=1e-8 * seta.length)


def test_states_fields_are_consistent():
    sol = solve(SETA, tension=1e-6, shear=3e-6, steps=2)
    st = sol.states[-1]
    n = st.s.size
    assert st.position.shape == (2, n) and st.bending_moment.shape == (n,)
    # tip loads only: the axial force is the tip force along the deformed section normal t(psi)
    e_c, e_p = _e(SETA.chord_angle)
    F = 1e-6 * e_c + 3e-6 * e_p
    t = np.vstack([np.cos(st.section_angle), np.sin(st.section_angle)])
    # Gauss-point values extrapolated to the output points (P2, 128 elements): measured 2e-5
    assert np.abs(st.axial_force - F @ t).max() < 1e-4 * np.abs(F).max()
    # and the bending moment along s is the moment of the tip force (equilibrium), to the element accuracy
    d = st.position[:, -1:] - st.position
    M_eq = d[0] * F[1] - d[1] * F[0]
    assert np.abs(st.bending_moment - M_eq).max() < 1e-4 * np.abs(M_eq).max()  # measured 1.4e-5
    A, I, h = SETA.area(st.s), SETA.inertia(st.s), SETA.thickness(st.s)
    np.testing.assert_allclose(st.fibre_stress_top, st.axial_force / A - st.bending_moment * h / (2 * I))


def test_nonconvergence_raises_with_load_level():
    with pytest.raises(ConvergenceError) as info:
        solve(SETA, shear=2e-5, steps=1, method="load", settings=Settings(max_iter=2, min_step=0.01))
    assert "load factor" in str(info.value)
    assert 0.0 <= info.value.load_factor < 1.0


@pytest.mark.parametrize(
    "kwargs, word",
    [(dict(steps=0), "steps"), (dict(steps=-3), "steps"), (dict(tip="glued"), "tip"),
     (dict(tension=float("nan")), "tension"), (dict(method="newton"), "method"),
     (dict(tip_displacement=(1e-6,)), "tip_displacement")],
)
def test_bad_input(kwargs, word):
    with pytest.raises(ValueError, match=word):
        solve(SETA, **kwargs)


@pytest.mark.parametrize(
    "diameter, length, modulus",
    [(0.11e-6, 110e-6, 1.6e9), (4.2e-6, 12.6e-6, 1.6e9), (4.2e-6, 110e-6, lambda s: 1.6e9 * 1000.0 ** (-s / 110e-6))],
    ids=["L/d=1000", "L/d=3", "E-1000x"],
)
def test_slender_thick_graded_large_deflection_match_shooting(diameter, length, modulus):
    # L/d = 1000: EA L^2/EI = 1.6e7 (the stiff, locking-prone limit); L/d = 3: shear is 6 % of the compliance;
    # E falling 1000x from root to tip
    seta = Seta(shape="straight", length=length, diameter=diameter, modulus=modulus)
    s = np.linspace(0, length, 2001)
    EI = 1.0 / np.mean(1.0 / seta.EI(s))  # harmonic mean: the cantilever's effective bending stiffness
    P = 3.0 * EI / length**2  # P L^2/EI = 3: about 50 deg of tip rotation
    sol = solve(seta, shear=P, steps=1, order=3, n_elements=16)
    _, e_p = _e(seta.chord_angle)
    ref = shoot(seta, P * e_p, guess=-sol.tip_rotation)  # the same branch; shooting makes it exact
    np.testing.assert_allclose(sol.tip_displacement, ref.tip_displacement, rtol=0, atol=1e-7 * length)
    assert sol.tip_rotation == pytest.approx(-ref.tip_rotation, rel=1e-7)
    assert sum(r.iterations for r in sol.log) <= 12  # one load step, Newton with the consistent tangent


def test_compressed_curved_seta_gives_the_same_branch_whatever_the_step_count():
    """A large compressive step once let Newton settle on an unstable branch (chord stretching under
    compression, det < 0) depending on ``steps``; load steps that cross a determinant sign change or need
    many iterations are now halved, so every step count follows the branch from zero."""
    seta = Seta()
    EI, L = seta.EI(0)[0], seta.length
    rots = []
    for steps in (1, 2, 3, 10):
        sol = solve(seta, tension=-3 * EI / L**2, steps=steps)
        assert all(r.det_sign == 1 for r in sol.log)
        assert sol.chord_strain < 0  # compression shortens the chord
        rots.append(sol.chord_rotation)
    np.testing.assert_allclose(rots, rots[-1], rtol=1e-8)


def test_error_estimate_of_a_solve_against_shooting():
    """Real seta under T, P, M (the shooting reference of test_real_seta_large_deflection_matches_shooting): the
    estimate from the solve on twice the elements is the error to within 6 % on P2-P4 with 2-16 elements
    (measured 0.94-1.06); asserted to 20 % here."""
    seta = SETA
    T, P, M = 4e-6, 6e-6, 5e-11
    e_c, e_p = _e(seta.chord_angle)
    ref = shoot(seta, T * e_c + P * e_p, -M, guess=-0.5)
    for order, n in ((2, 8), (3, 4)):
        sol = solve(seta, tension=T, shear=P, moment=M, steps=4, order=order, n_elements=n, error_estimate=True)
        err = np.linalg.norm(sol.tip_displacement - ref.tip_displacement) / seta.length
        est = sol.errors["tip_displacement"]
        assert sol.errors["n_elements_compared"] == 2 * n
        assert 0.8 * err <= est <= 1.2 * err, (order, n, err, est)
        assert sol.as_dict()["error_estimate"]["tip_displacement"] == est
    assert solve(seta, tension=T, steps=1, order=2, n_elements=8).errors == {}
