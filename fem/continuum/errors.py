"""Exceptions of the continuum model."""


class ConvergenceError(RuntimeError):
    """Newton's method or a load-path continuation stopped before the requested load.

    Attributes
    ----------
    load_reached : tuple of float
        The last converged dimensionless load ``(f_t, f_n)``.
    fraction : float
        Fraction of the requested load magnitude that was reached, in [0, 1).
    """

    def __init__(self, message: str, load_reached=(0.0, 0.0), fraction: float = 0.0):
        super().__init__(message)
        self.load_reached = tuple(float(v) for v in load_reached)
        self.fraction = float(fraction)
