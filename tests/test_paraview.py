"""The series in a real ParaView (pvbatch, under Xvfb where there is no display); skipped where ParaView is absent.

One pvbatch run per model: it loads the series' state file as a user would, saves a screenshot, and reports
what ParaView read (times, block names, field data, cell types) as JSON.
"""
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

PVBATCH = shutil.which("pvbatch")
pytestmark = pytest.mark.skipif(PVBATCH is None, reason="ParaView (pvbatch) is not installed")

CHECK = r'''
import json, sys
state, png, out = sys.argv[1:4]
sys.argv = [state, "--screenshot", png]
exec(compile(open(state).read(), state, "exec"), {"__file__": state, "__name__": "__main__"})
from paraview import servermanager as sm
from paraview.simple import FindSource
reader = FindSource([k for k in __import__("paraview.simple", fromlist=["x"]).GetSources()
                     if k[0].endswith(".pvd")][0][0])
reader.UpdatePipeline(reader.TimestepValues[-1])
data = sm.Fetch(reader)
doc = {"times": list(reader.TimestepValues), "blocks": {}}
for i in range(data.GetNumberOfBlocks()):
    name = data.GetMetaData(i).Get(data.NAME())
    b = data.GetBlock(i)
    while b.IsA("vtkMultiBlockDataSet"):
        b = b.GetBlock(0)
    fd = b.GetFieldData()
    fields = {}
    for k in range(fd.GetNumberOfArrays()):
        a = fd.GetAbstractArray(k)
        fields[a.GetName()] = a.GetValue(0) if a.IsA("vtkStringArray") else a.GetTuple1(0)
    doc["blocks"][name] = {"fields": fields, "cell_types": sorted({b.GetCellType(c) for c in range(b.GetNumberOfCells())}),
                           "points": [list(b.GetPoint(p)) for p in range(b.GetNumberOfPoints())]}
json.dump(doc, open(out, "w"), default=str)
'''


def _pvbatch(pvd, tmp_path):
    """Run the series' state file in pvbatch; returns (what ParaView read, screenshot as an RGB array)."""
    import matplotlib.image as mpimg

    folder, stem = os.path.dirname(pvd), os.path.basename(pvd)[:-4]
    script = tmp_path / "check.py"
    script.write_text(CHECK)
    png, out = tmp_path / f"{stem}.png", tmp_path / f"{stem}.json"
    cmd = [PVBATCH, str(script), os.path.join(folder, f"{stem}_state.py"), str(png), str(out)]
    if not os.environ.get("DISPLAY") and shutil.which("xvfb-run"):
        cmd = ["xvfb-run", "-a", *cmd]
    for _ in range(2):  # xvfb-run -a can lose the race for a display number to another Xvfb starting at once
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        if run.returncode == 0 and out.exists():
            break
    assert run.returncode == 0 and out.exists(), run.stdout[-2000:] + run.stderr[-2000:]
    return json.loads(out.read_text()), mpimg.imread(png)[:, :, :3]


def _assert_seta_on_its_surface(img):
    """The grey surface band, coloured pixels (seta, pad) standing on it, and the seta reaching well above it."""
    grey = (np.ptp(img, axis=2) < 0.05) & (np.abs(img.mean(axis=2) - 0.55) < 0.2)
    rows = np.flatnonzero(grey.sum(axis=1) > 0.3 * img.shape[1])
    assert rows.size, "no surface in the screenshot"
    top = rows.min()
    coloured = np.ptp(img, axis=2) > 0.25
    coloured[:60] = False  # the annotation and the colour bars live in the top rows
    coloured[:, int(0.88 * img.shape[1]):] = False
    ys = np.flatnonzero(coloured.any(axis=1))
    assert ys.size and ys.max() >= top - 4, "nothing stands on the surface"
    assert top - ys.min() > 0.25 * img.shape[0], "the seta does not rise above its surface"


def test_beam_series_in_paraview(tmp_path):
    from fem import Seta, solve

    sol = solve(Seta(), shear=3e-6, tip="guided", steps=3, order=2, n_elements=12)
    doc, img = _pvbatch(sol.write_vtk(tmp_path / "beam"), tmp_path)
    assert doc["times"] == pytest.approx([st.load_factor for st in sol.states])
    assert set(doc["blocks"]) == {"seta", "pad", "surface"}
    f = doc["blocks"]["seta"]["fields"]
    assert f["load_factor"] == 1.0 and f["shear_uN"] == pytest.approx(3.0) and "um" in f["units"]
    pad = np.array(doc["blocks"]["pad"]["points"])
    assert pad[:, 1].min() == 0.0 and abs(pad[:, 0].mean()) < 1e-9  # the pad at the origin on y = 0
    _assert_seta_on_its_surface(img)


def test_continuum_series_in_paraview(tmp_path):
    from fem.continuum import ArcStrip, ContinuumModel, ContinuumSetup, MeshSpec
    from fem.continuum.vtk import VTK_BIQUADRATIC_QUAD, ray_path, write_series

    model = ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=MeshSpec(12, 2, 2)))
    states = ray_path(model, (1.0, 0.5), n_steps=2)
    doc, img = _pvbatch(str(write_series(model, states, tmp_path / "c", "ray")), tmp_path)
    assert doc["times"] == pytest.approx([0.5, 1.0])
    assert doc["blocks"]["seta"]["cell_types"] == doc["blocks"]["pad"]["cell_types"] == [VTK_BIQUADRATIC_QUAD]
    f = doc["blocks"]["pad"]["fields"]
    assert f["criterion"] == pytest.approx(states[-1].criterion) and f["stuck"] == 0
    assert np.array(doc["blocks"]["pad"]["points"])[:, 1].min() == pytest.approx(0.0, abs=1e-9)
    _assert_seta_on_its_surface(img)

