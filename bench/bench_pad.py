"""Speed of the pad correction (docs/benchmarks.md, "The pad correction against the 2-D level"): medians, as ratios
against the coupled seta's own region measured in the same run.

For the fem/ default strip (rectangle 4.2 x 4.2 µm, ``fem.Contact()``):

* the 2-D linear junction (:func:`fem.continuum.influence.linear_pad`, mesh ``--mesh``): model build, one
  factorisation and three solves;
* the region (``--n`` samples, 720 + 128 rays) of the padded seta on it with the junction's tip spring
  (:func:`calibration.pad.matched_padded_seta`, the default), of the closed-form Winkler pad with its tip spring
  (:func:`calibration.pad.padded_seta`), and of the coupled seta alone (the baseline), each on a fresh model (no
  polygon kept from an earlier call);
* the criterion alone on 20,000 loads, with every hull vertex kept (``tol = 0``) and decimated to the default 1e-5.

The calibrations (coupled seta, sprung table, linear junction) go through the calibration cache under
``--cache``; they are FE work, timed by their own benchmarks. ``python bench/bench_pad.py [--repeats 7] [--out DIR]``
writes ``DIR/pad_speed.json`` (default ``docs/bench``).
"""
from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from timing import Parser, at_least, median_time  # noqa: E402


def main(argv=None) -> dict:
    ap = Parser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=at_least(1), default=7)
    ap.add_argument("--n", type=at_least(2), default=2000)
    ap.add_argument("--mesh", type=at_least(1), nargs=3, default=(60, 6, 6))
    ap.add_argument("--cache", type=Path, default=Path("/tmp/seta-pad-bench-cache"))
    ap.add_argument("--out", type=Path, default=Path("docs/bench"))
    args = ap.parse_args(argv)

    from calibration.cache import Cache, cached
    from calibration.coupled import CoupledSettings, calibrate_coupled
    from calibration.pad import (junction_settings, linear_pad_response, matched_padded_seta, pad_geometry,
                                 padded_seta)
    from fem import Contact, Seta
    from fem.continuum import ContinuumSetup, MeshSpec, MicroSeta, micro_contact
    from fem.continuum.influence import linear_pad
    from reduced import CoupledSeta
    from reduced.pad import InfluenceCriterion

    cache = Cache(args.cache)
    seta, contact = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6), Contact()
    settings = CoupledSettings()

    def coupled(s, settings=settings):
        return cached(cache, "coupled", CoupledSeta, lambda: calibrate_coupled(s, contact, settings),
                      decode=CoupledSeta.from_dict, encode=lambda m: m.as_dict(), seta=s, contact=contact,
                      settings=settings)

    geo = pad_geometry(seta, contact)
    lp = linear_pad_response(seta, contact, tuple(args.mesh), cache=cache)
    plain = coupled(seta)
    sprung = coupled(seta, junction_settings(seta, contact, lp, settings))
    setup = ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=MeshSpec(*args.mesh))

    def fresh(model):
        return type(model).from_dict(model.as_dict())

    times = {
        "coupled region (baseline)": median_time(lambda: fresh(plain).adhesion_region(n=args.n), args.repeats),
        "padded region, 2-D junction + tip spring": median_time(
            lambda: matched_padded_seta(fresh(sprung), geo, lp, carries_junction=True).adhesion_region(n=args.n),
            args.repeats),
        "padded region, closed-form Winkler pad": median_time(
            lambda: padded_seta(fresh(plain), geo).adhesion_region(n=args.n), args.repeats),
        "linear junction: build + 3 solves": median_time(lambda: linear_pad(setup), max(3, args.repeats // 2),
                                                         warmup=False),
    }
    rng = np.random.default_rng(0)
    q = rng.normal(size=(3, 20000)) * np.array([[0.3], [0.3], [0.02]])
    for tol in (0.0, 1e-5):
        law = InfluenceCriterion(lp.means, tol)
        times[f"criterion on 20000 loads, tol {tol:g} ({law.forms.shape[0]} forms)"] = median_time(
            lambda: law(*q), args.repeats)
    base = times["coupled region (baseline)"]
    load = os.getloadavg()
    out = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "load_average": list(load),
           "repeats": args.repeats, "n": args.n, "mesh": list(args.mesh),
           "seconds": times, "ratio_to_coupled_region": {k: v / base for k, v in times.items()}}
    for k, v in times.items():
        print(f"{k}: {1e3 * v:.1f} ms ({v / base:.2f} x the coupled region)")
    print(f"load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}")
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "pad_speed.json").write_text(json.dumps(out, indent=1) + "\n")
    return out


if __name__ == "__main__":
    main()
