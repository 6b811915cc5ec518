"""The detachment search: root refinement, the criterion's load gradient, the tangent predictor's data."""
import numpy as np
import pytest

from fem.continuum import ArcStrip, ContinuumModel, ContinuumSetup, MeshSpec
from fem.continuum.detachment import _hermite_root, _Point, _refine


def test_hermite_root_is_exact_for_a_cubic():
    g = lambda t: (t - 0.3) * (t + 2.0) * (t - 5.0)  # noqa: E731 - one root in (0, 1)
    dg = lambda t: (t + 2.0) * (t - 5.0) + (t - 0.3) * (t - 5.0) + (t - 0.3) * (t + 2.0)  # noqa: E731
    assert g(0.0) > 0 > g(1.0)
    a, b = _Point(0.0, -g(0.0), -dg(0.0)), _Point(1.0, -g(1.0), -dg(1.0))  # -g rises through zero
    assert _hermite_root(a, b) == pytest.approx(0.3, abs=1e-12)


@pytest.mark.parametrize("with_derivative", [True, False])
def test_refine_brackets_the_first_root_within_rtol(with_derivative):
    root = 0.0588
    g = lambda t: np.expm1(8.0 * (t - root)) + 3.0 * (t - root) ** 2  # noqa: E731
    dg = lambda t: 8.0 * np.exp(8.0 * (t - root)) + 6.0 * (t - root)  # noqa: E731
    calls = []

    def evaluate(t):
        calls.append(t)
        return _Point(t, g(t), dg(t) if with_derivative else None)

    lo, hi = _refine(evaluate(0.04), evaluate(0.07), evaluate, rtol=1e-4)
    assert lo < root <= hi and hi - lo <= 1e-4 * hi
    assert len(calls) - 2 <= (2 if with_derivative else 6)  # measured: 2 and 5


@pytest.fixture(scope="module")
def model():
    return ContinuumModel(ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=MeshSpec(12, 2, 2)))


def test_criterion_gradient_and_dz_df_match_finite_differences(model):
    d = np.array([0.8, 0.6])
    t, h = 0.02, 1e-5
    s = model.solve(*(t * d))
    sp, sm = model.solve(*((t + h) * d), start=s), model.solve(*((t - h) * d), start=s)
    fd = (sp.criterion - sm.criterion) / (2 * h)
    assert d @ s.criterion_gradient == pytest.approx(fd, rel=1e-4)
    dz = (sp.z - sm.z) / (2 * h)
    np.testing.assert_allclose(d @ s.dz_df, dz, atol=1e-5 * np.abs(dz).max())


def test_rate_at_zero_is_the_linear_response(model):
    d = np.array([0.6, 0.8])
    t = 1e-6
    assert model.criterion_rate_at_zero(d) == pytest.approx(model.solve(*(t * d)).criterion / t, rel=1e-4)


def test_solve_from_a_guess_reaches_the_same_equilibrium(model):
    d = np.array([0.8, 0.6])
    s = model.solve(*(0.03 * d))
    near = model.solve(*(0.031 * d), guess=s.z)
    np.testing.assert_allclose(near.z, model.solve(*(0.031 * d)).z, atol=1e-9 * np.abs(near.z).max())
    with pytest.raises(ValueError, match="guess: expected a finite array"):
        model.solve(0.01, 0.01, guess=np.zeros(3))


def test_adaptive_region_starts_from_the_given_rays_and_refines_between_them():
    from fem import Contact, Seta
    from fem.continuum import MicroSeta, micro_contact
    from fem.continuum.detachment import adaptive_region, adhesion_region, ray_directions

    seta = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6)
    setup = ContinuumSetup(MicroSeta(seta), micro_contact(Contact()), mesh=MeshSpec(8, 1, 1))
    d = ray_directions(8, aspect=3.0)
    first = adhesion_region(setup, d, workers=1)
    a = adaptive_region(setup, d, workers=1, max_rays=24)
    assert 8 < a.n_rays <= 24 and a.levels[0][0] == 8 and len(a.levels) >= 2
    # the first level's rays are among the result's, with the same boundary points (to the root tolerance)
    for p in first.polygon():
        k = int(np.argmin(np.hypot(*(a.points - p).T)))
        np.testing.assert_allclose(a.points[k], p, rtol=1e-4)
    assert np.isfinite(a.area) and a.area > 0


def test_region_on_a_given_pool_equals_the_serial_one():
    from concurrent.futures import ThreadPoolExecutor

    from fem.continuum.detachment import adhesion_region, ray_directions

    setup = ContinuumSetup(ArcStrip(arc_angle=0.5), mesh=MeshSpec(8, 1, 1))
    d = ray_directions(6, aspect=3.0)
    serial = adhesion_region(setup, d, workers=1)
    with ThreadPoolExecutor(max_workers=1) as pool:  # one thread: the model (one per process) is not thread-safe
        pooled = [adhesion_region(setup, part, workers=2, pool=pool) for part in (d[:3], d[3:])]
    np.testing.assert_allclose(np.concatenate([r.f_t for r in pooled]), serial.f_t, rtol=1e-4)
    np.testing.assert_allclose(np.concatenate([r.f_n for r in pooled]), serial.f_n, rtol=1e-4, atol=1e-12)
