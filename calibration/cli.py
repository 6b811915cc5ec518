"""The ``seta`` command line.

Each package registers its own sub-commands (``reduced.cli``, ``fem.cli``,
``calibration.commands``); this module only assembles the parser, so that
``seta --help`` lists everything and no sub-command imports another's heavy
dependencies.
"""
from __future__ import annotations

import argparse
import importlib
import re
import sys

#: a negative number in any notation (argparse only recognises ``-1`` and ``-.5`` forms as values)
_NEGATIVE = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

#: modules that define ``add_parsers(subparsers)``; missing ones are skipped
_COMMAND_MODULES = ("calibration.commands", "fem.cli", "calibration.detachment_cli", "reduced.cli")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="seta",
        description=(
            "Finite-element and reduced models of the gecko seta's adhesion: "
            "curved-beam stiffnesses (fem), the two-torsional-spring adhesion "
            "regions (reduced) and the pipeline that joins them (calibration)."
        ),
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in _COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise
            continue
        module.add_parsers(sub)
    return parser


def _attach_negative_values(argv: list[str]) -> list[str]:
    """``--shear -1e-6`` -> ``--shear=-1e-6``: argparse would take ``-1e-6`` for an option."""
    out: list[str] = []
    for tok in argv:
        if out and _NEGATIVE.match(tok) and out[-1].startswith("--") and "=" not in out[-1]:
            out[-1] = f"{out[-1]}={tok}"
        else:
            out.append(tok)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(_attach_negative_values(sys.argv[1:] if argv is None else list(argv)))
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except ValueError as exc:
        print(f"seta {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
