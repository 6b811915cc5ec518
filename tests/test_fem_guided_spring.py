"""The guided seta with its tip joined to the pad by a rotational spring (``tip_spring`` of
:func:`fem.guided.guided_path` and :func:`fem.guided.guided_fan`): against the linear closed form of a straight
cantilever with an end spring, against the free-tip shooting reference (fem/reference.py, an ODE integrator, no FE)
at large deflection, and its limits (a stiff spring is the held tip; a soft one nearly frees it)."""
import math

import numpy as np
import pytest

from fem import Seta
from fem.guided import guided_fan, guided_path
from fem.reference import shoot
from fem.seta import chord_frame

SETA = Seta(modulus=(1.6e9, 1.2e9))  # tapered (4.2 -> 1.68 um) and graded 60 deg arc
FORCE = 4e-5  # N: turns the default seta's chord by about 0.3 rad


def _straight():
    return Seta(shape="straight", length=110e-6, chord_angle=math.radians(60.0), diameter=4.2e-6)


def test_straight_cantilever_with_an_end_spring_matches_the_closed_form():
    # Euler-Bernoulli (the Reissner beam's shear and stretch do not enter the end rotation under a perpendicular
    # force): a cantilever of length L under an end force P perpendicular to it, its end rotation resisted by a
    # spring k: phi = P L^2 / (2 EI) - M L / EI with M = k phi, so M = (P L / 2) kL/EI / (1 + kL/EI); k -> inf: P L/2
    seta = _straight()
    L, EI = seta.length, float(seta.EI(np.array([0.0]))[0])
    P = 1e-9  # linear range: the chord turns by ~1e-4 rad
    for ratio in (0.3, 1.0, 10.0):
        k = ratio * EI / L
        path = guided_path(seta, 0.0, P, steps=2, order=3, n_elements=4, tip_spring=k)
        m = abs(path.pad_moment[-1])
        assert m == pytest.approx(0.5 * P * L * ratio / (1.0 + ratio), rel=2e-4)  # geometric nonlinearity ~1e-4
    held = guided_path(seta, 0.0, P, steps=2, order=3, n_elements=4)
    stiff = guided_path(seta, 0.0, P, steps=2, order=3, n_elements=4, tip_spring=1e8 * EI / L)
    assert stiff.pad_moment[-1] == pytest.approx(held.pad_moment[-1], rel=1e-7)


def test_pad_moment_is_the_spring_of_the_shooting_tip_rotation():
    # the free-tip shooting solution under the fan's tip force and its pad moment turns the tip by phi with
    # -k phi = the pad moment, and has the fan's tip displacement, to the beam's discretisation error (P3 rate)
    EI_tip = float(SETA.EI(np.array([SETA.length]))[0])
    k = 0.5 * EI_tip / SETA.length
    a = math.radians(30.0)
    T, P = np.array([FORCE * math.cos(a)]), np.array([FORCE * math.sin(a)])
    e_c, e_p = chord_frame(SETA)
    grid = np.arange(1, 9)[None, :] / 8
    spring_err, disp_err = [], []
    for n_el in (12, 24, 48):
        ray = guided_fan(SETA, T, P, grid, order=3, n_elements=n_el, tip_spring=k)[0]
        assert not ray.refused
        m = float(ray.path.pad_moment[-1])
        free = shoot(SETA, T[0] * e_c + P[0] * e_p, moment=m, guess=-m / k)  # the FE tip rotation as the guess
        spring_err.append(abs(-k * free.tip_rotation - m) / abs(m))
        u = ray.path.tip_displacement[-1]
        disp_err.append(np.linalg.norm(u - free.tip_displacement) / np.linalg.norm(u))
        assert np.linalg.norm(u) > 0.05 * SETA.length and abs(free.tip_rotation) > 0.02  # rad  # large deflection
    spring_err, disp_err = np.array(spring_err), np.array(disp_err)
    # measured: spring 6.0e-4, 1.8e-5, 3.5e-7; displacement 5.7e-8, 1.8e-9, 4.3e-11 (rates 5.1-5.7 per halving)
    assert spring_err[-1] < 1e-6 and disp_err[-1] < 1e-9
    assert np.all(np.log2(spring_err[:-1] / spring_err[1:]) > 4.5)
    assert np.all(np.log2(disp_err[:-1] / disp_err[1:]) > 4.5)


def test_fan_with_a_spring_equals_one_ray_paths_and_the_spring_softens_the_pad():
    EI_tip = float(SETA.EI(np.array([SETA.length]))[0])
    k = EI_tip / SETA.length
    a = np.radians([0.0, 75.0, -120.0])
    T, P = FORCE * np.cos(a), FORCE * np.sin(a)
    grid = np.tile(np.arange(1, 11) / 10, (a.size, 1))
    fan = guided_fan(SETA, T, P, grid, order=3, n_elements=8, tip_spring=k)
    held = guided_fan(SETA, T, P, grid, order=3, n_elements=8)
    for t, p, ray, h in zip(T, P, fan, held):
        ref = guided_path(SETA, t, p, steps=10, order=3, n_elements=8, tip_spring=k)
        scale = np.abs(ref.pad_moment).max()
        # the states at the load factors both reached (the path controls may halve different steps)
        common, i, j = np.intersect1d(ray.path.load_factor, ref.load_factor, return_indices=True)
        assert common[-1] == 1.0
        np.testing.assert_allclose(ray.path.pad_moment[i], ref.pad_moment[j], rtol=0, atol=1e-8 * scale)
        # a compliant junction carries less moment than the held tip, of the same sign
        assert 0.0 < ray.path.pad_moment[-1] / h.path.pad_moment[-1] < 1.0


@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, math.nan, True, "1"])
def test_bad_tip_spring_is_one_clear_line(bad):
    with pytest.raises(ValueError, match="tip_spring"):
        guided_path(SETA, 0.0, 1e-9, steps=1, n_elements=4, tip_spring=bad)


def test_the_sprung_model_copies_and_pickles():
    # calibration sends setae (and may send models) to worker processes: a copy is built without __init__
    import copy
    import pickle

    from fem.guided import _model

    m = _model(SETA, 3, 6, 1e-12)
    for other in (copy.copy(m), copy.deepcopy(m), pickle.loads(pickle.dumps(m))):
        assert other.k == m.k and other.dof == m.dof and other.n == m.n
