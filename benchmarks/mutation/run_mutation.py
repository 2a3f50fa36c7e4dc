"""Mutation testing of the physics core with cosmic-ray.

```
python benchmarks/mutation/run_mutation.py --modules kernels.friction friction.laws [--sample 120 --seed 18]
                                           [--budget-min 30] [--rerun-survivors] [--list]
```

For each module of ``modules.toml``: ``cosmic-ray init`` enumerates the mutants (all of cosmic-ray's core
operators), the optional line range keeps those of one class, and the mutants are run in a seeded random
order (a prefix of a random permutation is a random sample) through cosmic-ray's own
``mutate_and_test`` (mutate the file on disk, run the module's test command, restore the file), one at
a time. The loop is this script's, not ``cosmic-ray exec``, so that a time budget or a sample size can
stop it between two mutants, never with a mutated file left on disk. Results go to
``report.json`` (merged with the modules run before) and ``report.md``; ``equivalents.toml`` gives the
reason of each survivor found to be an equivalent mutant.

``--rerun-survivors`` runs the survivors of the report again with the current tests (the new
tests/test_mutants_*.py first) and records, for each, the test that now kills it.

Run it at low priority on a shared machine: ``nice -n 10 python benchmarks/mutation/run_mutation.py ...``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import re
import shlex
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CONFIG = HERE / "modules.toml"
EQUIVALENTS = HERE / "equivalents.toml"
REPORT_JSON = HERE / "report.json"
REPORT_MD = HERE / "report.md"


def load_modules():
    with open(CONFIG, "rb") as f:
        return tomllib.load(f)["module"]


def load_equivalents():
    """{key: "equivalent: reason" or "survives: reason"}; key = "path:line:col:operator:occurrence"
    (see :func:`mutant_key`). ``[[equivalent]]`` entries leave the score's denominator;
    ``[[accepted]]`` ones (a real change that no test should pin, e.g. +-1 on an estimated default)
    stay in it as survivors."""
    if not EQUIVALENTS.exists():
        return {}
    with open(EQUIVALENTS, "rb") as f:
        data = tomllib.load(f)
    out = {e["key"]: "equivalent: " + e["reason"] for e in data.get("equivalent", [])}
    out.update({e["key"]: "survives: " + e["reason"] for e in data.get("accepted", [])})
    return out


def new_test_file(name):
    return ROOT / "tests" / f"test_mutants_{name.replace('.', '_').lower()}.py"


def test_command(name, spec, new_first=False):
    tests = list(spec["tests"])
    extra = new_test_file(name)
    if extra.exists():
        rel = str(extra.relative_to(ROOT))
        tests = [rel] + tests if new_first else tests + [rel]
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests]
    if spec.get("k"):
        cmd += ["-k", spec["k"]]
    return shlex.join(cmd)


def set_jit(spec):
    if spec.get("jit", True):
        os.environ.pop("NUMBA_DISABLE_JIT", None)
    else:
        os.environ["NUMBA_DISABLE_JIT"] = "1"


def mutant_key(m):
    return f"{m['path']}:{m['line']}:{m['col']}:{m['operator']}:{m['occurrence']}"


def enumerate_mutants(name, spec, workdir):
    """cosmic-ray init on the module; returns the mutants (dicts) sorted by position."""
    from cosmic_ray.work_db import WorkDB, use_db

    cfg = workdir / f"{name}.toml"
    db = workdir / f"{name}.sqlite"
    cfg.write_text(
        "[cosmic-ray]\n"
        f'module-path = "{spec["path"]}"\n'
        "timeout = 60.0\nexcluded-modules = []\n"
        f"test-command = {json.dumps(test_command(name, spec))}\n"
        '[cosmic-ray.distributor]\nname = "local"\n'
    )
    if db.exists():
        db.unlink()
    subprocess.run([sys.executable, "-m", "cosmic_ray.cli", "init", str(cfg), str(db)], cwd=ROOT, check=True)
    out = []
    with use_db(str(db), WorkDB.Mode.open) as wdb:
        for item in wdb.work_items:
            (mut,) = item.mutations
            out.append({
                "path": str(mut.module_path), "operator": mut.operator_name, "occurrence": mut.occurrence,
                "line": mut.start_pos[0], "col": mut.start_pos[1],
                "end_line": mut.end_pos[0], "end_col": mut.end_pos[1],
            })
    ranges = line_ranges(spec.get("lines"))
    if ranges:
        out = [m for m in out if any(a <= m["line"] <= b for a, b in ranges)]
    out.sort(key=lambda m: (m["line"], m["col"], m["operator"], m["occurrence"]))
    return out


def line_ranges(lines):
    """``lines`` of modules.toml as a list of (first, last) ranges: ``[a, b]`` or ``[[a, b], [c, d], ...]``."""
    if not lines:
        return []
    return [tuple(r) for r in lines] if isinstance(lines[0], (list, tuple)) else [tuple(lines)]


def run_one(m, command, timeout):
    from cosmic_ray.mutating import mutate_and_test
    from cosmic_ray.work_item import MutationSpec

    spec = MutationSpec(module_path=Path(m["path"]), operator_name=m["operator"], occurrence=m["occurrence"],
                        start_pos=(m["line"], m["col"]), end_pos=(m["end_line"], m["end_col"]))
    t0 = time.perf_counter()
    res = mutate_and_test([spec], command, timeout)
    dt = time.perf_counter() - t0
    out = res.output or ""
    if res.worker_outcome.value != "normal":
        status = "incompetent"
    elif res.test_outcome.value == "killed":
        status = "timeout" if out == "timeout" else "killed"
    else:
        status = res.test_outcome.value  # survived / incompetent
    failed = re.findall(r"^(?:FAILED|ERROR) (\S+)", out, flags=re.M)
    return {**m, "status": status, "seconds": round(dt, 2), "diff": res.diff or "",
            "killed_by": failed[0] if failed else ("timeout" if status == "timeout" else None)}


def baseline(command):
    t0 = time.perf_counter()
    proc = subprocess.run(shlex.split(command), cwd=ROOT, capture_output=True, text=True,
                          env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})
    if proc.returncode != 0:
        sys.exit(f"baseline failed (the unmutated tests must pass):\n{command}\n{proc.stdout[-3000:]}")
    return time.perf_counter() - t0


def git_clean(path):
    return subprocess.run(["git", "diff", "--quiet", "--", path], cwd=ROOT).returncode == 0


def git_head():
    """The commit the mutants were drawn from (their line numbers refer to it)."""
    out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return out.stdout.strip() or None


def wilson(k, n, z=1.96):
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def summarise(entry):
    res = entry["results"]
    count = {s: sum(r["status"] == s for r in res) for s in ("killed", "survived", "timeout", "incompetent")}
    # survivors killed by a test added afterwards (--rerun-survivors) or shown to be equivalent
    after = {s: sum(r.get("rerun_status") == s for r in res) for s in ("killed", "timeout")}
    equiv = sum(r["status"] == "survived" and r.get("rerun_status") not in ("killed", "timeout") and bool(r.get("reason"))
                and r["reason"].startswith("equivalent") for r in res)
    detected = count["killed"] + count["timeout"]
    n = detected + count["survived"]
    detected_now = detected + after["killed"] + after["timeout"]
    n_now = n - equiv
    surv = [r for r in res if r["status"] == "survived" and r.get("rerun_status") not in ("killed", "timeout")]
    entry["summary"] = {
        **count,
        "accepted": sum(r.get("reason", "").startswith("survives") for r in surv),
        "open": sum(r.get("reason", "").startswith("OPEN") for r in surv), "run": len(res), "enumerated": entry["enumerated"], "sample": len(res) < entry["enumerated"],
        "score": detected / n if n else None, "wilson95": wilson(detected, n) if len(res) < entry["enumerated"] else None,
        "killed_by_new_tests": after["killed"] + after["timeout"], "equivalent": equiv,
        "score_now": detected_now / n_now if n_now else None,
        "wilson95_now": wilson(detected_now, n_now) if len(res) < entry["enumerated"] else None,
        "seconds": round(sum(r["seconds"] for r in res), 1),
        "mean_seconds": round(sum(r["seconds"] for r in res) / len(res), 2) if res else None,
    }


def attach_reasons(entry, equivalents):
    for r in entry["results"]:
        if r["status"] != "survived":
            continue
        key = mutant_key(r)
        if r.get("rerun_status") in ("killed", "timeout"):
            by = r["rerun_killed_by"] or "timeout"
            if "test_mutants_" in by or by == "timeout":
                r["reason"] = f"killed by new test {by}"
            else:  # a test of the default suite whose file was added to the module's tests after the first pass
                r["reason"] = f"killed by {by} (default suite; file added to the module's tests since the first pass)"
        elif key in equivalents:
            r["reason"] = equivalents[key]
        else:
            r["reason"] = "OPEN: no test kills it and no equivalence argument yet"


def _compact(report):
    """Keep report.json small: the full diff for survivors only, the changed lines for the rest."""
    for e in report["modules"].values():
        e["command"] = e["command"].replace(sys.executable, "python")
        if e.get("rerun_command"):
            e["rerun_command"] = e["rerun_command"].replace(sys.executable, "python")
        for r in e["results"]:
            if "diff" in r and r["status"] != "survived":
                r["mutation"] = " / ".join(x[1:].strip() for x in r.pop("diff").splitlines()
                                           if x[:1] in "+-" and not x.startswith(("+++", "---")))
            r.pop("rerun_command", None)


def write_reports(report, equivalents=None):
    if equivalents is not None:  # every module's reasons and summary with the current equivalents.toml
        for e in report["modules"].values():
            attach_reasons(e, equivalents)
            summarise(e)
    _compact(report)
    tmp = REPORT_JSON.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(report, indent=0) + "\n")
    tmp.replace(REPORT_JSON)
    REPORT_MD.write_text(markdown(report))


def pct(x):
    return "-" if x is None else f"{100 * x:.1f} %"


def markdown(report):
    L = ["# Mutation report (cosmic-ray " + report.get("tool_version", "?") + ")", "",
         "Written by `benchmarks/mutation/run_mutation.py` (see README.md there). Score = (killed + timeout) /",
         "(killed + timeout + survived); incompetent mutants (the mutation cannot run, e.g. a bit operator on",
         "floats) are left out. `score now`: after the new tests/test_mutants_*.py, equivalent mutants left out",
         "of the denominator. A sample is a seeded random prefix of the module's mutants; its interval is Wilson's 95 %.",
         "file:line refer to the commit each module was run at (given per module); the first tranche (2026-12-17, before",
         "the commit was recorded) ran before main deduplicated formulas into the kernels (e.g. kernels.friction's",
         "regularised_sign, stribeck, contact_pressure, sliding_speed), so its line numbers may not match the current files.",
         "For speed each module's mutants run only against the test files of the default suite that cover it (its test",
         "command below, from modules.toml, plus tests/test_mutants_<module>.py), so the score is a lower bound for the",
         "default suite; the kernel modules (JIT off) run with NUMBA_DISABLE_JIT=1, i.e. as Python (README: JIT setting).",
         "",
         "| module | JIT | mutants | run | killed | timeout | survived | incompetent | score | survivors killed since | "
         "equivalent | accepted | open | score now | 95 % (now, sample) | run time |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, e in report["modules"].items():
        s = e["summary"]
        ci = "-" if not s["wilson95_now"] else f"{100 * s['wilson95_now'][0]:.1f}-{100 * s['wilson95_now'][1]:.1f} %"
        L.append(f"| {name} | {'on' if e['jit'] else 'off'} | {s['enumerated']} | {s['run']}{' (sample)' if s['sample'] else ''} "
                 f"| {s['killed']} | {s['timeout']} | {s['survived']} | {s['incompetent']} | {pct(s['score'])} "
                 f"| {s['killed_by_new_tests']} | {s['equivalent']} | {s['accepted']} | {s['open']} "
                 f"| {pct(s['score_now'])} | {ci} | {s['seconds'] / 60:.1f} min |")
    tot = {k: sum(e["summary"][k] for e in report["modules"].values())
           for k in ("run", "killed", "timeout", "survived", "incompetent", "killed_by_new_tests", "equivalent",
                     "accepted", "open", "seconds")}
    det = tot["killed"] + tot["timeout"]
    n = det + tot["survived"]
    now_n = n - tot["equivalent"]
    L.append(f"| all | | | {tot['run']} | {tot['killed']} | {tot['timeout']} | {tot['survived']} | {tot['incompetent']} "
             f"| {pct(det / n if n else None)} | {tot['killed_by_new_tests']} | {tot['equivalent']} | {tot['accepted']} "
             f"| {tot['open']} | {pct((det + tot['killed_by_new_tests']) / now_n if now_n else None)} "
             f"| | {tot['seconds'] / 60:.1f} min |")
    L += ["", f"Survivors: {tot['survived']} = {tot['killed_by_new_tests']} killed by a test added (or added to the "
          f"module's tests) since the first pass + {tot['equivalent']} equivalent (left out of the score) + "
          f"{tot['accepted']} accepted (kept in the score as survivors) + {tot['open']} open.", ""]
    for name, e in report["modules"].items():
        s = e["summary"]
        L += [f"## {name}", "", f"- file: `{e['path']}`" + (", lines " + ", ".join(f"{a}-{b}" for a, b in line_ranges(e["lines"])) if e.get("lines") else ""),
              f"- test command: `{e['command']}`", f"- baseline (unmutated) run: {e['baseline_s']:.1f} s; "
              f"mean per mutant {s['mean_seconds']} s; sample seed {e['seed']}; run on {e['date']}"
              + (f" at commit {e['commit'][:10]}" if e.get("commit") else
                 " (commit not recorded: line numbers refer to the tree of that date, which may differ from the current one)")]
        if e.get("rerun_command"):
            L += [f"- survivors rerun on {e['rerun_date']} at commit {(e.get('rerun_commit') or '?')[:10]} with "
                  f"`{e['rerun_command']}`"]
        L += [""]
        surv = [r for r in e["results"] if r["status"] == "survived"]
        if surv:
            L += ["| where | operator | mutation | reason |", "|---|---|---|---|"]
            for r in surv:
                diff = " / ".join(x[1:].strip() for x in r["diff"].splitlines()
                                  if x[:1] in "+-" and not x.startswith(("+++", "---")))
                diff = diff.replace("|", "\\|")
                L.append(f"| {r['path']}:{r['line']} | {r['operator'].replace('core/', '')} | `{diff}` | {r['reason']} |")
            L.append("")
    return "\n".join(L) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--modules", nargs="+", help="names in modules.toml (default: all)")
    ap.add_argument("--sample", type=int, help="run at most this many mutants per module (seeded random sample)")
    ap.add_argument("--seed", type=int, default=18)
    ap.add_argument("--budget-min", type=float, help="stop a module after this many minutes (between mutants)")
    ap.add_argument("--rerun-survivors", action="store_true", help="re-run the report's survivors with the current tests")
    ap.add_argument("--open-only", action="store_true",
                    help="with --rerun-survivors: only those neither killed by a rerun nor classified")
    ap.add_argument("--resume", action="store_true",
                    help="continue a module's first pass (same seed, file unchanged since its commit): run the next "
                         "mutants of the same seeded order, up to --sample in all")
    ap.add_argument("--list", action="store_true", help="only count the mutants")
    ap.add_argument("--report-only", action="store_true", help="rewrite report.md from report.json and equivalents.toml")
    args = ap.parse_args(argv)

    import cosmic_ray  # noqa: F401  (fail early if the tool is missing)
    from importlib.metadata import version

    os.chdir(ROOT)
    modules = load_modules()
    names = args.modules or list(modules)
    for n in names:
        if n not in modules:
            sys.exit(f"unknown module {n!r}; known: {', '.join(modules)}")
    report = json.loads(REPORT_JSON.read_text()) if REPORT_JSON.exists() else {"modules": {}}
    report["tool"] = "cosmic-ray"
    report["tool_version"] = version("cosmic-ray")
    equivalents = load_equivalents()
    for gone in [k for k in report["modules"] if k not in modules]:  # renamed or removed from modules.toml
        print(f"dropping {gone!r} from the report: not in modules.toml", flush=True)
        del report["modules"][gone]

    if args.report_only:
        write_reports(report, equivalents)
        return 0

    workdir = Path(tempfile.mkdtemp(prefix="rb-mutation-"))
    for name in names:
        spec = modules[name]
        if not git_clean(spec["path"]):
            sys.exit(f"{spec['path']} has uncommitted changes; mutation testing needs the committed file")
        set_jit(spec)
        if args.rerun_survivors:
            entry = report["modules"][name]
            command = test_command(name, spec, new_first=True)
            base = baseline(command)
            entry["rerun_command"] = command
            entry["rerun_date"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
            entry["rerun_commit"] = git_head()
            for r in entry["results"]:
                if r["status"] != "survived":
                    continue
                if args.open_only and (r.get("rerun_status") in ("killed", "timeout")
                                       or r.get("reason", "").startswith(("equivalent", "survives"))):
                    continue
                rr = run_one(r, command, max(20.0, 3 * base))
                r["rerun_status"], r["rerun_killed_by"], r["rerun_command"] = rr["status"], rr["killed_by"], command
                print(f"[{name}] rerun {mutant_key(r)}: {rr['status']} {rr['killed_by'] or ''}", flush=True)
                assert git_clean(spec["path"])
        else:
            mutants = enumerate_mutants(name, spec, workdir)
            if args.list:
                print(f"{name}: {len(mutants)} mutants")
                continue
            command = test_command(name, spec)
            prev = report["modules"].get(name) if args.resume else None
            if prev is not None:
                unchanged = subprocess.run(["git", "diff", "--quiet", prev["commit"], "--", spec["path"]],
                                           cwd=ROOT).returncode == 0
                if not unchanged or prev["seed"] != args.seed or prev["command"] != command.replace(sys.executable, "python"):
                    sys.exit(f"--resume {name}: the file, the seed or the test command changed since the first pass")
            random.Random(args.seed).shuffle(mutants)
            base = baseline(command)
            timeout = max(20.0, 3 * base)
            print(f"[{name}] {len(mutants)} mutants; baseline {base:.1f} s; timeout {timeout:.0f} s", flush=True)
            entry = prev or {"path": spec["path"], "lines": spec.get("lines"), "jit": spec.get("jit", True),
                             "command": command, "baseline_s": round(base, 2), "seed": args.seed,
                             "enumerated": len(mutants), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                             "commit": git_head(),
                             "results": []}
            done = {mutant_key(r) for r in entry["results"]}
            if prev is not None:
                entry["resumed"] = entry.get("resumed", []) + [time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())]
            t_start = time.perf_counter()
            for i, m in enumerate(mutants[: args.sample or None]):
                if mutant_key(m) in done:
                    continue
                if args.budget_min and time.perf_counter() - t_start > 60 * args.budget_min:
                    print(f"[{name}] time budget reached after {i} mutants", flush=True)
                    break
                r = run_one(m, command, timeout)
                entry["results"].append(r)
                print(f"[{name}] {i + 1} {r['status']:<11} {r['seconds']:5.1f} s  {mutant_key(r)}", flush=True)
                if not git_clean(spec["path"]):
                    sys.exit(f"{spec['path']} was left mutated; restore it with git checkout")
            report["modules"][name] = entry
        write_reports(report, equivalents)
    return 0


if __name__ == "__main__":
    sys.exit(main())
