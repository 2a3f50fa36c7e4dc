"""``rotorbearing stability``: complex eigenvalues of the whole model about steady sliding, per speed.

Examples
--------
``rotorbearing stability --load-case 0.2mpa --speeds 22 54 87 141`` prints, per speed, the
least stable modes of the linearised multibody model (frequency [Hz], growth rate [1/s],
damping ratio, where the energy sits, mechanism) and the stave-only criterion
``c + N dmu/dv`` of the most loaded stave. ``--json`` prints the same as a JSON object
("load_case", "speeds": [{"speed_rpm", "least_stable", "unstable", "stave_only_damping_n_s_m",
"stave_only_unstable", "whole_model_unstable", ...}]). ``--out DIR`` writes
``DIR/stability.json`` and ``DIR/eigenvalues.png`` (growth rate and frequency against speed).
``--load-case`` may be given more than once (one colour each in the figure). ``--preset NAME`` takes a
preset's model (e.g. ``calibrated_film_tight``, the main job's) instead of ``--params`` files.

``rotorbearing stability --map stave.damping_ratio --values 0.01 0.05 0.1 --load-case zero-load
--load-case 0.2mpa`` maps the stability of the numpy-assembled linear model
(:mod:`rotorbearing.stability.assembly`, milliseconds a point) over the speeds x the values of
any numeric parameter ``section.field``: per load case and value, the stave-mode onset speed and
the speeds with an unstable mode; ``--out DIR`` writes ``DIR/stability_map.json`` and
``DIR/stability_map.png``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.presets import preset_names

#: The paper's test speeds below the friction minimum [rpm].
DEFAULT_SPEEDS_RPM = (22.0, 54.0, 87.0, 141.0)


def add_parser(sub):
    p = sub.add_parser(
        "stability",
        help="complex eigenvalues of the linearised whole model (negative damping vs mode coupling)",
        description="Linearise the multibody model about steady sliding and list its least stable complex modes.",
    )
    p.add_argument("--load-case", action="append", default=None,
                   help="load case (models/load_cases/NAME.toml): zero-load or 0.2mpa (repeatable; default 0.2mpa)")
    p.add_argument("--speeds", type=float, nargs="+", default=list(DEFAULT_SPEEDS_RPM),
                   help="shaft speeds [rpm] (default 22 54 87 141)")
    p.add_argument("--params", type=Path, action="append", default=None, help="parameter TOML file(s) (repeatable)")
    p.add_argument("--preset", choices=preset_names(), default=None,
                   help="a preset's model (models/presets/NAME.toml, e.g. calibrated_film_tight, the main job's) "
                        "instead of --params; default: the model's parameter defaults")
    p.add_argument("--n-modes", type=int, default=8, help="least stable modes listed per speed (default 8)")
    p.add_argument("--json", action="store_true", help="print a JSON object instead of the table")
    p.add_argument("--out", type=Path, default=None, help="write stability.json and eigenvalues.png to this folder")
    p.add_argument("--map", default=None, metavar="SECTION.FIELD",
                   help="map the assembled linear model over --speeds x --values of this parameter (e.g. "
                        "stave.damping_ratio); seconds instead of minutes")
    p.add_argument("--values", type=float, nargs="+", default=None, help="values of the --map parameter (SI)")
    p.set_defaults(func=run)


def _table(summary) -> str:
    lines = []
    for scan in summary["scans"]:
        lines.append(f"load case {scan['load_case']} (unstable: growth rate > {scan['unstable_tol_1_s']:g} 1/s)")
        head = f"{'rpm':>6} {'f [Hz]':>9} {'sigma [1/s]':>12} {'zeta':>8} {'location':>14} {'mechanism':>17}"
        lines.append(head)
        for sp in scan["speeds"]:
            for r in sp["least_stable"]:
                lines.append(f"{r['speed_rpm']:6.1f} {r['frequency_hz']:9.2f} {r['growth_rate_1_s']:12.4g} "
                             f"{r['damping_ratio']:8.4f} {r['location']:>14} {r['mechanism']:>17}")
            d = min(sp["stave_only_damping_n_s_m"])
            lines.append(f"{'':6} stave-only c + N dmu/dv (most negative stave) = {d:.1f} N s/m -> "
                         f"{'unstable' if sp['stave_only_unstable'] else 'stable'}; whole model "
                         f"{len(sp['unstable'])} unstable mode(s); {sp['wall_s']:.1f} s")
            if not sp["static_converged"]:
                lines.append(f"{'':6} WARNING: the steady-sliding static solve did not converge at "
                             f"{sp['speed_rpm']:g} rpm; these modes are about an unconverged state (exit 1)")
        lines.append("")
    return "\n".join(lines)


def _map_table(maps) -> str:
    lines = []
    for m in maps:
        lines.append(f"load case {m.load_case}: {m.parameter} x speeds {m.speeds_rpm.tolist()} rpm "
                     f"({m.seconds_per_point * 1e3:.1f} ms a point)")
        lines.append(f"{'value':>12} {'stave onset [rpm]':>18}  {'stave modes unstable at [rpm]':<34} any mode")
        for v, onset, row, row_st in zip(m.values, m.onset_speed_rpm(), m.unstable, m.stave_unstable):
            sp = " ".join(f"{s:g}" for s, u in zip(m.speeds_rpm, row) if u)
            st = " ".join(f"{s:g}" for s, u in zip(m.speeds_rpm, row_st) if u)
            lines.append(f"{v:12.5g} {onset:18.1f}  {st or '-':<34} {sp or '-'}")
        lines.append("")
    return "\n".join(lines)


def _emit(args, summary, table, name, figure, *, figure_name=None):
    """Print ``summary`` as JSON (``--json``) or the text of ``table()``; with ``--out`` write
    ``<name>.json`` and the figure ``figure()`` as ``<figure_name or name>.png``."""
    from rotorbearing.io import save_figure, save_json, to_jsonable

    if args.json:
        json.dump(to_jsonable(summary), sys.stdout, indent=2)  # the law records too, as save_json writes them
        sys.stdout.write("\n")
    else:
        print(table())
    if args.out is not None:
        save_json(args.out / f"{name}.json", summary)
        save_figure(figure(), args.out / f"{figure_name or name}.png")


def _case_params(args, cases, paths, speeds):
    """The model of every load case: ``--preset``'s (at the first speed; every scan sets its own), else the
    load case file over ``--params`` (or the parameter defaults)."""
    from rotorbearing.multibody.params import MultibodyParams, load_multibody_params

    if args.preset is not None:
        if args.params:
            raise ParameterError("--preset and --params exclude each other: a preset is a complete parameter set")
        from rotorbearing.api.params import load_comparison_params

        return [load_comparison_params(case, speeds[0], args.preset) for case in cases]
    base = load_multibody_params(*args.params) if args.params else MultibodyParams()
    return [load_multibody_params(path, base=base) for path in paths]


def run_map(args, cases, params) -> int:
    """``--map``: the stability map of every load case (module docstring)."""
    from rotorbearing.stability.map_plot import plot_maps
    from rotorbearing.stability.maps import stability_map

    if not args.values:
        raise ParameterError("--map needs --values (one or more values of the parameter)")
    speeds = sorted(set(args.speeds))
    maps = [stability_map(p, speeds, args.map, args.values, load_case=case) for case, p in zip(cases, params)]
    _emit(args, {"maps": [m.to_dict() for m in maps]}, lambda: _map_table(maps), "stability_map",
          lambda: plot_maps(maps))
    return 0 if all(bool(m.data["converged"].all()) for m in maps) else 1


def run(args) -> int:
    from rotorbearing.argparsing import check_out_dir
    from rotorbearing.commands.static import load_case_path
    from rotorbearing.stability.scan import stability_scan

    n_modes = check_int("--n-modes", args.n_modes, 1, 200)
    speeds = [check_real("--speeds", s, 0.0, 2000.0, lo_open=True) for s in args.speeds]
    cases = args.load_case or ["0.2mpa"]
    paths = [load_case_path(c) for c in cases]  # unknown names fail before anything runs
    params = _case_params(args, cases, paths, speeds)
    if args.out is not None:
        check_out_dir(args.out)
    if args.map is not None:
        return run_map(args, cases, params)
    scans = [stability_scan(p, speeds, load_case=case) for case, p in zip(cases, params)]
    summary = {"scans": [s.to_dict(n_modes) for s in scans]}

    def figure():
        from rotorbearing.stability.plot import plot_scan

        return plot_scan(scans)

    _emit(args, summary, lambda: _table(summary), "stability", figure, figure_name="eigenvalues")
    return 0 if all(p.static_converged for s in scans for p in s.points) else 1
