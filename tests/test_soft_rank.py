"""Soft ranks stay quiet and in [0, 1] however far apart the objects lie (a user once saw numpy's
"overflow encountered in exp" printed under `seeask ground ... "the teeny tiny dark ball"`)."""

from __future__ import annotations

import warnings

import numpy as np

from seeask.soft_rank import at_end


def test_the_end_of_a_range_is_soft_and_warns_of_nothing_for_a_far_outlier():
    value = np.array([0.0, 1.0, 2.0, -1e6])  # the last, hardly a candidate, lies far below the range
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        p = at_end(value, np.array([1.0, 1.0, 1.0, 1e-3]), share=0.3)
    assert np.all((p >= 0) & (p <= 1))
    assert p[2] > 0.5 > p[0] and p[3] < 1e-6  # the top candidate is at the end, the outlier far from it
