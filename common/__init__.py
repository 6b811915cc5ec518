"""What every package of seta shares, and nothing else: the bottom of the import graph.

``fem``, ``reduced`` and ``calibration`` import from here; this package imports none of them (and only the
standard library and numpy), so ``import reduced`` stays numpy + scipy only (meshio keeps ``_common.py`` and
``_helpers.py`` this way)::

    common.io         atomic file writing (the one atomic writer), strict JSON
    common.validate   numbers and parameters at the boundary: ``ValueError`` naming parameter, value, allowed
    common.toml       reading scene TOML files and typed values from their tables
"""
