"""The soft tip (the junction's rotational compliance carried by the seta's last element, softened:
calibration.pad.SoftTip, junction_seta, JUNCTION_ELEMENTS) was retired for the concentrated tip spring
(calibration.pad.junction_settings): the spring is the soft tip's limit, exact on every mesh, at the plain seta's
cost (docs/reduced.md, "The pad correction"). Code that still uses the soft tip's names fails in one line saying
what replaced them, never silently."""
import pytest


def test_the_soft_tips_names_fail_in_one_line_naming_the_tip_spring():
    from calibration import pad
    from fem import Contact, Seta

    seta = Seta()
    calls = {"SoftTip": lambda: pad.SoftTip(seta.modulus, float(seta.length), float(seta.length) / 8, 0.5, 1.0),
             "junction_seta": lambda: pad.junction_seta(seta, Contact(), None, n_elements=8),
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
