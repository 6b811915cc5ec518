"""Model error against run time: adhesion regions of the default, a stubby and a slender seta.

For each seta (``fem.Seta``, rectangle section, the fem/ defaults otherwise: arc length 110 µm,
chord angle 45°, arc angle 60°, E = 1.6 GPa; pad w = 11 µm, b = 4.2 µm, sigma_ad = 1 MPa) the
regions of the rigid, single-spring, two-spring (with and without extension), 1-D beam + pad and
2-D continuum models (coarse to fine) are computed, timed and compared with the finest 2-D region
(:mod:`calibration.model_error`). ``python examples/detachment_comparison.py [--out DIR] [--rays N]`` writes,
under ``DIR`` (default ``./seta-out/detachment_comparison``; ``--out docs/bench`` regenerates the docs' copies), with a
line per seta and the measured ETA (about 5 min per seta on 2 cores):

* ``detachment_comparison.png`` — the regions overlaid, one panel per seta;
* ``detachment_error_vs_time.png`` and ``detachment_error_vs_time.md`` — the table and plot;
* ``detachment_traction.png`` — the pad traction at three boundary points against Eq. 2's line.

Importing it is cheap: the setae and the small helpers below are what the tests use.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from common.io import write_text

SETAE = {
    "default (h = 4.2 µm)": dict(height=4.2e-6),
    "stubby (h = 8.4 µm)": dict(height=8.4e-6),
    "slender (h = 2.1 µm)": dict(height=2.1e-6),
}


def seta(name: str):
    """The named seta as a ``fem.Seta`` (rectangle section, depth 4.2 µm)."""
    from fem import Seta

    return Seta(section="rectangle", depth=4.2e-6, **SETAE[name])


def linear_traction(x, F_n, M_c, w, b):
    """Eq. 2's stress distribution under a rigid pad: ``F_n/(w b) + 12 M_c x / (w^3 b)``."""
    return F_n / (w * b) + 12.0 * M_c * np.asarray(x) / (w**3 * b)


def pairs(rows):
    """Metrics between the three levels: ``(name_a, name_b, metrics)`` for reduced/1-D, 1-D/2-D, reduced/2-D."""
    from reduced.metrics import compare_regions

    by = {r.name: r for r in rows}
    reduced, beam, fe = by["two-spring + extension"], by.get("1-D beam + pad"), rows[-1]
    out = []
    for a, b in ((reduced, beam), (beam, fe), (reduced, fe)):
        if a is not None and b is not None:
            out.append((a.name, b.name, compare_regions(a.polygon, b.polygon)))
    return out


def _atomic_savefig(fig, path: Path):
    from common.io import atomic

    atomic(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))


def main(out: Path, n_rays: int = 48) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from calibration.model_error import hierarchy
    from fem import Contact
    from fem.continuum import MeshSpec

    contact = Contact()
    meshes = [MeshSpec(10 * f, f, f) for f in (2, 4, 6, 8)]
    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.5))
    fig_t, ax_t = plt.subplots(figsize=(7, 5))
    lines = ["| seta | model | wall time (s) | area | area ratio | IoU | largest boundary distance | notes |",
             "|---|---|---:|---:|---:|---:|---:|---|"]
    markers = dict(zip(["rigid", "single spring (k = k_f)", "two-spring", "two-spring + extension", "1-D beam + pad"],
                       "osv^D"))
    pair_lines = ["| seta | pair | area ratio | IoU | largest boundary distance |", "|---|---|---:|---:|---:|"]
    from _output import Counter

    count = Counter(len(SETAE) + 1)
    for ax, name in zip(axes, SETAE):
        rows, info = hierarchy(seta(name), contact, meshes, n_rays=n_rays)
        count(f"{name}: {len(rows)} models")
        pair_lines += [f"| {name} | {a} vs {b} | {m['area_ratio']:.3f} | {m['iou']:.3f} | {m['max_distance']:.4f} |"
                       for a, b, m in pairs(rows)]
        for r in rows:
            p = np.vstack([r.polygon, r.polygon[:1]])
            ax.plot(p[:, 0], p[:, 1], lw=2.2 if r is rows[-1] else 1.0, label=r.name)
            m = r.metrics
            note = ", ".join(f"{k} {v}" for k, v in m.items() if k.startswith("rays_") and v)
            lines.append(f"| {name} | {r.name} | {r.seconds:.3g} | {m['area']:.4f} | {m['area_ratio']:.3f} | "
                         f"{m['iou']:.3f} | {m['max_distance']:.4f} | {note} |")
            if r is not rows[-1]:  # the reference itself has no error
                ax_t.loglog([max(r.seconds, 1e-4)], [max(1 - m["iou"], 1e-4)], markers.get(r.name, "x"),
                            color=f"C{list(SETAE).index(name)}",
                            label=name if r is rows[0] else None)
        ax.set_title(f"{name}\nk_c = {info['k_c']:.3f}, eta = {info['eta']:.2f}, k_t = {info['k_t']:.2f}, "
                     f"lam = {info['lam']:.2f}", fontsize=9)
        ax.set_xlabel("f_t")
        ax.set_ylabel("f_n")
        ax.axhline(info["f_n_min"], color="0.7", lw=0.5)
        ax.legend(fontsize=7)
    _atomic_savefig(fig, out / "detachment_comparison.png")
    ax_t.set_xlabel("wall time (s)")
    ax_t.set_ylabel("1 - IoU against the finest 2-D region")
    ax_t.set_title("o rigid, s single spring, v two-spring, ^ + extension, D 1-D beam + pad, x 2-D", fontsize=8)
    ax_t.legend(fontsize=8)
    _atomic_savefig(fig_t, out / "detachment_error_vs_time.png")
    md = out / "detachment_error_vs_time.md"
    write_text(md, f"Generated by `examples/detachment_comparison.py --out {out}` "
                   f"({n_rays} rays, window f_n >= -0.5, 2 workers).\n\n"
                   "Every model against the finest 2-D region:\n\n" + "\n".join(lines)
                   + "\n\nPairs of levels (two-spring reduction: two-spring + extension vs 1-D beam + pad; "
                   "contact law: 1-D beam + pad vs 2-D):\n\n" + "\n".join(pair_lines) + "\n")
    traction_figure(out / "detachment_traction.png", contact)
    count("pad traction at three boundary points")


def traction_figure(path: Path, contact) -> None:
    """Pad traction at detachment along three rays against Eq. 2's linear distribution."""
    import matplotlib.pyplot as plt

    from fem.continuum import ContinuumModel, ContinuumSetup, MeshSpec, MicroSeta, micro_contact
    from fem.continuum.detachment import detach_along

    model = ContinuumModel(ContinuumSetup(MicroSeta(seta("default (h = 4.2 µm)")), micro_contact(contact),
                                          mesh=MeshSpec(60, 6, 6)))
    fig, ax = plt.subplots(figsize=(7, 5))
    w, b, sad = model.setup.contact.pad_width, model.geometry.pad_depth, model.setup.contact.sigma_ad
    for k, d in enumerate([(1.0, 0.0), (0.0, 1.0), (np.cos(0.75), np.sin(0.75))]):
        r = detach_along(model, d)
        s = model.solve(*(r.bracket[1] * np.asarray(r.direction)), steps=2)
        x, sig = model.traction(s)
        F, M = model.interface_resultants(s)
        ax.plot(x / w, sig / sad, color=f"C{k}", label=f"2-D at f = ({s.f_t:.3f}, {s.f_n:.3f})")
        ax.plot(x / w, linear_traction(x, F, M, w, b) / sad, "--", color=f"C{k}", label="Eq. 2, same F_n, M_c")
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set_xlabel("x / w (x > 0: distal edge)")
    ax.set_ylabel("sigma_n / sigma_ad")
    ax.legend(fontsize=7)
    _atomic_savefig(fig, path)


if __name__ == "__main__":
    from _output import at_least, parser, run

    p = parser("detachment_comparison", __doc__.splitlines()[0])
    p.add_argument("--rays", type=at_least(1), default=48, help="boundary points per region (default 48)")
    args = p.parse_args()
    run("examples/detachment_comparison.py", main, args.out, n_rays=args.rays)
    print(f"wrote {args.out}")
