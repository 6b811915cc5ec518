"""Outputs of the main job: summary JSON, stiffness table, regions, energy map, robustness, VTK, report.

Every file is written atomically (``common.io``: a temporary file in the same folder, then ``os.replace``).
matplotlib is imported lazily inside the drawing functions.
"""
from __future__ import annotations

import base64
import dataclasses
import json
import math
import os

import numpy as np

from common.io import json_text, write_bytes, write_text

#: how each reduced model is drawn: (colour, label, line style)
_STYLE = {
    "padded": ("tab:orange", "padded seta: the coupled seta on the 2-D level's linear junction and criterion", "-"),
    "coupled": ("black", "coupled seta: the guided beam tabulated (all couplings, large rotation)", "-"),
    "gecko": ("tab:blue", "calibrated two springs (Eq. 6-10)", "-"),
    "spring": ("tab:green", "calibrated single spring k = k_c + k_g", "--"),
    "spring_nl": ("tab:purple", "calibrated nonlinear spring (Eq. 5 fit)", ":"),
    "thesis": ("tab:red", "thesis parameters (Fig. 3.6a)", "-."),
}


def stiffness_dict(stiff, contact) -> dict:
    """The ``seta stiffness --json`` object (:meth:`fem.Stiffness.as_dict`), the same keys for ``seta calibrate``."""
    return stiff.as_dict(contact)


def summary(res, cache=None) -> dict:
    """JSON-ready summary of :class:`calibration.pipeline.Results` (the numbers of the report); ``cache`` (a
    :class:`calibration.cache.Cache`), if given, keeps the regions' comparison for the next run of the same numbers."""
    from reduced.export import model_parameters

    sc = res.scene
    doc: dict = {"scene": sc.source, "outputs": list(sc.outputs), "computed": list(res.computed),
                 "fe_calls": dict(res.fe_calls), "cache_hits": dict(res.cache_hits),
                 "cache_rejected": {k: list(v) for k, v in getattr(res, "cache_rejected", {}).items()},
                 "reused_fe_work": bool(res.cache_hits) and not res.fe_calls,
                 "seconds": {k: float(v) for k, v in res.seconds.items()}}
    if res.stiffness is not None:
        doc["stiffness"] = stiffness_dict(res.stiffness, sc.contact)
    if res.calibration is not None:
        doc["reduced"] = res.calibration.as_dict()
        doc["neglected_couplings"] = doc["reduced"]["couplings"]
    if res.fit is not None:
        doc["fit"] = {k: v for k, v in res.fit.as_dict().items() if k not in ("dtheta", "m_F")}
    if res.regions:
        doc["regions"] = {}
        for name, r in res.regions.items():
            d = {"parameters": model_parameters(r.model), "area": float(r.area), "method": r.method,
                 "closed": r.closed, "max_rotation_deg": math.degrees(r.max_rotation),
                 "max_strain": r.max_strain}
            if sc.wants("robustness"):
                d["robustness"] = float(r.robustness)
                d["robustness_center"] = [float(x) for x in r.robustness_center]
            doc["regions"][name] = d
    if "coupled" in res.models:
        doc["trusted_model"] = _trusted(res, cache)
    if getattr(res, "padded", None) is not None:
        p = res.padded
        src = p.model.seta.source
        doc["padded_seta"] = {**p.info(), "criterion": "the 2-D level's averaged measure (its influence functions)",
                              "tabulated_rays": int(p.model.table.phi.size), "table_seconds": src.get("seconds")}
    if res.regions and sc.seta is not None and res.stiffness is not None:
        # the chord of a curved seta can lengthen by straightening only up to its arc length (then it stretches
        # axially, ~1e-3): the linear k_t of Eq. 10 is a small-strain stand-in for that
        doc["straightening_limit"] = sc.seta.length / sc.seta.chord_length - 1.0
    if res.vtk_load is not None:
        doc["deformed_shapes"] = {"root_load": {"f_t": res.vtk_load[0], "f_n": res.vtk_load[1]},
                                  "tip": "guided (pad held flat)",
                                  "chord_rotation_deg": math.degrees(res.solution.chord_rotation),
                                  "steps": len(res.solution.states)}
        if "gecko" in res.models:
            e = res.models["gecko"].equilibrium(*res.vtk_load)
            doc["deformed_shapes"]["reduced_chord_rotation_deg"] = math.degrees(float(e.dtheta))
    if res.model_error is not None:
        me = res.model_error
        # (whether it came from the cache is in "cache_hits": a cached rerun writes the same model_error)
        doc["model_error"] = {"reference": me.rows[-1].name, "info": dict(me.info),
                              "rays": me.info.get("n_rays"), "same_rays": bool(me.info.get("same_rays")),
                              "reference_error": me.info.get("reference_error"),
                              "beam_error": me.info.get("beam_error"),
                              "rows": [{"model": r.name, "seconds": float(r.seconds),
                                        **{k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                                           for k, v in r.metrics.items()}} for r in me.rows]}
    doc["inputs"] = scene_inputs(sc)
    doc["version"] = _version()
    doc["warnings"] = validity_warnings(doc, res)
    doc["conclusions"] = conclusions(doc)
    return doc


def _version() -> str:
    from common.version import __version__

    return __version__


def _plain(v):
    """A scene value as JSON: numbers and tuples as they are, callables (profiles given in Python) by name."""
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    if isinstance(v, (tuple, list)):
        return [_plain(x) for x in v]
    return getattr(v, "__name__", type(v).__name__)


def scene_inputs(sc) -> dict:
    """What the run was given: the seta's geometry and material, the pad, the FE mesh and the region settings (SI)."""
    out: dict = {"source": sc.source}
    if sc.seta is not None:
        st = sc.seta
        keys = ["shape", "length", "chord_angle", "arc_angle", "section", "diameter", "depth", "height", "modulus",
                "poisson", "shear_coefficient"]
        seta = {k: _plain(getattr(st, k)) for k in keys if getattr(st, k, None) is not None}
        for k in ("chord_angle", "arc_angle"):
            if k in seta:
                seta[k + "_deg"] = math.degrees(seta.pop(k))
        if st.shape != "arc":
            seta.pop("arc_angle_deg", None)
        seta["chord_length"] = float(st.chord_length)
        out["seta"] = seta
    if sc.contact is not None:
        c = sc.contact
        out["contact"] = {"sigma_ad": c.sigma_ad, "pad_width": c.pad_width, "pad_depth": c.pad_depth,
                          "force_scale": c.force_scale}
    out["fe"] = {"order": sc.fe.order, "elements": sc.fe.elements, "fit_levels": sc.fe.fit_levels,
                 "fit_max_rotation_deg": sc.fe.fit_max_rotation_deg}
    out["region"] = {"n": sc.region_n, "f_n_min": sc.f_n_min}
    out["calibrated"] = list(sc.calibrated)
    out["outputs"] = list(sc.outputs)
    return out


#: a compliance coupling the reduced model drops is called strong beyond this (|C_ij| / sqrt(C_ii C_jj))
STRONG_COUPLING = 0.5
#: the model-error level called good enough: largest boundary distance to the reference (dimensionless load)
TRUSTED_DISTANCE = 0.05


def validity_warnings(doc: dict, res) -> list:
    """Where the calibrated reduced model is used outside what it is valid for, in words (one string each)."""
    out = []
    for source in (res.stiffness, getattr(res, "path", None), getattr(res, "solution", None)):
        out += [str(w) for w in (getattr(source, "warnings", None) or ())]
    regions = doc.get("regions", {})
    calibrated = [n for n in regions if n != "thesis"]
    lim = doc.get("straightening_limit")
    gecko = regions.get("gecko")
    if lim is not None and gecko is not None and (gecko.get("max_strain") or 0.0) > lim:
        out.append(f"chord strain on the two-spring boundary reaches {gecko['max_strain']:.3g}, beyond the "
                   f"{lim:.3g} this seta's chord can lengthen by straightening (arc length / chord - 1): the linear "
                   "k_t of Eq. 10 is used far outside its range there")
    fit = doc.get("fit", {}).get("dtheta_range_deg")
    for name in calibrated:
        r = regions[name]
        # the coupled and padded setae do not use the Eq. 5 fit (their range is the table's, which their JSON states)
        if fit and name not in ("coupled", "padded") and \
                (r.get("max_rotation_deg") or 0.0) > max(abs(fit[0]), abs(fit[1])):
            out.append(f"{name}: chord rotations reach {r['max_rotation_deg']:.3g} deg on the boundary, beyond the "
                       f"Eq. 5 fit range ({fit[0]:.3g} to {fit[1]:.3g} deg)")
        if r.get("closed") is False:
            out.append(f"{name}: the region is open (the pad never reaches its moment limit on one side): its area "
                       "is infinite and its robustness undefined")
    strong = {k: v for k, v in doc.get("neglected_couplings", {}).items() if abs(v) > STRONG_COUPLING}
    if strong:
        out.append("the two-spring model drops strong compliance couplings (the coupled seta keeps them): "
                   + ", ".join(f"{k} = {v:+.2f}" for k, v in strong.items())
                   + " (C_ij / sqrt(C_ii C_jj)); its region can be far from the FE one")
    from .model_error import row_notes

    for r in doc.get("model_error", {}).get("rows", []):
        note = row_notes(r)
        if note:
            out.append(f"model error, {r['model']}: {note}")
    return out


def region_checks(warnings: list, name: str) -> list:
    """The validity warnings of :func:`validity_warnings` that concern the region ``name`` (its own, without the
    name in front; the chord strain of the two-spring boundary for "gecko"), for that region's JSON. Its open sides
    are left out: :func:`reduced.export.region_warnings` states them, with the normal loads where."""
    out = [w[len(name) + 2:] for w in warnings if w.startswith(f"{name}: ") and "region is open" not in w]
    if name == "gecko":
        out += [w for w in warnings if w.startswith("chord strain on the two-spring boundary")]
    return out


def conclusions(doc: dict) -> dict:
    """The report's summary: the calibrated parameters, which model to trust and its measured error, warnings.

    ``trust`` names the fastest model whose largest boundary distance to the reference is within
    :data:`TRUSTED_DISTANCE` (the reference itself if none is), with the error of the calibrated two-spring model
    beside it; without a model-error study in the run it says so, and what to run."""
    out: dict = {"parameters": {}, "regions": {}, "warnings": list(doc.get("warnings", []))}
    if "reduced" in doc:
        r = doc["reduced"]
        out["parameters"] = {k: r[k] for k in ("theta0_deg", "lam", "k_c", "k_g", "eta", "k_t", "k_single") if k in r}
    for name, reg in doc.get("regions", {}).items():
        out["regions"][name] = {"area": reg["area"], "robustness": reg.get("robustness"), "closed": reg.get("closed"),
                                "model": reg["parameters"].get("model")}
    me = doc.get("model_error")
    if me:
        rows = me["rows"][:-1]
        ok = sorted((r for r in rows if r["max_distance"] <= TRUSTED_DISTANCE), key=lambda r: r["seconds"])
        ref = me["rows"][-1]
        best = ok[0] if ok else ref
        reduced = next((r for r in rows if r["model"] == "two-spring + extension"), None)
        out["trust"] = {"model": best["model"], "reference": me["reference"], "seconds": best["seconds"],
                        "iou": best.get("iou"), "max_distance": best.get("max_distance"),
                        "criterion": f"fastest with largest boundary distance <= {TRUSTED_DISTANCE} to the reference"}
        if reduced is not None:
            out["reduced_model_error"] = {k: reduced[k] for k in ("iou", "max_distance", "area_ratio", "seconds")}
    else:
        out["trust"] = None
    if me:
        out["fe_distance"] = fe_distance(me)
        out["most_accurate"] = most_accurate(out["fe_distance"])
    calibrated = (doc.get("inputs") or {}).get("calibrated")
    regions = {k: v for k, v in doc.get("regions", {}).items() if calibrated is None or k in calibrated}
    out["main_region"] = main_region(regions, out.get("fe_distance"))
    if doc.get("trusted_model"):  # the calibrated model the run itself certified (the coupled seta)
        out["trusted_model"] = doc["trusted_model"]
    return out


def fe_distance(me: dict) -> dict:
    """How far each model is from the FE levels (summary.json ``conclusions.fe_distance``): per model its IoU and
    largest boundary distance against the 2-D reference and (where computed) the 1-D beam + pad, each with the
    error bar of that level, its wall time, and the rays every level was compared on."""
    ref_err, beam_err = me.get("reference_error") or {}, me.get("beam_error") or {}
    out = {"rays": me.get("rays"), "same_rays": me.get("same_rays"), "reference": me["reference"],
           "reference_error": ref_err or None, "beam_error": beam_err or None, "models": {}}
    for r in me["rows"]:
        d = {"seconds": r["seconds"], "iou": r.get("iou"), "iou_error": ref_err.get("iou"),
             "max_distance": r.get("max_distance"), "max_distance_error": ref_err.get("max_distance")}
        if "iou_beam" in r:
            d.update(iou_beam=r["iou_beam"], iou_beam_error=beam_err.get("iou"),
                     max_distance_beam=r["max_distance_beam"], max_distance_beam_error=beam_err.get("max_distance"))
        out["models"][r["model"]] = d
    return out


#: the model-error study's name of each calibrated model of a scene (``[models] calibrated``) it compares
ROW_NAMES = {"padded": "padded seta", "coupled": "coupled seta", "gecko": "two-spring + extension"}

#: the calibrated models by their accuracy against the 2-D contact-stress level as measured on the tapered default
#: seta (`seta run`, 48 rays: padded 0.986 ± 0.018, coupled on the beam's criterion 0.18, two springs 0.17): the main
#: region of a run that does not measure it
ACCURACY_ORDER = ("padded", "coupled", "gecko", "spring_nl", "spring")


def _fe_levels(fd: dict) -> list:
    """``[(level name, IoU key, error key)]`` of the FE levels a model-error study compared with."""
    levels = []
    if any("iou_beam" in d for d in fd["models"].values()):
        levels.append(("1-D beam + pad", "iou_beam", "iou_beam_error"))
    return levels + [(fd["reference"], "iou", "iou_error")]


def _is_fe_level(name: str) -> bool:
    return name == "1-D beam + pad" or name.startswith("2-D ")


def most_accurate(fd: dict) -> dict:
    """Per FE level, the reduced model closest to it (largest IoU) in :func:`fe_distance`'s table: ``{level:
    {"model", "iou", "iou_error", "rays"}}``; the error bar is the level's own."""
    out = {}
    for level, key, err in _fe_levels(fd):
        rows = [(name, d) for name, d in fd["models"].items() if not _is_fe_level(name) and d.get(key) is not None]
        if rows:
            name, d = max(rows, key=lambda x: x[1][key])
            out[level] = {"model": name, "iou": d[key], "iou_error": d.get(err), "rays": fd.get("rays")}
    return out


def main_region(regions: dict, fd: dict | None) -> dict | None:
    """The run's main region: of the calibrated regions it wrote, the one whose model is closest to the finest FE
    level (the 2-D reference) as measured in this run; without that measurement, the first of
    :data:`ACCURACY_ORDER` (the order measured on the default seta). ``None`` if the run wrote no calibrated region."""
    names = [n for n in regions if n != "thesis"]
    if not names:
        return None
    measured = {}
    if fd:
        for name in names:
            d = fd["models"].get(ROW_NAMES.get(name, ""))
            if d is not None and d.get("iou") is not None:
                measured[name] = d
    if measured:
        name = max(measured, key=lambda n: measured[n]["iou"])
        d = measured[name]
        return {"model": name, "file": f"region_{name}.csv", "basis": "measured in this run",
                "against": fd["reference"], "iou": d["iou"], "iou_error": d.get("iou_error"), "rays": fd.get("rays")}
    name = min(names, key=lambda n: ACCURACY_ORDER.index(n) if n in ACCURACY_ORDER else len(ACCURACY_ORDER))
    return {"model": name, "file": f"region_{name}.csv",
            "basis": "not measured in this run: the first of " + ", ".join(ACCURACY_ORDER) + " (their order "
                     "against the 2-D level on the default seta, docs/detachment.md §6.2) that the run calibrated"}


def model_error_figure(me, path: str) -> str:
    """The hierarchy's regions overlaid (left) and each model's boundary error against its wall time (right)."""
    from reduced.figures.draw import new_axes, region_axes, save

    fig, ax = new_axes(f"Adhesion regions over the model hierarchy (reference: {me.rows[-1].name})")
    fig.set_layout_engine("none")  # two axes placed by hand
    fig.set_size_inches(12.0, 5.0)
    ax.set_position([0.07, 0.12, 0.40, 0.78])
    ax2 = fig.add_axes([0.57, 0.12, 0.40, 0.78])
    lo_t = min(float(np.min(r.polygon[:, 0])) for r in me.rows)
    hi_t = max(float(np.max(r.polygon[:, 0])) for r in me.rows)
    region_axes(ax, (lo_t - 0.05, hi_t + 0.05), (me.info.get("f_n_min", -0.5), 1.05))
    for k, r in enumerate(me.rows):
        closed = np.vstack([r.polygon, r.polygon[:1]])
        ax.plot(closed[:, 0], closed[:, 1], color=f"C{k % 10}", lw=2.4 if k == len(me.rows) - 1 else 1.2,
                label=r.name)
    ax.legend(fontsize=7, loc="lower right")
    for k, r in enumerate(me.rows[:-1]):  # the colours of the left panel's legend
        ax2.loglog(max(r.seconds, 1e-5), max(r.metrics["max_distance"], 1e-6), "o", ms=7, color=f"C{k % 10}",
                   label=r.name)
    ax2.legend(fontsize=7, loc="best")
    ax2.set_xlabel("wall time (s)")
    ax2.set_ylabel("largest boundary distance to the reference (dimensionless load)")
    ax2.grid(True, which="both", alpha=0.3)
    return save(fig, path)


def stiffness_csv(stiff, contact) -> str:
    """The stiffness table: name, value, unit, dimensionless value (docs/model.md scales); every value a plain
    float (``repr`` of a Python float: exact, and the same text whether the stiffness came from the cache)."""
    d = stiff.dimensionless(contact)
    rows = ["name,value,unit,dimensionless"]
    for name, unit, dn in (("K_f", "N m/rad", "k_f"), ("K_m", "N m/rad", "k_m"), ("K_c", "N m/rad", "k_c"),
                           ("K_g", "N m/rad", "k_g"), ("K_t", "N/m", "k_t")):
        rows.append(f"{name},{float(getattr(stiff, name))!r},{unit},{float(d[dn])!r}")
    for name in ("beta_f", "beta_m", "eta"):
        v = float(getattr(stiff, name))
        rows.append(f"{name},{v!r},-,{v!r}")
    rows.append(f"lam,{float(d['lam'])!r},-,{float(d['lam'])!r}")
    rows.append(f"theta0,{float(stiff.theta0)!r},rad,{float(stiff.theta0)!r}")
    rows.append(f"theta0_deg,{math.degrees(stiff.theta0)!r},deg,{math.degrees(stiff.theta0)!r}")
    for k, v in stiff.couplings.items():
        rows.append(f"coupling_{k},{float(v)!r},-,{float(v)!r}")
    return "\n".join(rows) + "\n"


def _region_limits(regions) -> tuple:
    pts = np.vstack([r.polygon() for r in regions.values() if r.polygon().size])
    lo, hi = float(pts[:, 0].min()), float(pts[:, 0].max())
    pad = 0.08 * (hi - lo)
    return (min(lo - pad, -0.1), hi + pad), (float(pts[:, 1].min()) - 0.05, 1.05)


def regions_figure(res, path: str) -> str:
    """The calibrated regions beside the thesis-parameter one, in one PNG."""
    from reduced.figures.draw import region_figure

    rows = [(r, *_STYLE.get(name, (f"C{k % 10}", name, "-"))) for k, (name, r) in enumerate(res.regions.items())]
    rows = [(r, c, f"{lab} (area {r.area:.3g})", ls) for r, c, lab, ls in rows]
    xlim, ylim = _region_limits(res.regions)
    return region_figure(rows, f"Adhesion regions: {res.scene.source}", path, xlim, ylim)


def fit_figure(fit, path: str) -> str:
    """FE guided-tip moment–rotation curve, the Eq. 5 fit and the best linear spring."""
    from reduced.figures.draw import new_axes, save

    fig, ax = new_axes(f"Eq. 5 fit: k1 = {fit.k1:.4g}, k2 = {fit.k2:.4g}, k3 = {fit.k3:.4g} "
                       f"(rms error {fit.rms_error:.2%})")
    th = np.linspace(fit.dtheta.min(), fit.dtheta.max(), 200)
    ax.plot(np.degrees(fit.dtheta), fit.m_F, "ko", ms=4, label="FE, guided tip (large deflection)")
    ax.plot(np.degrees(th), fit.moment(th), "-", color="tab:purple", label="Eq. 5 fit")
    ax.plot(np.degrees(th), fit.k_linear * th, "--", color="tab:green",
            label=f"linear k = {fit.k_linear:.4g} (rms error {fit.linear_rms_error:.2%})")
    ax.set_xlabel(r"chord rotation $\Delta\theta$ (deg, positive: the seta rises)")
    ax.set_ylabel(r"$m_F = M_F / (L_0 \sigma_{ad} w b)$")
    ax.legend(fontsize=8)
    return save(fig, path)


def shapes_figure(solution, path: str) -> str:
    """Deformed centrelines of every load step (matplotlib; the .pvd holds the full fields)."""
    from reduced.figures.draw import new_axes, save

    fig, ax = new_axes("Deformed shapes, pad held flat at the origin, shear pull to detachment (blue: unloaded)")
    n = len(solution.states)
    for i, st in enumerate(solution.states):
        # the FE model clamps the root; drawn with the tip (the last node) at the origin, as on the surface
        x, y = st.position[0] - st.position[0, -1], st.position[1] - st.position[1, -1]
        ax.plot(x * 1e6, y * 1e6, color=(i / max(n - 1, 1), 0.2, 1 - i / max(n - 1, 1)), lw=1.2)
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (um, along the surface)")
    ax.set_ylabel("y (um, normal)")
    return save(fig, path)


def vtk_files(solution, scene, root_load) -> dict:
    """The ParaView series of the deformed shapes (:func:`fem.vtk.write_series`, physical frame) as ``{relative
    path: bytes}``: written once into a temporary folder and read back, so that the pipeline can cache them with the
    FE result they show (a cached run writes the same bytes without importing pyvista)."""
    import tempfile

    from fem.vtk import write_series

    with tempfile.TemporaryDirectory(prefix="seta-vtk-") as tmp:
        write_series(solution.states, scene.seta, tmp, pad_width=scene.contact.pad_width, root_load=root_load)
        out = {}
        for folder, _, names in os.walk(tmp):
            for name in sorted(names):
                path = os.path.join(folder, name)
                with open(path, "rb") as fh:
                    out[os.path.relpath(path, tmp)] = fh.read()
    return dict(sorted(out.items()))


def _npz_bytes(**arrays) -> bytes:
    import io

    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


#: what a run records about itself (not what it computed): left out of the key of its cached figures
_BOOKKEEPING = ("run_id", "seconds", "fe_calls", "cache_hits", "cache_rejected", "reused_fe_work", "files")


def _figure(cache, key_doc, name: str, draw, path: str) -> str:
    """``draw(path)`` (a PNG written at ``path``), or the bytes a run with the same numbers drew, through ``cache``.

    The figures are the deterministic drawing of the run's results, so they are keyed by everything they show
    and how they are drawn: the summary's numbers (``key_doc``, the run's bookkeeping left out; the model error's
    wall times are in it), the scene, the sources of the project's packages and the matplotlib version
    (:func:`render_version`). A second run of the same scene then writes the same PNG bytes without drawing."""
    import base64

    from .cache import cached

    if cache is None or key_doc is None:
        return draw(path)

    def compute():
        draw(path)
        with open(path, "rb") as fh:
            return fh.read()

    def decode(doc):
        data = base64.b64decode(str(doc["png"]).encode("ascii"), validate=True)
        if not data.startswith(b"\x89PNG\r\n\x1a\n"):
            raise ValueError("png: expected PNG bytes")
        return data

    data = cached(cache, "figure", bytes, compute, decode=decode,
                  encode=lambda b: {"png": base64.b64encode(b).decode("ascii")}, name=name, numbers=key_doc,
                  render=render_version())
    if not os.path.exists(path):
        write_bytes(path, data)
    return path


def render_version() -> str:
    """The digest of the sources that draw the outputs (the ``calibration``, ``reduced`` and ``common`` packages) and
    the matplotlib version: a key part of the cached figures."""
    import hashlib
    from importlib.metadata import version
    from pathlib import Path

    if _RENDER:
        return _RENDER[0]
    h = hashlib.sha256()
    here = Path(__file__).parent
    for root in (here, here.parent / "reduced", here.parent / "common"):
        for f in sorted(root.rglob("*.py")):
            h.update(str(f.relative_to(root.parent)).encode())
            h.update(f.read_bytes())
    _RENDER.append(f"matplotlib {version('matplotlib')}+src.{h.hexdigest()[:16]}")
    return _RENDER[0]


_RENDER: list = []


def write_outputs(res, out_dir, run_id: str | None = None, cache=None) -> dict:
    """Write every file the scene asked for into ``out_dir``; returns ``{label: path}``. ``run_id`` (the
    manifest's, :mod:`calibration.runfolder`) goes into ``summary.json``; ``cache`` (a
    :class:`calibration.cache.Cache`), if given, keeps the PNGs drawn for the next run of the same numbers."""
    from reduced.export import region_csv, region_json
    from reduced.figures.draw import energy_figure

    from .cache import cache_key

    sc = res.scene
    os.makedirs(out_dir, exist_ok=True)
    p = lambda name: os.path.join(str(out_dir), name)  # noqa: E731
    files: dict = {}
    base = summary(res, cache)  # the numbers of the report (the run id and the files are added at the end)
    key_doc = None
    if cache is not None and cache_key("scene", scene=sc) is not None:  # a scene with Python callables: not keyed
        key_doc = {"summary": json.loads(json_text({k: v for k, v in base.items() if k not in _BOOKKEEPING})),
                   "scene": cache_key("scene", scene=sc)}
    fig = lambda name, draw: _figure(cache, key_doc, name, draw, p(name))  # noqa: E731
    if sc.wants("stiffness") and res.stiffness is not None:
        files["stiffness_json"] = write_text(p("stiffness.json"), json_text(stiffness_dict(res.stiffness, sc.contact)))
        files["stiffness_table"] = write_text(p("stiffness.csv"), stiffness_csv(res.stiffness, sc.contact))
    if sc.wants("fit") and res.fit is not None:
        files["fit_json"] = write_text(p("fit.json"), json_text(res.fit.as_dict(), indent=1))
        files["fit_figure"] = fig("fit.png", lambda path: fit_figure(res.fit, path))
    show = {k: r for k, r in res.regions.items() if (k == "thesis" and sc.wants("thesis_region"))
            or (k in sc.calibrated and sc.wants("region"))}
    checks = base["warnings"]  # the report's validity checks, each region's in its JSON
    for name, r in show.items():
        files[f"region_{name}_csv"] = write_text(p(f"region_{name}.csv"), region_csv(r))
        files[f"region_{name}_json"] = write_text(p(f"region_{name}.json"), region_json(
            r, with_robustness=sc.wants("robustness"), warnings=region_checks(checks, name)))
    if "coupled" in res.models:  # the calibrated coupled seta itself: reduced.CoupledSeta.from_dict(json.load(f))
        # one line: its table is large, and an indented document costs the pure-Python JSON encoder (0.1 s a run)
        files["coupled_seta"] = write_text(p("coupled_seta.json"), json_text(res.models["coupled"].as_dict(),
                                                                             indent=None) + "\n")
    if "padded" in res.models:  # the padded seta itself: calibration.padded_codec.from_dict(json.load(f))
        from .padded_codec import as_dict

        files["padded_seta"] = write_text(p("padded_seta.json"), json_text(as_dict(res.models["padded"]),
                                                                           indent=None) + "\n")
    if show:
        files["regions_figure"] = fig("regions.png", lambda path: regions_figure(dataclasses.replace(res, regions=show),
                                                                                  path))
    if sc.wants("robustness") and res.regions:
        rob = {k: {"robustness": float(r.robustness), "center": [float(x) for x in r.robustness_center]}
               for k, r in show.items()}
        files["robustness"] = write_text(p("robustness.json"), json_text(rob))
    if res.energy is not None:
        e = res.energy
        files["energy_figure"] = fig("energy.png", lambda path: energy_figure(
            e, res.regions["gecko"], "Stored energy, calibrated two-spring seta (dashed: constant u_t red, u_n blue)",
            path))
        files["energy_data"] = write_bytes(p("energy.npz"), _npz_bytes(
            f_t=e.f_t, f_n=e.f_n, energy=e.energy, stuck=e.stuck, u_t=e.u_t, u_n=e.u_n, dtheta=e.dtheta))
    if res.solution is not None:
        series = res.vtk_files if res.vtk_files is not None else vtk_files(res.solution, sc, res.vtk_load)
        for rel, data in series.items():
            write_bytes(p(os.path.join("vtk", rel)), data)
        files["vtk_series"] = p(os.path.join("vtk", next(r for r in series if r.endswith(".pvd"))))
        files["shapes_figure"] = fig("shapes.png", lambda path: shapes_figure(res.solution, path))
    if res.model_error is not None:
        from .model_error import markdown_table

        files["model_error_table"] = write_text(p("model_error.md"), markdown_table(res.model_error.rows,
                                                                                     res.model_error.info) + "\n")
        files["model_error_figure"] = fig("model_error.png", lambda path: model_error_figure(res.model_error, path))
    doc = base
    if run_id is not None:
        doc["run_id"] = run_id
    doc["files"] = {k: os.path.relpath(v, str(out_dir)) for k, v in files.items()}
    if sc.wants("report"):
        files["report_md"] = write_text(p("report.md"), report_markdown(doc, embed=False, out_dir=str(out_dir)))
        files["report_html"] = write_text(p("report.html"), report_html(doc, str(out_dir)))
        doc["files"]["report_md"], doc["files"]["report_html"] = "report.md", "report.html"
    files["summary"] = write_text(p("summary.json"), json_text(doc))
    return files


def _fmt(v, spec=".4g") -> str:
    return "-" if v is None else format(v, spec)


def _par(v) -> str:
    if isinstance(v, float):
        return _g(v)
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(_par(x) for x in v) + ")"
    return "inf" if v is None else str(v)


def _trusted(res, cache=None) -> dict:
    """Which calibrated model to trust and how far it is from the 1-D beam + pad it reduces, from its held-out
    rays (every coupled calibration measures this; the two springs are set beside it where the main job has them)."""
    m = res.models["coupled"]
    err = m.table.error
    out = {"model": "coupled", "held_out_rays": err["held_out_rays"], "tabulated_rays": int(m.table.phi.size),
           "criterion_error": err["criterion"], "boundary_error": err["boundary"],
           "displacement_error_L0": err["u_where_released"], "unresolved_deg": list(err["unresolved_deg"]),
           "unresolved_boundary_error": err.get("unresolved_boundary", 0.0), "calibration_s": m.source["seconds"]}
    if "gecko" in res.regions and "coupled" in res.regions:
        from reduced.metrics import reduced_polygon

        from .derived import compared

        c = compared(reduced_polygon(res.regions["gecko"]), reduced_polygon(res.regions["coupled"]),
                     max(res.scene.f_n_min, -0.5), cache)
        out["two_springs_against_coupled"] = {"iou": c["iou"], "area_ratio": c["area_ratio"],
                                              "max_distance": c["max_distance"]}
    return out


def _trusted_lines(t: dict, padded: bool = False) -> list:
    # with the padded seta in the run, the coupled seta is the one to trust against the 1-D level (the main region
    # is the padded seta's, closer to the 2-D level: the main-region line says so)
    what = ("The coupled seta: the model to trust against the 1-D beam + rigid pad it reduces" if padded
            else "Which model to trust: the coupled seta")
    lines = [f"- **{what}** (the guided beam's own response, tabulated on "
             f"{t['tabulated_rays']} load rays of "
             f"the FE beam, {t['calibration_s']:.1f} s, cached): "
             f"on {t['held_out_rays']} held-out beam rays its pad criterion is within {t['criterion_error']:.2g} and "
             f"its boundary within {t['boundary_error']:.1%} of the 1-D beam + rigid pad"
             f" (root displacement within {t['displacement_error_L0']:.2g} L0 where the pad lets go)."]
    if t["unresolved_deg"]:
        lines[-1] += (f" {len(t['unresolved_deg'])} held-out rays between {min(t['unresolved_deg']):.0f} and "
                      f"{max(t['unresolved_deg']):.0f} deg are not resolved at 1 deg spacing (boundary within "
                      f"{t['unresolved_boundary_error']:.1%}).")
    if "two_springs_against_coupled" in t:
        g = t["two_springs_against_coupled"]
        lines += [f"- **The thesis's two-spring model** calibrated from the same beam: IoU {g['iou']:.2f} against the "
                  f"coupled seta (area ratio {g['area_ratio']:.2f}, largest boundary distance {g['max_distance']:.2f})."]
    return lines


def report_markdown(doc: dict, *, embed: bool = False, out_dir: str = ".") -> str:
    """One-page Markdown report from :func:`summary` (figures linked, or embedded as data URIs)."""
    def img(key, alt):
        rel = doc["files"].get(key)
        if rel is None:
            return ""
        if embed:
            with open(os.path.join(out_dir, rel), "rb") as fh:
                src = "data:image/png;base64," + base64.b64encode(fh.read()).decode()
        else:
            src = rel
        return f"![{alt}]({src})\n"

    L = [f"# Seta calibration report: {doc['scene']}", "", *summary_markdown(doc), *inputs_markdown(doc)]
    if "stiffness" in doc:
        s, d = doc["stiffness"], doc["stiffness"]["dimensionless"]
        L += ["## FE stiffnesses (root clamped, chord frame; curved Reissner beam, "
              f"P{s['order']} x {s['n_elements']} elements)", "",
              "| quantity | value | unit | dimensionless |", "|---|---|---|---|"]
        for n, u, dn in (("K_f", "N m/rad", "k_f"), ("K_m", "N m/rad", "k_m"), ("K_c", "N m/rad", "k_c"),
                         ("K_g", "N m/rad", "k_g"), ("K_t", "N/m", "k_t")):
            L.append(f"| {n} | {s[n]:.6e} | {u} | {d[dn]:.6g} |")
        L += [f"| beta_f | {s['beta_f']:.6g} | - | |", f"| beta_m | {s['beta_m']:.6g} | - | |",
              f"| eta = k_c/k_g | {s['eta']:.6g} | - | |", f"| lam = L0/w | | | {d['lam']:.6g} |",
              f"| theta0 | | deg | {d['theta0_deg']:.6g} |", "",
              f"Chord length L0 = {s['chord_length'] * 1e6:.5g} um. Guided-tip direct check: K_c = {s['K_c_direct']:.6e}, "
              f"K_g = {s['K_g_direct']:.6e} N m/rad. Maxwell-Betti symmetry error {s['symmetry_error']:.1e}.", ""]
    if "neglected_couplings" in doc:
        L += ["Compliance couplings the reduced model neglects (C_ij / sqrt(C_ii C_jj)): "
              + ", ".join(f"{k} = {v:+.3f}" for k, v in doc["neglected_couplings"].items()) + ".", ""]
    if "fit" in doc:
        f = doc["fit"]
        L += ["## Nonlinear spring (Eq. 5) fitted to the FE large-deflection curve", "",
              f"k1 = {f['k1']:.5g}, k2 = {f['k2']:.5g}, k3 = {f['k3']:.5g} over dtheta in "
              f"[{f['dtheta_range_deg'][0]:.3g}, {f['dtheta_range_deg'][1]:.3g}] deg; fit error (moment, relative "
              f"to max |m_F|): rms {f['rms_error']:.2%}, max {f['max_error']:.2%}; best linear spring "
              f"k = {f['k_linear']:.5g}, rms {f['linear_rms_error']:.2%}.", "", img("fit_figure", "Eq. 5 fit")]
    if "regions" in doc:
        L += ["## Adhesion regions", "", "| model | parameters | area | robustness | max rotation (deg) | max chord strain |",
              "|---|---|---|---|---|---|"]
        for name, r in doc["regions"].items():
            # scalars and small tuples only: a model's nested metadata (e.g. how a table was built) is in summary.json
            par = ", ".join(f"{k} = {_par(v)}" for k, v in r["parameters"].items()
                            if k not in ("model", "theta0") and not isinstance(v, dict))
            L.append(f"| {name} ({r['parameters']['model']}) | {par} | {_g(r['area'])} | "
                     f"{_g(r.get('robustness'))} | {_g(r.get('max_rotation_deg'), 3)} | "
                     f"{_g(r.get('max_strain'), 3)} |")
        L += ["", "Validity: see the summary's warnings. Loads in units of sigma_ad w b; f_t > 0 pulls the root toward the gecko, f_n > 0 off the surface; "
              "stuck iff f_n + 6 lam |m_c| <= 1 (thesis Eq. 2-3). Robustness: radius of the largest circle inside "
              "the f_n >= 0 part (Fig. 3.2b).", ""]
        ps = doc.get("padded_seta")
        if ps and "padded" in doc["regions"]:
            L += [f"The padded seta lets go by the 2-D level's own criterion instead (the traction under the pad "
                  f"averaged over w/20, from that level's influence functions of the junction loads): its junction is "
                  f"the 2-D model's linear response on the mesh {' x '.join(map(str, ps['mesh'][:2]))} + "
                  f"{ps['mesh'][2]} (rho = {ps['rho']:.4g}), and its coupled seta is tabulated on "
                  f"{ps['tabulated_rays']} rays of the beam (P3 x {ps['elements']}) whose guided tip turns on the "
                  f"junction as a rotational spring, k = {ps['junction']['stiffness']:.4g} N m/rad = L0 sigma_ad w b / (c_r - S_aa) "
                  f"with the junction's c_r = {ps['junction']['rotational_compliance']:.6g} and the beam's own S_aa = "
                  f"{ps['junction']['beam_compliance']:.6g} (rad per unit moment L0 sigma_ad w b) "
                  f"(docs/detachment.md §6.2; built in {ps['seconds']:.1f} s, cached).", ""]
        L += [img("regions_figure", "adhesion regions")]
    if "energy_figure" in doc["files"]:
        L += ["## Energy map (calibrated two-spring seta, Fig. 3.7 style)", "", img("energy_figure", "energy map")]
    if "deformed_shapes" in doc:
        v = doc["deformed_shapes"]
        L += ["## Deformed shapes", "",
              f"Guided tip (pad held flat), root load (f_t, f_n) = ({v['root_load']['f_t']:.4g}, "
              f"{v['root_load']['f_n']:.4g}) — the calibrated region's f_n = 0 edge — in {v['steps']} steps: FE chord "
              f"rotation {v['chord_rotation_deg']:.3g} deg (reduced two-spring model: "
              f"{_fmt(v.get('reduced_chord_rotation_deg'), '.3g')} deg). ParaView series: "
              f"`{doc['files'].get('vtk_series', '-')}`"
              + (" — open it with File > Load State on `" + doc["files"]["vtk_series"][:-4] + "_state.py` (the seta "
                 "on its surface, pad at the origin, warped by `displacement_um`, coloured by its bending moment in "
                 "uN um; docs/paraview.md)" if "vtk_series" in doc["files"] else "")
              + ".", "", img("shapes_figure", "deformed shapes")]
    if "model_error" in doc:
        m = doc["model_error"]
        L += ["## How wrong the reduced model is: error against run time", "",
              f"Each model's adhesion region against the reference ({m['reference']}) and against the 1-D beam + pad: "
              "area ratio, intersection over union and the largest distance between the boundaries (loads in units "
              "of sigma_ad w b), and the wall time it took (where the run reused the study from the cache — see "
              "\"Run\" — the times of the run that computed it).", "",
              _model_error_table(m), "", img("model_error_figure", "model error against run time")]
    L += ["## Run", "", f"seta {doc.get('version', '?')}. Steps computed: {', '.join(doc['computed'])}. "
          f"FE computations run: {_counts(doc['fe_calls'])}; reused from the cache: {_counts(doc['cache_hits'])}. "
          "Wall time per step: " + ", ".join(f"{k} {v:.2g} s" for k, v in doc.get("seconds", {}).items()) + ".", ""]
    return "\n".join(L)


def _model_error_table(m: dict) -> str:
    """The summary's model-error rows as :func:`calibration.model_error.markdown_table` draws them."""
    from .model_error import HierarchyRow, markdown_table

    rows = [HierarchyRow(r["model"], np.zeros((0, 2)), r["seconds"],
                         {k: (math.nan if v is None else v) for k, v in r.items() if k not in ("model", "seconds")})
            for r in m["rows"]]
    return markdown_table(rows, m.get("info") or {})


def _counts(d: dict) -> str:
    """``{"stiffness": 1, "solve": 2}`` -> ``'stiffness 1, solve 2'`` (``'none'`` if empty)."""
    return ", ".join(f"{k} {v}" for k, v in d.items()) if d else "none"


def _g(v, digits: int = 4) -> str:
    """A number for the report: ``digits`` significant figures; inf, NaN and missing said in words."""
    if v is None:
        return "-"
    v = float(v)
    if math.isnan(v):
        return "undefined"
    if math.isinf(v):
        return "infinite" if v > 0 else "-infinite"
    return f"{v:.{digits}g}"


def summary_markdown(doc: dict) -> list:
    """The summary at the top of the report: parameters, which model to trust and its error, warnings."""
    c = doc.get("conclusions") or {}
    L = ["## Summary", ""]
    p = c.get("parameters")
    if p:
        L.append(f"- **Calibrated two-spring model** (Eq. 6-10): theta0 = {_g(p.get('theta0_deg'))} deg, "
                 f"lam = {_g(p.get('lam'))}, k_c = {_g(p.get('k_c'))}, k_g = {_g(p.get('k_g'))}, "
                 f"eta = k_c/k_g = {_g(p.get('eta'))}, k_t = {_g(p.get('k_t'))}; single-spring equivalent "
                 f"k = {_g(p.get('k_single'))}.")
    regs = c.get("regions", {})
    if regs:
        parts = []
        for name, r in regs.items():
            rob = f", robustness {_g(r['robustness'])}" if r.get("robustness") is not None else ""
            parts.append(f"{name} ({r.get('model')}): area {_g(r['area'])}{rob}" + ("" if r.get("closed", True)
                                                                                   else " (open)"))
        L.append("- **Adhesion regions**: " + "; ".join(parts) + ".")
    if doc.get("trusted_model"):
        L += _trusted_lines(doc["trusted_model"], padded="padded" in doc.get("regions", {}))
    fd = c.get("fe_distance")
    if fd:
        L += _fe_distance_lines(fd)
    mr = c.get("main_region")
    if mr:
        L.append(_main_region_line(mr, regs))
    t = c.get("trust")
    if t:
        # beside the calibrated model the run certified (the coupled seta), this is the fastest FE-level answer
        what = (f"Fastest level within {TRUSTED_DISTANCE} of {t['reference']}" if doc.get("trusted_model")
                else "Model to trust")
        L.append(f"- **{what}**: {t['model']} — largest boundary distance {_g(t['max_distance'], 3)} "
                 f"(IoU {_g(t['iou'], 3)}) against {t['reference']}, in {_g(t['seconds'], 3)} s "
                 f"({t['criterion']}).")
        e = c.get("reduced_model_error")
        if e:
            L.append(f"- **Error of the calibrated reduced model** (two-spring + extension) against {t['reference']}: "
                     f"IoU {_g(e['iou'], 3)}, largest boundary distance {_g(e['max_distance'], 3)}, area ratio "
                     f"{_g(e['area_ratio'], 3)} (in {_g(e['seconds'], 2)} s).")
    elif "model_error" not in doc.get("outputs", []) and not doc.get("trusted_model"):
        L.append("- **Model to trust**: not measured in this run. The reduced model's error against the FE levels "
                 "(1-D beam + pad, 2-D contact model) is the output \"model_error\" of `[outputs] wanted`; "
                 "docs/detachment.md has it for the default geometry, where it is large.")
    w = c.get("warnings") or []
    if w:
        L.append(f"- **Validity warnings** ({len(w)}):")
        L += [f"  - {x}" for x in w]
    else:
        L.append("- **Validity warnings**: none.")
    return L + [""]


def _main_region_line(mr: dict, regions: dict) -> str:
    """Which region the run uses as its main one and why, with the thesis's two springs beside it."""
    text = f"- **Main region of this run: {mr['model']}** (`{mr['file']}`): "
    if "iou" in mr:
        text += (f"the calibrated model closest to {mr['against']} in this run, IoU {_iou(mr['iou'], mr.get('iou_error'))}"
                 f" on {mr['rays']} rays")
    else:
        text += mr["basis"]
    others = [n for n in ("gecko", "thesis") if n in regions and n != mr["model"]]
    if others:
        text += "; beside it " + " and ".join({"gecko": "the calibrated two springs (`region_gecko.csv`)",
                                               "thesis": "the thesis-parameter region (`region_thesis.csv`)"}[n]
                                              for n in others)
    return text + "."


def _iou(v, err) -> str:
    return "-" if v is None else (f"{v:.3f}" + (f" ± {err:.2g}" if err is not None else ""))


def _fe_distance_lines(fd: dict) -> list:
    """The headline: how far each model is from the FE levels, with the rays and every IoU's error bar."""
    ref, beam = fd["reference"], fd.get("beam_error")
    rays = f"{fd['rays']} load rays" + (", the same for every level" if fd.get("same_rays") else "")
    head = (f"- **How far each model is from the FE levels** ({rays}; IoU of the adhesion regions, 1 = the same; "
            f"each error bar is the level's own discretisation error, estimated from its coarser mesh):")
    lines = [head]
    for name, d in fd["models"].items():
        parts = []
        if "iou_beam" in d:
            parts.append("the 1-D beam + pad itself" if name == "1-D beam + pad" else
                         f"{_iou(d['iou_beam'], d.get('iou_beam_error'))} against the 1-D beam + pad")
        parts.append(f"the reference {ref} itself" if name == ref else
                     f"{_iou(d['iou'], d.get('iou_error'))} against {ref}")
        lines.append(f"  - {name}: " + ", ".join(parts) + f" ({_g(d['seconds'], 2)} s)")
    best = most_accurate(fd)
    if best:
        lines.append("  - **Most accurate reduced model**: " + "; ".join(
            f"against {level}: the {b['model']} (IoU {_iou(b['iou'], b.get('iou_error'))})" for level, b in best.items())
            + ".")
    if beam and "1-D beam + pad" in fd["models"] and ref in fd["models"]:
        b = fd["models"]["1-D beam + pad"]
        lines.append(f"  - The two FE levels differ by IoU {_iou(b['iou'], b.get('iou_error'))}: the rigid pad of the "
                     "1-D level against the 2-D level's thin pad on its compliant interface (the contact law, "
                     "docs/detachment.md §6.1), not the beam reduction; which of the two holds for a real seta "
                     "depends on the pad's assumed thickness and interface stiffness.")
    return lines


#: how the report shows the seta's SI inputs: (scale, unit)
_INPUT_UNITS = {"length": (1e6, "um"), "chord_length": (1e6, "um"), "diameter": (1e6, "um"), "depth": (1e6, "um"),
                "height": (1e6, "um"), "modulus": (1e-9, "GPa"), "chord_angle_deg": (1.0, "deg"),
                "arc_angle_deg": (1.0, "deg")}


def _input_item(key: str, v) -> str:
    scale, unit = _INPUT_UNITS.get(key, (1.0, ""))
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        v = float(v) * scale
    elif isinstance(v, list) and all(isinstance(x, (int, float)) for x in v):
        v = [float(x) * scale for x in v]
    text = f"{key.removesuffix('_deg')} = {_par(v)}" + (f" {unit}" if unit else "")
    return text.replace(" = (", " = (root, tip) (") if isinstance(v, list) and len(v) == 2 else text


def inputs_markdown(doc: dict) -> list:
    """The inputs of the run, echoed (SI units as in the scene; angles in degrees)."""
    inp = doc.get("inputs") or {}
    L = ["## Inputs", ""]
    if "seta" in inp:
        L.append("- seta: " + ", ".join(_input_item(k, v) for k, v in inp["seta"].items()))
    if "contact" in inp:
        c = inp["contact"]
        L.append(f"- contact: sigma_ad = {_g(c['sigma_ad'])} Pa, pad width w = {_g(c['pad_width'])} m, "
                 f"depth b = {_g(c['pad_depth'])} m (sigma_ad w b = {_g(c['force_scale'] * 1e6)} uN)")
    if "fe" in inp:
        f = inp["fe"]
        L.append(f"- FE beam: P{f['order']} x {f['elements'] if f['elements'] is not None else 'default'} elements; "
                 f"Eq. 5 fit over {f['fit_levels']} levels per sign up to {_g(f['fit_max_rotation_deg'])} deg")
    if "region" in inp:
        L.append(f"- regions: {inp['region']['n']} normal-load samples from f_n = {_g(inp['region']['f_n_min'])}")
    L.append(f"- scene: {inp.get('source', doc.get('scene'))}; outputs: {', '.join(inp.get('outputs', []))}; "
             f"seta {doc.get('version', '?')}")
    return L + [""]


def report_html(doc: dict, out_dir: str) -> str:
    """The Markdown report rendered as self-contained HTML (figures embedded as base64 PNG)."""
    import html
    import re

    md = report_markdown(doc, embed=True, out_dir=out_dir)
    body, in_table = [], False
    for line in md.splitlines():
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if all(set(c) <= {"-"} for c in cells):
                continue
            tag = "th" if not in_table else "td"
            if not in_table:
                body.append("<table>")
                in_table = True
            body.append("<tr>" + "".join(f"<{tag}>{html.escape(c)}</{tag}>" for c in cells) + "</tr>")
            continue
        if in_table:
            body.append("</table>")
            in_table = False
        m = re.match(r"!\[(.*)\]\((.*)\)", line)
        if m:
            body.append(f'<p><img alt="{html.escape(m.group(1))}" src="{m.group(2)}" style="max-width:640px"></p>')
        elif line.startswith("## "):
            body.append(f"<h2>{html.escape(line[3:])}</h2>")
        elif line.startswith("# "):
            body.append(f"<h1>{html.escape(line[2:])}</h1>")
        elif line.strip():
            body.append(f"<p>{html.escape(line).replace('`', '')}</p>")
    if in_table:
        body.append("</table>")
    style = "body{font-family:sans-serif;max-width:900px;margin:auto}table{border-collapse:collapse}" \
            "td,th{border:1px solid #ccc;padding:2px 6px;font-size:90%}"
    return f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(doc['scene'])}</title>" \
           f"<style>{style}</style></head><body>{''.join(body)}</body></html>\n"
