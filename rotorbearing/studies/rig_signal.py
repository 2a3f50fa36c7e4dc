"""The signal the rig measured: horizontal bearing-housing acceleration at 87 rpm, both loads.

Run with ``rotorbearing run rig-signal [--quick | --preset NAME] [--out DIR] [--speed RPM]
[--realizations N] [--s2-revolutions M]``.

For each load case the multibody model with the bearing housing (``housing.enabled``;
load-independent friction otherwise, hypothesis H3 of the load-mechanisms study) runs at the
speed, and again with the constant friction coefficient of its surface speed (the FIV
reference: the same loads, no negative slope, so no friction vibration). The housing's
horizontal acceleration ``housing_a_y`` goes through the sensor model
(:mod:`rotorbearing.analysis.sensor`: accelerometer noise, anti-alias filter, 10 kHz
sampling) and the detection rule (:mod:`rotorbearing.analysis.detection`); the paper's
statements about Figs. 3 and 10 are judged by :mod:`rotorbearing.analysis.rig_spectrum`:

- S1 on each load's model run;
- S2 (shaft-speed harmonics below 800 Hz) on records of ``--s2-revolutions`` shaft revolutions
  (default 4: 2.76 s at 87 rpm, resolution f_r / 4 = 0.36 Hz), one per load, for the study's
  model and again with the rig's unbalance (balance grade G 6.3, docs/rig_protocol.md:
  :data:`HARMONIC_VARIANTS`); with ``--s2-revolutions 0`` (and in ``--quick``) S2 is judged on
  the short records and comes out "not judgeable", with the record length it needs;
- S3 (0.2 MPa against zero load below 800 Hz) on an ensemble of seeded realizations per load
  (:func:`rotorbearing.case.ensemble.realization_spec`, the preset's ``[ensemble]`` table or
  ``--realizations``): RMS and spectral centroid as means with 95 % intervals, yes / no /
  undecided.

Writes into ``--out`` (default ``results/rig_signal``): ``summary.json`` (per run: the
detection, the spectral numbers; S2's harmonic analysis per record, S3's ensemble statistics, the
statements S1-S3 with their verdicts), ``report.md``, a housing sensitivity table (mass, mount
stiffness and damping varied, one record per load, not in ``--quick``), ``fig3_analog.png``
(spectrum of the measured zero-load record with the friction band, the reference's beside it: a
detected and a not-detected case) and ``fig10_analog.png`` (zero load against 0.2 MPa, the
lateral region below 800 Hz marked).

``--quick``: the campaign's quick preset with a 0.1 s record (tests). ``--preset NAME``: the model
of a preset of ``models/presets/`` (without ``--preset`` the main job's, ``calibrated_film_tight``), with the
housing added as above; without ``--out`` it writes into ``results/rig_signal_<NAME>`` (preset
``default``'s into ``results/rig_signal``)
(:mod:`rotorbearing.studies.preset_option`). Every run starts from rest (the study's runs are
single cases at one speed, not the campaign's run-down).
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

from rotorbearing.argparsing import ArgumentParser, check_count, check_out_dir
from rotorbearing.presets import load_cases_by_load
from rotorbearing.studies import RESULTS_DIR
from rotorbearing.studies.preset_option import add_preset_options, chosen_preset, preset_out_dir

DEFAULT_OUT = RESULTS_DIR / "rig_signal"
LOADS = load_cases_by_load()  # the load cases of models/load_cases/, lightest first

#: S2's long records: name suffix -> parameter overrides on top of the study's model. "" is the
#: study's model (no unbalance: nothing turns with the shaft); ", G 6.3" adds the rig's unbalance,
#: the balance grade docs/rig_protocol.md finds for a stern shaft (ISO 21940-11 G 6.3 at 489 rpm:
#: 0.130 kg m, 10.8 N at 87 rpm), the excitation the paper reads its harmonics as (section 3.1).
HARMONIC_VARIANTS = {"": {}, ", G 6.3": {"load_case": {"balance_grade_mm_s": 6.3}}}

#: Default length of S2's records [shaft revolutions]: at least the 3 S2 needs
#: (:class:`~rotorbearing.analysis.rig_spectrum.SpectrumSettings`), 4 for a resolution of f_r / 4.
S2_REVOLUTIONS = 4


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run rig-signal", description=__doc__.splitlines()[0])
    add_preset_options(p, "quick preset, 0.1 s record (tests)")
    p.add_argument("--out", type=Path, default=None)
    p.add_argument("--speed", type=float, default=87.0, help="shaft speed [rpm], 22-141 (default 87, Figs. 3, 10)")
    p.add_argument("--realizations", type=int, default=None,
                   help="S3's realizations per load (>= 1; default: the preset's [ensemble] realizations)")
    p.add_argument("--s2-revolutions", type=int, default=None,
                   help=f"length of S2's records in shaft revolutions (0: none, S2 on the short records; "
                        f"default {S2_REVOLUTIONS}, 0 with --quick)")
    return p.parse_args(argv)


#: Housing sensitivity (not in --quick): name -> housing overrides on top of the defaults.
SENSITIVITY = {
    "mass x 0.5": {"mass_kg": 150.0},
    "mass x 2": {"mass_kg": 600.0},
    "stiffness x 0.2": {"stiffness_y_n_m": 1e8, "stiffness_z_n_m": 1e8},
    "stiffness x 5": {"stiffness_y_n_m": 2.5e9, "stiffness_z_n_m": 2.5e9},
    "damping ratio 0.01": {"damping_ratio": 0.01},
    "damping ratio 0.2": {"damping_ratio": 0.2},
}


def _overrides(preset, housing=None, extra=None):
    """Parameter overrides of the study's cases: the housing on (with ``housing`` changes), the quick record
    (preset ``quick``), then ``extra`` (nested tables, e.g. a longer record or an unbalance)."""
    over = {"housing": {"enabled": True, **(housing or {})}}
    if preset == "quick":
        from rotorbearing.studies.quick import quick_settings

        over["operating"] = dict(quick_settings("rig_signal")["operating"])  # models/studies/quick.toml
    for name, table in (extra or {}).items():
        over.setdefault(name, {}).update(table)
    return over


def case_spec(load, speed, preset="default", housing=None, reference=True, extra=None):
    """The CaseSpec of one run of the study: the model of ``preset`` (a name of
    :func:`rotorbearing.presets.preset_names`; ``quick`` with the study's 0.1 s record) with the
    housing, no replays, the runs kept (the measured records and all staves' amplitudes are read from
    the result); ``reference`` runs the constant-friction reference too; ``extra``: further nested
    parameter tables (:func:`_overrides`)."""
    from rotorbearing.case import CaseOutputs, CaseSpec

    spec = CaseSpec.from_preset(preset, load, speed, overrides=_overrides(preset, housing, extra),
                                outputs=CaseOutputs(reference=reference, keep_runs=True))
    return spec.replace(replay=dataclasses.replace(spec.replay, enabled=False, lyapunov=False))


def shaft_hz(speed_rpm) -> float:
    """Shaft rotation frequency [Hz] of ``speed_rpm`` [rpm] (n / 60)."""
    import math

    from rotorbearing.units import rpm_to_rad_s

    return float(rpm_to_rad_s(speed_rpm)) / (2.0 * math.pi)


def harmonic_specs(speed, revolutions, preset="default"):
    """S2's long runs: name (``"<load><variant>"``, :data:`HARMONIC_VARIANTS`) -> CaseSpec with a record of
    ``revolutions`` shaft revolutions [-] (``revolutions / f_r`` s) and no reference run."""
    record_s = revolutions / shaft_hz(speed)
    return {f"{load}{suffix}": case_spec(load, speed, preset, reference=False,
                                         extra={"operating": {"record_s": record_s}, **over})
            for suffix, over in HARMONIC_VARIANTS.items() for load in LOADS}


def ensemble_specs(speed, preset, ensemble):
    """S3's realizations: load -> [(CaseSpec, Realization), ...] (:func:`rotorbearing.case.ensemble.realization_spec`
    of the study's model without reference, realization i the same draw under both loads)."""
    from rotorbearing.case.ensemble import realization_spec

    return {load: [realization_spec(case_spec(load, speed, preset, reference=False), ensemble, i)
                   for i in range(ensemble.realizations)] for load in LOADS}


def run_case(spec):
    """Run ``spec`` (:func:`case_spec`) through :func:`rotorbearing.case.run_case`; the measured housing records.

    Returns dict: ``model`` / ``reference`` -> (t_daq [s], measured a_y [m/s^2]) when measured,
    ``<key>_stave_amplitude_m`` (largest over all staves [m]), ``status``, ``reference_status``
    (None without the reference), ``console`` and ``warnings`` (what Exudyn printed).
    """
    from rotorbearing.case import run_case as run_spec
    from rotorbearing.console import warning_lines

    result = run_spec(spec)
    reference = spec.outputs.reference
    out = {"status": result.status, "reference_status": result.reference_status if reference else None}
    runs = [("model", result.run)] + ([("reference", result.reference_run)] if reference else [])
    text = "".join(r.info.get("console", "") or "" for _, r in runs if r is not None)
    out["console"], out["warnings"] = text, warning_lines(text)
    sig = result.signals or {}
    for key, prefix in (("model", ""), ("reference", "reference_")):
        if f"{prefix}measured_t" in sig:
            out[key] = (sig[f"{prefix}measured_t"], sig[f"{prefix}measured_acceleration"])
            out[key + "_stave_amplitude_m"] = result.largest_stave_amplitude_m(reference=key == "reference")
    return out


def _figures(out, runs, settings):
    import rotorbearing.plotting  # noqa: F401  (Agg)
    import matplotlib.pyplot as plt

    from rotorbearing.analysis.bands import FRICTION_BAND_HZ
    from rotorbearing.analysis.rig_spectrum import welch_psd
    from rotorbearing.io import save_figure

    def panel(ax, load, title):
        for key, style, label in (("model", "-", "model (Table 1 friction)"),
                                  ("reference", "--", "reference (constant friction)")):
            if key in runs[load]:
                f, p = welch_psd(*runs[load][key], settings.segment_s)
                ax.semilogy(f, p, style, lw=1.0, label=label)
        ax.axvspan(*FRICTION_BAND_HZ, color="tab:orange", alpha=0.15,
                   label=f"friction band {FRICTION_BAND_HZ[0] / 1e3:g}-{FRICTION_BAND_HZ[1] / 1e3:g} kHz")
        ax.axvspan(0, settings.lateral_hi_hz, color="tab:blue", alpha=0.07,
                   label=f"lateral region < {settings.lateral_hi_hz:g} Hz")
        ax.set_xlim(0, 2000)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("PSD of horizontal housing acceleration [(m/s$^2$)$^2$/Hz]")
        ax.set_title(title)
        ax.legend(fontsize=7)

    fig, ax = plt.subplots(figsize=(7, 4))
    panel(ax, "zero-load", "Fig. 3 analog: measured horizontal housing acceleration, zero load")
    save_figure(fig, out / "fig3_analog.png")
    plt.close(fig)
    fig, axs = plt.subplots(1, 2, figsize=(12, 4), sharey=True)
    panel(axs[0], "zero-load", "Fig. 10(a) analog: zero load")
    panel(axs[1], "0.2mpa", "Fig. 10(b) analog: 0.2 MPa")
    save_figure(fig, out / "fig10_analog.png")
    plt.close(fig)


def _report(speed, summary):
    preset = summary["preset"]
    model = ("default multibody model with the bearing housing (300 kg on 5e8 N/m, zeta 0.05; "
             "rotorbearing.multibody.housing), load-independent Table 1 friction" if preset in ("default", "quick")
             else f"the multibody model of preset `{preset}` (models/presets/{preset}.toml: its stave, local "
                  "friction law, drive and bearing) with the bearing housing added (300 kg on 5e8 N/m, zeta 0.05; "
                  "rotorbearing.multibody.housing), every run from rest")
    lines = [f"# The signal the rig measured: horizontal housing acceleration at {speed:g} rpm", "",
             f"Preset `{preset}`. Model: {model}. Sensor: accelerometer noise "
             "1.5e-5 m/s^2/sqrt(Hz), anti-alias filter, 10 kHz sampling (rotorbearing.analysis.sensor). Detection: "
             "band peak of the Welch PSD in 1.1-1.6 kHz at least 10 dB over the median of its 400 Hz flanks. The "
             "reference run has a constant friction coefficient (no negative slope): the not-detected case.", "",
             "![Fig 3 analog](fig3_analog.png)", "", "![Fig 10 analog](fig10_analog.png)", "",
             "| load | run | detected | prominence [dB] | band peak [Hz] | RMS < 800 Hz [m/s^2] | "
             "centroid < 800 Hz [Hz] | stave amplitude [um] |", "|---|---|---|---|---|---|---|---|"]
    for load, entry in summary["runs"].items():
        for key in ("model", "reference"):
            d = entry.get(key)
            if d is None:
                lines.append(f"| {load} | {key} | run failed | | | | | |")
                continue
            lines.append(f"| {load} | {key} | {'yes' if d['detected'] else 'no'} | {d['prominence_db']:.1f} | "
                         f"{d['band_peak_hz']:.0f} | {d['lateral_rms_m_s2']:.3g} | {d['lateral_centroid_hz']:.0f} | "
                         f"{1e6 * d['stave_amplitude_m']:.1f} |")
    lines += ["", "## The paper's statements, judged on the model's measured records", "",
              "| id | the paper says | measured | verdict |", "|---|---|---|---|"]
    criteria = {}
    for st in summary["statements"]:
        lines.append(f"| {st['id']} | {st['paper']} | {st['measure']} | **{st['verdict']}** |")
        criteria.setdefault(st["id"].split()[0], st["criterion"])
    timing = ", ".join(f"{k} {v:.0f} s" for k, v in summary["timing_s"].items())
    lines += ["", "Criteria: " + "; ".join(f"{k}: {v}" for k, v in criteria.items()) + ".", "",
              *_s2_lines(summary["s2"]), *_s3_lines(summary["s3"]), *_sensitivity_lines(summary["sensitivity"]),
              f"Computed in {summary['wall_time_s']:.0f} s wall ({timing}).", ""]
    return "\n".join(lines)


def _s2_lines(s2):
    """S2's records: what a shaft-speed harmonic needs, what the records hold."""
    lines = ["## S2: are the peaks below 800 Hz harmonics of the shaft speed?", "",
             f"A harmonic k of the shaft frequency f_r = {s2['shaft_hz']:.3f} Hz is told from its neighbours only "
             "with a resolution of a fraction of f_r, i.e. a record of several revolutions (at least 3 here: "
             f"{s2['required_record_s']:.2f} s). The runs above (0.05 s Welch segments, 20 Hz resolution) cannot "
             "judge it. "]
    if not s2["revolutions"]:
        lines[-1] += ("No long record was run (--s2-revolutions 0, the default with --quick): S2 is judged on the "
                      "runs' own records.")
    else:
        lines[-1] += (f"Records of {s2['revolutions']} revolutions ({s2['record_s']:.3f} s) were run, one per load, "
                      "for the study's model (nothing in it turns with the shaft) and with the rig's unbalance (G 6.3, "
                      "docs/rig_protocol.md); each spectrum is one Hann segment of the whole record, so harmonic k "
                      "sits on bin k M. A prominent peak (10 dB over the region's median PSD) counts as a harmonic "
                      "when it lies in a harmonic's bin; a peak placed at random does so with the chance share 1/M.")
    lines += ["", "| record | revolutions M | resolution [Hz] | prominent peaks | in a harmonic's bin (orders) | "
              "share [95 % Wilson] | chance | verdict |", "|---|---|---|---|---|---|---|---|"]
    for name, h in s2["records"].items():
        if h["verdict"] == "not judgeable":
            lines.append(f"| {name} | {h['revolutions']:.2f} | - | - | - | - | - | not judgeable |")
            continue
        orders = ", ".join(str(k) for k, _ in h["harmonic_peaks"][:12]) + (" ..." if len(h["harmonic_peaks"]) > 12
                                                                           else "")
        share = "-" if h["share"] is None else f"{h['share']:.2f} [{h['share_ci95'][0]:.2f}, {h['share_ci95'][1]:.2f}]"
        lines.append(f"| {name} | {h['segment_revolutions']} | {h['resolution_hz']:.3f} | {len(h['peaks_hz'])} | "
                     f"{len(h['harmonic_peaks'])} ({orders or '-'}) | {share} | {h['chance_share']:.2f} | "
                     f"{h['verdict']} |")
    return lines + [""]


def _s3_lines(s3):
    """S3's ensembles: RMS and centroid per load with intervals, the paired ratio."""
    if s3 is None:
        return ["## S3 over an ensemble", "", "Not judged (a load's realizations failed).", ""]
    from rotorbearing.analysis.rig_spectrum import mean_ci_text as ci

    st = s3["ensemble"]
    how = ("one record per load (a realization of the ensemble failed): no interval" if st is None else
           f"{s3['realizations_judged']} realizations per load (base seed {st['base_seed']}; start-up ramp "
           f"+-{100 * st['ramp_jitter']:g} %, record start delayed by 0-{1e3 * st['start_offset_max_s']:g} ms; "
           "realization i is the same draw under both loads, rotorbearing/case/ensemble.py)")
    lines = ["## S3 over an ensemble of realizations", "", f"{how}. Means with 95 % Student-t intervals:", "",
             "| load | RMS < 800 Hz [m/s^2] | centroid < 800 Hz [Hz] |", "|---|---|---|"]
    for load, d in s3["per_load"].items():
        lines.append(f"| {load} | {ci(d['lateral_rms_m_s2'], '{:.3g}')} | {ci(d['lateral_centroid_hz'], '{:.0f}')} |")
    return lines + ["", f"Bigger amplitude under load: {s3['parts']['amplitude']}; higher-frequency content under "
                        f"load: {s3['parts']['frequency']}; RMS ratio 0.2 MPa / zero load of the paired realizations "
                        f"{ci(s3['rms_ratio'], '{:.2f}')}. S3: **{s3['verdict']}**.", ""]


def _sensitivity_lines(sensitivity):
    if not sensitivity:
        return []
    lines = ["## Sensitivity to the housing parameters (model runs; the paper gives none)", "",
             "One record per load and housing variant, so no interval and no S3 verdict: the numbers show how far "
             "the housing moves them.", "",
             "| housing | zero load: detected, prominence [dB] | 0.2 MPa: detected, prominence [dB] | "
             "RMS < 800 Hz, 0.2 MPa / zero load | centroid < 800 Hz, 0.2 MPa - zero load [Hz] |",
             "|---|---|---|---|---|"]
    for name, row in sensitivity.items():
        z, l = row["zero-load"], row["0.2mpa"]
        lines.append(f"| {name} | {'yes' if z['detected'] else 'no'}, {z['prominence_db']:.1f} | "
                     f"{'yes' if l['detected'] else 'no'}, {l['prominence_db']:.1f} | "
                     f"{l['lateral_rms_m_s2'] / z['lateral_rms_m_s2']:.2f} | "
                     f"{l['lateral_centroid_hz'] - z['lateral_centroid_hz']:+.0f} |")
    return lines + [""]


def _run_all(specs, what):
    """Run each spec (:func:`run_case`); name -> its output dict (a failed run keeps no ``model``)."""
    outs = {}
    for name, spec in specs.items():
        print(f"rig-signal: {what}, {name}", flush=True)
        outs[name] = run_case(spec)
    return outs


def _s3_records(speed, preset, ensemble):
    """S3's ensemble runs: (load -> [record, ...] of the realizations both loads completed, draws, outputs)."""
    specs = ensemble_specs(speed, preset, ensemble)
    outs = _run_all({f"{load} r{i}": sp for load, pairs in specs.items() for i, (sp, _) in enumerate(pairs)},
                    "S3 ensemble")
    both = [i for i in range(ensemble.realizations) if all("model" in outs[f"{load} r{i}"] for load in LOADS)]
    records = {load: [outs[f"{load} r{i}"]["model"] for i in both] for load in LOADS}
    draws = [dataclasses.asdict(specs[LOADS[0]][i][1]) for i in range(ensemble.realizations)]
    return records, draws, outs


def _sensitivity(speed, preset, settings, judged):
    """The housing variants (not in --quick): name -> per-load numbers of one record each."""
    from rotorbearing.analysis.rig_spectrum import record_numbers

    out = {}
    if len(judged["per_load"]) == len(LOADS):
        out["default"] = {**judged["per_load"], "housing": {}}
    for name, over in SENSITIVITY.items():
        print(f"rig-signal: housing sensitivity, {name}", flush=True)
        rec = {load: run_case(case_spec(load, speed, preset, over, reference=False)).get("model") for load in LOADS}
        if all(r is not None for r in rec.values()):
            out[name] = {**{load: record_numbers(*r, settings) for load, r in rec.items()}, "housing": over}
    return out


def main(argv=None) -> int:
    from rotorbearing.analysis.rig_spectrum import SpectrumSettings, judge_statements
    from rotorbearing.case.ensemble import preset_ensemble
    from rotorbearing.io import atomic_write_text, save_json, versions
    args = parse_args(argv)
    preset = chosen_preset(args)
    spec_of = {load: case_spec(load, args.speed, preset) for load in LOADS}  # bad --speed: exit 2 here
    n_real = check_count("--realizations", args.realizations)
    revolutions = check_count("--s2-revolutions", args.s2_revolutions, lo=0)
    revolutions = (0 if preset == "quick" else S2_REVOLUTIONS) if revolutions is None else revolutions
    ensemble = preset_ensemble(preset)
    ensemble = dataclasses.replace(ensemble, realizations=n_real) if n_real else ensemble
    s2_specs = harmonic_specs(args.speed, revolutions, preset) if revolutions else {}
    out = check_out_dir(args.out or preset_out_dir(DEFAULT_OUT, preset))
    settings = SpectrumSettings()
    t0, timing = time.perf_counter(), {}
    runs = _run_all(spec_of, "model and reference")
    timing["runs"] = time.perf_counter() - t0
    s2_outs = _run_all(s2_specs, f"S2 record of {revolutions} revolutions")
    timing["S2 records"] = time.perf_counter() - t0 - sum(timing.values())
    s3_records, draws, s3_outs = _s3_records(args.speed, preset, ensemble)
    timing["S3 ensemble"] = time.perf_counter() - t0 - sum(timing.values())
    harmonic_records = {k: o["model"] for k, o in s2_outs.items() if "model" in o} if s2_specs else None
    judged = judge_statements({load: runs[load]["model"] for load in LOADS if "model" in runs[load]},
                              shaft_hz=shaft_hz(args.speed), harmonic_records=harmonic_records,
                              ensembles=s3_records if all(s3_records.values()) else None, settings=settings)
    sensitivity = {} if preset == "quick" else _sensitivity(args.speed, preset, settings, judged)
    timing["sensitivity"] = time.perf_counter() - t0 - sum(timing.values())
    summary = _summary(args, preset, spec_of, runs, judged, settings, revolutions, ensemble, draws, s3_records, sensitivity)
    summary.update({"wall_time_s": time.perf_counter() - t0, "timing_s": timing, "versions": versions()})
    _write_console_log(out, {**runs, **s2_outs, **s3_outs})
    _figures(out, runs, settings)
    save_json(out / "summary.json", summary)
    atomic_write_text(out / "report.md", _report(args.speed, summary))
    print(f"rig-signal: wrote {out} in {summary['wall_time_s']:.0f} s")
    return 0


def _summary(args, preset, spec_of, runs, judged, settings, revolutions, ensemble, draws, s3_records, sensitivity):
    """summary.json without timing and versions (pure)."""
    from rotorbearing.analysis.rig_spectrum import record_numbers

    per_run = {}
    for load in LOADS:
        per_run[load] = {"status": runs[load]["status"], "reference_status": runs[load]["reference_status"]}
        for key in ("model", "reference"):
            if key in runs[load]:
                numbers = judged["per_load"].get(load) if key == "model" else record_numbers(*runs[load][key], settings)
                per_run[load][key] = {**numbers, "stave_amplitude_m": runs[load][key + "_stave_amplitude_m"]}
    f_r = shaft_hz(args.speed)
    s2 = {"shaft_hz": f_r, "required_record_s": settings.harmonic_min_revolutions / f_r, "revolutions": revolutions,
          "record_s": revolutions / f_r if revolutions else None, "records": judged["harmonics"]}
    s3 = judged["s3"]
    if s3 is not None:
        ens = all(s3_records.values())
        s3 = {**s3, "ensemble": dataclasses.asdict(ensemble) if ens else None, "draws": draws if ens else [],
              "realizations_judged": len(s3_records[LOADS[0]]) if ens else 1}
    return {"speed_rpm": args.speed, "sensitivity": sensitivity, "preset": preset,
            "record_s": spec_of[LOADS[0]].params.operating.record_s, "runs": per_run,
            "statements": judged["statements"], "s2": s2, "s3": s3}


def _write_console_log(out, outs):
    from rotorbearing.console import warning_summary
    from rotorbearing.io import atomic_write_text

    atomic_write_text(out / "console.log", "\n".join(f"--- {k}\n{v['console']}" for k, v in outs.items()))
    line = warning_summary({k: v["warnings"] for k, v in outs.items()}, where=str(out / "console.log"))
    if line:
        print(f"rig-signal: {line}")


if __name__ == "__main__":
    sys.exit(main())
