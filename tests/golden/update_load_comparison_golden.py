"""Write tests/golden/load_comparison_verdicts.json from a load-comparison run's summary.json (by hand, on purpose).

Run after a rerun of the default campaign (`rotorbearing run load-comparison`) whose verdicts changed for a stated reason:
``python tests/golden/update_load_comparison_golden.py results/load_comparison/summary.json "why"``.
The file holds what the model computed (a golden regression file, not a validation reference).
"""

import json
import sys
from pathlib import Path

GOLDEN = Path(__file__).resolve().parent / "load_comparison_verdicts.json"


def golden_from_summary(summary: dict, why: str) -> dict:
    """The golden file's content from a summary.json of the ensemble campaign."""
    cases, real = summary["cases"], summary["realization_cases"]

    def per_load(key):
        out = {}
        for c in cases.values():
            out.setdefault(c["load_case"], {})[f"{c['speed_rpm']:g}"] = c[key]["successes"]
        return out

    r0 = real["0.2mpa_87rpm_r0"]
    v = summary["versions"]
    return {
        "label": "GOLDEN REGRESSION FILE (STYLE.md habit 8: a separate, labelled category; not a validation "
                 "reference). These numbers are what the model computed, not what the paper or a closed form says.",
        "source": f"results/load_comparison/summary.json written by the default campaign `rotorbearing run "
                  f"load-comparison` (preset {summary['preset']}: 14 cases x {summary['ensemble']['realizations']} "
                  f"seeded realizations, base seed {summary['ensemble']['base_seed']}); {why}; versions: "
                  + ", ".join(f"{k} {val}" for k, val in v.items()),
        "what_it_protects": "The main result against unexplained change: per case the number of realizations "
                            "detected (the rig's detection rule on the measured record) and with stave-level FIV "
                            "(the constant-friction presence rule), and the range verdicts yes/no/undecided of "
                            "both rules. A rerun that changes one fails tests/test_golden_load_comparison.py until "
                            "this file is regenerated on purpose (tests/golden/update_load_comparison_golden.py), "
                            "with the reason in the commit. One realization (0.2mpa, 87 rpm, r0) is recomputed by "
                            "the test; the others are compared as committed.",
        "tolerances": "counts and verdicts exactly; prominences to 0.01 dB as committed (same machine: bit-identical "
                      "reruns). On another machine window statistics of the chaotic stick-slip differ by up to 6 % "
                      "(results/README.md), so single realizations near the 10 dB margin may flip there; the "
                      "recomputed realization is far from both thresholds.",
        "realizations": summary["ensemble"]["realizations"],
        "detected_successes": per_load("detection_probability"),
        "fiv_present_successes": per_load("fiv_present_probability"),
        "range_verdict": {k: (None if rv is None else rv["verdict"]) for k, rv in summary["range_verdict"].items()},
        "detection_prominence_db": {cid: round(c["detection_prominence_db"], 2) for cid, c in real.items()},
        "detection_margin_db": 10.0,
        "presence_rule": "band peak >= 10 x the constant-friction reference and >= 1 m/s^2",
        "recomputed_case": {"case_id": "0.2mpa_87rpm_r0", "load_case": "0.2mpa", "speed_rpm": 87.0,
                            "fiv_present": r0["fiv_present"], "detected": r0["detected"],
                            "static_stern_bearing_force_n": round(r0["static_stern_bearing_force_n"], 3),
                            "normal_force_mean_n": round(r0["normal_force_total"]["mean_n"], 1)},
    }


if __name__ == "__main__":
    data = golden_from_summary(json.loads(Path(sys.argv[1]).read_text()), sys.argv[2])
    GOLDEN.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {GOLDEN}")
