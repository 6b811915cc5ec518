"""Timing shared by the benchmarks: the median of repeated runs after a warm-up (the machine is noisy; compare
ratios against a baseline measured in the same run)."""
import argparse
import statistics
import time


def median_time(fn, repeat: int = 9, warmup: bool = True) -> float:
    """Median wall time (s) of ``repeat`` calls of ``fn()``, after one untimed warm-up call (imports, caches) unless
    ``warmup`` is False."""
    if warmup:
        fn()
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def timed(fn, repeats: int):
    """``(median wall time (s), result of the last call)`` of ``repeats`` calls of ``fn()``, no warm-up (for the
    benchmarks that also need what ``fn`` computed)."""
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


class Parser(argparse.ArgumentParser):
    """A benchmark's command line: a bad argument is one line on stderr (``bench_NAME.py: error: ...``) and exit
    code 2, without the usage block (``--help`` shows it), as the examples' (examples/_output.py)."""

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
