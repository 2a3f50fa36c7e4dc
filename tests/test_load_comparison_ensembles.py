"""The load comparison as ensembles: records per realization, the cache keyed on them, summary.json, verdicts.

Expected values: the realization seeds from numpy's SeedSequence(base_seed, spawn_key=(i,)) (the
documented derivation); cache behaviour from the sweep engine's definition (a case file is reused
only when its fingerprint, the record's hash, matches); detection probabilities and Wilson intervals
of hand-made ensembles from the closed form (k of n; wilson_interval is checked against Newcombe 1998
in tests/test_analysis_stats.py); the range verdict from the strict-subset rule on sets built by hand;
the decline rate against numpy's own least-squares polynomial fit and scipy's linregress standard
error (independent implementations of the same estimator). One real run (quick preset, 0.2 MPa, 87
rpm, two base seeds of 4 realizations) checks that two seeds agree within their intervals.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from scipy import stats as sps

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.stats import wilson_interval
from rotorbearing.campaign import ensembles as ce
from rotorbearing.campaign.load_comparison import campaign_ensemble, campaign_records, record_spec
from rotorbearing.case.ensemble import EnsembleSettings, realization_seed
from rotorbearing.commands.run import load_scenario
from rotorbearing.fiv.summary import FIVCaseSummary
from rotorbearing.sweep.casefile import fingerprint

ALL = [22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0]


def test_records_carry_realization_index_and_seed_and_a_larger_ensemble_keeps_the_first():
    """3 realizations of one case: ids <case>_r0..r2, one ensemble id, index and SeedSequence seed in each
    record, three distinct fingerprints; with 5 realizations the first three records (and fingerprints)
    are unchanged; another base seed changes every fingerprint."""
    three = campaign_records("quick", (87.0,), ("zero-load",), ensemble=EnsembleSettings(realizations=3, base_seed=4))
    assert [r["case_id"] for r in three] == ["zero-load_87rpm_r0", "zero-load_87rpm_r1", "zero-load_87rpm_r2"]
    assert {r["ensemble_id"] for r in three} == {"zero-load_87rpm"}
    for i, r in enumerate(three):
        assert r["realization"]["index"] == i
        assert r["realization"]["seed"] == int(np.random.SeedSequence(4, spawn_key=(i,)).generate_state(1, np.uint64)[0])
    fps = [fingerprint(r) for r in three]
    assert len(set(fps)) == 3
    five = campaign_records("quick", (87.0,), ("zero-load",), ensemble=EnsembleSettings(realizations=5, base_seed=4))
    assert [fingerprint(r) for r in five[:3]] == fps
    other = campaign_records("quick", (87.0,), ("zero-load",), ensemble=EnsembleSettings(realizations=3, base_seed=5))
    assert not set(fingerprint(r) for r in other) & set(fps)


def test_record_spec_applies_the_draws_and_refuses_a_wrong_seed():
    """The spec of a realization record has the realization's ramp (preset 0.02 s x (1 -+ 0.05)) and
    settling (0.02 s + [0, 5 ms]); a seed that is not SeedSequence(base, (i,))'s is an error naming it."""
    (rec,) = campaign_records("quick", (87.0,), ("0.2mpa",), ensemble=EnsembleSettings(realizations=1, base_seed=9))
    spec, draws = record_spec(rec, with_draws=True)
    assert spec.params.operating.ramp_s == draws.ramp_s and 0.019 <= draws.ramp_s <= 0.021
    assert 0.02 <= spec.params.operating.settle_s == draws.settle_s <= 0.025
    assert draws.seed == realization_seed(9, 0)
    rec["realization"]["seed"] += 1
    with pytest.raises(ParameterError, match=r"realization\]\.seed"):
        record_spec(rec)


def test_preset_ensemble_and_cli_overrides():
    """The presets declare their ensembles (quick and default 4, full larger); --realizations and
    --base-seed replace them, validated with the field named."""
    assert campaign_ensemble("quick").realizations == campaign_ensemble("default").realizations == 4
    assert campaign_ensemble("full").realizations > campaign_ensemble("default").realizations
    assert campaign_ensemble("quick", 7, 3) == EnsembleSettings(realizations=7, base_seed=3, protocol="rundown")
    with pytest.raises(ParameterError, match="ensemble.realizations"):
        campaign_ensemble("quick", 0)
    with pytest.raises(ParameterError, match="ensemble.base_seed"):
        campaign_ensemble("quick", None, -1)


def _fake_summary(record, case_dir):
    """A case file without physics: the realization's index decides detection (even index detected)."""
    i = record["realization"]["index"]
    s = FIVCaseSummary(load_case=record["load_case"], speed_rpm=record["speed_rpm"], status="success",
                       reference_status="success", fiv_present=True, detected=i % 2 == 0, band_peak_m_s2=1.0 + i,
                       detection_prominence_db=10.0 + i, detection_band_amplitude_m_s2=5.0,
                       reference_detection_prominence_db=2.0, reference_detection_band_amplitude_m_s2=0.01)
    return {**s.to_dict(), "spec": record_spec(record).to_dict(), "realization": record["realization"]}


def test_cache_is_keyed_on_the_realization(tmp_path):
    """Through the sweep engine: 2 realizations run; asking for 3 reuses the two (cached) and runs one; another
    base seed reuses none (every record's seed differs)."""
    from rotorbearing.sweep import run_cases

    def run(n, seed):
        recs = campaign_records("quick", (87.0,), ("zero-load",), ensemble=EnsembleSettings(realizations=n, base_seed=seed))
        return [o.status for o in run_cases(_fake_summary, recs, tmp_path, executor="serial", progress=False)]

    assert run(2, 0) == ["done", "done"]
    assert run(3, 0) == ["cached", "cached", "done"]
    assert run(3, 1) == ["done", "done", "done"]


def _entry(lc, n, k_det, trials, k_fiv=None):
    p = wilson_interval(k_det, trials)
    f = wilson_interval(trials if k_fiv is None else k_fiv, trials)
    return {"load_case": lc, "speed_rpm": n,
            "detection_probability": {"successes": k_det, "trials": trials, "estimate": k_det / trials, "ci95": list(p)},
            "fiv_present_probability": {"successes": trials if k_fiv is None else k_fiv, "trials": trials,
                                        "estimate": 1.0, "ci95": list(f)}}


def _entries(zero, loaded, trials=8):
    """Hand-made ensembles: load -> speed -> k detected of ``trials``."""
    out = {}
    for lc, ks in (("zero-load", zero), ("0.2mpa", loaded)):
        for n, k in zip(ALL, ks):
            out[f"{lc}_{n:g}rpm"] = _entry(lc, n, k, trials)
    return out


def test_range_verdict_reaches_yes_no_and_undecided():
    """8 realizations per speed (Wilson: 0/8 -> [0, 0.32], 8/8 -> [0.68, 1], 4/8 -> [0.22, 0.78]):
    zero load detected at every speed, 0.2 MPa at none <= 43 rpm: yes (the paper). 0.2 MPa detected
    everywhere too: no. 0.2 MPa undecided (4/8) at <= 43 rpm and zero load detected everywhere: the loaded
    set may equal the zero-load one or be a strict subset: undecided. Presence everywhere under both
    loads: no."""
    yes = ce.load_range_verdicts(_entries([8] * 7, [0, 0, 0, 0, 8, 8, 8]))
    assert yes["detected"]["verdict"] == "yes" and yes["detected"]["sure_a"] == [54.0, 87.0, 141.0]
    assert yes["fiv_present"]["verdict"] == "no"
    assert ce.load_range_verdicts(_entries([8] * 7, [8] * 7))["detected"]["verdict"] == "no"
    und = ce.load_range_verdicts(_entries([8] * 7, [4, 4, 4, 4, 8, 8, 8]))["detected"]
    assert und["verdict"] == "undecided"
    assert und["possible_a"] == ALL and und["sure_a"] == [54.0, 87.0, 141.0]


def test_speed_verdicts_status_from_the_wilson_interval():
    """0/4 -> not detected (upper end 0.49 < 1/2), 4/4 -> detected (0.51), 2/4 and 1/1 -> undecided."""
    entries = {"a": _entry("zero-load", 22.0, 0, 4), "b": _entry("zero-load", 27.0, 4, 4),
               "c": _entry("zero-load", 33.0, 2, 4), "d": _entry("zero-load", 43.0, 1, 1)}
    rows = ce.speed_verdicts(entries)["zero-load"]
    assert [r["status"] for r in rows] == ["not detected", "detected", "undecided", "undecided"]
    assert rows[0]["ci95"][1] == pytest.approx(0.4899, abs=1e-4)  # z^2 / (n + z^2), n = 4, z = 1.96
    with pytest.raises(ParameterError, match="verdict"):
        ce.speed_verdicts(entries, "loud")


def test_decline_rate_is_the_least_squares_slope_with_its_interval():
    """Slope of 20 log10(A) against log2(n) and its 95 % interval equal numpy.polyfit's slope and
    scipy.stats.linregress's standard error times t(0.975, m - 2), on scattered synthetic points
    (6 dB per doubling plus noise)."""
    rng = np.random.default_rng(3)
    n = np.repeat([22.0, 27.0, 33.0, 43.0, 54.0, 87.0], 4)
    a = 10.0 ** ((6.0 * np.log2(n) + rng.normal(0.0, 1.5, n.size)) / 20.0)
    d = ce.decline_rate(n, a)
    x, y = np.log2(n), 20 * np.log10(a)
    assert d["db_per_doubling"] == pytest.approx(np.polyfit(x, y, 1)[0], rel=1e-10)
    half = sps.linregress(x, y).stderr * sps.t.ppf(0.975, n.size - 2)
    assert d["ci95"] == pytest.approx([d["db_per_doubling"] - half, d["db_per_doubling"] + half], rel=1e-10)
    assert 4.0 < d["db_per_doubling"] < 8.0 and d["points"] == 24
    assert ce.decline_rate([22.0, 22.0, 22.0], [1.0, 2.0, 3.0]) is None


def _fake_chain(record, case_dir):
    """A run-down chain of fake cases (:func:`_fake_summary` for each of its cases)."""
    return {"chain": [_fake_summary(r, case_dir / r["case_id"]) for r in record["chain"]]}


@pytest.mark.parametrize("protocol", ["rest", "rundown"])
def test_summary_json_schema_from_a_campaign_of_fake_cases(tmp_path, monkeypatch, protocol):
    """The study on fake cases (serial, 3 realizations, two speeds): summary.json has per case realizations,
    detection_probability {successes, trials, estimate, ci95}, band_peak_m_s2 / detection_prominence_db /
    bearing_friction_coefficient {mean, ci95}; per load the detected speeds with probabilities; the range
    verdict one of yes / no / undecided; summary.csv one row per realization with its index and seed; both
    declared rules' false alarms on the references (2 dB, 0.01 m/s^2: 0 of 12) and power.
    Fake case: realizations 0 and 2 detected, 1 not (2 of 3), band peaks 1, 2, 3 (mean 2, t interval
    2 -+ 4.303 / sqrt(3)). Both protocols (cases one by one, or as run-down chains expanded back to
    their cases) give the same per-case files."""
    import csv

    mod = load_scenario("load-comparison")
    monkeypatch.setattr("rotorbearing.campaign.load_comparison.load_comparison_case", _fake_summary)
    monkeypatch.setattr("rotorbearing.campaign.load_comparison.load_comparison_chain", _fake_chain)
    rc = mod.main(["--quick", "--out", str(tmp_path), "--executor", "serial", "--no-progress", "--speeds", "33", "87",
                   "--realizations", "3", "--protocol", protocol])
    assert rc == 0
    data = json.loads((tmp_path / "summary.json").read_text())
    assert data["ensemble"]["realizations"] == 3 and data["ensemble"]["protocol"] == protocol
    assert (tmp_path / "cases" / ("0.2mpa_rundown_r2.json" if protocol == "rundown" else "0.2mpa_87rpm_r2.json")).exists()
    assert set(data["cases"]) == {f"{lc}_{n}rpm" for lc in ("zero-load", "0.2mpa") for n in (33, 87)}
    c = data["cases"]["0.2mpa_87rpm"]
    assert c["realizations"] == 3 and c["realization_case_ids"] == ["0.2mpa_87rpm_r0", "0.2mpa_87rpm_r1",
                                                                     "0.2mpa_87rpm_r2"]
    assert c["detection_probability"] == {"successes": 2, "trials": 3, "estimate": 2 / 3,
                                          "ci95": list(wilson_interval(2, 3))}
    assert c["band_peak_m_s2"]["mean"] == pytest.approx(2.0)
    assert c["band_peak_m_s2"]["ci95"] == pytest.approx([2.0 - 4.302653 / 3 ** 0.5, 2.0 + 4.302653 / 3 ** 0.5], rel=1e-6)
    assert set(c["detection_prominence_db"]) >= {"mean", "ci95"} and "bearing_friction_coefficient" in c
    rows = data["detected_speeds"]["0.2mpa"]
    assert [(r["speed_rpm"], r["probability"], r["status"]) for r in rows] == [(33.0, 2 / 3, "undecided"),
                                                                                 (87.0, 2 / 3, "undecided")]
    assert data["range_verdict"]["detected"]["verdict"] in ("yes", "no", "undecided")
    assert data["range_verdict"]["detected"]["verdict"] == "undecided"
    assert set(data["fig11"]) == {"zero-load", "0.2mpa"}
    with open(tmp_path / "summary.csv") as fh:
        table = list(csv.DictReader(fh))
    assert len(table) == 12
    assert [(r["realization"], r["realization_seed"]) for r in table[:3]] == [
        (str(i), str(realization_seed(0, i))) for i in range(3)]
    rules = data["detection_rules"]  # both declared rules on the 12 fake references (2 dB, 0.01 m/s^2): none fires
    for rule in ("prominence", "amplitude"):
        assert (rules["all"][rule]["false_alarm"]["successes"], rules["all"][rule]["false_alarm"]["trials"]) == (0, 12)
        assert rules["all"][rule]["power"]["successes"] == 12  # prominences 10-12 dB >= 10, 5 m/s^2 >= 0.316
        assert rules["per_load"]["0.2mpa"][rule]["false_alarm"]["trials"] == 6
    report = (tmp_path / "report.md").read_text()
    assert "Every case as an ensemble" in report and "Fig 11 judged as a prediction" in report
    assert "declared detection rules on this campaign's records" in report
    assert (tmp_path / "figures" / "fig11_ensemble.png").stat().st_size > 0


@pytest.mark.exudyn
def test_two_seeds_of_the_campaign_agree_within_their_intervals(tmp_path):
    """A real short run through the campaign (quick preset, 0.2 MPa, 87 rpm, 4 realizations, base seeds 1
    and 2; about 15 s of CPU): every realization succeeds, and the two ensembles' 95 % intervals of the
    band peak, prominence, band amplitude, mu_b and the detection probability overlap (two samples of one
    distribution; a failure at 95 % per interval would be a rare event, see tests/test_case_ensemble.py)."""
    mod = load_scenario("load-comparison")
    out = {}
    for seed in (1, 2):
        d = tmp_path / f"seed{seed}"
        rc = mod.main(["--quick", "--out", str(d), "--no-progress", "--workers", "2", "--speeds", "87",
                       "--load-cases", "0.2mpa", "--base-seed", str(seed)])
        assert rc == 0
        out[seed] = json.loads((d / "summary.json").read_text())["cases"]["0.2mpa_87rpm"]
    a, b = out[1], out[2]
    assert a["completed"] == b["completed"] == 4
    assert a["band_peak_m_s2"]["std"] > 0.0
    for key in ("band_peak_m_s2", "detection_prominence_db", "detection_band_amplitude_m_s2",
                "bearing_friction_coefficient", "detection_probability"):
        assert a[key]["ci95"][0] <= b[key]["ci95"][1] and b[key]["ci95"][0] <= a[key]["ci95"][1], key


def test_case_spectrum_takes_a_reference_one_sample_longer():
    """A drawn record start between two samples gives the reference record 4001 samples against the run's
    4000 (measured in the default campaign): the spectrum figure draws both, the reference on its own grid
    (a one-sided spectrum of m samples has m // 2 + 1 bins: 2001 for 4000 and for 4001; before, the
    reference was paired with the run's 4000 times and the figure raised)."""
    from rotorbearing.campaign.plot import plot_case_spectrum

    fs = 20000.0
    t = 0.1 + np.arange(4000) / fs
    data = {"t": t, "bearing_acceleration": np.sin(2 * np.pi * 1350.0 * t),
            "reference_bearing_acceleration": 1e-3 * np.sin(2 * np.pi * 1350.0 * (0.1 + np.arange(4001) / fs))}
    fig = plot_case_spectrum(data, "test")
    sizes = sorted(len(line.get_xdata()) for line in fig.axes[0].get_lines() if len(line.get_xdata()) > 100)
    assert sizes == [2001, 2001]


def test_rundown_chains_order_ids_and_start_flags():
    """The run-down protocol's engine records (rundown_chains): one chain per load case and realization
    (2 loads x 2 realizations of the seven speeds: 4 chains), each in the paper's run-down order
    141 -> 22 rpm, the first case from rest (no ``start`` entry: the field's default is left out of the
    record), every later one ``start = "previous"``; the chain holds the case records themselves (case ids
    unchanged), so its fingerprint changes with any case's draw. A speed given twice is refused."""
    from rotorbearing.campaign.load_comparison import rundown_chains

    recs = campaign_records("quick", ALL, ensemble=EnsembleSettings(realizations=2, base_seed=0))
    chains = rundown_chains(recs)
    assert sorted(c["case_id"] for c in chains) == sorted(f"{lc}_rundown_r{i}" for lc in ("zero-load", "0.2mpa")
                                                          for i in (0, 1))
    for c in chains:
        assert [r["speed_rpm"] for r in c["chain"]] == sorted(ALL, reverse=True)
        assert "start" not in c["chain"][0]["params"]["operating"]
        assert {r["params"]["operating"]["start"] for r in c["chain"][1:]} == {"previous"}
        assert len({r["realization"]["index"] for r in c["chain"]}) == 1
    assert sorted(r["case_id"] for c in chains for r in c["chain"]) == sorted(r["case_id"] for r in recs)
    assert all("start" not in r["params"]["operating"] for r in recs)  # the input records are not changed
    other = rundown_chains(campaign_records("quick", ALL, ensemble=EnsembleSettings(realizations=2, base_seed=1)))
    assert fingerprint(chains[0]) != fingerprint(other[0])
    with pytest.raises(ParameterError, match="appears twice"):
        rundown_chains(recs + recs[:1])


def test_expand_chains_gives_one_outcome_per_record_in_order():
    """expand_chains: each case record gets its chain's status and its own summary, in the order of the records
    (not of the chains), with an equal share of the chain's wall time; a failed chain gives each of its cases
    the chain's error and no summary."""
    from rotorbearing.campaign.load_comparison import expand_chains, rundown_chains
    from rotorbearing.sweep import CaseOutcome

    recs = campaign_records("quick", (22.0, 87.0), ("zero-load",), ensemble=EnsembleSettings(realizations=2))
    chains = rundown_chains(recs)
    outcomes = [CaseOutcome(chains[0]["case_id"], "done", {"chain": [{"id": r["case_id"]} for r in chains[0]["chain"]]},
                            wall_time_s=10.0),
                CaseOutcome(chains[1]["case_id"], "error", None, error="boom", wall_time_s=4.0)]
    got = expand_chains(recs, chains, outcomes)
    assert [o.case_id for o in got] == [r["case_id"] for r in recs]
    by = {o.case_id: o for o in got}
    for r in chains[0]["chain"]:
        assert by[r["case_id"]].summary == {"id": r["case_id"]} and by[r["case_id"]].wall_time_s == 5.0
    for r in chains[1]["chain"]:
        o = by[r["case_id"]]
        assert (o.status, o.summary, o.error, o.wall_time_s) == ("error", None, "boom", 2.0)


def test_protocol_is_validated():
    """EnsembleSettings.protocol is one of rest / rundown, named in the error."""
    assert EnsembleSettings().protocol == "rest"
    with pytest.raises(ParameterError, match="ensemble.protocol"):
        EnsembleSettings(protocol="runup")


def test_case_signals_path_never_takes_the_other_protocols_file(tmp_path):
    """A folder run under both protocols holds both signal files of a case: cases/<case>/signals.npz (rest) and
    cases/<chain>/<case>/signals.npz (run-down); each protocol finds its own, and None when its own is missing."""
    from rotorbearing.studies.campaign_cases import case_signals_path

    rec = campaign_records("quick", (87.0,), ("zero-load",), ensemble=EnsembleSettings(realizations=2))[1]
    assert case_signals_path(tmp_path, rec, "rundown") is None
    rest = tmp_path / "cases" / rec["case_id"] / "signals.npz"
    rest.parent.mkdir(parents=True)
    rest.write_bytes(b"r")
    assert case_signals_path(tmp_path, rec, "rest") == rest and case_signals_path(tmp_path, rec, "rundown") is None
    down = tmp_path / "cases" / "zero-load_rundown_r1" / rec["case_id"] / "signals.npz"
    down.parent.mkdir(parents=True)
    down.write_bytes(b"d")
    assert case_signals_path(tmp_path, rec, "rundown") == down and case_signals_path(tmp_path, rec, "rest") == rest


def test_the_setup_table_cites_the_preset_where_it_departs_from_the_defaults():
    """The report's set-up table gives each value's source. A preset value that differs from the model's parameter
    defaults cites the preset file (the main job's clearance, stave, law, water and drive train), not the defaults'
    reasoning, which it used to print for every preset (the main job's report called its identified 0.1 mm
    clearance "assumption: 0.27 % of D" and its identified law "lowest-rms smooth fit"); a value the preset keeps
    keeps its source. A mean-speed law is written with its term's nodes. The default preset's table is the
    defaults' own."""
    from rotorbearing.case import CaseSpec
    from rotorbearing.studies.load_comparison import _setup_table

    p = CaseSpec.from_preset("calibrated_film_tight", "0.2mpa", 87.0).params
    rows = {name: (value, source) for name, value, source in _setup_table(p, "rundown", "calibrated_film_tight")}
    cited = "preset calibrated_film_tight (models/presets/calibrated_film_tight.toml"
    for name in ("radial clearance", "stave", "friction law", "water in the bearing", "drive"):
        assert rows[name][1].startswith(cited), name
    for name in ("shaft", "stern bearing", "liner stiffness", "forward support", "time step"):
        assert "models/presets/" not in rows[name][1], name
    assert rows["radial clearance"][0] == "0.1 mm" and rows["drive"][0] == "train"
    assert "mu0 = 0.81" in rows["friction law"][0] and "4.73674 m/s: 0.1008" in rows["friction law"][0]
    d = CaseSpec.from_preset("default", "0.2mpa", 87.0).params
    assert all("models/presets/" not in src for _, _, src in _setup_table(d, "rundown", "default"))
    assert dict((n, v) for n, v, _ in _setup_table(d, "rundown", "default"))["water in the bearing"] == "none"


def test_every_preset_has_its_own_default_folder_and_the_cli_offers_every_preset():
    """Without --out a preset's campaign goes to its own folder (the default preset's to
    results/load_comparison, the calibrated_film_tight preset's, the README's main job, to
    results/load_comparison_calibrated_film_tight), so that e.g. `--preset fe` cannot replace the committed
    campaign's summary; --preset offers every preset file (models/presets/*.toml) and refuses an
    unknown name with exit 2 (argparse)."""
    from rotorbearing.presets import preset_names
    from rotorbearing.studies import load_comparison as study

    names = preset_names()
    dirs = {n: study.default_out_dir(n) for n in names}
    assert dirs["default"] == study.DEFAULT_OUT and study.DEFAULT_OUT.name == "load_comparison"
    assert len(set(dirs.values())) == len(names)
    assert all(dirs[n].name == f"load_comparison_{n}" for n in names if n != "default")
    for n in names:
        assert study.parse_args(["--preset", n]).preset == n
    with pytest.raises(SystemExit) as e:
        study.parse_args(["--preset", "nonesuch"])
    assert e.value.code == 2


def _fake_summary_one_model_failure(record, case_dir):
    """As _fake_summary, but realization 1 at 0.2 MPa, 87 rpm is a model run that did not complete (the
    engine ran it; its static solve failed), as in the calibrated campaign of 2026-12-18."""
    out = _fake_summary(record, case_dir)
    if record["load_case"] == "0.2mpa" and record["speed_rpm"] == 87.0 and record["realization"]["index"] == 1:
        s = FIVCaseSummary(load_case=record["load_case"], speed_rpm=record["speed_rpm"], status="failed",
                           message="static equilibrium did not converge", reference_status="success")
        out = {**s.to_dict(), "spec": out["spec"], "realization": out["realization"]}
    return out


def test_a_failed_model_run_is_counted_failed_and_fails_the_run(tmp_path, monkeypatch, capsys):
    """A realization whose model run failed is not judged: its case says completed 2, failed 1 of 3 (before,
    failed counted only cases without any file, 0 here), the detection has 2 trials, the run says "2 of 3"
    judged for that case's share and names the case on stderr, and exits 1 (not every case was judged)."""
    mod = load_scenario("load-comparison")
    monkeypatch.setattr("rotorbearing.campaign.load_comparison.load_comparison_case", _fake_summary_one_model_failure)
    rc = mod.main(["--quick", "--out", str(tmp_path), "--executor", "serial", "--no-progress", "--speeds", "87",
                   "--realizations", "3", "--protocol", "rest"])
    assert rc == 1
    c = json.loads((tmp_path / "summary.json").read_text())["cases"]["0.2mpa_87rpm"]
    assert (c["realizations"], c["completed"], c["failed"]) == (3, 2, 1)
    assert c["detection_probability"]["trials"] == 2
    z = json.loads((tmp_path / "summary.json").read_text())["cases"]["zero-load_87rpm"]
    assert (z["completed"], z["failed"]) == (3, 0)
    io = capsys.readouterr()
    assert "0.2mpa_87rpm_r1: model run failed: static equilibrium did not converge" in io.err
    assert "5 of 6 realizations judged" in io.out


def test_unjudged_names_engine_failures_and_model_runs_that_did_not_complete():
    """studies.campaign_cases.unjudged, the one definition of "failed" for the campaign studies: an engine
    failure (ok false, its error's first line), an engine success without a summary, a summary whose
    status is not "success", and one whose constant-friction reference failed (not judged by
    CaseResult.success, the definition of the case entries' completed count) are listed in order with
    their reason; a successful case is not."""
    from types import SimpleNamespace as O

    from rotorbearing.studies.campaign_cases import unjudged

    rec = campaign_records("quick", (87.0,), ("zero-load",), ensemble=EnsembleSettings(realizations=1))[0]
    ok = _fake_summary(rec, None)
    failed = {**FIVCaseSummary(load_case="zero-load", speed_rpm=87.0, status="failed",
                               message="static equilibrium did not converge", reference_status="success").to_dict(),
              "spec": ok["spec"], "realization": ok["realization"]}
    no_ref = {**FIVCaseSummary(load_case="zero-load", speed_rpm=87.0, status="success", reference_status="failed",
                               band_peak_m_s2=1.0).to_dict(), "spec": ok["spec"], "realization": ok["realization"]}
    outcomes = [O(case_id="a", ok=True, summary=ok, error=None),
                O(case_id="b", ok=False, summary=None, error="Traceback\nboom"),
                O(case_id="c", ok=True, summary={}, error=None),
                O(case_id="d", ok=True, summary=failed, error=None),
                O(case_id="e", ok=True, summary=no_ref, error=None)]
    assert unjudged(outcomes) == [("b", "failed: Traceback"), ("c", "failed: no result"),
                                  ("d", "model run failed: static equilibrium did not converge"),
                                  ("e", "reference run failed")]


def test_rule_verdicts_of_the_verdict_rule_are_the_campaigns_own():
    """rotorbearing.campaign.ensembles.rule_verdicts on the committed main-job campaign
    (results/load_comparison_calibrated_film_tight/summary.json, its realizations' case summaries): the verdict
    rule (prominence, as declared in the preset) recomputed from each realization's `detection_rules_fired`
    gives the campaign's own detected speeds (status and k of n at every case) and range verdict: one
    pipeline, two readings. The amplitude rule fires on every realization there (band amplitudes of at
    least 36 m/s^2 against the 0.316 m/s^2 threshold), so it detects every speed under both loads and its
    range verdict is "no"."""
    from rotorbearing.case import CaseResult
    from rotorbearing.campaign.ensembles import rule_verdicts

    from rotorbearing.studies.preset_option import CAMPAIGN_PRESET

    s = json.loads((Path(__file__).resolve().parents[1] / "results" / f"load_comparison_{CAMPAIGN_PRESET}"
                    / "summary.json").read_text())
    assert s["ensemble"]["realizations"] == 4 and not s["errors"]
    groups = {}
    for cid, d in s["realization_cases"].items():
        g = groups.setdefault(cid.rsplit("_r", 1)[0], {"load_case": d["load_case"], "speed_rpm": d["speed_rpm"],
                                                       "results": []})
        g["results"].append(CaseResult.from_dict(d))
    v = rule_verdicts(groups)
    assert v["prominence"]["detected_speeds"] == s["detected_speeds"]
    assert v["prominence"]["range_verdict"] == s["range_verdict"]["detected"]
    for lc in ("zero-load", "0.2mpa"):
        assert [r["status"] for r in v["amplitude"]["detected_speeds"][lc]] == ["detected"] * 7
    assert v["amplitude"]["range_verdict"]["verdict"] == "no"


def test_table1_check_against_its_closed_form_and_on_the_committed_main_job():
    """campaign.ensembles.table1_check: per speed of the 0.2 MPa cases that Table 1 has, residual = mu_b - Table 1
    (and its interval shifted by Table 1), within = |residual| <= 0.02; other load cases and speeds without a row
    are left out; None without any. Synthetic entries with hand-computed residuals. And the committed main job's
    summary.json carries it as calibration.this_run_table1: all 7 speeds within 0.02 (issue 15: the calibrated
    default model meets Table 1 at the bearing level), its worst the README's 0.016, and its rows equal to the
    cases' own bearing_friction_coefficient."""
    import json

    from rotorbearing.campaign.ensembles import table1_check
    from rotorbearing.studies.preset_option import CAMPAIGN_PRESET

    def e(load, n, mean, ci=None):
        return {"load_case": load, "speed_rpm": n, "bearing_friction_coefficient": {"mean": mean, "ci95": ci}}

    entries = {"a": e("0.2mpa", 22.0, 0.40, [0.39, 0.41]), "b": e("0.2mpa", 87.0, 0.185), "c": e("zero-load", 22.0, 0.1),
               "d": e("0.2mpa", 100.0, 0.2)}
    out = table1_check(entries, {22.0: 0.391, 87.0: 0.158})
    assert [r["speed_rpm"] for r in out["rows"]] == [22.0, 87.0]
    a, b = out["rows"]
    assert a["residual"] == pytest.approx(0.009, abs=1e-12) and a["within"]
    assert a["residual_ci95"] == pytest.approx([-0.001, 0.019], abs=1e-12)
    assert b["residual"] == pytest.approx(0.027, abs=1e-12) and not b["within"] and b["residual_ci95"] is None
    assert out["worst_abs_residual"] == pytest.approx(0.027, abs=1e-12) and not out["all_within"]
    assert table1_check({"c": entries["c"]}, {22.0: 0.391}) is None
    s = json.loads((Path(__file__).resolve().parents[1] / "results" / f"load_comparison_{CAMPAIGN_PRESET}"
                    / "summary.json").read_text())
    check = s["calibration"]["this_run_table1"]
    assert check["all_within"] and len(check["rows"]) == 7 and round(check["worst_abs_residual"], 3) == 0.016
    for r in check["rows"]:
        assert r["mu_b"] == s["cases"][f"0.2mpa_{r['speed_rpm']:g}rpm"]["bearing_friction_coefficient"]["mean"]
