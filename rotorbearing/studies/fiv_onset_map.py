"""Where FIV appears in the multibody model, over speed and stave damping, against linear stability.

Run with ``rotorbearing run fiv-onset-map [--quick] [--out DIR] [--spec TOML] [--load-case NAME]
[--workers N] [--executor processes|serial|dask] [--scheduler ADDR]``. ``--load-case`` replaces the
spec's load-case file (models/load_cases/NAME.toml; default: the spec's, 0.2 MPa) and appends
``_NAME`` to the study name. The cases go through the sweep
engine (``rotorbearing sweep``), each judged by the same FIV rule as the load comparison;
the figure overlays the linear-stability boundary of steady sliding,
``c + N dmu/dv = 0``, i.e. the critical damping ratio
``zeta_crit = -N dmu/dv(v) / (2 sqrt(k m))`` with N the mean normal force of the most
loaded segment.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

import rotorbearing.plotting  # noqa: F401  (Agg)
import matplotlib.pyplot as plt  # noqa: E402
from rotorbearing.argparsing import ArgumentParser, check_count  # noqa: E402
from rotorbearing.sweep.run import run_sweep  # noqa: E402
from rotorbearing.io import atomic_write_text, read_toml, save_figure, save_json  # noqa: E402
from rotorbearing.presets import LOAD_CASE_DIR, model_path  # noqa: E402
from rotorbearing.studies import RESULTS_DIR  # noqa: E402
from rotorbearing.studies.quick import quick_settings  # noqa: E402
from rotorbearing.sweep.spec import parse_spec  # noqa: E402

DEFAULT_SPEC = model_path("sweeps", "fiv_onset.toml")


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run fiv-onset-map", description=__doc__.splitlines()[0])
    p.add_argument("--spec", type=Path, default=DEFAULT_SPEC)
    p.add_argument("--load-case", default=None,
                   help="load case (models/load_cases/NAME.toml) instead of the spec's: zero-load or 0.2mpa")
    p.add_argument("--quick", action="store_true", help="2 x 2 grid with short windows (tests)")
    p.add_argument("--out", type=Path, default=None)
    p.add_argument("--workers", type=int, default=None)
    p.add_argument("--executor", choices=("serial", "processes", "dask"), default=None)
    p.add_argument("--scheduler", default=None)
    p.add_argument("--no-progress", action="store_true")
    return p.parse_args(argv)


def critical_damping_ratio(segment_force_n, speed_rpm, law, params):
    """zeta at which c + N dmu/dv = 0 for one segment's stave: ``-N mu'(v) / (2 sqrt(k m))`` [-].

    ``k`` and ``m`` are the segment's stave (:meth:`MultibodyParams.stave_modal`), ``N`` its
    normal force [N], ``v`` the journal surface speed at ``speed_rpm``
    (:func:`rotorbearing.multibody.friction_law.journal_speed_m_s`). ``law`` is a FrictionLaw, or None
    for ``params``' own law at ``speed_rpm`` (a ``mean_speed`` law needs the speed it is read at).
    """
    from rotorbearing.multibody.friction_law import journal_speed_m_s, resolve_friction_law

    m, k, _ = params.stave_modal()
    v = journal_speed_m_s(params, speed_rpm)
    if law is None:
        law = resolve_friction_law(params.friction_law, params.friction_table, v)
    return -segment_force_n * float(law.dmu_dv(v)) / (2.0 * math.sqrt(k * m))


def with_load_case(data, load_case):
    """The spec table ``data`` with its load-case base file replaced by ``models/load_cases/<load_case>.toml``
    and ``_<load_case>`` appended to its name (pure).

    Raises
    ------
    ParameterError
        ``load_case`` is not one of the files in models/load_cases/.
    """
    from rotorbearing._validation import check_choice

    names = sorted(f.stem for f in LOAD_CASE_DIR.glob("*.toml"))
    check_choice("--load-case", load_case, tuple(names))
    files = [f for f in data.get("base_files", []) if Path(f).parent.name != "load_cases"]
    return {**data, "base_files": files + [str(LOAD_CASE_DIR / f"{load_case}.toml")],
            "name": f"{data.get('name', 'fiv_onset')}_{load_case}"}


def _quick_spec(data):
    """The spec table with the ``--quick`` grid and short record of models/studies/quick.toml."""
    quick = quick_settings("fiv_onset_map")
    return {**data, "name": data.get("name", "fiv_onset") + "_quick", "grid": quick["grid"],
            "base": {**data.get("base", {}), **quick["base"]}}


def main(argv=None) -> int:
    from rotorbearing.multibody.friction_law import describe_law
    from rotorbearing.multibody.params import load_multibody_params, multibody_params_from_dict
    from rotorbearing.sweep.cases import unflatten

    args = parse_args(argv)
    workers = check_count("--workers", args.workers)
    data = read_toml(args.spec)
    if args.load_case is not None:
        data = with_load_case(data, args.load_case)
    if args.quick:
        data = _quick_spec(data)
    spec = parse_spec(data, where=str(args.spec), root_dir=args.spec.parent, text=args.spec.read_text())
    out = args.out or RESULTS_DIR / spec.name
    spec, outcomes, summary = run_sweep(spec, out, executor=args.executor, workers=workers,
                                        scheduler=args.scheduler, progress=not args.no_progress)
    base = load_multibody_params(*[args.spec.parent / f for f in data.get("base_files", [])])
    case_params = multibody_params_from_dict(unflatten(dict(data.get("base", {}))), where=str(args.spec), base=base)
    pts = []
    for o, rec in zip(outcomes, spec.records):
        if not o.ok or o.summary.get("fiv_present") is None:
            continue
        p = rec["params"]
        pts.append((p["operating.speed_rpm"], p["stave.damping_ratio"], o.summary["band_peak"],
                    bool(o.summary["fiv_present"]), o.summary["segment_force_mean"],
                    o.summary["linear_damping_n_s_m"]))
    if not pts:
        print("fiv-onset-map: no successful case", file=sys.stderr)
        return 1
    P = np.array(pts, dtype=float)
    speeds = np.unique(P[:, 0])
    n_seg = {n: float(np.mean(P[P[:, 0] == n, 4])) for n in speeds}
    zc = {n: critical_damping_ratio(n_seg[n], n, None, case_params) for n in speeds}
    law_name = describe_law(case_params, coefficients=False)
    # agreement with linear stability: FIV present iff c + N dmu/dv < 0
    predicted = P[:, 5] < 0.0
    agree = int(np.sum(predicted == P[:, 3].astype(bool)))
    fig, ax = plt.subplots(figsize=(6.6, 4.4))
    sc = ax.scatter(P[:, 0], P[:, 1], c=np.log10(np.maximum(P[:, 2], 1e-6)), cmap="viridis", s=90,
                    marker="s", edgecolors=np.where(P[:, 3] > 0, "red", "none"), linewidths=1.5)
    fig.colorbar(sc, ax=ax, label="log10 friction-band peak [m/s^2]")
    ax.plot(speeds, [zc[n] for n in speeds], "k--", label="linear stability boundary c + N dmu/dv = 0")
    ax.set_xlabel("shaft speed n [rpm]")
    ax.set_ylabel("stave damping ratio zeta [-]")
    ax.set_yscale("log")
    ax.set_title(f"FIV (red edge = present), {base.load_case.name}")
    ax.legend(fontsize=7, loc="upper right")
    save_figure(fig, out / "fiv_onset_map.png")
    result = {
        "load_case": base.load_case.name,
        "friction_law": law_name,
        "critical_damping_ratio": {f"{n:g}": zc[n] for n in speeds},
        "segment_force_mean_n": {f"{n:g}": n_seg[n] for n in speeds},
        "cases": len(P),
        "fiv_present": int(P[:, 3].sum()),
        "agree_with_linear_stability": agree,
    }
    save_json(out / "fiv_onset.json", result)
    lines = ["# FIV onset map", "", f"Load case {base.load_case.name}, friction law {law_name}.", "",
             "![map](fiv_onset_map.png)", "",
             f"FIV present in {result['fiv_present']} of {len(P)} cases; the linear-stability rule "
             f"(FIV iff c + N dmu/dv < 0 at the mean force of the most loaded segment) agrees in {agree} of "
             f"{len(P)}.", "", "| n [rpm] | critical zeta [-] | segment force [N] |", "|---|---|---|"]
    lines += [f"| {n:g} | {zc[n]:.4g} | {n_seg[n]:.4g} |" for n in speeds]
    sub = [f"{p[0]:g} rpm, zeta {p[1]:g}" for p, pr in zip(P, predicted) if p[3] and not pr]
    quiet = [f"{p[0]:g} rpm, zeta {p[1]:g}" for p, pr in zip(P, predicted) if pr and not p[3]]
    if sub:
        lines += ["", "FIV although steady sliding is linearly stable (subcritical: a stick-slip cycle coexists "
                  "with stable sliding and the start-up reaches it): " + "; ".join(sub) + "."]
    if quiet:
        lines += ["", "No FIV although steady sliding is linearly unstable (growth too slow for the record, or "
                  "saturating below the presence floor): " + "; ".join(quiet) + "."]
    result["subcritical_cases"] = sub
    result["unstable_without_fiv"] = quiet
    save_json(out / "fiv_onset.json", result)
    atomic_write_text(out / "report.md", "\n".join(lines) + "\n")
    print(f"fiv-onset-map: {len(P)} cases, FIV in {result['fiv_present']}, linear stability agrees in {agree}; "
          f"{out / 'fiv_onset_map.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
