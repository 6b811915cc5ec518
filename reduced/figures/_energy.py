"""Shared by Fig. 3.7a-c: energy map, region and displacement contours of a two-spring seta."""
import math

import numpy as np

from reduced import GeckoSeta

F_T = (-0.5, 2.5)
F_N = (-0.5, 1.0)


def compute(eta, k_t, fine=False):
    model = GeckoSeta(math.pi / 4, 10, 0.0375, eta=eta, k_t=k_t)
    m = 512 if fine else 161
    emap = model.energy_map(np.linspace(*F_T, m), np.linspace(*F_N, m))
    return {"model": model, "map": emap, "region": model.adhesion_region(n=1000 if fine else 300)}


def plot(data, path, tag):
    from .draw import energy_figure

    m = data["model"]
    title = (f"Fig. 3.7{tag}: stored energy, theta0 = 45 deg, lam = {m.lam:g}, eta = {m.eta:g}, "
             f"k_c = {m.k_c:g} (k_g = {m.k_g:g}), k_t = {m.k_t:g}")
    return energy_figure(data["map"], data["region"], title, path)
