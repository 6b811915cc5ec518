"""Where an example writes: ``--out DIR`` (default ``./seta-out/<example>``), never into the repository's files.

``python examples/NAME.py --out docs/bench`` regenerates a figure or table the docs show, on purpose.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from common.options import Parser, at_least  # noqa: F401 (the examples' command lines: one-line errors)


def run(prog: str, work, *args, **kwargs):
    """``work(*args, **kwargs)``, with what a user or the machine can cause (bad input, a solver that stopped, a full
    disk, ...) said in one line on stderr (``examples/NAME.py: error: ...``) and the ``seta`` command's exit code
    for it (:data:`calibration.cli.EXIT_CODES`), never a traceback. ``SETA_DEBUG=1`` in the environment shows the
    traceback instead."""
    try:
        return work(*args, **kwargs)
    except (Exception, KeyboardInterrupt) as exc:  # every failure becomes one line and its code
        if os.environ.get("SETA_DEBUG"):
            raise
        from calibration.cli import EXIT_CODES, classify

        kind, message = classify(exc)
        message = message.replace("`seta --debug ...`", "SETA_DEBUG=1")
        print(f"{prog}: error: {' '.join(message.split())}", file=sys.stderr)
        sys.exit(EXIT_CODES[kind])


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
