"""Resource caps checked before work starts: estimated memory against what the machine has available."""
from __future__ import annotations

import os

from .errors import ResourceLimitError

#: the share of the available memory a single computation may plan to use
MEMORY_SHARE = 0.5


def available_memory() -> int | None:
    """Bytes of memory available to a new computation (``MemAvailable`` on Linux), or None if unknown."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def human_bytes(n: float) -> str:
    """``1.5e9`` -> ``'1.4 GiB'``."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if abs(n) < 1024 or unit == "TiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024.0
    return f"{n:.1f} TiB"


def check_memory(estimate: float, what: str, hint: str = "", available: int | None = None) -> None:
    """Raise :class:`ResourceLimitError` if ``estimate`` bytes exceed :data:`MEMORY_SHARE` of the available memory.

    Parameters
    ----------
    estimate : float
        Bytes the work is estimated to need.
    what : str
        The parameter and value that set the size, e.g. ``"--elements = 10000000"``.
    hint : str
        What to do instead (appended to the message).
    available : int or None
        Bytes available (default: :func:`available_memory`; unknown -> no check).
    """
    avail = available_memory() if available is None else available
    if avail is None or estimate <= MEMORY_SHARE * avail:
        return
    msg = (f"{what}: needs about {human_bytes(estimate)} of memory (estimated before starting), more than "
           f"{MEMORY_SHARE:.0%} of the {human_bytes(avail)} available")
    raise ResourceLimitError(msg + (f"; {hint}" if hint else ""))
