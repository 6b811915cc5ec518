"""What a run derives from its FE results with the reduced models — the adhesion regions (with their robustness
and largest chord strain), the energy map, the two springs' distance from the coupled seta — through the cache.
The padded seta's region is keyed like the coupled seta's (:func:`model_key`).

Each costs milliseconds to a few tenths of a second, but together they were most of a cached ``seta run`` (the
FE results and the figures come from the cache): a second run of the same scene recomputed every region. They
are deterministic functions of the model, the sampling and the code, so they are keyed by exactly that: the
model's parameters (a tabulated model by the digest of its table), the sampling, and :func:`derived_version` —
the digest of the ``reduced`` and ``common`` sources with the numpy and scipy versions. An edited model or
library never serves a stale region. Arrays are stored as their float64 bytes (exact, NaN and infinities
included); an entry that does not decode to what was stored is a miss, recomputed (:mod:`calibration.cache`).

A decoded region carries the robustness (when the entry has it) and largest chord strain the run that stored it
computed, so reading them computes nothing.
"""
from __future__ import annotations

import base64
import functools
import hashlib
import json
import math
import weakref

import numpy as np

from .cache import Cache, cached

#: the cache kinds of this module (the run's ``cache_hits`` count the FE work only)
KINDS = ("region", "energy_map", "region_comparison")


@functools.lru_cache(maxsize=1)
def derived_version() -> str:
    """Digest of the ``reduced`` and ``common`` sources, with the numpy and scipy versions they run on."""
    from pathlib import Path

    import scipy

    import common
    import reduced

    h = hashlib.sha256()
    for pkg in (reduced, common):
        root = Path(pkg.__file__).parent
        for p in sorted(root.rglob("*.py")):
            h.update(str(p.relative_to(root.parent)).encode())
            h.update(p.read_bytes())
    return f"numpy {np.__version__}, scipy {scipy.__version__}+src.{h.hexdigest()[:16]}"


#: model -> the digest of its table, taken once per model (the JSON of a coupled seta's table costs ~0.1 s)
_DIGESTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def table_digest(model) -> str:
    """SHA-256 of the canonical JSON (sorted keys) of a tabulated model's ``as_dict()``."""
    try:
        return _DIGESTS[model]
    except (KeyError, TypeError):
        pass
    digest = hashlib.sha256(json.dumps(model.as_dict(), sort_keys=True).encode()).hexdigest()
    try:
        _DIGESTS[model] = digest
    except TypeError:  # a model that cannot be weakly referenced: not remembered
        pass
    return digest


def model_key(model):
    """What identifies a reduced model in a key: its class and parameters, or its class and the digest of its
    table (:func:`table_digest`) for a tabulated model, whose arrays cannot be keyed one by one; a padded seta
    (:class:`reduced.padded.PaddedSeta`) by the digest of its coupled seta's table and that of the rest of its
    document (:func:`calibration.padded_codec.pad_document`)."""
    from reduced.padded import PaddedSeta

    if isinstance(model, PaddedSeta):
        from .padded_codec import pad_document

        try:
            rest = pad_document(model)
        except TypeError:  # a closed-form pad's criterion: its region is not cached (cache_key gives None)
            return {"class": type(model).__name__, "parameters": model}
        return {"class": type(model).__name__, "seta": table_digest(model.seta),
                "pad": hashlib.sha256(json.dumps(rest, sort_keys=True).encode()).hexdigest()}
    if hasattr(model, "as_dict"):
        return {"class": type(model).__name__, "digest": table_digest(model)}
    return {"class": type(model).__name__, "parameters": model}


def _array(a) -> dict:
    a = np.ascontiguousarray(a)
    if a.dtype.kind not in "fb":
        raise TypeError(f"cannot store a {a.dtype} array")
    data = a.astype("<f8" if a.dtype.kind == "f" else "|b1", copy=False)
    return {"dtype": a.dtype.kind, "shape": list(a.shape), "data": base64.b64encode(data.tobytes()).decode("ascii")}


def _unarray(doc) -> np.ndarray:
    kind, shape = doc["dtype"], tuple(int(n) for n in doc["shape"])
    if kind not in ("f", "b"):
        raise ValueError(f"dtype: expected 'f' or 'b', got {kind!r}")
    raw = base64.b64decode(str(doc["data"]).encode("ascii"), validate=True)
    a = np.frombuffer(raw, dtype="<f8" if kind == "f" else "|b1")
    if a.size != math.prod(shape):
        raise ValueError(f"data: {a.size} values for the shape {shape}")
    return a.reshape(shape).astype(float if kind == "f" else bool)  # a fresh, writable, native array


# --- adhesion regions --------------------------------------------------------------------------------------
def _region_fields() -> dict:
    """AdhesionRegion's fields but its model: name -> "array", "text" or "intervals" (how each is stored). Read from
    the dataclass, so that a field added to it is stored too (or, if it is of another kind, refused)."""
    import dataclasses

    from reduced.region import AdhesionRegion

    kinds = {}
    for f in dataclasses.fields(AdhesionRegion):
        if f.name != "model":
            kinds[f.name] = {"method": "text", "intervals": "intervals"}.get(f.name, "array")
    return kinds


def _encode_region(region, with_robustness: bool) -> dict:
    doc = {}
    for name, kind in _region_fields().items():
        v = getattr(region, name)
        if kind == "text":
            doc[name] = str(v)
        elif kind == "intervals":
            doc["interval_counts"] = [len(level) for level in v]
            doc[name] = _array(np.array([x for level in v for iv in level for x in iv], float))
        elif isinstance(v, np.ndarray):
            doc[name] = _array(v)
        else:
            raise TypeError(f"AdhesionRegion.{name}: cannot store a {type(v).__name__}")
    doc["max_strain"] = _array(np.array([region.max_strain], float))
    if with_robustness:
        doc["robustness"] = _array(np.array([region.robustness, *region.robustness_center], float))
    return doc


def _decode_region(doc, model):
    from reduced.region import AdhesionRegion

    fields = _region_fields()
    stored = set(doc) - {"interval_counts", "max_strain", "robustness"}
    if stored != set(fields):
        raise ValueError(f"expected the fields {sorted(fields)}, got {sorted(stored)}")
    kw = {name: _unarray(doc[name]) for name, kind in fields.items() if kind == "array"}
    n = kw["f_n"].shape
    if len(n) != 1 or any(a.shape != n for a in kw.values()):
        raise ValueError("arrays: expected one value per normal-load sample in each")
    flat, counts = _unarray(doc["intervals"]).tolist(), [int(c) for c in doc["interval_counts"]]
    if sum(counts) * 2 != len(flat) or (counts and len(counts) != n[0]):
        raise ValueError("intervals: expected (lo, hi) pairs, a count per normal-load sample")
    intervals, i = [], 0
    for c in counts:
        intervals.append(tuple((flat[i + 2 * j], flat[i + 2 * j + 1]) for j in range(c)))
        i += 2 * c
    region = AdhesionRegion(method=str(doc["method"]), model=model, intervals=tuple(intervals), **kw)
    (max_strain,) = _unarray(doc["max_strain"]).tolist()
    known = {"max_strain": max_strain}
    if "robustness" in doc:
        r, c_t, c_n = _unarray(doc["robustness"]).tolist()
        known["_robust"] = (r, (c_t, c_n))
    # the values the storing run computed, put where AdhesionRegion's cached properties keep theirs
    # (functools.cached_property: the instance __dict__, under the property's name)
    vars(region).update(known)
    return region


def region(model, n: int, f_n_min: float, cache: Cache | None, *, with_robustness: bool = True):
    """``model.adhesion_region(n=n, f_n_min=f_n_min)`` through ``cache``, with its largest chord strain and (if
    ``with_robustness``) its robustness computed before it is stored, so that a decoded region computes neither."""
    if cache is None or cache.directory is None:  # nothing to store: the region's properties stay lazy
        return model.adhesion_region(n=n, f_n_min=f_n_min)

    def compute():
        r = model.adhesion_region(n=n, f_n_min=f_n_min)
        r.max_strain  # noqa: B018 - computed here so that the entry holds it
        if with_robustness:
            r.robustness  # noqa: B018
        return r

    return cached(cache, "region", object, compute, decode=lambda doc: _decode_region(doc, model),
                  encode=lambda r: _encode_region(r, with_robustness), model=model_key(model), n=int(n),
                  f_n_min=float(f_n_min), robustness=bool(with_robustness), code=derived_version())


# --- the energy map ----------------------------------------------------------------------------------------
def energy_map(model, f_t, f_n, cache: Cache | None):
    """``model.energy_map(f_t, f_n)`` (the 1-D grid axes) through ``cache``."""
    import dataclasses

    from reduced.energy import EnergyMap

    def decode(doc):
        fields = [f.name for f in dataclasses.fields(EnergyMap)]
        if set(doc) != set(fields):
            raise ValueError(f"expected the fields {fields}")
        return EnergyMap(**{k: _unarray(doc[k]) for k in fields})

    def encode(e):
        return {f.name: _array(getattr(e, f.name)) for f in dataclasses.fields(e)}

    compute = lambda: model.energy_map(f_t, f_n)  # noqa: E731
    if cache is None or cache.directory is None:
        return compute()
    return cached(cache, "energy_map", object, compute, decode=decode, encode=encode, model=model_key(model),
                  f_t=[float(x) for x in f_t], f_n=[float(x) for x in f_n], code=derived_version())


# --- two regions compared ----------------------------------------------------------------------------------
def compared(poly_a, poly_b, f_n_min: float, cache: Cache | None) -> dict:
    """:func:`reduced.metrics.compare_regions` of two boundary polygons through ``cache`` (keyed by the digest
    of their float64 bytes)."""
    from reduced.metrics import compare_regions

    a, b = np.ascontiguousarray(poly_a, dtype=float), np.ascontiguousarray(poly_b, dtype=float)
    compute = lambda: compare_regions(a, b, f_n_min=f_n_min)  # noqa: E731
    if cache is None or cache.directory is None:
        return compute()

    def decode(doc):
        values = _unarray(doc["values"]).tolist()
        if list(doc["names"]) != ["area", "area_ref", "area_ratio", "iou", "max_distance"] or len(values) != 5:
            raise ValueError("expected area, area_ref, area_ratio, iou, max_distance")
        return dict(zip(doc["names"], values))

    def encode(c):
        names = ["area", "area_ref", "area_ratio", "iou", "max_distance"]
        return {"names": names, "values": _array(np.array([c[k] for k in names], float))}

    digest = {k: hashlib.sha256(p.tobytes() + repr(p.shape).encode()).hexdigest() for k, p in (("a", a), ("b", b))}
    return cached(cache, "region_comparison", dict, compute, decode=decode, encode=encode, polygons=digest,
                  f_n_min=float(f_n_min), code=derived_version())
