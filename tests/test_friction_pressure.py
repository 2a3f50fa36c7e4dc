"""Friction that depends on the contact pressure: the Hersey law, the table law mu(v, p), p = 0, bad input.

Expected values come from closed forms (the Hersey identity, the chain rule, linear interpolation
between the table's curves, scipy's PchipInterpolator), from the Table 1 fits of
tests/test_friction.py (rms 0.007609 of the best fit, stribeck_viscous), or from Table 1 itself
(models/table1_friction.csv) for the bearing-level normalisation (the force-weighted mean of the
local coefficients over the 0.2 MPa load case's static segment pressures is Table 1).
"""

import json

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from rotorbearing._validation import ParameterError
from rotorbearing.cli import main
from rotorbearing.friction.base import signed_coefficient
from rotorbearing.friction.fit import (
    HERSEY_LAW_NAMES,
    LAW_NAMES,
    best_law,
    hersey_law,
    law_by_name,
)
from rotorbearing.friction.pressure import (
    LOAD_CASE_PRESSURES_PA,
    TABLE1_PRESSURE_PA,
    TABLE1_SEGMENT_FORCES_N,
    HerseyScaled,
    PressureTable,
    load_pressure_table,
)
from rotorbearing.friction.table import load_table1
from rotorbearing.kernels.friction import (
    FAMILY_HERSEY,
    FAMILY_HERSEY_BEARING,
    FAMILY_TABLE_VP,
    law_mu_array,
    signed_mu_array,
)

V = np.concatenate([[0.0, 1e-4, 5e-3], np.linspace(0.05, 6.0, 60)])

#: A small table: three pressures, curves on different speed nodes.
P3 = (5e4, 2e5, 4e5)
VN = ((0.1, 0.3, 0.8, 2.0, 5.0), (0.2, 0.5, 1.0, 3.0, 5.0), (0.1, 0.4, 1.5, 5.0))
MN = ((0.20, 0.15, 0.12, 0.11, 0.12), (0.40, 0.25, 0.15, 0.11, 0.115), (0.50, 0.35, 0.16, 0.12))


def _table(outside="error"):
    return PressureTable(P3, VN, MN, outside=outside)


def _plain(base):
    """The plain Hersey law of ``base`` (no bearing-level normalisation)."""
    return HerseyScaled(base, bearing_pressures_pa=())


# ----------------------------------------------------------------------------- Table 1 reference
def test_table1_reference_pressure_is_the_papers_0_2_mpa():
    """Section 2.2 of the paper lists 'the pressure is 0.2 MPa' with Table 1; the load cases' mean
    pressures are the static stern forces 5455 N and 28196 N over L D = 0.608 x 0.185 m^2."""
    assert TABLE1_PRESSURE_PA == 0.2e6
    assert LOAD_CASE_PRESSURES_PA["zero-load"] == pytest.approx(5455.0 / 0.11248, rel=1e-12)
    assert LOAD_CASE_PRESSURES_PA["0.2mpa"] == pytest.approx(28196.0 / 0.11248, rel=1e-12)


@pytest.mark.parametrize("name", LAW_NAMES)
def test_hersey_at_p_ref_equals_the_table1_fit(name):
    """mu(v, p_ref) of the plain Hersey law is the Table 1 fit itself, bit for bit (x = v p_ref / p_ref = v),
    with the same slope, and a call without a pressure takes p_ref."""
    base = law_by_name(name)
    h = _plain(base)
    assert law_by_name(f"{name}_hersey").base == base
    assert h.kernel()[0] == FAMILY_HERSEY and h.p_ref_pa == TABLE1_PRESSURE_PA
    v = V[V > 0]
    assert np.array_equal(h.mu(v, TABLE1_PRESSURE_PA), base.mu(v))
    assert np.array_equal(h.dmu_dv(v, TABLE1_PRESSURE_PA), base.dmu_dv(v))
    assert np.array_equal(h.mu(v), base.mu(v))


#: The seven speeds of the paper's detection study, 22 ... 141 rpm [rpm].
SEVEN_RPM = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)


def _segment_pressures_pa(forces_n):
    """Static segment pressures N_i / (l_seg D) [Pa], l_seg = 0.608 m / 6, D = 0.185 m (written out)."""
    return np.asarray(forces_n, dtype=float) / (0.608 / 6 * 0.185)


def _bearing_mean(law, v, forces_n):
    """sum_i mu(v, p_i) N_i / sum_i N_i, the coefficient the rig's torque / (R W) measures."""
    n = np.asarray(forces_n, dtype=float)
    p = _segment_pressures_pa(n)
    return sum(ni * np.asarray(law.mu(v, np.full(v.shape, pi))) for ni, pi in zip(n, p)) / n.sum()


def test_hersey_reproduces_table1_at_the_bearing_level_under_0_2_mpa():
    """Table 1 is torque / (R W) at 0.2 MPa, a force-weighted mean over the bearing. The Hersey law of
    the Table 1 interpolant (pchip_hersey), evaluated at each segment's static pressure of the 0.2 MPa
    load case (82 ... 426 kPa, forces 7994 ... 1534 N from the static solver), averaged with the segment
    forces, is Table 1 at each of the 7 speeds within 1e-3 (the normalisation makes it exact up to
    rounding). The plain law (p_ref applied to each local pressure) misses it by more than 0.02
    somewhere, which is what the normalisation fixes."""
    table = load_table1()
    rpm = np.asarray(table.speed_rpm)
    pick = np.isin(rpm, SEVEN_RPM)
    assert pick.sum() == 7
    v, mu_t1 = np.asarray(table.v_m_s)[pick], np.asarray(table.mu)[pick]
    h = law_by_name("pchip_hersey")
    assert h.kernel()[0] == FAMILY_HERSEY_BEARING
    assert np.max(np.abs(_bearing_mean(h, v, TABLE1_SEGMENT_FORCES_N) - mu_t1)) < 1e-3
    assert np.max(np.abs(_bearing_mean(_plain(h.base), v, TABLE1_SEGMENT_FORCES_N) - mu_t1)) > 0.02


def test_hersey_bearing_level_holds_however_the_pressures_spread():
    """The normalisation holds for any static distribution it is given: a steeper spread (one segment
    lifted off, 0 N) and a uniform one; with a uniform distribution at p_ref the law is the plain one
    (C(v) = 1, to 1e-15)."""
    table = load_table1()
    v = np.asarray(table.v_m_s)
    base = law_by_name("pchip")
    for forces in ((12000.0, 8000.0, 5000.0, 2500.0, 700.0, 0.0), (3000.0,) * 6):
        h = HerseyScaled(base, bearing_pressures_pa=tuple(_segment_pressures_pa(forces)))
        assert np.max(np.abs(_bearing_mean(h, v, forces) - np.asarray(table.mu))) < 1e-12
    uniform = HerseyScaled(base, bearing_pressures_pa=(TABLE1_PRESSURE_PA,) * 6)
    assert np.allclose(uniform.mu(v, 1e5), _plain(base).mu(v, 1e5), rtol=1e-15, atol=0)


def test_best_hersey_at_the_bearing_level_has_the_best_fit_rms():
    """The best fit's rms against Table 1 is 0.007609 (test_friction.py); its (normalised) Hersey law
    averaged over the 0.2 MPa load case's static segment forces has the same residuals (the bearing
    level reproduces the fit to 1e-12)."""
    table = load_table1()
    v = np.asarray(table.v_m_s)
    h = hersey_law(best_law())
    mean = _bearing_mean(h, v, TABLE1_SEGMENT_FORCES_N)
    assert np.allclose(mean, best_law().mu(v), rtol=0, atol=1e-12)
    assert np.allclose(h.bearing_mean_mu(v), mean, rtol=0, atol=1e-12)
    res = mean - table.mu
    assert float(np.sqrt(np.mean(res**2))) == pytest.approx(0.007609, abs=2e-6)


def test_normalised_hersey_kernel_equals_its_formula_written_out():
    """FAMILY_HERSEY_BEARING of the best fit (Stribeck + viscous) = C(v) g(v p_ref / p) with
    g(x) = mu1 + (mu0 - mu1) exp(-a x) + b x and C(v) = g(v) / sum_i w_i g(v p_ref / p_i),
    w_i = N_i / sum N (the class docstring's formula, in numpy), to 1e-12; its slopes dmu/dv and
    dmu/dp match central differences of the formula to 1e-6 relative."""
    base = best_law()
    h = hersey_law(base)
    n = np.asarray(TABLE1_SEGMENT_FORCES_N)
    p_i, w = _segment_pressures_pa(n), n / n.sum()

    def g(x):
        return base.mu1 + (base.mu0 - base.mu1) * np.exp(-base.a * x) + base.b * x

    def formula(v, p):
        c = g(v) / sum(wi * g(v * TABLE1_PRESSURE_PA / pi) for wi, pi in zip(w, p_i))
        return c * g(v * TABLE1_PRESSURE_PA / p)

    v = np.linspace(0.1, 4.0, 40)
    for p in (5e4, 2e5, 4.26e5):
        pp = np.full(v.shape, p)
        mu, dmu, dmp = law_mu_array(*h.kernel(), v, pp)
        assert np.allclose(mu, formula(v, p), rtol=1e-12, atol=0)
        dv, dp = 1e-6 * v, 1e-6 * p
        assert np.allclose(dmu, (formula(v + dv, p) - formula(v - dv, p)) / (2 * dv), rtol=1e-6, atol=1e-9)
        assert np.allclose(dmp, (formula(v, p + dp) - formula(v, p - dp)) / (2 * dp), rtol=1e-6, atol=1e-15)


@pytest.mark.exudyn
def test_table1_segment_forces_are_the_static_solution_under_0_2_mpa():
    """TABLE1_SEGMENT_FORCES_N is the static solver's segment forces of the default model under the
    0.2 MPa load case (to 0.1 %; the constant is rounded to 0.01 N)."""
    from rotorbearing.api.params import load_case
    from rotorbearing.multibody.params import MultibodyParams
    from rotorbearing.multibody.static import solve_static

    r = solve_static(MultibodyParams(load_case=load_case("0.2mpa")))
    assert r.converged
    assert np.allclose(r.segment_forces_n, TABLE1_SEGMENT_FORCES_N, rtol=1e-3, atol=0)


def test_load_independent_laws_ignore_the_pressure():
    """Today's laws: mu(v, p) = mu(v) exactly at any p (including 0), dmu/dp = 0."""
    for name in LAW_NAMES:
        law = law_by_name(name)
        v = V[V > 0]
        for p in (0.0, 4.85e4, 2.5e5):
            assert np.array_equal(law.mu(v, p), law.mu(v))
            assert np.array_equal(law.dmu_dp(v, p), np.zeros_like(v))


# ----------------------------------------------------------------------------- Hersey identity
def test_hersey_scaling_identity_and_chain_rule():
    """mu(v, p) = mu_base(v p_ref / p) (the definition, to 1e-15); the Hersey number is invariant:
    mu(l v, l p) = mu(v, p); dmu/dv = mu_base'(x) p_ref / p and dmu/dp = -mu_base'(x) x / p, which a
    central difference in p reproduces to 1e-6 relative."""
    base = best_law()
    h = _plain(base)
    v = np.linspace(0.1, 4.0, 40)
    for p in (LOAD_CASE_PRESSURES_PA["zero-load"], 1e5, LOAD_CASE_PRESSURES_PA["0.2mpa"], 6e5):
        x = v * TABLE1_PRESSURE_PA / p
        assert np.allclose(h.mu(v, p), base.mu(x), rtol=1e-15, atol=0)
        assert np.allclose(h.mu(3.0 * v, 3.0 * p), h.mu(v, p), rtol=1e-14, atol=0)
        assert np.allclose(h.dmu_dv(v, p), base.dmu_dv(x) * TABLE1_PRESSURE_PA / p, rtol=1e-14, atol=0)
        assert np.allclose(h.dmu_dp(v, p), -base.dmu_dv(x) * x / p, rtol=1e-14, atol=0)
        dp = 1e-4 * p
        fd = (h.mu(v, p + dp) - h.mu(v, p - dp)) / (2 * dp)
        assert np.allclose(h.dmu_dp(v, p), fd, rtol=1e-6, atol=1e-16)


def test_hersey_kernel_equals_the_stribeck_formula_written_out():
    """Compiled FAMILY_HERSEY of the best fit (Stribeck with viscous term) = the formula
    mu1 + (mu0 - mu1) exp(-a x) + b x at x = v p_ref / p, signed with tanh(v / v_reg), to 1e-12."""
    base = best_law()
    h = _plain(base)
    code, coef = h.kernel()
    assert code == FAMILY_HERSEY
    v = np.concatenate([-V[::-1], V])
    for p in (3e4, 2e5, 5e5):
        x = np.abs(v) * TABLE1_PRESSURE_PA / p
        m = base.mu1 + (base.mu0 - base.mu1) * np.exp(-base.a * x) + base.b * x
        dm_dx = -base.a * (base.mu0 - base.mu1) * np.exp(-base.a * x) + base.b
        th = np.tanh(v / 1e-2)
        mu, dmu, dmp = signed_mu_array(code, coef, v, np.full(v.shape, p), 1.0 / 1e-2)
        assert np.allclose(mu, m * th, rtol=1e-12, atol=1e-15)
        ref_dv = dm_dx * TABLE1_PRESSURE_PA / p * np.sign(v) * th + m * (1 - th**2) / 1e-2
        assert np.allclose(dmu, ref_dv, rtol=1e-12, atol=1e-12)
        assert np.allclose(dmp, -dm_dx * x / p * th, rtol=1e-12, atol=1e-20)


# ----------------------------------------------------------------------------- table law
def test_table_law_reproduces_its_nodes():
    """At every node (v_i, p_j) the table law returns mu_ij (to 1e-15 absolute)."""
    t = _table()
    for p, vs, ms in zip(P3, VN, MN):
        assert np.allclose(t.mu(np.array(vs), p), ms, rtol=0, atol=1e-15)


def test_table_law_is_pchip_in_v_and_linear_in_p():
    """Between two pressures: mu = (1 - w) P_j(v) + w P_j+1(v) with P_j scipy's PchipInterpolator of
    curve j and w = (p - p_j) / (p_j+1 - p_j); dmu/dp = (P_j+1 - P_j) / (p_j+1 - p_j); dmu/dv the
    interpolated PCHIP derivative. Compiled kernel and formula agree to 1e-12."""
    t = _table()
    code, coef = t.kernel()
    assert code == FAMILY_TABLE_VP
    curves = [PchipInterpolator(vs, ms) for vs, ms in zip(VN, MN)]
    v = np.linspace(0.2, 5.0, 50)
    for j, p in ((0, 1e5), (0, 1.7e5), (1, 3.1e5)):
        w = (p - P3[j]) / (P3[j + 1] - P3[j])
        a, b = curves[j](v), curves[j + 1](v)
        mu, dmu, dmp = law_mu_array(code, coef, v, np.full(v.shape, p))
        assert np.allclose(mu, (1 - w) * a + w * b, rtol=1e-12, atol=1e-15)
        da, db = curves[j].derivative()(v), curves[j + 1].derivative()(v)
        assert np.allclose(dmu, (1 - w) * da + w * db, rtol=1e-10, atol=1e-13)
        assert np.allclose(dmp, (b - a) / (P3[j + 1] - P3[j]), rtol=1e-12, atol=1e-20)
        assert np.allclose(t.mu(v, p), mu, rtol=0, atol=0)


def test_table_law_outside_policies():
    """outside='error': a clear ParameterError naming p_pa or v_m_s and the table's range;
    'clip': the edge values (mu(5 m/s) at p_max for p = 1 MPa; slope 0); 'extrapolate': the end
    segment in p continued, mu(p) = mu_2 + (p - p_2) (mu_2 - mu_1) / (p_2 - p_1)."""
    t = _table()
    with pytest.raises(ParameterError, match=r"p_pa = 1e\+06 Pa is outside the table's pressures \[50000, 400000\]"):
        t.mu(1.0, 1e6)
    with pytest.raises(ParameterError, match=r"v_m_s = 0.1 m/s .* outside the table's speeds \[0.2, 5\]"):
        t.mu(0.1, 1e5)
    with pytest.raises(ParameterError, match="p_pa"):
        t.mu(1.0)
    c = _table("clip")
    assert c.mu(5.0, 1e6) == pytest.approx(0.12, abs=1e-15)
    assert c.dmu_dp(5.0, 1e6) == 0.0
    assert c.mu(0.01, 2e5) == pytest.approx(0.40, abs=1e-15)
    e = _table("extrapolate")
    m1, m2 = PchipInterpolator(VN[1], MN[1])(1.0), PchipInterpolator(VN[2], MN[2])(1.0)
    assert e.mu(1.0, 6e5) == pytest.approx(m2 + (6e5 - 4e5) * (m2 - m1) / 2e5, rel=1e-12)


def test_table_law_from_csv(tmp_path):
    """The CSV reader gives the same law as the constructor (comments skipped, rows grouped by pressure)."""
    f = tmp_path / "t.csv"
    rows = ["# a comment", "pressure_pa,v_m_s,mu"]
    for p, vs, ms in zip(P3, VN, MN):
        rows += [f"{p:g},{v:g},{m:g}" for v, m in zip(vs, ms)]
    f.write_text("\n".join(rows) + "\n")
    t = load_pressure_table(f)
    assert t.pressures_pa == P3 and t.v_nodes_m_s == VN and t.mu_nodes == MN
    assert np.array_equal(t.kernel()[1], _table().kernel()[1])


def test_shipped_example_table_loads_and_is_the_hersey_law_at_its_nodes():
    """models/friction_table_example.csv is the plain Hersey law of the best fit at 50, 200, 300 kPa
    (rounded to 4 decimals, its header says so)."""
    from rotorbearing.friction.table import default_table1_path

    t = load_pressure_table(default_table1_path().parent / "friction_table_example.csv")
    h = _plain(best_law())
    assert t.pressures_pa == (5e4, 2e5, 3e5)
    for p, vs, ms in zip(t.pressures_pa, t.v_nodes_m_s, t.mu_nodes):
        assert np.allclose(ms, h.mu(np.array(vs), p), atol=1e-4)


# ----------------------------------------------------------------------------- p = 0
def test_zero_pressure_gives_finite_mu_and_zero_force():
    """A segment out of contact (F_n = 0, p = 0): the Hersey law is held at p_floor = 0.01 p_ref = 2 kPa
    (mu(v, 0) = mu(v, 2 kPa) = mu_base(100 v), dmu/dp = 0), the table at its lowest pressure; no NaN, and
    the friction force F_n mu is exactly 0."""
    v = np.concatenate([-V[::-1], V])
    z = np.zeros_like(v)
    base = best_law()
    h = _plain(base)
    assert h.p_floor_pa == 2000.0
    for law in (h, _table("clip"), _table("error"), _table("extrapolate")):
        mu, dmu, dmp = signed_mu_array(*law.kernel(), v, z, 1.0 / 1e-2)
        assert np.all(np.isfinite(mu)) and np.all(np.isfinite(dmu)) and np.all(np.isfinite(dmp))
        assert np.all(0.0 * mu == 0.0)
    a = np.abs(V)
    assert np.array_equal(h.mu(a, 0.0), h.mu(a, 2000.0))
    assert np.allclose(h.mu(a, 0.0), base.mu(100.0 * a), rtol=1e-15, atol=0)
    assert np.all(h.dmu_dp(a, 0.0) == 0.0)
    assert np.all(np.isfinite(signed_coefficient(h, V, 1e-3, 0.0)))


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(pressures_pa=(2e5,), v_nodes_m_s=((0.1, 1.0),), mu_nodes=((0.3, 0.1),)), "at least two pressures"),
        (dict(pressures_pa=(0.0, 2e5), v_nodes_m_s=VN[:2], mu_nodes=MN[:2]), r"pressures_pa must be finite and > 0"),
        (dict(pressures_pa=(-1e5, 2e5), v_nodes_m_s=VN[:2], mu_nodes=MN[:2]), r"pressures_pa must be finite and > 0"),
        (dict(pressures_pa=(1e5, 1e5), v_nodes_m_s=VN[:2], mu_nodes=MN[:2]), "repeated pressures"),
        (dict(pressures_pa=(1e5, 2e5), v_nodes_m_s=((0.1, 0.5, 0.3), VN[1]), mu_nodes=((0.3, 0.2, 0.1), MN[1])),
         r"v_nodes_m_s\[0\] \(pressure 100000 Pa\): speeds must increase strictly, got 0.5 then 0.3"),
        (dict(pressures_pa=(1e5, 2e5), v_nodes_m_s=((0.1,), VN[1]), mu_nodes=((0.3,), MN[1])), "at least two speeds"),
        (dict(pressures_pa=(1e5, 2e5), v_nodes_m_s=VN[:2], mu_nodes=(MN[0], (-0.1,) * 5)), "must be >= 0"),
    ],
)
def test_bad_tables_name_the_parameter(kwargs, match):
    """Fewer than two pressures, pressures <= 0 or repeated, non-monotone speeds, a one-node curve,
    negative mu: ParameterError naming the parameter and the value."""
    with pytest.raises(ParameterError, match=match):
        PressureTable(**kwargs)


def test_bad_hersey_parameters():
    """p_ref <= 0, a floor fraction outside (0, 1], or a pressure-dependent base: ParameterError naming it."""
    with pytest.raises(ParameterError, match="p_ref_pa"):
        HerseyScaled(best_law(), p_ref_pa=0.0)
    with pytest.raises(ParameterError, match="p_ref_pa"):
        HerseyScaled(best_law(), p_ref_pa=-2e5)
    with pytest.raises(ParameterError, match="p_floor_fraction"):
        HerseyScaled(best_law(), p_floor_fraction=0.0)
    with pytest.raises(ParameterError, match="base"):
        HerseyScaled(hersey_law(best_law()))
    with pytest.raises(ParameterError, match="p_pa must be a contact pressure >= 0"):
        hersey_law(best_law()).mu(1.0, -1.0)


def test_bad_csv_tables_are_exit_2(tmp_path, capsys):
    """`rotorbearing friction --pressure-table` with one pressure, a pressure <= 0, non-monotone speeds
    or a non-number: exit 2 and a message naming the file and the parameter (or line)."""
    cases = {
        "one.csv": ("pressure_pa,v_m_s,mu\n2e5,0.1,0.3\n2e5,1.0,0.1\n", "at least two pressures"),
        "zero.csv": ("pressure_pa,v_m_s,mu\n0,0.1,0.3\n0,1.0,0.1\n2e5,0.1,0.3\n2e5,1,0.1\n",
                     "line 2: pressure_pa must be > 0"),
        "order.csv": ("pressure_pa,v_m_s,mu\n1e5,1.0,0.3\n1e5,0.1,0.1\n2e5,0.1,0.3\n2e5,1,0.1\n",
                      "speeds must increase strictly"),
        "text.csv": ("pressure_pa,v_m_s,mu\n1e5,fast,0.3\n", "line 2: expected numbers"),
        "cols.csv": ("p,v,mu\n1e5,1,0.3\n", "missing column"),
    }
    for fname, (text, msg) in cases.items():
        f = tmp_path / fname
        f.write_text(text)
        assert main(["friction", "--pressure-table", str(f)]) == 2
        err = capsys.readouterr().err
        assert msg in err and fname in err


# ----------------------------------------------------------------------------- CLI
def test_cli_shows_the_laws_at_both_load_cases(tmp_path, capsys):
    """`rotorbearing friction --json` lists mu at 22..141 rpm at 0.2 MPa and at both load cases'
    pressures; the load-independent best fit is the same at every pressure, its Hersey law at a pressure
    p is C(v) mu_base(v * 0.2 MPa / p) (C(v) the bearing-level normalisation, the law's own factor read
    back as mu(v, 0.2 MPa) / mu_base(v), the same at every pressure); `--out` writes
    friction_pressure.png."""
    assert main(["friction", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["pressure"]
    assert data["pressures_pa"]["table1_reference"] == 2e5
    laws = data["laws"]
    best = best_law()
    lind = laws[best.name]["mu"]
    assert lind["zero-load"] == lind["0.2mpa"] == lind["table1_reference"]
    hmu = laws[f"best_hersey ({best.name})"]["mu"]
    v = np.array(data["v_m_s"])
    c = np.asarray(hmu["table1_reference"]) / best.mu(v)
    assert np.all((c > 0.6) & (c < 1.3))
    p0 = LOAD_CASE_PRESSURES_PA["zero-load"]
    assert np.allclose(hmu["zero-load"], c * best.mu(v * 2e5 / p0), rtol=1e-14)
    assert main(["friction", "--out", str(tmp_path), "--pressure-table",
                 str(tmp_path.parent / "none.csv")]) == 2
    capsys.readouterr()
    assert main(["friction", "--out", str(tmp_path)]) == 0
    png = tmp_path / "friction_pressure.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_law_names_resolve():
    """Every <law>_hersey name resolves to HerseyScaled of that fit at 0.2 MPa."""
    for name in HERSEY_LAW_NAMES:
        law = law_by_name(name)
        assert isinstance(law, HerseyScaled) and law.base.name == name[: -len("_hersey")]


# ----------------------------------------------------------------------------- parameter files
def test_multibody_params_select_the_pressure_laws(tmp_path):
    """friction_law = "best_hersey" resolves to the Hersey law of the best fit; "table" with
    friction_table = a CSV path resolves to that table; the default stays "best" (load-independent)."""
    from rotorbearing.friction.table import default_table1_path
    from rotorbearing.multibody.build import resolve_friction_law
    from rotorbearing.multibody.params import MultibodyParams, multibody_params_from_dict
    from rotorbearing.sweep.cases import friction_law_names

    assert MultibodyParams().friction_law == "best" and MultibodyParams().friction_table == ""
    assert not getattr(resolve_friction_law("best"), "pressure_dependent", False)
    p = MultibodyParams(friction_law="best_hersey")
    law = resolve_friction_law(p.friction_law, p.friction_table)
    assert isinstance(law, HerseyScaled) and law.base.name == best_law().name
    example = str(default_table1_path().parent / "friction_table_example.csv")
    p = multibody_params_from_dict({"friction_law": "table", "friction_table": example})
    law = resolve_friction_law(p.friction_law, p.friction_table)
    assert isinstance(law, PressureTable) and law.pressures_pa == (5e4, 2e5, 3e5)
    assert {"best_hersey", "table", "stribeck_hersey"} <= set(friction_law_names())


def test_multibody_params_reject_bad_table_settings(tmp_path):
    """"table" without friction_table, friction_table without "table", a missing or bad CSV: ParameterError
    naming friction_table (exit 2 from the CLI)."""
    from rotorbearing.multibody.params import MultibodyParams

    with pytest.raises(ParameterError, match="friction_table"):
        MultibodyParams(friction_law="table")
    with pytest.raises(ParameterError, match="friction_table"):
        MultibodyParams(friction_table="x.csv")
    with pytest.raises(ParameterError, match="friction_table .*x.csv does not exist"):
        MultibodyParams(friction_law="table", friction_table=str(tmp_path / "x.csv"))
    bad = tmp_path / "one.csv"
    bad.write_text("pressure_pa,v_m_s,mu\n2e5,0.1,0.3\n2e5,1.0,0.1\n")
    with pytest.raises(ParameterError, match="friction_table .*one.csv.*at least two pressures"):
        MultibodyParams(friction_law="table", friction_table=str(bad))
    with pytest.raises(ParameterError, match="friction_law"):
        MultibodyParams(friction_law="hersey")


@pytest.mark.exudyn
@pytest.mark.parametrize("coupling", ["partitioned", "monolithic"])
def test_multibody_run_uses_each_segments_pressure(coupling):
    """A 20 ms zero-load run at 87 rpm with friction_law = "best_hersey", both stave couplings: finite
    signals, and in slip (|v_s| > 0.05 m/s, F_n > 0) the recorded friction coefficient is the Hersey law
    at the segment's recorded pressure F_n / (l_seg D) (median deviation below 1e-9; the recorded
    signals are interpolated from the steps to the sample times, hence not exact everywhere), not
    the load-independent base law (median deviation above 0.02: the segments carry 0.05-0.2 MPa)."""
    import dataclasses

    from rotorbearing.multibody.build import resolve_friction_law
    from rotorbearing.multibody.params import MultibodyParams, OperatingParams
    from rotorbearing.multibody.simulate import simulate_multibody

    p = MultibodyParams(operating=OperatingParams(ramp_s=0.0, settle_s=0.0, record_s=0.02), friction_law="best_hersey")
    p = dataclasses.replace(p, solver=dataclasses.replace(p.solver, stave_coupling=coupling))
    res = simulate_multibody(p)
    assert res.status == "success"
    s = res.signals
    assert all(np.all(np.isfinite(a)) for a in s.values())
    h = resolve_friction_law("best_hersey")
    area = p.segment_length_m * p.shaft.diameter_m
    slip = (np.abs(s["sliding_speed"]) > 0.05) & (s["normal_force"] > 0)
    assert slip.mean() > 0.1
    ref = signed_coefficient(h, s["sliding_speed"], p.solver.friction_v_reg_m_s, s["normal_force"] / area)
    base = signed_coefficient(h.base, s["sliding_speed"], p.solver.friction_v_reg_m_s)
    assert np.median(np.abs(s["friction_coefficient"] - ref)[slip]) < 1e-9
    assert np.median(np.abs(s["friction_coefficient"] - base)[slip]) > 0.02
