"""The [continuum] scene table: units, defaults and errors naming the key."""
import pytest

from fem import Contact, Seta
from fem.continuum.tables import continuum_from_table

SETA = Seta(section="rectangle", depth=4.2e-6, height=4.2e-6)


def test_si_units_are_converted():
    s = continuum_from_table({"k_n": 1e14, "k_s": 3e13, "pad_thickness": 2e-6, "root": "free",
                              "mesh": [30, 3, 3], "averaging_length": 1e-6}, SETA, Contact(), "t.toml")
    assert s.interface.k_n == pytest.approx(100.0) and s.interface.k_s == pytest.approx(30.0)
    assert s.contact.pad_thickness == pytest.approx(2.0) and s.contact.sigma_ad == pytest.approx(1.0)
    assert s.root == "free" and s.mesh.n_along == 30 and s.ell == pytest.approx(1.0)


def test_defaults():
    s = continuum_from_table({}, SETA, Contact())
    assert s.contact.pad_thickness == pytest.approx(1.1) and s.measure == "averaged"


@pytest.mark.parametrize("table, key", [({"kn": 1.0}, "kn"), ({"k_n": "stiff"}, "k_n"),
                                        ({"mesh": [1, 2]}, "mesh"), ({"root": "hinged"}, "root")])
def test_errors_name_the_key(table, key):
    with pytest.raises(ValueError, match=key):
        continuum_from_table(table, SETA, Contact(), "t.toml")
