"""Tests of Table 1, the friction laws, their fits and the ``rotorbearing friction`` command.

Expected numbers are recomputed by hand (or with an independent numpy routine) from the
paper's Table 1 and eq. (8); each docstring says how.
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

from rotorbearing import ParameterError
from rotorbearing.cli import main
from rotorbearing.friction import (
    LAW_NAMES,
    MonotoneInterpolation,
    PaperEq8,
    Quadratic,
    Stribeck,
    best_law,
    best_slope_hypothesis,
    fit_all,
    law_by_name,
    load_table1,
    signed_coefficient,
    signed_coefficient_slope,
    slope_column_analysis,
    velocity_check,
    velocity_check_summary,
)
from rotorbearing.friction.fit import residual_stats
from rotorbearing.units import rpm_to_surface_speed

D_M = 0.185  # shaft diameter, paper section 2.2


@pytest.fixture(scope="module")
def table():
    return load_table1()


@pytest.fixture(scope="module")
def fits(table):
    return fit_all(table)


# ----------------------------------------------------------------------------- table
def test_table_has_the_papers_eleven_rows(table):
    """Values transcribed from the paper's Table 1; slope empty only in the first row."""
    assert table.n_rows == 11
    np.testing.assert_array_equal(table.speed_rpm, [489, 423, 222, 196, 141, 87, 54, 43, 33, 27, 22])
    assert table.mu[0] == 0.115 and table.mu[5] == 0.158 and table.mu[-1] == 0.391
    assert math.isnan(table.slope_per_rpm[0])
    assert np.all(np.isfinite(table.slope_per_rpm[1:]))
    assert table.slope_per_rpm[1] == 2.727e-05 and table.slope_per_rpm[-1] == -0.01121
    assert table.velocity_m_s[5] == 0.83
    assert "Wuhan University of Technology" in table.source


def test_velocity_column_against_pi_d_n_over_60(table):
    """v = pi D n / 60 with D = 0.185 m. The column has 2 decimals, so rounding allows
    |dv| <= 0.005 m/s. Six rows meet that; 489, 196, 87, 33 and 22 rpm do not (by hand:
    4.7367, 1.8986, 0.8427, 0.3197, 0.2131 m/s against 4.73, 1.89, 0.83, 0.31, 0.20), the
    worst being 22 rpm at (0.20 - 0.21310) / 0.21310 = -6.149 %. All rows are within
    0.0132 m/s (1.3 units of the last digit)."""
    rel = velocity_check(table, D_M)
    v_calc = np.pi * D_M * table.speed_rpm / 60.0
    absdev = table.velocity_m_s - v_calc
    beyond = np.abs(absdev) > 0.005
    np.testing.assert_array_equal(table.speed_rpm[beyond], [489, 196, 87, 33, 22])
    assert np.max(np.abs(absdev)) < 0.0132
    assert rel[-1] == pytest.approx(-0.061494, abs=2e-6)
    s = velocity_check_summary(table, D_M)
    assert s["max_abs_rel_deviation"] == pytest.approx(0.061494, abs=2e-6)
    assert s["speed_at_max_rpm"] == 22.0
    assert s["rows_beyond_rounding_rpm"] == [489.0, 196.0, 87.0, 33.0, 22.0]


def test_load_table1_errors(tmp_path):
    """A missing file or a non-numeric cell raises ParameterError naming the file/column."""
    with pytest.raises(ParameterError, match="does not exist"):
        load_table1(tmp_path / "none.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("# c\nspeed_rpm,friction_coefficient,slope_per_rpm,velocity_m_s\n10,abc,,0.1\n20,0.2,,0.2\n")
    with pytest.raises(ParameterError, match="friction_coefficient"):
        load_table1(bad)


# ----------------------------------------------------------------------------- eq. (8)
def test_paper_eq8_does_not_reproduce_table(table, fits):
    """Eq. (8) by hand at 87 rpm: 3e-6*87^2 - 0.0019*87 + 0.409 = 0.266407, minus the
    table's 0.158 = +0.108407, its worst row. At v = 0 it returns the paper's C0 = 0.409."""
    eq8 = fits["paper_eq8"]
    assert eq8.max_abs_error == pytest.approx(0.108407, abs=1e-9)
    assert eq8.speed_at_max_rpm == 87.0
    assert PaperEq8().mu(float(rpm_to_surface_speed(87.0, D_M))) == pytest.approx(0.266407, abs=1e-12)
    assert PaperEq8().mu(0.0) == 0.409
    assert eq8.reproduces_table is False
    assert "does not reproduce" in eq8.note
    assert eq8.rms == pytest.approx(0.067962, abs=2e-6)


# ----------------------------------------------------------------------------- quadratics
def test_least_squares_quadratic_normal_equations(table, fits):
    """The residual r of a least-squares fit is orthogonal to the basis [1, n, n^2]
    (normal equations A^T r = 0, here to 1e-12 of |A_k| |r|); its coefficients equal
    numpy.polyfit's, and its rms (0.03721) is below eq. (8)'s (0.06796), as it must be for
    the optimum over all quadratics."""
    q = fits["quadratic_rpm"]
    n = table.speed_rpm
    A = np.column_stack([np.ones_like(n), n, n**2])
    r = np.asarray(q.residuals)
    scale = np.linalg.norm(A, axis=0) * np.linalg.norm(r)
    assert np.all(np.abs(A.T @ r) <= 1e-12 * scale)
    c2, c1, c0 = np.polyfit(n, table.mu, 2)
    assert q.law.c0 == pytest.approx(c0, rel=1e-9)
    assert q.law.c1 == pytest.approx(c1, rel=1e-9)
    assert q.law.c2 == pytest.approx(c2, rel=1e-9)
    assert q.rms <= fits["paper_eq8"].rms
    assert q.rms == pytest.approx(0.037210, abs=2e-6)


def test_quadratic_in_m_s_is_the_same_curve(table, fits):
    """A quadratic in v = pi D n / 60 spans the same functions as one in n, so the two
    least-squares fits agree and c_k(m/s) = c_k(rpm) * (60 / (pi D))^k."""
    qr, qv = fits["quadratic_rpm"].law, fits["quadratic_m_s"].law
    v = np.linspace(0.1, 5.0, 50)
    np.testing.assert_allclose(qv.mu(v), qr.mu(v), rtol=0, atol=1e-12)
    k = 60.0 / (np.pi * D_M)
    assert qv.c1 == pytest.approx(qr.c1 * k, rel=1e-9)
    assert qv.c2 == pytest.approx(qr.c2 * k**2, rel=1e-9)


# ----------------------------------------------------------------------------- derivatives
@pytest.mark.parametrize("name", LAW_NAMES)
def test_dmu_dv_matches_central_difference(table, name):
    """d mu/dv against (mu(v+h) - mu(v-h)) / 2h, h = 1e-6 m/s, inside the table range.
    Truncation is h^2 f''' ~ 1e-12 and round-off eps/h ~ 1e-10; measured <= 1.1e-10, so
    1e-8 is safe (PCHIP is only C1 at its nodes: error O(h |f''| jump) ~ 1e-6 * 1e-3)."""
    law = law_by_name(name, table)
    v = np.linspace(0.25, 4.7, 57)
    h = 1e-6
    fd = (law.mu(v + h) - law.mu(v - h)) / (2 * h)
    np.testing.assert_allclose(law.dmu_dv(v), fd, rtol=0, atol=1e-8)
    assert isinstance(law.mu(1.0), float) and isinstance(law.dmu_dv(1.0), float)


# ----------------------------------------------------------------------------- Stribeck
def test_stribeck_fit_is_a_local_minimum_and_beats_eq8(table, fits):
    """Measured rms 0.007619 (worst 0.0147 at 22 rpm). No smooth law can approach the
    table's rounding (0.0005) since the data have a kink near 141 rpm, so the bound is
    relative: below 0.008 and under 1/8 of eq. (8)'s 0.068 and 1/4 of the best quadratic's.
    Moving any parameter by +-1 % raises the rms (a true least-squares minimum)."""
    s = fits["stribeck"]
    assert s.rms < 0.008
    assert s.rms < fits["paper_eq8"].rms / 8 and s.rms < fits["quadratic_rpm"].rms / 4
    law = s.law
    assert law.b == 0.0
    for p in ("mu0", "mu1", "a"):
        for f in (0.99, 1.01):
            kw = {"mu0": law.mu0, "mu1": law.mu1, "a": law.a, p: getattr(law, p) * f}
            assert residual_stats(Stribeck(**kw), table)["rms"] > s.rms
    sv = fits["stribeck_viscous"]
    assert sv.law.b >= 0.0 and sv.rms <= s.rms + 1e-12  # nested model
    assert best_law(table, fits).name in ("stribeck", "stribeck_viscous")


# ----------------------------------------------------------------------------- pchip
def test_pchip_passes_through_every_point(table, fits):
    """Interpolation: mu(v_k) = mu_k at the 11 nodes to a few ulps (measured 0)."""
    law = fits["pchip"].law
    np.testing.assert_allclose(law.mu(table.v_m_s), table.mu, rtol=0, atol=1e-15)
    assert fits["pchip"].rms <= 1e-15


# ----------------------------------------------------------------------------- policies
def test_out_of_range_policies(table):
    """warn: RuntimeWarning naming law and speed, value as extrapolation; clip: boundary
    value and zero slope outside; extrapolate: plain formula (eq. (8) at 0 -> 0.409)."""
    lo, hi = table.range_m_s
    warn = PaperEq8(outside="warn")
    with pytest.warns(RuntimeWarning, match=r"paper_eq8.*v = 0\.1 m/s"):
        val = warn.mu(0.1)
    assert val == pytest.approx(PaperEq8().mu(0.1), abs=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warn.mu(np.array([lo, 1.0, hi]))  # inside: no warning
    clip = law_by_name("stribeck", table)
    clip = Stribeck(mu0=clip.mu0, mu1=clip.mu1, a=clip.a, valid_range_m_s=(lo, hi), outside="clip")
    assert clip.mu(0.01) == clip.mu(lo)
    assert clip.mu(9.0) == clip.mu(hi)
    np.testing.assert_array_equal(clip.dmu_dv(np.array([0.01, 9.0])), [0.0, 0.0])
    pchip = law_by_name("pchip", table)
    assert pchip.outside == "clip" and pchip.mu(0.0) == pytest.approx(0.391, abs=1e-15)
    assert PaperEq8().outside == "extrapolate" and PaperEq8().mu(0.0) == 0.409


def test_bad_inputs_raise_parameter_error_naming_the_parameter():
    """Validation in __post_init__ and in law_by_name names the offending field."""
    with pytest.raises(ParameterError, match="c0"):
        Quadratic(c0=float("nan"), c1=0.0, c2=0.0)
    with pytest.raises(ParameterError, match="c2"):
        Quadratic(c0=0.1, c1=0.0, c2=float("inf"))
    with pytest.raises(ParameterError, match="variable"):
        Quadratic(c0=0.1, c1=0.0, c2=0.0, variable="rad_s")
    with pytest.raises(ParameterError, match="outside"):
        PaperEq8(outside="ignore")
    with pytest.raises(ParameterError, match="a = "):
        Stribeck(mu0=0.6, mu1=0.1, a=float("nan"))
    with pytest.raises(ParameterError, match="b = "):
        Stribeck(mu0=0.6, mu1=0.1, a=3.0, b=-1.0)
    with pytest.raises(ParameterError, match="valid_range_m_s"):
        Stribeck(mu0=0.6, mu1=0.1, a=3.0, valid_range_m_s=(2.0, 1.0))
    with pytest.raises(ParameterError, match="v_nodes_m_s"):
        MonotoneInterpolation(v_nodes_m_s=(1.0, 1.0), mu_nodes=(0.2, 0.1))
    with pytest.raises(ParameterError, match="allowed names.*pchip"):
        law_by_name("coulomb")
    with pytest.raises(ParameterError, match="v_m_s"):
        PaperEq8().mu(-0.1)


# ----------------------------------------------------------------------------- regularisation
def test_signed_coefficient_regularisation(fits):
    """base.signed_coefficient = mu(|v|) tanh(v / v_reg): zero and continuous at v = 0
    (|value| <= max mu * |v| / v_reg since |tanh x| <= |x|), exactly odd, and equal to
    mu(|v|) to 1e-12 for |v| >= 250 v_reg (1 - tanh(250) < 1e-200); its slope function
    matches a central difference."""
    law = fits["stribeck"].law
    v_reg = 1e-3
    assert signed_coefficient(law, 0.0, v_reg) == 0.0
    small = np.linspace(-5e-4, 5e-4, 101)
    mu_max = law.mu(0.0)
    assert np.all(np.abs(signed_coefficient(law, small, v_reg)) <= mu_max * np.abs(small) / v_reg + 1e-15)
    v = np.linspace(0.25, 4.7, 40)
    np.testing.assert_array_equal(signed_coefficient(law, -v, v_reg), -signed_coefficient(law, v, v_reg))
    np.testing.assert_allclose(np.abs(signed_coefficient(law, -v, v_reg)), law.mu(v), rtol=1e-12, atol=0)
    x = np.linspace(-0.01, 0.01, 41)
    h = 1e-8
    fd = (signed_coefficient(law, x + h, v_reg) - signed_coefficient(law, x - h, v_reg)) / (2 * h)
    np.testing.assert_allclose(signed_coefficient_slope(law, x, v_reg), fd, rtol=1e-6, atol=1e-5)


# ----------------------------------------------------------------------------- slope column
def test_slope_column_is_a_forward_difference(table):
    """By hand: the forward difference at 22 rpm is (0.324 - 0.391) / (27 - 22) = -0.0134
    /rpm and is undefined at 489 rpm, the row the paper leaves empty; against the printed
    velocities at 87 rpm it is -0.04 / 0.54 * pi*0.185/60 = -7.1752e-4 /rpm (paper
    -7.225e-4). That candidate fits best (rms 1.46e-4 /rpm, within 4.7 % on all negative
    slopes); eq. (8)'s derivative is off by an rms of 3.4e-3 /rpm."""
    a = slope_column_analysis(table)
    fwd = a["forward_difference_rpm"]["estimate_per_rpm"]
    assert fwd[0] is None and fwd[-1] == pytest.approx(-0.0134, abs=1e-12)
    fv = a["forward_difference_velocity_column"]
    assert fv["estimate_per_rpm"][5] == pytest.approx(-0.04 / 0.54 * np.pi * 0.185 / 60, rel=1e-9)
    assert best_slope_hypothesis(a) == "forward_difference_velocity_column"
    assert best_slope_hypothesis(a, metric="rms_abs_per_rpm") == "forward_difference_velocity_column"
    assert fv["rms_abs_per_rpm"] == pytest.approx(1.46e-4, abs=1e-6)
    assert fv["max_rel_negative_rows"] < 0.047
    assert a["forward_difference_rpm"]["within_rounding"] == 6
    assert a["paper_eq8_derivative"]["rms_abs_per_rpm"] > 20 * fv["rms_abs_per_rpm"]


# ----------------------------------------------------------------------------- CLI and plot
def test_cli_json(capsys):
    """`rotorbearing friction --json` reports the rpm least-squares quadratic with its
    coefficients and rms (0.03721, see test_least_squares_quadratic_normal_equations)."""
    assert main(["friction", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    q = data["fits"]["quadratic_rpm"]
    assert set(q["coefficients"]) == {"c0", "c1", "c2"}
    assert q["rms"] == pytest.approx(0.037210, abs=2e-6)
    assert data["paper_eq8_reproduces_table"] is False
    assert set(data["fits"]) == set(LAW_NAMES)
    assert data["velocity_check"]["max_abs_rel_deviation"] == pytest.approx(0.061494, abs=2e-6)
    assert data["slope_column"]["best_hypothesis"] == "forward_difference_velocity_column"


def test_cli_text_and_out(tmp_path, capsys):
    """`--out DIR` writes a PNG (checked by its signature) and the JSON; the text output
    contains the eq. (8) verdict with its rms 0.0680."""
    assert main(["friction", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "does not reproduce Table 1" in text and "0.0680" in text
    png = tmp_path / "friction_fits.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    data = json.loads((tmp_path / "friction_fits.json").read_text())
    assert data["fits"]["stribeck"]["rms"] == pytest.approx(0.007619, abs=2e-6)


def test_cli_missing_table_returns_2(tmp_path, capsys):
    """A missing --table file is a ParameterError -> exit code 2 and a message naming it."""
    assert main(["friction", "--table", str(tmp_path / "x.csv")]) == 2
    assert "x.csv" in capsys.readouterr().err


def test_plot_fits_labels(table, fits):
    """The figure has the requested axis labels; ax together with slope_panel is refused."""
    import matplotlib.pyplot as plt

    from rotorbearing.friction.plot import plot_fits

    fig = plot_fits(table, fits)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "sliding speed v [m/s]"
    assert ax.get_ylabel() == "friction coefficient mu [-]"
    assert len(ax.get_lines()) == len(fits) + 1
    plt.close(fig)
    fig2, ax2 = plt.subplots()
    with pytest.raises(ParameterError, match="ax"):
        plot_fits(table, fits, ax=ax2, slope_panel=True)
    plt.close(fig2)
