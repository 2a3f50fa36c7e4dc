"""Ensemble statistics: Wilson interval, t-interval of a mean, interval-aware range verdicts.

Expected values: the Wilson score interval's closed form written out here (Wilson 1927) and the
published worked examples of Newcombe (1998), Stat. Med. 17:857, method 3 (81/263, 15/148, 0/20,
1/29, printed to 4 decimals, hence the 1e-4 tolerance); the t-interval against
scipy.stats.ttest_1samp(...).confidence_interval() and the hand value for 1..5
(3 -+ 2.776445 * 1.581139 / sqrt 5); the range verdicts against the set rule
rotorbearing.campaign.mechanisms.compresses_range applied to sets built by hand.
"""

import math

import numpy as np
import pytest
from scipy import stats

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.stats import (
    Proportion,
    compare_probabilities,
    detection_probability,
    mean_interval,
    range_verdict,
    wilson_interval,
)
from rotorbearing.campaign.mechanisms import compresses_range

Z95 = 1.959963984540054  # two-sided 95 % normal quantile


def _wilson_closed_form(k, n, z=Z95):
    p = k / n
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z / (1 + z**2 / n) * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    return centre - half, centre + half


@pytest.mark.parametrize("k, n", [(0, 1), (1, 1), (3, 10), (0, 20), (7, 7), (11, 140), (50, 100), (1, 1000)])
def test_wilson_interval_is_its_closed_form(k, n):
    """The interval is centre -+ half of the score formula (to 1e-12), contains k / n, and is clipped to
    [0, 1] exactly at k = 0 and k = n."""
    lo, hi = wilson_interval(k, n)
    ref_lo, ref_hi = _wilson_closed_form(k, n)
    assert lo == pytest.approx(max(ref_lo, 0.0), abs=1e-12)
    assert hi == pytest.approx(min(ref_hi, 1.0), abs=1e-12)
    assert lo <= k / n <= hi
    assert (lo == 0.0) == (k == 0) and (hi == 1.0) == (k == n)


@pytest.mark.validation
@pytest.mark.parametrize("k, n, lo, hi", [(81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605),
                                          (0, 20, 0.0000, 0.1611), (1, 29, 0.0061, 0.1718)])
def test_wilson_interval_matches_newcombe_1998(k, n, lo, hi):
    """Newcombe (1998), Stat. Med. 17:857, worked examples (a)-(d), method 3 (score interval without
    continuity correction), printed to 4 decimals."""
    got = wilson_interval(k, n)
    assert got[0] == pytest.approx(lo, abs=6e-5) and got[1] == pytest.approx(hi, abs=6e-5)


def test_wilson_interval_other_confidence():
    """At 99 % the closed form with z = 2.5758293 (the 0.995 normal quantile), to 1e-9."""
    lo, hi = wilson_interval(4, 25, confidence=0.99)
    assert (lo, hi) == pytest.approx(_wilson_closed_form(4, 25, z=2.5758293035489), abs=1e-9)


def test_wilson_bad_input_names_the_parameter():
    """k > n, n = 0, a negative or fractional count, confidence outside (0, 1): ParameterError."""
    with pytest.raises(ParameterError, match="successes = 5 must be <= trials = 4"):
        wilson_interval(5, 4)
    with pytest.raises(ParameterError, match="trials must be >= 1"):
        wilson_interval(0, 0)
    with pytest.raises(ParameterError, match="successes"):
        wilson_interval(-1, 4)
    with pytest.raises(ParameterError, match="trials"):
        wilson_interval(1, 2.5)
    with pytest.raises(ParameterError, match="confidence"):
        wilson_interval(1, 4, confidence=1.0)


def test_detection_probability_leaves_out_unjudged_records():
    """k / n over the judged realizations (None left out), with the Wilson interval of k of n."""
    p = detection_probability([True, None, False, True, True, None])
    assert (p.successes, p.trials, p.estimate) == (3, 4, 0.75)
    assert p.ci95 == wilson_interval(3, 4)
    assert p.to_dict()["ci95"] == list(wilson_interval(3, 4))
    with pytest.raises(ParameterError, match="no realization was judged"):
        detection_probability([None, None])


def test_mean_interval_matches_scipy_ttest_and_the_hand_value():
    """1..5: mean 3, s = 1.5811388, t_0.975,4 = 2.7764451, half width 1.9632432; a random sample's
    interval equals scipy.stats.ttest_1samp(...).confidence_interval() to 1e-12; NaN / None are left
    out; one value has no interval."""
    m = mean_interval([1.0, 2.0, 3.0, 4.0, 5.0])
    assert m.mean == 3.0 and m.n == 5
    assert m.std == pytest.approx(math.sqrt(2.5), rel=1e-14)
    assert m.ci95 == pytest.approx((3.0 - 1.9632432, 3.0 + 1.9632432), abs=1e-7)
    x = np.random.default_rng(3).normal(10.0, 2.0, 17)
    ci = stats.ttest_1samp(x, 0.0).confidence_interval(0.95)
    got = mean_interval(list(x) + [np.nan, None])
    assert got.n == 17 and got.ci95 == pytest.approx((ci.low, ci.high), rel=1e-12)
    one = mean_interval([4.2])
    assert one.mean == 4.2 and one.ci95 is None and one.std is None
    with pytest.raises(ParameterError, match="no finite value"):
        mean_interval([np.nan])


def _p(k, n):
    return Proportion(k, n, k / n, wilson_interval(k, n))


def test_compare_probabilities():
    """0/20 against 18/20: intervals [0, 0.161] and [0.699, 0.972] are disjoint, lower / higher; 9/20
    against 12/20 overlap."""
    assert compare_probabilities(_p(0, 20), _p(18, 20)) == "lower"
    assert compare_probabilities(_p(18, 20), _p(0, 20)) == "higher"
    assert compare_probabilities(_p(9, 20), _p(12, 20)) == "overlap"


SPEEDS = (22.0, 43.0, 87.0, 141.0)


def test_range_verdict_decided_cases_are_the_set_rule():
    """All intervals decided (0/20 or 20/20 at every speed): the verdict is compresses_range on the
    detected sets, yes ({87, 141} < {22, 43, 87, 141}) or no (equal sets)."""
    hi, lo = _p(20, 20), _p(0, 20)
    zero = [hi, hi, hi, hi]
    v = range_verdict(SPEEDS, [lo, lo, hi, hi], zero, compresses_range)
    assert v.verdict == "yes" and compresses_range(SPEEDS, (87.0, 141.0))
    assert v.sure_a == v.possible_a == (87.0, 141.0)
    assert [c for _, c in v.per_speed] == ["lower", "lower", "overlap", "overlap"]
    assert range_verdict(SPEEDS, zero, zero, compresses_range).verdict == "no"


def test_range_verdict_is_undecided_when_an_interval_straddles_the_threshold():
    """A loaded speed at 10/20 (interval 0.30-0.70 contains 0.5): with it the loaded set equals the
    zero-load set (no), without it it is a strict subset (yes), so undecided; the same speed at 2/20
    (0.03-0.30) decides it: yes."""
    hi = _p(20, 20)
    zero = [hi, hi, hi, hi]
    v = range_verdict(SPEEDS, [_p(10, 20), hi, hi, hi], zero, compresses_range)
    assert v.verdict == "undecided" and v.sure_a == (43.0, 87.0, 141.0) and v.possible_a == SPEEDS
    assert range_verdict(SPEEDS, [_p(2, 20), hi, hi, hi], zero, compresses_range).verdict == "yes"


def test_range_verdict_bad_input():
    with pytest.raises(ParameterError, match="one entry per speed"):
        range_verdict(SPEEDS, [_p(1, 2)], [_p(1, 2)] * 4, compresses_range)
    with pytest.raises(ParameterError, match="threshold"):
        range_verdict(SPEEDS[:1], [_p(1, 2)], [_p(1, 2)], compresses_range, threshold=1.5)
