"""Mesh convergence of the detachment load and behaviour of the two detachment measures."""
import numpy as np
import pytest

from fem.continuum import ArcStrip, ContinuumModel, ContinuumSetup, Interface, MeshSpec, PadContact
from fem.continuum.cohesive import PadTrace, window_peak
from fem.continuum.detachment import detach_along, ray_directions


def _t(f, **kw):
    spec = MeshSpec(n_along=10 * f, n_across=f, n_pad=f)
    m = ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=spec, **kw))
    return detach_along(m, (1.0, 0.5), rtol=1e-7).t


def test_detachment_load_converges_at_better_than_first_order():
    """Radical grading toward the strip–pad corners: observed order ~2.1 on h = 1/2, 1/4, 1/8 (docs/detachment.md).

    Without grading the corner singularities (exponent ~0.5) hold it to first order.
    """
    t = np.array([_t(f) for f in (2, 4, 8)])
    d = np.abs(np.diff(t))
    rate = np.log2(d[0] / d[1])
    assert rate > 1.5
    # remaining error of the f = 8 mesh by Richardson with the observed rate: well under 1 %
    assert d[1] / (2**rate - 1) / t[-1] < 5e-3


def test_stiff_interface_peak_grows_while_the_averaged_measure_converges():
    """k_n = 5e5 MPa/µm (1e4 x default) under a 3 µm pad: the edge layer E / k_n ~ 0.003 µm.

    The nodal peak at the distal pad edge keeps growing as the mesh grades into that layer
    (0.55, 0.72, 1.15 sigma_ad on these meshes; unbounded as k_n -> inf), while the traction
    averaged over the spatula length w/20 settles (0.441, 0.447, 0.452): the criterion uses it.
    """
    crit, peaks = [], []
    for f in (2, 4, 8):
        m = ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), contact=PadContact(pad_thickness=3.0),
                                          interface=Interface(5e5, 2e5), mesh=MeshSpec(10 * f, f, f)))
        s = m.solve(0.03, 0.015)
        x, sig = m.traction(s)
        assert x[np.argmax(sig)] == pytest.approx(m.trace.x[-1])  # at the distal edge
        crit.append(s.criterion)
        peaks.append(s.peak)
    assert peaks[2] > 1.5 * peaks[0]
    dc = np.abs(np.diff(crit))
    assert dc[1] < dc[0] and dc[1] < 0.015 * crit[-1]
    assert np.all(np.array(crit) < np.array(peaks))


def test_window_peak_of_linear_trace_is_exact():
    """For sigma = a + c x on [-w/2, w/2], the window mean at the right edge is a + c (w - ell)/2."""
    x = np.linspace(-5.5, 5.5, 9)

    class B:  # the two attributes PadTrace.from_basis reads
        doflocs = np.vstack([x, np.zeros_like(x)])

        def get_dofs(self, name):
            return np.arange(x.size)

    trace = PadTrace.from_basis(B())
    a, c, ell = 0.3, 0.1, 0.55
    sigma = a + c * trace.x
    assert window_peak(trace, sigma, ell) == pytest.approx(a + c * (11.0 - ell) / 2, rel=1e-12)
    F, M = trace.resultants(sigma)
    assert F == pytest.approx(a * 11.0, rel=1e-12)
    assert M == pytest.approx(c * 11.0**3 / 12, rel=1e-12)


def test_ray_directions_are_unit_and_ordered():
    d = ray_directions(12, aspect=3.0)
    np.testing.assert_allclose(np.hypot(d[:, 0], d[:, 1]), 1.0)
    ang = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    assert np.all(np.diff(ang) > 0)


def test_parallel_region_equals_serial():
    """Two worker processes give the same boundary points as one (continuation stays within a chunk,
    so the two runs may differ only within the bracket tolerance)."""
    from fem.continuum.detachment import adhesion_region

    setup = ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=MeshSpec(12, 1, 1))
    d = ray_directions(6, aspect=1.0)
    serial = adhesion_region(setup, d, workers=1, rtol=1e-6)
    parallel = adhesion_region(setup, d, workers=2, rtol=1e-6)
    assert parallel.statuses == serial.statuses
    np.testing.assert_allclose(parallel.polygon(), serial.polygon(), rtol=1e-5)


def test_soft_interface_flattens_the_traction_toward_eq2():
    """As k_n falls the pad becomes rigid relative to the interface and the traction tends to
    Eq. 2's straight line; the departure from the line falls with k_n (roughly like k_n, the
    beam-on-foundation parameter k_n w^4 / (E t_p^3))."""
    dev = []
    for k_n in (50.0, 5.0, 0.5):
        m = ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), contact=PadContact(sigma_ad=1e-3),
                                          interface=Interface(k_n, 0.4 * k_n), mesh=MeshSpec(20, 2, 2)))
        s = m.solve(0.02, 0.01)
        x, sig = m.traction(s)
        line = np.polyval(np.polyfit(x, sig, 1), x)
        dev.append(np.abs(sig - line).max() / np.abs(sig).max())
    assert dev[0] > 3 * dev[1] > 9 * dev[2]
    assert dev[2] < 0.03  # measured 0.72, 0.20, 0.019 of the peak on this mesh
