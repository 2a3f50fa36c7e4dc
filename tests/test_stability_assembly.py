"""Validation of the numpy-assembled linear model (:mod:`rotorbearing.stability.assembly`).

References (none is the code under test):

* The Exudyn linearisation of the monolithic multibody model
  (:func:`rotorbearing.stability.linearise.linearise_steady_sliding`, itself validated against
  the nonlinear time domain in tests/test_stability.py) at 87 rpm, zero load and 0.2 MPa. The
  shafts differ (a 20-body rigid chain with lumped inertia there, 40 Timoshenko elements here):
  the stave modes must agree within 1 % (measured 7.7e-4 of |lambda|, growth rates within 0.9 %),
  the bending and torsion modes below 200 Hz within the shaft-model difference, measured 3.5e-4
  of |lambda| (the 160 Hz torsion mode; the shaft alone, pinned-pinned, differs by up to 9.7e-4
  below 200 Hz, docs/fe_shaft.md), asserted at 1 % (the axial mode, 138.7 Hz there, is
  not in the assembled model: nothing couples it).
* The reduced basis against a refined one (80 elements, 60 fixed-interface modes): every
  underdamped (zeta < 0.2) eigenvalue below 1.6 kHz within 1 % (measured 8.5e-3).
* Stave-only onset: with the stave rows and columns decoupled, each stave is the 1-DOF
  oscillator ``m x'' + (c + N dmu/dv) x' + k x = 0``, closed-form roots with ``dmu/dv`` of the
  Table 1 fit's Stribeck form written out by hand.
* Static equilibrium: the segments' and the forward support's forces on the shaft balance the
  weight ``rho A L g`` plus the bearing load ``p D L_b`` (closed form), to the Craig-Bampton
  basis's static error at the (interior) forward support station, 1e-4.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.friction.fit import best_law
from rotorbearing.multibody.params import MultibodyParams, load_multibody_params
from rotorbearing.presets import load_case_path
from rotorbearing.stability.assembly import AssemblySettings, assemble_linear_model, reduced_shaft

def case_params(name):
    return load_multibody_params(load_case_path(name), base=MultibodyParams())


def match(ref, lam):
    """Relative distance |lam_j - ref_i| / |ref_i| to the nearest eigenvalue, per reference."""
    return np.min(np.abs(ref[:, None] - lam[None, :]), axis=1) / np.abs(ref)


@pytest.mark.validation
@pytest.mark.exudyn
@pytest.mark.parametrize("case", ["zero-load", "0.2mpa"])
def test_against_exudyn_linearisation(case):
    """Stave modes within 1 % (eigenvalue and growth rate), shaft modes < 200 Hz within 1 % of the
    Exudyn linearisation of the multibody model at 87 rpm (module docstring)."""
    from rotorbearing.analysis.complex_modes import complex_modes
    from rotorbearing.stability.linearise import linearise_steady_sliding

    p = case_params(case)
    lin = linearise_steady_sliding(p, 87.0)
    ref = complex_modes(lin.mass, lin.damping, lin.stiffness, groups=lin.groups, basis=lin.basis,
                        shape_mass=lin.mass_full, classify=False)
    lam = assemble_linear_model(p, 87.0).eigenvalues()
    stave = np.array([ref.location(j) == "stave" and ref.frequency_hz[j] > 0 for j in range(ref.n_modes)])
    lam_st = ref.eigenvalue_1_s[stave]
    assert lam_st.size == 6  # one underdamped mode per stave (unloaded ones at -c/2m)
    assert np.max(match(lam_st, lam)) < 1e-2
    near = lam[np.argmin(np.abs(lam_st[:, None] - lam[None, :]), axis=1)]
    np.testing.assert_allclose(near.real, lam_st.real, rtol=1e-2)
    lateral = np.array([ref.location(j) in ("shaft bending", "torsion") for j in range(ref.n_modes)])
    shaft = ref.eigenvalue_1_s[lateral & (ref.frequency_hz > 1.0) & (ref.frequency_hz < 200.0)]
    assert shaft.size >= 8
    assert np.max(match(shaft, lam)) < 1e-2
    np.testing.assert_allclose(assemble_linear_model(p, 87.0).state.normal_force_n, lin.segment_normal_force_n,
                               rtol=1e-2, atol=20.0)


@pytest.mark.validation
@pytest.mark.exudyn
@pytest.mark.parametrize("case", ["zero-load", "0.2mpa"])
def test_water_film_against_exudyn_linearisation(case):
    """With the water film (stern_bearing.water_viscosity_pa_s = 1e-3, kernels.contact.film_force) both
    linear models carry it: the shaft modes below 200 Hz with damping ratio below 0.5 agree within 1 %
    (measured 3.5e-4 zero load, 9.6e-4 under load), while the same modes without the film are 4.3 % (zero
    load) and 18 % (under load) away, so a model missing the film fails. The one overdamped mode under
    load (zeta 0.86, 8 % apart) is left out: its lands are nearly closed, and the film's 1 / h^3 turns the
    two shaft models' 0.7 % difference in the static segment forces into a larger one in damping."""
    from rotorbearing.analysis.complex_modes import complex_modes
    from rotorbearing.stability.linearise import linearise_steady_sliding

    p0 = case_params(case)
    p = dataclasses.replace(p0, stern_bearing=dataclasses.replace(p0.stern_bearing, water_viscosity_pa_s=1e-3))
    lin = linearise_steady_sliding(p, 87.0)
    ref = complex_modes(lin.mass, lin.damping, lin.stiffness, groups=lin.groups, basis=lin.basis,
                        shape_mass=lin.mass_full, classify=False)
    lateral = np.array([ref.location(j) in ("shaft bending", "torsion") for j in range(ref.n_modes)])
    shaft = ref.eigenvalue_1_s[lateral & (ref.frequency_hz > 1.0) & (ref.frequency_hz < 200.0)]
    shaft = shaft[-shaft.real / np.abs(shaft) < 0.5]
    assert shaft.size >= 6
    assert np.max(match(shaft, assemble_linear_model(p, 87.0).eigenvalues())) < 1e-2
    assert np.max(match(shaft, assemble_linear_model(p0, 87.0).eigenvalues())) > 3e-2


@pytest.mark.validation
def test_basis_converged():
    """Default basis (40 elements, 28 modes) against 80 elements and 60 modes: the underdamped
    eigenvalues below 1.6 kHz within 1 % at both loads (module docstring)."""
    for case in ("zero-load", "0.2mpa"):
        p = case_params(case)
        fine = assemble_linear_model(p, 87.0, AssemblySettings(n_elements=80, n_modes=60)).eigenvalues()
        zeta = -fine.real / np.abs(fine)
        fine = fine[(fine.imag > 0) & (fine.imag < 2.0 * math.pi * 1600.0) & (zeta < 0.2)]
        lam = assemble_linear_model(p, 87.0).eigenvalues()
        assert fine.size >= 30
        assert np.max(match(fine, lam)) < 1e-2


@pytest.mark.validation
@pytest.mark.parametrize("speed_rpm", [22.0, 141.0])
def test_decoupled_staves_closed_form(speed_rpm):
    """With the stave rows and columns cut from the rest, every loaded stave's eigenvalue is the
    1-DOF root with c + N dmu/dv, dmu/dv of the Stribeck fit by hand (module docstring)."""
    p = case_params("0.2mpa")
    m = assemble_linear_model(p, speed_rpm)
    st = m.stave_index
    law = best_law()
    v = speed_rpm * 2.0 * math.pi / 60.0 * p.shaft.radius_m
    slope = -law.a * (law.mu0 - law.mu1) * math.exp(-law.a * v) + law.b
    for k, i in enumerate(st):
        N = m.state.normal_force_n[m.segment_stave == k].sum()
        c = m.stave_damping_n_s_m[k] + N * slope
        disc = np.sqrt(complex(c * c - 4.0 * m.stave_mass_kg * m.stave_stiffness_n_m[k]))
        roots = np.sort_complex((-c + np.array([disc, -disc])) / (2.0 * m.stave_mass_kg))
        lam = np.sort_complex(np.linalg.eigvals(np.array([[0.0, 1.0], [-m.stiffness[i, i] / m.mass[i, i],
                                                                      -m.damping[i, i] / m.mass[i, i]]])))
        assert np.max(np.abs(lam - roots)) < 1e-8 * np.max(np.abs(roots))


@pytest.mark.validation
@pytest.mark.parametrize("case", ["zero-load", "0.2mpa"])
def test_static_force_balance(case):
    """Segment forces + forward support force = weight + bearing load (closed form), to 5e-4."""
    p = case_params(case)
    basis = reduced_shaft(p)
    m = assemble_linear_model(p, 54.0, basis=basis)
    red = basis.model
    u = red.basis @ m.state.q
    fz_fwd = -p.forward_support.stiffness_n_m * u[red.mesh_dof(p.forward_support.position_m, "uz")]
    r = red.stiffness @ m.state.q - basis.load_n  # = the segments' forces at the segment DOFs
    total = p.shaft.density_kg_m3 * p.shaft.area_m2 * p.shaft.length_m * 9.81 + p.extra_load_n
    assert m.static_converged
    # 1e-4 measured: the forward support is an interior station, its static displacement the
    # truncated modal response of the Craig-Bampton basis (the boundary response is exact)
    assert abs(fz_fwd + r[basis.seg_uz].sum() - total) < 5e-4 * total
    assert abs(r[basis.seg_uz].sum() - m.state.normal_force_n.sum()) < 0.02 * total  # mostly vertical normals


@pytest.mark.parametrize("field,section,value,match_text", [
    ("arrangement", "forward_support", "pinned-pinned", "forward_support.arrangement"),
    ("model", "drive", "train", "drive.model"),
])
def test_refuses_unsupported(field, section, value, match_text):
    """A model the assembly cannot carry is refused, naming the field."""
    p = MultibodyParams()
    rec = dataclasses.replace(getattr(p, section), **{field: value})
    kw = {section: rec}
    with pytest.raises(ParameterError, match=match_text):
        assemble_linear_model(dataclasses.replace(p, **kw), 87.0)


def test_bad_settings():
    with pytest.raises(ParameterError, match="assembly.n_modes"):
        AssemblySettings(n_modes=-1)
    with pytest.raises(ParameterError, match="speed_rpm"):
        assemble_linear_model(MultibodyParams(), 0.0)


@pytest.mark.validation
def test_pressure_dependent_stave_stiffness_by_hand():
    """beta = 0.5 at 0.2 MPa, 54 rpm: each stave's stiffness is ``k_ref (p / p_ref)^beta`` and its
    extra coupling to its segment's vertical displacement is ``d(k(p) x0)/du_z`` with
    ``x0 = mu F_n / k(p)``, ``p = F_n / A`` and the linear liner law ``dF_n/du_z = k_c n_z``, all by
    hand (closed form of the partitioned staves' law, StaveParams docstring)."""
    p0 = case_params("0.2mpa")
    beta = 0.5
    p = dataclasses.replace(p0, stave=dataclasses.replace(p0.stave, stiffness_pressure_exponent=beta),
                            solver=dataclasses.replace(p0.solver, stave_coupling="partitioned"))
    m, m0 = assemble_linear_model(p, 54.0), assemble_linear_model(p0, 54.0)
    basis = reduced_shaft(p)
    _, k_ref, c_ref = p.stave_modal()
    A, p_ref, k_c = p.segment_area_m2, p.stave.reference_pressure_pa, p.segment_stiffness_n_m
    st = m.state
    for i, row in enumerate(m.stave_index):
        fn, mu = st.normal_force_n[i], st.friction_coefficient[i]
        pr = fn / A
        k = k_ref * (pr / p_ref) ** beta
        assert m.stiffness[row, row] == pytest.approx(k, rel=1e-12)
        assert m.damping[row, row] - m0.damping[row, row] == pytest.approx(
            c_ref * ((pr / p_ref) ** (beta / 2) - 1.0), rel=1e-6, abs=1e-6)
        x0 = mu * fn / k
        e = st.q[[basis.seg_uy[i], basis.seg_uz[i]]]  # bore centre at the origin (no misalignment)
        nz = e[1] / np.hypot(*e)
        by_hand = k_ref * beta * (pr / p_ref) ** beta / pr * x0 * k_c * nz / A
        col = basis.seg_uz[i]
        # same static state (the staves rest), so the difference to beta = 0 is the new term alone
        assert m.stiffness[row, col] - m0.stiffness[row, col] == pytest.approx(by_hand, rel=1e-5)


def housing_params(case="0.2mpa", **housing):
    p = case_params(case)
    return dataclasses.replace(p, housing=dataclasses.replace(p.housing, enabled=True, **housing),
                               solver=dataclasses.replace(p.solver, stave_coupling="partitioned"))


@pytest.mark.validation
def test_stiff_housing_is_the_fixed_bore():
    """A housing mount 1e4 times stiffer than the default is a fixed bore (the limit the multibody
    housing is tested with): every eigenvalue below 2 kHz within 1e-3 of the model without housing."""
    p = housing_params(stiffness_y_n_m=5e12, stiffness_z_n_m=5e12)
    lam_h = assemble_linear_model(p, 87.0).eigenvalues()
    ref = assemble_linear_model(case_params("0.2mpa"), 87.0).eigenvalues()
    ref = ref[np.abs(ref) < 2.0 * math.pi * 2000.0]
    assert np.max(match(ref, lam_h)) < 1e-3


@pytest.mark.validation
def test_housing_rows_by_finite_difference():
    """Default housing, 0.2 MPa, 54 rpm: the housing's stiffness rows against a central difference of
    ``sum F_n n + g t`` over the segment displacements (g held: the stave does not move), with the
    normal law and normal direction of the contact kernel evaluated by hand; the stave column is
    ``-t k`` (closed form); and the static housing displacement balances the segments' force."""
    from rotorbearing.kernels.contact import contact_point
    from rotorbearing.multibody.contact_law import contact_law_params

    p = housing_params()
    m = assemble_linear_model(p, 54.0)
    basis = reduced_shaft(p)
    st = m.state
    cpar = contact_law_params(p).as_array(area_m2=p.segment_area_m2)
    ns = basis.model.n_coordinates
    hy, hz = ns + 6, ns + 7
    g0 = st.friction_force_n

    def bore_force(i, dy, dz):
        ey = st.q[basis.seg_uy[i]] + dy - st.housing_m[0]
        ez = st.q[basis.seg_uz[i]] + dz - st.housing_m[1]
        _, ny, nz, _, fn, _, _, _ = contact_point(ey, ez, 0.0, 0.0, cpar)
        return np.array([fn * ny - g0[i] * nz, fn * nz + g0[i] * ny])

    h = 1e-9
    for i in range(6):
        if st.normal_force_n[i] <= 0.0:
            continue
        for col, (dy, dz) in ((basis.seg_uy[i], (h, 0.0)), (basis.seg_uz[i], (0.0, h))):
            fd = (bore_force(i, dy, dz) - bore_force(i, -dy, -dz)) / (2 * h)
            np.testing.assert_allclose(-m.stiffness[[hy, hz], col], fd, rtol=1e-4, atol=1e-3 * abs(fd).max())
        ny, nz = st.normal_yz[i]
        k = m.stave_stiffness_n_m[i]
        np.testing.assert_allclose(m.stiffness[[hy, hz], m.stave_index[i]], [nz * k, -ny * k], rtol=1e-12)
    on_bore = np.array([st.normal_force_n * st.normal_yz[:, 0] - g0 * st.normal_yz[:, 1],
                        st.normal_force_n * st.normal_yz[:, 1] + g0 * st.normal_yz[:, 0]]).sum(axis=1)
    np.testing.assert_allclose(np.array(p.housing.stiffness_yz_n_m) * st.housing_m, on_bore, rtol=1e-6, atol=1e-3)
    assert st.converged and st.housing_m[1] < -2e-5  # the loaded bore sags (about 27 kN / 5e8 N/m)
