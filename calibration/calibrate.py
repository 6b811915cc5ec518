"""FE stiffnesses -> reduced-model parameters (docs/model.md, "Stiffnesses from the curved beam"; thesis Sec. 3.4.1).

* Two springs (Eq. 6-10): ``k_c``, ``k_g`` from the guided-tip mapping of ``K_f, K_m, beta_f, beta_m``
  (computed by :func:`fem.stiffness`), ``eta = k_c / k_g``, ``k_t = K_t L0 / (sigma_ad w b)``, ``lam = L0 / w``,
  ``theta0`` the chord angle.
* Single-spring equivalent (Eq. 4 with the physical sign): the pad is bonded and held flat, so the one spring
  that resists the chord rotation is the guided-tip stiffness ``k = k_c + k_g`` (docs/model.md: ``(k_c + k_g) dtheta = M_F``).
* Nonlinear spring (Eq. 5): ``k_nl(dtheta) dtheta = m_F`` with ``k_nl = k1 + k2 x + k3 x^2``, ``x = dtheta/theta0``,
  least-squares fitted (``k1, k3 >= 0``) to the FE large-deflection guided-tip moment–rotation curve
  (:func:`fem.stiffness_path`, case "guided"); the fit error is part of the result.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from common import validate


@dataclass(frozen=True)
class Calibration:
    """Dimensionless reduced parameters of one seta (docs/model.md scales; angles in rad).

    ``k_single = k_c + k_g`` is the single-spring equivalent; ``couplings`` are the chord-frame compliance
    couplings ``C_ij / sqrt(C_ii C_jj)`` the reduced model neglects (from :class:`fem.Stiffness`)."""

    theta0: float
    lam: float
    k_c: float
    k_g: float
    eta: float
    k_t: float
    k_f: float
    k_m: float
    beta_f: float
    beta_m: float
    k_single: float
    couplings: dict = field(default_factory=dict)

    def gecko(self):
        """The two-spring :class:`reduced.GeckoSeta` (Eq. 6-10) with these parameters."""
        from reduced import GeckoSeta

        return GeckoSeta(self.theta0, self.lam, self.k_c, k_g=self.k_g, k_t=self.k_t)

    def spring(self):
        """The single linear spring :class:`reduced.SpringSeta` with ``k = k_c + k_g``."""
        from reduced import SpringSeta

        return SpringSeta(self.theta0, self.lam, self.k_single)

    def as_dict(self) -> dict:
        """JSON-ready parameters (``theta0_deg`` added)."""
        d = {k: float(getattr(self, k)) for k in (
            "theta0", "lam", "k_c", "k_g", "eta", "k_t", "k_f", "k_m", "beta_f", "beta_m", "k_single")}
        d["theta0_deg"] = math.degrees(self.theta0)
        d["couplings"] = {k: float(v) for k, v in self.couplings.items()}
        return d


def calibrate(stiff, contact, theta0: float | None = None) -> Calibration:
    """Reduced parameters from FE stiffnesses.

    Parameters
    ----------
    stiff : fem.Stiffness
        Linear stiffnesses (N m/rad, N/m) of the root-clamped seta.
    contact : fem.Contact
        ``sigma_ad`` (Pa), pad width ``w`` and depth ``b`` (m): the force scale ``sigma_ad w b``.
    theta0 : float or None
        Canting angle (rad); default the seta's chord angle ``stiff.theta0``.

    Raises
    ------
    ValueError
        If a stiffness is not finite and positive (e.g. ``beta_m <= beta_f`` makes ``k_c`` or ``k_g`` negative):
        such a seta has no two-spring equivalent.
    """
    d = stiff.dimensionless(contact)
    for name in ("k_c", "k_g", "k_t", "k_f", "k_m"):
        v = float(d[name])
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} from the FE stiffnesses: expected a finite value > 0 (the two-spring model), "
                             f"got {v!r} (beta_f = {stiff.beta_f:.6g}, beta_m = {stiff.beta_m:.6g})")
    th = stiff.theta0 if theta0 is None else theta0
    return Calibration(
        theta0=float(th), lam=float(d["lam"]), k_c=float(d["k_c"]), k_g=float(d["k_g"]), eta=float(d["eta"]),
        k_t=float(d["k_t"]), k_f=float(d["k_f"]), k_m=float(d["k_m"]), beta_f=float(stiff.beta_f),
        beta_m=float(stiff.beta_m), k_single=float(d["k_c"] + d["k_g"]),
        couplings={k: float(v) for k, v in stiff.couplings.items()},
    )


@dataclass(frozen=True)
class Eq5Fit:
    """Least-squares fit of Eq. 5 to a moment–rotation curve (dimensionless; arrays of shape (n,)).

    ``k1, k2, k3``: ``k_nl = k1 + k2 x + k3 x^2``, ``x = dtheta/theta0``. ``rms_error``, ``max_error``: moment
    residual relative to ``max |m_F|``; ``linear_rms_error``: the same for the best single linear spring (what
    the nonlinear terms buy); ``k_linear``: that spring."""

    k1: float
    k2: float
    k3: float
    theta0: float
    dtheta: np.ndarray
    m_F: np.ndarray
    rms_error: float
    max_error: float
    k_linear: float
    linear_rms_error: float

    def moment(self, dtheta) -> np.ndarray:
        """Fitted ``m = k_nl(dtheta) dtheta`` at chord rotations ``dtheta`` (rad)."""
        x = np.asarray(dtheta, dtype=float) / self.theta0
        return (self.k1 + self.k2 * x + self.k3 * x * x) * np.asarray(dtheta, dtype=float)

    def spring(self, lam: float):
        """The nonlinear :class:`reduced.SpringSeta` with ``k = (k1, k2, k3)``."""
        from reduced import SpringSeta

        return SpringSeta(self.theta0, lam, (self.k1, self.k2, self.k3))

    def as_dict(self) -> dict:
        """JSON-ready fit (the curve included)."""
        return {"k1": self.k1, "k2": self.k2, "k3": self.k3, "rms_error": self.rms_error, "max_error": self.max_error,
                "k_linear": self.k_linear, "linear_rms_error": self.linear_rms_error,
                "dtheta_range_deg": [math.degrees(float(self.dtheta.min())), math.degrees(float(self.dtheta.max()))],
                "dtheta": self.dtheta.tolist(), "m_F": self.m_F.tolist(),
                "law": "k_nl = k1 + k2 (dtheta/theta0) + k3 (dtheta/theta0)^2, k_nl dtheta = m_F (Eq. 5)"}


def fit_eq5(dtheta, m_F, theta0: float) -> Eq5Fit:
    """Fit Eq. 5 to moment–rotation samples by bounded linear least squares (``k1, k3 >= 0``).

    Parameters
    ----------
    dtheta : (n,) array
        Chord rotations (rad), nonzero, n >= 3.
    m_F : (n,) array
        Dimensionless moments ``M_F / (L0 sigma_ad w b)`` at those rotations.
    theta0 : float
        Canting angle (rad) that scales ``x = dtheta / theta0``.
    """
    from scipy.optimize import lsq_linear

    th = np.asarray(dtheta, dtype=float).ravel()
    m = np.asarray(m_F, dtype=float).ravel()
    if th.shape != m.shape or th.size < 3:
        raise ValueError(f"dtheta, m_F: expected equal lengths >= 3, got len(dtheta) = {th.size}, len(m_F) = {m.size}")
    if not (np.all(np.isfinite(th)) and np.all(np.isfinite(m))):
        raise ValueError("dtheta, m_F: expected finite numbers, got NaN or inf")
    theta0 = validate.positive("theta0 (rad)", theta0)
    x = th / theta0
    A = np.column_stack([th, th * x, th * x * x])  # Eq. 5: m = (k1 + k2 x + k3 x^2) dtheta, linear in k
    scale = float(np.max(np.abs(m)))
    sol = lsq_linear(A, m, bounds=([0.0, -np.inf, 0.0], [np.inf, np.inf, np.inf]), method="bvls", tol=1e-14)
    k1, k2, k3 = (float(v) for v in sol.x)
    res = A @ sol.x - m
    k_lin = float(th @ m / (th @ th))
    res_lin = k_lin * th - m
    return Eq5Fit(k1=k1, k2=k2, k3=k3, theta0=float(theta0), dtheta=th, m_F=m,
                  rms_error=float(np.sqrt(np.mean(res**2)) / scale), max_error=float(np.max(np.abs(res)) / scale),
                  k_linear=k_lin, linear_rms_error=float(np.sqrt(np.mean(res_lin**2)) / scale))


def fit_levels(stiff, n: int, max_rotation: float) -> np.ndarray:
    """Guided-tip force levels (N), ``n`` per sign, whose linear chord rotation reaches ``+-max_rotation`` (rad).

    Linear guided tip: ``(K_c + K_g) dtheta = P L0``, so ``P_max = (K_c + K_g) max_rotation / L0``."""
    p_max = (stiff.K_c + stiff.K_g) * max_rotation / stiff.chord_length
    pos = p_max * np.arange(1, n + 1) / n
    return np.concatenate([-pos[::-1], pos])


def fit_from_path(path, stiff, contact) -> Eq5Fit:
    """Eq. 5 fitted to a guided-tip :class:`fem.StiffnessPath` (``M_F`` vs ``dtheta``), dimensionless."""
    if path.case != "guided":
        raise validate.expected("path.case", "'guided' (the Eq. 5 fit needs the pad held flat)", path.case)
    m = np.asarray(path.M_F) / (stiff.chord_length * contact.force_scale)
    return fit_eq5(np.asarray(path.dtheta), m, stiff.theta0)


#: the reduced model that inverse design uses, and sweeps with ``model = "two-springs"``, and why (they say so in their
#: JSON): a design step (hundreds per design) has a budget of milliseconds; the coupled seta's table costs about a
#: second of FE rays per seta, which a sweep pays by default (calibration.sweep.MODELS)
BUDGET_MODEL = ("two springs + extension (reduced.GeckoSeta, Eq. 6-10, calibrated from the linear beam): a sweep "
                "point or design step costs milliseconds, the coupled seta's table seconds of FE rays per seta; "
                "docs/reduced.md gives its error (IoU 0.1-0.2 against the 1-D beam + pad on curved setae)")
