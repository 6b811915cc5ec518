"""The padded seta (:class:`reduced.padded.PaddedSeta` on the 2-D level's linear junction) as a JSON document.

The main job caches the padded seta it builds (:func:`calibration.pipeline.fe_padded`); a cached run must read it
back without the 2-D model (``fem.continuum`` and scikit-fem stay unloaded, tests/test_startup_imports.py). The
padded seta is made of reduced-level parts only — the coupled seta calibrated with the junction's tip spring
(:meth:`reduced.CoupledSeta.as_dict`, its ``source`` recording the junction it carries), the criterion of the 2-D level's influence functions
(:class:`reduced.pad.InfluenceCriterion`: its window means and tolerance), the junction's linear response
(:class:`reduced.padded.Junction`) and the tip compliance — so this codec writes their documents (``as_dict``) and
rebuilds them with ``reduced`` alone (``from_dict``). A padded seta with another criterion (the closed-form pads) is not encoded
(``TypeError``: not cached).
"""
from __future__ import annotations

import math


#: the layout of :func:`as_dict` (a change of it is a new layout, never a silently misread entry)
LAYOUT = 1


def pad_document(model) -> dict:
    """Everything of a padded seta but its coupled seta, JSON-ready."""
    from reduced.pad import InfluenceCriterion

    law = model.criterion_law
    if law is None:
        criterion = None
    elif isinstance(law, InfluenceCriterion):
        criterion = law.as_dict()  # means, tol and the forms it kept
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
    # the kept forms as stored: no convex hull, whose scipy.spatial import alone (1.1 s measured) would be most of a
    # cached run
    law = None if c is None else InfluenceCriterion.from_dict(c)
    j = doc["junction"]
    junction = None if j is None else Junction.from_dict(j)
    k = math.inf if doc["tip_stiffness"] is None else float(doc["tip_stiffness"])
    if not isinstance(doc["scale_remainder"], bool):
        raise TypeError("scale_remainder: expected true or false")
    return PaddedSeta(CoupledSeta.from_dict(doc["seta"]), law, k, float(doc["tip_compliance"]),
                      doc["scale_remainder"], junction)
