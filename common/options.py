"""Command lines of the scripts beside the package (``bench/``, ``examples/``): a bad argument is one line, never a
usage block or a traceback."""
from __future__ import annotations

import argparse


class Parser(argparse.ArgumentParser):
    """A script's command line: a bad argument is one line on stderr (``PROG: error: ...``) and exit code 2, without
    the usage block (``--help`` shows it)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def at_least(minimum: int):
    """An ``argparse`` ``type``: an integer ``>= minimum``; anything else is refused by argparse in one line naming
    the option (``argument --repeat: expected an integer >= 1, got '0'``), before any work starts."""
    def integer(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or value < minimum:
            raise argparse.ArgumentTypeError(f"expected an integer >= {minimum}, got {text!r}")
        return value

    integer.__name__ = f"integer >= {minimum}"
    return integer
