"""The docs say what the code does now: numbers regenerated from the code compared with the ones printed, the
exit-code table, links that resolve, no machine-specific paths."""
import os
import re

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = [os.path.join(ROOT, "README.md")] + sorted(
    os.path.join(ROOT, "docs", f) for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))


def _read(path):
    with open(path, encoding="utf-8") as fh:
        return fh.read()


@pytest.mark.parametrize("path", DOCS, ids=os.path.basename)
def test_no_machine_specific_paths(path):
    text = _read(path)
    for bad in ("/tmp/venv", "/work/", "/root/", "/home/"):
        assert bad not in text, f"{os.path.basename(path)} mentions {bad}"


@pytest.mark.parametrize("path", DOCS, ids=os.path.basename)
def test_relative_links_resolve(path):
    for target in re.findall(r"\]\(([^)#:]+?)(?:#[^)]*)?\)", _read(path)):
        assert os.path.exists(os.path.join(os.path.dirname(path), target)), f"{os.path.basename(path)}: {target}"


def test_seta_run_block_in_calibration_md_is_what_seta_run_prints(default_results):
    """docs/calibration.md shows `seta run`'s result lines; they must be today's (regenerate: `seta run`)."""
    from calibration.commands import result_lines

    text = _read(os.path.join(ROOT, "docs", "calibration.md"))
    block = text.split("```\nseta run: default_scene.toml (embedded)")[1].split("```")[0]
    shown = [line for line in block.splitlines()[1:] if line.strip()]
    assert shown == result_lines(default_results)


def test_exit_code_table_in_cli_md_is_the_code():
    from calibration.cli import EXIT_CODES

    text = _read(os.path.join(ROOT, "docs", "cli.md"))
    table = dict(re.findall(r"^\| (\d+) \| ([^|]+?)(?::| \|)", text, re.M))
    codes = {int(k): v.strip() for k, v in table.items()}
    assert set(codes) == set(EXIT_CODES.values())
    for kind, code in EXIT_CODES.items():
        assert kind == "ok" or kind.split()[0] in codes[code].lower(), (kind, code, codes[code])


def test_default_seta_numbers_in_fem_md_are_the_code():
    """docs/fem.md's "Default seta" paragraph: fem's Seta() with fem's Contact(), to the digits printed."""
    from fem import Contact, Seta, stiffness

    text = _read(os.path.join(ROOT, "docs", "fem.md"))
    para = text.split("Default seta (")[1].split("\n\n")[0]
    k = stiffness(Seta())
    d = k.dimensionless(Contact())
    values = {"K_f": k.K_f, "K_m": k.K_m, "K_c": k.K_c, "K_g": k.K_g, "K_t": k.K_t, "beta_f": k.beta_f,
              "beta_m": k.beta_m, "eta": k.eta, "k_c": d["k_c"], "k_g": d["k_g"], "k_t": d["k_t"], "lam": d["lam"]}
    found = dict(re.findall(r"`(\w+) = ([-+0-9.e]+)`", para))
    assert set(values) <= set(found), set(values) - set(found)
    for name, shown in found.items():
        digits = len(re.sub(r"[-+.]|e.*$", "", shown).lstrip("0"))
        assert float(f"{values[name]:.{digits}g}") == float(shown), (name, shown, values[name])
