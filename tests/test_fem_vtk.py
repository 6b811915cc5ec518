"""The beam's ParaView series: physical frame, reference + displacement, CLI signs, µm-µN-MPa, field data."""
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from fem import Seta, solve

EXPECTED = {"displacement_um", "rotation_rad", "axial_force_uN", "shear_force_uN", "bending_moment_uN_um",
            "curvature_1_per_um", "fibre_stress_MPa", "axial_strain", "shear_strain", "thickness_um", "arc_length_um"}


@pytest.fixture(scope="module")
def solution():
    return solve(Seta(), shear=6e-6, moment=2e-11, steps=3, order=2, n_elements=12)


def _entries(pvd):
    return ET.parse(pvd).getroot().find("Collection").findall("DataSet")


def _block(pvd, step, name):
    import pyvista as pv

    fname = "seta_surface.vtu" if name == "surface" else f"seta_{step:04d}_{name}.vtu"
    return pv.read(os.path.join(os.path.dirname(pvd), fname))


def test_series_layout_times_and_field_data(solution, tmp_path):
    pvd = solution.write_vtk(tmp_path / "out")
    entries = _entries(pvd)
    assert [e.get("name") for e in entries] == ["seta", "pad", "surface"] * len(solution.states)
    times = [float(e.get("timestep")) for e in entries if e.get("name") == "seta"]
    assert times == [st.load_factor for st in solution.states]  # pvd time = the load factor
    for k, st in enumerate(solution.states):
        g = _block(pvd, k, "seta")
        assert set(g.point_data) == EXPECTED
        assert g.field_data["load_factor"][0] == st.load_factor
        assert g.field_data["shear_uN"][0] == pytest.approx(st.load_factor * 6.0)  # 6e-6 N in uN
        assert g.field_data["moment_uN_um"][0] == pytest.approx(st.load_factor * 20.0)  # 2e-11 N m in uN um
        assert "um" in g.field_data["units"][0] and "physical" in g.field_data["frame"][0]
    assert (tmp_path / "out" / "seta_state.py").exists()
    assert not [f for f in os.listdir(os.path.dirname(pvd)) if f.startswith(".")]  # no temporary files left


def test_physical_frame_reference_plus_displacement(solution, tmp_path):
    """Pad at the origin on y = 0, the tip section held at its reference, the root moving; Warp By Vector
    (points + displacement) is the deformed strip, with the section's real thickness across it."""
    pvd = solution.write_vtk(tmp_path)
    seta = solution.seta
    w = 11.0  # um, fem.Contact()'s pad width
    tp = 0.1 * w
    pad = _block(pvd, 0, "pad")
    assert pad.bounds[2] == 0.0 and pad.bounds[3] == pytest.approx(tp) and pad.bounds[1] == pytest.approx(w / 2)
    surface = _block(pvd, 0, "surface")
    assert surface.bounds[3] == 0.0 and surface.bounds[2] < 0.0
    for k, st in enumerate(solution.states):
        g = _block(pvd, k, "seta")
        n = st.s.size
        ref = g.points
        # reference geometry: the seta frame of docs/model.md (tip at the origin) lifted onto the pad
        np.testing.assert_allclose(ref[:n, :2], seta.position(st.s).T * 1e6 + [0.0, tp], atol=1e-9)
        cur = ref + g.point_data["displacement_um"]
        np.testing.assert_allclose(cur[n - 1, :2], [0.0, tp], atol=1e-9)  # the tip stays on the pad
        width = np.linalg.norm(cur[n:2 * n] - cur[2 * n:], axis=1)
        np.testing.assert_allclose(width, st.thickness * 1e6, rtol=1e-12)
        # the face points move with their section, not with the centreline
        half = np.linalg.norm(cur[n:2 * n] - cur[:n], axis=1)
        np.testing.assert_allclose(half, 0.5 * st.thickness * 1e6, rtol=1e-12)
        # the deformed centreline is the solve's, moved rigidly (distances between points kept)
        d_vtk = np.linalg.norm(cur[0, :2] - cur[n - 1, :2])
        d_fe = np.linalg.norm(st.position[:, 0] - st.position[:, -1]) * 1e6
        assert d_vtk == pytest.approx(d_fe, rel=1e-12)


def test_signs_and_units_equal_the_command_line(solution, tmp_path):
    pvd = solution.write_vtk(tmp_path)
    last = len(solution.states) - 1
    g = _block(pvd, last, "seta")
    n = solution.states[-1].s.size
    assert g.point_data["rotation_rad"][n - 1] == pytest.approx(solution.tip_rotation, rel=1e-12)
    assert solution.tip_rotation > 0  # this load raises the seta: the array reads positive, as the CLI does
    assert g.field_data["tip_rotation_rad"][0] == pytest.approx(solution.tip_rotation, rel=1e-12)
    assert g.field_data["chord_rotation_rad"][0] == pytest.approx(solution.chord_rotation, rel=1e-9)
    np.testing.assert_allclose(g.point_data["axial_force_uN"][:n], solution.states[-1].axial_force * 1e6)


def test_bending_moment_in_the_moment_sense_and_in_uN_um(tmp_path):
    """A pure tip moment is carried unchanged along the beam: the array reads the CLI's --moment, in uN um."""
    sol = solve(Seta(), moment=2e-11, steps=2, order=2, n_elements=12)
    g = _block(sol.write_vtk(tmp_path), len(sol.states) - 1, "seta")
    np.testing.assert_allclose(g.point_data["bending_moment_uN_um"], 20.0, rtol=1e-9)  # 2e-11 N m = 20 uN um


def test_guided_tip_series_is_a_pure_translation_of_the_solve(tmp_path):
    """Guided tip (pad held flat): no rigid rotation; the root moves by minus the solve's tip displacement."""
    sol = solve(Seta(), shear=3e-6, tip="guided", steps=2, order=2, n_elements=12)
    pvd = sol.write_vtk(tmp_path)
    g = _block(pvd, len(sol.states) - 1, "seta")
    np.testing.assert_allclose(g.point_data["displacement_um"][0, :2], -sol.tip_displacement * 1e6, rtol=1e-9)
    np.testing.assert_allclose(g.field_data["root_displacement_um"], -sol.tip_displacement * 1e6, rtol=1e-9)


def test_pvd_reads_in_pyvista_as_three_blocks(solution, tmp_path):
    import pyvista as pv

    pvd = solution.write_vtk(tmp_path / "pv")
    reader = pv.get_reader(pvd)
    np.testing.assert_allclose(reader.time_values, [st.load_factor for st in solution.states])
    reader.set_active_time_point(len(solution.states) - 1)
    block = reader.read()
    assert block.n_blocks == 3
    n = solution.states[-1].s.size
    assert block[0].n_points == 3 * n and block[0].n_cells == 2 * (n - 1)


def test_folding_path_falls_back_to_the_step_index(tmp_path):
    from fem.vtk import Step, View, write_steps, pad_grid

    pad = pad_grid(10.0, 1.0)
    steps = [Step(lam, pad, pad) for lam in (0.0, 0.5, 0.4)]
    pvd = write_steps(steps, tmp_path, "fold", View("displacement_um", None, "t"))
    times = [float(e.get("timestep")) for e in _entries(pvd) if e.get("name") == "seta"]
    assert times == [0.0, 1.0, 2.0]
    import pyvista as pv

    assert "step index" in pv.read(tmp_path / "fold_0002_seta.vtu").field_data["time_is"][0]


def test_a_shorter_series_removes_the_stale_steps(tmp_path):
    seta = Seta()
    long = solve(seta, shear=1e-6, steps=6, method="load")
    short = solve(seta, shear=1e-6, steps=1, method="load")
    long.write_vtk(tmp_path)
    n_long = len(list(tmp_path.glob("seta_*_seta.vtu")))
    (tmp_path / "seta_0007.vtu").write_text("old layout")
    short.write_vtk(tmp_path)
    left = sorted(p.name for p in tmp_path.glob("seta_0*.vtu"))
    assert n_long == len(long.states) > len(short.states) == len(left) // 2
    assert all(name in (tmp_path / "seta.pvd").read_text() for name in left)


def test_png_of_deformed_shapes(solution, tmp_path):
    path = solution.plot(tmp_path / "shapes.png")
    with open(path, "rb") as fh:
        assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(path) > 5000


def test_png_into_a_missing_folder_is_a_clear_error(tmp_path):
    sol = solve(Seta(), shear=1e-7, steps=1)
    with pytest.raises(ValueError, match="does not exist"):
        sol.plot(str(tmp_path / "nowhere" / "x.png"))


def test_bad_stem_is_one_clear_line(tmp_path):
    from fem.vtk import Step, View, pad_grid, write_steps

    pad = pad_grid(10.0, 1.0)
    with pytest.raises(ValueError, match="stem = 'a/b'"):
        write_steps([Step(1.0, pad, pad)], tmp_path, "a/b", View("displacement_um", None, "t"))


def test_state_file_is_python_with_the_series_annotation():
    from fem.vtk import View, state_script

    text = state_script("x.pvd", View("a_MPa", None, "t"), {"f_t": 1.0, "criterion": 0.5})
    compile(text, "x_state.py", "exec")
    assert "f_t = %.4g" in text and "criterion = %.4g" in text and "f_n" not in text
