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
    if n >= 2:
        anti = CubicSpline(x, y[:, 1]).antiderivative()
        np.testing.assert_allclose(w, anti(x) - anti(0.0), rtol=0, atol=2e-13 * np.abs(anti(x)).max())


def test_the_energy_starts_at_zero_load_where_the_samples_do_not():
    # u = 1 + r on 0.5..3: W*(r) = r + r^2 / 2 from r = 0 (the cubic reproduces the line, so exactly)
    r = np.linspace(0.5, 3.0, 9)
    np.testing.assert_allclose(complementary_energy(r, 1.0 + r), r + 0.5 * r * r, rtol=1e-14)


@pytest.mark.parametrize("start, stop", [(-0.3, 2.0), (-2.0, 0.1), (-2.0, -0.4), (0.4, 2.0)])
@pytest.mark.parametrize("n", [2, 3, 4, 30])
def test_the_energy_is_scipys_integral_from_zero_wherever_zero_lies(start, stop, n):
    # 0 inside a later piece than the first, in the last piece, past the last sample, before the first: scipy's
    # CubicSpline(r, u).antiderivative() taken from 0 (the end pieces continued), the reference the pieces replace
    r = np.linspace(start, stop, n)
    u = np.cos(2.0 * r) + 0.3 * r ** 3
    anti = CubicSpline(r, u).antiderivative()
    ref = anti(r) - anti(0.0)
    np.testing.assert_allclose(complementary_energy(r, u), ref, rtol=0, atol=1e-13 * np.abs(ref).max())


def test_the_pieces_take_a_number_and_arrays_of_any_shape_as_scipy_does():
    x = np.linspace(0.0, 2.0, 9)
    y = np.stack([np.sin(x), x ** 2], axis=1)
    flat = np.array([False, True])
    pieces = HermitePieces(x, y, spline_slopes(x, y, flat))
    refs = [CubicSpline(x, y[:, j], bc_type=((1, 0.0), "not-a-knot") if flat[j] else "not-a-knot") for j in range(2)]
    q = np.array([[0.3, 1.7, 2.5], [-0.1, 1.0, 0.0]])
    assert pieces(0.3).shape == (2,) and pieces(q).shape == (2, 3, 2)
    for j, ref in enumerate(refs):
        np.testing.assert_allclose(pieces(0.3)[j], ref(0.3), rtol=1e-14)
        np.testing.assert_allclose(pieces(q)[..., j], ref(q), rtol=1e-14, atol=1e-15)


def _bad_knots(n: int) -> dict:
    """Knots that scipy's CubicSpline refuses, n of them, with what the refusal must say."""
    x = np.linspace(0.0, 1.0, n)
    unsorted, repeated, nan = x.copy(), x.copy(), x.copy()
    unsorted[[1, -1]] = unsorted[[-1, 1]]
    repeated[-1] = repeated[-2]
    nan[-1] = np.nan
    return {"unsorted": (unsorted, "strictly increasing"), "repeated": (repeated, "strictly increasing"),
            "decreasing": (x[::-1].copy(), "strictly increasing"), "nan": (nan, "finite"),
            "inf": (np.where(x == x[1], np.inf, x), "finite")}


@pytest.mark.parametrize("n", [3, 4, 8])  # scipy's special cases (n < 4) and the own tridiagonal system alike
def test_knots_and_samples_that_scipy_refuses_are_refused_in_one_line(n):
    # the pieces that replace CubicSpline gave wrong slopes, NaN or a LinAlgError on these, silently or in a
    # traceback; scipy refuses each with a ValueError, and so do they, in one line naming the parameter
    x = np.linspace(0.0, 1.0, n)
    y = np.stack([np.sin(x), np.cos(x)], axis=1)
    flat = np.array([False, True])

    def refused(call, name, allowed):
        with pytest.raises(ValueError) as info:
            call()
        text = str(info.value)
        assert "\n" not in text and text.startswith(f"{name}: expected ") and allowed in text, text

    for case, (bad, allowed) in _bad_knots(n).items():
        with pytest.raises(ValueError):
            CubicSpline(bad, y)  # the reference refuses it
        refused(lambda: spline_slopes(bad, y, flat), "x", allowed)
        refused(lambda: HermitePieces(bad, y, np.zeros_like(y)), "x", allowed)
        refused(lambda: complementary_energy(bad, y[:, 0]), "r", allowed)
    for bad_value in (np.nan, np.inf, -np.inf):
        bad = y.copy()
        bad[n // 2, 1] = bad_value
        with pytest.raises(ValueError):
            CubicSpline(x, bad)
        refused(lambda: spline_slopes(x, bad, flat), "y", "finite")
        refused(lambda: HermitePieces(x, bad, np.zeros_like(y)), "y", "finite")
        refused(lambda: complementary_energy(x, bad[:, 1]), "u_r", "finite")
    for bad_x, bad_y in ((np.array(0.5), y[:1]), (x[:1], y[:1])):  # a number, one knot
        refused(lambda: spline_slopes(bad_x, bad_y, flat), "x", "at least 2 knots")
        refused(lambda: complementary_energy(bad_x, bad_y[:, 0]), "r", "at least 2 knots")
    refused(lambda: spline_slopes(x, y[:-1], flat), "y", "one row per knot")
    refused(lambda: spline_slopes(x, y[:, 0], flat), "y", "one row per knot")
    refused(lambda: complementary_energy(x, y), "u_r", "one row per knot")


def test_the_slopes_and_start_conditions_must_match_the_samples():
    x = np.linspace(0.0, 1.0, 6)
    y = np.stack([x, x ** 2], axis=1)
    for flat in (np.array([True]), np.array([1, 0]), np.array([True, False, True])):
        with pytest.raises(ValueError, match="^flat_start: expected 2 booleans"):
            spline_slopes(x, y, flat)
    with pytest.raises(ValueError, match="^slopes: expected the shape of y"):
        HermitePieces(x, y, np.zeros((6, 3)))
    with pytest.raises(ValueError, match="^slopes: expected finite values"):
        HermitePieces(x, y, np.full((6, 2), np.nan))
