"""The compiled reduced model (rotorbearing.kernels.oscillator, rotorbearing.reduced.compiled).

Expected values: the numpy reference right-hand side :meth:`ReducedSystem.rhs` and
normal forces (the same formula, so equal to round-off), scipy's DOP853 at rtol 1e-11
(a converged run), and the closed-form exponent of a linear autonomous oscillator.
"""

import numpy as np
import pytest

from rotorbearing.friction import law_by_name
from rotorbearing.kernels import oscillator as ko
from rotorbearing.reduced.compiled import REPLAY_RTOL, benettin_compiled, integrate_compiled
from rotorbearing.reduced.model import build_reduced, paper_system
from rotorbearing.reduced.normal_force import ConstantNormal, PaperNormal, SampledNormal, SineNormal
from rotorbearing.reduced.params import LinearizedFriction, OscillatorParams, ReducedSolverSettings
from rotorbearing.reduced.solve import simulate_reduced

#: The campaign's default stave (0.25 kg, 1350 Hz, 2 % damping), its surface speed at 87 rpm and its friction
#: regularisation: the values of the load comparison's zero-load 87 rpm case.
STAVE = OscillatorParams(mass_kg=0.25, stiffness_n_m=17987354.020985357, damping_n_s_m=84.82300164692442)
SPEED_M_S = 0.842732229325462
V_REG_M_S = 0.01


#: Projected area of one of six segments (0.608 m / 6 x 0.185 m) [m^2].
SEGMENT_AREA_M2 = 0.608 / 6 * 0.185


def _pressure_table():
    from rotorbearing.friction.pressure import PressureTable

    return PressureTable((5e4, 2e5, 4e5), ((0.1, 0.5, 1.0, 3.0),) * 3,
                         ((0.2, 0.13, 0.11, 0.11), (0.4, 0.22, 0.15, 0.11), (0.5, 0.3, 0.2, 0.12)), outside="clip")


def _recorded_force(t_end_s=0.012, fs=20000.0):
    """A synthetic 'recorded' segment force: mean 3.7 kN with a 76 Hz and a 1.2 kHz component."""
    t = np.arange(0.0, t_end_s, 1.0 / fs)
    n = 3700.0 + 290.0 * np.sin(2 * np.pi * 76.0 * t + 0.7) + 40.0 * np.sin(2 * np.pi * 1200.0 * t)
    return t, n


def _systems():
    law = law_by_name("stribeck_viscous")
    t, n = _recorded_force()
    return {
        "sampled_cubic": build_reduced(STAVE, law, SampledNormal(t, n, interpolation="cubic", unilateral=True),
                                       SPEED_M_S, v_reg_m_s=V_REG_M_S),
        "sampled_linear": build_reduced(STAVE, law, SampledNormal(t, n, interpolation="linear"), SPEED_M_S,
                                        v_reg_m_s=V_REG_M_S),
        "sine_unilateral": build_reduced(STAVE, law, SineNormal(100.0, 300.0, 480.0, 0.7, unilateral=True),
                                         SPEED_M_S, v_reg_m_s=V_REG_M_S),
        "constant": build_reduced(STAVE, law_by_name("paper_eq8"), ConstantNormal(3700.0), SPEED_M_S,
                                  v_reg_m_s=V_REG_M_S),
        "sampled_cubic_hersey": build_reduced(STAVE, law_by_name("stribeck_viscous_hersey"),
                                              SampledNormal(t, n, interpolation="cubic", unilateral=True),
                                              SPEED_M_S, v_reg_m_s=V_REG_M_S, contact_area_m2=SEGMENT_AREA_M2),
        "sine_unilateral_table": build_reduced(STAVE, _pressure_table(), SineNormal(100.0, 3000.0, 480.0, 0.7,
                                               unilateral=True), SPEED_M_S, v_reg_m_s=V_REG_M_S,
                                               contact_area_m2=SEGMENT_AREA_M2),
        "paper_linearized": paper_system(10.0, 10.0),
        "paper_unilateral": build_reduced(OscillatorParams(), LinearizedFriction(0.409, -0.0007),
                                          PaperNormal(1.0, 2.0, 3.0, unilateral=True), 0.83),
    }


@pytest.mark.parametrize("name", list(_systems()))
def test_compiled_rhs_equals_numpy_rhs(name):
    """x'' from the compiled kernel equals ReducedSystem.rhs (the numpy reference) to 1e-12 relative,
    over states that cross stick (x' near v) and times that cover the record and its clamped parts."""
    system = _systems()[name]
    k = system.kernel()
    rng = np.random.default_rng(1)
    t_hi = min(system.normal.valid_time_range_s[1], 5.0)
    ts = np.r_[0.0, t_hi, rng.uniform(0.0, t_hi, 200)]
    scale_x = 1e-4 if system.unit_system == "SI" else 1.0
    for t in ts:
        y = np.array([scale_x * rng.standard_normal(), system.speed_m_s + 0.05 * rng.standard_normal()])
        ref = system.rhs(float(t), y)
        a, n, mu, dmu = ko.stave_acceleration(*k, float(t), y[0], y[1])
        assert a == pytest.approx(float(ref[1]), rel=1e-12, abs=1e-12 * max(abs(float(ref[1])), 1.0))
        assert n == pytest.approx(float(system.normal(float(t))), rel=1e-12, abs=1e-9)
        # the variational slope (what Benettin and Floquet integrate) equals d x'' / d x' by central
        # differences of the compiled acceleration itself (not the model's Jacobian, which reads the same
        # kernel slope): h = 1e-7 of the speed scale, truncation (h^2 / 6 times the third derivative) and
        # round-off (eps |x''| / h) both below 1e-6 of the slope here, also inside the v_reg band
        a22 = -(system.oscillator.damping_n_s_m + n * dmu) / system.oscillator.mass_kg
        h = 1e-7 * max(abs(system.speed_m_s), 1.0)
        fd = (ko.stave_acceleration(*k, float(t), y[0], y[1] + h)[0]
              - ko.stave_acceleration(*k, float(t), y[0], y[1] - h)[0]) / (2.0 * h)
        assert a22 == pytest.approx(fd, rel=1e-6, abs=1e-6 * max(abs(a), 1.0))


def test_sampled_cubic_scalar_equals_scipy_spline():
    """SampledNormal.scalar (compiled, no scipy call) equals the scipy CubicSpline it was built from to 1e-12."""
    t, n = _recorded_force()
    sn = SampledNormal(t, n, interpolation="cubic")
    for tq in np.linspace(t[0], t[-1], 997):
        assert sn.scalar(float(tq)) == pytest.approx(float(sn(tq)), rel=1e-12)


def test_compiled_replay_accuracy_against_converged_reference():
    """The compiled replay at its default tolerance (REPLAY_RTOL = 1e-8) against scipy DOP853 at rtol 1e-11,
    atol 1e-15 (converged: rtol 1e-10 differs from it by 2e-9 of the peak-to-peak), on a 12 ms stick-slip
    window of the campaign's stave driven by a sampled force. Measured: displacement within 2e-8 of its
    peak-to-peak, amplitude 1e-9 relative, acceleration 3e-7 of its peak-to-peak (scipy DOP853 at rtol 1e-6,
    the earlier replays: 5e-6 and 2e-6). Asserted with a margin of 50: 1e-6, 5e-8, 1.5e-5."""
    system = _systems()["sampled_cubic"]
    t, _ = _recorded_force()
    ref = simulate_reduced(system, (0.0, 0.0), ReducedSolverSettings(t_end_s=float(t[-1]), method="reference", rtol=1e-11,
                                                             atol=1e-15, n_samples=t.size))
    run = integrate_compiled(system, (0.0, 0.0), t)
    assert ref.status == run.status == "success"
    np.testing.assert_allclose(ref.t, run.t, rtol=0, atol=1e-15)
    ptp = np.ptp(ref["x"])
    assert np.ptp(ref["xdot"]) > 1.5 * SPEED_M_S  # stick-slip: the stave reaches the belt speed
    assert np.max(np.abs(run.x - ref["x"])) <= 1e-6 * ptp
    amp_ref = 0.5 * np.ptp(ref["x"][t.size // 2:])
    assert 0.5 * np.ptp(run.x[t.size // 2:]) == pytest.approx(amp_ref, rel=5e-8)
    # the equation's own acceleration at the samples
    acc = (ref["normal_force"] * ref["mu"] - STAVE.damping_n_s_m * ref["xdot"]
           - STAVE.stiffness_n_m * ref["x"]) / STAVE.mass_kg
    assert np.max(np.abs(run.acceleration - acc)) <= 1.5e-5 * np.ptp(acc)
    assert REPLAY_RTOL == 1e-8


def test_compiled_integrator_matches_reference_on_paper_system():
    """Paper eq (10) (linear, smooth) over 20 s: rtol 1e-10 is within 1e-8 of a DOP853 rtol 1e-12 run."""
    s = paper_system(10.0, 10.0)
    t = np.linspace(0.0, 20.0, 2001)
    ref = simulate_reduced(s, [0.1, 0.1], ReducedSolverSettings(t_end_s=20.0, method="reference", rtol=1e-12, atol=1e-14,
                                                         n_samples=t.size))
    run = integrate_compiled(s, [0.1, 0.1], t, rtol=1e-10, atol=1e-14)
    assert np.max(np.abs(run.x - ref["x"])) < 1e-8


def test_divergent_run_stops_at_threshold():
    """A negatively damped linear oscillator (c + N q_s < 0) exceeds x_max and stops there as divergent."""
    s = build_reduced(OscillatorParams(1.0, 1.0, 0.0), LinearizedFriction(0.0, -0.5), ConstantNormal(1.0), 1.0)
    t = np.linspace(0.0, 200.0, 2001)
    run = integrate_compiled(s, [0.1, 0.0], t, x_max=1e3)
    assert run.status == "divergent"
    assert run.t.size < t.size
    # |x| ~ 0.1 exp(0.25 t): reaches 1e3 near t = 4 ln(1e4) = 36.8 s
    assert 30.0 < run.t_stop_s < 40.0
    assert np.max(np.abs(run.x)) <= 1e3


def test_benettin_exponent_of_linear_oscillator():
    """Constant N and linear friction: x'' + 2 zeta x' + x = const, whose exponent is Re(lambda) = -zeta
    (here zeta = 0.1); Benettin over 400 s, renormalised every 1 s, within 2e-3."""
    s = build_reduced(OscillatorParams(1.0, 1.0, 0.1), LinearizedFriction(0.4, 0.1), ConstantNormal(1.0), 0.83)
    lam, hist = benettin_compiled(s, [0.1, 0.0], t_transient=1.0, t_total=400.0, dt_renorm=1.0, rtol=1e-10)
    assert hist["message"] == "ok" and hist["n_renorm"] == 400
    assert lam == pytest.approx(-0.1, abs=2e-3)


def _fd_jacobian(f, h=1e-2):
    """Central-difference Jacobian of ``f(t, y)`` (exact to round-off for a right-hand side affine in y)."""
    def jac(t, y):
        y = np.asarray(y, dtype=float)
        return np.column_stack([(np.asarray(f(t, y + h * e)) - np.asarray(f(t, y - h * e))) / (2 * h)
                                for e in np.eye(y.size)])
    return jac


def test_benettin_equals_scipy_benettin():
    """The compiled variational Benettin equals analysis.lyapunov.largest_lyapunov_ode (scipy, variational,
    the same seed and renormalisation times) on the forced paper system to 1e-6 relative. scipy's
    variational equation uses a central-difference Jacobian of the numpy right-hand side, not the model's
    Jacobian (which reads the same friction slope as the compiled run): eq. (10) is affine in y, so the
    differences are exact apart from round-off (eps / h = 1e-14 at h = 1e-2)."""
    from rotorbearing.analysis.lyapunov import largest_lyapunov_ode

    s = paper_system(10.0, 10.0)
    assert s.is_linear  # linearised friction: eq. (10) is affine in y
    f = s.rhs_scalar()
    lam_c, _ = benettin_compiled(s, [0.1, 0.1], t_transient=2.0, t_total=20.0, dt_renorm=0.5, rtol=1e-11, atol=1e-14)
    lam_s, _ = largest_lyapunov_ode(f, [0.1, 0.1], 2.0, 20.0, 0.5, jac=_fd_jacobian(f), rtol=1e-11, atol=1e-14)
    assert lam_c == pytest.approx(lam_s, rel=1e-6)


def test_constructors_build_the_one_record():
    """ReducedSystem's constructors give the same record as the functions they stand for: the paper's eq (10)
    values (paper_system), the TOML case fig7 (build_case) and a multibody stave (stave_modal, Omega R, v_reg)."""
    from pathlib import Path

    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.reduced.model import ReducedSystem, build_case
    from rotorbearing.reduced.params import load_cases_toml
    from rotorbearing.units import rpm_to_rad_s

    a, b = ReducedSystem.from_paper(10.0, 10.0), paper_system(10.0, 10.0)
    assert a.describe() == b.describe()
    toml = Path(__file__).resolve().parents[1] / "models" / "paper_reduced.toml"
    name = next(iter(load_cases_toml(toml)))
    assert ReducedSystem.from_toml(toml, name).describe() == build_case(load_cases_toml(toml)[name]).describe()
    params = campaign_params("zero-load", 87.0, "default")
    s = ReducedSystem.from_multibody_stave(params, law_by_name("stribeck_viscous"), ConstantNormal(1.0))
    m, k, c = params.stave_modal()
    assert (s.oscillator.mass_kg, s.oscillator.stiffness_n_m, s.oscillator.damping_n_s_m) == (m, k, c)
    assert s.speed_m_s == float(rpm_to_rad_s(87.0)) * params.shaft.radius_m
    assert s.v_reg_m_s == params.solver.friction_v_reg_m_s


def test_reduced_model_passes_the_contact_pressure():
    """With a pressure-dependent law the reduced model evaluates mu at p = N / A: the compiled x'' at
    N = 3700 N on a segment (A = 0.01875 m^2, p = 197 kPa) equals (N mu_base(|v_r| p_ref / p)
    tanh(v_r / v_reg) - c x' - k x) / m (Hersey closed form) to 1e-12; the multibody stave gets the
    segment area l_seg D; a pressure-dependent law without an area is refused (naming contact_area_m2);
    a load-independent law gives the same x'' with or without the area (bit for bit)."""
    from rotorbearing._validation import ParameterError
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.friction.pressure import TABLE1_PRESSURE_PA, HerseyScaled
    from rotorbearing.reduced.model import ReducedSystem

    base = law_by_name("stribeck_viscous")
    h = HerseyScaled(base, bearing_pressures_pa=())  # the plain Hersey law, whose closed form is written out
    s = build_reduced(STAVE, h, ConstantNormal(3700.0), SPEED_M_S, v_reg_m_s=V_REG_M_S,
                      contact_area_m2=SEGMENT_AREA_M2)
    p = 3700.0 / SEGMENT_AREA_M2
    for xd in (0.0, 0.3, SPEED_M_S - 1e-3, SPEED_M_S + 0.2):
        vr = SPEED_M_S - xd
        mu = float(base.mu(abs(vr) * TABLE1_PRESSURE_PA / p)) * np.tanh(vr / V_REG_M_S)
        ref = (3700.0 * mu - STAVE.damping_n_s_m * xd - STAVE.stiffness_n_m * 1e-5) / STAVE.mass_kg
        a, _, _, _ = ko.stave_acceleration(*s.kernel(), 0.0, 1e-5, xd)
        assert a == pytest.approx(ref, rel=1e-12)
    with pytest.raises(ParameterError, match="contact_area_m2"):
        build_reduced(STAVE, h, ConstantNormal(3700.0), SPEED_M_S, v_reg_m_s=V_REG_M_S)
    params = campaign_params("zero-load", 87.0, "default")
    ms = ReducedSystem.from_multibody_stave(params, h, ConstantNormal(3700.0))
    assert ms.contact_area_m2 == params.segment_length_m * params.shaft.diameter_m
    with_area = build_reduced(STAVE, base, ConstantNormal(3700.0), SPEED_M_S, v_reg_m_s=V_REG_M_S,
                              contact_area_m2=SEGMENT_AREA_M2)
    without = build_reduced(STAVE, base, ConstantNormal(3700.0), SPEED_M_S, v_reg_m_s=V_REG_M_S)
    for xd in (0.0, 0.5, 0.84):
        assert ko.stave_acceleration(*with_area.kernel(), 0.0, 1e-5, xd) == \
            ko.stave_acceleration(*without.kernel(), 0.0, 1e-5, xd)


def test_benettin_run_records_the_replay():
    """benettin_compiled(t_eval=...) records the state of its variational run, which the FIV replays use
    as the sine-fit and constant-force replays: over a 0.2 s window of a 0.2 MPa, 43 rpm stave (sine and
    constant normal force) it equals the plain compiled replay at the same rtol to 1e-5 of the
    peak-to-peak displacement (measured 2e-6: the two runs take different steps, the tangent vector
    enters the Benettin run's error control) and the amplitude to 1e-6 relative."""
    from rotorbearing.multibody.build import resolve_friction_law
    from rotorbearing.multibody.params import LoadCase, MultibodyParams, OperatingParams
    from rotorbearing.reduced.compiled import benettin_compiled, integrate_compiled
    from rotorbearing.reduced.model import ReducedSystem
    from rotorbearing.reduced.normal_force import ConstantNormal, SineNormal

    p = MultibodyParams(load_case=LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6),
                        operating=OperatingParams(speed_rpm=43.0))
    law = resolve_friction_law("best")
    tt = np.arange(4001) / 20000.0
    for normal in (SineNormal(7900.0, 300.0, 2 * np.pi * 73.0, 0.3, unilateral=True), ConstantNormal(7900.0)):
        s = ReducedSystem.from_multibody_stave(p, law, normal)
        a = integrate_compiled(s, (2e-4, 0.0), tt)
        lam, hist = benettin_compiled(s, (2e-4, 0.0), t_transient=0.02, t_total=0.2, dt_renorm=1e-3, t_eval=tt)
        b = hist["run"]
        assert a.status == b.status == "success" and np.isfinite(lam)
        assert np.allclose(b.t, tt)
        assert np.abs(a.x - b.x).max() < 1e-5 * np.ptp(a.x)
        amp_a, amp_b = np.ptp(a.x[2000:]), np.ptp(b.x[2000:])
        assert amp_b == pytest.approx(amp_a, rel=1e-6)
