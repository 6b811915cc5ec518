"""Atomic file output: write to a temporary file in the target folder, then rename over the target,
so an interrupted run never leaves a half-written file behind. Used by every package's writers."""
from __future__ import annotations

import os
import tempfile


#: every temporary file the writer makes is named ``.{base}.seta-tmp.XXXXXXXX{ext}`` beside its target
TEMP_MARK = ".seta-tmp."
#: glob of those names (``fnmatch``/``glob`` syntax), for clean-up and for tests that look for leftovers
TEMP_GLOB = f".*{TEMP_MARK}*"


def is_temporary(name: str) -> bool:
    """True if the file name ``name`` (no folder) is one of the writer's temporary files."""
    import fnmatch

    return fnmatch.fnmatchcase(os.path.basename(name), TEMP_GLOB)


def temporaries(folder) -> list[str]:
    """The writer's temporary files under ``folder`` (recursively): leftovers of a killed write."""
    out = []
    for root, _dirs, files in os.walk(os.fspath(folder)):
        out.extend(os.path.join(root, f) for f in files if is_temporary(f))
    return sorted(out)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic(path, writer) -> str:
    """Call ``writer(tmp)`` on a fresh temporary path beside ``path`` (same suffix), then move it into place
    with the permissions a plain ``open`` would give; on any failure the temporary file is removed.
    Returns ``path`` as a string."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    base, ext = os.path.splitext(os.path.basename(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{base}{TEMP_MARK}", suffix=ext, dir=folder)
    os.close(fd)
    try:
        writer(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    return path


def write_text(path, text: str) -> str:
    """Write ``text`` (UTF-8) to ``path`` atomically; returns ``path``."""
    return write_bytes(path, text.encode("utf-8"))


def write_bytes(path, data: bytes) -> str:
    """Write ``data`` to ``path`` atomically; returns ``path``."""
    def writer(tmp):
        with open(tmp, "wb") as fh:
            fh.write(data)

    return atomic(path, writer)


def _clean(obj):
    """``obj`` with numpy scalars and arrays as plain numbers and lists, NaN and infinities as ``None``."""
    import math

    import numpy as np

    def walk(v):
        if isinstance(v, (np.floating, np.integer)):
            v = v.item()
        if isinstance(v, np.ndarray):
            v = v.tolist()
        if isinstance(v, float):
            return v if math.isfinite(v) else None
        if isinstance(v, dict):
            return {k: walk(x) for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [walk(x) for x in v]
        return v

    return walk(obj)


def json_text(obj, indent: int | None = 2) -> str:
    """Strict JSON (RFC 8259) of ``obj``: NaN and infinities become ``null``, numpy scalars plain numbers.

    A document without numpy arrays, numpy integers or non-finite numbers is encoded as it is (numpy floats are
    floats: the encoder writes them as :func:`_clean` would); any other is walked by :func:`_clean` first. The walk
    is in pure Python: about 0.1 s on a coupled seta's table, which the first way skips."""
    import json

    try:
        return json.dumps(obj, indent=indent, allow_nan=False)
    except (TypeError, ValueError):  # a value JSON has no word for as it stands: clean it, then encode (or refuse)
        return json.dumps(_clean(obj), indent=indent, allow_nan=False)
