"""``rotorbearing simulate``: one multibody run at a load case and speed; optionally store its solution.

``rotorbearing simulate [--load-case zero-load|0.2mpa] [--speed RPM] [--preset NAME |
--params FILE ...] [--set NAME=VALUE ...] [--out DIR] [--store-solution] [--json] [--no-progress]``

Prints the status and a few numbers of the run; with ``--out DIR`` writes ``DIR/case.json``
(summary, parameters, settings). The solution the viewer needs (``DIR/solution/``: the
recorded signals and the parameters, a few MB) is written only with ``--store-solution``;
replay it with ``rotorbearing view DIR``; what Exudyn printed goes to ``DIR/console.log``. Exit
status 0 when the run succeeded, 1 when it failed or diverged (the summary says why), 2 for a
bad option, 74 when DIR cannot be written (disk full), 130 on Ctrl-C.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.presets import preset_names

__all__ = ["add_parser", "run", "params_from_args", "params_options_given", "parse_set", "case_summary", "case_spec_from_args"]

DEFAULT_LOAD_CASE = "zero-load"
DEFAULT_SPEED_RPM = 87.0


def add_parser(sub):
    p = sub.add_parser(
        "simulate",
        help="one multibody run at a load case and speed (--store-solution keeps it for `rotorbearing view`)",
        description="Simulate the shaft in its stern bearing at one load case and speed.",
    )
    add_params_arguments(p)
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="write DIR/case.json")
    p.add_argument("--store-solution", action="store_true",
                   help="also store what the viewer needs in DIR/solution/ (needs --out)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def add_params_arguments(p):
    """The options that select a parameter set (shared with ``rotorbearing view``)."""
    p.add_argument("--load-case", default=None, help="zero-load (default), 0.2mpa, or a [load_case] TOML file")
    p.add_argument("--speed", type=float, default=None, metavar="RPM", help="shaft speed [rpm] (default 87)")
    p.add_argument("--preset", choices=preset_names(), default=None,
                   help="a preset of models/presets/ (its model and record window): e.g. quick (0.09 s, coarse), "
                        "default (the uncalibrated parameter defaults, 0.3 s) or calibrated_film_tight (the main "
                        "job's calibrated model); default when no --params is given: quick")
    p.add_argument("--params", type=Path, nargs="+", default=None, metavar="FILE",
                   help="parameter TOML files (models/stern_shaft.toml layout) instead of a preset")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="override one value, e.g. --set stave.damping_ratio=0.05 (repeatable)")


def parse_set(items) -> dict:
    """``["stave.damping_ratio=0.05", "friction_law=best"]`` -> dotted-name dict (values parsed as TOML)."""
    import tomllib

    out = {}
    for item in items:
        name, sep, text = item.partition("=")
        if not sep or not name.strip():
            raise ParameterError(f"--set {item!r} must be NAME=VALUE, e.g. stave.damping_ratio=0.05")
        try:
            value = tomllib.loads(f"v = {text.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            value = text.strip()  # a bare word: a string
        out[name.strip()] = value
    return out


def params_from_args(args):
    """MultibodyParams from the options of :func:`add_params_arguments`."""
    from rotorbearing.api.params import LOAD_CASE_NAMES, load_comparison_params, load_params

    overrides = parse_set(args.overrides)
    load_case = DEFAULT_LOAD_CASE if args.load_case is None else args.load_case
    speed = DEFAULT_SPEED_RPM if args.speed is None else args.speed
    if args.params is not None:
        if args.preset is not None:
            raise ParameterError("--preset and --params exclude each other: a preset is a complete parameter set")
        return load_params(*args.params, load_case=load_case, speed_rpm=speed, overrides=overrides)
    if load_case not in LOAD_CASE_NAMES:
        raise ParameterError(f"--load-case {load_case!r} with a preset must be one of {list(LOAD_CASE_NAMES)} "
                             "(a load-case file goes with --params)")
    return load_comparison_params(load_case, speed, args.preset or "quick", overrides)


def params_options_given(args) -> list:
    """The parameter options given on the command line (``rotorbearing view DIR`` takes none)."""
    names = {"load_case": "--load-case", "speed": "--speed", "preset": "--preset", "params": "--params"}
    given = [opt for attr, opt in names.items() if getattr(args, attr) is not None]
    return given + (["--set"] if args.overrides else [])


def case_summary(params, res) -> dict:
    """A few numbers of a multibody result (JSON-able): ``res`` is the run of :func:`rotorbearing.case.run_case`
    (``CaseResult.run``; the amplitudes by :mod:`rotorbearing.analysis.amplitude`)."""
    from rotorbearing.analysis.amplitude import half_peak_to_peak, largest_stave_amplitude

    out = {"load_case": params.load_case.name, "speed_rpm": params.operating.speed_rpm, "status": res.status,
           "message": res.message, "t_fail_s": res.t_fail, "wall_time_s": res.wall_time_s,
           "seconds_per_simulated_second": res.info.get("seconds_per_simulated_second"), "n_samples": int(res.t.size)}
    if res.t.size:
        nf = np.asarray(res["normal_force"])
        out.update(
            normal_force_mean_n=float(np.mean(res["normal_force_total"])),
            most_loaded_segment=int(np.argmax(nf.mean(axis=0))),
            stave_amplitude_m=largest_stave_amplitude(res["stave_x"]),
            orbit_amplitude_y_m=float(half_peak_to_peak(res["journal_y_mid"])),
            orbit_amplitude_z_m=float(half_peak_to_peak(res["journal_z_mid"])),
            friction_torque_mean_n_m=float(np.mean(res["friction_torque"])),
        )
        out.update(_instance_summaries(res))
    return out


def _instance_summaries(res) -> dict:
    """``{"components": {name: {signal: {"mean", "half_range"} [unit]}}}`` of the signals of the further
    component instances (named ``"<name>.<signal>"``), one-dimensional ones only; {} without instances."""
    parts: dict = {}
    for key, values in res.signals.items():
        name, dot, short = key.partition(".")
        arr = np.asarray(values)
        if dot and arr.ndim == 1 and arr.size:
            parts.setdefault(name, {})[short] = {"mean": float(np.mean(arr)), "half_range": float(0.5 * np.ptp(arr)),
                                                 "unit": res.units.get(key, "")}
    return {"components": parts} if parts else {}


def case_spec_from_args(args):
    """The CaseSpec of ``rotorbearing simulate``: the parameters of :func:`params_from_args`, the preset's
    analysis settings (the defaults with ``--params``), one run (no constant-friction reference, no
    replays) whose SimulationResult the result keeps (the summary and the stored solution read it)."""
    from rotorbearing.case import CaseOutputs, CaseSpec, ReplaySettings, read_case_preset

    params = params_from_args(args)
    preset = None if args.params is not None else (args.preset or "quick")
    analysis = {} if preset is None else {"analysis": read_case_preset(preset).analysis}
    return CaseSpec(params=params, replay=ReplaySettings(enabled=False), preset=preset,
                    outputs=CaseOutputs(reference=False, keep_runs=True), **analysis)


def run(args) -> int:
    from rotorbearing.case import run_case
    from rotorbearing.console import report_run_warnings
    from rotorbearing.io import save_json, to_jsonable

    if args.store_solution and args.out is None:
        raise ParameterError("--store-solution needs --out DIR (the solution goes to DIR/solution/)")
    spec = case_spec_from_args(args)
    params, res = spec.params, run_case(spec, progress=not args.no_progress).run
    report_run_warnings(res, "simulate")
    summary = case_summary(params, res)
    if args.out is not None:
        if res.info.get("console"):
            from rotorbearing.io import atomic_write_text

            atomic_write_text(args.out / "console.log", res.info["console"], what="Exudyn's console log")
        save_json(args.out / "case.json", {"summary": summary, "params": res.params, "settings": res.settings,
                                           "versions": res.versions})
        if args.store_solution:
            from rotorbearing.viewer.show import store_solution

            summary["solution"] = str(store_solution(res, args.out))
    if args.json:
        print(json.dumps(to_jsonable(summary), indent=2))
    else:
        line = (f"{summary['load_case']}, {summary['speed_rpm']:g} rpm: {res.status} in {res.wall_time_s:.1f} s"
                + (f" ({res.message})" if not res.success else ""))
        if "stave_amplitude_m" in summary:
            line += (f"; mean normal force {summary['normal_force_mean_n']:.4g} N, stave amplitude "
                     f"{1e6 * summary['stave_amplitude_m']:.3g} um, orbit "
                     f"{1e6 * summary['orbit_amplitude_y_m']:.3g} x {1e6 * summary['orbit_amplitude_z_m']:.3g} um")
        print(line)
        if args.out is not None:
            print(f"wrote {args.out / 'case.json'}" + (f" and {summary['solution']}/" if args.store_solution else ""))
    return 0 if res.success else 1
