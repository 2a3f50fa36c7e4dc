"""Shaft model (rotorbearing.multibody.shaft) and closed forms (rotorbearing.multibody.closed_form).

Reference shaft: 5 m x 185 mm solid steel, E = 210 GPa, rho = 7850 kg/m^3, nu = 0.3
(models/stern_shaft.toml).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.multibody import closed_form as cf
from rotorbearing.multibody.params import LoadCase, MultibodyParams, OperatingParams, ShaftParams

SHAFT = ShaftParams()


# --------------------------------------------------------------------------- closed forms


@pytest.mark.validation
def test_eb_pinned_pinned_textbook_value():
    """f1 = (pi/L)^2 sqrt(EI/(rho A))/(2 pi) = (pi/5)^2 * (D/4) sqrt(E/rho) / (2 pi) = 15.030 Hz.

    Hand value: sqrt(EI/(rho A)) = (0.185/4) * sqrt(210e9/7850) = 239.21 m^2/s, times
    (pi/5)^2 / (2 pi) = 0.062832 gives 15.030 Hz; modes scale with n^2 (Rao 2007, ch. 11).
    """
    f = cf.eb_pinned_pinned_hz(SHAFT, 3)
    assert f[0] == pytest.approx(15.030, abs=5e-4)
    assert f[1:] == pytest.approx([4 * f[0], 9 * f[0]], rel=1e-12)


@pytest.mark.validation
def test_free_free_beta_l_roots():
    """Roots of cos x cosh x = 1: 4.7300, 7.8532, 10.9956 (Blevins 1979, table 8-1)."""
    assert cf.free_free_beta_l(3) == pytest.approx([4.7300, 7.8532, 10.9956], abs=6e-5)


@pytest.mark.validation
def test_timoshenko_pinned_pinned_against_first_order_correction():
    """Timoshenko/EB = 1 - (1/2) (n pi r_g / L)^2 (1 + E/(k_s G)) to first order (Rao 2007, ch. 11).

    For n = 1 the correction is 0.166 % and the second-order remainder < 1e-5; for
    n = 3 it is 1.5 % (the quadratic equation gives 1.45 %).
    """
    f_eb = cf.eb_pinned_pinned_hz(SHAFT, 3)
    f_t = cf.timoshenko_pinned_pinned_hz(SHAFT, 3)
    rg2 = SHAFT.second_moment_m4 / SHAFT.area_m2
    corr = 0.5 * (np.arange(1, 4) * math.pi) ** 2 * rg2 / SHAFT.length_m**2
    corr *= 1 + SHAFT.youngs_modulus_pa / (SHAFT.shear_coefficient * SHAFT.shear_modulus_pa)
    assert f_t[0] / f_eb[0] == pytest.approx(1 - corr[0], abs=1e-5)
    assert f_t[2] / f_eb[2] == pytest.approx(1 - corr[2], abs=1e-3)
    assert f_t == pytest.approx([15.005, 59.73, 133.31], abs=0.01)


@pytest.mark.validation
def test_timoshenko_free_free_tends_to_eb_for_slender_beam():
    """A 100 m beam of the same section: shear and rotary inertia vanish ((r/L)^2 ~ 1e-6),
    so the Timoshenko free-free roots must equal the EB ones (beta L = 4.7300 ...) within 1e-4."""
    slender = ShaftParams(length_m=100.0)
    assert cf.timoshenko_free_free_hz(slender, 3) == pytest.approx(cf.eb_free_free_hz(slender, 3), rel=1e-4)
    # reference shaft: below EB, by more for higher modes
    r = cf.timoshenko_free_free_hz(SHAFT, 3) / cf.eb_free_free_hz(SHAFT, 3)
    assert 0.97 < r[2] < r[1] < r[0] < 1.0


@pytest.mark.validation
def test_torsion_closed_forms():
    """c_t = sqrt(G/rho) = sqrt(80.77e9/7850) = 3207.7 m/s: free-free c/(2L) = 320.77 Hz,
    fixed-free c/(4L) = 160.38 Hz (Rao 2007, ch. 5)."""
    assert cf.torsion_free_free_hz(SHAFT, 1)[0] == pytest.approx(320.77, abs=0.01)
    assert cf.torsion_fixed_free_hz(SHAFT, 2) == pytest.approx([160.383, 481.149], abs=1e-3)


@pytest.mark.validation
def test_static_sag_formula_and_beam_solver_agree():
    """5 q L^4/(384 EI) + q L^2/(8 k_s G A) = 1.3985 mm (q = rho A g = 2070 N/m); the beam solver
    on two rigid supports reproduces it (exact Timoshenko elements) and each reaction is half the weight."""
    w = cf.simply_supported_sag_m(SHAFT)
    assert w == pytest.approx(1.3985e-3, rel=1e-4)
    wn, r = cf.beam_static_deflection(SHAFT, [2.5], springs=[(0.0, 1e15, 0.0), (5.0, 1e15, 0.0)])
    assert -wn[0] == pytest.approx(w, rel=1e-6)
    assert r == pytest.approx([0.5 * SHAFT.mass_kg * 9.81] * 2, rel=1e-9)
    wn_eb, _ = cf.beam_static_deflection(SHAFT, [2.5], springs=[(0.0, 1e15, 0.0), (5.0, 1e15, 0.0)], shear=False)
    assert -wn_eb[0] == pytest.approx(cf.simply_supported_sag_m(SHAFT, shear=False), rel=1e-6)


@pytest.mark.validation
def test_reference_support_sag_statics():
    """Reactions of the reference supports balance self weight + 22.5 kN (statics, exact),
    and at 0.2 MPa every stern segment is in compression (all-in-contact holds)."""
    p = MultibodyParams(load_case=LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6))
    w, r = cf.reference_support_sag(p, [0.0, 2.5, 5.0])
    assert r.sum() == pytest.approx(p.shaft.mass_kg * 9.81 + p.extra_load_n, rel=1e-9)
    assert np.all(r > 0)
    assert w[1] < 0


# --------------------------------------------------------------------------- speed profile and geometry


def test_speed_profile_is_smooth_and_consistent():
    """Cosine ramp: omega(0) = 0, omega(T) = Omega, alpha = d omega/dt, angle = integral of omega."""
    from rotorbearing.multibody.shaft import speed_profile

    prof = speed_profile(OperatingParams(speed_rpm=87.0, ramp_s=0.05))
    W = 87 * 2 * math.pi / 60
    t = np.linspace(0, 0.2, 20001)
    om = prof.omega(t)
    assert om[0] == 0.0 and prof.omega(0.05) == pytest.approx(W, rel=1e-12) and om[-1] == pytest.approx(W)
    num_angle = np.concatenate([[0.0], np.cumsum(0.5 * (om[1:] + om[:-1]) * np.diff(t))])
    assert prof.angle(t) == pytest.approx(num_angle, abs=1e-7)
    assert np.gradient(om, t)[1:-1] == pytest.approx(prof.alpha(t)[1:-1], abs=0.5)
    omega, angle = prof
    assert omega(0.1) == pytest.approx(W) and angle(0.1) == pytest.approx(W * 0.025 + W * 0.05)


@pytest.mark.exudyn
def test_node_lookup_and_bearing_load_distribution():
    """x = 0.3 m lies in segment 1 (l = 0.25 m, centre 0.375 m) at local offset -0.075 m; the
    extra load shares sum to p D L and put the resultant at the bearing centre (uniform load)."""
    import exudyn as exu

    from rotorbearing.multibody.loads import bearing_load_distribution
    from rotorbearing.multibody.shaft import shaft_node_at
    from rotorbearing.multibody.shaft_system import add_shaft_system

    p = MultibodyParams(load_case=LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6))
    mbs = exu.SystemContainer().AddSystem()
    s = add_shaft_system(mbs, p, supports="service")
    node, off = shaft_node_at(s, 0.3)
    assert node == s.node_numbers[1] and off == pytest.approx(-0.075, abs=1e-12)
    node, off = shaft_node_at(s, 5.0)
    assert node == s.node_numbers[-1] and off == pytest.approx(0.125, abs=1e-12)
    parts = bearing_load_distribution(p, s)
    F = sum(f for _, _, f in parts)
    assert F == pytest.approx(0.2e6 * 0.185 * 0.608, rel=1e-12)
    assert sum(f * x for _, x, f in parts) / F == pytest.approx(p.bearing_centre_m, rel=1e-12)
    assert len(s.loads["extra_load"]) == len(parts) == 3  # [4.392, 5] spans segments 17, 18, 19


def test_bad_supports_name():
    """Only service, pinned-pinned and free-free exist; the error names 'supports' and the choices."""
    import exudyn as exu

    from rotorbearing.multibody.shaft_system import add_shaft_system

    mbs = exu.SystemContainer().AddSystem()
    with pytest.raises(ParameterError, match=r"supports.*'service', 'pinned-pinned', 'free-free'"):
        add_shaft_system(mbs, MultibodyParams(), supports="clamped")


# --------------------------------------------------------------------------- Exudyn static and dynamic


def _settings(end_s, step_s):
    import exudyn as exu

    ss = exu.SimulationSettings()
    ss.timeIntegration.endTime = end_s
    ss.timeIntegration.numberOfSteps = int(round(end_s / step_s))
    ss.timeIntegration.newton.relativeTolerance = 1e-6
    ss.timeIntegration.generalizedAlpha.spectralRadius = 0.8
    ss.timeIntegration.verboseMode = 0
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = step_s
    ss.staticSolver.newton.relativeTolerance = 1e-7
    ss.staticSolver.verboseMode = 0
    return ss


@pytest.mark.exudyn
@pytest.mark.validation
def test_pinned_pinned_static_sag():
    """Self-weight sag at mid-span of the 20-segment chain vs 5qL^4/(384EI) + qL^2/(8 k_s G A)
    = 1.3985 mm: the lumped chain is 0.18 % softer (measured 1.4009 mm; 0.04 % at 40 segments,
    an O(l^2) discretisation error), so 0.5 %; the pin reaction is half the weight (statics)."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    from rotorbearing.multibody.shaft import SpeedProfile
    from rotorbearing.multibody.shaft_system import add_shaft_system

    p = MultibodyParams()
    mbs = exu.SystemContainer().AddSystem()
    s = add_shaft_system(mbs, p, supports="pinned-pinned", speed_profile=SpeedProfile(0.0, 0.0))
    mid = mbs.AddSensor(
        eii.SensorBody(
            bodyNumber=s.body_numbers[10],
            localPosition=[-0.5 * s.element_length_m, 0, 0],
            outputVariableType=exu.OutputVariableType.Displacement,
            storeInternal=True,
            writeToFile=False,
        )
    )
    mbs.Assemble()
    assert mbs.SolveStatic(_settings(1.0, 1.0))
    assert -mbs.GetSensorValues(mid)[2] == pytest.approx(cf.simply_supported_sag_m(p.shaft), rel=5e-3)
    assert mbs.GetSensorValues(s.sensors["forward_bearing_force"])[2] == pytest.approx(0.5 * p.shaft.mass_kg * 9.81, rel=1e-6)


@pytest.mark.exudyn
def test_spin_up_reaches_imposed_speed():
    """87 rpm, 50 ms cosine ramp, 0.2 s, service supports + one vertical/horizontal spring 3e8 N/m
    at the stern bearing centre, self weight.

    Expected: the aft end turns at Omega = 9.1106 rad/s within 1 % (the residual is the
    160 Hz fixed-free torsional mode excited by the ramp); the drive torque at mid-ramp
    is J_p alpha = 0.5 m R^2 * Omega pi/(2T) = 4.51 kg m^2 * 286.2 rad/s^2 = 1292 N m
    (rigid-body inertia torque; 3 % covers the torsional vibration), and is finite throughout.
    """
    import exudyn as exu

    from rotorbearing.multibody.drive import drive_torque_n_m
    from rotorbearing.multibody.linear_bearing import add_linear_bearing
    from rotorbearing.multibody.shaft_system import add_shaft_system

    p = MultibodyParams(operating=OperatingParams(speed_rpm=87.0, ramp_s=0.05))
    mbs = exu.SystemContainer().AddSystem()
    s = add_shaft_system(mbs, p, supports="service")
    add_linear_bearing(mbs, s, [p.bearing_centre_m], 3e8, 3e4)
    mbs.Assemble()
    mbs.SolveDynamic(_settings(0.2, 1e-4))
    W = 87 * 2 * math.pi / 60
    w_aft = mbs.GetSensorStoredData(s.sensors["aft_angular_velocity"])
    assert w_aft[-1, 1] == pytest.approx(W, rel=0.01)
    assert np.mean(w_aft[w_aft[:, 0] > 0.1, 1]) == pytest.approx(W, rel=0.01)
    t, T = drive_torque_n_m(mbs, s)
    assert np.all(np.isfinite(T))
    jp = 0.5 * p.shaft.mass_kg * p.shaft.radius_m**2
    i = np.argmin(np.abs(t - 0.025))
    assert T[i] == pytest.approx(jp * s.speed.alpha(0.025), rel=0.03)


@pytest.mark.exudyn
def test_unbalance_force_rotates_with_the_shaft():
    """Unbalance m e = 0.5 kg m at constant 87 rpm (no ramp): the aft-end load is
    m e Omega^2 = 0.5 * 9.1106^2 = 41.50 N, rotating with the drive angle:
    F_y = m e Omega^2 cos(Omega t + phase), F_z = m e Omega^2 sin(Omega t + phase)."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    from rotorbearing.multibody.shaft_system import add_shaft_system

    p = MultibodyParams(
        operating=OperatingParams(speed_rpm=87.0, ramp_s=0.0),
        load_case=LoadCase(gravity=False, unbalance_kg_m=0.5, unbalance_phase_rad=0.3),
    )
    mbs = exu.SystemContainer().AddSystem()
    s = add_shaft_system(mbs, p, supports="pinned-pinned", n_elements=10)
    sl = mbs.AddSensor(eii.SensorLoad(loadNumber=s.loads["unbalance"][0], storeInternal=True, writeToFile=False))
    mbs.Assemble()
    mbs.SolveDynamic(_settings(0.02, 2e-4))
    d = mbs.GetSensorStoredData(sl)
    W = 87 * 2 * math.pi / 60
    amp = 0.5 * W**2
    assert amp == pytest.approx(41.50, abs=0.01)
    assert d[:, 2] == pytest.approx(amp * np.cos(W * d[:, 0] + 0.3), abs=1e-9 * amp + 1e-9)
    assert d[:, 3] == pytest.approx(amp * np.sin(W * d[:, 0] + 0.3), abs=1e-9 * amp + 1e-9)
