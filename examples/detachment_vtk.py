"""A ParaView series along a load ray up to detachment (thesis Fig. 3.1(c) in 2-D).

Run ``python examples/detachment_vtk.py [--out DIR]`` (default ``./seta-out/detachment_vtk``): writes
``ray.pvd`` (blocks per step, ``ray_state.py``) for the default seta loaded along ``(f_t, f_n) ~ (1, 1)``
in 10 steps, the last just past detachment. Open it in ParaView with ``File > Load State`` on
``ray_state.py`` (warped, coloured by ``von_mises_MPa``; docs/paraview.md).
"""
from __future__ import annotations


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
    from _output import parser, run

    print(run("examples/detachment_vtk.py", series, parser("detachment_vtk", __doc__.splitlines()[0]).parse_args().out))
