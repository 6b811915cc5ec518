"""Exceptions of the reduced models.

Bad input raises the built-in :class:`ValueError` (named parameter, value and allowed range);
this module holds what is specific to the mechanics.
"""


class ReducedModelError(RuntimeError):
    """Base class of the reduced models' run-time failures."""


class NoEquilibriumError(ReducedModelError):
    """No equilibrium on the branch from zero load within the admissible chord angles ``0 < theta < pi``."""
