"""ANMS (Algorithm 2): the fast and the incremental versions select exactly what the naive one does."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from rskills.learning.anms import anms, anms_naive, anms_radii, euclidean
from rskills.learning.anms_incremental import IncrementalANMS


@st.composite
def samples(draw, max_n: int = 300):
    n = draw(st.integers(1, max_n))
    d = draw(st.sampled_from([1, 2, 6]))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    states = rng.normal(size=(n, d))
    if draw(st.booleans()):  # a coarse grid: duplicate states and equal distances
        states = np.round(states * 2) / 2
    costs = rng.random(n) if draw(st.booleans()) else rng.integers(0, 4, n).astype(float)  # ties
    budget = draw(st.integers(1, n))
    return states, costs, budget


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(samples())
def test_anms_equals_naive(case):
    states, costs, budget = case
    np.testing.assert_array_equal(anms(states, costs, budget), anms_naive(states, costs, budget))


def test_anms_equals_naive_with_pruning():
    """n above the exactly-computed prefix, so the budget threshold prunes the search."""
    rng = np.random.default_rng(3)
    for d in (2, 6):
        states, costs = rng.random((3000, d)), rng.random(3000)
        for budget in (1, 10, 200):
            np.testing.assert_array_equal(anms(states, costs, budget), anms_naive(states, costs, budget))


def test_naive_follows_algorithm_2():
    states = np.array([[0.0], [10.0], [1.0], [4.0], [1.0]])
    costs = np.array([0.0, 1.0, 2.0, 2.0, 5.0])
    # cost order 0, 1, 2, 3, 4; radii inf, 10, 1, 3, 0 -> by radius: 0, 1, 3, 2, 4
    np.testing.assert_array_equal(anms_naive(states, costs, 5), [0, 1, 3, 2, 4])
    np.testing.assert_array_equal(anms_naive(states, costs, 2), [0, 1])
    np.testing.assert_array_equal(anms_radii(states, costs), [np.inf, 10.0, 1.0, 3.0, 0.0])


def test_tie_rules():
    # equal costs: the later index measures to the earlier one; equal radii: earlier in cost order first
    states = np.array([[0.0], [2.0], [-2.0]])
    costs = np.array([1.0, 1.0, 1.0])
    np.testing.assert_array_equal(anms_radii(states, costs), [np.inf, 2.0, 2.0])
    np.testing.assert_array_equal(anms(states, costs, 2), [0, 1])
    costs = np.array([1.0, 3.0, 2.0])
    np.testing.assert_array_equal(anms(states, costs, 2), [0, 2])


def test_euclidean_matches_the_tree_bit_for_bit():
    rng = np.random.default_rng(0)
    for d in (1, 3, 6, 8, 9, 13):
        A, q = rng.normal(size=(400, d)) * 3.7, rng.normal(size=(30, d))
        dist, j = cKDTree(A).query(q, k=1)
        np.testing.assert_array_equal(euclidean(A[j], q), dist)


class _SmallIncremental(IncrementalANMS):
    """Tiny thresholds, so that short sequences exercise the snapshot trees and the k-nearest search."""

    REBUILD_MIN = 8
    BRUTE_MAX = 2


@pytest.mark.slow
@pytest.mark.parametrize("cls", [IncrementalANMS, _SmallIncremental])
@pytest.mark.parametrize("seed", range(4))
def test_incremental_equals_anms_after_every_add(cls, seed):
    rng = np.random.default_rng(seed)
    n, d = 400, [1, 2, 6, 2][seed]
    states = rng.normal(size=(n, d))
    costs = rng.random(n) if seed % 2 else rng.integers(0, 5, n).astype(float)
    if seed == 3:
        costs = np.exp(-np.arange(n) / 100) * rng.random(n)  # improving, as in learning
    budget = int(rng.integers(1, 60))
    inc, subset = cls(budget), set()
    for i in range(n):
        entered, left = inc.add(states[i], costs[i])
        assert not set(entered) & set(left)
        subset = (subset - set(left)) | set(entered)
        expected = np.sort(anms(states[: i + 1], costs[: i + 1], budget))
        np.testing.assert_array_equal(inc.selected, expected)
        assert sorted(subset) == expected.tolist()
        assert inc.selected.size <= budget
    np.testing.assert_array_equal(inc.radii, anms_radii(states, costs))


def test_incremental_duplicates_and_new_best():
    inc = IncrementalANMS(2)
    assert inc.add([0.0, 0.0], 1.0) == ([0], [])
    assert inc.add([0.0, 0.0], 1.0) == ([1], [])  # radius 0
    assert inc.add([3.0, 0.0], 0.5) == ([2], [1])  # new best: infinite radius; sample 0 shrinks to 3
    np.testing.assert_array_equal(inc.radii, [3.0, 0.0, np.inf])


@pytest.mark.parametrize("fn", [anms, anms_naive])
def test_zero_samples_select_nothing(fn):
    selected = fn(np.empty((0, 4)), np.empty(0), 5)
    assert selected.shape == (0,) and selected.dtype.kind == "i"


def test_zero_samples_have_no_radii():
    radii = anms_radii(np.empty((0, 4)), np.empty(0))
    assert radii.shape == (0,) and radii.dtype == float


@pytest.mark.parametrize("fn", [anms, anms_naive])
def test_bad_input(fn):
    good = np.zeros((3, 2)), np.ones(3)
    with pytest.raises(ValueError, match="sample 1"):
        fn(np.array([[0.0, 0.0], [np.nan, 0.0], [1.0, 1.0]]), good[1], 2)
    with pytest.raises(ValueError, match="sample 2"):
        fn(good[0], np.array([1.0, 1.0, np.inf]), 2)
    with pytest.raises(ValueError, match="sample 0"):
        fn(good[0], np.array([-1.0, 1.0, 1.0]), 2)
    for budget in (0, -3, 1.5, True):
        with pytest.raises(ValueError, match="budget"):
            fn(*good, budget)
    with pytest.raises(ValueError):
        fn(good[0], np.ones(4), 2)


def test_incremental_bad_input():
    with pytest.raises(ValueError, match="budget"):
        IncrementalANMS(0)
    inc = IncrementalANMS(3)
    inc.add([0.0, 1.0], 0.1)
    with pytest.raises(ValueError, match="sample 1"):
        inc.add([np.nan, 1.0], 0.1)
    with pytest.raises(ValueError, match="sample 1"):
        inc.add([0.0, 1.0], -0.1)
    with pytest.raises(ValueError, match="sample 1"):
        inc.add([0.0, 1.0], np.nan)
    with pytest.raises(ValueError):
        inc.add([0.0, 1.0, 2.0], 0.1)
    assert inc.n_samples == 1
