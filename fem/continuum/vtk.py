"""VTK output for ParaView: the deformed mesh per load step and a ``.pvd`` series.

Each step is an unstructured-grid ``.vtu`` (through meshio) on the mesh vertices, **in the
deformed configuration**, with

* point data ``displacement`` (3 components, z = 0), ``adhesive_stress`` (the normal traction
  ``sigma_n = k_n u_y``, tension positive, zero off the pad's underside) and
  ``interface_traction`` (the surface's traction on the pad, ``-(k_s u_x, k_n u_y, 0)``);
* cell data ``stress_xx``, ``stress_yy``, ``stress_xy`` (element-mean Cauchy stress) and
  ``von_mises``;
* field data ``load`` = ``(f_t, f_n)`` and ``criterion`` (the detachment measure over sigma_ad).

The ``.pvd`` collection lists the steps with ``timestep`` = the step's load magnitude. Every file
is written to a temporary name in the same folder and moved into place with ``os.replace``.
"""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from common.io import atomic, write_text


def _atomic_write_text(path: Path, text: str) -> None:
    write_text(path, text)


def write_state(model, state, path) -> Path:
    """Write one state as ``.vtu``; returns the path.

    Parameters
    ----------
    model : ContinuumModel
    state : Equilibrium
    path : str or Path
        Target ``.vtu`` file.
    """
    import meshio

    path = Path(path)
    if path.suffix != ".vtu":
        raise ValueError(f"path = {str(path)!r}, allowed a '.vtu' file name")
    mesh = model.geometry.mesh
    vdof = model.basis.nodal_dofs[0]  # scalar dof of each vertex
    U = state.u.reshape(-1, 2)
    disp = np.zeros((mesh.p.shape[1], 3))
    disp[:, :2] = U[vdof]
    points = np.zeros_like(disp)
    points[:, :2] = mesh.p.T + disp[:, :2]
    k = model.setup.interface
    on_pad = np.zeros(model.n_nodes, bool)
    on_pad[model.trace.nodes] = True
    sig_n = np.where(on_pad, k.k_n * U[:, 1], 0.0)[vdof]
    trac = np.zeros_like(disp)
    trac[:, 0] = np.where(on_pad, -k.k_s * U[:, 0], 0.0)[vdof]
    trac[:, 1] = -sig_n
    stress, vm = model.element_stress(state)
    grid = meshio.Mesh(
        points, [("quad", mesh.t.T)],
        point_data={"displacement": disp, "adhesive_stress": sig_n, "interface_traction": trac},
        cell_data={"stress_xx": [stress[0]], "stress_yy": [stress[1]], "stress_xy": [stress[2]],
                   "von_mises": [vm]},
        field_data={"load": np.array([state.f_t, state.f_n]), "criterion": np.array([state.criterion])},
    )
    atomic(path, lambda tmp: meshio.write(tmp, grid, file_format="vtu"))
    return path


def write_series(model, states, folder, stem: str = "detachment") -> Path:
    """Write ``stem_0000.vtu, ...`` and the collection ``stem.pvd`` in ``folder``; returns the ``.pvd``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    if not states:
        raise ValueError("states: empty; give at least one Equilibrium")
    entries = []
    for i, s in enumerate(states):
        name = f"{stem}_{i:04d}.vtu"
        write_state(model, s, folder / name)
        t = float(np.hypot(s.f_t, s.f_n))
        entries.append(f'    <DataSet timestep="{t:.10g}" group="" part="0" file={quoteattr(name)}/>')
    xml = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
           + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    pvd = folder / f"{stem}.pvd"
    _atomic_write_text(pvd, xml)
    return pvd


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
