"""A junction (the 2-D level's linear response of the seta on its pad) can only add compliance to the seta it sits
under: a junction of another seta, or a tip compliance that is not this seta's, is refused in one line instead of
giving a pad-moment scale rho > 1 (a review found rho = 6.97 and 73,446 accepted)."""
import math

import numpy as np
import pytest

from reduced import CoupledSeta
from reduced.padded import Junction, PaddedSeta

THETA0, LAM = math.radians(45.0), 10.0
C = np.array([[5.5, -4.1], [-4.1, 3.4]])  # the default seta's linear guided compliance, rounded (SPD)
A = np.array([-0.208, 0.112])
S_AA = 0.9  # a tip compliance for the test (rad per unit moment)


def test_a_junction_in_series_with_its_seta_is_taken():
    j = Junction(A * 0.95, C + 0.05 * np.eye(2), S_AA * 1.06)  # the pad adds 6 % rotational compliance
    padded = PaddedSeta(CoupledSeta(THETA0, LAM, C, A), tip_compliance=S_AA, junction=j)
    assert padded.rho == pytest.approx(1 / 1.06, rel=1e-15) and padded.rho <= 1


def test_a_tip_compliance_above_the_junctions_is_refused():
    j = Junction(A, C + 0.05 * np.eye(2), S_AA)
    with pytest.raises(ValueError, match="tip_compliance.*at most the junction's rotational compliance"):
        PaddedSeta(CoupledSeta(THETA0, LAM, C, A), tip_compliance=1e6, junction=j)


def test_a_junction_stiffer_than_the_seta_is_refused():
    j = Junction(A, 0.5 * C, S_AA * 1.06)  # another (stiffer) seta's junction
    with pytest.raises(ValueError, match="junction.*another seta"):
        PaddedSeta(CoupledSeta(THETA0, LAM, C, A), tip_compliance=S_AA, junction=j)


# --- the junction the table itself carries (calibration.coupled.calibrate_coupled's source record) ---------------
C_R = S_AA * 1.06  # the junction's rotational compliance: the seta's own and the pad's in series


def _carrying(record="tip_spring", c_r=C_R):
    """The table of a seta whose tip already carries the junction: its linear part is the seta's with the junction's
    rotation in series (rho = S_AA / C_R: C + (1 - rho) S_AA a a^T, pad moment rho a), and its source says so."""
    rho = S_AA / C_R
    return CoupledSeta(THETA0, LAM, C + (1 - rho) * S_AA * np.outer(A, A), rho * A,
                       source={record: {"stiffness": 1.0, "rotational_compliance": c_r}})


def _junction(c_r=C_R):
    rho = S_AA / C_R
    return Junction(rho * A, C + (1 - rho) * S_AA * np.outer(A, A), c_r)


def test_a_table_carrying_the_junction_takes_it_once():
    padded = PaddedSeta(_carrying(), tip_compliance=C_R, junction=_junction())
    assert padded.rho == 1.0
    np.testing.assert_allclose(padded.extra_compliance, 0.0, atol=1e-15)  # the table's is the junction's
    np.testing.assert_allclose(padded.response(np.array([0.01]), np.array([0.0]))["m_c"],
                               0.01 * _junction().moment_gain[0], rtol=1e-12)


def test_the_seta_s_own_tip_compliance_on_a_table_that_carries_the_junction_is_refused():
    # S_aa with a table that already carries c_r counts the junction twice (rho = S_aa / c_r applied again: accepted
    # before, rho 0.9414 on the default strip's soft tip, a review found)
    with pytest.raises(ValueError, match=r"^tip_compliance: expected the table's tip compliance .* \(its tip already "
                                         r"carries the junction: rho = 1\), got 0.9$"):
        PaddedSeta(_carrying(), tip_compliance=S_AA, junction=_junction())


def test_another_junction_than_the_one_the_table_carries_is_refused():
    with pytest.raises(ValueError, match=r"^junction: expected the junction the table carries"):
        PaddedSeta(_carrying(c_r=C_R * 1.01), tip_compliance=C_R * 1.01, junction=_junction())


def test_the_junctions_compliance_as_tip_compliance_of_a_plain_table_is_refused():
    # a table of the seta alone with tip_compliance = c_r claims the junction is carried: rho = 1, the pad's
    # compliance missing (accepted before)
    with pytest.raises(ValueError, match=r"^tip_compliance: expected the seta's own S_aa \(the table's tip carries "
                                         r"no junction"):
        PaddedSeta(CoupledSeta(THETA0, LAM, C, A), tip_compliance=C_R, junction=_junction())


def test_a_tip_spring_on_a_table_that_carries_the_junction_is_refused():
    with pytest.raises(ValueError, match=r"^tip_stiffness: expected inf for a table whose tip already carries a "
                                         r"junction .* counts the pad twice"):
        PaddedSeta(_carrying(), tip_stiffness=5.0, tip_compliance=S_AA)
    # without a spring it is the table itself with the pad's criterion (rho = 1)
    assert PaddedSeta(_carrying()).rho == 1.0


@pytest.mark.parametrize("value", [None, math.nan, 0.0, -1.0, "13.6"])
def test_a_record_without_a_compliance_is_refused(value):
    # a nan is stored as null: a TypeError in matched_padded_seta before
    with pytest.raises(ValueError, match=r"^seta.source\['tip_spring'\]\['rotational_compliance'\]: expected a "):
        PaddedSeta(_carrying(c_r=value), tip_compliance=C_R, junction=_junction())


SOFT_TIP_REFUSED = (r"^seta.source\['soft_tip'\]: expected no record: the soft tip was retired, and a table calibrated "
                    r"on it is not read \(recalibrate with the junction's tip spring: "
                    r"calibration.pad.junction_settings, then calibration.coupled.calibrate_coupled\), got "
                    r"\"a soft tip's record\"$")


@pytest.mark.parametrize("junction", [True, False])
def test_a_table_calibrated_on_the_retired_soft_tip_is_refused_in_one_line(junction):
    # read as a carried junction before (the soft tip's: 7.1 % and 2.2 % off the 2-D junction's root compliance
    # and pad moment on the default strip), with or without the 2-D junction
    table = _carrying("soft_tip")
    with pytest.raises(ValueError, match=SOFT_TIP_REFUSED):
        PaddedSeta(table, tip_compliance=C_R, junction=_junction() if junction else None)


def test_a_stored_padded_seta_on_the_soft_tip_is_refused_and_a_cache_recomputes_it(tmp_path):
    # the padded seta's document as calibration.padded_codec stores it (the main job's cache, a run folder): its
    # coupled seta's source records the soft tip; the codec refuses it in one line, and the cache, which
    # recomputes what does not decode, says why
    from calibration import padded_codec
    from calibration.cache import Cache, cached

    good = PaddedSeta(_carrying(), tip_compliance=C_R, junction=_junction())
    doc = padded_codec.as_dict(good)
    doc["seta"]["source"] = {"soft_tip": doc["seta"]["source"].pop("tip_spring") | {"delta": 0.125, "kappa": 0.5}}
    with pytest.raises(ValueError, match=SOFT_TIP_REFUSED):
        padded_codec.from_dict(doc)
    cache = Cache(tmp_path)
    key = {"seta": "the same inputs"}
    cached(cache, "padded_test", PaddedSeta, lambda: good, encode=lambda m: doc, decode=padded_codec.from_dict, **key)
    calls = []
    again = cached(cache, "padded_test", PaddedSeta, lambda: calls.append(1) or good, encode=padded_codec.as_dict,
                   decode=padded_codec.from_dict, **key)
    assert calls == [1] and again is good  # recomputed, not read
    assert any("soft tip was retired" in line for line in cache.rejected["padded_test"]), cache.rejected


def test_a_junction_whose_linear_response_is_not_the_tables_is_refused():
    # another seta's junction that is more compliant (not caught by the stiffer-than-the-seta rule): its pad moment
    # 30 % off the one the table and its tip compliance give
    j = Junction(A * 0.95 * 1.3, C + 0.05 * np.eye(2), S_AA * 1.06)
    with pytest.raises(ValueError, match=r"^junction: expected the linear response of this seta on its pad, its root "
                                         r"compliance and pad moment within 5% of the table's with the junction's "
                                         r"rotation \(they are \d+\.\d% and 3\d\.\d% off: another seta's, or a "
                                         r"2-D mesh too coarse for the strip\?\), got 'a Junction'$"):
        PaddedSeta(CoupledSeta(THETA0, LAM, C, A), tip_compliance=S_AA, junction=j)


def test_the_junction_check_is_one_function_for_the_padded_seta_and_the_junction_settings():
    # reduced.padded.check_own_junction: what PaddedSeta and calibration.pad.junction_settings both refuse with,
    # the same measure (junction_mismatch) and tolerance (JUNCTION_TOL), and the same line but for the names
    from reduced.padded import JUNCTION_TOL, check_own_junction, junction_mismatch

    rho = S_AA / C_R
    own = _junction()
    check_own_junction(C, A, S_AA, rho, own, "junction", "x", "y", "z")  # the seta's own: taken
    off = Junction(own.moment_gain * (1 + 1.2 * JUNCTION_TOL), own.compliance, own.rotational_compliance)
    d_c, d_a = junction_mismatch(C, A, S_AA, rho, off)
    assert d_c < 1e-12 and JUNCTION_TOL < d_a < 1.3 * JUNCTION_TOL
    with pytest.raises(ValueError, match=r"^linear: expected the 2-D junction, its root compliance and pad moment "
                                         r"within 5% of the beam's with the junction's rotation \(they are 0\.0% "
                                         r"and 6\.0% off: another seta's, or a 2-D mesh too coarse for the strip\?\), "
                                         r"got 'a LinearPad'$"):
        check_own_junction(C, A, S_AA, rho, off, "linear", "the 2-D junction", "the beam's", "a LinearPad")
