"""The thesis figures 3.2, 3.4, 3.6 and 3.7 recomputed with the reduced models (docs/model.md parameters).

Each module computes its data at import, at a small resolution (``DATA``), and draws it with
``plot(data, path)``; ``compute(fine=True)`` gives the publication resolution. ``python -m
reduced.figures.fig3_2a`` writes one PNG; ``seta figures`` writes them all. Importing this package does
not import matplotlib; drawing does.
"""
from __future__ import annotations

import importlib
import os

FIGURES = ("fig3_2a", "fig3_2b", "fig3_4a", "fig3_4b", "fig3_6a", "fig3_6b", "fig3_6c",
           "fig3_7a", "fig3_7b", "fig3_7c")


def make(name: str, out_dir: str, fine: bool = False) -> str:
    """Compute and draw figure ``name`` into ``out_dir``; returns the PNG path."""
    if name not in FIGURES:
        raise ValueError(f"figure: expected one of {', '.join(FIGURES)}, got {name!r}")
    mod = importlib.import_module(f"{__name__}.{name}")
    data = mod.compute(fine=fine) if fine else mod.DATA
    path = os.path.join(out_dir, f"{name}.png")
    mod.plot(data, path)
    return path
