"""calibration.coupled's own cubic splines (spline_slopes, HermitePieces, complementary_energy) against scipy's
CubicSpline with the same end conditions, to round-off: the coupled seta's table is built from them."""
import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from calibration.coupled import HermitePieces, complementary_energy, spline_slopes


@pytest.mark.parametrize("n", [2, 3, 4, 5, 17, 60])
def test_the_pieces_are_scipys_cubic_splines(n):
    rng = np.random.default_rng(n)
    x = np.concatenate([[0.0], np.cumsum(rng.uniform(0.01, 1.0, n - 1))])  # uneven steps, from 0
    y = np.stack([np.sin(3 * x), x ** 2 * np.cos(x), rng.normal(size=n), np.exp(-x)], axis=1)
    flat = np.array([True, False, True, False])
    pieces = HermitePieces(x, y, spline_slopes(x, y, flat))
    q = np.concatenate([x, np.linspace(-0.2, x[-1] + 0.3, 301)])  # the knots, between and past the ends
    w = complementary_energy(x, y[:, 1])
    for j in range(4):
        ref = CubicSpline(x, y[:, j], bc_type=((1, 0.0), "not-a-knot") if flat[j] else "not-a-knot")
        scale = np.abs(ref(q)).max()
        np.testing.assert_allclose(pieces(q)[:, j], ref(q), rtol=0, atol=2e-13 * scale)
        if n >= 4:
            anti = ref.antiderivative()
            np.testing.assert_allclose(pieces.integral_at_knots()[:, j], anti(x) - anti(x[0]), rtol=0,
                                       atol=2e-13 * np.abs(anti(x)).max())
    if n >= 3:
        anti = CubicSpline(x, y[:, 1]).antiderivative()
        np.testing.assert_allclose(w, anti(x) - anti(0.0), rtol=0, atol=2e-13 * np.abs(anti(x)).max())


def test_the_energy_starts_at_zero_load_where_the_samples_do_not():
    # u = 1 + r on 0.5..3: W*(r) = r + r^2 / 2 from r = 0 (the cubic reproduces the line, so exactly)
    r = np.linspace(0.5, 3.0, 9)
    np.testing.assert_allclose(complementary_energy(r, 1.0 + r), r + 0.5 * r * r, rtol=1e-14)
