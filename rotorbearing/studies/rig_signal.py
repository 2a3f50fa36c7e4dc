"""The signal the rig measured: horizontal bearing-housing acceleration at 87 rpm, both loads.

Run with ``rotorbearing run rig-signal [--quick] [--out DIR] [--speed RPM]``.

For each load case the multibody model with the bearing housing (``housing.enabled``;
load-independent friction otherwise, hypothesis H3 of the load-mechanisms study) runs at the
speed, and again with the constant friction coefficient of its surface speed (the FIV
reference: the same loads, no negative slope, so no friction vibration). The housing's
horizontal acceleration ``housing_a_y`` goes through the sensor model
(:mod:`rotorbearing.analysis.sensor`: accelerometer noise, anti-alias filter, 10 kHz
sampling) and the detection rule (:mod:`rotorbearing.analysis.detection`); the paper's
statements about Figs. 3 and 10 are judged by :mod:`rotorbearing.analysis.rig_spectrum`.

Writes into ``--out`` (default ``results/rig_signal``): ``summary.json`` (per run: the
detection, the spectral numbers; the statements S1-S3 with their verdicts), ``report.md``,
a housing sensitivity table (mass, mount stiffness and damping varied, not in ``--quick``),
``fig3_analog.png`` (spectrum of the measured zero-load record with the friction band, the
reference's beside it: a detected and a not-detected case) and ``fig10_analog.png`` (zero
load against 0.2 MPa, the lateral region below 800 Hz marked).

``--quick``: the campaign's quick preset with a 0.1 s record (tests).
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

from rotorbearing.argparsing import ArgumentParser, check_out_dir
from rotorbearing.presets import load_cases_by_load
from rotorbearing.studies import RESULTS_DIR

DEFAULT_OUT = RESULTS_DIR / "rig_signal"
LOADS = load_cases_by_load()  # the load cases of models/load_cases/, lightest first


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run rig-signal", description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="quick preset, 0.1 s record (tests)")
    p.add_argument("--out", type=Path, default=None)
    p.add_argument("--speed", type=float, default=87.0, help="shaft speed [rpm], 22-141 (default 87, Figs. 3, 10)")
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


def _overrides(quick, housing=None):
    """Parameter overrides of the study's cases: the housing on (with ``housing`` changes), the quick record."""
    over = {"housing": {"enabled": True, **(housing or {})}}
    if quick:
        from rotorbearing.studies.quick import quick_settings

        over["operating"] = quick_settings("rig_signal")["operating"]  # models/studies/quick.toml
    return over


def case_spec(load, speed, quick, housing=None, reference=True):
    """The CaseSpec of one run of the study: the campaign's preset (``quick`` or ``default``) with the
    housing, no replays, the runs kept (the measured records and all staves' amplitudes are read from
    the result); ``reference`` runs the constant-friction reference too."""
    from rotorbearing.case import CaseOutputs, CaseSpec

    spec = CaseSpec.from_preset("quick" if quick else "default", load, speed, overrides=_overrides(quick, housing),
                                outputs=CaseOutputs(reference=reference, keep_runs=True))
    return spec.replace(replay=dataclasses.replace(spec.replay, enabled=False, lyapunov=False))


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
    lines = [f"# The signal the rig measured: horizontal housing acceleration at {speed:g} rpm", "",
             "Model: default multibody model with the bearing housing (300 kg on 5e8 N/m, zeta 0.05; "
             "rotorbearing.multibody.housing), load-independent Table 1 friction. Sensor: accelerometer noise "
             "1.5e-5 m/s^2/sqrt(Hz), 4th-order anti-alias filter at 4 kHz, 10 kHz sampling. Detection: band peak "
             "of the Welch PSD in 1.1-1.6 kHz at least 10 dB over the median of its 400 Hz flanks. The reference "
             "run has a constant friction coefficient (no negative slope): the not-detected case.", "",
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
              "| id | the paper says | measured | holds |", "|---|---|---|---|"]
    for s in summary["statements"]:
        lines.append(f"| {s['id']} | {s['paper']} | {s['measure']} | {'yes' if s['holds'] else 'no'} |")
    if summary.get("sensitivity"):
        lines += ["", "## Sensitivity to the housing parameters (model runs; the paper gives none)", "",
                  "| housing | zero load: detected, prominence [dB] | 0.2 MPa: detected, prominence [dB] | "
                  "RMS < 800 Hz, 0.2 MPa / zero load | S3 holds |", "|---|---|---|---|---|"]
        for name, row in summary["sensitivity"].items():
            z, l = row["zero-load"], row["0.2mpa"]
            lines.append(f"| {name} | {'yes' if z['detected'] else 'no'}, {z['prominence_db']:.1f} | "
                         f"{'yes' if l['detected'] else 'no'}, {l['prominence_db']:.1f} | "
                         f"{l['lateral_rms_m_s2'] / z['lateral_rms_m_s2']:.2f} | {'yes' if row['S3'] else 'no'} |")
    lines += ["", "S1 and S2 are judged on each load's model run; S3 compares the two. The records last "
              f"{summary['record_s']:g} s, so the spectral resolution cannot separate harmonics of the shaft "
              "speed; the peaks below 800 Hz are the model's own lateral modes (shaft bending, the housing on its "
              "mount at about 205 Hz) excited by the stick-slip. Computed in "
              f"{summary['wall_time_s']:.0f} s.", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    from rotorbearing.analysis.rig_spectrum import SpectrumSettings, judge_statements
    from rotorbearing.io import atomic_write_text, save_json, versions
    args = parse_args(argv)
    spec_of = {load: case_spec(load, args.speed, args.quick) for load in LOADS}  # bad --speed: exit 2 here
    out = check_out_dir(args.out or DEFAULT_OUT)
    settings = SpectrumSettings()
    t0 = time.perf_counter()
    runs, per_run = {}, {}
    for load in LOADS:
        print(f"rig-signal: {load}, {args.speed:g} rpm (model and reference)", flush=True)
        runs[load] = run_case(spec_of[load])
    record_s = spec_of[LOADS[0]].params.operating.record_s
    # the model runs of both loads, judged once: per-load numbers and the statements S1-S3
    judged = judge_statements({load: runs[load]["model"] for load in LOADS if "model" in runs[load]},
                              settings=settings)
    statements = judged["statements"]
    for load in LOADS:
        per_run[load] = {"status": runs[load]["status"], "reference_status": runs[load]["reference_status"]}
        for key, numbers in (("model", judged["per_load"].get(load)), ("reference", None)):
            if key in runs[load]:
                if numbers is None:
                    numbers = judge_statements({load: runs[load][key]}, settings=settings)["per_load"][load]
                per_run[load][key] = {**numbers, "stave_amplitude_m": runs[load][key + "_stave_amplitude_m"]}

    def sensitivity_row(j, over):
        return {**j["per_load"], "S3": [s for s in j["statements"] if s["id"] == "S3"][0]["holds"], "housing": over}

    sensitivity = {}
    if not args.quick:
        if len(judged["per_load"]) == len(LOADS):
            sensitivity["default"] = sensitivity_row(judged, {})
        for name, over in SENSITIVITY.items():
            print(f"rig-signal: housing sensitivity, {name}", flush=True)
            rec = {load: run_case(case_spec(load, args.speed, False, over, reference=False)).get("model")
                   for load in LOADS}
            if all(r is not None for r in rec.values()):
                sensitivity[name] = sensitivity_row(judge_statements(rec, settings=settings), over)
    summary = {"speed_rpm": args.speed, "sensitivity": sensitivity, "preset": "quick" if args.quick else "default", "record_s": record_s,
               "runs": per_run, "statements": statements, "wall_time_s": time.perf_counter() - t0,
               "versions": versions()}
    from rotorbearing.console import warning_summary

    logs = {f"{load}": runs[load]["console"] for load in LOADS}
    atomic_write_text(out / "console.log", "\n".join(f"--- {k}\n{v}" for k, v in logs.items()))
    line = warning_summary({load: runs[load]["warnings"] for load in LOADS}, where=str(out / "console.log"))
    if line:
        print(f"rig-signal: {line}")
    _figures(out, runs, settings)
    save_json(out / "summary.json", summary)
    atomic_write_text(out / "report.md", _report(args.speed, summary))
    print(f"rig-signal: wrote {out} in {summary['wall_time_s']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
