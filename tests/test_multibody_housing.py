"""The bearing housing: its dynamics, the reactions it receives, and its limits.

References: the damping ratio, damped frequency and receptance of a mass on a spring and damper from
the housing's inputs (mass, stiffness, damping ratio) written out here, measured on the simulated
response (free decay, forced steady state); HousingParams' derived properties are not the reference.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.cli import main as cli_main
from rotorbearing.multibody.bearing_element import BearingKernel
from rotorbearing.multibody.params import HousingParams, MultibodyParams, multibody_params_from_dict


def _harmonic_response(hp, freqs_hz, force_n, t_end_s, fit_s, step_s=2e-5):
    """Housing alone (no shaft) in Exudyn, a force F sin(2 pi f t) on each coordinate (y: freqs_hz[0],
    z: freqs_hz[1]) from rest; complex amplitude X (x = Im(X e^{i w t})) per coordinate from a
    least-squares fit of (sin, cos, 1) over the last ``fit_s`` seconds."""
    import exudyn as exu
    import exudyn.itemInterface as ei

    from rotorbearing.multibody.build import solver_settings
    from rotorbearing.multibody.housing import add_housing

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    hs = add_housing(mbs, hp)
    for j, f in enumerate(freqs_hz):
        m = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=hs.node, coordinate=j))
        w = 2.0 * np.pi * f
        mbs.AddLoad(ei.LoadCoordinate(markerNumber=m, load=0.0,
                                      loadUserFunction=lambda mbs_, t, load, _w=w: force_n * np.sin(_w * t)))
    mbs.Assemble()
    params = MultibodyParams()
    params = dataclasses.replace(params, solver=dataclasses.replace(params.solver, step_s=step_s))
    ss = solver_settings(params, t_end_s)
    mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.GeneralizedAlpha)
    data = np.asarray(mbs.GetSensorStoredData(hs.sensors["q"]), dtype=float)
    t = data[:, 0]
    sel = t >= t_end_s - fit_s
    out = []
    for j, f in enumerate(freqs_hz):
        w = 2.0 * np.pi * f
        A = np.column_stack([np.sin(w * t[sel]), np.cos(w * t[sel]), np.ones(sel.sum())])
        a, b, _ = np.linalg.lstsq(A, data[sel, 1 + j], rcond=None)[0]
        out.append(a + 1j * b)  # a sin + b cos = Im((a + i b) e^{i w t})
    return np.array(out)


def _free_decay(hp, y0_m, t_end_s, step_s=2e-5):
    """Housing alone in Exudyn released from rest at (y0, 2 y0): times [s] and (y, z) [m]."""
    import exudyn as exu

    from rotorbearing.multibody.build import solver_settings
    from rotorbearing.multibody.housing import add_housing

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    hs = add_housing(mbs, hp)
    mbs.SetNodeParameter(hs.node, "initialCoordinates", [y0_m, 2.0 * y0_m])
    mbs.Assemble()
    params = MultibodyParams()
    params = dataclasses.replace(params, solver=dataclasses.replace(params.solver, step_s=step_s))
    mbs.SolveDynamic(solver_settings(params, t_end_s), solverType=exu.DynamicSolverType.GeneralizedAlpha)
    data = np.asarray(mbs.GetSensorStoredData(hs.sensors["q"]), dtype=float)
    return data[:, 0], data[:, 1:3]


def _decay_rate_and_frequency(t, x):
    """sigma [1/s] and damped frequency w_d [rad/s] of a free decay from its maxima (parabolic refinement
    of the three samples around each; sigma from a least-squares line through ln(peak) over time)."""
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]) & (x[1:-1] > 0.0)) + 1
    y0, y1, y2 = x[i - 1], x[i], x[i + 1]
    dt = t[1] - t[0]
    off = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2)
    tp, xp = t[i] + off * dt, y1 - 0.25 * (y0 - y2) * off
    slope = np.polyfit(tp, np.log(xp), 1)[0]
    return -slope, 2.0 * np.pi / np.mean(np.diff(tp))


def test_housing_free_decay_has_the_damping_ratio_it_was_given():
    """The damping ratio of the simulated housing, from its own response: released from rest, each axis
    decays with sigma / sqrt(sigma^2 + w_d^2) = zeta (the logarithmic decrement 2 pi zeta / sqrt(1 -
    zeta^2)) and rings at w_d = w_n sqrt(1 - zeta^2), w_n = sqrt(k / m), computed here from the inputs
    (mass, stiffness, damping_ratio), not from HousingParams' damping property. zeta = 0.05 and 0.2,
    k_y != k_z; within 1 % (zeta) and 0.1 % (w_d): generalized-alpha at 120+ steps per period adds
    algorithmic damping of order (w h)^3 and the peaks are refined by parabolas (measured: zeta within 0.03 %,
    w_d within 0.015 %). A damping written zeta sqrt(k m) instead of 2 zeta sqrt(k m) measures half the ratio."""
    for zeta in (0.05, 0.2):
        hp = HousingParams(enabled=True, mass_kg=300.0, stiffness_y_n_m=5e8, stiffness_z_n_m=1.2e9,
                           damping_ratio=zeta)
        t, q = _free_decay(hp, 1e-6, 0.06 if zeta == 0.05 else 0.02)
        for j, k in enumerate((5e8, 1.2e9)):
            wn = np.sqrt(k / 300.0)
            sigma, wd = _decay_rate_and_frequency(t, q[:, j])
            assert sigma / np.hypot(sigma, wd) == pytest.approx(zeta, rel=0.01), (zeta, j)
            assert wd == pytest.approx(wn * np.sqrt(1.0 - zeta**2), rel=1e-3), (zeta, j)


@pytest.mark.parametrize("freqs", [(205.0, 1300.0), (60.0, 600.0)])
def test_housing_harmonic_response_matches_closed_form_frf(freqs):
    """Housing on its mount, forced harmonically, steady state: the complex amplitude equals the
    closed-form receptance F / (k - m w^2 + i c w) (housing_frf) within 1 % (magnitude of the complex
    difference), at the default housing (300 kg, 5e8 N/m, zeta 0.05: mode at 205 Hz), at resonance
    (205 Hz), on the mass line in the friction band (1300 Hz) and below resonance (60, 600 Hz). Run from
    rest for 0.25 s: the free transient has decayed to exp(-zeta w_n 0.25) < 1e-7."""
    from rotorbearing.multibody.housing import housing_frf

    hp = HousingParams(enabled=True)
    X = _harmonic_response(hp, freqs, 1000.0, 0.25, 0.05)
    ref = np.array([housing_frf(f, hp)[j] for j, f in enumerate(freqs)]) * 1000.0
    # x = Im(X e^{iwt}) for a force Im(F e^{iwt}): X = H F
    err = np.abs(X - ref) / np.abs(ref)
    assert err.max() < 0.01, (X, ref, err)
    # and the receptance written from the inputs alone (300 kg, 5e8 N/m, zeta 0.05, c = 2 zeta sqrt(k m)),
    # so that a damping formula shared by the simulation and housing_frf is checked too
    m, k, zeta = 300.0, 5e8, 0.05
    w = 2 * np.pi * np.asarray(freqs)
    own = 1000.0 / (k - m * w**2 + 2j * zeta * np.sqrt(k * m) * w)
    assert (np.abs(X - own) / np.abs(own)).max() < 0.01, (X, own)


def test_housing_closed_form_frf_limits():
    """housing_frf: static limit 1/k, at w_n the value 1 / (i c w_n), on the mass line -1 / (m w^2)
    (1 % at 20 w_n with zeta 0.05), per axis with different stiffnesses."""
    from rotorbearing.multibody.housing import housing_frf

    hp = HousingParams(enabled=True, stiffness_y_n_m=4e8, stiffness_z_n_m=9e8)
    assert np.allclose(housing_frf(0.0, hp).real, [1 / 4e8, 1 / 9e8], rtol=1e-12)
    fy, fz = hp.natural_frequency_yz_hz
    assert fy == pytest.approx(np.sqrt(4e8 / 300.0) / (2 * np.pi), rel=1e-12)
    # at w_n: 1 / (i c w_n) with c = 2 zeta sqrt(k m) from the inputs: |H| = 1 / (2 zeta k), the peak
    cy = 2 * 0.05 * np.sqrt(4e8 * 300.0)
    assert housing_frf(fy, hp)[0] == pytest.approx(1.0 / (1j * cy * 2 * np.pi * fy), rel=1e-12)
    assert abs(housing_frf(fy, hp)[0]) == pytest.approx(1.0 / (2 * 0.05 * 4e8), rel=1e-12)
    w = 2 * np.pi * 20 * fz
    assert housing_frf(20 * fz, hp)[1] == pytest.approx(-1.0 / (hp.mass_kg * w**2), rel=0.01)


# ----------------------------------------------------------------------------- kernel with a housing
def _kernel_state(held, seed=3):
    """A partitioned element on three Rxyz nodes with six segments and a housing (the last two of 20
    coordinates): the shaft state of the contact tests' element (all segments in contact), the housing
    displaced and moving, given friction coefficients and stave reactions."""
    from tests.test_multibody_contact import _SEG_NODE, CP, LAW, _evaluator

    base, q0, qt0 = _evaluator(seed)
    ev = BearingKernel(3, 6, base.node_ref, _SEG_NODE, base.seg_off, np.arange(6), base.bore, CP, LAW, True,
                       monolithic=False, housing=True, held_staves=held)
    q = np.concatenate([q0[:18], (3e-6, 3e-5)])
    qt = np.concatenate([qt0[:18], (2e-3, -1e-3)])
    rng = np.random.default_rng(seed + 100)
    ev.mu_seg[:] = 0.1 + 0.02 * rng.standard_normal(6)
    ev.stave_reaction[:] = 300.0 * rng.standard_normal(6)
    return ev, q, qt


@pytest.mark.parametrize("held", [True, False])
def test_housing_receives_the_segment_reactions(held):
    """Housing rows of the element force: held staves pass the friction force, so the housing force is
    minus the journal's lateral force (momentum balance, 1e-12); otherwise it is sum F_n n + g t with
    g the given stave reactions (1e-12), evaluated from the contact state relative to the moving bore."""
    ev, q, qt = _kernel_state(held)
    Q = ev.force(q, qt)
    st = ev.state(q[None, :18], qt[None, :18], housing=(q[None, 18:], qt[None, 18:]))
    fn = st.normal_force_n[0]
    assert (fn > 0).all()
    n = st.normal[0]
    t = np.stack([-n[:, 1], n[:, 0]], axis=1)
    shaft_yz = np.array([Q[1:18:6].sum(), Q[2:18:6].sum()])
    if held:
        assert np.allclose(Q[18:], -shaft_yz, rtol=1e-12, atol=1e-9)
    else:
        expect = (fn[:, None] * n + ev.stave_reaction[:, None] * t).sum(axis=0)
        assert np.allclose(Q[18:], expect, rtol=1e-12, atol=1e-9)
    # the bore moves with the housing: moving both journal and housing by the same amount changes nothing
    q2 = q.copy()
    q2[1:18:6] += 1e-5
    q2[18] += 1e-5
    assert np.allclose(ev.force(q2, qt), Q, rtol=1e-9, atol=1e-6 * np.abs(Q).max())


@pytest.mark.parametrize("held", [True, False])
def test_housing_jacobian_matches_finite_differences(held):
    """Jacobian of the element with a housing (rows and columns of the housing coordinates included) vs
    central differences of its force: below 1e-3 of the largest entry, as for the element without a
    housing (only the geometric lever-arm terms are left out)."""
    from tests.test_multibody_contact import _numerical_jacobian

    ev, q, qt = _kernel_state(held)
    for f_q, f_v, h in ((1.0, 0.0, 1e-10), (0.0, 1.0, 1e-7)):
        J = ev.jacobian(q, qt, f_q, f_v)
        Jn = _numerical_jacobian(ev, q, qt, f_q, h)
        assert J.shape == (20, 20)
        assert np.abs(J - Jn).max() < 1e-3 * np.abs(Jn).max()
        assert np.abs(J[18:, :] - Jn[18:, :]).max() < 1e-3 * np.abs(Jn).max()
        assert np.abs(J[:, 18:] - Jn[:, 18:]).max() < 1e-3 * np.abs(Jn).max()


# ----------------------------------------------------------------------------- in the multibody model
def _quick(load_case="0.2mpa", speed=87.0, **housing):
    from rotorbearing.campaign.load_comparison import campaign_params

    over = {"operating": {"ramp_s": 0.01, "settle_s": 0.01, "record_s": 0.02}}
    if housing:
        over["housing"] = housing
    return campaign_params(load_case, speed, "quick", overrides=over)


def test_housing_static_deflection_is_bearing_reaction_over_mount_stiffness():
    """Static equilibrium with a housing: its deflection is the stern bearing's reaction on it over the
    mount stiffness, h = -F / k per axis (1e-6; the housing is linear and friction is off in the static
    solve), and the shaft's force balance still closes (relative residual below 1e-6)."""
    from rotorbearing.multibody.static import solve_static

    p = _quick(enabled=True, stiffness_y_n_m=3e8, stiffness_z_n_m=6e8)
    r = solve_static(p)
    h = np.asarray(r.extra["housing_deflection_yz_m"])
    f = np.asarray(r.stern_bearing_force_yz_n)  # on the shaft; the housing gets -f
    assert f[1] > 2e4
    assert h[1] == pytest.approx(-f[1] / 6e8, rel=1e-6)
    assert abs(h[0] + f[0] / 3e8) <= 1e-6 * abs(h[1])
    assert r.relative_residual < 1e-6


def test_stiff_housing_reduces_to_the_fixed_bore():
    """A housing 1e4 times stiffer than the default (5e12 N/m, deflection ~ 6 nm under 28 kN) gives the
    fixed-bore model: static segment forces within 1e-3 relative, and over a short run at 87 rpm,
    0.2 MPa (stick-slip) the mean bearing force within 0.5 % and the stave amplitude of the most loaded
    segment within 5 % (the friction vibration is chaotic, so only window statistics compare)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    a = simulate_multibody(_quick())
    b = simulate_multibody(_quick(enabled=True, stiffness_y_n_m=5e12, stiffness_z_n_m=5e12))
    assert a.success and b.success
    fa = np.asarray(a.info["static"]["segment_forces_n"])
    fb = np.asarray(b.info["static"]["segment_forces_n"])
    assert np.allclose(fb, fa, rtol=1e-3, atol=1e-3 * fa.max())
    assert b["normal_force_total"].mean() == pytest.approx(a["normal_force_total"].mean(), rel=5e-3)
    j = int(np.argmax(a["normal_force"].mean(axis=0)))
    amp_a, amp_b = (0.5 * np.ptp(r["stave_x"][:, j]) for r in (a, b))
    assert amp_b == pytest.approx(amp_a, rel=0.05)
    assert np.abs(b["housing_z"]).max() < 1e-8


@pytest.mark.parametrize("beta", [0.0, 1.0], ids=["constant-stave", "load-stiffened-stave"])
def test_housing_signals_and_force_balance_in_a_run(beta):
    """A run with the default housing at 87 rpm, 0.2 MPa (stick-slip): the housing signals exist with
    units, and its equation of motion m h'' + c h' + k h = sum_i (F_n,i n_i + g_i t_i), g_i = k_s x_i +
    c_s x_i' (the stave reactions), closes on the recorded signals: residual RMS below 3 % of the RMS
    of the force in y and z (measured 1 %: the reactions enter each shaft step as a first-order
    prediction from its start, and the signals are interpolated from the solver steps), means within
    0.2 % of the mean vertical force. The horizontal acceleration is far above the sensor noise (RMS
    above 1 m/s^2). With load-stiffened staves (beta = 1, as in the load-mechanisms hypotheses H1+H2+H3
    and "all") the reactions are k(p) x + c(p) x', k(p) = k_s max(p, 0.01 p_ref) / p_ref, c(p) = c_s
    sqrt(k(p) / k_s), p = F_n / segment area (one stave per segment), written out here."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p = _quick(enabled=True)
    if beta:
        p = dataclasses.replace(p, stave=dataclasses.replace(p.stave, stiffness_pressure_exponent=beta))
    r = simulate_multibody(p)
    assert r.success
    for name, unit in (("housing_y", "m"), ("housing_v_y", "m/s"), ("housing_a_y", "m/s^2")):
        assert r.units[name] == unit
    _, ks, cs = p.stave_modal()
    e = np.maximum(r["eccentricity"], 1e-12)
    ny, nz = r["journal_y"] / e, r["journal_z"] / e
    area = p.segment_length_m * p.shaft.diameter_m
    p_ref = p.stave.reference_pressure_pa
    ratio = (np.maximum(r["normal_force"] / area, 0.01 * p_ref) / p_ref) ** beta
    if beta:
        assert ratio.max() > 1.5 and ratio.min() < 0.8  # segments at 0.5-2 p_ref: k(p) differs from k_s
    g = ks * ratio * r["stave_x"] + cs * np.sqrt(ratio) * r["stave_v"]
    force = ((r["normal_force"] * ny - g * nz).sum(axis=1), (r["normal_force"] * nz + g * ny).sum(axis=1))
    hp = p.housing
    for j, ax in enumerate("yz"):
        lhs = (hp.mass_kg * r[f"housing_a_{ax}"] + hp.damping_yz_n_s_m[j] * r[f"housing_v_{ax}"]
               + hp.stiffness_yz_n_m[j] * r[f"housing_{ax}"])
        assert np.std(lhs - force[j]) < 0.03 * np.std(force[j])
        assert abs(lhs.mean() - force[j].mean()) < 2e-3 * abs(force[1].mean())
    assert r["housing_a_y"].std() > 1.0


def test_housing_parameters_refused_with_clear_errors(tmp_path):
    """Zero or negative housing mass or stiffness, and a housing with the monolithic coupling or lumped
    staves: ParameterError naming the field; from a parameter file through the CLI: exit 2."""
    with pytest.raises(ParameterError, match=r"housing\.mass_kg = 0 .*\(0, 100000\]"):
        HousingParams(mass_kg=0.0)
    with pytest.raises(ParameterError, match=r"housing\.stiffness_y_n_m"):
        HousingParams(stiffness_y_n_m=-1.0)
    with pytest.raises(ParameterError, match=r"housing\.damping_ratio"):
        HousingParams(damping_ratio=3.0)
    with pytest.raises(ParameterError, match=r"housing\.enabled.*solver\.stave_coupling"):
        multibody_params_from_dict({"housing": {"enabled": True}, "solver": {"stave_coupling": "monolithic"}})
    with pytest.raises(ParameterError, match=r"housing\.enabled.*stave\.lumped"):
        multibody_params_from_dict({"housing": {"enabled": True}, "stave": {"lumped": True}})
    f = tmp_path / "bad.toml"
    f.write_text("[housing]\nenabled = true\nmass_kg = 0.0\n")
    assert cli_main(["static", "--params", str(f)]) == 2
