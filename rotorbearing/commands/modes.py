"""``rotorbearing modes``: natural frequencies and Campbell diagram of the Exudyn shaft model.

Examples
--------
``rotorbearing modes --supports pinned-pinned`` prints a table of the bending and
torsional frequencies with the closed-form values; ``--json`` prints a JSON object
with "bending_frequencies_hz", "torsional_frequencies_hz", "supports",
"n_elements", "closed_form" and "relative_error"; ``--out DIR`` writes
``DIR/modes.json`` and ``DIR/campbell.png`` (0-489 rpm, forward/backward whirl).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from rotorbearing._validation import check_int
from rotorbearing.multibody.shaft import SUPPORTS, check_supports

#: Speeds of the Campbell diagram [rpm]: 0, the paper's test points 22-141 rpm and up to 489 rpm.
CAMPBELL_SPEEDS_RPM = (0.0, 22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0, 196.0, 222.0, 300.0, 400.0, 423.0, 489.0)


def add_parser(sub):
    p = sub.add_parser(
        "modes",
        help="natural frequencies and Campbell diagram of the shaft model",
        description="Eigenfrequencies of the Exudyn shaft model, compared with closed-form beam theory.",
    )
    p.add_argument("--supports", default="pinned-pinned", help=f"one of {', '.join(SUPPORTS)} (default pinned-pinned)")
    p.add_argument("--json", action="store_true", help="print a JSON object instead of the table")
    p.add_argument("--out", type=Path, default=None, help="write modes.json and campbell.png to this folder")
    p.add_argument("--params", type=Path, action="append", default=None, help="parameter TOML file(s) (repeatable)")
    p.add_argument("--n-elements", type=int, default=None, help="number of shaft segments (default from params)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="override one value, e.g. --set tmd.position_m=2.5 (repeatable)")
    p.add_argument("--n-modes", type=int, default=4, help="number of bending frequencies (default 4)")
    p.add_argument("--load-case", default="zero-load",
                   help="service: load case whose static contact linearises the stern bearing (default zero-load)")
    p.set_defaults(func=run)


def service_segment_stiffness(params):
    """Segment stiffnesses of the stern bearing linearised about its static contact [N/m]."""
    from rotorbearing.multibody.static import contact_stiffness_n_m, solve_static

    return contact_stiffness_n_m(solve_static(params), params)


def modes_summary(params, supports, n_modes=4, n_elements=None, segment_stiffness_n_m=None) -> dict:
    """Frequencies of the model and the closed-form values with relative errors (JSON-ready)."""
    from rotorbearing.multibody.modes import closed_form_reference, compute_modes

    res = compute_modes(params, supports, 0.0, n_modes, n_elements=n_elements,
                        segment_stiffness_n_m=segment_stiffness_n_m)
    ref = closed_form_reference(params, supports, n_modes)
    out = {
        "supports": supports,
        "n_elements": res.n_elements,
        "bending_frequencies_hz": list(res.bending_frequencies_hz),
        "torsional_frequencies_hz": list(res.torsional_frequencies_hz),
        "axial_frequencies_hz": list(res.axial_frequencies_hz),
        "n_rigid_modes": res.n_rigid,
        "closed_form": ref,
        "relative_error": {},
        "timing_s": res.timing_s,
    }
    pairs = (
        ("bending_timoshenko_hz", res.bending_frequencies_hz),
        ("bending_euler_bernoulli_hz", res.bending_frequencies_hz),
        ("torsional_hz", res.torsional_frequencies_hz),
    )
    for key, model in pairs:
        if key in ref:
            k = min(len(ref[key]), len(model))
            out["relative_error"][key] = [float(model[i] / ref[key][i] - 1.0) for i in range(k)]
    return out


def _table(summary) -> str:
    ref, err = summary["closed_form"], summary["relative_error"]
    lines = [f"Shaft modes: supports={summary['supports']}, {summary['n_elements']} segments"]
    head = f"{'mode':>6} {'model [Hz]':>12}"
    if "bending_timoshenko_hz" in ref:
        head += f" {'Timoshenko':>12} {'err %':>8} {'Euler-B.':>12} {'err %':>8}"
    lines += ["bending (pairs of lateral planes merged):", head]
    for i, f in enumerate(summary["bending_frequencies_hz"]):
        row = f"{i + 1:>6} {f:12.3f}"
        if "bending_timoshenko_hz" in ref and i < len(ref["bending_timoshenko_hz"]):
            row += (
                f" {ref['bending_timoshenko_hz'][i]:12.3f} {100 * err['bending_timoshenko_hz'][i]:8.3f}"
                f" {ref['bending_euler_bernoulli_hz'][i]:12.3f} {100 * err['bending_euler_bernoulli_hz'][i]:8.3f}"
            )
        lines.append(row)
    lines += ["torsion:", f"{'mode':>6} {'model [Hz]':>12} {'closed form':>12} {'err %':>8}"]
    for i, f in enumerate(summary["torsional_frequencies_hz"]):
        row = f"{i + 1:>6} {f:12.3f}"
        if i < len(ref.get("torsional_hz", [])):
            row += f" {ref['torsional_hz'][i]:12.3f} {100 * err['torsional_hz'][i]:8.3f}"
        lines.append(row)
    if summary["axial_frequencies_hz"]:
        lines.append(f"axial: {', '.join(f'{f:.1f}' for f in summary['axial_frequencies_hz'])} Hz")
    lines.append(f"rigid-body modes: {summary['n_rigid_modes']}")
    return "\n".join(lines)


def run(args) -> int:
    from rotorbearing.argparsing import check_out_dir
    from rotorbearing.io import save_figure, save_json
    from rotorbearing.api.params import override
    from rotorbearing.commands.simulate import parse_set
    from rotorbearing.multibody.params import MultibodyParams, load_multibody_params

    supports = check_supports(args.supports)
    n_modes = check_int("--n-modes", args.n_modes, 1, 50)
    n_el = None if args.n_elements is None else check_int("--n-elements", args.n_elements, 2, 400)
    params = load_multibody_params(*args.params) if args.params else MultibodyParams()
    params = override(params, parse_set(args.overrides))
    if args.out is not None:
        check_out_dir(args.out)  # before the computation
    k_seg = None
    if supports == "service":
        from rotorbearing.commands.static import load_case_path

        params = load_multibody_params(load_case_path(args.load_case), base=params)
        k_seg = service_segment_stiffness(params)
    summary = modes_summary(params, supports, n_modes, n_el, k_seg)
    if k_seg is not None:
        summary["load_case"] = params.load_case.name
        summary["segment_stiffness_n_m"] = k_seg
    if args.json:
        json.dump(summary, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(_table(summary))
    if args.out is not None:
        from rotorbearing.multibody.modes import campbell
        from rotorbearing.multibody.modes_plot import plot_campbell

        camp = campbell(params, CAMPBELL_SPEEDS_RPM, supports=supports, n_modes=min(n_modes, 4), n_elements=n_el,
                        segment_stiffness_n_m=k_seg)
        summary["campbell"] = {
            "speeds_rpm": camp.speeds_rpm,
            "forward_hz": camp.forward_hz,
            "backward_hz": camp.backward_hz,
            "max_split_hz": camp.max_split_hz,
        }
        save_json(Path(args.out) / "modes.json", summary)
        save_figure(plot_campbell(camp), Path(args.out) / "campbell.png")
        if not args.json:
            print(f"wrote {Path(args.out) / 'modes.json'} and {Path(args.out) / 'campbell.png'}")
    return 0


__all__ = ["add_parser", "run", "modes_summary", "service_segment_stiffness", "CAMPBELL_SPEEDS_RPM"]
