"""Exudyn runs of the shaft in the stern bearing: statics, friction torque, stave stability, convergence."""

import dataclasses

import numpy as np
import pytest

from rotorbearing.friction.laws import Quadratic
from rotorbearing.multibody.params import LoadCase, MultibodyParams, OperatingParams, StaveParams
from rotorbearing.multibody.loads import GRAVITY_M_S2

pytestmark = pytest.mark.exudyn

#: The staves inside Exudyn's Newton iteration (the reference the partitioned default is checked against).
MONOLITHIC = dict(stave_coupling="monolithic")  # solver settings


def _with(p, **sections):
    """``p`` with fields of its sections replaced, e.g. ``_with(p, solver=MONOLITHIC)``."""
    return dataclasses.replace(p, **{k: dataclasses.replace(getattr(p, k), **v) for k, v in sections.items()})
ZERO = LoadCase(name="zero-load", bearing_pressure_pa=0.0)
LOADED = LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6)


def LinearLaw(mu0=0.15, slope=0.0):
    """mu = mu0 + slope * v (test stand-in: constant for slope = 0), as a library law with a compiled kernel."""
    return Quadratic(c0=mu0, c1=slope, c2=0.0, variable="m_s", name="linear-test")


def _params(load=ZERO, **op):
    return MultibodyParams(load_case=load, operating=OperatingParams(**op))


def _check_run(res):
    """Every run: success, finite signals, no negative segment force."""
    assert res.status == "success", res.message
    for name, arr in res.signals.items():
        assert np.all(np.isfinite(arr)), name
    assert res["normal_force"].min() >= 0.0


@pytest.mark.parametrize("load", [ZERO, LOADED], ids=["zero-load", "0.2mpa"])
def test_static_reactions_add_up_to_weight_plus_load(load):
    """Stern + forward reactions = 1055 kg * 9.81 + p D L (0 or 22.5 kN) within 0.5 %; the moment
    balance about the forward support (lever rule of the shaft as a rigid body, exact in statics for
    small deflections) holds within 0.5 % with the stern reaction at the centroid of the segment
    forces; and that centroid lies inside the bearing, which bounds the stern share between the
    lever-rule values for a reaction at the aft and at the forward end of the bearing."""
    from rotorbearing.multibody.static import solve_static

    p = _params(load)
    r = solve_static(p)
    assert r.converged
    weight = p.shaft.mass_kg * GRAVITY_M_S2
    assert p.shaft.mass_kg == pytest.approx(1055.0, rel=1e-3)
    applied = weight + p.extra_load_n
    total = r.stern_bearing_force_yz_n[1] + r.forward_bearing_force_n[1]
    assert total == pytest.approx(applied, rel=5e-3)
    assert r.stern_bearing_force_n == pytest.approx(r.stern_bearing_force_yz_n[1], rel=1e-6)  # all vertical
    xf = p.forward_support.position_m
    x_c = np.sum(r.segment_forces_n * r.segment_x_m) / r.segment_forces_n.sum()
    moment_load = weight * (0.5 * p.shaft.length_m - xf) + p.extra_load_n * (p.bearing_centre_m - xf)
    assert r.stern_bearing_force_n == pytest.approx(moment_load / (x_c - xf), rel=5e-3)
    b0 = p.bearing_aft_end_m - p.stern_bearing.length_m
    assert b0 <= x_c <= p.bearing_aft_end_m
    assert moment_load / (p.bearing_aft_end_m - xf) <= r.stern_bearing_force_n <= moment_load / (b0 - xf)
    # rigid-shaft lever rule with the reaction at mid-bearing: within 6 % (the centroid shift)
    assert r.stern_bearing_force_n == pytest.approx(moment_load / (p.bearing_centre_m - xf), rel=0.06)
    assert r.relative_residual < 1e-6
    assert r.segment_forces_n.min() >= 0.0
    assert r.eccentricity_m.max() > p.stern_bearing.clearance_m  # the journal rests in the liner


def test_nonlinear_liner_statics_and_a_short_run():
    """Liner exponent 1.5 (documented range [1, 3]; every other test runs p = 1), zero load, liner stiffness
    [N/m^1.5 per m] chosen for the linear law's force at 0.1 mm: the static segment forces are
    k_seg d^1.5 of their own penetrations d = e - c (1e-6; k_seg = stiffness x segment length, d beyond the
    1 um onset), the reactions carry the weight within 0.5 % with residual below 1e-6, and a short
    dynamic run at 87 rpm (0.01 s ramp, 0.005 s settling, 0.01 s record) succeeds with finite signals
    and the weight carried within 5 % (as test_short_run_at_87_rpm for p = 1)."""
    from rotorbearing.multibody.simulate import simulate_multibody
    from rotorbearing.multibody.static import solve_static

    p = _params(ZERO, ramp_s=0.01, settle_s=0.005, record_s=0.01)
    p = _with(p, stern_bearing=dict(liner_exponent=1.5, liner_stiffness_n_m2=5e8 / np.sqrt(1e-4)))
    r = solve_static(p)
    assert r.converged and r.relative_residual < 1e-6
    sb = p.stern_bearing
    k_seg = sb.liner_stiffness_n_m2 * sb.length_m / sb.n_segments
    d = np.asarray(r.eccentricity_m) - sb.clearance_m
    on = np.asarray(r.segment_forces_n) > 0.0
    assert on.sum() >= 2 and d[on].min() > sb.onset_m
    assert np.allclose(np.asarray(r.segment_forces_n)[on], k_seg * d[on] ** 1.5, rtol=1e-6)
    applied = p.shaft.mass_kg * GRAVITY_M_S2
    assert r.stern_bearing_force_yz_n[1] + r.forward_bearing_force_n[1] == pytest.approx(applied, rel=5e-3)
    res = simulate_multibody(p)
    _check_run(res)
    lift = res["forward_bearing_force"][:, 1].mean() + (res["normal_force"] * -res["journal_z"]
                                                        / res["eccentricity"]).sum(axis=1).mean()
    assert lift == pytest.approx(applied, rel=0.05)


def test_steady_sliding_friction_torque_with_held_staves():
    """Staves held, constant mu = 0.15: the mean drive torque equals sum mu F_n R (the friction torque
    from the recorded contact state) within 1 %, and that equals mu R times the total normal force
    (tanh(v_s/v_reg) = 1 at 0.84 m/s). The shaft damping is raised to 1e-3 s so that the torsional
    oscillation excited by the ramp has decayed in the recorded window."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p = _params(LOADED, ramp_s=0.02, settle_s=0.08, record_s=0.04)
    law = LinearLaw(mu0=0.15)
    res = simulate_multibody(_with(p, stave=dict(held=True), solver=MONOLITHIC, shaft=dict(damping_s=1e-3)),
                             law=law)
    _check_run(res)
    assert np.abs(res["stave_x"]).max() < 1e-12
    tf = res["friction_torque"]
    expect = 0.15 * p.shaft.radius_m * res["normal_force_total"]
    assert np.allclose(tf, expect, rtol=1e-6)
    assert res["drive_torque"].mean() == pytest.approx(tf.mean(), rel=1e-2)
    v = res["sliding_speed"]
    assert v.mean() == pytest.approx(87.0 * np.pi * 0.185 / 60.0, rel=1e-2)


def _stave_params(load, zeta, law, t_end_s):
    p = _params(load, ramp_s=0.0, settle_s=0.0, record_s=t_end_s)
    return dataclasses.replace(p, stave=StaveParams(damping_ratio=zeta)), law


def _band(x, fs, lo=1000.0, hi=1700.0):
    from scipy.signal import butter, sosfiltfilt

    return sosfiltfilt(butter(4, [lo, hi], btype="band", fs=fs, output="sos"), x)


@pytest.mark.parametrize("coupling", ["monolithic", "partitioned"])
def test_stave_vibration_decays_with_constant_mu(coupling):
    """Both stave couplings. Constant mu (zero slope) and stave damping ratio 0.02: the stave oscillation excited when the
    friction force steps onto the unloaded staves at t = 0 decays like exp(-zeta omega_n t)
    (omega_n = 2 pi 1350 Hz: 170 1/s, a factor 0.03 over 20 ms). Checked on the 1.0-1.7 kHz band:
    the RMS in 22-30 ms is below 10 % of that in 2-10 ms, and the fitted decay rate is within
    25 % of zeta omega_n (the residual friction damping F_n mu' is zero for a constant mu)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p, law = _stave_params(ZERO, 0.02, LinearLaw(mu0=0.15), 0.03)
    res = simulate_multibody(_with(p, solver=dict(stave_coupling=coupling)), law=law, preload=False)
    _check_run(res)
    t = res.t
    xb = _band(res["stave_x"][:, 0], p.operating.sample_rate_hz)
    rms = lambda a, b: np.sqrt(np.mean(xb[(t >= a) & (t < b)] ** 2))  # noqa: E731
    assert rms(0.022, 0.03) < 0.1 * rms(0.002, 0.01)
    rate = np.log(rms(0.002, 0.006) / rms(0.014, 0.018)) / 0.012
    assert rate == pytest.approx(0.02 * 2 * np.pi * 1350.0, rel=0.25)


@pytest.mark.parametrize("coupling", ["monolithic", "partitioned"])
def test_stave_vibration_grows_at_natural_frequency_with_negative_slope(coupling):
    """Both stave couplings. mu = 0.3 - 0.02 v [v in m/s], stave damping ratio 0.001, zero load (segment 0 carries
    F_n = 3.78 kN): the linearised stave damping c - F_n |dmu/dv| = 4.2 - 75.6 N s/m is negative,
    so the stave vibration grows at sigma = 71.3 / (2 * 0.25 kg) = 143 1/s (measured on the
    1.0-1.7 kHz band between 2-6 ms and 34-38 ms; within 20 %: F_n varies by +-10 % with the
    lateral shaft motion) at the stave natural frequency 1350 Hz (spectral peak of the raw signal
    above 500 Hz, last 20 ms, within 5 %)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p, law = _stave_params(ZERO, 0.001, LinearLaw(mu0=0.3, slope=-0.02), 0.04)
    res = simulate_multibody(_with(p, solver=dict(stave_coupling=coupling)), law=law)
    _check_run(res)
    t = res.t
    x = res["stave_x"][:, 0]
    xb = _band(x, p.operating.sample_rate_hz)
    rms = lambda a, b: np.sqrt(np.mean(xb[(t >= a) & (t < b)] ** 2))  # noqa: E731
    fn0 = res.info["static"]["segment_forces_n"][0]
    m, _, c = p.stave_modal()
    sigma = (fn0 * 0.02 - c) / (2.0 * m)
    rate = np.log(rms(0.034, 0.038) / rms(0.002, 0.006)) / 0.032
    assert rate == pytest.approx(sigma, rel=0.2)
    sel = t >= 0.02
    xs = x[sel] - np.polyval(np.polyfit(t[sel], x[sel], 1), t[sel])
    n = 16 * len(xs)
    spec = np.abs(np.fft.rfft(xs * np.hanning(len(xs)), n))
    f = np.fft.rfftfreq(n, 1.0 / p.operating.sample_rate_hz)
    above = f > 500.0
    f_peak = f[above][np.argmax(spec[above])]
    assert f_peak == pytest.approx(p.stave.natural_frequency_hz, rel=0.05)


def test_step_size_convergence_of_mean_stern_force():
    """Monolithic model (best-fit law, stick-slip at 87 rpm, zero load): the mean stern-bearing force over
    the recorded window changes by less than 0.5 % between steps of 2e-5 and 1e-5 s (it is dominated
    by the static share of the weight, 5.46 kN; the dynamic part is resolved to a few percent)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    means = []
    for step in (2e-5, 1e-5):
        p = _params(ZERO, ramp_s=0.01, settle_s=0.005, record_s=0.01)
        p = dataclasses.replace(p, solver=dataclasses.replace(p.solver, step_s=step))
        res = simulate_multibody(_with(p, solver=MONOLITHIC))
        _check_run(res)
        means.append(res["normal_force_total"].mean())
    assert means[1] == pytest.approx(means[0], rel=5e-3)


@pytest.mark.parametrize("load", [ZERO, LOADED], ids=["zero-load", "0.2mpa"])
def test_short_run_at_87_rpm(load):
    """A short run of each load case at 87 rpm with the default law ends with status success, finite
    signals of the documented shapes and units, and non-negative segment forces."""
    from rotorbearing.multibody.simulate import SIGNAL_UNITS, simulate_multibody

    p = _params(load, ramp_s=0.01, settle_s=0.005, record_s=0.01)
    res = simulate_multibody(p)
    _check_run(res)
    n = len(res.t)
    assert n == pytest.approx(0.01 * p.operating.sample_rate_hz + 1, abs=1)
    for name in ("journal_y", "journal_z", "normal_force", "sliding_speed", "friction_force", "stave_a"):
        assert res[name].shape == (n, 6)
    assert res["forward_bearing_force"].shape == (n, 2)
    assert set(res.units) == set(SIGNAL_UNITS) == set(res.signals)
    # the mean vertical reactions carry the weight (+ load) within 5 % in a short dynamic window
    applied = p.shaft.mass_kg * GRAVITY_M_S2 + p.extra_load_n
    lift = res["forward_bearing_force"][:, 1].mean() + (res["normal_force"] * -res["journal_z"]
                                                        / res["eccentricity"]).sum(axis=1).mean()
    assert lift == pytest.approx(applied, rel=0.05)


def test_failing_run_returns_result_not_exception():
    """A run stopped by its wall-time limit returns status "failed" with t_fail, no exception."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p = _params(ZERO, ramp_s=0.01, settle_s=0.0, record_s=0.01)
    res = simulate_multibody(p, max_wall_s=0.0)
    assert res.status == "failed"
    assert res.t_fail is not None and res.t_fail < 0.01


# ----------------------------------------------------------------------------- partitioned staves
PARTITIONED = dict(stave_coupling="partitioned")


def _fiv_metrics(res):
    """Stave amplitude (half peak-to-peak), friction-band (1.1-1.6 kHz) peak of stave_a and its frequency,
    dominant stave frequency (spectral peak of stave_x above 100 Hz), all as means over the staves; mean
    stern-bearing force and mean friction torque."""
    from rotorbearing.analysis.fiv_metrics import band_metrics

    x, a, t = res["stave_x"], res["stave_a"], res.t
    fs = 1.0 / (t[1] - t[0])
    bm = [band_metrics(t, a[:, i]) for i in range(a.shape[1])]
    f_dom = []
    for i in range(x.shape[1]):
        xs = x[:, i] - x[:, i].mean()
        n = 16 * len(xs)
        spec = np.abs(np.fft.rfft(xs * np.hanning(len(xs)), n))
        f = np.fft.rfftfreq(n, 1.0 / fs)
        f_dom.append(f[f > 100.0][np.argmax(spec[f > 100.0])])
    return {
        "amplitude": float(np.mean(0.5 * (x.max(axis=0) - x.min(axis=0)))),
        "band_peak": float(np.mean([b["band_peak"] for b in bm])),
        "band_peak_hz": float(np.mean([b["band_peak_hz"] for b in bm])),
        "f_dominant": float(np.mean(f_dom)),
        "mean_force": float(res["normal_force_total"].mean()),
        "mean_torque": float(res["friction_torque"].mean()),
    }


@pytest.mark.parametrize("load", [ZERO, LOADED], ids=["zero-load", "0.2mpa"])
def test_partitioned_staves_match_monolithic(load):
    """87 rpm, best-fit law, ramp 0.02 + settle 0.02 s, 0.05 s recorded: the partitioned stave scheme
    (staves sub-stepped between shaft steps, friction coefficient lagged one step) against the monolithic
    model. Tolerances against what the monolithic model itself moves by (benchmarks/README.md: 2-6 %
    between v_reg 5e-3 and 1e-2, about 1 % between steps 1e-5 and 2e-5, T_f by 0.8 %): stave amplitude
    and friction-band peak within 3 %, band-peak and dominant stave frequencies within 2 %, mean stern
    force within 1 %, mean friction torque within 2 %. Measured (2e-5 s): 0.2 MPa amplitude -0.04 %,
    band peak -0.8 %, frequencies 0.0/-0.1 %, force 0.00 %, torque -0.1 %; zero-load +0.5 %, +0.8 %,
    0.0/-0.04 %, +0.04 %, torque -1.6 % (+0.07 % at 1e-5 s: the one-step lag of the friction coefficient)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p = _params(load, ramp_s=0.02, settle_s=0.02, record_s=0.05)
    mono = simulate_multibody(_with(p, solver=MONOLITHIC))
    part = simulate_multibody(_with(p, solver=PARTITIONED))
    _check_run(mono)
    _check_run(part)
    assert part.settings["build"]["stave_coupling"] == "partitioned"
    for name in ("stave_x", "stave_v", "stave_a", "normal_force", "friction_force"):
        assert part[name].shape == mono[name].shape
    assert part.units == mono.units
    a, b = _fiv_metrics(mono), _fiv_metrics(part)
    assert b["amplitude"] == pytest.approx(a["amplitude"], rel=0.03)
    assert b["band_peak"] == pytest.approx(a["band_peak"], rel=0.03)
    assert b["band_peak_hz"] == pytest.approx(a["band_peak_hz"], rel=0.02)
    assert b["f_dominant"] == pytest.approx(a["f_dominant"], rel=0.02)
    assert b["mean_force"] == pytest.approx(a["mean_force"], rel=0.01)
    assert b["mean_torque"] == pytest.approx(a["mean_torque"], rel=0.02)
    # the point of the scheme: no stick-slip in the shaft's Newton iteration. The partitioned shaft
    # takes exactly the nominal steps (not one cut); the monolithic model cuts steps at the stick-slip
    # transitions (measured 24 % / 85 % more steps at zero load / 0.2 MPa with Newton contractivity
    # 0.02, 27 % / 96 % with Exudyn's 0.5) and needs many more Newton iterations
    nominal = int(round((p.operating.ramp_s + p.operating.settle_s + p.operating.record_s) / p.solver.step_s)) + 1
    assert part.info["steps"] == nominal
    assert mono.info["steps"] > 1.2 * nominal
    assert part.info["newton_iterations"] < 0.7 * mono.info["newton_iterations"]


def test_partitioned_macro_step_converges():
    """Partitioned scheme, 0.2 MPa, 87 rpm (same window as above): halving the shaft step (2e-5 -> 1e-5 s)
    changes the stave amplitude by less than 2 % and the friction-band peak by less than 3 % (the
    monolithic model moves by 0.1 % / 1.1 % for the same halving, benchmarks/README.md)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    out = []
    for step in (2e-5, 1e-5):
        p = _params(LOADED, ramp_s=0.02, settle_s=0.02, record_s=0.05)
        p = dataclasses.replace(p, solver=dataclasses.replace(p.solver, step_s=step))
        res = simulate_multibody(_with(p, solver=PARTITIONED))
        _check_run(res)
        out.append(_fiv_metrics(res))
    assert out[1]["amplitude"] == pytest.approx(out[0]["amplitude"], rel=0.02)
    assert out[1]["band_peak"] == pytest.approx(out[0]["band_peak"], rel=0.03)


def _load_weighted_amplitude(res):
    """Stave amplitude (half peak-to-peak) averaged over the segments with their mean normal force as
    weight [m]: a measure that does not depend on how many segments the bearing is cut into."""
    x = res["stave_x"]
    amp = 0.5 * (x.max(axis=0) - x.min(axis=0))
    w = res["normal_force"].mean(axis=0)
    return float((amp * w).sum() / w.sum())


@pytest.mark.parametrize(
    "coarse, fine",
    [({"stern_bearing": {"n_segments": 6}}, {"stern_bearing": {"n_segments": 12}}),
     ({"shaft": {"n_elements": 10}}, {"shaft": {"n_elements": 40}})],
    ids=["segments-6-12", "elements-10-40"],
)
def test_mesh_convergence_of_bearing_force_and_stave_amplitude(coarse, fine):
    """0.2 MPa, 87 rpm, stick-slip: refining the contact segments (6 -> 12; the stave is defined per
    bearing length, so only the contact discretisation changes) or the shaft (10 -> 40 elements) moves
    the mean stern-bearing force by < 0.5 % (a lever balance of a distributed load, discretisation error
    O(h^2): measured 0.07 % and 0.01 %) and the load-weighted stave amplitude by < 2 % (the model's
    numerical floor: v_reg 5e-3 vs 1e-2 moves it by 2 %; measured 0.05 % and 0.1 %)."""
    from rotorbearing.multibody.params import multibody_params_from_dict
    from rotorbearing.multibody.simulate import simulate_multibody

    base = _params(LOADED, ramp_s=0.02, settle_s=0.02, record_s=0.05)
    runs = []
    for table in (coarse, fine):
        res = simulate_multibody(multibody_params_from_dict(table, base=base))
        _check_run(res)
        runs.append(res)
    a, b = runs
    assert b["normal_force_total"].mean() == pytest.approx(a["normal_force_total"].mean(), rel=5e-3)
    assert _load_weighted_amplitude(b) == pytest.approx(_load_weighted_amplitude(a), rel=0.02)
