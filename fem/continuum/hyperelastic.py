"""St Venant–Kirchhoff plane stress in total Lagrangian form: residual and hand-derived tangent.

Strain energy per unit reference volume ``W = 1/2 E : D : E`` with the Green–Lagrange strain
``E = (F^T F - I)/2`` and the plane-stress elasticity ``D`` (Voigt order 11, 22, 12 with the
engineering shear ``2 E12``)::

    D = modulus / (1 - nu^2) [[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu)/2]].

The second Piola–Kirchhoff stress is ``S = D E``; the internal virtual work is
``int S : dE b dX`` with ``dE = sym(F^T grad(du))``. For the virtual displacement of node ``a``
in direction ``i`` the Voigt strain variation is (the "B matrix" of the nonlinear FE method,
e.g. Bathe, *Finite Element Procedures*, Sec. 6.2.3)::

    B[a, i] = (F_i1 G_a1,  F_i2 G_a2,  F_i1 G_a2 + F_i2 G_a1),   G_a = grad N_a,

and the consistent tangent is the material part ``B^T D B`` plus the geometric part
``delta_ik G_a . S . G_b``. Everything is vectorised over elements, quadrature points and pairs
of local functions with ``einsum`` (one kernel call per assembly, not one per pair, which cost
~30 ms per Newton iteration here). Strains stay small in a seta (under 1 %) while rotations are
large, which is the regime where St Venant–Kirchhoff is adequate.
"""
from __future__ import annotations

import numpy as np


def plane_stress_matrix(poisson: float) -> np.ndarray:
    """Plane-stress elasticity per unit modulus, shape (3, 3), Voigt (11, 22, 12-engineering)."""
    nu = float(poisson)
    return np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, 0.5 * (1.0 - nu)]]) / (1.0 - nu * nu)


def deformation_gradient(grads: np.ndarray, u_local: np.ndarray) -> np.ndarray:
    """``F = I + sum_a u_a (x) grad N_a``.

    Parameters
    ----------
    grads : ndarray, shape (n_local, 2, n_elements, n_qp)
        Reference gradients of the scalar shape functions.
    u_local : ndarray, shape (n_local, n_elements, 2)
        Nodal displacements of each element.

    Returns
    -------
    ndarray, shape (2, 2, n_elements, n_qp)
    """
    F = np.einsum("aei,ajeq->ijeq", u_local, grads)
    F[0, 0] += 1.0
    F[1, 1] += 1.0
    return F


def green_lagrange_voigt(F: np.ndarray) -> np.ndarray:
    """Green–Lagrange strain in Voigt form ``(E11, E22, 2 E12)``, shape (3, n_elements, n_qp)."""
    C = np.einsum("kieq,kjeq->ijeq", F, F)
    return np.stack([0.5 * (C[0, 0] - 1.0), 0.5 * (C[1, 1] - 1.0), C[0, 1]])


def strain_variation(F: np.ndarray, grads: np.ndarray) -> np.ndarray:
    """The nonlinear B matrix, shape (2 n_local, 3, n_elements, n_qp), local dof order ``2 a + i``."""
    n_local = grads.shape[0]
    B = np.empty((n_local, 2, 3) + grads.shape[2:])
    for i in range(2):
        B[:, i, 0] = F[i, 0] * grads[:, 0]
        B[:, i, 1] = F[i, 1] * grads[:, 1]
        B[:, i, 2] = F[i, 0] * grads[:, 1] + F[i, 1] * grads[:, 0]
    return B.reshape(2 * n_local, 3, *grads.shape[2:])


def svk_element_arrays(grads, u_local, weights, modulus, poisson, with_tangent=True):
    """Element residuals (internal forces) and tangents of St Venant–Kirchhoff plane stress.

    Parameters
    ----------
    grads : ndarray, shape (n_local, 2, n_elements, n_qp)
        Reference gradients of the scalar shape functions.
    u_local : ndarray, shape (n_local, n_elements, 2)
        Element nodal displacements.
    weights : ndarray, shape (n_elements, n_qp)
        Quadrature weights times the Jacobian times the depth ``b`` (volume per point).
    modulus : ndarray, shape (n_elements,)
        Young's modulus per element.
    poisson : float
        Poisson's ratio.
    with_tangent : bool
        Also return the element tangents.

    Returns
    -------
    residual : ndarray, shape (n_elements, 2 n_local)
    tangent : ndarray, shape (n_elements, 2 n_local, 2 n_local), or None
    stress : ndarray, shape (3, n_elements, n_qp)
        Second Piola–Kirchhoff stress ``(S11, S22, S12)``.
    """
    D = plane_stress_matrix(poisson)
    F = deformation_gradient(grads, u_local)
    S = np.einsum("vw,weq->veq", D, green_lagrange_voigt(F)) * modulus[None, :, None]
    B = strain_variation(F, grads)
    residual = np.einsum("mveq,veq,eq->em", B, S, weights)
    if not with_tangent:
        return residual, None, S
    DB = np.einsum("vw,mweq->mveq", D, B)
    wE = weights * modulus[:, None]
    K = np.einsum("mveq,nveq,eq->emn", B, DB, wE, optimize=True)
    S_mat = np.array([[S[0], S[2]], [S[2], S[1]]])
    GSG = np.einsum("ajeq,jkeq,bkeq,eq->eab", grads, S_mat, grads, weights, optimize=True)
    n_local = grads.shape[0]
    K = K.reshape(-1, n_local, 2, n_local, 2)
    K[:, :, 0, :, 0] += GSG
    K[:, :, 1, :, 1] += GSG
    return residual, K.reshape(-1, 2 * n_local, 2 * n_local), S


def cauchy_stress(F: np.ndarray, S_voigt: np.ndarray) -> np.ndarray:
    """Cauchy stress ``sigma = F S F^T / det F`` in Voigt form ``(s11, s22, s12)``, shape (3, ...)."""
    S = np.array([[S_voigt[0], S_voigt[2]], [S_voigt[2], S_voigt[1]]])
    J = F[0, 0] * F[1, 1] - F[0, 1] * F[1, 0]
    sig = np.einsum("ik...,kl...,jl...->ij...", F, S, F) / J
    return np.stack([sig[0, 0], sig[1, 1], sig[0, 1]])


def von_mises_plane_stress(sig_voigt: np.ndarray) -> np.ndarray:
    """Von Mises stress for plane stress: ``sqrt(s11^2 - s11 s22 + s22^2 + 3 s12^2)``."""
    s11, s22, s12 = sig_voigt
    return np.sqrt(s11 * s11 - s11 * s22 + s22 * s22 + 3.0 * s12 * s12)
