"""Zero load against 0.2 MPa over speed, and the multibody model against the reduced model.

Run with ``rotorbearing run load-comparison [--quick] [--out DIR] [--workers N]``.
Every case (load case x speed) is run on local worker processes by the sweep
engine, saved atomically as it finishes (an interrupted campaign resumes), and
then collected into summary.csv, summary.json, figures and report.md.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from rotorbearing.argparsing import ArgumentParser, check_count, check_out_dir
from rotorbearing.campaign.load_comparison import LOAD_CASES, SPEEDS_RPM, campaign_params, campaign_records
from rotorbearing.campaign.load_comparison import load_comparison_case
from rotorbearing.fiv.summary import FIVCaseSummary
from rotorbearing.campaign.plot import (
    plot_band_peak_vs_speed,
    plot_case_orbit,
    plot_case_spectrum,
    plot_case_time_history,
    plot_reduced_comparison,
)
from rotorbearing.campaign.report import fiv_speed_ranges, report_markdown, summary_csv, summary_rows
from rotorbearing.faults import IGNORE_FREE_SPACE_OPTION
from rotorbearing.io import atomic_write_text, save_figure, save_json, versions
from rotorbearing.sweep import run_cases
from rotorbearing.sweep.lock import out_dir_lock
from rotorbearing.sweep.scheduler import check_scheduler_address

from rotorbearing.studies import RESULTS_DIR  # noqa: E402

DEFAULT_OUT = RESULTS_DIR / "load_comparison"
#: Cases whose per-case figures are shown in the report (and committed).
KEY_SPEED_RPM = 87.0


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run load-comparison", description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="short windows and a coarse model (tests, first look)")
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


def _law_name(params):
    from rotorbearing.multibody.build import resolve_friction_law

    law = resolve_friction_law(params.friction_law)
    return f"{law.name}: " + ", ".join(f"{k} = {v:.4g}" for k, v in law.coefficients.items())


def _setup_table(params):
    sh, sb, st, fs = params.shaft, params.stern_bearing, params.stave, params.forward_support
    return [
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
        ("friction law", _law_name(params), "lowest-rms smooth fit to Table 1 (`rotorbearing friction`)"),
        ("friction regularisation", f"v_reg = {params.solver.friction_v_reg_m_s:g} m/s", "numerical"),
        ("record window", f"{params.operating.record_s:g} s after {params.operating.ramp_s:g} s ramp + "
                          f"{params.operating.settle_s:g} s settling, {params.operating.sample_rate_hz:g} Hz",
         "preset"),
        ("time step", f"{params.solver.step_s:g} s", "step-size convergence test"),
    ]


def _case_figures(out, outcomes, params_by_case):
    figs = {}
    fig_dir = out / "figures"
    for o in outcomes:
        npz = out / "cases" / o.case_id / "signals.npz"
        if not o.summary or not npz.exists():
            continue
        s = FIVCaseSummary.from_dict(o.summary)
        with np.load(npz) as d:
            data = {k: d[k] for k in d.files}
        title = f"{s.load_case}, {s.speed_rpm:g} rpm"
        p = params_by_case[o.case_id]
        sub = "" if s.speed_rpm == KEY_SPEED_RPM else "cases/"
        for kind, fig in (
            ("spectrum", plot_case_spectrum(data, f"Bearing acceleration spectrum, {title}",
                                            stave_hz=p.stave.natural_frequency_hz)),
            ("time", plot_case_time_history(data, f"Bearing acceleration and normal force, {title}")),
            ("orbit", plot_case_orbit(data, f"Journal orbit at mid-bearing, {title}",
                                      clearance_m=p.stern_bearing.clearance_m)),
        ):
            path = fig_dir / f"{sub}{kind}_{o.case_id}.png"
            save_figure(fig, path)
            figs[f"{kind}_{o.case_id}"] = str(path.relative_to(out))
    return figs


def _figure_bytes(records) -> float:
    """Estimated size of the figures and the report [bytes], for the free-space check."""
    from rotorbearing.campaign.load_comparison import FIGURE_BYTES_FIXED, FIGURE_BYTES_PER_CASE

    return FIGURE_BYTES_FIXED + FIGURE_BYTES_PER_CASE * len(records)


def main(argv=None) -> int:
    args = parse_args(argv)
    preset = "quick" if args.quick else "default"
    out = args.out or (DEFAULT_OUT.parent / "load_comparison_quick" if args.quick else DEFAULT_OUT)
    workers = check_count("--workers", args.workers)
    records = campaign_records(preset, args.speeds, args.load_cases)
    if args.scheduler is not None:
        check_scheduler_address(args.scheduler)  # before anything is written
    out = check_out_dir(out)
    with out_dir_lock(out):
        return _run(args, preset, out, workers, records)


def _run(args, preset, out, workers, records):
    t0 = time.perf_counter()
    outcomes = run_cases(load_comparison_case, records, out, executor=args.executor, workers=workers,
                         scheduler=args.scheduler, progress=not args.no_progress, desc="load comparison",
                         check_space=not args.ignore_free_space, extra_output_bytes=_figure_bytes(records))
    t_cases = time.perf_counter() - t0
    rows = summary_rows(outcomes)
    params_by_case = {r["case_id"]: campaign_params(r["load_case"], r["speed_rpm"], preset) for r in records}
    atomic_write_text(out / "summary.csv", summary_csv(rows))
    save_json(out / "summary.json", {
        "preset": preset,
        "cases": {o.case_id: o.summary for o in outcomes},
        "errors": {o.case_id: o.error for o in outcomes if not o.ok},
        "fiv_speeds_rpm": fiv_speed_ranges([r for r in rows if r.get("status") == "success"]),
        "versions": versions(),
    })
    figures = {"fig11": "figures/fig11_band_peak_vs_speed.png", "reduced": "figures/reduced_vs_multibody.png"}
    ok_rows = [FIVCaseSummary.from_dict(o.summary) for o in outcomes if o.summary]
    ok_rows = [s for s in ok_rows if s.completed]
    save_figure(plot_band_peak_vs_speed(ok_rows), out / figures["fig11"])
    save_figure(plot_reduced_comparison(ok_rows), out / figures["reduced"])
    figures.update(_case_figures(out, outcomes, params_by_case))
    timing = {
        "wall time of this run [s]": f"{t_cases:.1f}",
        "cases run now / found from earlier runs": f"{sum(o.status == 'done' for o in outcomes)} / "
                                                   f"{sum(o.status == 'cached' for o in outcomes)}",
        "failed cases": str(sum(not o.ok for o in outcomes)),
        "sum of case wall times, including cases from earlier runs [s]": f"{sum(o.wall_time_s for o in outcomes):.1f}",
    }
    text = report_markdown(rows, setup=_setup_table(next(iter(params_by_case.values()))), figures=figures,
                           timing=timing, preset=preset)
    key = [k for k in figures if k.endswith(f"_{KEY_SPEED_RPM:g}rpm")]
    if key:
        text += "\n## Spectra, time histories and orbits at 87 rpm (paper Figs 3, 4, 5 and 10)\n\n"
        text += "\n".join(f"![{k}]({figures[k]})" for k in sorted(key)) + "\n"
    atomic_write_text(out / "report.md", text)
    failed = [o for o in outcomes if not o.ok]
    for o in failed:
        print(f"case {o.case_id} failed: {str(o.error).splitlines()[0]}", file=sys.stderr)
    print(f"load comparison ({preset}): {len(outcomes) - len(failed)} of {len(outcomes)} cases in {t_cases:.1f} s; "
          f"report: {out / 'report.md'}")
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
