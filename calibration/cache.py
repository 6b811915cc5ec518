"""A content-addressed cache of the FE work (linear stiffnesses, large-deflection paths).

The key is the SHA-256 of a canonical JSON of everything the result depends on: the seta and contact
parameters, the solver settings, the package version and a digest of the ``fem`` sources (so that an edited
solver never serves a stale result). Entries are JSON files written atomically, each with a digest: the SHA-256
of its key, kind and value. An entry read back is used only if it is a JSON object of this layout whose key,
kind and digest match and whose value decodes into the result type (a schema check by the reader); anything
else — unreadable, another layout, a value edited after it was written (``K_c x 2``, ``states = []``) — is a
miss, counted in ``Cache.rejected`` with the reason, recomputed and overwritten; never used, never fatal.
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


#: the layout of an entry: {"format", "key", "kind", "value", "digest"}
FORMAT = 2


def digest(key: str, kind: str, value) -> str:
    """SHA-256 of an entry's key, kind and value (canonical JSON)."""
    return hashlib.sha256(json.dumps([key, kind, value], sort_keys=True, allow_nan=False).encode()).hexdigest()


class Cache:
    """JSON entries under ``directory`` (``None``: a cache that never hits and stores nothing).

    ``hits`` and ``misses`` count the look-ups, by kind; ``rejected`` lists, by kind, why an entry present on
    disk was not used (it is recomputed and overwritten)."""

    def __init__(self, directory=None):
        self.directory = None if directory is None else Path(directory)
        self.hits: dict[str, int] = {}
        self.misses: dict[str, int] = {}
        self.rejected: dict[str, list] = {}

    def _path(self, kind: str, key: str) -> Path:
        return self.directory / f"{kind}-{key[:32]}.json"

    def _check(self, kind: str, key: str):
        """The entry's value, or the reason it cannot be used (a str) — ``None`` if there is no entry."""
        try:
            with open(self._path(kind, key), encoding="utf-8") as fh:
                text = fh.read()
        except FileNotFoundError:
            return None
        except OSError as exc:
            return f"unreadable ({exc.strerror})"
        try:
            doc = json.loads(text)
        except ValueError:
            return "not JSON"
        if not isinstance(doc, dict) or doc.get("format") != FORMAT or set(doc) != {"format", "key", "kind",
                                                                                     "value", "digest"}:
            return f"not an entry of layout {FORMAT}"
        if doc["key"] != key or doc["kind"] != kind:
            return "key or kind differs from its name"
        try:
            ok = doc["digest"] == digest(key, kind, doc["value"])
        except (TypeError, ValueError):
            ok = False
        if not ok:
            return "digest does not match the value (edited after it was written)"
        return ("ok", doc["value"])

    def get(self, kind: str, key: str | None):
        """The stored value (a JSON-ready object) or ``None`` (a miss; see ``rejected``)."""
        value = None
        if self.directory is not None and key is not None:
            got = self._check(kind, key)
            if isinstance(got, tuple):
                value = got[1]
            elif isinstance(got, str):
                self.reject(kind, got)
        counter = self.misses if value is None else self.hits
        counter[kind] = counter.get(kind, 0) + 1
        return value

    def reject(self, kind: str, reason: str) -> None:
        """Record that an entry of ``kind`` was not used (the reader's schema check failed, or :meth:`get`'s);
        a hit counted for it becomes a miss."""
        self.rejected.setdefault(kind, []).append(reason)
        if reason.startswith("schema:") and self.hits.get(kind):
            self.hits[kind] -= 1
            self.misses[kind] = self.misses.get(kind, 0) + 1

    def put(self, kind: str, key: str | None, value) -> None:
        """Store a JSON-ready ``value`` atomically (no-op without a directory or key)."""
        if self.directory is None or key is None:
            return
        from common.io import write_text

        doc = {"format": FORMAT, "key": key, "kind": kind, "value": value, "digest": digest(key, kind, value)}
        write_text(str(self._path(kind, key)), json.dumps(doc, allow_nan=False))


def decoded(cache: Cache, kind: str, doc, decode):
    """``decode(doc)`` for a value :meth:`Cache.get` returned, or ``None`` (rejected, with the reason) if it
    does not decode: the schema check of an entry read back."""
    if doc is None:
        return None
    try:
        return decode(doc)
    except Exception as exc:  # noqa: BLE001 - any failure to decode means: not usable, recompute
        cache.reject(kind, f"schema: {type(exc).__name__}: {exc}")
        return None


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
    """Inverse of :func:`to_json` for the dataclass ``cls``; raises ``ValueError`` unless ``doc`` has exactly the
    fields of ``cls`` with values of the types they were written with (numbers, arrays, tuples, dicts)."""
    names = {f.name for f in dataclasses.fields(cls)}
    if not isinstance(doc, dict) or set(doc) != names:
        raise ValueError(f"{cls.__name__} entry: expected the fields {sorted(names)}, got "
                         f"{sorted(doc) if isinstance(doc, dict) else type(doc).__name__}")
    kw = {k: _unplain(v) for k, v in doc.items()}
    if "events" in kw:
        kw["events"] = tuple(kw["events"])
    return cls(**kw)


def cached(cache: Cache, kind: str, cls, compute, *, decode=None, encode=None, **inputs):
    """``compute()`` through the cache: the stored ``cls`` instance if the inputs' key is present.

    ``decode(doc)`` and ``encode(result)`` replace the dataclass JSON of ``cls`` for results that have their own
    (``decode`` raises ``ValueError``, ``KeyError`` or ``TypeError`` on a damaged entry, which is then recomputed)."""
    key = cache_key(kind, **inputs)
    decode = decode or (lambda doc: _checked(from_json(cls, doc)))
    result = decoded(cache, kind, cache.get(kind, key), decode)
    if result is not None:
        return result
    result = compute()
    cache.put(kind, key, (encode or to_json)(result))
    return result


def _checked(result):
    """``result`` if its numeric fields have the types a fresh computation gives (floats, float arrays,
    non-empty sequences where it has sequences); else ``ValueError``."""
    for f in dataclasses.fields(result):
        v = getattr(result, f.name)
        if isinstance(v, bool) or v is None or isinstance(v, (str, dict)):
            continue
        if isinstance(v, (int, float)):
            continue
        if isinstance(v, np.ndarray):
            if v.dtype.kind != "f":
                raise ValueError(f"{f.name}: expected a float array, got {v.dtype}")
            continue
        if isinstance(v, tuple) and not v and f.name not in ("events",):
            raise ValueError(f"{f.name}: expected a non-empty sequence, got ()")
    return result


def default_cache_dir(out_dir) -> str:
    """``OUT/.cache``: the cache lives beside the outputs unless ``--cache DIR`` says otherwise."""
    return os.path.join(str(out_dir), ".cache")
