"""The coupled reduced seta: the guided curved beam's own response, tabulated once, evaluated in microseconds.

The pad of a stuck seta is held parallel to the surface and its root section is clamped, so the seta is a
*guided* beam: for given root loads ``f = (f_t, f_n)`` its state is fixed, and three numbers matter to the
adhesion region and the energy: the pad moment ``m_c(f)`` and the root displacement ``u(f) = (u_t, u_n)``.
The two-spring model (:class:`reduced.GeckoSeta`) gives them from two rotational springs and a linear chord
spring; it drops the tension–moment coupling of a curved seta and its straightening under tension.
:class:`CoupledSeta` keeps both by construction:

* **exact in the linear limit**: ``m_c = a . f + O(|f|^2)`` and ``u = C f + O(|f|^2)`` with ``a`` and the
  symmetric ``C`` those of the linear guided beam (the Schur complement of the full 3x3 chord-frame tip
  compliance with the tip rotation held: docs/reduced.md);
* **large rotation and straightening**: the remainders ``dm = m_c - a . f`` and ``dW = W* - f . C f / 2`` (``W*``
  the complementary energy ``int u . df``) are tabulated along rays of load directions ``phi`` from the
  large-deflection beam (fem/, through :mod:`calibration.coupled`), each ray on its own radial grid uniform in
  ``s = asinh(r / r_s)``; between grid points a cubic Hermite in ``s``, between rays a cubic Hermite in ``phi``
  that uses only the two rays on either side (local: a ray that ends early or a sharp change of the response
  with direction spoils nothing beyond its neighbours, and rays can be added where they are needed). ``dW``
  (tabulated as ``dW / r``) carries its exact derivatives from the beam (``dW_r = u . e_r - (C f) . e_r``,
  ``dW_phi = r (u . e_phi - (C f) . e_phi)``); ``dm``'s slopes are finite differences;
* **energy-consistent**: ``u`` is the gradient of the interpolated complementary energy ``W*(f)``, so the stored
  energy ``U = f . u - W*`` equals the work ``int f . du`` along *any* stuck path exactly (path independence
  holds for the interpolant, not only approximately);
* **honest at its edges**: each tabulated ray ends where the beam detached (plus a margin), met a limit point
  (a fold: the seta snaps), left the admissible chord angles, or failed; a load between two rays is covered as
  far as both reach; loads beyond are not computed and are reported as such (``admissible = False`` with the
  reason in :meth:`CoupledSeta.coverage`), never extrapolated silently.

A :class:`CoupledSeta` without a table is the *linear* coupled guided beam (a baseline of the model-error
studies). ``import reduced`` stays numpy + scipy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from common import validate as _validate
from .coupled_search import RaySearch
from .equilibrium import Equilibrium

#: why a tabulated ray ends (:attr:`ResponseTable.ends`)
RAY_ENDS = ("detached", "window", "fold", "inadmissible", "failed")

#: loads per ray (uniform in ``s`` from this fraction of its boundary load to it) at which a ray whose boundary load
#: is inadmissible is scanned for its first inadmissible load (:meth:`CoupledSeta._admissible_part`)
ADMISSIBLE_NODES = 96
ADMISSIBLE_FROM = 0.6

#: the Illinois steps that then refine it inside its bracket, and their relative tolerance
ADMISSIBLE_STEPS = 30
ADMISSIBLE_RTOL = 1e-12

#: the most load directions of a region (each costs ~20 evaluations of the table and a few refinements;
#: 1e5 directions take about a second and 100 MB)
MAX_RAYS = 100_000


_FIELDS = ("gw", "gw_s", "gw_p", "dm", "dm_p")


@dataclass(frozen=True, eq=False)
class ResponseTable:
    """The nonlinear remainder of the guided beam's response along load rays.

    Attributes
    ----------
    phi : (n_phi,) load directions, rad, ascending within one turn, ``f = r (cos phi, sin phi)`` (denser where
        the response turns fast with direction: the calibration adds rays where held-out rays disagree)
    r_end : (n_phi,) the largest load magnitude computed on each ray; ray ``j``'s radial grid is ``n_r`` points
        uniform in ``s = asinh(r / r_scale)`` from 0 to ``asinh(r_end[j] / r_scale)``
    gw, gw_s, gw_p : (n_phi, n_r) ``g = dW / r`` (``O(r^2)``, so that ``dW = r g`` is ``O(r^3)`` and its
        gradient ``O(r^2)`` inside the first grid cell too) and its derivatives in ``s`` and ``phi``
    dm, dm_p : (n_phi, n_r) ``dm`` and its derivative in ``phi``
    ends : (n_phi,) why each ray ends, one of :data:`RAY_ENDS`
    r_scale : radial stretch ``r_s``
    error : a-posteriori errors on rays held out of the table (filled by the calibration)
    """

    phi: np.ndarray
    r_end: np.ndarray
    gw: np.ndarray
    gw_s: np.ndarray
    gw_p: np.ndarray
    dm: np.ndarray
    dm_p: np.ndarray
    ends: tuple
    r_scale: float
    error: dict = field(default_factory=dict)

    def __post_init__(self):
        phi = np.asarray(self.phi, float)
        n_phi = phi.size
        if n_phi < 8:
            raise _validate.expected("phi", "at least 8 directions", n_phi)
        if not (np.all(np.diff(phi) > 0) and phi[-1] - phi[0] < 2 * math.pi and
                np.diff(np.append(phi, phi[0] + 2 * math.pi)).max() < 1.0):
            raise _validate.expected("phi", "ascending directions within one turn, none more than 1 rad apart", phi.tolist())
        n_r = np.shape(self.gw)[-1] if np.ndim(self.gw) == 2 else 0
        if n_r < 4:
            raise _validate.expected("gw", f"shape ({n_phi}, n_r >= 4)", np.shape(self.gw))
        for name in _FIELDS:
            a = np.asarray(getattr(self, name), float)
            if a.shape != (n_phi, n_r) or not np.all(np.isfinite(a)):
                raise _validate.expected(name, f"finite values of shape ({n_phi}, {n_r})", a.shape)
            object.__setattr__(self, name, a)
        r_end = np.asarray(self.r_end, float)
        if r_end.shape != (n_phi,) or not np.all(np.isfinite(r_end) & (r_end > 0)):
            raise _validate.expected("r_end", f"{n_phi} finite magnitudes > 0", r_end.tolist())
        if len(self.ends) != n_phi or any(e not in RAY_ENDS for e in self.ends):
            raise _validate.expected("ends", f"{n_phi} entries from {RAY_ENDS}", self.ends)
        if not (math.isfinite(self.r_scale) and self.r_scale > 0):
            raise _validate.expected("r_scale", "a finite number > 0", self.r_scale)
        object.__setattr__(self, "phi", phi)
        object.__setattr__(self, "r_end", r_end)
        object.__setattr__(self, "ends", tuple(self.ends))

    @property
    def n_r(self) -> int:
        return self.gw.shape[1]

    def as_dict(self) -> dict:
        """JSON-ready (lists of floats)."""
        d = {name: getattr(self, name).tolist() for name in ("phi", "r_end", *_FIELDS)}
        return {**d, "ends": list(self.ends), "r_scale": float(self.r_scale), "error": dict(self.error)}

    @classmethod
    def from_dict(cls, d: dict) -> "ResponseTable":
        return cls(*(np.asarray(d[k], float) for k in ("phi", "r_end", *_FIELDS)), tuple(d["ends"]),
                   float(d["r_scale"]), dict(d.get("error", {})))


def _hermite(t):
    """Cubic Hermite basis at ``t`` in [0, 1]: values ``(h00, h10, h01, h11)`` and their ``t``-derivatives."""
    t2, t3 = t * t, t * t * t
    return ((2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2),
            (6 * t2 - 6 * t, 3 * t2 - 4 * t + 1, -6 * t2 + 6 * t, 3 * t2 - 2 * t))


class _Interpolant:
    """Evaluation of a :class:`ResponseTable`: cubic Hermite in ``s`` along each ray, then in ``phi`` between the
    two rays on either side of the load."""

    def __init__(self, table: ResponseTable):
        self.table, self.n, self.n_r = table, table.phi.size, table.n_r
        self.r_scale, self.r_end, self.ends = table.r_scale, table.r_end, table.ends
        self.ends_array = np.asarray(table.ends, dtype=object)
        self.flat_end = self.ends_array == "inadmissible"  # (the rays whose neighbours' admissibility is checked)
        self.phi0 = float(table.phi[0])
        self.nodes = np.append(table.phi, table.phi[0] + 2 * math.pi)
        self.s_end = np.arcsinh(table.r_end / table.r_scale)
        self.h = self.s_end / (self.n_r - 1)  # (n_phi,) radial step of each ray, in s
        # the radial pieces of g, g_phi (the displacements) and of dm, dm_phi (the detachment searches) in the power
        # basis, one contiguous row per coefficient: (8, n_phi * (n_r - 1)), rows (field, power), column
        # ray * (n_r - 1) + cell (a gather of whole rows: no strided arithmetic). The tables are each model's own
        # memory (0.9 MB on the default seta): built once, with no other copy kept (a first region's time includes
        # the pages it touches)
        y = _samples(table)
        n_phi, n_r = y.shape[1:]
        cells = n_phi * (n_r - 1)
        # g's and g_phi's pieces; dm's and dm_phi's with their t-derivatives' beside them (c1, 2 c2, 3 c3, 0): one
        # gather gives a detachment search both the criterion and its slope; rows (kind, field, power), kind 0 the
        # values
        self.gw_rows = np.empty((8, cells))
        pieces = np.empty((2, 2, 4, cells))
        pw = _power_pieces(y, _t_slopes(y, table.gw_s, self.h))  # (16, n_phi, n_r); each ray's last column unused
        self.gw_rows.reshape(8, n_phi, n_r - 1)[...] = pw[:8, :, :-1]
        pieces[0].reshape(8, n_phi, n_r - 1)[...] = pw[8:, :, :-1]
        del pw
        pieces[1, :, 0] = pieces[0, :, 1]
        np.multiply(pieces[0, :, 2], 2.0, out=pieces[1, :, 1])
        np.multiply(pieces[0, :, 3], 3.0, out=pieces[1, :, 2])
        pieces[1, :, 3] = 0.0
        self.dm_pieces = pieces.reshape(16, -1)
        self.dm_rows = self.dm_pieces[:8]
        self.inv_h = 1.0 / self.h

    @cached_property
    def slope(self) -> dict:
        """The radial slopes in ``s`` of ``gw``, ``gw_p``, ``dm``, ``dm_p`` (the Hermite-basis evaluation of
        :meth:`fields`; each (n_phi, n_r)), the same as the pieces'."""
        y = _samples(self.table)
        return dict(zip(("gw", "gw_p", "dm", "dm_p"), _t_slopes(y, self.table.gw_s, self.h) / self.h[:, None]))

    def wrap(self, phi):
        """Directions mapped into ``[phi0, phi0 + 2 pi)``."""
        return self.phi0 + np.mod(phi - self.phi0, 2 * math.pi)

    def bracket(self, phi):
        """The rays ``j0, j1`` on either side of each (wrapped) direction and the fraction ``t`` between them."""
        x = self.wrap(phi)
        # x >= nodes[0], so the index is >= 0; x may round up to the last node (phi0 + 2 pi): ray n - 1 then
        j0 = np.minimum(np.searchsorted(self.nodes, x, side="right") - 1, self.n - 1)
        width = self.nodes[j0 + 1] - self.nodes[j0]
        return j0, (j0 + 1) % self.n, (x - self.nodes[j0]) / width, width

    def reach(self, phi):
        """Computed load magnitude in direction ``phi`` (the smaller end of the two rays around it, or the ray's
        own end on a tabulated ray) and the index of the ray that sets it."""
        j0, j1, t, _ = self.bracket(phi)
        first = self.reach_ray(j0, j1, t)
        return self.r_end[first], first

    def reach_ray(self, j0, j1, t):
        """The ray that sets the reach between rays ``j0``, ``j1`` at fraction ``t`` (:meth:`bracket`)."""
        first = np.where(self.r_end[j0] <= self.r_end[j1], j0, j1)
        return np.where(t <= 1e-12, j0, np.where(t >= 1 - 1e-12, j1, first))

    def _radial(self, j, s, names, deriv):
        """Fields ``names`` of rays ``j`` at ``s`` (clipped to each ray's grid), and with ``deriv`` their
        ``s``-derivatives."""
        x = np.clip(s / self.h[j], 0.0, self.n_r - 1)
        i = np.minimum(np.floor(x).astype(int), self.n_r - 2)
        t = x - i
        (h00, h10, h01, h11), (d00, d10, d01, d11) = _hermite(t)
        hj = self.h[j]
        out = {}
        for name in names:
            y = getattr(self.table, name)
            m = self.slope[name]
            y0, y1, m0, m1 = y[j, i], y[j, i + 1], m[j, i] * hj, m[j, i + 1] * hj
            out[name] = h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1
            if deriv:
                out[name + "'"] = (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) / hj
        return out

    def fields(self, r, phi, moment: bool = True):
        """``dm``, ``dW`` and the polar components of ``grad dW`` (``d dW/dr``, ``(1/r) d dW/d phi``) at ``(r, phi)``;
        without ``moment``, ``dm`` is None (not evaluated)."""
        j0, j1, t, width = self.bracket(phi)
        s = np.arcsinh(r / self.r_scale)
        names = ("gw", "gw_p", "dm", "dm_p") if moment else ("gw", "gw_p")
        a, b = self._radial(j0, s, names, True), self._radial(j1, s, names, True)
        (h00, h10, h01, h11), (d00, d10, d01, d11) = _hermite(t)
        dm = h00 * a["dm"] + h10 * width * a["dm_p"] + h01 * b["dm"] + h11 * width * b["dm_p"] if moment else None
        g = h00 * a["gw"] + h10 * width * a["gw_p"] + h01 * b["gw"] + h11 * width * b["gw_p"]
        g_s = h00 * a["gw'"] + h10 * width * a["gw_p'"] + h01 * b["gw'"] + h11 * width * b["gw_p'"]
        g_p = (d00 * a["gw"] + d01 * b["gw"]) / width + d10 * a["gw_p"] + d11 * b["gw_p"]
        # dW = r g: d dW/dr = g + r g_r, (1/r) d dW/d phi = g_phi
        return dm, r * g, g + r * g_s / np.sqrt(r * r + self.r_scale ** 2), g_p


    def gradient(self, r, phi):
        """The polar components of ``grad dW`` (``d dW/dr``, ``(1/r) d dW/d phi``) at ``(r, phi)``, as
        :meth:`fields` gives them, and the reach in direction ``phi`` (:meth:`reach`), from the power-basis pieces
        of ``g`` and ``g_phi`` (what the displacements need: the region's boundary rotations)."""
        j0, j1, t, width = self.bracket(phi)
        top = self.n_r - 1
        sides = np.array([j0, j1])
        q = r * (1.0 / self.r_scale)
        x = np.log(q + np.sqrt(q * q + 1.0))  # asinh(q) for q >= 0 (to rounding in s: the cell's position)
        x = x * self.inv_h[sides]
        np.minimum(x, top, out=x)
        i = x.astype(np.intp)
        np.minimum(i, top - 1, out=i)
        u = x - i
        c = np.take(self.gw_rows, sides * top + i, axis=1).reshape(2, 4, 2, -1)  # field (g, g_phi), power, side, load
        val = c[:, 3] * u  # Horner in place: (field, side, load)
        val += c[:, 2]
        val *= u
        val += c[:, 1]
        val *= u
        val += c[:, 0]
        der = c[:, 3] * (3.0 * u)  # d/ds
        der += 2.0 * c[:, 2]
        der *= u
        der += c[:, 1]
        der *= self.inv_h[sides]
        del c, x, i, u  # (the gathered pieces are the largest arrays here: their memory is reused below)
        # the angular cubic Hermite basis (h00 = 1 - h01, d00 = -d01)
        t2 = t * t
        t3 = t2 * t
        h01, h11 = 3.0 * t2 - 2.0 * t3, t3 - t2
        h10 = h11 - t2 + t
        d01 = 6.0 * (t - t2)
        d11 = 3.0 * t2 - 2.0 * t
        d10 = d11 - 2.0 * t + 1.0
        hw0, hw1 = h10 * width, h11 * width
        g_s = der[0, 0] + h01 * (der[0, 1] - der[0, 0]) + hw0 * der[1, 0] + hw1 * der[1, 1]
        g = val[0, 0] + h01 * (val[0, 1] - val[0, 0]) + hw0 * val[1, 0] + hw1 * val[1, 1]
        g_p = d01 * (val[0, 1] - val[0, 0]) / width + d10 * val[1, 0] + d11 * val[1, 1]
        return g + r * g_s / np.sqrt(r * r + self.r_scale ** 2), g_p, self.r_end[self.reach_ray(j0, j1, t)]


def _samples(table) -> np.ndarray:
    """The four interpolated fields ``gw``, ``gw_p``, ``dm``, ``dm_p`` of a table, (4, n_phi, n_r)."""
    return np.stack([table.gw, table.gw_p, table.dm, table.dm_p])


def _t_slopes(y, gw_s, h) -> np.ndarray:
    """Radial slopes per step (in ``t = s / h``) of the fields ``y`` (:func:`_samples`): ``g``'s exact ones from
    the beam (``gw_s h``), the others' finite differences (centred inside, second-order one-sided at a ray's end),
    all fields at once on flat arrays; none at zero load (every remainder is ``O(r^2)`` there: the exact linear
    limit)."""
    flat = y.reshape(y.shape[0], -1)
    mt = np.empty_like(flat)
    np.subtract(flat[:, 2:], flat[:, :-2], out=mt[:, 1:-1])
    mt *= 0.5
    mt = mt.reshape(y.shape)
    mt[1:, :, -1] = 0.5 * (3.0 * y[1:, :, -1] - 4.0 * y[1:, :, -2] + y[1:, :, -3])
    np.multiply(gw_s, h[:, None], out=mt[0])
    mt[:, :, 0] = 0.0
    return mt


def _power_pieces(y, m):
    """Power-basis coefficients ``(c0, c1, c2, c3)`` in ``t`` of the cubic Hermite pieces between consecutive
    samples ``y`` (``(fields, rays, n)``) with ``t``-scaled slopes ``m``: shape ``(fields * 4, rays, n)``, row
    ``4 field + power``, the piece of cell ``i`` at column ``i`` (column ``n - 1`` of each ray holds no piece).

    The arithmetic runs on each field's samples as one flat array (a piece per pair of consecutive samples, the
    pairs that straddle two rays left in the unused columns): a few long contiguous operations, not one per ray."""
    n_f, n_rays, n = y.shape
    y, m = y.reshape(n_f, -1), m.reshape(n_f, -1)
    y0, y1, m0, m1 = y[:, :-1], y[:, 1:], m[:, :-1], m[:, 1:]
    dy = y1 - y0
    out = np.empty((n_f, 4, n_rays * n))
    out[:, 0, :-1] = y0
    out[:, 1, :-1] = m0
    out[:, 2, :-1] = 3.0 * dy - 2.0 * m0 - m1
    out[:, 3, :-1] = m0 + m1 - 2.0 * dy
    return out.reshape(n_f * 4, n_rays, n)


@dataclass(frozen=True, eq=False)
class CoupledSeta:
    """The guided seta with all its couplings and its large-rotation response (module docstring).

    Parameters
    ----------
    theta0 : canting angle, rad, in (0, pi/2]
    lam : aspect ratio ``L0 / w`` > 0
    compliance : (2, 2) symmetric positive definite linear guided compliance, ``u = C f`` (units of ``L0`` per
        ``sigma_ad w b``)
    moment_gain : (2,) linear pad moment per unit load, ``m_c = a . f`` (units of ``L0``)
    table : :class:`ResponseTable` or None
        The nonlinear remainder; ``None`` gives the linear coupled guided beam.
    source : free-form provenance (the FE settings that produced the table)

    Methods ``equilibrium``, ``adhesion_region``, ``energy_map`` and ``load_path`` have the meaning they have
    for the other reduced models (docs/model.md conventions).
    """

    theta0: float
    lam: float
    compliance: np.ndarray
    moment_gain: np.ndarray
    table: ResponseTable | None = None
    source: dict = field(default_factory=dict, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "theta0", _validate.canting_angle(self.theta0))
        object.__setattr__(self, "lam", _validate.positive("lam", self.lam))
        C = np.asarray(self.compliance, dtype=float)
        if C.shape != (2, 2) or not np.all(np.isfinite(C)):
            raise _validate.expected("compliance", "a finite (2, 2) array", C.shape)
        if abs(C[0, 1] - C[1, 0]) > 1e-9 * np.abs(C).max():
            raise _validate.expected("compliance", "a symmetric matrix (Maxwell-Betti)", C.tolist())
        C = 0.5 * (C + C.T)
        if not (C[0, 0] > 0 and C[0, 0] * C[1, 1] - C[0, 1] * C[1, 0] > 0):  # Sylvester's criterion
            raise _validate.expected("compliance", "a positive definite matrix", C.tolist())
        a = np.asarray(self.moment_gain, dtype=float)
        if a.shape != (2,) or not np.all(np.isfinite(a)):
            raise _validate.expected("moment_gain", "2 finite numbers", self.moment_gain)
        if self.table is not None and not isinstance(self.table, ResponseTable):
            raise _validate.expected("table", "a ResponseTable or None", type(self.table).__name__)
        object.__setattr__(self, "compliance", C)
        object.__setattr__(self, "moment_gain", a)
        object.__setattr__(self, "_splines", None if self.table is None else _Interpolant(self.table))
        object.__setattr__(self, "_polygons", {})  # rays -> the region's ray polygon (it depends on nothing else)

    def parameters(self) -> dict:
        """A JSON-ready summary: the linear part, the table's size and its measured error, the FE settings."""
        t = self.table
        return {"theta0": self.theta0, "lam": self.lam, "compliance": self.compliance.tolist(),
                "moment_gain": self.moment_gain.tolist(), "source": dict(self.source),
                "table": None if t is None else {"rays": int(t.phi.size), "radii_per_ray": t.n_r,
                                                 "error": dict(t.error)}}

    def as_dict(self) -> dict:
        """JSON-ready parameters (the calibration caches them)."""
        return {"theta0": self.theta0, "lam": self.lam, "compliance": self.compliance.tolist(),
                "moment_gain": self.moment_gain.tolist(), "source": dict(self.source),
                "table": None if self.table is None else self.table.as_dict()}

    @classmethod
    def from_dict(cls, d: dict) -> "CoupledSeta":
        table = None if d.get("table") is None else ResponseTable.from_dict(d["table"])
        return cls(float(d["theta0"]), float(d["lam"]), np.asarray(d["compliance"], float),
                   np.asarray(d["moment_gain"], float), table, dict(d.get("source", {})))

    # --- the response fields -------------------------------------------------------------------------
    @property
    def linear(self) -> "CoupledSeta":
        """The same seta without the nonlinear table: the linear coupled guided beam."""
        return CoupledSeta(self.theta0, self.lam, self.compliance, self.moment_gain, None, self.source)

    def response(self, f_t, f_n) -> dict:
        """Pad moment, root displacement, complementary energy and coverage at loads ``(f_t, f_n)``.

        Returns a dict of arrays of the broadcast shape: ``m_c``, ``u_t``, ``u_n``, ``w`` (``W*``), ``covered``
        (the load lies within the computed part of its ray), ``reach`` (that ray's computed magnitude) and ``ray``
        (the index of the tabulated ray that sets it; None without a table).
        """
        ft, fn = _validate.loads(f_t, f_n)
        return self._response(ft, fn)

    def _response(self, ft, fn, moment: bool = True) -> dict:
        """:meth:`response` on checked loads; without ``moment``, the displacements and coverage only (``m_c`` and
        ``w`` are None)."""
        C, a = self.compliance, self.moment_gain
        u_t = C[0, 0] * ft + C[0, 1] * fn
        u_n = C[1, 0] * ft + C[1, 1] * fn
        m_c = a[0] * ft + a[1] * fn if moment else None
        w = 0.5 * (ft * u_t + fn * u_n) if moment else None
        if self._splines is None:
            return {"m_c": m_c, "u_t": u_t, "u_n": u_n, "w": w, "covered": np.ones(ft.shape, bool),
                    "reach": np.full(ft.shape, math.inf), "ray": None}
        sp = self._splines
        r = np.hypot(ft, fn)
        phi = sp.wrap(np.arctan2(fn, ft))
        dm, dw, dw_r, d_t = sp.fields(r, phi, moment)
        # u = grad W* in polar components: radial dW_r, tangential (1/r) dW_phi
        c, si = np.cos(phi), np.sin(phi)
        reach, ray = sp.reach(phi)
        return {"m_c": m_c + dm if moment else None, "u_t": u_t + dw_r * c - d_t * si,
                "u_n": u_n + dw_r * si + d_t * c, "w": w + dw if moment else None,
                "covered": r <= reach * (1 + 1e-12), "reach": reach, "ray": ray}

    def _displacement(self, ft, fn):
        """Root displacement ``(u_t, u_n)`` and coverage at loads (what the region's boundary rotations need)."""
        C = self.compliance
        u_t = C[0, 0] * ft + C[0, 1] * fn
        u_n = C[1, 0] * ft + C[1, 1] * fn
        if self._splines is None:
            return u_t, u_n, np.ones(ft.shape, bool)
        r = np.sqrt(ft * ft + fn * fn)
        dw_r, d_t, reach = self._splines.gradient(r, np.arctan2(fn, ft))
        # the polar unit vectors from the load itself (the remainder vanishes at zero load, where they are moot)
        with np.errstate(invalid="ignore", divide="ignore"):
            inv_r = np.where(r > 0, 1.0 / r, 0.0)
        c, si = ft * inv_r, fn * inv_r
        return u_t + dw_r * c - d_t * si, u_n + dw_r * si + d_t * c, r <= reach * (1 + 1e-12)

    def coverage(self, f_t, f_n) -> np.ndarray:
        """Why a load is not covered: '' where it is, else the end of the ray it lies beyond
        (:data:`RAY_ENDS`: 'detached' — the pad had let go well before; 'fold' — the seta snapped; ...)."""
        ft, fn = _validate.loads(f_t, f_n)
        if self._splines is None:
            return np.full(ft.shape, "", dtype=object)
        sp = self._splines
        reach, first = sp.reach(np.arctan2(fn, ft))
        out = np.array([sp.ends[j] for j in first.ravel()], dtype=object).reshape(ft.shape)
        out[np.hypot(ft, fn) <= reach * (1 + 1e-12)] = ""
        return out

    # --- equilibrium --------------------------------------------------------------------------------
    def equilibrium(self, f_t, f_n) -> Equilibrium:
        """The guided seta at loads ``(f_t, f_n)`` (see :class:`reduced.Equilibrium`).

        ``stuck`` means stuck along the whole proportional path from zero (the same definition as the FE
        levels' ray regions; a pad that let go on the way does not re-attach). Loads beyond the computed part
        of their ray have NaN fields and ``admissible = False``; those beyond a fold are ``snapped``.
        """
        ft, fn = _validate.loads(f_t, f_n)
        resp = self._response(ft, fn)
        x = (np.cos(self.theta0) + resp["u_t"], np.sin(self.theta0) + resp["u_n"])
        chord = np.hypot(*x)
        theta = np.arctan2(x[1], x[0])
        admissible = resp["covered"] & (theta > 0) & (theta < math.pi) & (chord > 0)
        r_det, _ = self.detachment_along(np.arctan2(fn, ft))
        r = np.hypot(ft, fn)
        stuck = admissible & (r < r_det) & (fn < 1.0)
        eps, dtheta = chord - 1.0, theta - self.theta0
        m_c = resp["m_c"]
        m_g = chord * (fn * np.cos(theta) - ft * np.sin(theta)) - m_c
        energy = ft * resp["u_t"] + fn * resp["u_n"] - resp["w"]
        keep = np.where(admissible, 1.0, np.nan)
        snapped = np.zeros(ft.shape, bool)
        snap_load = np.full(ft.shape, np.nan)
        if self._splines is not None:  # beyond the end of a ray that ended in a fold: the seta snapped on the way
            snapped = np.array([e == "fold" for e in self._splines.ends])[resp["ray"]] & ~resp["covered"]
            snap_load = np.where(snapped, resp["reach"] / np.where(r > 0, r, 1.0), np.nan)
        nan = np.full(ft.shape, np.nan)
        return Equilibrium(ft, fn, dtheta * keep, eps * keep, m_c * keep, m_g * keep, energy * keep,
                           resp["u_t"] * keep, resp["u_n"] * keep, stuck, admissible, admissible, snapped,
                           snap_load, nan, nan, np.zeros(ft.shape, bool))

    def criterion(self, f_t, f_n) -> np.ndarray:
        """``f_n + 6 lam |m_c|`` at the loads (the pad lets go where it reaches 1, Eq. 2-3)."""
        ft, fn = _validate.loads(f_t, f_n)
        return fn + 6.0 * self.lam * np.abs(self._response(ft, fn)["m_c"])

    # --- rays and the region -------------------------------------------------------------------------
    def boundary_along(self, phi):
        """Where the stuck states end along rays ``f = r (cos phi, sin phi)``: the first detachment, or the ray's
        last computed load where the pad does not let go within it (``inf`` for the linear model there).

        Returns ``(r, status)`` as :meth:`detachment_along` (the status says which)."""
        phi = np.asarray(phi, dtype=float)
        r, status, _ = self._boundary(phi.ravel())
        return r.reshape(phi.shape), status.reshape(phi.shape)

    def detachment_along(self, phi, r_max: float = 20.0):
        """First detachment along rays ``f = r (cos phi, sin phi)``.

        Returns ``(r_det, status)``: ``r_det`` (same shape as ``phi``; ``inf`` where the pad does not let go
        within the ray's computed part) and ``status`` — 'detached', or the ray's end
        ('fold', 'inadmissible', 'failed', 'window') where it did not.
        """
        phi = np.asarray(phi, dtype=float)
        shape = phi.shape
        phi = phi.ravel()
        if self._splines is None:
            return self._linear_detachment(np.cos(phi), np.sin(phi), r_max, shape)
        r, status, _ = self._boundary(phi, detached_only=True)
        return r.reshape(shape), status.reshape(shape)

    def _boundary(self, phi, detached_only: bool = False):
        """:meth:`boundary_along` (or, with ``detached_only``, :meth:`detachment_along`) on a flat array of
        directions, with the sign of the pad moment at each detachment (0 where the ray does not detach): the
        region's rays read it to find the tongue, whose tip is where that sign changes. The search:
        :class:`reduced.coupled_search.RaySearch`."""
        if self._splines is None:
            c, s = np.cos(phi), np.sin(phi)
            r, status = self._linear_detachment(c, s, 20.0, phi.shape)
            a = self.moment_gain
            return r, status, np.where(np.isfinite(r), np.sign(a[0] * c + a[1] * s), 0.0)
        search = self._search(phi)
        return self._outcome(search, *search.first_detachment(), detached_only)

    def _search(self, phi) -> RaySearch:
        """The detachment search along the directions ``phi`` (flat; a model with a table)."""
        return RaySearch(self._splines, self.moment_gain, self.lam, phi)

    def _outcome(self, search, r_det, found, sign, detached_only: bool = False, admissible: bool = True):
        """:meth:`_boundary` from a search and its :meth:`RaySearch.first_detachment`; without ``admissible``, a
        ray beside a tabulated ray that ends 'inadmissible' is not checked for an earlier inadmissible load
        (:meth:`_admissible_part`: the default region's uniform rays, whose first region it would slow by a fifth)."""
        status = self._splines.ends_array[search.first]
        status[found] = "detached"
        if not detached_only:
            r_det = np.where(found, r_det, search.reach)
            if admissible:
                r_det, status, sign = self._admissible_part(search, r_det, status, sign)
        return r_det, status, sign

    def _admissible_part(self, search, r, status, sign):
        """The stuck states along the rays of ``search`` end where the interpolated response leaves the admissible
        chord angles, if that comes before ``r`` (the detachment or the reach), as :meth:`equilibrium` says: the
        chord angle lies in ``(0, pi)`` exactly where ``sin theta0 + u_n > 0`` (:meth:`_lift`).

        A tabulated ray that ends 'inadmissible' lies flat at its own end, but between it and its neighbour the
        interpolated response may lie flat earlier, before the reach or the detachment (on the default seta up to
        7.1 % of the reach before, over 361 rays). On the rays beside such a ray whose boundary load is
        inadmissible, the first inadmissible load is found on :data:`ADMISSIBLE_NODES` loads uniform in ``s`` from
        :data:`ADMISSIBLE_FROM` ``r`` (from zero load where the seta lies flat there already) to ``r`` and refined
        inside its bracket by Illinois false position to :data:`ADMISSIBLE_RTOL` (a load at or just beyond it): the
        ray ends there, 'inadmissible', sign 0. Not checked: rays between two tabulated rays that
        ended elsewhere (the beam was admissible up to both ends), and a ray whose boundary load is admissible (an
        inadmissible stretch that closes again before it)."""
        sp = self._splines
        j0 = search.j0
        cand = np.flatnonzero(sp.flat_end[j0] | sp.flat_end[(j0 + 1) % sp.n])
        if cand.size == 0:
            return r, status, sign
        cand = cand[np.isfinite(r[cand])]
        c, s = np.cos(search.phi[cand]), search.sin[cand]
        hit = self._lift(r[cand] * c, r[cand] * s) <= 0.0
        if not hit.any():
            return r, status, sign
        bad, c, s = cand[hit], c[hit], s[hit]
        r_s = sp.r_scale
        s_end = np.arcsinh(r[bad] / r_s)
        # the scan over the outer part of the ray (where a flat neighbour's end lies); if the seta lies flat already
        # at its start, again from zero load
        start = np.arcsinh(ADMISSIBLE_FROM * r[bad] / r_s)
        for _ in range(2):
            h = (s_end - start) / (ADMISSIBLE_NODES - 1)
            nodes = start[:, None] + h[:, None] * np.arange(ADMISSIBLE_NODES)
            rr = r_s * np.sinh(nodes)
            y = self._lift(rr * c[:, None], rr * s[:, None])
            y[:, -1] = np.minimum(y[:, -1], 0.0)  # (the boundary load: inadmissible, also to rounding)
            again = (y[:, 0] <= 0.0) & (start > 0.0)
            if not again.any():
                break
            start = np.where(again, 0.0, start)
        y[:, 0] = np.where(start > 0.0, y[:, 0], math.sin(self.theta0))  # (from zero load: the unloaded seta)
        k = np.argmax(y <= 0.0, axis=1)  # >= 1
        rows = np.arange(bad.size)
        lo, hi = rr[rows, k - 1], rr[rows, k]
        y_lo, y_hi = y[rows, k - 1], y[rows, k]
        lo = np.where(start > 0.0, lo, np.where(k == 1, 0.0, lo))
        side = np.zeros(bad.size)
        for _ in range(ADMISSIBLE_STEPS):  # Illinois false position in r inside the bracket
            going = hi - lo > ADMISSIBLE_RTOL * hi
            if not going.any():
                break
            with np.errstate(invalid="ignore", divide="ignore"):
                x = hi - y_hi * (hi - lo) / (y_hi - y_lo)
            x = np.where(np.isfinite(x) & (x > lo) & (x < hi), x, 0.5 * (lo + hi))
            yx = self._lift(x * c, x * s)
            up, down = going & (yx <= 0.0), going & (yx > 0.0)
            lo, y_lo = np.where(down, x, lo), np.where(down, yx, y_lo)
            hi, y_hi = np.where(up, x, hi), np.where(up, yx, y_hi)
            y_lo = np.where(up & (side == 1), 0.5 * y_lo, y_lo)  # an end kept twice in a row counts half
            y_hi = np.where(down & (side == -1), 0.5 * y_hi, y_hi)
            side = np.where(up, 1, np.where(down, -1, side))
        r, status, sign = r.copy(), status.copy(), np.array(sign, dtype=float)
        r[bad], status[bad], sign[bad] = hi, "inadmissible", 0.0
        return r, status, sign

    def _lift(self, ft, fn):
        """``sin theta0 + u_n`` at loads (any shape; a model with a table): the chord's height over the surface in
        units of ``L0`` (the chord angle lies in ``(0, pi)`` where it is positive)."""
        shape = np.shape(ft)
        _, u_n, _ = self._displacement(np.ravel(ft), np.ravel(fn))  # (flat: the interpolant's gradient takes 1-D)
        return (math.sin(self.theta0) + u_n).reshape(shape)

    def _linear_detachment(self, c, s, r_max, shape):
        a = self.moment_gain
        denom = s + 6.0 * self.lam * np.abs(a[0] * c + a[1] * s)
        r_det = np.where(denom > 0, 1.0 / np.where(denom > 0, denom, 1.0), np.inf)
        status = np.where(np.isfinite(r_det), "detached", "window").astype(object)
        return r_det.reshape(shape), status.reshape(shape)

    def adhesion_region(self, n: int = 400, f_n_min: float = -0.5, rays: int | str | None = None):
        """The region of loads that stay stuck along their proportional path from zero.

        Parameters
        ----------
        n : rows in ``f_n`` of the returned :class:`reduced.AdhesionRegion` (from ``f_n_min`` to 1), at most
            :data:`reduced.region.MAX_SAMPLES`
        f_n_min : lower end of the window, in [-100, 1)
        rays : load directions sampled uniformly in angle (default 720, every half degree; 16 to :data:`MAX_RAYS`),
            plus 128 that home in on the top of the region; or ``"adaptive"``: rays placed where the boundary needs
            them (:func:`reduced.coupled_region.adaptive_polygon`; the method text states their count and the
            polygon's sampling error)

        The boundary is the first detachment along each ray (false position to 1e-12 on the interpolated
        field); rows are the scan lines of that polygon (several intervals where it is not
        convex). A ray that ends at a fold or at an inadmissible state before its pad lets go leaves the region
        uncertified on that side, and the region says so (``open_min``/``open_max``).
        """
        from .coupled_region import region_from_rays
        from .region import MAX_SAMPLES

        n = _validate.count("n", n, 2, MAX_SAMPLES)
        if rays is None:
            rays = 720
        elif isinstance(rays, str):
            if rays != "adaptive":
                raise _validate.expected("rays", f"an integer in [16, {MAX_RAYS}] or 'adaptive'", rays)
            rays = None
        else:
            rays = _validate.count("rays", rays, 16, MAX_RAYS)
        return region_from_rays(self, n, _validate.real("f_n_min", f_n_min), rays)

    def energy_map(self, f_t, f_n):
        """Stored energy on the grid ``f_t`` x ``f_n`` (see :func:`reduced.energy.energy_map`)."""
        from .energy import energy_map

        return energy_map(self, f_t, f_n)

    def load_path(self, points, n: int = 200):
        """The state along a polyline load path from zero (see :func:`reduced.coupled_region.follow`)."""
        from .coupled_region import follow

        return follow(self, points, n)
