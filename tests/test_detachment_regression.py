"""The fast solver finds the same detachment loads as the solver it replaced, to the root tolerance.

Reference brackets ``(t_lo, t_hi)``: computed with the solver of commit e465b1d (a fresh SuperLU
ordering and factorisation at every Newton iteration, no tangent predictor, the same detachment
search), on a coarse mesh. Each bracket holds the first crossing of the criterion, so an answer
that is the same to the root tolerance has an overlapping bracket.
"""
import pytest

from fem import Contact, Seta
from fem.continuum import ArcStrip, ContinuumSetup, MeshSpec, MicroSeta, micro_contact
from fem.continuum.detachment import _chunk, ray_directions

FIXED = [  # ray_directions(12, aspect=3.0), rays 0, 2, 4, 6, 8, 10
    (0, 0.0421006852578554, 0.04210121252287685),
    (2, 0.2715992891272401, 0.27159959147212825),
    (4, 0.030893092522050865, 0.030896164485820134),
    (6, 0.038551662558218874, 0.03855170161794062),
    (8, 0.5044583101238079, 0.5044791244834261),
    (10, 0.033739299629620266, 0.03373963695829693),
]
FREE = [  # ArcStrip(arc_angle=0.5), root free, ray_directions(6, aspect=3.0)
    (0, 0.036285025346160384, 0.03628522572649886),
    (2, 0.016104638784596267, 0.016105428230703628),
    (4, 0.02037559308449741, 0.02037745373200725),
]


def _check(results, reference, rtol=1e-4):
    for r, (_, lo, hi) in zip(results, reference):
        assert r.status == "detached"
        assert r.bracket[0] <= hi and lo <= r.bracket[1]  # the brackets overlap
        assert abs(r.t - 0.5 * (lo + hi)) <= rtol * r.t


@pytest.mark.parametrize("linear_solver", ["ldl", "lu"])
def test_fixed_root_region_matches_the_previous_solver(linear_solver, monkeypatch):
    import fem.continuum.detachment as det
    from fem.continuum import ContinuumModel

    seta, contact = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6), Contact()
    setup = ContinuumSetup(MicroSeta(seta), micro_contact(contact), mesh=MeshSpec(20, 2, 2))
    monkeypatch.setattr(det, "_MODELS", {repr(setup): ContinuumModel(setup, linear_solver=linear_solver)})
    d = ray_directions(12, aspect=3.0)[[i for i, _, _ in FIXED]]
    _check(_chunk(setup, d, 50.0, 1e-4), FIXED)


def test_free_root_region_matches_the_previous_solver():
    setup = ContinuumSetup(ArcStrip(arc_angle=0.5), root="free", mesh=MeshSpec(20, 2, 2))
    d = ray_directions(6, aspect=3.0)[[i for i, _, _ in FREE]]
    _check(_chunk(setup, d, 50.0, 1e-4), FREE)
