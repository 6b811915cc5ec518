"""Cohesive interface between the pad's underside and the rigid surface, and its traction.

The spatula array under the pad is a bed of independent linear springs (a Winkler layer):
normal stiffness ``k_n`` and shear stiffness ``k_s`` per unit area (stress per length). With the
pad-bottom displacement ``u = (u_x, u_y)`` (small: ``sigma_ad / k_n``, some tens of nm) the
traction the surface exerts on the pad is ``-(k_s u_x, k_n u_y)``; the **adhesive normal stress**,
positive in tension (the pad pulled off the surface), is

    sigma_n(x) = k_n u_y(x).

It is a facet form on the pad-bottom facets, assembled once with ``skfem.FacetBasis``.

Detachment measures (see ``docs/detachment.md``): the biquadratic displacement has a
quadratic trace along the pad, so ``sigma_n(x)`` is known exactly between the nodes.

* ``"peak"``: the maximum of ``sigma_n(x)`` over the pad. For a stiff interface the traction
  concentrates at the pad edges in a layer of width about ``E / k_n``; once the mesh resolves it
  the peak converges, but as ``k_n -> inf`` it grows without bound (the bonded-punch singularity).
* ``"averaged"`` (default): the maximum over the pad of the mean of ``sigma_n`` over a window of
  length ``ell`` (default ``w / 20``, the spatula spacing: a seta carries 100–1000 spatulae,
  i.e. some 10–30 across the pad width, thesis Sec. 2.3). Below that length the continuum
  interface has no physical meaning, and the averaged peak converges under mesh refinement for any
  ``k_n``, including a very stiff one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Interface:
    """Linear cohesive layer (spatula array) under the pad.

    Parameters
    ----------
    k_n : float
        Normal stiffness per unit area (stress / length; default 50 MPa/µm).
    k_s : float
        Shear stiffness per unit area (stress / length; default 20 MPa/µm).

    Notes
    -----
    Default: a bed of spatula stalks of length ``l_s`` ~ 3 µm (thesis Sec. 2.3: 2–5 µm) of
    β-keratin, ``E`` = 1.6 GPa, covering an area fraction ``phi`` ~ 0.1 of the pad acts as
    ``k_n = phi E / l_s`` ~ 53 MPa/µm, rounded to 50; ``k_s = k_n / (2 (1 + nu))`` with nu = 0.3
    (stalks sheared as a continuum; their bending would make ``k_s`` lower still). At the
    adhesive stress ``sigma_ad`` = 2 MPa the layer opens by 40 nm. The interface is compliant
    through the thickness: ``1 / k_n`` = 2e-2 µm/MPa is 29 times the pad's own normal compliance
    ``t_p / E`` = 1.1 µm / 1600 MPa = 6.9e-4 µm/MPa. It is *not* compliant compared with the pad's
    bending: the pad's bending length on the layer, ``(E t_p^3 / (3 k_n))^(1/4)`` = 1.9 µm, is a sixth of
    the pad width, so a thin pad does not stay flat and the traction departs from Eq. 2's linear law
    around the strip's attachment. That departure is what this model quantifies, and it depends on the
    assumed ``t_p`` and ``k_n``.
    """

    k_n: float = 50.0
    k_s: float = 20.0

    def __post_init__(self):
        for name in ("k_n", "k_s"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"Interface: {name} = {value!r}, allowed > 0 (finite)")


def interface_matrix(mesh, interface: Interface, depth: float):
    """Stiffness of the spring layer on the vector dofs (order ``2 node + component``).

    Returns
    -------
    scipy.sparse.csr_matrix, shape (2 N, 2 N)
        ``b int_pad [k_s v_x u_x + k_n v_y u_y] dx`` over the pad-bottom facets.
    """
    import scipy.sparse as sp
    from skfem import BilinearForm, ElementQuad2, FacetBasis

    fb = FacetBasis(mesh, ElementQuad2(), facets="pad_bottom", intorder=4)
    mass = BilinearForm(lambda u, v, w: u * v).assemble(fb)
    return (sp.kron(mass, sp.diags([interface.k_s, interface.k_n]), format="csr") * depth).tocsr()


@dataclass(frozen=True, eq=False)
class PadTrace:
    """The pad-bottom nodes in order of x: vertices and edge midpoints alternate.

    Attributes
    ----------
    nodes : ndarray of int, shape (2 n_edges + 1,)
        Scalar dof indices along the pad bottom, sorted by x.
    x : ndarray, shape (2 n_edges + 1,)
        Their x coordinates (length unit).
    """

    nodes: np.ndarray
    x: np.ndarray

    @classmethod
    def from_basis(cls, basis) -> "PadTrace":
        nodes = np.unique(basis.get_dofs("pad_bottom").flatten())
        x = basis.doflocs[0, nodes]
        order = np.argsort(x)
        if nodes.size % 2 != 1:
            raise ValueError("pad trace: expected an odd number of Q2 nodes on the pad bottom")
        return cls(nodes=nodes[order], x=x[order])

    @property
    def edges(self) -> np.ndarray:
        """Node positions (in ``x``) of each edge: start, midpoint, end; shape (n_edges, 3)."""
        k = np.arange(0, self.x.size - 1, 2)
        return np.stack([k, k + 1, k + 2], axis=1)

    def sample(self, values: np.ndarray, per_edge: int = 8):
        """The quadratic trace of nodal ``values`` (shape (n_nodes,)) at ``per_edge`` points per edge.

        Returns ``(x, v)``, each of shape (n_edges * per_edge + 1,).
        """
        e = self.edges
        xi = np.linspace(0.0, 1.0, per_edge + 1)[:-1]
        N = np.stack([(1 - xi) * (1 - 2 * xi), 4 * xi * (1 - xi), xi * (2 * xi - 1)])
        xs = self.x[e[:, 0], None] + xi[None, :] * (self.x[e[:, 2]] - self.x[e[:, 0]])[:, None]
        vs = np.einsum("kq,ek->eq", N, values[e])
        return np.append(xs.ravel(), self.x[-1]), np.append(vs.ravel(), values[-1])

    def cumulative(self, values: np.ndarray, x_query: np.ndarray) -> np.ndarray:
        """Exact ``int_{x_0}^{x} v dx`` of the quadratic trace at the points ``x_query``."""
        e = self.edges
        x0, x2 = self.x[e[:, 0]], self.x[e[:, 2]]
        dx = x2 - x0
        edge_int = dx * (values[e[:, 0]] + 4 * values[e[:, 1]] + values[e[:, 2]]) / 6.0  # Simpson, exact
        before = np.concatenate([[0.0], np.cumsum(edge_int)])
        xq = np.clip(np.asarray(x_query, dtype=float), self.x[0], self.x[-1])
        k = np.clip(np.searchsorted(x2, xq, side="left"), 0, e.shape[0] - 1)
        xi = (xq - x0[k]) / dx[k]
        # antiderivatives of the quadratic Lagrange functions on [0, xi]
        I0 = xi - 1.5 * xi**2 + 2.0 / 3.0 * xi**3
        I1 = 2.0 * xi**2 - 4.0 / 3.0 * xi**3
        I2 = 2.0 / 3.0 * xi**3 - 0.5 * xi**2
        v = values[e[k]]
        return before[k] + dx[k] * (I0 * v[:, 0] + I1 * v[:, 1] + I2 * v[:, 2])

    def resultants(self, values: np.ndarray):
        """Force ``int v dx`` and moment ``int x v dx`` about ``x = 0`` (per unit depth), exact."""
        e = self.edges
        x = self.x[e]
        v = values[e]
        dx = x[:, 2] - x[:, 0]
        force = np.sum(dx * (v[:, 0] + 4 * v[:, 1] + v[:, 2]) / 6.0)
        moment = np.sum(dx * (x[:, 0] * v[:, 0] + 4 * x[:, 1] * v[:, 1] + x[:, 2] * v[:, 2]) / 6.0)
        return float(force), float(moment)


def peak(trace: PadTrace, sigma_n: np.ndarray) -> float:
    """Maximum of the quadratic normal-traction trace over the pad (stress unit)."""
    return float(np.max(trace.sample(sigma_n, per_edge=16)[1]))


def window_starts(trace: PadTrace, length: float, n: int) -> np.ndarray:
    """Left ends of the windows of ``length`` the averaged measure looks at: ``n`` evenly spaced and every node
    that starts one, ascending (length unit)."""
    x0, x1 = trace.x[0], trace.x[-1]
    if not 0 < length <= x1 - x0:
        raise ValueError(f"averaging length = {length!r}, allowed in (0, pad width = {x1 - x0:g}]")
    return np.unique(np.concatenate([np.linspace(x0, x1 - length, n), trace.x[(trace.x <= x1 - length)]]))


def window_means(trace: PadTrace, values: np.ndarray, starts: np.ndarray, length: float) -> np.ndarray:
    """Means of the nodal ``values`` over the windows ``[starts, starts + length]`` (exact for the trace's
    piecewise-linear interpolant), one per start."""
    return (trace.cumulative(values, starts + length) - trace.cumulative(values, starts)) / length


def window_peak(trace: PadTrace, sigma_n: np.ndarray, length: float, n: int = 400) -> float:
    """Maximum over the pad of the mean normal traction over a window of ``length`` (stress unit)."""
    return float(np.max(window_means(trace, sigma_n, window_starts(trace, length, n), length)))


def measure_with_gradient(trace: PadTrace, sigma_n: np.ndarray, dsigma: np.ndarray, measure: str,
                          length: float, n: int = 400):
    """A detachment measure and its derivatives along given traction rates.

    Parameters
    ----------
    trace : PadTrace
    sigma_n : ndarray, shape (n_nodes,)
        Nodal normal traction.
    dsigma : ndarray, shape (k, n_nodes)
        Rates of the nodal traction (e.g. per unit load along ``k`` directions).
    measure : {"averaged", "peak"}
    length : float
        Window of the ``"averaged"`` measure.

    Returns
    -------
    value : float
        As :func:`window_peak` or :func:`peak`.
    gradient : ndarray, shape (k,)
        The rate of the measure: the rate of the mean (or value) at the window (or point) where
        the maximum is attained (exact wherever that place does not jump).
    """
    dsigma = np.atleast_2d(dsigma)
    if measure == "averaged":
        starts = window_starts(trace, length, n)
        means = window_means(trace, sigma_n, starts, length)
        k = int(np.argmax(means))
        at = starts[k:k + 1]
        grad = np.array([window_means(trace, d, at, length)[0] for d in dsigma])
        return float(means[k]), grad
    values = trace.sample(sigma_n, per_edge=16)[1]
    k = int(np.argmax(values))
    return float(values[k]), np.array([trace.sample(d, per_edge=16)[1][k] for d in dsigma])
