"""The 2-D continuum seta with its pad bonded to a rigid surface: setup, Newton solver, states.

Plane stress of depth ``b``, St Venant–Kirchhoff in total Lagrangian form
(:mod:`fem.continuum.hyperelastic`), biquadratic quadrilaterals (scikit-fem ``ElementQuad2``,
3 x 3 Gauss points). The pad's underside rests on the linear cohesive layer of
:mod:`fem.continuum.cohesive`. The root section is a rigid body (the foot): every root node moves
as ``u = U + (R(phi) - I)(X - X_root)`` with ``U = (U_x, U_y)``; by default ``phi = 0`` (the foot keeps
its orientation), with ``root="free"`` the rotation ``phi`` is an unknown and no moment acts on the
root (the heuristic model of thesis Sec. 3.3). The dead load ``(F_t, F_n)`` acts on the root body:
``F_t > 0`` pulls it toward the gecko (``-x``), ``F_n > 0`` away from the surface (``+y``)
(docs/model.md). Loads are dimensionless, ``f = F / (sigma_ad w b)``.

Units: any consistent set; the defaults are in µm, MPa and µN (so ``k_n`` is in MPa/µm).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .cohesive import Interface, PadTrace, interface_matrix, measure_with_gradient, peak, window_peak
from .errors import ConvergenceError
from .hyperelastic import (cauchy_stress, deformation_gradient, svk_element_arrays, gradient_operator,
                           svk_residual, svk_tangent, von_mises_plane_stress)
from .mesh import MeshSpec, seta_mesh
from .sparse import FACTORS, FixedPattern

ROOTS = ("fixed", "free")
MEASURES = ("averaged", "peak", "eq2")


@dataclass(frozen=True)
class PadContact:
    """The pad and its adhesion limit.

    Parameters
    ----------
    sigma_ad : float
        Adhesive (tensile) strength of the spatula array, stress unit (default 2 MPa; thesis
        Sec. 2.3: 1–3 N/mm²).
    pad_width : float
        ``w`` (length unit; default 11 µm, i.e. ``lam = L0 / w = 10`` for ``L0`` = 110 µm).
    pad_thickness : float
        ``t_p`` (length unit; default 1.1 µm = w / 10, a thin pad so that the tangential load's
        lever arm differs from the thesis's by ``t_p / L0`` = 1 %).
    pad_modulus : float or None
        Young's modulus of the pad; None takes the strip's at the tip.
    pad_depth : float or None
        Depth ``b`` of the pad; None takes the strip's at the tip.
    """

    sigma_ad: float = 2.0
    pad_width: float = 11.0
    pad_thickness: float = 1.1
    pad_modulus: float | None = None
    pad_depth: float | None = None

    def __post_init__(self):
        for name in ("sigma_ad", "pad_width", "pad_thickness"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"PadContact: {name} = {value!r}, allowed > 0 (finite)")
        for name in ("pad_modulus", "pad_depth"):
            value = getattr(self, name)
            if value is not None and not (np.isfinite(value) and value > 0):
                raise ValueError(f"PadContact: {name} = {value!r}, allowed > 0 or None")


@dataclass(frozen=True)
class ContinuumSetup:
    """Everything that defines a continuum model; picklable, so workers can rebuild the model.

    Parameters
    ----------
    seta : object
        The strip (``fem.Seta`` with a rectangle section, or :class:`~fem.continuum.geometry.ArcStrip`).
    contact : PadContact
    interface : Interface
    mesh : MeshSpec
    root : {"fixed", "free"}
        Root rotation held (the foot) or free (no root moment).
    measure : {"averaged", "peak", "eq2"}
        Detachment measure of the normal traction (:mod:`fem.continuum.cohesive`): its mean over a window
        (``"averaged"``), its peak, or (``"eq2"``) the rigid-pad Eq. 2 of the traction's resultants
        ``F_n / (w b) + 6 |M_tip| / (w^2 b)`` with the moment about the strip's tip, as the 1-D beam + pad level
        applies it (a criterion-matched comparison of the two levels; :meth:`ContinuumModel.eq2_resultants`).
    averaging_length : float or None
        Window of the ``"averaged"`` measure (length unit); None means ``pad_width / 20``.
    rtol : float
        Newton tolerance on the residual norm relative to ``sigma_ad w b``, in (0, 1e-3].
    max_iter : int
        Newton iterations per load step before the step is cut.
    """

    seta: object
    contact: PadContact = PadContact()
    interface: Interface = Interface()
    mesh: MeshSpec = MeshSpec()
    root: str = "fixed"
    measure: str = "averaged"
    averaging_length: float | None = None
    rtol: float = 1e-9
    max_iter: int = 25

    def __post_init__(self):
        if self.root not in ROOTS:
            raise ValueError(f"ContinuumSetup: root = {self.root!r}, allowed {ROOTS}")
        if self.measure not in MEASURES:
            raise ValueError(f"ContinuumSetup: measure = {self.measure!r}, allowed {MEASURES}")
        if self.averaging_length is not None and not (
                0 < self.averaging_length <= self.contact.pad_width):
            raise ValueError(f"ContinuumSetup: averaging_length = {self.averaging_length!r}, "
                             f"allowed in (0, pad_width = {self.contact.pad_width}] or None")
        if not 0 < self.rtol <= 1e-3:
            raise ValueError(f"ContinuumSetup: rtol = {self.rtol!r}, allowed in (0, 1e-3]")
        if int(self.max_iter) != self.max_iter or self.max_iter < 2:
            raise ValueError(f"ContinuumSetup: max_iter = {self.max_iter!r}, allowed an integer >= 2")

    @property
    def ell(self) -> float:
        """The averaging window (length unit)."""
        return self.contact.pad_width / 20.0 if self.averaging_length is None else self.averaging_length


@dataclass(frozen=True, eq=False)
class Equilibrium:
    """A converged state.

    Attributes
    ----------
    f_t, f_n : float
        Dimensionless load on the root.
    u : ndarray, shape (2 N,)
        Nodal displacements, dof ``2 k + i`` for node ``k``, component ``i``.
    phi : float
        Root rotation (rad), 0 unless ``root="free"``.
    sigma_n : ndarray, shape (n_pad_nodes,)
        Adhesive normal stress at the pad-bottom nodes, sorted by x (stress unit).
    criterion : float
        The detachment measure over ``sigma_ad``: detached when >= 1.
    peak : float
        Peak normal traction over ``sigma_ad`` (the unaveraged maximum).
    iterations : int
        Newton iterations of the last load step.
    z : ndarray
        Reduced unknowns (free dofs then root-body dofs), for continuation.
    dz_df : ndarray, shape (2, nz) or None
        Derivative of ``z`` with respect to the dimensionless load ``(f_t, f_n)`` (rows), from the
        tangent of the last Newton iteration (the tangent predictor of the next load step).
    criterion_gradient : ndarray, shape (2,) or None
        Derivative of ``criterion`` with respect to ``(f_t, f_n)`` (at the window or point where the
        measure is largest).
    """

    f_t: float
    f_n: float
    u: np.ndarray = field(repr=False)
    phi: float
    sigma_n: np.ndarray = field(repr=False)
    criterion: float
    peak: float
    iterations: int
    z: np.ndarray = field(repr=False)
    dz_df: np.ndarray | None = field(default=None, repr=False)
    criterion_gradient: np.ndarray | None = field(default=None, repr=False)


class ContinuumModel:
    """A built continuum model: mesh, bases, constant matrices; solves for equilibria.

    Parameters
    ----------
    setup : ContinuumSetup
    linear_solver : {"ldl", "lu"} or None
        Factorisation of the tangent (:mod:`fem.continuum.sparse`): ``"ldl"`` (QDLDL, the
        faster here) or ``"lu"`` (SuperLU with a precomputed ordering). None (default): ``"ldl"``,
        or ``"lu"`` where the ``qdldl`` package is not installed (same answers, slower).
    """

    def __init__(self, setup: ContinuumSetup, linear_solver: str | None = None):
        from skfem import Basis, ElementQuad2

        self.setup = setup
        c = setup.contact
        self.geometry = seta_mesh(setup.seta, c.pad_width, c.pad_thickness, setup.mesh,
                                  c.pad_modulus, c.pad_depth)
        mesh = self.geometry.mesh
        self.basis = Basis(mesh, ElementQuad2(), intorder=4)
        b = self.geometry.pad_depth
        nloc = self.basis.element_dofs.shape[0]
        self.grads = np.array([self.basis.basis[a][0].grad for a in range(nloc)])
        self._op = gradient_operator(np.transpose(self.grads, (2, 3, 1, 0)))  # (e, q, 4, 2 n_local)
        self.weights = self.basis.dx * self.geometry.depth[:, None]
        self.n_nodes = self.basis.N
        self.ndof = 2 * self.n_nodes
        edofs = self.basis.element_dofs
        self.vdofs = (2 * edofs[:, None, :] + np.arange(2)[None, :, None]).reshape(2 * nloc, -1)
        self.K_interface = interface_matrix(mesh, setup.interface, b)
        self.trace = PadTrace.from_basis(self.basis)
        root_nodes = np.unique(self.basis.get_dofs("root").flatten())
        self.root_nodes = root_nodes
        self.root_arm = self.basis.doflocs[:, root_nodes] - self.geometry.root_centre[:, None]
        constrained = np.concatenate([2 * root_nodes, 2 * root_nodes + 1])
        self.free = np.setdiff1d(np.arange(self.ndof), constrained)
        self.n_free = self.free.size
        self.n_rigid = 3 if setup.root == "free" else 2
        self.nz = self.n_free + self.n_rigid
        self.force_unit = c.sigma_ad * c.pad_width * b
        area = self.basis.dx.sum(axis=1)
        self._unit_strain_force = float(np.sqrt(np.sum(
            (self.geometry.modulus * self.geometry.depth) ** 2 * area)))
        if linear_solver is None:
            import importlib.util

            linear_solver = "ldl" if importlib.util.find_spec("qdldl") is not None else "lu"
        if linear_solver not in FACTORS:
            raise ValueError(f"linear_solver = {linear_solver!r}, allowed {tuple(FACTORS)}")
        self._factor_type = FACTORS[linear_solver]
        self._build_reduced_pattern()
        self._factor = self._factor_type(self.pattern)
        self.linear_solver = linear_solver
        self._zero_dz_df = None

    def _build_reduced_pattern(self):
        """Index maps of the reduced system, built once (the sparsity pattern never changes).

        Every nodal dof maps to one reduced unknown: a free dof to itself, a root node's ``x`` and
        ``y`` to ``U_x`` and ``U_y`` (the 0/1 part ``J0`` of the Jacobian ``du/dz``). With
        ``root="free"`` the root nodes also move with ``phi``, ``du/dphi = c(phi)``, so
        ``K_z = J0^T K J0 + (J0^T K c) e_phi^T + e_phi (J0^T K c)^T + (c^T K c + g) e_phi e_phi^T``
        (``g`` the root forces times ``d^2 u/dphi^2``). Element and interface entries are mapped to
        their slots in the data array of one permuted CSC matrix (:class:`~.sparse.FixedPattern`).
        """
        zmap = np.empty(self.ndof, dtype=np.int64)
        zmap[self.free] = np.arange(self.n_free)
        zmap[2 * self.root_nodes] = self.n_free
        zmap[2 * self.root_nodes + 1] = self.n_free + 1
        self._zmap = zmap
        zl = zmap[self.vdofs].T  # (n_elements, 2 n_local)
        ne, nl = zl.shape
        er = np.broadcast_to(zl[:, :, None], (ne, nl, nl)).ravel()
        ec = np.broadcast_to(zl[:, None, :], (ne, nl, nl)).ravel()
        Ki = self.K_interface.tocoo()
        rows, cols = [er, zmap[Ki.row]], [ec, zmap[Ki.col]]
        if self.n_rigid == 3:
            phi = self.nz - 1
            is_root = np.zeros(self.ndof, dtype=bool)
            is_root[2 * self.root_nodes] = is_root[2 * self.root_nodes + 1] = True
            self._root_elements = np.flatnonzero(is_root[self.vdofs].any(axis=0))
            coupled = np.unique(np.concatenate([zl[self._root_elements].ravel(), zmap[Ki.row[is_root[Ki.col]]]]))
            self._phi_coupled = coupled
            rows += [coupled, np.array([phi])]
            cols += [np.full(coupled.size, phi), np.array([phi])]
        ft = self._factor_type
        self.pattern = FixedPattern.build(self.nz, np.concatenate(rows), np.concatenate(cols), ft.triangle,
                                          ft.ordering)
        pat = self.pattern
        self._element_slots = pat.slots(er, ec)
        self._interface_data = pat.assemble(pat.slots(zmap[Ki.row], zmap[Ki.col]), Ki.data)
        self._vdofs_flat = self.vdofs.T.ravel()
        if self.n_rigid == 3:
            self._phi_col_slots = pat.slots(self._phi_coupled, np.full(self._phi_coupled.size, phi))
            self._phi_row_slots = pat.slots(np.full(self._phi_coupled.size, phi), self._phi_coupled)
            self._phi_slot = int(pat.slots(np.array([phi]), np.array([phi]))[0])
            self._root_vdofs = self.vdofs[:, self._root_elements]

    # ------------------------------------------------------------------ kinematics
    def _root_motion(self, z):
        """Root-node displacements (2, n_root) and their first/second derivatives in phi."""
        Ux, Uy = z[self.n_free], z[self.n_free + 1]
        phi = z[self.n_free + 2] if self.n_rigid == 3 else 0.0
        dx, dy = self.root_arm
        c, s = np.cos(phi), np.sin(phi)
        u = np.vstack([Ux + (c - 1) * dx - s * dy, Uy + s * dx + (c - 1) * dy])
        du = np.vstack([-s * dx - c * dy, c * dx - s * dy])
        ddu = np.vstack([-c * dx + s * dy, -s * dx - c * dy])
        return u, du, ddu, float(phi)

    def displacement(self, z: np.ndarray) -> np.ndarray:
        """Full nodal displacement vector (2 N,) from the reduced unknowns ``z``."""
        u = np.zeros(self.ndof)
        u[self.free] = z[:self.n_free]
        ur, _, _, _ = self._root_motion(z)
        u[2 * self.root_nodes] = ur[0]
        u[2 * self.root_nodes + 1] = ur[1]
        return u

    # ------------------------------------------------------------------ assembly
    def _element_arrays(self, u, with_tangent=True):
        ue = u[self.vdofs.T]  # (n_elements, 2 n_local)
        re, work = svk_residual(self._op, ue, self.weights, self.geometry.modulus, self.geometry.poisson)
        if not with_tangent:
            return re, None, work
        return re, svk_tangent(self._op, work, self.weights, self.geometry.modulus, self.geometry.poisson), work

    def internal(self, u: np.ndarray, with_tangent: bool = True):
        """Internal force (2 N,) and tangent (CSR, 2 N x 2 N) of body plus interface at ``u``.

        A diagnostic on the full dofs; the solver assembles the reduced system directly.
        """
        import scipy.sparse as sp

        re, Ke, _ = self._element_arrays(u, with_tangent)
        r = np.bincount(self._vdofs_flat, weights=re.ravel(), minlength=self.ndof)
        r += self.K_interface @ u
        if not with_tangent:
            return r, None
        nl = self.vdofs.shape[0]
        rows = np.broadcast_to(self.vdofs.T[:, :, None], (self.vdofs.shape[1], nl, nl)).ravel()
        cols = np.broadcast_to(self.vdofs.T[:, None, :], (self.vdofs.shape[1], nl, nl)).ravel()
        K = sp.csr_matrix((Ke.ravel(), (rows, cols)), shape=(self.ndof, self.ndof))
        return r, (K + self.K_interface).tocsr()

    def _reduced_residual(self, z, load):
        """Reduced residual (nz,), with what :meth:`_reduced_tangent` needs at the same ``z``."""
        u = self.displacement(z)
        re, _, work = self._element_arrays(u, with_tangent=False)
        r = np.bincount(self._vdofs_flat, weights=re.ravel(), minlength=self.ndof)
        r += self.K_interface @ u
        rz = np.bincount(self._zmap, weights=r, minlength=self.nz)
        rz[self.n_free] += load[0] * self.force_unit  # F_t > 0 pulls the root toward -x
        rz[self.n_free + 1] -= load[1] * self.force_unit
        if self.n_rigid == 3:
            _, du, _, _ = self._root_motion(z)
            rz[self.nz - 1] = r[2 * self.root_nodes] @ du[0] + r[2 * self.root_nodes + 1] @ du[1]
        return rz, (z, r, work)

    def _reduced_tangent(self, cache):
        """Data of the reduced tangent in :attr:`pattern`'s slots, from :meth:`_reduced_residual`'s cache."""
        z, r, work = cache
        Ke = svk_tangent(self._op, work, self.weights, self.geometry.modulus, self.geometry.poisson)
        pat = self.pattern
        # one slot past the stored entries takes what a triangle pattern drops
        data = np.bincount(self._element_slots, weights=Ke.ravel(), minlength=pat.nnz + 1)
        data[:pat.nnz] += self._interface_data
        if self.n_rigid == 3:
            _, du, ddu, _ = self._root_motion(z)
            c = np.zeros(self.ndof)
            c[2 * self.root_nodes], c[2 * self.root_nodes + 1] = du[0], du[1]
            kc = np.einsum("emn,ne->em", Ke[self._root_elements], c[self._root_vdofs])
            Kc = np.bincount(self._root_vdofs.T.ravel(), weights=kc.ravel(), minlength=self.ndof)
            Kc += self.K_interface @ c
            column = np.bincount(self._zmap, weights=Kc, minlength=self.nz)[self._phi_coupled]
            data[self._phi_col_slots] += column  # distinct slots, but for the dropped ones
            data[self._phi_row_slots] += column
            g = r[2 * self.root_nodes] @ ddu[0] + r[2 * self.root_nodes + 1] @ ddu[1]
            data[self._phi_slot] += c @ Kc + g
        return data[:pat.nnz]

    def _newton(self, z0, load):
        """Newton iterations at a fixed load.

        Returns ``(z, iterations, factored)``; ``factored`` is True when the model's factor holds the
        tangent of the last iteration (at the iterate before ``z``, which differs from it by the
        last, converged correction), False if ``z0`` needed no correction. Raises ConvergenceError.
        """
        z = z0.copy()
        history = []
        factored = False
        # relative to the load unit, but never below the round-off floor of the assembly:
        # E = (F^T F - I)/2 loses eps absolutely, so nodal forces carry errors ~ eps E b h
        tol = max(self.setup.rtol * self.force_unit, 1e-13 * self._unit_strain_force)
        for it in range(1, self.setup.max_iter + 1):
            rz, cache = self._reduced_residual(z, load)
            norm = float(np.linalg.norm(rz))
            history.append(norm)
            if not np.isfinite(norm):
                break
            if norm <= tol and it > 1:
                return z, it - 1, factored
            if len(history) > 4 and history[-1] > history[-4]:
                break  # diverging
            factored = self._factor.factorise(self._reduced_tangent(cache))
            if not factored:
                break  # a zero pivot: singular tangent
            dz = self._factor.solve(-rz)
            if not np.all(np.isfinite(dz)):
                break
            z = z + dz
        raise ConvergenceError(
            f"Newton did not converge at f = ({load[0]:.6g}, {load[1]:.6g}) after {len(history)} "
            f"iterations (residual norms {', '.join(f'{h:.2e}' for h in history[-4:])})",
            load_reached=load)

    def _dz_df(self):
        """``dz/d(f_t, f_n)`` from the model's current factor, shape (2, nz)."""
        return np.array([self._factor.solve(self.load_vector((1.0, 0.0))),
                         self._factor.solve(self.load_vector((0.0, 1.0)))])

    def load_vector(self, delta):
        """Reduced external force of the dimensionless load change ``delta = (df_t, df_n)``, shape (nz,)."""
        f = np.zeros(self.nz)
        f[self.n_free] = -delta[0] * self.force_unit
        f[self.n_free + 1] = delta[1] * self.force_unit
        return f

    def zero_load_solves(self, rhs) -> np.ndarray:
        """Solves of the unloaded tangent: ``dz`` (k, nz) for the reduced external forces ``rhs`` (k, nz), e.g.
        :meth:`load_vector` (the linear response, :func:`fem.continuum.influence.linear_pad`).

        Raises
        ------
        fem.continuum.ConvergenceError
            The unloaded tangent is singular.
        """
        _, cache = self._reduced_residual(np.zeros(self.nz), (0.0, 0.0))
        if not self._factor.factorise(self._reduced_tangent(cache)):
            raise ConvergenceError("the tangent stiffness of the unloaded seta on its pad is singular",
                                   load_reached=(0.0, 0.0))
        return np.array([self._factor.solve(r) for r in np.atleast_2d(np.asarray(rhs, dtype=float))])

    # ------------------------------------------------------------------ states
    def zero_state(self) -> Equilibrium:
        """The unloaded state (with its load derivative, computed once per model)."""
        z = np.zeros(self.nz)
        if self._zero_dz_df is None:
            _, cache = self._reduced_residual(z, (0.0, 0.0))
            if not self._factor.factorise(self._reduced_tangent(cache)):
                raise ConvergenceError("the tangent stiffness of the unloaded seta is singular", load_reached=(0.0, 0.0))
            self._zero_dz_df = self._dz_df()
        return self._state(z, (0.0, 0.0), 0, self._zero_dz_df)

    def pad_tractions(self, values):
        """Nodal normal and shear tractions ``(k_n v_y, k_s v_x)`` at the pad-bottom nodes of the displacement-like
        ``values`` (full nodal vector (2 N,), or reduced rates (k, nz) -- the pad-bottom dofs are free)."""
        k = self.setup.interface
        if values.ndim == 1:
            return k.k_n * values[2 * self.trace.nodes + 1], k.k_s * values[2 * self.trace.nodes]
        return (k.k_n * values[:, self._zmap[2 * self.trace.nodes + 1]],
                k.k_s * values[:, self._zmap[2 * self.trace.nodes]])

    def _eq2(self, sigma, tau):
        """Eq. 2 per unit ``sigma_ad`` of the traction resultants: ``(F_n/w + 6 |M_tip|/w^2)`` per depth and the
        signed ``M_tip`` (per depth), ``M_tip = int (x sigma_n + t_p tau) dx`` about the strip's tip (x, y) = (0, 0)."""
        w, tp = self.setup.contact.pad_width, self.geometry.pad_thickness
        F, Mx = self.trace.resultants(sigma)
        M = Mx + tp * self.trace.resultants(tau)[0]
        return F / w + 6.0 * abs(M) / w**2, F, M

    def _state(self, z, load, iterations, dz_df=None) -> Equilibrium:
        u = self.displacement(z)
        sigma, tau = self.pad_tractions(u)
        sad = self.setup.contact.sigma_ad
        measure = self.setup.measure
        grad = None
        if measure == "eq2":
            crit, _, M = self._eq2(sigma, tau)
            crit /= sad
            if dz_df is not None and M != 0:
                w = self.setup.contact.pad_width
                ds, dt = self.pad_tractions(dz_df)
                grad = np.array([(self._eq2(a, b)[1] / w + 6.0 * np.sign(M) * self._eq2(a, b)[2] / w**2) / sad
                                 for a, b in zip(ds, dt)])
        elif dz_df is not None and np.any(sigma != 0):
            # the pad-bottom nodes are free dofs: their displacement is linear in z (at zero load the
            # measure, a maximum of zeros, has one-sided rates only: criterion_rate_at_zero)
            crit, grad = measure_with_gradient(self.trace, sigma, self.pad_tractions(dz_df)[0], measure,
                                               self.setup.ell)
            crit, grad = crit / sad, grad / sad
        elif measure == "averaged":
            crit = window_peak(self.trace, sigma, self.setup.ell) / sad
        else:
            crit = peak(self.trace, sigma) / sad
        phi = self._root_motion(z)[3]
        return Equilibrium(f_t=float(load[0]), f_n=float(load[1]), u=u, phi=phi, sigma_n=sigma,
                           criterion=float(crit), peak=peak(self.trace, sigma) / sad,
                           iterations=int(iterations), z=z, dz_df=dz_df, criterion_gradient=grad)

    def criterion_rate_at_zero(self, direction) -> float:
        """``d criterion / dt`` at ``t = 0+`` along the load ray ``f = t d`` (the linear response).

        Every measure is positively homogeneous in the traction, so the measure of the linear traction
        ``t sigma_d`` is ``t`` times that of ``sigma_d``.
        """
        d = np.asarray(direction, dtype=float).reshape(2)
        rate, rate_tau = self.pad_tractions((d @ self.zero_state().dz_df)[None, :])
        sad = self.setup.contact.sigma_ad
        if self.setup.measure == "eq2":
            return self._eq2(rate[0], rate_tau[0])[0] / sad
        if self.setup.measure == "averaged":
            return window_peak(self.trace, rate[0], self.setup.ell) / sad
        return peak(self.trace, rate[0]) / sad

    def eq2_resultants(self, state: Equilibrium):
        """The rigid-pad criterion's inputs as the 1-D level takes them: ``(F_n, M_tip)`` (force unit, force x length).

        ``F_n = b int sigma_n dx``; ``M_tip = b int (x sigma_n + t_p k_s u_x) dx``: the moment of the interface
        tractions about the strip's tip, the point ``(0, 0)`` where the strip meets the pad (the 1-D beam's guided
        tip), in the sign of :meth:`interface_resultants` (which takes moments about the pad's underside).
        """
        b = self.geometry.pad_depth
        _, F, M = self._eq2(*self.pad_tractions(state.u))
        return F * b, M * b

    def solve(self, f_t: float, f_n: float, steps: int = 1, start: Equilibrium | None = None,
              min_fraction: float = 1.0 / 256, guess: np.ndarray | None = None) -> Equilibrium:
        """Equilibrium under the dimensionless root load ``(f_t, f_n)``.

        The load goes linearly from ``start`` (default: zero) to the target in ``steps`` equal
        increments; an increment whose Newton iterations fail is halved, down to
        ``min_fraction`` of the path. Each increment starts from the tangent predictor
        ``z + (dz/df) df`` of the last converged state (the secant through the last two states
        when it has none). ``guess`` (shape (nz,)), if given, replaces the predictor of the first
        full increment (e.g. a prediction from a neighbouring ray's states).

        Raises
        ------
        ConvergenceError
            If the path cannot be followed (a limit point: e.g. the seta buckling in
            compression); the message and ``load_reached`` give the last converged load.
        """
        if int(steps) != steps or steps < 1:
            raise ValueError(f"steps = {steps!r}, allowed an integer >= 1")
        if not 0.0 < min_fraction <= 1.0:
            raise ValueError(f"min_fraction = {min_fraction!r}, allowed in (0, 1]")
        for name, v in (("f_t", f_t), ("f_n", f_n)):
            if not np.isfinite(v):
                raise ValueError(f"{name} = {v!r}, allowed a finite number")
        if guess is not None:
            guess = np.asarray(guess, dtype=float)
            if guess.shape != (self.nz,) or not np.all(np.isfinite(guess)):
                raise ValueError(f"guess: expected a finite array of shape ({self.nz},), got shape {guess.shape}")
        if start is not None and np.size(start.z) != self.nz:
            raise ValueError(f"start: an equilibrium with {np.size(start.z)} unknowns, but this model has "
                             f"{self.nz} (a state of another model)")
        start = self.zero_state() if start is None else start
        a = np.array([start.f_t, start.f_n])
        target = np.array([f_t, f_n], dtype=float)
        z, z_prev, dz_df = start.z.copy(), None, start.dz_df
        t, dt, dt_prev, its = 0.0, 1.0 / steps, None, 0
        while t < 1.0 - 1e-12:
            dt = min(dt, 1.0 - t)
            if guess is not None and t == 0.0 and dt == 1.0 / steps:
                z0 = guess
            elif dz_df is not None:
                z0 = z + (dt * (target - a)) @ dz_df
            else:
                z0 = z if z_prev is None else z + (z - z_prev) * (dt / dt_prev)
            try:
                z_new, its, factored = self._newton(z0, a + (t + dt) * (target - a))
            except ConvergenceError as exc:
                if dt / 2 < min_fraction:
                    reached = a + t * (target - a)
                    raise ConvergenceError(
                        f"load path to f = ({f_t:.6g}, {f_n:.6g}) stopped at "
                        f"f = ({reached[0]:.6g}, {reached[1]:.6g}) ({100 * t:.2f} % of the path): "
                        f"no equilibrium found beyond it (limit point, e.g. buckling, or a "
                        f"too-large step). Last attempt: {exc}", load_reached=reached, fraction=t) from None
                dt /= 2
                z_prev = None
                continue
            if factored and self._factor.negative_pivots > 0:
                # the tangent became indefinite: a limit point or a bifurcation (buckling) lies
                # between the last two loads; locate it by halving, then stop: past it load
                # control would follow an unstable (or no) equilibrium
                if dt / 2 >= min_fraction:
                    dt /= 2
                    z_prev = None
                    continue
                lo, hi = a + t * (target - a), a + (t + dt) * (target - a)
                raise ConvergenceError(
                    f"load path to f = ({f_t:.6g}, {f_n:.6g}) stopped at f = ({lo[0]:.6g}, {lo[1]:.6g}) "
                    f"({100 * t:.2f} % of the path): the tangent stiffness is indefinite at "
                    f"f = ({hi[0]:.6g}, {hi[1]:.6g}), so a bifurcation (buckling) or a limit point lies "
                    f"in between; the equilibrium beyond is unstable", load_reached=lo, fraction=t)
            z_prev, z, dt_prev, t = z, z_new, dt, t + dt
            dz_df = self._dz_df() if factored else None
        return self._state(z, target, its, dz_df)

    # ------------------------------------------------------------------ post-processing
    def traction(self, state: Equilibrium, per_edge: int = 8):
        """The adhesive normal stress along the pad: ``(x, sigma_n)`` sampled on the quadratic trace."""
        return self.trace.sample(state.sigma_n, per_edge)

    def interface_resultants(self, state: Equilibrium):
        """Resultants of the adhesive normal stress on the pad.

        Returns ``(F_n, M_c)``: ``F_n = b int sigma_n dx`` (force unit, tension positive) and
        ``M_c = b int x sigma_n dx`` about the pad-bottom centre, in the sign of thesis Eq. 1
        (``M_c > 0`` when the tangential load dominates and the distal edge, ``+x``, is in tension).
        """
        force, moment = self.trace.resultants(state.sigma_n)
        b = self.geometry.pad_depth
        return force * b, moment * b

    def root_position(self, state: Equilibrium) -> np.ndarray:
        """Current position of the root reference point, shape (2,)."""
        return self.geometry.root_centre + state.z[self.n_free:self.n_free + 2]

    def element_stress(self, state: Equilibrium):
        """Element-averaged Cauchy stress (3, n_elements) ``(s11, s22, s12)`` and von Mises (n_elements,)."""
        U = state.u.reshape(-1, 2)
        F = deformation_gradient(self.grads, U[self.basis.element_dofs])
        _, _, S = svk_element_arrays(self.grads, U[self.basis.element_dofs], self.weights,
                                     self.geometry.modulus, self.geometry.poisson, with_tangent=False)
        sig = cauchy_stress(F, S)
        w = self.weights / self.weights.sum(axis=1, keepdims=True)
        avg = np.einsum("veq,eq->ve", sig, w)
        return avg, np.einsum("eq,eq->e", von_mises_plane_stress(sig), w)
