"""Fig. 3.7c: energy map of the two-spring seta (theta0 = 45 deg, lam = 10, k_c = 0.0375, eta = 0.05, k_t = 5).
eta = 0.05 (stiffer root), k_t = 5: a larger region but no low-energy detachment path."""
from . import _energy

ETA, K_T = 0.05, 5


def compute(fine=False):
    return _energy.compute(ETA, K_T, fine)


DATA = compute()


def plot(data, path):
    return _energy.plot(data, path, "c")


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_7c.png"))
