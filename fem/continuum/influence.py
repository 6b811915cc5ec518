"""The 2-D model's linear response at the junction of the strip and its pad: influence functions and compliance.

At zero load the 2-D model (:class:`fem.continuum.ContinuumModel`) is linear. With the root free to rotate
(``root="free"``: a rigid body with ``U_x``, ``U_y`` and ``phi`` as unknowns, held only by the interface under the
pad) three solves of the zero-load tangent, one per unit root load ``(f_t, f_n)`` and one per unit root moment,
give everything the pad contributes to the seta's response in the linear limit:

* **the traction under the pad per unit junction load**. The loads the strip passes to the pad at its tip (the
  point ``(0, 0)`` where its centreline meets the pad, the 1-D beam's guided tip) are, by equilibrium of the
  free-root body, the root force and the moment about the tip: ``(f_t, f_n)`` and ``m_c = f_n cos theta -
  f_t sin theta - m_r`` (dimensionless as the reduced models take them: ``f = F / (sigma_ad w b)``, ``m_c`` in units
  of ``L0 sigma_ad w b``, positive when it lifts the proximal edge; ``m_r`` the counter-clockwise root moment,
  ``(-cos theta, sin theta)`` the root centre over ``L0``). The three solves, recombined, are the nodal normal and
  shear tractions per unit ``f_t``, ``f_n`` and ``m_c`` (:attr:`LinearPad.sigma`, :attr:`LinearPad.tau`), and
  their means over every window the 2-D level's ``"averaged"`` measure looks at (:attr:`LinearPad.means`, the
  window starts of :func:`fem.continuum.cohesive.window_peak`), so that the criterion of any junction loads is the
  largest of a few linear forms, exactly as the 2-D model evaluates it in the linear limit;
* **the fixed-root response** (the foot, ``phi = 0``, the 2-D level's default): the Schur complement of the
  free-root 3 x 3 root compliance. :attr:`LinearPad.moment_gain` ``a`` (``m_c = a . f``) and
  :attr:`LinearPad.compliance` ``C`` (``u = C f``, root displacement over ``L0``, ``u_t`` toward ``-x``);
* **the rotational compliance** :attr:`LinearPad.rotational_compliance`: the root's rotation under a pure moment
  (rad per unit dimensionless moment), the seta's own bending compliance and the junction's on the pad in series.

The same model, mesh and interface as the regions (``setup``); only its root is set free for the solves. Checked
by ``tests/test_pad_influence.py``: the fixed-root response recombined from the free-root solves equals the
fixed-root model's own linear response (``dz/df`` at zero load) to solver precision, the traction balances the
junction loads, and the influence functions converge with the mesh.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .cohesive import window_means, window_starts
from .model import ContinuumModel, ContinuumSetup

#: window positions of the averaged measure (as :func:`fem.continuum.cohesive.window_peak`)
WINDOWS = 400

#: points per trace edge of the peak measure (as :func:`fem.continuum.cohesive.peak`)
PEAK_POINTS = 16


@dataclass(frozen=True, eq=False)
class LinearPad:
    """The linear response of a 2-D seta at its junction with the pad (module docstring).

    Attributes
    ----------
    x : (n,) pad-bottom nodes (length unit), ascending; the strip's tip at ``x = 0``
    sigma, tau : (3, n) nodal normal (tension positive) and shear traction per unit ``f_t``, ``f_n`` and ``m_c``
        (stress unit)
    starts : (k,) window starts of the averaged measure (length unit)
    means : (3, k) the window means of ``sigma / sigma_ad`` per unit ``f_t``, ``f_n``, ``m_c``
    points : (p,) and ``peaks`` (3, p): the sampled trace of the peak measure, per unit load over ``sigma_ad``
    moment_gain : (2,) fixed-root ``a``, ``m_c = a . f``
    compliance : (2, 2) fixed-root ``C``, ``(u_t, u_n) = C f`` (over ``L0``)
    rotational_compliance : root rotation per unit dimensionless moment with no force (rad)
    chord_length : ``L0`` (length unit)
    theta0 : angle of the root centre's chord (rad)
    ell : averaging window (length unit)
    sigma_ad : adhesive strength (stress unit)
    seconds : time of the build and the solves
    """

    x: np.ndarray
    sigma: np.ndarray
    tau: np.ndarray
    starts: np.ndarray
    means: np.ndarray
    points: np.ndarray
    peaks: np.ndarray
    moment_gain: np.ndarray
    compliance: np.ndarray
    rotational_compliance: float
    chord_length: float
    theta0: float
    ell: float
    sigma_ad: float
    seconds: float = 0.0

    def as_dict(self) -> dict:
        """JSON-ready (lists of floats)."""
        return {f.name: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else float(v))
                for f in dataclasses.fields(self) for v in (getattr(self, f.name),)}

    @classmethod
    def from_dict(cls, d: dict) -> "LinearPad":
        names = {f.name for f in dataclasses.fields(cls)}
        if set(d) != names:
            raise ValueError(f"LinearPad: expected the fields {sorted(names)}, got {sorted(d)}")
        arrays = {"x", "sigma", "tau", "starts", "means", "points", "peaks", "moment_gain", "compliance"}
        return cls(**{k: (np.asarray(v, float) if k in arrays else float(v)) for k, v in d.items()})

    def criterion_rate(self, direction, measure: str = "averaged") -> float:
        """The fixed-root 2-D criterion's rate along ``f = t d`` at ``t = 0`` (as
        :meth:`ContinuumModel.criterion_rate_at_zero`), from these influence functions."""
        d = np.asarray(direction, float).reshape(2)
        q = np.array([d[0], d[1], self.moment_gain @ d])
        if measure == "averaged":
            return float(np.max(q @ self.means))
        if measure == "peak":
            return float(np.max(q @ self.peaks))
        raise ValueError(f"measure = {measure!r}, allowed 'averaged' or 'peak'")


def linear_pad(setup: ContinuumSetup, linear_solver: str | None = None) -> LinearPad:
    """:class:`LinearPad` of ``setup`` (its mesh, pad, interface and averaging window; the root is set free for
    the solves, whatever ``setup.root`` says)."""
    import time

    t0 = time.perf_counter()
    model = ContinuumModel(dataclasses.replace(setup, root="free"), linear_solver)
    geo = model.geometry
    c0 = np.asarray(geo.root_centre, float)
    L0 = float(np.hypot(*c0))
    cos_t, sin_t = -c0[0] / L0, c0[1] / L0
    rhs = np.zeros((3, model.nz))
    rhs[0] = model.load_vector((1.0, 0.0))
    rhs[1] = model.load_vector((0.0, 1.0))
    rhs[2, model.n_free + 2] = model.force_unit * L0  # a unit dimensionless counter-clockwise root moment
    dz = model.zero_load_solves(rhs)
    sigma_r, tau_r = model.pad_tractions(dz)  # per unit (f_t, f_n, m_r)
    # junction loads q = (f_t, f_n, m_c), m_c = f_n cos - f_t sin - m_r: the root loads p = B q
    B = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-sin_t, cos_t, -1.0]])
    sigma, tau = B.T @ sigma_r, B.T @ tau_r
    # root motion (u_t, u_n, phi) per unit (f_t, f_n, m_r), u over L0 with u_t toward -x
    nf = model.n_free
    R = np.stack([-dz[:, nf] / L0, dz[:, nf + 1] / L0, dz[:, nf + 2]], axis=1)  # R[j] = motion of load j
    S = R.T  # (u_t, u_n, phi) = S (f_t, f_n, m_r)
    m_r = -S[2, :2] / S[2, 2]  # the fixed root: phi = 0
    compliance = S[:2, :2] + np.outer(S[:2, 2], m_r)
    moment_gain = np.array([-sin_t, cos_t]) - m_r
    trace, ell, sad = model.trace, setup.ell, setup.contact.sigma_ad
    starts = window_starts(trace, ell, WINDOWS)
    means = np.array([window_means(trace, s, starts, ell) for s in sigma]) / sad
    points = trace.sample(sigma[0], per_edge=PEAK_POINTS)[0]
    peaks = np.array([trace.sample(s, per_edge=PEAK_POINTS)[1] for s in sigma]) / sad
    return LinearPad(x=trace.x.copy(), sigma=sigma, tau=tau, starts=starts, means=means, points=points, peaks=peaks,
                     moment_gain=moment_gain, compliance=0.5 * (compliance + compliance.T),
                     rotational_compliance=float(S[2, 2]), chord_length=L0, theta0=float(np.arctan2(sin_t, cos_t)),
                     ell=float(ell), sigma_ad=float(sad), seconds=time.perf_counter() - t0)
