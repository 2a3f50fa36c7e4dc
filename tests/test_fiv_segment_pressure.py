"""H1 read at the pressure of the analysed segment: the constant-friction reference and the linear damping.

The FIV case judges the stave of the most loaded segment; a pressure-dependent law must be read, for its
reference and for ``c + N dmu/dv``, at that segment's static pressure, not at the bearing mean (48.5 kPa at
zero load, against about 200 kPa on the analysed segment). Expected values: the normalised Hersey law's
formula (:class:`rotorbearing.friction.pressure.HerseyScaled`, Notes) written out in numpy for the best fit
(Stribeck with viscous term), at the pressure computed here from the static result's segment force over
the segment area (0.608 m / 6 x 0.185 m).
"""

import numpy as np
import pytest

import rotorbearing.fiv.case as fiv_case_module
from rotorbearing.friction.fit import best_law
from rotorbearing.friction.pressure import TABLE1_PRESSURE_PA, TABLE1_SEGMENT_FORCES_N

SEGMENT_AREA_M2 = 0.608 / 6 * 0.185


def _hersey_formula(v, p):
    """(mu, dmu/dv) of the normalised Hersey law of the best fit at speed v [m/s] and pressure p [Pa]."""
    b = best_law()

    def g(x):
        return b.mu1 + (b.mu0 - b.mu1) * np.exp(-b.a * x) + b.b * x

    n = np.asarray(TABLE1_SEGMENT_FORCES_N)
    w, p_i = n / n.sum(), n / SEGMENT_AREA_M2

    def mu(vv):
        c = g(vv) / sum(wi * g(vv * TABLE1_PRESSURE_PA / pi) for wi, pi in zip(w, p_i))
        return c * g(vv * TABLE1_PRESSURE_PA / p)

    dv = 1e-6 * v
    return float(mu(v)), float((mu(v + dv) - mu(v - dv)) / (2 * dv))


@pytest.mark.exudyn
def test_h1_reference_and_linear_damping_at_the_analysed_segments_pressure(monkeypatch):
    """Zero load, 87 rpm, friction_law = best_hersey, 20 ms: the reference's constant coefficient is the
    law at v = Omega R and p = N_static[j] / A of the analysed segment j (about 201 kPa), to 1e-12;
    friction_slope_s_m is dmu/dv there (central difference of the formula, 1e-6 relative) and
    linear_damping_n_s_m = c + N_mean dmu/dv. At the old bearing-mean pressure (48.5 kPa) the
    coefficient differs by more than 0.02 (0.082 against 0.108), so the test tells the two apart."""
    from rotorbearing.multibody.params import MultibodyParams, OperatingParams

    made = []
    real = fiv_case_module.constant_law

    def spy(law, v_m_s, p_pa=None):
        out = real(law, v_m_s, p_pa)
        made.append(out)
        return out

    monkeypatch.setattr(fiv_case_module, "constant_law", spy)
    p = MultibodyParams(operating=OperatingParams(speed_rpm=87.0, ramp_s=0.0, settle_s=0.0, record_s=0.02),
                        friction_law="best_hersey")
    s, _ = fiv_case_module.evaluate_fiv_case(p, replay=False)
    assert s.status == "success" and s.reference_status == "success"
    j = s.segment_index
    p_seg = s.static_segment_forces_n[j] / SEGMENT_AREA_M2
    assert 1.9e5 < p_seg < 2.1e5
    v = 87.0 * 2 * np.pi / 60 * 0.185 / 2
    assert s.surface_speed_m_s == pytest.approx(v, rel=1e-12)
    mu_ref, slope_ref = _hersey_formula(v, p_seg)
    assert len(made) == 1
    assert made[0].c0 == pytest.approx(mu_ref, rel=1e-12)
    assert s.friction_slope_s_m == pytest.approx(slope_ref, rel=1e-6)
    assert s.linear_damping_n_s_m == pytest.approx(
        s.stave_damping_n_s_m + s.normal_force_segment.mean_n * slope_ref, rel=1e-6)
    mu_mean_pressure, _ = _hersey_formula(v, s.static_stern_bearing_force_n / (0.608 * 0.185))
    assert abs(mu_mean_pressure - mu_ref) > 0.02


def test_segment_pressure_falls_back_to_the_mean_normal_force():
    """Without a static result, the segment's pressure is its mean recorded normal force over l_seg D."""
    from rotorbearing.multibody.params import MultibodyParams
    from rotorbearing.results import SimulationResult

    nf = np.array([[4000.0, 1000.0], [3000.0, 1200.0]])
    res = SimulationResult(t=np.array([0.0, 1.0]), signals={"normal_force": nf}, units={}, params={},
                           status="success", message="", info={})
    assert fiv_case_module.segment_pressure(MultibodyParams(), res, 0) == pytest.approx(3500.0 / SEGMENT_AREA_M2)
    res.info["static"] = {"segment_forces_n": [3778.0, 1677.0]}
    assert fiv_case_module.segment_pressure(MultibodyParams(), res, 1) == pytest.approx(1677.0 / SEGMENT_AREA_M2)
