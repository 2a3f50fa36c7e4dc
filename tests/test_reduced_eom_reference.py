"""The reduced model's equation of motion against an independent numpy reference written here.

``ReducedSystem.rhs`` and ``rhs_scalar`` evaluate the compiled equation of motion
(:func:`rotorbearing.kernels.oscillator.stave_acceleration`), the one implementation of
``x'' = (N(t) mu_s(v - x') - c x' - k x) / m``. This file keeps a second, deliberately
independent version of the formula (numpy: ``np.sin`` / ``np.interp`` for N(t), the Stribeck
law and ``tanh`` written out, the paper's ``C0 + q_s v_rel``) so that a change of the kernel is
caught. Tolerance 1e-12 relative: the two differ only by the order of floating-point
operations (``v * (1/v_reg)`` against ``v / v_reg``, ``n * (1/A)`` against ``n / A``).
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbearing.friction import Stribeck
from rotorbearing.reduced.model import build_reduced
from rotorbearing.reduced.normal_force import ConstantNormal, PaperNormal, SampledNormal, SineNormal
from rotorbearing.reduced.params import LinearizedFriction, OscillatorParams

V_REG = 1e-2
LAW = Stribeck(mu0=0.63, mu1=0.11, a=3.15, b=5e-4)
STAVE = OscillatorParams(mass_kg=0.04, damping_n_s_m=13.6, stiffness_n_m=2.9e6)
T_REC = np.linspace(0.0, 0.01, 201)
N_REC = 3700.0 + 290.0 * np.sin(2 * np.pi * 76.0 * T_REC + 0.7)


def _ref_normal(kind, t):
    if kind == "constant":
        return np.full_like(t, 3700.0)
    if kind == "sine":
        return np.maximum(100.0 + 300.0 * np.sin(480.0 * t + 0.7), 0.0)
    if kind == "paper":
        return 1.0 * 2.0 * np.sin(3.0 * t)
    return np.interp(t, T_REC, N_REC)


def _normal(kind):
    return {"constant": ConstantNormal(3700.0), "sine": SineNormal(100.0, 300.0, 480.0, 0.7, unilateral=True),
            "paper": PaperNormal(1.0, 2.0, 3.0), "sampled": SampledNormal(T_REC, N_REC)}[kind]


def _ref_stribeck_signed(vr):
    a = np.abs(vr)
    mu = LAW.mu1 + (LAW.mu0 - LAW.mu1) * np.exp(-LAW.a * a) + LAW.b * a
    return mu * np.tanh(vr / V_REG)


CASES = [("stribeck", "constant"), ("stribeck", "sine"), ("stribeck", "sampled"), ("linear", "paper"),
         ("linear", "sampled")]


@pytest.mark.parametrize("law_kind,normal_kind", CASES)
def test_rhs_equals_the_independent_reference(law_kind, normal_kind):
    speed = 0.84
    if law_kind == "linear":
        friction, osc = LinearizedFriction(0.409, -0.000722545), OscillatorParams()
    else:
        friction, osc = LAW, STAVE
    system = build_reduced(osc, friction, _normal(normal_kind), speed, v_reg_m_s=V_REG)
    rng = np.random.default_rng(3)
    t = rng.uniform(0.0, 0.01, 300)
    x = 1e-4 * rng.standard_normal(300)
    xd = speed + 0.05 * rng.standard_normal(300)
    xd[:20] = speed + 1e-3 * rng.standard_normal(20)  # near stick, inside the tanh band
    vr = speed - xd
    if law_kind == "linear":
        mu = 0.409 - 0.000722545 * vr
    else:
        mu = _ref_stribeck_signed(vr)
    ref = (_ref_normal(normal_kind, t) * mu - osc.damping_n_s_m * xd - osc.stiffness_n_m * x) / osc.mass_kg
    scale = np.maximum(np.abs(ref), 1.0)
    vec = system.rhs(t, np.vstack([x, xd]))
    assert np.all(vec[0] == xd)
    assert np.max(np.abs(vec[1] - ref) / scale) < 1e-12
    f = system.rhs_scalar()
    one = np.array([f(t[i], np.array([x[i], xd[i]]))[1] for i in range(t.size)])
    assert np.max(np.abs(one - ref) / scale) < 1e-12
    assert np.array_equal(one, vec[1])  # the scalar and the vectorised path are the same formula
