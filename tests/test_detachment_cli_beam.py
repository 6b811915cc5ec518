"""``seta detachment --model beam``: the 1-D beam + rigid pad region on the command line."""
import argparse
import json

import numpy as np
import pytest

from calibration.detachment_cli import add_parsers

from scenes import CONTACT, RECTANGLE, toml


def _run(argv, capsys):
    parser = argparse.ArgumentParser()
    add_parsers(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["detachment", *argv])
    assert args.func(args) == 0
    return json.loads(capsys.readouterr().out)


def test_beam_model_json_matches_the_library(tmp_path, capsys):
    from fem.beampad import BeamPad
    from fem.tables import contact_from_table, seta_from_table
    from fem.rays import star_metrics

    scene = tmp_path / "s.toml"
    scene.write_text(toml("seta", RECTANGLE) + toml("contact", CONTACT))
    out = _run([str(scene), "--model", "beam", "--rays", "8", "--json", "--quiet"], capsys)
    assert out["model"] == "beam" and out["rays"] == 8 and len(out["status"]) == 8 and out["seconds"] > 0
    ok = [s == "detached" for s in out["status"]]
    pts = np.column_stack([out["f_t"], out["f_n"]])
    # the same boundary points from the library along the same directions
    seta, contact = seta_from_table(RECTANGLE, "s"), contact_from_table(CONTACT, "s")
    d = pts / np.hypot(*pts.T)[:, None]
    region = BeamPad(seta, contact).adhesion_region(d)
    np.testing.assert_allclose(np.column_stack([region.f_t, region.f_n])[ok], pts[ok], rtol=1e-5)
    poly = pts[ok]
    assert out["area"] == pytest.approx(star_metrics(poly, poly[:0])[0], rel=1e-12) and out["area"] > 0


def test_beam_model_takes_the_default_scene_and_refuses_vtk(capsys, tmp_path):
    out = _run(["--model", "beam", "--rays", "4", "--json", "--quiet"], capsys)  # circular section: beam only
    assert out["model"] == "beam" and len(out["status"]) == 4
    parser = argparse.ArgumentParser()
    add_parsers(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["detachment", "--model", "beam", "--vtk", str(tmp_path / "v"), "--quiet"])
    with pytest.raises(ValueError, match="--vtk"):
        args.func(args)
