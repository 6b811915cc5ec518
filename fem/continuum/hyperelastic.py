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
of local functions: the arrays are element-major, ``(n_elements, n_qp, ...)``; the displacement
gradient is a fixed linear operator of the nodal values (:func:`gradient_operator`, built once), so
the residual and the tangent are each a few batched ``matmul`` calls. The residual (:func:`svk_residual`) and
the tangent (:func:`svk_tangent`) are separate, so a Newton iteration that has converged does not
pay for a tangent. Strains stay small in a seta (under 1 %) while rotations are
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
    op = gradient_operator(np.transpose(grads, (2, 3, 1, 0)))
    ue = np.ascontiguousarray(np.transpose(u_local, (1, 0, 2))).reshape(op.shape[0], -1)
    residual, work = svk_residual(op, ue, weights, modulus, poisson)
    K = svk_tangent(op, work, weights, modulus, poisson) if with_tangent else None
    return residual, K, np.moveaxis(work[0], -1, 0)


def gradient_operator(G: np.ndarray) -> np.ndarray:
    """The matrix taking an element's nodal displacements to the displacement gradient.

    Parameters
    ----------
    G : ndarray, shape (n_elements, n_qp, 2, n_local)
        Reference gradients ``G[e, q, j, a] = d N_a / d X_j``.

    Returns
    -------
    ndarray, shape (n_elements, n_qp, 4, 2 n_local)
        ``du_i/dX_j`` (row ``2 i + j``) from the nodal values in local dof order ``2 a + i``.
    """
    ne, nq, _, na = G.shape
    op = np.zeros((ne, nq, 2, 2, na, 2))
    for i in range(2):
        op[:, :, i, :, :, i] = G
    return op.reshape(ne, nq, 4, 2 * na)


def _voigt_to_matrix(S):
    """(..., 3) Voigt ``(S11, S22, S12)`` -> (..., 2, 2)."""
    return np.stack([S[..., 0], S[..., 2], S[..., 2], S[..., 1]], axis=-1).reshape(S.shape[:-1] + (2, 2))


def _plane_stress_tensor(poisson: float) -> np.ndarray:
    """``plane_stress_matrix`` as the fourth-order tensor ``D[p, j, r, l]`` (per unit modulus)."""
    D = plane_stress_matrix(poisson)
    T = np.zeros((2, 2, 2, 2))
    T[0, 0, 0, 0], T[0, 0, 1, 1], T[1, 1, 0, 0], T[1, 1, 1, 1] = D[0, 0], D[0, 1], D[1, 0], D[1, 1]
    T[0, 1, 0, 1] = T[0, 1, 1, 0] = T[1, 0, 0, 1] = T[1, 0, 1, 0] = D[2, 2]
    return T


def svk_residual(op, ue, weights, modulus, poisson):
    """Element internal forces ``r = int op^T P b dX`` with the first Piola–Kirchhoff stress ``P = F S``.

    Parameters
    ----------
    op : ndarray, shape (n_elements, n_qp, 4, 2 n_local)
        :func:`gradient_operator`.
    ue : ndarray, shape (n_elements, 2 n_local)
        Element nodal displacements, local dof order ``2 a + i``.
    weights : ndarray, shape (n_elements, n_qp)
    modulus : ndarray, shape (n_elements,)
    poisson : float

    Returns
    -------
    residual : ndarray, shape (n_elements, 2 n_local)
    work : tuple
        ``(S, F)``: second Piola–Kirchhoff stress (n_elements, n_qp, 3) in Voigt order and the
        deformation gradient (n_elements, n_qp, 2, 2), for :func:`svk_tangent`.
    """
    ne, nq, _, nl = op.shape
    D = plane_stress_matrix(poisson)
    F = np.matmul(op, ue[:, None, :, None]).reshape(ne, nq, 2, 2)
    F[..., 0, 0] += 1.0
    F[..., 1, 1] += 1.0
    C = np.matmul(np.swapaxes(F, 2, 3), F)
    Ev = np.stack([0.5 * (C[..., 0, 0] - 1.0), 0.5 * (C[..., 1, 1] - 1.0), C[..., 0, 1]], axis=-1)
    S = (Ev @ D) * modulus[:, None, None]  # D is symmetric
    wP = np.matmul(F, _voigt_to_matrix(S * weights[:, :, None])).reshape(ne, 1, nq * 4)
    residual = np.matmul(wP, op.reshape(ne, nq * 4, nl))[:, 0]
    return residual, (S, F)


def svk_tangent(op, work, weights, modulus, poisson):
    """Element tangents ``int op^T A op b dX`` from :func:`svk_residual`'s work arrays.

    ``A[ij, kl] = F_ip F_kr D_pjrl + delta_ik S_jl``: the material part (``B^T D B`` in the
    B-matrix form) and the geometric part (``delta_ik G_a . S . G_b``) in one 4 x 4 matrix per
    quadrature point, so an element tangent is two batched products.

    Returns
    -------
    ndarray, shape (n_elements, 2 n_local, 2 n_local)
    """
    S, F = work
    ne, nq, _, nl = op.shape
    T = np.matmul(F, _plane_stress_tensor(poisson).reshape(2, 8)).reshape(ne, nq, 2, 2, 2, 2)
    A = np.matmul(F[:, :, None, None], T).reshape(ne, nq, 4, 4)  # [ij, kl] = F_kr T[i, j, r, l]
    A *= (weights * modulus[:, None])[:, :, None, None]
    wS = _voigt_to_matrix(S * weights[:, :, None])
    A[:, :, 0:2, 0:2] += wS
    A[:, :, 2:4, 2:4] += wS
    X = np.matmul(A, op).reshape(ne, nq * 4, nl)
    return np.matmul(np.swapaxes(op.reshape(ne, nq * 4, nl), 1, 2), X)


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
