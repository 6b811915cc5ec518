"""Rows just below ``f_n = 1`` in words, and the row intervals' snapshot after pickling."""
import pickle

import numpy as np

from reduced.coupled_region import RowIntervals
from reduced.export import _span


def test_span_keeps_ends_apart_below_one():
    # 4 significant digits print both of these as 1
    assert _span(np.array([0.99999912, 0.99999981])) == "[0.9999991, 0.9999998]"
    assert _span(np.array([0.25, 0.5, 0.75])) == "[0.25, 0.75]"
    assert _span(np.array([0.5])) == "[0.5, 0.5]"


def test_row_intervals_stay_read_only_after_pickling():
    ri = RowIntervals(np.array([0.0, np.nan]), np.array([1.0, np.nan]), {0: np.array([0.0, 0.2, 0.5, 1.0])})
    back = pickle.loads(pickle.dumps(ri))
    for a in (back._lo, back._hi, *back._multi.values()):
        assert not a.flags.writeable
    assert back.build() == ri.build() == (((0.0, 0.2), (0.5, 1.0)), ())
