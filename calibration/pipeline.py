"""The main job: a scene -> FE stiffnesses -> reduced parameters -> regions, robustness, energy map, shapes.

:func:`compute` runs only the steps the scene's outputs need (``Results.computed`` lists them) and takes
the FE work, and the reduced results derived from it (:mod:`calibration.derived`), through a
:class:`calibration.cache.Cache`; :func:`calibration.report.write_outputs` writes the
files; :func:`run` does both. Progress goes through an optional ``progress(stage, done, total)`` callback;
the library never prints.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from . import derived
from .cache import Cache, cached
from .calibrate import Calibration, Eq5Fit, calibrate, fit_from_path, fit_levels


@dataclass(frozen=True)
class Results:
    """What :func:`compute` produced (``None`` where the scene did not need it).

    ``regions``: name -> :class:`reduced.AdhesionRegion` for "gecko", "spring", "spring_nl", "coupled", "padded"
    (calibrated, those the scene asks for) and "thesis"; ``models``: name -> the reduced model; ``padded``: the
    :class:`Padded` build where the scene calibrates the padded seta; ``solution``: the guided-tip FE solve (deformed shapes);
    ``vtk_load``: its root load ``(f_t, f_n)`` (``solution`` is a :class:`Shapes`); ``model_error``: a
    :class:`ModelError` (the reduced model against the 1-D beam + pad and the 2-D continuum); ``computed``: the steps run, in order;
    ``fe_calls``: FE computations actually run (cache misses); ``cache_hits``: FE results taken from the cache, by
    kind; ``cache_rejected``: kind -> the reasons cache entries
    on disk were not used (recomputed); ``seconds``: wall time per step."""

    scene: object
    stiffness: object = None
    calibration: Calibration | None = None
    path: object = None
    fit: Eq5Fit | None = None
    models: dict = field(default_factory=dict)
    regions: dict = field(default_factory=dict)
    energy: object = None
    padded: object = None
    model_error: object = None
    solution: object = None
    vtk_files: dict | None = None
    vtk_load: tuple | None = None
    computed: tuple = ()
    fe_calls: dict = field(default_factory=dict)
    cache_hits: dict = field(default_factory=dict)
    cache_rejected: dict = field(default_factory=dict)
    seconds: dict = field(default_factory=dict)


def _fe_inputs(scene) -> dict:
    return dict(seta=scene.seta, order=scene.fe.order, elements=scene.fe.elements)


def fe_stiffness(scene, cache: Cache, counter: dict | None = None):
    """Linear FE stiffnesses of the scene's seta (:func:`fem.stiffness`), through the cache."""
    from fem import stiffness
    from fem.stiffnesses import Stiffness

    def compute():
        if counter is not None:
            counter["stiffness"] = counter.get("stiffness", 0) + 1
        return stiffness(scene.seta, order=scene.fe.order, n_elements=scene.fe.elements)

    return cached(cache, "stiffness", Stiffness, compute, **_fe_inputs(scene))


def fe_guided_path(scene, stiff, cache: Cache, counter: dict | None = None):
    """Large-deflection guided-tip path (:func:`fem.stiffness_path`) over the Eq. 5 fit range, through the cache."""
    from fem import stiffness_path
    from fem.stiffnesses import StiffnessPath

    levels = fit_levels(stiff, scene.fe.fit_levels, math.radians(scene.fe.fit_max_rotation_deg))

    def compute():
        if counter is not None:
            counter["path"] = counter.get("path", 0) + 1
        return stiffness_path(scene.seta, "guided", levels, order=scene.fe.order, n_elements=scene.fe.elements)

    return cached(cache, "guided_path", StiffnessPath, compute, levels=tuple(float(x) for x in levels),
                  **_fe_inputs(scene))


@dataclass(frozen=True)
class Shapes:
    """The deformed shapes of a guided-tip FE solve, as the cache keeps them: ``states`` (:class:`fem.state.State`,
    one per load step) and the final ``chord_rotation`` (rad) and ``chord_strain``."""

    states: tuple
    chord_rotation: float
    chord_strain: float
    seta: object = field(repr=False, compare=False, default=None)

    def write_vtk(self, directory) -> str:
        """One ``.vtu`` per load step and a ``.pvd`` series in ``directory`` (fem.vtk); returns the ``.pvd`` path."""
        from fem.vtk import write_series

        return write_series(self.states, self.seta, directory)


def fe_shapes(scene, T: float, P: float, cache: Cache, counter: dict | None = None) -> Shapes:
    """Guided-tip large-deflection solve (:func:`fem.solve`) under chord-frame tip loads ``T``, ``P`` (N), through
    the cache (the states are stored, so a cached run writes the same .vtu files)."""
    from fem.state import State

    from .cache import _plain, _unplain

    def decode(doc):
        states = tuple(State(**_unplain(st)) for st in doc["states"])
        if not states:
            raise ValueError("states: expected one state per load step, got none")
        return Shapes(states, float(doc["chord_rotation"]), float(doc["chord_strain"]), scene.seta)

    def encode(out):
        return {"states": [{f: _plain(getattr(st, f)) for f in st.__dataclass_fields__} for st in out.states],
                "chord_rotation": out.chord_rotation, "chord_strain": out.chord_strain}

    def compute():
        from fem import solve

        if counter is not None:
            counter["solve"] = counter.get("solve", 0) + 1
        sol = solve(scene.seta, tension=T, shear=P, tip="guided", steps=10, order=scene.fe.order,
                    n_elements=scene.fe.elements)
        return Shapes(tuple(sol.states), float(sol.chord_rotation), float(sol.chord_strain), scene.seta)

    return cached(cache, "shapes", Shapes, compute, decode=decode, encode=encode, T=float(T), P=float(P), steps=10,
                  **_fe_inputs(scene))


def fe_vtk_files(scene, shapes: Shapes, root_load, T: float, P: float, cache: Cache) -> dict:
    """The ParaView series of the deformed shapes as ``{relative path: bytes}``
    (:func:`calibration.report.vtk_files`), through the cache beside the solve it shows: keyed by that solve's
    inputs, the load shown and the pad, so that a cached run writes the same files without the VTK writer."""
    import base64

    from .report import vtk_files

    def decode(doc):
        files = {str(k): base64.b64decode(v.encode("ascii"), validate=True) for k, v in dict(doc["files"]).items()}
        if not any(k.endswith(".pvd") for k in files) or not all(files.values()):
            raise ValueError("files: expected a .pvd series and its non-empty files")
        return files

    def encode(files):
        return {"files": {k: base64.b64encode(v).decode("ascii") for k, v in files.items()}}

    return cached(cache, "vtk_files", dict, lambda: vtk_files(shapes, scene, root_load), decode=decode,
                  encode=encode, T=float(T), P=float(P), steps=10, pad_width=scene.contact.pad_width,
                  root_load=[float(x) for x in root_load], **_fe_inputs(scene))


@dataclass(frozen=True)
class ModelError:
    """The model hierarchy's regions, wall times and errors (:func:`calibration.model_error.hierarchy`):
    ``rows`` are its :class:`~calibration.model_error.HierarchyRow` s, ``info`` its settings; ``cached`` is True
    when they came from the cache (the wall times are then those of the run that computed them)."""

    rows: tuple
    info: dict
    cached: bool = False


def fe_model_error(scene, cache: Cache, counter: dict | None = None, coupled=None, padded=None,
                   progress=None) -> ModelError:
    """The model-error study of the scene's seta, through the cache: the reduced models (with the calibrated
    ``coupled`` seta and the ``padded`` seta where given) against the 1-D beam + pad and the 2-D continuum (a circle
    section through its equivalent strip), every level on the same rays, each FE level's error estimated from a
    coarser one. The padded seta is criterion-matched with the 2-D level (its criterion is that level's averaged
    measure, its junction solved on the reference mesh: :func:`fe_padded`).
    ``progress(stage, done, total)`` is called after each batch of rays."""
    from .model_error import HierarchyRow

    me = scene.model_error
    extra = {"coupled seta": coupled} if coupled is not None else {}
    if padded is not None:
        extra["padded seta"] = padded

    def decode(doc):
        rows = tuple(HierarchyRow(str(r["name"]), np.asarray(r["polygon"], float).reshape(-1, 2), float(r["seconds"]),
                                  {k: (math.nan if v is None else v) for k, v in dict(r["metrics"]).items()})
                     for r in doc["rows"])
        if not rows:
            raise ValueError("rows: expected one row per model level, got none")
        return ModelError(rows, dict(doc["info"]), cached=True)

    def encode(result):
        def plain(v):
            return None if isinstance(v, float) and not math.isfinite(v) else v

        return {"rows": [{"name": r.name, "polygon": r.polygon.tolist(), "seconds": r.seconds,
                          "metrics": {k: plain(v) for k, v in r.metrics.items()}} for r in result.rows],
                "info": result.info}

    def compute():
        from fem.continuum import MeshSpec

        from .model_error import hierarchy

        if counter is not None:
            counter["model_error"] = counter.get("model_error", 0) + 1
        rows, info = hierarchy(scene.seta, scene.contact, [MeshSpec(*m) for m in me.meshes], n_rays=me.rays,
                               f_n_min=scene.f_n_min, workers=me.workers, with_beam=me.beam, order=scene.fe.order,
                               n_elements=scene.fe.elements, extra=extra,
                               aim="coupled seta" if coupled is not None else None,
                               same_rays=True, beam_check=me.beam, progress=progress)
        return ModelError(tuple(rows), info)

    # the coupled seta enters by its content (its table), so a recalibrated one is never served a stale study
    digest = derived.table_digest(coupled) if coupled is not None else None
    # and the padded seta by its parts (keyed only when there is one: the keys of the studies without it are kept)
    with_padded = {"padded": derived.model_key(padded)} if padded is not None else {}
    return cached(cache, "model_error", ModelError, compute, decode=decode, encode=encode, seta=scene.seta,
                  contact=scene.contact, meshes=me.meshes, rays=me.rays, beam=me.beam, f_n_min=scene.f_n_min,
                  order=scene.fe.order, elements=scene.fe.elements, coupled=digest, layout=2, **with_padded)


def fe_coupled(scene, cache: Cache, counter: dict | None = None):
    """The coupled reduced seta (:func:`calibration.coupled.calibrate_coupled`) of the scene's seta, through the
    cache (its table is FE work: guided-beam rays)."""
    from reduced import CoupledSeta

    from .coupled import CoupledSettings, calibrate_coupled

    settings = CoupledSettings(f_n_min=min(scene.f_n_min, -0.5))

    def compute():
        if counter is not None:
            counter["coupled"] = counter.get("coupled", 0) + 1
        return calibrate_coupled(scene.seta, scene.contact, settings)

    return cached(cache, "coupled", CoupledSeta, compute, decode=CoupledSeta.from_dict,
                  encode=lambda model: model.as_dict(), seta=scene.seta, contact=scene.contact, settings=settings)


@dataclass(frozen=True)
class Padded:
    """The padded seta the main job builds (:func:`fe_padded`) and how it was built.

    ``model``: the :class:`reduced.padded.PaddedSeta`; ``mesh``: the 2-D mesh ``(n_along, n_across, n_pad)`` of its
    junction (the model error's reference mesh); ``rho``: the tip compliance of the seta its table was calibrated on
    over the junction's rotational compliance (1: the table carries the whole junction); ``tip_spring``: the
    junction's concentrated rotational spring at the guided tip (N m/rad, :func:`calibration.pad.junction_settings`:
    ``L0 sigma_ad w b / (c_r - S_aa)``); ``rotational_compliance``: the 2-D level's ``c_r`` and ``beam_compliance``
    the beam's own ``S_aa`` on the table's mesh (rad per unit dimensionless moment, units of ``L0 sigma_ad w b``); ``elements``: the P3 elements of that mesh;
    ``junction_seconds``: the 2-D linear solves; ``seconds``: the whole build (of the run that computed it)."""

    model: object
    mesh: tuple
    rho: float
    tip_spring: float
    rotational_compliance: float
    beam_compliance: float
    elements: int
    junction_seconds: float
    seconds: float

    def info(self) -> dict:
        """JSON-ready: everything but the model (the junction as ``{"kind": "tip spring", ...}``)."""
        return {"mesh": list(self.mesh), "rho": self.rho,
                "junction": {"kind": "tip spring", "stiffness": self.tip_spring,
                             "rotational_compliance": self.rotational_compliance,
                             "beam_compliance": self.beam_compliance},
                "elements": self.elements, "junction_seconds": self.junction_seconds, "seconds": self.seconds}


#: the padded seta's coupled table keeps each ray to this times its detachment load (the pad's criterion can let go
#: later than Eq. 2; the setting of the comparison with the 2-D level, examples/pad_comparison.py)
PADDED_MARGIN = 1.6


def _sources_digest(*names) -> str:
    """SHA-256 of calibration modules' sources (the padded seta's build is calibration code: an edited build is
    never served from the cache; the reduced and common sources enter by :func:`calibration.derived.derived_version`)."""
    import hashlib
    from pathlib import Path

    h = hashlib.sha256()
    for name in names:
        h.update((Path(__file__).parent / f"{name}.py").read_bytes())
    return h.hexdigest()[:16]


def padded_settings(scene):
    """The :class:`calibration.coupled.CoupledSettings` of the padded seta's table before its junction is added
    (:func:`calibration.pad.junction_settings` sets ``tip_spring``): the coupled seta's, each ray kept to
    :data:`PADDED_MARGIN` times its detachment load, on ``[models] padded_elements`` P3 elements (default the coupled
    seta's 8)."""
    from .coupled import CoupledSettings

    kw = {} if scene.padded_elements is None else {"n_elements": int(scene.padded_elements)}
    return CoupledSettings(f_n_min=min(scene.f_n_min, -0.5), margin=PADDED_MARGIN, **kw)


def fe_padded(scene, cache: Cache, counter: dict | None = None) -> Padded:
    """The padded seta of the scene's seta (docs/detachment.md §6.2), through the cache: the 2-D model's linear
    junction on the model error's reference mesh (:func:`calibration.pad.linear_pad_response`, cached as FE work
    of its own), the coupled seta calibrated on the seta with the junction as a concentrated rotational spring at its
    guided tip (:func:`calibration.pad.junction_settings`: ``k = L0 sigma_ad w b / (c_r - S_aa)`` on the table's beam
    mesh,
    :func:`padded_settings`), and the 2-D level's averaged criterion on its influence functions
    (:func:`calibration.pad.matched_padded_seta`). Stored by :mod:`calibration.padded_codec`, so that a cached run
    reads it without the 2-D model. A seta on which it cannot be built is refused in one line."""
    from .padded_codec import as_dict, from_dict

    mesh = tuple(int(v) for v in scene.model_error.meshes[-1])
    settings = padded_settings(scene)

    def compute():
        from .coupled import calibrate_coupled
        from .pad import junction_settings, linear_pad_response, matched_padded_seta, pad_geometry

        if counter is not None:
            counter["padded"] = counter.get("padded", 0) + 1
        t0 = time.perf_counter()
        try:
            linear = linear_pad_response(scene.seta, scene.contact, mesh, cache=cache)
            sprung = junction_settings(scene.seta, scene.contact, linear, settings)
            coupled = calibrate_coupled(scene.seta, scene.contact, sprung)
            model = matched_padded_seta(coupled, pad_geometry(scene.seta, scene.contact), linear, "averaged",
                                        carries_junction=True)
        except ValueError as exc:
            raise ValueError(f"{scene.source}: [models] calibrated = 'padded': cannot build the padded seta on "
                             f"this seta with its junction on the 2-D mesh {mesh[0]} x {mesh[1]} + {mesh[2]} (the "
                             f"last of [model_error] meshes): {exc}") from exc
        c_r = float(linear.rotational_compliance)
        unit = float(scene.seta.chord_length) * float(scene.contact.force_scale)
        return Padded(model, mesh, float(model.rho), float(sprung.tip_spring), c_r,
                      c_r - unit / float(sprung.tip_spring), int(sprung.n_elements),
                      float(linear.seconds), time.perf_counter() - t0)

    def encode(p):
        return {"model": as_dict(p.model), "info": p.info()}

    def decode(doc):
        i = dict(doc["info"])
        if not isinstance(i["elements"], int) or isinstance(i["elements"], bool):
            raise ValueError(f"elements: expected an integer, got {i['elements']!r}")
        j = i["junction"]
        if not isinstance(j, dict) or j.get("kind") != "tip spring":
            raise ValueError(f"junction: expected the tip spring's record, got {j!r}")
        model = from_dict(doc["model"])
        # what this build makes: a tabulated coupled seta, the 2-D level's criterion and junction
        if model.table is None or model.criterion_law is None or model.junction is None:
            raise ValueError("model: expected a tabulated seta with the 2-D level's criterion and junction")
        return Padded(model, tuple(int(v) for v in i["mesh"]), float(i["rho"]), float(j["stiffness"]),
                      float(j["rotational_compliance"]), float(j["beam_compliance"]), i["elements"],
                      float(i["junction_seconds"]), float(i["seconds"]))

    return cached(cache, "padded", Padded, compute, decode=decode, encode=encode, seta=scene.seta,
                  contact=scene.contact, mesh=mesh, settings=settings, measure="averaged", junction="tip spring",
                  code=_sources_digest("pad", "coupled", "padded_codec", "pipeline"), reduced=derived.derived_version(),
                  layout=2)


def _vtk_load(region) -> tuple[float, float]:
    """The load whose path is shown as deformed shapes: pure shear pull (f_n = 0) to the detachment boundary."""
    i = int(np.argmin(np.abs(region.f_n)))
    f_t = float(region.f_t_max[i])
    if not math.isfinite(f_t):
        raise ValueError("the calibrated region has no boundary at f_n = 0: no load to show as deformed shapes")
    return f_t, float(region.f_n[i])


def compute(scene, *, cache: Cache | None = None, progress=None, detail=None) -> Results:
    """Run the steps the scene's outputs need.

    Parameters
    ----------
    scene : calibration.scene.Scene
    cache : Cache or None
        Where FE results are looked up and stored (``None``: no caching).
    progress : callable or None
        ``progress(stage: str, done: int, total: int)``, called before and after each step.
    detail : callable or None
        ``detail(stage, done, total)``, called inside the long steps (the model error's rays) as their parts end.
    """
    cache = cache if cache is not None else Cache(None)
    hits0 = dict(cache.hits)
    rejected0 = {k: len(v) for k, v in cache.rejected.items()}
    want = scene.wants
    calibrated = [m for m in scene.calibrated]
    region_models = list(calibrated) if want("region") else []
    if (want("vtk") or want("energy")) and "gecko" not in region_models:
        region_models.insert(0, "gecko")  # the energy map and the shown load need the two-spring region
    need_fit = want("fit") or ("spring_nl" in region_models)
    need_cal = want("stiffness") or need_fit or bool(region_models)
    steps = ([("stiffness", None)] if need_cal else []) + ([("fit", None)] if need_fit else []) + \
        [(f"region:{m}", m) for m in region_models] + \
        ([("region:thesis", "thesis")] if want("thesis_region") else []) + \
        ([("energy", None)] if want("energy") else []) + ([("vtk", None)] if want("vtk") else [])
    if want("robustness"):
        steps.append(("robustness", None))
    if want("model_error"):
        steps.append(("model_error", None))
    total = len(steps)
    out: dict = dict(models={}, regions={}, seconds={})
    counter: dict = {}
    computed = []
    for i, (name, arg) in enumerate(steps):
        if progress is not None:
            progress(name, i, total)
        t0 = time.perf_counter()
        if name == "stiffness":
            out["stiffness"] = fe_stiffness(scene, cache, counter)
            out["calibration"] = calibrate(out["stiffness"], scene.contact)
        elif name == "fit":
            out["path"] = fe_guided_path(scene, out["stiffness"], cache, counter)
            out["fit"] = fit_from_path(out["path"], out["stiffness"], scene.contact)
        elif name.startswith("region:"):
            cal = out.get("calibration")
            model = {"gecko": lambda: cal.gecko(), "spring": lambda: cal.spring(),
                     "spring_nl": lambda: out["fit"].spring(cal.lam), "thesis": lambda: scene.thesis.model(),
                     "coupled": lambda: fe_coupled(scene, cache, counter),
                     "padded": lambda: _padded(out, scene, cache, counter)}[arg]()
            out["models"][arg] = model
            out["regions"][arg] = derived.region(model, scene.region_n, scene.f_n_min, cache,
                                                 with_robustness=want("robustness"))
        elif name == "energy":
            (a, b), (c, d), (nt, nn) = scene.energy_f_t, scene.energy_f_n, scene.energy_n
            out["energy"] = derived.energy_map(out["models"]["gecko"], np.linspace(a, b, nt), np.linspace(c, d, nn),
                                               cache)
        elif name == "vtk":
            from fem.seta import root_load_to_chord

            f_t, f_n = _vtk_load(out["regions"]["gecko"])
            Fu = scene.contact.force_scale
            T, P = root_load_to_chord(scene.seta, f_t * Fu, f_n * Fu)
            out["solution"] = fe_shapes(scene, T, P, cache, counter)
            out["vtk_load"] = (f_t, f_n)
            out["vtk_files"] = fe_vtk_files(scene, out["solution"], (f_t, f_n), T, P, cache)
        elif name == "model_error":
            out["model_error"] = fe_model_error(scene, cache, counter, coupled=out["models"].get("coupled"),
                                                padded=out["models"].get("padded"), progress=detail)
        elif name == "robustness":
            for r in out["regions"].values():
                r.robustness  # noqa: B018 - lazy property: computed here so that its time is counted
        out["seconds"][name] = time.perf_counter() - t0
        computed.append(name)
        if progress is not None:
            progress(name, i + 1, total)
    hits = {k: v - hits0.get(k, 0) for k, v in cache.hits.items()
            if v - hits0.get(k, 0) and k not in derived.KINDS}  # the FE work reused
    rejected = {k: v[rejected0.get(k, 0):] for k, v in cache.rejected.items() if v[rejected0.get(k, 0):]}
    return Results(scene=scene, computed=tuple(computed), fe_calls=counter, cache_hits=hits,
                   cache_rejected=rejected, **out)


def _padded(out: dict, scene, cache: Cache, counter: dict):
    """:func:`fe_padded`'s model, its build kept in ``out["padded"]``."""
    out["padded"] = fe_padded(scene, cache, counter)
    return out["padded"].model


def run(scene, out_dir, *, cache_dir=None, progress=None, detail=None):
    """:func:`compute` then :func:`calibration.report.write_outputs`; returns ``(Results, files)``.

    The files are written into a fresh sibling folder and swapped in whole at the end
    (:mod:`calibration.runfolder`): a killed run leaves ``out_dir`` as the previous complete run or this one.
    ``cache_dir`` defaults to ``OUT/.cache`` (:func:`calibration.cache.default_cache_dir`)."""
    import os

    from . import runfolder
    from .cache import default_cache_dir
    from .report import write_outputs

    out_dir = os.path.abspath(os.fspath(out_dir))
    runfolder.clean_stale(out_dir)
    cache = Cache(cache_dir if cache_dir is not None else default_cache_dir(out_dir))
    res = compute(scene, cache=cache, progress=progress, detail=detail)
    if progress is not None:
        progress("write", 0, 1)
    run_id = runfolder.new_run_id()
    stage = runfolder.staging_dir(out_dir, run_id)
    files = write_outputs(res, stage, run_id=run_id, cache=cache)
    runfolder.commit(stage, out_dir, run_id)
    files = {k: os.path.join(out_dir, os.path.relpath(v, stage)) for k, v in files.items()}
    files["manifest"] = os.path.join(out_dir, runfolder.MANIFEST)
    if progress is not None:
        progress("write", 1, 1)
    return res, files
