"""The FE cache read back (issue 11 item 5): an entry is used only if it is what was written; a tampered,
mis-shaped or foreign entry is recomputed and reported, never used and never fatal."""
import json

import pytest

from calibration.cache import Cache
from calibration.pipeline import run
from calibration.scene import load_scene

from scenes import CONTACT_TOML, SETA_TOML

FE = "[fe]\nelements = 12\nfit_levels = 3\n[region]\nn = 30\n"


def scene(tmp_path, outputs):
    p = tmp_path / "scene.toml"
    p.write_text(SETA_TOML + CONTACT_TOML + FE + f"[outputs]\nwanted = {outputs!r}\n")
    return load_scene(str(p))


def entry(cache_dir, kind):
    (path,) = cache_dir.glob(f"{kind}-*.json")
    return path, json.loads(path.read_text())


def k_c_of(res):
    return res.stiffness.K_c


TAMPER = {
    # a well-formed but wrong value: K_c doubled (the digest no longer matches)
    "K_c x 2": lambda doc: doc["value"].update(K_c=2 * doc["value"]["K_c"]) or doc,
    # the wrong JSON shape: a list, a value of another type, a missing field with a fixed digest
    "a list": lambda doc: [doc],
    "value a string": lambda doc: {**doc, "value": "K_c"},
    "not JSON": None,
}


@pytest.mark.parametrize("how", list(TAMPER))
def test_a_damaged_stiffness_entry_is_recomputed_and_reported(tmp_path, how):
    sc = scene(tmp_path, ["stiffness"])
    cache_dir = tmp_path / "c"
    ref, _ = run(sc, tmp_path / "a", cache_dir=cache_dir)
    path, doc = entry(cache_dir, "stiffness")
    path.write_text("{not json" if TAMPER[how] is None else json.dumps(TAMPER[how](doc)))
    res, files = run(sc, tmp_path / "b", cache_dir=cache_dir)
    assert res.fe_calls.get("stiffness") == 1 and not res.cache_hits  # recomputed, not used
    assert k_c_of(res) == k_c_of(ref)
    assert list(res.cache_rejected) == ["stiffness"]
    assert json.loads(open(files["summary"]).read())["cache_rejected"]["stiffness"]
    again, _ = run(sc, tmp_path / "c2", cache_dir=cache_dir)  # the entry was overwritten with a good one
    assert again.cache_hits == {"stiffness": 1} and not again.cache_rejected


def test_a_re_digested_entry_of_the_wrong_shape_fails_the_schema_check(tmp_path):
    """Even with a valid digest, a value that does not decode into the result type is not used."""
    from calibration.cache import digest

    sc = scene(tmp_path, ["stiffness"])
    cache_dir = tmp_path / "c"
    run(sc, tmp_path / "a", cache_dir=cache_dir)
    path, doc = entry(cache_dir, "stiffness")
    del doc["value"]["K_c"]
    doc["digest"] = digest(doc["key"], doc["kind"], doc["value"])
    path.write_text(json.dumps(doc))
    res, _ = run(sc, tmp_path / "b", cache_dir=cache_dir)
    assert res.fe_calls.get("stiffness") == 1 and res.cache_rejected["stiffness"][0].startswith("schema:")


def test_shapes_entry_with_no_states_is_recomputed(tmp_path):
    """``states = []`` (with its digest fixed up) had been used silently: no deformed shapes at all."""
    from calibration.cache import digest

    sc = scene(tmp_path, ["vtk"])
    cache_dir = tmp_path / "c"
    ref, _ = run(sc, tmp_path / "a", cache_dir=cache_dir)
    path, doc = entry(cache_dir, "shapes")
    doc["value"]["states"] = []
    doc["digest"] = digest(doc["key"], doc["kind"], doc["value"])
    path.write_text(json.dumps(doc))
    res, _ = run(sc, tmp_path / "b", cache_dir=cache_dir)
    assert len(res.solution.states) == len(ref.solution.states) > 0
    assert "shapes" in res.cache_rejected and res.fe_calls.get("solve") == 1


def test_get_rejects_an_entry_filed_under_another_key(tmp_path):
    c = Cache(tmp_path)
    c.put("stiffness", "a" * 64, {"x": 1.0})
    src = next(tmp_path.glob("*.json"))
    src.rename(tmp_path / f"stiffness-{'b' * 32}.json")
    assert c.get("stiffness", "b" * 64) is None and c.rejected["stiffness"] == ["key or kind differs from its name"]
    assert c.get("stiffness", "c" * 64) is None and len(c.rejected["stiffness"]) == 1  # absent: a plain miss
