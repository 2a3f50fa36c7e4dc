"""Which mechanism could make the 0.2 MPa load compress the FIV speed range: the hypotheses, case by case.

Run with ``rotorbearing run load-mechanisms [--quick | --preset NAME] [--out DIR] [--workers N]
[--hypotheses NAME ...] [--speeds RPM ...] [--realizations N] [--executor processes|serial]
[--no-onset-maps] [--no-progress]``. Every hypothesis of
:mod:`rotorbearing.campaign.mechanisms` (a parameter-override set on the preset's model, without
``--preset`` the main job's calibrated_film_tight; :func:`~rotorbearing.campaign.mechanisms.hypothesis_overrides`) is
run over the load comparison's 14 cases, each an ensemble of seeded realizations (the preset's
``[ensemble]`` table), through the same case function
(:func:`rotorbearing.campaign.load_comparison.load_comparison_case`) and the sweep engine,
so cases are atomic, cached and resumable (``cases/<hypothesis>_<load>_<n>rpm_r<i>.json``);
``compresses_range`` is "yes", "no" or "undecided" from the ensembles at the declared margin.
Without ``--hypotheses`` every hypothesis that is a model of its own on the preset runs (on the
calibrated preset H4 and ``all`` are H0 and H1+H2+H3: the preset has the drive train). Then, on the
default and quick presets, both loads' onset maps (H0, speed x stave damping ratio, with the
linear-stability boundary) run through the fiv-onset-map study into ``onset_<load>/`` (they map the
default model, so not on other presets). Outputs: summary.json, report.md, figures/ (default folder
results/load_mechanisms_<preset>, e.g. _calibrated_film without --preset, _quick with --quick; preset
default's results/load_mechanisms).
"""

from __future__ import annotations

import dataclasses
import os
import sys
import time
from pathlib import Path

from rotorbearing.argparsing import ArgumentParser, check_count, check_out_dir
from rotorbearing.campaign.load_comparison import LOAD_CASES, SPEEDS_RPM, campaign_ensemble
from rotorbearing.campaign.mechanisms import (
    HYPOTHESES,
    check_distinct,
    distinct_hypotheses,
    hypothesis_models,
    mechanism_records,
)
from rotorbearing.campaign.mechanisms_plot import plot_fig11_grid
from rotorbearing.campaign.mechanisms_report import RANGE_DEFINITION, hypothesis_result, report_markdown
from rotorbearing.fiv.summary import FIVCaseSummary
from rotorbearing.faults import IGNORE_FREE_SPACE_OPTION
from rotorbearing.io import atomic_write_text, load_json, save_figure, save_json, versions
from rotorbearing.studies.campaign_cases import run_campaign_cases, unjudged
from rotorbearing.studies import RESULTS_DIR
from rotorbearing.studies.preset_option import add_preset_options, chosen_preset, preset_out_dir
from rotorbearing.studies.quick import quick_settings
from rotorbearing.sweep.lock import out_dir_lock

#: The --quick hypotheses (models/studies/quick.toml).
QUICK_HYPOTHESES = tuple(quick_settings("load_mechanisms")["hypotheses"])

DEFAULT_OUT = RESULTS_DIR / "load_mechanisms"

#: The presets the onset maps (the fiv-onset-map study: the default model, or its quick size) belong to;
#: on any other preset they are not run (they would map a different model than the hypotheses').
ONSET_MAP_PRESETS = ("default", "quick")


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run load-mechanisms", description=__doc__.splitlines()[0])
    add_preset_options(p, f"the campaign's quick preset, hypotheses {', '.join(QUICK_HYPOTHESES)}, 2 x 2 onset maps")
    p.add_argument("--out", type=Path, default=None, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument("--workers", type=int, default=None, help="worker processes (>= 1; default: all cores)")
    p.add_argument("--hypotheses", nargs="+", default=None,
                   help=f"hypotheses to run (default: all, or the quick set with --quick): {', '.join(HYPOTHESES)}")
    p.add_argument("--speeds", type=float, nargs="+", default=list(SPEEDS_RPM),
                   help="shaft speeds [rpm] (default: the campaign's seven)")
    p.add_argument("--realizations", type=int, default=None,
                   help="realizations per case (>= 1; default: the preset's [ensemble] realizations)")
    p.add_argument("--protocol", default=None,
                   help="rundown (141 -> 22 rpm, each speed from the previous one's final state) or rest; "
                        "default: the preset's [ensemble] protocol")
    p.add_argument("--executor", choices=("processes", "serial"), default="processes")
    p.add_argument("--no-onset-maps", action="store_true", help="skip the two onset maps")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(IGNORE_FREE_SPACE_OPTION, action="store_true",
                   help="start even when the estimated output exceeds the free space of --out")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    preset = chosen_preset(args)
    names = check_distinct(args.hypotheses if args.hypotheses is not None else
                           (QUICK_HYPOTHESES if args.quick else distinct_hypotheses(tuple(HYPOTHESES), preset)), preset)
    workers = check_count("--workers", args.workers)
    realizations = None if args.realizations is None else check_count("--realizations", args.realizations)
    ensemble = campaign_ensemble(preset, realizations, protocol=args.protocol)
    # every case validated before anything is written
    records = mechanism_records(names, preset, args.speeds, ensemble=ensemble)
    out = check_out_dir(args.out or preset_out_dir(DEFAULT_OUT, preset))
    with out_dir_lock(out):
        return _run(args, preset, names, out, workers, records, ensemble)


def _onset_maps(args, out, workers):
    """Both loads' onset maps through the fiv-onset-map study; load case -> its fiv_onset.json (or {})."""
    from rotorbearing.studies import fiv_onset_map as onset_study

    result = {}
    for lc in LOAD_CASES:
        sub = out / f"onset_{lc}"
        argv = ["--load-case", lc, "--out", str(sub)] + (["--quick"] if args.quick else [])
        argv += (["--workers", str(workers)] if workers else []) + (["--no-progress"] if args.no_progress else [])
        print(f"load-mechanisms: onset map, {lc}", flush=True)
        rc = onset_study.main(argv)
        path = sub / "fiv_onset.json"
        result[lc] = load_json(path) if rc == 0 and path.exists() else {}
    return result


def _figure_bytes(records) -> float:
    """Estimated size of the figures and the report [bytes], for the free-space check (the onset maps
    check their own)."""
    from rotorbearing.campaign.load_comparison import FIGURE_BYTES_FIXED

    return FIGURE_BYTES_FIXED


def _run(args, preset, names, out, workers, records, ensemble):
    t0 = time.perf_counter()
    print(f"load-mechanisms ({preset}): {len(names)} hypotheses x {len(records) // len(names)} realizations", flush=True)
    outcomes = run_campaign_cases(records, out, ensemble, executor=args.executor, workers=workers,
                                  progress=not args.no_progress, desc="load mechanisms",
                                  check_space=not args.ignore_free_space, extra_output_bytes=_figure_bytes(records))
    t_cases = time.perf_counter() - t0
    load_avg = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    by_h = {n: [] for n in names}
    for rec, o in zip(records, outcomes):
        if o.summary:
            by_h[rec["hypothesis"]].append(FIVCaseSummary.from_dict(o.summary))
    results = {n: hypothesis_result(HYPOTHESES[n], by_h[n], over)
               for n, over in hypothesis_models(names, preset).items()}
    figures = {"fig11_grid": "figures/fig11_per_hypothesis.png"}
    save_figure(plot_fig11_grid({n: (HYPOTHESES[n].title, by_h[n]) for n in names}), out / figures["fig11_grid"])
    t1 = time.perf_counter()
    onset = {} if args.no_onset_maps or preset not in ONSET_MAP_PRESETS else _onset_maps(args, out, workers)
    t_onset = time.perf_counter() - t1
    for lc in onset:
        figures[f"onset_{lc}"] = f"onset_{lc}/fiv_onset_map.png"
    failed = [o for o in outcomes if not o.ok]
    bad = unjudged(outcomes)  # engine failures and model runs that did not complete
    timing = {
        "hypotheses x realizations (cases x realizations per case)": f"{len(names)} x {len(records) // len(names)}",
        "protocol": ensemble.protocol,
        "wall time of the cases in this run [s]": f"{t_cases:.1f}",
        "cases run now / found from earlier runs": f"{sum(o.status == 'done' for o in outcomes)} / "
                                                   f"{sum(o.status == 'cached' for o in outcomes)}",
        "failed cases": str(len(bad)),
        "sum of case wall times, including cases from earlier runs [s]": f"{sum(o.wall_time_s for o in outcomes):.1f}",
        "wall time of the onset maps [s]": f"{t_onset:.1f}",
        "workers": str(workers or "all cores"),
        "machine load average (1 min) after the cases": f"{load_avg:.2f} on {os.cpu_count()} cores"
        + (" (above the worker count: other processes shared the machine)"
           if load_avg > (workers or os.cpu_count() or 1) + 0.5 else ""),
    }
    save_json(out / "summary.json", {
        "hypotheses": results,
        "preset": preset,
        "speeds_rpm": [float(n) for n in args.speeds],
        "load_cases": list(LOAD_CASES),
        "ensemble": dataclasses.asdict(ensemble),
        "range_definition": RANGE_DEFINITION,
        "onset_maps": onset,
        "errors": {o.case_id: o.error for o in failed},
        "timing": timing,
        "versions": versions(),
    })
    atomic_write_text(out / "report.md", report_markdown(results, by_h, preset=preset, figures=figures,
                                                         onset=onset, timing=timing))
    for cid, why in bad:
        print(f"case {cid}: {why}", file=sys.stderr)
    comp = [n for n, r in results.items() if r["compresses_range"] == "yes"]
    print(f"load-mechanisms ({preset}): {len(outcomes) - len(bad)} of {len(outcomes)} cases judged in {t_cases:.1f} s, "
          f"onset maps {t_onset:.1f} s; compresses the range: {', '.join(comp) or 'none'}; "
          f"report: {out / 'report.md'}")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
