"""The rig's excitation and protocol: balance grade (ISO 21940-11), misalignment from the shaft's sag,
the run-state hand-over and the run-down (rotorbearing.multibody.loads, .alignment, .run_state,
.drive.ContinuedProfile; rotorbearing.case.rundown).

Expected values: the grade's definition G = e Omega (closed form, the shaft mass computed here
from rho pi d^2 / 4 L); the continued profile against numerical integration / differentiation of
its own omega (trapezoid and central differences, independent of its closed-form angle); the
hand-over against the previous run's final samples (round-off: the same numbers, copied); the
two-piece run against the one-piece run, with a tolerance set by the run's own time-discretisation
error (the same run at half the step); the aligned bore against the simply supported beam's end
slope w L^3 / (24 E I) minus the overhangs' moments (closed form)."""

import dataclasses
import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.case.spec import CaseOutputs, preset_params
from rotorbearing.multibody.drive import ContinuedProfile
from rotorbearing.multibody.loads import grade_unbalance_kg_m, unbalance_kg_m
from rotorbearing.multibody.params import LoadCase, MultibodyParams, multibody_params_from_dict

R = dataclasses.replace


# ---------------------------------------------------------------------------- balance grade
@pytest.mark.validation
def test_grade_unbalance_is_g_m_over_omega():
    """U = e m, e = G / Omega_max (ISO 21940-11's definition of G), with the shaft's mass rho pi d^2/4 L."""
    m = 7850.0 * math.pi / 4.0 * 0.185**2 * 5.0  # 1055.2 kg
    omega = 489.0 * 2.0 * math.pi / 60.0
    expected = 6.3e-3 / omega * m  # 0.1298 kg m
    assert grade_unbalance_kg_m(6.3, m, 489.0) == pytest.approx(expected, rel=1e-12)
    p = MultibodyParams(load_case=LoadCase(balance_grade_mm_s=6.3))
    assert unbalance_kg_m(p) == pytest.approx(expected, rel=1e-12)
    assert unbalance_kg_m(MultibodyParams(load_case=LoadCase(unbalance_kg_m=0.25))) == 0.25


@pytest.mark.parametrize("kwargs, name", [
    (dict(balance_grade_mm_s=-1.0), "load_case.balance_grade_mm_s"),
    (dict(balance_grade_mm_s=5000.0), "load_case.balance_grade_mm_s"),
    (dict(balance_speed_rpm=0.0), "load_case.balance_speed_rpm"),
    (dict(balance_grade_mm_s=6.3, unbalance_kg_m=0.1), "either unbalance_kg_m"),
])
def test_bad_grade_is_named(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        LoadCase(**kwargs)


def test_grade_fields_stored_only_when_set():
    """Specs without a grade keep the tables written before it existed; with one, the round trip keeps it."""
    assert "balance_grade_mm_s" not in MultibodyParams().to_dict()["load_case"]
    p = MultibodyParams(load_case=LoadCase(balance_grade_mm_s=16.0, balance_speed_rpm=141.0))
    d = p.to_dict()
    assert d["load_case"]["balance_grade_mm_s"] == 16.0 and d["load_case"]["balance_speed_rpm"] == 141.0
    assert multibody_params_from_dict(d) == p


# ---------------------------------------------------------------------------- continued profile
@pytest.mark.validation
@pytest.mark.parametrize("w0, w1, ramp", [(14.77, 9.11, 0.05), (5.0, 5.0, 0.0), (2.0, 8.0, 0.2)])
def test_continued_profile_is_continuous_and_integrates(w0, w1, ramp):
    """Speed w0 and angle phi0 at t = 0, w1 after the ramp; angle = trapezoid integral of omega,
    alpha = central difference of omega (both to the discretisation error of 1e-6 s steps)."""
    p = ContinuedProfile(w1, ramp, start_speed_rad_s=w0, start_angle_rad=123.4)
    assert p.omega(0.0) == pytest.approx(w0, abs=1e-12) and p.angle(0.0) == pytest.approx(123.4, abs=1e-12)
    assert p.omega(ramp + 1e-3) == pytest.approx(w1, abs=1e-12)
    t = np.linspace(0.0, ramp + 0.1, 100001)
    om = p.omega(t)
    integral = 123.4 + np.concatenate([[0.0], np.cumsum(0.5 * (om[1:] + om[:-1]) * np.diff(t))])
    assert np.max(np.abs(p.angle(t) - integral)) < 1e-8
    h = 1e-6
    for tt in (0.3 * ramp, 0.7 * ramp, ramp + 0.05):
        assert p.alpha(float(tt)) == pytest.approx((p.omega(tt + h) - p.omega(tt - h)) / (2 * h), abs=1e-4)


# ---------------------------------------------------------------------------- hand-over (Exudyn)
def _params(speed_rpm, record_s, *, ramp_s=0.05, step_s=2e-5, load="zero-load", start="rest", **over):
    p = preset_params(load, speed_rpm, "default", over)
    return R(p, operating=R(p.operating, ramp_s=ramp_s, settle_s=0.0, record_s=record_s, start=start),
             solver=R(p.solver, step_s=step_s))


@pytest.mark.exudyn
def test_second_run_starts_in_the_first_runs_final_state():
    """Staves free (their Python state is handed over too), 141 rpm, continued at 141 rpm with the record
    from t = 0: its first sample equals the last sample of the first run (the same numbers: round-off).
    Continued to 87 rpm over a 0.05 s transition, the spin settles at 87 rpm."""
    from rotorbearing.multibody.simulate import simulate_multibody

    a = simulate_multibody(_params(141.0, 0.01))
    assert a.success and a.final_state is not None
    assert a.final_state.components["stern_bearing"]["stave_x"].shape == (6,)
    assert a.final_state.drive_speed_rad_s == pytest.approx(141.0 * math.pi / 30.0, rel=1e-12)
    b = simulate_multibody(_params(141.0, 0.005, ramp_s=0.0, start="previous"), initial_state=a.final_state)
    assert b.success and b.settings["initial_state"]["from"] == "previous run" and b.t[0] == 0.0
    for name in ("journal_y_mid", "journal_z_mid", "eccentricity", "stave_x", "stave_v", "spin_rate",
                 "normal_force", "friction_torque"):
        np.testing.assert_allclose(b[name][0], a[name][-1], rtol=1e-9, atol=1e-15, err_msg=name)
    c = simulate_multibody(_params(87.0, 0.02, start="previous"), initial_state=a.final_state)
    assert c.success and np.mean(c["spin_rate"]) == pytest.approx(87.0 * math.pi / 30.0, rel=0.02)


@pytest.mark.exudyn
def test_state_that_does_not_fit_is_refused():
    """Another number of coordinates is refused, and so is a state without operating.start = "previous"
    (or that start without a state): the stored parameters say how the record was reached."""
    from rotorbearing.multibody.simulate import simulate_multibody

    a = simulate_multibody(_params(141.0, 0.002, ramp_s=0.0))
    with pytest.raises(ParameterError, match="does not fit"):
        simulate_multibody(_params(141.0, 0.002, ramp_s=0.0, start="previous", stern_bearing={"n_segments": 4}),
                           initial_state=a.final_state)
    with pytest.raises(ParameterError, match="operating.start = 'rest' refuses"):
        simulate_multibody(_params(141.0, 0.002, ramp_s=0.0), initial_state=a.final_state)
    with pytest.raises(ParameterError, match="operating.start = 'previous' needs"):
        simulate_multibody(_params(141.0, 0.002, ramp_s=0.0, start="previous"))


@pytest.mark.exudyn
@pytest.mark.validation
def test_run_in_two_pieces_equals_one_run():
    """Held staves (a smooth, non-chaotic response; with stick-slip two runs that differ at round-off
    part exponentially), unbalance of grade G 16, 141 rpm: 0.05 s ramp + 0.02 s, then 0.02 s continued,
    against one run of 0.09 s. The restart recomputes the accelerations (generalized-alpha's algorithmic
    ones are not part of the state), an error of the time discretisation's kind: it must stay below 1 %
    of the run's own discretisation error, measured as the difference to the same run at half the step
    (measured: 1e-4 of it)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    over = dict(stave={"held": True}, load_case={"balance_grade_mm_s": 16.0})
    a = simulate_multibody(_params(141.0, 0.02, **over))
    b = simulate_multibody(_params(141.0, 0.02, ramp_s=0.0, **over, start="previous"), initial_state=a.final_state)
    one = simulate_multibody(_params(141.0, 0.04, **over))
    half = simulate_multibody(_params(141.0, 0.04, step_s=1e-5, **over))
    n = len(a.t) - 1
    np.testing.assert_allclose(one.t[n:], a.t[-1] + b.t, atol=1e-12)
    for name in ("journal_z_mid", "journal_y_mid", "spin_rate", "normal_force_total"):
        pieces = np.max(np.abs(one[name][n:] - b[name]))
        discretisation = np.max(np.abs(one[name][n:] - half[name][n:]))
        assert discretisation > 0.0 and pieces < 0.01 * discretisation, (name, pieces, discretisation)


@pytest.mark.exudyn
def test_rundown_chains_the_cases():
    """run_rundown: the first case from rest, the next from the previous final state (its drive reference
    continues from the previous one's end angle and speed, exactly); start="rest" starts every case from
    rest."""
    from rotorbearing.case.rundown import rundown_specs, run_rundown

    specs = rundown_specs("quick", "zero-load", (141.0, 87.0), outputs=CaseOutputs(reference=False, keep_runs=True))
    specs = [s.replace(params=R(s.params, operating=R(s.params.operating, ramp_s=0.02, settle_s=0.0, record_s=0.01)))
             for s in specs]
    out = run_rundown(specs)
    assert out.started_from == ("rest", "previous") and out.speeds_rpm == (141.0, 87.0)
    first, second = out.results
    assert [r.spec.params.operating.start for r in out] == ["rest", "previous"]
    assert second.to_dict()["spec"]["params"]["operating"]["start"] == "previous"
    assert "start" not in first.to_dict()["spec"]["params"]["operating"]
    handed = second.run.settings["initial_state"]
    assert handed["drive_angle_rad"] == first.final_state.drive_angle_rad
    assert handed["drive_speed_rad_s"] == pytest.approx(141.0 * math.pi / 30.0, rel=1e-12)
    rest = run_rundown(specs[1:], start="rest")
    assert rest.started_from == ("rest",)
    assert "initial_state" not in rest.results[0].run.settings
    assert rest.results[0].run.info["static"] and rest.results[0].run.info.get("stave_preload_m") is None
    with pytest.raises(ParameterError, match="start"):
        run_rundown(specs, start="later")
    with pytest.raises(ParameterError, match="at least one"):
        run_rundown([])


# ---------------------------------------------------------------------------- misalignment (Exudyn)
@pytest.mark.exudyn
@pytest.mark.validation
def test_aligned_bore_follows_the_sag_slope():
    """Zero load: the slope-bored (aligned) bearing has the journal level in its bore (slope to the
    iteration's 1e-7 rad; the height varies by under 1 % of the straight bore's, the shaft's own curvature
    in the straight bore being all that remains), and its bore slope is the shaft's end slope as a beam on two supports, w L^3/(24 E I) less
    the overhangs' moments w a^2/2 (each M L/(3EI) at its own end, M L/(6EI) at the far one), span L from
    the forward support (0.3 m) to mid-bearing (4.696 m). Tolerance 15 %: the bearing carries the shaft
    over 0.608 m, not at a point, and the chain's shear flexibility; measured 10 % below."""
    from rotorbearing.multibody.alignment import misaligned_bore, shaft_slope_in_bearing

    p = preset_params("zero-load", 87.0, "default")
    aligned = misaligned_bore(p, 0.0)
    line = shaft_slope_in_bearing(aligned)
    ez = line["eccentricity_yz_m"][:, 1]
    straight = shaft_slope_in_bearing(p)["eccentricity_yz_m"][:, 1]
    assert abs(line["slope_z"]) <= 1e-7
    assert np.ptp(ez) < 0.01 * np.ptp(straight)  # what is left is the shaft's curvature in the bearing (0.4 %)
    d, E, rho = 0.185, 210e9, 7850.0
    w, EI = rho * math.pi / 4 * d**2 * 9.81, E * math.pi * d**4 / 64
    L, a = p.bearing_centre_m - p.forward_support.position_m, 0.3
    M = w * a**2 / 2
    theta = w * L**3 / (24 * EI) - M * L / (3 * EI) - M * L / (6 * EI)
    assert aligned.stern_bearing.bore_slope_z == pytest.approx(theta, rel=0.15)
    tilted = misaligned_bore(p, 3e-4)
    assert shaft_slope_in_bearing(tilted)["slope_z"] == pytest.approx(3e-4, abs=2e-7)
    with pytest.raises(ParameterError, match="relative_slope_rad"):
        misaligned_bore(p, 0.5)


@pytest.mark.exudyn
def test_hand_over_with_drive_train_and_housing():
    """The drive train (its controller integral is the reference angle minus the hub angle) and the bearing
    housing (Exudyn coordinates) continue too: the first sample of the continued run equals the last of
    the first run (round-off), motor speed and housing displacement and velocity included (its
    acceleration is recomputed at the start from the forces: measured 2 % off, the staves' reaction on
    the housing being predicted over the last step length, which a restart does not have)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    over = dict(drive={"model": "train"}, housing={"enabled": True})
    a = simulate_multibody(_params(141.0, 0.01, **over))
    b = simulate_multibody(_params(141.0, 0.005, ramp_s=0.0, **over, start="previous"), initial_state=a.final_state)
    assert a.success and b.success
    names = [k for k in b.signals if k.startswith(("housing", "motor_speed", "journal", "stave_x", "spin_rate"))
             and "_a_" not in k]  # accelerations are no state: recomputed at the start (module run_state)
    assert "motor_speed" in names and any(k.startswith("housing") for k in names)
    for name in names:
        np.testing.assert_allclose(b[name][0], a[name][-1], rtol=1e-9, atol=1e-12, err_msg=name)


@pytest.mark.exudyn
@pytest.mark.parametrize("shaft_kind", ["rigid_body_chain", "fe"])
def test_grade_is_the_same_model_as_its_unbalance(shaft_kind):
    """A balance grade is expressed through the existing unbalance: the run with G 16 and the run with
    unbalance_kg_m = U(G 16) are the same computation (identical signals), on either shaft kind."""
    from rotorbearing.multibody.simulate import simulate_multibody

    shaft = {"kind": shaft_kind}
    g = simulate_multibody(_params(141.0, 0.005, ramp_s=0.01, shaft=shaft, load_case={"balance_grade_mm_s": 16.0}))
    u = unbalance_kg_m(preset_params("zero-load", 141.0, "default", {"load_case": {"balance_grade_mm_s": 16.0}}))
    m = simulate_multibody(_params(141.0, 0.005, ramp_s=0.01, shaft=shaft, load_case={"unbalance_kg_m": u}))
    assert g.success and m.success
    assert u == pytest.approx(16e-3 / (489.0 * math.pi / 30.0) * 7850.0 * math.pi / 4 * 0.185**2 * 5.0, rel=1e-12)
    for name in ("journal_y_mid", "journal_z_mid", "forward_bearing_force", "normal_force_total"):
        np.testing.assert_array_equal(g[name], m[name], err_msg=name)


@pytest.mark.exudyn
def test_hand_over_with_monolithic_staves():
    """Monolithic staves are Exudyn coordinates (no Python state): they continue through the system state."""
    from rotorbearing.multibody.simulate import simulate_multibody

    over = dict(solver={"stave_coupling": "monolithic"})
    a = simulate_multibody(_params(141.0, 0.005, ramp_s=0.01, **over))
    assert a.success and a.final_state.components == {}
    b = simulate_multibody(_params(141.0, 0.003, ramp_s=0.0, **over, start="previous"), initial_state=a.final_state)
    for name in ("stave_x", "stave_v", "journal_y_mid", "journal_z_mid", "spin_rate"):
        np.testing.assert_allclose(b[name][0], a[name][-1], rtol=1e-9, atol=1e-15, err_msg=name)


@pytest.mark.exudyn
def test_hand_over_with_the_fe_shaft():
    """The FE shaft kind (one ObjectGenericODE2) continues through the system state as the chain does."""
    from rotorbearing.multibody.simulate import simulate_multibody

    over = dict(shaft={"kind": "fe"})
    a = simulate_multibody(_params(141.0, 0.005, ramp_s=0.01, **over))
    b = simulate_multibody(_params(141.0, 0.003, ramp_s=0.0, start="previous", **over), initial_state=a.final_state)
    assert a.success and b.success
    for name in ("stave_x", "stave_v", "journal_y_mid", "journal_z_mid", "spin_rate"):
        np.testing.assert_allclose(b[name][0], a[name][-1], rtol=1e-9, atol=1e-15, err_msg=name)


def _load_run_state(path):
    from rotorbearing.multibody.run_state import RunState

    z = np.load(path)
    system = tuple(z[f"system_{i}"] for i in range(sum(k.startswith("system_") for k in z.files)))
    comps = {}
    for k in z.files:
        if k.startswith("component__"):
            _, cname, key = k.split("__", 2)
            comps.setdefault(cname, {})[key] = z[k]
    return RunState(system_state=system, components=comps, drive_angle_rad=float(z["drive_angle_rad"]),
                    drive_speed_rad_s=float(z["drive_speed_rad_s"]), t_s=float(z["t_s"]))


@pytest.mark.exudyn
def test_static_solve_from_a_whirl_state_is_at_rest_and_retried():
    """A continuation's static solve takes the previous state only as its starting guess, so its solution
    must not depend on it. The recorded state tests/golden/whirl_state_54rpm.npz (the calibrated preset's
    zero-load run-down at 54 rpm, the journal whirling round the bore; tests/golden/make_whirl_state.py)
    made Newton fail at 43 rpm, which failed that case of the calibrated campaign. The cause was the guess's
    velocities (Exudyn's static solver evaluates the forces at them: the liner's contact damping of the
    whirl): restored with them, Newton still fails. static_from takes the guess at rest (simulate.at_rest)
    and converges from it without a retry. A guess whose positions alone are far off (the recorded
    displacements tripled) still fails at rest, and static_from retries from the assembled configuration:
    converged and flagged. Both equal the static solve of a run from rest (unique equilibrium: segment
    forces within 1e-6 of the largest, the eccentricities within 1e-9 m)."""
    import dataclasses
    from pathlib import Path

    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.multibody.run_state import restore_run_state
    from rotorbearing.multibody.simulate import at_rest, static_from
    from rotorbearing.multibody.static import equilibrate

    p = preset_params("zero-load", 43.0, "calibrated")
    p = R(p, operating=R(p.operating, start="previous"))
    state = _load_run_state(Path(__file__).parent / "golden" / "whirl_state_54rpm.npz")
    parts = list(state.system_state)
    parts[0] = 3.0 * np.asarray(parts[0], dtype=float)
    far = dataclasses.replace(state, system_state=tuple(parts))

    def built():
        b = build_multibody(p)
        b.mbs.Assemble()
        return b

    def solved_from(guess):
        b = built()
        restore_run_state(b, guess)
        return equilibrate(b).converged

    assert not solved_from(state)  # the recorded guess, moving, does make Newton fail
    assert not solved_from(at_rest(far))  # so does the far one, even at rest
    ref = equilibrate(built())
    assert ref.converged and not ref.retried_from_assembled and "retried_from_assembled" not in ref.to_dict()
    for guess, retried in ((state, False), (far, True)):
        got = static_from(built(), guess)
        assert got.converged and got.retried_from_assembled is retried
        assert ("retried_from_assembled" in got.to_dict()) is retried
        np.testing.assert_allclose(got.segment_forces_n, ref.segment_forces_n, rtol=0,
                                   atol=1e-6 * np.max(ref.segment_forces_n))
        np.testing.assert_allclose(got.eccentricity_m, ref.eccentricity_m, rtol=0, atol=1e-9)
