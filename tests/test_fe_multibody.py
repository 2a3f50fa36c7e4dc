"""Validation of the finite-element shaft kind of the multibody model (``[shaft] kind = "fe"``).

References (never the code under test):

- the bearing kernel on FE station nodes: the segment law written out by hand (a linear contact
  spring ``k (|e| - c)`` along the normal, a given friction coefficient along the tangent,
  the torque ``-mu F_n R`` about x; module docstring of rotorbearing.multibody.contact_law);
- static reactions: ``closed_form.beam_static_deflection`` (the exact Timoshenko beam on point
  springs under self weight and a uniform load; independent of rotorbearing.fe), with every
  segment in contact, so that each segment is the spring ``k`` with ground offset ``-c``;
- eigenvalues: scipy's generalized symmetric eigensolver on the layout's matrices (an independent
  solver), the Timoshenko closed forms (bending pinned-pinned, torsion free-free, axial fixed-free)
  and the project's 20-body rigid chain (rotorbearing.multibody.modes, read only);
- Craig-Bampton: the full mesh it reduces (frequencies; the start-up response of a short run).

Tolerances: the static solve converges to 1e-3 N per coordinate (static settings), so reactions
to 1e-6 relative; eigenvalues of one matrix pair by two solvers to 1e-8; the closed forms at the
40-element mesh's own discretisation error (docs/fe_shaft.md: below 0.9 % up to 2 kHz, O(h^2)).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg as sla

from rotorbearing._validation import ParameterError
from rotorbearing.multibody import closed_form as cf
from rotorbearing.multibody.contact_law import ContactLawParams
from rotorbearing.multibody.fe_layout import fe_shaft_layout
from rotorbearing.multibody.fe_parts import FeStationKernel
from rotorbearing.multibody.params import MultibodyParams, ShaftParams


def _fe_params(modes=0, pressure_pa=None, **shaft):
    mp = MultibodyParams()
    mp = dataclasses.replace(mp, shaft=dataclasses.replace(mp.shaft, kind="fe", fe_modes=modes, **shaft))
    if pressure_pa is not None:
        mp = dataclasses.replace(mp, load_case=dataclasses.replace(mp.load_case, bearing_pressure_pa=pressure_pa))
    return mp


def test_station_kernel_is_the_fe_kinematics():
    """Two station nodes with large bending rotations ry, rz and their rates: the generalised force is
    the hand-written segment law on (uy, uz, rx) only (nothing on ux, ry, rz), and the stave input
    speed is rx' R + e_dot . t. Read as Tait-Bryan angles, the rotations would put sin(ry) of the
    torque on rz and sin(ry) rz' into the spin rate; this test fails then."""
    k, c, R, mu = 1e8, 1e-4, 0.0925, 0.3
    cp = ContactLawParams(clearance_m=c, stiffness_n_m=k, damping_n_s_m=0.0, radius_m=R, onset_m=0.0)
    ref = np.array([[1.0, 0, 0, 0, 0, 0], [2.0, 0, 0, 0, 0, 0]])
    ev = FeStationKernel(2, 2, ref, [0, 1], np.zeros((2, 3)), [0, 1], np.zeros((2, 2)), cp, None, False,
                         monolithic=False)
    ev.mu_seg[:] = mu
    q = np.array([1e-3, 3e-5, -1.5e-4, 7.0, 0.2, -0.3, 0.0, -2e-4, 0.0, 7.1, -0.25, 0.4])
    qt = np.array([0.0, 1e-3, 2e-3, 9.1, 5.0, -4.0, 0.0, 0.0, -1e-3, 9.2, 3.0, 6.0])
    Q = ev.force(q, qt)
    fn_ref, w_ref = [], []
    for j in range(2):
        ey, ez = q[6 * j + 1], q[6 * j + 2]
        e = math.hypot(ey, ez)
        ny, nz = ey / e, ez / e
        fn = k * (e - c)
        ff = mu * fn
        expect = np.zeros(6)
        expect[1], expect[2] = -fn * ny + ff * nz, -fn * nz - ff * ny  # -F_n n - F_f t, t = (-nz, ny)
        expect[3] = -ff * R
        np.testing.assert_allclose(Q[6 * j: 6 * j + 6], expect, rtol=1e-12, atol=1e-9)
        fn_ref.append(fn)
        w_ref.append(qt[6 * j + 3] * R + (-qt[6 * j + 1] * nz + qt[6 * j + 2] * ny))
    fn, w = ev.stave_inputs(q, qt)
    np.testing.assert_allclose(fn, fn_ref, rtol=1e-12)
    np.testing.assert_allclose(w, w_ref, rtol=1e-12)


def test_station_kernel_jacobian_is_the_force_derivative():
    """The analytic Jacobian on station nodes equals the central difference of the force (1e-6 relative
    of its largest entry), and has no ux, ry, rz rows or columns."""
    cp = ContactLawParams(clearance_m=1e-4, stiffness_n_m=1e8, damping_n_s_m=1e4, radius_m=0.0925, onset_m=0.0)
    ev = FeStationKernel(1, 1, np.array([[1.0, 0, 0, 0, 0, 0]]), [0], np.zeros((1, 3)), [0], np.zeros((1, 2)), cp,
                         None, False, monolithic=False)
    ev.mu_seg[:] = 0.25
    q = np.array([0.0, 4e-5, -1.6e-4, 3.0, 0.1, 0.2])
    qt = np.array([0.0, 1e-3, -2e-3, 9.0, 1.0, 2.0])
    J = ev.jacobian(q, qt, 1.0, 0.0)
    num = np.zeros((6, 6))
    for i in range(6):
        h = 1e-10 if i in (1, 2) else 1e-6
        dq = np.zeros(6)
        dq[i] = h
        num[:, i] = -(ev.force(q + dq, qt) - ev.force(q - dq, qt)) / (2 * h)
    np.testing.assert_allclose(J, num, atol=1e-6 * np.max(np.abs(J)))
    assert np.all(J[[0, 4, 5], :] == 0.0) and np.all(J[:, [0, 4, 5]] == 0.0)


def test_bad_shaft_kind_and_options_name_the_parameter():
    with pytest.raises(ParameterError, match=r"shaft.kind = 'beam'.*fe"):
        ShaftParams(kind="beam")
    with pytest.raises(ParameterError, match=r"shaft.fe_modes = -1 .*\[0, 400\]"):
        ShaftParams(fe_modes=-1)
    with pytest.raises(ParameterError, match=r"shaft.fe_n_elements = 1 .*\[2, 400\]"):
        ShaftParams(fe_n_elements=1)


def test_parts_on_rigid_bodies_refuse_the_fe_shaft_before_anything_is_built():
    """A tuned mass damper, the modes of the component list, the Exudyn linearisation and the viewer
    read or attach to the chain's rigid bodies: with shaft.kind = "fe" each is refused by one check
    (MultibodyParams.check_rigid_chain) naming the part and the kind, the first when the parameters
    are made, the others before a model is built. The drive train is accepted (its FE coupling:
    test_drive_train_on_the_fe_shaft_matches_the_chain)."""
    from rotorbearing.multibody.modes import compute_modes
    from rotorbearing.multibody.params import multibody_params_from_dict
    from rotorbearing.stability.linearise import linearise_steady_sliding
    from rotorbearing.viewer.show import view_model

    mp = _fe_params()
    assert dataclasses.replace(mp, drive=dataclasses.replace(mp.drive, model="train")).drive.model == "train"
    with pytest.raises(ParameterError, match=r"'tmd' \(a tuned mass damper.*got shaft.kind = 'fe'"):
        multibody_params_from_dict({"shaft": {"kind": "fe"}, "components": [
            {"kind": "tuned_mass_damper", "name": "tmd", "position_m": 2.0, "mass_kg": 10.0,
             "stiffness_n_m": 1e6, "damping_n_s_m": 10.0}]})
    for call, part in ((lambda: compute_modes(mp, "pinned-pinned"), "the modes of the component list"),
                       (lambda: linearise_steady_sliding(mp, 87.0), "the Exudyn linearisation"),
                       (lambda: view_model(mp), "the viewer")):
        with pytest.raises(ParameterError, match=rf"{part} needs shaft.kind = 'rigid_body_chain'; got shaft.kind = 'fe'"):
            call()


def _exact_segment_reactions(mp):
    """Closed-form segment and forward-support reactions [N] with every segment a spring k, offset -c."""
    k = mp.segment_stiffness_n_m
    c = mp.stern_bearing.clearance_m
    fs = mp.forward_support
    b1 = mp.bearing_aft_end_m
    b0 = b1 - mp.stern_bearing.length_m
    springs = [(x, k, -c) for x in mp.segment_centres_m()] + [(fs.position_m, fs.stiffness_n_m, 0.0)]
    _, r = cf.beam_static_deflection(mp.shaft, [0.0], springs=springs,
                                     distributed_loads=[(b0, b1, mp.extra_load_n / (b1 - b0))])
    return r[:-1], r[-1]


@pytest.mark.exudyn
@pytest.mark.validation
@pytest.mark.parametrize("modes", [0, 20])
def test_static_reactions_equal_the_exact_beam(modes):
    """0.2 MPa, frictionless static equilibrium of the FE kind (full mesh; Craig-Bampton with 20 modes,
    exact statically at its boundary, where the segments are): the six segment forces and the forward
    support reaction equal the exact beam on springs to 1e-6, and the force balance closes to 1e-9."""
    from rotorbearing.multibody.static import solve_static

    mp = _fe_params(modes, pressure_pa=0.2e6)
    r = solve_static(mp)
    seg, fwd = _exact_segment_reactions(mp)
    assert r.converged and np.all(seg > 0.0)
    np.testing.assert_allclose(r.segment_forces_n, seg, rtol=1e-6)
    assert r.forward_bearing_force_n[1] == pytest.approx(fwd, rel=1e-6)
    assert r.relative_residual < 1e-9


@pytest.mark.exudyn
@pytest.mark.validation
def test_static_reactions_against_the_rigid_chain():
    """0.2 MPa: the FE kind's forward-support reaction and total bearing force agree with the 20-body
    chain's within 0.1 %; the segment forces within 1 % only (measured 0.03-0.72 %), and there the
    chain is the one off the exact beam (its own error, within 1 %: shaft.py docstring), so the FE kind
    is closer to the closed form at every segment."""
    from rotorbearing.multibody.static import solve_static

    fe = solve_static(_fe_params(0, pressure_pa=0.2e6))
    mp = dataclasses.replace(MultibodyParams(), load_case=_fe_params(0, 0.2e6).load_case)
    chain = solve_static(mp)
    seg, fwd = _exact_segment_reactions(mp)
    assert fe.forward_bearing_force_n[1] == pytest.approx(chain.forward_bearing_force_n[1], rel=1e-3)
    assert fe.stern_bearing_force_n == pytest.approx(chain.stern_bearing_force_n, rel=1e-3)
    np.testing.assert_allclose(fe.segment_forces_n, chain.segment_forces_n, rtol=1e-2)
    assert np.all(np.abs(fe.segment_forces_n / seg - 1) < np.abs(chain.segment_forces_n / seg - 1))


@pytest.mark.exudyn
@pytest.mark.parametrize("modes", [0, 30])
def test_exudyn_eigenvalues_equal_scipy(modes):
    """Pinned-pinned shaft alone (no drive, no loads) built as the FE kind: Exudyn's
    ComputeODE2Eigenvalues of the assembled system equals scipy's eigh of the layout's matrices for
    every frequency above 0.5 Hz to 1e-8, with one rigid mode (free torsion) in both."""
    import exudyn as exu

    from rotorbearing.multibody.shaft_system import add_shaft_system

    mp = _fe_params(modes)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = add_shaft_system(mbs, mp, supports="pinned-pinned", drive=False, loads=False)
    mbs.Assemble()
    w2, _ = mbs.ComputeODE2Eigenvalues()
    f_exu = np.sort(np.sqrt(np.abs(np.asarray(w2)))) / (2 * math.pi)
    lay = h.layout
    f_np = np.sqrt(np.clip(sla.eigh(lay.stiffness, lay.mass, eigvals_only=True), 0.0, None)) / (2 * math.pi)
    assert f_exu.size == f_np.size == lay.n_coordinates
    assert np.sum(f_exu < 0.5) == np.sum(f_np < 0.5) == 1
    sel = f_np > 0.5
    np.testing.assert_allclose(f_exu[sel], f_np[sel], rtol=1e-8)


@pytest.mark.exudyn
@pytest.mark.validation
def test_modes_against_closed_forms_and_the_chain():
    """Pinned-pinned, every mode below 2 kHz of the FE kind's layout. The default 40-element target mesh
    (45 nodes with the stations) is within 0.9 % of the closed forms (measured: bending <= 0.81 %,
    torsion <= 0.85 %, axial <= 0.29 %; O(h^2)), 80 elements within 0.25 %. Against the 20-body chain:
    within 0.5 % for bending up to 1.1 kHz and torsion up to 700 Hz (both meshes); beyond, and for
    every axial mode (chain +1.2 ... +2.5 %), they differ by more, and there the chain is the one
    farther from the closed form than the 80-element FE shaft (at 40 elements the FE's own error,
    0.4-0.8 % for bending above 1.3 kHz, is of the chain's size)."""
    from rotorbearing.fe.modal import frequencies_by_kind
    from rotorbearing.multibody.modes import compute_modes

    mp = _fe_params()
    chain = compute_modes(MultibodyParams(), "pinned-pinned", n_modes=20)
    chains = {"bending": chain.bending_frequencies_hz, "torsion": chain.torsional_frequencies_hz,
              "axial": chain.axial_frequencies_hz}
    c_a = math.sqrt(mp.shaft.youngs_modulus_pa / mp.shaft.density_kg_m3)
    L = mp.shaft.length_m
    limits = {"bending": 1100.0, "torsion": 700.0, "axial": 0.0}
    for n_el, tol in ((40, 9e-3), (80, 2.5e-3)):
        fe = frequencies_by_kind(fe_shaft_layout(mp, "pinned-pinned", n_elements=n_el).model, 2000.0)
        refs = {"bending": cf.timoshenko_pinned_pinned_hz(mp.shaft, fe["bending"].size),
                "torsion": cf.torsion_free_free_hz(mp.shaft, fe["torsion"].size),
                "axial": (2 * np.arange(1, fe["axial"].size + 1) - 1) * c_a / (4 * L)}
        for kind, ref in refs.items():
            f = fe[kind]
            c = np.asarray(chains[kind])[: f.size]
            assert f.size >= 4
            assert np.max(np.abs(f / ref - 1)) < tol
            near = f < limits[kind]
            assert np.all(np.abs(f[near] / c[near] - 1) < 5e-3)
            off = np.abs(f / c - 1) >= 5e-3
            if n_el == 80:
                assert np.all(np.abs(c[off] / ref[off] - 1) > np.abs(f[off] / ref[off] - 1))


@pytest.mark.validation
@pytest.mark.parametrize("modes, bounds", [(20, (3e-3, 3e-2, None)), (30, (2e-3, 3e-3, 0.1)),
                                           (60, (1e-4, 5e-4, 2e-3))])
def test_craig_bampton_frequencies_converged(modes, bounds):
    """Service supports (the shaft on its forward support; the contact bearing is not in the layout):
    the largest relative error of the Craig-Bampton layout's frequencies (boundary: the six segment
    stations with all six DOFs and the signal stations) against the full 40-element mesh, below 500 Hz
    / 1 kHz / 2 kHz (measured: N = 20: 2.9e-3 / 2.6e-2 / 1.5; N = 30: 1.6e-3 / 2.7e-3 / 9.7e-2;
    N = 60: 4.7e-5 / 2.7e-4 / 1.9e-3). None: not asserted (the band is not resolved)."""
    mp = _fe_params()

    def freqs(lay):
        return np.sqrt(np.clip(sla.eigh(lay.stiffness, lay.mass, eigvals_only=True), 0, None)) / (2 * math.pi)

    f_full = freqs(fe_shaft_layout(mp, "service", n_modes=0))
    f_red = freqs(fe_shaft_layout(mp, "service", n_modes=modes))
    for f_max, bound in zip((500.0, 1000.0, 2000.0), bounds):
        if bound is None:
            continue
        idx = np.flatnonzero((f_full > 0.5) & (f_full < f_max))
        assert idx[-1] < f_red.size
        assert np.max(np.abs(f_red[idx] / f_full[idx] - 1)) < bound


@pytest.mark.exudyn
@pytest.mark.validation
def test_craig_bampton_start_up_converges_to_the_full_mesh():
    """0.2 MPa, 87 rpm, step 1e-4 s, a 20 ms start-up ramp and 30 ms recorded, staves partitioned, a
    constant friction coefficient 0.15 (the FIV reference's kind of law: no stick-slip, so the response
    is a smooth function of the basis): the mid-bearing journal position, total normal force, aft spin
    rate, stave displacement and friction torque of the Craig-Bampton kind approach the full mesh's at
    every sample as N grows (measured largest difference over the signal's range: N = 20: 0.40 %,
    N = 40: 0.045 %, N = 80: 0.004 %). With the stick-slip law the runs are too sensitive for a
    trajectory comparison (full vs CB differ by 1-15 % of the range with no trend in N, as two runs with
    different Newton tolerances do): there the bases are compared on ensembles
    (benchmarks/bench_fe_coupled.py)."""
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.friction.laws import Quadratic
    from rotorbearing.multibody.simulate import simulate_multibody

    law = Quadratic(0.15, 0.0, 0.0, variable="m_s")
    out = {}
    for modes in (0, 20, 40):
        over = {"solver": {"step_s": 1e-4}, "operating": {"ramp_s": 0.02, "settle_s": 0.0, "record_s": 0.03},
                "shaft": {"kind": "fe", "fe_modes": modes}}
        r = simulate_multibody(campaign_params("0.2mpa", 87.0, "default", over), law=law)
        assert r.success
        out[modes] = r
    for modes, bound in ((20, 5e-3), (40, 1e-3)):
        for name in ("journal_z_mid", "normal_force_total", "spin_rate", "stave_x", "friction_torque"):
            x, y = out[0][name], out[modes][name]
            assert np.max(np.abs(x - y)) < bound * np.ptp(x), (modes, name)


@pytest.mark.exudyn
@pytest.mark.validation
def test_drive_train_on_the_fe_shaft_matches_the_chain():
    """The drive train (motor, gear, PI controller, coupling) on the FE shaft (CB 40) against the same
    train on the rigid chain, whose torsion with the train is validated against the frequency equation
    (tests/test_multibody_drive_train.py): 0.2 MPa, 87 rpm, the default preset, 0.05 s ramp and 0.1 s
    record. The two shafts' mean drive torque, motor torque, spin rate and motor speed agree (measured
    over a 0.2 s record: 381.05 / 380.81 N m, 210.65 / 210.53 N m, 9.1015 / 9.1021 rad/s); within 1 %
    for the torques (stave stick-slip scatter between two shaft formulations), 0.1 % for the speeds; the
    drive and motor torques are positive (same sensor signs). Right after the ramp the controller's
    8.8 Hz mode still rings, so the drive torque is not yet the friction torque (334 against 373 N m);
    the comparison is between the shafts, at the same instant of the same transient."""
    from rotorbearing.case.spec import preset_params
    from rotorbearing.multibody.simulate import simulate_multibody

    R = dataclasses.replace
    out = {}
    for kind in ("rigid_body_chain", "fe"):
        p = preset_params("0.2mpa", 87.0, "default")
        p = R(p, drive=R(p.drive, model="train"), shaft=R(p.shaft, kind=kind, fe_modes=40),
              operating=R(p.operating, settle_s=0.0, record_s=0.1))
        r = simulate_multibody(p)
        assert r.status == "success", (kind, r.message)
        out[kind] = {k: float(np.mean(r.signals[k])) for k in ("drive_torque", "motor_torque", "spin_rate",
                                                                  "motor_speed", "friction_torque")}
    a, b = out["rigid_body_chain"], out["fe"]
    for k in ("drive_torque", "motor_torque"):
        assert b[k] == pytest.approx(a[k], rel=1e-2), k
    for k in ("spin_rate", "motor_speed"):
        assert b[k] == pytest.approx(a[k], rel=1e-3), k
    assert b["drive_torque"] > 0.0 and b["motor_torque"] > 0.0  # the same sensor signs as the chain's
