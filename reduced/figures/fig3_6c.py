"""Fig. 3.6c: base two-spring seta (dashed black; lam = 10, eta = 0.1, k_c = 0.0375, k_t = 5), k_g halved
(red: eta = 0.2) and k_c doubled at constant eta (blue). The region shrinks as eta and k_c grow."""
import dataclasses
import math

from reduced import GeckoSeta

BASE = GeckoSeta(math.pi / 4, 10, 0.0375, eta=0.1, k_t=5)


def compute(fine=False):
    n = 1000 if fine else 200
    return {"base": BASE.adhesion_region(n=n),
            "k_g / 2": dataclasses.replace(BASE, k_g=BASE.k_g / 2, eta=None).adhesion_region(n=n),
            "2 k_c": dataclasses.replace(BASE, k_c=2 * BASE.k_c, k_g=None).adhesion_region(n=n)}


DATA = compute()


def plot(data, path):
    from .draw import region_figure

    rows = [(data["k_g / 2"], "red", "k_g halved (eta = 0.2)", "-"),
            (data["2 k_c"], "blue", "k_c doubled (k_c = 0.075, eta = 0.1)", "-"),
            (data["base"], "black", "base: eta = 0.1, k_c = 0.0375, k_t = 5", "--")]
    return region_figure(rows, "Fig. 3.6c: effect of eta and k_c, theta0 = 45 deg, lam = 10", path,
                         xlim=(-1.0, 3.0))


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_6c.png"))
