"""``seta stiffness`` and ``seta solve``: the fem sub-commands (issue 3, item 9).

Registered by ``calibration/cli.py`` through :func:`add_parsers`.  Bad input raises ``ValueError``, work too large
for the machine ``common.errors.ResourceLimitError`` before it starts (the shell turns each into one line and an
exit code); this module is the only place that prints.  Element order and count default to the scene's ``[fe]``
table (as in ``seta run``), else to P3 with :data:`fem.clamped.DEFAULT_ELEMENTS`.
"""
from __future__ import annotations

import math

from common.io import json_text

#: order when neither the command line nor the scene's [fe] table gives one
DEFAULT_ORDER = 3
#: the path follower's step limit (fem.solve's max_steps)
MAX_STEPS = 2000


def add_parsers(sub) -> None:
    """Register the ``stiffness`` and ``solve`` sub-commands on an ``argparse`` sub-parser set."""
    p = sub.add_parser("stiffness", help="linear stiffnesses of the seta in a scene (curved-beam FE)",
                       description="Linear chord-frame stiffnesses K_f, K_m, K_c, K_g, K_t, beta_f, beta_m, eta "
                                   "of the root-clamped seta of SCENE.toml, and their dimensionless values.")
    p.add_argument("scene", metavar="SCENE.toml")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    _fe_options(p)
    p.set_defaults(func=run_stiffness)

    q = sub.add_parser("solve", help="large-deflection solve of the seta under dead chord-frame tip loads",
                       description="Root-clamped seta of SCENE.toml under dead tip loads in the chord frame: "
                                   "T > 0 stretches the chord, P > 0 and M > 0 raise the seta (increase theta).")
    q.add_argument("scene", metavar="SCENE.toml")
    q.add_argument("--tension", type=float, default=0.0, metavar="T", help="tip force along the chord (N)")
    q.add_argument("--shear", type=float, default=0.0, metavar="P", help="tip force perpendicular to the chord (N)")
    q.add_argument("--moment", type=float, default=0.0, metavar="M", help="tip moment (N m)")
    q.add_argument("--steps", type=int, default=10, help=f"initial number of load steps, adaptive, in [1, {MAX_STEPS}]")
    q.add_argument("--tip", choices=("free", "guided", "pinned"), default="free", help="tip condition")
    _fe_options(q)
    q.add_argument("--vtk", metavar="DIR", default=None,
                   help="write the ParaView series (physical frame, state file; docs/paraview.md) into DIR")
    q.add_argument("--png", metavar="FILE", default=None, help="write a PNG of the deformed shapes")
    q.add_argument("--allow-unstable", action="store_true",
                   help="return a final state on an unstable branch (with a warning) instead of stopping (exit 3)")
    q.add_argument("--no-error-estimate", action="store_true",
                   help="skip the error estimate (a second solve on twice the elements)")
    q.add_argument("--json", action="store_true", help="print one JSON object")
    q.set_defaults(func=run_solve)


def _fe_options(p) -> None:
    p.add_argument("--order", type=int, default=None,
                   help=f"element order in [1, 8] (default: the scene's [fe] order, else {DEFAULT_ORDER}: P2's "
                        "round-off grows with refinement on slender setae)")
    p.add_argument("--elements", type=int, default=None,
                   help="number of elements (default: the scene's [fe] elements, else fem's: stiffness adaptive to "
                        "1e-6 estimated relative error, solve 24 for P3)")


def fe_settings(args) -> tuple[int, int | None]:
    """``(order, elements)`` from the options, else the scene's ``[fe]`` table, else ``(3, None)``: ``None`` is
    fem's default (stiffness: adaptive to its tolerance; solve: :data:`fem.clamped.DEFAULT_ELEMENTS`)."""
    from common.toml import read_toml

    fe = read_toml(args.scene).get("fe", {})
    order = args.order if args.order is not None else fe.get("order", DEFAULT_ORDER)
    if isinstance(order, bool) or not isinstance(order, int) or not 1 <= order <= 8:
        raise ValueError(f"--order = {order!r}: expected an integer in [1, 8]")
    elements = args.elements if args.elements is not None else fe.get("elements")
    if elements is not None and (isinstance(elements, bool) or not isinstance(elements, int) or elements < 1):
        raise ValueError(f"--elements = {elements!r}: expected an integer >= 1")
    return order, elements


def memory_estimate(order: int, elements: int, steps: int = 0) -> float:
    """Bytes a beam solve needs (measured: 0.5 GB for P2 x 30000 elements and 10 steps, 66 MB for 100).

    About 7 kB per element and order for the model and its banded tangent, plus the fields kept for every
    converged step (14 arrays on ``order * elements + 1`` points)."""
    return 70e6 + order * elements * (7e3 + 120.0 * steps)


def check_size(order: int, elements: int | None, steps: int = 0) -> None:
    """Refuse a mesh (and step count) whose estimated memory this machine does not have, before any work."""
    from common.limits import check_memory

    from .clamped import default_elements

    if elements is None:
        elements = max(default_elements(order), 1024 if not steps else 0)  # the adaptive stiffness' cap
    check_memory(memory_estimate(order, elements, steps), f"--elements = {elements} at order {order}"
                 + (f" with {steps} steps" if steps else ""),
                 "use fewer elements (the defaults reach ~1e-8 relative on the stiffnesses; docs/fem.md)")


def sol_elements(sol, order: int, elements: int | None) -> int:
    """The element count a solve used (``elements``, or fem's default for the order)."""
    from .clamped import default_elements

    return default_elements(order) if elements is None else elements


def _print_warnings(result) -> None:
    for w in getattr(result, "warnings", ()) or ():
        print(f"  warning: {w}")


def run_stiffness(args) -> int:
    import time

    from .tables import load_scene_tables
    from .stiffnesses import stiffness

    import skfem  # noqa: F401 - imported before timing: ``seconds`` excludes imports

    from common.toml import read_toml

    seta, contact = load_scene_tables(args.scene)
    order, elements = fe_settings(args)
    check_size(order, elements)
    # no mesh asked for (option or [fe] elements): the adaptive default, to its stated tolerance
    adaptive = args.elements is None and "elements" not in read_toml(args.scene).get("fe", {})
    t0 = time.perf_counter()
    k = stiffness(seta, order=order, n_elements=None if adaptive else elements)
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
    print(f"  {'':6s}{'value':>14s}  {'unit':8s}{'dimensionless':>15s}  {'est. rel. error':>15s}")
    for name, unit, dn in rows:
        print(f"  {name:6s}{d[name]:14.6e}  {unit:8s}{dl[dn]:15.6g}  {k.errors[name]:15.1e}")
    print(f"  mesh: {k.mesh}" + (f", adaptive to tol = {k.tol:g}" if k.tol is not None else ""))
    print(f"  beta_f = {k.beta_f:.6g}, beta_m = {k.beta_m:.6g}, eta = {k.eta:.6g}, lam = {dl['lam']:.4g}")
    print(f"  guided-tip check: K_c direct = {k.K_c_direct:.6e}, K_g direct = {k.K_g_direct:.6e}")
    print("  couplings (C_ij / sqrt(C_ii C_jj)): "
          + ", ".join(f"{n} = {v:+.4f}" for n, v in k.couplings.items()))
    print(f"  Maxwell-Betti symmetry error: {k.symmetry_error:.2e}")
    _print_warnings(k)
    return 0


def run_solve(args) -> int:
    from .tables import load_scene_tables
    from .solver import solve

    from common.paths import writable_file, writable_folder

    seta, contact = load_scene_tables(args.scene, require_contact=False)
    if not 1 <= args.steps <= MAX_STEPS:
        raise ValueError(f"--steps = {args.steps}: expected an integer in [1, {MAX_STEPS}] (the path follower "
                         f"stops after {MAX_STEPS} steps)")
    order, elements = fe_settings(args)
    check_size(order, elements, args.steps)
    if args.vtk:
        writable_folder(args.vtk)
    if args.png:
        writable_file(args.png)
    sol = solve(seta, args.tension, args.shear, args.moment, steps=args.steps, tip=args.tip, order=order,
                n_elements=elements, error_estimate=not args.no_error_estimate, allow_unstable=args.allow_unstable)
    d = sol.as_dict()
    if args.vtk:
        d["vtk"] = sol.write_vtk(args.vtk, pad_width=None if contact is None else contact.pad_width)
    if args.png:
        d["png"] = sol.plot(args.png)
    if args.json:
        print(json_text(d))
        return 0
    from .vtk import beam_frame_points

    ref, cur = beam_frame_points(sol.states[-1], seta, 0.0)
    root = (cur[0, :2] - ref[0, :2])
    print(f"seta solve: {args.scene}  T = {args.tension:g} N, P = {args.shear:g} N, M = {args.moment:g} N m, "
          f"tip {args.tip}  (P{order}, {sol_elements(sol, order, elements)} elements; rotations > 0 raise the seta)")
    print(f"  chord_strain     = {sol.chord_strain:+.6e}")
    print(f"  chord_rotation   = {sol.chord_rotation:+.6e} rad ({math.degrees(sol.chord_rotation):+.3f} deg)")
    print(f"  tip_rotation     = {sol.tip_rotation:+.6e} rad ({math.degrees(sol.tip_rotation):+.3f} deg)")
    print(f"  tip_displacement = ({sol.tip_displacement[0]:+.6e}, {sol.tip_displacement[1]:+.6e}) m (root held)")
    print(f"  root_displacement = ({root[0]:+.6g}, {root[1]:+.6g}) um with the pad held (the ParaView frame)")
    print("  step  load factor  iterations  residual   det")
    for r in sol.log:
        print(f"  {r.step:4d}  {r.load_factor:11.6f}  {r.iterations:10d}  {r.residual:9.2e}  {r.det_sign:+d}")
    for e in sol.events:
        print(f"  instability: {e.kind} near load factor {e.load_factor:.6g} (between {e.between[0]:.6g} and "
              f"{e.between[1]:.6g})")
    for n in sol.notes:
        print(f"  note: {n}")
    errs = getattr(sol, "errors", None) or {}
    if errs:
        print(f"  estimated error (against twice the elements): tip_displacement {errs['tip_displacement']:.1e} L, "
              f"tip_rotation {errs['tip_rotation']:.1e} rad, chord_rotation {errs['chord_rotation']:.1e} rad")
    _print_warnings(sol)
    if args.vtk:
        print(f"  VTK series: {d['vtk']}")
    if args.png:
        print(f"  PNG: {d['png']}")
    return 0
