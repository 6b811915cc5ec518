"""The branch solver (reduced/branch.py) on loads along the chord just past the buckling load, where the residual
``R ~ x^3`` nearly vanishes along a stretch and the march can only creep by its root-free lengths, against ordinary
loads measured in the same run (2,000 random loads on the same seta).

    python bench/bench_branch.py [--repeat 9]

The figure to compare between runs is the ratio of one along-chord load's time to one ordinary load's.
"""
from __future__ import annotations

import math
import platform

import numpy as np
from scipy.optimize import brentq

from reduced import GeckoSeta
from reduced.branch import radial_branch, residual
from timing import Parser, at_least, median_time

SETA = GeckoSeta(math.pi / 4, 10, 0.0375, eta=0.1, k_t=5)  # Fig. 3.7b parameters
RELS = (1e-10, 1e-8, 1e-6, 1e-4)


def buckling_load(seta) -> float:
    """The compression along the chord at which ``dR/dx(0) = 0``."""
    sp, th0, kt = seta.spring_law, seta.theta0, seta.k_t
    return brentq(lambda F: residual(0.0, -F * math.cos(th0), -F * math.sin(th0), th0, kt, sp)[1], 0.1, 1.0,
                  xtol=1e-15)


def main(argv=None) -> None:
    ap = Parser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=at_least(1), default=9, help="timed repeats per case (median)")
    args = ap.parse_args(argv)
    sp, th0, kt = SETA.spring_law, SETA.theta0, SETA.k_t
    rng = np.random.default_rng(1)
    f, phi = rng.uniform(0.0, 1.5, 2000), rng.uniform(-math.pi, math.pi, 2000)
    ft, fn = f * np.cos(phi), f * np.sin(phi)
    base = median_time(lambda: radial_branch(sp, th0, ft, fn, kt), args.repeat) / ft.size
    print(f"# {platform.node()} python {platform.python_version()}; median of {args.repeat}")
    print(f"ordinary load (2,000 random, |f| <= 1.5): {base * 1e6:.1f} us a load")
    Fc = buckling_load(SETA)
    print("| along the chord, (1 + rel) x buckling | time a load | ratio to an ordinary load |")
    print("|---|---:|---:|")
    for rel in RELS:
        F = Fc * (1 + rel)
        a, b = np.array([-F * math.cos(th0)]), np.array([-F * math.sin(th0)])
        t = median_time(lambda: radial_branch(sp, th0, a, b, kt), args.repeat)
        print(f"| {rel:.0e} | {t * 1e3:.2f} ms | {t / base:.0f} |")


if __name__ == "__main__":
    main()
