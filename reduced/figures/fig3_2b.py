"""Fig. 3.2b: robustness (radius of the largest circle in the f_n >= 0 region) against the canting angle,
for several dimensionless stiffnesses, lam = 10. More oblique and softer setae are more robust — down to
about 20 deg: at 15 deg the softest seta (k = 0.0375) falls below k = 0.075 and below its own value at
22 deg (seen in this figure's data; not analysed further)."""
import math

import numpy as np

from reduced import RigidSeta, SpringSeta

LAM = 10
STIFFNESSES = (0.0375, 0.075, 0.15, 0.3)


def compute(fine=False):
    angles = np.linspace(15, 85, 36 if fine else 12)
    n = 600 if fine else 150
    rob = {k: np.array([SpringSeta(math.radians(a), LAM, k).adhesion_region(n=n, f_n_min=0).robustness
                        for a in angles]) for k in STIFFNESSES}
    rob["rigid"] = np.array([RigidSeta(math.radians(a), LAM).adhesion_region(n=n, f_n_min=0).robustness
                             for a in angles])
    return {"theta0_deg": angles, "robustness": rob}


DATA = compute()


def plot(data, path):
    from ._draw import new_axes, save

    fig, ax = new_axes(f"Fig. 3.2b: robustness vs canting angle, single spring, lam = {LAM}")
    for key, r in data["robustness"].items():
        label = "rigid" if key == "rigid" else f"k = {key}"
        ax.plot(data["theta0_deg"], r, "o-" if key != "rigid" else "k--", ms=3, label=label)
    ax.set_xlabel(r"canting angle $\theta_0$ (deg)")
    ax.set_ylabel("robustness (largest inscribed radius, dimensionless force)")
    ax.legend(fontsize=8)
    return save(fig, path)


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_2b.png"))
