"""The reduced pad correction against the 2-D contact-stress model, criterion-matched (docs/detachment.md §6.2).

For four setae — the fem/ default strip (``fem.Seta`` rectangle 4.2 x 4.2 µm, ``fem.Contact()``), its stubby
(h = 8.4 µm) and slender (h = 2.1 µm) variants, and the default scene's tapered seta (its equivalent strip at the
2-D level, the scene's contact) — the adhesion regions of

* the 2-D continuum at its default criterion (traction averaged over ``ell = w/20``) and at ``measure="eq2"``
  (Eq. 2 of its traction's resultants about the strip's tip), adaptive rays (:func:`fem.rays.adaptive_rays`,
  tolerance 1 %), mesh ``--mesh`` (default (60, 6, 6));
* the coupled reduced seta on the 2-D level's own linear junction (:func:`calibration.pad.matched_padded_seta`: the
  influence functions and compliance of :func:`fem.continuum.influence.linear_pad` on the same mesh), its table
  calibrated with the junction's rotational compliance as a spring at the guided tip
  (:func:`calibration.pad.junction_settings`), criterion ``"averaged"`` (against the 2-D default) and ``"eq2"``
  (against the 2-D ``eq2``) — the pad correction; and the same junction with the guided seta's remainder scaled by
  ``rho`` instead;
* the closed forms beside it: the coupled seta with the Winkler pad (:mod:`reduced.pad`) and with Hetényi's, and the
  coupled seta without pad, on the 2-D rays and on its own;
* the 1-D beam + rigid pad (adaptive rays) and the two springs + extension,

compared by :func:`reduced.metrics.compare_regions` (IoU, largest boundary distance, area ratio).

``python examples/pad_comparison.py [--out DIR] [--cache DIR] [--mesh 60 6 6] [--setae NAME ...]`` writes
``DIR/pad_comparison.md`` and ``.json`` (default ``./seta-out/pad_comparison``; ``--out docs/bench`` regenerates the
docs' copy) and ``pad_comparison.png``. The 2-D regions are cached as JSON under ``--cache`` (default
``/tmp/seta-pad-cache``), keyed by the setup, the first rays and the refinement settings, and by the code that
computed them (:func:`code_version`: the package version and the sources' digests).
Importing it is cheap.
"""
from __future__ import annotations

import hashlib
import json
import math
import time
from pathlib import Path

import numpy as np

#: the setae compared: name -> how to build ``(fem.Seta, fem.Contact)``
SETAE = ("default strip (h = 4.2 µm)", "stubby (h = 8.4 µm)", "slender (h = 2.1 µm)", "tapered default scene")

#: adaptive-ray settings of every region (:func:`fem.rays.adaptive_rays`)
ADAPTIVE = {"load_tol": 0.05, "tol": 0.01, "max_rays": 400}

#: the layout of this example's cache entries (what a file holds; a change of it is a new layout)
CACHE_LAYOUT = 2


def code_version(kind: str) -> str:
    """What a cached result of ``kind`` (``"fe"``, ``"beam"``: FE regions; ``"coupled"``: a calibrated table)
    depends on beside its inputs, in its cache key: the package version and the ``fem`` sources' digest
    (:func:`calibration.cache.code_version`, as the project's cache keys them), for a table also the ``reduced`` and
    ``common`` sources (:func:`calibration.derived.derived_version`) and ``calibration/coupled.py``'s, and
    :data:`CACHE_LAYOUT`: an edited solver or calibration is never served a result of the code before it."""
    from calibration.cache import code_version as fe_code

    parts = [f"layout {CACHE_LAYOUT}", fe_code()]
    if kind == "coupled":
        import calibration.coupled
        from calibration.derived import derived_version

        parts += [derived_version(), hashlib.sha256(Path(calibration.coupled.__file__).read_bytes()).hexdigest()[:16]]
    elif kind not in ("fe", "beam"):
        raise ValueError(f"kind: expected 'fe', 'beam' or 'coupled', got {kind!r}")
    return "; ".join(parts)


def cache_key(kind: str, **inputs) -> str:
    """The cache key of a result of ``kind``: a digest of its inputs (``repr`` or JSON) and :func:`code_version`."""
    text = json.dumps({**inputs, "code": code_version(kind)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def seta_contact(name: str):
    """``(fem.Seta, fem.Contact)`` of a seta of :data:`SETAE`."""
    from fem import Contact, Seta

    heights = {SETAE[0]: 4.2e-6, SETAE[1]: 8.4e-6, SETAE[2]: 2.1e-6}
    if name in heights:
        return Seta(section="rectangle", depth=4.2e-6, height=heights[name]), Contact()
    if name == SETAE[3]:
        from calibration.scene import default_scene_text
        from common.toml import loads_toml
        from fem.tables import contact_from_table, seta_from_table

        doc = loads_toml(default_scene_text(), "default_scene.toml")
        return (seta_from_table(doc["seta"], "default_scene.toml"),
                contact_from_table(doc["contact"], "default_scene.toml"))
    raise ValueError(f"seta: expected one of {SETAE}, got {name!r}")


def first_rays(seta, contact, n: int = 48) -> np.ndarray:
    """The first level of rays: through points evenly spaced on the two-spring + extension boundary (as §6)."""
    from calibration.model_error import reduced_models
    from reduced.metrics import ray_targets, reduced_polygon

    models, _ = reduced_models(seta, contact)
    return ray_targets(reduced_polygon(models["two-spring + extension"].adhesion_region(n=200, f_n_min=-0.5)), n)


def continuum_setup(seta, contact, measure: str, mesh=(60, 6, 6)):
    from fem.continuum import ContinuumSetup, MeshSpec, MicroSeta, micro_contact

    return ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=MeshSpec(*mesh), measure=measure)


def _key(setup, directions, adaptive) -> str:
    return cache_key("fe", setup=repr(setup), rays=np.round(directions, 12).tolist(), adaptive=adaptive)


def fe_region(seta, contact, measure: str, mesh=(60, 6, 6), cache: Path | None = None, workers: int = 2,
              directions=None, adaptive=None, compute: bool = True) -> dict | None:
    """The 2-D region by adaptive rays, as :meth:`fem.rays.AdaptiveRays.as_dict` plus ``seconds`` and ``mesh``;
    read from / written to ``cache`` (a folder) when given; with ``compute=False`` only read (None if absent)."""
    from common.io import json_text, write_text
    from fem.continuum.detachment import adaptive_region

    adaptive = dict(ADAPTIVE if adaptive is None else adaptive)
    setup = continuum_setup(seta, contact, measure, mesh)
    d = first_rays(seta, contact) if directions is None else np.asarray(directions, float)
    path = None if cache is None else Path(cache) / f"fe_{measure}_{_key(setup, d, adaptive)}.json"
    if path is not None and path.exists():
        return json.loads(path.read_text())
    if not compute:
        return None
    t0 = time.perf_counter()
    res = adaptive_region(setup, d, workers=workers, **adaptive)
    out = {**res.as_dict(), "seconds": time.perf_counter() - t0, "mesh": list(mesh), "measure": measure}
    if path is not None:
        write_text(path, json_text(out))
    return out


def coupled(seta, contact, cache: Path | None = None, margin: float = 1.6, n_elements: int = 8,
            tip_spring: float | None = None):
    """The coupled reduced seta calibrated from the guided beam (:func:`calibration.coupled.calibrate_coupled`) on
    ``n_elements`` P3 elements, each ray kept to ``margin`` times its detachment load (the pad criterion can let go
    later than Eq. 2), the tip on a rotational spring of ``tip_spring`` N m/rad where given; read from / written to
    ``cache`` when given."""
    from calibration.coupled import CoupledSettings, calibrate_coupled
    from common.io import json_text, write_text
    from reduced import CoupledSeta

    settings = CoupledSettings(margin=margin, n_elements=n_elements, tip_spring=tip_spring)
    key = cache_key("coupled", seta=repr(seta), contact=repr(contact), settings=repr(settings))
    path = None if cache is None else Path(cache) / f"coupled_{key}.json"
    if path is not None and path.exists():
        return CoupledSeta.from_dict(json.loads(path.read_text()))
    model = calibrate_coupled(seta, contact, settings)
    if path is not None:
        write_text(path, json_text(model.as_dict()))
    return model


def polygon(region: dict) -> np.ndarray:
    """The detached boundary points of a region dict, (m, 2)."""
    pts = np.array([[np.nan if v is None else v for v in p] for p in region["points"]], float)
    ok = np.array([s == "detached" for s in region["statuses"]])
    return pts[ok]


def beam_region(seta, contact, cache: Path | None = None) -> dict:
    """The 1-D beam + rigid pad by adaptive rays (:class:`fem.beampad.BeamPad`), cached like the 2-D regions."""
    from common.io import json_text, write_text
    from fem.beampad import BeamPad
    from fem.rays import adaptive_rays

    adaptive = dict(ADAPTIVE)
    d = first_rays(seta, contact)
    key = cache_key("beam", seta=repr(seta), contact=repr(contact), rays=np.round(d, 12).tolist(), adaptive=adaptive)
    path = None if cache is None else Path(cache) / f"beam_{key}.json"
    if path is not None and path.exists():
        return json.loads(path.read_text())
    t0 = time.perf_counter()
    pad = BeamPad(seta, contact)
    res = adaptive_rays(lambda x: pad.adhesion_region(x), d, **adaptive)
    out = {**res.as_dict(), "seconds": time.perf_counter() - t0}
    if path is not None:
        write_text(path, json_text(out))
    return out


def _on_rays(model, region: dict) -> np.ndarray:
    """A reduced model's boundary on the detached rays of a reference region (its last computed load where it does
    not let go)."""
    d = np.array(region["directions"], float)
    ok = np.array([s == "detached" for s in region["statuses"]])
    r, _ = model.boundary_along(np.arctan2(d[:, 1], d[:, 0]))
    return (r[:, None] * d)[ok]


def compare(seta_name: str, cache: Path, mesh=(60, 6, 6), joint_height: float = 0.5, fine_mesh=None,
            compute_fine: bool = False) -> dict:
    """Every level's region against the 2-D averaged and ``eq2`` regions of one seta: ``{"rows": [...], ...}``."""
    from calibration.model_error import reduced_models
    from calibration.cache import Cache
    from calibration.coupled import CoupledSettings
    from calibration.pad import (junction_settings, linear_pad_response, matched_padded_seta, pad_geometry,
                                 padded_seta, tip_stiffness, winkler_pad)
    from reduced.metrics import compare_regions, reduced_polygon
    from reduced.pad import HetenyiPad

    seta, contact = seta_contact(seta_name)
    ref = {m: fe_region(seta, contact, m, mesh, cache) for m in ("averaged", "eq2")}
    ref_poly = {m: polygon(r) for m, r in ref.items()}
    cs = coupled(seta, contact, cache)
    geo = pad_geometry(seta, contact)
    pad = winkler_pad(geo, joint_height)
    het = HetenyiPad(geo.width, geo.thickness, geo.modulus, geo.k_n, geo.footprint)
    t0 = time.perf_counter()
    lin_pad = linear_pad_response(seta, contact, mesh, cache=Cache(None if cache is None else Path(cache) / "fe"))
    lin_seconds = time.perf_counter() - t0
    t0 = time.perf_counter()
    k_j = junction_settings(seta, contact, lin_pad, CoupledSettings(margin=1.6)).tip_spring
    cs_spring = coupled(seta, contact, cache, tip_spring=k_j)
    spring_seconds = time.perf_counter() - t0
    junction_models = {m: matched_padded_seta(cs_spring, geo, lin_pad, m, carries_junction=True)
                       for m in ("averaged", "eq2")}
    scaled = {m: matched_padded_seta(cs, geo, lin_pad, m) for m in ("averaged", "eq2")}
    t0 = time.perf_counter()
    matched_region = junction_models["averaged"].adhesion_region(n=2000)
    region_seconds = time.perf_counter() - t0
    reduced = {
        "coupled + 2-D linear junction (tip spring), averaged": (junction_models["averaged"], "averaged"),
        "coupled + 2-D linear junction (tip spring), Eq. 2 about the tip": (junction_models["eq2"], "eq2"),
        "coupled + 2-D linear junction (remainder scaled by rho), averaged": (scaled["averaged"], "averaged"),
        "coupled + 2-D linear junction (remainder scaled by rho), Eq. 2 about the tip": (scaled["eq2"], "eq2"),
        "coupled + Winkler pad, averaged, tip spring": (padded_seta(cs, geo, "averaged", joint_height), "averaged"),
        "coupled + Winkler pad, averaged, no tip spring": (padded_seta(cs, geo, "averaged", joint_height,
                                                                        tip_spring=False), "averaged"),
        "coupled + Hetényi pad (rigid footprint, Euler-Bernoulli), averaged, its tip spring":
            (padded_seta(cs, geo, "averaged", pad=het), "averaged"),
        "coupled + tip spring, Eq. 2 about the tip": (padded_seta(cs, geo, "eq2", joint_height), "eq2"),
        "coupled, Eq. 2 about the tip (no pad)": (padded_seta(cs, geo, "eq2", tip_spring=False), "eq2"),
    }
    rows = []
    for name, (model, matched) in reduced.items():
        own = reduced_polygon(model.adhesion_region(n=400))
        row = {"model": name, "criterion": matched, "rho": model.rho, "beam_error": beam_error(model.seta)}
        for m in ("averaged", "eq2"):
            row[m] = {k: float(v) for k, v in compare_regions(_on_rays(model, ref[m]), ref_poly[m]).items()}
            row[m + "_own_rays"] = {k: float(v) for k, v in compare_regions(own, ref_poly[m]).items()}
        rows.append(row)
    beam = beam_region(seta, contact, cache)
    gecko = reduced_models(seta, contact)[0]["two-spring + extension"]
    for name, poly, matched in (("1-D beam + rigid pad (Eq. 2 about the tip)", polygon(beam), "eq2"),
                                ("two springs + extension (Eq. 2)", reduced_polygon(gecko.adhesion_region(n=400)),
                                 "eq2")):
        row = {"model": name, "criterion": matched}
        for m in ("averaged", "eq2"):
            row[m] = {k: float(v) for k, v in compare_regions(poly, ref_poly[m]).items()}
        rows.append(row)
    # the joint height and the large-deflection treatment, measured
    sens = []
    for H in (0.0, 0.25, 0.5, 1.0, 2.0):
        p_avg, p_eq2 = padded_seta(cs, geo, "averaged", H), padded_seta(cs, geo, "eq2", H)
        sens.append({"joint_height": H, "rho": p_avg.rho,
                     "averaged": compare_regions(_on_rays(p_avg, ref["averaged"]), ref_poly["averaged"])["iou"],
                     "eq2": compare_regions(_on_rays(p_eq2, ref["eq2"]), ref_poly["eq2"])["iou"]})
    from reduced.padded import PaddedSeta

    remainder = {}
    for m in ("averaged", "eq2"):
        p = padded_seta(cs, geo, m, joint_height)
        linear_only = PaddedSeta(cs, p.criterion_law, p.tip_stiffness, p.tip_compliance, scale_remainder=False)
        unscaled = matched_padded_seta(cs, geo, lin_pad, m, scale_remainder=False)
        remainder[m] = {"between": compare_regions(_on_rays(linear_only, ref[m]), _on_rays(p, ref[m]))["iou"],
                        "unscaled_vs_2d": compare_regions(_on_rays(linear_only, ref[m]), ref_poly[m])["iou"],
                        "matched_between": compare_regions(_on_rays(unscaled, ref[m]),
                                                           _on_rays(scaled[m], ref[m]))["iou"],
                        "matched_unscaled_vs_2d": compare_regions(_on_rays(unscaled, ref[m]), ref_poly[m])["iou"],
                        "matched_linear_seta_vs_2d": compare_regions(
                            _on_rays(matched_padded_seta(cs.linear, geo, lin_pad, m), ref[m]), ref_poly[m])["iou"]}
    out = {"seta": seta_name, "mesh": list(mesh), "joint_height": joint_height,
           "reference": {m: {k: r[k] for k in ("rays", "area", "area_change", "iou_change", "converged", "seconds")}
                         | {"failed": sum(s != "detached" for s in r["statuses"])} for m, r in ref.items()},
           "beam": {k: beam[k] for k in ("rays", "area", "area_change", "iou_change")},
           "coupled": {k: cs.source[k] for k in ("rays", "fe_rays")}, "rows": rows, "joint_height_study": sens,
           "remainder_scaling_iou": remainder, "tip_stiffness": tip_stiffness(geo, pad),
           "tip_spring": {"stiffness_N_m_per_rad": k_j, "seconds": spring_seconds, "rays": cs_spring.source.get("rays"),
                          "calibration_seconds": cs_spring.source.get("seconds"), **beam_error(cs_spring),
                          "linear_mismatch": linear_mismatch(cs_spring, lin_pad)},
           "linear_junction": {"rho": scaled["averaged"].rho, "moment_gain": lin_pad.moment_gain.tolist(),
                               "coupled_moment_gain": cs.moment_gain.tolist(),
                               "rotational_compliance": lin_pad.rotational_compliance,
                               "forms": int(junction_models["averaged"].criterion_law.forms.shape[0]),
                               "windows": int(lin_pad.starts.size), "solve_seconds": lin_pad.seconds,
                               "seconds": lin_seconds, "region_2000_seconds": region_seconds,
                               "region_rays": 720 + 128},
           "tip_compliance": geo.tip_compliance, "footprint_um": list(geo.footprint), "pad": {
               "width_um": geo.width, "thickness_um": geo.thickness, "modulus_MPa": geo.modulus, "k_n": geo.k_n,
               "bending_length_um": 1.0 / pad.beta, "joint_MPa_per_um": pad.joint}}
    if fine_mesh is not None:
        fine = {m: fe_region(seta, contact, m, tuple(fine_mesh), cache, compute=compute_fine)
                for m in ("averaged", "eq2")}
        out["mesh_error"] = {m: {"fine_mesh": list(fine_mesh), "fine_rays": f["rays"],
                                 **compare_regions(ref_poly[m], polygon(f))} for m, f in fine.items() if f is not None}
    ratios = {}
    for m, key in (("averaged", "coupled + 2-D linear junction (tip spring), averaged"),
                   ("eq2", "coupled + 2-D linear junction (tip spring), Eq. 2 about the tip")):
        d = np.array(ref[m]["directions"], float)
        pts = np.array([[np.nan if v is None else v for v in p] for p in ref[m]["points"]], float)
        ok = np.isfinite(pts[:, 0]) & (pts[:, 1] >= -0.5)
        phi = np.arctan2(d[ok, 1], d[ok, 0])
        r, _ = reduced[key][0].boundary_along(phi)
        q = r / np.hypot(pts[ok, 0], pts[ok, 1])
        ratios[m] = {"phi_deg": np.degrees(phi).tolist(), "ratio": q.tolist(),
                     "percentiles_5_50_95": np.percentile(q[np.isfinite(q)], [5, 50, 95]).tolist()}
    out["ray_ratio"] = ratios
    out["polygons"] = {"2-D averaged": ref_poly["averaged"].tolist(), "2-D eq2": ref_poly["eq2"].tolist(),
                       "padded averaged": reduced_polygon(matched_region).tolist(),
                       "padded eq2": reduced_polygon(junction_models["eq2"].adhesion_region(n=400)).tolist(),
                       "Winkler pad averaged": reduced_polygon(
                           reduced["coupled + Winkler pad, averaged, tip spring"][0].adhesion_region(n=400)).tolist(),
                       "coupled, no pad": reduced_polygon(
                           reduced["coupled, Eq. 2 about the tip (no pad)"][0].adhesion_region(n=400)).tolist(),
                       "1-D beam + rigid pad": polygon(beam).tolist()}
    return out


def beam_error(model) -> dict:
    """A calibrated coupled seta's own errors: the beam's discretisation error (``fe_criterion``, ``fe_u``: two rays
    again on twice the elements) and the table's largest held-out criterion error."""
    e = model.table.error
    return {"fe_criterion": e["fe_criterion"], "fe_u": e["fe_u"], "fe_elements": e.get("fe_elements"),
            "held_out_criterion": e["criterion"]}


def linear_mismatch(table, lin_pad) -> dict:
    """How far the sprung table's linear root compliance and pad moment are from the 2-D junction's (relative 2-norm,
    :func:`reduced.padded.junction_mismatch`; what tells a seta's own junction from another's)."""
    from reduced.padded import Junction, junction_mismatch

    j = Junction(lin_pad.moment_gain, lin_pad.compliance, lin_pad.rotational_compliance)
    d_c, d_a = junction_mismatch(table.compliance, table.moment_gain, 0.0, 1.0, j)
    return {"compliance": d_c, "moment_gain": d_a}


def table(results: list) -> list:
    """Markdown: per seta the references, then every model's IoU against both 2-D regions."""
    lines = ["| seta | 2-D region (mesh, criterion) | rays | area (star) | sampling uncertainty (area / IoU) | "
             "mesh error: IoU against the finer mesh |", "|---|---|---:|---:|---:|---:|"]
    for r in results:
        for m, ref in r["reference"].items():
            me = r.get("mesh_error", {}).get(m)
            mesh_err = (f"{me['iou']:.4f} ({' x '.join(map(str, me['fine_mesh']))}, {me['fine_rays']} rays)" if me
                        else "not run")
            lines.append(f"| {r['seta']} | {' x '.join(map(str, r['mesh']))}, {m} | {ref['rays']} "
                         f"({ref['failed']} not detached) | {ref['area']:.4f} | {100 * ref['area_change']:.2f} % / "
                         f"{100 * ref['iou_change']:.2f} % | {mesh_err} |")
    lines += ["", "IoU, area ratio and largest boundary distance in the window `-0.5 <= f_n <= 1`; reduced models on "
              "the 2-D region's own rays (in brackets: the model's own 848 rays against the 2-D polygon); "
              "**bold**: the criterion-matched pair; beam error: the largest difference of the criterion "
              "`6 lam |m_c|` between the coupled seta's beam on its n elements and on 2n (`table.error"
              "['fe_criterion']`, two rays), 8 against 16 elements.",
              "",
              "| seta | model | rho | beam error | vs 2-D averaged: IoU | area ratio | distance | vs 2-D eq2: IoU | "
              "area ratio | distance |", "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        for row in r["rows"]:
            cells = []
            for m in ("averaged", "eq2"):
                x = row[m]
                own = row.get(m + "_own_rays")
                iou = f"{x['iou']:.3f}" + (f" ({own['iou']:.3f})" if own else "")
                if row["criterion"] == m:
                    iou = f"**{iou}**"
                cells += [iou, f"{x['area_ratio']:.3f}", f"{x['max_distance']:.3f}"]
            rho = f"{row['rho']:.3f}" if "rho" in row else ""
            fe = f"{row['beam_error']['fe_criterion']:.1e}" if "beam_error" in row else ""
            lines.append(f"| {r['seta']} | {row['model']} | {rho} | {fe} | " + " | ".join(cells) + " |")
    lines += ["", "Joint height `H / h` of the strip's end (IoU of the padded seta on the 2-D rays; 0: the strip's "
              "plane section bonded to the pad, a rigid footprint):", "", "| seta | H / h | rho | IoU vs 2-D averaged | IoU vs 2-D eq2 |",
              "|---|---:|---:|---:|---:|"]
    for r in results:
        for x in r["joint_height_study"]:
            lines.append(f"| {r['seta']} | {x['joint_height']:g} | {x['rho']:.3f} | {x['averaged']:.3f} | "
                         f"{x['eq2']:.3f} |")
    lines += ["", "The large-deflection remainder of the pad moment scaled by rho (the default) or left as the guided "
              "beam's: IoU between the two, and of the unscaled one against the 2-D region (averaged / eq2); for the "
              "2-D linear junction also the linear coupled seta on it (no remainder at all):", "",
              "| seta | Winkler: scaled vs unscaled | Winkler: unscaled vs 2-D | 2-D junction: scaled vs unscaled | "
              "2-D junction: unscaled vs 2-D | 2-D junction, linear seta, vs 2-D |", "|---|---:|---:|---:|---:|---:|"]
    for r in results:
        x = r["remainder_scaling_iou"]
        cells = [f"{x['averaged'][k]:.3f} / {x['eq2'][k]:.3f}" for k in
                 ("between", "unscaled_vs_2d", "matched_between", "matched_unscaled_vs_2d",
                  "matched_linear_seta_vs_2d")]
        lines.append(f"| {r['seta']} | " + " | ".join(cells) + " |")
    lines += ["", "Per ray of the 2-D region (f_n >= -0.5): padded / 2-D detachment load, 5th, 50th and 95th percentile "
              "(figure pad_ray_ratio.png):", "", "| seta | averaged | eq2 |", "|---|---|---|"]
    for r in results:
        a, e = (r["ray_ratio"][m]["percentiles_5_50_95"] for m in ("averaged", "eq2"))
        lines.append(f"| {r['seta']} | {a[0]:.3f} / {a[1]:.3f} / {a[2]:.3f} | {e[0]:.3f} / {e[1]:.3f} / {e[2]:.3f} |")
    lines += ["", "The junction's rotational compliance as a spring at the guided tip (the default, "
              "`calibration.pad.junction_settings`; the table on 8 elements): its stiffness, the beam's "
              "discretisation error of the table (`fe_criterion`, 8 against 16 elements), the table's largest "
              "held-out criterion error, its calibration time, and how far its linear root compliance and pad "
              "moment are from the 2-D junction's (relative; `reduced.padded.PaddedSeta` refuses a junction more "
              "than 5 % off as another seta's):", "",
              "| seta | tip spring (N m/rad) | fe_criterion | held-out criterion | table rays | calibration (s) | "
              "linear C / a vs 2-D |", "|---|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        x = r["tip_spring"]
        mm = x["linear_mismatch"]
        lines.append(f"| {r['seta']} | {x['stiffness_N_m_per_rad']:.4g} | {x['fe_criterion']:.1e} | "
                     f"{x['held_out_criterion']:.1e} | {x['rays']} | {x['calibration_seconds']:.0f} | "
                     f"{100 * mm['compliance']:.2f} % / {100 * mm['moment_gain']:.2f} % |")
    lines += ["", "The 2-D linear junction (mesh of the 2-D regions): rho = S_aa / c_r, its moment gain against the guided "
              "beam's, the linear forms kept of the windows, the time of its solves (with the model's build; cached "
              "after) and of the padded seta's region of 2000 samples on 848 rays:", "",
              "| seta | rho | a (2-D junction) | a (guided beam) | forms / windows | solves (s) | region (ms) |",
              "|---|---:|---|---|---:|---:|---:|"]
    for r in results:
        j = r["linear_junction"]
        a, b = j["moment_gain"], j["coupled_moment_gain"]
        lines.append(f"| {r['seta']} | {j['rho']:.4f} | ({a[0]:.4f}, {a[1]:.4f}) | ({b[0]:.4f}, {b[1]:.4f}) | "
                     f"{j['forms']} / {j['windows']} | {j['solve_seconds']:.2f} | "
                     f"{1e3 * j['region_2000_seconds']:.0f} |")
    lines += ["", "| seta | footprint (µm) | bending length (µm) | tip spring k_r | seta tip compliance s_aa | "
              "1-D beam rays | coupled table rays (FE rays) |",
              "|---|---|---:|---:|---:|---:|---:|"]
    for r in results:
        fp = r["footprint_um"]
        lines.append(f"| {r['seta']} | [{fp[0]:.3f}, {fp[1]:.3f}] | {r['pad']['bending_length_um']:.3f} | "
                     f"{r['tip_stiffness']:.4g} | {r['tip_compliance']:.4g} | "
                     f"{r['beam']['rays']} | {r['coupled']['rays']} ({r['coupled']['fe_rays']}) |")
    return lines


def figure(results: list, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from common.io import atomic

    fig, axes = plt.subplots(1, len(results), figsize=(5.2 * len(results), 5.0), squeeze=False)
    style = {"2-D averaged": ("k", "-", 2.0), "padded averaged": ("tab:red", "-", 1.2),
             "Winkler pad averaged": ("tab:orange", "-", 0.8),
             "2-D eq2": ("0.5", "--", 2.0), "padded eq2": ("tab:blue", "--", 1.2),
             "coupled, no pad": ("tab:green", ":", 1.2), "1-D beam + rigid pad": ("tab:purple", "-.", 1.0)}
    for ax, r in zip(axes[0], results):
        for name, (col, ls, lw) in style.items():
            p = np.array(r["polygons"][name])
            p = np.vstack([p, p[:1]])
            ax.plot(p[:, 0], p[:, 1], color=col, ls=ls, lw=lw, label=name)
        ref = np.vstack([np.array(r["polygons"][k]) for k in ("2-D averaged", "2-D eq2")])
        ref = ref[(ref[:, 1] >= -0.5) & (ref[:, 1] <= 1.0)]
        span = ref[:, 0].max() - ref[:, 0].min()
        ax.set_xlim(ref[:, 0].min() - 0.05 * span, ref[:, 0].max() + 0.05 * span)
        ax.set_ylim(-0.55, 1.05)
        ax.set_title(r["seta"], fontsize=10)
        ax.set_xlabel("$f_t$")
        ax.set_ylabel("$f_n$")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    atomic(path, lambda tmp: fig.savefig(tmp, dpi=100, format="png"))


def ratio_figure(results: list, path: Path) -> None:
    """Per ray of the 2-D region, the padded seta's detachment load over the 2-D one, against the ray's angle."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from common.io import atomic

    fig, axes = plt.subplots(1, len(results), figsize=(5.2 * len(results), 3.8), squeeze=False)
    for ax, r in zip(axes[0], results):
        for m, col in (("averaged", "tab:red"), ("eq2", "tab:blue")):
            x = r["ray_ratio"][m]
            ax.plot(x["phi_deg"], x["ratio"], ".", color=col, ms=3, label=f"{m} (criterion-matched)")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_ylim(0.7, 1.3)
        ax.set_title(r["seta"], fontsize=10)
        ax.set_xlabel("ray angle (deg), f = r (cos, sin)")
        ax.set_ylabel("padded / 2-D detachment load")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    atomic(path, lambda tmp: fig.savefig(tmp, dpi=100, format="png"))


def traction_figure(names, path: Path, mesh=(60, 6, 6), joint_height: float = 0.5, load=(0.03, 0.03)) -> dict:
    """The normal traction under the pad at one load: the 2-D model; the 2-D linear junction's influence functions,
    the Winkler pad and Hetényi's closed form driven by the 2-D traction's own resultants; and Eq. 2's line; returns
    the largest window means ``{seta: {...}}``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from calibration.pad import pad_geometry, winkler_pad
    from common.io import atomic
    from fem.continuum import ContinuumModel
    from fem.continuum.influence import linear_pad
    from reduced.pad import HetenyiPad

    fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names), 4.2), squeeze=False)
    out = {}
    for ax, name in zip(axes[0], names):
        seta, contact = seta_contact(name)
        geo = pad_geometry(seta, contact)
        model = ContinuumModel(continuum_setup(seta, contact, "averaged", mesh))
        st = model.solve(*load)
        P, Q = model.trace.resultants(st.sigma_n)  # per unit depth, moment about the pad's underside
        x, sig = model.traction(st)
        sad = model.setup.contact.sigma_ad
        pads = {"Winkler pad (reduced.pad)": winkler_pad(geo, joint_height),
                "Hetényi: rigid footprint, Euler-Bernoulli": HetenyiPad(geo.width, geo.thickness, geo.modulus,
                                                                        geo.k_n, geo.footprint),
                "rigid pad (Eq. 2)": HetenyiPad(geo.width, geo.thickness, math.inf, geo.k_n, geo.footprint)}
        ax.plot(x, sig / sad, "k", lw=2, label="2-D (60 x 6 + 6)")
        ell = geo.width / 20
        starts = np.linspace(-geo.width / 2, geo.width / 2 - ell, 401)
        row = {"2-D": st.criterion}
        # the 2-D linear junction driven by the loads and the 2-D model's own pad moment about the tip
        lp = linear_pad(model.setup)
        _, M = model.eq2_resultants(st)
        q = np.array([load[0], load[1], -M / (lp.chord_length * model.force_unit)])
        xs, sig_lin = model.trace.sample(q @ lp.sigma)
        ax.plot(xs, sig_lin / sad, color="tab:green", lw=1.2, ls="--", label="2-D linear junction (its pad moment)")
        row["2-D linear junction"] = float(np.max(q @ lp.means))
        for (label, pad), col in zip(pads.items(), ("tab:red", "tab:orange", "tab:blue")):
            ax.plot(x, pad.traction(x, P, Q) / sad, color=col, lw=1.2, label=label)
            c = pad.cumulative(starts + ell) - pad.cumulative(starts)
            row[label] = float(np.max(P * c[0] + Q * c[1]) / ell / sad)
        out[name] = row
        ax.axvspan(*geo.footprint, color="0.9", zorder=0)
        ax.set_title(f"{name}, f = {load}", fontsize=9)
        ax.set_xlabel("x (µm)")
        ax.set_ylabel(r"$\sigma_n / \sigma_{ad}$")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    atomic(path, lambda tmp: fig.savefig(tmp, dpi=100, format="png"))
    return out


def _parser(name: str, description: str):
    """The example's command line (one-line errors, exit code 2: ``examples/_output.py``) with ``--cache``,
    ``--mesh`` and ``--setae`` checked; the main one (``name`` empty) is ``_output.parser``'s, with ``--out``."""
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _output import Parser, at_least, parser

    ap = parser("pad_comparison", description) if not name else Parser(prog=f"examples/pad_comparison.py{name}",
                                                                       description=description)
    ap.add_argument("--cache", type=Path, default=Path("/tmp/seta-pad-cache"))
    ap.add_argument("--mesh", type=at_least(1), nargs=3, default=(60, 6, 6), metavar=("N_ALONG", "N_ACROSS", "N_PAD"),
                    help="the 2-D mesh (fem.continuum.MeshSpec: N_ALONG >= 4, N_ACROSS >= 1, N_PAD >= 1)")
    ap.add_argument("--setae", nargs="+", default=list(SETAE), choices=SETAE, metavar="NAME",
                    help="setae to compare (default all): " + "; ".join(f"'{n}'" for n in SETAE))
    return ap


def _parse(ap, argv, meshes=("mesh",)):
    """``ap.parse_args(argv)`` with each of ``meshes`` (option names) a mesh :class:`fem.continuum.MeshSpec`
    takes (its own minimums: one line and exit code 2 otherwise, before any work)."""
    from fem.continuum import MeshSpec

    args = ap.parse_args(argv)
    for name in meshes:
        value = getattr(args, name.replace("-", "_"))
        if value is None:
            continue
        try:
            MeshSpec(*value)
        except ValueError as exc:
            ap.error(f"argument --{name}: {' '.join(map(str, value))}: {exc}")
    return args


def _non_negative(text: str) -> float:
    import argparse

    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not value >= 0 or not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text!r}")
    return value


def main(argv=None) -> list:
    from common.io import json_text, write_text

    ap = _parser("", __doc__.splitlines()[0])
    from _output import at_least  # on the path through _parser

    ap.add_argument("--fine-mesh", type=at_least(1), nargs=3, default=None,
                    help="compare the 2-D regions with those on this mesh where they are in the cache")
    ap.add_argument("--compute-fine", action="store_true", help="compute the --fine-mesh regions that are not cached")
    ap.add_argument("--joint-height", type=_non_negative, default=0.5)
    args = _parse(ap, argv, ("mesh", "fine-mesh"))
    results = []
    for name in args.setae:
        t0 = time.perf_counter()
        results.append(compare(name, args.cache, tuple(args.mesh), args.joint_height, args.fine_mesh,
                               args.compute_fine))
        print(f"{name}: {time.perf_counter() - t0:.0f} s", flush=True)
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    cmd = "python examples/pad_comparison.py --mesh " + " ".join(map(str, args.mesh)) + (
        " --fine-mesh " + " ".join(map(str, args.fine_mesh)) if args.fine_mesh else "")
    text = "\n".join([f"Generated by `{cmd}` on {date}.", ""] + table(results)) + "\n"
    print(text)
    write_text(args.out / "pad_comparison.md", text)
    write_text(args.out / "pad_comparison.json", json_text([{k: v for k, v in r.items() if k != "polygons"}
                                                            for r in results]))  # polygons: in the figure
    figure(results, args.out / "pad_comparison.png")
    ratio_figure(results, args.out / "pad_ray_ratio.png")
    peaks = traction_figure(args.setae, args.out / "pad_traction.png", tuple(args.mesh), args.joint_height)
    lines = ["", "Largest window mean of the traction over w/20 at f = (0.03, 0.03) (over sigma_ad), each pad driven by "
             "the 2-D traction's own resultants (figure pad_traction.png):", "",
             "| seta | " + " | ".join(next(iter(peaks.values()))) + " |", "|---|" + "---:|" * len(next(iter(peaks.values())))]
    lines += [f"| {k} | " + " | ".join(f"{v:.4f}" for v in row.values()) + " |" for k, row in peaks.items()]
    text += "\n".join(lines) + "\n"
    print("\n".join(lines))
    write_text(args.out / "pad_comparison.md", text)
    return results


def _cli_fe(argv=None):
    """``python examples/pad_comparison.py fe [--setae ...]``: only the 2-D regions, into the cache."""
    ap = _parser(" fe", "only the 2-D regions, into the cache")
    ap.add_argument("--measures", nargs="+", default=["averaged", "eq2"], choices=("averaged", "eq2"))
    args = _parse(ap, argv)
    for name in args.setae:
        s, c = seta_contact(name)
        for m in args.measures:
            t0 = time.perf_counter()
            r = fe_region(s, c, m, tuple(args.mesh), args.cache)
            print(f"{name} {m} {tuple(args.mesh)}: {r['rays']} rays, area {r['area']:.4f} "
                  f"(+-{100 * r['area_change']:.2f} %), {time.perf_counter() - t0:.0f} s", flush=True)


def _cli_coupled():
    """``python examples/pad_comparison.py coupled``: only the coupled tables of the four setae, into the cache."""
    for name in SETAE:
        t0 = time.perf_counter()
        m = coupled(*seta_contact(name), Path("/tmp/seta-pad-cache"))
        print(name, m.source, f"{time.perf_counter() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _output import run

    PROG = "examples/pad_comparison.py"
    if len(sys.argv) == 1 or sys.argv[1].startswith("-"):
        run(PROG, main)
    elif sys.argv[1] == "fe":
        run(PROG + " fe", _cli_fe, sys.argv[2:])
    elif sys.argv[1] == "coupled" and len(sys.argv) == 2:
        run(PROG + " coupled", _cli_coupled)
    else:
        print(f"{PROG}: error: expected options, 'fe [options]' or 'coupled', got {' '.join(sys.argv[1:])!r}",
              file=sys.stderr)
        sys.exit(2)
