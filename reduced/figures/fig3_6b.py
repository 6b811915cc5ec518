"""Fig. 3.6b: two-spring regions for theta0 = 60 (orange), 45 (blue) and 35 deg (red); eta = 0.1,
k_c = 0.0375, k_t = 5, lam = 10."""
import math

from reduced import GeckoSeta

ANGLES = ((60, "orange"), (45, "blue"), (35, "red"))


def compute(fine=False):
    n = 1000 if fine else 200
    return {deg: GeckoSeta(math.radians(deg), 10, 0.0375, eta=0.1, k_t=5).adhesion_region(n=n)
            for deg, _ in ANGLES}


DATA = compute()


def plot(data, path):
    from .draw import region_figure

    rows = [(data[deg], color, f"theta0 = {deg} deg", "-") for deg, color in ANGLES]
    return region_figure(rows, "Fig. 3.6b: two springs, eta = 0.1, k_c = 0.0375, k_t = 5, lam = 10", path,
                         xlim=(-1.0, 3.5))


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_6b.png"))
