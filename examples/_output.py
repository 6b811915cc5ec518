"""Where an example writes: ``--out DIR`` (default ``./seta-out/<example>``), never into the repository's files.

``python examples/NAME.py --out docs/bench`` regenerates a figure or table the docs show, on purpose.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path


class Parser(argparse.ArgumentParser):
    """An example's command line: a bad argument is one line on stderr (``examples/NAME.py: error: ...``) and exit
    code 2, without the usage block."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def count(minimum: int = 1):
    """An argparse ``type``: an integer >= ``minimum`` (the message names what is allowed and what was given)."""

    def convert(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or value < minimum:
            raise argparse.ArgumentTypeError(f"expected an integer >= {minimum}, got {text!r}")
        return value

    return convert


def parser(name: str, description: str) -> argparse.ArgumentParser:
    """An example's command line (:class:`Parser`) with ``--out`` (default ``./seta-out/NAME``)."""
    p = Parser(prog=f"examples/{name}.py", description=description)
    p.add_argument("--out", type=Path, default=Path("seta-out") / name,
                   help=f"output folder (default ./seta-out/{name})")
    return p


class Counter:
    """``[2/5] what (12.3 s; ETA 18 s)`` lines on stdout: each part's time and the ETA measured so far."""

    def __init__(self, total: int):
        self.total, self.done, self.t0 = total, 0, time.perf_counter()
        self._t = self.t0

    def __call__(self, what: str) -> None:
        now = time.perf_counter()
        self.done += 1
        eta = (now - self.t0) / self.done * (self.total - self.done)
        tail = f"; ETA {eta:.0f} s" if self.done < self.total else f"; total {now - self.t0:.0f} s"
        print(f"[{self.done}/{self.total}] {what} ({now - self._t:.1f} s{tail})", flush=True)
        self._t = now
