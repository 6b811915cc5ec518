"""The padded seta (:class:`reduced.padded.PaddedSeta` on the 2-D level's linear junction) as a JSON document.

The main job caches the padded seta it builds (:func:`calibration.pipeline.fe_padded`); a cached run must read it
back without the 2-D model (``fem.continuum`` and scikit-fem stay unloaded, tests/test_startup_imports.py). The
padded seta is made of reduced-level parts only — the coupled seta calibrated on the soft-tip seta
(:meth:`reduced.CoupledSeta.as_dict`), the criterion of the 2-D level's influence functions
(:class:`reduced.pad.InfluenceCriterion`: its window means and tolerance), the junction's linear response
(:class:`reduced.padded.Junction`) and the tip compliance — so this codec writes their public fields and rebuilds
them with ``reduced`` alone. A padded seta with another criterion (the closed-form pads) is not encoded
(``TypeError``: not cached).
"""
from __future__ import annotations

import math

import numpy as np

#: the layout of :func:`as_dict` (a change of it is a new layout, never a silently misread entry)
LAYOUT = 1


def pad_document(model) -> dict:
    """Everything of a padded seta but its coupled seta, JSON-ready."""
    from reduced.pad import InfluenceCriterion

    law = model.criterion_law
    if law is None:
        criterion = None
    elif isinstance(law, InfluenceCriterion):
        criterion = {"means": np.asarray(law.means, float).tolist(), "tol": float(law.tol),
                     "forms": np.asarray(law.forms, float).tolist()}
    else:
        raise TypeError(f"criterion_law: cannot encode a {type(law).__name__} (an InfluenceCriterion or None)")
    j = model.junction
    return {"layout": LAYOUT, "criterion": criterion, "junction": None if j is None else j.as_dict(),
            "tip_stiffness": None if math.isinf(model.tip_stiffness) else float(model.tip_stiffness),
            "tip_compliance": float(model.tip_compliance), "scale_remainder": bool(model.scale_remainder)}


def as_dict(model) -> dict:
    """A JSON-ready document of a padded seta (``TypeError`` if its criterion is not an InfluenceCriterion/None)."""
    return {**pad_document(model), "seta": model.seta.as_dict()}


def from_dict(doc: dict):
    """The :class:`reduced.padded.PaddedSeta` of :func:`as_dict`'s document (``ValueError``/``KeyError``/
    ``TypeError`` on a damaged one). Imports ``reduced`` only."""
    from reduced import CoupledSeta
    from reduced.pad import InfluenceCriterion
    from reduced.padded import Junction, PaddedSeta

    expected = {"layout", "criterion", "junction", "tip_stiffness", "tip_compliance", "scale_remainder", "seta"}
    if not isinstance(doc, dict) or set(doc) != expected:
        raise ValueError(f"padded seta: expected the fields {sorted(expected)}, got "
                         f"{sorted(doc) if isinstance(doc, dict) else type(doc).__name__}")
    if doc["layout"] != LAYOUT:
        raise ValueError(f"padded seta: layout {doc['layout']!r}, expected {LAYOUT}")
    c = doc["criterion"]
    law = None if c is None else _criterion(np.asarray(c["means"], float), float(c["tol"]),
                                            np.asarray(c["forms"], float))
    j = doc["junction"]
    junction = None if j is None else Junction(np.asarray(j["moment_gain"], float),
                                               np.asarray(j["compliance"], float),
                                               float(j["rotational_compliance"]))
    k = math.inf if doc["tip_stiffness"] is None else float(doc["tip_stiffness"])
    if not isinstance(doc["scale_remainder"], bool):
        raise TypeError("scale_remainder: expected true or false")
    return PaddedSeta(CoupledSeta.from_dict(doc["seta"]), law, k, float(doc["tip_compliance"]),
                      doc["scale_remainder"], junction)


def _criterion(means: np.ndarray, tol: float, forms: np.ndarray):
    """The :class:`reduced.pad.InfluenceCriterion` of ``means`` and ``tol`` with the linear ``forms`` (m, 3) it kept
    when it was built: the same object as ``InfluenceCriterion(means, tol)`` without recomputing the convex hull,
    whose ``scipy.spatial`` import alone (1.1 s measured) would be most of a cached run. The forms must be columns of
    ``means`` (checked exactly); the fields are set as ``InfluenceCriterion.__post_init__`` sets them."""
    from reduced.pad import InfluenceCriterion

    if means.ndim != 2 or means.shape[0] != 3 or means.shape[1] < 1 or not np.all(np.isfinite(means)):
        raise ValueError(f"criterion means: expected finite values of shape (3, k >= 1), got {means.shape}")
    if forms.ndim != 2 or forms.shape[1] != 3 or forms.shape[0] < 1:
        raise ValueError(f"criterion forms: expected shape (m >= 1, 3), got {forms.shape}")
    if not np.all(np.any(np.all(forms[:, None, :] == means.T[None, :, :], axis=2), axis=1)):
        raise ValueError("criterion forms: expected columns of the means")
    if not 0.0 <= tol < 1.0:
        raise ValueError(f"criterion tol: expected a number in [0, 1), got {tol!r}")
    law = object.__new__(InfluenceCriterion)
    object.__setattr__(law, "means", means)
    object.__setattr__(law, "tol", tol)
    object.__setattr__(law, "_forms", np.ascontiguousarray(forms.T))
    return law
