"""The soft tip (the junction's rotational compliance carried by the seta's last element, softened) was retired for the
concentrated tip spring (calibration.pad.junction_settings): the spring is the soft tip's limit, exact on every mesh,
at the plain seta's cost (docs/reduced.md, "The pad correction"). Code that still builds the junction with it
(junction_seta, JUNCTION_ELEMENTS) fails in one line saying what replaced it, never silently.

calibration.pad.SoftTip itself stays constructible while calibrate_coupled still recognises it; as a modulus profile
on a tapered seta a soft tip of whole elements is resolved by the uniform P3 beam, so its tip compliance converges at
the element's rate (h^6, fem.stiffness) to the closed form ``int ds / EI`` on meshes of 8, 16, 32 elements (1.1e-6,
1.9e-8, 3.1e-10 measured: rates 5.9, 6.0)."""
import dataclasses
import math

import numpy as np
import pytest

from calibration.pad import SoftTip
from fem import Seta, stiffness


def _closed_form(seta) -> float:
    """``int_0^L ds / EI(s)`` (rad / (N m)): the tip rotation per unit tip moment of the root-clamped seta (the same
    moment at every section, no force: the moment-area theorem, Timoshenko & Gere, *Mechanics of Materials*)."""
    from scipy.integrate import quad

    L = float(seta.length)
    value, _ = quad(lambda s: 1.0 / float(seta.EI(np.array([s]))[0]), 0.0, L, points=[L - seta.modulus.delta],
                    epsabs=0.0, epsrel=1e-13, limit=400)
    return value


def test_a_soft_tip_of_whole_elements_converges_at_the_elements_rate():
    seta = Seta(modulus=(2.0e9, 1.0e9))  # the tapered default, graded: nothing is exact on a uniform mesh
    L = float(seta.length)
    soft = dataclasses.replace(seta, modulus=SoftTip(seta.modulus, L, L / 8, 3.0))
    exact = _closed_form(soft)
    err = [abs(stiffness(soft, order=3, n_elements=n).compliance[2, 2] / exact - 1) for n in (8, 16, 32)]
    rate = [math.log2(err[i] / err[i + 1]) for i in range(2)]
    # P3 on a smooth section: h^6 (fem.stiffness); the jump of the modulus sits on a node, so it costs nothing
    assert err[-1] < 1e-8 and min(rate) > 5.0, (err, rate)
    # the soft tip adds (1 + kappa) - 1 = 3 times the last element's own compliance
    plain = _closed_form(dataclasses.replace(soft, modulus=dataclasses.replace(soft.modulus, kappa=0.0)))
    assert exact > plain * (1 + 1e-3)


def test_the_soft_tip_is_constant_over_its_elements_and_untouched_before():
    tip = SoftTip((2.0e9, 1.0e9), 1e-4, 1e-4 / 8, 3.0)
    s = np.array([0.0, 0.5e-4, 1e-4 * (7 / 8) * (1 - 1e-12), 1e-4 * (7 / 8) * (1 + 1e-12), 1e-4])
    E = 2.0e9 - 1.0e9 * s / 1e-4
    np.testing.assert_allclose(tip(s), np.where(s > 1e-4 * 7 / 8, E / 4.0, E), rtol=1e-15)
    assert tip.elements() == 8 and tip.resolved_on(16) and not tip.resolved_on(12)
    assert SoftTip(1.0, 1.0, 3 / 16, 1.0).elements() == 16


def test_the_soft_tips_junction_builder_fails_in_one_line_naming_the_tip_spring():
    from calibration import pad
    from fem import Contact

    calls = {"junction_seta": lambda: pad.junction_seta(Seta(), Contact(), None, n_elements=8),
             "JUNCTION_ELEMENTS": lambda: pad.JUNCTION_ELEMENTS}
    for name, call in calls.items():
        with pytest.raises((pad.RetiredError, ImportError)) as info:
            call()
        message = str(info.value)
        assert message.startswith(f"calibration.pad.{name}: the soft tip was retired") and "\n" not in message
        assert "calibration.pad.junction_settings(seta, contact, linear, settings)" in message
    # the from-import (how the name was used) keeps the line too, and a getattr default does not hide it
    with pytest.raises(ImportError, match="^calibration.pad.JUNCTION_ELEMENTS: the soft tip was retired"):
        from calibration.pad import JUNCTION_ELEMENTS  # noqa: F401
    with pytest.raises(ImportError, match="retired"):
        getattr(pad, "JUNCTION_ELEMENTS", 64)
    # the module's other names are untouched
    with pytest.raises(AttributeError, match="has no attribute 'nothing'"):
        pad.nothing  # noqa: B018
