"""Fig. 3.4b: adhesion region of a nonlinear spring against the linear k = 0.0375 (theta0 = 45 deg, lam = 10).
k1 = k2 = 0, k3 = 1: a seta that is free at small rotation and stiffens at large rotation."""
from . import _nonlinear

K = (0.0, 0.0, 1.0)


def compute(fine=False):
    return _nonlinear.compute(K, fine)


DATA = compute()


def plot(data, path):
    return _nonlinear.plot(data, path, "b")


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_4b.png"))
