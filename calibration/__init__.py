"""calibration: from a real seta (curved-beam FE, ``fem``) to its reduced two-spring model and adhesion region.

Public API (imported on first use, so ``import calibration`` and the ``seta`` shell stay light)::

    from calibration import load_scene, default_scene, parse_scene, Scene     # scenes (TOML)
    from calibration import fit_eq5, Calibration, Eq5Fit                     # reduced parameters, Eq. 5 fit
    from calibration import compute, run, Results                            # the main job (cached)
    from calibration import run_sweep, DesignSpec                            # sweeps, inverse design
    from calibration.calibrate import calibrate    # FE stiffnesses -> reduced parameters
    from calibration.design import design          # (the functions share their module's name: import them from it)

Everything ``seta run / calibrate / sweep / design`` does is one of these calls (``calibration.commands``).
"""
from __future__ import annotations

from common.version import __version__  # noqa: F401 - the package version

_LAZY = {
    "load_scene": "calibration.scene", "default_scene": "calibration.scene", "parse_scene": "calibration.scene", "parse_scene_text": "calibration.scene",
    "Scene": "calibration.scene",
    "fit_eq5": "calibration.calibrate", "Calibration": "calibration.calibrate",
    "Eq5Fit": "calibration.calibrate",
    "compute": "calibration.pipeline", "run": "calibration.pipeline", "Results": "calibration.pipeline",
    "run_sweep": "calibration.sweep", "DesignSpec": "calibration.design",
}
__all__ = list(_LAZY)


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'calibration' has no attribute {name!r}")
