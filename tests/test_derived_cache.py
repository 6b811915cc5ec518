"""The reduced models' results a run derives from its FE results, through the cache (calibration.derived): a region,
energy map or comparison read back is the one computed, to the bit, and computes nothing when read."""
import dataclasses
import json
import math

import numpy as np
import pytest

from calibration import derived
from calibration.cache import Cache, digest
from reduced import AdhesionRegion, GeckoSeta, SpringSeta

#: a two-spring seta with extension and a nonlinear spring (both regions have stuck intervals), thesis-like values
MODELS = {"gecko": GeckoSeta(theta0=math.radians(45), lam=10.0, k_c=0.0375, eta=0.1, k_t=5.0),
          "cubic": SpringSeta(theta0=math.radians(45), lam=10.0, k=(0.12, 0.01, 0.02))}
#: every array field of AdhesionRegion (read from the dataclass, as the cache does: a new field is checked too)
ARRAYS = [f.name for f in dataclasses.fields(AdhesionRegion) if f.name not in ("model", "method", "intervals")]


def same_array(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")


@pytest.mark.parametrize("name", sorted(MODELS))
def test_a_region_read_back_is_the_region_computed(tmp_path, name, monkeypatch):
    model = MODELS[name]
    fresh = model.adhesion_region(n=40, f_n_min=-0.5)
    numbers = (fresh.area, fresh.closed, fresh.max_rotation, fresh.max_strain, fresh.robustness,
               fresh.robustness_center)
    stored = derived.region(model, 40, -0.5, Cache(tmp_path))
    cache = Cache(tmp_path)  # a second run: a new cache object on the same folder
    import reduced.robustness

    def refuse(*args, **kwargs):
        raise AssertionError("recomputed on read")

    monkeypatch.setattr(reduced.robustness, "largest_inscribed_circle", refuse)
    monkeypatch.setattr(type(model), "equilibrium", refuse)
    monkeypatch.setattr(type(model), "adhesion_region", refuse)
    back = derived.region(model, 40, -0.5, cache)
    assert cache.hits == {"region": 1} and not cache.rejected
    for r in (stored, back):
        assert all(same_array(getattr(r, k), getattr(fresh, k)) for k in ARRAYS)
        assert r.intervals == fresh.intervals and r.method == fresh.method and r.model is model
        # the lazily computed numbers, without computing them again (the functions above refuse)
        assert (r.area, r.closed, r.max_rotation, r.max_strain, r.robustness, r.robustness_center) == numbers
    assert fresh.intervals and math.isfinite(numbers[4])  # the intervals and the robustness are exercised


def test_a_changed_model_or_sampling_is_another_entry(tmp_path):
    cache = Cache(tmp_path)
    model = MODELS["gecko"]
    derived.region(model, 30, -0.5, cache)
    derived.region(GeckoSeta(theta0=model.theta0, lam=model.lam, k_c=model.k_c * 1.01, eta=model.eta, k_t=5.0), 30,
                   -0.5, cache)
    derived.region(model, 31, -0.5, cache)
    derived.region(model, 30, -0.4, cache)
    assert cache.misses == {"region": 4} and not cache.hits
    assert len(list(tmp_path.glob("region-*.json"))) == 4


def _miscount(value):
    value["interval_counts"][3] += 1


def _drop_a_field(value):  # an entry of a region without a field its class has now
    del value["open_max"]


@pytest.mark.parametrize("damage", [_miscount, _drop_a_field])
def test_a_damaged_entry_is_recomputed(tmp_path, damage):
    model = MODELS["cubic"]
    fresh = derived.region(model, 30, -0.5, Cache(tmp_path))
    (path,) = tmp_path.glob("region-*.json")
    doc = json.loads(path.read_text())
    damage(doc["value"])  # a well-formed entry (its digest redone) that does not decode
    doc["digest"] = digest(doc["key"], doc["kind"], doc["value"])
    path.write_text(json.dumps(doc))
    cache = Cache(tmp_path)
    back = derived.region(model, 30, -0.5, cache)
    assert cache.rejected["region"][0].startswith("schema:") and cache.misses == {"region": 1}
    assert back.intervals == fresh.intervals and same_array(back.f_t_max, fresh.f_t_max)
    assert derived.region(model, 30, -0.5, Cache(tmp_path)).intervals == fresh.intervals  # overwritten


def test_without_a_cache_folder_nothing_is_computed_ahead(tmp_path):
    r = derived.region(MODELS["gecko"], 30, -0.5, Cache(None))
    assert "max_strain" not in vars(r) and "_robust" not in vars(r)  # still lazy, as model.adhesion_region's


def test_an_energy_map_read_back_is_the_one_computed(tmp_path):
    model = MODELS["gecko"]
    f_t, f_n = np.linspace(-0.5, 2.0, 13), np.linspace(-0.5, 1.05, 9)
    fresh = model.energy_map(f_t, f_n)
    derived.energy_map(model, f_t, f_n, Cache(tmp_path))
    cache = Cache(tmp_path)
    back = derived.energy_map(model, f_t, f_n, cache)
    assert cache.hits == {"energy_map": 1}
    for k in ("f_t", "f_n", "energy", "stuck", "u_t", "u_n", "dtheta", "stable", "snapped"):
        assert same_array(getattr(back, k), getattr(fresh, k)), k
    assert np.isnan(fresh.energy).any() or fresh.stuck.any()  # NaN and booleans both stored


def test_a_comparison_read_back_is_the_one_computed(tmp_path):
    from reduced.metrics import compare_regions, reduced_polygon

    a, b = (reduced_polygon(m.adhesion_region(n=30, f_n_min=-0.5)) for m in MODELS.values())
    fresh = compare_regions(a, b, f_n_min=-0.5)
    derived.compared(a, b, -0.5, Cache(tmp_path))
    cache = Cache(tmp_path)
    assert derived.compared(a, b, -0.5, cache) == fresh and cache.hits == {"region_comparison": 1}
    assert derived.compared(b, a, -0.5, cache)["area"] == fresh["area_ref"]  # another pair: another entry
    assert cache.misses == {"region_comparison": 1}


def test_the_code_digest_names_the_libraries():
    assert derived.derived_version().startswith(f"numpy {np.__version__}, scipy ")
