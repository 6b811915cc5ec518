"""The version of seta: the installed distribution's, or pyproject.toml's beside the source (not installed)."""
from __future__ import annotations


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("seta")
    except metadata.PackageNotFoundError:
        import os
        import re

        path = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "pyproject.toml")
        try:
            with open(path, encoding="utf-8") as fh:
                m = re.search(r'^version\s*=\s*"([^"]+)"', fh.read(), re.M)
        except OSError:
            m = None
        return m.group(1) if m else "unknown"


__version__ = _version()
