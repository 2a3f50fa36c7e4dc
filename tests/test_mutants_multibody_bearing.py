"""Tests that kill the surviving mutants of rotorbearing/multibody/bearing_object.py (benchmarks/mutation/).

bearing.py is the stern bearing's component in the Exudyn model; the suite's runs preloaded the staves of
the partitioned coupling only through simulate_multibody and never read the static summary's eccentricity
vectors. Expected values: the static summary's eccentricity vector is ``|e| n`` (its length is the
eccentricity, pointing down under the weight); the stave preload is the static friction deflection
``x0 = sum_segments F_n mu / k_stave`` with a constant law ``mu = 0.15 tanh(Omega R / v_reg)`` computed in
numpy from the static normal forces; a run that starts from that preload at speed starts the staves in
equilibrium (m a = F_f - k x0 = 0 at t = 0), in the monolithic coupling too.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rotorbearing.friction.laws import Quadratic

pytestmark = pytest.mark.exudyn

CONSTANT_MU = Quadratic(c0=0.15, c1=0.0, c2=0.0, variable="m_s", name="constant-test")


def _params(**solver):
    from rotorbearing.multibody.params import MultibodyParams, OperatingParams

    p = MultibodyParams(operating=OperatingParams(ramp_s=0.0, settle_s=0.0, record_s=0.001))
    return dataclasses.replace(p, solver=dataclasses.replace(p.solver, **solver)) if solver else p


def _built_at_equilibrium(p):
    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.multibody.static import equilibrate

    built = build_multibody(p, law=CONSTANT_MU)
    built.mbs.Assemble()
    r = equilibrate(built)
    assert r.converged
    comp = next(c for c in built.components if c.name == "stern_bearing")
    return built, comp, r.components["stern_bearing"]


def test_static_summary_eccentricity_vectors_and_default_preload():
    """Static summary: each segment's eccentricity vector has length |e| and points down (z < 0) under
    the weight. before_run(built) preloads by default: x0 per stave = F_n 0.15 tanh(Omega R / v_reg) / k
    (one stave per segment by default; numpy from the static segment forces)."""
    p = _params()
    built, comp, s = _built_at_equilibrium(p)
    ecc, ecc_yz = np.asarray(s["eccentricity_m"]), np.asarray(s["eccentricity_yz_m"])
    np.testing.assert_allclose(np.linalg.norm(ecc_yz, axis=1), ecc, rtol=1e-12)
    assert np.all(ecc_yz[:, 1] < 0.0)
    info = comp.before_run(built)
    br = built.handles["stern_bearing"]
    omega = float(built.handles["drive"].speed.omega(0.0))
    assert omega > 0.0
    w = omega * p.shaft.radius_m
    mu = 0.15 * np.tanh(w / p.solver.friction_v_reg_m_s)
    fn = np.asarray(s["segment_forces_n"])
    x0 = np.bincount(br.segment_stave_index, weights=fn * mu, minlength=br.n_staves) / p.stave_modal()[1]
    np.testing.assert_allclose(info["stave_preload_m"], x0, rtol=1e-6)
    # at 1 rad/s too: w = R
    mu1 = 0.15 * np.tanh(p.shaft.radius_m / p.solver.friction_v_reg_m_s)
    x1 = np.bincount(br.segment_stave_index, weights=fn * mu1, minlength=br.n_staves) / p.stave_modal()[1]
    np.testing.assert_allclose(comp.preload_staves(built, 1.0), x1, rtol=1e-6)


def test_monolithic_staves_start_in_equilibrium_from_their_preload():
    """Monolithic coupling (staves as Exudyn coordinates), started at speed: the preload is written into
    the staves' own coordinates, so their initial accelerations (F_f - k x0) / m vanish: below 1 % of the
    largest friction force over m (a preload written elsewhere, or none, starts them at F_f / m)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p = _params(stave_coupling="monolithic")
    res = simulate_multibody(p, law=CONSTANT_MU)
    assert res.status == "success", res.message
    m = p.stave_modal()[0]
    scale = np.abs(res["friction_force"][0]).max() / m
    assert scale > 0.0
    assert np.abs(res["stave_a"][0]).max() < 0.01 * scale


def test_partitioned_signals_use_the_stave_velocity_of_each_time():
    """Partitioned staves released from rest at speed (no preload) swing at up to ~0.25 m/s; the recorded
    sliding speed plus the stave velocity is the journal surface speed Omega R + e_dot . t, within
    0.02 m/s of Omega R = 87 rpm * 2 pi / 60 * 0.0925 m = 0.8427 m/s at every sample (the journal's lateral
    velocity is the rest). The braking torque is sum F_f R (positive)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p = _params()
    p = dataclasses.replace(p, operating=dataclasses.replace(p.operating, record_s=0.002))
    res = simulate_multibody(p, law=CONSTANT_MU, preload=False)
    assert res.status == "success", res.message
    sv = np.asarray(res["stave_v"])
    assert np.ptp(sv) > 0.2
    omega_r = 87.0 * 2.0 * np.pi / 60.0 * p.shaft.radius_m
    np.testing.assert_allclose(np.asarray(res["sliding_speed"]) + sv, omega_r, atol=0.02)
    torque = np.asarray(res["friction_force"]).sum(axis=1) * p.shaft.radius_m
    assert np.all(torque > 0.0)
    np.testing.assert_allclose(res["friction_torque"], torque, rtol=1e-12)
