"""VTK output for ParaView (meshio ``.vtu`` per load step + ``.pvd`` series) and off-screen PNGs.

Each ``.vtu`` holds the beam twice, on ``3 n`` points (centreline, ``+n`` face, ``-n`` face of the section):
a polyline through the centreline and a quad strip of the real section thickness ``h(s)``, drawn along the
section direction ``n(psi)`` of the deformed configuration.  Point data are the fields of
:class:`fem.solver.State`; ``fibre_stress`` is ``N/A`` on the centreline and the extreme-fibre stress on the
faces.  Files are written to a temporary name in the same folder and moved into place (atomic).
"""
from __future__ import annotations

import os

import numpy as np

from common.io import atomic as _atomic_write

FIELDS = ("rotation", "axial_force", "shear_force", "bending_moment", "curvature", "axial_strain", "shear_strain",
          "thickness")


def state_mesh(state):
    """``(points (3n, 3), cells, point_data)`` of one state (see module docstring)."""
    n = state.s.size
    nrm = np.vstack([-np.sin(state.section_angle), np.cos(state.section_angle)])
    half = 0.5 * state.thickness
    c = state.position
    pts2 = np.hstack([c, c + half * nrm, c - half * nrm])
    points = np.vstack([pts2, np.zeros(3 * n)]).T
    i = np.arange(n - 1)
    lines = np.column_stack([i, i + 1])
    quads = np.column_stack([2 * n + i, 2 * n + i + 1, n + i + 1, n + i])
    centre_stress = 0.5 * (state.fibre_stress_top + state.fibre_stress_bottom)  # = N/A
    pd = {name: np.tile(getattr(state, name), 3) for name in FIELDS}
    pd["arc_length"] = np.tile(state.s, 3)
    pd["fibre_stress"] = np.concatenate([centre_stress, state.fibre_stress_top, state.fibre_stress_bottom])
    pd["position"] = points.copy()
    disp = np.vstack([state.displacement, np.zeros(n)]).T
    pd["displacement"] = np.tile(disp, (3, 1))
    return points, [("line", lines), ("quad", quads)], pd


def write_series(states, seta, directory, name: str = "seta") -> str:
    """Write ``name_0000.vtu ...`` and ``name.pvd`` into ``directory`` (created); return the ``.pvd`` path.

    The ``.pvd`` timestep is the step index (load factors can repeat on a folding path); the load factor is
    a constant point-data array ``load_factor`` in each ``.vtu``.
    """
    import re

    import meshio

    os.makedirs(directory, exist_ok=True)
    entries = []
    for k, st in enumerate(states):
        points, cells, pd = state_mesh(st)
        fname = f"{name}_{k:04d}.vtu"
        pd["load_factor"] = np.full(len(points), st.load_factor)  # meshio's vtu writer drops field data
        mesh = meshio.Mesh(points, cells, point_data=pd)
        _atomic_write(os.path.join(directory, fname), lambda p, m=mesh: meshio.write(p, m, file_format="vtu"))
        entries.append(f'    <DataSet timestep="{k}" group="" part="0" file="{fname}"/>')
    xml = "\n".join(
        ['<?xml version="1.0"?>',
         '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
         "  <Collection>", *entries, "  </Collection>", "</VTKFile>", ""]
    )
    pvd = os.path.join(directory, f"{name}.pvd")

    def write_pvd(p):
        with open(p, "w") as fh:
            fh.write(xml)

    _atomic_write(pvd, write_pvd)
    # files of an earlier, longer series would otherwise sit beside a .pvd that no longer lists them
    stale = re.compile(rf"^{re.escape(name)}_(\d+)\.vtu$")
    for fname in os.listdir(directory):
        m = stale.match(fname)
        if m and int(m.group(1)) >= len(states):
            os.remove(os.path.join(directory, fname))
    return pvd


def plot_states(states, path, *, steps=None) -> str:
    """PNG of the deformed strips (pyvista off-screen; matplotlib if rendering is not possible here).

    Returns the path written.  ``steps``: indices of the states to draw (default: all, at most 12).
    """
    folder = os.path.dirname(os.path.abspath(str(path)))
    if not os.path.isdir(folder):
        raise ValueError(f"png = {str(path)!r}: the folder {folder!r} does not exist")
    idx = list(range(len(states))) if steps is None else list(steps)
    if len(idx) > 12:
        idx = list(np.unique(np.linspace(0, len(states) - 1, 12).round().astype(int)))
    try:
        _plot_pyvista([states[i] for i in idx], path)
    except (ImportError, RuntimeError, AttributeError, ValueError):
        # no usable OpenGL context for VTK here: fall back to matplotlib (said so in docs/fem.md)
        _plot_matplotlib([states[i] for i in idx], path)
    return str(path)


def _plot_pyvista(states, path):
    import pyvista as pv

    pv.OFF_SCREEN = True
    pl = pv.Plotter(off_screen=True, window_size=(900, 700))
    lo = min(float(st.bending_moment.min()) for st in states)
    hi = max(float(st.bending_moment.max()) for st in states)
    clim = (lo, hi) if hi > lo else (lo - 1.0, hi + 1.0)
    for st in states:
        points, cells, pd = state_mesh(st)
        quads = cells[1][1]
        faces = np.hstack([np.full((len(quads), 1), 4), quads]).ravel()
        mesh = pv.PolyData(points * 1e6, faces=faces)
        mesh.point_data["bending_moment"] = pd["bending_moment"]
        pl.add_mesh(mesh, scalars="bending_moment", clim=clim, show_scalar_bar=st is states[-1], cmap="coolwarm",
                    scalar_bar_args={"title": "bending moment (N m)"})
    pl.view_xy()
    _atomic_write(str(path), lambda p: pl.screenshot(p))
    pl.close()


def _plot_matplotlib(states, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 5))
    for st in states:
        nrm = np.vstack([-np.sin(st.section_angle), np.cos(st.section_angle)])
        top = (st.position + 0.5 * st.thickness * nrm) * 1e6
        bot = (st.position - 0.5 * st.thickness * nrm) * 1e6
        ax.fill(np.r_[top[0], bot[0][::-1]], np.r_[top[1], bot[1][::-1]], alpha=0.4)
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("y (µm)")
    _atomic_write(str(path), lambda p: fig.savefig(p, dpi=120, format="png"))
    plt.close(fig)
