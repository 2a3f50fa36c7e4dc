"""The default ensemble campaign on the rigid-body chain and on the finite-element shaft, in the same run.

Issue 16 asks for the default ensemble campaign's time before and after the FE shaft, and for the
campaign's physics of the FE shaft within the chain's ensemble intervals. This script runs
``rotorbearing run load-comparison`` twice from an empty output folder (no cache), with the same
workers, seeds and ensemble: ``--preset default`` (the rigid-body chain, the project's default shaft)
and ``--preset fe`` (``models/presets/fe.toml``: the same campaign on the Craig-Bampton FE shaft, 40
modes on 40 elements). Per preset: wall time, the CPU time of the study and its workers
(``resource.getrusage`` of the child processes), and the study's own case time; the ratio of the two
in the same run is the figure to quote (this machine is shared and noisy).

Physics, per case (7 speeds x 2 loads): whether the FE campaign's 95 % intervals overlap the chain's
for the detection probability (Wilson), the band prominence [dB], the measured band amplitude
[m/s^2] and mu_b [-], and the differences of the means; per load the detected speeds; the range
verdict. Intervals of 4 realizations of a chaotic response are wide: overlap is the check the
ensembles support (as in ``benchmarks/ensemble_convergence.py``).

Run: ``nice -n 10 python benchmarks/bench_campaign_shaft.py [--workers 2] [--out /tmp/campaign_shaft]``;
writes ``benchmarks/campaign_shaft.{json,md}`` (a hand-written ``## Findings`` section is kept).
``--speeds 141 87 --realizations 1`` for a short look; ``--from-json PATH`` rewrites the ``.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from ensemble_convergence import _ci, _overlap  # noqa: E402  (the earlier studies' interval cell and overlap)
from rundown_record_length import write_report  # noqa: E402

from rotorbearing.io import versions  # noqa: E402

PRESETS = ("default", "fe")
METRICS = (("detection_probability", "{:.3g}"), ("detection_prominence_db", "{:.3g}"),
           ("detection_band_amplitude_m_s2", "{:.3g}"), ("bearing_friction_coefficient", "{:.4f}"))


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=2, help="worker processes of each campaign (default 2)")
    p.add_argument("--realizations", type=int, default=None, help="realizations per case (default: the presets')")
    p.add_argument("--speeds", type=float, nargs="+", default=None, help="shaft speeds [rpm] (default: the campaign's)")
    p.add_argument("--out", type=Path, default=Path("/tmp/campaign_shaft"), help="campaign output folders (emptied)")
    p.add_argument("--report", type=Path, default=HERE, help="where campaign_shaft.{json,md} go")
    p.add_argument("--from-json", type=Path, default=None, metavar="PATH")
    args = p.parse_args(argv)
    if args.workers < 1:
        p.error(f"--workers must be >= 1, got {args.workers}")
    if args.realizations is not None and args.realizations < 1:
        p.error(f"--realizations must be >= 1, got {args.realizations}")
    return args


def run_campaign(preset, out, args) -> dict:
    """One campaign from an empty folder; its timing and summary."""
    if out.exists():
        shutil.rmtree(out)
    exe = Path(sys.executable).with_name("rotorbearing")  # the console script of this environment
    cmd = [str(exe) if exe.exists() else "rotorbearing", "run", "load-comparison", "--preset", preset, "--out", str(out),
           "--workers", str(args.workers), "--no-progress"]
    if args.realizations is not None:
        cmd += ["--realizations", str(args.realizations)]
    if args.speeds:
        cmd += ["--speeds", *[f"{s:g}" for s in args.speeds]]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    summary = json.loads((out / "summary.json").read_text())
    return {"preset": preset, "command": cmd, "wall_s": wall,
            "cpu_s": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
            "stdout_tail": proc.stdout.strip().splitlines()[-1:], "summary": summary}


def compare(a, b) -> dict:
    """Per case of the chain's summary ``a``: the FE summary ``b``'s overlap and mean difference per metric."""
    out = {}
    for key, ca in a["cases"].items():
        cb = b["cases"].get(key)
        if cb is None:
            out[key] = {"missing": True}
            continue
        row = {}
        for m, _ in METRICS:
            x, y = ca.get(m), cb.get(m)
            mean = (lambda d: None if not d else d.get("estimate", d.get("mean")))
            row[m] = {"chain": x, "fe": y, "overlap": _overlap(x, y),
                      "difference": None if mean(x) is None or mean(y) is None else mean(y) - mean(x)}
        out[key] = row
    return out


def run(args) -> dict:
    load0 = os.getloadavg()[0]
    runs = {p: run_campaign(p, args.out / p, args) for p in PRESETS}
    res = {"workers": args.workers, "load_average_start": load0, "load_average_end": os.getloadavg()[0],
           "campaigns": {p: {k: v for k, v in r.items() if k != "summary"} for p, r in runs.items()},
           "summaries": {p: {k: r["summary"][k] for k in ("cases", "detected_speeds", "range_verdict", "ensemble")}
                         for p, r in runs.items()}}
    res["comparison"] = compare(res["summaries"]["default"], res["summaries"]["fe"])
    res["cpu_ratio_fe_over_chain"] = runs["fe"]["cpu_s"] / runs["default"]["cpu_s"]
    res["wall_ratio_fe_over_chain"] = runs["fe"]["wall_s"] / runs["default"]["wall_s"]
    return res


def markdown(res) -> str:
    c = res["campaigns"]
    lines = ["# The default campaign on the rigid-body chain and on the FE shaft (same run)", "",
             f"`rotorbearing run load-comparison --preset default` (rigid-body chain) and `--preset fe` (Craig-Bampton "
             f"FE shaft, 40 modes), each from an empty folder, {res['workers']} workers, the same seeds and ensemble "
             f"({res['summaries']['default']['ensemble']}). Load average {res['load_average_start']:.1f} at the start, "
             f"{res['load_average_end']:.1f} at the end. Generated by `benchmarks/bench_campaign_shaft.py`.", "",
             "| shaft | wall [s] | CPU [s] (study + workers) |", "|---|---|---|"]
    for p, name in (("default", "rigid-body chain"), ("fe", "FE, Craig-Bampton 40")):
        lines.append(f"| {name} | {c[p]['wall_s']:.0f} | {c[p]['cpu_s']:.0f} |")
    lines += ["", f"FE over chain: CPU {res['cpu_ratio_fe_over_chain']:.2f}, wall {res['wall_ratio_fe_over_chain']:.2f}.",
              "", "Detected speeds [rpm] and range verdict:", ""]
    for p in PRESETS:
        s = res["summaries"][p]
        per_load = "; ".join(f"{lc}: " + ", ".join(f"{d['speed_rpm']:g} ({d['successes']}/{d['trials']})" for d in rows)
                             for lc, rows in s["detected_speeds"].items())
        verdict = (s.get("range_verdict") or {}).get("detected", {}).get("verdict")
        lines.append(f"- {p}: {per_load}; the load compresses the detected range: {verdict}")
    lines += ["", "Per case: chain / FE (mean [95 % interval]; detection: successes/trials [Wilson]); "
              "overlap of the two intervals.", "",
              "| case | detected | prominence [dB] | band amplitude [m/s^2] | mu_b [-] | all overlap |",
              "|---|---|---|---|---|---|"]
    n_all = n_ok = 0
    for key, row in res["comparison"].items():
        if row.get("missing"):
            lines.append(f"| {key} | missing in the FE campaign | | | | no |")
            continue
        cells, ok = [], True
        for m, fmt in METRICS:
            r = row[m]
            mark = {True: "yes", False: "no", None: "-"}[r["overlap"]]
            cells.append(f"{_ci(r['chain'], fmt)} / {_ci(r['fe'], fmt)} ({mark})")
            ok = ok and r["overlap"] is not False
        n_all += 1
        n_ok += ok
        lines.append(f"| {key} | " + " | ".join(cells) + f" | {'yes' if ok else 'no'} |")
    lines += ["", f"Cases with no interval apart (-: no interval, a single realization): {n_ok} of {n_all}.", ""]
    return "\n".join(lines)


def main(argv=None):
    args = parse_args(argv)
    if args.from_json is not None:
        res = json.loads(args.from_json.read_text())
    else:
        res = run(args)
        res["versions"] = versions()
    write_report(args.report, "campaign_shaft", res, markdown(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
