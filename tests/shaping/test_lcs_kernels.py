"""The compiled kernels against the NumPy operations whose results they must reproduce bit for bit."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from shaping import _kernels


@settings(max_examples=200, deadline=None)
@given(arrays(np.float64, st.integers(0, 1200), elements=st.floats(-1e9, 1e9, allow_nan=False)))
def test_total_is_numpy_pairwise_sum_bit_for_bit(values):
    assert _kernels.total(values) == np.add.reduce(values)


def test_total_matches_numpy_at_every_block_boundary():
    rng = np.random.default_rng(0)
    for n in range(0, 1100):  # pairwise blocks of 128, halves cut at multiples of 8
        values = rng.standard_normal(n) * 10.0 ** rng.uniform(-3, 5, n)
        assert _kernels.total(values) == np.add.reduce(values), n


def test_inhibition_mask_keeps_strengths_at_least_threshold_times_the_mean():
    strength = np.array([1.0, 2.0, 3.0, 10.0])  # mean 4: the bound at threshold 0.5 is 2.0, kept
    assert _kernels.active(strength, 0.5).tolist() == [False, True, True, True]
    rng = np.random.default_rng(1)
    for _ in range(100):
        strength = rng.uniform(0.0, 200.0, 300)
        expected = strength >= 0.3 * float(np.add.reduce(strength)) / strength.size
        assert np.array_equal(_kernels.active(strength, 0.3), expected)


def test_scale_is_numpy_multiplication_bit_for_bit():
    strength = np.random.default_rng(2).uniform(-50.0, 500.0, 301)
    expected = strength * (1.0 - 0.005)
    _kernels.scale(strength, 1.0 - 0.005)
    assert np.array_equal(strength, expected)
