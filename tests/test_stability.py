"""Validation of the whole-model linearisation about steady sliding (:mod:`rotorbearing.stability`).

References used (none is the code under test):

* Stave-only onset: with every stiffness and damping term between a stave and the rest of the
  model zeroed, each stave is the 1-DOF oscillator ``m x'' + (c + N dmu/dv) x' + k x = 0`` at its
  own normal force N and sliding speed; its eigenvalues are the closed-form roots
  ``(-(c + N mu') +- sqrt((c + N mu')^2 - 4 m k)) / (2 m)``, with ``mu'`` the derivative of the
  Table 1 fit (Stribeck form) written out by hand here. So the stave modes turn unstable exactly
  where ``c + N dmu/dv = 0``.
* Gyroscopic term: the skew part of a spinning rigid body's tilt block of the damping matrix is
  ``J_p Omega`` (rigid-body dynamics of an axisymmetric body spinning at Omega).
* Time domain: the early exponential growth of the full nonlinear Exudyn model (generalized-alpha,
  step 2e-6 s, 10 e-folds from a 1e-6 m/s perturbation along the mode, far below the sliding speed)
  against the real part of the eigenvalue; the same for a shaft bending mode with the staves held
  (step 2e-5 s, 0.3 s from 1e-8 m).
* Mesh: the eigenvalues with the shaft chain refined from 20 to 40 segments (1 %).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rotorbearing.analysis.complex_modes import complex_modes
from rotorbearing.cli import main as cli_main
from rotorbearing.friction.fit import best_law
from rotorbearing.multibody.params import load_multibody_params
from rotorbearing.presets import load_case_path

pytestmark = pytest.mark.exudyn


def params_02mpa(**shaft):
    p = load_multibody_params(load_case_path("0.2mpa"))
    p = dataclasses.replace(p, solver=dataclasses.replace(p.solver, step_s=2e-6))
    return dataclasses.replace(p, shaft=dataclasses.replace(p.shaft, **shaft)) if shaft else p


@pytest.fixture(scope="module")
def lin141():
    from rotorbearing.stability.linearise import linearise_steady_sliding

    return linearise_steady_sliding(params_02mpa(), 141.0)


@pytest.fixture(scope="module")
def model87():
    from rotorbearing.stability.linearise import linearise_built, steady_sliding_model

    built, ok = steady_sliding_model(params_02mpa(), 87.0)
    return built, linearise_built(built, ok)


def stribeck_slope_by_hand(law, v):
    """d/dv of mu1 + (mu0 - mu1) exp(-a v) + b v [s/m]."""
    return -law.a * (law.mu0 - law.mu1) * np.exp(-law.a * v) + law.b


def test_decoupled_staves_onset_is_c_plus_n_slope(lin141):
    """0.2 MPa, 141 rpm (the staves straddle the onset): with the coupling zeroed, every stave mode equals
    the closed-form root of m x'' + (c + N mu') x' + k x = 0 with the hand-differentiated Table 1 fit at its
    own N and sliding speed (1e-5 relative), and its growth has the sign of -(c + N mu')."""
    law = best_law()
    assert law.name == "stribeck_viscous"
    m, k, c = lin141.stave_mass_kg, lin141.stave_stiffness_n_m, lin141.stave_damping_n_s_m
    d = c + lin141.segment_normal_force_n * stribeck_slope_by_hand(law, lin141.segment_sliding_speed_m_s)
    assert np.any(d < 0.0) and np.any(d > 0.0)  # both sides of the boundary at this point
    assert np.all(d ** 2 < 4.0 * m * k)  # underdamped: one root of each conjugate pair with Im > 0
    roots = (-d + 1j * np.sqrt(4.0 * m * k - d ** 2)) / (2.0 * m)
    dec = lin141.decoupled_staves()
    r = complex_modes(dec.mass, dec.damping, dec.stiffness, groups={"stave": dec.stave_index}, classify=False)
    stave = [j for j in range(r.n_modes) if r.energy_share[j, 0] > 0.999]
    assert len(stave) == len(d)
    got = np.sort_complex(r.eigenvalue_1_s[stave])
    want = np.sort_complex(roots)
    np.testing.assert_allclose(got.real, want.real, rtol=1e-5, atol=1e-3)
    np.testing.assert_allclose(got.imag, want.imag, rtol=1e-6)
    assert sorted(np.sign(got.real)) == sorted(np.sign(-d))
    np.testing.assert_allclose(lin141.stave_only_damping_n_s_m(), d, rtol=1e-9, atol=1e-9)


def test_coupled_stave_growth_close_to_stave_only(lin141):
    """With the coupling, the stave modes stay within 5 % (or 2 1/s) of the decoupled growth rates: the
    stave-only criterion is a good estimate of the stave modes at this point (finding, not a tuning)."""
    r = lin141.modes(classify=False)
    dec = lin141.decoupled_staves().modes(classify=False)
    j_st = [j for j in range(r.n_modes) if r.location(j) == "stave"]
    j_dec = [j for j in range(dec.n_modes) if dec.location(j) == "stave"]
    np.testing.assert_allclose(np.sort(r.growth_rate_1_s[j_st]), np.sort(dec.growth_rate_1_s[j_dec]),
                               rtol=0.05, atol=2.0)


def test_gyroscopic_term_in_inertial_tilts(lin141):
    """The skew part of the tilt block of the damping of every shaft body outside the stern bearing (no
    contact force on it: no stave row of K touches it) is J_p Omega (1e-5 relative)."""
    from rotorbearing.multibody.shaft import segment_inertia

    p = params_02mpa()
    jp = segment_inertia(p.shaft, p.shaft.length_m / p.shaft.n_elements)[1][0]
    T, D, K = lin141.basis, lin141.damping, lin141.stiffness
    checked = 0
    for iy, iz in lin141.tilt_pairs[:-1]:  # shaft bodies (the last pair is the constrained drive hub)
        ry, rz = (int(np.flatnonzero(T[i] == 1.0)[0]) for i in (iy, iz))
        if np.any(K[lin141.stave_index][:, [ry, rz]] != 0.0):
            continue  # carries contact segments: friction and contact damping add to the block
        assert 0.5 * (D[ry, rz] - D[rz, ry]) == pytest.approx(jp * lin141.spin_rad_s, rel=1e-5)
        checked += 1
    assert checked >= p.shaft.n_elements - 4


def test_growth_rate_matches_nonlinear_time_domain(model87):
    """0.2 MPa, 87 rpm: the most unstable mode (a stave mode) grows in the full nonlinear Exudyn model,
    started at steady sliding plus 1e-6 m/s along the mode, at its eigenvalue's real part within 2 %."""
    from rotorbearing.multibody.simulate import run_dynamic
    from rotorbearing.stability.linearise import mode_perturbation

    import exudyn as exu

    built, lin = model87
    r = lin.modes(classify=False)
    lam, phi = r.eigenvalue_1_s[0], r.shape[:, 0]
    assert r.location(0) == "stave" and lam.real > 1000.0
    k0 = lin.groups["stave"][int(np.argmax(np.abs(phi[lin.groups["stave"]])))]
    dq, dqt = mode_perturbation(lin, phi * (1e-6 / abs(lam * phi[k0])), lam)
    sd, cfg = built.mbs.systemData, exu.ConfigurationType.Initial
    q0, qt0 = np.array(sd.GetODE2Coordinates(configuration=cfg)), np.array(sd.GetODE2Coordinates_t(configuration=cfg))
    sd.SetODE2Coordinates(q0 + dq, configuration=cfg)
    sd.SetODE2Coordinates_t(qt0 + dqt, configuration=cfg)
    t_end = 10.0 / lam.real
    info = run_dynamic(built, t_end)
    assert info["status"] == "success", info["message"]
    stave = list(lin.groups["stave"]).index(k0)
    data = built.mbs.GetSensorStoredData(built.bearing.stave_sensors["v"][stave])
    t, v = data[:, 0], np.abs(data[:, 1])
    pk = np.flatnonzero((v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])) + 1
    pk = pk[t[pk] > 2.0 / lam.real]
    assert v.max() < 0.05 * lin.segment_sliding_speed_m_s.min()  # still linear
    growth = np.polyfit(t[pk], np.log(v[pk]), 1)[0]
    assert growth == pytest.approx(lam.real, rel=0.02)


def test_shaft_mode_growth_matches_nonlinear_time_domain():
    """0.2 MPa, 87 rpm, staves held (no stave modes): the least stable mode is a 114 Hz shaft bending mode
    made unstable by the falling friction curve; the full nonlinear Exudyn model started 1e-8 m along it
    grows at its eigenvalue's real part within 2 % (journal displacement of the aft node, peaks after
    20 ms over 0.3 s). This checks the rotating-tilt transformation and the gyroscopic terms in time."""
    from rotorbearing.multibody.simulate import run_dynamic
    from rotorbearing.stability.linearise import linearise_built, mode_perturbation, steady_sliding_model

    import exudyn as exu

    p = load_multibody_params(load_case_path("0.2mpa"))
    p = dataclasses.replace(p, stave=dataclasses.replace(p.stave, held=True))
    built, ok = steady_sliding_model(p, 87.0)
    lin = linearise_built(built, ok)
    assert lin.stave_index.size == 0
    r = lin.modes(classify=False)
    lam, phi = r.eigenvalue_1_s[0], r.shape[:, 0]
    assert r.location(0) == "shaft bending" and 1.0 < lam.real < 50.0
    sd, cfg = built.mbs.systemData, exu.ConfigurationType.Initial
    ltg = list(sd.GetNodeLTGODE2(built.bearing.shaft_nodes[-1]))
    c = 1 + int(np.argmax(np.abs(phi[ltg[1:3]])))  # the larger lateral component (y or z)
    dq, dqt = mode_perturbation(lin, phi * (1e-8 / abs(phi[ltg[c]])), lam)
    q0, qt0 = np.array(sd.GetODE2Coordinates(configuration=cfg)), np.array(sd.GetODE2Coordinates_t(configuration=cfg))
    sd.SetODE2Coordinates(q0 + dq, configuration=cfg)
    sd.SetODE2Coordinates_t(qt0 + dqt, configuration=cfg)
    info = run_dynamic(built, 0.3)
    assert info["status"] == "success", info["message"]
    data = built.mbs.GetSensorStoredData(built.bearing.node_sensors["q"][-1])
    t, a = data[:, 0], np.abs(data[:, 1 + c] - q0[ltg[c]])
    pk = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
    pk = pk[t[pk] > 0.02]
    assert len(pk) > 50
    assert np.polyfit(t[pk], np.log(a[pk]), 1)[0] == pytest.approx(lam.real, rel=0.02)


def test_eigenvalues_converged_in_shaft_mesh(model87):
    """Refining the shaft chain from 20 to 40 segments changes the 12 least stable eigenvalues by < 1 %
    (growth rates relative to the mode's own, frequencies relative)."""
    from rotorbearing.stability.linearise import linearise_steady_sliding

    _, lin = model87
    a = lin.modes(classify=False)
    b = linearise_steady_sliding(params_02mpa(n_elements=40), 87.0).modes(classify=False)
    for j in range(12):
        i = int(np.argmin(np.abs(b.eigenvalue_1_s - a.eigenvalue_1_s[j])))
        assert b.frequency_hz[i] == pytest.approx(a.frequency_hz[j], rel=1e-3)
        assert b.growth_rate_1_s[i] == pytest.approx(a.growth_rate_1_s[j], rel=0.01, abs=0.01)


@pytest.mark.parametrize("argv, words", [
    (["--speeds", "-5"], ["--speeds", "-5"]),
    (["--speeds", "0"], ["--speeds", "0"]),
    (["--load-case", "half-load"], ["half-load", "0.2mpa"]),
    (["--n-modes", "0"], ["--n-modes", "0"]),
    (["--preset", "calibrated_film_tight", "--params", "p.toml"], ["--preset", "--params"]),
])
def test_cli_bad_input_exits_2(argv, words, capsys):
    """Bad input is exit code 2 with the option, the value and what is allowed, before any model runs."""
    assert cli_main(["stability", *argv]) == 2
    err = capsys.readouterr().err
    for w in words:
        assert w in err


def test_cli_json_and_figure(tmp_path, capsys):
    """One speed: JSON on stdout (modes least stable first, mechanisms from the allowed set) and
    stability.json + eigenvalues.png in --out."""
    import json

    assert cli_main(["stability", "--load-case", "zero-load", "--speeds", "141", "--json", "--out",
                     str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    sp = out["scans"][0]["speeds"][0]
    assert out["scans"][0]["load_case"] == "zero-load" and sp["speed_rpm"] == 141.0
    assert len(sp["least_stable"]) == 8
    assert all(r["mechanism"] in ("stable", "negative damping", "mode coupling") for r in sp["least_stable"])
    assert (tmp_path / "stability.json").is_file() and (tmp_path / "eigenvalues.png").stat().st_size > 10_000
    growth = [r["growth_rate_1_s"] for r in sp["least_stable"]]
    assert growth == sorted(growth, reverse=True)
    assert math.isfinite(sp["wall_s"])


def test_cli_failed_static_solve_is_reported_not_raised(monkeypatch, capsys):
    """A steady-sliding static solve that fails (Exudyn raises SolverError from SolveStatic, it does not return
    False; met with the calibrated film model at 423 rpm) is a solver fault of the model, not a crash: the scan
    goes on, the point is flagged static_converged = False, the table says so on that speed and the command
    exits 1 (the documented code for an unconverged point), with no traceback."""
    import exudyn

    def failing(*args, **kwargs):
        raise exudyn.SolverError("SolveStatic terminated due to errors")

    monkeypatch.setattr(exudyn.exudynCPP.MainSystem, "SolveStatic", failing)
    assert cli_main(["stability", "--load-case", "zero-load", "--speeds", "141", "--n-modes", "2"]) == 1
    out = capsys.readouterr().out
    assert "did not converge at 141 rpm" in out and "unconverged state" in out


@pytest.mark.parametrize("preset,speed", [("calibrated_film", 423.0), ("calibrated_film_tight", 423.0),
                                          ("calibrated_film_tight", 489.0)])
def test_cli_preset_the_calibrated_models_reach_steady_sliding_at_the_top_speeds(capsys, preset, speed):
    """``--preset`` takes a preset's model: the calibrated models with water under 0.2 MPa at Table 1's top speeds.
    Their steady-sliding static solve failed there before (calibrated_film at 423 rpm, the failure the test
    above mocks; calibrated_film_tight at 489 rpm): the frictionless equilibrium was solved with the assembled
    spin, the sagging journal whirling at it against the water film. It is now solved at rest
    (multibody.simulate.static_from) and then brought to sliding (multibody.steady_sliding). Converged, and, as
    the multibody runs started in steady sliding there show (stick fraction 0,
    benchmarks/calibration_mean_speed*.md), stable: no unstable mode, and the stave-only c + N dmu/dv positive
    (the law's slope at 4.1-4.7 m/s, -0.009 to -0.005 s/m, is too shallow to beat the stave's damping).
    calibrated_film_tight at 423 rpm needs the last fallback, the sliding solve without the squeeze film
    (multibody.steady_sliding: the journal's centre stands still in steady sliding, so the film carries nothing)."""
    import json

    assert cli_main(["stability", "--preset", preset, "--speeds", str(speed), "--n-modes", "3", "--json"]) == 0
    sp = json.loads(capsys.readouterr().out)["scans"][0]["speeds"][0]
    assert sp["static_converged"] and not sp["unstable"] and not sp["stave_only_unstable"]
    assert min(sp["stave_only_damping_n_s_m"]) > 0.0
