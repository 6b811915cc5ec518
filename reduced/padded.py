"""The coupled seta on a compliant pad: :class:`reduced.CoupledSeta` with the pad's criterion and its tip spring.

:class:`PaddedSeta` composes a :class:`reduced.CoupledSeta` (the guided beam's response, the reduced model to trust
for the seta) with a pad criterion (:class:`reduced.pad.PadCriterion`: the traction of a thin pad on its Winkler
layer, averaged over a window as the 2-D contact-stress level does) in place of Eq. 2, and with the interface's
rotational spring in series with the seta's tip:

* **the tip spring**: the guided beam holds the tip's rotation at zero; on the layer the footprint rotates by
  ``M / K_r`` (:meth:`reduced.pad.WinklerPad.rotational_stiffness`). With the seta's tip compliance ``S_aa`` (rotation
  per unit tip moment of the root-clamped seta, the ``(alpha, M)`` entry of the 3x3 chord-frame compliance) the
  linear pad moment is ``rho a . f`` with ``rho = S_aa / (S_aa + 1/K_r)`` and the root compliance gains
  ``(1 - rho) S_aa a a^T`` — both exact for the linear seta (the Schur complement of the 3x3 compliance with the
  tip spring). The large-deflection remainder of the table is scaled by the same ``rho``: exact where the seta's
  tangent tip compliance is its linear one, and a small error (``(1 - rho)`` times the relative change of the tangent
  compliance) where it is not (docs/reduced.md, "The pad correction");
* **or the junction as the 2-D level solves it** (:class:`Junction`: the 2-D model's own linear response on its pad,
  :func:`fem.continuum.influence.linear_pad` through :mod:`calibration.pad`): its linear pad moment ``a_2 . f``,
  root compliance ``C_2`` and rotational compliance ``c_r`` (the seta's bending and the junction's in series). The
  pad moment is ``m_c = rho m_g(f) + (a_2 - rho a) . f`` with ``rho = S_aa / c_r`` and ``m_g`` the coupled seta's
  (guided) moment, the root displacement ``u_g(f) + (C_2 - C) f``: the linear limit is the 2-D level's to round-off
  (the whole 3 x 3 compliance of the junction, its rotation under the forces included), and the large-rotation
  remainder is the coupled seta's, scaled by ``rho`` as above (the seta's tip turned by the junction's rotation
  sheds ``theta / S_aa`` of its moment);
* **the criterion**: ``criterion(f_t, f_n, m_c)`` of the pad with the corrected pad moment
  (:class:`reduced.pad.PadCriterion`, or :class:`reduced.pad.InfluenceCriterion` of the 2-D level's influence
  functions), or, without one, Eq. 2 about the tip (``f_n + 6 lam |m_c|``: the 2-D level's ``measure="eq2"``).

The region is the first detachment along rays of the combined criterion, scanned into rows by
:func:`reduced.coupled_region.region_from_rays` as for the coupled seta. ``import reduced`` stays numpy + scipy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from common import validate as _validate
from .coupled import CoupledSeta

#: magnitudes per ray at which the criterion is sampled before the first crossing is refined
_NODES = 24

#: most steps that refine a crossing (Illinois false position, then bisection)
_REFINE = 60


#: how far the 2-D junction may be stiffer than the beam seta it sits under (relative): the strip and the beam differ
#: by 0.1-0.2 % with a rigid pad; a junction 2 % stiffer belongs to another seta
_JUNCTION_SLACK = 0.02

#: how far the junction's linear root compliance and pad moment may be (relative, 2-norm) from the ones the table and
#: its tip compliance give with the junction's rotation in series (:func:`junction_mismatch`): measured
#: 0.06-0.7 % for the 2-D junction of the seta itself (the four setae of examples/pad_comparison.py on the 2-D mesh
#: 20 x 2 + 2; 0.04-0.80 % on (60, 6, 6), docs/bench/pad_comparison.md; up to 2.9 % on 8 x 1 + 1, but 4.6-9.9 % on
#: the coarsest 4 x 1 + 1, which does not resolve the strip) and, for another of the four's, 55-1600 % in the root
#: compliance and 25-6300 % in the pad moment
JUNCTION_TOL = 0.05

#: what a table calibrated on the retired soft tip records in its ``source`` (its tip's junction, 7.1 % and 2.2 % off
#: the 2-D junction's root compliance and pad moment on the default strip: never read as the tip spring's record)
_RETIRED = "soft_tip"


def carried_junction(source: dict) -> float | None:
    """The rotational compliance (rad per unit dimensionless moment) of the junction a coupled seta's table already
    carries at its tip — ``source["tip_spring"]``, as :func:`calibration.coupled.calibrate_coupled` records it — or
    None for a table of the seta alone. A record without a number > 0 is refused in one line (it could not be
    checked against the junction), and so is a table calibrated on the retired soft tip (``source["soft_tip"]``:
    recalibrate it with the tip spring)."""
    if not isinstance(source, dict):
        return None
    if source.get(_RETIRED) is not None:
        raise _validate.expected(f"seta.source[{_RETIRED!r}]", "no record: the soft tip was retired, and a table "
                                 "calibrated on it is not read (recalibrate with the junction's tip spring: "
                                 "calibration.pad.junction_settings, then calibration.coupled.calibrate_coupled)",
                                 "a soft tip's record")
    rec = source.get("tip_spring")
    if rec is None:
        return None
    value = rec.get("rotational_compliance") if isinstance(rec, dict) else None
    return _validate.positive("seta.source['tip_spring']['rotational_compliance']", value)


@dataclass(frozen=True)
class Junction:
    """The linear response of the seta on its pad as a finer level solves it (the 2-D model: docs/reduced.md,
    "The pad correction").

    Parameters
    ----------
    moment_gain : (2,) linear pad moment about the tip per unit load, ``m_c = a_2 . f`` (units of ``L0``)
    compliance : (2, 2) symmetric positive definite linear root compliance ``u = C_2 f`` (root held, tip on the pad)
    rotational_compliance : the root's rotation per unit dimensionless moment with no force, > 0 (rad): the seta's
        bending and the junction's in series
    """

    moment_gain: np.ndarray
    compliance: np.ndarray
    rotational_compliance: float

    def __post_init__(self):
        a = np.asarray(self.moment_gain, dtype=float)
        if a.shape != (2,) or not np.all(np.isfinite(a)):
            raise _validate.expected("moment_gain", "2 finite numbers", self.moment_gain)
        C = np.asarray(self.compliance, dtype=float)
        if C.shape != (2, 2) or not np.all(np.isfinite(C)) or abs(C[0, 1] - C[1, 0]) > 1e-9 * np.abs(C).max():
            raise _validate.expected("compliance", "a finite symmetric (2, 2) array", C.tolist())
        C = 0.5 * (C + C.T)
        if np.linalg.eigvalsh(C).min() <= 0:
            raise _validate.expected("compliance", "a positive definite matrix", C.tolist())
        object.__setattr__(self, "moment_gain", a)
        object.__setattr__(self, "compliance", C)
        object.__setattr__(self, "rotational_compliance",
                           _validate.positive("rotational_compliance", self.rotational_compliance))

    def as_dict(self) -> dict:
        """JSON-ready (:meth:`from_dict` reads it back exactly)."""
        return {"moment_gain": self.moment_gain.tolist(), "compliance": self.compliance.tolist(),
                "rotational_compliance": self.rotational_compliance}

    @classmethod
    def from_dict(cls, d: dict) -> "Junction":
        """The junction of :meth:`as_dict` (validated as the constructor does)."""
        return cls(d["moment_gain"], d["compliance"], d["rotational_compliance"])


def junction_mismatch(C, a, s: float, rho: float, j: Junction) -> tuple[float, float]:
    """Relative 2-norm distances of the junction's root compliance and pad-moment gain from the ones of a table
    ``(C, a)`` whose tip compliance ``s`` is in series with the junction's remaining rotation (``rho = s / c_r``:
    ``C + (1 - rho) s a a^T`` and ``rho a``, the Schur complement of the 3 x 3 compliance, as the tip spring)."""
    c_pred = np.asarray(C, float) + (1.0 - rho) * s * np.outer(a, a)
    a_pred = rho * np.asarray(a, float)
    d_c = float(np.linalg.norm(j.compliance - c_pred, 2) / np.linalg.norm(c_pred, 2))
    d_a = float(np.linalg.norm(j.moment_gain - a_pred) / max(np.linalg.norm(a_pred), 1e-300))
    return d_c, d_a


def check_own_junction(C, a, s: float, rho: float, j: Junction, name: str, what: str, against: str, got) -> None:
    """Refuse ``j`` in one line (``ValueError`` naming ``name``, ``"{name}: expected {what}, ..., got {got!r}"``)
    unless its root compliance and pad-moment gain are within :data:`JUNCTION_TOL` of the table ``(C, a)``'s with
    the junction's rotation in series (:func:`junction_mismatch` with ``s`` and ``rho``): the seta's identity as
    the junction's linear response shows it. ``against`` names what ``(C, a)`` is (the beam's, the table's). The
    one check of :class:`PaddedSeta` and ``calibration.pad.junction_settings``."""
    d_c, d_a = junction_mismatch(C, a, s, rho, j)
    if max(d_c, d_a) > JUNCTION_TOL:
        raise _validate.expected(name, f"{what}, its root compliance and pad moment within {JUNCTION_TOL:.0%} of "
                                 f"{against} with the junction's rotation (they are {d_c:.1%} and {d_a:.1%} off: "
                                 f"another seta's, or a 2-D mesh too coarse for the strip?)", got)


@dataclass(frozen=True, eq=False)
class PaddedSeta:
    """A coupled seta whose pad sits on a compliant layer (module docstring).

    Parameters
    ----------
    seta : CoupledSeta
    criterion_law : callable ``(f_t, f_n, m_c) -> criterion`` (e.g. :class:`reduced.pad.PadCriterion`) or None for
        Eq. 2 about the tip
    tip_stiffness : the interface's rotational stiffness at the tip ``K_r / (L0 sigma_ad w b)`` per rad, > 0;
        ``inf`` (default) holds the tip (the guided seta)
    tip_compliance : the seta's tip rotation per unit dimensionless tip moment, ``S_aa L0 sigma_ad w b`` (rad),
        >= 0; needed when ``tip_stiffness`` is finite
    scale_remainder : the table's large-deflection remainder of the pad moment is scaled by ``rho`` as the linear
        part is (default); False leaves it as the guided beam's (a bound on what this choice costs)
    junction : :class:`Junction` or None: the linear response on the pad as the 2-D level solves it, in place of the
        tip spring (``tip_stiffness`` must then be ``inf``; ``tip_compliance`` is the tip compliance of the seta the
        table was calibrated on: its own ``S_aa``, or the junction's ``c_r`` when the table's tip already carries
        the junction — calibrated with the junction's tip spring, ``rho = 1``)

    The table's own record of a junction at its tip (``seta.source["tip_spring"]``: :func:`carried_junction`; a
    table calibrated on the retired soft tip, ``["soft_tip"]``, is refused) is checked: with it the
    junction must be that one and ``tip_compliance`` its ``c_r``, and no finite ``tip_stiffness`` is taken (the pad
    would count twice); without it ``tip_compliance`` cannot be the junction's ``c_r`` (the junction would be
    missing). And the junction must be this seta's: its root compliance and pad-moment gain within
    :data:`JUNCTION_TOL` of the table's with the junction's rotation in series (0.06-0.7 % measured for the seta's
    own 2-D junction, 25 % and more for another seta's). Each refused in one line.
    """

    seta: CoupledSeta
    criterion_law: object = None
    tip_stiffness: float = math.inf
    tip_compliance: float = 0.0
    scale_remainder: bool = True
    junction: Junction | None = None
    rho: float = field(init=False)
    extra_compliance: np.ndarray = field(init=False, repr=False)
    _scale: float = field(init=False, repr=False)  # m_c = _scale m_g(f) + _shift . f
    _shift: np.ndarray = field(init=False, repr=False)
    _polygons: dict = field(init=False, repr=False)  # rays -> the region's ray polygon (coupled_region keeps it here)

    def __post_init__(self):
        if not isinstance(self.seta, CoupledSeta):
            raise _validate.expected("seta", "a CoupledSeta", type(self.seta).__name__)
        if self.criterion_law is not None and not callable(self.criterion_law):
            raise _validate.expected("criterion_law", "a callable (f_t, f_n, m_c) -> criterion, or None",
                                     type(self.criterion_law).__name__)
        k = _validate.positive("tip_stiffness", self.tip_stiffness, allow_inf=True)
        s = _validate.real("tip_compliance", self.tip_compliance)
        if s < 0:
            raise _validate.expected("tip_compliance", "a finite number >= 0", self.tip_compliance)
        if math.isfinite(k) and s == 0.0:
            raise _validate.expected("tip_compliance", "a number > 0 with a finite tip_stiffness (the seta's own "
                                     "tip compliance S_aa L0 sigma_ad w b)", self.tip_compliance)
        _validate.flag("scale_remainder", self.scale_remainder)
        a = self.seta.moment_gain
        j = self.junction
        carried = carried_junction(self.seta.source)
        if carried is not None and math.isfinite(k):
            raise _validate.expected("tip_stiffness", f"inf for a table whose tip already carries a junction "
                                     f"(rotational compliance {carried:.6g}, seta.source): a tip spring on it counts "
                                     f"the pad twice", self.tip_stiffness)
        if j is not None:
            if not isinstance(j, Junction):
                raise _validate.expected("junction", "a Junction or None", type(j).__name__)
            if math.isfinite(k):
                raise _validate.expected("tip_stiffness", "inf with a junction (the junction carries the pad's "
                                         "compliance)", self.tip_stiffness)
            if s == 0.0:
                raise _validate.expected("tip_compliance", "a number > 0 with a junction (the seta's own tip "
                                         "compliance S_aa L0 sigma_ad w b)", self.tip_compliance)
            c_r = j.rotational_compliance
            if carried is not None:
                # the table's tip carries a junction: it must be this one, and the tip compliance its (rho = 1;
                # the seta's own S_aa here would count the junction twice)
                if not math.isclose(c_r, carried, rel_tol=1e-9):
                    raise _validate.expected("junction", f"the junction the table carries (rotational compliance "
                                             f"{carried:.10g}, seta.source)", f"one of {c_r:.10g}")
                if not math.isclose(s, carried, rel_tol=1e-9):
                    raise _validate.expected("tip_compliance", f"the table's tip compliance {carried:.10g} (its tip "
                                             "already carries the junction: rho = 1)", self.tip_compliance)
            elif math.isclose(s, c_r, rel_tol=1e-9):
                raise _validate.expected("tip_compliance", f"the seta's own S_aa (the table's tip carries no "
                                         f"junction: its source records no tip_spring), not the junction's "
                                         f"{c_r:.10g}", self.tip_compliance)
            rho = s / c_r
            # the junction is the seta in series with the pad: it can only add compliance (to the 2-D strip's
            # difference from the beam, 0.1-0.2 % with a rigid pad; docs/detachment.md §1): a junction of another
            # seta, or a tip compliance that is not this seta's, is refused rather than giving rho > 1
            if rho > 1.0 + _JUNCTION_SLACK:
                raise _validate.expected("tip_compliance", f"at most the junction's rotational compliance "
                                         f"{c_r:.6g} (the seta's own S_aa, in series with the pad)",
                                         self.tip_compliance)
            extra = j.compliance - self.seta.compliance
            check_own_junction(self.seta.compliance, a, s, rho, j, "junction", "the linear response of this seta on "
                               "its pad", "the table's", "a Junction")
            scale = rho if self.scale_remainder else 1.0
            shift = j.moment_gain - scale * a
        else:
            rho = 1.0 if math.isinf(k) else s / (s + 1.0 / k)
            scale = rho if self.scale_remainder else 1.0
            shift = (rho - scale) * a
            extra = (1.0 - rho) * s * np.outer(a, a)
        object.__setattr__(self, "rho", rho)
        object.__setattr__(self, "_scale", scale)
        object.__setattr__(self, "_shift", shift)
        object.__setattr__(self, "extra_compliance", extra)
        object.__setattr__(self, "_polygons", {})

    # --- what the region scanner and the metrics read -------------------------------------------------
    @property
    def theta0(self) -> float:
        return self.seta.theta0

    @property
    def lam(self) -> float:
        return self.seta.lam

    @property
    def table(self):
        return self.seta.table

    @property
    def source(self) -> dict:
        return self.seta.source

    def parameters(self) -> dict:
        """JSON-ready summary: the seta's, the tip spring's factor and the criterion."""
        return {**self.seta.parameters(), "pad": {"rho": self.rho, "tip_stiffness": self.tip_stiffness,
                                                  "tip_compliance": self.tip_compliance,
                                                  "junction": None if self.junction is None
                                                  else self.junction.as_dict(),
                                                  "criterion": "Eq. 2 about the tip" if self.criterion_law is None
                                                  else repr(self.criterion_law)}}

    # --- the response -------------------------------------------------------------------------------
    def response(self, f_t, f_n) -> dict:
        """:meth:`CoupledSeta.response` with the tip spring: ``m_c`` scaled by :attr:`rho`, the root displacement and
        the complementary energy with the linear extra compliance (energy-consistent: ``u = grad W*``)."""
        ft, fn = _validate.loads(f_t, f_n)
        return self._response(ft, fn)

    def _response(self, ft, fn) -> dict:
        out = dict(self.seta.response(ft, fn))
        dC = self.extra_compliance
        du_t, du_n = dC[0, 0] * ft + dC[0, 1] * fn, dC[1, 0] * ft + dC[1, 1] * fn
        b = self._shift
        m_c = self._scale * out["m_c"] + b[0] * ft + b[1] * fn
        out.update(m_c=m_c, u_t=out["u_t"] + du_t, u_n=out["u_n"] + du_n,
                   w=out["w"] + 0.5 * (ft * du_t + fn * du_n))
        return out

    def _displacement(self, ft, fn):
        """Root displacement ``(u_t, u_n)`` and coverage at loads (what the region scanner reads)."""
        r = self._response(ft, fn)
        return r["u_t"], r["u_n"], r["covered"]

    def coverage(self, f_t, f_n):
        return self.seta.coverage(f_t, f_n)

    def _reach(self, phi):
        """The computed load magnitude along each direction and why its ray ends there (``inf`` and 'window' for
        the linear seta), from the coupled seta's public response and coverage."""
        c, s = np.cos(phi), np.sin(phi)
        reach = np.asarray(self.seta.response(1e-12 * c, 1e-12 * s)["reach"], dtype=float)
        if not np.all(np.isfinite(reach)):
            return np.full(phi.size, 20.0), np.full(phi.size, "window", dtype=object)
        beyond = 2.0 * reach + 1.0
        return reach, np.asarray(self.seta.coverage(beyond * c, beyond * s), dtype=object)

    def _criterion(self, ft, fn, m_c):
        if self.criterion_law is None:
            return fn + 6.0 * self.lam * np.abs(m_c)
        return np.asarray(self.criterion_law(ft, fn, m_c), dtype=float)

    def criterion(self, f_t, f_n) -> np.ndarray:
        """The pad's criterion at loads ``(f_t, f_n)`` (the pad lets go where it reaches 1)."""
        ft, fn = _validate.loads(f_t, f_n)
        return self._criterion(ft, fn, self._response(ft, fn)["m_c"])

    # --- equilibrium, energy, paths -----------------------------------------------------------------
    def equilibrium(self, f_t, f_n):
        """The padded seta at loads ``(f_t, f_n)`` (see :class:`reduced.Equilibrium`): the coupled seta's state with
        the tip spring (pad moment, root displacement, chord angle and stored energy from :meth:`response`), ``stuck``
        along the whole proportional path from zero by this criterion."""
        import dataclasses

        ft, fn = _validate.loads(f_t, f_n)
        base = self.seta.equilibrium(ft, fn)
        resp = self._response(ft, fn)
        keep = np.where(base.admissible, 1.0, np.nan)
        x = (math.cos(self.theta0) + resp["u_t"], math.sin(self.theta0) + resp["u_n"])
        chord, theta = np.hypot(*x), np.arctan2(x[1], x[0])
        m_c = resp["m_c"]
        m_g = chord * (fn * np.cos(theta) - ft * np.sin(theta)) - m_c
        energy = ft * resp["u_t"] + fn * resp["u_n"] - resp["w"]
        r_det, _ = self.detachment_along(np.arctan2(fn, ft))
        stuck = base.admissible & (np.hypot(ft, fn) < r_det) & (fn < 1.0)
        return dataclasses.replace(base, dtheta=(theta - self.theta0) * keep, eps=(chord - 1.0) * keep,
                                   m_c=m_c * keep, m_g=m_g * keep, energy=energy * keep, u_t=resp["u_t"] * keep,
                                   u_n=resp["u_n"] * keep, stuck=stuck)

    def energy_map(self, f_t, f_n):
        """Stored energy on the grid ``f_t`` x ``f_n`` (see :func:`reduced.energy.energy_map`)."""
        from .energy import energy_map

        return energy_map(self, f_t, f_n)

    def load_path(self, points, n: int = 200):
        """The state along a polyline load path from zero (see :func:`reduced.coupled_region.follow`); the pad lets
        go where this criterion first reaches 1."""
        from .coupled_region import follow

        return follow(self, points, n)

    # --- rays and the region -------------------------------------------------------------------------
    def detachment_along(self, phi):
        """First detachment along rays ``f = r (cos phi, sin phi)``: ``(r_det, status)`` as
        :meth:`CoupledSeta.detachment_along` (``inf`` and the ray's end where the pad does not let go within the
        computed part of the ray)."""
        phi = np.asarray(phi, dtype=float)
        shape = phi.shape
        phi = phi.ravel()
        c, s = np.cos(phi), np.sin(phi)
        reach, ends = self._reach(phi)
        r_scale = 0.1 if self.table is None else self.table.r_scale

        def g(r, sel):
            ft, fn = r * c[sel], r * s[sel]
            return self._criterion(ft, fn, self._response(ft, fn)["m_c"]) - 1.0

        frac = np.linspace(0.0, 1.0, _NODES)[None, :]
        nodes = r_scale * np.sinh(np.arcsinh(reach / r_scale)[:, None] * frac)
        idx = np.arange(phi.size)
        vals = g(nodes, idx[:, None])
        hit = vals >= 0.0
        found = hit.any(axis=1)
        k = np.argmax(hit, axis=1)
        lo, hi = nodes[idx, np.maximum(k - 1, 0)], nodes[idx, k]
        g_lo, g_hi = vals[idx, np.maximum(k - 1, 0)], vals[idx, k]
        sel = np.flatnonzero(found & (k > 0))
        lo, hi, g_lo, g_hi = lo[sel], hi[sel], g_lo[sel], g_hi[sel]
        side = np.zeros(sel.size, int)
        for it in range(_REFINE):
            if sel.size == 0:
                break
            with np.errstate(invalid="ignore", divide="ignore"):
                x = hi - g_hi * (hi - lo) / (g_hi - g_lo)
            mid = 0.5 * (lo + hi)
            # Illinois false position (superlinear), bisection where it leaves the bracket and after 30 steps
            x = np.where(np.isfinite(x) & (x > lo) & (x < hi) & (it < 30), x, mid)
            gx = g(x, sel)
            up = gx >= 0.0
            lo, g_lo = np.where(up, lo, x), np.where(up, g_lo, gx)
            hi, g_hi = np.where(up, x, hi), np.where(up, gx, g_hi)
            g_lo = np.where(up & (side == 1), 0.5 * g_lo, g_lo)  # an end kept twice in a row counts half
            g_hi = np.where(~up & (side == -1), 0.5 * g_hi, g_hi)
            side = np.where(up, 1, -1)
            done = ((hi - lo) <= 1e-11 * hi) | (gx == 0.0)
            nodes[sel[done], 0] = hi[done]  # store the result in the (no longer needed) first node
            keep = ~done
            sel, lo, hi, g_lo, g_hi, side = sel[keep], lo[keep], hi[keep], g_lo[keep], g_hi[keep], side[keep]
        nodes[sel, 0] = hi
        r_det = np.where(found, np.where(k > 0, nodes[:, 0], 0.0), np.inf)
        # a ray the table ends after the guided beam's Eq. 2 detachment, on which the pad's criterion has not reached 1
        # yet, ran out of table: uncertified ('window'), not a boundary
        ends = np.where(ends == "detached", "window", ends)
        status = np.where(found, "detached", ends).astype(object)
        return r_det.reshape(shape), status.reshape(shape)

    def boundary_along(self, phi):
        """The first detachment, or the ray's last computed load where the pad does not let go (as
        :meth:`CoupledSeta.boundary_along`)."""
        r, status = self.detachment_along(phi)
        if self.table is not None:
            reach, _ = self._reach(np.asarray(phi, dtype=float).ravel())
            r = np.where(np.isfinite(r), r, reach.reshape(np.shape(r)))
        return r, status

    def adhesion_region(self, n: int = 400, f_n_min: float = -0.5, rays: int | None = None):
        """The padded seta's region (:meth:`CoupledSeta.adhesion_region` with this criterion and tip spring)."""
        from .coupled_region import region_from_rays

        n = _validate.count("n", n, 2)
        rays = 720 if rays is None else _validate.count("rays", rays, 16)
        return region_from_rays(self, n, _validate.real("f_n_min", f_n_min), rays)
