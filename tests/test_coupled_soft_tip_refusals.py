"""A seta with a soft tip (calibration.pad.SoftTip) is calibrated only on a mesh that resolves it, and only with the
junction's compliance it records a number > 0: calibrate_coupled refuses the rest in one line before any FE work
(``n_elements=None`` is fem's graded mesh, on which the linear part has no node at the soft tip's start: on the
default strip its S_aa differs from the recorded c_r by -4e-4, on the tapered seta fem.stiffness stopped with a
ToleranceError)."""
import dataclasses
import math

import pytest

from calibration.coupled import CoupledSettings, calibrate_coupled
from calibration.pad import SoftTip
from fem import contact_from_table, seta_from_table
from scenes import CONTACT, SETA

SETA0, CONTACT0 = seta_from_table(SETA, "tests/scenes.py"), contact_from_table(CONTACT, "tests/scenes.py")


def _soft(c_r=1.0, eighths=1):
    L = float(SETA0.length)
    return dataclasses.replace(SETA0, modulus=SoftTip(SETA0.modulus, L, eighths * L / 8, 0.5, c_r))


def test_the_graded_mesh_is_refused_for_a_soft_tip():
    with pytest.raises(ValueError, match=r"^settings.n_elements: expected a multiple of 8 uniform elements for this "
                                         r"seta's soft tip \(None is fem's graded mesh, which does not resolve it\), "
                                         r"got None$"):
        calibrate_coupled(_soft(), CONTACT0, CoupledSettings(n_elements=None))


@pytest.mark.parametrize("c_r", [math.nan, math.inf, 0.0, -1.0])
def test_a_soft_tip_without_a_compliance_is_refused(c_r):
    # SoftTip's default rotational_compliance is nan: a hand-built one records nothing the padded seta can check
    with pytest.raises(ValueError, match=r"^the soft tip's rotational_compliance \(calibration.pad.junction_seta "
                                         r"sets it\): expected a (finite number|number > 0), got"):
        calibrate_coupled(_soft(c_r), CONTACT0, CoupledSettings(n_elements=16))
