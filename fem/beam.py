"""The discretised planar Reissner beam: residual, consistent tangent, banded linear algebra.

Total Lagrangian, unknowns along the arc length ``s``: displacements ``u, v`` and the section
rotation ``phi`` (counter-clockwise positive).  With the reference tangent angle ``psi0(s)``,
``psi = psi0 + phi``, ``t = (cos psi, sin psi)``, ``n = (-sin psi, cos psi)`` and ``r' = r0' + u'``:

    eps   = r'.t - 1,   gam = r'.n,   kap = phi'           (Reissner 1972; Simo & Vu-Quoc 1986)
    N = EA eps,   V = GA gam,   M = EI kap                 (docs/model.md: uncoupled law)
    W = 1/2 (EA eps^2 + GA gam^2 + EI kap^2)

The residual is the first variation of ``int W ds`` minus the dead loads, the tangent its exact
second variation (symmetric).  scikit-fem provides the mesh in arc length, the Lagrange elements
and their values/derivatives at the quadrature points; the element loops are numpy ``einsum`` over
all elements and basis pairs at once, accumulated into LAPACK band storage whose index map is built
once (a per-pair form cost ~30 ms per Newton iteration, measured here).

Reduced integration (``order`` Gauss points for elements of ``order``; one point for P1) removes
shear and membrane locking; the reference tangent ``r0'`` is the exact one at the quadrature points,
so a curved reference is stress-free at zero load to round-off.

Internal units: lengths in units of ``L`` (arc length), forces in ``EI(0)/L^2``, moments in ``EI(0)/L``.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

#: number of fields per node: u, v, phi
NF = 3


def _element(order: int):
    from skfem import ElementLineP1, ElementLineP2, ElementLinePp

    if order == 1:
        return ElementLineP1()
    if order == 2:
        return ElementLineP2()
    return ElementLinePp(order)


@functools.lru_cache(maxsize=32)
def gauss_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n``-point Gauss-Legendre rule on the reference interval [0, 1] (points (1, n), weights (n,)); read-only."""
    x, w = np.polynomial.legendre.leggauss(n)
    x, w = 0.5 * (x + 1.0)[None, :], 0.5 * w
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


@functools.lru_cache(maxsize=64)
def _reference_basis(order: int, points: tuple) -> tuple[np.ndarray, np.ndarray]:
    """Values and derivatives, each (nloc, k), of the order's scikit-fem basis functions at ``points`` of the
    reference element [0, 1], evaluated on a one-element mesh; read-only (cached)."""
    from skfem import Basis, MeshLine

    x = np.asarray(points, dtype=float)
    b = Basis(MeshLine(np.array([0.0, 1.0])), _element(order), quadrature=(x[None, :], np.full(len(x), 1.0 / len(x))))
    if not np.array_equal(b.element_dofs[:, 0], np.arange(order + 1)):  # left vertex, right vertex, interior
        raise RuntimeError(f"unexpected local dof order of the P{order} line element: {b.element_dofs[:, 0]}")
    N = np.stack([np.asarray(f[0])[0] for f in b.basis])
    dN = np.stack([np.asarray(f[0].grad[0])[0] for f in b.basis])
    N.setflags(write=False)
    dN.setflags(write=False)
    return N, dN


@dataclass(frozen=True)
class Sections:
    """Section stiffnesses at the quadrature points, internal units, each (n_elements, n_q)."""

    EA: np.ndarray
    GA: np.ndarray
    EI: np.ndarray


class BeamModel:
    """A seta (or any :class:`~fem.seta.Seta`-like geometry) discretised on a scikit-fem ``MeshLine``.

    Parameters
    ----------
    seta : Seta
        Geometry, section and material (anything with ``length``, ``tangent_angle``, ``position``,
        ``EA``, ``GA``, ``EI`` methods of s in metres).
    order : int
        Element order (1 = linear, 2 = quadratic, ...), 1 <= order <= 8.
    n_elements : int
        Number of elements, >= 1.
    quadrature_points : int or None
        Gauss points per element; ``None`` = ``order`` (reduced integration).
    nodes : (n_elements + 1,) array or None
        Mesh vertices in s (m), from 0 to ``length``; ``None`` = uniform.
    """

    def __init__(self, seta, order: int = 2, n_elements: int = 16, quadrature_points: int | None = None, nodes=None):
        if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or not 1 <= order <= 8:
            raise ValueError(f"order = {order!r}: must be an integer in [1, 8]")
        if isinstance(n_elements, bool) or not isinstance(n_elements, (int, np.integer)) or n_elements < 1:
            raise ValueError(f"n_elements = {n_elements!r}: must be an integer >= 1")
        nq = order if quadrature_points is None else int(quadrature_points)
        if nq < 1:
            raise ValueError(f"quadrature_points = {quadrature_points!r}: must be >= 1")
        self.seta, self.order, self.nq = seta, int(order), nq
        L = float(seta.length)
        self.L = L
        if nodes is None:
            x = np.linspace(0.0, 1.0, int(n_elements) + 1)
        else:
            x = np.asarray(nodes, dtype=float) / L
            if x.ndim != 1 or len(x) < 2 or not np.all(np.diff(x) > 0) or abs(x[0]) > 1e-12 or abs(x[-1] - 1) > 1e-12:
                raise ValueError("nodes: must be strictly increasing from 0 to length")
        self.vertex_s = x  # scaled
        self.n_elements = len(x) - 1
        h = np.diff(x)
        # scaling (module docstring): EI at the root
        self.EI_ref = float(seta.EI(np.array([0.0]))[0])
        self.F0 = self.EI_ref / L**2  # N
        self.M0 = self.EI_ref / L  # N m
        self._setup_dofs()
        # the map from the reference element is affine: the basis values are the reference ones, derivatives and
        # weights scale with the element length (scikit-fem's element evaluated once per order and rule)
        xg, wg = gauss_rule(nq)
        Nr, dNr = _reference_basis(self.order, tuple(xg[0]))
        ne = self.n_elements
        sq = x[:-1, None] + h[:, None] * xg  # (ne, nq), scaled s
        self.w_q = wg[None, :] * h[:, None]  # (ne, nq) quadrature weights times Jacobian (scaled)
        self.N_q = np.broadcast_to(Nr, (ne,) + Nr.shape)  # (ne, nloc, nq)
        self.dN_q = dNr[None] / h[:, None, None]
        self.sections = Sections(
            EA=seta.EA(sq.ravel() * L).reshape(sq.shape) / self.F0,
            GA=seta.GA(sq.ravel() * L).reshape(sq.shape) / self.F0,
            EI=seta.EI(sq.ravel() * L).reshape(sq.shape) / (self.F0 * L**2),
        )
        psi0 = seta.tangent_angle(sq.ravel() * L).reshape(sq.shape)
        self.psi0_q = psi0
        self.t0_q = np.stack([np.cos(psi0), np.sin(psi0)])  # exact r0' at the quadrature points
        self._setup_band()
        self._out_ready = False  # the output points (s_out, fields) are set up on first use

    # ---- numbering --------------------------------------------------------------------------
    def _setup_dofs(self):
        """Scalar dofs numbered along s (so the band stays narrow): element e's left vertex ``e p``, its interior
        dofs ``e p + 1 .. e p + p - 1``, its right vertex ``(e + 1) p``; scikit-fem's local order is left vertex,
        right vertex, interior (checked in :func:`_reference_basis`)."""
        p, ne = self.order, self.n_elements
        nd = ne * p + 1
        pos = np.concatenate([[0, p], np.arange(1, p)])  # position along the element of each local dof
        rank = np.arange(ne)[:, None] * p + pos[None, :]  # (ne, nloc)
        self.n = NF * nd
        self._vertex_rank = np.arange(ne + 1) * p
        # global dofs per element, (ne, NF, nloc), interleaved numbering 3 * rank + field
        self.gdofs = NF * rank[:, None, :] + np.arange(NF)[None, :, None]

    def dof(self, field: str, s: float) -> int:
        """Global index of ``field`` ("u", "v" or "phi") at the mesh vertex at arc length ``s`` (m)."""
        f = {"u": 0, "v": 1, "phi": 2}[field]
        x = s / self.L
        k = int(np.argmin(np.abs(self.vertex_s - x)))
        if abs(self.vertex_s[k] - x) > 1e-9:
            raise ValueError(f"s = {s!r} m is not a mesh vertex (nearest {self.vertex_s[k] * self.L!r} m)")
        return NF * int(self._vertex_rank[k]) + f

    def vertex_dofs(self, s: float) -> np.ndarray:
        """Global (u, v, phi) indices at the mesh vertex at ``s`` (m), (3,)."""
        k = self.dof("u", s)
        return np.array([k, k + 1, k + 2])

    # ---- output points ------------------------------------------------------------------------
    @property
    def s_out(self) -> np.ndarray:
        """Output points in scaled s: per element, order+1 equally spaced local points (vertices shared)."""
        self._setup_output()
        return self._s_out

    @property
    def r0_out(self) -> np.ndarray:
        """Reference positions at the output points, (2, n_out), scaled."""
        self._setup_output()
        return self._r0_out

    def _setup_output(self):
        if self._out_ready:
            return
        self._out_ready = True
        p = self.order
        loc = np.linspace(0.0, 1.0, p + 1)
        Nr, dNr = _reference_basis(p, tuple(loc))
        x = self.vertex_s
        h = np.diff(x)
        ne = self.n_elements
        self._out_N = np.broadcast_to(Nr, (ne,) + Nr.shape)
        self._out_dN = dNr[None] / h[:, None, None]
        so = x[:-1, None] + h[:, None] * loc[None, :]  # (ne, p+1)
        # unique output points: vertices shared between neighbouring elements
        idx = (np.arange(ne)[:, None] * p + np.arange(p + 1)[None, :])
        self._out_idx = idx
        self._s_out = np.zeros(ne * p + 1)
        self._s_out[idx] = so
        self._out_count = np.bincount(idx.ravel(), minlength=len(self._s_out))
        L = self.L
        s_m = so.ravel() * L
        psi0 = self.seta.tangent_angle(s_m).reshape(so.shape)
        self._out_t0 = np.stack([np.cos(psi0), np.sin(psi0)])
        self._out_psi0 = psi0
        self._out_sec = Sections(
            EA=self.seta.EA(s_m).reshape(so.shape) / self.F0,
            GA=self.seta.GA(s_m).reshape(so.shape) / self.F0,
            EI=self.seta.EI(s_m).reshape(so.shape) / (self.F0 * L**2),
        )
        self._r0_out = self.seta.position(self._s_out * L) / L  # (2, n_out) scaled
        # stress resultants are sampled at the Gauss points (where reduced-integration elements are accurate) and
        # extrapolated to the output points by the Lagrange polynomial through the Gauss points
        xg = gauss_rule(self.nq)[0][0]
        ex = np.ones((p + 1, self.nq))
        for q in range(self.nq):
            for m in range(self.nq):
                if m != q:
                    ex[:, q] *= (loc - xg[m]) / (xg[q] - xg[m])
        self._extrapolate = ex

    # ---- band storage -----------------------------------------------------------------------
    def _setup_band(self):
        g = self.gdofs.reshape(self.n_elements, -1)  # (ne, m)
        I = np.repeat(g[:, :, None], g.shape[1], axis=2)
        J = np.repeat(g[:, None, :], g.shape[1], axis=1)
        bw = int(np.abs(I - J).max())
        self.kl = self.ku = bw
        self.band_rows = 2 * bw + bw + 1
        self._band_size = self.band_rows * self.n
        w = self.w_q.ravel()
        S = self.sections
        self._EAw, self._GAw, self._EIw = S.EA.ravel() * w, S.GA.ravel() * w, S.EI.ravel() * w
        self._psi0_z = self.psi0_q.ravel()
        self._band_flat = self.band_flat_index(I, J)  # (ne, 3 nloc, 3 nloc): element matrix -> band memory
        self._sparse = None  # the sparse maps, built at the SPARSE_AFTER-th assembly
        self._assemblies = 0

    #: the generalised strains at a quadrature point, z = (u', v', phi, phi'): (field, uses dN) of each
    Z_FIELDS = ((0, True), (1, True), (2, False), (2, True))
    #: assemblies done element by element before the sparse maps are built (measured: building them costs 6-16
    #: direct assemblies, applying them a quarter to a half of one; a linear solve assembles once, an elastica
    #: about 13 times, a ray region thousands of times)
    SPARSE_AFTER = 8
    #: the entries (k, l) of the symmetric Hessian d2W/dz2 that are not zero (kappa couples only to itself)
    H_ENTRIES = ((0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2), (3, 3))

    def _setup_operators(self):
        """Sparse maps built once: nodal values -> z at the quadrature points (``Z``, its transpose ``Zt`` for
        the residual), and Hessian entries at the quadrature points -> tangent in band storage (``H``)."""
        from scipy.sparse import csr_matrix

        ne, nloc, nq = self.N_q.shape
        nz = ne * nq
        qi = np.broadcast_to(np.arange(nz).reshape(ne, 1, nq), (ne, nloc, nq))
        phis = [self.dN_q if uses_d else self.N_q for _, uses_d in self.Z_FIELDS]
        dofs = [np.broadcast_to(self.gdofs[:, f, :, None], (ne, nloc, nq)) for f, _ in self.Z_FIELDS]
        rows = np.concatenate([(k * nz + qi).ravel() for k in range(4)])
        cols = np.concatenate([d.ravel() for d in dofs])
        Z = csr_matrix((np.concatenate([p.ravel() for p in phis]), (rows, cols)), shape=(4 * nz, self.n))
        # tangent: K[I, J] = sum_q h_kl (q) Phi_k,I (q) Phi_l,J (q), both orders for k != l
        rows, cols, vals = [], [], []
        for m, (k, l) in enumerate(self.H_ENTRIES):
            for kk, ll in ({(k, l), (l, k)}):
                I = dofs[kk][:, :, None, :]  # (ne, nloc_i, 1, nq)
                J = dofs[ll][:, None, :, :]  # (ne, 1, nloc_j, nq)
                shape = (ne, nloc, nloc, nq)
                rows.append(np.broadcast_to(self.band_flat_index(I, J), shape).ravel())
                cols.append(np.broadcast_to(m * nz + qi[:, :1, None, :], shape).ravel())
                vals.append((phis[kk][:, :, None, :] * phis[ll][:, None, :, :]).ravel())
        H = csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(self._band_size, len(self.H_ENTRIES) * nz))
        self._sparse = (Z, Z.T.tocsr(), H)

    def _phis(self):
        return [self.dN_q if uses_d else self.N_q for _, uses_d in self.Z_FIELDS]

    def _z(self, U: np.ndarray) -> np.ndarray:
        """z = (u', v', phi, phi') at the quadrature points, (4, ne nq)."""
        if self._sparse is not None:
            return (self._sparse[0] @ U).reshape(4, -1)
        Ue = U[self.gdofs]  # (ne, 3, nloc)
        return np.stack([(Ue[:, f, None, :] @ P)[:, 0, :].ravel() for (f, _), P in zip(self.Z_FIELDS, self._phis())])

    def _residual_from(self, sig: np.ndarray) -> np.ndarray:
        """``Z^T sig`` for ``sig`` (4, ne nq) of the z components."""
        if self._sparse is not None:
            return self._sparse[1] @ sig.ravel()
        ne, nloc, nq = self.N_q.shape
        re = np.zeros((ne, NF, nloc))
        for (f, _), P, sg in zip(self.Z_FIELDS, self._phis(), sig):
            re[:, f, :] += (P @ sg.reshape(ne, nq, 1))[:, :, 0]
        return np.bincount(self.gdofs.ravel(), re.ravel(), minlength=self.n)

    def _band_from(self, h: np.ndarray) -> np.ndarray:
        """``sum_q Z_q^T (d2W/dz2) Z_q`` in band storage from the Hessian entries ``h`` (7, ne nq)."""
        if self._sparse is not None:
            return (self._sparse[2] @ h.ravel()).reshape(self.n, self.band_rows).T
        ne, nloc, nq = self.N_q.shape
        phis = self._phis()
        Ke = np.zeros((ne, NF, nloc, NF, nloc))
        for (k, l), hk in zip(self.H_ENTRIES, h):
            (fk, _), (fl, _) = self.Z_FIELDS[k], self.Z_FIELDS[l]
            blk = (phis[k] * hk.reshape(ne, 1, nq)) @ phis[l].transpose(0, 2, 1)
            Ke[:, fk, :, fl, :] += blk
            if k != l:
                Ke[:, fl, :, fk, :] += blk.transpose(0, 2, 1)
        flat = np.bincount(self._band_flat.ravel(), Ke.ravel(), minlength=self._band_size)
        return flat.reshape(self.n, self.band_rows).T

    def band_flat_index(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """Positions of entries (i, j) in the band array (LAPACK gbtrf layout, row ``kl + ku + i - j`` of column
        ``j``), counted in its memory order: the band arrays are Fortran-ordered (band_rows, n), as LAPACK
        wants them (no copy on the way in)."""
        return j * self.band_rows + (self.kl + self.ku + i - j)

    # ---- kinematics and section forces ---------------------------------------------------------
    def _strains(self, U: np.ndarray, N: np.ndarray, dN: np.ndarray, t0: np.ndarray, psi0: np.ndarray):
        Ue = U[self.gdofs]  # (ne, 3, nloc)
        d = (Ue @ dN).transpose(1, 0, 2)  # derivatives of (u, v, phi), (3, ne, nq)
        phi = (Ue[:, 2:] @ N)[:, 0]
        rx, ry = t0[0] + d[0], t0[1] + d[1]
        psi = psi0 + phi
        c, s = np.cos(psi), np.sin(psi)
        # r'.t - 1 = (t0.t - 1) + u'.t with t0.t = cos(phi): written without the cancellation of 1 - 1,
        # which would leave a residual of eps * EA (1e-8 of the load for a slender beam)
        eps = -2.0 * np.sin(0.5 * phi) ** 2 + d[0] * c + d[1] * s
        gam = -np.sin(phi) - d[0] * s + d[1] * c
        kap = d[2]
        return eps, gam, kap, c, s, phi, rx, ry

    def energy(self, U: np.ndarray) -> float:
        """Strain energy ``int W ds`` (internal units)."""
        eps, gam, kap, *_ = self._strains(U, self.N_q, self.dN_q, self.t0_q, self.psi0_q)
        S = self.sections
        return float(0.5 * np.sum(self.w_q * (S.EA * eps**2 + S.GA * gam**2 + S.EI * kap**2)))

    def internal_force(self, U: np.ndarray) -> np.ndarray:
        """Internal force vector ``dE/dU``, (n,) internal units."""
        r, _ = self.assemble(U, tangent=False)
        return r

    def assemble(self, U: np.ndarray, tangent: bool = True):
        """Internal forces (n,) and, if asked, the tangent in band storage (band_rows, n).

        The energy density depends on the nodal values only through ``z = (u', v', phi, phi')`` at the
        quadrature points, so ``r = Z^T (w dW/dz)`` and ``K = sum_q Z_q^T (w d2W/dz2) Z_q``: element by element
        for the first :data:`SPARSE_AFTER` calls, then three sparse products with maps built once, with
        pointwise algebra on the quadrature-point arrays in between.
        With ``c, s = cos, sin (psi0 + phi)`` and ``r' = t0 + (u', v')``:
        ``eps = -2 sin^2(phi/2) + u' c + v' s`` (``t0.t = cos phi``, written without the cancellation of 1 - 1)
        and ``gam = -sin phi - u' s + v' c``; ``d eps/d phi = gam``, ``d gam/d phi = -(1 + eps)``.
        """
        self._assemblies += 1
        if self._sparse is None and self._assemblies > self.SPARSE_AFTER:
            self._setup_operators()
        sig, h = _pointwise(*self._z(U), self._psi0_z, self._EAw, self._GAw, self._EIw, tangent)
        r = self._residual_from(sig)
        if not tangent:
            return r, None
        return r, self._band_from(h)

    def assemble_many(self, U: np.ndarray):
        """:meth:`assemble` for many states at once: ``U`` (B, n) -> internal forces (B, n) and the tangents in
        band storage, (B, band_size) in the band's memory order (row ``b`` is state ``b``'s band,
        ``.reshape(n, band_rows).T``). The same pointwise algebra, on (·, B) arrays, through the sparse maps."""
        if self._sparse is None:
            self._setup_operators()
        self._assemblies += 1
        Z, Zt, H = self._sparse
        B = U.shape[0]
        sig, h = _pointwise(*(Z @ U.T).reshape(4, -1, B), self._psi0_z[:, None], self._EAw[:, None],
                            self._GAw[:, None], self._EIw[:, None], True)
        r = (Zt @ sig.reshape(-1, B)).T
        return r, (H @ h.reshape(-1, B)).T  # a view, Fortran-ordered: the rows are read, not copied, downstream

    # ---- output fields ------------------------------------------------------------------------
    def fields(self, U: np.ndarray) -> dict:
        """Fields at the output points ``s_out`` (scaled s), internal units, each (n_out,) or (2, n_out)."""
        self._setup_output()
        N, dN = self._out_N, self._out_dN
        phi = self._strains(U, N, dN, self._out_t0, self._out_psi0)[5]
        eps, gam, kap = self._strains(U, self.N_q, self.dN_q, self.t0_q, self.psi0_q)[:3]
        S, So = self.sections, self._out_sec
        ex = self._extrapolate
        Nf, V, M = (np.einsum("kq,eq->ek", ex, S.EA * eps), np.einsum("kq,eq->ek", ex, S.GA * gam),
                    np.einsum("kq,eq->ek", ex, S.EI * kap))
        vals = {
            "rotation": phi, "axial_strain": Nf / So.EA, "shear_strain": V / So.GA, "curvature_change": M / So.EI,
            "axial_force": Nf, "shear_force": V, "bending_moment": M,
        }
        out = {}
        for k, v in vals.items():
            out[k] = np.bincount(self._out_idx.ravel(), v.ravel(), minlength=len(self.s_out)) / self._out_count
        Ue = U[self.gdofs]
        for name, f in (("ux", 0), ("uy", 1)):
            v = np.einsum("eiq,ei->eq", N, Ue[:, f])
            out[name] = np.bincount(self._out_idx.ravel(), v.ravel(), minlength=len(self.s_out)) / self._out_count
        out["position"] = self.r0_out + np.vstack([out.pop("ux"), out.pop("uy")])
        return out


def _pointwise(a, b, phi, kap, psi0, EA, GA, EI, tangent: bool):
    """The energy's first and second derivatives with respect to ``z = (u', v', phi, phi')`` at the quadrature
    points (times the weights: ``EA``, ``GA``, ``EI`` carry them), for any broadcast shape: ``sig`` (4, ...) and,
    if asked, the Hessian entries :data:`BeamModel.H_ENTRIES` (7, ...) (:meth:`BeamModel.assemble`)."""
    psi = psi0 + phi
    c, s = np.cos(psi), np.sin(psi)
    eps = -2.0 * np.sin(0.5 * phi) ** 2 + a * c + b * s
    gam = -np.sin(phi) - a * s + b * c
    Nf, V = EA * eps, GA * gam  # section forces times the quadrature weights
    ope = 1.0 + eps
    # written into the stacked outputs term by term (the same products and sums, without the copies of a stack)
    sig = np.empty((4,) + c.shape)
    sx, sy, t = sig[0], sig[1], np.empty(c.shape)
    np.subtract(np.multiply(Nf, c, out=sx), np.multiply(V, s, out=t), out=sx)  # the section force (x, y)
    np.add(np.multiply(Nf, s, out=sy), np.multiply(V, c, out=t), out=sy)
    np.subtract(np.multiply(Nf, gam, out=sig[2]), np.multiply(V, ope, out=t), out=sig[2])
    np.multiply(EI, kap, out=sig[3])
    if not tangent:
        return sig, None
    # d2W/dz2: material part D_a g_a g_a^T with g_eps = (c, s, gam, 0), g_gam = (-s, c, -ope, 0),
    # g_kap = (0, 0, 0, 1); geometric part N d2eps + V d2gam (only the phi rows and columns)
    EAc, EAs, GAc, GAs = EA * c, EA * s, GA * c, GA * s
    h = np.empty((7,) + c.shape)
    np.add(np.multiply(EAc, c, out=h[0]), np.multiply(GAs, s, out=t), out=h[0])
    np.multiply(np.multiply(EA - GA, c, out=h[1]), s, out=h[1])
    np.add(np.multiply(EAs, s, out=h[2]), np.multiply(GAc, c, out=t), out=h[2])
    np.subtract(np.add(np.multiply(EAc, gam, out=h[3]), np.multiply(GAs, ope, out=t), out=h[3]), sy, out=h[3])
    np.add(np.subtract(np.multiply(EAs, gam, out=h[4]), np.multiply(GAc, ope, out=t), out=h[4]), sx, out=h[4])
    h5 = h[5]
    np.add(np.multiply(np.multiply(EA, gam, out=h5), gam, out=h5), np.multiply(np.multiply(GA, ope, out=t), ope,
                                                                               out=t), out=h5)
    np.subtract(h5, np.multiply(Nf, ope, out=t), out=h5)
    np.subtract(h5, np.multiply(V, gam, out=t), out=h5)
    h[6] = EI
    return sig, h


@dataclass(frozen=True)
class Factorised:
    """A banded LU factorisation with the constrained rows/columns replaced by identity."""

    lu: np.ndarray
    piv: np.ndarray
    kl: int
    ku: int
    det_sign: int

    def solve(self, b: np.ndarray) -> np.ndarray:
        x, info = lapack.dgbtrs(self.lu, self.kl, self.ku, b, self.piv)
        if info != 0:
            raise ValueError(f"dgbtrs: illegal argument {-info}")
        return x


@dataclass(frozen=True)
class Cholesky:
    """A banded Cholesky factorisation (upper, LAPACK ``dpbtrf`` layout) of a positive definite tangent."""

    c: np.ndarray
    det_sign: int = 1

    def solve(self, b: np.ndarray) -> np.ndarray:
        x, info = lapack.dpbtrs(self.c, b, lower=0)
        if info != 0:
            raise ValueError(f"dpbtrs: illegal argument {-info}")
        return x


class Constraints:
    """Dirichlet dofs of a model: masks that turn their rows and columns of the band into identity.

    Parameters
    ----------
    model : BeamModel
    fixed : array of int
        Global dof indices held (their increments are zero in Newton).
    """

    def __init__(self, model: BeamModel, fixed):
        self.model = model
        self.fixed = np.unique(np.asarray(fixed, dtype=int))
        n, kl, ku = model.n, model.kl, model.ku
        free = np.ones(n, dtype=bool)
        free[self.fixed] = False
        self.free = free
        # every band entry (i, j) with i or j fixed: row d, columns d + offs, and column d, rows d + offs
        d = np.broadcast_to(self.fixed[:, None], (len(self.fixed), kl + ku + 1))
        o = d + np.arange(-kl, ku + 1)[None, :]
        ok = (o >= 0) & (o < n)
        d, o = d[ok], o[ok]
        self._zero = np.unique(np.concatenate([model.band_flat_index(d, o), model.band_flat_index(o, d)]))
        self._diag = model.band_flat_index(self.fixed, self.fixed)
        self._order = np.arange(n)
        self._upper = None  # the upper band's gather (factorise_many), built on first use

    def factorise(self, ab_full: np.ndarray) -> Factorised:
        """LU of the constrained tangent; raises ``np.linalg.LinAlgError`` if exactly singular."""
        ab = np.array(ab_full, order="F")
        flat = ab.T.reshape(-1)  # a view: memory order
        flat[self._zero] = 0.0
        flat[self._diag] = 1.0
        m = self.model
        lu, piv, info = lapack.dgbtrf(ab, m.kl, m.ku, overwrite_ab=True)
        if info > 0:
            raise np.linalg.LinAlgError(f"singular tangent (zero pivot at dof {info - 1})")
        d = lu[m.kl + m.ku]
        # det = (-1)^(row interchanges) prod(diag U); a zero pivot was refused above
        odd = (np.count_nonzero(piv != self._order) + np.count_nonzero(d < 0.0)) % 2
        return Factorised(lu, piv, m.kl, m.ku, -1 if odd else 1)

    def factorise_many(self, AB: np.ndarray) -> list:
        """:meth:`factorise` for many tangents, ``AB`` (B, band_size) in band memory order (each row one band,
        as :meth:`BeamModel.assemble_many` gives them transposed); a list of :class:`Factorised` or
        :class:`Cholesky`, ``None`` where a tangent is exactly singular.

        The tangent is symmetric: a banded Cholesky factorisation is tried first (half the work of the LU, and a
        positive definite tangent has determinant sign +1); where it fails (not positive definite), the LU with
        its determinant sign."""
        m = self.model
        AB = np.asarray(AB, dtype=float)
        if self._upper is None:
            self._setup_upper()
        idx, zero, diag = self._upper
        # the upper band (dpbtrf layout) of each tangent with the constrained rows and columns made identity,
        # gathered for all tangents at once; row b, transposed, is Fortran-ordered: LAPACK factorises it in place
        UB = AB[:, idx]
        UB[:, zero[0], zero[1]] = 0.0
        UB[:, diag[0], diag[1]] = 1.0
        out = []
        for b in range(AB.shape[0]):
            c, info = lapack.dpbtrf(UB[b].T, lower=0, overwrite_ab=True)
            if info == 0:
                out.append(Cholesky(c))
                continue
            row = np.array(AB[b], dtype=float)
            row[self._zero] = 0.0
            row[self._diag] = 1.0
            band = row.reshape(m.n, m.band_rows).T
            lu, piv, info = lapack.dgbtrf(band, m.kl, m.ku, overwrite_ab=True)
            if info > 0:
                out.append(None)
                continue
            odd = (np.count_nonzero(piv != self._order) + np.count_nonzero(lu[m.kl + m.ku] < 0.0)) % 2
            out.append(Factorised(lu, piv, m.kl, m.ku, -1 if odd else 1))
        return out

    def _setup_upper(self):
        """Where the upper band's entries (``c[r, j] = K[j - ku + r, j]``, LAPACK ``dpbtrf``) sit in the band
        memory, (n, ku + 1), and which of them the constraints set to zero and to one (index pairs)."""
        m = self.model
        n, kd = m.n, m.ku
        j, r = np.arange(n)[:, None], np.arange(kd + 1)[None, :]
        idx = j * m.band_rows + m.kl + r
        where = [np.unravel_index(np.flatnonzero(np.isin(idx.ravel(), at)), idx.shape) for at in (self._zero, self._diag)]
        self._upper = (idx, *where)


def band_to_sparse(model: BeamModel, ab: np.ndarray):
    """The band array as a scipy CSR matrix (for tests and reactions)."""
    from scipy.sparse import dia_matrix

    kl, ku = model.kl, model.ku
    offsets = kl + ku - np.arange(kl, 2 * kl + ku + 1)
    return dia_matrix((ab[kl:], offsets), shape=(model.n, model.n)).tocsr()


def chord_angle_of(root: np.ndarray, tip: np.ndarray) -> float:
    """Chord angle theta (rad) of the line tip -> root from the x axis, docs/model.md convention."""
    d = root - tip
    return math.atan2(d[1], -d[0])
