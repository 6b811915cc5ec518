"""Calibration scenes: a TOML file with the seta, its contact, the reduced models and the outputs wanted.

Layout (every table but ``[seta]`` optional; unknown keys, wrong types and missing values are errors that
name the key and the file)::

    [seta]      # fem.tables: shape, length, arc_angle_deg, chord_angle_deg, section, diameter, modulus, ...
    [contact]   # fem.tables: sigma_ad, pad_width, pad_depth (required when an output needs the calibration);
                # friction_coefficient, adhesion_load: the sliding limit (default none; docs/model.md)
    [models]    # calibrated = ["padded", "coupled", "gecko", "spring", "spring_nl"] ; thesis = true/false
                # ("padded": the coupled seta on the 2-D level's linear junction, built on the last
                # [model_error] mesh; calibration.pipeline.fe_padded); padded_elements = the P3 elements of
                # its coupled table's beam, the junction's tip spring at its end (default the coupled seta's 8)
    [thesis]    # the thesis-parameter reduced model: theta0_deg, lam, k_c, eta, k_t (docs/model.md, Fig. 3.6)
    [outputs]   # wanted = ["stiffness", "fit", "region", "thesis_region", "energy", "robustness", "vtk", "model_error",
                #           "report"]
    [fe]        # order, elements (the beam mesh), fit_levels, fit_max_rotation_deg (Eq. 5 fit)
    [region]    # n, f_n_min
    [energy]    # f_t = [lo, hi], f_n = [lo, hi], n = [n_t, n_n]
    [sweep]     # see calibration.sweep
    [design]    # see calibration.design
    [array]     # see calibration.array (`seta array`)
    [model_error]  # meshes = [[n_along, n_across, n_pad], ...] coarse -> fine, rays, beam, workers
                   # (output "model_error": the reduced models against the 1-D beam + pad and the 2-D model,
                   # error against run time; any section, a circle as its equivalent strip)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

from common import validate
from common.toml import check_keys, get_names, get_number, get_pair, loads_toml, read_toml
from fem import Contact, Seta
from common.friction import NO_SLIDING, FrictionLaw
from fem.tables import contact_from_table, friction_from_table, seta_from_table

#: outputs a scene can ask for (``[outputs] wanted``)
OUTPUTS = ("stiffness", "fit", "region", "thesis_region", "energy", "robustness", "vtk", "report", "model_error")
#: calibrated reduced models (``[models] calibrated``)
MODELS = ("gecko", "spring", "spring_nl", "coupled", "padded")

_TABLES = {"seta", "contact", "models", "thesis", "outputs", "fe", "region", "energy", "sweep", "design",
           "model_error", "array"}


@dataclass(frozen=True)
class ThesisParameters:
    """The reduced model with the thesis's parameters (docs/model.md, "Parameters used by the thesis figures").

    ``theta0`` in rad; ``k_c``, ``eta``, ``k_t`` dimensionless (Fig. 3.6: 45 deg, lam 10, 0.0375, 0.1, 5)."""

    theta0: float = math.radians(45.0)
    lam: float = 10.0
    k_c: float = 0.0375
    eta: float = 0.1
    k_t: float = 5.0

    def model(self):
        """The :class:`reduced.GeckoSeta` with these parameters."""
        from reduced import GeckoSeta

        return GeckoSeta(self.theta0, self.lam, self.k_c, eta=self.eta, k_t=self.k_t)


@dataclass(frozen=True)
class FESettings:
    """Beam discretisation and the large-deflection fit range (Eq. 5).

    ``order``: element order 1..8; ``elements``: count (None: fem's default for the order);
    ``fit_levels``: guided-tip load levels per sign; ``fit_max_rotation_deg``: the fit spans chord rotations up to
    about this (the levels are set from the linear stiffness)."""

    order: int = 2
    elements: int | None = 32
    fit_levels: int = 6
    fit_max_rotation_deg: float = 25.0

    def __post_init__(self):
        validate.count("order", self.order, 1, 8)
        if self.elements is not None:
            validate.count("elements", self.elements, 1)
        validate.count("fit_levels", self.fit_levels, 2, 100)
        validate.number("fit_max_rotation_deg", self.fit_max_rotation_deg, 0.0, 60.0, lo_open=True)


@dataclass(frozen=True)
class ModelErrorSettings:
    """The model-error study (``calibration.model_error.hierarchy``): 2-D meshes ``(n_along, n_across, n_pad)``
    from coarse to fine (the last is the reference, the change from the one before it its error bar), boundary
    rays, whether to include the 1-D beam + pad (and its error estimate on twice the elements), and worker
    processes of the 2-D level. Defaults: the reference 40 x 4 + 4, with 20 x 2 + 2 for its error bar — chosen by
    measurement on the default seta (docs/calibration.md, "The model error in every run"): a few seconds, and an
    error bar a small fraction of the differences between the models. Any section: a circle reaches the 2-D level
    as its equivalent strip (docs/detachment.md, "The real seta")."""

    meshes: tuple = ((20, 2, 2), (40, 4, 4))
    rays: int = 48
    beam: bool = True
    workers: int = 2

    def __post_init__(self):
        if not self.meshes:
            raise validate.expected("meshes", "at least one 2-D mesh", self.meshes)
        for m in self.meshes:
            if not (len(m) == 3 and all(isinstance(v, int) and v >= 1 for v in m) and m[0] >= 4):
                raise validate.expected("meshes", "[n_along >= 4, n_across >= 1, n_pad >= 1] integers", m)
        validate.count("rays", self.rays, 4, 1000)
        validate.count("workers", self.workers, 1, 256)


@dataclass(frozen=True)
class Scene:
    """A parsed scene (see the module docstring). ``source`` names the file in messages and reports."""

    seta: Seta
    contact: Contact | None
    outputs: tuple = ("stiffness", "fit", "region", "thesis_region", "energy", "robustness", "vtk", "model_error",
                      "report")
    calibrated: tuple = ("gecko", "spring", "spring_nl")
    padded_elements: int | None = None
    thesis: ThesisParameters | None = field(default_factory=ThesisParameters)
    fe: FESettings = field(default_factory=FESettings)
    region_n: int = 200
    f_n_min: float = -0.5
    energy_f_t: tuple = (-0.5, 2.0)
    energy_f_n: tuple = (-0.5, 1.05)
    energy_n: tuple = (121, 81)
    sweep: dict | None = None
    design: dict | None = None
    array: dict | None = None
    model_error: ModelErrorSettings = field(default_factory=ModelErrorSettings)
    friction: FrictionLaw = NO_SLIDING
    source: str = "<scene>"

    def __post_init__(self):
        bad = [o for o in self.outputs if o not in OUTPUTS]
        if bad:
            raise validate.expected(f"{self.source}: outputs", f"names from {', '.join(OUTPUTS)}", bad)
        bad = [m for m in self.calibrated if m not in MODELS]
        if bad:
            raise validate.expected(f"{self.source}: calibrated models", f"names from {', '.join(MODELS)}", bad)
        if "thesis_region" in self.outputs and self.thesis is None:
            raise ValueError(f"{self.source}: output 'thesis_region' needs [models] thesis = true")
        if self.needs_calibration() and self.contact is None:
            raise ValueError(f"{self.source}: no [contact] table, but the outputs "
                             f"{[o for o in self.outputs if o not in ('thesis_region', 'robustness', 'report')]!r} need one")

        if "model_error" in self.outputs and self.contact is None:
            raise ValueError(f"{self.source}: output 'model_error' needs a [contact] table")

    def wants(self, output: str) -> bool:
        """True if the scene asks for ``output`` (one of :data:`OUTPUTS`)."""
        return output in self.outputs

    def needs_calibration(self) -> bool:
        """True if any requested output needs the FE-calibrated reduced parameters."""
        return any(o in self.outputs for o in ("stiffness", "fit", "region", "energy", "vtk"))


def parse_scene(data: dict, source: str = "<scene>") -> Scene:
    """Build a :class:`Scene` from a parsed TOML document; every error names ``source`` and the key."""
    check_keys(data, _TABLES, source)
    if "seta" not in data:
        raise ValueError(f"{source}: no [seta] table")
    seta = seta_from_table(data["seta"], source)
    contact = contact_from_table(data["contact"], source) if "contact" in data else None
    kw: dict[str, Any] = dict(seta=seta, contact=contact, source=source)
    if "contact" in data:
        kw["friction"] = friction_from_table(data["contact"], source)

    w = f"{source}: [models]"
    t = check_keys(data.get("models", {}), {"calibrated", "thesis", "padded_elements"}, w)
    kw["calibrated"] = get_names(t, "calibrated", w, MODELS, Scene.calibrated)
    if "padded_elements" in t:
        if "padded" not in kw["calibrated"]:
            raise ValueError(f"{w}: key 'padded_elements' sets the padded seta's beam mesh, but 'padded' is not in "
                             "'calibrated'")
        # the P3 elements of the padded seta's table (calibration.pipeline.padded_settings; its tip spring is exact
        # on every mesh; the range is the one the key had when it set the elements of the retired soft tip)
        kw["padded_elements"] = get_number(t, "padded_elements", w, None, lo=2, hi=1024, integer=True)
    want_thesis = validate.flag(f"{w}: key 'thesis'", t.get("thesis", True))

    w = f"{source}: [thesis]"
    t = check_keys(data.get("thesis", {}), {"theta0_deg", "lam", "k_c", "eta", "k_t"}, w)
    d = ThesisParameters()
    kw["thesis"] = ThesisParameters(
        theta0=math.radians(get_number(t, "theta0_deg", w, math.degrees(d.theta0), lo=0.0, hi=90.0, lo_open=True)),
        lam=get_number(t, "lam", w, d.lam, lo=0.0, lo_open=True),
        k_c=get_number(t, "k_c", w, d.k_c, lo=0.0, lo_open=True),
        eta=get_number(t, "eta", w, d.eta, lo=0.0, lo_open=True),
        k_t=get_number(t, "k_t", w, d.k_t, lo=0.0, lo_open=True),
    ) if want_thesis else None

    w = f"{source}: [outputs]"
    t = check_keys(data.get("outputs", {}), {"wanted"}, w)
    outputs = get_names(t, "wanted", w, OUTPUTS, Scene.outputs)
    if kw["thesis"] is None:
        outputs = tuple(o for o in outputs if o != "thesis_region") if "wanted" not in t else outputs
    kw["outputs"] = outputs

    w = f"{source}: [fe]"
    t = check_keys(data.get("fe", {}), {"order", "elements", "fit_levels", "fit_max_rotation_deg"}, w)
    d = FESettings()
    elements = t.get("elements", d.elements)
    if elements is not None:
        elements = get_number(t, "elements", w, d.elements, lo=1, hi=100000, integer=True)
    try:
        kw["fe"] = FESettings(order=get_number(t, "order", w, d.order, lo=1, hi=8, integer=True), elements=elements,
                              fit_levels=get_number(t, "fit_levels", w, d.fit_levels, lo=2, hi=100, integer=True),
                              fit_max_rotation_deg=get_number(t, "fit_max_rotation_deg", w, d.fit_max_rotation_deg,
                                                              lo=0.0, hi=60.0, lo_open=True))
    except ValueError as exc:
        raise ValueError(f"{w}: {exc}") from exc

    w = f"{source}: [region]"
    t = check_keys(data.get("region", {}), {"n", "f_n_min"}, w)
    kw["region_n"] = get_number(t, "n", w, Scene.region_n, lo=8, hi=20000, integer=True)
    kw["f_n_min"] = get_number(t, "f_n_min", w, Scene.f_n_min, lo=-10.0, hi=0.99)

    w = f"{source}: [energy]"
    t = check_keys(data.get("energy", {}), {"f_t", "f_n", "n"}, w)
    kw["energy_f_t"] = get_pair(t, "f_t", w, Scene.energy_f_t)
    kw["energy_f_n"] = get_pair(t, "f_n", w, Scene.energy_f_n)
    kw["energy_n"] = get_pair(t, "n", w, Scene.energy_n, integer=True)
    for key in ("f_t", "f_n"):
        lo, hi = kw[f"energy_{key}"]
        if not lo < hi:
            raise validate.expected(f"{w}: key {key!r}", "[low, high] with low < high", [lo, hi])
    if min(kw["energy_n"]) < 2 or max(kw["energy_n"]) > 2000:
        raise validate.expected(f"{w}: key 'n'", "two integers in [2, 2000]", list(kw["energy_n"]))

    w = f"{source}: [model_error]"
    t = check_keys(data.get("model_error", {}), {"meshes", "rays", "beam", "workers"}, w)
    d = ModelErrorSettings()
    meshes = t.get("meshes", [list(m) for m in d.meshes])
    if not (isinstance(meshes, list) and meshes and all(isinstance(m, list) for m in meshes)):
        raise validate.expected(f"{w}: key 'meshes'", "a list of [n_along, n_across, n_pad] lists", meshes)
    beam = validate.flag(f"{w}: key 'beam'", t.get("beam", d.beam))
    try:
        kw["model_error"] = ModelErrorSettings(
            meshes=tuple(tuple(m) for m in meshes), beam=beam,
            rays=get_number(t, "rays", w, d.rays, lo=4, hi=1000, integer=True),
            workers=get_number(t, "workers", w, d.workers, lo=1, hi=256, integer=True))
    except ValueError as exc:
        raise ValueError(f"{w}: {exc}") from exc

    for name in ("sweep", "design", "array"):
        if name in data:
            if not isinstance(data[name], dict):
                raise ValueError(f"{source}: [{name}]: expected a table, got {type(data[name]).__name__}")
            kw[name] = data[name]
    scene = Scene(**kw)
    # parse now so that a bad [sweep] / [design] fails when the scene is read, not half-way through a run
    if scene.sweep is not None:
        from .sweep import sweep_spec

        sweep_spec(scene)
    if scene.design is not None:
        from .design import design_spec

        design_spec(scene)
    if scene.array is not None:
        from .array import array_spec

        array_spec(scene.array, source)
    return scene


def parse_scene_text(text: str, source: str = "<scene>") -> Scene:
    """Parse and validate scene TOML given as a string (``source`` names it in messages)."""
    return parse_scene(loads_toml(text, source), source)


def load_scene(path) -> Scene:
    """Read and validate a scene TOML file (see the module docstring)."""
    return parse_scene(read_toml(path), str(path))


def default_scene_text() -> str:
    """The TOML text of the embedded default scene (a tokay seta, ``calibration/default_scene.toml``)."""
    return resources.files("calibration").joinpath("default_scene.toml").read_text(encoding="utf-8")


def default_scene() -> Scene:
    """The embedded default scene (what ``seta run`` runs with no argument)."""
    return parse_scene_text(default_scene_text(), "default_scene.toml (embedded)")


def default_array_scene_text() -> str:
    """The TOML text of the embedded default array scene (``calibration/default_array_scene.toml``, `seta array`)."""
    return resources.files("calibration").joinpath("default_array_scene.toml").read_text(encoding="utf-8")


def default_array_scene() -> Scene:
    """The embedded default array scene (what ``seta array`` runs with no argument)."""
    return parse_scene_text(default_array_scene_text(), "default_array_scene.toml (embedded)")
