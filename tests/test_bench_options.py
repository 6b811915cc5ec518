"""The benchmarks' integer options are refused in one line when out of range (``--repeat -1`` ended in a traceback,
``--repeat 0`` in a table of NaN), before any work starts: ``timing.at_least`` as the options' type, ``timing.Parser``
(argparse without the usage block) as their parser."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"
sys.path.insert(0, str(BENCH))

from timing import at_least  # noqa: E402


def test_at_least_takes_the_integers_from_its_minimum_and_refuses_the_rest():
    import argparse

    assert at_least(1)("3") == 3 and at_least(0)("0") == 0 and at_least(2)("2") == 2
    for minimum, text in ((1, "0"), (1, "-1"), (2, "1"), (1, "1.5"), (1, "five"), (0, "")):
        with pytest.raises(argparse.ArgumentTypeError, match=f"^expected an integer >= {minimum}, got "):
            at_least(minimum)(text)


def _integer_options():
    """``(script, option, type expression)`` of every ``add_argument`` whose ``type`` is an integer type."""
    out = []
    for path in sorted(BENCH.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "add_argument":
                for kw in node.keywords:
                    text = ast.unparse(kw.value)
                    if kw.arg == "type" and (text == "int" or text.startswith("at_least")):
                        out.append((path.name, ast.unparse(node.args[0]), text))
    return out


def test_no_benchmark_takes_a_bare_int():
    options = _integer_options()
    assert len(options) >= 20, options  # the scan finds them
    bare = [o for o in options if o[2] == "int"]
    assert not bare, f"integer options without a range (use timing.at_least): {bare}"
    # and each script with one parses with timing.Parser (one line, no usage block)
    for script in sorted({o[0] for o in options}):
        text = (BENCH / script).read_text(encoding="utf-8")
        assert "Parser(" in text and "argparse.ArgumentParser(" not in text, script


@pytest.mark.parametrize("script, args", [
    ("bench_coupled_calibration.py", ["--repeat", "-1"]),
    ("bench_coupled_calibration.py", ["--repeat", "0"]),
    ("bench_reduced.py", ["--repeat", "0"]),
    ("bench_pad.py", ["--n", "1"]),
])
def test_an_out_of_range_count_is_one_line_and_no_work(script, args):
    run = subprocess.run([sys.executable, str(BENCH / script), *args], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2, (run.stdout, run.stderr)
    lines = run.stderr.strip().splitlines()  # one line: no traceback, no usage block
    assert len(lines) == 1 and lines[0].startswith(f"{script}: error: argument {args[0]}: expected an integer >= "), lines
    assert not run.stdout, run.stdout
