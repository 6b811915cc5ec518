"""Atomic file output: write to a temporary file in the target folder, then rename over the target,
so an interrupted run never leaves a half-written file behind. Used by every package's writers."""
from __future__ import annotations

import os
import tempfile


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
    fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=ext, dir=folder)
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


def json_text(obj, indent: int | None = 2) -> str:
    """Strict JSON (RFC 8259) of ``obj``: NaN and infinities become ``null``, numpy scalars plain numbers."""
    import json
    import math

    import numpy as np

    def clean(v):
        if isinstance(v, (np.floating, np.integer)):
            v = v.item()
        if isinstance(v, np.ndarray):
            v = v.tolist()
        if isinstance(v, float):
            return v if math.isfinite(v) else None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [clean(x) for x in v]
        return v

    return json.dumps(clean(obj), indent=indent, allow_nan=False)
