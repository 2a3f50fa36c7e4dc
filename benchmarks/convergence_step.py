"""Convergence study of the shaft step (partitioned staves) on an ensemble: which step may be the default?

For each case (both loads x 22, 87, 141 rpm, the default campaign window) and each shaft
step (2e-5 s reference; 1e-5 s to check the reference; 5e-5, 1e-4, 2e-4 s) the model is run three times, perturbed in the
tolerances and in the start time:

- ``base``: the default settings;
- ``tol``: stave sub-step tolerance 0.7e-3 m/s (default 1e-3) and Newton relative tolerance
  5e-7 (default 1e-6);
- ``tol2``: stave sub-step tolerance 1.4e-3 m/s and Newton relative tolerance 2e-6;
- ``start``: start-up ramp 0.048 s instead of 0.05 s (the recorded window starts 2 ms
  earlier in the motion).

Metrics of the stave under the most loaded segment: amplitude (half peak-to-peak, second half
of the window), friction-band peak and band RMS of its acceleration (1.1-1.6 kHz), dominant
frequency;
of that segment's normal force: mean, RMS of the fluctuation, dominant frequency; the mean
friction torque. For each step the ensemble mean is compared with the 2e-5 s ensemble mean,
and the 2e-5 s ensemble's own scatter (max - min over its members, relative to the mean)
is the yardstick: a step is acceptable where its deviation is within that scatter (band RMS,
normal-force RMS; for the dominant frequencies at least one FFT bin, 5 Hz; for the band peak
at least the 15 % scalloping loss of the Hann window) and within 2 % on the amplitude and
the mean forces and torque.

Run: ``python benchmarks/convergence_step.py [--workers 2] [--out benchmarks]``; writes
``convergence_step.json`` and ``convergence_step.md``.
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

STEPS_S = (2e-5, 1e-5, 5e-5, 1e-4, 2e-4)
CASES = [(lc, n) for lc in ("zero-load", "0.2mpa") for n in (22.0, 87.0, 141.0)]
MEMBERS = {
    "base": {},
    "tol": {"solver": {"stave_tol_v_m_s": 0.7e-3, "newton_rel_tol": 5e-7}},
    "tol2": {"solver": {"stave_tol_v_m_s": 1.4e-3, "newton_rel_tol": 2e-6}},
    "start": {"operating": {"ramp_s": 0.048}},
}
METRICS = ("amplitude_m", "band_peak_m_s2", "band_rms_m_s2", "stave_dominant_hz", "normal_force_mean_n",
           "normal_force_rms_n", "normal_force_dominant_hz", "friction_torque_mean_n_m")
#: metrics that must agree within 2 % (the accepted bound for amplitude and mean forces)
STRICT = ("amplitude_m", "normal_force_mean_n", "friction_torque_mean_n_m")
#: frequency metrics: read off an FFT of the 0.2 s window, so quantised to 1 / 0.2 s = 5 Hz; their
#: bound is the ensemble scatter but at least one frequency bin
FREQUENCIES = ("stave_dominant_hz", "normal_force_dominant_hz")
RECORD_S = 0.2
#: the band peak is the largest bin of a Hann-windowed spectrum: a tone between two bins reads up to
#: 1.42 dB (15 %) low (scalloping), so a frequency shift of half a bin (2.5 Hz, 0.2 % of 1.2 kHz) moves it
#: by up to 15 %; its bound is the ensemble scatter but at least that resolution. The band RMS (energy in
#: the band) has no such loss and is judged on the scatter alone.
BAND_PEAK_RESOLUTION = 1.0 - 10.0 ** (-1.42 / 20.0)


def run_one(job):
    """One run: (load case, speed, step, member) -> metrics and wall time."""
    from rotorbearing.analysis.fiv_metrics import FIVSettings, band_metrics
    from rotorbearing.analysis.spectrum import dominant_frequency
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.multibody.simulate import simulate_multibody

    lc, n, step, member = job
    over = {k: dict(v) for k, v in MEMBERS[member].items()}
    over.setdefault("solver", {})["step_s"] = step
    p = campaign_params(lc, n, "default", over)
    t0 = time.perf_counter()
    r = simulate_multibody(p)
    wall = time.perf_counter() - t0
    out = {"load_case": lc, "speed_rpm": n, "step_s": step, "member": member, "status": r.status, "wall_s": wall}
    if not r.success:
        return out
    j = int(np.argmax(r["normal_force"].mean(axis=0)))
    x = r["stave_x"][:, j]
    fn = r["normal_force"][:, j]
    bm = band_metrics(r.t, r["stave_a"][:, j], FIVSettings())
    out.update(
        amplitude_m=0.5 * float(np.ptp(x[x.size // 2:])),
        band_peak_m_s2=float(bm["band_peak"]),
        band_rms_m_s2=float(bm["band_rms"]),
        stave_dominant_hz=float(dominant_frequency(r.t, x, detrend="constant") or np.nan),
        normal_force_mean_n=float(fn.mean()),
        normal_force_rms_n=float(fn.std()),
        normal_force_dominant_hz=float(dominant_frequency(r.t, fn, detrend="constant") or np.nan),
        friction_torque_mean_n_m=float(r["friction_torque"].mean()),
        seconds_per_simulated_second=float(r.info["seconds_per_simulated_second"]),
    )
    return out


def assess(runs):
    """Per case, step and metric: ensemble mean, deviation from the 2e-5 s ensemble and its scatter."""
    rows = []
    for lc, n in CASES:
        ref = [r for r in runs if r["load_case"] == lc and r["speed_rpm"] == n and r["step_s"] == STEPS_S[0]
               and r["status"] == "success"]
        for step in STEPS_S[1:]:
            ens = [r for r in runs if r["load_case"] == lc and r["speed_rpm"] == n and r["step_s"] == step
                   and r["status"] == "success"]
            for m in METRICS:
                rv = np.array([r[m] for r in ref])
                ev = np.array([r[m] for r in ens])
                if rv.size == 0 or ev.size == 0:
                    rows.append({"load_case": lc, "speed_rpm": n, "step_s": step, "metric": m, "ok": False})
                    continue
                mean = float(np.mean(rv))
                scatter = float(np.ptp(rv) / abs(mean)) if mean else float("nan")
                dev = float((np.mean(ev) - mean) / abs(mean)) if mean else float("nan")
                bound = 0.02 if m in STRICT else scatter
                if m in FREQUENCIES:
                    bound = max(scatter, 1.0 / RECORD_S / abs(mean))
                if m == "band_peak_m_s2":
                    bound = max(scatter, BAND_PEAK_RESOLUTION)
                ok = abs(dev) <= bound
                rows.append({"load_case": lc, "speed_rpm": n, "step_s": step, "metric": m, "reference_mean": mean,
                             "reference_scatter": scatter, "deviation": dev, "bound": bound, "ok": bool(ok)})
    return rows


def markdown(rows, runs):
    lines = ["| load | rpm | step [s] | metric | 2e-5 s mean | 2e-5 s scatter | deviation | bound | within |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "deviation" not in r:
            lines.append(f"| {r['load_case']} | {r['speed_rpm']:g} | {r['step_s']:g} | {r['metric']} | - | - | - | no run |")
            continue
        lines.append(f"| {r['load_case']} | {r['speed_rpm']:g} | {r['step_s']:g} | {r['metric']} | "
                     f"{r['reference_mean']:.4g} | {100 * r['reference_scatter']:.2f} % | {100 * r['deviation']:+.2f} % | "
                     f"{100 * r['bound']:.2f} % | "
                     f"{'yes' if r['ok'] else 'NO'} |")
    lines.append("")
    lines.append("| step [s] | mean s per simulated s | runs |")
    lines.append("|---|---|---|")
    for step in STEPS_S:
        v = [r["seconds_per_simulated_second"] for r in runs if r["step_s"] == step and "seconds_per_simulated_second" in r]
        lines.append(f"| {step:g} | {np.mean(v):.2f} | {len(v)} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = ap.parse_args(argv)
    jobs = [(lc, n, s, m) for lc, n in CASES for s in STEPS_S for m in MEMBERS]
    with ProcessPoolExecutor(max_workers=args.workers) as ex:
        runs = list(ex.map(run_one, jobs))
    rows = assess(runs)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "convergence_step.json").write_text(json.dumps({"runs": runs, "assessment": rows}, indent=1))
    (args.out / "convergence_step.md").write_text(markdown(rows, runs))
    print(markdown(rows, runs))
    for step in STEPS_S[1:]:
        bad = [r for r in rows if r["step_s"] == step and not r["ok"]]
        print(f"step {step:g} s: {len(bad)} of {sum(r['step_s'] == step for r in rows)} checks outside the bound")


if __name__ == "__main__":
    main()
