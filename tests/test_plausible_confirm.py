"""Time-domain confirmations of the plausible-space study (``rotorbearing run plausible-space --confirm``).

References (none is the code under test):

* The point selection on a hand-made output array: the expected rows are read off the array
  (largest zero-load minus 0.2 MPa onset first, one row per block of d + 2 rows, ties in row
  order; only compressing rows when there are any).
* The override mapping: every value of a point must reach the field its ``path`` names in the
  parameters of the case the campaign runs (:func:`rotorbearing.campaign.load_comparison.record_spec`,
  what ``load_comparison_case`` runs), the friction blend being ``(1 - w) fit + w local`` of the
  Table 1 fit (``best_law``) and the calibration's local law (mu0 0.802, mu1 0.011, a 1.404 s/m, b 0;
  docs/calibration.md); the preset's windows and ensemble size are those of models/presets/default.toml
  (read here with tomllib).
* The set rules: truth tables of the definitions (a detected set follows the linear set when a
  resolution of its undecided speeds gives it).
* The quick stage end to end on a one-block synthetic points.npz (8 quick realizations, about 15 s):
  the detection probabilities recounted from the case files, their Wilson interval from its closed
  form (Wilson 1927), the point's values read back from the case files' stored specs, and the study's
  other summary entries unchanged.
"""

from __future__ import annotations

import json
import math
import tomllib

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.stability.plausible import LOAD_CASES, LOCAL_LAW_POLYMER, PLAUSIBLE_SPACE, speed_mask
from rotorbearing.studies.plausible_confirm import confirmation_records, point_values, range_follows, set_follows
from rotorbearing.studies.plausible_space import OUTPUTS, confirmation_rows

D = len(PLAUSIBLE_SPACE)


def _outputs(margins, compresses=()):
    """Output rows with zero-load onset 100 + margin and 0.2 MPa onset 100 [rpm]."""
    Y = np.zeros((len(margins), len(OUTPUTS)))
    Y[:, 0] = 100.0 + np.asarray(margins, dtype=float)
    Y[:, 1] = 100.0
    Y[list(compresses), OUTPUTS.index("compresses")] = 1.0
    return Y


MARGINS = [5, 9, 1, 0,  8, 2, 0, 0,  7, 7, 0, 0,  0, 0, 0, 6]  # four blocks of d + 2 = 4 rows (d = 2)


def test_confirmation_rows_one_per_block():
    """Best margins 9 (row 1), 8 (4), 7 (8; 9 ties in the same block), 6 (15); row 0's 5 is block 0's again."""
    Y = _outputs(MARGINS)
    assert confirmation_rows(Y, 2, 3).tolist() == [1, 4, 8]
    assert confirmation_rows(Y, 2, 5).tolist() == [1, 4, 8, 15]  # four blocks only
    assert confirmation_rows(Y, 2, 1).tolist() == [1]


def test_confirmation_rows_inside_the_compressing_set():
    """Compressing rows 0, 9, 13 (margins 5, 7, 0): 9, then 0, then 13, whatever the others' margins."""
    Y = _outputs(MARGINS, compresses=(0, 9, 13))
    assert confirmation_rows(Y, 2, 5).tolist() == [9, 0, 13]
    Y2 = _outputs(MARGINS, compresses=(8, 9))  # one block: one row
    assert confirmation_rows(Y2, 2, 5).tolist() == [8]


def test_confirmation_rows_bad_input():
    """n < 1 and a wrong number of output columns are refused, naming the argument."""
    with pytest.raises(ParameterError, match="n \\(confirmation points\\) = 0"):
        confirmation_rows(_outputs(MARGINS), 2, 0)
    with pytest.raises(ParameterError, match="Y must have shape"):
        confirmation_rows(np.zeros((8, 3)), 2, 2)


def test_set_and_range_rules():
    """Truth tables of the definitions (module docstring)."""
    assert set_follows([22, 27], [22, 27], [22, 27]) == "yes"
    assert set_follows([22], [22, 27], [22, 27]) == "undecided"
    assert set_follows([22], [22, 27], [22]) == "undecided"
    assert set_follows([22, 27], [22, 27], [22]) == "no"
    assert set_follows([], [], [22]) == "no"
    assert set_follows([], [], []) == "yes"
    assert range_follows("no", False) == "yes" and range_follows("yes", True) == "yes"
    assert range_follows("yes", False) == "no" and range_follows("no", True) == "no"
    assert range_follows("undecided", False) == "undecided" and range_follows(None, True) == "not judged"


def test_point_values_reach_the_case_params():
    """Each value of a point lands in the field its path names, in every record's case parameters."""
    from rotorbearing.campaign.load_comparison import record_spec
    from rotorbearing.friction.fit import best_law
    from rotorbearing.presets import preset_path

    u = np.random.default_rng(7).random(D)
    u[[q.name for q in PLAUSIBLE_SPACE].index("friction_local_weight")] = 0.25
    u[[q.name for q in PLAUSIBLE_SPACE].index("friction_hersey")] = 0.8
    values = point_values(u)
    recs = confirmation_records(42, u, "default", (33.0, 87.0))
    preset = tomllib.loads(preset_path("default").read_text())
    n_real = preset["ensemble"]["realizations"]
    assert len(recs) == len(LOAD_CASES) * 2 * n_real
    assert len({r["case_id"] for r in recs}) == len(recs) and all(r["case_id"].startswith("row42_") for r in recs)
    fit = best_law()
    blend = [0.75 * a + 0.25 * b for a, b in zip((fit.mu0, fit.mu1, fit.a, fit.b), LOCAL_LAW_POLYMER)]
    for r in recs:
        p = record_spec(r).params
        assert p.load_case.name == r["load_case"] and p.operating.speed_rpm == r["speed_rpm"]
        assert p.operating.record_s == preset["params"]["operating"]["record_s"]
        for q in PLAUSIBLE_SPACE:
            if q.path != "friction":
                section, field = q.path.split(".")
                assert getattr(getattr(p, section), field) == pytest.approx(values[q.name], rel=1e-15), q.name
        law = p.friction_law
        assert (law.mu0, law.mu1, law.a_s_m, law.b_s_m) == pytest.approx(blend, rel=1e-12)
        assert law.hersey is True


def _wilson(k, n, z=1.959963984540054):
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, c - h), min(1.0, c + h)


def _unstable_everywhere(record, case_dir=None):
    """Synthetic eigen outputs: the stave modes unstable at every speed under both loads (no compression)."""
    n = len(record["rows"])
    full = speed_mask([True] * len(record["speeds_rpm"]))
    res = {lc: {"stave_onset_rpm": [141.0] * n, "stave_mask": [full] * n, "any_mask": [full] * n,
                "converged": [True] * n} for lc in record["load_cases"]}
    return {"results": res, "n_points": n, "cpu_s": 0.0}


def _synthetic_study(tmp_path, monkeypatch):
    """A quick study folder of a synthetic model, then points.npz replaced by one Sobol block
    whose A row (all coordinates 0.5) is the closest to compressing."""
    import rotorbearing.stability.plausible as plausible
    from rotorbearing.commands.run import load_scenario

    with monkeypatch.context() as m:
        m.setattr(plausible, "evaluate_chunk", _unstable_everywhere)
        assert load_scenario("plausible-space").main(["--quick", "--out", str(tmp_path), "--executor", "serial",
                                                      "--no-progress"]) == 0
    X = np.full((D + 2, D), 0.5)
    for i in range(D):
        X[1 + i, i] = 0.9
    X[D + 1] = 0.9
    Y = np.zeros((D + 2, len(OUTPUTS)))
    Y[:, 0], Y[:, 1] = 130.0, 129.0 + np.linspace(0.5, 0.9, D + 2)
    Y[0, 1] = 126.0  # row 0: the largest margin
    np.savez_compressed(tmp_path / "points.npz", sobol_unit=X, sobol_outputs=Y, morris_unit=X, morris_outputs=Y,
                        outputs=np.array(OUTPUTS))


@pytest.mark.exudyn
def test_confirm_quick_cli(tmp_path, monkeypatch, capsys):
    """--confirm --quick on a one-block synthetic points.npz: probabilities, intervals, params from the case files."""
    from rotorbearing.cli import main as cli_main

    _synthetic_study(tmp_path, monkeypatch)
    before = json.loads((tmp_path / "summary.json").read_text())
    code = cli_main(["run", "plausible-space", "--confirm", "--quick", "--out", str(tmp_path), "--executor", "serial",
                     "--no-progress"])
    assert code in (0, 1)
    s = json.loads((tmp_path / "summary.json").read_text())
    kept = [k for k in before if k != "confirmations"]
    assert set(s) == set(before) | {"confirmation_run"} and {k: s[k] for k in kept} == {k: before[k] for k in kept}
    assert before["confirmations"][0]["status"] == "not run"
    (c,) = s["confirmations"]
    assert c["sobol_row"] == 0 and c["values"] == pytest.approx(point_values(np.full(D, 0.5)), rel=1e-15)
    # the quick preset's protocol is the run-down: one chain file per load case and realization, here of one speed
    files = sorted((tmp_path / "confirmations_quick" / "cases").glob("row0_*_rundown_r*.json"))
    assert len(files) == 8 and s["confirmation_run"]["realizations_per_case"] == 4
    assert s["confirmation_run"]["protocol"] == "rundown"
    cases = [{"summary": sub} for f in files for sub in json.loads(f.read_text())["summary"]["chain"]]
    assert len(cases) == 8
    for case in cases:  # the point's values in the parameters the case ran with
        params = case["summary"]["spec"]["params"]
        for q in PLAUSIBLE_SPACE:
            if q.path != "friction":
                section, field = q.path.split(".")
                assert params[section][field] == pytest.approx(c["values"][q.name], rel=1e-15)
    for lc in LOAD_CASES:
        (row,) = c["detected_speeds"][lc]
        mine = [x["summary"]["detected"] for x in cases if x["summary"]["load_case"] == lc]
        k = sum(bool(v) for v in mine)
        assert (row["speed_rpm"], row["successes"], row["trials"]) == (87.0, k, 4)
        assert row["probability"] == pytest.approx(k / 4, abs=1e-12)
        assert row["ci95"] == pytest.approx(_wilson(k, 4), abs=1e-9)
        lin = c["linear"][lc]["stave_unstable_rpm"]
        sure, poss = [87.0] if row["ci95"][0] > 0.5 else [], [87.0] if row["ci95"][1] >= 0.5 else []
        assert c["follows_linear"]["detected"][lc] == set_follows(sure, poss, lin)
    assert c["status"] == ("run" if code == 0 else "incomplete")
    assert "| 0 |" in (tmp_path / "report.md").read_text()
    assert "row 0:" in capsys.readouterr().out


def test_confirm_without_points_is_bad_input(tmp_path, capsys):
    """No points.npz in --out: exit 2 and a message naming the file; nothing is created."""
    from rotorbearing.cli import main as cli_main

    out = tmp_path / "empty"
    assert cli_main(["run", "plausible-space", "--confirm", "--out", str(out)]) == 2
    assert "no points.npz" in capsys.readouterr().err
    assert not out.exists()
