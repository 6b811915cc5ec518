"""Shared by Fig. 3.4a and 3.4b: a nonlinear spring (Eq. 5) against the linear k = 0.0375, theta0 = 45 deg."""
import math

from reduced import SpringSeta

LAM, TH0, K_LIN = 10, math.pi / 4, 0.0375


def compute(k, fine=False):
    n = 600 if fine else 120
    return {"k": k, "nonlinear": SpringSeta(TH0, LAM, k).adhesion_region(n=n, f_n_min=-0.5),
            "linear": SpringSeta(TH0, LAM, K_LIN).adhesion_region(n=n, f_n_min=-0.5)}


def plot(data, path, tag):
    from .draw import region_figure

    k1, k2, k3 = data["k"]
    rows = [(data["nonlinear"], "red", f"nonlinear k1 = {k1}, k2 = {k2}, k3 = {k3}", "-"),
            (data["linear"], "blue", f"linear k = {K_LIN}", "-")]
    return region_figure(rows, f"Fig. 3.4{tag}: nonlinear spring (Eq. 5), theta0 = 45 deg, lam = {LAM}", path,
                         xlim=(-0.5, 2.5))
