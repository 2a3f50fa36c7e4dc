"""Zero load against 0.2 MPa over speed, and the multibody model against the reduced model.

Run with ``rotorbearing run load-comparison [--preset NAME | --quick] [--out DIR] [--workers N]
[--realizations N] [--protocol rundown|rest]``; without ``--preset`` on the model calibrated to Table 1 and
the Fig 3 band (preset calibrated_film_tight, :data:`rotorbearing.studies.preset_option.CAMPAIGN_PRESET`).
Every case (load case x speed) is an ensemble of seeded realizations (the preset's ``[ensemble]``
table, or ``--realizations``); every realization is run on local worker processes by the sweep
engine, saved atomically as it finishes (an interrupted campaign resumes; a cached realization is
reused only for the same record, its index and seed included), and then collected into
summary.csv (one row per realization), summary.json (per case the ensemble statistics, per load
the detected speeds with their probabilities, the range verdict yes / no / undecided, the Fig 11
trend, the lateral premise: does the load enlarge the orbit and the normal-force modulation),
figures and report.md.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from rotorbearing.argparsing import ArgumentParser, check_count, check_out_dir
from rotorbearing.campaign.ensembles import (
    band_amplitude_trend,
    case_entries,
    detection_rule_rates,
    group_results,
    lateral_premise,
    load_range_verdicts,
    speed_verdicts,
    table1_check,
)
from rotorbearing.campaign.load_comparison import LOAD_CASES, SPEEDS_RPM, campaign_ensemble, campaign_params
from rotorbearing.campaign.load_comparison import campaign_records
from rotorbearing.fiv.summary import FIVCaseSummary
from rotorbearing.multibody.friction_law import describe_law
from rotorbearing.campaign.plot import (
    plot_band_peak_vs_speed,
    plot_case_orbit,
    plot_case_spectrum,
    plot_case_time_history,
    plot_fig11_ensemble,
    plot_reduced_comparison,
)
from rotorbearing.campaign.report import first_realization_rows, report_markdown, summary_csv, summary_rows
from rotorbearing.faults import IGNORE_FREE_SPACE_OPTION
from rotorbearing.io import atomic_write_text, save_figure, save_json, versions
from rotorbearing.studies.preset_option import add_preset_options, chosen_preset, preset_out_dir
from rotorbearing.studies.campaign_cases import case_signals_path, run_campaign_cases, unjudged
from rotorbearing.sweep.lock import out_dir_lock
from rotorbearing.sweep.scheduler import check_scheduler_address

from rotorbearing.studies import RESULTS_DIR  # noqa: E402

DEFAULT_OUT = RESULTS_DIR / "load_comparison"
#: Cases whose per-case figures are shown in the report (and committed).
KEY_SPEED_RPM = 87.0


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run load-comparison", description=__doc__.splitlines()[0])
    add_preset_options(p, "short windows and a coarse model (tests, first look)")
    p.add_argument("--realizations", type=int, default=None,
                   help="realizations per case (>= 1; default: the preset's [ensemble] realizations)")
    p.add_argument("--base-seed", type=int, default=None,
                   help="seed of the ensembles (>= 0; default: the preset's [ensemble] base_seed)")
    p.add_argument("--protocol", default=None,
                   help="rundown (141 -> 22 rpm, each speed from the previous one's final state) or rest (each "
                        "case from rest); default: the preset's [ensemble] protocol")
    p.add_argument("--out", type=Path, default=None, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument("--workers", type=int, default=None, help="worker processes (>= 1; default: all cores)")
    p.add_argument("--executor", choices=("serial", "processes", "dask"), default="processes")
    p.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (with --executor dask)")
    p.add_argument("--speeds", type=float, nargs="+", default=list(SPEEDS_RPM), help="shaft speeds [rpm]")
    p.add_argument("--load-cases", nargs="+", default=list(LOAD_CASES), choices=list(LOAD_CASES))
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(IGNORE_FREE_SPACE_OPTION, action="store_true",
                   help="start even when the estimated output exceeds the free space of --out")
    return p.parse_args(argv)


#: How each protocol reaches a case's record (the setup table's wording).
PROTOCOL_TEXT = {
    "rundown": ("run-down 141 -> 22 rpm: each speed from the previous speed's final state, the ramp a transition "
                "between the two speeds", "the paper's protocol (section 2.3); docs/rig_protocol.md"),
    "rest": ("every case from the static equilibrium at rest", "option (--protocol rest)"),
}


def _setup_table(params, protocol, preset=None):
    """The report's set-up table (parameter, value, source or reasoning) of ``params``. Where ``preset``'s value
    differs from the model's parameter defaults, the source is the preset file (where the value is explained),
    not the defaults' reasoning."""
    rows = _setup_rows(params, protocol)
    if preset is None or preset == "default":
        return rows
    import dataclasses

    from rotorbearing.multibody.params import MultibodyParams

    d = MultibodyParams(load_case=params.load_case, operating=params.operating)
    d = dataclasses.replace(d, solver=dataclasses.replace(d.solver, step_s=params.solver.step_s))
    defaults = {name: value for name, value, _ in _setup_rows(d, protocol)}
    return [(name, value, source if defaults.get(name) == value else
             f"preset {preset} (models/presets/{preset}.toml, where the value is explained)")
            for name, value, source in rows]


def _setup_rows(params, protocol):
    sh, sb, st, fs = params.shaft, params.stern_bearing, params.stave, params.forward_support
    return [
        ("protocol", *PROTOCOL_TEXT[protocol]),
        ("shaft", f"{sh.length_m:g} m x {1e3 * sh.diameter_m:g} mm steel, E {sh.youngs_modulus_pa / 1e9:g} GPa, "
                  f"{sh.n_elements} elements", "paper section 2.2; elements by convergence (modes within 0.1 %)"),
        ("stern bearing", f"{1e3 * sb.length_m:g} mm on the aft end, {sb.n_segments} segments",
         "paper section 2.2; segments: issue minimum"),
        ("radial clearance", f"{1e3 * sb.clearance_m:g} mm", "assumption: 0.27 % of D diametral (typical for water-"
                                                            "lubricated polymer bearings)"),
        ("liner stiffness", f"{sb.liner_stiffness_n_m2:.3g} N/m per m", "assumption: ~15 mm polymer, E ~ 100 MPa"),
        ("forward support", f"x = {fs.position_m:g} m, {fs.stiffness_n_m:.3g} N/m", "assumption: oil-film bearing"),
        ("stave", f"{st.mass_kg:g} kg, {st.natural_frequency_hz:g} Hz, zeta {st.damping_ratio:g}",
         "assumption: bottom stave strip; frequency centred in the paper's 1.1-1.6 kHz FIV band"),
        ("friction law", describe_law(params), "lowest-rms smooth fit to Table 1 (`rotorbearing friction`)"),
        ("water in the bearing", "none" if sb.water_viscosity_pa_s == 0.0 else
         f"squeeze film of {sb.film_lands} lands of {1e3 * sb.film_land_width_m:g} mm, {sb.water_viscosity_pa_s:g} Pa s",
         "none in the parameter defaults (docs/water_film.md)"),
        ("drive", params.drive.model, "the spin imposed on the shaft (the parameter defaults; 'train': the rig's "
                                      "motor, gear, coupling and speed controller)"),
        ("friction regularisation", f"v_reg = {params.solver.friction_v_reg_m_s:g} m/s", "numerical"),
        ("record window", f"{params.operating.record_s:g} s after {params.operating.ramp_s:g} s ramp + "
                          f"{params.operating.settle_s:g} s settling, {params.operating.sample_rate_hz:g} Hz",
         "preset (after the ramp or transition)"),
        ("time step", f"{params.solver.step_s:g} s", "step-size convergence test"),
    ]


def _case_figures(out, groups, params_by_case, records, protocol):
    """Spectrum, time history and orbit of each case's first realization with signals, named by the case."""
    figs = {}
    fig_dir = out / "figures"
    by_id = {r["case_id"]: r for r in records}
    for eid, g in groups.items():
        paths = {c: case_signals_path(out, by_id[c], protocol) for c in g["case_ids"]}
        cid = next((c for c in g["case_ids"] if paths[c] is not None), None)
        if cid is None:
            continue
        npz = paths[cid]
        s = next(r.summary for c, r in zip(g["case_ids"], g["results"]) if c == cid)
        with np.load(npz) as d:
            data = {k: d[k] for k in d.files}
        title = f"{s.load_case}, {s.speed_rpm:g} rpm"
        p = params_by_case[eid]
        sub = "" if s.speed_rpm == KEY_SPEED_RPM else "cases/"
        for kind, fig in (
            ("spectrum", plot_case_spectrum(data, f"Bearing acceleration spectrum, {title}",
                                            stave_hz=p.stave.natural_frequency_hz)),
            ("time", plot_case_time_history(data, f"Bearing acceleration and normal force, {title}")),
            ("orbit", plot_case_orbit(data, f"Journal orbit at mid-bearing, {title}",
                                      clearance_m=p.stern_bearing.clearance_m)),
        ):
            path = fig_dir / f"{sub}{kind}_{eid}.png"
            save_figure(fig, path)
            figs[f"{kind}_{eid}"] = str(path.relative_to(out))
    return figs


def _figure_bytes(records) -> float:
    """Estimated size of the figures and the report [bytes], for the free-space check."""
    from rotorbearing.campaign.load_comparison import FIGURE_BYTES_FIXED, FIGURE_BYTES_PER_CASE

    return FIGURE_BYTES_FIXED + FIGURE_BYTES_PER_CASE * len(records)


def default_out_dir(preset) -> Path:
    """Where a preset's campaign goes without ``--out``: preset ``default``'s (the uncalibrated defaults) in
    results/load_comparison, every other preset's in its own folder, results/load_comparison_<preset> (the
    main job's, calibrated_film_tight, the preset run without ``--preset``), so that
    no preset's run replaces another's summary (:func:`~rotorbearing.studies.preset_option.preset_out_dir`)."""
    return preset_out_dir(DEFAULT_OUT, preset)


def main(argv=None) -> int:
    args = parse_args(argv)
    preset = chosen_preset(args)
    out = args.out or default_out_dir(preset)
    workers = check_count("--workers", args.workers)
    realizations = None if args.realizations is None else check_count("--realizations", args.realizations)
    ensemble = campaign_ensemble(preset, realizations, args.base_seed, args.protocol)
    records = campaign_records(preset, args.speeds, args.load_cases, ensemble=ensemble)
    if args.scheduler is not None:
        check_scheduler_address(args.scheduler)  # before anything is written
    out = check_out_dir(out)
    with out_dir_lock(out):
        return _run(args, preset, out, workers, records, ensemble)


def _ensemble_block(records, outcomes, ensemble):
    """The ensembles of the campaign: groups of results and the summary.json block (pure)."""
    import dataclasses

    groups = group_results(records, outcomes)
    entries = case_entries(groups)
    return groups, {"settings": dataclasses.asdict(ensemble), "cases": entries,
                    "detected_speeds": speed_verdicts(entries, "detected"),
                    "fiv_speeds": speed_verdicts(entries, "fiv_present"),
                    "range_verdict": load_range_verdicts(entries),
                    "fig11": band_amplitude_trend(groups, entries),
                    "lateral_premise": lateral_premise(entries),
                    "detection_rules": detection_rule_rates(groups),
                    "table1": table1_check(entries, _table1())}


def _table1() -> dict:
    """Table 1: speed [rpm] -> the rig's bearing-level friction coefficient at 0.2 MPa [-]."""
    from rotorbearing.friction import load_table1

    return load_table1().mu_by_speed()


def _calibration_entry(preset):
    """summary.json's ``calibration``: the joint calibration record (identified parameters, their
    ranges and sources, the Table 1 residuals at stave and multibody level), whether this run's model
    carries its identified set (``used_by_this_run``: every identified parameter equal to the record's;
    the default model is not calibrated) and the model's values of those that differ
    (``model_differs``: a preset that re-identifies one, e.g. ``calibrated_film``'s mu0).
    :func:`rotorbearing.calibration.record.record_use` on the 0.2 MPa model at 87 rpm. ``mean_speed_term``:
    the local law's term of the journal's mean speed where the model has one (its nodes, identified in closed
    form at Table 1's rows where the staves slide steadily; benchmarks/calibration_mean_speed*.md), else None."""
    from rotorbearing.calibration.record import load_calibration, record_use
    from rotorbearing.case.spec import CaseSpec

    rec = load_calibration()  # read once: the entry and the comparison (calibration_summary() is rec.to_dict())
    params = CaseSpec.from_preset(preset, "0.2mpa", 87.0).params
    use = record_use(params, rec)
    law = params.friction_law
    term = None if getattr(law, "kind", None) != "mean_speed" else {
        "v_nodes_m_s": list(law.v_nodes_m_s), "mu_nodes": list(law.mu_nodes),
        "method": "closed form: 0 up to 222 rpm (where the model meets Table 1 without it); Table 1 less the base law "
                  "at 423 and 489 rpm, where the staves slide steadily and mu_b is the law plus the term "
                  "(benchmarks/calibration_mean_speed.py, one report per preset: the run-down from steady sliding "
                  "against all 11 rows of Table 1)"}
    return {"used_by_this_run": use["used"], "model_differs": use["differs"], "mean_speed_term": term, **rec.to_dict()}


def _run(args, preset, out, workers, records, ensemble):
    t0 = time.perf_counter()
    outcomes = run_campaign_cases(records, out, ensemble, executor=args.executor, workers=workers,
                                  scheduler=args.scheduler, progress=not args.no_progress, desc="load comparison",
                                  check_space=not args.ignore_free_space, extra_output_bytes=_figure_bytes(records))
    t_cases = time.perf_counter() - t0
    rows = summary_rows(outcomes)
    groups, block = _ensemble_block(records, outcomes, ensemble)
    params_by_case = {r["ensemble_id"]: campaign_params(r["load_case"], r["speed_rpm"], preset) for r in records}
    atomic_write_text(out / "summary.csv", summary_csv(rows))
    save_json(out / "summary.json", {
        "preset": preset,
        "ensemble": block["settings"],
        "cases": block["cases"],
        "detected_speeds": block["detected_speeds"],
        "fiv_speeds": block["fiv_speeds"],
        "range_verdict": block["range_verdict"],
        "fig11": block["fig11"],
        "lateral_premise": block["lateral_premise"],
        "detection_rules": block["detection_rules"],
        "calibration": {**_calibration_entry(preset), "this_run_table1": block["table1"]},
        "realization_cases": {o.case_id: o.summary for o in outcomes if o.summary},
        "errors": {o.case_id: o.error for o in outcomes if not o.ok},
        "versions": versions(),
    })
    figures = {"fig11": "figures/fig11_band_peak_vs_speed.png", "reduced": "figures/reduced_vs_multibody.png",
               "fig11_ensemble": "figures/fig11_ensemble.png"}
    first = {g["case_ids"][0] for g in groups.values() if g["case_ids"]}
    ok_rows = [FIVCaseSummary.from_dict(o.summary) for o in outcomes if o.summary and o.case_id in first]
    ok_rows = [s for s in ok_rows if s.completed]
    save_figure(plot_band_peak_vs_speed(ok_rows), out / figures["fig11"])
    save_figure(plot_fig11_ensemble(block["cases"].values()), out / figures["fig11_ensemble"])
    save_figure(plot_reduced_comparison(ok_rows), out / figures["reduced"])
    figures.update(_case_figures(out, groups, params_by_case, records, ensemble.protocol))
    n_done = sum(o.status == "done" for o in outcomes)
    t_done = sum(o.wall_time_s for o in outcomes if o.status == "done")
    timing = {
        "realizations per case": str(ensemble.realizations),
        "mean wall time of a realization run now (one worker) [s]": f"{t_done / n_done:.1f}" if n_done else "-",
        "wall time of this run [s]": f"{t_cases:.1f}",
        "realizations run now / found from earlier runs": f"{sum(o.status == 'done' for o in outcomes)} / "
                                                   f"{sum(o.status == 'cached' for o in outcomes)}",
        "failed realizations": str(len(unjudged(outcomes))),
        "sum of case wall times, including cases from earlier runs [s]": f"{sum(o.wall_time_s for o in outcomes):.1f}",
    }
    text = report_markdown(rows, setup=_setup_table(next(iter(params_by_case.values())), ensemble.protocol, preset),
                           figures=figures,
                           timing=timing, preset=preset, ensemble=block)
    key = [k for k in figures if k.endswith(f"_{KEY_SPEED_RPM:g}rpm")]
    if key:
        text += "\n## Spectra, time histories and orbits at 87 rpm (paper Figs 3, 4, 5 and 10)\n\n"
        text += "\n".join(f"![{k}]({figures[k]})" for k in sorted(key)) + "\n"
    atomic_write_text(out / "report.md", text)
    bad = unjudged(outcomes)
    for cid, why in bad:
        print(f"case {cid}: {why}", file=sys.stderr)
    verdict = (block["range_verdict"].get("detected") or {}).get("verdict", "not decided")
    print(f"load comparison ({preset}): {len(outcomes) - len(bad)} of {len(outcomes)} realizations judged "
          f"({len(groups)} cases x {ensemble.realizations}) in {t_cases:.1f} s; the load compresses the detected "
          f"range: {verdict}; report: {out / 'report.md'}")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
