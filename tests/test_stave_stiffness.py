"""Load-dependent stave stiffness k(p) = k_ref (p / p_ref)^beta."""

import dataclasses

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.friction.laws import Quadratic
from rotorbearing.multibody.params import MultibodyParams, StaveParams

CONSTANT_MU = Quadratic(c0=0.15, c1=0.0, c2=0.0, variable="m_s", name="constant-test")
AREA = 0.608 / 6 * 0.185  # one default segment's projected area [m^2]


def test_stiffness_law_reference_point_and_scaling():
    """k(p_ref) = k_ref and k(2 p) = 2^beta k(p) (the definition k_ref (p / p_ref)^beta); the floor at
    1 % of p_ref for p = 0 and below; beta = 0 gives exactly 1 at any pressure."""
    for beta in (0.0, 1.0 / 3.0, 0.5, 1.0):
        st = StaveParams(stiffness_pressure_exponent=beta)
        assert st.stiffness_factor(st.reference_pressure_pa) == 1.0
        for p in (0.03e6, 0.2e6, 0.7e6):
            assert st.stiffness_factor(2 * p) == pytest.approx(2.0**beta * st.stiffness_factor(p), rel=1e-14)
        assert st.stiffness_factor(0.0) == pytest.approx(0.01**beta, rel=1e-14)
        assert st.stiffness_factor(-5.0) == st.stiffness_factor(0.0)
    assert StaveParams().stiffness_factor(1e5) == 1.0
    assert StaveParams().reference_pressure_pa == 0.2e6


@pytest.mark.parametrize("beta", [-0.1, 1.5, float("nan")])
def test_bad_exponent_is_refused_naming_parameter_and_range(beta):
    """beta outside [0, 1] (or not finite): ParameterError naming stave.stiffness_pressure_exponent."""
    with pytest.raises(ParameterError, match=r"stave\.stiffness_pressure_exponent.*\[0, 1\]"):
        StaveParams(stiffness_pressure_exponent=beta)


def test_bad_reference_pressure_is_refused():
    with pytest.raises(ParameterError, match=r"stave\.reference_pressure_pa"):
        StaveParams(reference_pressure_pa=0.0)


def test_monolithic_coupling_refuses_load_dependent_stiffness():
    """beta != 0 with solver.stave_coupling = "monolithic": ParameterError naming both fields."""
    p = MultibodyParams(stave=StaveParams(stiffness_pressure_exponent=0.5))
    with pytest.raises(ParameterError, match=r"stave\.stiffness_pressure_exponent.*solver\.stave_coupling"):
        dataclasses.replace(p, solver=dataclasses.replace(p.solver, stave_coupling="monolithic"))


def _free_decay(beta, fn, x0=0.0, t_end_s=0.02, H=2e-5, fs=2e6):
    """One default stave fed constant inputs: normal force fn [N] on one segment, surface speed 3 m/s
    (always sliding, mu = 0.15 constant: a constant friction force 0.15 fn), released at x0 from rest.
    Returns t, x, v and the stave's (m, k_ref, c_ref)."""
    from rotorbearing.multibody.stave_stepper import StaveSubstepper

    m, k, c = MultibodyParams().stave_modal()
    law = CONSTANT_MU if fn > 0.0 else None
    st = StaveSubstepper([0], m, k, c, law, 1e-2, segment_area_m2=AREA, tol_v_m_s=1e-6,
                         stiffness_pressure_exponent=beta, reference_pressure_pa=0.2e6)
    n = int(round(t_end_s * fs)) + 1
    st.set_samples(0.0, fs, n)
    st.x[:] = x0
    st.start(0.0, [fn], [3.0])
    for t1 in np.arange(H, t_end_s + 0.5 * H, H):
        st.advance(t1, [fn], [3.0])
    t, x, v, _ = st.history()
    return t, x[:, 0], v[:, 0], (m, k, c)


def _frequency_and_damping(t, y):
    """Damped frequency [Hz] from the upward zero crossings of y (linear interpolation) and the damping
    ratio from the logarithmic decrement of successive maxima."""
    i = np.nonzero((y[:-1] < 0.0) & (y[1:] >= 0.0))[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    f_d = (len(tc) - 1) / (tc[-1] - tc[0])
    peaks = np.array([y[a:b].max() for a, b in zip(i[:-1], i[1:])])
    delta = np.log(peaks[0] / peaks[-1]) / (len(peaks) - 1)
    return f_d, delta / np.sqrt(4 * np.pi**2 + delta**2)


@pytest.mark.parametrize("beta", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("p_mpa", [0.05, 0.2, 0.4])
def test_free_decay_frequency_and_damping_follow_closed_form(beta, p_mpa):
    """Constant N = p A and constant friction 0.15 N: the stave rings about x_eq = 0.15 N / k(p) at the
    closed-form damped frequency f_n (p / p_ref)^(beta / 2) sqrt(1 - zeta^2), f_n = 1350 Hz, within 0.3 %
    (measured at most 0.1 %: the phase error of the trapezoidal rule at tol_v 1e-6 m/s), with the damping
    ratio held at 0.02 within 3 % (log decrement; the trapezoidal rule adds no numerical damping); the mean
    displacement over whole periods is x_eq within 2 %."""
    st = StaveParams(stiffness_pressure_exponent=beta)
    fn = p_mpa * 1e6 * AREA
    t, x, v, (m, k, c) = _free_decay(beta, fn)
    r = st.stiffness_factor(p_mpa * 1e6)
    assert r == pytest.approx((p_mpa / 0.2) ** beta, rel=1e-12)
    x_eq = 0.15 * fn / (k * r)
    assert np.all(np.isfinite(x)) and np.all(v < 3.0)  # always sliding
    f_d, zeta = _frequency_and_damping(t, x - x_eq)
    f_closed = 1350.0 * (p_mpa / 0.2) ** (beta / 2) * np.sqrt(1 - 0.02**2)
    assert f_d == pytest.approx(f_closed, rel=3e-3)
    assert zeta == pytest.approx(0.02, rel=0.03)
    i = np.nonzero((x[:-1] < x_eq) & (x[1:] >= x_eq))[0]
    assert x[i[0]:i[-1]].mean() == pytest.approx(x_eq, rel=0.02)  # rings about the closed-form equilibrium


@pytest.mark.parametrize("beta", [0.5, 1.0])
def test_out_of_contact_stave_keeps_floor_stiffness_no_nan(beta):
    """N = 0 (stave out of contact, no friction): released at 1 um it rings at the floor frequency
    f_n 0.01^(beta / 2) (p floored at 1 % of p_ref; 135 Hz for beta = 1) within 0.5 % (measured 0.02 %),
    finite throughout."""
    t, x, v, _ = _free_decay(beta, 0.0, x0=1e-6, t_end_s=0.05)
    assert np.all(np.isfinite(x)) and np.all(np.isfinite(v))
    f_d, zeta = _frequency_and_damping(t, x)
    assert f_d == pytest.approx(1350.0 * 0.01 ** (beta / 2) * np.sqrt(1 - 0.02**2), rel=5e-3)
    assert zeta == pytest.approx(0.02, rel=0.03)


def _identified_stave_frequencies(beta, load_pa):
    """Exudyn run at 87 rpm (ramp 0.01 s, 0.01 s recorded), best-fit law: each stave's stiffness
    identified from its recorded equation of motion, k x + c v = F_f - m a (least squares over the
    window), as sqrt(k / m) / 2 pi [Hz], and each stave's mean recorded pressure F_n / A [Pa]."""
    from rotorbearing.multibody.params import LoadCase, OperatingParams
    from rotorbearing.multibody.simulate import simulate_multibody

    p = MultibodyParams(load_case=LoadCase(name="0.2mpa" if load_pa else "zero-load", bearing_pressure_pa=load_pa),
                        operating=OperatingParams(ramp_s=0.01, settle_s=0.0, record_s=0.01),
                        stave=StaveParams(stiffness_pressure_exponent=beta))
    res = simulate_multibody(p)
    assert res.status == "success", res.message
    for name, arr in res.signals.items():
        assert np.all(np.isfinite(arr)), name
    m = p.stave_modal()[0]
    x, v, a, ff = res["stave_x"], res["stave_v"], res["stave_a"], res["friction_force"]
    f_id = []
    for j in range(x.shape[1]):
        (k, _), *_ = np.linalg.lstsq(np.stack([x[:, j], v[:, j]], axis=1), ff[:, j] - m * a[:, j], rcond=None)
        f_id.append(np.sqrt(max(k, 0.0) / m) / (2 * np.pi))
    return np.array(f_id), res["normal_force"].mean(axis=0) / (p.segment_length_m * p.shaft.diameter_m)


@pytest.mark.exudyn
@pytest.mark.parametrize("beta", [0.0, 0.5, 1.0])
def test_housing_reaction_uses_the_load_stiffened_stave(beta):
    """The staves' force on the bearing housing (StaveSubstepper.reaction, read when a housing is on) is
    k(p) (x + H v) + c(p) (v + H a) with k(p) = k_ref (max(p, 0.01 p_ref) / p_ref)^beta and c(p) = c_ref
    sqrt(k(p) / k_ref) (damping ratio held), p = the stave's segment forces over their area, H the last
    shaft step: written out here from StaveParams' documented law, to 1e-12, for three staves at about
    0.5, 1 and 2 p_ref and one out of contact (below the floor), after steps that set them moving."""
    from rotorbearing.multibody.stave_stepper import StaveSubstepper

    m, k, c, p_ref, H = 0.25, 1.8e7, 85.0, 0.2e6, 2e-5
    seg = [0, 0, 1, 2, 3]
    st = StaveSubstepper(seg, m, k, c, CONSTANT_MU, 1e-2, segment_area_m2=AREA, stiffness_pressure_exponent=beta,
                         reference_pressure_pa=p_ref)
    st.track_reaction = True
    fn = np.array([0.5, 0.5, 1.0, 2.0, 0.0]) * p_ref * AREA
    w = np.full(5, 0.84)
    st.start(0.0, fn, w)
    for i in range(1, 40):
        st.advance(i * H, fn * (1.0 + 0.1 * np.sin(i)), w)
    fn_end = fn * (1.0 + 0.1 * np.sin(39))
    p = np.array([fn_end[:2].sum() / 2, fn_end[2], fn_end[3], fn_end[4]]) / AREA
    r = (np.maximum(p, 0.01 * p_ref) / p_ref) ** beta
    assert np.abs(st.v[:3]).min() > 1e-3  # the loaded staves move: both terms count
    expect = k * r * (st.x + H * st.v) + c * np.sqrt(r) * (st.v + H * st.a)
    np.testing.assert_allclose(st.reaction, expect, rtol=1e-12, atol=1e-12 * np.abs(expect).max())


def test_exudyn_run_stave_frequency_follows_pressure():
    """beta = 0.5 (and beta = 0 as the control of the identification), 0.2 MPa and zero load, quick window.
    The runs complete with finite signals; the frequency identified from each loaded stave's recorded
    motion (mean pressure above 0.05 MPa) is the closed form 1350 Hz (p_mean / 0.2 MPa)^(beta / 2) within
    3 % (measured at most 0.3 %: p varies over the window, so k(p(t)) is not constant); the most loaded
    stave's frequency rises from zero load (0.195 MPa) to 0.2 MPa (0.43 MPa) by the closed-form ratio
    (p_0.2MPa / p_zero)^(1/4) within 3 % (1.216 closed, 1.220 measured). Loose checks of the wiring:
    the sub-stepper test above checks the frequency itself at 0.1 %."""
    f0, p0 = _identified_stave_frequencies(0.0, 0.2e6)
    assert np.allclose(f0, 1350.0, rtol=0.01)
    f_hi, p_hi = _identified_stave_frequencies(0.5, 0.2e6)
    f_lo, p_lo = _identified_stave_frequencies(0.5, 0.0)
    for f, p in ((f_hi, p_hi), (f_lo, p_lo)):
        loaded = p > 0.05e6
        assert loaded.sum() >= 1
        assert np.allclose(f[loaded], 1350.0 * (p[loaded] / 0.2e6) ** 0.25, rtol=0.03)
    j = int(np.argmax(p_hi))
    assert j == int(np.argmax(p_lo)) and p_hi[j] > 1.5 * p_lo[j]
    assert f_hi[j] / f_lo[j] == pytest.approx((p_hi[j] / p_lo[j]) ** 0.25, rel=0.03)
    assert f_hi[j] > f_lo[j]


@pytest.mark.parametrize("table", ["stiffness_pressure_exponent = 1.5",
                                   "stiffness_pressure_exponent = -0.2"])
def test_cli_bad_exponent_is_exit_2_naming_parameter(tmp_path, capsys, table):
    """A parameter file with beta outside [0, 1]: exit 2, the message names
    stave.stiffness_pressure_exponent and its range; a valid beta with the monolithic coupling: exit 2
    naming both fields."""
    from rotorbearing.cli import main as cli_main

    f = tmp_path / "p.toml"
    f.write_text(f"[stave]\n{table}\n")
    assert cli_main(["static", "--params", str(f)]) == 2
    err = capsys.readouterr().err
    assert "stave.stiffness_pressure_exponent" in err and "[0, 1]" in err
    f.write_text('[stave]\nstiffness_pressure_exponent = 0.5\n[solver]\nstave_coupling = "monolithic"\n')
    assert cli_main(["static", "--params", str(f)]) == 2
    err = capsys.readouterr().err
    assert "stave.stiffness_pressure_exponent" in err and "solver.stave_coupling" in err


@pytest.mark.exudyn
def test_preload_uses_load_dependent_stiffness():
    """A run that starts at speed (ramp 0) with beta = 1 at 0.2 MPa: the staves start at F_f / k(p) at
    their static pressure, so the initial stave accelerations (friction - k(p) x0) / m vanish: below
    1 % of the friction force over m of the most loaded stave (measured 0.013 %; with x0 = F_f / k_ref
    instead, the staves at 0.09-0.43 MPa start with m a up to 1.1 times that friction force)."""
    from rotorbearing.multibody.params import LoadCase, OperatingParams
    from rotorbearing.multibody.simulate import simulate_multibody

    p = MultibodyParams(load_case=LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6),
                        operating=OperatingParams(ramp_s=0.0, settle_s=0.0, record_s=0.001),
                        stave=StaveParams(stiffness_pressure_exponent=1.0))
    res = simulate_multibody(p)
    assert res.status == "success", res.message
    m = p.stave_modal()[0]
    scale = np.abs(res["friction_force"][0]).max() / m
    assert np.abs(res["stave_a"][0]).max() < 0.01 * scale


@pytest.mark.parametrize("beta", [0.0, 0.5, 1.0])
def test_stiffness_factors_follow_the_documented_law(beta):
    """StaveSubstepper.stiffness_factors (the compiled factor of the sub-stepper) against k(p) / k_ref =
    (max(p, 0.01 p_ref) / p_ref)^beta written out here with numpy, p = the stave's segment forces over
    (n_k area): two segments on stave 0, one on stave 1, none on stave 2 (p = 0, the floor), one on stave 3
    out of contact; to 1e-14 (the same arithmetic)."""
    from rotorbearing.multibody.stave_stepper import StaveSubstepper

    p_ref = 0.2e6
    st = StaveSubstepper([0, 0, 1, 3], 0.25, 1.8e7, 85.0, CONSTANT_MU, 1e-2, segment_area_m2=AREA,
                         stiffness_pressure_exponent=beta, reference_pressure_pa=p_ref)
    fn = np.array([0.4, 0.8, 2.5, 0.0]) * p_ref * AREA
    p = np.array([(fn[0] + fn[1]) / 2, fn[2], 0.0, fn[3]]) / AREA
    want = (np.maximum(p, 0.01 * p_ref) / p_ref) ** beta
    np.testing.assert_allclose(st.stiffness_factors(fn), want, rtol=1e-14)
