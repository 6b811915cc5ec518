"""Shared test set-up: the example scripts in ``examples/`` are importable as modules."""
import os
import sys

import matplotlib

matplotlib.use("Agg")

_EXAMPLES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples")
if _EXAMPLES not in sys.path:
    sys.path.insert(0, _EXAMPLES)
