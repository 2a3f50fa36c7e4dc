"""Ensembles of seeded realizations of one case (rotorbearing.case.ensemble).

Expected values: the draws' ranges from the settings (ramp_s (1 -+ jitter), settle_s + [0, offset],
unbalance phase in [-pi, pi)); the seeds from numpy's SeedSequence with spawn_key (i,) (the
documented derivation); the ensemble statistics are checked against themselves only through
reproducibility (same seed: bit for bit) and agreement (two seeds: overlapping 95 % intervals, which
two samples of one distribution fail with a probability well below 5 %); mu_b against its definition
(mean friction torque / (R mean total normal force)) from the case's own summary fields.
"""

import dataclasses
import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.case import CaseSpec, ReplaySettings
from rotorbearing.case.ensemble import (
    EnsembleSettings,
    bearing_friction_coefficient,
    realization_seed,
    reference_records,
    realization_spec,
    run_ensemble,
)


def _spec():
    return CaseSpec.from_preset("quick", "0.2mpa", 87.0).replace(replay=ReplaySettings(enabled=False))


def test_realization_seeds_are_reproducible_distinct_and_size_independent():
    """Seed i of base s is SeedSequence(s, spawn_key=(i,))'s first 64-bit word: the same on every call,
    distinct over 1000 realizations and two bases, and the same whatever the ensemble size."""
    seeds = [realization_seed(7, i) for i in range(1000)]
    assert seeds == [realization_seed(7, i) for i in range(1000)]
    assert len(set(seeds) | {realization_seed(8, i) for i in range(1000)}) == 2000
    assert seeds[3] == int(np.random.SeedSequence(7, spawn_key=(3,)).generate_state(1, np.uint64)[0])
    spec = _spec()
    a = realization_spec(spec, EnsembleSettings(realizations=3, base_seed=7), 2)
    b = realization_spec(spec, EnsembleSettings(realizations=50, base_seed=7), 2)
    assert a == b


def test_realization_draws_stay_in_their_ranges():
    """Over 200 realizations: ramp_s within (1 -+ 0.05) of the preset's 0.02 s, settle_s within
    [0.02, 0.025] s, both spread over most of their range; no unbalance: the phase is kept; with an
    unbalance it spreads over [-pi, pi)."""
    spec = _spec()
    st = EnsembleSettings(realizations=200, base_seed=3)
    draws = [realization_spec(spec, st, i)[1] for i in range(200)]
    ramp = np.array([d.ramp_s for d in draws])
    settle = np.array([d.settle_s for d in draws])
    assert np.all((ramp >= 0.019) & (ramp <= 0.021)) and np.ptp(ramp) > 0.0018
    assert np.all((settle >= 0.02) & (settle <= 0.025)) and np.ptp(settle) > 0.0045
    assert all(d.unbalance_phase_rad == 0.0 for d in draws)
    s2, _ = realization_spec(spec, st, 5)
    assert s2.params.operating.ramp_s == draws[5].ramp_s and s2.params.operating.record_s == 0.05
    lc = dataclasses.replace(spec.params.load_case, unbalance_kg_m=0.01)
    unb = spec.replace(params=dataclasses.replace(spec.params, load_case=lc))
    ph = np.array([realization_spec(unb, st, i)[1].unbalance_phase_rad for i in range(200)])
    assert np.all((ph >= -math.pi) & (ph < math.pi)) and np.ptp(ph) > 5.5


def test_bad_ensemble_settings_name_the_field():
    for kw, match in ((dict(realizations=0), "ensemble.realizations"),
                      (dict(realizations=2.5), "ensemble.realizations"),
                      (dict(base_seed=-1), "ensemble.base_seed"), (dict(ramp_jitter=0.7), "ensemble.ramp_jitter"),
                      (dict(start_offset_max_s=-1e-3), "ensemble.start_offset_max_s")):
        with pytest.raises(ParameterError, match=match):
            EnsembleSettings(**kw)
    with pytest.raises(ParameterError, match="CaseSpec"):
        run_ensemble("quick")


def _overlap(a, b):
    return a["ci95"][0] <= b["ci95"][1] and b["ci95"][0] <= a["ci95"][1]


@pytest.mark.exudyn
def test_two_seeds_agree_within_their_intervals_and_a_seed_reproduces_bit_for_bit():
    """Quick preset, 0.2 MPa, 87 rpm, 0.05 s record, 4 realizations per base seed (1 and 2): the
    realizations differ (band peak spread > 0), the two ensembles' 95 % intervals of the band peak,
    the prominence, mu_b and the detection probability overlap; re-running base seed 1 with 2
    realizations reproduces its first two results bit for bit (every summary field but the wall-clock
    cost, and the signals); mu_b is torque / (R N) of the summary; the false-alarm rate of the rule on the
    references' measured records is the summary's reference detection probability (same k of n)."""
    from rotorbearing.analysis.detection import false_alarm_rate

    spec = _spec()
    e1 = run_ensemble(spec, EnsembleSettings(realizations=4, base_seed=1))
    e2 = run_ensemble(spec, EnsembleSettings(realizations=4, base_seed=2))
    s1, s2 = e1.summary(), e2.summary()
    assert s1["realizations"] == s1["completed"] == 4 == s2["completed"]
    assert s1["band_peak_m_s2"]["std"] > 0.0
    for key in ("band_peak_m_s2", "detection_prominence_db", "bearing_friction_coefficient", "detection_probability"):
        assert _overlap(s1[key], s2[key]), key
    again = run_ensemble(spec, EnsembleSettings(realizations=2, base_seed=1))
    for r, q in zip(again.results, e1.results[:2]):
        a, b = r.summary.to_dict(), q.summary.to_dict()
        a.pop("seconds_per_simulated_second"), b.pop("seconds_per_simulated_second")  # wall-clock cost only
        assert a == b
        assert np.array_equal(r.signals["bearing_acceleration"], q.signals["bearing_acceleration"])
    r0 = e1.results[0]
    expected = r0.friction_torque_mean_n_m / (0.185 / 2 * r0.normal_force_total.mean_n)
    assert bearing_friction_coefficient(r0) == pytest.approx(expected, rel=1e-12)
    assert 0.05 < expected < 0.4
    far = false_alarm_rate(reference_records(e1.results), spec.analysis.detection)
    ref = s1["reference_detection_probability"]
    assert (far.rate.successes, far.rate.trials) == (ref["successes"], ref["trials"]) == (ref["successes"], 4)
