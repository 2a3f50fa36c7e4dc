"""Table 1's rising branch with a friction term of the journal's mean speed (the main job's model otherwise).

The main job's model (preset ``calibrated_film``) meets Table 1 within 0.02 at 22-222 rpm, but at 423 and
489 rpm, started in steady sliding as the rig's run-down from its top speed would be, its staves slide and
the bearing sees the local law itself, which falls to mu1 = 0.010: 0.018 and 0.014 against 0.113 and 0.115
(benchmarks/calibration_local_table_multibody.md). Putting the rising branch into the instantaneous law does
not work: the stick-slip of the lower speeds samples the law up to about twice the journal speed, so a law
rising to 0.113 by 4.1 m/s lifts 196-222 rpm by +0.03-0.04 however late the rise starts (a knee at 4.05
m/s, just under 423 rpm's belt speed, still gives +0.026 at 222 rpm at the stave level), unless it has a
notch no measurement supports (calibration_local_table.md).

This script tries the other reading: the rise is a friction of the *mean* sliding speed, a term ``g(V)`` of the
journal surface speed ``V`` added to the instantaneous law (the record kind ``mean_speed``,
:class:`rotorbearing.multibody.friction_law.MeanSpeedLaw`, its docstring gives the physical argument). The
identification is a closed form, with no free parameter left: at 423 and 489 rpm the staves slide steadily,
so ``mu_b = mu_base(V) + g(V)`` and ``g = Table 1 - mu_base(V)`` there (rounded to 4 decimals); ``g = 0`` up to
222 rpm (its belt speed rounded up to 1e-6 m/s), where the model already meets Table 1, so the law is the
preset's own there, bit for bit; between 222 and 423 rpm ``g`` is the PCHIP of the nodes (no row there: a
prediction). The base law, the stave, the film and the drive are the preset's.

Run (each protocol in its own process, then the report from the saved summaries)::

    python benchmarks/calibration_mean_speed.py --law                      # writes calibration_mean_speed_law.toml
    python benchmarks/calibration_mean_speed.py --protocol rundown_sliding # 11 rows, 4 realizations, about 4 min of CPU
    python benchmarks/calibration_mean_speed.py --protocol rest
    python benchmarks/calibration_mean_speed.py --report                   # calibration_mean_speed.md from the .json

Each run is ``scenarios/calibration_multibody.py --preset calibrated_film --friction-law
benchmarks/calibration_mean_speed_law.toml --speeds <Table 1's 11 rows> --protocol P``; its summary.json is
kept beside this file as ``calibration_mean_speed_<P>.json``. ``--preset calibrated_film_tight`` does the same for
that preset (the 0.1 mm clearance, the one that meets the Fig 3 band too), into files named
``calibration_mean_speed_calibrated_film_tight*``.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "scenarios"))

from rotorbearing.case import CaseSpec  # noqa: E402
from rotorbearing.friction import load_table1  # noqa: E402
from rotorbearing.io import atomic_write_text  # noqa: E402
from rotorbearing.multibody.friction_law import journal_speed_m_s  # noqa: E402

#: The presets the term is identified for (the main job's first; its files keep the names without a suffix).
PRESETS = ("calibrated_film", "calibrated_film_tight")
#: The rows where the preset's model already meets Table 1 (the term is 0 up to the fastest) and the rows where
#: its staves slide steadily in the run-down (the term is identified there).
ZERO_UP_TO_RPM = 222.0
SLIDING_ROWS_RPM = (423.0, 489.0)
PROTOCOLS = ("rundown_sliding", "rest")
TOLERANCE = 0.02


def table1() -> dict:
    return load_table1().mu_by_speed()


def _stem(preset) -> str:
    """Stem of the files of ``preset``: ``calibration_mean_speed`` for the main job's, else suffixed."""
    return "calibration_mean_speed" + ("" if preset == PRESETS[0] else f"_{preset}")


def law_file(preset) -> Path:
    return HERE / f"{_stem(preset)}_law.toml"


def identified_law(preset) -> dict:
    """The ``mean_speed`` law table: the preset's law as base, ``g`` 0 up to 222 rpm and Table 1 less the base
    law at the steadily sliding rows (module docstring)."""
    import dataclasses

    params = CaseSpec.from_preset(preset, "0.2mpa", 87.0).params
    base = params.friction_law
    base = base.base if base.kind == "mean_speed" else base  # the preset carries the identified term since c9d368e
    if base.kind != "stribeck":
        raise SystemExit(f"preset {preset}: expected a Stribeck law, got {base.kind!r}")
    tab, law = table1(), base.law()
    v_zero = math.ceil(journal_speed_m_s(params, ZERO_UP_TO_RPM) * 1e6) / 1e6
    v_rows = [round(journal_speed_m_s(params, n), 5) for n in SLIDING_ROWS_RPM]
    g_rows = [round(tab[n] - float(law.mu(v)), 4) for n, v in zip(SLIDING_ROWS_RPM, v_rows)]
    b = {k: v for k, v in dataclasses.asdict(base).items() if k in ("kind", "mu0", "mu1", "a_s_m")}
    return {"kind": "mean_speed", "base": b, "v_nodes_m_s": [0.0, v_zero, *v_rows], "mu_nodes": [0.0, 0.0, *g_rows]}


def _toml_value(x) -> str:
    if isinstance(x, str):
        return json.dumps(x)
    if isinstance(x, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in x.items()) + "}"
    if isinstance(x, list):
        return "[" + ", ".join(_toml_value(v) for v in x) + "]"
    return repr(float(x))


def write_law(preset) -> dict:
    law = identified_law(preset)
    atomic_write_text(law_file(preset), f"# The {preset} preset's law plus a term of the journal's mean speed, identified in closed form\n"
                                "# at Table 1's steadily sliding rows (benchmarks/calibration_mean_speed.py).\n"
                                f"friction_law = {_toml_value(law)}\n")
    print(law_file(preset).read_text())
    return law


def run_protocol(preset, protocol) -> None:
    import calibration_multibody as cm

    speeds = sorted(table1())
    with tempfile.TemporaryDirectory() as tmp:
        code = cm.main(["--preset", preset, "--friction-law", str(law_file(preset)), "--speeds", *map(str, speeds),
                        "--protocol", protocol, "--out", tmp])
        if code != 0:
            raise SystemExit(code)
        shutil.copyfile(Path(tmp) / "summary.json", HERE / f"{_stem(preset)}_{protocol}.json")


def report(preset) -> str:
    stem = _stem(preset)
    runs = {p: json.loads((HERE / f"{stem}_{p}.json").read_text()) for p in PROTOCOLS}
    law = identified_law(preset)
    first = next(iter(runs.values()))["points"]
    rpm = [p["speed_rpm"] for p in first]
    head = "| protocol | " + " | ".join(f"{n:g}" for n in rpm) + " | worst |"
    rows = [head, "|---" * (len(rpm) + 2) + "|", "| Table 1 | " + " | ".join(f"{p['table1']:.3f}" for p in first) + " | |"]
    for proto, s in runs.items():
        res = [p["multibody_residual"] for p in s["points"]]
        rows.append(f"| {proto}, mu_b - Table 1 | " + " | ".join(f"{r:+.3f}" for r in res) + f" | {max(map(abs, res)):.3f} |")
        rows.append(f"| {proto}, 95 % half-width | " + " | ".join(
            f"{(p['multibody_mu_b_ci95'][1] - p['multibody_mu_b_ci95'][0]) / 2:.3f}" for p in s["points"]) + " | |")
        rows.append(f"| {proto}, stick fraction | " + " | ".join(f"{p['stick_fraction']:.2f}" for p in s["points"]) + " | |")
    meets = {p: all(abs(q["multibody_residual"]) <= TOLERANCE for q in s["points"]) for p, s in runs.items()}
    g = ", ".join(f"{v!r} m/s: {m!r}" for v, m in zip(law["v_nodes_m_s"], law["mu_nodes"]))
    lines = ["# Table 1's rising branch with a friction term of the journal's mean speed", "",
             "Generated by `benchmarks/calibration_mean_speed.py` (method in its docstring) from "
             + ", ".join(f"`{stem}_{p}.json`" for p in runs) + ". The preset "
             f"`{preset}` (0.2 MPa, staves free, drive train, water film; 4 seeded realizations per speed, 0.2 s "
             f"record) with its Stribeck law plus the term g(V) of the journal surface speed, nodes {g} "
             f"(`{stem}_law.toml`).", "", *rows, "",
             f"All 11 rows within {TOLERANCE:g}: " + ", ".join(f"{p} {'yes' if m else 'no'}" for p, m in meets.items()) + ".", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--law", action="store_true", help="write the identified law file")
    g.add_argument("--protocol", choices=PROTOCOLS, help="run the 11 rows under this protocol")
    g.add_argument("--report", action="store_true", help="write calibration_mean_speed.md from the saved runs")
    ap.add_argument("--preset", choices=PRESETS, default=PRESETS[0],
                    help="the preset whose law gets the term (default %(default)s; the others' files are suffixed)")
    args = ap.parse_args(argv)
    if args.law:
        write_law(args.preset)
    elif args.protocol:
        run_protocol(args.preset, args.protocol)
    else:
        sys.path.insert(0, str(HERE))
        from rundown_record_length import _kept_findings

        md = HERE / f"{_stem(args.preset)}.md"
        findings = _kept_findings(md)
        text = report(args.preset)
        atomic_write_text(md, text + ("\n" + findings if findings else ""))
        print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
