"""The continuum's ParaView series: Q2 as VTK biquadratic quads, nodal stresses, the same scene as the beam's."""
import xml.etree.ElementTree as ET
from types import SimpleNamespace

import numpy as np
import pytest

from fem.continuum import ArcStrip, ContinuumModel, ContinuumSetup, MeshSpec
from fem.continuum.vtk import VTK_BIQUADRATIC_QUAD, nodal_stress, ray_path, write_series
from common.io import temporaries


@pytest.fixture(scope="module")
def model():
    return ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=MeshSpec(12, 2, 2)))


def test_series_round_trip(model, tmp_path):
    import pyvista as pv

    states = ray_path(model, (1.0, 0.5), n_steps=3)
    assert states[-1].criterion >= 1.0 > states[-2].criterion
    pvd = write_series(model, states, tmp_path, "ray")
    entries = ET.parse(pvd).getroot().iter("DataSet")
    seta_entries = [e for e in entries if e.get("name") == "seta"]
    assert [e.get("file") for e in seta_entries] == [f"ray_{i:04d}_seta.vtu" for i in range(3)]
    # pvd time = the load factor: the step's load over the series' largest (here k / 3 along the ray)
    np.testing.assert_allclose([float(e.get("timestep")) for e in seta_entries], [1 / 3, 2 / 3, 1.0], rtol=1e-12)
    s = states[-1]
    tp = model.geometry.pad_thickness
    seta = pv.read(tmp_path / "ray_0002_seta.vtu")
    pad = pv.read(tmp_path / "ray_0002_pad.vtu")
    assert set(seta.celltypes) == set(pad.celltypes) == {VTK_BIQUADRATIC_QUAD}
    assert seta.n_cells + pad.n_cells == model.geometry.mesh.t.shape[1]
    assert pad.bounds[2] == pytest.approx(0.0, abs=1e-12)  # the bonded face on the surface y = 0
    # reference geometry + displacement, every Q2 node; the pad's nodes are the model's pad nodes
    U = s.u.reshape(-1, 2)
    ref = model.basis.doflocs.T + [0.0, tp]
    idx = np.array([np.argmin(np.linalg.norm(ref - p[:2], axis=1)) for p in pad.points])
    np.testing.assert_allclose(pad.points[:, :2], ref[idx], atol=1e-12)
    np.testing.assert_allclose(pad.point_data["displacement_um"][:, :2], U[idx], rtol=1e-12)
    # the adhesive stress on the pad's underside is k_n u_y there: its max is the nodal peak
    assert pad.point_data["adhesive_stress_MPa"].max() == pytest.approx(np.max(s.sigma_n), rel=1e-12)
    assert pad.field_data["criterion"][0] == s.criterion and pad.field_data["stuck"][0] == 0
    assert pv.read(tmp_path / "ray_0000_seta.vtu").field_data["stuck"][0] == 1
    assert pad.field_data["f_t"][0] == s.f_t and pad.field_data["f_n"][0] == s.f_n
    assert (tmp_path / "ray_state.py").exists()
    assert temporaries(tmp_path) == []  # the atomic writer's own naming (common.io.TEMP_GLOB)


def test_nodal_stress_of_a_homogeneous_stretch_is_the_closed_form(model):
    """u = (a x, c y): F = diag(1 + a, 1 + c), so E, S = D E and sigma = F S F^T / J are uniform (exact in Q2)."""
    a, c = 2e-3, -1e-3
    X = model.basis.doflocs
    u = np.column_stack([a * X[0], c * X[1]]).ravel()
    sig = nodal_stress(model, SimpleNamespace(u=u))
    E = np.array([0.5 * ((1 + a) ** 2 - 1), 0.5 * ((1 + c) ** 2 - 1)])
    nu = model.geometry.poisson
    S = np.array([E[0] + nu * E[1], nu * E[0] + E[1]]) / (1 - nu ** 2)
    F = np.array([1 + a, 1 + c])
    expected = S * F ** 2 / (F[0] * F[1])
    strip = np.unique(model.basis.element_dofs[:, ~model.geometry.in_pad])
    modulus = float(model.geometry.modulus[0])
    assert np.allclose(model.geometry.modulus, modulus)  # one material: the average at shared nodes is exact
    np.testing.assert_allclose(sig[0, strip], modulus * expected[0], rtol=1e-9)
    np.testing.assert_allclose(sig[1, strip], modulus * expected[1], rtol=1e-9)
    np.testing.assert_allclose(sig[2], 0.0, atol=1e-9 * modulus * abs(a))


def test_beam_and_continuum_share_one_scene(model, tmp_path):
    """The same blocks, units, frame and field-data keys in both models' series."""
    import pyvista as pv

    from fem import Seta, solve

    write_series(model, ray_path(model, (1.0, 0.5), n_steps=2), tmp_path / "c", "ray")
    solve(Seta(), shear=1e-6, tip="guided", steps=2, order=2, n_elements=8).write_vtk(tmp_path / "b")
    c = pv.read(tmp_path / "c" / "ray_0001_seta.vtu")
    b = pv.read(tmp_path / "b" / "seta_0001_seta.vtu")
    for key in ("units", "frame", "load_factor", "step", "block", "time_is"):
        assert key in c.field_data and key in b.field_data
    assert c.field_data["units"][0] == b.field_data["units"][0]
    assert c.field_data["frame"][0] == b.field_data["frame"][0]
    assert "displacement_um" in c.point_data and "displacement_um" in b.point_data
    for folder, stem in ((tmp_path / "c", "ray"), (tmp_path / "b", "seta")):
        assert pv.read(folder / f"{stem}_surface.vtu").bounds[3] == 0.0


def test_write_state_needs_a_pvd_name(model, tmp_path):
    from fem.continuum.vtk import write_state

    with pytest.raises(ValueError, match="expected a '.pvd' file name"):
        write_state(model, model.zero_state(), tmp_path / "x.vtu")
    assert write_state(model, model.zero_state(), tmp_path / "one.pvd").exists()


def test_a_fine_mesh_builds_without_scikit_fem_warnings(caplog):
    """scikit-fem logs "Transforming over 1000 elements to C_CONTIGUOUS" when given a transposed array."""
    import logging

    with caplog.at_level(logging.WARNING, logger="skfem"):
        ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=MeshSpec(100, 12, 2)))  # 1200 strip elements
    assert not [r for r in caplog.records if "C_CONTIGUOUS" in r.getMessage()]
