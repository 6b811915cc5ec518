"""Fig. 3.6a: the two-torsional-spring seta (red; eta = 0.1, k_c = 0.0375, k_t = 5) against the single
spring (blue; k = 0.0375), theta0 = 45 deg, lam = 10: much broader tangential range at small f_n."""
import math

from reduced import GeckoSeta, SpringSeta

LAM, TH0 = 10, math.pi / 4


def compute(fine=False):
    n = 1000 if fine else 200
    return {"gecko": GeckoSeta(TH0, LAM, 0.0375, eta=0.1, k_t=5).adhesion_region(n=n),
            "single": SpringSeta(TH0, LAM, 0.0375).adhesion_region(n=n)}


DATA = compute()


def plot(data, path):
    from .draw import region_figure

    rows = [(data["gecko"], "red", "two springs: eta = 0.1, k_c = 0.0375, k_t = 5", "-"),
            (data["single"], "blue", "single spring: k = 0.0375", "-")]
    return region_figure(rows, "Fig. 3.6a: two-spring vs single-spring seta, theta0 = 45 deg, lam = 10", path,
                         xlim=(-1.0, 3.0))


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_6a.png"))
