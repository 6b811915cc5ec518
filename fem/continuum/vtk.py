"""ParaView series of the 2-D continuum model, through the one series writer :mod:`fem.vtk`.

Same scene, units and layout as the beam's series (see :mod:`fem.vtk`): blocks ``seta`` (the strip), ``pad``
and ``surface``, reference geometry plus ``displacement_um``, µm–µN–MPa, the pad's underside (the bonded face)
on ``y = 0`` (the model's ``y = -t_p`` shifted up by ``t_p``), ``.pvd`` time = the load factor (the step's load
over the series' largest). The model must be in µm and MPa (its defaults; :mod:`fem.continuum.units`).

The biquadratic elements are written as VTK biquadratic quads (9 nodes: corners, edge midpoints, centre) on
every node of the ``ElementQuad2`` field, with point data

* ``displacement_um`` (3 components, z = 0);
* ``stress_xx_MPa``, ``stress_yy_MPa``, ``stress_xy_MPa`` and ``von_mises_MPa``: the Cauchy stress at the nodes,
  evaluated in each element at the node and averaged over the elements that share it;
* ``adhesive_stress_MPa``: the normal traction ``sigma_n = k_n u_y`` (tension positive) on the pad's
  underside, 0 elsewhere; ``interface_traction_MPa``: the surface's traction on the pad ``-(k_s u_x, k_n u_y)``;

and field data per step ``f_t``, ``f_n``, ``criterion`` (the detachment measure over sigma_ad), ``peak``,
``stuck`` (1 while ``criterion < 1``) and ``load_factor``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

#: VTK's biquadratic quadrilateral
VTK_BIQUADRATIC_QUAD = 28


def _check_q2(model) -> None:
    """The local node order of skfem's ElementQuad2 on a MeshQuad1 is VTK's (corners, edges 01 12 23 30, centre)."""
    p, t = model.geometry.mesh.p, model.geometry.mesh.t
    loc = model.basis.doflocs[:, model.basis.element_dofs[:, :1]][:, :, 0]
    mid = 0.5 * (p[:, t[[0, 1, 2, 3], 0]] + p[:, t[[1, 2, 3, 0], 0]])
    if not (np.allclose(loc[:, :4], p[:, t[:, 0]]) and np.allclose(loc[:, 4:8], mid)
            and np.allclose(loc[:, 8], p[:, t[:, 0]].mean(axis=1))):
        raise RuntimeError("ElementQuad2's local node order is not VTK's biquadratic quad: fem/continuum/vtk.py "
                           "needs a permutation for this scikit-fem version")


def nodal_stress(model, state) -> np.ndarray:
    """Cauchy stress ``(s_xx, s_yy, s_xy)`` at every node, (3, n_nodes), averaged over the elements sharing it."""
    from skfem import Basis, ElementQuad2

    from .hyperelastic import cauchy_stress, deformation_gradient, green_lagrange_voigt, plane_stress_matrix

    el = ElementQuad2()
    X = el.doflocs.T  # reference coordinates of the 9 local nodes, (2, 9)
    at_nodes = Basis(model.geometry.mesh, el, quadrature=(X, np.ones(X.shape[1])))
    grads = np.array([at_nodes.basis[a][0].grad for a in range(X.shape[1])])
    U = state.u.reshape(-1, 2)
    edofs = model.basis.element_dofs
    F = deformation_gradient(grads, U[edofs])
    D = plane_stress_matrix(model.geometry.poisson)
    S = np.einsum("vw,weq->veq", D, green_lagrange_voigt(F)) * model.geometry.modulus[None, :, None]
    sig = cauchy_stress(F, S)  # (3, n_elements, 9): local node q of element e
    out = np.zeros((3, model.n_nodes))
    count = np.bincount(edofs.T.ravel(), minlength=model.n_nodes).astype(float)
    for v in range(3):
        out[v] = np.bincount(edofs.T.ravel(), weights=sig[v].ravel(), minlength=model.n_nodes)
    return out / np.maximum(count, 1.0)


def _grids(model, state, shift: float):
    """The strip and pad blocks of one state (pyvista unstructured grids, reference geometry)."""
    import pyvista as pv

    from .hyperelastic import von_mises_plane_stress

    U = state.u.reshape(-1, 2)
    k = model.setup.interface
    on_pad = np.zeros(model.n_nodes, bool)
    on_pad[model.trace.nodes] = True
    sig_n = np.where(on_pad, k.k_n * U[:, 1], 0.0)
    trac = np.zeros((model.n_nodes, 3))
    trac[:, 0] = np.where(on_pad, -k.k_s * U[:, 0], 0.0)
    trac[:, 1] = -sig_n
    disp = np.zeros((model.n_nodes, 3))
    disp[:, :2] = U
    sig = nodal_stress(model, state)
    pd = {"displacement_um": disp, "stress_xx_MPa": sig[0], "stress_yy_MPa": sig[1], "stress_xy_MPa": sig[2],
          "von_mises_MPa": von_mises_plane_stress(sig), "adhesive_stress_MPa": sig_n,
          "interface_traction_MPa": trac}
    ref = np.zeros((model.n_nodes, 3))
    ref[:, :2] = model.basis.doflocs.T
    ref[:, 1] += shift
    out = {}
    for name, sel in (("seta", ~model.geometry.in_pad), ("pad", model.geometry.in_pad)):
        ed = model.basis.element_dofs[:9, sel]
        used = np.unique(ed)
        local = np.full(model.n_nodes, -1)
        local[used] = np.arange(used.size)
        cells = np.column_stack([np.full(ed.shape[1], 9), local[ed.T]]).ravel()
        grid = pv.UnstructuredGrid(cells, np.full(ed.shape[1], VTK_BIQUADRATIC_QUAD, dtype=np.uint8), ref[used])
        for key, v in pd.items():
            grid.point_data[key] = v[used]
        grid.cell_data["modulus_MPa"] = model.geometry.modulus[sel]
        out[name] = grid
    return out["seta"], out["pad"]


def series_steps(model, states) -> list:
    """:class:`fem.vtk.Step` s of continuum states (load factor = the load over the largest in ``states``)."""
    from ..vtk import Step

    _check_q2(model)
    mags = np.array([np.hypot(s.f_t, s.f_n) for s in states])
    top = float(mags.max()) if mags.size and mags.max() > 0 else 1.0
    shift = float(model.geometry.pad_thickness)
    steps = []
    for s, m in zip(states, mags):
        seta, pad = _grids(model, s, shift)
        steps.append(Step(float(m / top), seta, pad, {
            "model": "2-D continuum (plane stress, Q2, cohesive pad)", "f_t": float(s.f_t), "f_n": float(s.f_n),
            "criterion": float(s.criterion), "peak": float(s.peak), "stuck": int(s.criterion < 1.0),
            "root_rotation_rad": -float(s.phi)}))
    return steps


def write_state(model, state, path) -> Path:
    """Write one state as a one-step series; ``path`` names the ``.pvd``; returns it."""
    path = Path(path)
    if path.suffix != ".pvd":
        raise ValueError(f"path = {str(path)!r}: expected a '.pvd' file name")
    return write_series(model, [state], path.parent, path.stem)


def write_series(model, states, folder, stem: str = "detachment") -> Path:
    """Write the states as a series (``stem.pvd``, blocks per step, ``stem_state.py``) in ``folder``; returns the ``.pvd``."""
    from ..vtk import View, write_steps

    if not states:
        raise ValueError("states: empty; expected at least one Equilibrium")
    view = View("von_mises_MPa", "stress_yy_MPa", "2-D continuum")
    return Path(write_steps(series_steps(model, states), folder, stem, view))


def ray_path(model, direction, n_steps: int = 8, ray=None):
    """States along a ray from zero up to detachment: ``n_steps`` equal load steps.

    ``ray`` is a :class:`~fem.continuum.detachment.RayResult` for the same direction (computed
    when omitted); the last state is at the upper end of its bracket (just detached).
    """
    from .detachment import detach_along

    if int(n_steps) != n_steps or n_steps < 1:
        raise ValueError(f"n_steps = {n_steps!r}, allowed an integer >= 1")
    ray = detach_along(model, direction) if ray is None else ray
    if ray.status != "detached":
        raise ValueError(f"ray along {ray.direction} did not detach ({ray.status}): {ray.message}")
    d = np.asarray(ray.direction)
    states, s = [], model.zero_state()
    for t in ray.bracket[1] * np.arange(1, n_steps + 1) / n_steps:
        s = model.solve(*(t * d), start=s)
        states.append(s)
    return states
