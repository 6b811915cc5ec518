"""St Venant–Kirchhoff plane-stress kernel: tangent consistency, frame indifference, patch test."""
import numpy as np

from fem.continuum.hyperelastic import (cauchy_stress, deformation_gradient, plane_stress_matrix,
                                        svk_element_arrays, von_mises_plane_stress)


def _element_data(seed=0):
    from skfem import Basis, ElementQuad2, MeshQuad

    mesh = MeshQuad.init_tensor(np.linspace(0, 2.0, 3), np.linspace(0, 1.0, 2))
    basis = Basis(mesh, ElementQuad2(), intorder=4)
    grads = np.array([basis.basis[a][0].grad for a in range(9)])
    return basis, grads, basis.dx.copy()


def test_tangent_matches_finite_difference_of_residual():
    basis, grads, w = _element_data()
    rng = np.random.default_rng(1)
    u = 0.05 * rng.standard_normal((9, grads.shape[2], 2))
    E = np.array([3.0, 5.0])
    r0, K, _ = svk_element_arrays(grads, u, w, E, 0.3)
    h = 1e-6
    for m in (0, 5, 11, 17):
        a, i = divmod(m, 2)
        up = u.copy()
        up[a, :, i] += h
        um = u.copy()
        um[a, :, i] -= h
        rp, _, _ = svk_element_arrays(grads, up, w, E, 0.3, with_tangent=False)
        rm, _, _ = svk_element_arrays(grads, um, w, E, 0.3, with_tangent=False)
        fd = (rp - rm) / (2 * h)
        # central difference: error O(h^2) ~ 1e-12 relative; 1e-7 leaves room for round-off
        np.testing.assert_allclose(K[:, :, m], fd, rtol=1e-6, atol=1e-7 * np.abs(K).max())


def test_rigid_rotation_is_stress_free():
    """Green–Lagrange strain vanishes under any rigid rotation (frame indifference)."""
    basis, grads, w = _element_data()
    X = basis.doflocs[:, basis.element_dofs]  # (2, 9, n_el)
    phi = 1.1  # a large rotation, 63 deg
    R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    u = np.einsum("ij,jae->aei", R - np.eye(2), X)
    r, _, S = svk_element_arrays(grads, u, w, np.ones(2), 0.3)
    assert np.abs(S).max() < 1e-13
    assert np.abs(r).max() < 1e-13


def test_uniaxial_stretch_patch():
    """Homogeneous uniaxial stress state: S11 = E eps_GL, S22 = 0 when E22 = -nu E11 (plane stress)."""
    basis, grads, w = _element_data()
    X = basis.doflocs[:, basis.element_dofs]
    nu, E11 = 0.3, 0.02
    lam1 = np.sqrt(1 + 2 * E11)
    lam2 = np.sqrt(1 - 2 * nu * E11)
    u = np.stack([(lam1 - 1) * X[0], (lam2 - 1) * X[1]], axis=-1)  # (9, n_el, 2)
    _, _, S = svk_element_arrays(grads, u, w, np.full(2, 7.0), nu)
    np.testing.assert_allclose(S[0], 7.0 * E11, rtol=1e-12)
    np.testing.assert_allclose(S[1:], 0.0, atol=1e-12)
    F = deformation_gradient(grads, u)
    sig = cauchy_stress(F, S)
    # sigma_11 = lam1^2 S11 / (lam1 lam2) for a diagonal F
    np.testing.assert_allclose(sig[0], lam1 / lam2 * 7.0 * E11, rtol=1e-12)
    np.testing.assert_allclose(von_mises_plane_stress(sig), np.abs(sig[0]), rtol=1e-12)


def test_plane_stress_matrix_values():
    D = plane_stress_matrix(0.25)
    np.testing.assert_allclose(D, np.array([[1, .25, 0], [.25, 1, 0], [0, 0, .375]]) / (1 - 0.0625))
