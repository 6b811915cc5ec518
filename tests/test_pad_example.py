"""examples/pad_comparison.py's command line: a bad argument is one line naming it, what is allowed and what was
given, with exit code 2 (no traceback)."""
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
