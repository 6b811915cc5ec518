"""Output locations checked before work starts, so that computed results are never lost to a bad path."""
from __future__ import annotations

import errno
import os
import tempfile


def writable_folder(path) -> str:
    """Create the folder ``path`` (and its parents) and check a file can be written in it; returns it.

    Raises the ``OSError`` the file system gives (``NotADirectoryError``, ``PermissionError``, name too long,
    read-only, full), with ``filename`` set, before any work is done.
    """
    path = os.fspath(path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise NotADirectoryError(errno.ENOTDIR, "exists and is not a folder", path)
    os.makedirs(path, exist_ok=True)
    try:
        with tempfile.NamedTemporaryFile(dir=path, prefix=".seta-check-"):
            pass
    except OSError as exc:
        if exc.filename is None or str(exc.filename).startswith(os.path.join(path, ".seta-check-")):
            exc.filename = path
        raise
    return path


def writable_file(path) -> str:
    """Check that the file ``path`` can be written (its folder is created); returns it."""
    path = os.fspath(path)
    if os.path.isdir(path):
        raise IsADirectoryError(errno.EISDIR, "is a folder, expected a file name", path)
    writable_folder(os.path.dirname(os.path.abspath(path)))
    return path
