"""A ParaView series along a load ray up to detachment (thesis Fig. 3.1(c) in 2-D).

Run ``python examples/detachment_vtk.py [folder]`` (default ``./detachment_vtk``): writes
``ray_0000.vtu ...`` and ``ray.pvd`` for the default seta loaded along ``(f_t, f_n) ~ (1, 1)``
in 10 steps, the last just past detachment. Open it in ParaView with ``File > Load State`` on
``ray_state.py`` (warped, coloured by ``von_mises_MPa``; docs/paraview.md).
"""
from __future__ import annotations

import sys
from pathlib import Path


def series(folder, direction=(1.0, 1.0), n_steps=10, mesh=None):
    """Compute the ray and write the series; returns the ``.pvd`` path."""
    from fem import Contact, Seta
    from fem.continuum import ContinuumModel, ContinuumSetup, MeshSpec, MicroSeta, micro_contact
    from fem.continuum.vtk import ray_path, write_series

    setup = ContinuumSetup(MicroSeta(Seta(section="rectangle", depth=4.2e-6, height=4.2e-6)),
                           micro_contact(Contact()), mesh=mesh or MeshSpec())
    model = ContinuumModel(setup)
    return write_series(model, ray_path(model, direction, n_steps), folder, "ray")


if __name__ == "__main__":
    print(series(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("detachment_vtk")))
