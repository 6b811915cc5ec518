"""The README's test command is the one CI runs, and its library example runs."""
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _read(*parts):
    with open(os.path.join(ROOT, *parts), encoding="utf-8") as fh:
        return fh.read()


def test_ci_runs_the_readme_test_command():
    readme = _read("README.md")
    blocks = re.findall(r"```bash\n(.*?)\n```", readme, flags=re.S)
    assert len(blocks) >= 2
    test_command = blocks[1].strip()
    assert "pytest" in test_command
    ci = [line.strip() for line in _read(".ci", "run").splitlines()]
    assert test_command in ci


def test_readme_library_example_runs():
    readme = _read("README.md")
    code = re.findall(r"```python\n(.*?)\n```", readme, flags=re.S)[0]
    exec(compile(code, "README.md", "exec"), {})
