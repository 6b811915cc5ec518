"""The discretised Reissner beam: consistent tangent, stress-free reference, objectivity, locking, reactions."""
import dataclasses
import math

import numpy as np
import pytest

from fem import Seta, solve
from fem.beam import BeamModel, Constraints, band_to_sparse
from fem.beamspec import BeamSpec

TAPERED = Seta(modulus=(1.6e9, 0.8e9))  # tapered, graded 60 deg arc (docs/model.md default geometry)


def _fd_tangent(model, U, h=1e-6):
    K = np.zeros((model.n, model.n))
    for j in range(model.n):
        e = np.zeros(model.n)
        e[j] = h
        K[:, j] = (model.internal_force(U + e) - model.internal_force(U - e)) / (2 * h)
    return K


@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_tangent_matches_finite_differences_of_residual(order):
    # the exact second variation (consistent tangent) against central differences, O(h^2) ~ 1e-11 relative
    model = BeamModel(TAPERED, order=order, n_elements=3)
    U = 0.1 * np.random.default_rng(order).standard_normal(model.n)  # large rotations and stretches
    _, ab = model.assemble(U)
    K = band_to_sparse(model, ab).toarray()
    Kfd = _fd_tangent(model, U)
    assert np.abs(K - Kfd).max() <= 1e-8 * np.abs(K).max()
    np.testing.assert_allclose(K, K.T, atol=1e-14 * np.abs(K).max())  # dead loads: symmetric


def test_residual_is_energy_gradient():
    model = BeamModel(TAPERED, order=2, n_elements=4)
    U = 0.05 * np.random.default_rng(0).standard_normal(model.n)
    h = 1e-6
    g = np.array([(model.energy(U + h * e) - model.energy(U - h * e)) / (2 * h) for e in np.eye(model.n)])
    r = model.internal_force(U)
    assert np.abs(g - r).max() <= 1e-8 * np.abs(r).max()


@pytest.mark.parametrize("seta", [TAPERED, Seta(shape="points", points=[(0, 0), (1, 0.3), (2, 0.2), (3, -0.6)]),
                                  Seta(arc_angle=math.radians(-120))], ids=["arc", "spline", "arc-neg"])
def test_curved_reference_is_stress_free(seta):
    # r0' is the exact tangent at the quadrature points, so the unloaded state has zero strain to round-off
    model = BeamModel(seta, order=3, n_elements=6)
    r = model.internal_force(np.zeros(model.n))
    _, ab = model.assemble(np.zeros(model.n))
    assert np.abs(r).max() <= 1e-12 * np.abs(ab).max()
    sol = solve(seta, steps=1)  # zero load: zero displacement, no iterations needed
    assert abs(sol.chord_rotation) < 1e-15 and np.all(sol.tip_displacement == 0.0)
    assert sol.log[-1].iterations == 0


def test_det_sign_matches_dense_determinant():
    model = BeamModel(TAPERED, order=2, n_elements=4)
    cons = Constraints(model, model.vertex_dofs(0.0))
    for seed in range(6):
        U = 0.6 * np.random.default_rng(seed).standard_normal(model.n)
        _, ab = model.assemble(U)
        K = band_to_sparse(model, ab).toarray()
        K[cons.fixed, :] = 0.0
        K[:, cons.fixed] = 0.0
        K[cons.fixed, cons.fixed] = 1.0
        assert cons.factorise(ab).det_sign == np.sign(np.linalg.det(K))


def test_rigid_rotation_objectivity():
    # the same seta rotated by 40 deg (chord angle + 40 deg) under the chord-frame loads gives the rotated answer
    rot = math.radians(40.0)
    a = solve(TAPERED, tension=2e-6, shear=8e-6, moment=1e-10, steps=4)
    b = solve(TAPERED.rotated(-rot), tension=2e-6, shear=8e-6, moment=1e-10, steps=4)
    assert b.chord_rotation == pytest.approx(a.chord_rotation, rel=1e-9)
    assert b.tip_rotation == pytest.approx(a.tip_rotation, rel=1e-9)
    assert b.chord_strain == pytest.approx(a.chord_strain, rel=1e-8)
    c, s = math.cos(rot), math.sin(rot)
    R = np.array([[c, -s], [s, c]])  # chord angle decreased by rot: the seta turns counter-clockwise by rot
    np.testing.assert_allclose(b.tip_displacement, R @ a.tip_displacement, rtol=1e-9, atol=1e-12 * TAPERED.length)


def test_reactions_balance_loads():
    T, P, M = 3e-6, 5e-6, 2e-11
    sol = solve(TAPERED, tension=T, shear=P, moment=M, steps=3)
    th = TAPERED.chord_angle
    F = T * np.array([math.cos(th), -math.sin(th)]) + P * np.array([-math.sin(th), -math.cos(th)])
    root = sol.reactions["root"]
    np.testing.assert_allclose(root["force"], -F, rtol=1e-9, atol=1e-9 * np.abs(F).max())
    # moment about the root: root reaction + (tip - root) x F - M (clockwise M) = 0
    st = sol.states[-1]
    d = st.position[:, -1] - st.position[:, 0]
    total = root["moment"] + (d[0] * F[1] - d[1] * F[0]) - M
    assert abs(total) <= 1e-9 * M


def _cantilever(slenderness, quadrature_points=None, order=1, n=40, shear=True):
    # uniform circular section, E = 1, L = 1: tip force P L^2/EI = 1e-6 (linear regime)
    L, d = 1.0, 1.0 / slenderness
    seta = Seta(shape="straight", length=L, chord_angle=0.0, diameter=d, modulus=1.0, poisson=0.3)
    EI, GA = seta.EI(0)[0], seta.GA(0)[0]
    P = 1e-6 * EI / L**2
    model = BeamModel(seta, order=order, n_elements=n, quadrature_points=quadrature_points)
    from fem.clamped import tip_load_vector

    cons = Constraints(model, model.vertex_dofs(0.0))
    _, ab = model.assemble(np.zeros(model.n))
    U = cons.factorise(ab).solve(tip_load_vector(model, seta, 0.0, P / 1.0, 0.0) * 1.0)
    v = -U[model.dof("v", L)] * L
    exact = P * L**3 / (3 * EI) + P * L / GA  # Timoshenko cantilever, bending + shear
    return v, exact, P * L / GA / exact


@pytest.mark.parametrize("order", [1, 2, 3])
def test_no_shear_locking_at_slenderness_1000(order):
    # reduced integration: the tip deflection of a L/d = 1000 cantilever is right to the element's accuracy
    v, exact, _ = _cantilever(1000.0, order=order, n=20)
    tol = {1: 5e-3, 2: 1e-9, 3: 1e-9}[order]  # P1 one-point: error 1/(4 n^2) = 6e-4 at 20 elements
    assert v == pytest.approx(exact, rel=tol)


def test_full_integration_locks_p1():
    # the contrast: P1 with 2 Gauss points locks at L/d = 1000
    v, exact, _ = _cantilever(1000.0, quadrature_points=2, order=1, n=20)
    assert v < 0.01 * exact


def test_thick_beam_shear_matters():
    # L/d = 3: the shear term is ~9 % of the tip deflection and the FE reproduces the Timoshenko value
    v, exact, shear_share = _cantilever(3.0, order=2, n=8)
    assert shear_share > 0.05
    assert v == pytest.approx(exact, rel=1e-10)


def test_curved_p2_reduced_has_no_membrane_locking():
    # a slender (L/d = 1000) 60 deg arc: P2 reduced integration matches the unit-load compliance; P2 with
    # 4-point full integration is too stiff (membrane locking)
    from fem.reference import unit_load_compliance
    from fem.clamped import tip_load_vector

    seta = Seta(length=1.0, diameter=1e-3, modulus=1.0)
    C = unit_load_compliance(seta)
    out = {}
    for nq in (2, 4):
        model = BeamModel(seta, order=2, n_elements=8, quadrature_points=nq)
        cons = Constraints(model, model.vertex_dofs(0.0))
        _, ab = model.assemble(np.zeros(model.n))
        U = cons.factorise(ab).solve(tip_load_vector(model, seta, 0.0, model.F0, 0.0))
        e_p = np.array([-math.sin(seta.chord_angle), -math.cos(seta.chord_angle)])
        d = model.vertex_dofs(seta.length)
        out[nq] = (e_p @ U[d[:2]]) * model.L / model.F0
    assert out[2] == pytest.approx(C[1, 1], rel=1e-4)
    assert out[4] < 0.9 * C[1, 1]


def test_model_input_errors():
    with pytest.raises(ValueError, match="order"):
        BeamModel(TAPERED, order=0)
    with pytest.raises(ValueError, match="n_elements"):
        BeamModel(TAPERED, n_elements=0)
    with pytest.raises(ValueError, match="not a mesh vertex"):
        BeamModel(TAPERED, n_elements=3).dof("v", 0.5 * TAPERED.length)


def test_beamspec_overrides_only_stiffness():
    spec = BeamSpec(TAPERED, EI_=2.0, EA_=(1.0, 3.0))
    s = np.array([0.0, TAPERED.length])
    np.testing.assert_allclose(spec.EI(s), 2.0)
    np.testing.assert_allclose(spec.EA(s), [1.0, 3.0])
    np.testing.assert_allclose(spec.GA(s), TAPERED.GA(s))
    np.testing.assert_allclose(spec.position(s), TAPERED.position(s))
    assert dataclasses.is_dataclass(spec)


def test_path_follower_takes_any_path_problem():
    """fem.path follows a problem that is not a beam (the PathProblem protocol): one unknown, f(u) = u - 3/2 u^2 +
    u^3/2 = lam, limit points at u = 1 -/+ 1/sqrt(3), lam = +/- 1/(3 sqrt(3)); the arc-length method passes both."""
    import math

    from fem.path import Settings, follow

    class _Scalar:
        def __init__(self, k):
            if k == 0.0:
                raise np.linalg.LinAlgError("singular")
            self.k, self.det_sign = k, 1 if k > 0 else -1

        def solve(self, b):
            return np.asarray(b, dtype=float) / self.k

    class Cubic:
        n, free, F, g_fixed, settings = 1, np.array([True]), np.array([1.0]), np.zeros(1), Settings()

        def linearise(self, U, lam):
            u = float(U[0])
            f = u - 1.5 * u**2 + 0.5 * u**3
            R = np.array([f - lam])
            res = abs(R[0]) / max(abs(lam), abs(f), 1e-300)
            return R, res <= 1e-12, res, 1.0 - 3.0 * u + 1.5 * u**2, np.array([f])

        def factorise(self, k):
            return _Scalar(k)

        def load_rate(self, k):
            return self.F.copy()

        def floor(self, U):
            return 1e-15

        def relax(self, U, lam):
            return U

    path = follow(Cubic(), None, steps=40, method="arc", stop=lambda lam, U: U[0] > 2.0, max_steps=2000)
    u = np.array([x[0] for x in path.U])
    np.testing.assert_allclose(u - 1.5 * u**2 + 0.5 * u**3, path.lam, atol=1e-12)  # every state an equilibrium
    limits = [e.load_factor for e in path.events if e.kind == "limit point"]
    # the limit loads from a parabola through the three states around each sign change
    np.testing.assert_allclose(limits, [1 / (3 * math.sqrt(3)), -1 / (3 * math.sqrt(3))], rtol=1e-2)
