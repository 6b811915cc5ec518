"""Timing shared by the benchmarks: the median of repeated runs after a warm-up (the machine is noisy; compare
ratios against a baseline measured in the same run), and the benchmarks' command lines (``Parser``, ``at_least``:
:mod:`common.options`, as the examples')."""
import statistics
import time

from common.options import Parser, at_least  # noqa: F401 (the benchmarks' command lines)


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
