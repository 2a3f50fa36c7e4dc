"""``rotorbearing reduced``: the command-line front end of the reduced model (paper eq 10).

Expected values come from:

* the closed form of the constant-coefficient ODE of Fig 6 (y_j = 1):
  ``x'' + q_s x' + x = x*`` with ``x* = C0 + q_s v``; for ``u = x - x*`` the roots are
  ``sigma +- i w_d``, ``sigma = -q_s / 2``, ``w_d = sqrt(1 - q_s^2 / 4)``, and
  ``u(t) = exp(sigma t) [u0 cos(w_d t) + B sin(w_d t)]``, ``B = (v0 - sigma u0) / w_d``,
  ``u'(t) = exp(sigma t) [(sigma u0 + w_d B) cos(w_d t) + (sigma B - w_d u0) sin(w_d t)]``;
  the reference integrator (DOP853, rtol 1e-10) reproduces it to ~1e-9 over 100 s, so 1e-6 is safe;
* Liouville's formula: ``det Phi(T) = exp(-int_0^T q_s A sin(w t) dt) = 1`` for the zero-mean sine,
  so a complex pair of multipliers has ``|mu| = 1`` (monodromy at rtol 1e-11: 1e-8 is safe);
* the unperturbed rotation: with ``q_s = 0`` the multipliers are ``exp(+-i 2 pi / w)``, i.e. rotation
  number ``1/w = 0.1`` for w = 10 rad/s; the damping modulation shifts it by O(q_s^2) ~ 1e-10;
* ``2 pi`` for the Hz conversion.
"""

from __future__ import annotations

import json
import math

import pytest

from rotorbearing.cli import main

Q_S = -0.000722545
C0 = 0.409
V = 0.83
JSON_KEYS = ("state_end", "state_end_ode45", "ode45_vs_reference", "floquet_multipliers", "floquet_moduli",
             "regime", "regime_period", "regime_evidence", "omega_rad_s", "omega_unit_input", "inputs")


def _run_json(capsys, *args):
    rc = main(["reduced", "--json", *args])
    out = capsys.readouterr().out
    assert rc == 0
    return json.loads(out)


def test_json_has_the_keys_and_default_is_fig7(capsys):
    """--json parses and has every documented key; the defaults are the paper's Fig 7 (A = 1, w = 10 rad/s).

    The ode45-vs-reference end error over 20 s is the rtol 1e-3 phase drift: between 1e-5 and 5 %.
    """
    d = _run_json(capsys, "--t-end", "20")
    for key in JSON_KEYS:
        assert key in d, key
    assert d["omega_unit_input"] == "rad/s"
    assert d["omega_rad_s"] == pytest.approx(10.0, abs=1e-15)
    assert d["inputs"]["amplitude"] == pytest.approx(1.0, abs=0)
    assert d["inputs"]["x0"] == pytest.approx([0.1, 0.1], abs=0)
    assert d["inputs"]["t_end_s"] == pytest.approx(20.0, abs=0)
    assert len(d["state_end"]) == 2 and len(d["floquet_multipliers"]) == 2
    assert 1e-5 < d["ode45_vs_reference"]["rel_error_end"] < 0.05
    assert d["regime"] == "periodic"  # Fig 7: Floquet moduli 1, rotation number 1/10 (was: either of two regimes)


def test_constant_normal_matches_closed_form(capsys):
    """--constant-normal: state_end at t = 100 s equals the closed form (module docstring) within 1e-6.

    Also: x* = C0 + q_s v (0.408400288), growth rate -q_s/2 (3.6127e-4 1/s), no Floquet multipliers
    (not periodic), and the regime is the classifier's 'divergent' (the oscillation grows).
    """
    t_end_s = 100.0
    d = _run_json(capsys, "--constant-normal", "--t-end", str(t_end_s))
    x_star = C0 + Q_S * V
    sigma = -Q_S / 2.0
    wd = math.sqrt(1.0 - Q_S**2 / 4.0)
    u0, v0 = 0.1 - x_star, 0.1
    b = (v0 - sigma * u0) / wd
    e = math.exp(sigma * t_end_s)
    c, s = math.cos(wd * t_end_s), math.sin(wd * t_end_s)
    x = x_star + e * (u0 * c + b * s)
    xd = e * ((sigma * u0 + wd * b) * c + (sigma * b - wd * u0) * s)
    assert d["state_end"][0] == pytest.approx(x, abs=1e-6)
    assert d["state_end"][1] == pytest.approx(xd, abs=1e-6)
    assert d["equilibrium_x"] == pytest.approx(x_star, abs=1e-12)
    assert d["growth_rate_1_s"] == pytest.approx(sigma, rel=1e-9)
    assert d["floquet_multipliers"] is None
    assert d["omega_rad_s"] is None
    assert d["regime"] == "divergent"


def test_floquet_moduli_unit_for_zero_mean_damping(capsys):
    """A = 1, w = 10 rad/s: |mu| = 1 within 1e-8 (Liouville, zero-mean damping); rotation number 0.1 within 1e-8."""
    d = _run_json(capsys, "--amplitude", "1", "--omega", "10", "--t-end", "10")
    for m in d["floquet_moduli"]:
        assert m == pytest.approx(1.0, abs=1e-8)
    mu = [complex(*z) for z in d["floquet_multipliers"]]
    assert abs(mu[0] * mu[1] - 1.0) < 1e-8
    assert d["rotation_number"] == pytest.approx(0.1, abs=1e-8)
    assert abs(d["lyapunov_1_s"]) < 1e-8


def test_omega_in_hz_is_converted(capsys):
    """--omega 10 --omega-unit Hz runs w = 2 pi 10 rad/s and says so (T = 0.1 s)."""
    d = _run_json(capsys, "--omega", "10", "--omega-unit", "Hz", "--t-end", "3")
    assert d["omega_unit_input"] == "Hz"
    assert d["omega_rad_s"] == pytest.approx(2 * math.pi * 10.0, rel=1e-15)
    assert d["inputs"]["period_s"] == pytest.approx(0.1, rel=1e-12)


@pytest.mark.parametrize(
    "args, option, value",
    [
        (["--t-end", "-1"], "--t-end", "-1"),
        (["--speed", "0"], "--speed", "0"),
        (["--amplitude", "nan"], "--amplitude", "nan"),
        (["--omega", "inf"], "--omega", "inf"),
        (["--x0", "0.1", "nan"], "--x0", "nan"),
    ],
)
def test_bad_values_exit_2_naming_the_option(capsys, args, option, value):
    """Out-of-range or non-finite values: exit code 2, message with the option, the value and the range."""
    rc = main(["reduced", *args])
    err = capsys.readouterr().err
    assert rc == 2
    assert option in err and value in err and "allowed range" in err


def test_constant_normal_excludes_amplitude(capsys):
    """--constant-normal with --amplitude is contradictory: exit 2 naming both options."""
    rc = main(["reduced", "--constant-normal", "--amplitude", "2"])
    err = capsys.readouterr().err
    assert rc == 2
    assert "--constant-normal" in err and "--amplitude" in err


def test_type_error_exits_2(capsys):
    """argparse rejects --amplitude abc with SystemExit(2) and names the option."""
    with pytest.raises(SystemExit) as exc:
        main(["reduced", "--amplitude", "abc"])
    assert exc.value.code == 2
    assert "--amplitude" in capsys.readouterr().err


def test_out_writes_figures_and_case_json(tmp_path, capsys):
    """--out writes time/phase/poincare/spectrum PNGs (1 kB < size < 300 kB) and case.json equal to --json."""
    out = tmp_path / "case"
    d = _run_json(capsys, "--t-end", "10", "--out", str(out))
    for kind in ("time", "phase", "poincare", "spectrum"):
        p = out / f"{kind}.png"
        assert p.exists(), p
        assert 1_000 < p.stat().st_size < 300_000
    saved = json.loads((out / "case.json").read_text())
    assert saved["state_end"] == pytest.approx(d["state_end"], abs=0)
    assert "versions" in saved


def test_text_output_names_the_unit(capsys):
    """The text summary states the unit of w and its rad/s value (Hz input: 2 pi 5 = 31.4159 rad/s)."""
    rc = main(["reduced", "--omega", "5", "--omega-unit", "Hz", "--t-end", "2"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "5 Hz" in out and "31.4159" in out and "Regime:" in out
