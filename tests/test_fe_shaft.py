"""Validation of the finite-element shaft (rotorbearing.fe) against closed forms.

References (the expected values are never taken from the code under test):

- bending: Timoshenko pinned-pinned frequency equation and the free-free transcendental
  determinant solved with scipy's brentq (Han, Benaroya & Wei 1999), both in
  :mod:`rotorbearing.multibody.closed_form` (independent of rotorbearing.fe);
  Euler-Bernoulli ``(n pi / L)^2 sqrt(EI / rho A)``;
- torsion and axial rods: ``f_n = n c / 2L`` (free-free), ``(2n - 1) c / 4L`` (fixed-free),
  c = sqrt(G / rho) or sqrt(E / rho) (Rao 2007, rods);
- the spinning Timoshenko shaft, pinned-pinned: per mode k = n pi / L the determinant of
  ``w = W sin kx, psi = Psi cos kx`` in the equations of Friswell et al. (2010, ch. 5)
  with the gyroscopic moment rho J Omega, solved in the test with brentq;
- Craig-Bampton: the full mesh it reduces (frequencies below 2 kHz), exact statics at the
  boundary DOFs (Craig & Bampton 1968);
- the rigid chain: rotorbearing.multibody.modes (read only) beside the closed forms.

Tolerances: 0.1 % (the issue's) at a mesh where the discretisation error is below it, and
the convergence orders the element theory predicts (cubic Hermite bending: O(h^4) for
Euler-Bernoulli; the interdependent Timoshenko element O(h^2) with a small constant, from
its constant shear strain per element; linear torsion/axial elements O(h^2)).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rotorbearing._validation import ParameterError
from rotorbearing.fe import FeShaftParams, ModalDamping, PointSupport, RayleighDamping, build_fe_shaft
from rotorbearing.fe import pinned_pinned, with_damping
from rotorbearing.fe.elements import SectionProperties, element_matrices
from rotorbearing.fe.modal import complex_modes, frequencies_by_kind, undamped_modes, whirl_frequencies
from rotorbearing.fe.reduction import craig_bampton
from rotorbearing.multibody import closed_form as cf
from rotorbearing.multibody.params import MultibodyParams, ShaftParams

SHAFT = ShaftParams()  # 5 m x 185 mm steel, the chain's parameters
L = SHAFT.length_m


def _fe(n_elements, supports=(), **kw):
    return build_fe_shaft(FeShaftParams.from_shaft(SHAFT, n_elements=n_elements, **kw), supports)


def _rel(a, b):
    return np.abs(np.asarray(a) / np.asarray(b) - 1.0)


def test_element_stiffness_is_the_exact_timoshenko_end_stiffness():
    """Each bending plane's stiffness equals Przemieniecki's (1968, sec. 5.6) exact prismatic-beam matrix
    ``EI / (l^3 (1 + phi)) [[12, 6l, -12, 6l], [6l, (4 + phi) l^2, ...]]``, phi = 12 EI / (k_s G A l^2),
    written here; the free element has exactly six rigid-body modes and mass rho A l."""
    p = FeShaftParams.from_shaft(SHAFT)
    s = SectionProperties.from_params(p)
    le = 0.3
    m, k, _ = element_matrices(s, le)
    phi = 12 * s.ei_n_m2 / (s.ksga_n * le**2)
    ref = s.ei_n_m2 / (le**3 * (1 + phi)) * np.array(
        [[12, 6 * le, -12, 6 * le], [6 * le, (4 + phi) * le**2, -6 * le, (2 - phi) * le**2],
         [-12, -6 * le, 12, -6 * le], [6 * le, (2 - phi) * le**2, -6 * le, (4 + phi) * le**2]])
    y = [1, 5, 7, 11]
    np.testing.assert_allclose(k[np.ix_(y, y)], ref, rtol=1e-12, atol=1e-6 * ref.max())
    sz = np.diag([1.0, -1.0, 1.0, -1.0])  # (uz, -ry) plane
    z = [2, 4, 8, 10]
    np.testing.assert_allclose(sz @ k[np.ix_(z, z)] @ sz, ref, rtol=1e-12, atol=1e-6 * ref.max())
    ev = np.linalg.eigvalsh(k)
    assert np.sum(np.abs(ev) < 1e-9 * ev.max()) == 6
    assert m[np.ix_([1, 7], [1, 7])].sum() == pytest.approx(s.rho_a_kg_m * le, rel=1e-12)


def test_pinned_pinned_bending_matches_timoshenko_within_0p1_percent():
    """First 5 pinned-pinned bending frequencies (40 elements) within 0.1 % of the Timoshenko
    frequency equation (shear + rotary inertia; 15.005, 59.73, 133.31, 234.4, 361.3 Hz)."""
    f = frequencies_by_kind(_fe(40, pinned_pinned(L)))["bending"][:5]
    assert np.max(_rel(f, cf.timoshenko_pinned_pinned_hz(SHAFT, 5))) < 1e-3


def test_free_free_bending_matches_timoshenko_within_0p1_percent():
    """First 5 free-free elastic bending frequencies (40 elements) within 0.1 % of the roots of the
    free-free Timoshenko determinant (brentq); six rigid-body modes."""
    r = frequencies_by_kind(_fe(40))
    assert r["n_rigid"] == 6
    assert np.max(_rel(r["bending"][:5], cf.timoshenko_free_free_hz(SHAFT, 5))) < 1e-3


def test_torsion_and_axial_match_the_rod_closed_forms():
    """Torsion free-free and fixed-free, axial free-free and fixed-free (80 elements, first 3 modes)
    within 0.1 % of n c / 2L and (2n - 1) c / 4L."""
    n = np.arange(1, 4)
    c_t, c_a = math.sqrt(SHAFT.shear_modulus_pa / SHAFT.density_kg_m3), math.sqrt(SHAFT.youngs_modulus_pa /
                                                                                  SHAFT.density_kg_m3)
    free = frequencies_by_kind(_fe(80))
    assert np.max(_rel(free["torsion"][:3], n * c_t / (2 * L))) < 1e-3
    assert np.max(_rel(free["axial"][:3], n * c_a / (2 * L))) < 1e-3
    clamp = PointSupport(0.0, fixed=("ux", "rx"))  # axially and torsionally fixed at x = 0
    fixed = frequencies_by_kind(_fe(80, (clamp,)))
    assert np.max(_rel(fixed["torsion"][:3], (2 * n - 1) * c_t / (4 * L))) < 1e-3
    assert np.max(_rel(fixed["axial"][:3], (2 * n - 1) * c_a / (4 * L))) < 1e-3


def _errors(n_elements, reference, kind="bending", supports=None, **kw):
    r = frequencies_by_kind(_fe(n_elements, pinned_pinned(L) if supports is None else supports, **kw))
    return _rel(r[kind][: len(reference)], reference)


def test_mesh_convergence_orders():
    """Halving the element length: Euler-Bernoulli bending error falls 2^4-fold (log2 rate > 3.8, cubic
    Hermite), Timoshenko bending and torsion 2^2-fold (rate in [1.9, 2.6]) against the closed forms."""
    eb = cf.eb_pinned_pinned_hz(SHAFT, 3)
    e = [_errors(n, eb, shear=False, rotary_inertia=False) for n in (10, 20, 40)]
    assert np.all(np.log2(e[0] / e[1]) > 3.8) and np.all(np.log2(e[1] / e[2]) > 3.8)
    tim = cf.timoshenko_pinned_pinned_hz(SHAFT, 3)
    e = [_errors(n, tim) for n in (20, 40, 80)]
    rates = np.log2(e[1] / e[2])
    assert np.all((rates > 1.9) & (rates < 2.6)) and np.all(e[2] < e[1])
    tor = cf.torsion_free_free_hz(SHAFT, 3)
    e = [_errors(n, tor, "torsion", ()) for n in (20, 40)]
    assert np.all(np.abs(np.log2(e[0] / e[1]) - 2.0) < 0.05)


def _spinning_timoshenko_hz(n, omega_rad_s, sign):
    """Whirl frequency [Hz] of pinned-pinned mode n: root of
    (kGA k^2 - rho A w^2)(EI k^2 + kGA - rho I w^2 + sign rho J Omega w) - (kGA k)^2 = 0
    (sign +1 forward, -1 backward) near the non-rotating Timoshenko value."""
    E, G, rho = SHAFT.youngs_modulus_pa, SHAFT.shear_modulus_pa, SHAFT.density_kg_m3
    A, I, J = SHAFT.area_m2, SHAFT.second_moment_m4, SHAFT.polar_moment_m4
    kga = SHAFT.shear_coefficient * G * A
    k = n * math.pi / L

    def det(w):
        return (kga * k * k - rho * A * w * w) * (E * I * k * k + kga - rho * I * w * w
                                                 + sign * rho * J * omega_rad_s * w) - (kga * k) ** 2

    w0 = 2 * math.pi * cf.timoshenko_pinned_pinned_hz(SHAFT, n)[-1]
    return brentq(det, 0.8 * w0, 1.25 * w0, xtol=1e-12) / (2 * math.pi)


def test_gyroscopic_whirl_split_matches_the_spinning_timoshenko_shaft():
    """At 3000 rpm, pinned-pinned, 40 elements: backward and forward whirl of the first 5 bending pairs
    within 0.1 % of the spinning Timoshenko closed form, and the split f_F - f_B within 0.2 %."""
    om = 3000.0 * 2 * math.pi / 60.0
    bwd, fwd = whirl_frequencies(_fe(40, pinned_pinned(L)), om, 5)
    rb = np.array([_spinning_timoshenko_hz(n, om, -1) for n in range(1, 6)])
    rf = np.array([_spinning_timoshenko_hz(n, om, +1) for n in range(1, 6)])
    assert np.max(_rel(bwd, rb)) < 1e-3 and np.max(_rel(fwd, rf)) < 1e-3
    assert np.max(_rel(fwd - bwd, rf - rb)) < 2e-3
    assert np.all(rf - rb > 0.0)


def _contact_stations():
    mp = MultibodyParams()
    seg = tuple(mp.segment_centres_m())
    fwd = mp.forward_support.position_m
    return seg, fwd


@pytest.mark.parametrize("supports,n_modes", [("pinned-pinned", 80), ("free-free", 100)])
def test_craig_bampton_converges_below_2khz(supports, n_modes):
    """Craig-Bampton with the contact-segment DOFs (uy, uz, rx) and the forward support (ux, uy, uz) as
    boundary: every frequency below 2 kHz within 0.1 % of the full 40-element mesh with 80
    (pinned-pinned) / 100 (free-free) fixed-interface modes, and 20 modes are not enough (> 0.1 %)."""
    seg, fwd = _contact_stations()
    full = _fe(40, pinned_pinned(L) if supports == "pinned-pinned" else (), station_positions_m=(*seg, fwd))
    f_full, _ = undamped_modes(full)
    band = (f_full > 0.5) & (f_full < 2000.0)
    dofs = [("uy", "uz", "rx")] * len(seg) + [("ux", "uy", "uz")]
    errs = []
    for n in (20, n_modes):
        f_red, _ = undamped_modes(craig_bampton(full, (*seg, fwd), n, dofs))
        idx = np.flatnonzero(band)
        errs.append(np.max(_rel(f_red[idx], f_full[idx])))
    assert errs[1] < 1e-3 < errs[0]


def test_craig_bampton_static_deflection_is_exact():
    """A 10 kN load at a boundary DOF (a contact segment, uz) gives the full mesh's static displacement
    at every node (to 1e-9 relative), with only 5 fixed-interface modes (pinned ends, torsion held at
    x = 0)."""
    seg, fwd = _contact_stations()
    sup = (*pinned_pinned(L), PointSupport(0.0, fixed=("rx",)))
    full = _fe(40, sup, station_positions_m=(*seg, fwd))
    red = craig_bampton(full, (*seg, fwd), 5, [("uy", "uz", "rx")] * len(seg) + [("ux", "uy", "uz")])
    f = np.zeros(full.basis.shape[0])
    f[full.mesh_dof(seg[2], "uz")] = -1e4
    u_full, u_red = full.static_deflection(f), red.static_deflection(f)
    assert np.max(np.abs(u_red - u_full)) < 1e-9 * np.max(np.abs(u_full))


def test_static_self_weight_sag_and_reactions_pinned_pinned():
    """Self weight q = rho A g on pinned ends (torsion held at x = 0), 40 elements: mid-span sag equals
    5 q L^4 / (384 E I) + q L^2 / (8 k_s G A) (1.3985 mm, closed_form.simply_supported_sag_m) and each
    end reaction q L / 2 to 1e-9 (the element is statically exact under a uniform load)."""
    model = _fe(40, (*pinned_pinned(L), PointSupport(0.0, fixed=("rx",))))
    q = SHAFT.density_kg_m3 * SHAFT.area_m2 * 9.81
    f = model.line_load(q_z_n_m=-q)
    u = model.static_deflection(f)
    assert -u[model.mesh_dof(L / 2, "uz")] == pytest.approx(cf.simply_supported_sag_m(SHAFT), rel=1e-9)
    r = model.support_reactions(u, f)
    np.testing.assert_allclose(r[:2, 2], q * L / 2, rtol=1e-9)
    assert np.max(np.abs(r[:, [0, 1, 3, 4, 5]])) < 1e-6 * q * L


def test_static_reactions_on_the_service_springs_match_the_beam_solution():
    """Forward support spring and six segment springs, self weight plus 22.5 kN uniform over the bearing:
    deflections at the stations and every reaction equal the exact beam solution of
    closed_form.beam_static_deflection (Timoshenko, same springs and loads) to 1e-8 relative."""
    mp = MultibodyParams()
    seg, fwd = _contact_stations()
    x0, x1 = mp.bearing_aft_end_m - mp.stern_bearing.length_m, mp.bearing_aft_end_m
    k_f, k_s = mp.forward_support.stiffness_n_m, mp.segment_stiffness_n_m
    sup = (PointSupport(fwd, stiffness=(1e9, k_f, k_f, 0, 0, 0)), PointSupport(0.0, fixed=("rx",)),
           *(PointSupport(x, stiffness=(0, k_s, k_s, 0, 0, 0)) for x in seg))
    model = _fe(40, sup, station_positions_m=(*seg, fwd, x0, x1))
    q = SHAFT.density_kg_m3 * SHAFT.area_m2 * 9.81
    extra = 0.2e6 * SHAFT.diameter_m * mp.stern_bearing.length_m  # p D L at 0.2 MPa [N]
    f = model.line_load(q_z_n_m=-q) + model.line_load(q_z_n_m=-extra / (x1 - x0), x0_m=x0, x1_m=x1)
    u = model.static_deflection(f)
    r = model.support_reactions(u, f)
    xs = (fwd, *seg)
    w_ref, r_ref = cf.beam_static_deflection(SHAFT, xs, springs=[(fwd, k_f, 0.0)] + [(x, k_s, 0.0) for x in seg],
                                             distributed_loads=[(x0, x1, extra / (x1 - x0))])
    np.testing.assert_allclose([u[model.mesh_dof(x, "uz")] for x in xs], w_ref, rtol=1e-8)
    np.testing.assert_allclose(r[[0, *range(2, 8)], 2], r_ref, rtol=1e-8)
    assert r[:, 2].sum() == pytest.approx(q * L + extra, rel=1e-12)


def test_damping_ratios():
    """Modal damping 2 %: every elastic mode has -Re(s)/|s| = 0.02; Rayleigh beta: zeta = beta omega / 2
    (the definition of proportional damping, Craig & Kurdila 2006)."""
    model = _fe(10, pinned_pinned(L))
    s, _ = complex_modes(with_damping(model, ModalDamping(0.02)))
    np.testing.assert_allclose(-s.real / np.abs(s), 0.02, rtol=1e-6)
    beta = 1e-5
    s, _ = complex_modes(with_damping(model, RayleighDamping(0.0, beta)))
    np.testing.assert_allclose(-s.real / np.abs(s), beta * np.abs(s) / 2.0, rtol=1e-6)


@pytest.mark.exudyn
def test_against_the_rigid_chain():
    """Modes below 2 kHz, pinned-pinned: the FE shaft (160 elements) is within 0.1 % of the closed forms
    for every bending, torsion and axial (fixed-free) mode and closer to them than the project's 20-body
    rigid chain (rotorbearing.multibody.modes.compute_modes); where FE and chain differ by more than 0.5 %
    (bending above ~1.5 kHz, torsion above ~0.9 kHz, axial: all four, the chain +1.2 ... +2.5 %) the
    chain is the one off the closed form (table in docs/fe_shaft.md)."""
    from rotorbearing.multibody.modes import compute_modes

    mp = MultibodyParams()
    chain = compute_modes(mp, "pinned-pinned", n_modes=20)
    fe = frequencies_by_kind(_fe(160, pinned_pinned(L)), 2000.0)
    c_a = math.sqrt(SHAFT.youngs_modulus_pa / SHAFT.density_kg_m3)

    def axial_fixed_free(shaft, n):
        return (2 * np.arange(1, n + 1) - 1) * c_a / (4 * L)

    for kind, chain_hz, ref in (
        ("bending", chain.bending_frequencies_hz, cf.timoshenko_pinned_pinned_hz),
        ("torsion", chain.torsional_frequencies_hz, cf.torsion_free_free_hz),
        ("axial", chain.axial_frequencies_hz, axial_fixed_free),
    ):
        f = fe[kind]
        c = np.array(chain_hz)[: f.size]
        r = ref(SHAFT, f.size)
        assert c.size == f.size and f.size >= (4 if kind == "axial" else 6)
        assert np.max(_rel(f, r)) < 1e-3
        assert np.all(_rel(f, r) < _rel(c, r))


def test_bad_input_names_the_parameter():
    """Errors name the field, its value and the allowed range."""
    with pytest.raises(ParameterError, match=r"fe_shaft.n_elements = 0 .*\[1, 2000\]"):
        FeShaftParams(n_elements=0)
    with pytest.raises(ParameterError, match=r"fe_shaft.station_positions_m = 6 .*\[0, 5\]"):
        FeShaftParams(station_positions_m=(6.0,))
    with pytest.raises(ParameterError, match=r"support.stiffness\[uy\] = -1"):
        PointSupport(0.0, stiffness=(0, -1, 0, 0, 0, 0))
    with pytest.raises(ParameterError, match=r"position_m = 0.33 is not a node"):
        _fe(10).node_at(0.33)
    with pytest.raises(ParameterError, match="singular"):
        craig_bampton(_fe(10), (0.0,), 4, ("uy", "uz"))
    with pytest.raises(ParameterError, match="singular"):
        _fe(10, pinned_pinned(L)).static_deflection(np.ones(66))
    with pytest.raises(ParameterError, match=r"speed_rad_s = 0 .*\(0, 100000\]"):
        whirl_frequencies(_fe(10, pinned_pinned(L)), 0.0)
    with pytest.raises(ParameterError, match="PointSupport"):
        _fe(10, ("pinned",))


def test_stations_are_nodes():
    """Every station is a mesh node, found by node_at; elements between stations are equal and no longer
    than L / n_elements."""
    seg, fwd = _contact_stations()
    p = FeShaftParams.from_shaft(SHAFT, n_elements=20, station_positions_m=(*seg, fwd))
    x = p.node_positions_m()
    model = build_fe_shaft(p)
    for s in (*seg, fwd):
        assert x[model.node_at(s)] == pytest.approx(s, abs=1e-12)
    assert np.max(np.diff(x)) <= L / 20 * (1 + 1e-12) and x[0] == 0.0 and x[-1] == L
