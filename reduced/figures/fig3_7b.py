"""Fig. 3.7b: energy map of the two-spring seta (theta0 = 45 deg, lam = 10, k_c = 0.0375, eta = 0.1, k_t = 5).
k_t = 5 (soft in tension): same region shape, much more stored energy, and a low-energy unloading path."""
from . import _energy

ETA, K_T = 0.1, 5


def compute(fine=False):
    return _energy.compute(ETA, K_T, fine)


DATA = compute()


def plot(data, path):
    return _energy.plot(data, path, "b")


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_7b.png"))
