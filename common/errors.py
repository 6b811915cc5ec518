"""The errors a user or the machine can cause, beside ``ValueError`` (bad input) and ``OSError`` (file system).

The ``seta`` command line turns each into one line and its own exit code (``calibration.cli.EXIT_CODES``);
library code raises them and never prints. ``fem.errors.ConvergenceError`` (a solver that stopped) is the
fourth kind and lives with the solvers.
"""
from __future__ import annotations


class ResourceLimitError(RuntimeError):
    """Work refused before it started: its estimated memory (or size) is beyond what this machine can give.

    The message names the parameter, the estimate and the limit, and how to lower it."""


class SchedulerError(RuntimeError):
    """A distributed scheduler could not be reached or stopped answering (address and time waited in the message)."""


class CacheError(RuntimeError):
    """A cache entry or folder that cannot be read or used (its path in the message; deleting it is safe)."""
