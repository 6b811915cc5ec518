"""Fig. 3.7a: energy map of the two-spring seta (theta0 = 45 deg, lam = 10, k_c = 0.0375, eta = 0.1, k_t = 50).
k_t = 50 (stiff in tension): the low-energy detachment route needs large f_n and f_t."""
from . import _energy

ETA, K_T = 0.1, 50


def compute(fine=False):
    return _energy.compute(ETA, K_T, fine)


DATA = compute()


def plot(data, path):
    return _energy.plot(data, path, "a")


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_7a.png"))
