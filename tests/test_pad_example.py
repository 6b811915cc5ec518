"""examples/pad_comparison.py's command line: a bad argument is one line naming it, what is allowed and what was
given, with exit code 2 (no traceback)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "pad_comparison.py"


@pytest.mark.parametrize("argv, message", [
    (["--setae", "foo"], "argument --setae: invalid choice: 'foo' (choose from 'default strip"),
    (["--mesh", "0", "6", "6"], "argument --mesh: expected an integer >= 1, got '0'"),
    (["--joint-height", "-1"], "argument --joint-height: expected a finite number >= 0, got '-1'"),
    (["fe", "--measures", "x"], "argument --measures: invalid choice: 'x'"),
    (["bogus"], "expected options, 'fe [options]' or 'coupled', got 'bogus'"),
    # no names, and meshes the 2-D model refuses (fem.continuum.MeshSpec's minimums): tracebacks before
    (["--setae"], "argument --setae: expected at least one argument"),
    (["fe", "--setae"], "argument --setae: expected at least one argument"),
    (["fe", "--measures"], "argument --measures: expected at least one argument"),
    (["--mesh", "2", "1", "1"], "argument --mesh: 2 1 1: MeshSpec: n_along = 2, allowed an integer >= 4"),
    (["fe", "--mesh", "3", "6", "6"], "argument --mesh: 3 6 6: MeshSpec: n_along = 3, allowed an integer >= 4"),
    (["--fine-mesh", "3", "1", "1"], "argument --fine-mesh: 3 1 1: MeshSpec: n_along = 3"),
])
def test_bad_arguments_are_one_line_and_exit_2(argv, message):
    out = subprocess.run([sys.executable, str(EXAMPLE), *argv], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("examples/pad_comparison.py") and message in lines[0], lines


def test_the_examples_cache_is_keyed_by_the_code_that_computed_it(tmp_path, monkeypatch):
    # keyed by repr of the inputs alone before: an edited solver or calibration was served the results of the code
    # before it. Now a change of the package version or the fem sources (calibration.cache.code_version, as the
    # project's cache), of reduced/common (derived_version) or calibration/coupled.py for a table, or of the layout,
    # is a new key: the entry of the previous code is not read
    import importlib

    import numpy as np

    sys.path.insert(0, str(EXAMPLE.parent))
    example = importlib.import_module("pad_comparison")
    from fem import Contact, Seta

    seta, contact = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6), Contact()
    d = np.array([[0.0, 1.0], [1.0, 0.0]])
    stored = {"directions": d.tolist(), "stored by": "the code before"}
    key = example._key(example.continuum_setup(seta, contact, "averaged"), d, example.ADAPTIVE)
    (tmp_path / f"fe_averaged_{key}.json").write_text(json.dumps(stored))
    assert example.fe_region(seta, contact, "averaged", cache=tmp_path, directions=d, compute=False) == stored
    keys = {kind: example.cache_key(kind, inputs="the same") for kind in ("fe", "beam", "coupled")}
    import calibration.cache
    import calibration.derived

    monkeypatch.setattr(calibration.cache, "code_version", lambda: "another version+fem.0123456789abcdef")
    assert example.fe_region(seta, contact, "averaged", cache=tmp_path, directions=d, compute=False) is None
    assert all(example.cache_key(kind, inputs="the same") != keys[kind] for kind in keys)
    monkeypatch.undo()
    monkeypatch.setattr(calibration.derived, "derived_version", lambda: "numpy x, scipy y+src.0")
    assert example.cache_key("coupled", inputs="the same") != keys["coupled"]
    assert example.cache_key("fe", inputs="the same") == keys["fe"]  # the FE regions do not depend on it
    monkeypatch.undo()
    monkeypatch.setattr(example, "CACHE_LAYOUT", example.CACHE_LAYOUT + 1)
    assert all(example.cache_key(kind, inputs="the same") != keys[kind] for kind in keys)
