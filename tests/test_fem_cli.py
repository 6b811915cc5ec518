"""``seta stiffness`` and ``seta solve`` through calibration.cli.main (issue 3, item 9)."""
import json

import pytest

from calibration.cli import main
from fem import Contact, Seta, solve, stiffness

import scenes
from scenes import toml

SCENE = (toml("seta", {**scenes.SETA, "modulus": 1.5e9, "shear_coefficient": 0.9})
         + toml("contact", {**scenes.CONTACT, "pad_width": 11e-6}))
SETA = Seta(modulus=1.5e9, shear_coefficient=0.9)


@pytest.fixture()
def scene(tmp_path):
    return scenes.write(tmp_path, SCENE)


def test_stiffness_json(scene, capsys):
    assert main(["stiffness", scene, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("K_f", "K_m", "K_c", "K_g", "K_t", "beta_f", "beta_m", "eta", "compliance", "couplings", "seconds",
                "dimensionless"):
        assert key in d, key
    assert set(d["dimensionless"]) == {"k_f", "k_m", "k_c", "k_g", "k_t", "eta", "lam", "theta0_deg"}
    k = stiffness(SETA)
    assert d["K_c"] == pytest.approx(k.K_c, rel=1e-12)
    assert d["dimensionless"]["k_t"] == pytest.approx(k.dimensionless(Contact())["k_t"], rel=1e-12)
    assert d["dimensionless"]["theta0_deg"] == pytest.approx(45.0)
    assert len(d["compliance"]) == 3 and len(d["compliance"][0]) == 3
    assert 0 < d["seconds"] < 10


def test_stiffness_table(scene, capsys):
    assert main(["stiffness", scene]) == 0
    out = capsys.readouterr().out
    assert "K_c" in out and "eta" in out and "Maxwell-Betti" in out


def test_solve_json_and_vtk(scene, tmp_path, capsys):
    vtk = tmp_path / "vtk"
    assert main(["solve", scene, "--tension", "1e-6", "--shear", "4e-6", "--moment", "1e-11", "--steps", "3",
                 "--vtk", str(vtk), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ref = solve(SETA, 1e-6, 4e-6, 1e-11, steps=3, order=3)  # the command line default order, as `seta stiffness`
    assert d["chord_rotation"] == pytest.approx(ref.chord_rotation, rel=1e-12)
    assert d["tip_rotation"] == pytest.approx(ref.tip_rotation, rel=1e-12)
    assert d["chord_strain"] == pytest.approx(ref.chord_strain, rel=1e-12)
    assert len(d["tip_displacement"]) == 2 and d["steps"][-1]["load_factor"] == 1.0
    assert (vtk / "seta.pvd").exists()


def test_solve_table(scene, capsys):
    assert main(["solve", scene, "--shear", "1e-6"]) == 0
    out = capsys.readouterr().out
    assert "chord_rotation" in out and "tip_displacement" in out and "load factor" in out


@pytest.mark.parametrize(
    "args, words",
    [(["solve", "{scene}", "--steps", "0"], "--steps"), (["solve", "{scene}", "--steps", "-2"], "--steps"),
     (["stiffness", "missing.toml"], "not found"), (["stiffness", "{bad}"], "'colour'")],
)
def test_cli_errors(scene, tmp_path, capsys, args, words):
    bad = tmp_path / "bad.toml"
    bad.write_text(SCENE.replace('shape = "arc"', 'shape = "arc"\ncolour = "red"'))
    argv = [a.format(scene=scene, bad=str(bad)) for a in args]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert words in err, err


def test_negative_loads_in_scientific_notation(scene, capsys):
    """``--shear -1e-7`` is a value, not an option (argparse alone rejects it)."""
    assert main(["solve", scene, "--shear", "-1e-7", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["loads"]["shear"] == -1e-7 and out["chord_rotation"] < 0


def test_loads_on_held_tip_dofs_are_refused(scene, capsys):
    assert main(["solve", scene, "--tension", "1e-6", "--tip", "pinned"]) == 2
    assert "tip = 'pinned'" in capsys.readouterr().err
    assert main(["solve", scene, "--moment", "1e-12", "--tip", "guided"]) == 2
    assert "tip = 'guided'" in capsys.readouterr().err
