"""The 2-D continuum seta: beam limit, statics of the free root, mesh, input checks, failures."""
import numpy as np
import pytest

from fem.continuum import (ArcStrip, ContinuumModel, ContinuumSetup, ConvergenceError, Interface,
                           MeshSpec, PadContact)

E, NU, H, B, L = 1600.0, 0.3, 4.2, 4.2, 110.0  # MPa, -, µm, µm, µm


def _vertical_cantilever(f):
    """A straight vertical strip clamped in a (nearly) rigid, rigidly bonded pad; root free."""
    seta = ArcStrip(chord_length=L, chord_angle=np.pi / 2, height=H, depth=B, modulus=E, poisson=NU)
    setup = ContinuumSetup(seta, contact=PadContact(pad_modulus=1e4 * E),
                           interface=Interface(1e7, 1e7), root="free",
                           mesh=MeshSpec(n_along=10 * f, n_across=f, n_pad=f))
    return ContinuumModel(setup)


def test_cantilever_deflection_matches_timoshenko_beam_and_converges():
    """Root deflection under a small transverse root force: P L^3/(3 E I) + P L/(kappa G A).

    Reference: Timoshenko beam with kappa = 5/6 (the shear term is 0.1 % of the total at
    L/h = 26, so the choice of kappa, 5/6 or 2/3, moves it by 3e-4).
    """
    deflections = []
    for f in (1, 2, 4):
        m = _vertical_cantilever(f)
        s = m.solve(1e-4, 0.0)
        deflections.append(-(m.root_position(s) - m.geometry.root_centre)[0])
    P = 1e-4 * m.force_unit
    I, A, G = B * H**3 / 12, B * H, E / (2 * (1 + NU))
    ref = P * L**3 / (3 * E * I) + P * L / (5 / 6 * G * A)
    d = np.asarray(deflections)
    # 2-D vs beam: rigid root section and the clamp's local flexibility, O((h/L)^2) ~ 1e-3
    assert abs(d[-1] / ref - 1) < 2e-3
    steps = np.abs(np.diff(d))
    assert steps[1] < steps[0] / 4  # self-convergence at least second order in h


def test_free_root_contact_moment_is_eq1_statics():
    """With a free root, the pad's moment equals the root load's moment about the pad (Eq. 1)."""
    seta = ArcStrip(arc_angle=0.5)
    m = ContinuumModel(ContinuumSetup(seta, root="free", mesh=MeshSpec(20, 2, 2)))
    ft, fn = 0.02, 0.01
    s = m.solve(ft, fn)
    F, M = m.interface_resultants(s)
    x, y = m.root_position(s)
    tp = m.geometry.pad_thickness
    Ft, Fn = ft * m.force_unit, fn * m.force_unit
    M_eq1 = x * Fn - (y + tp) * (-Ft)  # moment of (-F_t, F_n) at (x, y + t_p)
    np.testing.assert_allclose(F, Fn, rtol=1e-9)
    # the linear springs act at the displaced pad (u ~ sigma/k ~ 0.01 µm): relative O(u / L0)
    np.testing.assert_allclose(M, M_eq1, rtol=5e-4)
    assert s.phi != 0.0


def test_fixed_root_carries_part_of_the_moment():
    """Holding the root rotation (the foot) relieves the pad: |M_c| below the free-root value."""
    seta = ArcStrip(arc_angle=0.5)
    spec = MeshSpec(20, 2, 2)
    fixed = ContinuumModel(ContinuumSetup(seta, root="fixed", mesh=spec))
    free = ContinuumModel(ContinuumSetup(seta, root="free", mesh=spec))
    Mf = fixed.interface_resultants(fixed.solve(0.02, 0.0))[1]
    Mr = free.interface_resultants(free.solve(0.02, 0.0))[1]
    assert 0 < Mf < Mr


def test_mesh_is_conforming_and_named():
    m = ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.8), mesh=MeshSpec(12, 2, 2)))
    mesh = m.geometry.mesh
    # conforming: every interior facet has two elements, so boundary facets = outline only
    assert set(mesh.boundaries) >= {"root", "pad_bottom"}
    assert mesh.boundaries["root"].size == 2
    np.testing.assert_allclose(m.trace.x[[0, -1]], [-5.5, 5.5])
    assert np.all(np.diff(m.trace.x) > 0)
    assert mesh.p[1].min() == pytest.approx(-m.geometry.pad_thickness)


@pytest.mark.parametrize("kwargs, name", [
    (dict(root="clamped"), "root"),
    (dict(measure="max"), "measure"),
    (dict(rtol=0.1), "rtol"),
    (dict(averaging_length=100.0), "averaging_length"),
])
def test_setup_rejects_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ContinuumSetup(ArcStrip(), **kwargs)


@pytest.mark.parametrize("cls, kwargs, name", [
    (Interface, dict(k_n=-1.0), "k_n"),
    (PadContact, dict(sigma_ad=0.0), "sigma_ad"),
    (MeshSpec, dict(n_along=2), "n_along"),
    (MeshSpec, dict(corner_grading=0.5), "corner_grading"),
    (ArcStrip, dict(chord_angle=2.0), "chord_angle"),
])
def test_parameters_reject_bad_input(cls, kwargs, name):
    with pytest.raises(ValueError, match=name):
        cls(**kwargs)


def test_pad_too_narrow_for_the_strip_is_rejected():
    with pytest.raises(ValueError, match="pad_width"):
        ContinuumModel(ContinuumSetup(ArcStrip(chord_angle=np.radians(30)),
                                      contact=PadContact(pad_width=6.0)))


def test_shallow_tip_is_rejected():
    with pytest.raises(ValueError, match="tip tangent"):
        ContinuumModel(ContinuumSetup(ArcStrip(chord_angle=np.radians(8))))


def test_near_vertical_seta_solves():
    """theta0 = 89 deg: the strip meets the pad almost square; equilibrium converges."""
    m = ContinuumModel(ContinuumSetup(ArcStrip(chord_angle=np.radians(89)), mesh=MeshSpec(20, 2, 2)))
    s = m.solve(0.01, 0.01)
    assert s.iterations <= 6 and 0 < s.criterion < 1


def test_compressive_limit_point_fails_with_the_load_reached():
    """Pushing a curved seta along its chord: a limit point; the error says where it stopped."""
    m = ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=MeshSpec(12, 1, 1)))
    with pytest.raises(ConvergenceError, match="stopped at f =") as info:
        m.solve(-3.0, -3.0, steps=8, min_fraction=1 / 64)
    reached = np.asarray(info.value.load_reached)
    assert 0 < np.hypot(*reached) < np.hypot(3.0, 3.0)
    assert 0 <= info.value.fraction < 1


def test_straight_column_in_compression_detaches_before_its_euler_load():
    """Pushing a straight seta along its chord: the pad thickness gives F_t a lever arm t_p, an
    imperfection that bending amplifies by 1/(1 - P/P_cr), so the pad detaches just below the
    clamped–guided Euler load P_cr = pi^2 E I / L^2 (Timoshenko & Gere, Theory of Elastic Stability,
    Sec. 2.1), and never above it; past P_cr load control would report the lost stability instead.
    """
    from fem.continuum.detachment import detach_along

    m = ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.0), mesh=MeshSpec(20, 2, 2)))
    d = -np.array([np.cos(np.pi / 4), np.sin(np.pi / 4)])
    r = detach_along(m, d, t_max=2.0)
    f_euler = np.pi**2 * E * B * H**3 / 12 / L**2 / m.force_unit
    assert r.status == "detached"
    assert 0.85 * f_euler < r.t < f_euler


def test_bad_solver_and_mesh_arguments_are_value_errors():
    with pytest.raises(ValueError, match="n_along = 60.0"):
        MeshSpec(n_along=60.0)
    m = ContinuumModel(ContinuumSetup(ArcStrip(), mesh=MeshSpec(8, 1, 1)))
    with pytest.raises(ValueError, match=r"min_fraction = 0"):
        m.solve(0.0, 0.1, min_fraction=0)
    other = ContinuumModel(ContinuumSetup(ArcStrip(), mesh=MeshSpec(12, 1, 1)))
    with pytest.raises(ValueError, match="another model"):
        m.solve(0.0, 0.1, start=other.zero_state())
    # the continuum's failures are fem's: one except catches both models
    import fem

    assert issubclass(ConvergenceError, fem.ConvergenceError)
