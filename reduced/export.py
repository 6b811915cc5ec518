"""Adhesion regions as CSV and JSON (what ``seta region`` writes)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from common.io import json_text


def model_parameters(model) -> dict:
    """The model's parameters as a JSON-ready dict, with its class name and theta0 in degrees too."""
    out = {"model": type(model).__name__}
    if hasattr(model, "parameters"):  # a tabulated model summarises its table instead of listing it
        return {**out, **model.parameters(), "theta0_deg": math.degrees(model.theta0)}
    for f in dataclasses.fields(model):
        v = getattr(model, f.name)
        out[f.name] = list(v) if isinstance(v, tuple) else (None if isinstance(v, float) and math.isinf(v) else v)
    out["theta0_deg"] = math.degrees(model.theta0)
    return out


def region_csv(region) -> str:
    """One row per normal-load sample: ``f_n, f_t_min, f_t_max, dtheta_min, dtheta_max`` (empty = none)."""
    rows = ["f_n,f_t_min,f_t_max,dtheta_min_rad,dtheta_max_rad"]
    for vals in zip(region.f_n, region.f_t_min, region.f_t_max, region.dtheta_min, region.dtheta_max):
        rows.append(",".join("" if not np.isfinite(v) else repr(float(v)) for v in vals))
    return "\n".join(rows) + "\n"


def sliding_csv(region) -> str:
    """A region with the sliding limit (:class:`reduced.sliding.SlidingRegion`): one row per normal-load sample,
    ``f_n, f_t_min, f_t_max, bound_min, bound_max`` (the mechanism bounding each side: peel or slide; empty = none)."""
    rows = ["f_n,f_t_min,f_t_max,bound_min,bound_max"]
    for fn, lo, hi, a, b in zip(region.f_n, region.f_t_min, region.f_t_max, region.bound_min, region.bound_max):
        rows.append(",".join(["" if not np.isfinite(v) else repr(float(v)) for v in (fn, lo, hi)] + [a, b]))
    return "\n".join(rows) + "\n"


def _span(f_n) -> str:
    """``[lo, hi]`` of the normal loads ``f_n`` with the fewest digits (4 to 12) that keep two different ends apart
    and an end below 1 below 1 (rows just below ``f_n = 1`` are 0.99999...)."""
    lo, hi = float(np.min(f_n)), float(np.max(f_n))

    def fits(d):
        a, b = f"{lo:.{d}g}", f"{hi:.{d}g}"
        return (a != b or lo == hi) and all(float(t) < 1.0 for t, v in ((a, lo), (b, hi)) if v < 1.0)
    digits = next((d for d in range(4, 13) if fits(d)), 12)
    return f"[{lo:.{digits}g}, {hi:.{digits}g}]"


def region_warnings(region) -> list:
    """Where the region's numbers are not what they seem, in words (one string each): an open side (the pad never
    reaches its limit: area infinite, robustness undefined) or missing boundary points, with the normal loads
    where; empty for a closed region."""
    out = []
    below = region.f_n < 1
    for side, mask, what in (("min", region.open_min, "stands over (f_t -> -inf)"),
                             ("max", region.open_max, "lies flat (f_t -> +inf)")):
        m = mask & below
        if m.any():
            out.append(f"open on the f_t_{side} side for f_n in {_span(region.f_n[m])}: "
                       f"the seta {what} before the pad lets go; the area is infinite and the robustness undefined")
    part = (region.f_n >= 0) & below
    missing = (part & ~(np.isfinite(region.f_t_min) & np.isfinite(region.f_t_max)) & ~region.open_min & ~region.open_max
               & ~region.empty)
    if missing.any():
        out.append(f"no boundary point for f_n in {_span(region.f_n[missing])} (the chord would leave (0, pi) or "
                   "collapse, the branch from zero load snaps first, or the rows are uncertified: the region's method "
                   "says which): the region is not closed there, its area infinite and its robustness undefined")
    return out


def region_json(region, with_robustness: bool = True, warnings=()) -> str:
    """The region, whether it is closed, its area (null if infinite), robustness, how it was computed and its
    validity ``warnings`` (:func:`region_warnings` and the caller's, e.g. the report's checks against the FE seta),
    as a strict JSON document."""
    def arr(a):
        return [None if not np.isfinite(v) else float(v) for v in a]

    doc = {"parameters": model_parameters(region.model), "method": region.method,
           "closed": region.closed, "area": region.area, "max_rotation_deg": math.degrees(region.max_rotation),
           "max_strain": region.max_strain, "f_n": arr(region.f_n), "f_t_min": arr(region.f_t_min),
           "f_t_max": arr(region.f_t_max), "dtheta_min": arr(region.dtheta_min), "dtheta_max": arr(region.dtheta_max)}
    if with_robustness:
        doc["robustness"] = region.robustness
        doc["robustness_center"] = list(region.robustness_center)
    if not region.closed:  # where each side is unbounded (the seta lies flat / stands over before letting go)
        doc["open_min"] = [bool(v) for v in region.open_min]
        doc["open_max"] = [bool(v) for v in region.open_max]
    if region.empty.any():  # rows with no stuck load (null sides there are not missing boundary points)
        doc["empty"] = [bool(v) for v in region.empty]
    if region.intervals:
        doc["intervals"] = [[list(iv) for iv in level] for level in region.intervals]
    own = region_warnings(region)
    doc["warnings"] = own + [str(w) for w in warnings if str(w) not in own]
    return json_text(doc, indent=1)
