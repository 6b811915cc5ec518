"""Fig. 3.2b: robustness (radius of the largest circle in the f_n >= 0 region) against the canting angle,
for several dimensionless stiffnesses, lam = 10. More oblique and softer setae are more robust. Where
``theta0 <= 1/(6 lam k)`` (25.5 deg for k = 0.0375) the region is open: at f_n = 0 the pad would need more rotation
than the seta has before it lies flat, so it never lets go and the region is unbounded in f_t; the robustness is then
not defined and the curve stops (marked on the axis)."""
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
    from .draw import new_axes, save

    fig, ax = new_axes(f"Fig. 3.2b: robustness vs canting angle, single spring, lam = {LAM}")
    for key, r in data["robustness"].items():
        label = "rigid" if key == "rigid" else f"k = {key}"
        line, = ax.plot(data["theta0_deg"], r, "o-" if key != "rigid" else "k--", ms=3, label=label)
        if key != "rigid" and 1 / (6 * LAM * key) > np.radians(data["theta0_deg"][0]):
            ax.axvline(np.degrees(1 / (6 * LAM * key)), color=line.get_color(), ls=":", lw=0.8)
    ax.set_xlabel(r"canting angle $\theta_0$ (deg)")
    ax.set_ylabel("robustness (largest inscribed radius, dimensionless force)")
    ax.legend(fontsize=8, title="dotted: theta0 = 1/(6 lam k), open below", title_fontsize=7)
    return save(fig, path)


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_2b.png"))
