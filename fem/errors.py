"""Domain exceptions of the beam model (one module, so callers catch one place)."""
from __future__ import annotations


class ConvergenceError(RuntimeError):
    """Newton or the path following stopped before reaching the requested load.

    Parameters
    ----------
    message : str
        What failed and where.
    load_factor : float
        The last converged load factor (fraction of the requested load, 0 = unloaded).
    """

    def __init__(self, message: str, load_factor: float):
        super().__init__(f"{message} (last converged load factor {load_factor:.6g})")
        self.load_factor = float(load_factor)


class ToleranceError(RuntimeError):
    """A requested accuracy cannot be reached within the resource cap (the message says which quantity, the
    estimate reached, the tolerance and the cap)."""


class UnstableError(ConvergenceError):
    """The requested load was reached on an unstable branch (the tangent determinant changed sign on the way).

    ``load_factor`` is where the sign changed (the first event), not the end of the path."""

    def __init__(self, message: str, load_factor: float):
        RuntimeError.__init__(self, message)
        self.load_factor = float(load_factor)
