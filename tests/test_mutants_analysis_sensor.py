"""Tests of rotorbearing.analysis.sensor written for mutants that the suite let survive.

Expected values: the sensor model as the module docstring states it (white noise of one-sided
density n0, i.e. standard deviation ``n0 sqrt(fs_in / 2)`` per input sample; causal Butterworth or
Chebyshev II low-pass; every ``fs_in / fs_daq``-th sample), recomputed here with numpy and scipy, and
the SensorSettings ranges.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import butter, sosfilt

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.sensor import SensorSettings, measure


def test_measure_is_the_documented_chain_written_out():
    """noise (seeded standard normals scaled by n0 sqrt(fs_in / 2)), causal Butterworth of the given
    order at cutoff_fraction * fs_daq, then decimation by fs_in / fs_daq: the same numbers (1e-12),
    here with non-default order, corner, rate and seed."""
    s = SensorSettings(noise_density=2e-3, sample_rate_hz=5000.0, cutoff_fraction=0.3, filter_order=3, seed=7,
                       filter_kind="butterworth")
    fs_in = 20000.0
    t = np.arange(4000) / fs_in
    a = np.sin(2 * np.pi * 700.0 * t) + 0.3 * np.sin(2 * np.pi * 3100.0 * t)
    noisy = a + 2e-3 * math.sqrt(fs_in / 2.0) * np.random.default_rng(7).standard_normal(t.size)
    ref = sosfilt(butter(3, 1500.0, btype="low", fs=fs_in, output="sos"), noisy)[::4]
    td, ad = measure(t, a, s)
    np.testing.assert_allclose(td, t[::4], rtol=0, atol=0)
    np.testing.assert_allclose(ad, ref, rtol=1e-12, atol=1e-15)
    assert s.cutoff_hz == pytest.approx(1500.0, rel=1e-15)


def test_outputs_do_not_alias_the_input():
    """The returned times are a new array: changing them leaves the caller's input untouched."""
    t = np.arange(2000) / 20000.0
    td, _ = measure(t, np.zeros_like(t), SensorSettings(noise_density=0.0))
    assert not np.shares_memory(td, t)


@pytest.mark.parametrize("n", [7, 1])
def test_records_shorter_than_eight_samples_refused(n):
    """At least 8 samples (ParameterError naming the inputs, not an IndexError)."""
    t = np.arange(n) / 10000.0
    with pytest.raises(ParameterError, match="t_s and acceleration_m_s2"):
        measure(t, np.zeros(n))


def test_eight_samples_accepted():
    t = np.arange(8) / 10000.0
    td, ad = measure(t, np.zeros(8), SensorSettings(noise_density=0.0))
    assert td.size == 8 and not ad.any()


@pytest.mark.parametrize("t", [np.arange(16)[::-1] / 1e4, np.r_[np.arange(8), np.arange(8) + 8.5] / 1e4,
                               np.zeros(16)])
def test_non_uniform_or_non_increasing_times_refused(t):
    with pytest.raises(ParameterError, match="uniformly increasing"):
        measure(t, np.zeros(t.size))


@pytest.mark.parametrize("fs_in", [15000.0, 5000.0, 10000.0 * (1 + 2e-5)])
def test_input_rate_must_be_an_integer_multiple(fs_in):
    """fs_in / fs_daq must be an integer >= 1 (to 1e-6): 1.5, 0.5 and 1.00002 are refused."""
    t = np.arange(64) / fs_in
    with pytest.raises(ParameterError, match="integer multiple"):
        measure(t, np.zeros(t.size))


def test_input_rate_equal_to_the_acquisition_rate_is_kept_sample_by_sample():
    """fs_in = fs_daq (ratio 1): every sample kept, no noise, a zero signal stays zero."""
    t = np.arange(64) / 10000.0
    td, ad = measure(t, np.zeros(64), SensorSettings(noise_density=0.0))
    np.testing.assert_array_equal(td, t)
    assert not ad.any()


@pytest.mark.parametrize("kw", [{"noise_density": -1e-6}, {"noise_density": 10.5}, {"sample_rate_hz": 0.5},
                                {"sample_rate_hz": 2e7}, {"cutoff_fraction": 0.0}, {"cutoff_fraction": 0.5},
                                {"filter_order": -1}, {"filter_order": 13}, {"seed": -1}, {"seed": 2**32},
                                {"filter_kind": "bessel"}, {"stopband_db": 19.0}, {"stopband_fraction": 0.4},
                                {"stopband_fraction": 1.0}])
def test_settings_out_of_range_refused(kw):
    """noise >= 0 (<= 10), rate in [1, 1e7] Hz, corner fraction in (0, 0.5), order 0-12, seed 0 .. 2^32 - 1,
    filter kind chebyshev2 or butterworth, stopband >= 20 dB, stopband edge above the passband edge."""
    (name,) = kw
    with pytest.raises(ParameterError, match=rf"sensor\.{name}"):
        SensorSettings(**kw)


def test_settings_range_ends_accepted():
    SensorSettings(noise_density=0.0)
    SensorSettings(noise_density=10.0)
    SensorSettings(sample_rate_hz=1.0)
    SensorSettings(sample_rate_hz=1e7)
    SensorSettings(filter_order=0)
    SensorSettings(filter_order=1, filter_kind="butterworth")
    SensorSettings(filter_order=12)
    with pytest.raises(ParameterError, match=r"sensor\.filter_order = 0 must be >= 1 for the butterworth"):
        SensorSettings(filter_order=0, filter_kind="butterworth")
    SensorSettings(seed=0)
    SensorSettings(seed=2**32 - 1)


@pytest.mark.parametrize("rel", [5e-7, -5e-7])
def test_input_rate_within_1e_6_of_an_integer_multiple_is_accepted(rel):
    """fs_in = 4 fs_daq (1 +- 5e-7): within the relative tolerance 1e-6 of the ratio (2e-6 of 4),
    from above and from below, so it is decimated by 4."""
    fs_in = 40000.0 * (1.0 + rel)
    t = np.arange(400) / fs_in
    td, _ = measure(t, np.zeros(t.size), SensorSettings(noise_density=0.0))
    assert td.size == 100


@pytest.mark.parametrize("field, end, outward", [("sample_rate_hz", 1e7, np.inf), ("sample_rate_hz", 1.0, 0.0),
                                                  ("noise_density", 10.0, np.inf)])
def test_first_value_beyond_a_closed_range_end_is_refused(field, end, outward):
    SensorSettings(**{field: end})
    with pytest.raises(ParameterError, match=rf"sensor\.{field}"):
        SensorSettings(**{field: float(np.nextafter(end, outward))})


def test_inputs_of_different_lengths_refused():
    """t_s and acceleration_m_s2 of different lengths: ParameterError naming them."""
    t = np.arange(16) / 10000.0
    with pytest.raises(ParameterError, match="t_s and acceleration_m_s2"):
        measure(t, np.zeros(15))


def test_measure_chebyshev_chain_written_out():
    """The default chain: causal Chebyshev II of the least order with <= 0.5 dB loss at 0.4 fs_daq and
    80 dB from 0.5 fs_daq (scipy cheb2ord / cheby2, recomputed here), then every 2nd sample (1e-12);
    at fs_in = fs_daq no filter (the noisy input itself)."""
    from scipy.signal import cheb2ord, cheby2

    s = SensorSettings(noise_density=2e-3, seed=5)
    fs_in = 20000.0
    t = np.arange(4000) / fs_in
    a = np.sin(2 * np.pi * 700.0 * t) + 0.3 * np.sin(2 * np.pi * 8650.0 * t)
    noisy = a + 2e-3 * math.sqrt(fs_in / 2.0) * np.random.default_rng(5).standard_normal(t.size)
    n, wn = cheb2ord(4000.0, 5000.0, 0.5, 80.0, fs=fs_in)
    assert n == 14
    ref = sosfilt(cheby2(n, 80.0, wn, btype="low", fs=fs_in, output="sos"), noisy)[::2]
    np.testing.assert_allclose(measure(t, a, s)[1], ref, rtol=1e-12, atol=1e-15)
    t1 = np.arange(64) / 10000.0
    x = np.random.default_rng(1).standard_normal(64)
    np.testing.assert_array_equal(measure(t1, x, SensorSettings(noise_density=0.0))[1], x)
