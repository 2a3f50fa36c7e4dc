"""False-alarm rate of the detection rule on records without FIV (rotorbearing.analysis.detection).

Expected values by construction: 2 s records of white noise (n0 = 1e-3 m/s^2/sqrt(Hz), 10 kHz, 99
Welch averages), whose band-over-flank prominence stays below 8 dB (tests/test_analysis_detection.py:
the per-bin estimate has a relative spread of about 0.1, so 10 dB = ten times the background does not
occur), and the same noise with a tone at an expected 30 dB prominence (always detected): k of the n
records carry the tone, so the false-alarm rate is k / n exactly, with the Wilson interval's closed
form written out here. A threshold rule on Gaussian noise gives a rate known in closed form
(1 - Phi(c sqrt(m))), which the estimate's 95 % interval must contain.
"""

import math

import numpy as np
import pytest
from scipy import stats

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.detection import DetectionSettings, expected_tone_prominence_db, false_alarm_rate

FS = 10000.0
T = np.arange(int(2.0 * FS)) / FS
N0 = 1e-3


def _records(n, toned, seed):
    rng = np.random.default_rng(seed)
    a = math.sqrt(10 ** 3.0 * 3 * N0**2 / 0.05)  # expected prominence 30 dB
    assert expected_tone_prominence_db(a, N0, 0.05) == pytest.approx(30.0)
    out = []
    for i in range(n):
        x = N0 * math.sqrt(FS / 2) * rng.standard_normal(T.size)
        if i in toned:
            x = x + a * np.sin(2 * np.pi * 1360.0 * T + rng.uniform(0, 2 * np.pi))
        out.append((T, x))
    return out


def _wilson(k, n, z=1.959963984540054):
    p = k / n
    c = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    h = z / (1 + z**2 / n) * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    return max(c - h, 0.0), min(c + h, 1.0)


def test_false_alarm_rate_is_the_constructed_share_with_its_wilson_interval():
    """60 records, 9 with a 30 dB tone: rate 9 / 60 = 0.15 exactly, interval the closed form (1e-12);
    pure noise alone: 0 of 40, interval [0, 0.0876]; the declared 5 % is then "undecided" for 0/40
    (upper end above 0.05) and "no" for 9/60 (lower end 0.081 above 0.05)."""
    toned = set(range(0, 60, 7))  # 0, 7, ..., 56
    assert len(toned) == 9
    far = false_alarm_rate(_records(60, toned, seed=11))
    assert (far.rate.successes, far.rate.trials) == (9, 60) and far.rate.estimate == 0.15
    assert far.rate.ci95 == pytest.approx(_wilson(9, 60), abs=1e-12)
    assert far.within(0.05) == "no"
    clean = false_alarm_rate(_records(40, set(), seed=12), DetectionSettings(margin_db=10.0))
    assert clean.rate.successes == 0 and clean.rate.ci95 == pytest.approx((0.0, _wilson(0, 40)[1]), abs=1e-12)
    assert clean.rate.ci95[1] == pytest.approx(0.0876, abs=1e-4)
    assert clean.within(0.05) == "undecided" and clean.within(0.1) == "yes"
    assert "10 dB" in clean.rule and clean.to_dict()["trials"] == 40


def test_a_declared_callable_rule_and_a_rate_known_in_closed_form():
    """A rule firing when the mean of m = 25 standard normals exceeds c = 0.3 fires with probability
    1 - Phi(c sqrt(m)) = 1 - Phi(1.5) = 0.0668; over 2000 seeded records the Wilson interval holds it and
    the estimate is within 4 binomial standard deviations."""
    rng = np.random.default_rng(5)
    t = np.arange(25) / FS
    recs = [(t, rng.standard_normal(25)) for _ in range(2000)]

    def mean_over_threshold(t_s, x):
        return float(np.mean(x)) > 0.3

    far = false_alarm_rate(recs, mean_over_threshold)
    p = 1.0 - stats.norm.cdf(1.5)
    assert far.rate.ci95[0] <= p <= far.rate.ci95[1]
    assert abs(far.rate.estimate - p) < 4 * math.sqrt(p * (1 - p) / 2000)
    assert far.rule == "mean_over_threshold"


def test_false_alarm_bad_input():
    """No records, a record too short for the rule, an unknown rule: ParameterError naming it."""
    with pytest.raises(ParameterError, match="no reference record"):
        false_alarm_rate([])
    with pytest.raises(ParameterError, match="segment_s"):
        false_alarm_rate([(T[:600], np.zeros(600))])
    with pytest.raises(ParameterError, match="rule must be"):
        false_alarm_rate([(T, np.zeros(T.size))], rule=10.0)
    with pytest.raises(ParameterError, match="max_rate"):
        false_alarm_rate([(T, np.ones(T.size))], rule=lambda t, x: False).within(1.5)
