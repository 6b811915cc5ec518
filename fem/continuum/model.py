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

from .cohesive import Interface, PadTrace, interface_matrix, peak, window_peak
from .errors import ConvergenceError
from .hyperelastic import (cauchy_stress, deformation_gradient, svk_element_arrays,
                           von_mises_plane_stress)
from .mesh import MeshSpec, seta_mesh

ROOTS = ("fixed", "free")
MEASURES = ("averaged", "peak")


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
    measure : {"averaged", "peak"}
        Detachment measure of the normal traction (:mod:`fem.continuum.cohesive`).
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


def _permutation_parity(p: np.ndarray) -> int:
    """+1 for an even permutation, -1 for an odd one (cycle decomposition)."""
    p = np.asarray(p)
    seen = np.zeros(p.size, bool)
    transpositions = 0
    for i in range(p.size):
        if not seen[i]:
            j, length = i, 0
            while not seen[j]:
                seen[j] = True
                j = p[j]
                length += 1
            transpositions += length - 1
    return -1 if transpositions % 2 else 1


def _det_sign(lu) -> int:
    """Sign of det(A) from SuperLU's ``Pr A Pc = L U`` (L has a unit diagonal)."""
    d = lu.U.diagonal()
    if np.any(d == 0):
        return 0
    neg = int(np.count_nonzero(d < 0))
    return (-1 if neg % 2 else 1) * _permutation_parity(lu.perm_r) * _permutation_parity(lu.perm_c)


class ContinuumModel:
    """A built continuum model: mesh, bases, constant matrices; solves for equilibria.

    Parameters
    ----------
    setup : ContinuumSetup
    """

    def __init__(self, setup: ContinuumSetup):
        import scipy.sparse as sp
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
        self.weights = self.basis.dx * self.geometry.depth[:, None]
        self.n_nodes = self.basis.N
        self.ndof = 2 * self.n_nodes
        edofs = self.basis.element_dofs
        self.vdofs = (2 * edofs[:, None, :] + np.arange(2)[None, :, None]).reshape(2 * nloc, -1)
        rows = np.broadcast_to(self.vdofs.T[:, :, None], (edofs.shape[1], 2 * nloc, 2 * nloc))
        cols = np.broadcast_to(self.vdofs.T[:, None, :], rows.shape)
        keys = (rows.astype(np.int64) * self.ndof + cols).ravel()
        uniq, self._inverse = np.unique(keys, return_inverse=True)
        self._csr_rows, self._csr_cols = np.divmod(uniq, self.ndof)
        self._nnz = uniq.size
        self._indptr = np.concatenate([[0], np.cumsum(np.bincount(self._csr_rows, minlength=self.ndof))])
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
        self._P_free = sp.csr_matrix((np.ones(self.n_free), (self.free, np.arange(self.n_free))),
                                     shape=(self.ndof, self.nz))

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

    def _jacobian(self, z):
        import scipy.sparse as sp

        _, du, _, _ = self._root_motion(z)
        nr = self.root_nodes.size
        rows = [2 * self.root_nodes, 2 * self.root_nodes + 1]
        cols = [np.full(nr, self.n_free), np.full(nr, self.n_free + 1)]
        vals = [np.ones(nr), np.ones(nr)]
        if self.n_rigid == 3:
            rows += [2 * self.root_nodes, 2 * self.root_nodes + 1]
            cols += [np.full(nr, self.n_free + 2)] * 2
            vals += [du[0], du[1]]
        J_root = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                               shape=(self.ndof, self.nz))
        return self._P_free + J_root

    # ------------------------------------------------------------------ assembly
    def internal(self, u: np.ndarray, with_tangent: bool = True):
        """Internal force (2 N,) and tangent (CSR, 2 N x 2 N) of body plus interface at ``u``."""
        import scipy.sparse as sp

        U = u.reshape(-1, 2)
        u_local = U[self.basis.element_dofs]
        re, Ke, _ = svk_element_arrays(self.grads, u_local, self.weights, self.geometry.modulus,
                                       self.geometry.poisson, with_tangent)
        r = np.bincount(self.vdofs.T.ravel(), weights=re.ravel(), minlength=self.ndof)
        r += self.K_interface @ u
        if not with_tangent:
            return r, None
        data = np.bincount(self._inverse, weights=Ke.ravel(), minlength=self._nnz)
        K = sp.csr_matrix((data, self._csr_cols, self._indptr), shape=(self.ndof, self.ndof))
        return r, K + self.K_interface

    def _reduced(self, z, load):
        u = self.displacement(z)
        r, K = self.internal(u)
        J = self._jacobian(z)
        rz = J.T @ r
        rz[self.n_free] -= -load[0] * self.force_unit  # F_t > 0 pulls the root toward -x
        rz[self.n_free + 1] -= load[1] * self.force_unit
        Kz = (J.T @ K @ J).tocsc()
        if self.n_rigid == 3:
            _, _, ddu, _ = self._root_motion(z)
            g = r[2 * self.root_nodes] @ ddu[0] + r[2 * self.root_nodes + 1] @ ddu[1]
            Kz = Kz.tolil()
            Kz[self.nz - 1, self.nz - 1] += g
            Kz = Kz.tocsc()
        return rz, Kz

    def _newton(self, z0, load):
        """Newton iterations at a fixed load.

        Returns ``(z, iterations, det_sign)`` with the sign of the tangent's determinant at the
        last factorisation, or raises ConvergenceError.
        """
        from scipy.sparse.linalg import splu

        z = z0.copy()
        history = []
        sign = 0  # sign of det of the last factorised tangent
        for it in range(1, self.setup.max_iter + 1):
            rz, Kz = self._reduced(z, load)
            norm = float(np.linalg.norm(rz))
            # relative to the load unit, but never below the round-off floor of the assembly:
            # E = (F^T F - I)/2 loses eps absolutely, so nodal forces carry errors ~ eps E b h
            tol = max(self.setup.rtol * self.force_unit, 1e-13 * self._unit_strain_force)
            history.append(norm)
            if not np.isfinite(norm):
                break
            if norm <= tol and it > 1:
                return z, it - 1, sign
            if len(history) > 4 and history[-1] > history[-4]:
                break  # diverging
            lu = splu(Kz)
            sign = _det_sign(lu)
            dz = lu.solve(-rz)
            if not np.all(np.isfinite(dz)):
                break
            z = z + dz
        raise ConvergenceError(
            f"Newton did not converge at f = ({load[0]:.6g}, {load[1]:.6g}) after {len(history)} "
            f"iterations (residual norms {', '.join(f'{h:.2e}' for h in history[-4:])})",
            load_reached=load)

    # ------------------------------------------------------------------ states
    def zero_state(self) -> Equilibrium:
        """The unloaded state."""
        return self._state(np.zeros(self.nz), (0.0, 0.0), 0)

    def _state(self, z, load, iterations) -> Equilibrium:
        u = self.displacement(z)
        sigma = self.setup.interface.k_n * u[2 * self.trace.nodes + 1]
        sad = self.setup.contact.sigma_ad
        if self.setup.measure == "averaged":
            crit = window_peak(self.trace, sigma, self.setup.ell) / sad
        else:
            crit = peak(self.trace, sigma) / sad
        phi = self._root_motion(z)[3]
        return Equilibrium(f_t=float(load[0]), f_n=float(load[1]), u=u, phi=phi, sigma_n=sigma,
                           criterion=float(crit), peak=peak(self.trace, sigma) / sad,
                           iterations=int(iterations), z=z)

    def solve(self, f_t: float, f_n: float, steps: int = 1, start: Equilibrium | None = None,
              min_fraction: float = 1.0 / 256) -> Equilibrium:
        """Equilibrium under the dimensionless root load ``(f_t, f_n)``.

        The load goes linearly from ``start`` (default: zero) to the target in ``steps`` equal
        increments; an increment whose Newton iterations fail is halved, down to
        ``min_fraction`` of the path.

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
        if start is not None and np.size(start.z) != self.nz:
            raise ValueError(f"start: an equilibrium with {np.size(start.z)} unknowns, but this model has "
                             f"{self.nz} (a state of another model)")
        start = self.zero_state() if start is None else start
        a = np.array([start.f_t, start.f_n])
        target = np.array([f_t, f_n], dtype=float)
        z, z_prev = start.z.copy(), None
        t, dt, dt_prev, its = 0.0, 1.0 / steps, None, 0
        while t < 1.0 - 1e-12:
            dt = min(dt, 1.0 - t)
            guess = z if z_prev is None else z + (z - z_prev) * (dt / dt_prev)
            try:
                z_new, its, sign = self._newton(guess, a + (t + dt) * (target - a))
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
            if sign < 0:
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
        return self._state(z, target, its)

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
