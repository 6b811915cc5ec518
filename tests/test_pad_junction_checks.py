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
