"""A content-addressed cache of the FE work (linear stiffnesses, large-deflection paths).

The key is the SHA-256 of a canonical JSON of everything the result depends on: the seta and contact
parameters, the solver settings, the package version and a digest of the ``fem`` sources (so that an edited
solver never serves a stale result). Entries are JSON files written atomically; a corrupt entry is
treated as a miss and overwritten.
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np


@functools.lru_cache(maxsize=1)
def code_version() -> str:
    """The installed package version and a digest of the ``fem`` package sources (``fem.continuum`` included)."""
    try:
        from importlib.metadata import version

        v = version("seta")
    except Exception:  # not installed: the source digest still identifies the code
        v = "unknown"
    import fem

    h = hashlib.sha256()
    root = Path(fem.__file__).parent
    for p in sorted(root.rglob("*.py")):
        h.update(str(p.relative_to(root)).encode())
        h.update(p.read_bytes())
    return f"{v}+fem.{h.hexdigest()[:16]}"


def _canonical(value):
    """JSON-ready canonical form of a parameter value, or raise TypeError if it cannot be keyed."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _canonical(getattr(value, f.name)) for f in dataclasses.fields(value) if f.init}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, (bool, str)) or value is None:
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return repr(float(value))  # exact: repr round-trips a float
    raise TypeError(f"cannot key a {type(value).__name__}")


def cache_key(kind: str, **inputs) -> str | None:
    """Hex key of ``inputs`` (dataclasses, numbers, strings, tuples) for the result ``kind``; ``None`` if an
    input cannot be keyed (e.g. a profile given as a Python callable) — such results are not cached."""
    try:
        doc = {"kind": kind, "code": code_version(), "inputs": _canonical(inputs)}
    except TypeError:
        return None
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()


class Cache:
    """JSON entries under ``directory`` (``None``: a cache that never hits and stores nothing).

    ``hits`` and ``misses`` count the look-ups, by kind."""

    def __init__(self, directory=None):
        self.directory = None if directory is None else Path(directory)
        self.hits: dict[str, int] = {}
        self.misses: dict[str, int] = {}

    def _path(self, kind: str, key: str) -> Path:
        return self.directory / f"{kind}-{key[:32]}.json"

    def get(self, kind: str, key: str | None):
        """The stored value (a JSON-ready object) or ``None``."""
        value = None
        if self.directory is not None and key is not None:
            try:
                with open(self._path(kind, key), encoding="utf-8") as fh:
                    doc = json.load(fh)
                if doc.get("key") == key:
                    value = doc["value"]
            except (OSError, ValueError, KeyError):
                value = None
        counter = self.misses if value is None else self.hits
        counter[kind] = counter.get(kind, 0) + 1
        return value

    def put(self, kind: str, key: str | None, value) -> None:
        """Store a JSON-ready ``value`` atomically (no-op without a directory or key)."""
        if self.directory is None or key is None:
            return
        from common.io import write_text

        write_text(str(self._path(kind, key)), json.dumps({"key": key, "kind": kind, "value": value}))


# --- (de)serialisation of the fem results ---------------------------------------------------------
def _plain(v):
    if isinstance(v, np.ndarray):
        return {"__array__": [None if not math.isfinite(x) else float(x) for x in v.ravel()], "shape": list(v.shape)}
    if isinstance(v, (np.floating, float)):
        return float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _unplain(v):
    if isinstance(v, dict) and "__array__" in v:
        return np.array([np.nan if x is None else x for x in v["__array__"]], dtype=float).reshape(v["shape"])
    if isinstance(v, dict):
        return {k: _unplain(x) for k, x in v.items()}
    return v


def to_json(result) -> dict:
    """A :class:`fem.Stiffness` or :class:`fem.StiffnessPath` as a JSON-ready dict (exact floats)."""
    return {f.name: _plain(getattr(result, f.name)) for f in dataclasses.fields(result)}


def from_json(cls, doc: dict):
    """Inverse of :func:`to_json` for the dataclass ``cls``."""
    kw = {k: _unplain(v) for k, v in doc.items()}
    if "events" in kw:
        kw["events"] = tuple(kw["events"])
    return cls(**kw)


def cached(cache: Cache, kind: str, cls, compute, **inputs):
    """``compute()`` through the cache: the stored ``cls`` instance if the inputs' key is present."""
    key = cache_key(kind, **inputs)
    doc = cache.get(kind, key)
    if doc is not None:
        try:
            return from_json(cls, doc)
        except (TypeError, ValueError):
            pass  # an entry of an older layout: recompute and overwrite
    result = compute()
    cache.put(kind, key, to_json(result))
    return result


def default_cache_dir(out_dir) -> str:
    """``OUT/.cache``: the cache lives beside the outputs unless ``--cache DIR`` says otherwise."""
    return os.path.join(str(out_dir), ".cache")
