"""Sweeps (issue 4, item 5): maps over geometry, local pool = serial, resume after interruption, Dask."""
import json
import math
import os

import numpy as np
import pytest
from dataclasses import replace

import calibration.sweep as sweep_mod
from calibration.cli import main
from calibration.parameters import changed
from calibration.scene import load_scene
from calibration.sweep import run_sweep
from fem import Contact, Seta

from scenes import CONTACT_TOML, SETA_TOML, assert_rejected

SWEEP = SETA_TOML + CONTACT_TOML + """
[fe]
elements = 12
[region]
n = 30
[sweep]
model = "two-springs"  # the sweep's machinery on the millisecond model; the coupled model: tests below
[sweep.taper]
values = [0.4, 1.0]
[sweep.arc_angle_deg]
start = 0.0
stop = 60.0
n = 3
"""


@pytest.fixture()
def scene(tmp_path):
    p = tmp_path / "sweep.toml"
    p.write_text(SWEEP)
    return load_scene(str(p))


def test_grid_and_maps(scene, tmp_path):
    res = run_sweep(scene, tmp_path / "out", workers=1)
    assert res.n_points == 6 and res.n_computed == 6 and res.n_failed == 0
    assert res.maps["eta"].shape == (2, 3)
    # a uniform circular arc has eta = 1 whatever its arc angle (docs/model.md: beta_m = 2 for any uniform arc)
    np.testing.assert_allclose(res.maps["eta"][1], 1.0, rtol=1e-6)  # P2 x 12 elements on a uniform arc
    # tapering toward the tip moves the compliance to the tip: eta < 1 (docs/model.md: eta = 0.1 needs beta_m = 11)
    assert np.all(res.maps["eta"][0] < 0.5)
    # a straight seta is stiffest in tension; curvature makes K_t bending-dominated
    assert np.all(np.diff(res.maps["k_t"][1]) < 0)
    for f in res.files.values():
        assert os.path.isfile(f)
    doc = json.loads(open(res.files["json"]).read())
    assert len(doc["points"]) == 6 and doc["parameters"] == ["taper", "arc_angle_deg"]


def test_pool_matches_serial(scene, tmp_path):
    a = run_sweep(scene, tmp_path / "serial", workers=1)
    b = run_sweep(scene, tmp_path / "pool", workers=2)
    for m in ("eta", "k_c", "k_t", "area", "robustness"):
        np.testing.assert_array_equal(a.maps[m], b.maps[m])


class Interrupted(BaseException):
    """Stands for the session stopping (like KeyboardInterrupt, which pytest itself intercepts)."""


def test_interrupted_sweep_resumes(scene, tmp_path, monkeypatch):
    real = sweep_mod.evaluate_point
    calls = []

    def interrupted(*args):
        if len(calls) == 4:
            raise Interrupted  # the session stops half-way
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(sweep_mod, "evaluate_point", interrupted)
    with pytest.raises(Interrupted):
        run_sweep(scene, tmp_path / "out", workers=1)
    assert len(os.listdir(tmp_path / "out" / "points")) == 4  # every finished point was written
    assert not (tmp_path / "out" / "sweep.json").exists()
    calls.clear()
    res = run_sweep(scene, tmp_path / "out", workers=1)
    assert res.n_resumed == 4 and res.n_computed == 2 and len(calls) == 2
    monkeypatch.setattr(sweep_mod, "evaluate_point", real)
    ref = run_sweep(scene, tmp_path / "fresh", workers=1)
    np.testing.assert_array_equal(res.maps["k_c"], ref.maps["k_c"])


def test_changed_parameters():
    s, c = Seta(), Contact()
    s2, _ = changed(s, c, "taper", 0.5)
    assert s2.diameter == (4.2e-6, 2.1e-6)
    s3, _ = changed(s, c, "modulus_ratio", 2.0)
    assert s3.modulus == (1.6e9, 3.2e9)
    s4, _ = changed(s, c, "theta0_deg", 30.0)
    assert math.isclose(s4.chord_angle, math.radians(30))
    _, c2 = changed(s, c, "pad_width", 5e-6)
    assert c2.pad_width == 5e-6
    with pytest.raises(ValueError, match="taper"):
        changed(s, c, "taper", -1.0)
    with pytest.raises(ValueError, match="colour"):
        changed(s, c, "colour", 1.0)


@pytest.mark.parametrize("table, key", [
    ("[sweep.colour]\nvalues = [1]\n", "colour"),
    ("[sweep.taper]\nvalues = []\n", "values"),
    ("[sweep.taper]\nstart = 0.2\nstop = 1.0\n", "'n'"),
    ("[sweep.taper]\nvalues = [0.5]\nstep = 1\n", "step"),
    ("[sweep.taper]\nvalues = [-0.5]\n", "-0.5"),
    ("[sweep]\nmodel = \"beam\"\n[sweep.taper]\nvalues = [0.5]\n", "'coupled' or 'two-springs'"),
    ("[sweep]\nmodel = \"coupled\"\n", "one or more swept parameters"),
])
def test_bad_sweep_tables(tmp_path, table, key):
    assert_rejected(tmp_path, table, key)


def test_sweep_cli(tmp_path, capsys):
    p = tmp_path / "sweep.toml"
    p.write_text(SWEEP)
    assert main(["sweep", str(p), "--out", str(tmp_path / "o"), "--quiet", "--workers", "1"]) == 0
    assert "6 points" in capsys.readouterr().out
    assert (tmp_path / "o" / "sweep.png").is_file()


def test_dask_local_cluster(scene, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        res = run_sweep(scene, tmp_path / "dask", scheduler=cl.scheduler_address)
    ref = run_sweep(scene, tmp_path / "local", workers=1)
    np.testing.assert_array_equal(res.maps["eta"], ref.maps["eta"])


def test_scheduler_without_distributed_is_a_clear_error(scene, tmp_path, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_distributed(name, *a, **k):
        if name == "distributed":
            raise ImportError("No module named 'distributed'")
        return real_import(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_distributed)
    with pytest.raises(ValueError, match="distributed"):
        run_sweep(scene, tmp_path / "x", scheduler="tcp://127.0.0.1:1")


def test_open_region_is_flagged():
    """A strongly tapered seta has k_c so small that the pad would detach only after the chord rotated by
    1/(6 lam k_c) > theta0 (Eq. 3 with m_c = k_c dtheta): the seta lies flat first and the region is open at f_n = 0."""
    from calibration.sweep import evaluate_point

    seta, contact = changed(Seta(), Contact(1e6, 10.5e-6, 4.2e-6), "taper", 0.2)
    r = evaluate_point(seta, contact, 2, 12, 40, -0.5, "two-springs")
    assert r["closed"] == 0.0 and r["detach_rotation_deg"] > 45.0
    expected = math.degrees(1 / (6 * r["lam"] * r["k_c"]))
    assert r["detach_rotation_deg"] == pytest.approx(expected, rel=1e-14)  # the same formula
    ok = evaluate_point(*changed(Seta(), Contact(1e6, 10.5e-6, 4.2e-6), "taper", 0.6), 2, 12, 40, -0.5, "two-springs")
    assert ok["closed"] == 1.0 and ok["detach_rotation_deg"] < 45.0


def test_failed_points_are_retried_on_resume(scene, tmp_path, monkeypatch):
    """A failed point is not 'finished': the next run computes it again; a crash in one point does not stop
    the others from being computed and saved."""
    real = sweep_mod.evaluate_point
    calls = []

    def flaky(*args):
        calls.append(1)
        if len(calls) == 2:
            return {"error": "RuntimeError: injected"}
        return real(*args)

    monkeypatch.setattr(sweep_mod, "evaluate_point", flaky)
    first = run_sweep(scene, tmp_path / "out", workers=1)
    assert first.n_failed == 1 and first.n_computed == 6
    calls.clear()
    monkeypatch.setattr(sweep_mod, "evaluate_point", real)
    again = run_sweep(scene, tmp_path / "out", workers=1)
    assert again.n_resumed == 5 and again.n_computed == 1 and again.n_failed == 0


def test_an_exception_in_a_future_becomes_that_points_error():
    class Boom:
        def result(self):
            raise RuntimeError("worker died")

    assert sweep_mod._outcome(Boom()) == {"error": "RuntimeError: worker died"}


@pytest.fixture(scope="module")
def finished_sweep(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("finished")
    p = tmp / "sweep.toml"
    p.write_text(SWEEP)
    sc = load_scene(str(p))
    return sc, tmp / "out", run_sweep(sc, tmp / "out", workers=1)


@pytest.mark.parametrize("damage", ["a list", "no result", "result a list", "edited k_c", "another point",
                                    "a string metric", "not json"])
def test_a_damaged_point_file_is_computed_again_and_reported(finished_sweep, tmp_path, damage):
    """Issue 11 item 4: a point file that is a JSON list or lacks ``result`` had crashed the resume; an edited
    value had been used. Now each is computed again, listed in ``rejected``, and the maps are the fresh ones."""
    import json
    import shutil

    scene, done, ref = finished_sweep
    out = tmp_path / "out"
    shutil.copytree(done, out)
    files = sorted((out / "points").glob("*.json"))
    docs = [json.loads(f.read_text()) for f in files]
    doc = docs[0]
    if damage == "a list":
        new = [doc]
    elif damage == "no result":
        new = {k: v for k, v in doc.items() if k != "result"}
    elif damage == "result a list":
        new = {**doc, "result": list(doc["result"].values())}
    elif damage == "edited k_c":
        new = {**doc, "result": {**doc["result"], "k_c": 2 * doc["result"]["k_c"]}}
    elif damage == "another point":
        new = {**docs[1], "key": doc["key"]}
    elif damage == "a string metric":
        new = {**doc, "result": {**doc["result"], "eta": "0.3"}}
    files[0].write_text("{oops" if damage == "not json" else json.dumps(new))
    res = run_sweep(scene, out, workers=1)
    assert res.n_computed == 1 and res.n_resumed == len(files) - 1 and len(res.rejected) == 1
    np.testing.assert_array_equal(res.maps["k_c"], ref.maps["k_c"])
    assert json.loads(files[0].read_text()) == doc  # rewritten as it was
    assert run_sweep(scene, out, workers=1).rejected == ()


def test_resumed_and_fresh_sweeps_write_the_same_files(finished_sweep, tmp_path):
    import shutil

    scene, done, ref = finished_sweep
    shutil.copytree(done, tmp_path / "a")
    resumed = run_sweep(scene, tmp_path / "a", workers=1)
    assert resumed.n_resumed == ref.n_points
    for name in ("sweep.json", "sweep.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (done / name).read_bytes(), name
    assert b"np.float64" not in (done / "sweep.csv").read_bytes()


COUPLED_SWEEP = SETA_TOML + CONTACT_TOML + """
[fe]
elements = 12
[region]
n = 40
[sweep.arc_angle_deg]
values = [60.0]
"""


@pytest.fixture(scope="module")
def coupled_sweep(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("coupled")
    p = tmp / "sweep.toml"
    p.write_text(COUPLED_SWEEP)  # no model key: the default, the coupled seta
    sc = load_scene(str(p))
    return sc, tmp / "out", run_sweep(sc, tmp / "out", workers=1)


def test_the_default_sweep_maps_the_coupled_seta_beside_the_two_springs(coupled_sweep):
    """The sweep's default region is the coupled seta's, with the two-spring region and the table's held-out error
    (unresolved gaps included) beside it."""
    scene, out, res = coupled_sweep
    assert res.spec.model == "coupled" and res.n_failed == 0
    doc = json.loads((out / "sweep.json").read_text())
    assert doc["model"] == "coupled" and "CoupledSeta" in doc["model_description"]
    assert "two_spring_area" in doc["metrics"] and "table_converged" in (out / "sweep.csv").read_text()
    # the curved seta: its chord straightens under tension and turns the pad (the coupling the two springs drop),
    # so its region is much smaller than the two springs' (docs/reduced.md: 0.28 against 0.64 on the default seta)
    assert res.maps["area"][0] < 0.7 * res.maps["two_spring_area"][0]
    point = doc["points"][0]
    assert point["criterion_error"] > 0 and point["table_converged"] in (0.0, 1.0)


def test_the_coupled_error_includes_the_unresolved_gaps(monkeypatch):
    """criterion_error and boundary_error are the larger of the resolved and the unresolved held-out errors (the
    resolved ones alone are under the calibration's tolerance by construction)."""
    import calibration.coupled as cc

    error = {"criterion": 0.004, "boundary": 0.009, "unresolved_criterion": 0.11, "unresolved_boundary": 0.002,
             "converged": False}

    class Region:
        area, robustness, closed = 0.3, 0.2, True

    class Fake:
        table = type("T", (), {"error": error})()

        def adhesion_region(self, n, f_n_min):
            return Region()

    monkeypatch.setattr(cc, "calibrate_coupled", lambda seta, contact, settings: Fake())
    got = sweep_mod._coupled_metrics(Seta(), Contact(), 20, -0.5)
    assert got["criterion_error"] == 0.11 and got["boundary_error"] == 0.009 and got["table_converged"] == 0.0


def test_an_unexpected_failure_in_a_point_is_its_error_in_one_process_too(scene, tmp_path, monkeypatch):
    """As in the process pool (_outcome), a point whose computation raises something unforeseen is recorded with
    its error, and the other points are computed and saved."""
    real = sweep_mod.evaluate_point
    calls = []

    def boom(*args):
        calls.append(1)
        if len(calls) == 3:
            raise RuntimeError("robustness LP failed")
        return real(*args)

    monkeypatch.setattr(sweep_mod, "evaluate_point", boom)
    res = run_sweep(scene, tmp_path / "out", workers=1)
    assert res.n_failed == 1 and res.n_computed == 6
    assert [p["error"] for p in res.points if "error" in p] == ["RuntimeError: robustness LP failed"]


def test_a_coupled_sweep_resumes_to_the_same_files(coupled_sweep, tmp_path, monkeypatch):
    """A coupled point file carries the extra metrics: read back, it is used (nothing is computed again)."""
    import shutil

    scene, done, ref = coupled_sweep
    shutil.copytree(done, tmp_path / "a")
    monkeypatch.setattr(sweep_mod, "evaluate_point", lambda *a: pytest.fail("a finished point was computed again"))
    res = run_sweep(scene, tmp_path / "a", workers=1)
    assert res.n_resumed == ref.n_points and res.rejected == ()
    for name in ("sweep.json", "sweep.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (done / name).read_bytes()


def test_a_two_spring_point_file_is_not_taken_for_a_coupled_one(coupled_sweep, tmp_path):
    """The model is in the point's key: a two-spring sweep of the same grid in the same folder computes its own
    points and leaves the coupled ones alone."""
    import shutil

    scene, done, ref = coupled_sweep
    shutil.copytree(done, tmp_path / "a")
    two = replace(scene, sweep={"model": "two-springs", **scene.sweep})
    res = run_sweep(two, tmp_path / "a", workers=1)
    assert res.n_resumed == 0 and res.n_computed == ref.n_points
    assert "two_spring_area" not in res.maps
    np.testing.assert_array_equal(res.maps["area"], ref.maps["two_spring_area"])
