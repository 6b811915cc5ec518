"""One run, one folder state: a run of the main job is written into a fresh sibling folder and swapped in whole.

``seta run --out OUT`` writes every file into ``.OUT.seta-run-PID-XXXXXX`` beside ``OUT`` (same file system),
adds ``manifest.json`` (the run id and the SHA-256 of every file), carries over what in ``OUT`` is not an
output of the previous run (the cache ``.cache``, files of the user's) as hard links, and exchanges the two
folders in one ``renameat2(RENAME_EXCHANGE)`` (Linux; elsewhere two renames). A run killed at any point
leaves ``OUT`` as the previous complete run or the new complete run, never a mix: everything unfinished lives
in the sibling, which the next run removes (its process is gone), together with any temporary file of the
atomic writer (:data:`common.io.TEMP_GLOB`) left in ``OUT``. ``summary.json`` carries the same run id as the
manifest, so a reader can check that a folder is one run: :func:`verify`. The one exception is an ``OUT`` that
holds the working directory (``--out .``): it is not swapped but filled in place, the manifest last, so that a
killed run there is detectable (no manifest) rather than prevented.
"""
from __future__ import annotations

import ctypes
import fnmatch
import hashlib
import json
import os
import secrets
import shutil

#: marks the sibling folders a run writes into
STAGING_MARK = ".seta-run-"
#: the manifest every run writes last
MANIFEST = "manifest.json"
#: names of the main job's outputs (a folder written before manifests existed is recognised by these)
OUTPUT_NAMES = ("summary.json", "stiffness.json", "stiffness.csv", "fit.json", "fit.png", "region_*.csv",
                "region_*.json", "regions.png", "robustness.json", "energy.png", "energy.npz", "vtk",
                "shapes.png", "model_error.md", "model_error.png", "report.md", "report.html", MANIFEST)


def new_run_id() -> str:
    """A fresh run id: the process id and 48 random bits."""
    return f"{os.getpid()}-{secrets.token_hex(6)}"


def staging_dir(out_dir: str, run_id: str) -> str:
    """The sibling folder a run with ``run_id`` writes into."""
    parent, name = os.path.split(os.path.abspath(out_dir))
    return os.path.join(parent, f".{name}{STAGING_MARK}{run_id}")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale(out_dir: str) -> list[str]:
    """Remove what killed runs left: sibling staging folders whose process is gone and, unless another run
    on ``out_dir`` is alive, the atomic writer's temporary files inside ``out_dir``. Returns what it removed."""
    from common.io import temporaries

    parent, name = os.path.split(os.path.abspath(out_dir))
    removed, busy = [], False
    prefix = f".{name}{STAGING_MARK}"
    for entry in os.listdir(parent) if os.path.isdir(parent) else ():
        if not entry.startswith(prefix):
            continue
        try:
            pid = int(entry[len(prefix):].split("-")[0])
        except ValueError:
            continue
        if pid != os.getpid() and _alive(pid):
            busy = True
            continue
        shutil.rmtree(os.path.join(parent, entry), ignore_errors=True)
        removed.append(os.path.join(parent, entry))
    if not busy and os.path.isdir(out_dir):
        for path in temporaries(out_dir):
            try:
                os.remove(path)
                removed.append(path)
            except OSError:
                pass
    return removed


def sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def manifest(folder: str, run_id: str) -> dict:
    """``{"run_id", "files": {relative path: sha256}}`` of every file under ``folder``."""
    files = {}
    for root, _dirs, names in os.walk(folder):
        for n in names:
            p = os.path.join(root, n)
            files[os.path.relpath(p, folder).replace(os.sep, "/")] = sha256(p)
    return {"run_id": run_id, "files": dict(sorted(files.items()))}


def _previous_outputs(out_dir: str) -> set:
    """Top-level names in ``out_dir`` that belong to the previous run (by its manifest, else by name)."""
    names = set()
    try:
        with open(os.path.join(out_dir, MANIFEST), encoding="utf-8") as fh:
            doc = json.load(fh)
        names |= {f.split("/")[0] for f in doc.get("files", {})} if isinstance(doc, dict) else set()
    except (OSError, ValueError, AttributeError):
        pass
    for entry in os.listdir(out_dir):
        if any(fnmatch.fnmatchcase(entry, pat) for pat in OUTPUT_NAMES):
            names.add(entry)
    return names


def _link_tree(src: str, dst: str) -> None:
    """Hard-link (copy where links fail) the file or folder ``src`` to ``dst``."""
    if os.path.isdir(src) and not os.path.islink(src):
        os.makedirs(dst, exist_ok=True)
        for entry in os.listdir(src):
            _link_tree(os.path.join(src, entry), os.path.join(dst, entry))
        return
    try:
        os.link(src, dst, follow_symlinks=False)
    except OSError:
        shutil.copy2(src, dst, follow_symlinks=False)


def _exchange(a: str, b: str) -> bool:
    """Swap two paths atomically (Linux ``renameat2``); False where the system cannot."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    return fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0


def _holds_cwd(out_dir: str) -> bool:
    cwd = os.path.realpath(os.getcwd())
    out = os.path.realpath(out_dir)
    return cwd == out or cwd.startswith(out + os.sep)


def _move_in(stage: str, out_dir: str, previous: set) -> None:
    """The fallback for a folder that holds the working directory (swapping it would leave the shell in a removed
    folder): the previous run's outputs and the manifest removed first, then each new entry renamed in, the
    manifest last. A kill in between leaves no manifest, so :func:`verify` reports the folder as no one run."""
    for entry in sorted(previous, key=lambda e: e != MANIFEST):
        p = os.path.join(out_dir, entry)
        if os.path.isdir(p) and not os.path.islink(p):
            shutil.rmtree(p, ignore_errors=True)
        elif os.path.lexists(p):
            os.remove(p)
    for entry in sorted(os.listdir(stage), key=lambda e: e == MANIFEST):
        os.replace(os.path.join(stage, entry), os.path.join(out_dir, entry))
    shutil.rmtree(stage, ignore_errors=True)


def commit(stage: str, out_dir: str, run_id: str) -> None:
    """Write the manifest into ``stage``, carry over the non-output entries of ``out_dir`` and swap ``stage``
    in as ``out_dir``; the previous folder is removed. A folder that holds the working directory is not swapped
    (:func:`_move_in`)."""
    from common.io import json_text, write_text

    write_text(os.path.join(stage, MANIFEST), json_text(manifest(stage, run_id)))
    if not os.path.isdir(out_dir):
        os.rename(stage, out_dir)
        return
    previous = _previous_outputs(out_dir)
    if _holds_cwd(out_dir):
        _move_in(stage, out_dir, previous)
        return
    for entry in os.listdir(out_dir):
        if entry not in previous and not os.path.exists(os.path.join(stage, entry)):
            _link_tree(os.path.join(out_dir, entry), os.path.join(stage, entry))
    if not _exchange(stage, out_dir):
        old = stage + ".old"
        os.rename(out_dir, old)
        os.rename(stage, out_dir)
        stage = old
    shutil.rmtree(stage, ignore_errors=True)


def verify(out_dir: str) -> list[str]:
    """Problems that make ``out_dir`` not one complete run (empty list: it is one): a missing manifest, files
    whose hash differs or that are missing, and a ``summary.json`` of another run."""
    try:
        with open(os.path.join(out_dir, MANIFEST), encoding="utf-8") as fh:
            doc = json.load(fh)
    except (OSError, ValueError) as exc:
        return [f"{MANIFEST}: {exc}"]
    problems = []
    for rel, digest in doc.get("files", {}).items():
        p = os.path.join(out_dir, rel)
        if not os.path.isfile(p):
            problems.append(f"{rel}: missing")
        elif sha256(p) != digest:
            problems.append(f"{rel}: changed since the run")
    try:
        with open(os.path.join(out_dir, "summary.json"), encoding="utf-8") as fh:
            rid = json.load(fh).get("run_id")
        if rid != doc.get("run_id"):
            problems.append(f"summary.json: run {rid!r}, manifest: run {doc.get('run_id')!r}")
    except (OSError, ValueError):
        pass
    return problems
