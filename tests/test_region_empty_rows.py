"""A ray polygon whose top ends below f_n = 1 (its tongue cut short by a fold): the rows above it are empty, not
missing boundary points, so the region stays closed with a finite area and robustness (seen on a sweep's 90 deg,
untapered seta, whose coupled region had been reported open, area inf, robustness NaN)."""
import math

import numpy as np
import pytest

from calibration.coupled import CoupledSettings, RayStates, _table
from reduced import CoupledSeta
from reduced.export import region_json, region_warnings
from reduced.region import AdhesionRegion

THETA0, LAM = math.radians(45.0), 10.0
C = np.array([[5.5, -4.1], [-4.1, 3.4]])  # the default seta's linear guided compliance, rounded (SPD)
A = np.array([-0.208, 0.112])  # its pad moment per unit load: zero along phi0 = atan2(0.208, 0.112) = 61.7 deg
PHI0 = math.atan2(-A[0], A[1])


def folded_model(cut: float = 0.6, width_deg: float = 8.0, status: str = "fold") -> CoupledSeta:
    """The linear coupled seta tabulated on 96 rays; the rays within ``width_deg`` of the zero-moment direction
    end at ``|f| = cut`` (below the tongue's tip at ``|f| = 1 / sin phi0``) for the reason ``status`` (a fold, or
    'window': the table ran out while the pad was stuck)."""
    rays = []
    for phi in np.linspace(-math.pi, math.pi, 96, endpoint=False):
        near = abs(math.remainder(phi - PHI0, 2 * math.pi)) < math.radians(width_deg)
        r = np.linspace(0.0, cut if near else 1.5, 41)
        ft, fn = r * math.cos(phi), r * math.sin(phi)
        u = C @ np.vstack([ft, fn])
        rays.append(RayStates(float(phi), r, A[0] * ft + A[1] * fn, u[0], u[1], status if near else "detached"))
    return CoupledSeta(THETA0, LAM, C, A, _table(rays, C, A, CoupledSettings(n_r=40, r_scale=0.05), LAM),
                       {"f_n_min": -0.5})


def test_rows_above_a_folded_tongue_are_empty_and_the_region_stays_closed():
    model = folded_model()
    region = model.adhesion_region(n=400)
    top = float(np.nanmax(np.where(np.isfinite(region.f_t_min), region.f_n, np.nan)))
    assert top <= 0.6  # the polygon ends at the folds (|f| = 0.6 there), well below f_n = 1
    above = (region.f_n > top) & (region.f_n < 1)
    assert above.any() and np.all(region.empty[above]) and not region.empty[region.f_n <= top].any()
    assert region.closed and math.isfinite(region.area) and math.isfinite(region.robustness)
    assert region_warnings(region) == []
    doc = region_json(region)
    assert '"empty"' in doc and '"open_min"' not in doc
    # the area is the polygon's: the trapezoidal rows converge to the shoelace area of the fold-cut polygon
    fine = model.adhesion_region(n=20000)
    assert region.area == pytest.approx(fine.area, rel=2e-3)  # 400 rows, trapezoids over a polygon: O(1/n)


def test_a_row_with_no_boundary_point_that_is_not_known_empty_still_opens_the_region():
    """Only rows known to be empty are exempt: a NaN side elsewhere is a missing boundary point as before."""
    f_n = np.linspace(-0.5, 1.0, 7)
    lo, hi = -0.1 * (1 - f_n), 0.2 * (1 - f_n)
    hi[4] = np.nan  # f_n = 0.5: no boundary on the f_t_max side
    d = np.zeros(7)
    missing = AdhesionRegion(f_n, lo, hi, d, d, "synthetic", None)
    assert not missing.closed and math.isinf(missing.area)
    lo2, hi2 = lo.copy(), hi.copy()
    lo2[4:6], hi2[4:6] = np.nan, np.nan  # rows 0.5 and 0.75 empty (the region ends below them)
    lo2[6], hi2[6] = np.nan, np.nan
    empty = AdhesionRegion(f_n, lo2, hi2, d, d, "synthetic", None, empty=np.arange(7) >= 4)
    assert empty.closed
    # trapezoids of the widths 0.3 (1 - f_n) = 0.45, 0.375, 0.3, 0.225 and three empty rows (width 0), spacing 0.25
    assert empty.area == pytest.approx(0.25 * (0.825 + 0.675 + 0.525 + 0.225) / 2, rel=1e-12)


@pytest.mark.parametrize("n", [5, 6, 8, 9, 12, 60, 400])
def test_rows_beyond_an_uncertified_ray_are_not_known_empty(n):
    """The same polygon with its near-top rays run out of table ('window') instead of folded: their boundary lies
    farther out, so the rows above them may hold stuck loads and the region is open there, at every row count (it
    had come out closed at n = 5, 6, 8, 9 and 12, where no row crossed an edge touching those vertices)."""
    model = folded_model(status="window")
    region = model.adhesion_region(n=n)
    assert not region.closed and math.isinf(region.area)
    assert region_warnings(region) != []
