"""The plausible-space study (:mod:`rotorbearing.stability.plausible`, ``rotorbearing run plausible-space``).

References (none is the code under test):

* Log-uniform mapping: the mid-point of [a, b] is the geometric mean sqrt(a b).
* The friction-law blend: at weight 0 the Table 1 fit (``best_law``), at 1 the stave-level
  calibration's polymer law (docs/calibration.md: mu0 0.802, mu1 0.011, a 1.404 s/m).
* SALib's Saltelli layout without second order: blocks of D + 2 rows A, AB_1 ... AB_D, B, where
  AB_i is A with column i taken from B (Saltelli 2010); the base rows must be A and B.
* The sensitivity pipeline on a synthetic model whose indicator depends on one parameter only,
  ``1[u_beta > 1/2]``: Sobol S1 = ST = 1 for it and 0 for every other (closed form: the whole
  variance is that of one input), fraction 1/2, region of that parameter [0.5, 1] of its range.
* One real point against :func:`rotorbearing.stability.maps.stability_map` (itself validated
  against the stave-only criterion) at the same parameters.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rotorbearing.commands.run import load_scenario
from rotorbearing.friction.fit import best_law
from rotorbearing.multibody.params import MultibodyParams, load_multibody_params
from rotorbearing.presets import load_case_path
from rotorbearing.stability.plausible import (LOAD_CASES, PLAUSIBLE_SPACE, SPEEDS_RPM, evaluate_point, mask_speeds,
                                              point_params, speed_mask)

NAMES = [q.name for q in PLAUSIBLE_SPACE]


def test_unit_mapping():
    """Linear and log-uniform mapping of the unit coordinate (closed forms)."""
    q = {p.name: p for p in PLAUSIBLE_SPACE}
    k = q["liner_stiffness_n_m2"]
    assert k.value(0.5) == pytest.approx(math.sqrt(k.lo * k.hi), rel=1e-12)
    assert k.value(0.0) == pytest.approx(k.lo) and k.value(1.0) == pytest.approx(k.hi)
    z = q["stave_damping_ratio"]
    assert z.value(0.25) == pytest.approx(z.lo + 0.25 * (z.hi - z.lo), rel=1e-12)
    assert all(p.source for p in PLAUSIBLE_SPACE)


def test_point_params_and_friction_blend():
    """Values land in their records; the blend's ends are the Table 1 fit and the calibration law."""
    base = MultibodyParams()
    p = point_params(base, {"stave_damping_ratio": 0.05, "friction_local_weight": 0.0, "friction_hersey": 0.2})
    law, fit = p.friction_law, best_law()
    assert p.stave.damping_ratio == 0.05
    assert (law.mu0, law.mu1, law.a_s_m, law.b_s_m, law.hersey) == pytest.approx((fit.mu0, fit.mu1, fit.a, fit.b, 0))
    law1 = point_params(base, {"friction_local_weight": 1.0, "friction_hersey": 0.7}).friction_law
    assert (law1.mu0, law1.mu1, law1.a_s_m, law1.b_s_m) == pytest.approx((0.802, 0.011, 1.404, 0.0))
    assert law1.hersey
    assert mask_speeds(speed_mask([True, False, True])) == [SPEEDS_RPM[0], SPEEDS_RPM[2]]


def test_base_rows_are_salib_a_and_b():
    """Rows picked as A and B: every AB_i row equals A but for column i, which is B's (module docstring)."""
    from SALib.sample import sobol

    from rotorbearing.studies.plausible_space import base_rows, problem

    X = sobol.sample(problem(), 8, calc_second_order=False, seed=3)
    d = len(NAMES)
    rows = base_rows(len(X), d)
    assert rows.size == 16
    for b in range(8):
        A, B = X[b * (d + 2)], X[b * (d + 2) + d + 1]
        for i in range(d):
            ab = X[b * (d + 2) + 1 + i]
            expect = A.copy()
            expect[i] = B[i]
            np.testing.assert_array_equal(ab, expect)


def fake_chunk(record, case_dir=None):
    """Synthetic model: the 0.2 MPa set is {141} (a strict subset of all speeds) iff u_beta > 1/2."""
    j = record["names"].index("stave_stiffness_pressure_exponent")
    full, top = speed_mask([True] * 7), speed_mask([False] * 6 + [True])
    res = {lc: {"stave_onset_rpm": [], "stave_mask": [], "any_mask": [], "converged": []} for lc in LOAD_CASES}
    for row in record["rows"]:
        comp = row[j] > 0.5
        for lc in LOAD_CASES:
            m = top if (comp and lc == "0.2mpa") else full
            res[lc]["stave_onset_rpm"].append(141.0 if m == full else 100.0)
            res[lc]["stave_mask"].append(m)
            res[lc]["any_mask"].append(m)
            res[lc]["converged"].append(True)
    return {"results": res, "n_points": len(record["rows"]), "cpu_s": 0.0}


def test_study_pipeline_on_a_synthetic_model(tmp_path, monkeypatch):
    """summary.json keys, Sobol indices and the fraction of a one-parameter indicator (closed form)."""
    import rotorbearing.stability.plausible as plausible

    monkeypatch.setattr(plausible, "evaluate_chunk", fake_chunk)
    mod = load_scenario("plausible-space")
    assert mod.main(["--quick", "--out", str(tmp_path), "--executor", "serial", "--no-progress"]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    assert {"fraction_compressing", "sobol", "region", "confirmations", "morris", "space", "timing"} <= set(s)
    fc = s["fraction_compressing"]
    assert fc["n"] == 32 and abs(fc["value"] - 0.5) <= 0.13  # 32 scrambled Sobol points of a half-space
    assert fc["ci95"][0] < fc["value"] < fc["ci95"][1]
    sob = s["sobol"]["compresses"]
    assert sob["stave_stiffness_pressure_exponent"]["ST"] == pytest.approx(1.0, abs=0.2)
    assert max(v["ST"] for k, v in sob.items() if k != "stave_stiffness_pressure_exponent") < 0.05
    reg = s["region"]["parameters"]["stave_stiffness_pressure_exponent"]
    assert reg["range"][0] >= 0.5 and reg["range"][1] <= 1.0
    assert len(s["confirmations"]) == 5 and all(c["status"] == "not run" and c["compresses"]
                                                for c in s["confirmations"])
    assert "fraction_compressing" in (tmp_path / "report.md").read_text()
    assert (tmp_path / "figures" / "sobol.png").stat().st_size > 10_000


@pytest.mark.validation
def test_one_real_point_matches_the_map():
    """evaluate_point's stave onset and set equal the stability map's at the same parameters."""
    from rotorbearing.stability.maps import stability_map

    values = {q.name: q.value(0.5) for q in PLAUSIBLE_SPACE}
    bases = {lc: load_multibody_params(load_case_path(lc), base=MultibodyParams()) for lc in LOAD_CASES}
    res = evaluate_point(bases, values)
    for lc in LOAD_CASES:
        p = point_params(bases[lc], values)
        m = stability_map(p, SPEEDS_RPM, "stave.damping_ratio", [p.stave.damping_ratio], load_case=lc)
        assert res[lc]["stave_mask"] == speed_mask(m.stave_unstable[0])
        onset = m.onset_speed_rpm()[0]
        assert res[lc]["stave_onset_rpm"] == pytest.approx(SPEEDS_RPM[0] if np.isnan(onset) else onset, rel=1e-9)
        assert res[lc]["converged"]


def test_chunk_case_equals_point():
    """The engine's chunk case returns evaluate_point's verdicts row by row (same basis settings)."""
    from rotorbearing.stability.assembly import AssemblySettings
    from rotorbearing.stability.plausible import evaluate_chunk

    row = [0.5] * len(NAMES)
    rec = {"case_id": "c", "names": NAMES, "rows": [row], "speeds_rpm": list(SPEEDS_RPM),
           "load_cases": list(LOAD_CASES), "n_elements": 40, "n_modes": 12}
    out = evaluate_chunk(rec)
    bases = {lc: load_multibody_params(load_case_path(lc), base=MultibodyParams()) for lc in LOAD_CASES}
    ref = evaluate_point(bases, {q.name: q.value(0.5) for q in PLAUSIBLE_SPACE}, SPEEDS_RPM,
                         AssemblySettings(n_elements=40, n_modes=12))
    assert out["n_points"] == 1 and out["cpu_s"] > 0.0
    for lc in LOAD_CASES:
        assert out["results"][lc]["stave_mask"] == [ref[lc]["stave_mask"]]
        assert out["results"][lc]["stave_onset_rpm"] == [ref[lc]["stave_onset_rpm"]]


def test_region_is_described_on_independent_points():
    """``region`` counts each Sobol block once (SALib's layout, module docstring: an AB_i row is its block's
    A row with one column from B, a near-duplicate). Hand-built outputs over 4 blocks: (1) only block 0
    compresses, in its A row and every AB_i row (as a one-parameter indicator would): the region rests
    on that A row alone, 1 point, not d + 1; (2) nothing compresses and block 0 holds the d + 2 largest
    onset margins: the region's points are one per block (4), the confirmations' rows."""
    from rotorbearing.stability.plausible import OUTPUTS, base_rows

    mod = load_scenario("plausible-space")
    d = len(PLAUSIBLE_SPACE)
    n = 4 * (d + 2)
    X = np.random.default_rng(3).uniform(size=(n, d))
    Y = np.zeros((n, len(OUTPUTS)))
    c = OUTPUTS.index("compresses")
    Y[: d + 1, c] = 1.0  # block 0: A and every AB_i compress, its B row not
    region, _ = mod.region_and_confirmations(X, Y)
    assert region["n_points"] == 1 and region["basis"].startswith("compressing base points")
    a_row = {q.name: q.value(float(X[0, j])) for j, q in enumerate(PLAUSIBLE_SPACE)}
    for name, r in region["parameters"].items():
        assert r["range"] == pytest.approx([a_row[name], a_row[name]], rel=1e-12)
    assert list(base_rows(n, d)[:2]) == [0, d + 1]

    Y[:, c] = 0.0
    Y[:, 0] = -np.arange(n, dtype=float)  # margin onset_zero - onset_loaded: largest in block 0's rows
    region, conf = mod.region_and_confirmations(X, Y)
    assert region["n_points"] == 4
    assert sorted(x["sobol_block"] for x in conf) == [0, 1, 2, 3]
