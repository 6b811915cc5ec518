"""Inverse design: which taper and modulus give the thesis's eta = 0.1 and k_c = 0.0375 (Fig. 3.6)?

The default tokay seta has eta ~ 0.29, k_c ~ 0.026 (``seta calibrate``). eta depends only on how the compliance is
distributed along the seta (here the taper), k_c also on the modulus. ``design(...)`` answers for given bounds;
with keratin's modulus (1.45-1.75 GPa, Peattie et al. 2007) the targets are not feasible, with a free modulus
they are (``python examples/calibrate_design.py``).
"""
import dataclasses

from calibration.design import DesignSpec, design
from calibration.scene import FESettings, default_scene


def thesis_targets(modulus_bounds=(1.45e9, 1.75e9), taper_bounds=(0.05, 1.0), elements: int = 16, starts: int = 2):
    """Design the default seta's taper and root modulus for eta = 0.1, k_c = 0.0375 (docs/model.md, Fig. 3.6)."""
    scene = dataclasses.replace(default_scene(), fe=FESettings(elements=elements))
    spec = DesignSpec("targets", {"eta": 0.1, "k_c": 0.0375},
                      {"taper": taper_bounds, "modulus": modulus_bounds}, tolerance=1e-3, starts=starts)
    return design(scene, spec)


if __name__ == "__main__":
    from _output import run

    for bounds in ((1.45e9, 1.75e9), (0.5e9, 50e9)):
        r = run("examples/calibrate_design.py", thesis_targets, bounds)
        print(f"modulus in [{bounds[0]:.3g}, {bounds[1]:.3g}] Pa: {r.message}")
        print("  parameters:", {k: f"{v:.4g}" for k, v in r.parameters.items()})
        print("  achieved:", {k: f"{v:.4g}" for k, v in r.achieved.items()})
