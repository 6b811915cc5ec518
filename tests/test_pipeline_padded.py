"""The main job's padded seta (calibration.pipeline.fe_padded): its region written like the others and in the
manifest, its distance from the 2-D level in the headline (criterion-matched, with the ray count and that level's
error bar), the run's main region, the cache (a second run computes nothing and, in a fresh interpreter, imports
neither the 2-D model nor scikit-fem), a scene without it computes none of it, and a seta it cannot be built on
gets one line.

The scene is the small tapered strip of tests/test_startup_imports.py (2-D meshes 8 x 1 + 1 and 12 x 1 + 1, six
rays) with the padded seta's table on 8 P3 elements: the first run, which builds the padded seta (the junction's
three linear 2-D solves and the coupled table with the junction's tip spring), is the cost of this module.
"""
import json
import os
import subprocess
import sys

import pytest

from calibration.cli import main
from scenes import CONTACT_TOML, RECTANGLE, toml

BODY = toml("seta", {**RECTANGLE, "height": [4.2e-6, 2.1e-6]}) + CONTACT_TOML + """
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
"""
SCENE = BODY + """
[models]
calibrated = ["padded", "gecko"]
padded_elements = 8
thesis = false
[outputs]
wanted = ["region", "model_error", "report"]
"""


@pytest.fixture(scope="module")
def first(tmp_path_factory):
    """``(tmp, Results, files)`` of the first run (it fills the cache ``tmp/cache``)."""
    from calibration.pipeline import run
    from calibration.scene import load_scene

    tmp = tmp_path_factory.mktemp("padded")
    (tmp / "scene.toml").write_text(SCENE)
    res, files = run(load_scene(str(tmp / "scene.toml")), tmp / "out", cache_dir=tmp / "cache")
    return tmp, res, files


def test_the_padded_region_is_written_and_in_the_manifest(first):
    tmp, res, files = first
    assert res.fe_calls.get("padded") == 1 and "region:padded" in res.computed
    out = tmp / "out"
    manifest = json.loads((out / "manifest.json").read_text())["files"]
    for name in ("region_padded.csv", "region_padded.json"):
        assert (out / name).is_file() and name in manifest, name
    doc = json.loads((out / "region_padded.json").read_text())
    assert doc["parameters"]["model"] == "PaddedSeta" and doc["area"] == pytest.approx(res.regions["padded"].area)
    # the padded seta itself, read back with reduced alone: the same criterion to the bit
    import numpy as np

    from calibration.padded_codec import from_dict

    again = from_dict(json.loads((out / "padded_seta.json").read_text()))
    ft, fn = np.array([0.01, -0.02, 0.05]), np.array([0.02, 0.01, -0.1])
    np.testing.assert_array_equal(again.criterion(ft, fn), res.models["padded"].criterion(ft, fn))
    assert "padded_seta.json" in manifest
    # the junction is the 2-D level's on its reference mesh, and the tip spring carries all of its rotation (rho = 1)
    s = json.loads((out / "summary.json").read_text())
    ps = s["padded_seta"]
    assert ps["mesh"] == [12, 1, 1] and ps["rho"] == pytest.approx(1.0, abs=1e-12) and ps["elements"] == 8
    # k = L0 sigma_ad w b / (c_r - S_aa): the spring is what the junction adds to the beam's own tip compliance on the table's
    # mesh, recomputed here from fem.stiffness (N m/rad against the dimensionless compliances over L0 sigma_ad w b)
    from fem import stiffness

    scene = res.scene
    unit = float(scene.seta.chord_length) * float(scene.contact.force_scale)
    s_aa = float(stiffness(scene.seta, order=3, n_elements=8).compliance[2, 2]) * unit
    j = ps["junction"]
    assert j["kind"] == "tip spring" and j["beam_compliance"] == pytest.approx(s_aa, rel=1e-12)
    assert j["stiffness"] == pytest.approx(1.0 / ((j["rotational_compliance"] - s_aa) / unit), rel=1e-12)
    table = res.models["padded"].source["tip_spring"]
    assert table["stiffness"] == j["stiffness"]
    assert table["rotational_compliance"] == pytest.approx(j["rotational_compliance"], rel=1e-12)
    report = (out / "report.md").read_text()
    assert f"rotational spring, k = {j['stiffness']:.4g} N m/rad = L0 sigma_ad w b / (c_r - S_aa)" in report


def test_the_headline_gives_the_padded_setas_distance_from_the_2d_level(first):
    tmp, res, _ = first
    s = json.loads((tmp / "out" / "summary.json").read_text())
    fd = s["conclusions"]["fe_distance"]
    ref = fd["reference"]
    assert ref == "2-D 12x1+1" and fd["rays"] == 6
    padded, springs = fd["models"]["padded seta"], fd["models"]["two-spring + extension"]
    err = fd["reference_error"]["iou"]
    assert padded["iou_error"] == err > 0
    # criterion-matched (the 2-D level's own averaged measure and linear junction): the padded seta is within the
    # 2-D level's own mesh change of it (measured 0.990 on these six rays, the two springs 0.086)
    assert padded["iou"] >= 1.0 - 2 * err and springs["iou"] < 0.5
    top = (tmp / "out" / "report.md").read_text().split("## Inputs")[0]
    assert f"padded seta: {padded['iou']:.3f} ± {err:.2g} against {ref}" in top
    assert "(6 load rays, the same for every level" in top
    best = s["conclusions"]["most_accurate"][ref]
    assert best["model"] == "padded seta" and f"against {ref}: the padded seta (IoU {padded['iou']:.3f}" in top
    main_region = s["conclusions"]["main_region"]
    assert main_region["model"] == "padded" and main_region["basis"] == "measured in this run"
    assert "Main region of this run: padded** (`region_padded.csv`)" in top
    assert "beside it the calibrated two springs (`region_gecko.csv`)" in top


def test_a_cached_run_recomputes_nothing_and_reads_the_same_region(first):
    from calibration.pipeline import run
    from calibration.scene import load_scene

    tmp, res, _ = first
    again, _ = run(load_scene(str(tmp / "scene.toml")), tmp / "again", cache_dir=tmp / "cache")
    assert again.fe_calls == {} and again.cache_hits.get("padded") == 1
    assert (tmp / "again" / "region_padded.csv").read_bytes() == (tmp / "out" / "region_padded.csv").read_bytes()
    # the decoded padded seta is the one built: the same criterion at loads off its boundary
    import numpy as np

    ft, fn = np.array([0.01, -0.02, 0.05]), np.array([0.02, 0.01, -0.1])
    np.testing.assert_array_equal(again.models["padded"].criterion(ft, fn), res.models["padded"].criterion(ft, fn))


#: what a cached run of this scene must not import (the 2-D model, scikit-fem, the beam solvers, matplotlib)
NOT_LOADED = ("fem.continuum", "skfem", "fem.beam", "fem.solver", "fem.beampad", "matplotlib", "pyvista",
              "scipy.spatial")

PROBE = """import json, sys
from calibration.cli import main
rc = main(sys.argv[1:])
print(json.dumps({"rc": rc, "modules": sorted(sys.modules)}))
"""


def test_a_cached_run_imports_nothing_heavy(first):
    tmp, _, _ = first
    args = ["run", str(tmp / "scene.toml"), "--cache", str(tmp / "cache"), "--quiet", "--out", str(tmp / "probe")]
    assert main(args) == 0  # the figures of this scene into the cache too (the probe must not draw them)
    done = subprocess.run([sys.executable, "-c", PROBE, *args], capture_output=True, text=True, check=True,
                          env=dict(os.environ, MPLBACKEND="Agg"))
    probe = json.loads(done.stdout.splitlines()[-1])
    assert probe["rc"] == 0
    modules = set(probe["modules"])
    loaded = sorted(m for m in modules for name in NOT_LOADED if m == name or m.startswith(name + "."))
    assert not loaded, f"a cached run with the padded seta imported {loaded}"
    # the check can fail: the probe sees what the run does use
    assert {"reduced.padded", "reduced.pad", "calibration.padded_codec"} <= modules
    summary = json.loads((tmp / "probe" / "summary.json").read_text())
    assert summary["fe_calls"] == {} and "padded" in summary["cache_hits"]


def test_a_scene_without_it_computes_none_of_it(tmp_path):
    from calibration.cache import Cache
    from calibration.pipeline import compute
    from calibration.scene import parse_scene_text

    scene = parse_scene_text(BODY + '[models]\ncalibrated = ["gecko"]\nthesis = false\n'
                             '[outputs]\nwanted = ["region", "model_error"]\n')
    res = compute(scene, cache=Cache(tmp_path))
    assert res.padded is None and "padded" not in res.models and "padded" not in res.fe_calls
    assert not [r.name for r in res.model_error.rows if "padded" in r.name]
    assert not [p for p in os.listdir(tmp_path) if p.startswith(("padded-", "linear_pad-"))]


def test_the_padded_model_is_a_scene_name():
    from calibration.scene import MODELS, default_scene, parse_scene_text

    assert "padded" in MODELS and "padded" in default_scene().calibrated
    with pytest.raises(ValueError, match="key 'calibrated'.*padded.*'paded'"):
        parse_scene_text(BODY + '[models]\ncalibrated = ["paded"]\n', "bad.toml")


def test_a_seta_it_cannot_be_built_on_gets_one_line(tmp_path, capsys):
    # a straight circular seta's 2-D junction on a 4 x 1 + 1 mesh is stiffer than its beam (c_r < S_aa): no tip
    # spring can carry it (calibration.pad.junction_settings)
    from scenes import SETA

    seta = {**{k: v for k, v in SETA.items() if k != "arc_angle_deg"}, "shape": "straight"}
    (tmp_path / "straight.toml").write_text(
        toml("seta", seta) + CONTACT_TOML + '[models]\ncalibrated = ["padded"]\nthesis = false\n'
        '[outputs]\nwanted = ["region"]\n[model_error]\nmeshes = [[4, 1, 1]]\n')
    code = main(["run", str(tmp_path / "straight.toml"), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert "straight.toml: [models] calibrated = 'padded': cannot build the padded seta" in err[0]
    assert "2-D mesh 4 x 1 + 1" in err[0] and "linear.rotational_compliance: expected more than the beam's own" in err[0]


def test_on_the_default_scene_the_headline_names_the_most_accurate_model_per_level(default_results):
    # the default scene's run (shared with tests/test_report.py): measured 0.986 ± 0.018 for the padded seta on the
    # junction's tip spring against the 2-D 40 x 4 + 4 reference on 48 rays (0.981 with the soft tip of 1/64 it
    # replaced), the coupled seta 0.987 ± 0.004 against the 1-D beam + pad; issue 9 asks IoU >= 0.9 against the 2-D
    # level
    from calibration.report import report_markdown, summary

    doc = summary(default_results)
    doc["files"] = {}
    c = doc["conclusions"]
    fd = c["fe_distance"]
    padded = fd["models"]["padded seta"]
    assert fd["rays"] == 48 and padded["iou"] - padded["iou_error"] >= 0.9
    info = default_results.padded.info()
    assert info["junction"]["kind"] == "tip spring" and info["elements"] == 8 and info["rho"] == 1.0
    # the junction adds to the beam's own tip compliance (measured c_r = 172.55 against S_aa = 169.41)
    assert info["junction"]["rotational_compliance"] > info["junction"]["beam_compliance"] > 0
    best = c["most_accurate"]
    assert best[fd["reference"]]["model"] == "padded seta" and best["1-D beam + pad"]["model"] == "coupled seta"
    assert c["main_region"]["model"] == "padded" and c["main_region"]["against"] == fd["reference"]
    top = report_markdown(doc).split("## Inputs")[0]
    assert (f"against 1-D beam + pad: the coupled seta (IoU {fd['models']['coupled seta']['iou_beam']:.3f}"
            in top)
    assert "thesis-parameter region (`region_thesis.csv`)" in top and "region_gecko.csv" in top


def test_a_damaged_padded_document_is_refused_and_recomputed(first):
    # calibration.padded_codec: the schema check of the cache entry (a miss, recomputed, never used)
    from calibration.padded_codec import as_dict, from_dict

    _, res, _ = first
    doc = json.loads(json.dumps(as_dict(res.models["padded"])))
    assert from_dict(doc).rho == res.models["padded"].rho
    for damage in ({"layout": 2}, {"seta": None}, {"tip_compliance": "x"}):
        with pytest.raises((ValueError, KeyError, TypeError, AttributeError)):
            from_dict({**doc, **damage})
    with pytest.raises(ValueError, match="padded seta: expected the fields"):
        from_dict({k: v for k, v in doc.items() if k != "junction"})
    c = doc["criterion"]
    with pytest.raises(ValueError, match="forms"):  # forms that are not the means' own
        from_dict({**doc, "criterion": {**c, "forms": [[f[0] + 1.0, f[1], f[2]] for f in c["forms"]]}})


def test_an_edit_of_the_reduced_code_is_a_new_padded_entry(first, monkeypatch):
    # the padded seta's criterion is reduced code (InfluenceCriterion's decimation): its entry is keyed by the
    # digest of the reduced and common sources, so an edited reduced/ recomputes it (here: the build is reached)
    from calibration import derived, pad
    from calibration.cache import Cache
    from calibration.pipeline import fe_padded
    from calibration.scene import load_scene

    tmp, _, _ = first
    scene = load_scene(str(tmp / "scene.toml"))
    assert fe_padded(scene, Cache(tmp / "cache"), {}).elements == 8  # the stored entry, read

    class Reached(Exception):
        pass

    def build(*args, **kwargs):
        raise Reached

    monkeypatch.setattr(pad, "linear_pad_response", build)
    monkeypatch.setattr(derived, "derived_version", lambda: "edited reduced sources")
    with pytest.raises(Reached):
        fe_padded(scene, Cache(tmp / "cache"), {})


def test_an_edit_of_the_build_is_a_new_padded_entry(first, monkeypatch):
    # the build (calibration.pipeline, pad, coupled, padded_codec) enters the key by its sources' digest: a changed
    # build (as the soft tip's replacement by the tip spring) is never served the entry of the previous one
    from calibration import pad, pipeline
    from calibration.cache import Cache
    from calibration.scene import load_scene

    tmp, _, _ = first
    scene = load_scene(str(tmp / "scene.toml"))
    assert pipeline.fe_padded(scene, Cache(tmp / "cache"), {}).junction_seconds >= 0  # the stored entry, read

    class Reached(Exception):
        pass

    def build(*args, **kwargs):
        raise Reached

    monkeypatch.setattr(pad, "linear_pad_response", build)
    monkeypatch.setattr(pipeline, "_sources_digest", lambda *names: "edited build")
    with pytest.raises(Reached):
        pipeline.fe_padded(scene, Cache(tmp / "cache"), {})


@pytest.mark.parametrize("extra, match", [
    ('calibrated = ["padded"]\npadded_elements = 1\n', "padded_elements"),
    ('calibrated = ["gecko"]\npadded_elements = 16\n', "'padded' is not in 'calibrated'")])
def test_padded_elements_are_checked(extra, match):
    from calibration.scene import parse_scene_text

    with pytest.raises(ValueError, match=match):
        parse_scene_text(BODY + "[models]\n" + extra, "bad.toml")
