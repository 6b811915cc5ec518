"""The 1-D beam + pad level's rays ending where the seta lies flat (``BeamPad(flat_end=True)``).

The reduced models end their admissible loads where the chord angle leaves ``(0, pi)``; the beam has no surface.
Checked against an independent solve: :func:`fem.solve` (load control from zero, its own mesh and steps) on
either side of the flat load must put the chord angle ``theta0 + chord_rotation`` on either side of 0.
"""
import math

import numpy as np
import pytest

from fem import Contact, Seta, solve
from fem.beampad import BeamPad
from fem.rays import FERegion, RayResult, adaptive_rays
from fem.seta import chord_angle, root_load_to_chord


@pytest.fixture(scope="module")
def slender():
    """The family's slender L/d 50 seta (bench/bench_coupled.py): it lies flat under a small push."""
    L = 110e-6
    d = L / 50
    seta = Seta(shape="arc", length=L, chord_angle=math.radians(45), arc_angle=math.radians(60),
                diameter=(d, 0.4 * d), modulus=1.6e9, poisson=0.3)
    return seta, Contact(sigma_ad=1.0e6, pad_width=seta.chord_length / 10.0, pad_depth=d)


def _direction(deg):
    a = math.radians(deg)
    return np.array([math.cos(a), math.sin(a)])


def test_flat_load_against_an_independent_solve(slender):
    seta, contact = slender
    d = _direction(-97.5)
    ray = BeamPad(seta, contact, flat_end=True).ray(d, t_max=5.0)
    assert ray.status == "flat" and "lay flat" in ray.message
    lo, hi = ray.bracket
    assert lo < ray.load < hi and hi - lo <= 1e-6 * hi
    assert np.all(ray.criterion < 1.0)  # still stuck where it lies flat
    Fu = contact.force_scale
    for factor, sign in ((1 - 2e-4, 1.0), (1 + 2e-4, -1.0)):
        T, P = root_load_to_chord(seta, *(ray.load * factor * d * Fu))
        sol = solve(seta, tension=T, shear=P, tip="guided", steps=10, method="load")
        assert not sol.events
        theta = seta.theta0 + sol.chord_rotation
        assert sign * theta > 0, (factor, theta)
        # the pure function agrees with the solver's own chord rotation
        assert chord_angle(seta, sol.tip_displacement) == pytest.approx(theta, abs=1e-10)
    # without the end the beam goes on through the surface: no detachment up to |f| = 5
    assert BeamPad(seta, contact).ray(d, t_max=5.0).status == "open"


def test_a_ray_that_detaches_upright_is_unchanged(slender):
    seta, contact = slender
    d = _direction(37.5)
    a = BeamPad(seta, contact, flat_end=True).ray(d, t_max=5.0)
    b = BeamPad(seta, contact).ray(d, t_max=5.0)
    assert a.status == b.status == "detached"
    assert a.load == b.load and a.bracket == b.bracket


def test_flat_rays_are_boundary_points():
    rays = [RayResult((1.0, 0.0), 2.0, (1.9, 2.0), "detached"), RayResult((0.0, 1.0), 1.0, (0.9, 1.0), "flat"),
            RayResult((-1.0, 0.0), 3.0, (3.0, 3.0), "failed", "solver"), RayResult((0.0, -1.0), 0.5, (0.4, 0.5), "flat")]
    region = FERegion.from_rays(rays)
    assert region.polygon().tolist() == [[2.0, 0.0], [0.0, 1.0], [0.0, -0.5]]
    assert not region.complete
    # a circle of radius 2, flat on its lower half: a flat ray beside a detached one at the same load is no jump
    # to refine (it would be bisected down to min_angle as a change of status)
    out = adaptive_rays(lambda d: (2.0 * d, ["flat" if y < 0 else "detached" for y in d[:, 1]]), n_initial=8)
    assert out.n_rays == 8 and out.converged
    assert out.polygon().shape == (8, 2) and out.area == pytest.approx(4.0 * 4 * math.sin(math.pi / 4), rel=1e-4)
    # a flat ray beside a failed one is still a change of status
    out = adaptive_rays(lambda d: (2.0 * d, ["flat" if y < 0 else "failed" for y in d[:, 1]]), n_initial=8,
                        max_rays=40)
    assert out.n_rays > 8


def test_flat_end_is_a_flag(slender):
    seta, contact = slender
    with pytest.raises(ValueError, match="flat_end"):
        BeamPad(seta, contact, flat_end="yes")


def test_flat_rays_reach_the_region_polygon(slender):
    """The bench's path: ``adhesion_region`` -> :class:`FERegion` keeps a flat ray as a boundary point."""
    seta, contact = slender
    d = np.array([_direction(-97.5), _direction(37.5)])
    region = BeamPad(seta, contact, flat_end=True).adhesion_region(d, t_max=5.0)
    assert region.statuses == ("flat", "detached")
    assert region.rays[0].message.startswith("the seta lay flat")
    poly = region.polygon()
    assert poly.shape == (2, 2) and np.all(np.isfinite(poly))
    assert np.hypot(*poly[0]) == pytest.approx(region.rays[0].t) and region.rays[0].t < 0.1
