"""Adaptive rays (fem.rays) on regions whose area is known in closed form."""
import math

import numpy as np
import pytest

from fem.rays import adaptive_rays, star_metrics, star_radius


def _regular(n, r=1.0, phase=0.0):
    th = phase + 2 * math.pi * np.arange(n) / n
    return r * np.column_stack([np.cos(th), np.sin(th)])


def test_star_metrics_of_polygons():
    """Square of side 2 (area 4) and the same scaled by 1/2 inside it: IoU 1/4; a regular 64-gon's area
    (n/2) r^2 sin(2 pi / n)."""
    sq = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    a, b, iou = star_metrics(sq, 0.5 * sq)
    assert a == pytest.approx(4.0, rel=1e-6) and b == pytest.approx(1.0, rel=1e-6)
    assert iou == pytest.approx(0.25, rel=1e-6)
    p = _regular(64, 2.0, 0.1)
    assert star_metrics(p, p)[0] == pytest.approx(32 * 4.0 * math.sin(2 * math.pi / 64), rel=1e-6)
    np.testing.assert_allclose(star_radius(sq, np.array([0.0, math.pi / 4])), [1.0, math.sqrt(2.0)], rtol=1e-12)


def _spiky(theta0=0.7, width=0.01, height=4.0):
    """A region r(theta) = 1 + height exp(-((theta - theta0)/width)^2): a disc with a thin tongue (the shape the
    pad-moment-free line gives the FE regions); no detachment ("open") in a sector."""
    def radius(th):
        dth = (th - theta0 + math.pi) % (2 * math.pi) - math.pi
        return 1.0 + height * np.exp(-((dth / width) ** 2))

    def detach(d):
        th = np.arctan2(d[:, 1], d[:, 0])
        r = radius(th)
        st = np.where((th > -2.0) & (th < -1.5), "open", "detached")
        pts = r[:, None] * d
        pts[st == "open"] = np.nan
        return pts, list(st)

    return detach, radius


def test_adaptive_rays_find_the_tongue_that_even_rays_miss():
    detach, radius = _spiky()
    th = np.linspace(-math.pi, math.pi, 400001)
    # the exact polygon limit: 1/2 int r^2 over the detached sectors, the open sector's chord bridged by the polygon
    even = adaptive_rays(detach, n_initial=48, max_rays=48)  # no room to refine: the 48 rays alone
    res = adaptive_rays(detach, n_initial=48)
    fine = adaptive_rays(detach, n_initial=48, tol=1e-4, max_rays=4096)
    assert even.n_rays == 48 and not even.converged and res.converged and res.n_rays > 48
    assert abs(even.area / fine.area - 1) > 0.05  # the tongue holds ~8 % of the area
    assert abs(res.area / fine.area - 1) < 0.01
    # the reported uncertainty is the last changes, and they are below the tolerance
    assert res.area_change < 0.01 and res.iou_change < 0.01
    assert star_metrics(res.polygon(), fine.polygon())[2] > 0.99
    # the open sector is bracketed by bisection on the status: the rays crowd its edges
    ang = np.arctan2(res.directions[:, 1], res.directions[:, 0])
    st = np.array(res.statuses)
    edge = ang[st == "open"].min()
    assert np.min(np.abs(ang[st == "detached"] - edge)) < 2 * math.pi / 48 / 8
    # the polygon of a disc tends to the disc (no tongue): 1/2 int r^2 from the closed form, open sector excluded
    disc = adaptive_rays(_spiky(height=0.0)[0], n_initial=48)
    expected = 0.5 * np.trapezoid(np.where((th > -2.0) & (th < -1.5), 0.0, 1.0), th)
    assert disc.area < math.pi and disc.area > expected  # the bridging chord adds a little
    assert np.isclose(res.area, fine.area, rtol=0.01)


def test_resource_cap_is_reported_not_hidden():
    res = adaptive_rays(_spiky()[0], n_initial=48, max_rays=60)
    assert not res.converged and 48 < res.n_rays <= 60


def test_a_feature_between_the_first_rays_is_not_found():
    """The driver's limit, stated: bisection needs neighbours that disagree; a tongue narrower than the first
    rays' spacing and between two of them leaves no trace (seed such directions: BeamPad's callers add the
    pad-moment-free directions)."""
    detach, _ = _spiky(width=1e-4)
    res = adaptive_rays(detach, n_initial=16)
    assert res.converged and res.area < 3.2


@pytest.mark.parametrize("kwargs, word", [
    (dict(tol=0.0), "tol"), (dict(load_tol=-1.0), "load_tol"), (dict(max_rays=2), "max_rays"),
    (dict(directions=[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), "directions"), (dict(n_initial=2), "n_initial"),
])
def test_bad_input(kwargs, word):
    with pytest.raises(ValueError, match=word):
        adaptive_rays(_spiky()[0], **kwargs)


def test_detach_returning_the_wrong_shape_is_refused():
    with pytest.raises(ValueError, match="detach returned"):
        adaptive_rays(lambda d: (np.zeros((1, 2)), ["detached"]), n_initial=8)
