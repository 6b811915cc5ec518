"""Parameter sweeps: maps of eta, k_c, k_t, region area and robustness over geometry and material parameters.

A scene asks for a sweep with one sub-table per swept parameter (a grid over all of them)::

    [sweep]
    model = "coupled"                    # the region's model (default); or "two-springs"
    [sweep.arc_angle_deg]
    values = [20.0, 40.0, 60.0]          # or: start = 20.0, stop = 80.0, n = 7
    [sweep.taper]
    start = 0.3
    stop = 1.0
    n = 4

Each grid point is a calibration of the scene's seta with the swept values (see :data:`PARAMETERS`): its linear
stiffnesses (eta, k_c, k_g, k_t, the same for either model) and the adhesion region of the sweep's model
(:data:`MODELS`): by default the coupled reduced seta (:class:`reduced.CoupledSeta`, calibrated from FE rays: 1-7 s
of CPU a point, about 1 s for the default seta on a quiet machine; the thesis's two-spring region is mapped beside it), or the two springs + extension alone (milliseconds a
point, IoU 0.1-0.2 against the 1-D beam + pad on curved setae, docs/reduced.md). Points run on
all local cores (a process pool), or on a Dask distributed cluster given its scheduler address. Every finished
point is written at once, atomically, to ``OUT/points/<key>.json`` (key: the hash of the point's inputs, with a
digest of key, parameters and result); a rerun of an interrupted sweep loads those and computes only the rest. A
point file that is not of this layout, belongs to other parameters or was edited is computed again and listed in
``SweepResult.rejected`` (never used, never fatal).
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field

import numpy as np

from common import validate
from common.io import json_text

from .calibrate import BUDGET_MODEL
from .parameters import PARAMETERS, changed

#: the region models a sweep can map, and what its JSON says of each
MODELS = {
    "coupled": "coupled reduced seta (reduced.CoupledSeta, the guided beam tabulated from FE rays, calibrated per "
               "point, 1-7 s of CPU): area, robustness and closed are its region's; two_spring_* the thesis's two "
               "springs + extension beside it (docs/reduced.md gives both models' error against the 1-D beam + pad)",
    "two-springs": BUDGET_MODEL,
}

#: quantities mapped by a sweep (the coupled model adds :data:`COUPLED_METRICS`)
METRICS = ("eta", "k_c", "k_g", "k_t", "lam", "area", "robustness", "closed", "detach_rotation_deg")
#: the coupled model's extras: the two-spring region beside it and the table's held-out error — the largest
#: criterion error and relative boundary error of a held-out FE ray, the gaps the calibration left unresolved
#: (narrower than its smallest ray gap) included, and whether its refinement converged (1) or hit the ray cap (0)
COUPLED_METRICS = ("two_spring_area", "two_spring_robustness", "two_spring_closed", "criterion_error",
                   "boundary_error", "table_converged")


def metrics(model: str) -> tuple:
    """The quantities a sweep of ``model`` maps."""
    return METRICS + (COUPLED_METRICS if model == "coupled" else ())


@dataclass(frozen=True)
class SweepSpec:
    """Swept parameters and their values (a full grid, first parameter varying slowest), and the region's model."""

    names: tuple
    values: tuple  # tuple of 1-D tuples
    model: str = "coupled"

    def __post_init__(self):
        validate.one_of("[sweep] model", self.model, tuple(MODELS))

    def points(self) -> list[dict]:
        """Every grid point as ``{name: value}``."""
        grids = np.meshgrid(*[np.asarray(v) for v in self.values], indexing="ij")
        return [{n: float(g.flat[i]) for n, g in zip(self.names, grids)} for i in range(grids[0].size)]

    @property
    def shape(self) -> tuple:
        return tuple(len(v) for v in self.values)


def sweep_spec(scene) -> SweepSpec:
    """Parse the scene's ``[sweep]`` table (see the module docstring); errors name the key and the file."""
    from common.toml import check_keys, get_number, is_number

    table = scene.sweep
    where = f"{scene.source}: [sweep]"
    if not table:
        raise validate.expected(where, f"one or more swept parameters from {', '.join(PARAMETERS)}", table)
    names, values = [], []
    model = table.get("model", "coupled")
    if not isinstance(model, str) or model not in MODELS:
        raise validate.expected(f"{where}: key 'model'", " or ".join(f"'{m}'" for m in MODELS), model)
    for name, sub in table.items():
        if name == "model":
            continue
        w = f"{where}.{name}"
        validate.one_of(f"{where}: parameter", name, PARAMETERS)
        if not isinstance(sub, dict):
            raise validate.expected(w, "a table with values = [...] or start, stop, n", sub)
        check_keys(sub, {"values", "start", "stop", "n"}, w)
        lo, hi = PARAMETERS[name].bounds
        if "values" in sub:
            if set(sub) != {"values"}:
                raise ValueError(f"{w}: expected either values or start, stop, n, got both")
            v = sub["values"]
            if not (isinstance(v, list) and v and all(is_number(x) for x in v)):
                raise validate.expected(f"{w}: key 'values'", "a non-empty list of numbers", v)
            vals = tuple(float(x) for x in v)
        else:
            a = get_number(sub, "start", w, lo=lo, hi=hi)
            b = get_number(sub, "stop", w, lo=lo, hi=hi)
            n = get_number(sub, "n", w, lo=1, hi=1000, integer=True)
            vals = tuple(float(x) for x in np.linspace(a, b, n))
        for x in vals:
            if not (math.isfinite(x) and lo <= x <= hi):
                raise validate.expected(f"{w}: value ({PARAMETERS[name].unit})", f"a number in [{lo:g}, {hi:g}]", x)
        names.append(name)
        values.append(vals)
    if not names:
        raise validate.expected(where, f"one or more swept parameters from {', '.join(PARAMETERS)}", table)
    spec = SweepSpec(tuple(names), tuple(values), model)
    if math.prod(spec.shape) > 100000:
        raise validate.expected(f"{where}: grid points", "at most 100000", math.prod(spec.shape))
    seta, contact = scene.seta, scene.contact
    if contact is None:
        raise ValueError(f"{scene.source}: a sweep needs a [contact] table")
    for name, vals in zip(names, values):  # fail now on a parameter the seta cannot take
        changed(seta, contact, name, vals[0])
    return spec


def evaluate_point(seta, contact, order: int, elements, region_n: int, f_n_min: float,
                   model: str = "coupled") -> dict:
    """Calibrate one seta and measure the region of ``model`` (:data:`MODELS`): the sweep's unit of work (a pure
    function).

    Returns the quantities of :func:`metrics` (dimensionless) and ``beta_f``, ``beta_m``, or ``{"error": message}``
    when the seta has no two-spring equivalent, the FE solve fails or the coupled seta cannot be tabulated."""
    from fem import stiffness
    from fem.errors import ConvergenceError
    from reduced.errors import ReducedModelError

    from .calibrate import calibrate

    try:
        cal = calibrate(stiffness(seta, order=order, n_elements=elements), contact)
        region = cal.gecko().adhesion_region(n=region_n, f_n_min=f_n_min)
        out = {"eta": cal.eta, "k_c": cal.k_c, "k_g": cal.k_g, "k_t": cal.k_t, "lam": cal.lam,
               "area": float(region.area), "robustness": float(region.robustness), "beta_f": cal.beta_f,
               "beta_m": cal.beta_m, "closed": float(region.closed),
               # chord rotation at the f_n = 0 boundary, m_c = k_c dtheta = 1/(6 lam) (Eq. 3, 8)
               "detach_rotation_deg": math.degrees(1.0 / (6.0 * cal.lam * cal.k_c))}
        if model == "coupled":
            out.update(_coupled_metrics(seta, contact, region_n, f_n_min))
            out.update({"two_spring_area": float(region.area), "two_spring_robustness": float(region.robustness),
                        "two_spring_closed": float(region.closed)})
    except (ValueError, ConvergenceError, ReducedModelError) as exc:
        return {"error": f"{type(exc).__name__}: {exc}"}
    return out


def _coupled_metrics(seta, contact, region_n: int, f_n_min: float) -> dict:
    """Area, robustness and closedness of the coupled seta's region, with its table's held-out errors (the same
    calibration as the main job's, :func:`calibration.pipeline.fe_coupled`)."""
    from .coupled import CoupledSettings, calibrate_coupled

    coupled = calibrate_coupled(seta, contact, CoupledSettings(f_n_min=min(f_n_min, -0.5)))
    region = coupled.adhesion_region(n=region_n, f_n_min=f_n_min)
    err = coupled.table.error
    return {"area": float(region.area), "robustness": float(region.robustness), "closed": float(region.closed),
            "criterion_error": float(max(err["criterion"], err["unresolved_criterion"])),
            "boundary_error": float(max(err["boundary"], err["unresolved_boundary"])),
            "table_converged": float(bool(err["converged"]))}


@dataclass(frozen=True)
class SweepResult:
    """A finished sweep: ``points`` (one dict per grid point: the swept values and the metrics, or an error),
    ``maps`` (metric -> array of ``spec.shape``, NaN where a point failed) and the files written."""

    spec: SweepSpec
    points: tuple
    maps: dict
    n_points: int
    n_resumed: int
    n_computed: int
    n_failed: int
    files: dict = field(default_factory=dict)
    rejected: tuple = ()  #: point files found but not used (schema, parameters or digest), with the reason


def _jobs(scene, spec):
    from .cache import cache_key

    jobs = []
    for p in spec.points():
        seta, contact = scene.seta, scene.contact
        for name, v in p.items():
            seta, contact = changed(seta, contact, name, v)
        args = (seta, contact, scene.fe.order, scene.fe.elements, scene.region_n, scene.f_n_min, spec.model)
        # a two-spring point keeps the key it had before sweeps had a model, so its files still resume
        extra = {"model": spec.model} if spec.model != "two-springs" else {}
        key = cache_key("sweep_point", seta=seta, contact=contact, order=scene.fe.order, elements=scene.fe.elements,
                        region_n=scene.region_n, f_n_min=scene.f_n_min, **extra)
        jobs.append((p, key, args))
    return jobs


def _point_digest(key: str, parameters: dict, result: dict) -> str:
    """SHA-256 of a point file's key, parameters and result, as strict JSON (NaN and inf as null)."""
    import hashlib

    return hashlib.sha256(json_text([key, parameters, result], indent=None).encode()).hexdigest()


def _check_point(doc, key: str, parameters: dict, model: str):
    """The result of a point file read back, or the reason it cannot be used (a str): the schema (an object with
    ``key``, ``parameters``, ``result`` and ``digest``; the result the metrics as numbers or null, or an
    ``error`` string), the key and parameters of this point, and the digest."""
    if not isinstance(doc, dict) or set(doc) != {"key", "parameters", "result", "digest"}:
        return "not a point file of this layout (key, parameters, result, digest)"
    if doc["key"] != key:
        return "key differs from its name"
    r = doc["result"]
    if not isinstance(r, dict):
        return f"result: expected an object, got {type(r).__name__}"
    if "error" in r:
        if set(r) != {"error"} or not isinstance(r["error"], str):
            return "result: an error entry must be {\"error\": message}"
    else:
        want = set(metrics(model)) | {"beta_f", "beta_m"}
        if set(r) != want:
            return f"result: expected the metrics {sorted(want)}, got {sorted(r)}"
        bad = [m for m, v in r.items() if not (v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)))]
        if bad:
            return f"result: {bad[0]} = {r[bad[0]]!r}, expected a number or null"
    if doc["parameters"] != parameters:
        return f"parameters {doc['parameters']!r} are not this point's {parameters!r}"
    if doc["digest"] != _point_digest(key, doc["parameters"], r):
        return "digest does not match (edited after it was written)"
    return ("ok", r)


def _load(path: str, key: str, parameters: dict, model: str):
    """``(result or None, reason or None)`` for the point file ``path``: ``(None, None)`` if there is none."""
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except FileNotFoundError:
        return None, None
    except OSError as exc:
        return None, f"unreadable ({exc.strerror})"
    try:
        doc = json.loads(text)
    except ValueError:
        return None, "not JSON"
    got = _check_point(doc, key, parameters, model)
    return (got[1], None) if isinstance(got, tuple) else (None, got)


def run_sweep(scene, out_dir, *, workers: int | None = None, scheduler: str | None = None, progress=None) -> SweepResult:
    """Run (or resume) the scene's sweep into ``out_dir``.

    Parameters
    ----------
    scene : calibration.scene.Scene
        With a ``[sweep]`` table.
    out_dir : path
        ``points/`` (one JSON per finished point), ``sweep.json``, ``sweep.csv`` and ``sweep.png`` go here.
    workers : int or None
        Local processes (default: all cores, ``os.cpu_count()``); 1 runs in this process.
    scheduler : str or None
        Address of a Dask distributed scheduler (needs the optional ``distributed`` package).
    progress : callable or None
        ``progress("sweep", done, total)`` after each point.
    """
    from common.io import write_text

    if scene.sweep is None:
        raise ValueError(f"{scene.source}: no [sweep] table")
    if workers is not None:
        validate.count("workers", workers, 1)
    spec = sweep_spec(scene)
    jobs = _jobs(scene, spec)
    pdir = os.path.join(str(out_dir), "points")
    os.makedirs(pdir, exist_ok=True)
    results: dict[int, dict] = {}
    todo, rejected = [], []
    for i, (p, key, args) in enumerate(jobs):
        path = os.path.join(pdir, f"{key[:32]}.json") if key else None
        result, reason = _load(path, key, p, spec.model) if key else (None, None)
        if reason is not None:
            rejected.append(f"{os.path.basename(path)}: {reason}")
        if result is not None and "error" not in result:  # failed points are tried again
            results[i] = result
        else:
            todo.append(i)
    n_resumed = len(results)
    total = len(jobs)

    def done(i, result):
        p, key, _ = jobs[i]
        plain = json.loads(json_text(result, indent=None))  # as a resumed point reads back: NaN and inf as null
        results[i] = plain
        if key:
            write_text(os.path.join(pdir, f"{key[:32]}.json"),
                       json_text({"key": key, "parameters": p, "result": plain,
                                  "digest": _point_digest(key, p, plain)}, indent=None))
        if progress is not None:
            progress("sweep", len(results), total)

    if todo:
        if scheduler is not None:
            _run_dask(scheduler, jobs, todo, done)
        else:
            _run_local(workers or os.cpu_count() or 1, jobs, todo, done)
    return _finish(scene, spec, jobs, results, n_resumed, len(todo), out_dir, tuple(rejected))


def _in_process(args) -> dict:
    """A point computed here, an unexpected failure recorded as that point's error as :func:`_outcome` records a
    worker's (an interruption, not an ``Exception``, still stops the sweep)."""
    try:
        return evaluate_point(*args)
    except Exception as exc:  # noqa: BLE001 - recorded per point, retried on resume
        return {"error": f"{type(exc).__name__}: {exc}"}


def _run_local(workers: int, jobs, todo, done) -> None:
    if workers == 1 or len(todo) == 1:
        for i in todo:
            done(i, _in_process(jobs[i][2]))
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # the first point here: its one-off costs (imports, first-call set-up, ~0.1 s) are then inherited by the
    # forked workers instead of being paid again in each
    done(todo[0], _in_process(jobs[todo[0]][2]))
    rest = todo[1:]
    with ProcessPoolExecutor(max_workers=min(workers, len(rest))) as pool:
        futures = {pool.submit(evaluate_point, *jobs[i][2]): i for i in rest}
        for fut in as_completed(futures):
            done(futures[fut], _outcome(fut))


def _run_dask(address: str, jobs, todo, done) -> None:
    try:
        from distributed import Client, as_completed
    except ImportError as exc:
        raise ValueError(f"--scheduler {address!r} needs the optional package 'distributed' (pip install "
                         "'seta[dask]' or pip install distributed)") from exc
    with Client(address) as client:
        futures = {client.submit(evaluate_point, *jobs[i][2], pure=False): i for i in todo}
        for fut in as_completed(futures):
            done(futures[fut], _outcome(fut))


def _outcome(fut) -> dict:
    """A finished future's result; an unexpected failure (a crashed worker, a bug) becomes that point's error,
    so the other points still finish and are saved."""
    try:
        return fut.result()
    except Exception as exc:  # noqa: BLE001 - recorded per point, retried on resume
        return {"error": f"{type(exc).__name__}: {exc}"}


def _cell(v) -> str:
    """A CSV cell: empty for null, a quoted string for a message, else the exact float."""
    if v is None:
        return ""
    if isinstance(v, str):
        return json.dumps(v)
    return repr(float(v))


def _finish(scene, spec, jobs, results, n_resumed, n_computed, out_dir, rejected=()) -> SweepResult:
    from common.io import write_text

    points = []
    names = metrics(spec.model)
    maps = {m: np.full(spec.shape, np.nan) for m in names}
    for i, (p, _, _) in enumerate(jobs):
        r = results[i]
        points.append({**p, **r})
        idx = np.unravel_index(i, spec.shape)
        for m in names:
            if r.get(m) is not None:
                maps[m][idx] = r[m]
    n_failed = sum("error" in r for r in results.values())
    files = {}
    doc = {"scene": scene.source, "parameters": list(spec.names), "values": [list(v) for v in spec.values],
           "metrics": list(names), "model": spec.model, "model_description": MODELS[spec.model], "points": points,
           "n_failed": n_failed}

    files["json"] = write_text(os.path.join(str(out_dir), "sweep.json"), json_text(doc, indent=1))
    cols = list(spec.names) + list(names) + ["error"]
    lines = [",".join(cols)] + [",".join(_cell(p.get(c)) for c in cols) for p in points]
    files["csv"] = write_text(os.path.join(str(out_dir), "sweep.csv"), "\n".join(lines) + "\n")
    if len(spec.names) <= 2:
        files["figure"] = sweep_figure(spec, maps, os.path.join(str(out_dir), "sweep.png"),
                                       f"{scene.source} ({spec.model} region)")
    return SweepResult(spec, tuple(points), maps, len(jobs), n_resumed, n_computed, n_failed, files, rejected)


def sweep_figure(spec: SweepSpec, maps: dict, path: str, title: str = "") -> str:
    """Lines (one swept parameter) or colour maps (two) of eta, k_c, k_t, area and robustness."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from reduced.figures.draw import save

    shown = ("eta", "k_c", "k_t", "area", "robustness")
    fig, axes = plt.subplots(1, len(shown), figsize=(3.2 * len(shown), 3.0), dpi=110)
    unit = lambda n: f"{n} ({PARAMETERS[n].unit})"  # noqa: E731
    x = np.asarray(spec.values[0])
    for ax, m in zip(axes, shown):
        if len(spec.names) == 1:
            ax.plot(x, np.ma.masked_invalid(maps[m]), "o-")
            ax.set_xlabel(unit(spec.names[0]))
        else:
            y = np.asarray(spec.values[1])
            # open regions (area inf, robustness NaN) and failed points are left blank
            mesh = ax.pcolormesh(y, x, np.ma.masked_invalid(maps[m]), shading="nearest", cmap="viridis")
            fig.colorbar(mesh, ax=ax)
            ax.set_xlabel(unit(spec.names[1]))
            ax.set_ylabel(unit(spec.names[0]))
        ax.set_title(m, fontsize=9)
    fig.suptitle(f"Sweep: {title}", fontsize=9)
    fig.tight_layout()
    return save(fig, path)
