"""JSON round trips of the pad correction's parts (reduced.pad.InfluenceCriterion, reduced.padded.Junction): what
a cache writes is read back to the last bit, without the hull (scipy.spatial) on the way back, and a document whose
forms are not its windows' is refused in one line."""
import json
import subprocess
import sys

import numpy as np
import pytest

from reduced.pad import InfluenceCriterion
from reduced.padded import Junction


def _means(k=200, seed=3):
    """Window means of a pad-like traction: smooth in the window index, so that the hull and the decimation keep a
    part of them."""
    x = np.linspace(-1.0, 1.0, k)
    rng = np.random.default_rng(seed)
    return np.stack([0.2 * x + 0.01 * rng.normal(size=k), 1.0 + 0.5 * x ** 2, -3.0 * x + 0.2 * x ** 3])


@pytest.mark.parametrize("tol", [0.0, 1e-5, 1e-2])
def test_the_influence_criterion_round_trips_exactly(tol):
    crit = InfluenceCriterion(_means(), tol)
    again = InfluenceCriterion.from_dict(json.loads(json.dumps(crit.as_dict())))
    np.testing.assert_array_equal(again.forms, crit.forms)
    np.testing.assert_array_equal(again.means, crit.means)
    assert again.tol == crit.tol
    q = np.random.default_rng(1).normal(size=(3, 1000))
    np.testing.assert_array_equal(again(*q), crit(*q))


def test_decoding_the_criterion_does_not_compute_a_hull():
    """from_dict must not import scipy.spatial (1.1 s of a cached run's start-up)."""
    doc = json.dumps(InfluenceCriterion(_means(), 1e-5).as_dict())
    code = ("import json, sys; from reduced.pad import InfluenceCriterion; "
            f"InfluenceCriterion.from_dict(json.loads({doc!r})); print('scipy.spatial' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_a_criterion_document_with_foreign_forms_is_refused():
    d = InfluenceCriterion(_means(), 1e-5).as_dict()
    d["forms"][0][0] += 1e-3
    with pytest.raises(ValueError, match=r"^forms: expected columns of means"):
        InfluenceCriterion.from_dict(d)
    d = InfluenceCriterion(_means(), 1e-5).as_dict()
    d["forms"] = [[1.0, 2.0]]
    with pytest.raises(ValueError, match=r"^forms: expected shape \(m, 3\), 1 <= m <= 200, got \(1, 2\)"):
        InfluenceCriterion.from_dict(d)


def test_the_junction_round_trips_exactly():
    j = Junction(np.array([-0.39, 0.27]), np.array([[5.5, -4.1], [-4.1, 3.4]]), 13.7)
    again = Junction.from_dict(json.loads(json.dumps(j.as_dict())))
    np.testing.assert_array_equal(again.moment_gain, j.moment_gain)
    np.testing.assert_array_equal(again.compliance, j.compliance)
    assert again.rotational_compliance == j.rotational_compliance
    with pytest.raises(ValueError, match=r"^rotational_compliance: expected a number > 0"):
        Junction.from_dict({**j.as_dict(), "rotational_compliance": 0.0})
