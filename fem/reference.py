"""Reference solutions that do not use the finite elements: closed forms and tight quadrature/ODE solves.

- :func:`elastica_tip_load`: inextensible cantilever under a dead tip force perpendicular to it,
  elliptic-integral closed form (Bisshopp & Drucker, Q. Appl. Math. 3 (1945) 272).
- :func:`unit_load_compliance`: linear tip compliance of any curved, tapered beam in the chord frame by
  the unit-load (Castigliano) integrals with axial, shear and bending terms, by ``scipy.integrate.quad_vec``.
- :func:`shoot`: large-deflection equilibrium of the same extensible, shearable Reissner beam under dead tip
  loads, by shooting on the tip rotation with a tight ``solve_ivp`` (DOP853).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .seta import chord_frame


def elastica_tip_load(alpha: float) -> tuple[float, float, float]:
    """Tip of the inextensible elastica under a tip force perpendicular to the straight cantilever.

    Parameters
    ----------
    alpha : float
        ``P L^2 / EI`` (-), > 0.

    Returns
    -------
    (u, v, theta) : tuple of float
        Shortening ``u/L`` along the undeformed axis, deflection ``v/L`` along the load, tip slope (rad).

    Notes
    -----
    With the tip slope ``theta_L``, ``k^2 = (1 + sin theta_L)/2`` and ``sin phi1 = 1/(k sqrt 2)``,
    Bisshopp & Drucker (1945): ``sqrt(alpha) = K(k) - F(phi1, k)``,
    ``v/L = 1 - 2 (E(k) - E(phi1, k)) / sqrt(alpha)`` and ``x_L/L = sqrt(2 sin theta_L / alpha)``.
    Mattiasson (1981, Int. J. Numer. Meth. Eng. 17, 145, Table 1) prints these to 5 digits.
    """
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipeinc, ellipk, ellipkinc

    if not alpha > 0:
        raise ValueError(f"alpha = {alpha!r}: must be > 0")

    def parts(theta):
        m = 0.5 * (1.0 + math.sin(theta))
        phi1 = math.asin(min(1.0, 1.0 / math.sqrt(2.0 * m)))
        return m, phi1

    def g(theta):
        m, phi1 = parts(theta)
        return ellipk(m) - ellipkinc(phi1, m) - math.sqrt(alpha)

    theta = brentq(g, 1e-14, 0.5 * math.pi - 1e-14, xtol=1e-15, rtol=1e-15, maxiter=500)
    m, phi1 = parts(theta)
    v = 1.0 - 2.0 * (ellipe(m) - ellipeinc(phi1, m)) / math.sqrt(alpha)
    x = math.sqrt(2.0 * math.sin(theta) / alpha)
    return 1.0 - x, v, theta


def unit_load_compliance(seta, epsrel: float = 1e-13) -> np.ndarray:
    """Linear tip compliance in the chord frame by the unit-load method (Castigliano's second theorem).

    Parameters
    ----------
    seta : Seta or BeamSpec
    epsrel : float
        Relative tolerance of the adaptive quadrature.

    Returns
    -------
    (3, 3) ndarray
        ``C`` with ``(dl, d_p, alpha) = C @ (T, P, M)``: tension ``T`` along ``e_c`` (N), force ``P`` along
        ``e_p`` (N), moment ``M`` clockwise (N m, the sense that raises the seta); ``dl``, ``d_p`` (m) the tip
        displacement along ``e_c``, ``e_p``; ``alpha`` (rad) the clockwise tip rotation.
        ``C_ij = int (N_i N_j / EA + V_i V_j / GA + M_i M_j / EI) ds`` with the stress resultants of unit loads
        on the reference shape: ``N = F.t``, ``V = F.n``, ``M = M_tip + (r_L - r) x F``.
    """
    from scipy.integrate import quad_vec

    e_c, e_p = chord_frame(seta)
    r_tip = seta.position(np.array([seta.length]))[:, 0]
    loads = [(e_c, 0.0), (e_p, 0.0), (np.zeros(2), -1.0)]  # (force, CCW moment) of each unit load

    def integrand(s):
        s1 = np.array([s])
        psi = seta.tangent_angle(s1)[0]
        t = np.array([math.cos(psi), math.sin(psi)])
        n = np.array([-math.sin(psi), math.cos(psi)])
        d = r_tip - seta.position(s1)[:, 0]
        NVM = np.array([[F @ t, F @ n, M + d[0] * F[1] - d[1] * F[0]] for F, M in loads])  # (load, resultant)
        w = np.array([1.0 / seta.EA(s1)[0], 1.0 / seta.GA(s1)[0], 1.0 / seta.EI(s1)[0]])
        return (NVM * w) @ NVM.T

    C, _ = quad_vec(integrand, 0.0, seta.length, epsrel=epsrel, epsabs=0.0, limit=400)
    return 0.5 * (C + C.T)


@dataclass(frozen=True)
class ShootingResult:
    """Equilibrium under dead tip loads, from :func:`shoot`."""

    tip_displacement: np.ndarray  # (2,) m, seta frame
    tip_rotation: float  # section rotation at the tip, counter-clockwise (rad)
    root_moment: float  # reaction moment at the root, counter-clockwise (N m)
    root: np.ndarray  # (2,) root position relative to the deformed tip (m)


def shoot(seta, force, moment: float = 0.0, guess: float | None = None, rtol: float = 1e-12) -> ShootingResult:
    """Large-deflection Reissner beam, root clamped, dead tip force and moment, by shooting.

    Parameters
    ----------
    seta : Seta or BeamSpec
    force : (2,) array
        Tip force in the seta frame (N).
    moment : float
        Tip moment, counter-clockwise (N m).
    guess : float or None
        Initial guess of the tip rotation (rad, CCW); ``None`` = 0.  Large rotations need a guess on the
        intended branch.
    rtol : float
        ``solve_ivp`` tolerance.

    Notes
    -----
    Integrated from the tip (r = 0, section angle ``psi0(L) + phi_L``) to the root with
    ``r' = (1 + N/EA) t + (V/GA) n``, ``psi' = psi0' + m/EI``, ``N = F.t``, ``V = F.n``,
    ``m(s) = M - r(s) x F`` (r relative to the tip); ``phi_L`` is found so that ``psi(0) = psi0(0)``.
    """
    from scipy.integrate import solve_ivp
    from scipy.optimize import newton

    F = np.asarray(force, dtype=float)
    L = seta.length
    psi0_root = float(seta.tangent_angle(np.array([0.0]))[0])
    psi0_tip = float(seta.tangent_angle(np.array([L]))[0])

    def rhs(s, y):
        s1 = np.array([s])
        x, yy, psi = y
        t = np.array([math.cos(psi), math.sin(psi)])
        n = np.array([-math.sin(psi), math.cos(psi)])
        m = moment - (x * F[1] - yy * F[0])
        dr = (1.0 + (F @ t) / seta.EA(s1)[0]) * t + (F @ n) / seta.GA(s1)[0] * n
        return [dr[0], dr[1], seta.curvature(s1)[0] + m / seta.EI(s1)[0]]

    def integrate(phi_tip):
        return solve_ivp(rhs, (L, 0.0), [0.0, 0.0, psi0_tip + phi_tip], method="DOP853", rtol=rtol,
                         atol=rtol * 1e-3 * L)

    def miss(phi_tip):
        return integrate(phi_tip).y[2, -1] - psi0_root

    phi = newton(miss, 0.0 if guess is None else guess, tol=1e-14, maxiter=100)
    sol = integrate(phi)
    root = sol.y[:2, -1]
    r0 = seta.position(np.array([0.0, L]))
    u_tip = -root - (r0[:, 1] - r0[:, 0])
    m_root = moment - (root[0] * F[1] - root[1] * F[0])
    return ShootingResult(u_tip, float(phi), float(m_root), root)


def _trig_integrals(a: float) -> dict:
    """Closed-form integrals over [0, a] of the products of (1, cos w, sin w)."""
    c, s = math.cos(a), math.sin(a)
    return {
        ("1", "1"): a, ("1", "c"): s, ("1", "s"): 1.0 - c,
        ("c", "c"): 0.5 * (a + s * c), ("s", "s"): 0.5 * (a - s * c), ("c", "s"): 0.5 * s * s,
    }


def uniform_arc_compliance(radius: float, angle: float, EA: float, GA: float, EI: float) -> np.ndarray:
    """Chord-frame tip compliance of a uniform circular arc in closed form (Castigliano with N, V and M terms).

    Parameters
    ----------
    radius : float
        Centreline radius ``R`` (m).
    angle : float
        Angle ``a`` the tangent turns from root to tip (rad), 0 < a < 2 pi.
    EA, GA, EI : float
        Uniform axial (N), effective shear (N) and bending (N m^2) stiffness.

    Returns
    -------
    (3, 3) ndarray
        Same convention as :func:`unit_load_compliance` for ``Seta(shape="arc", arc_angle=a)``.

    Notes
    -----
    The arc is written mirrored (counter-clockwise, root at angle 0, tip at ``a`` about the centre); the
    seta's clockwise arc is its mirror image, so the seta's clockwise "raising" force and moment are this
    frame's counter-clockwise ones and the matrix is the same.  With ``w`` the polar angle, ``t = (-sin w,
    cos w)``, ``n = (-cos w, -sin w)``, ``r = R (cos w, sin w)``, each unit load gives
    ``N = F.t``, ``V = F.n``, ``M = M0 + (r_tip - r) x F``, all linear in ``(1, cos w, sin w)``, and
    ``C_ij = R int_0^a (N_i N_j / EA + V_i V_j / GA + M_i M_j / EI) dw`` follows from the six elementary
    integrals of :func:`_trig_integrals`.
    """
    if not (0.0 < angle < 2.0 * math.pi):
        raise ValueError(f"angle = {angle!r}: must be in (0, 2 pi)")
    R = radius
    rt = R * np.array([math.cos(angle), math.sin(angle)])
    e_c = (rt - np.array([R, 0.0])) / (2.0 * R * math.sin(0.5 * angle))
    e_p = np.array([-e_c[1], e_c[0]])  # counter-clockwise normal: the mirror of the seta's raising direction
    loads = [(e_c, 0.0), (e_p, 0.0), (np.zeros(2), 1.0)]
    # coefficients on (1, cos w, sin w) of N, V, M for each unit load
    coef = []
    for F, M0 in loads:
        N = np.array([0.0, F[1], -F[0]])  # F.t = -F0 sin w + F1 cos w
        V = np.array([0.0, -F[0], -F[1]])  # F.n = -F0 cos w - F1 sin w
        # (rt - R(cos w, sin w)) x F = (rt0 F1 - rt1 F0) - R F1 cos w + R F0 sin w
        Mc = np.array([M0 + rt[0] * F[1] - rt[1] * F[0], -R * F[1], R * F[0]])
        coef.append((N, V, Mc))
    I = _trig_integrals(angle)
    keys = ("1", "c", "s")
    G = np.array([[I.get((a, b), I.get((b, a))) for b in keys] for a in keys])  # Gram matrix of the basis
    C = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            Ni, Vi, Mi = coef[i]
            Nj, Vj, Mj = coef[j]
            C[i, j] = R * (Ni @ G @ Nj / EA + Vi @ G @ Vj / GA + Mi @ G @ Mj / EI)
    return C
