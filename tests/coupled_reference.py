"""References for the coupled seta's tests and benches (a plain module): an analytic guided response tabulated the
way the calibration tabulates the beam (the interpolation's and the searches' errors can be checked against exact
fields), and the first detachment along rays by a search written independently of reduced/coupled_search.py."""
import math

import numpy as np

from calibration.coupled import CoupledSettings, RayStates, _table
from reduced import CoupledSeta

THETA0, LAM = math.radians(45.0), 10.0
C = np.array([[5.5, -4.1], [-4.1, 3.4]])  # the default seta's linear guided compliance, rounded (symmetric, SPD)
A = np.array([-0.208, 0.112])  # its pad moment per unit load
B = np.array([[2.0, 0.3], [0.3, 1.0]])


def exact(ft, fn):
    """An analytic guided response with the default seta's linear part: ``W* = f.Cf/2 - (f.Bf)^(3/2) / 3`` (a
    stiffening seta, ``u = grad W*``) and a pad moment with quadratic and cubic remainders (strong enough that
    some rays' criterion turns back below 1: a tangency)."""
    q = B[0, 0] * ft * ft + 2 * B[0, 1] * ft * fn + B[1, 1] * fn * fn
    sq = np.sqrt(q)
    u_t = C[0, 0] * ft + C[0, 1] * fn - sq * (B[0, 0] * ft + B[0, 1] * fn)
    u_n = C[1, 0] * ft + C[1, 1] * fn - sq * (B[1, 0] * ft + B[1, 1] * fn)
    m_c = A[0] * ft + A[1] * fn + 0.01 * (ft * ft - 0.5 * ft * fn + 2 * fn * fn) - 0.004 * fn ** 3
    return m_c, u_t, u_n


def analytic_model(n_rays: int, r_end=1.2, steps=40, sectors=()) -> CoupledSeta:
    """:func:`exact` tabulated on ``n_rays`` rays as the calibration tabulates the beam; ``sectors``: ``(lo_deg,
    hi_deg, r_end, end)``, rays in that sector end early for that reason (a fold, the window, a failure)."""
    rays = []
    for phi in np.linspace(-math.pi, math.pi, n_rays, endpoint=False):
        top, end = r_end, "detached"
        for lo, hi, r_stop, why in sectors:
            if lo <= math.degrees(phi) <= hi:
                top, end = r_stop, why
        r = np.linspace(0.0, top, steps + 1)
        rays.append(RayStates(float(phi), r, *exact(r * math.cos(phi), r * math.sin(phi)), end))
    table = _table(rays, C, A, CoupledSettings(n_r=40, r_scale=0.05), LAM)
    return CoupledSeta(THETA0, LAM, C, A, table, {"f_n_min": -0.5})


#: the search's public criterion and its own evaluation of the interpolant (power-basis pieces) differ by rounding,
#: ~1e-14 in the criterion: a crossing may lie that much below the reference's bracket (measured: up to 7.8e-14
#: relative on the family's rays)
BELOW = 1e-13


def reference_boundary(model, phi, nodes=20):
    """``(r_lo, r_hi, status, sign)`` per ray: the crossing bracketed to 1e-14 (``r_hi`` at or above it; inf and
    the ray's end where the criterion stays below 1 up to the reach) and the sign of the pad moment at ``r_hi``."""
    c, s = np.cos(phi), np.sin(phi)
    reach = model.response(1e-9 * c, 1e-9 * s)["reach"]
    ends = model.coverage(2.0 * reach * c + c, 2.0 * reach * s + s)
    r_s = model.table.r_scale
    r = r_s * np.sinh(np.arcsinh(reach / r_s)[:, None] * np.linspace(0.0, 1.0, nodes))

    def crit(x, sel):
        return model.criterion(x * c[sel], x * s[sel])

    hit = crit(r, np.arange(phi.size)[:, None]) >= 1.0
    found = hit.any(axis=1)
    sel = np.flatnonzero(found)
    k = np.argmax(hit[sel], axis=1)
    lo, hi = r[sel, k - 1], r[sel, k]
    for _ in range(200):
        going = hi - lo > 1e-14 * hi
        if not going.any():
            break
        mid = 0.5 * (lo + hi)
        up = crit(mid, sel) >= 1.0
        lo, hi = np.where(going & ~up, mid, lo), np.where(going & up, mid, hi)
    r_lo, r_hi = np.full(phi.size, np.inf), np.full(phi.size, np.inf)
    r_lo[sel], r_hi[sel] = lo, hi
    status = np.where(found, "detached", ends).astype(object)
    sign = np.zeros(phi.size)
    sign[sel] = np.sign(model.response(hi * c[sel], hi * s[sel])["m_c"])
    return r_lo, r_hi, status, sign
