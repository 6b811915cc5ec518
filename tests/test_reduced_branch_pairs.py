"""Loads a hair past a fold, where ``R(.; 1)`` has a pair of roots closer together than the branch solver's samples
and march step (reduced/branch.py): the state is the pair's first root. The solver had stepped over such pairs and
called the load inadmissible (the seta lying flat) or returned a later root; now no stride or sample gap is longer
than the distance over which ``R`` provably keeps its sign. Checked against an independent dense scan."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

import reduced
from reduced.branch import first_root_from, residual, root_free_length

# (theta0, k_c, eta, k_t, load direction phi, a start for the double root (x, |f|)): two-spring setae at which the
# solver had answered NaN (lying flat) one part in 1e6 past the fold (found by a random search over setae)
CASES = [
    (0.8248864242608167, 0.03791172025503526, 0.6281501882808437, 0.31654792230921824, -2.510, (0.2556, 0.278)),
    (0.6353469555288795, 0.018262126765250866, 0.40470349639576997, 0.12798887608847986, -1.902, (-0.009, 0.155)),
    (0.6335143122208095, 0.04789022023096315, 0.14936684455669644, 0.6400677900893794, -1.864, (-0.0045, 0.80)),
]


def scan_first_root(seta, ft, fn, n=400001):
    """The first sign change of R(.; 1) from 0 in the direction of motion on a grid of n points (then brentq):
    an independent reading of reduced/branch.py's definition of the state."""
    sp, th0, kt = seta.spring_law, seta.theta0, seta.tensile_stiffness
    r0, _ = residual(0.0, ft, fn, th0, kt, sp)
    edge = (math.pi - th0 if r0 < 0 else -th0) * (1 - 1e-12)
    xs = np.linspace(0.0, edge, n)
    r, _ = residual(xs, ft, fn, th0, kt, sp)
    ch = np.flatnonzero(np.sign(r[1:]) != np.sign(r[:-1]))
    root = brentq(lambda x: residual(x, ft, fn, th0, kt, sp)[0], xs[ch[0]], xs[ch[0] + 1], xtol=1e-15)
    return root, xs[ch[:2]]


def pair_load(case, rel):
    """The seta and a load ``(1 + rel)`` times the fold's, along ``phi``: R has a double root at the fold."""
    th0, k_c, eta, k_t, phi, guess = case
    seta = reduced.GeckoSeta(theta0=th0, lam=10.0, k_c=k_c, eta=eta, k_t=k_t)

    def double_root(v):
        r, dr = residual(v[0], v[1] * math.cos(phi), v[1] * math.sin(phi), th0, k_t, seta.spring_law)
        return [r, dr]

    (x, f), info, ier, _ = fsolve(double_root, guess, full_output=True)
    assert max(map(abs, double_root((x, f)))) < 1e-10  # R and dR/dx are O(1e-1) here
    f *= 1 + rel
    return seta, f * math.cos(phi), f * math.sin(phi), x


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("rel", [1e-8, 1e-6])
def test_a_close_pair_of_roots_is_not_stepped_over(case, rel):
    seta, ft, fn, x_fold = pair_load(case, rel)
    ref, first_changes = scan_first_root(seta, ft, fn)
    # the case is what it claims: the scan's first two sign changes are the pair, closer than the march step
    assert abs(first_changes[1] - first_changes[0]) < 0.01 and abs(ref - x_fold) < 0.01
    e = seta.equilibrium(ft, fn)
    assert e.admissible.item()
    assert e.dtheta.item() == pytest.approx(ref, abs=1e-10)  # scan grid 8e-6 wide, brentq to 1e-15: the root itself
    # a load step along a path ends at the same first root
    assert first_root_from(seta.spring_law, seta.theta0, ft, fn, seta.k_t, 0.0) == pytest.approx(ref, abs=1e-10)


def test_root_free_length_is_the_quadratic_bound():
    """|R(t)| >= rho + sigma t - M t^2 / 2: the length is that quadratic's positive root, for either sign of the
    slope, infinite without curvature and a rising function, and 2 |slope| / M from a simple root."""
    rho, m = 0.3, 2.0
    for sigma in (-0.5, 0.0, 0.7):
        t = root_free_length(np.array(rho), np.array(sigma), m)
        assert rho + sigma * t - m * t * t / 2 == pytest.approx(0.0, abs=1e-15)
    assert root_free_length(np.array(-rho), np.array(0.7), m) == root_free_length(np.array(rho), np.array(-0.7), m)
    assert math.isinf(root_free_length(np.array(rho), np.array(0.1), 0.0))
    assert root_free_length(np.array(rho), np.array(-0.1), 0.0) == pytest.approx(3.0, rel=1e-15)
    assert root_free_length(np.array(0.0), np.array(-0.4), m) == pytest.approx(0.4, rel=1e-15)


@pytest.mark.parametrize("spring", ["linear", "cubic"])
def test_the_local_curvature_bound_bounds_the_residual_curvature(spring):
    """curvature_bound on a short interval (theta0 given) is >= |R''| there, R'' from a central difference of the
    analytic dR/dx on a fine grid (independent of the bound's closed form), and <= the global bound."""
    from reduced.branch import curvature_bound

    from reduced.spring_laws import CubicSpring, LinearSpring

    th0, kt = math.pi / 4, 5.0
    sp = LinearSpring(0.0375) if spring == "linear" else CubicSpring(0.04, 0.02, 0.05, th0)
    rng = np.random.default_rng(3)
    for _ in range(200):
        f, phi = rng.uniform(0.05, 2.0), rng.uniform(-math.pi, math.pi)
        ft, fn = f * math.cos(phi), f * math.sin(phi)
        lo = rng.uniform(-th0, math.pi - th0 - 0.3)
        hi = lo + rng.uniform(1e-3, 0.3)
        xs = np.linspace(lo, hi, 401)
        h = 1e-6
        d2 = (residual(xs + h, ft, fn, th0, kt, sp)[1] - residual(xs - h, ft, fn, th0, kt, sp)[1]) / (2 * h)
        local = curvature_bound(lo, hi, ft, fn, kt, sp, th0)
        assert np.max(np.abs(d2)) <= local * (1 + 1e-6) + 1e-8
        assert local <= curvature_bound(lo, hi, ft, fn, kt, sp) * (1 + 1e-15)


@pytest.mark.parametrize("rel", [1e-6, 1e-4])
def test_a_load_along_the_chord_just_past_buckling(rel):
    """Compression along the chord a hair past the buckling load (dR/dx(0) = 0, R ~ x^3 near 0): the state is the
    scan's first root (the march takes strides ~ x there, from the local curvature bound, not ~ x^2)."""
    from scipy.optimize import brentq as _brentq

    seta = reduced.GeckoSeta(theta0=math.pi / 4, lam=10.0, k_c=0.0375, eta=0.1, k_t=5.0)
    sp, th0, kt = seta.spring_law, seta.theta0, seta.k_t

    def slope0(F):
        return residual(0.0, -F * math.cos(th0), -F * math.sin(th0), th0, kt, sp)[1]

    F = _brentq(slope0, 0.1, 1.0, xtol=1e-15) * (1 + rel)
    ft, fn = -F * math.cos(th0), -F * math.sin(th0)
    e = seta.equilibrium(ft, fn)
    assert e.admissible.item() and e.bifurcated.item()
    x = e.dtheta.item()
    # the pitchfork's branch: |x| ~ sqrt(rel) (2.8 sqrt(rel) for this seta), and R vanishes there to round-off
    assert 1.0 * math.sqrt(rel) < abs(x) < 10.0 * math.sqrt(rel)
    side = math.copysign(1.0, x)
    xs = np.linspace(0.0, side * 0.5, 200001)[1:]
    r, _ = residual(xs, ft, fn, th0, kt, sp)
    ch = np.flatnonzero(np.sign(r[1:]) != np.sign(r[:-1]))
    ref = _brentq(lambda z: residual(z, ft, fn, th0, kt, sp)[0], xs[ch[0]], xs[ch[0] + 1], xtol=1e-15)
    assert x == pytest.approx(ref, rel=1e-8)


def test_snap_fields_are_a_fold_before_the_load():
    """Where ``snapped`` is True, the fold's load factor lies in (0, 1) and is finite: along the chord at the buckling
    load (a fold at load factor 1 + round-off, from the golden-section refinement) there is no snap, and on a fold
    where the load factor has no value around the march's point the refinement keeps that point (it gave -inf)."""
    from reduced.branch import radial_branch
    from reduced.spring_laws import CubicSpring, LinearSpring

    sp, th0 = LinearSpring(0.04125), 0.7
    for kt, ft, fn in [(1e6, -0.031549741526912034, -0.026573980694731505),
                       (math.inf, -0.0315497402255167, -0.02657397959858134)]:
        e = radial_branch(sp, th0, np.array([ft]), np.array([fn]), kt)
        assert e.admissible[0] and not e.snapped[0] and math.isnan(e.snap_load[0])
    cub = CubicSpring(k1=0.001339067909718994, k2=-0.2025339343749868, k3=0.08814703931638694,
                      theta0=0.9000022860228258)
    e = radial_branch(cub, 0.9000022860228258, np.array([3.644869287316775e-06]), np.array([7.842840546976928e-06]),
                      math.inf)
    assert e.snapped[0] and 0.0 < e.snap_load[0] < 1.0
    # the load factor at the fold is an equilibrium there: R(snap_from; snap_load) = 0
    r, _ = residual(e.snap_from[0], 3.644869287316775e-06, 7.842840546976928e-06, 0.9000022860228258, math.inf, cub,
                    s=e.snap_load[0])
    assert abs(r) < 1e-12
