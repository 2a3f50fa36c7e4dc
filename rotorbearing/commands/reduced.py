"""``rotorbearing reduced``: one case of the paper's reduced model, eq (10).

``x'' + q_s y_j x' + x = y_j (C0 + q_s v)`` with ``y_j = A sin(w t)`` (default A = 1,
w = 10 rad/s, the paper's Fig 7) or ``y_j = 1`` (``--constant-normal``, Fig 6), in the
paper's dimensionless unit system (m = k = K_b = 1; t in s). The case is integrated with
the paper's integrator (RK45 at MATLAB ode45's defaults, rtol 1e-3) and with the DOP853
reference (rtol 1e-10), and analysed: Floquet multipliers (or the eigenvalues for y_j = 1),
Poincare set, exact Lyapunov exponent, 0-1 test, regime.

Examples
--------
``rotorbearing reduced --amplitude 10 --omega 100 --json`` prints a JSON object with
``state_end``, ``state_end_ode45``, ``ode45_vs_reference``, ``floquet_multipliers``,
``floquet_moduli``, ``regime``, ``regime_period``, ``regime_evidence``, ``omega_rad_s``,
``omega_unit_input`` and ``inputs``; ``--out DIR`` writes ``DIR/case.json`` and the figures
``time.png``, ``phase.png``, ``poincare.png``, ``spectrum.png``.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.io import save_figure, save_json, to_jsonable, versions
from rotorbearing.ranges import REDUCED_OPTIONS, REDUCED_RANGES
from rotorbearing.reduced.params import OMEGA_UNITS, PAPER_PARAMETERS

__all__ = ["add_parser", "run", "case_from_args", "case_json", "LIMITS"]

#: Allowed ranges of the options: (lo, hi, lo_open). Values outside exit with code 2. The same
#: table (rotorbearing.ranges) bounds the reduced model's parameters in sweep specs.
LIMITS = {option: REDUCED_RANGES[param] for option, param in REDUCED_OPTIONS.items()}

DEFAULT_AMPLITUDE = PAPER_PARAMETERS.amplitude
DEFAULT_OMEGA = PAPER_PARAMETERS.omega_rad_s
_P = PAPER_PARAMETERS


def _range(option) -> str:
    """The allowed range of ``option`` as text (``"(0, 1e3]"``), from :data:`LIMITS`."""
    lo, hi, lo_open = LIMITS[option]
    return f"{'(' if lo_open else '['}{lo:g}, {'inf)' if hi is None else f'{hi:g}]'}"


def add_parser(sub):
    p = sub.add_parser(
        "reduced",
        help="one case of the paper's reduced model eq (10): ode45 vs reference, Floquet, regime",
        description=(
            "Integrate the paper's eq (10) x'' + q_s y_j x' + x = y_j (C0 + q_s v), y_j = A sin(w t) "
            "(or y_j = 1 with --constant-normal), with the paper's integrator (ode45-like RK45, rtol 1e-3) "
            "and a DOP853 reference (rtol 1e-10); report the end state, the Floquet multipliers, the "
            "regime and its evidence. Paper units: m = k = K_b = 1, x dimensionless, t in s."
        ),
    )
    p.add_argument("--amplitude", type=float, default=None, metavar="A",
                   help=f"amplitude A of y_j = A sin(w t) [-] (default {DEFAULT_AMPLITUDE:g}; "
                        f"range {_range('--amplitude')})")
    p.add_argument("--omega", type=float, default=None, metavar="W",
                   help=f"angular frequency w of sin(w t) in --omega-unit (default {DEFAULT_OMEGA:g})")
    p.add_argument("--omega-unit", choices=OMEGA_UNITS, default="rad/s",
                   help="unit of --omega: rad/s (w is the argument of sin(w t), default) or Hz (w -> 2 pi w)")
    p.add_argument("--speed", type=float, default=_P.speed_m_s, metavar="V",
                   help=f"journal surface speed v [m/s] (default {_P.speed_m_s:g}; range {_range('--speed')})")
    p.add_argument("--slope", type=float, default=_P.q_s, metavar="Q_S",
                   help=f"friction slope q_s [s/m] (default {_P.q_s!r}; range {_range('--slope')})")
    p.add_argument("--c0", type=float, default=_P.c0, metavar="C0",
                   help=f"friction constant C0 [-] (default {_P.c0!r}; range {_range('--c0')})")
    p.add_argument("--x0", type=float, nargs=2, default=tuple(_P.x0), metavar=("X", "V"),
                   help="initial state x(0), x'(0) (default {:g} {:g}; each in {})".format(*_P.x0, _range("--x0")))
    p.add_argument("--t-end", type=float, default=_P.t_end_s, metavar="T",
                   help=f"end time [s] (default {_P.t_end_s:g}; range {_range('--t-end')})")
    p.add_argument("--constant-normal", action="store_true",
                   help="y_j = 1 (the paper's Fig 6); not with --amplitude/--omega")
    p.add_argument("--json", action="store_true", help="print a JSON object instead of the text summary")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="write case.json and time/phase/poincare/spectrum PNGs to DIR")
    p.set_defaults(func=run)


def _check(option, value):
    lo, hi, lo_open = LIMITS[option]
    return check_real(option, value, lo=lo, hi=hi, lo_open=lo_open)


def case_from_args(args):
    """Validate the options (errors name the option) and build the ReducedCase."""
    if args.constant_normal and (args.amplitude is not None or args.omega is not None):
        raise ParameterError("--constant-normal (y_j = 1) cannot be combined with --amplitude or --omega")
    from rotorbearing.reduced.study import paper_case

    speed = _check("--speed", args.speed)
    q_s = _check("--slope", args.slope)
    c0 = _check("--c0", args.c0)
    x0 = tuple(_check("--x0", v) for v in args.x0)
    t_end_s = _check("--t-end", args.t_end)
    if args.constant_normal:
        return paper_case(speed_m_s=speed, q_s=q_s, c0=c0, x0=x0, t_end_s=t_end_s, constant_normal=True,
                          name="constant_normal")
    amplitude = _check("--amplitude", DEFAULT_AMPLITUDE if args.amplitude is None else args.amplitude)
    omega = DEFAULT_OMEGA if args.omega is None else args.omega
    lo, hi, _ = LIMITS["--omega"]
    if args.omega_unit == "Hz":
        hi = hi / (2.0 * math.pi)
    omega = check_real(f"--omega [{args.omega_unit}]", omega, lo=lo, hi=hi, lo_open=True)
    return paper_case(amplitude=amplitude, omega=omega, omega_unit=args.omega_unit, speed_m_s=speed, q_s=q_s,
                      c0=c0, x0=x0, t_end_s=t_end_s, name="sine_normal")


def case_json(ca) -> dict:
    """The JSON object of ``--json`` / ``case.json`` for a CaseAnalysis."""
    s = ca.summary()
    inp = s["inputs"]
    out = {
        "state_end": s["state_end"],
        "state_end_ode45": s["state_end_ode45"],
        "ode45_vs_reference": s["ode45_vs_reference"],
        "floquet_multipliers": s["floquet_multipliers"],
        "floquet_moduli": s["floquet_moduli"],
        "rotation_number": s["rotation_number"],
        "regime": s["regime"],
        "regime_period": s["regime_period"],
        "regime_evidence": s["regime_evidence"],
        "regime_reasons": s["regime_reasons"],
        "regime_note": s["regime_note"],
        "lyapunov_1_s": s["lyapunov_1_s"],
        "lyapunov_method": s["lyapunov_method"],
        "k01": s["k01"],
        "omega_rad_s": inp["omega_rad_s"],
        "omega_unit_input": inp["omega_unit_input"],
        "inputs": inp,
        "linear": s["linear"],
        "status_reference": s["status_reference"],
        "message_reference": s["message_reference"],
        "t_last_s": s["t_last_s"],
        "state_last": s["state_last"],
        "t_fail_s": s["t_fail_s"],
        "status_ode45": s["status_ode45"],
        "amplitudes": s["amplitudes"],
        "spectral_peaks_hz": s["spectral_peaks_hz"],
        "timings_s": s["timings_s"],
    }
    if inp["omega_input"] is None:
        lin = s["linear"]
        out["eigenvalues"] = lin.get("eigenvalues")
        out["growth_rate_1_s"] = lin.get("growth_rate_1_s")
        out["equilibrium_x"] = lin.get("equilibrium_x")
    return to_jsonable(out)


def _fmt_c(z) -> str:
    return f"{z[0]:.9g} {'+' if z[1] >= 0 else '-'} {abs(z[1]):.9g}i"


def _text(d) -> str:
    inp = d["inputs"]
    lines = ["Reduced model, paper eq (10), paper units (m = k = K_b = 1; x dimensionless, t in s)"]
    if inp["omega_input"] is None:
        lines.append("  normal motion: y_j = 1 (constant)")
    else:
        lines.append(f"  normal motion: y_j = A sin(w t), A = {inp['amplitude']:g}, w = {inp['omega_input']:g} "
                     f"{inp['omega_unit_input']} (= {inp['omega_rad_s']:.6g} rad/s, T = {inp['period_s']:.6g} s)")
    lines.append(f"  v = {inp['speed_m_s']:g} m/s, q_s = {inp['q_s']:g} s/m, C0 = {inp['c0']:g}, "
                 f"x(0) = ({inp['x0'][0]:g}, {inp['x0'][1]:g}), t_end = {inp['t_end_s']:g} s")
    lines.append("")
    se, s45 = d["state_end"], d["state_end_ode45"]
    cmp_ = d["ode45_vs_reference"]
    if se is None:
        sl = d["state_last"]
        lines.append(f"Reference run {d['status_reference']} before t_end ({d['message_reference']}); last state "
                     f"at t = {d['t_last_s']:.6g} s: x = {sl[0]:.6g}, x' = {sl[1]:.6g}")
    else:
        lines.append(f"State at t_end, reference (DOP853 rtol 1e-10): x = {se[0]:.9g}, x' = {se[1]:.9g}")
    if s45 is not None:
        lines.append(f"State at t_end, ode45-like (RK45 rtol 1e-3):   x = {s45[0]:.9g}, x' = {s45[1]:.9g}")
    if cmp_.get("max_abs_diff_x") is not None:
        lines.append(f"  ode45 vs reference: max |dx| = {cmp_['max_abs_diff_x']:.3g}, relative state error at "
                     f"t = {cmp_['t_end_compared_s']:.6g} s: {100 * cmp_['rel_error_end']:.3g} %")
    if d["floquet_multipliers"] is not None:
        mu = d["floquet_multipliers"]
        lines.append(f"Floquet multipliers: {_fmt_c(mu[0])}, {_fmt_c(mu[1])}; |mu| - 1 = "
                     f"{d['floquet_moduli'][0] - 1:.3g}, {d['floquet_moduli'][1] - 1:.3g}; rotation number "
                     f"{d['rotation_number']:.12g}")
    if d.get("eigenvalues") is not None:
        ev = d["eigenvalues"]
        lines.append(f"Eigenvalues (constant coefficients): {_fmt_c(ev[0])}, {_fmt_c(ev[1])}; growth rate "
                     f"{d['growth_rate_1_s']:.6g} 1/s; equilibrium x* = {d['equilibrium_x']:.9g}")
    lines.append(f"Largest Lyapunov exponent: {d['lyapunov_1_s']:.3g} 1/s ({d['lyapunov_method']})")
    if d["k01"] is not None:
        lines.append(f"0-1 test on the Poincare series of x: K = {d['k01']:.3f}")
    reg = d["regime"] or "not classified"
    if d["regime_period"] is not None:
        reg += f" (period {d['regime_period']})"
    lines.append(f"Regime: {reg}")
    for r in d["regime_reasons"]:
        lines.append(f"  - {r}")
    if d["regime_note"]:
        lines.append(f"  note: {d['regime_note']}")
    return "\n".join(lines)


def run(args) -> int:
    from rotorbearing.argparsing import check_out_dir

    case = case_from_args(args)
    if args.out is not None:
        check_out_dir(args.out)  # before the computation, not after it
    from rotorbearing.reduced.study import analyze_case

    ca = analyze_case(case)
    d = case_json(ca)
    written = []
    if args.out is not None:
        from rotorbearing.reduced import plot as rplot

        out = Path(args.out)
        for kind, fn in (("time", rplot.plot_case_time), ("phase", rplot.plot_case_phase),
                         ("poincare", rplot.plot_case_poincare), ("spectrum", rplot.plot_case_spectrum)):
            written.append(save_figure(fn(ca), out / f"{kind}.png"))
        written.append(save_json(out / "case.json", {**d, "versions": versions()}))
    if args.json:
        json.dump(d, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(_text(d))
        for path in written:
            print(f"wrote {path}")
    return 0
