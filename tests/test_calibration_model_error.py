"""The main job's model-error output: asked for by the scene, computed once, cached, reported."""
import json

import pytest

from calibration.pipeline import compute, run
from calibration.scene import parse_scene_text

from scenes import CONTACT_TOML, RECTANGLE, toml

RECTANGLE_HEIGHTS = {**RECTANGLE, "height": [4.2e-6, 2.1e-6]}  # tapered in the plane of bending
SCENE = toml("seta", RECTANGLE_HEIGHTS) + CONTACT_TOML + """
[outputs]
wanted = {wanted}
[model_error]
meshes = [[8, 1, 1], [12, 1, 1]]
rays = 6
beam = false
workers = 1
"""


def test_model_error_runs_only_when_asked_and_is_cached(tmp_path):
    plain = parse_scene_text(SCENE.format(wanted='["region"]'), "plain.toml")
    assert "model_error" not in compute(plain).computed
    scene = parse_scene_text(SCENE.format(wanted='["model_error", "report"]'), "me.toml")
    res, files = run(scene, tmp_path / "a", cache_dir=tmp_path / "cache")
    assert res.computed == ("model_error",) and res.fe_calls == {"model_error": 1}
    rows = res.model_error.rows
    assert [r.name for r in rows][:4] == ["rigid", "single spring (k = k_f)", "two-spring", "two-spring + extension"]
    assert rows[-1].metrics["iou"] == pytest.approx(1.0) and rows[-1].metrics["max_distance"] == 0.0
    assert all(0.0 <= r.metrics["iou"] <= 1.0 for r in rows)
    report = (tmp_path / "a" / "report.md").read_text()
    assert "error against run time" in report and "model_error.png" in report
    doc = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert [r["model"] for r in doc["model_error"]["rows"]] == [r.name for r in rows]
    # a second run reuses the study
    res2, _ = run(scene, tmp_path / "b", cache_dir=tmp_path / "cache")
    assert res2.fe_calls == {} and res2.model_error.cached
    assert [r.metrics for r in res2.model_error.rows] == [r.metrics for r in rows]


@pytest.mark.parametrize("change, match", [
    (("section = \"rectangle\"", "section = \"circle\"\ndiameter = 4.2e-6"), r"me.toml: output 'model_error' needs"),
    (("rays = 6", "rays = 2"), r"me.toml: \[model_error\]: .*rays"),
    (("meshes = [[8, 1, 1], [12, 1, 1]]", "meshes = [[2, 1, 1]]"), r"me.toml: \[model_error\]: mesh"),
    (("beam = false", "beam = 1"), r"key 'beam': expected true or false, got 1"),
    (("workers = 1", "workers = 1\nspeed = 3"), r"got unknown key\(s\) 'speed'"),
])
def test_bad_model_error_settings_name_the_file_and_key(change, match):
    text = SCENE.format(wanted='["model_error"]')
    if "circle" in change[1]:  # the circle section's diameter replaces the rectangle's depth and height
        text = text.replace(toml("seta", RECTANGLE_HEIGHTS), toml("seta", {k: v for k, v in RECTANGLE_HEIGHTS.items()
                                                                         if k not in ("depth", "height")}))
    text = text.replace(*change)
    with pytest.raises(ValueError, match=match):
        parse_scene_text(text, "me.toml")
