"""The coupled seta's detachment search (reduced/coupled_search.py) against an independent reference over the family
of bench_coupled.py: on the rays of each seta's default region (720 uniform + 128 homing) and of its adaptive rays,
the statuses, the pad-moment signs and the largest relative difference of the detachment loads from the reference
(tests/coupled_reference.py: the same 20-node definition through the public criterion, bisection to 1e-14), and
whether any lies below the reference's crossing by more than the two evaluations' rounding (``BELOW``).

    python bench/bench_coupled_search.py [--only NAME ...] [--out DIR]

writes ``coupled_search.json`` and ``coupled_search.md`` under ``DIR`` (default ``./seta-out/bench``).
"""
from __future__ import annotations

import os
import sys

import numpy as np

from bench_coupled import family_member, run_family

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tests"))
from coupled_reference import BELOW, reference_boundary  # noqa: E402


def _compare(model, phi) -> dict:
    """The search against the reference on the directions ``phi``."""
    r, status, sign = model._boundary(phi, detached_only=True)
    r_lo, r_hi, ref_status, ref_sign = reference_boundary(model, phi)
    det = np.isfinite(r_hi)  # the rays that detach (a ray may end 'detached' past its table without doing so)
    rel = np.abs(r[det] - r_hi[det]) / r_hi[det]
    return {"rays": int(phi.size), "detached": int(det.sum()), "statuses_equal": bool(np.all(status == ref_status)),
            "signs_equal": bool(np.all(sign[det] == ref_sign[det])),
            "never_detaching_equal": bool(np.all(np.isinf(r[~det]))),
            # below the reference's bracket by more than the rounding of the two evaluations of the interpolant
            "below_crossing": int(np.sum(r[det] < r_lo[det] * (1 - BELOW))),
            "largest_relative_difference": float(rel.max()) if rel.size else 0.0,
            "ends": {s: int(np.sum(status == s)) for s in sorted(set(status.tolist())) if s != "detached"}}


def measure(name, arc, taper, slenderness, theta0) -> dict:
    from calibration.coupled import CoupledSettings, calibrate_coupled
    from reduced.coupled_region import adaptive_polygon, ray_polygon

    model = calibrate_coupled(*family_member(arc, taper, slenderness, theta0), CoupledSettings())
    out = {"name": name}
    for label, poly in (("720 + 128", ray_polygon(model, 720)[0]), ("adaptive", adaptive_polygon(model)[0])):
        out[label] = _compare(model, np.arctan2(poly[:, 1], poly[:, 0]))
    return out


def markdown(rows) -> str:
    lines = ["| seta | rays | statuses, signs equal | largest relative difference | ends (not detaching) |",
             "|---|---|---|---:|---|"]
    for r in rows:
        for label in ("720 + 128", "adaptive"):
            c = r[label]
            ends = ", ".join(f"{k} {v}" for k, v in c["ends"].items()) or "-"
            same = "yes" if (c["statuses_equal"] and c["signs_equal"] and c["never_detaching_equal"]
                             and not c["below_crossing"]) else "NO"
            lines.append(f"| {r['name']} | {label} ({c['rays']}) | {same} | {c['largest_relative_difference']:.1e} | "
                         f"{ends} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    return run_family(argv, __doc__.splitlines()[0], "coupled_search", measure, markdown)

if __name__ == "__main__":
    raise SystemExit(main())
