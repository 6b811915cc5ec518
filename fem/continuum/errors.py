"""Exceptions of the continuum model."""

from ..errors import ConvergenceError as _FEConvergenceError


class ConvergenceError(_FEConvergenceError):
    """Newton's method or a load-path continuation stopped before the requested load.

    A :class:`fem.errors.ConvergenceError`, so that one ``except`` catches the beam's and the continuum's.

    Attributes
    ----------
    load_reached : tuple of float
        The last converged dimensionless load ``(f_t, f_n)``.
    fraction : float
        Fraction of the requested load magnitude that was reached, in [0, 1) (also as ``load_factor``).
    """

    def __init__(self, message: str, load_reached=(0.0, 0.0), fraction: float = 0.0):
        RuntimeError.__init__(self, message)
        self.load_reached = tuple(float(v) for v in load_reached)
        self.fraction = float(fraction)
        self.load_factor = self.fraction
