"""Criterion-matched comparison of the 1-D beam + rigid pad and the 2-D continuum (issue 9 item 3).

The 1-D level applies Eq. 2 to the beam's tip moment and normal force; the 2-D level by default averages the
traction over ``ell = w/20``. The 2-D level's ``measure="eq2"`` applies the 1-D level's criterion to its own
traction (Eq. 2 of the resultants, moments about the strip's tip), so the two levels can be compared at equal
criteria: what is left between them is the mechanics (continuum vs beam, the pad's flexibility on its interface),
and what the averaged criterion adds on top is the contact law's own share.

For two setae, on the same rays (through points spaced evenly on the two-spring + extension boundary):

* the fem/ default strip (``fem.Seta`` rectangle 4.2 x 4.2 µm, ``fem.Contact()``), the one of docs/detachment.md §6;
* the default scene's seta (``calibration/default_scene.toml``: circular, tapered 4.2 -> 1.68 µm; at the 2-D level
  its equivalent strip), with the scene's contact.

``python examples/detachment_criteria.py [--out DIR] [--rays N] [--mesh 60 6 6]`` prints a markdown table (areas in
the window ``f_n >= -0.5``, IoU and largest boundary distance of each pair) and writes it to
``DIR/detachment_criteria.md`` (default ``./seta-out/detachment_criteria``; ``--out docs/bench`` regenerates the docs' copy).
Importing it is cheap; :func:`regions` on a small mesh is what the test runs.
"""
from __future__ import annotations

import time


def setae():
    """``{name: (fem.Seta, fem.Contact)}`` of the two setae compared."""
    from calibration.scene import default_scene_text
    from common.toml import loads_toml
    from fem import Contact, Seta
    from fem.tables import contact_from_table, seta_from_table

    doc = loads_toml(default_scene_text(), "default_scene.toml")
    return {
        "fem/ default strip (rectangle 4.2 x 4.2 µm)": (Seta(section="rectangle", depth=4.2e-6, height=4.2e-6),
                                                       Contact()),
        "default scene (circle 4.2 -> 1.68 µm, tapered)": (seta_from_table(doc["seta"], "default_scene.toml"),
                                                          contact_from_table(doc["contact"], "default_scene.toml")),
    }


def regions(seta, contact, n_rays: int = 48, mesh=(60, 6, 6), workers: int = 2) -> dict:
    """Polygons and wall times ``{level: (polygon (k, 2), seconds, rays detached)}`` on the same rays."""
    from calibration.model_error import reduced_models
    from fem.beampad import BeamPad
    from fem.continuum import ContinuumSetup, MeshSpec, MicroSeta, micro_contact
    from fem.continuum.detachment import adhesion_region
    from reduced.metrics import ray_targets, reduced_polygon

    models, _ = reduced_models(seta, contact)
    d = ray_targets(reduced_polygon(models["two-spring + extension"].adhesion_region(n=200, f_n_min=-0.5)), n_rays)
    out = {}
    t0 = time.perf_counter()
    beam = BeamPad(seta, contact).adhesion_region(d)
    out["1-D beam + pad (Eq. 2 about the tip)"] = (beam.polygon(), time.perf_counter() - t0, beam.statuses)
    for measure, name in (("eq2", "2-D, Eq. 2 of the resultants about the tip"),
                          ("averaged", "2-D, traction averaged over w/20 (default)")):
        setup = ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=MeshSpec(*mesh), measure=measure)
        t0 = time.perf_counter()
        fe = adhesion_region(setup, d, workers=workers)
        out[name] = (fe.polygon(), time.perf_counter() - t0, fe.statuses)
    return out


def table(results: dict) -> list[str]:
    """Markdown rows: per seta the three levels' areas and the three pairs' IoU and distance."""
    from reduced.metrics import compare_regions

    rows = ["| seta | level | rays detached | area | time (s) |", "|---|---|---:|---:|---:|"]
    pair_rows = ["| seta | pair | IoU | largest boundary distance | area ratio |", "|---|---|---:|---:|---:|"]
    for seta, levels in results.items():
        names = list(levels)
        for n in names:
            poly, sec, st = levels[n]
            area = compare_regions(poly, poly)["area"]
            rows.append(f"| {seta} | {n} | {st.count('detached')}/{len(st)} | {area:.4f} | {sec:.2f} |")
        for a, b in ((names[0], names[1]), (names[0], names[2]), (names[1], names[2])):
            m = compare_regions(levels[a][0], levels[b][0])
            pair_rows.append(f"| {seta} | {a} / {b} | {m['iou']:.3f} | {m['max_distance']:.4f} | {m['area_ratio']:.3f} |")
    return rows + [""] + pair_rows


def main(argv=None) -> str:
    from _output import at_least, parser

    from common.io import write_text
    from fem.continuum import MeshSpec

    ap = parser("detachment_criteria", __doc__.splitlines()[0])
    ap.add_argument("--rays", type=at_least(3), default=48, help="rays per region (default 48)")
    ap.add_argument("--mesh", type=at_least(1), nargs=3, default=(60, 6, 6), metavar=("ALONG", "ACROSS", "PAD"),
                    help="2-D mesh: elements along and across the strip, layers through the pad (default 60 6 6)")
    args = ap.parse_args(argv)
    MeshSpec(*args.mesh)  # a mesh it cannot build is refused before any work
    results = {name: regions(s, c, args.rays, tuple(args.mesh)) for name, (s, c) in setae().items()}
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    text = "\n".join([f"Generated by `python examples/detachment_criteria.py --rays {args.rays} --mesh "
                      f"{' '.join(map(str, args.mesh))}` on {date}.", ""] + table(results)) + "\n"
    print(text)
    write_text(args.out / "detachment_criteria.md", text)
    return text


if __name__ == "__main__":
    from _output import run

    run("examples/detachment_criteria.py", main)
