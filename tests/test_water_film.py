"""The water squeeze film of the stern bearing's lands (rotorbearing.kernels.contact.film_force).

Expected values and where they come from:

* one land's force is the parallel-strip squeeze film ``mu_w L w^3 (-h_dot) / h^3`` (Reynolds'
  equation with ambient pressure at the grooves; Hamrock, Schmid and Jacobson, Fundamentals of Fluid
  Film Lubrication, 2nd ed., ch. 10): checked against that closed form and against a finite-difference
  solution of the strip's Reynolds equation, written here independently of the kernel;
* N >= 3 equal lands around a centred journal give the isotropic damping ``(N / 2) c0 / c^3``
  (sum of cos^2 over N equally spaced angles is N / 2);
* a film only dissipates: ``F . e_dot <= 0`` for every state;
* the derivatives the kernel returns (and the bearing element's Jacobian with the film) are those of
  its force (central differences);
* at rest it carries nothing (no static effect), and with no viscosity it is absent, so every model
  without water is unchanged bit for bit.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.kernels.contact import film_force, film_land_coefficient
from rotorbearing.multibody.contact_law import ContactLawParams, contact_law_params
from rotorbearing.multibody.params import MultibodyParams
from rotorbearing.multibody.params_bearing import SternBearingParams

MU_W, L_SEG, W = 1.0e-3, 0.608 / 6, 0.040
C0 = MU_W * L_SEG * W**3
CLR = 2.5e-4


def _cpar(lands=12, hmin=5e-6, c0=C0, clr=CLR):
    cp = ContactLawParams(clearance_m=clr, stiffness_n_m=5e7, film_n_s_m2=c0, film_lands=lands, film_min_gap_m=hmin)
    return cp.as_array()


def _reynolds_strip_load(mu, length, width, h, h_dot, n=2001):
    """Load of a parallel strip from a finite-difference solution of d/dx (h^3 dp/dx) = 12 mu h_dot,
    p = 0 at both edges (the grooves) [N]; positive pushes the surfaces apart."""
    x = np.linspace(-width / 2, width / 2, n)
    dx = x[1] - x[0]
    m = n - 2
    A = (np.diag(-2.0 * np.ones(m)) + np.diag(np.ones(m - 1), 1) + np.diag(np.ones(m - 1), -1)) * h**3 / dx**2
    p = np.zeros(n)
    p[1:-1] = np.linalg.solve(A, np.full(m, 12.0 * mu * h_dot))
    return length * np.sum((p[1:] + p[:-1]) / 2.0) * dx


def test_strip_closed_form_is_the_reynolds_solution():
    """The closed form mu L w^3 (-h_dot) / h^3 equals the finite-difference Reynolds strip to 1e-5."""
    h, h_dot = 3e-5, -2e-3
    fd = _reynolds_strip_load(MU_W, L_SEG, W, h, h_dot)
    assert fd == pytest.approx(MU_W * L_SEG * W**3 * (-h_dot) / h**3, rel=1e-5)


def test_bottom_land_near_contact_is_the_strip_squeeze_film():
    """A journal 1 um above the bottom land, approaching it at 1 mm/s: the bottom land's strip film
    mu L w^3 v / h^3 dominates; the kernel's upward force equals it within 0.1 % (the other lands' gaps
    are at least 26 um, so they add below 0.1 %) and pushes the journal away from the land."""
    h = 1e-6
    cpar = _cpar(hmin=1e-9)
    out = film_force(0.0, -(CLR - h), 0.0, -1e-3, cpar)
    expect = C0 * 1e-3 / h**3
    assert out[1] == pytest.approx(expect, rel=1e-3)
    assert abs(out[0]) < 1e-9 * expect


@pytest.mark.parametrize("lands", [3, 12, 17])
def test_centred_journal_has_isotropic_damping_n_over_2_c0_over_c3(lands):
    """At e = 0 every land's gap is c: the damping matrix is (N / 2) c0 / c^3 times the identity (1e-12)."""
    out = film_force(0.0, 0.0, 0.0, 0.0, _cpar(lands))
    expect = lands / 2.0 * C0 / CLR**3
    np.testing.assert_allclose([out[6], out[9]], [-expect, -expect], rtol=1e-12)
    assert abs(out[7]) < 1e-12 * expect and abs(out[8]) < 1e-12 * expect
    assert out[0] == 0.0 and out[1] == 0.0  # no velocity, no force


def test_film_only_dissipates_and_carries_nothing_at_rest():
    """F . e_dot <= 0 over 2000 random states (eccentricities up to 1.3 c: lands closing and in the taper);
    at e_dot = 0 the force is exactly 0."""
    rng = np.random.default_rng(5)
    cpar = _cpar()
    for _ in range(2000):
        e = rng.uniform(0.0, 1.3 * CLR)
        a = rng.uniform(0.0, 2.0 * math.pi)
        ey, ez = e * math.cos(a), e * math.sin(a)
        vy, vz = rng.normal(0.0, 1e-2, 2)
        out = film_force(ey, ez, vy, vz, cpar)
        assert out[0] * vy + out[1] * vz <= 0.0
        assert film_force(ey, ez, 0.0, 0.0, cpar)[:2] == (0.0, 0.0)


def test_land_coefficient_taper_is_continuous_and_zero_when_closed():
    """c(h): c0 / h^3 at and above h_min, continuous at h_min (1e-12), 0 for h <= 0, and its derivative
    the central difference of c (1e-6) inside the taper and above it."""
    hmin = 5e-6
    assert film_land_coefficient(hmin, C0, hmin)[0] == pytest.approx(C0 / hmin**3, rel=1e-12)
    assert film_land_coefficient(hmin * (1 - 1e-12), C0, hmin)[0] == pytest.approx(C0 / hmin**3, rel=1e-9)
    assert film_land_coefficient(0.0, C0, hmin) == (0.0, 0.0)
    assert film_land_coefficient(-1e-6, C0, hmin) == (0.0, 0.0)
    for h in (1e-6, 3e-6, 2e-5, 1e-4):
        d = 1e-4 * h
        fd = (film_land_coefficient(h + d, C0, hmin)[0] - film_land_coefficient(h - d, C0, hmin)[0]) / (2 * d)
        assert film_land_coefficient(h, C0, hmin)[1] == pytest.approx(fd, rel=1e-6)


@pytest.mark.parametrize("e_over_c", [0.3, 0.9, 1.05])
def test_film_derivatives_are_its_force_derivatives(e_over_c):
    """The kernel's d(fy, fz)/d(ey, ez) and d(fy, fz)/d(edy, edz) equal central differences of its force
    (1e-5 relative to the largest entry), with lands open, near closing and in the taper."""
    cpar = _cpar()
    ey, ez, vy, vz = 0.2 * e_over_c * CLR, -0.98 * e_over_c * CLR, 3e-3, -2e-3
    out = film_force(ey, ez, vy, vz, cpar)
    x = np.array([ey, ez, vy, vz])
    num = np.zeros((2, 4))
    for k in range(4):
        d = np.zeros(4)
        d[k] = 1e-4 * (CLR if k < 2 else 1e-3) * 1e-3
        fp, fm = film_force(*(x + d), cpar), film_force(*(x - d), cpar)
        num[:, k] = [(fp[0] - fm[0]) / (2 * d[k]), (fp[1] - fm[1]) / (2 * d[k])]
    ana = np.array([[out[2], out[3], out[6], out[7]], [out[4], out[5], out[8], out[9]]])
    for cols in (slice(0, 2), slice(2, 4)):
        scale = np.abs(num[:, cols]).max()
        assert np.abs(ana[:, cols] - num[:, cols]).max() < 1e-5 * scale


def _element(film_c0, housing=False):
    from tests.test_multibody_contact import _SEG_NODE, CP, LAW, _evaluator

    from rotorbearing.multibody.bearing_element import BearingKernel

    base, q, qt = _evaluator(11)
    cp = CP.replace(film_n_s_m2=film_c0)
    ev = BearingKernel(3, 6, base.node_ref, _SEG_NODE, base.seg_off, np.arange(6), base.bore, cp, LAW, True,
                       monolithic=False, housing=housing)
    ev.mu_seg[:] = 0.12
    q = q[:18].copy()
    qt = qt[:18].copy()
    q[2:18:6] *= 0.6  # journal in the clearance: lands open, segments out of contact
    qt[1:18:6] = (4e-3, -2e-3, 1e-3)
    qt[2:18:6] = (-3e-3, 2e-3, 5e-3)
    if housing:
        q, qt = np.concatenate([q, (2e-6, -3e-6)]), np.concatenate([qt, (1e-3, 2e-3)])
    return ev, q, qt


@pytest.mark.parametrize("housing", [False, True])
def test_bearing_element_adds_the_film_and_its_jacobian(housing):
    """The element's force with a film is the force without it plus film_force of every segment on its
    node's lateral rows (1e-9; with a housing the housing receives the opposite), and its Jacobian
    matches central differences of that force to 1e-3 of the largest entry (the bearing element's own
    tolerance, tests/test_multibody_contact.py)."""
    from tests.test_multibody_contact import _numerical_jacobian

    c0 = 1e-3 * 0.608 / 6 * 0.04**3
    ev, q, qt = _element(c0, housing)
    ev0, _, _ = _element(0.0, housing)
    dQ = ev.force(q, qt) - ev0.force(q, qt)
    e, ed, _, _ = ev.segment_inputs(q[None, :18], qt[None, :18],
                                    housing=(q[None, 18:], qt[None, 18:]) if housing else None)
    cpar = ev.cp.as_array()
    film = np.array([film_force(e[0, i, 0], e[0, i, 1], ed[0, i, 0], ed[0, i, 1], cpar)[:2] for i in range(6)])
    assert np.abs(film).max() > 10.0
    from tests.test_multibody_contact import _SEG_NODE

    for j in range(3):
        np.testing.assert_allclose(dQ[6 * j + 1: 6 * j + 3], film[_SEG_NODE == j].sum(axis=0), rtol=1e-9,
                                   atol=1e-9 * np.abs(film).max())
    if housing:
        np.testing.assert_allclose(dQ[18:], -film.sum(axis=0), rtol=1e-9, atol=1e-9 * np.abs(film).max())
    for f_q, f_v, h in ((1.0, 0.0, 1e-10), (0.0, 1.0, 1e-7)):
        J = ev.jacobian(q, qt, f_q, f_v)
        Jn = _numerical_jacobian(ev, q, qt, f_q, h)
        assert np.abs(J - Jn).max() < 1e-3 * np.abs(Jn).max()


def test_no_viscosity_means_no_film():
    """The default bearing has no water (viscosity 0): the kernels' film coefficient is exactly 0, so every
    model without water runs the contact law alone, as before the film existed."""
    p = MultibodyParams()
    assert p.stern_bearing.water_viscosity_pa_s == 0.0
    assert contact_law_params(p).film_n_s_m2 == 0.0
    assert film_force(1e-4, -1e-4, 1.0, 1.0, contact_law_params(p).as_array()) == (0.0,) * 10


def test_film_coefficient_from_the_bearing_record():
    """c0 = mu_w x segment length x w^3 from the stern bearing's fields (1e-15)."""
    sb = dataclasses.replace(SternBearingParams(), water_viscosity_pa_s=1.0e-3)
    p = dataclasses.replace(MultibodyParams(), stern_bearing=sb)
    cp = contact_law_params(p)
    assert cp.film_n_s_m2 == pytest.approx(1.0e-3 * p.segment_length_m * 0.040**3, rel=1e-15)
    assert cp.film_lands == 12 and cp.film_min_gap_m == 5e-6


@pytest.mark.parametrize("field, value, match", [
    ("water_viscosity_pa_s", -1e-3, r"water_viscosity_pa_s = -0\.001.*\[0, 0\.1\]"),
    ("water_viscosity_pa_s", 0.5, r"water_viscosity_pa_s = 0\.5"),
    ("film_lands", 2, r"film_lands = 2"),
    ("film_land_width_m", 0.0, r"film_land_width_m = 0"),
    ("film_min_gap_m", 0.0, r"film_min_gap_m = 0"),
    ("film_min_gap_m", 1e-3, r"film_min_gap_m = 0\.001"),
])
def test_bad_film_parameters_are_refused_by_name(field, value, match):
    """Each film field outside its documented range is refused with its name and value."""
    with pytest.raises(ParameterError, match=match):
        SternBearingParams(**{field: value})


def test_lands_wider_than_the_circumference_and_film_on_linear_bearing_are_refused():
    """12 lands of 0.05 m (0.6 m) do not fit around the 0.185 m journal (0.581 m); the linear bearing
    (no gap) cannot carry a film."""
    sb = dataclasses.replace(SternBearingParams(), film_land_width_m=0.05)
    with pytest.raises(ParameterError, match=r"film_lands x film_land_width_m = 12 x 0\.05 m"):
        dataclasses.replace(MultibodyParams(), stern_bearing=sb)
    with pytest.raises(ParameterError, match=r"water_viscosity_pa_s = 0\.001 needs stern_bearing\.model"):
        SternBearingParams(water_viscosity_pa_s=1e-3, model="linear")


@pytest.mark.exudyn
@pytest.mark.parametrize("water", [1e-3, 0.0])
def test_rundown_static_equilibrium_is_at_rest(water):
    """A run-down's later cases solve their static equilibrium from the previous case's moving final state
    (rotorbearing.multibody.simulate.static_from). That solve once felt the velocity-dependent forces of the
    guess: with the film, the calibrated_film campaign's static bearing force under 0.2 MPa read 28.5-38.1 kN
    instead of 28.2 kN and at 43 rpm the solve failed; without it the contact damping moved the segment
    forces by up to 0.6 %. The static equilibrium is at rest, so it is the same at every speed of a load:
    quick preset, 87 -> 54 rpm, with and without water, the second case's static force and segment forces
    equal the first's (from rest) within 1e-4."""
    from rotorbearing.case.rundown import rundown_specs, run_rundown
    from rotorbearing.case.spec import CaseOutputs

    over = {"stern_bearing": {"water_viscosity_pa_s": water}}
    specs = rundown_specs("quick", "0.2mpa", (87.0, 54.0), over, outputs=CaseOutputs(reference=False, keep_runs=True))
    out = run_rundown(specs)
    assert out.started_from == ("rest", "previous")
    a, b = (r.run.info["static"] for r in out.results)
    assert a["converged"] and b["converged"]
    assert b["stern_bearing_force_n"] == pytest.approx(a["stern_bearing_force_n"], rel=1e-4)
    np.testing.assert_allclose(b["segment_forces_n"], a["segment_forces_n"], rtol=1e-4)


@pytest.mark.exudyn
def test_a_start_at_speed_solves_its_static_equilibrium_at_rest_and_keeps_its_spin():
    """A run that starts at speed (``operating.ramp_s = 0``, the steady-sliding start of a run-down from the top
    speed) is assembled with the shaft spinning, and Exudyn's static solver evaluates the forces at the
    velocities it is given: the friction and the water film of the spin entered the static solve (the main
    job's model at 489 rpm: 12 % of force residual; with the 0.1 mm clearance of calibrated_film_tight no
    solution, so every realization of its sliding-start run-down failed). The equilibrium is at rest, so it
    equals the one of the same model started from rest (ramp 0.05 s): quick preset with water and a 0.1 mm
    clearance at 489 rpm under 0.2 MPa, the segment forces within 1e-6 of the largest and the force residual
    under 1e-9 of the load. The run then starts from it with the spin it was assembled with (the initial
    velocities are given back, bit for bit)."""
    from rotorbearing.case.spec import preset_params
    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.multibody.run_state import SYSTEM_STATE_PARTS, capture_run_state
    from rotorbearing.multibody.simulate import static_from

    over = {"stern_bearing": {"water_viscosity_pa_s": 1e-3, "clearance_m": 1e-4}}
    k = SYSTEM_STATE_PARTS.index("ode2_t")
    got = {}
    for ramp in (0.0, 0.05):
        b = build_multibody(preset_params("0.2mpa", 489.0, "quick", {**over, "operating": {"ramp_s": ramp}}))
        b.mbs.Assemble()
        spin = np.asarray(capture_run_state(b, 0.0, configuration="Initial").system_state[k], dtype=float)
        got[ramp] = static_from(b)
        after = np.asarray(capture_run_state(b, 0.0, configuration="Initial").system_state[k], dtype=float)
        assert np.array_equal(after, spin)
        assert (np.max(np.abs(spin)) > 50.0) == (ramp == 0.0)  # 489 rpm = 51.2 rad/s, from rest all zero
    a, r = got[0.0], got[0.05]
    assert a.converged and r.converged
    assert a.relative_residual < 1e-9 and r.relative_residual < 1e-9
    np.testing.assert_allclose(a.segment_forces_n, r.segment_forces_n, rtol=0, atol=1e-6 * np.max(r.segment_forces_n))


@pytest.mark.exudyn
def test_the_bearing_elements_film_switch_zeroes_only_the_film_coefficient():
    """SternBearing's evaluator ``film`` switch (used by multibody.steady_sliding's last fallback): off, the kernels'
    constants carry a film coefficient of 0 and every other constant unchanged, also after the regularising
    stiffness is set (which rebuilds the vector); on again, the coefficient is the model's mu_w L w^3 (quick preset
    with water, 4 segments of 0.152 m, 40 mm lands)."""
    from rotorbearing.case.spec import preset_params
    from rotorbearing.kernels.contact import CPAR_FIELDS
    from rotorbearing.multibody.build import build_multibody

    b = build_multibody(preset_params("0.2mpa", 87.0, "quick", {"stern_bearing": {"water_viscosity_pa_s": 1e-3}}))
    ev = b.handles["stern_bearing"].user_function
    i = CPAR_FIELDS.index("film_n_s_m2")
    on = ev._cpar().copy()
    assert on[i] == pytest.approx(1e-3 * (0.608 / 4) * 0.040**3, rel=1e-12)
    ev.film = False
    ev.k_reg_n_m = 1e6
    off = ev._cpar().copy()
    assert off[i] == 0.0 and off[CPAR_FIELDS.index("k_reg_n_m")] == 1e6
    assert all(off[j] == on[j] for j in range(len(on)) if CPAR_FIELDS[j] not in ("film_n_s_m2", "k_reg_n_m"))
    ev.film, ev.k_reg_n_m = True, 0.0
    assert np.array_equal(ev._cpar(), on)


@pytest.mark.exudyn
def test_a_start_at_speed_on_the_linear_bearing_runs_without_a_steady_sliding_solve():
    """The steady-sliding start (multibody.steady_sliding) needs the contact bearing's staves and friction. A model
    with the linear bearing (stern_bearing.model = "linear", no staves) started at speed (ramp_s = 0) crashed there
    (AttributeError: LinearBearing has no preload_staves) once simulate_multibody took every preloaded start at
    speed to steady sliding; it runs again, from the equilibrium at rest with its spin, and records no
    steady-sliding start."""
    from rotorbearing.multibody.params import MultibodyParams, SternBearingParams
    from rotorbearing.multibody.params_run import OperatingParams
    from rotorbearing.multibody.simulate import simulate_multibody

    p = MultibodyParams(stern_bearing=SternBearingParams(model="linear"),
                        operating=OperatingParams(ramp_s=0.0, settle_s=0.0, record_s=0.002))
    r = simulate_multibody(p)
    assert r.status == "success" and "steady_sliding_start" not in r.info
