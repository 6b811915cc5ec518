"""The import rule of docs/architecture.md, read from the source with ``ast`` (lazy in-function imports included).

    calibration ---> fem -----> common
         |  `-----------------> common
         `------> reduced ----> common

``common`` imports none of the project's packages; ``fem`` and ``reduced`` import only ``common``; ``calibration``
may import all three. No package imports upward, and no two modules import each other, directly or in a ring.
"""
import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: package -> the project packages it may import (besides itself)
ALLOWED = {"common": set(), "fem": {"common"}, "reduced": {"common"}, "calibration": {"common", "fem", "reduced"}}


def _modules() -> dict:
    """Dotted module name -> path, for every module of the four packages."""
    out = {}
    for pkg in ALLOWED:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


def _imported(name: str, path: pathlib.Path) -> set:
    """Dotted names imported anywhere in the module (top level, functions, methods), relative ones resolved."""
    found = set()
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package[:len(package) - node.level + 1] + ([node.module] if node.module else []))
            found.add(base)
            found.update(f"{base}.{a.name}" for a in node.names)
    return found


MODULES = _modules()
GRAPH = {m: {t for t in _imported(m, p) if t in MODULES and t != m} for m, p in MODULES.items()}


def test_the_walk_sees_lazy_and_relative_imports():
    # calibration.model_error imports fem.beampad inside hierarchy(), fem.solver imports .clamped at the top
    assert "fem.beampad" in GRAPH["calibration.model_error"]
    assert "fem.clamped" in GRAPH["fem.solver"]
    assert len(MODULES) > 60  # every module was found, not only a package's __init__


@pytest.mark.parametrize("package", sorted(ALLOWED))
def test_no_package_imports_upward(package):
    wrong = sorted(f"{m} -> {t}" for m, targets in GRAPH.items() if m.split(".")[0] == package
                   for t in targets if t.split(".")[0] not in ALLOWED[package] | {package})
    assert not wrong, f"{package} may import only {sorted(ALLOWED[package])}; found: {wrong}"


def test_no_package_reaches_into_another_packages_private_modules():
    wrong = sorted(f"{m} -> {t}" for m, targets in GRAPH.items() for t in targets
                   if t.split(".")[0] != m.split(".")[0] and any(p.startswith("_") for p in t.split(".")[1:]))
    assert not wrong, wrong


def test_no_import_cycle_between_modules():
    # an import of one's own package (``from . import x`` reads the __init__) is not a cycle: skip ancestors
    edges = {m: {t for t in ts if not m.startswith(t + ".")} for m, ts in GRAPH.items()}
    state, stack, cycles = {}, [], []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for t in sorted(edges[m]):
            if state.get(t) == "open":
                cycles.append(" -> ".join(stack[stack.index(t):] + [t]))
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = "done"

    for m in sorted(edges):
        if m not in state:
            visit(m)
    assert not cycles, cycles


def test_the_setae_have_the_geometry_their_models_read():
    from fem.beamspec import BeamSpec
    from fem.continuum import ArcStrip, MicroSeta
    from fem.continuum.geometry import Strip
    from fem.seta import BeamSeta, Centreline, Seta

    seta = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6, diameter=None)
    for obj in (seta, BeamSpec(seta, EI_=1e-12)):
        assert isinstance(obj, BeamSeta)
    for obj in (ArcStrip(), MicroSeta(seta)):
        assert isinstance(obj, Strip) and not isinstance(obj, BeamSeta)  # no section stiffnesses: not a beam
    assert not isinstance(object(), Centreline)


def test_the_reduced_models_state_the_contract_the_solvers_read():
    import math

    from reduced import GeckoSeta, RigidSeta, SpringSeta
    from reduced import FlexibleSeta
    from reduced.spring_laws import SpringLaw

    flexible = (GeckoSeta(0.7, 10.0, 0.05, eta=0.1, k_t=5.0), SpringSeta(0.7, 10.0, 0.05),
                SpringSeta(0.7, 10.0, (0.05, 0.01, 0.02)))
    for model in flexible:
        assert isinstance(model, FlexibleSeta) and isinstance(model.spring_law, SpringLaw)
    assert flexible[0].pad_share == 0.1 / 1.1 and flexible[0].tensile_stiffness == 5.0
    assert flexible[1].pad_share == 1.0 and flexible[1].tensile_stiffness == math.inf  # free root, inextensible
    assert not isinstance(RigidSeta(0.7, 10.0), FlexibleSeta)  # no bending: no spring law


def test_no_test_module_imports_another():
    # shared scene tables live in tests/scenes.py, a plain module
    tests = ROOT / "tests"
    wrong = sorted(f"{p.name} -> {t}" for p in tests.glob("test_*.py")
                   for t in _imported(p.stem, p) if t.split(".")[0].startswith("test_"))
    assert not wrong, wrong
