"""The pad correction's parameters from the seta, the contact and the interface (docs/reduced.md, "The pad correction").

Two pad corrections, neither fitted:

* :func:`matched_padded_seta` (the default of the comparison with the 2-D level, docs/detachment.md §6.2): the
  junction of the strip and its pad as the 2-D model solves it in the linear limit
  (:func:`fem.continuum.influence.linear_pad`: three solves of the zero-load tangent, cached by
  :func:`linear_pad_response`) — the traction's influence functions of the junction loads, so that the criterion is
  the 2-D level's own measure of a linear traction, and the junction's compliance in series with the coupled seta;
* :func:`padded_seta`: the closed-form explanation beside it. The pad (:class:`reduced.pad.WinklerPad`) takes the 2-D level's own parameters — the pad's
width ``w``, thickness ``t_p`` (default ``w/10``) and modulus (the strip's at the tip), the interface's ``k_n``
(:class:`fem.continuum.Interface`), the footprint where the 2-D mesher joins the strip to the pad, and the strip's end
(its thickness ``h``, depth ``b_s`` and modulus at the tip) — and the tip spring is in series with the seta's own tip
compliance ``S_aa`` from :func:`fem.stiffness`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: criteria of :func:`padded_seta`: the 2-D level's measures
MEASURES = ("averaged", "peak", "eq2")


@dataclass(frozen=True)
class PadGeometry:
    """What the pad correction needs of a seta on its pad, in µm and MPa (the 2-D level's units).

    ``width``, ``thickness``, ``depth`` (µm) of the pad; ``modulus`` (MPa) of the pad; ``footprint`` (µm, ``(x_a,
    x_b)``); ``strip_thickness``, ``strip_depth`` (µm) and ``strip_modulus`` (MPa) at the tip; ``k_n`` (MPa/µm);
    ``poisson``; ``chord_length`` (µm); ``tip_compliance``: the seta's ``S_aa L0 sigma_ad w b`` (rad per unit
    dimensionless tip moment); ``moment_unit``: ``L0 sigma_ad w b`` (µN µm).
    """

    width: float
    thickness: float
    depth: float
    modulus: float
    footprint: tuple
    strip_thickness: float
    strip_depth: float
    strip_modulus: float
    k_n: float
    poisson: float
    chord_length: float
    tip_compliance: float
    moment_unit: float

    def joint_stiffness(self, height: float) -> float:
        """``k_j = E_s (b_s / b) / (height h)``: the strip's end over ``height`` times its thickness, per unit area
        of the pad (MPa/µm)."""
        return self.strip_modulus * (self.strip_depth / self.depth) / (height * self.strip_thickness)


def pad_geometry(seta, contact, interface=None, pad_thickness: float | None = None) -> PadGeometry:
    """The :class:`PadGeometry` of ``seta`` (``fem.Seta``) on ``contact`` (``fem.Contact``) with ``interface``
    (:class:`fem.continuum.Interface`, default its defaults) and the pad thickness in µm (default ``w/10``), as the
    2-D level builds them (:class:`fem.continuum.MicroSeta`, :func:`fem.continuum.micro_contact`)."""
    from fem import stiffness
    from fem.continuum import Interface, MeshSpec, MicroSeta, micro_contact
    from fem.continuum.mesh import seta_mesh

    interface = Interface() if interface is None else interface
    strip = MicroSeta(seta)
    pc = micro_contact(contact, pad_thickness)
    g = seta_mesh(strip, pc.pad_width, pc.pad_thickness, MeshSpec(8, 1, 1), pc.pad_modulus, pc.pad_depth)
    p, t = g.mesh.p, g.mesh.t
    strip_nodes = np.unique(t[:, ~g.in_pad])
    on_pad = strip_nodes[np.abs(p[1, strip_nodes]) <= 1e-9 * pc.pad_width]
    footprint = (float(p[0, on_pad].min()), float(p[0, on_pad].max()))
    L = strip.length
    h = float(np.ravel(strip.thickness(L))[0])
    b_s = float(np.ravel(strip.depth_at(L))[0])
    E_s = float(np.ravel(strip.modulus_at(L))[0])
    E_p = E_s if pc.pad_modulus is None else float(pc.pad_modulus)
    L0_m, Fu = float(seta.chord_length), float(contact.force_scale)
    S_aa = float(stiffness(seta).compliance[2, 2])  # rad / (N m)
    return PadGeometry(width=pc.pad_width, thickness=pc.pad_thickness, depth=g.pad_depth, modulus=E_p,
                       footprint=footprint, strip_thickness=h, strip_depth=b_s, strip_modulus=E_s,
                       k_n=float(interface.k_n), poisson=float(strip.poisson), chord_length=strip.chord_length,
                       tip_compliance=S_aa * L0_m * Fu, moment_unit=L0_m * Fu * 1e12)


def winkler_pad(geometry: PadGeometry, joint_height: float = 0.5, **options):
    """The :class:`reduced.pad.WinklerPad` of a :class:`PadGeometry`; ``joint_height`` is ``H / h`` (0: the strip's
    plane section bonded to the pad, a rigid footprint); ``options`` go to the pad (``shear``, ``bonded_top``,
    ``elements``)."""
    from common import validate
    from reduced.pad import WinklerPad

    H = validate.number("joint_height", joint_height, 0.0)
    joint = math.inf if H == 0 else geometry.joint_stiffness(H)
    return WinklerPad(geometry.width, geometry.thickness, geometry.modulus, geometry.k_n, geometry.footprint,
                      joint=joint, poisson=geometry.poisson, **options)


def tip_stiffness(geometry: PadGeometry, pad) -> float:
    """The pad's rotational stiffness at the strip's tip in units of ``L0 sigma_ad w b`` per rad."""
    return pad.rotational_stiffness() * geometry.depth / geometry.moment_unit


def padded_seta(coupled, geometry: PadGeometry, measure: str = "averaged", joint_height: float = 0.5,
                tip_spring: bool = True, ell: float | None = None, pad=None, **options):
    """The :class:`reduced.padded.PaddedSeta` of a calibrated :class:`reduced.CoupledSeta`.

    Parameters
    ----------
    coupled : reduced.CoupledSeta
    geometry : PadGeometry (:func:`pad_geometry`)
    measure : "averaged" (the 2-D level's default: the traction averaged over ``ell``), "peak", or "eq2" (Eq. 2 about
        the tip, the 2-D level's ``measure="eq2"``: only the tip spring differs from the coupled seta)
    joint_height : ``H / h`` of the strip's end (:func:`winkler_pad`)
    tip_spring : put the pad's rotational spring in series with the seta's tip
    ell : averaging window, µm (default ``w/20``)
    pad : a pad to use instead of :func:`winkler_pad` (e.g. a :class:`reduced.pad.HetenyiPad`)
    """
    from common import validate
    from reduced.pad import PadCriterion
    from reduced.padded import PaddedSeta

    validate.one_of("measure", measure, MEASURES)
    pad = winkler_pad(geometry, joint_height, **options) if pad is None else pad
    lam = geometry.chord_length / geometry.width
    law = None if measure == "eq2" else PadCriterion(pad, lam, geometry.thickness / geometry.chord_length, measure,
                                                     ell)
    if not tip_spring:
        return PaddedSeta(coupled, law)
    return PaddedSeta(coupled, law, tip_stiffness(geometry, pad), geometry.tip_compliance)


def linear_pad_response(seta, contact, mesh=(60, 6, 6), interface=None, pad_thickness: float | None = None,
                        cache=None):
    """The 2-D model's linear response at the junction (:class:`fem.continuum.influence.LinearPad`) of ``seta``
    (``fem.Seta``) on ``contact`` (``fem.Contact``), on the 2-D mesh ``mesh`` (``(n_along, n_across, n_pad)`` or a
    :class:`fem.continuum.MeshSpec`), through ``cache`` (a :class:`calibration.cache.Cache`; None: not cached).
    A second or so of FE work (two cores, mesh (60, 6, 6))."""
    from fem.continuum import ContinuumSetup, Interface, MeshSpec, MicroSeta, micro_contact
    from fem.continuum.influence import LinearPad, linear_pad

    from .cache import Cache, cached

    spec = mesh if isinstance(mesh, MeshSpec) else MeshSpec(*mesh)
    interface = Interface() if interface is None else interface
    setup = ContinuumSetup(MicroSeta(seta), micro_contact(contact, pad_thickness), interface=interface, mesh=spec)
    return cached(Cache(None) if cache is None else cache, "linear_pad", LinearPad, lambda: linear_pad(setup),
                  decode=LinearPad.from_dict, encode=lambda r: r.as_dict(), seta=seta, contact=contact,
                  interface=interface, mesh=spec, pad_thickness=pad_thickness, layout=1)


#: why the soft tip (the junction's compliance carried by the seta's last element, softened) was retired, and what
#: replaced it: the one line its names give
RETIRED_SOFT_TIP = ("the soft tip was retired: the junction is a concentrated rotational spring at the guided tip, "
                    "exact on every beam mesh (calibration.pad.junction_settings(seta, contact, linear, settings), "
                    "then calibration.coupled.calibrate_coupled(seta, contact, those settings) and "
                    "matched_padded_seta(..., carries_junction=True); docs/reduced.md, 'The pad correction')")


class RetiredError(ValueError):
    """A name of :mod:`calibration.pad` that was retired (:data:`RETIRED_SOFT_TIP` says what replaced it): a
    ``ValueError``, so that the ``seta`` command line and the examples report it as bad input in one line (exit code
    2, ``calibration.cli.classify``), not as an internal error."""


class SoftTip:
    """Retired (:data:`RETIRED_SOFT_TIP`): constructing one raises :class:`RetiredError` in one line."""

    def __init__(self, *args, **kwargs):
        raise RetiredError(f"calibration.pad.SoftTip: {RETIRED_SOFT_TIP}")


def junction_seta(*args, **kwargs):
    """Retired (:data:`RETIRED_SOFT_TIP`): raises :class:`RetiredError` in one line."""
    raise RetiredError(f"calibration.pad.junction_seta: {RETIRED_SOFT_TIP}")


def __getattr__(name):
    if name == "JUNCTION_ELEMENTS":  # the soft tip's elements: retired with it
        # an ImportError, not an AttributeError: ``from calibration.pad import JUNCTION_ELEMENTS`` then keeps this
        # line (Python replaces an AttributeError there by its generic one), and getattr with a default fails too
        raise ImportError(f"calibration.pad.JUNCTION_ELEMENTS: {RETIRED_SOFT_TIP}", name="JUNCTION_ELEMENTS")
    raise AttributeError(f"module 'calibration.pad' has no attribute {name!r}")


def junction_settings(seta, contact, linear, settings=None):
    """``settings`` (a :class:`calibration.coupled.CoupledSettings`, default its defaults) with the junction of the
    2-D level as a concentrated rotational spring at the guided tip: ``tip_spring = L0 sigma_ad w b / (c_r - S_aa)``
    (N m/rad), ``c_r`` the 2-D level's rotational compliance (``linear.rotational_compliance``) and ``S_aa`` the
    beam's own on the calibration's mesh, both in rad per unit dimensionless moment (units of ``L0 sigma_ad w b``), so
    that the table's linear tip compliance is ``c_r`` and the large-rotation response
    carries the junction with no length to resolve (docs/reduced.md, "The pad correction"). The coupled seta
    calibrated with them (:func:`calibration.coupled.calibrate_coupled` on ``seta`` itself) goes to
    :func:`matched_padded_seta` with ``carries_junction=True``."""
    import dataclasses

    from common import validate
    from fem import stiffness

    from fem.continuum.influence import LinearPad

    from .coupled import CoupledSettings

    settings = CoupledSettings() if settings is None else settings
    if not isinstance(settings, CoupledSettings):
        raise validate.expected("settings", "a calibration.coupled.CoupledSettings", type(settings).__name__)
    if not isinstance(linear, LinearPad):
        raise validate.expected("linear", "a fem.continuum.influence.LinearPad (linear_pad_response)",
                                type(linear).__name__)
    _seta_and_contact(seta, contact)
    L0, Fu = float(seta.chord_length), float(contact.force_scale)
    S = np.array(stiffness(seta, order=max(settings.order, 2), n_elements=settings.n_elements).compliance, float)
    s_aa = float(S[2, 2])
    extra = float(linear.rotational_compliance) / (L0 * Fu) - s_aa
    if not extra > 0:
        raise validate.expected("linear.rotational_compliance", f"more than the beam's own {s_aa * L0 * Fu:.6g} (a "
                                "junction in series with this seta)", linear.rotational_compliance)
    _check_own_junction(seta, contact, linear, S, extra)
    return dataclasses.replace(settings, tip_spring=1.0 / extra)


def _seta_and_contact(seta, contact) -> None:
    """``seta`` a ``fem.Seta`` and ``contact`` a ``fem.Contact``, or one line naming the one that is not."""
    from common import validate
    from fem import Contact, Seta

    if not isinstance(seta, Seta):
        raise validate.expected("seta", "a fem.Seta", type(seta).__name__)
    if not isinstance(contact, Contact):
        raise validate.expected("contact", "a fem.Contact", type(contact).__name__)


def _check_own_junction(seta, contact, linear, S, extra: float) -> None:
    """``linear`` is the 2-D junction of this seta on this contact: its fixed-root compliance and pad-moment gain
    within :data:`reduced.padded.JUNCTION_TOL` of the beam's (3 x 3 compliance ``S``, rad/(N m) in its rotation
    entry) with ``extra`` (rad/(N m)) in series with its tip rotation — the seta's identity as the junction's
    linear response shows it (measured 0.06-0.7 % for the seta's own on the 2-D mesh 20 x 2 + 2, up to 2.9 % on
    8 x 1 + 1 and 4.6-9.9 % on the coarsest 4 x 1 + 1, which does not resolve the strip; 25 % and more for another
    of the four setae of examples/pad_comparison.py, whose angles and chords are the same). Refused in one line
    otherwise."""
    from reduced.padded import Junction, check_own_junction

    from .coupled import linear_guided

    sprung = np.array(S, float)
    sprung[2, 2] += extra
    C, a = linear_guided(sprung, seta.theta0, float(seta.chord_length), float(contact.force_scale))
    j = Junction(linear.moment_gain, linear.compliance, linear.rotational_compliance)
    check_own_junction(C, a, 0.0, 1.0, j, "linear", "the 2-D junction of this seta and contact "
                       "(linear_pad_response(seta, contact, ...))", "the beam's", "a LinearPad")


def matched_padded_seta(coupled, geometry: PadGeometry, linear, measure: str = "averaged",
                        scale_remainder: bool = True, carries_junction: bool = False, tol: float = 1e-5, **retired):
    """The :class:`reduced.padded.PaddedSeta` whose junction is the 2-D level's own linear response.

    Parameters
    ----------
    coupled : reduced.CoupledSeta
    geometry : PadGeometry (:func:`pad_geometry`; its ``tip_compliance`` is the seta's own ``S_aa``)
    linear : fem.continuum.influence.LinearPad (:func:`linear_pad_response`)
    measure : "averaged" (the 2-D level's default), "peak", or "eq2" (Eq. 2 about the tip of the pad moment)
    scale_remainder : see :class:`reduced.padded.PaddedSeta`
    carries_junction : ``coupled``'s table already carries this ``linear``'s junction in series with the seta's tip
        (calibrated with the concentrated spring of :func:`junction_settings`): ``rho = 1``, the remainder is the
        table's. The table records the rotational compliance it carries (``coupled.source["tip_spring"]``); a flag
        that does not match the table (another junction's, or none) is refused. It was called ``soft_tip``, after
        the retired soft tip; that keyword is refused in one line naming this one
    tol : the criterion's forms kept to this relative error (:class:`reduced.pad.InfluenceCriterion`; 0: exact)

    In the linear limit its pad moment, root compliance and criterion are the 2-D model's (to round-off, and ``tol``
    in the criterion); the large-rotation remainder is the coupled seta's.
    """
    from common import validate
    from reduced import CoupledSeta
    from reduced.pad import InfluenceCriterion
    from reduced.padded import Junction, PaddedSeta, carried_junction

    from fem.continuum.influence import LinearPad

    if retired:
        _retired_keywords(retired)
    validate.one_of("measure", measure, MEASURES)
    validate.flag("carries_junction", carries_junction)
    if not isinstance(linear, LinearPad):
        raise validate.expected("linear", "a fem.continuum.influence.LinearPad (linear_pad_response)",
                                type(linear).__name__)
    if not isinstance(coupled, CoupledSeta):
        raise validate.expected("coupled", "a reduced.CoupledSeta", type(coupled).__name__)
    tip = carried_junction(coupled.source)  # a number > 0, or None (one line for a record without one)
    if carries_junction and tip is None:
        raise validate.expected("carries_junction", "False for a coupled seta calibrated without the junction (True "
                                "needs one calibrated with junction_settings)", carries_junction)
    if not carries_junction and tip is not None:
        raise validate.expected("carries_junction", "True for a coupled seta calibrated with the junction (its tip "
                                "already carries it)", carries_junction)
    if tip is not None and not math.isclose(tip, linear.rotational_compliance, rel_tol=1e-9):
        raise validate.expected("linear.rotational_compliance", f"the {tip:.10g} the "
                                "coupled seta's table carries (a junction of the same seta, mesh and pad)",
                                linear.rotational_compliance)
    law = None if measure == "eq2" else InfluenceCriterion(
        linear.means if measure == "averaged" else linear.peaks, tol)
    junction = Junction(linear.moment_gain, linear.compliance, linear.rotational_compliance)
    s_aa = linear.rotational_compliance if carries_junction else geometry.tip_compliance
    return PaddedSeta(coupled, law, tip_compliance=s_aa, scale_remainder=scale_remainder, junction=junction)


def _retired_keywords(given: dict) -> None:
    """Refuse keywords :func:`matched_padded_seta` does not take, in one line; a renamed one names its new name."""
    renamed = {"soft_tip": "carries_junction"}
    name = next(iter(given))
    if name in renamed:
        raise TypeError(f"matched_padded_seta: the keyword {name!r} is now {renamed[name]!r} (the same flag: the "
                        f"coupled table already carries the junction; {name!r} was named after the retired soft tip)")
    raise TypeError(f"matched_padded_seta() got an unexpected keyword argument {name!r}")
