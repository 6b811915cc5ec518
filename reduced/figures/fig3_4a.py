"""Fig. 3.4a: adhesion region of a nonlinear spring against the linear k = 0.0375 (theta0 = 45 deg, lam = 10).
k1 = 0.0375, k2 = 1, k3 = 1: the asymmetric term folds the moment-rotation curve, so a
flattening load snaps the seta down (reported by the model; the region is evaluated on the branch from zero)."""
from . import _nonlinear

K = (0.0375, 1.0, 1.0)


def compute(fine=False):
    return _nonlinear.compute(K, fine)


DATA = compute()


def plot(data, path):
    return _nonlinear.plot(data, path, "a")


if __name__ == "__main__":
    print(plot(compute(fine=True), "fig3_4a.png"))
