"""Seta geometry, section properties, validation and scene parsing (issue 3 items 1, 8, 9)."""
import dataclasses
import math

import numpy as np
import pytest

from fem import Contact, Seta, contact_from_table, load_scene_tables, seta_from_table

import scenes
from fem.seta import cowper_shear_coefficient, root_load_to_chord

# a spiral-free loop: 1.25 turns of a circle, every turn between points 30 deg
LOOP = [(math.cos(a), math.sin(a)) for a in np.radians(np.arange(0, 451, 30))]

SHAPES = [
    Seta(),
    Seta(shape="straight"),
    Seta(arc_angle=math.radians(-80.0), chord_angle=math.radians(30.0)),
    Seta(shape="points", points=[(0, 0), (1, 0.1), (2, -0.1), (3, -0.6), (3.5, -1.4)]),
]


@pytest.mark.parametrize("seta", SHAPES, ids=["arc", "straight", "arc-neg", "points"])
def test_placement_tip_at_origin_root_on_chord(seta):
    # docs/model.md: tip at the origin, root at L0 (-cos theta0, sin theta0)
    p = seta.position([0.0, seta.length])
    L0 = seta.chord_length
    np.testing.assert_allclose(p[:, 1], 0.0, atol=1e-12 * seta.length)
    np.testing.assert_allclose(p[:, 0], L0 * np.array([-math.cos(seta.theta0), math.sin(seta.theta0)]),
                               rtol=1e-10, atol=1e-12 * seta.length)


@pytest.mark.parametrize("seta", SHAPES, ids=["arc", "straight", "arc-neg", "points"])
def test_tangent_and_curvature_are_derivatives(seta):
    # central differences of position and of tangent angle, error O(h^2)
    L = seta.length
    s = np.linspace(0.05 * L, 0.95 * L, 7)
    h = 1e-5 * L
    dp = (seta.position(s + h) - seta.position(s - h)) / (2 * h)
    psi = seta.tangent_angle(s)
    np.testing.assert_allclose(dp, np.vstack([np.cos(psi), np.sin(psi)]), atol=1e-7)
    dpsi = (seta.tangent_angle(s + h) - seta.tangent_angle(s - h)) / (2 * h)
    np.testing.assert_allclose(dpsi * L, seta.curvature(s) * L, atol=1e-5)


def test_arc_closed_forms():
    seta = Seta()
    a = seta.arc_angle
    # chord of a circular arc: L0 = 2 R sin(a/2), R = L / a
    assert seta.chord_length == pytest.approx(2 * seta.length / a * math.sin(a / 2), rel=1e-14)
    # issue 3 item 9: root tangent inclination theta0 - a/2, tip theta0 + a/2 (direction root -> tip is downward)
    np.testing.assert_allclose(-seta.tangent_angle([0, seta.length]), [math.radians(15), math.radians(75)], rtol=1e-14)
    np.testing.assert_allclose(seta.curvature([0.3e-6]), -a / seta.length, rtol=1e-14)
    # nearly straight arc has the straight limit without cancellation
    near = dataclasses.replace(seta, arc_angle=1e-10)
    straight = dataclasses.replace(seta, shape="straight")
    np.testing.assert_allclose(near.position(np.linspace(0, seta.length, 5)),
                               straight.position(np.linspace(0, seta.length, 5)), atol=1e-14)


def test_spline_through_arc_points_converges_to_arc():
    # points sampled on a 60 deg arc: the spline's placement error falls like h^4 (cubic spline)
    arc = Seta()
    errs = []
    for n in (6, 12, 24):
        s = np.linspace(0, arc.length, n)
        pts = arc.position(s).T * 1e6 + 3.0  # micrometres, shifted: placement and scale are recomputed
        sp = Seta(shape="points", points=[tuple(p) for p in pts])
        ss = np.linspace(0, arc.length, 101)
        errs.append(np.abs(sp.position(ss) - arc.position(ss)).max() / arc.length)
    rate = np.log2(errs[0] / errs[1]), np.log2(errs[1] / errs[2])
    assert errs[-1] < 1e-6
    assert min(rate) > 3.0, (errs, rate)


def test_sections_and_materials():
    s = np.array([0.0, 55e-6, 110e-6])
    seta = Seta()
    d = 4.2e-6 + (1.68e-6 - 4.2e-6) * s / 110e-6
    np.testing.assert_allclose(seta.area(s), math.pi * d**2 / 4, rtol=1e-14)
    np.testing.assert_allclose(seta.EI(s), 1.6e9 * math.pi * d**4 / 64, rtol=1e-14)
    nu = 0.3
    np.testing.assert_allclose(seta.GA(s), 6 * (1 + nu) / (7 + 6 * nu) * 1.6e9 / 2.6 * math.pi * d**2 / 4, rtol=1e-14)
    rect = Seta(section="rectangle", diameter=None, depth=2e-6, height=(3e-6, 1e-6), modulus=lambda x: 1e9 + 0 * x)
    h = 3e-6 - 2e-6 * s / 110e-6
    np.testing.assert_allclose(rect.inertia(s), 2e-6 * h**3 / 12, rtol=1e-14)
    np.testing.assert_allclose(rect.thickness(s), h, rtol=1e-14)
    assert rect.shear_factor == pytest.approx(10 * 1.3 / (12 + 3.3))  # Cowper 1966, rectangle
    assert cowper_shear_coefficient("circle", 0.0) == pytest.approx(6 / 7)
    assert Seta(shear_coefficient=0.9).shear_factor == 0.9


@pytest.mark.parametrize(
    "kwargs, words",
    [
        (dict(length=0.0), "length"),
        (dict(length=-1e-6), "length"),
        (dict(diameter=-1e-6), "diameter"),
        (dict(diameter=(4e-6, 0.0)), "diameter (tip)"),
        (dict(modulus=0.0), "modulus"),
        (dict(modulus=lambda s: 1e9 - 1e13 * s), "modulus(s"),
        (dict(poisson=0.5), "poisson"),
        (dict(poisson=-1.0), "poisson"),
        (dict(shape="helix"), "shape"),
        (dict(section="hexagon"), "section"),
        (dict(arc_angle=7.0), "arc_angle"),
        (dict(shear_coefficient=1.5), "shear_coefficient"),
        (dict(shape="points", points=[(0, 0), (1, 0), (0.5, 0.0)]), "doubles back"),
        (dict(shape="points", points=[(0, 0), (1, 0), (1, 0), (2, 0)]), "expected distinct consecutive points"),
        (dict(shape="points", points=LOOP), "does not cross itself"),
        (dict(shape="points", points=[(0, 0), (1, 0)]), "at least 3"),
    ],
)
def test_bad_input_names_parameter(kwargs, words):
    with pytest.raises(ValueError, match=None) as info:
        Seta(**kwargs)
    assert words in str(info.value), str(info.value)


def test_contact():
    c = Contact()
    assert c.force_scale == pytest.approx(1e6 * 11e-6 * 4.2e-6)
    with pytest.raises(ValueError, match="pad_width"):
        Contact(pad_width=0.0)


SETA_TABLE = {**scenes.SETA, "modulus": 1.5e9, "shear_coefficient": 0.9}


def test_scene_tables_roundtrip(tmp_path):
    seta = seta_from_table(SETA_TABLE, "x.toml")
    assert seta.chord_angle == pytest.approx(math.pi / 4) and seta.arc_angle == pytest.approx(math.pi / 3)
    assert seta.diameter == (4.2e-6, 1.68e-6) and seta.modulus == 1.5e9 and seta.shear_factor == 0.9
    f = tmp_path / "scene.toml"
    f.write_text(
        "[seta]\nshape='points'\nlength=100e-6\nchord_angle_deg=50\npoints=[[0,0],[1,0.2],[2,0.1],[3,-0.5]]\n"
        "section='rectangle'\ndepth=2e-6\nheight=[3e-6,1e-6]\nmodulus=[1e9,2e9]\npoisson=0.25\n"
        "[contact]\nsigma_ad=1e6\npad_width=11e-6\npad_depth=4.2e-6\n[reduced]\nanything=1\n"
    )
    s2, c2 = load_scene_tables(f)
    assert s2.shape == "points" and s2.height == (3e-6, 1e-6) and c2.pad_depth == 4.2e-6
    assert s2.chord_length < s2.length


@pytest.mark.parametrize(
    "change, words",
    [
        ({"colour": "red"}, "unknown key(s) 'colour'"),
        ({"length": "long"}, "'length'"),
        ({"diameter": [1e-6, 2e-6, 3e-6]}, "'diameter'"),
        ({"length": -1.0}, "length"),
        ({"poisson": True}, "'poisson'"),
        ({"depth": 1e-6}, "'depth'"),
    ],
)
def test_scene_errors_name_key_and_source(change, words):
    with pytest.raises(ValueError) as info:
        seta_from_table({**SETA_TABLE, **change}, "bad.toml")
    msg = str(info.value)
    assert "bad.toml" in msg and words in msg, msg


def test_scene_missing_keys():
    t = dict(SETA_TABLE)
    del t["arc_angle_deg"]
    with pytest.raises(ValueError, match="bad.toml.*'arc_angle_deg'"):
        seta_from_table(t, "bad.toml")
    with pytest.raises(ValueError, match="c.toml.*'pad_depth'"):
        contact_from_table({"sigma_ad": 1e6, "pad_width": 1e-5}, "c.toml")
    with pytest.raises(ValueError, match="c.toml.*sigma_ad"):
        contact_from_table({"sigma_ad": -1e6, "pad_width": 1e-5, "pad_depth": 1e-6}, "c.toml")


def test_root_load_to_chord_matches_eq10_and_the_moment():
    """T = Eq. 10's axial load; P = M_F / L0 = f_n cos - f_t sin (docs/model.md)."""
    s = Seta()
    T, P = root_load_to_chord(s, 0.3 * 2.0, 0.2 * 2.0)
    c, sn = np.cos(s.chord_angle), np.sin(s.chord_angle)
    tol = 1e-14  # round-off only: two products and a sum, scaled before rather than after
    assert T == pytest.approx(2.0 * (0.3 * c + 0.2 * sn), rel=tol, abs=0)
    assert P == pytest.approx(2.0 * (0.2 * c - 0.3 * sn), rel=tol, abs=0)


def test_changed_copies_hold_what_their_names_say():
    s = Seta(diameter=(4e-6, 2e-6), modulus=(1e9, 3e9))
    assert s.with_taper(0.25).diameter == (4e-6, 1e-6)  # root held
    assert s.with_root_diameter(2e-6).diameter == (2e-6, 1e-6)  # taper 0.5 held
    assert s.with_root_modulus(2e9).modulus == (2e9, 6e9)  # ratio 3 held
    assert s.with_modulus_ratio(0.5).modulus == (1e9, 0.5e9)  # root held
    assert Seta(modulus=2e9).with_modulus_ratio(2.0).modulus == (2e9, 4e9)  # a number is a uniform profile
    rect = Seta(section="rectangle", depth=4e-6, height=4e-6, diameter=None)
    with pytest.raises(ValueError, match=r"expected \"circle\".*got 'rectangle'"):
        rect.with_taper(0.5)
    with pytest.raises(ValueError, match="expected a number or \\[root, tip\\], got a callable"):
        Seta(modulus=lambda x: 1e9 + 0 * x).with_root_modulus(2e9)
