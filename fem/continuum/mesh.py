"""Structured quadrilateral mesh of a seta strip with a flat pad block at its tip.

The strip is the region within ``h(s)/2`` of the centreline, meshed along offset curves
``X(s, eta) = c(s) + eta h(s)/2 n(s)`` (``n`` the left normal, ``eta`` in [-1, 1]). Each offset
curve runs from the root section (``s = 0``, perpendicular to the centreline) down to where it
meets the plane ``y = 0`` through the tip, so the strip ends on a horizontal cut whose vertices
are shared with the top of the pad, a rectangle ``[-w/2, w/2] x [-t_p, 0]``: the mesh is
conforming without ties. The offset curves are extended past the tip along the tip tangent when
they must go further to reach ``y = 0``. The rigid surface is the pad's underside ``y = -t_p``.

The geometry is mapped bilinearly (``MeshQuad1``); the displacement field is biquadratic
(``ElementQuad2``) on it, which does not lock in bending with two or more elements through the
thickness (see ``tests/test_continuum_model.py``).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np


@dataclass(frozen=True)
class MeshSpec:
    """Resolution of the seta + pad mesh.

    The default (60 x 6 strip, 6 pad layers, radical grading 2) puts the detachment load within
    about 1 % of its mesh limit (0.68 % at most over a 48-ray region against a mesh twice as fine, 0.71 %
    Richardson-extrapolated;
    ``docs/detachment.md``).

    Parameters
    ----------
    n_along : int
        Elements along the strip, >= 4.
    n_across : int
        Elements through the strip thickness, >= 1.
    n_pad : int
        Element layers through the pad thickness, >= 1.
    corner_grading : float
        Exponent ``beta`` in [1, 4] of the radical grading ``(i/n)^beta`` toward the two
        re-entrant corners where the strip joins the pad (along the strip's last quarter,
        through the pad thickness toward its top, and along the pad toward the joint and toward
        its edges); 1 is
        uniform; also through the strip thickness toward both faces. Those corners are stress singularities (exponent about 0.5) that otherwise
        limit the convergence of the detachment load to first order in the element size.
    """

    n_along: int = 60
    n_across: int = 6
    n_pad: int = 6
    corner_grading: float = 2.0

    def __post_init__(self):
        for name, value, low in (("n_along", self.n_along, 4), ("n_across", self.n_across, 1),
                                 ("n_pad", self.n_pad, 1)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ValueError(f"MeshSpec: {name} = {value!r}, allowed an integer >= {low}")
        if not 1 <= self.corner_grading <= 4:
            raise ValueError(f"MeshSpec: corner_grading = {self.corner_grading!r}, allowed in [1, 4]")

    def refined(self, factor: int = 2) -> "MeshSpec":
        """The same mesh with every element count multiplied by ``factor``."""
        return replace(self, n_along=self.n_along * factor, n_across=self.n_across * factor,
                       n_pad=self.n_pad * factor)


@dataclass(frozen=True, eq=False)
class SetaMesh:
    """The mesh and the geometric data the continuum model needs.

    Attributes
    ----------
    mesh : skfem.MeshQuad1
        Vertices ``p`` (2, n_vertices), elements ``t`` (4, n_elements); named boundaries
        ``"root"`` and ``"pad_bottom"``.
    modulus : ndarray, shape (n_elements,)
        Young's modulus of each element (stress unit).
    poisson : float
        Poisson's ratio (one value for the whole body).
    depth : ndarray, shape (n_elements,)
        Plane-stress depth ``b`` of each element (length unit).
    pad_depth : float
        Depth of the pad (length unit), the ``b`` of ``f = F / (sigma_ad w b)``.
    root_centre : ndarray, shape (2,)
        Centreline point at the root, the reference point of the rigid root.
    pad_width, pad_thickness : float
        ``w`` and ``t_p`` (length unit); the pad's underside is ``y = -t_p``, ``x`` in ``[-w/2, w/2]``.
    in_pad : ndarray of bool, shape (n_elements,)
        True for the pad's elements.
    """

    mesh: object
    modulus: np.ndarray
    poisson: float
    depth: np.ndarray
    pad_depth: float
    root_centre: np.ndarray
    pad_width: float
    pad_thickness: float
    in_pad: np.ndarray = field(repr=False)


def _offset_point(seta, s, eta):
    """Point ``c(s) + eta h(s)/2 n(s)`` with the centreline extended straight past the tip; (2, n)."""
    s = np.atleast_1d(np.asarray(s, dtype=float))
    L = float(seta.length)
    inside = np.minimum(s, L)
    c = np.asarray(seta.position(inside), dtype=float).reshape(2, -1)
    psi = np.asarray(seta.tangent_angle(inside), dtype=float).reshape(-1)
    h = np.asarray(seta.thickness(inside), dtype=float).reshape(-1)
    beyond = np.maximum(s - L, 0.0)
    psi_tip = float(np.asarray(seta.tangent_angle(L)).reshape(-1)[0])
    c = c + beyond * np.array([[np.cos(psi_tip)], [np.sin(psi_tip)]])
    normal = np.vstack([-np.sin(psi), np.cos(psi)])
    return c + 0.5 * eta * h * normal


def _end_parameter(seta, eta):
    """Arc-length parameter where the offset curve ``eta`` crosses ``y = 0`` (the tip plane)."""
    from scipy.optimize import brentq

    L = float(seta.length)
    psi_tip = float(np.asarray(seta.tangent_angle(L)).reshape(-1)[0])
    h_tip = float(np.asarray(seta.thickness(L)).reshape(-1)[0])
    if -np.sin(psi_tip) < np.sin(np.radians(10.0)):
        raise ValueError(
            f"seta: tip tangent angle = {np.degrees(psi_tip):.1f} deg; the strip must meet the "
            "surface at more than 10 deg (tangent pointing down toward the pad)")
    reach = 2.0 * h_tip / -np.sin(psi_tip)
    y = lambda s: _offset_point(seta, s, eta)[1, 0]
    lo, hi = max(0.0, L - reach), L + reach
    if not (y(lo) > 0 > y(hi)):
        raise ValueError(f"seta: offset line eta = {eta} does not cross the tip plane near the tip")
    return brentq(y, lo, hi, xtol=1e-12 * L)


def _graded(a, b, n, power, toward):
    """``n + 1`` points from ``a`` to ``b`` crowded toward the end ``toward`` (``"a"`` or ``"b"``)
    by the power law ``|x - x_end| ~ (i / n)^power`` (radical grading; 1 is uniform)."""
    x = np.linspace(0.0, 1.0, n + 1) ** power
    return a + (b - a) * x if toward == "a" else b - (b - a) * x[::-1]


def _depth_at(seta, s):
    """Out-of-plane depth along the strip: ``area / thickness`` (a rectangle), else ``seta.depth``."""
    s = np.asarray(s, dtype=float)
    if hasattr(seta, "area"):
        return np.asarray(seta.area(s), dtype=float).reshape(s.shape) / np.asarray(
            seta.thickness(s), dtype=float).reshape(s.shape)
    return np.full(s.shape, float(seta.depth))


def _graded_both(a, b, n, power):
    """``n + 1`` points from ``a`` to ``b`` crowded toward both ends by radical grading."""
    xi = np.linspace(-1.0, 1.0, n + 1)
    eta = np.sign(xi) * (1.0 - (1.0 - np.abs(xi)) ** power)
    return a + 0.5 * (b - a) * (eta + 1.0)


def seta_mesh(seta, pad_width: float, pad_thickness: float, spec: MeshSpec = MeshSpec(),
              pad_modulus: float | None = None, pad_depth: float | None = None) -> SetaMesh:
    """Mesh a seta strip and its pad.

    Parameters
    ----------
    seta : object
        Anything with ``length``, ``position(s) -> (2, n)``, ``tangent_angle(s)``,
        ``thickness(s)`` and ``depth``; ``modulus_at(s)`` (or ``modulus``) and ``poisson``
        give the material (e.g. ``fem.Seta`` with a rectangle section, or :class:`ArcStrip`).
    pad_width : float
        Pad width ``w`` (length unit); must exceed the strip's footprint on the tip plane.
    pad_thickness : float
        Pad thickness ``t_p`` (length unit), > 0.
    spec : MeshSpec
        Resolution.
    pad_modulus : float, optional
        Young's modulus of the pad; default the strip's modulus at the tip.
    pad_depth : float, optional
        Depth of the pad; default the strip's depth at the tip.

    Returns
    -------
    SetaMesh
    """
    from skfem import MeshQuad1

    if not (np.isfinite(pad_width) and pad_width > 0):
        raise ValueError(f"pad_width = {pad_width!r}, allowed > 0")
    if not (np.isfinite(pad_thickness) and pad_thickness > 0):
        raise ValueError(f"pad_thickness = {pad_thickness!r}, allowed > 0")
    L = float(seta.length)
    xi = np.linspace(-1.0, 1.0, spec.n_across + 1)
    # radical grading toward both faces, whose ends are the re-entrant corners at the pad
    etas = np.sign(xi) * (1.0 - (1.0 - np.abs(xi)) ** spec.corner_grading)
    s_end = np.array([_end_parameter(seta, e) for e in etas])
    g = spec.corner_grading
    n_end = max(1, spec.n_along // 4)
    frac = np.concatenate([np.linspace(0.0, 0.75, spec.n_along - n_end + 1)[:-1],
                           _graded(0.75, 1.0, n_end, g, "b")])
    # strip vertices, index = i * (n_across + 1) + j  (i along, j across)
    strip = np.hstack([_offset_point(seta, s_end[j] * f, etas[j])
                       for f in frac for j in range(etas.size)])
    strip[1, -etas.size:] = 0.0  # exactly on the tip plane
    na, nc = spec.n_along, spec.n_across
    vid = np.arange(strip.shape[1]).reshape(na + 1, nc + 1)
    quads = [np.array([vid[i, j], vid[i + 1, j], vid[i + 1, j + 1], vid[i, j + 1]])
             for i in range(na) for j in range(nc)]
    s_mid = [0.25 * (s_end[j] + s_end[j + 1]) * (frac[i] + frac[i + 1]) for i in range(na) for j in range(nc)]

    # pad: tensor grid whose top row contains the strip's end vertices
    x_end = strip[0, vid[na]]
    order = np.argsort(x_end)
    x_lo, x_hi = x_end[order[0]], x_end[order[-1]]
    half = 0.5 * pad_width
    dx = (x_hi - x_lo) / nc
    if not (x_lo > -half + 0.05 * dx and x_hi < half - 0.05 * dx):
        raise ValueError(
            f"pad_width = {pad_width!r}: the strip meets the tip plane over x in "
            f"[{x_lo:.4g}, {x_hi:.4g}], which must lie inside (-w/2, w/2)")
    n_l = max(1, int(np.ceil((x_lo + half) / dx - 1e-9)))
    n_r = max(1, int(np.ceil((half - x_hi) / dx - 1e-9)))
    # crowded toward the joint (the re-entrant corners) and toward the pad edges (where a stiff
    # interface concentrates the traction)
    xs = np.concatenate([_graded_both(-half, x_lo, n_l, g)[:-1], x_end[order],
                         _graded_both(x_hi, half, n_r, g)[1:]])
    ys = _graded(-pad_thickness, 0.0, spec.n_pad, g, "b")
    nx = xs.size
    pad_id = -np.ones((spec.n_pad + 1, nx), dtype=int)
    pad_id[-1, n_l:n_l + nc + 1] = vid[na][order]
    extra = []
    next_id = strip.shape[1]
    for r in range(spec.n_pad + 1):
        for c in range(nx):
            if pad_id[r, c] < 0:
                pad_id[r, c] = next_id
                extra.append((xs[c], ys[r]))
                next_id += 1
    p = np.hstack([strip, np.array(extra).T])
    pad_quads = [np.array([pad_id[r, c], pad_id[r, c + 1], pad_id[r + 1, c + 1], pad_id[r + 1, c]])
                 for r in range(spec.n_pad) for c in range(nx - 1)]
    t = np.array(quads + pad_quads).T
    # counter-clockwise ordering (positive signed area) for every element
    xq, yq = p[0, t], p[1, t]
    area = 0.5 * np.sum(xq * np.roll(yq, -1, axis=0) - np.roll(xq, -1, axis=0) * yq, axis=0)
    if np.any(area == 0):
        raise ValueError("seta_mesh: degenerate element (zero area); check the geometry")
    t[:, area < 0] = t[::-1, area < 0]

    c0 = np.asarray(seta.position(0.0), dtype=float).reshape(2)
    psi0 = float(np.asarray(seta.tangent_angle(0.0)).reshape(-1)[0])
    h0 = float(np.asarray(seta.thickness(0.0)).reshape(-1)[0])
    t0 = np.array([np.cos(psi0), np.sin(psi0)])
    n0 = np.array([-t0[1], t0[0]])

    def on_root(x):
        d = x - c0[:, None]
        return (np.abs(t0 @ d) < 1e-6 * h0) & (np.abs(n0 @ d) <= 0.5 * h0 * (1 + 1e-6))

    mesh = MeshQuad1(p, np.ascontiguousarray(t)).with_boundaries({  # skfem warns when it has to copy
        "root": on_root,
        "pad_bottom": lambda x: np.isclose(x[1], -pad_thickness, atol=1e-9 * pad_width),
    })
    if hasattr(seta, "modulus_at"):
        e_strip = np.asarray(seta.modulus_at(np.asarray(s_mid)), dtype=float).reshape(-1)
    else:
        e_strip = np.full(len(quads), float(seta.modulus))
    e_pad = float(e_strip[-1] if pad_modulus is None else pad_modulus)
    if not (np.isfinite(e_pad) and e_pad > 0):
        raise ValueError(f"pad_modulus = {pad_modulus!r}, allowed > 0")
    modulus = np.concatenate([e_strip, np.full(len(pad_quads), e_pad)])
    b_strip = _depth_at(seta, np.asarray(s_mid))
    b_pad = float(_depth_at(seta, np.array([L]))[0] if pad_depth is None else pad_depth)
    if not (np.isfinite(b_pad) and b_pad > 0):
        raise ValueError(f"pad_depth = {pad_depth!r}, allowed > 0")
    depth = np.concatenate([b_strip, np.full(len(pad_quads), b_pad)])
    in_pad = np.concatenate([np.zeros(len(quads), bool), np.ones(len(pad_quads), bool)])
    return SetaMesh(mesh=mesh, modulus=modulus, poisson=float(seta.poisson), depth=depth,
                    pad_depth=b_pad, root_centre=c0, pad_width=float(pad_width),
                    pad_thickness=float(pad_thickness), in_pad=in_pad)
