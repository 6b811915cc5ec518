"""Scene tables shared by the tests (a plain module, not a test module: tests import it as ``scenes``).

The seta is the default of docs/model.md and ``calibration/default_scene.toml`` (a 110 µm arc turning 60°, chord at
45°, tapered circle section 4.2 -> 1.68 µm, keratin 1.6 GPa); the pad is ``sigma_ad w b`` = 1 MPa x 10.5 µm x 4.2 µm.
Variants are dict updates of these tables, written out with :func:`toml`.
"""
SETA = {"shape": "arc", "length": 110e-6, "arc_angle_deg": 60.0, "chord_angle_deg": 45.0, "section": "circle",
        "diameter": [4.2e-6, 1.68e-6], "modulus": 1.6e9, "poisson": 0.3}
#: the same seta with a square section (the 2-D continuum model is a plane strip)
RECTANGLE = {**{k: v for k, v in SETA.items() if k != "diameter"}, "section": "rectangle", "depth": 4.2e-6,
             "height": 4.2e-6}
CONTACT = {"sigma_ad": 1.0e6, "pad_width": 10.5e-6, "pad_depth": 4.2e-6}


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return repr(v)


def toml(name: str, table: dict) -> str:
    """``[name]`` and one ``key = value`` line per entry (numbers, strings, booleans and lists of them)."""
    return f"[{name}]\n" + "".join(f"{k} = {_value(v)}\n" for k, v in table.items())


SETA_TOML = toml("seta", SETA)
CONTACT_TOML = toml("contact", CONTACT)


def write(tmp_path, text: str, name: str = "scene.toml") -> str:
    """Write scene text to ``tmp_path / name``; returns the path as a string."""
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def assert_rejected(tmp_path, extra: str, key: str, name: str = "bad.toml") -> None:
    """The default seta and pad plus the tables ``extra`` are refused when read: a ``ValueError`` that matches
    ``key`` (a regular expression) and names the file."""
    import pytest

    from calibration.scene import load_scene

    with pytest.raises(ValueError, match=key) as err:
        load_scene(write(tmp_path, SETA_TOML + CONTACT_TOML + extra, name))
    assert name in str(err.value)
