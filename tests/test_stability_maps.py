"""Stability maps of the assembled linear model (:mod:`rotorbearing.stability.maps`, ``--map``).

References: the stave-only criterion ``c + N dmu/dv < 0`` (the closed-form 1-DOF onset,
validated for the whole model in tests/test_stability.py: the stave modes' growth rates within
0.02-0.55 % of ``-(c + N dmu/dv)/(2m)``), so away from the boundary (|c + N dmu/dv| > 2 % of
c) the map's stave verdict must equal it; the onset interpolation against a linear growth
``g = a (s0 - s)``, whose zero is s0 exactly.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.cli import main as cli_main
from rotorbearing.multibody.params import MultibodyParams, load_multibody_params
from rotorbearing.presets import load_case_path
from rotorbearing.stability.maps import onset_speed_rpm, stability_map, with_parameter

SPEEDS = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)


@pytest.mark.validation
@pytest.mark.parametrize("case", ["zero-load", "0.2mpa"])
def test_stave_verdict_equals_stave_only_criterion(case):
    """The stave modes are unstable exactly where some stave has c + N dmu/dv < 0 (module docstring)."""
    p = load_multibody_params(load_case_path(case), base=MultibodyParams())
    m = stability_map(p, SPEEDS, "stave.damping_ratio", [0.02, 0.1, 0.3], load_case=case)
    crit = m.data["stave_only_damping_n_s_m"]
    c = 2.0 * np.array([0.02, 0.1, 0.3])[:, None] * np.sqrt(p.stave.stiffness_n_m * p.stave.mass_kg)
    clear = np.abs(crit) > 0.02 * c
    assert clear.sum() >= 15
    np.testing.assert_array_equal(m.stave_unstable[clear], (crit < 0.0)[clear])
    assert bool(m.data["converged"].all())
    assert np.all(np.diff(m.onset_speed_rpm()) <= 0.0)  # more stave damping: onset at a lower speed


def test_onset_interpolation_linear_growth():
    """g = a (s0 - s) on a grid: the onset is s0 (closed form); censored and stable rows."""
    s = np.array(SPEEDS)
    g = np.stack([3.0 * (60.0 - s), 3.0 * (200.0 - s), -np.ones_like(s)])
    out = onset_speed_rpm(s, g, tol_1_s=0.0)
    assert out[0] == pytest.approx(60.0, rel=1e-12)
    assert out[1] == 141.0 and np.isnan(out[2])


def test_with_parameter_errors():
    p = MultibodyParams()
    assert with_parameter(p, "stave.damping_ratio", 0.05).stave.damping_ratio == 0.05
    assert with_parameter(p, "stern_bearing.n_segments", 4.0).stern_bearing.n_segments == 4
    for bad in ("stave", "stave.nope", "nope.mass_kg", "stave.lumped"):
        with pytest.raises(ParameterError, match="parameter"):
            with_parameter(p, bad, 1.0)
    with pytest.raises(ParameterError, match="stave.damping_ratio"):
        with_parameter(p, "stave.damping_ratio", -1.0)


def test_cli_map(tmp_path, capsys):
    """``rotorbearing stability --map``: JSON with the map, the figure; bad input exits 2."""
    rc = cli_main(["stability", "--map", "stave.damping_ratio", "--values", "0.02", "0.3", "--speeds", "22", "141",
                   "--load-case", "zero-load", "--json", "--out", str(tmp_path)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    m = out["maps"][0]
    assert m["parameter"] == "stave.damping_ratio" and m["speeds_rpm"] == [22.0, 141.0]
    assert m["data"]["stave_growth_1_s"][0][0] > 1000.0  # default stave at 22 rpm: about 5750 1/s
    assert (tmp_path / "stability_map.json").is_file() and (tmp_path / "stability_map.png").stat().st_size > 10_000
    assert cli_main(["stability", "--map", "stave.nope", "--values", "1", "--speeds", "22"]) == 2
    assert cli_main(["stability", "--map", "stave.damping_ratio", "--speeds", "22"]) == 2
