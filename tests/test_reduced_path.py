"""Work along quasi-static load paths equals the stored energy while the seta stays stuck and stable
(docs/model.md, "Energy and work": equilibrium is stationarity of U - f_t u_t - f_n u_n)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reduced import GeckoSeta, RigidSeta, SpringSeta

TH0 = math.pi / 4

_vertex = st.tuples(st.floats(-0.3, 1.2), st.floats(0.0, 0.9))


@settings(max_examples=30, deadline=None)
@given(
    path=st.lists(_vertex, min_size=1, max_size=3),
    k_c=st.floats(0.02, 0.2),
    eta=st.floats(0.05, 1.0),
    k_t=st.floats(2.0, 100.0),
    theta0=st.floats(math.radians(20), math.radians(80)),
)
def test_work_equals_stored_energy_along_random_paths(path, k_c, eta, k_t, theta0):
    model = GeckoSeta(theta0, 10, k_c, eta=eta, k_t=k_t)

    def mismatch(n):
        p = model.load_path(path, n=n)
        assert not p.snaps
        end = len(p.t) if math.isnan(p.detach_t) else int(np.searchsorted(p.t, p.detach_t))
        unstable = np.flatnonzero(~p.stable[:end])
        end = int(unstable[0]) if unstable.size else end  # the identity holds while stuck and stable
        scale = max(float(np.max(p.energy[:end], initial=0.0)), 1e-6)
        return float(np.max(np.abs(p.work[:end] - p.energy[:end]), initial=0.0)), scale

    # trapezoidal work: error O(h^2); a soft seta whose rotation is steep in the load needs more samples,
    # so where 400 samples per segment miss 2e-4 of the energy scale, 4x more must cut the gap ~16x
    err, scale = mismatch(400)
    if err > 2e-4 * scale:
        fine, _ = mismatch(1600)
        assert fine < err / 10 and fine < 2e-4 * scale, (err, fine, scale)


def test_work_converges_at_second_order_in_the_path_step():
    model = GeckoSeta(TH0, 10, 0.0375, eta=0.1, k_t=5)
    path = [[0.6, 0.4], [0.2, 0.5]]
    errs = []
    for n in (25, 50, 100, 200):
        p = model.load_path(path, n=n)
        errs.append(abs(p.total_work - p.final_energy))
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.1)


def test_detachment_point_lies_on_the_region_boundary():
    model = GeckoSeta(TH0, 10, 0.0375, eta=0.1, k_t=5)
    p = model.load_path([[0.4, 0.4], [0.4, 1.0]], n=100)  # pull straight off at f_t = 0.4
    ft, fn = p.detach_load
    assert ft == pytest.approx(0.4, abs=1e-9) and 0.4 < fn < 1
    e = model.equilibrium(ft, fn)
    # at detachment f_n + 6 lam |m_c| = 1 (to the bisection tolerance in the path parameter)
    assert float(e.f_n + 60 * abs(e.m_c)) == pytest.approx(1.0, abs=1e-8)


def test_rigid_seta_stores_no_energy_and_does_no_work():
    p = RigidSeta(TH0, 10).load_path([[0.3, 0.3]], n=10)
    assert np.all(p.work == 0) and p.final_energy == 0


def test_nonlinear_spring_snaps_on_a_path_and_dissipates():
    """Fig. 3.4a parameters: flattening the seta crosses the fold; the work then exceeds the energy."""
    model = SpringSeta(TH0, 10, (0.0375, 1.0, 1.0))
    p = model.load_path([[0.3, 0.0]], n=300)
    assert len(p.snaps) == 1
    t_snap, before, after = p.snaps[0]
    assert before > -0.05 and after < -0.5
    k = int(np.searchsorted(p.t, t_snap))
    np.testing.assert_allclose(p.work[: k - 1], p.energy[: k - 1], atol=1e-7)
    assert p.work[-1] > p.energy[-1] + 1e-4


def test_path_states_report_their_stability():
    """The continued states carry the sign of their real tangent dR/d dtheta as ``stable``."""
    model = GeckoSeta(TH0, 10, 0.0375, eta=0.1, k_t=5)
    p = model.load_path([[0.5, 0.5]], n=50)
    assert np.all(p.stable)
    from reduced.branch import residual

    _, dr = residual(p.dtheta, p.f_t, p.f_n, TH0, 5.0, model.spring_law)
    np.testing.assert_array_equal(p.stable, dr > 0)


@pytest.mark.parametrize("model, end", [
    (GeckoSeta(TH0, 10, 0.0375, eta=0.1, k_t=5), (2.0, 0.0)),
    (SpringSeta(TH0, 10, 0.0375), (-0.5, 0.3)),
    (GeckoSeta(math.radians(60), 10, 0.01, eta=0.1), (-0.5, 0.3)),
])
def test_coarse_sampling_reports_no_snap_where_the_model_has_no_fold(model, end):
    """Large rotations between coarse samples are refined, not mistaken for snaps."""
    for n in (1, 2, 4):
        p = model.load_path([end], n=n)
        assert p.snaps == ()
        e = model.equilibrium(*end)
        assert not e.snapped and p.dtheta[-1] == pytest.approx(float(e.dtheta), abs=1e-10)
