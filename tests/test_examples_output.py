"""Examples write under the folder they are given (default ./seta-out/NAME), never into the repository's files."""
import ast
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = sorted(f for f in os.listdir(os.path.join(ROOT, "examples")) if f.endswith(".py") and f != "_output.py")
WRITERS = ("write_text", "write_bytes", "savefig", "write_series", "atomic", "open", ".plot")


def _main_block(tree):
    for node in tree.body:
        if isinstance(node, ast.If) and "__main__" in ast.unparse(node.test):
            return ast.unparse(node)
    return ""


@pytest.mark.parametrize("name", EXAMPLES)
def test_an_example_that_writes_takes_an_output_folder(name):
    text = open(os.path.join(ROOT, "examples", name), encoding="utf-8").read()
    main = _main_block(ast.parse(text))
    writes = any(f"{w}(" in main for w in WRITERS) or "main(" in main or "series(" in main
    if writes:
        assert "parser(" in main or '"--out"' in text, f"{name} writes files but takes no --out folder"
    assert "parents[1]" not in text and '"docs"' not in text, f"{name} writes into the repository"


def test_output_parser_defaults_under_seta_out(tmp_path):
    sys.path.insert(0, os.path.join(ROOT, "examples"))
    try:
        from _output import parser
    finally:
        sys.path.pop(0)
    assert str(parser("x", "d").parse_args([]).out) == os.path.join("seta-out", "x")
    assert parser("x", "d").parse_args(["--out", str(tmp_path)]).out == tmp_path


def test_an_example_writes_where_it_is_told(tmp_path):
    run = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "fem_deep_arch.py"), "--out", str(tmp_path)],
                         capture_output=True, text=True, cwd=tmp_path, timeout=300,
                         env={**os.environ, "MPLBACKEND": "Agg"})
    assert run.returncode == 0, run.stderr[-2000:]
    assert os.listdir(tmp_path) == ["fem_deep_arch.png"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_an_example_that_takes_arguments_reports_errors_in_one_line(name):
    # the parser is _output's (one line for a bad argument) and the work runs through _output.run (one line for a
    # library error: bad input, a solver that stopped, a full disk)
    text = open(os.path.join(ROOT, "examples", name), encoding="utf-8").read()
    assert "argparse.ArgumentParser(" not in text, f"{name} builds its own parser: use _output.parser"
    main = _main_block(ast.parse(text))
    if "parse_args(" in main or "main(" in main:
        guarded = "run(" in main or "guarded(" in main
        assert guarded, f"{name}: its work does not run through _output.run"


def _run(args, tmp_path, **env):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=tmp_path, timeout=300,
                          env={**os.environ, "MPLBACKEND": "Agg", **env})


def test_a_library_error_in_an_example_is_one_line_and_the_commands_exit_code(tmp_path):
    # the mesh is MeshSpec's to refuse (n_along >= 4): one line naming it, exit code 2 (bad input), no traceback
    example = os.path.join(ROOT, "examples", "detachment_criteria.py")
    run = _run([example, "--mesh", "2", "1", "1", "--out", str(tmp_path)], tmp_path)
    lines = run.stderr.strip().splitlines()
    assert run.returncode == 2 and len(lines) == 1, run.stderr
    assert lines[0].startswith("examples/detachment_criteria.py: error:") and "n_along = 2" in lines[0], lines
    assert "Traceback" in _run([example, "--mesh", "2", "1", "1"], tmp_path, SETA_DEBUG="1").stderr
    bad = _run([example, "--rays", "2"], tmp_path)
    assert bad.returncode == 2 and "expected an integer >= 3, got '2'" in bad.stderr and "usage" not in bad.stderr
    assert os.listdir(tmp_path) == []
