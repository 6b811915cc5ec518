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


def test_a_retired_name_is_bad_input_through_the_command_lines_error_path(capsys):
    # a RuntimeError before: the seta command and the examples reported it as "internal error: ... (a bug in seta)"
    # with exit code 1; now bad input, one line, exit code 2 (calibration.cli.classify, examples/_output.run)
    import sys
    from pathlib import Path

    from calibration import pad
    from calibration.cli import EXIT_CODES, classify

    try:
        pad.SoftTip(1.0, 1.0, 0.125, 0.5)
    except pad.RetiredError as exc:
        kind, message = classify(exc)
    assert kind == "bad input" and message.startswith("calibration.pad.SoftTip: the soft tip was retired")
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
    from _output import run

    with pytest.raises(SystemExit) as stop:
        run("examples/pad_comparison.py", pad.junction_seta)
    assert stop.value.code == EXIT_CODES["bad input"] == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("examples/pad_comparison.py: error: calibration.pad.junction_seta: "
                                               "the soft tip was retired"), err
    assert "internal error" not in err[0]


def test_the_soft_tip_keyword_of_matched_padded_seta_names_its_new_name():
    # matched_padded_seta(..., soft_tip=True) meant "the coupled table already carries the junction": the flag is
    # carries_junction now, and the old keyword says so in one line before any check of the other arguments
    from calibration.pad import matched_padded_seta

    for value in (True, False):
        with pytest.raises(TypeError, match=r"^matched_padded_seta: the keyword 'soft_tip' is now 'carries_junction' "
                                            r"\(the same flag: the coupled table already carries the junction; "
                                            r"'soft_tip' was named after the retired soft tip\)$"):
            matched_padded_seta(None, None, None, soft_tip=value)
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'carry'"):
        matched_padded_seta(None, None, None, carry=True)
