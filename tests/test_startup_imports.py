"""Start-up of a cached ``seta run`` (issue 10 item 5): what a second run of the same scene loads.

A second run takes its FE results, PNGs and ParaView series from the cache, so it needs neither the solvers that
produced them nor the libraries that drew or wrote them. Checked in a fresh interpreter (``sys.modules`` after
the run), which is how a user starts it. The speed itself is a benchmark (bench/bench_startup.py), not a test.

The scene asks for every step of the default ``seta run`` (the 2-D model error and the deformed shapes included)
on small meshes; the uncached run that fills the cache is the cost of this test (a few seconds).
"""
import json
import os
import subprocess
import sys

import pytest

from calibration.cli import main

from scenes import CONTACT_TOML, RECTANGLE, toml

SCENE = toml("seta", {**RECTANGLE, "height": [4.2e-6, 2.1e-6]}) + CONTACT_TOML + """
[models]
calibrated = ["gecko", "spring_nl"]
thesis = true
[outputs]
wanted = ["stiffness", "fit", "region", "thesis_region", "energy", "robustness", "vtk", "model_error", "report"]
[model_error]
meshes = [[8, 1, 1], [12, 1, 1]]
rays = 6
beam = false
workers = 1
[fe]
elements = 12
fit_levels = 3
[region]
n = 30
[energy]
n = [21, 17]
"""

#: packages and modules a cached run must not import: the beam solvers, the 2-D model, the FE levels of the model
#: error, the VTK writer and the drawing library (their results come from the cache)
NOT_LOADED = ("matplotlib", "pyvista", "vtkmodules", "skfem", "meshio", "fem.beam", "fem.clamped", "fem.path",
              "fem.solver", "fem.continuum", "fem.beampad", "fem.rays", "fem.guided", "fem.vtk", "calibration.sweep",
              "calibration.design")

PROBE = """import json, sys
from calibration.cli import main
rc = main(sys.argv[1:])
print(json.dumps({"rc": rc, "modules": sorted(sys.modules)}))
"""


@pytest.fixture(scope="module")
def cached_run(tmp_path_factory):
    """``(summary of the second run, the modules it loaded)``: the first run fills the cache in this process."""
    tmp = tmp_path_factory.mktemp("startup")
    scene = tmp / "scene.toml"
    scene.write_text(SCENE)
    args = ["run", str(scene), "--cache", str(tmp / "cache"), "--quiet"]
    assert main(args + ["--out", str(tmp / "first")]) == 0
    done = subprocess.run([sys.executable, "-c", PROBE, *args, "--out", str(tmp / "second")], capture_output=True,
                          text=True, check=True, env=dict(os.environ, MPLBACKEND="Agg"))
    probe = json.loads(done.stdout.splitlines()[-1])
    assert probe["rc"] == 0, done.stdout + done.stderr
    summary = json.loads((tmp / "second" / "summary.json").read_text())
    return summary, set(probe["modules"])


def test_the_second_run_reuses_every_fe_result(cached_run):
    summary, _ = cached_run
    assert summary["fe_calls"] == {} and summary["reused_fe_work"]
    assert {"stiffness", "guided_path", "shapes", "vtk_files", "model_error"} <= set(summary["cache_hits"])
    assert "model_error" in summary and "deformed_shapes" in summary  # the steps that need the heavy modules ran


@pytest.mark.parametrize("name", NOT_LOADED)
def test_a_cached_run_does_not_import(cached_run, name):
    _, modules = cached_run
    loaded = sorted(m for m in modules if m == name or m.startswith(name + "."))
    assert not loaded, f"a cached seta run imported {loaded}"


def test_the_probe_sees_what_the_run_needs(cached_run):
    # the check above can fail: the same probe sees the modules a cached run does use
    _, modules = cached_run
    assert {"numpy", "scipy.optimize", "calibration.pipeline", "calibration.derived", "reduced.region",
            "fem.stiffnesses", "fem.state"} <= modules
