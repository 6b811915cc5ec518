"""The thesis figures: each module is imported (its data computed at a small size), checked against
the figure's claim, and drawn."""
import importlib
import json
import math
import os

import numpy as np
import pytest

from calibration.cli import main
from reduced import figures
from common.io import temporaries


@pytest.mark.parametrize("name", figures.FIGURES)
def test_figure_draws(name, tmp_path):
    path = figures.make(name, str(tmp_path))
    assert os.path.getsize(path) > 10_000
    assert temporaries(tmp_path) == []  # the atomic writer's own naming (common.io.TEMP_GLOB)


def test_fig_3_2a_flexible_regions_contain_more_than_the_rigid_wedges():
    data = importlib.import_module("reduced.figures.fig3_2a").DATA
    for deg in (45, 30):
        flex, rigid = data[deg]
        assert flex.area > 3 * rigid.area
    # the 30 deg seta has the wider region (Fig. 3.2a: blue beyond red)
    assert data[30][0].area > data[45][0].area


def test_fig_3_2b_robustness_rises_as_the_seta_softens_where_regions_close():
    """A region is open exactly where theta0 <= 1/(6 lam k) (the f_n = 0 boundary rotation would pass the
    flat seta); where closed, softer setae are more robust at every angle."""
    mod = importlib.import_module("reduced.figures.fig3_2b")
    data = mod.DATA
    th = np.radians(data["theta0_deg"])
    for k in mod.STIFFNESSES:
        open_expected = th <= 1 / (6 * mod.LAM * k)
        assert np.array_equal(np.isnan(data["robustness"][k]), open_expected), k
    rob = data["robustness"]
    order = [rob["rigid"], rob[0.3], rob[0.15], rob[0.075], rob[0.0375]]
    for a, b in zip(order[:-1], order[1:]):
        ok = np.isfinite(a) & np.isfinite(b)
        assert ok.sum() >= 8 and np.all(b[ok] > a[ok])


def test_fig_3_6c_the_region_shrinks_when_k_c_doubles_and_grows_when_k_g_doubles():
    d = importlib.import_module("reduced.figures.fig3_6c").DATA
    assert d["2 k_c"].area < d["base"].area
    assert d["k_g / 2"].area < d["base"].area


@pytest.mark.parametrize("tag", ["a", "b", "c"])
def test_fig_3_7_maps_store_energy_and_their_regions_match_the_mask(tag):
    d = importlib.import_module(f"reduced.figures.fig3_7{tag}").DATA
    emap, region = d["map"], d["region"]
    assert np.all(np.isfinite(emap.energy[emap.stuck])) and np.all(emap.energy[emap.stuck] >= 0)
    # grid points well inside the sampled boundary are stuck
    ft, fn = np.meshgrid(emap.f_t, emap.f_n)
    lo = np.interp(fn, region.f_n, region.f_t_min)
    hi = np.interp(fn, region.f_n, region.f_t_max)
    inside = (ft > lo + 0.02) & (ft < hi - 0.02) & (fn > region.f_n[0]) & (fn < 0.98)
    inside &= np.isfinite(lo) & np.isfinite(hi)
    assert inside.sum() > 100 and np.all(emap.stuck[inside])


def test_seta_region_cli_writes_csv_json_png(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["region", "--model", "gecko", "--theta0", "45", "--eta", "0.1", "--k-t", "5",
                 "--n", "120", "--out", str(out)]) == 0
    doc = json.loads((out / "region.json").read_text())
    from reduced import GeckoSeta

    ref = GeckoSeta(math.pi / 4, 10, 0.0375, eta=0.1, k_t=5).adhesion_region(n=120)
    assert doc["area"] == pytest.approx(ref.area, rel=1e-12)
    assert doc["robustness"] == pytest.approx(ref.robustness, rel=1e-9)
    assert doc["parameters"]["theta0_deg"] == pytest.approx(45)
    rows = (out / "region.csv").read_text().splitlines()
    assert rows[0].startswith("f_n,f_t_min") and len(rows) == len(ref.f_n) + 1
    assert (out / "region.png").stat().st_size > 10_000
    assert "robustness" in capsys.readouterr().out


def test_seta_region_cli_reports_bad_values(tmp_path, capsys):
    assert main(["region", "--model", "spring", "--k", "1,2", "--out", str(tmp_path)]) == 2
    assert "--k: expected a number or three numbers k1,k2,k3, got '1,2'" in capsys.readouterr().err
    assert main(["region", "--theta0", "95", "--out", str(tmp_path)]) == 2
    assert "theta0" in capsys.readouterr().err


def test_seta_figures_cli(tmp_path, capsys):
    assert main(["figures", "--only", "fig3_6a", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "fig3_6a.png").exists()
    assert "[1/1]" in capsys.readouterr().out


def test_outputs_get_the_usual_file_permissions(tmp_path):
    """Atomic writes go through a 0600 temporary file; the result must be readable like any plain file."""
    import stat

    from common.io import _umask, write_text

    p = write_text(str(tmp_path / "x.txt"), "hello")
    assert stat.S_IMODE(os.stat(p).st_mode) == 0o666 & ~_umask()
    assert [f.name for f in tmp_path.iterdir()] == ["x.txt"]
