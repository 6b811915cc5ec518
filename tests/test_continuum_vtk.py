"""VTK output: write, read back with meshio, compare; the .pvd lists every step."""
import xml.etree.ElementTree as ET

import numpy as np

from fem.continuum import ArcStrip, ContinuumModel, ContinuumSetup, MeshSpec
from fem.continuum.vtk import ray_path, write_series


def test_series_round_trip(tmp_path):
    import meshio

    m = ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=MeshSpec(12, 2, 2)))
    states = ray_path(m, (1.0, 0.5), n_steps=3)
    assert states[-1].criterion >= 1.0 > states[-2].criterion
    pvd = write_series(m, states, tmp_path, "ray")
    files = [e.get("file") for e in ET.parse(pvd).getroot().iter("DataSet")]
    assert files == [f"ray_{i:04d}.vtu" for i in range(3)]
    back = meshio.read(tmp_path / files[-1])
    s = states[-1]
    vdof = m.basis.nodal_dofs[0]
    np.testing.assert_allclose(back.point_data["displacement"][:, :2], s.u.reshape(-1, 2)[vdof], rtol=1e-12)
    np.testing.assert_allclose(back.points[:, :2], m.geometry.mesh.p.T + s.u.reshape(-1, 2)[vdof], rtol=1e-12)
    # the adhesive stress at the pad's vertices is k_n u_y there; its max is the vertex peak
    sig = back.point_data["adhesive_stress"]
    assert sig.max() == np.max(s.sigma_n[::2])
    stress, vm = m.element_stress(s)
    np.testing.assert_allclose(back.cell_data["von_mises"][0], vm, rtol=1e-12)
    assert not list(tmp_path.glob(".*tmp*"))
