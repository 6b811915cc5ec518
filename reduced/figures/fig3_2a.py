"""Fig. 3.2a: adhesion regions of the flexible (k = 0.0375) and the rigid seta, theta0 = 45 deg (red) and
30 deg (blue), lam = 10. Bending widens the narrow rigid wedge into a broad region under large loads."""
import math

from reduced import RigidSeta, SpringSeta

LAM, K = 10, 0.0375


def compute(fine=False):
    n = 1000 if fine else 200
    out = {}
    for deg in (45, 30):
        th = math.radians(deg)
        out[deg] = (SpringSeta(th, LAM, K).adhesion_region(n=n, f_n_min=-0.5),
                    RigidSeta(th, LAM).adhesion_region(n=n, f_n_min=-0.5))
    return out


DATA = compute()


def plot(data, path):
    from .draw import region_figure

    rows = []
    for deg, color in ((45, "red"), (30, "blue")):
        flex, rigid = data[deg]
        rows += [(flex, color, f"flexible, theta0 = {deg} deg", "-"), (rigid, color, f"rigid, theta0 = {deg} deg", "--")]
    return region_figure(rows, f"Fig. 3.2a: single spring k = {K} vs rigid, lam = {LAM}", path, xlim=(-0.5, 2.5))


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_2a.png"))
