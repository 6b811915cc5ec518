"""VTK series for ParaView: round trip through meshio and pyvista; off-screen PNG (issue 3, item 3)."""
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from fem import Seta, solve

EXPECTED = {"position", "displacement", "rotation", "axial_force", "shear_force", "bending_moment", "curvature",
            "fibre_stress", "axial_strain", "shear_strain", "thickness", "arc_length"}


@pytest.fixture(scope="module")
def solution():
    return solve(Seta(), shear=6e-6, moment=2e-11, steps=3, order=2, n_elements=12)


def test_vtu_series_round_trip_meshio(solution, tmp_path):
    import meshio

    pvd = solution.write_vtk(tmp_path / "out")
    entries = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    assert len(entries) == len(solution.states)
    for k, e in enumerate(entries):
        st = solution.states[k]
        m = meshio.read(os.path.join(os.path.dirname(pvd), e.get("file")))
        n = st.s.size
        assert m.points.shape == (3 * n, 3)
        assert [c.type for c in m.cells] == ["line", "quad"]
        assert len(m.cells[0].data) == n - 1 and len(m.cells[1].data) == n - 1
        assert set(m.point_data) == EXPECTED | {"load_factor"}
        for name, arr in m.point_data.items():
            assert arr.shape[0] == 3 * n, name
        np.testing.assert_allclose(m.point_data["bending_moment"][:n], st.bending_moment)
        np.testing.assert_allclose(m.points[:n, :2], st.position.T)
        # the strip has the real section thickness across the section direction
        width = np.linalg.norm(m.points[n:2 * n] - m.points[2 * n:], axis=1)
        np.testing.assert_allclose(width, st.thickness, rtol=1e-12)
        np.testing.assert_allclose(m.point_data["fibre_stress"][n:2 * n], st.fibre_stress_top)
        np.testing.assert_allclose(m.point_data["load_factor"], st.load_factor)
    assert not [f for f in os.listdir(os.path.dirname(pvd)) if f.startswith(".")]  # no temporary files left


def test_pvd_reads_in_pyvista(solution, tmp_path):
    import pyvista as pv

    pvd = solution.write_vtk(tmp_path / "pv")
    reader = pv.get_reader(pvd)
    assert len(reader.time_values) == len(solution.states)
    reader.set_active_time_point(len(solution.states) - 1)
    block = reader.read()
    mesh = block[0]
    n = solution.states[-1].s.size
    assert mesh.n_points == 3 * n
    assert mesh.n_cells == 2 * (n - 1)
    np.testing.assert_allclose(mesh.point_data["rotation"][:n], solution.states[-1].rotation)


def test_png_of_deformed_shapes(solution, tmp_path):
    path = solution.plot(tmp_path / "shapes.png")
    with open(path, "rb") as fh:
        assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(path) > 5000


def test_a_shorter_series_removes_the_stale_steps(tmp_path):
    from fem import Seta, solve

    seta = Seta()
    long = solve(seta, shear=1e-6, steps=6, method="load")
    short = solve(seta, shear=1e-6, steps=1, method="load")
    long.write_vtk(tmp_path)
    n_long = len(list(tmp_path.glob("seta_*.vtu")))
    short.write_vtk(tmp_path)
    left = sorted(p.name for p in tmp_path.glob("seta_*.vtu"))
    assert n_long == len(long.states) > len(short.states) == len(left)
    assert all(name in (tmp_path / "seta.pvd").read_text() for name in left)


def test_png_into_a_missing_folder_is_a_clear_error(tmp_path):
    import pytest

    from fem import Seta, solve

    sol = solve(Seta(), shear=1e-7, steps=1)
    with pytest.raises(ValueError, match="does not exist"):
        sol.plot(str(tmp_path / "nowhere" / "x.png"))
