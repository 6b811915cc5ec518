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


@pytest.mark.parametrize("record", ["tip_spring", "soft_tip"])
def test_a_table_carrying_the_junction_takes_it_once(record):
    padded = PaddedSeta(_carrying(record), tip_compliance=C_R, junction=_junction())
    assert padded.rho == 1.0
    np.testing.assert_allclose(padded.extra_compliance, 0.0, atol=1e-15)  # the table's is the junction's
    np.testing.assert_allclose(padded.response(np.array([0.01]), np.array([0.0]))["m_c"],
                               0.01 * _junction().moment_gain[0], rtol=1e-12)


@pytest.mark.parametrize("record", ["tip_spring", "soft_tip"])
def test_the_seta_s_own_tip_compliance_on_a_table_that_carries_the_junction_is_refused(record):
    # S_aa with a table that already carries c_r counts the junction twice (rho = S_aa / c_r applied again: accepted
    # before, rho 0.9414 on the default strip's soft tip, a review found)
    with pytest.raises(ValueError, match=r"^tip_compliance: expected the table's tip compliance .* \(its tip already "
                                         r"carries the junction: rho = 1\), got 0.9$"):
        PaddedSeta(_carrying(record), tip_compliance=S_AA, junction=_junction())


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
    # a hand-built soft tip's default nan is stored as null: a TypeError in matched_padded_seta before
    with pytest.raises(ValueError, match=r"^seta.source\['soft_tip'\]\['rotational_compliance'\]: expected a "):
        PaddedSeta(_carrying("soft_tip", c_r=value), tip_compliance=C_R, junction=_junction())


def test_a_junction_whose_linear_response_is_not_the_tables_is_refused():
    # another seta's junction that is more compliant (not caught by the stiffer-than-the-seta rule): its pad moment
    # 30 % off the one the table and its tip compliance give
    j = Junction(A * 0.95 * 1.3, C + 0.05 * np.eye(2), S_AA * 1.06)
    with pytest.raises(ValueError, match=r"^junction: expected the linear response of this seta on its pad .* "
                                         r"they are \d+\.\d% and 3\d\.\d% off: another seta's, or a 2-D mesh "
                                         r"too coarse for the strip\?\)"):
        PaddedSeta(CoupledSeta(THETA0, LAM, C, A), tip_compliance=S_AA, junction=j)
