"""``seta detachment`` through the argparse entry (registered directly here)."""
import argparse
import json

from calibration.detachment_cli import add_parsers

from scenes import CONTACT, RECTANGLE, toml


def test_detachment_command(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text(toml("seta", RECTANGLE) + toml("contact", {**CONTACT, "pad_width": 11e-6})
                     + "[continuum]\nmesh = [12, 2, 2]\n")
    parser = argparse.ArgumentParser()
    add_parsers(parser.add_subparsers(dest="command"))
    csv = tmp_path / "r.csv"
    args = parser.parse_args(["detachment", str(scene), "--rays", "6", "--workers", "1", "--json",
                              "--csv", str(csv)])
    assert args.func(args) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert "rays detached" in captured.err  # progress goes to stderr, the JSON alone to stdout
    assert len(out["f_t"]) == 6 and set(out["status"]) <= {"detached", "open", "failed"}
    assert csv.read_text().count("\n") == 7
    # the CSV lists every ray with its status, in the JSON's order (only "detached" rows are boundary points)
    rows = [line.split(",") for line in csv.read_text().splitlines()[1:]]
    assert [r[2] for r in rows] == out["status"]
    assert [float(r[0]) for r in rows] == [float(f"{v:.8g}") for v in out["f_t"]]
