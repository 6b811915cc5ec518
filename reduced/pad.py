"""The pad on its compliant interface: a thin elastic beam on a Winkler foundation, and the criterion it gives.

The thesis (Eq. 2) and the 1-D beam + pad take the pad as rigid: the traction under it is linear across the width
``w``. The 2-D contact-stress model (:mod:`fem.continuum`) shows that a thin pad (``t_p = w/10``) on a stiff spatula
layer (``k_n``) bends: its bending length on the layer, ``1/beta = (4 D / k_n)^(1/4)`` with ``D = E t_p^3 / 12``, is a
sixth of ``w``, so the traction concentrates under the strip's footprint (docs/detachment.md §6).

Two pads, both beams of unit depth on independent springs ``k_n`` per unit area (a Winkler foundation), loaded by
the strip over its **footprint** ``[x_a, x_b]`` (where the strip is bonded to the pad's top; ``x`` distal, the
strip's tip at ``x = 0``):

* :class:`HetenyiPad` — Hetényi's closed form (*Beams on Elastic Foundation*, 1946, Ch. V–VI: the finite beam with
  free ends): an Euler–Bernoulli pad whose footprint is rigid, so it is a rigid segment with two free overhangs,
  each ``y(xi) = e^{-beta xi} (C1 cos beta xi + C2 sin beta xi) + e^{-beta (a - xi)} (C3 cos beta (a - xi) + ...)``
  (``xi`` the distance from the footprint, ``a`` the overhang's length; the form that stays well conditioned for long
  overhangs), slope and deflection continuous at the footprint, no moment and no shear at the free ends; one 10 x 10
  linear solve per unit load, integrals analytic;
* :class:`WinklerPad` — the pad the comparison with the 2-D model calls for (docs/reduced.md, "The pad correction"):
  a **Timoshenko** pad (shear factor 5/6: ``beta t_p`` is 0.57 at the defaults, so the pad is not thin compared with
  its bending length), which over the footprint is bonded to the strip along its top face and so bends about that
  face (bending stiffness ``E t_p^3 / 3 = 4 D`` there); the strip's end is a plane section (beam theory) at the
  height where its end effects have decayed, joined to the pad's top by the strip's own material, a layer of springs
  ``k_j = E_s (b_s / b) / H`` per unit area (``H = h/2`` by default: half the strip's thickness at the tip). The loads
  act on that plane section. Solved by finite elements (linear interpolation with one-point shear integration, which
  does not lock); in the limits ``G -> inf``, ``k_j -> inf`` and a rigid footprint it is :class:`HetenyiPad` (a test,
  with the convergence rate).

Either gives the normal traction ``sigma_n(x) = k_n y(x)`` as two linear influence functions of the pad loads: the
normal force ``P`` and the moment ``Q`` (counter-clockwise) per unit depth; its resultant and moment equal ``P`` and
``Q``. ``modulus = inf`` is the rigid pad: ``sigma_n = P / w + 12 Q x / w^3``, Eq. 2's linear law.

:class:`PadCriterion` turns that into the detachment criterion of the 2-D level's default measure, in the reduced
models' dimensionless loads: the largest mean of ``sigma_n / sigma_ad`` over a window ``ell`` (default ``w/20``)
anywhere on the pad (``measure="averaged"``), or its peak (``"peak"``). The window means are linear in the loads, so
the criterion is the largest of a set of linear forms ``f_n A_F + m A_M`` (the vertices of the convex hull of the
window means per unit load), vectorised over loads. The pad's moment is the one about its underside,
``m_c - (t_p / L0) f_t``: the shear traction acts ``t_p`` below the strip's tip. For a rigid pad with ``"peak"`` the
criterion is ``f_n + 6 lam |m_c|`` exactly (Eq. 2).

The interface also rotates the strip's end: ``rotational_stiffness()`` (``Q / theta`` of the plane section; the
layer's ``k_n w^3 / 12`` for the rigid pad), in series with the seta's tip. :class:`reduced.padded.PaddedSeta` puts
that spring into the coupled seta's response and uses this criterion for its region.

numpy + scipy; lengths, stresses and forces in any consistent units (per unit depth where it says so).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from common import validate as _validate

#: detachment measures of :class:`PadCriterion` (the 2-D level's, :mod:`fem.continuum.cohesive`)
PAD_MEASURES = ("averaged", "peak")

#: the Euler–Bernoulli limit's shear stiffness over ``D beta^2`` (a penalty: its compliance is 1e-6 of the bending one)
_STIFF_SHEAR = 1e6

_C = complex(-1.0, 1.0)  # e^{C u} = e^{-u} (cos u + i sin u)


def _near(u, n):
    """``(Re, Im)`` of ``C^n e^{C u}``: the n-th ``u``-derivative of ``e^{-u} cos u`` and ``e^{-u} sin u``."""
    z = _C ** n * np.exp(_C * np.asarray(u, dtype=complex))
    return z.real, z.imag


def _overhang_basis(xi, a, beta, n):
    """The four homogeneous solutions of ``D y'''' + k y = 0`` on an overhang of length ``a`` and their n-th
    ``xi``-derivatives at ``xi`` (shape (4,) + shape of xi): two decaying from the footprint, two from the free end."""
    c1, s1 = _near(beta * xi, n)
    c2, s2 = _near(beta * (a - np.asarray(xi, float)), n)
    sign = (-1.0) ** n
    return np.stack([c1, s1, sign * c2, sign * s2]) * beta ** n


def _overhang_moments(a, beta):
    """``int_0^a phi_j dxi`` and ``int_0^a xi phi_j dxi`` of the four basis functions, shape (2, 4) (analytic)."""
    cb = _C * beta
    e = np.exp(cb * a)
    i0 = (e - 1.0) / cb
    i1 = e * (a / cb - 1.0 / cb ** 2) + 1.0 / cb ** 2
    far1 = a * i0 - i1  # int_0^a xi e^{C beta (a - xi)} dxi
    return np.array([[i0.real, i0.imag, i0.real, i0.imag], [i1.real, i1.imag, far1.real, far1.imag]])


def _overhang_integral(xi, a, beta):
    """``int_0^xi phi_j`` of the four basis functions, shape (4,) + shape of xi (analytic)."""
    cb = _C * beta
    xi = np.asarray(xi, dtype=float)
    near = (np.exp(cb * xi) - 1.0) / cb
    far = (np.exp(cb * a) - np.exp(cb * (a - xi))) / cb
    return np.stack([near.real, near.imag, far.real, far.imag])


def _footprint(footprint, w: float) -> tuple:
    """``footprint`` as two floats ``(x_a, x_b)`` with ``-w/2 <= x_a < x_b <= w/2``, or a one-line error."""
    try:
        xa, xb = (float(v) for v in footprint)
    except (TypeError, ValueError):
        raise _validate.expected("footprint", "two numbers (x_a, x_b)", footprint) from None
    if not (math.isfinite(xa) and math.isfinite(xb) and -w / 2 <= xa < xb <= w / 2):
        raise _validate.expected("footprint", f"(x_a, x_b) with -w/2 <= x_a < x_b <= w/2 = {w / 2:g}", footprint)
    return xa, xb


class _Layer:
    """What both pads share: a plate ``width`` x ``thickness`` of modulus ``modulus`` on a Winkler layer ``k_n``."""

    def _check_layer(self) -> float:
        """The shared parameters checked (one-line errors); returns the width."""
        w = _validate.positive("width", self.width)
        _validate.positive("thickness", self.thickness)
        _validate.positive("modulus", self.modulus, allow_inf=True)
        _validate.positive("k_n", self.k_n)
        return w

    def _on_pad(self, x) -> np.ndarray:
        """``x`` as an array, or a one-line error where it leaves the pad ``[-w/2, w/2]``."""
        x = np.asarray(x, dtype=float)
        w = self.width
        if np.any(np.abs(x) > w / 2 * (1 + 1e-12)):
            raise _validate.expected("x", f"positions on the pad, within [-{w / 2:g}, {w / 2:g}]",
                                     float(np.max(np.abs(x))))
        return x

    @property
    def rigid(self) -> bool:
        return math.isinf(self.modulus)

    @property
    def bending_stiffness(self) -> float:
        """``D = E t_p^3 / 12`` per unit depth (force x length; :class:`WinklerPad`: outside the footprint)."""
        return self.modulus * self.thickness ** 3 / 12.0

    @property
    def beta(self) -> float:
        """``(k_n / (4 D))^(1/4)``, 1 / length (0 for the rigid pad)."""
        return 0.0 if self.rigid else (self.k_n / (4.0 * self.bending_stiffness)) ** 0.25


@dataclass(frozen=True)
class HetenyiPad(_Layer):
    """Hetényi's finite Euler–Bernoulli beam on a Winkler layer, loaded through a rigid footprint (closed form).

    Parameters
    ----------
    width : ``w``, length, > 0; the pad spans ``[-w/2, w/2]`` (``x`` distal, the strip's tip at ``x = 0``)
    thickness : ``t_p``, length, > 0
    modulus : Young's modulus ``E`` of the pad, stress, > 0; ``inf`` is the rigid pad (plane stress: the bending
        stiffness per unit depth is ``D = E t_p^3 / 12``)
    k_n : normal stiffness of the interface per unit area, stress / length, > 0
    footprint : ``(x_a, x_b)``, length: where the strip is bonded to the pad's top, ``-w/2 <= x_a < x_b <= w/2``
    """

    width: float
    thickness: float
    modulus: float
    k_n: float
    footprint: tuple = (0.0, 0.0)
    _unit: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        w = self._check_layer()
        object.__setattr__(self, "footprint", _footprint(self.footprint, w))
        object.__setattr__(self, "_unit", self._solve())

    # --- parameters -----------------------------------------------------------------------------------
    @property
    def overhangs(self) -> tuple:
        """Lengths of the free parts beside the footprint, ``(proximal, distal)``."""
        return self.footprint[0] + 0.5 * self.width, 0.5 * self.width - self.footprint[1]

    # --- the solve ------------------------------------------------------------------------------------
    def _solve(self) -> np.ndarray:
        """Coefficients ``(y0, theta, C_left (4), C_right (4))`` per unit ``P`` and per unit ``Q``, shape (2, 10).

        Unknowns ``y0 + theta x`` on the footprint; on each overhang four constants in its local ``xi`` (distance from
        the footprint). Equations: deflection and slope continuous at the footprint's ends (4), no moment and no
        shear at the free ends (4), and the foundation's force and moment equal the loads (2)."""
        if self.rigid:
            return np.zeros((2, 10))
        beta, k = self.beta, self.k_n
        (xa, xb), (al, ar) = self.footprint, self.overhangs
        A = np.zeros((10, 10))
        rhs = np.zeros((10, 2))
        row = 0
        # footprint part of the foundation's resultants: int k (y0 + theta x) dx over [xa, xb]
        A[8, 0], A[8, 1] = k * (xb - xa), k * (xb ** 2 - xa ** 2) / 2
        A[9, 0], A[9, 1] = k * (xb ** 2 - xa ** 2) / 2, k * (xb ** 3 - xa ** 3) / 3
        for side, (a, x_j, direction) in enumerate(((al, xa, -1.0), (ar, xb, 1.0))):
            cols = slice(2 + 4 * side, 6 + 4 * side)
            if a <= 0.0:  # no overhang: its constants are zero
                for j in range(4):
                    A[row, 2 + 4 * side + j] = 1.0
                    row += 1
                continue
            # xi = direction (x - x_j): deflection y0 + theta x_j, slope d y/d xi = direction theta
            A[row, cols], A[row, 0], A[row, 1] = _overhang_basis(0.0, a, beta, 0), -1.0, -x_j
            A[row + 1, cols], A[row + 1, 1] = _overhang_basis(0.0, a, beta, 1), -direction
            A[row + 2, cols] = _overhang_basis(a, a, beta, 2)
            A[row + 3, cols] = _overhang_basis(a, a, beta, 3)
            row += 4
            m0, m1 = _overhang_moments(a, beta)
            A[8, cols] += k * m0
            A[9, cols] += k * (x_j * m0 + direction * m1)
        rhs[8, 0], rhs[9, 1] = 1.0, 1.0
        return np.linalg.solve(A, rhs).T

    # --- influence functions --------------------------------------------------------------------------
    def _parts(self, x):
        x = np.asarray(x, dtype=float)
        xa, xb = self.footprint
        return x, x < xa, x > xb

    def influence(self, x) -> np.ndarray:
        """Normal traction per unit ``P`` and per unit ``Q`` at ``x``, shape (2,) + shape of x (1 / length and
        1 / length^2): ``sigma_n(x) = P g_P(x) + Q g_Q(x)``, tension positive.

        ``x`` must lie on the pad, ``[-w/2, w/2]``."""
        x, w = self._on_pad(x), self.width
        if self.rigid:
            return _rigid_influence(x, w)
        return self.k_n * self._field(x, lambda xi, a: _overhang_basis(xi, a, self.beta, 0),
                                      lambda xx, c: c[0] + c[1] * xx)

    def cumulative(self, x) -> np.ndarray:
        """``int_{-w/2}^x g dx`` of both influence functions, shape (2,) + shape of x (analytic)."""
        x = np.clip(np.asarray(x, dtype=float), -self.width / 2, self.width / 2)
        w = self.width
        if self.rigid:
            return np.stack([(x + w / 2) / w, 6.0 * (x ** 2 - w ** 2 / 4) / w ** 3])
        xa, xb = self.footprint
        al, ar = self.overhangs
        u = self._unit
        k = self.k_n

        def seg(x0, x1, c):  # int of y0 + theta x over [x0, x1]
            return c[0] * (x1 - x0) + c[1] * (x1 ** 2 - x0 ** 2) / 2

        out = np.empty((2,) + x.shape)
        for i in range(2):
            c = u[i]
            left_all = (c[2:6] @ _overhang_integral(al, al, self.beta)) if al > 0 else 0.0
            # left: int_{-w/2}^x = int over xi from (xa - x) to al = I(al) - I(xa - x)
            left = (left_all - c[2:6] @ _overhang_integral(np.clip(xa - x, 0, None), al, self.beta)) if al > 0 \
                else np.zeros(x.shape)
            mid = seg(xa, np.clip(x, xa, xb), c)
            right = c[6:10] @ _overhang_integral(np.clip(x - xb, 0, ar), ar, self.beta) if ar > 0 else 0.0
            out[i] = k * np.where(x < xa, left, left_all + mid + right)
        return out

    def _field(self, x, basis, linear):
        x, left, right = self._parts(x)
        (xa, xb), (al, ar) = self.footprint, self.overhangs
        out = np.empty((2,) + x.shape)
        for i, c in enumerate(self._unit):
            y = linear(x, c)
            if al > 0 and left.any():
                y = np.where(left, c[2:6] @ basis(np.clip(xa - x, 0, al), al), y)
            if ar > 0 and right.any():
                y = np.where(right, c[6:10] @ basis(np.clip(x - xb, 0, ar), ar), y)
            out[i] = y
        return out

    def traction(self, x, P, Q) -> np.ndarray:
        """``sigma_n`` at ``x`` (shape (k,)) under the loads ``P``, ``Q`` per unit depth (broadcast, shape (...));
        returns shape (..., k), stress."""
        g = self.influence(np.atleast_1d(x))
        return np.asarray(P, float)[..., None] * g[0] + np.asarray(Q, float)[..., None] * g[1]

    def footprint_motion(self) -> np.ndarray:
        """Footprint displacement ``y0`` and rotation ``theta`` per unit ``P`` (column 0) and ``Q`` (column 1),
        shape (2, 2)."""
        if self.rigid:
            return np.zeros((2, 2))
        return self._unit[:, :2].T

    def rotational_stiffness(self) -> float:
        """``Q / theta`` of the footprint under a moment alone, per unit depth (force x length / rad): the interface's
        rotational spring at the strip's tip (``k_n w^3 / 12`` for the rigid pad)."""
        if self.rigid:
            return self.k_n * self.width ** 3 / 12.0
        return 1.0 / self._unit[1, 1]


def _rigid_influence(x, w):
    return np.stack([np.full(np.shape(x), 1.0 / w), 12.0 * np.asarray(x, float) / w ** 3])


def _rigid_cumulative(x, w):
    return np.stack([(x + w / 2) / w, 6.0 * (x ** 2 - w ** 2 / 4) / w ** 3])


@dataclass(frozen=True)
class WinklerPad(_Layer):
    """A Timoshenko pad on a Winkler layer, bonded to the strip over its footprint (module docstring).

    Parameters
    ----------
    width : ``w``, length, > 0; the pad spans ``[-w/2, w/2]``
    thickness : ``t_p``, length, > 0
    modulus : Young's modulus of the pad ``E``, stress, > 0 (``inf``: the rigid pad); plane stress, ``D = E t_p^3/12``
    k_n : normal stiffness of the interface per unit area, stress / length, > 0
    footprint : ``(x_a, x_b)`` with ``-w/2 <= x_a < x_b <= w/2``, length
    joint : ``k_j``, stiffness per unit area of the strip's end between its plane section and the pad's top,
        stress / length, > 0; ``inf`` bonds the plane section to the pad (a rigid footprint)
    poisson : Poisson's ratio of the pad, in (-1, 0.5]; the shear stiffness is ``(5/6) G t_p``
    shear : False for an Euler–Bernoulli pad (no shear strain)
    bonded_top : True: over the footprint the pad bends about its top face (``4 D``); False: about its mid-plane
    elements : finite elements across the pad, >= 16
    """

    width: float
    thickness: float
    modulus: float
    k_n: float
    footprint: tuple = (0.0, 0.0)
    joint: float = math.inf
    poisson: float = 0.3
    shear: bool = True
    bonded_top: bool = True
    elements: int = 2000
    _nodes: np.ndarray = field(init=False, repr=False, compare=False)
    _unit: np.ndarray = field(init=False, repr=False, compare=False)
    _theta: float = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        w = self._check_layer()
        _validate.positive("joint", self.joint, allow_inf=True)
        _validate.number("poisson", self.poisson, -1.0, 0.5, lo_open=True)
        _validate.flag("shear", self.shear)
        _validate.flag("bonded_top", self.bonded_top)
        _validate.count("elements", self.elements, 16)
        object.__setattr__(self, "footprint", _footprint(self.footprint, w))
        x = self._mesh()
        object.__setattr__(self, "_nodes", x)
        unit, theta = (np.zeros((2, x.size)), 0.0) if self.rigid else self._solve(x)
        object.__setattr__(self, "_unit", unit)
        object.__setattr__(self, "_theta", theta)

    def _mesh(self) -> np.ndarray:
        """Nodes across the pad, uniform, with the footprint's ends among them."""
        w, (xa, xb) = self.width, self.footprint
        n = self.elements
        parts = [(-w / 2, xa), (xa, xb), (xb, w / 2)]
        lengths = np.array([b - a for a, b in parts])
        counts = np.where(lengths > 0, np.maximum(np.round(n * lengths / w).astype(int), 2), 0)
        pieces = [np.linspace(a, b, k + 1)[:-1] for (a, b), k in zip(parts, counts) if k > 0]
        return np.append(np.concatenate(pieces), w / 2)

    def _solve(self, x):
        """Deflection at the nodes per unit ``P`` and per unit ``Q`` (shape (2, n)) and the plane section's rotation
        per unit ``Q`` (the interface's rotational compliance at the tip)."""
        import scipy.sparse as sp
        import scipy.sparse.linalg as sla

        n = x.size
        h = np.diff(x)
        xm = 0.5 * (x[1:] + x[:-1])
        xa, xb = self.footprint
        inside = (xm > xa) & (xm < xb)
        D = np.where(inside & self.bonded_top, 4.0, 1.0) * self.bending_stiffness
        G = self.modulus / (2.0 * (1.0 + self.poisson))
        S = (5.0 / 6.0) * G * self.thickness if self.shear else _STIFF_SHEAR * D.max() * self.beta ** 2
        # unknowns: (y_i, psi_i) per node, then the plane section's (y0, theta); element dofs (y0, psi0, y1, psi1)
        e = np.arange(n - 1)
        dofs = np.stack([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], axis=1)
        kb = np.zeros((n - 1, 4, 4))
        kb[:, 1, 1] = kb[:, 3, 3] = D / h
        kb[:, 1, 3] = kb[:, 3, 1] = -D / h
        bs = np.stack([-1.0 / h, -0.5 * np.ones_like(h), 1.0 / h, -0.5 * np.ones_like(h)], axis=1)  # y' - psi
        ke = kb + (S * h)[:, None, None] * bs[:, :, None] * bs[:, None, :]
        # the foundation: consistent mass of the linear y
        m = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
        idx_y = [0, 2]
        for a in range(2):
            for b in range(2):
                ke[:, idx_y[a], idx_y[b]] += self.k_n * h * m[a, b]
        rows = [np.repeat(dofs, 4, axis=1).ravel()]
        cols = [np.tile(dofs, (1, 4)).ravel()]
        vals = [ke.ravel()]
        N = 2 * n + 2
        body = np.array([2 * n, 2 * n + 1])
        F = np.zeros((N, 2))
        F[body[0], 0] = 1.0
        F[body[1], 1] = 1.0
        if math.isinf(self.joint):
            # the plane section bonded to the footprint: there y_i = y0 + theta x_i and psi_i = theta, exactly
            on = (x >= xa - 1e-12 * self.width) & (x <= xb + 1e-12 * self.width)
            free = np.flatnonzero(~np.repeat(on, 2))
            m = free.size
            k_on = np.flatnonzero(on)
            tr_rows = np.concatenate([free, 2 * k_on, 2 * k_on, 2 * k_on + 1, body])
            tr_cols = np.concatenate([np.arange(m), np.full(k_on.size, m), np.full(k_on.size, m + 1),
                                      np.full(k_on.size, m + 1), [m, m + 1]])
            tr_vals = np.concatenate([np.ones(m), np.ones(k_on.size), x[k_on], np.ones(k_on.size), [1.0, 1.0]])
            T = sp.csc_matrix((tr_vals, (tr_rows, tr_cols)), shape=(N, m + 2))
            K = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(N, N))
            ur = sla.splu((T.T @ K @ T).tocsc()).solve(T.T @ F)
            u = T @ ur
            return u[0:2 * n:2].T, float(u[body[1], 1])
        # the joint layer on the footprint elements: k_j (y - y0 - theta x), two-point Gauss
        kj = self.joint
        g = np.array([0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0)])
        ei = np.flatnonzero(inside)
        for t in g:
            wq = 0.5 * h[ei]
            xq = x[ei] + t * h[ei]
            B = np.stack([1.0 - t + 0 * xq, t + 0 * xq, -np.ones_like(xq), -xq], axis=1)  # (y_a, y_b, y0, theta)
            d = np.stack([2 * ei, 2 * ei + 2, np.full(ei.size, body[0]), np.full(ei.size, body[1])], axis=1)
            kk = (kj * wq)[:, None, None] * B[:, :, None] * B[:, None, :]
            rows.append(np.repeat(d, 4, axis=1).ravel())
            cols.append(np.tile(d, (1, 4)).ravel())
            vals.append(kk.ravel())
        K = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(N, N))
        u = sla.splu(K).solve(F)
        return u[0:2 * n:2].T, float(u[body[1], 1])

    def influence(self, x) -> np.ndarray:
        """Normal traction per unit ``P`` and per unit ``Q`` at ``x`` on the pad, shape (2,) + shape of x."""
        x, w = self._on_pad(x), self.width
        if self.rigid:
            return _rigid_influence(x, w)
        return self.k_n * np.stack([np.interp(x, self._nodes, u) for u in self._unit])

    def cumulative(self, x) -> np.ndarray:
        """``int_{-w/2}^x g dx`` of both influence functions (exact for the piecewise-linear traction)."""
        x = np.clip(np.asarray(x, dtype=float), -self.width / 2, self.width / 2)
        if self.rigid:
            return _rigid_cumulative(x, self.width)
        xn = self._nodes
        k = np.clip(np.searchsorted(xn, x, side="right") - 1, 0, xn.size - 2)
        h = xn[k + 1] - xn[k]
        t = (x - xn[k]) / h
        out = []
        for u in self._unit:
            before = np.concatenate([[0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(xn))])
            out.append(before[k] + h * (u[k] * (t - 0.5 * t * t) + u[k + 1] * 0.5 * t * t))
        return self.k_n * np.stack(out)

    def traction(self, x, P, Q) -> np.ndarray:
        """``sigma_n`` at ``x`` (shape (k,)) under the loads ``P``, ``Q`` per unit depth (shape (...)): (..., k)."""
        g = self.influence(np.atleast_1d(x))
        return np.asarray(P, float)[..., None] * g[0] + np.asarray(Q, float)[..., None] * g[1]

    def rotational_stiffness(self) -> float:
        """``Q / theta`` of the strip's plane section under a moment alone, per unit depth (force x length / rad):
        the interface, the pad and the joint in series at the strip's tip (``k_n w^3 / 12`` for the rigid pad)."""
        if self.rigid:
            return self.k_n * self.width ** 3 / 12.0
        return 1.0 / self._theta


@dataclass(frozen=True)
class PadCriterion:
    """The detachment criterion of a :class:`WinklerPad` in the reduced models' dimensionless loads.

    Parameters
    ----------
    pad : WinklerPad or HetenyiPad
    lam : ``L0 / w`` > 0
    lever : ``t_p / L0`` >= 0: the tangential load's lever arm from the strip's tip to the pad's underside (the
        pad's moment is ``m_c - lever f_t``); 0 takes moments about the tip
    measure : "averaged" (the largest mean over a window of ``ell``) or "peak"
    ell : averaging window, length, in (0, w]; None: ``w / 20``
    windows : window positions (or points, for "peak") sampled across the pad, >= 16

    Calling it with ``(f_t, f_n, m_c)`` (broadcast) gives the criterion: the pad lets go where it reaches 1.
    """

    pad: object
    lam: float
    lever: float = 0.0
    measure: str = "averaged"
    ell: float | None = None
    windows: int = 401
    _forms: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if not isinstance(self.pad, (WinklerPad, HetenyiPad)):
            raise _validate.expected("pad", "a WinklerPad or a HetenyiPad", type(self.pad).__name__)
        _validate.positive("lam", self.lam)
        _validate.number("lever", self.lever, 0.0)
        _validate.one_of("measure", self.measure, PAD_MEASURES)
        w = self.pad.width
        if self.ell is not None:
            _validate.number("ell", self.ell, 0.0, w, lo_open=True)
        _validate.count("windows", self.windows, 16)
        object.__setattr__(self, "_forms", self._hull())

    @property
    def window(self) -> float:
        return self.pad.width / 20.0 if self.ell is None else float(self.ell)

    def means(self):
        """Positions ``x`` (window starts, or points for "peak") and the dimensionless traction per unit ``f_n``
        and per unit ``m`` there: ``(x (k,), A (2, k))``, ``sigma / sigma_ad = f_n A_F + m A_M``."""
        pad, w = self.pad, self.pad.width
        if self.measure == "peak":
            x = np.unique(np.concatenate([np.linspace(-w / 2, w / 2, self.windows), pad.footprint]))
            g = pad.influence(x)
        else:
            ell = self.window
            x = np.linspace(-w / 2, w / 2 - ell, self.windows)
            g = (pad.cumulative(x + ell) - pad.cumulative(x)) / ell
        # P = f_n sigma_ad w, Q = -m L0 sigma_ad w (m > 0 lifts the proximal edge, x < 0)
        return x, np.stack([w * g[0], -self.lam * w * w * g[1]])

    def _hull(self) -> np.ndarray:
        """The linear forms that can be the largest: vertices of the convex hull of the points ``A[:, k]``."""
        _, A = self.means()
        pts = A.T
        keep = {int(np.argmin(pts[:, 0])), int(np.argmax(pts[:, 0])), int(np.argmin(pts[:, 1])),
                int(np.argmax(pts[:, 1])), int(np.argmax(pts.sum(1))), int(np.argmin(pts.sum(1))),
                int(np.argmax(pts[:, 0] - pts[:, 1])), int(np.argmin(pts[:, 0] - pts[:, 1]))}
        try:
            from scipy.spatial import ConvexHull, QhullError

            try:
                keep |= set(ConvexHull(pts).vertices.tolist())
            except QhullError:  # collinear (the rigid pad): the extremes above are the hull
                pass
        except ImportError:  # pragma: no cover - scipy is a dependency
            keep = set(range(pts.shape[0]))
        return pts[sorted(keep)]

    def __call__(self, f_t, f_n, m_c) -> np.ndarray:
        f_t, f_n, m_c = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (f_t, f_n, m_c)))
        m = m_c - self.lever * f_t
        A = self._forms
        return np.max(f_n[..., None] * A[:, 0] + m[..., None] * A[:, 1], axis=-1)


@dataclass(frozen=True)
class InfluenceCriterion:
    """The detachment criterion of a pad whose traction is linear in the three junction loads (the 2-D level's own
    influence functions, :func:`fem.continuum.influence.linear_pad`, through :mod:`calibration.pad`).

    Parameters
    ----------
    means : (3, k) the measure's values per unit ``f_t``, ``f_n`` and ``m_c`` (dimensionless: the window means of
        ``sigma_n / sigma_ad`` of the averaged measure, or the sampled trace of the peak measure), ``k >= 1``, in the
        order of the windows across the pad
    tol : in [0, 1), the criterion's largest error allowed for fewer forms, relative to ``max |A| |q|`` (``q`` the
        junction loads); 0 keeps every vertex of the hull (exact)

    Calling it with ``(f_t, f_n, m_c)`` (broadcast) gives the largest of the linear forms
    ``f_t A_t + f_n A_n + m_c A_m``: the pad lets go where it reaches 1. Only the vertices of the convex hull of the
    ``k`` points can be the largest (a linear form's maximum over a finite set is attained at a vertex of its hull).
    Of those, a form ``A_k`` between two kept neighbours ``A_i``, ``A_j`` (in window order) is dropped while its
    distance ``e`` to the segment ``A_i A_j`` is at most ``tol max |A|`` (Douglas–Peucker): for any ``q``,
    ``q . A_k - max(q . A_i, q . A_j) <= |q| e``, so the criterion is low by at most that. At the default 1e-5 about
    130 of 430 windows of the default strip are kept; the 2-D level's own root tolerance is 1e-4.
    """

    means: np.ndarray
    tol: float = 1e-5
    _forms: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        A = np.asarray(self.means, dtype=float)
        if A.ndim != 2 or A.shape[0] != 3 or A.shape[1] < 1 or not np.all(np.isfinite(A)):
            raise _validate.expected("means", "finite values of shape (3, k >= 1)", np.shape(self.means))
        tol = _validate.number("tol", self.tol, 0.0, 1.0, hi_open=True)
        object.__setattr__(self, "means", A)
        pts = _hull_vertices(A.T)
        if tol > 0 and pts.shape[0] > 2:
            pts = pts[_decimated(pts, tol * np.abs(A).max())]
        object.__setattr__(self, "_forms", np.ascontiguousarray(pts.T))

    @property
    def forms(self) -> np.ndarray:
        """The linear forms kept, shape (m, 3)."""
        return self._forms.T

    def __call__(self, f_t, f_n, m_c) -> np.ndarray:
        q = np.stack(np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (f_t, f_n, m_c))), axis=-1)
        return np.max(q @ self._forms, axis=-1)

    def as_dict(self) -> dict:
        """JSON-ready: ``means``, ``tol`` and the kept ``forms`` (m, 3) (:meth:`from_dict` reads them back)."""
        return {"means": self.means.tolist(), "tol": self.tol, "forms": self.forms.tolist()}

    @classmethod
    def from_dict(cls, d: dict) -> "InfluenceCriterion":
        """The criterion of :meth:`as_dict` with its kept forms as stored: no hull is computed (``scipy.spatial``
        stays unimported), so it is the same criterion to the last bit. Every stored form must be a column of
        ``means`` (a document whose forms belong to other means is refused in one line)."""
        means, forms = (np.asarray(d[k], dtype=float) for k in ("means", "forms"))
        if means.ndim != 2 or means.shape[0] != 3 or means.shape[1] < 1 or not np.all(np.isfinite(means)):
            raise _validate.expected("means", "finite values of shape (3, k >= 1)", means.shape)
        tol = _validate.number("tol", d["tol"], 0.0, 1.0, hi_open=True)
        if forms.ndim != 2 or forms.shape[1] != 3 or not 1 <= forms.shape[0] <= means.shape[1]:
            raise _validate.expected("forms", f"shape (m, 3), 1 <= m <= {means.shape[1]}", forms.shape)
        if not np.all((forms[:, None, :] == means.T[None, :, :]).all(axis=2).any(axis=1)):
            raise _validate.expected("forms", "columns of means (the forms kept of these windows)", "other forms")
        out = object.__new__(cls)
        object.__setattr__(out, "means", means)
        object.__setattr__(out, "tol", tol)
        object.__setattr__(out, "_forms", np.ascontiguousarray(forms.T))
        return out


def _hull_vertices(pts: np.ndarray) -> np.ndarray:
    """The rows of ``pts`` (k, d) at the vertices of their convex hull, in their order (all of them where the hull is
    degenerate)."""
    if pts.shape[0] <= pts.shape[1] + 1:
        return pts.copy()
    from scipy.spatial import ConvexHull, QhullError

    try:
        return pts[np.sort(ConvexHull(pts).vertices)]
    except QhullError:  # flat (e.g. a rigid pad): every point kept, still exact
        return pts.copy()


def _decimated(pts: np.ndarray, eps: float) -> np.ndarray:
    """Douglas–Peucker on the polyline ``pts`` (k, d): a mask keeping the ends and every point farther than ``eps``
    from the segment between its kept neighbours."""
    keep = np.zeros(pts.shape[0], bool)
    keep[0] = keep[-1] = True
    stack = [(0, pts.shape[0] - 1)]
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        a, d = pts[i], pts[j] - pts[i]
        inner = pts[i + 1:j] - a
        L2 = float(d @ d)
        t = np.clip(inner @ d / L2, 0.0, 1.0) if L2 > 0 else np.zeros(j - i - 1)
        dist = np.linalg.norm(inner - t[:, None] * d, axis=1)
        k = int(np.argmax(dist))
        if dist[k] > eps:
            keep[i + 1 + k] = True
            stack += [(i, i + 1 + k), (i + 1 + k, j)]
    return keep
