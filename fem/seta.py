"""Seta geometry, section and material: the frozen parameters of the curved beam.

Frame (``docs/model.md``, "Geometry and loads"): the tip is at the origin, the root at
``L0 (-cos theta0, sin theta0)``; x runs along the surface, y normal to it.  Arc length
``s`` runs from 0 at the root to ``length`` at the tip.  Angles are in radians and
counter-clockwise positive from the surface x axis; ``tangent_angle(s)`` is the
direction of increasing ``s`` (root -> tip), so the chord's direction is ``-theta0``.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Protocol, Union, runtime_checkable

import numpy as np

from common import validate

#: a profile along s: uniform value, (root, tip) linear in s, or a callable of s (m)
Profile = Union[float, tuple, Callable[[np.ndarray], Any]]

SHAPES = ("straight", "arc", "points")
SECTIONS = ("circle", "rectangle")
_N_CHECK = 201  # sample points used to validate callable profiles and splines


def cowper_shear_coefficient(section: str, poisson: float) -> float:
    """Cowper's (1966) shear correction factor of a solid section.

    Parameters
    ----------
    section : {"circle", "rectangle"}
    poisson : float
        Poisson ratio (-).

    Returns
    -------
    float
        ``6(1+nu)/(7+6nu)`` for the circle, ``10(1+nu)/(12+11nu)`` for the rectangle
        (G. R. Cowper, J. Appl. Mech. 33 (1966) 335, Table 1).
    """
    nu = poisson
    if section == "circle":
        return 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)
    if section == "rectangle":
        return 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
    raise validate.expected("section", f"one of {', '.join(SECTIONS)}", section)


def _as_profile(name: str, value: Any, length: float) -> Profile:
    """Normalise and validate a profile; lists become tuples, values must be finite and > 0."""
    if value is None:
        raise validate.expected(name, "a value for this section", None)
    if callable(value):
        s = np.linspace(0.0, length, _N_CHECK)
        try:
            v = np.broadcast_to(np.asarray(value(s), dtype=float), s.shape)
        except Exception as exc:  # a user callable can fail in any way; say which parameter
            raise ValueError(f"{name}: the callable failed on an array of s in [0, {length:g}] m: {exc}") from exc
        bad = ~np.isfinite(v) | (v <= 0.0)
        if bad.any():
            i = int(np.argmax(bad))
            raise validate.expected(f"{name}(s = {s[i]:.6g} m)", "a finite number > 0", float(v[i]))
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        vals = tuple(float(x) for x in np.asarray(value, dtype=float).ravel())
        if len(vals) != 2:
            raise validate.expected(name, "one number or [root, tip] (2 values)", value)
        for where, x in zip(("root", "tip"), vals):
            if not (math.isfinite(x) and x > 0.0):
                raise validate.expected(f"{name} ({where})", "a finite number > 0", x)
        return vals
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise validate.expected(name, "a number, [root, tip] or a callable of s", value)
    return validate.positive(name, value)


def _eval_profile(p: Profile, s: np.ndarray, length: float) -> np.ndarray:
    """Values of a validated profile at arc lengths ``s`` (shape of s)."""
    s = np.asarray(s, dtype=float)
    if callable(p):
        return np.broadcast_to(np.asarray(p(s), dtype=float), s.shape).copy()
    if isinstance(p, tuple):
        return p[0] + (p[1] - p[0]) * (s / length)
    return np.full(s.shape, p)


def _rot(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s], [s, c]])


def _segments_intersect(p: np.ndarray) -> tuple[int, int] | None:
    """First pair (i, j), j > i + 1, of polyline segments p[i]p[i+1] and p[j]p[j+1] that cross."""
    a, b = p[:-1], p[1:]
    d = b - a
    n = len(a)
    # 2-D cross products of every segment pair, vectorised (n is a few hundred)
    def cross(u, v):
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    ai, di = a[:, None, :], d[:, None, :]
    aj, dj = a[None, :, :], d[None, :, :]
    denom = cross(di, dj)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(aj - ai, dj) / denom
        u = cross(aj - ai, di) / denom
    hit = (np.abs(denom) > 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    i, j = np.indices((n, n))
    hit &= j > i + 1
    if hit.any():
        k = np.argwhere(hit)[0]
        return int(k[0]), int(k[1])
    return None


@dataclass(frozen=True)
class _Spline:
    """A cubic spline centreline reparameterised by arc length (internal)."""

    xs: Any  # scipy CubicSpline of x(t)
    ys: Any
    t_knots: np.ndarray
    s_knots: np.ndarray  # arc length at the knots
    s_tab: np.ndarray
    t_tab: np.ndarray
    ang_tab: np.ndarray  # unwrapped tangent angle on the table

    @staticmethod
    def through(points: np.ndarray) -> "_Spline":
        from scipy.interpolate import CubicSpline

        chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
        t = np.concatenate([[0.0], np.cumsum(chords)])
        xs = CubicSpline(t, points[:, 0], bc_type="not-a-knot")
        ys = CubicSpline(t, points[:, 1], bc_type="not-a-knot")
        g, w = np.polynomial.legendre.leggauss(16)
        lo, hi = t[:-1, None], t[1:, None]
        tq = 0.5 * (hi - lo) * g[None, :] + 0.5 * (hi + lo)
        speed = np.hypot(xs(tq, 1), ys(tq, 1))
        seg = (0.5 * (hi - lo) * speed * w).sum(axis=1)
        s_knots = np.concatenate([[0.0], np.cumsum(seg)])
        # dense table for the initial guess of s -> t and the angle unwrapping
        t_tab = np.concatenate([np.linspace(t[i], t[i + 1], 64, endpoint=False) for i in range(len(t) - 1)] + [t[-1:]])
        sp = _Spline(xs, ys, t, s_knots, np.empty(0), t_tab, np.empty(0))
        s_tab = sp._arc(t_tab)
        ang = np.unwrap(np.arctan2(ys(t_tab, 1), xs(t_tab, 1)))
        return _Spline(xs, ys, t, s_knots, s_tab, t_tab, ang)

    @property
    def length(self) -> float:
        return float(self.s_knots[-1])

    def _arc(self, t: np.ndarray) -> np.ndarray:
        """Arc length from t = 0 to t (16-point Gauss on the partial interval)."""
        k = np.clip(np.searchsorted(self.t_knots, t, side="right") - 1, 0, len(self.t_knots) - 2)
        lo = self.t_knots[k]
        g, w = np.polynomial.legendre.leggauss(16)
        tq = 0.5 * (t - lo)[:, None] * (g[None, :] + 1.0) + lo[:, None]
        speed = np.hypot(self.xs(tq, 1), self.ys(tq, 1))
        return self.s_knots[k] + 0.5 * (t - lo) * (speed * w).sum(axis=1)

    def t_of_s(self, s: np.ndarray) -> np.ndarray:
        """Invert s(t) by Newton from the tabulated guess (converges to ~1e-15 relative)."""
        s = np.asarray(s, dtype=float).ravel()
        t = np.interp(s, self.s_tab, self.t_tab)
        for _ in range(4):
            t = t - (self._arc(t) - s) / np.hypot(self.xs(t, 1), self.ys(t, 1))
            t = np.clip(t, self.t_knots[0], self.t_knots[-1])
        return t

    def angle(self, s: np.ndarray) -> np.ndarray:
        t = self.t_of_s(s)
        a = np.arctan2(self.ys(t, 1), self.xs(t, 1))
        ref = np.interp(np.asarray(s, dtype=float).ravel(), self.s_tab, self.ang_tab)
        return a + 2.0 * np.pi * np.round((ref - a) / (2.0 * np.pi))

    def curvature(self, s: np.ndarray) -> np.ndarray:
        t = self.t_of_s(s)
        x1, y1, x2, y2 = self.xs(t, 1), self.ys(t, 1), self.xs(t, 2), self.ys(t, 2)
        return (x1 * y2 - y1 * x2) / np.hypot(x1, y1) ** 3

    def point(self, s: np.ndarray) -> np.ndarray:
        t = self.t_of_s(s)
        return np.vstack([self.xs(t), self.ys(t)])


@runtime_checkable
class Centreline(Protocol):
    """The geometry every fem model reads from a seta (module docstring for the frame); lengths in the model's
    unit (m for :class:`Seta`), angles in rad, ``s`` an array of arc lengths from 0 (root) to ``length`` (tip).
    :class:`Seta`, ``fem.beamspec.BeamSpec``, ``fem.continuum.ArcStrip`` and ``fem.continuum.MicroSeta`` have it."""

    @property
    def length(self) -> float:
        """Arc length of the centreline."""

    @property
    def chord_length(self) -> float:
        """``L0``, distance root -> tip."""

    @property
    def theta0(self) -> float:
        """Chord angle from the surface, rad."""

    def position(self, s) -> np.ndarray:
        """Centreline points, shape (2, len(s)), tip at the origin."""

    def tangent_angle(self, s) -> np.ndarray:
        """Direction of increasing ``s``, rad, shape (len(s),)."""


@runtime_checkable
class BeamSeta(Centreline, Protocol):
    """What the curved-beam model (:mod:`fem.beam`, :mod:`fem.stiffnesses`, :mod:`fem.solver`) reads: the
    centreline and the section stiffnesses along it, each shape (len(s),). :class:`Seta` and ``BeamSpec``."""

    @property
    def chord_angle(self) -> float:
        """Same as ``theta0``, rad."""

    def EA(self, s) -> np.ndarray:
        """Axial stiffness, N."""

    def GA(self, s) -> np.ndarray:
        """Shear stiffness (with the shear coefficient), N."""

    def EI(self, s) -> np.ndarray:
        """Bending stiffness, N m^2."""


def chord_frame(seta) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors of the chord frame, each shape (2,): ``e_c = (cos theta0, -sin theta0)`` (root -> tip: the
    tension ``T > 0`` stretches the chord) and ``e_p = (-sin theta0, -cos theta0)`` (the tip force ``P > 0`` that
    raises the seta). ``seta`` is a :class:`BeamSeta` (only its ``chord_angle``, rad, is read)."""
    th = seta.chord_angle
    return np.array([math.cos(th), -math.sin(th)]), np.array([-math.sin(th), -math.cos(th)])


def chord_angle(seta, tip_displacement) -> np.ndarray:
    """Chord angle (tip -> root, from the surface, rad) of the root-held seta whose tip has moved by
    ``tip_displacement`` (..., 2) m in the surface/normal axes: the root stays at ``L0 (-cos theta0, sin theta0)``
    from the undeformed tip, so ``atan2(sin theta0 - u_y / L0, cos theta0 + u_x / L0)``. Outside ``(0, pi)``
    the seta lies flat on the surface (or past it) — the end of the reduced models' admissible loads."""
    u = np.asarray(tip_displacement, dtype=float)
    L0 = seta.chord_length
    return np.arctan2(math.sin(seta.theta0) - u[..., 1] / L0, math.cos(seta.theta0) + u[..., 0] / L0)


def root_load_to_chord(seta, F_t, F_n) -> tuple[float, float]:
    """Chord-frame tip loads ``(T, P)`` (N) of the root-clamped FE seta equivalent to the root load ``(F_t, F_n)`` (N).

    Pulling the root by ``(-F_t, F_n)`` with the tip held is the same as pushing the tip by ``(F_t, -F_n)`` with
    the root held (docs/model.md sign conventions), so ``T = F_t cos theta0 + F_n sin theta0`` (Eq. 10's axial
    load) and ``P = F_n cos theta0 - F_t sin theta0`` (``M_F / L0``)."""
    e_c, e_p = chord_frame(seta)
    tip = np.array([F_t, -F_n], dtype=float)
    return float(tip @ e_c), float(tip @ e_p)


@dataclass(frozen=True)
class Seta:
    """A seta: planar curved beam, clamped at its root, with its section and material.

    Parameters
    ----------
    shape : {"straight", "arc", "points"}
        Centreline: a straight line, a circular arc, or a cubic spline through ``points``.
    length : float
        Arc length ``L`` of the centreline (m), > 0.
    chord_angle : float
        ``theta0``, angle of the chord (tip -> root) from the surface (rad), in (-pi, pi].
    arc_angle : float
        For ``"arc"``: the tangent turns by this angle from root to tip (rad), |arc_angle| < 2 pi.
        Positive: the root tangent is flatter than the chord (inclination ``theta0 - arc_angle/2``)
        and the tip tangent steeper (``theta0 + arc_angle/2``).  Ignored for other shapes.
    points : tuple of (x, y)
        For ``"points"``: centreline points, root first (any unit, any placement).  The spline through
        them is scaled to arc length ``length`` and rotated so that its chord makes ``chord_angle``.
    section : {"circle", "rectangle"}
    diameter : float, (root, tip) or callable of s
        Circle diameter (m).
    depth, height : float, (root, tip) or callable of s
        Rectangle depth ``b`` (into the page) and height ``h`` (in the plane of bending) (m).
    modulus : float, (root, tip) or callable of s
        Young's modulus ``E`` (Pa).
    poisson : float
        Poisson ratio, in (-1, 0.5).
    shear_coefficient : float or None
        Shear correction factor in (0, 1]; ``None`` = Cowper's value for the section.
    """

    shape: str = "arc"
    length: float = 110e-6
    chord_angle: float = math.radians(45.0)
    arc_angle: float = math.radians(60.0)
    points: tuple = ()
    section: str = "circle"
    diameter: Profile = (4.2e-6, 1.68e-6)
    depth: Profile | None = None
    height: Profile | None = None
    modulus: Profile = 1.6e9
    poisson: float = 0.3
    shear_coefficient: float | None = None
    _spline: Any = field(default=None, init=False, repr=False, compare=False)
    _placement: Any = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731 - frozen dataclass normalisation
        validate.one_of("shape", self.shape, SHAPES)
        validate.one_of("section", self.section, SECTIONS)
        for name in ("chord_angle", "arc_angle", "poisson"):
            set_(name, validate.real(name, getattr(self, name)))
        set_("length", validate.positive("length (m)", self.length))
        if not (-math.pi < self.chord_angle <= math.pi):
            raise validate.expected("chord_angle", "radians in (-pi, pi]", self.chord_angle)
        if self.shape == "arc" and not (abs(self.arc_angle) < 2.0 * math.pi):
            raise validate.expected("arc_angle", "radians with |arc_angle| < 2 pi", self.arc_angle)
        set_("poisson", validate.number("poisson", self.poisson, -1.0, 0.5, lo_open=True, hi_open=True))
        if self.shear_coefficient is not None:
            set_("shear_coefficient", validate.number("shear_coefficient", self.shear_coefficient, 0.0, 1.0,
                                                      lo_open=True))
        if self.section == "circle":
            set_("diameter", _as_profile("diameter", self.diameter, self.length))
        else:
            set_("depth", _as_profile("depth", self.depth, self.length))
            set_("height", _as_profile("height", self.height, self.length))
        set_("modulus", _as_profile("modulus", self.modulus, self.length))
        if self.shape == "points":
            self._build_spline()
        else:
            set_("points", tuple(tuple(map(float, p)) for p in self.points))

    def _build_spline(self):
        try:
            pts = np.asarray(self.points, dtype=float)
        except (TypeError, ValueError) as exc:
            raise validate.expected("points", "a list of [x, y] pairs", self.points) from exc
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
            raise ValueError(f"points: expected at least 3 [x, y] pairs, got an array of shape {pts.shape}")
        if not np.isfinite(pts).all():
            raise validate.expected("points", "finite coordinates", self.points)
        d = np.diff(pts, axis=0)
        seg = np.linalg.norm(d, axis=1)
        if (seg <= 1e-12 * seg.max()).any():
            i = int(np.argmin(seg))
            raise ValueError(f"points: expected distinct consecutive points, got points[{i}] = points[{i + 1}]")
        cosang = (d[:-1] * d[1:]).sum(axis=1) / (seg[:-1] * seg[1:])
        if (cosang <= 0.0).any():
            i = int(np.argmax(cosang <= 0.0)) + 1
            turn = math.degrees(math.acos(max(-1.0, min(1.0, cosang[i - 1]))))
            raise ValueError(
                f"points: expected turns below 90 deg between consecutive segments, got {turn:.1f} deg at "
                f"points[{i}] (the polyline doubles back)"
            )
        hit = _segments_intersect(pts)
        sp = _Spline.through(pts)
        if hit is None:
            hit = _segments_intersect(sp.point(np.linspace(0.0, sp.length, _N_CHECK)).T)
        if hit is not None:
            raise ValueError(f"points: expected a centreline that does not cross itself, got segments {hit[0]} and "
                             f"{hit[1]} crossing")
        root, tip = pts[0], pts[-1]
        chord_dir = math.atan2(tip[1] - root[1], tip[0] - root[0])
        scale = self.length / sp.length
        rho = -self.chord_angle - chord_dir  # rotate so that root -> tip points along -theta0
        object.__setattr__(self, "points", tuple(tuple(map(float, p)) for p in pts))
        object.__setattr__(self, "_spline", sp)
        object.__setattr__(self, "_placement", (scale, rho, tip.copy()))

    # ---- geometry -------------------------------------------------------------------------
    @property
    def theta0(self) -> float:
        """Chord angle from the surface (rad); same as ``chord_angle``."""
        return self.chord_angle

    @property
    def chord_length(self) -> float:
        """``L0``, distance root -> tip (m)."""
        if self.shape == "arc":
            return self.length * float(np.sinc(self.arc_angle / (2.0 * np.pi)))
        if self.shape == "straight":
            return self.length
        return float(np.linalg.norm(self.position(np.array([0.0]))[:, 0]))

    def _s(self, s) -> np.ndarray:
        return np.atleast_1d(np.asarray(s, dtype=float))

    def tangent_angle(self, s) -> np.ndarray:
        """Angle of the centreline tangent (direction of increasing s) from the x axis, (n,) rad."""
        s = self._s(s)
        if self.shape == "straight":
            return np.full(s.shape, -self.chord_angle)
        if self.shape == "arc":
            return -(self.chord_angle - 0.5 * self.arc_angle) - self.arc_angle * s / self.length
        scale, rho, _ = self._placement
        return self._spline.angle(s / scale) + rho

    def curvature(self, s) -> np.ndarray:
        """Signed curvature ``d tangent_angle / ds`` of the reference centreline, (n,) 1/m."""
        s = self._s(s)
        if self.shape == "straight":
            return np.zeros(s.shape)
        if self.shape == "arc":
            return np.full(s.shape, -self.arc_angle / self.length)
        scale, _, _ = self._placement
        return self._spline.curvature(s / scale) / scale

    def _position_from_root(self, s: np.ndarray) -> np.ndarray:
        if self.shape == "straight":
            psi = -self.chord_angle
            return np.vstack([s * math.cos(psi), s * math.sin(psi)])
        # arc: integral of (cos psi, sin psi) ds, written with sinc so it stays exact as arc_angle -> 0
        kap = self.arc_angle / self.length
        psi_r = -(self.chord_angle - 0.5 * self.arc_angle)
        mid = psi_r - 0.5 * kap * s
        f = s * np.sinc(0.5 * kap * s / np.pi)
        return np.vstack([f * np.cos(mid), f * np.sin(mid)])

    def position(self, s) -> np.ndarray:
        """Centreline points in the seta frame (tip at the origin), (2, n) m."""
        s = self._s(s)
        if self.shape == "points":
            scale, rho, tip = self._placement
            p = self._spline.point(s / scale) - tip[:, None]
            return scale * (_rot(rho) @ p)
        return self._position_from_root(s) - self._position_from_root(np.array([self.length]))

    # ---- section and material -------------------------------------------------------------
    def modulus_at(self, s) -> np.ndarray:
        """Young's modulus ``E(s)``, (n,) Pa."""
        return _eval_profile(self.modulus, self._s(s), self.length)

    def thickness(self, s) -> np.ndarray:
        """Section extent in the plane of bending (diameter or height), (n,) m."""
        p = self.diameter if self.section == "circle" else self.height
        return _eval_profile(p, self._s(s), self.length)

    def area(self, s) -> np.ndarray:
        """Cross-section area, (n,) m^2."""
        s = self._s(s)
        if self.section == "circle":
            return 0.25 * np.pi * _eval_profile(self.diameter, s, self.length) ** 2
        return _eval_profile(self.depth, s, self.length) * _eval_profile(self.height, s, self.length)

    def inertia(self, s) -> np.ndarray:
        """Second moment of area about the out-of-plane axis, (n,) m^4."""
        s = self._s(s)
        if self.section == "circle":
            return np.pi / 64.0 * _eval_profile(self.diameter, s, self.length) ** 4
        return _eval_profile(self.depth, s, self.length) * _eval_profile(self.height, s, self.length) ** 3 / 12.0

    @property
    def shear_factor(self) -> float:
        """Shear correction factor used (``shear_coefficient`` or Cowper's value)."""
        if self.shear_coefficient is not None:
            return self.shear_coefficient
        return cowper_shear_coefficient(self.section, self.poisson)

    def EA(self, s) -> np.ndarray:
        """Axial stiffness ``E A``, (n,) N."""
        return self.modulus_at(s) * self.area(s)

    def GA(self, s) -> np.ndarray:
        """Effective shear stiffness ``kappa G A`` (shear factor included), (n,) N."""
        return self.shear_factor * self.modulus_at(s) / (2.0 * (1.0 + self.poisson)) * self.area(s)

    def EI(self, s) -> np.ndarray:
        """Bending stiffness ``E I``, (n,) N m^2."""
        return self.modulus_at(s) * self.inertia(s)

    def rotated(self, angle: float) -> "Seta":
        """The same seta with its chord angle increased by ``angle`` (rad): a rigid rotation."""
        return dataclasses.replace(self, chord_angle=self.chord_angle + angle)

    # ---- changed copies ---------------------------------------------------------------------
    def _root_tip(self, name: str) -> tuple:
        """``(root, tip)`` of the linear profile ``name`` (a number is uniform); a callable cannot be rescaled."""
        value = getattr(self, name)
        if callable(value):
            raise ValueError(f"{name}: expected a number or [root, tip], got a callable profile (it cannot be "
                             "rescaled)")
        return value if isinstance(value, tuple) else (value, value)

    def _circle_diameter(self) -> tuple:
        if self.section != "circle":
            raise ValueError(f"section: expected \"circle\" for a diameter taper, got {self.section!r}")
        return self._root_tip("diameter")

    def with_taper(self, ratio: float) -> "Seta":
        """The seta with tip/root diameter ``ratio``, the root diameter held (circle section)."""
        root, _ = self._circle_diameter()
        return dataclasses.replace(self, diameter=(root, root * ratio))

    def with_root_diameter(self, diameter: float) -> "Seta":
        """The seta with root diameter ``diameter`` (m), the taper held (circle section)."""
        root, tip = self._circle_diameter()
        return dataclasses.replace(self, diameter=(diameter, diameter * tip / root))

    def with_root_modulus(self, modulus: float) -> "Seta":
        """The seta with root modulus ``modulus`` (Pa), the tip/root modulus ratio held."""
        root, tip = self._root_tip("modulus")
        return dataclasses.replace(self, modulus=(modulus, modulus * tip / root))

    def with_modulus_ratio(self, ratio: float) -> "Seta":
        """The seta with tip/root modulus ``ratio`` (a modulus gradient), the root modulus held."""
        root, _ = self._root_tip("modulus")
        return dataclasses.replace(self, modulus=(root, root * ratio))


@dataclass(frozen=True)
class Contact:
    """The pad's adhesive contact (thesis Eq. 2-3).

    Parameters
    ----------
    sigma_ad : float
        Adhesive strength (Pa), > 0.
    pad_width : float
        ``w``, pad width in the plane (m), > 0.
    pad_depth : float
        ``b``, pad depth into the page (m), > 0.
    """

    sigma_ad: float = 1e6
    pad_width: float = 11e-6
    pad_depth: float = 4.2e-6

    def __post_init__(self):
        for name, unit in (("sigma_ad", "Pa"), ("pad_width", "m"), ("pad_depth", "m")):
            object.__setattr__(self, name, validate.positive(f"{name} ({unit})", getattr(self, name)))

    @property
    def force_scale(self) -> float:
        """``sigma_ad w b`` (N), the pull-off force of the pad."""
        return self.sigma_ad * self.pad_width * self.pad_depth
