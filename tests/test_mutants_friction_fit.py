"""Tests that kill the surviving mutants of rotorbearing/friction/fit.py (benchmarks/mutation/).

The suite checked the fits' coefficients and the winner of the slope-column comparison, not the
other candidates and statistics the analysis reports, nor eq. (8)'s assessment numbers. Expected
values are recomputed here from Table 1's rows (models/, read with load_table1) in plain numpy,
row by row from the definitions in the docstrings (forward / backward / central differences, the
derivative of the quadratic through three nodes, rms and relative deviations), or by hand from
eq. (8)'s printed coefficients; never with the functions under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.friction.fit import (
    HERSEY_LAW_NAMES,
    LAW_NAMES,
    best_slope_hypothesis,
    fit_all,
    friction_law_choices,
    hersey_law,
    law_by_name,
    paper_eq8_assessment,
    residual_stats,
    slope_column_analysis,
)
from rotorbearing.friction.laws import Stribeck
from rotorbearing.friction.table import load_table1


@pytest.fixture(scope="module")
def table():
    return load_table1()


def _neighbour_estimates(table):
    """Per row, in table order, the finite-difference candidates written out from their definitions."""
    n, mu, vt = table.speed_rpm, table.mu, table.velocity_m_s
    order = sorted(range(len(n)), key=lambda i: n[i])
    dv_dn = math.pi * table.diameter_m / 60.0
    out = {k: [math.nan] * len(n) for k in ("fwd", "bwd", "cen", "quad", "fwd_v")}
    tol = {k: [math.nan] * len(n) for k in ("fwd", "bwd", "cen")}
    for pos, i in enumerate(order):
        if pos + 1 < len(order):
            j = order[pos + 1]
            out["fwd"][i] = (mu[j] - mu[i]) / (n[j] - n[i])
            tol["fwd"][i] = 0.001 / (n[j] - n[i])
            out["fwd_v"][i] = (mu[j] - mu[i]) / (vt[j] - vt[i]) * dv_dn
        if pos > 0:
            j = order[pos - 1]
            out["bwd"][i] = (mu[i] - mu[j]) / (n[i] - n[j])
            tol["bwd"][i] = 0.001 / (n[i] - n[j])
        if 0 < pos < len(order) - 1:
            a, b = order[pos - 1], order[pos + 1]
            out["cen"][i] = (mu[b] - mu[a]) / (n[b] - n[a])
            tol["cen"][i] = 0.001 / (n[b] - n[a])
            # derivative at n[i] of the parabola through the three nodes (numpy's polyfit of degree 2)
            c2, c1, _ = np.polyfit([n[a], n[i], n[b]], [mu[a], mu[i], mu[b]], 2)
            out["quad"][i] = 2 * c2 * n[i] + c1
    return out, tol


def _stats(est, paper, speed):
    ok = [k for k in range(len(est)) if math.isfinite(est[k]) and math.isfinite(paper[k])]
    dev = np.array([est[k] - paper[k] for k in ok])
    rel = dev / np.abs([paper[k] for k in ok])
    neg = np.array([paper[k] < 0 for k in ok])
    kmax = int(np.argmax(np.abs(dev)))
    return {"n_compared": len(ok), "rms_abs_per_rpm": math.sqrt(np.mean(dev ** 2)),
            "max_abs_per_rpm": abs(dev[kmax]), "speed_at_max_rpm": speed[ok[kmax]],
            "rms_rel": math.sqrt(np.mean(rel ** 2)), "max_rel": float(np.max(np.abs(rel))),
            "sign_matches": sum(np.sign(est[k]) == np.sign(paper[k]) for k in ok),
            "rms_rel_negative_rows": math.sqrt(np.mean(rel[neg] ** 2)),
            "max_rel_negative_rows": float(np.max(np.abs(rel[neg]))), "ok": ok, "dev": dev}


@pytest.mark.parametrize("name, key", [("forward_difference_rpm", "fwd"), ("backward_difference_rpm", "bwd"),
                                       ("central_difference_rpm", "cen"), ("three_point_quadratic_rpm", "quad"),
                                       ("forward_difference_velocity_column", "fwd_v")])
def test_slope_candidates_and_their_statistics(table, name, key):
    """Every finite-difference candidate of slope_column_analysis, its estimates per row (NaN -> None) and
    all its statistics against the definitions written out row by row (neighbours by speed, the parabola's
    derivative from numpy.polyfit on three nodes); within_rounding counts |dev| <= 0.001 / dn (mu printed to
    3 decimals)."""
    ests, tols = _neighbour_estimates(table)
    entry = slope_column_analysis(table)[name]
    est = ests[key]
    got = entry["estimate_per_rpm"]
    assert [g is None for g in got] == [not math.isfinite(e) for e in est]
    np.testing.assert_allclose([g for g in got if g is not None], [e for e in est if math.isfinite(e)], rtol=1e-9)
    ref = _stats(est, table.slope_per_rpm, table.speed_rpm)
    for field in ("n_compared", "sign_matches"):
        assert entry[field] == ref[field], field
    assert entry["speed_at_max_rpm"] == ref["speed_at_max_rpm"]
    for field in ("rms_abs_per_rpm", "max_abs_per_rpm", "rms_rel", "max_rel", "rms_rel_negative_rows",
                  "max_rel_negative_rows"):
        assert entry[field] == pytest.approx(ref[field], rel=1e-9), field
    if key in tols:
        tol = np.array([tols[key][k] for k in ref["ok"]])
        assert entry["within_rounding"] == int(np.sum(np.abs(ref["dev"]) <= tol * (1 + 1e-9)))
    else:
        assert "within_rounding" not in entry


def test_law_derivative_candidates(table):
    """The law candidates are dmu/dv x dv/dn with dv/dn = pi D / 60 [m/s per rpm]: eq. (8)'s by hand,
    2 c2 n + c1 per rpm (c1 = -0.0019, c2 = 3e-6), at every row."""
    a = slope_column_analysis(table)
    assert set(a) >= {"paper_eq8_derivative", "quadratic_rpm_derivative", "stribeck_derivative", "pchip_derivative"}
    np.testing.assert_allclose(a["paper_eq8_derivative"]["estimate_per_rpm"], 2 * 3e-6 * table.speed_rpm - 0.0019,
                               rtol=1e-9)
    assert a["paper_eq8_derivative"]["n_compared"] == 10


def test_best_slope_hypothesis_eligibility_and_metrics():
    """Only candidates compared on at least all but one of the most-compared rows count, the smallest
    metric wins, and an unknown metric is refused naming it."""
    a = {"full": {"n_compared": 10, "rms_rel": 0.5, "max_rel": 0.9, "rms_abs_per_rpm": 2.0, "max_abs_per_rpm": 3.0},
         "nine": {"n_compared": 9, "rms_rel": 0.4, "max_rel": 1.0, "rms_abs_per_rpm": 1.0, "max_abs_per_rpm": 4.0},
         "few": {"n_compared": 8, "rms_rel": 0.1, "max_rel": 0.1, "rms_abs_per_rpm": 0.1, "max_abs_per_rpm": 0.1}}
    assert best_slope_hypothesis(a) == "nine"
    assert best_slope_hypothesis(a, metric="max_rel") == "full"
    assert best_slope_hypothesis(a, metric="rms_abs_per_rpm") == "nine"
    assert best_slope_hypothesis(a, metric="max_abs_per_rpm") == "full"
    with pytest.raises(ParameterError, match="metric"):
        best_slope_hypothesis(a, metric="rms")


def test_paper_eq8_assessment_numbers(table):
    """Eq. (8) against Table 1 from its printed coefficients (c0 = 0.409, c1 = -0.0019, c2 = 3e-6, n in
    rpm): mean error, rms, the best constant with the printed c1, c2 (mean of mu - c1 n - c2 n^2) and its
    rms, the rms with v in m/s put into the same formula, and the ratio to numpy.polyfit's quadratic."""
    n, mu, v = table.speed_rpm, table.mu, table.v_m_s
    eq8 = 0.409 - 0.0019 * n + 3e-6 * n ** 2
    c2, c1, c0 = np.polyfit(n, mu, 2)
    rms_lsq = math.sqrt(np.mean((c0 + c1 * n + c2 * n ** 2 - mu) ** 2))
    best_c0 = float(np.mean(mu + 0.0019 * n - 3e-6 * n ** 2))
    a = paper_eq8_assessment(table)
    assert a["mean_error"] == pytest.approx(np.mean(eq8 - mu), rel=1e-9)
    assert a["rms"] == pytest.approx(math.sqrt(np.mean((eq8 - mu) ** 2)), rel=1e-9)
    assert a["rms_least_squares"] == pytest.approx(rms_lsq, rel=1e-9)
    assert a["rms_ratio"] == pytest.approx(math.sqrt(np.mean((eq8 - mu) ** 2)) / rms_lsq, rel=1e-9)
    assert a["best_c0_with_published_c1_c2"] == pytest.approx(best_c0, rel=1e-9)
    assert a["rms_with_best_c0"] == pytest.approx(
        math.sqrt(np.mean((best_c0 - 0.0019 * n + 3e-6 * n ** 2 - mu) ** 2)), rel=1e-9)
    assert a["rms_if_variable_m_s"] == pytest.approx(math.sqrt(np.mean((0.409 - 0.0019 * v + 3e-6 * v ** 2 - mu) ** 2)),
                                                     rel=1e-9)
    assert a["least_squares_coefficients_rpm"]["c0"] == pytest.approx(c0, rel=1e-9)
    assert a["reproduces_table"] is False
    assert f"{a['rms_ratio']:.2f} times" in a["text"] and "+0.108 at 87 rpm" in a["text"]


def test_fit_report_fields(table):
    """fit_all's reports carry residuals law - table row by row, the worst row's speed in rpm and m/s, and
    to_dict the law's range and policy; eq. (8)'s extra numbers are those of its assessment (above)."""
    fits = fit_all(table)
    rep = fits["stribeck"]
    res = np.asarray(rep.law.mu(table.v_m_s)) - table.mu
    k = int(np.argmax(np.abs(res)))
    np.testing.assert_allclose(rep.residuals, res, rtol=0, atol=1e-15)
    assert (rep.speed_at_max_rpm, rep.v_at_max_m_s) == (table.speed_rpm[k], table.v_m_s[k])
    st = residual_stats(rep.law, table)
    assert st["v_at_max_m_s"] == table.v_m_s[k]
    d = rep.to_dict()
    assert d["valid_range_m_s"] == list(table.range_m_s) and d["outside"] == rep.law.outside
    assert d["law"] == "Stribeck" and "reproduces_table" not in d and "note" not in d
    e = fits["paper_eq8"].to_dict()
    a = paper_eq8_assessment(table)
    assert e["reproduces_table"] is False and e["note"] == a["text"]
    assert e["rms_ratio_to_least_squares"] == a["rms_ratio"]
    assert e["best_c0_with_published_c1_c2"] == a["best_c0_with_published_c1_c2"]


def test_law_names_and_hersey_reference_pressure():
    """The friction_law choices are best, best_hersey, the six names, their Hersey variants and table;
    hersey_law defaults to Table 1's 0.2 MPa and keeps a given p_ref; an unknown name is refused listing
    the allowed ones."""
    assert friction_law_choices() == ("best", "best_hersey", *LAW_NAMES, *HERSEY_LAW_NAMES, "table")
    assert len(LAW_NAMES) == 6 and HERSEY_LAW_NAMES[0] == "paper_eq8_hersey"
    base = Stribeck(mu0=0.6, mu1=0.11, a=3.0)
    assert hersey_law(base).p_ref_pa == 2e5
    assert hersey_law(base, 3e5).p_ref_pa == 3e5
    with pytest.raises(ParameterError, match="stribeck_viscous_hersey"):
        law_by_name("coulomb")


def test_viscous_stribeck_fit_keeps_a_falling_tail_at_b_zero():
    """The viscous slope is bounded below by 0 (fit_stribeck's Notes; Stribeck refuses b < 0). Synthetic
    rows of mu = 0.11 + 0.4 exp(-3 v) - 0.01 v (their tail falls, so the unbounded optimum has b < 0):
    the viscous fit ends on the bound, b = 0, with mu0, mu1, a those of the three-parameter least squares
    of eq. (5) done here with scipy's curve_fit on the formula written out (1e-6; both converged to 1e-14)."""
    from scipy.optimize import curve_fit

    from rotorbearing.friction.fit import fit_stribeck
    from rotorbearing.friction.table import Table1

    d = 0.185
    n = np.array([22.0, 27, 33, 43, 54, 87, 141, 196, 222, 423, 489])
    v = np.pi * d * n / 60.0
    mu = 0.11 + 0.4 * np.exp(-3.0 * v) - 0.01 * v
    t = Table1(speed_rpm=n, mu=mu, slope_per_rpm=np.full(n.size, np.nan), velocity_m_s=v, diameter_m=d)
    fit = fit_stribeck(t, viscous=True)
    assert fit.b == pytest.approx(0.0, abs=1e-12)
    (mu0, mu1, a), _ = curve_fit(lambda x, m0, m1, aa: m1 + (m0 - m1) * np.exp(-aa * x), v, mu, p0=[0.5, 0.1, 3.0],
                                  xtol=1e-14, ftol=1e-14, gtol=1e-14)
    np.testing.assert_allclose([fit.mu0, fit.mu1, fit.a], [mu0, mu1, a], rtol=1e-6)


def _synthetic_table(mu_of_v):
    """A Table1 at Table 1's speeds with mu from a given curve (printed velocity = pi D n / 60)."""
    from rotorbearing.friction.table import Table1

    d = 0.185
    n = np.array([22.0, 27, 33, 43, 54, 87, 141, 196, 222, 423, 489])
    v = np.pi * d * n / 60.0
    slope = np.r_[np.diff(mu_of_v(v)[::-1]) / np.diff(n[::-1]), np.nan][::-1]  # any finite column will do
    return Table1(speed_rpm=n, mu=mu_of_v(v), slope_per_rpm=slope, velocity_m_s=v, diameter_m=d), v


def test_stribeck_fit_recovers_a_slow_decay():
    """Rows of eq. (5) itself with a = 0.5 s/m (below 1 s/m; mu0 = 0.5, mu1 = 0.1): the fit's bounds are
    only positivity (mu0, mu1, a > 0), so least squares recovers the generating parameters (1e-8)."""
    from rotorbearing.friction.fit import fit_stribeck

    t, _ = _synthetic_table(lambda v: 0.1 + 0.4 * np.exp(-0.5 * v))
    fit = fit_stribeck(t)
    np.testing.assert_allclose([fit.mu0, fit.mu1, fit.a], [0.5, 0.1, 0.5], rtol=1e-8)


def test_stribeck_fit_keeps_mu1_positive():
    """Rows of a straight falling line mu = 0.3 - 0.05 v (0.06 at 4.7 m/s): the best exponential's asymptote
    would be negative, and the fit keeps mu1 on its positivity bound (1e-9, so that Stribeck accepts it),
    with mu0 and a those of scipy's curve_fit under the same bounds (trust-region reflective, 1e-5)."""
    from scipy.optimize import curve_fit

    from rotorbearing.friction.fit import fit_stribeck

    t, v = _synthetic_table(lambda v: 0.3 - 0.05 * v)
    fit = fit_stribeck(t)
    assert fit.mu1 == pytest.approx(1e-9, abs=1e-12)
    (mu0, _, a), _ = curve_fit(lambda x, m0, m1, aa: m1 + (m0 - m1) * np.exp(-aa * x), v, t.mu, p0=[0.45, 0.06, 1.0],
                               bounds=([1e-9] * 3, [np.inf] * 3), xtol=1e-15, ftol=1e-15, gtol=1e-15)
    np.testing.assert_allclose([fit.mu0, fit.a], [mu0, a], rtol=1e-5)


def test_slope_analysis_and_hersey_names_use_the_given_table():
    """slope_column_analysis analyses the table it is given: on synthetic rows mu = 0.1 + 0.3 / (1 + v) the
    forward difference at 22 rpm is (mu(27) - mu(22)) / 5 rpm (numpy). law_by_name("stribeck_hersey")
    is the Hersey scaling of that table's Stribeck fit at 0.2 MPa, normalised to the bearing level: the
    force-weighted mean of mu(v, p_i) over the static segment pressures p_i of the 0.2 MPa load case
    (weights p_i, equal segment areas) is mu_base(v) (HerseyScaled's Notes), here against the Stribeck
    formula with the fitted coefficients."""
    from rotorbearing.friction.fit import fit_stribeck

    t, v = _synthetic_table(lambda v: 0.1 + 0.3 / (1.0 + v))
    fwd = slope_column_analysis(t)["forward_difference_rpm"]["estimate_per_rpm"]
    assert fwd[0] == pytest.approx((t.mu[1] - t.mu[0]) / 5.0, rel=1e-12) and fwd[-1] is None
    h = law_by_name("stribeck_hersey", t)
    base = fit_stribeck(t)
    assert h.p_ref_pa == 2e5
    ref = base.mu1 + (base.mu0 - base.mu1) * np.exp(-base.a * v)
    from rotorbearing.friction.pressure import TABLE1_SEGMENT_PRESSURES_PA

    p_i = np.array(TABLE1_SEGMENT_PRESSURES_PA)
    mean = sum(pi * h.mu(v, np.full(v.size, pi)) for pi in p_i) / p_i.sum()
    np.testing.assert_allclose(mean, ref, rtol=1e-12)


def test_three_point_derivative_of_a_parabola_at_widely_spaced_speeds():
    """On rows of a parabola mu = 0.3 - 1e-3 n + 1e-6 n^2 (n in rpm) the quadratic through any three nodes is
    the parabola itself, so the three-point candidate is its derivative -1e-3 + 2e-6 n at every interior
    node (closed form), here at speeds that more than double from row to row (10 ... 810 rpm)."""
    from rotorbearing.friction.table import Table1

    n = np.array([10.0, 30, 90, 270, 810])
    mu = 0.3 - 1e-3 * n + 1e-6 * n ** 2
    v = np.pi * 0.185 * n / 60.0
    t = Table1(speed_rpm=n, mu=mu, slope_per_rpm=np.full(n.size, -1e-4), velocity_m_s=v, diameter_m=0.185)
    est = slope_column_analysis(t)["three_point_quadratic_rpm"]["estimate_per_rpm"]
    assert est[0] is None and est[-1] is None
    np.testing.assert_allclose(est[1:-1], -1e-3 + 2e-6 * n[1:-1], rtol=1e-9)
