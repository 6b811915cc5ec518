"""Inverse design (issue 4, item 6): round trip to a known geometry, infeasible targets, robustness, bad input."""
import json
import math

import pytest

from calibration.calibrate import calibrate
from calibration.cli import main
from calibration.design import DesignSpec, design
from calibration.parameters import changed
from calibration.scene import load_scene
from fem import stiffness

from scenes import CONTACT_TOML, SETA_TOML, assert_rejected

FE = "[fe]\nelements = 12\n[region]\nn = 40\n"


@pytest.fixture()
def scene(tmp_path):
    p = tmp_path / "design.toml"
    p.write_text(SETA_TOML + CONTACT_TOML + FE)
    return load_scene(str(p))


def known(scene, **params):
    seta, contact = scene.seta, scene.contact
    for k, v in params.items():
        seta, contact = changed(seta, contact, k, v)
    return calibrate(stiffness(seta, order=scene.fe.order, n_elements=scene.fe.elements), contact)


def test_round_trip_recovers_a_known_geometry(scene):
    """Design for the (eta, k_c) of taper 0.5, modulus 2.3 GPa and get that geometry back.

    eta depends on the taper only (a uniform modulus scales K_c and K_g alike), k_c on both: the map
    (taper, modulus) -> (eta, k_c) is one-to-one, so the round trip is well posed."""
    truth = {"taper": 0.5, "modulus": 2.3e9}
    cal = known(scene, **truth)
    spec = DesignSpec("targets", {"eta": cal.eta, "k_c": cal.k_c},
                      {"taper": (0.1, 1.0), "modulus": (0.5e9, 20e9)}, tolerance=1e-6, starts=2)
    res = design(scene, spec)
    assert res.feasible and res.active_bounds == {}
    assert res.parameters["taper"] == pytest.approx(truth["taper"], rel=1e-6)  # the design's tolerance
    assert res.parameters["modulus"] == pytest.approx(truth["modulus"], rel=1e-6)  # the design's tolerance
    assert max(abs(v) for v in res.rel_errors.values()) < 1e-6
    assert res.evaluations > 2


def test_targets_design_returns_the_best_evaluated_point(scene):
    spec = DesignSpec("targets", {"eta": 0.1}, {"taper": (0.6, 1.0)}, tolerance=1e-3, starts=2)
    res = design(scene, spec)

    def cost(out):
        return math.log(out["eta"] / 0.1) ** 2

    assert cost(res.achieved) == min(cost(out) for _, out in res.history)
    assert (res.parameters, res.achieved) in res.history


def test_infeasible_target_is_reported(scene):
    # eta = 0.1 needs taper ~0.17 (beta_m = 11, docs/model.md); a taper of at least 0.6 cannot reach it
    spec = DesignSpec("targets", {"eta": 0.1}, {"taper": (0.6, 1.0)}, tolerance=1e-3, starts=2)
    res = design(scene, spec)
    assert not res.feasible and res.active_bounds == {"taper": "low"}
    assert res.rel_errors["eta"] > 0.5 and "NOT feasible" in res.message
    # the closest point is the bound itself
    assert res.achieved["eta"] == pytest.approx(known(scene, taper=0.6).eta, rel=1e-9)  # the same FE solve twice


def test_robustness_objective_improves_on_the_starts(scene):
    spec = DesignSpec("robustness", {}, {"taper": (0.4, 1.0)}, starts=2)
    res = design(scene, spec)
    assert res.feasible and res.achieved["closed"]
    valid = [out["robustness"] for _, out in res.history if out["closed"]]
    # the best closed region evaluated, exactly: the optimiser's last iterate can be a hair worse than a
    # finite-difference probe (scipy 1.17: 0.3626272 returned against 0.3626763 evaluated)
    assert res.achieved["robustness"] == max(valid)
    assert (res.parameters, res.achieved) in res.history
    assert res.achieved["robustness"] > valid[0]  # better than the first start (the box centre)
    # a circle of that radius fits in the region: pi r^2 <= area
    assert math.pi * res.achieved["robustness"] ** 2 <= res.achieved["area"]


@pytest.mark.parametrize("optimiser", ["minimize", "least_squares"])
def test_design_returns_the_best_point_evaluated_whatever_the_optimiser_answers(scene, monkeypatch, optimiser):
    """An optimiser that answers with its starting point (worse than points it evaluated after it): the design
    still returns the best point evaluated (it had returned the optimiser's answer: on scipy 1.17 the last
    L-BFGS-B iterate, 0.3626272, against 0.3626763 evaluated)."""
    import numpy as np
    import scipy.optimize as so

    real = getattr(so, optimiser)

    def answers_its_start(fun, x0, **kw):
        r = real(fun, x0, **kw)
        r.x = np.array(x0, dtype=float)
        if optimiser == "minimize":
            r.fun = fun(r.x)
        else:
            r.cost = 0.5 * float(np.sum(fun(r.x) ** 2))
        return r

    monkeypatch.setattr(so, optimiser, answers_its_start)
    if optimiser == "minimize":
        res = design(scene, DesignSpec("robustness", {}, {"taper": (0.4, 1.0)}, starts=1))
        valid = [out["robustness"] for _, out in res.history if out["closed"]]
        assert res.achieved["robustness"] == max(valid) > valid[0]
    else:
        res = design(scene, DesignSpec("targets", {"eta": 0.3}, {"taper": (0.2, 1.0)}, starts=1))
        errs = [abs(math.log(out["eta"] / 0.3)) for _, out in res.history]
        assert abs(math.log(res.achieved["eta"] / 0.3)) == min(errs) < errs[0]
    assert (res.parameters, res.achieved) in res.history


def test_low_energy_detachment_limit_trades_robustness(scene):
    free = design(scene, DesignSpec("robustness", {}, {"taper": (0.4, 1.0)}, starts=1))
    limit = 0.5 * free.achieved["detach_energy"]
    held = design(scene, DesignSpec("robustness", {}, {"taper": (0.4, 1.0)}, starts=1, max_detach_energy=limit))
    assert held.feasible and held.achieved["detach_energy"] <= limit * 1.01
    assert held.achieved["robustness"] < free.achieved["robustness"]
    with pytest.raises(ValueError, match="max_detach_energy"):
        DesignSpec("targets", {"eta": 0.1}, {"taper": (0.2, 1.0)}, max_detach_energy=0.1)


@pytest.mark.parametrize("table, key", [
    ("[design]\ncolour = 1\n", "colour"),
    ("[design]\n[design.targets]\nfoo = 1.0\n[design.bounds]\ntaper = [0.1, 1.0]\n", "foo"),
    ("[design]\n[design.targets]\neta = 0.1\n[design.bounds]\ntaper = [1.0, 0.1]\n", "taper"),
    ("[design]\n[design.targets]\neta = 0.1\n", "bounds"),
    ("[design]\nobjective = 'fastest'\n[design.bounds]\ntaper = [0.1, 1.0]\n", "objective"),
])
def test_bad_design_tables(tmp_path, table, key):
    assert_rejected(tmp_path, table, key)


def test_design_cli(tmp_path, capsys):
    p = tmp_path / "d.toml"
    p.write_text(SETA_TOML + CONTACT_TOML + FE + "[design]\nstarts = 1\n[design.targets]\neta = 0.2\n"
                 "[design.bounds]\ntaper = [0.1, 1.0]\n")
    assert main(["design", str(p), "--json", "--out", str(tmp_path / "o")]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["feasible"] and abs(d["rel_errors"]["eta"]) < 0.01
    assert json.loads((tmp_path / "o" / "design.json").read_text())["parameters"] == d["parameters"]
