"""Tests that kill the surviving mutants of rotorbearing/reduced/model.py (benchmarks/mutation/).

The reduced model's suite checked trajectories of the paper's m = k = 1 system, where ``/ m`` and
``* m`` are the same, and never asked for the damping coefficient of a friction law over many
states, the forcing at other masses, the notes of a case or of a forced paper system, the pressure
of a negative normal force, or the refusals at the ends of the ranges. Expected values here are
the formulas of the docstrings written out in numpy with their own inputs (eq 7' and its
linearisation), closed forms (``2 pi / w``, ``K_b (C0 + q_s v)``), or the parameters' documented
ranges; never the code under test.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
from pathlib import Path

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.friction.laws import Stribeck
from rotorbearing.friction.pressure import HerseyScaled
from rotorbearing.reduced.model import ReducedSystem, build_case, build_reduced, paper_system
from rotorbearing.reduced.normal_force import ConstantNormal, SineNormal
from rotorbearing.reduced.params import LinearizedFriction, OscillatorParams, load_cases_toml

CASES_TOML = Path(__file__).resolve().parents[1] / "models" / "paper_reduced.toml"
#: A stave that is not the paper's m = k = 1: the mass then tells / m from * m and ** m.
OSC = OscillatorParams(mass_kg=2.5, stiffness_n_m=40.0, damping_n_s_m=0.3)
C0, Q_S, V = 0.409, -0.000722545, 0.83
MU0, MU1, A_S_M, B_S_M = 0.6, 0.11, 3.0, 0.02


def _sine(t):
    """The normal force of ``SineNormal(3, 1, 2)``: ``3 + sin(2 t)`` [N]."""
    return 3.0 + np.sin(2.0 * np.asarray(t, dtype=float))


def _stribeck_signed(v_rel, v_reg):
    """``mu(|v_r|) tanh(v_r / v_reg)`` of Stribeck eq. (5) + ``b v`` and its v_r derivative, in numpy."""
    a = np.abs(v_rel)
    th = np.tanh(v_rel / v_reg)
    m = MU1 + (MU0 - MU1) * np.exp(-A_S_M * a) + B_S_M * a
    dm = -A_S_M * (MU0 - MU1) * np.exp(-A_S_M * a) + B_S_M
    return m * th, dm * np.sign(v_rel) * th + m * (1.0 - th ** 2) / v_reg


def test_linear_damping_coefficient_over_an_array_of_times():
    """``d(t) = (c + q_s N(t)) / m`` (docstring; paper eq 9 with m != 1) at an array of times, with
    N = 3 + sin(2 t) written out; a scalar time gives a Python float of the same formula."""
    s = build_reduced(OSC, LinearizedFriction(C0, Q_S), SineNormal(3.0, 1.0, 2.0), V)
    t = np.linspace(0.0, 4.0, 9)
    ref = (OSC.damping_n_s_m + Q_S * _sine(t)) / OSC.mass_kg
    np.testing.assert_allclose(s.damping_coefficient(t), ref, rtol=1e-14)
    d = s.damping_coefficient(0.7)
    assert type(d) is float
    assert d == pytest.approx((0.3 + Q_S * (3.0 + math.sin(1.4))) / 2.5, rel=1e-14)


def test_law_damping_coefficient_over_an_array_of_states():
    """For a friction law ``d = (c + N d mu_s / d v_r) / m`` at the state (docstring, and the
    Jacobian's -a22), with ``mu_s = mu(|v_r|) tanh(v_r / v_reg)`` of Stribeck + b v written out in
    numpy and differentiated by hand: one time, four states (inside and outside the v_reg band,
    both signs of v_r); a single state gives a float."""
    v_reg = 0.01
    s = build_reduced(OSC, Stribeck(mu0=MU0, mu1=MU1, a=A_S_M, b=B_S_M), ConstantNormal(4.0), 0.5,
                      v_reg_m_s=v_reg)
    xd = np.array([0.0, 0.3, 0.495, 0.8])
    y = np.vstack([np.zeros_like(xd), xd])
    _, dmu = _stribeck_signed(0.5 - xd, v_reg)
    ref = (OSC.damping_n_s_m + 4.0 * dmu) / OSC.mass_kg
    np.testing.assert_allclose(s.damping_coefficient(0.0, y), ref, rtol=1e-10)
    d = s.damping_coefficient(0.0, np.array([0.0, 0.3]))
    assert float(d) == pytest.approx(ref[1], rel=1e-10)
    # the Jacobian's a22 is -d (Liouville's trace, docstring)
    assert s.jacobian(0.0, [0.0, 0.495])[1, 1] == pytest.approx(-ref[2], rel=1e-10)


def test_forcing_is_n_mu_of_v_over_m():
    """``forcing(t) = N(t) (C0 + q_s v) / m`` (docstring, the state-independent part of eq 7' with
    the linearised law) at m = 2.5 over an array of times and at one time; a friction law refuses it."""
    s = build_reduced(OSC, LinearizedFriction(C0, Q_S), SineNormal(3.0, 1.0, 2.0), V)
    t = np.linspace(0.0, 4.0, 9)
    np.testing.assert_allclose(s.forcing(t), _sine(t) * (C0 + Q_S * V) / 2.5, rtol=1e-14)
    assert float(s.forcing(0.25)) == pytest.approx((3.0 + math.sin(0.5)) * (C0 + Q_S * V) / 2.5, rel=1e-14)
    law = build_reduced(OSC, Stribeck(mu0=MU0, mu1=MU1, a=A_S_M), ConstantNormal(4.0), 0.5)
    with pytest.raises(ParameterError, match="linearised friction only"):
        law.forcing(0.0)


def test_case_notes_record_the_frequency_as_given():
    """build_case records the case's angular frequency, its unit and its value in rad/s: fig7's
    w = 10 rad/s (models/paper_reduced.toml), the same case read in Hz gives 2 pi 10 rad/s; the
    constant-force fig6 has no frequency notes."""
    cases = load_cases_toml(CASES_TOML)
    notes = build_case(cases["fig7"]).notes
    assert (notes["omega_input"], notes["omega_unit"], notes["omega_rad_s"]) == (10.0, "rad/s", 10.0)
    hz = dataclasses.replace(cases["fig7"], normal=dataclasses.replace(cases["fig7"].normal, omega_unit="Hz"))
    notes = build_case(hz).notes
    assert notes["omega_unit"] == "Hz"
    assert notes["omega_rad_s"] == pytest.approx(2.0 * math.pi * 10.0, rel=1e-15)
    assert not {"omega_input", "omega_unit", "omega_rad_s"} & set(build_case(cases["fig6"]).notes)


@pytest.mark.parametrize("omega", [10.0, 0.37])
def test_paper_system_period_note(omega):
    """A forced paper system notes its period 2 pi / w [s] (closed form), also for w given in Hz (1 / f)."""
    assert paper_system(1.0, omega).notes["period_s"] == pytest.approx(2.0 * math.pi / omega, rel=1e-15)
    assert paper_system(1.0, omega_hz=omega).notes["period_s"] == pytest.approx(1.0 / omega, rel=1e-14)


def test_paper_static_equilibrium_scales_with_k_b():
    """With y_j = 1 the normal force is K_b, so x* = K_b (C0 + q_s v) / k with k = 1 (eq 10), here
    for a K_b that is not an integer (2.5)."""
    s = paper_system(k_b=2.5)
    assert s.normal(0.0) == 2.5
    assert s.static_equilibrium() == pytest.approx(2.5 * (C0 + Q_S * V), rel=1e-14)


def test_static_equilibrium_without_stiffness_is_refused():
    """k = 0 has no static offset (x* = N mu / k): a ParameterError naming stiffness_n_m, not inf."""
    s = build_reduced(OscillatorParams(1.0, 0.0, 0.0), LinearizedFriction(C0, Q_S), ConstantNormal(1.0), V)
    with pytest.raises(ParameterError, match="stiffness_n_m"):
        s.static_equilibrium()


def test_pressure_of_a_lifting_normal_force_is_zero():
    """The law sees ``p = max(N, 0) / A`` (docstring): N = -5, -0.5, 0 give 0 Pa, N = 2 kN gives
    2000 / A (numpy, with the area given)."""
    area = 0.01875
    s = build_reduced(OSC, HerseyScaled(Stribeck(mu0=MU0, mu1=MU1, a=A_S_M)), ConstantNormal(2000.0), 0.5,
                      contact_area_m2=area)
    np.testing.assert_allclose(s.pressure(np.array([-5.0, -0.5, 0.0, 2000.0])), [0.0, 0.0, 0.0, 2000.0 / area],
                               rtol=1e-15, atol=0.0)


def test_regularisation_speed_range_and_default():
    """v_reg_m_s > 0 (build_reduced's docstring): 0 is refused naming it, 1e-12 is kept; a
    ReducedSystem made directly has build_reduced's default regularisation speed (its signature)."""
    parts = (OSC, LinearizedFriction(C0, Q_S), ConstantNormal(1.0), V)
    with pytest.raises(ParameterError, match="v_reg_m_s"):
        build_reduced(*parts, v_reg_m_s=0.0)
    assert build_reduced(*parts, v_reg_m_s=1e-12).v_reg_m_s == 1e-12
    default = inspect.signature(build_reduced).parameters["v_reg_m_s"].default
    assert ReducedSystem(*parts).v_reg_m_s == default == 1e-3


def test_systems_are_hashable_by_identity():
    """A ReducedSystem carries a notes dict and caches its compiled kernel on itself, so it compares
    and hashes by identity (eq=False): it can key a dict, and two systems of the same parts are two keys."""
    a = paper_system(1.0, 10.0)
    b = paper_system(1.0, 10.0)
    table = {a: 1, b: 2}
    assert (len(table), table[a], table[b]) == (2, 1, 2)
