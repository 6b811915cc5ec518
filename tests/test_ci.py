"""CI checks the declared minimum versions: every ``>=`` bound of pyproject.toml is pinned, at that version, in
``.ci/constraints-min.txt`` (the second CI job installs with it), and ``.ci/run`` resolves the newest versions."""
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _declared():
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    with open(os.path.join(ROOT, "pyproject.toml"), "rb") as fh:
        proj = tomllib.load(fh)["project"]
    reqs = list(proj["dependencies"]) + list(proj["optional-dependencies"]["test"])
    out = {}
    for r in reqs:
        if ";" in r:  # an environment marker (tomli on Python < 3.11): not installed here
            continue
        m = re.fullmatch(r"([A-Za-z0-9_.-]+)>=([0-9.]+)", r.strip())
        assert m, f"pyproject.toml: {r!r} has no plain '>=' lower bound"
        out[m.group(1).lower()] = m.group(2)
    return out


def _pinned():
    """The direct pins of the constraints file (those above its "# transitive" line)."""
    pins = {}
    with open(os.path.join(ROOT, ".ci", "constraints-min.txt")) as fh:
        for line in fh:
            if line.startswith("# transitive"):
                break
            line = line.split("#")[0].strip()
            if line:
                name, version = line.split("==")
                pins[name.lower()] = version
    return pins


def _same(a: str, b: str) -> bool:
    """Same release, a post-release (packaging fix, ``0.1.9.post1``) counting as its base release."""
    a, b = a.split(".post")[0], b.split(".post")[0]
    pa, pb = [int(x) for x in a.split(".")], [int(x) for x in b.split(".")]
    n = max(len(pa), len(pb))
    return pa + [0] * (n - len(pa)) == pb + [0] * (n - len(pb))


def test_every_declared_minimum_is_pinned_at_that_version():
    declared, pinned = _declared(), _pinned()
    assert set(declared) == set(pinned)
    for name, version in declared.items():
        assert _same(version, pinned[name]), f"{name}: pyproject says >={version}, constraints pin {pinned[name]}"


def test_ci_runs_a_newest_and_a_minimum_job():
    text = open(os.path.join(ROOT, ".ci", "run")).read()
    assert "PIP_UPGRADE=1 PIP_UPGRADE_STRATEGY=eager job newest" in text
    assert "PIP_CONSTRAINT=.ci/constraints-min.txt job minimum" in text and "all) newest && minimum" in text
