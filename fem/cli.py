"""``seta stiffness`` and ``seta solve``: the fem sub-commands (issue 3, item 9).

Registered by ``calibration/cli.py`` through :func:`add_parsers`.  Bad input raises ``ValueError``
(the shell turns it into an error message and exit code 2); this module is the only place that prints.
"""
from __future__ import annotations

import math

from common.io import json_text


def add_parsers(sub) -> None:
    """Register the ``stiffness`` and ``solve`` sub-commands on an ``argparse`` sub-parser set."""
    p = sub.add_parser("stiffness", help="linear stiffnesses of the seta in a scene (curved-beam FE)",
                       description="Linear chord-frame stiffnesses K_f, K_m, K_c, K_g, K_t, beta_f, beta_m, eta "
                                   "of the root-clamped seta of SCENE.toml, and their dimensionless values.")
    p.add_argument("scene", metavar="SCENE.toml")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--order", type=int, default=3,
                   help="element order (default 3: P2's round-off grows with refinement on slender setae)")
    p.add_argument("--elements", type=int, default=None, help="number of elements (default: per order)")
    p.set_defaults(func=run_stiffness)

    q = sub.add_parser("solve", help="large-deflection solve of the seta under dead chord-frame tip loads",
                       description="Root-clamped seta of SCENE.toml under dead tip loads in the chord frame: "
                                   "T > 0 stretches the chord, P > 0 and M > 0 raise the seta (increase theta).")
    q.add_argument("scene", metavar="SCENE.toml")
    q.add_argument("--tension", type=float, default=0.0, metavar="T", help="tip force along the chord (N)")
    q.add_argument("--shear", type=float, default=0.0, metavar="P", help="tip force perpendicular to the chord (N)")
    q.add_argument("--moment", type=float, default=0.0, metavar="M", help="tip moment (N m)")
    q.add_argument("--steps", type=int, default=10, help="initial number of load steps (adaptive; default 10)")
    q.add_argument("--tip", choices=("free", "guided", "pinned"), default="free", help="tip condition")
    q.add_argument("--order", type=int, default=2, help="element order (default 2)")
    q.add_argument("--elements", type=int, default=None, help="number of elements")
    q.add_argument("--vtk", metavar="DIR", default=None, help="write a .vtu per step and a .pvd series to DIR")
    q.add_argument("--png", metavar="FILE", default=None, help="write a PNG of the deformed shapes")
    q.add_argument("--json", action="store_true", help="print one JSON object")
    q.set_defaults(func=run_solve)


def run_stiffness(args) -> int:
    import time

    from .tables import load_scene_tables
    from .stiffnesses import stiffness

    import skfem  # noqa: F401 - imported before timing: ``seconds`` excludes imports

    seta, contact = load_scene_tables(args.scene)
    if args.order < 1 or args.order > 8:
        raise ValueError(f"--order = {args.order}: must be in [1, 8]")
    if args.elements is not None and args.elements < 1:
        raise ValueError(f"--elements = {args.elements}: must be >= 1")
    t0 = time.perf_counter()
    k = stiffness(seta, order=args.order, n_elements=args.elements)
    d = k.as_dict(contact)
    d["seconds"] = time.perf_counter() - t0  # the computation (model set-up and solves), imports excluded
    if args.json:
        print(json_text(d))
        return 0
    dl = d["dimensionless"]
    print(f"seta stiffness: {args.scene}  (P{k.order}, {k.n_elements} elements, {d['seconds'] * 1e3:.1f} ms)")
    print(f"  L0 = {k.chord_length * 1e6:.4g} um, theta0 = {math.degrees(k.theta0):.4g} deg")
    rows = [("K_f", "N m/rad", "k_f"), ("K_m", "N m/rad", "k_m"), ("K_c", "N m/rad", "k_c"),
            ("K_g", "N m/rad", "k_g"), ("K_t", "N/m", "k_t")]
    print(f"  {'':6s}{'value':>14s}  {'unit':8s}{'dimensionless':>15s}")
    for name, unit, dn in rows:
        print(f"  {name:6s}{d[name]:14.6e}  {unit:8s}{dl[dn]:15.6g}")
    print(f"  beta_f = {k.beta_f:.6g}, beta_m = {k.beta_m:.6g}, eta = {k.eta:.6g}, lam = {dl['lam']:.4g}")
    print(f"  guided-tip check: K_c direct = {k.K_c_direct:.6e}, K_g direct = {k.K_g_direct:.6e}")
    print("  couplings (C_ij / sqrt(C_ii C_jj)): "
          + ", ".join(f"{n} = {v:+.4f}" for n, v in k.couplings.items()))
    print(f"  Maxwell-Betti symmetry error: {k.symmetry_error:.2e}")
    return 0


def run_solve(args) -> int:
    from .tables import load_scene_tables
    from .solver import solve

    seta, _ = load_scene_tables(args.scene, require_contact=False)
    if args.steps < 1:
        raise ValueError(f"--steps = {args.steps}: must be >= 1")
    sol = solve(seta, args.tension, args.shear, args.moment, steps=args.steps, tip=args.tip, order=args.order,
                n_elements=args.elements)
    d = sol.as_dict()
    if args.vtk:
        d["vtk"] = sol.write_vtk(args.vtk)
    if args.png:
        d["png"] = sol.plot(args.png)
    if args.json:
        print(json_text(d))
        return 0
    print(f"seta solve: {args.scene}  T = {args.tension:g} N, P = {args.shear:g} N, M = {args.moment:g} N m, "
          f"tip {args.tip}")
    print(f"  chord_strain     = {sol.chord_strain:+.6e}")
    print(f"  chord_rotation   = {sol.chord_rotation:+.6e} rad ({math.degrees(sol.chord_rotation):+.3f} deg)")
    print(f"  tip_rotation     = {sol.tip_rotation:+.6e} rad ({math.degrees(sol.tip_rotation):+.3f} deg)")
    print(f"  tip_displacement = ({sol.tip_displacement[0]:+.6e}, {sol.tip_displacement[1]:+.6e}) m")
    print("  step  load factor  iterations  residual   det")
    for r in sol.log:
        print(f"  {r.step:4d}  {r.load_factor:11.6f}  {r.iterations:10d}  {r.residual:9.2e}  {r.det_sign:+d}")
    for e in sol.events:
        print(f"  instability: {e.kind} near load factor {e.load_factor:.6g} (between {e.between[0]:.6g} and "
              f"{e.between[1]:.6g})")
    for n in sol.notes:
        print(f"  note: {n}")
    if args.vtk:
        print(f"  VTK series: {d['vtk']}")
    if args.png:
        print(f"  PNG: {d['png']}")
    return 0
