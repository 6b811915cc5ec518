"""Validation cases of issue 3 item 5 (examples/fem_*.py compute them; these tests check their errors)."""
import math

import numpy as np
import pytest

from fem import Seta, solve
from fem.beamspec import BeamSpec
from fem.path import follow
from fem.reference import elastica_tip_load, shoot


def test_elastica_closed_form_reproduces_mattiasson_table():
    import fem_elastica as ex

    for alpha, printed in ex.MATTIASSON.items():
        np.testing.assert_allclose(elastica_tip_load(alpha), printed, atol=0.6e-5)  # 5 printed digits


def test_elastica_fe_to_1e6():
    import fem_elastica as ex

    assert ex.err < 1e-6  # P3, 16 elements, at P L^2/EI = 1, 2, 5, 10


@pytest.mark.parametrize("order, ns, rate", [(1, (8, 16, 32), 2.0), (2, (4, 8, 16), 4.0), (3, (2, 4, 8), 6.0)])
def test_elastica_convergence_rates(order, ns, rate):
    # against the shooting solution of the same extensible, shearable beam (no inextensibility floor)
    geom = Seta(shape="straight", length=1.0, chord_angle=0.0, diameter=0.01, modulus=1.0)
    spec = BeamSpec(geom, EI_=1.0, EA_=1e4, GA_=1e4)  # the seta's slenderness, EA L^2/EI ~ 1e4
    ref = shoot(spec, [0.0, -5.0], guess=-1.2).tip_displacement
    errs = []
    for n in ns:
        sol = solve(spec, shear=5.0, steps=2, order=order, n_elements=n)
        errs.append(np.abs(sol.tip_displacement - ref).max())
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(rates > rate - 0.5), (errs, rates)


def test_full_circle():
    import fem_full_circle as ex

    assert ex.err < 1e-9  # tip back at the root, in units of L
    assert ex.rotation_err < 1e-9
    st = ex.solution.states[-1]
    # the beam starts along +x and the clockwise moment curls it about the centre (0, -R) below its root
    R = 1.0 / (2 * math.pi)
    centre = st.position[:, 0] + np.array([0.0, -R])
    radius = np.linalg.norm(st.position - centre[:, None], axis=0)
    # on the circle to the discretisation error (P2, 16 elements); the ends close exactly by symmetry
    np.testing.assert_allclose(radius, R, rtol=3e-5)
    finer = ex.full_circle(order=2, n_elements=32).states[-1].position
    r_fine = np.linalg.norm(finer - (finer[:, :1] + np.array([[0.0], [-R]])), axis=0)
    assert np.abs(r_fine / R - 1).max() < np.abs(radius / R - 1).max() / 8  # error falls at least like h^3


def test_deep_arch_limit_load_and_path_past_it():
    import fem_deep_arch as ex

    assert ex.err < 1e-2  # P R^2/EI = 8.97 (DaDeppo & Schmidt 1975); computed 8.9733
    assert ex.balance < 1e-8
    assert ex.lam.max() < ex.limit_load + 1e-3 * ex.limit_load
    assert ex.lam[-1] < 0.6 * ex.lam.max()  # followed past the limit point, down the unstable branch
    assert any(e.kind == "limit point" for e in ex.result.events)


def test_auto_switches_to_arc_length_at_a_limit_point():
    # load control to P R^2/EI = 9.6 > limit: stops at the limit point, arc-length takes over, snaps through
    import fem_deep_arch as ex

    model, problem = ex.arch_problem(n_elements=20)
    target = 9.6 / model.F0  # P R^2/EI = 9.6, above the limit load 8.97
    res = follow(problem, target, steps=10, method="auto", max_steps=2000)
    assert res.notes and "continued by arc-length" in res.notes[0]
    assert res.lam[-1] == target
    kinds = [e.kind for e in res.events]
    assert kinds.count("limit point") >= 2  # the limit point and the snap-back on the way to the far branch
    assert res.events[0].load_factor * model.F0 == pytest.approx(8.97, rel=1e-2)
    crown = model.vertex_dofs(0.5 * model.L)[1]
    w = [-U[crown] * model.L for U in res.U]
    # far through: the crown sits 2.07 R down — a regression value of this code (20 and 40 elements agree; no
    # published value at P R^2/EI = 9.6) whose point is the branch: the last correction at exactly the target
    # load must not fall back onto the 1.30 R equilibrium that the path passed earlier
    assert w[-1] == pytest.approx(2.065, abs=0.01)
    assert res.log[-1].det_sign == res.log[0].det_sign  # ... to a state with the unloaded state's stability
    # and load control alone refuses to jump the snap: it raises with the load level it reached
    from fem.errors import ConvergenceError

    with pytest.raises(ConvergenceError) as info:
        follow(problem, target, steps=10, method="load")
    assert info.value.load_factor * model.F0 == pytest.approx(8.97, rel=1e-2)


def test_default_seta_stiffness_example():
    import fem_seta_stiffness as ex

    assert ex.err < 1e-6  # P3, 12 elements against the unit-load integrals
    assert ex.result.eta == pytest.approx(1.0 / (ex.result.beta_m - 1.0), rel=1e-9)


def test_full_circle_leaves_the_chord_rotation_undefined():
    """At M L/EI = 2 pi the tip is back at the root: the chord has no direction, so no chord rotation."""
    from fem import Seta, solve

    seta = Seta(shape="straight", diameter=4.2e-6)
    EI, L = seta.EI(0)[0], seta.length
    sol = solve(seta, moment=2 * math.pi * EI / L, steps=8, order=3, n_elements=16)
    assert sol.chord_strain == pytest.approx(-1.0, abs=1e-8)
    assert math.isnan(sol.chord_rotation)
    assert any("undefined" in n for n in sol.notes)
