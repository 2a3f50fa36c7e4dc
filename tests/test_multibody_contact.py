"""Pure tests of the stern-bearing contact + friction law and its per-step kernels (no Exudyn)."""

import numpy as np
import pytest
from reference_bearing import ReferenceBearing, node_kinematics, reference_signed_coefficient

from rotorbearing._validation import ParameterError
from rotorbearing.friction.laws import Quadratic
from rotorbearing.multibody.bearing_object import BearingKernel
from rotorbearing.multibody.contact_law import ContactLawParams, contact_forces, contact_law_params, normal_force
from rotorbearing.multibody.params import MultibodyParams

C = 2.5e-4
K = 5e8 * 0.608 / 6
CP = ContactLawParams(clearance_m=C, stiffness_n_m=K, damping_n_s_m=1e-4 * K, radius_m=0.0925, v_reg_m_s=1e-2,
                      onset_m=1e-6)


#: Test stand-in law mu = MU0 + SLOPE * v (a library law, so it has a compiled kernel).
MU0, SLOPE = 0.2, -0.02
LAW = Quadratic(c0=MU0, c1=SLOPE, c2=0.0, variable="m_s", name="linear-test")


def _random_states(n, seed):
    rng = np.random.default_rng(seed)
    ang = rng.uniform(-np.pi, np.pi, n)
    mag = rng.uniform(0.0, 2.0 * C, n)
    e = np.stack([mag * np.cos(ang), mag * np.sin(ang)], axis=-1)
    ed = rng.normal(0.0, 0.2, (n, 2))  # up to metres per second: damping would pull hard
    om = rng.uniform(-20.0, 20.0, n)
    vst = rng.normal(0.0, 1.0, n)
    return e, ed, om, vst


def test_never_tensile_for_random_states():
    """F_n >= 0 for 20000 random states (seeded), including fast separation where c d_dot < -k d."""
    e, ed, om, vst = _random_states(20000, 1)
    st = contact_forces(e, ed, om, vst, LAW, CP)
    assert st.normal_force_n.min() >= 0.0
    # the clip is active for some states, so the check is not vacuous
    d = st.penetration_m
    raw = K * d + CP.damping_n_s_m * np.einsum("ij,ij->i", ed, st.normal)
    assert np.sum((d > CP.onset_m) & (raw < 0.0)) > 100


def test_exactly_zero_in_clearance():
    """Every force and torque is exactly 0.0 for |e| <= c, whatever the velocities."""
    e, ed, om, vst = _random_states(5000, 2)
    st = contact_forces(e, ed, om, vst, LAW, CP)
    free = st.eccentricity_m <= C
    assert free.sum() > 1000
    assert np.all(st.normal_force_n[free] == 0.0)
    assert np.all(st.friction_force_n[free] == 0.0)
    assert np.all(st.shaft_force_n[free] == 0.0)
    assert np.all(st.shaft_torque_n_m[free] == 0.0)


def test_force_continuous_and_smooth_at_onset():
    """F(d) -> 0 as d -> 0+ (C1 onset: F <= 3 k d^2 / delta), and F = k d + c d_dot beyond delta (exact law)."""
    d = np.array([-1e-9, 0.0, 1e-10, 1e-8, 0.5e-6, 2e-6, 5e-5])
    f = normal_force(d, 0.0, CP)
    assert f[0] == 0.0 and f[1] == 0.0
    assert f[2] <= 3 * K * 1e-20 / CP.onset_m + 1e-12
    assert f[3] == pytest.approx(K * 1e-8 * (3 * 1e-4 - 2 * 1e-6), rel=1e-9)
    assert f[4] == pytest.approx(K * 0.5e-6 * 0.5, rel=1e-12)  # s(1/2) = 1/2
    assert f[5] == pytest.approx(K * 2e-6, rel=1e-12)
    assert normal_force(5e-5, 0.01, CP) == pytest.approx(K * 5e-5 + 1e-4 * K * 0.01, rel=1e-12)
    # without smoothing the law is the plain piecewise-linear one, still continuous at 0
    cp0 = CP.replace(onset_m=0.0)
    assert normal_force(1e-12, 0.0, cp0) == pytest.approx(K * 1e-12, rel=1e-12)
    # slope continuity at delta: one-sided difference quotients agree to 1 %
    h = 1e-10
    left = (normal_force(1e-6, 0.0, CP) - normal_force(1e-6 - h, 0.0, CP)) / h
    right = (normal_force(1e-6 + h, 0.0, CP) - normal_force(1e-6, 0.0, CP)) / h
    assert left == pytest.approx(right, rel=1e-2)


def test_normal_force_along_n_and_friction_along_t():
    """Shaft force = -F_n n - F_f t; t = e_x x n = (-n_z, n_y); sign(F_f) = sign(v_s); torque = -F_f R."""
    e, ed, om, vst = _random_states(5000, 3)
    st = contact_forces(e, ed, om, vst, LAW, CP)
    n, t = st.normal, st.tangent
    # frictionless: force antiparallel to n
    st0 = contact_forces(e, ed, om, vst, LAW, CP, friction=False)
    f0 = st0.shaft_force_n
    assert np.allclose(f0[:, 0] * n[:, 1] - f0[:, 1] * n[:, 0], 0.0, atol=1e-9)
    assert np.allclose(np.einsum("ij,ij->i", f0, n), -st0.normal_force_n, rtol=1e-12, atol=1e-9)
    # tangent
    assert np.allclose(t, np.stack([-n[:, 1], n[:, 0]], axis=-1))
    # friction component along -t, magnitude mu F_n, sign of the sliding speed
    ff = -np.einsum("ij,ij->i", st.shaft_force_n, t)
    assert np.allclose(ff, st.friction_force_n, rtol=1e-12, atol=1e-9)
    on = st.normal_force_n > 1.0
    assert np.all(np.sign(st.friction_force_n[on]) == np.sign(st.sliding_speed_m_s[on]))
    v = st.sliding_speed_m_s
    expect = (MU0 + SLOPE * np.abs(v)) * np.tanh(v / CP.v_reg_m_s) * st.normal_force_n
    assert np.allclose(st.friction_force_n, expect, rtol=1e-12, atol=1e-9)
    assert np.allclose(st.shaft_torque_n_m, -st.friction_force_n * CP.radius_m, rtol=1e-12)


def test_sliding_speed_definition():
    """v_s = Omega R + e_dot . t - v_stave, e.g. journal at the bottom: t = +y."""
    st = contact_forces([[0.0, -3e-4]], [[0.1, 0.05]], 9.0, 0.2, LAW, CP)
    assert st.tangent[0].tolist() == [1.0, 0.0]
    assert st.sliding_speed_m_s[0] == pytest.approx(9.0 * 0.0925 + 0.1 - 0.2, rel=1e-12)
    # a journal at the bottom pushed down: upward normal force on the shaft
    assert st.shaft_force_n[0, 1] > 0.0


def test_contact_law_params_from_multibody_params():
    """k_seg = liner stiffness * segment length, c_seg = ratio * k_seg, R = D/2."""
    p = MultibodyParams()
    cp = contact_law_params(p)
    assert cp.stiffness_n_m == pytest.approx(5e8 * 0.608 / 6, rel=1e-12)
    assert cp.damping_n_s_m == pytest.approx(1e-4 * cp.stiffness_n_m, rel=1e-12)
    assert cp.radius_m == pytest.approx(0.0925)
    with pytest.raises(ParameterError, match="clearance_m"):
        ContactLawParams(clearance_m=-1.0, stiffness_n_m=1.0)


# ----------------------------------------------------------------------------- kernels
#: The element of the kernel tests: three Rxyz nodes carrying six segments (like the default
#: bearing on 20 shaft segments).
_SEG_NODE = np.array([0, 0, 1, 1, 1, 2])


def _geometry():
    p = MultibodyParams()
    xs = np.array(p.segment_centres_m())
    x_nodes = np.array([4.375, 4.625, 4.875])
    offs = np.zeros((6, 3))
    offs[:, 0] = xs - x_nodes[_SEG_NODE]
    ref = np.zeros((3, 6))
    ref[:, 0] = x_nodes
    bore = np.array([[1e-5, -2e-5]] * 6)
    return ref, offs, bore


def _evaluator(seed=0, law=LAW, monolithic=True, area=1.0):
    """A compiled bearing element and a state with all six segments in contact."""
    ref, offs, bore = _geometry()
    ev = BearingKernel(3, 6, ref, _SEG_NODE, offs, np.arange(6), bore, CP, law, True, monolithic=monolithic,
                       segment_area_m2=area)
    rng = np.random.default_rng(seed)
    q = np.zeros(24)
    qt = np.zeros(24)
    for j in range(3):
        q[6 * j + 1] = 2e-5 * rng.standard_normal()
        q[6 * j + 2] = -3.4e-4 + 2e-5 * j
        q[6 * j + 3] = 1.3 + 0.01 * j
        q[6 * j + 4] = 1e-4 * rng.standard_normal()
        q[6 * j + 5] = 1e-4 * rng.standard_normal()
        qt[6 * j + 1: 6 * j + 3] = 1e-3 * rng.standard_normal(2)
        qt[6 * j + 3] = 9.1
        qt[6 * j + 4: 6 * j + 6] = 1e-3 * rng.standard_normal(2)
    qt[18:] = 0.84 + 0.05 * rng.standard_normal(6)
    return ev, q, qt


def test_node_kinematics_rxyz_matches_rotation_product():
    """R = Rx Ry Rz and omega = G theta_dot of Tait-Bryan xyz angles (closed form, numerical derivative of R)."""
    th = np.array([0.7, -0.2, 0.3])
    tht = np.array([9.0, 0.5, -0.4])
    q = np.concatenate([[0, 0, 0], th])
    qt = np.concatenate([[0, 0, 0], tht])
    R, om, _ = node_kinematics("rxyz", q, qt)

    def rot(a):
        cx, sx, cy, sy, cz, sz = np.cos(a[0]), np.sin(a[0]), np.cos(a[1]), np.sin(a[1]), np.cos(a[2]), np.sin(a[2])
        Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
        Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
        Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
        return Rx @ Ry @ Rz

    assert np.allclose(R, rot(th), atol=1e-14)
    h = 1e-7
    Rd = (rot(th + h * tht) - rot(th - h * tht)) / (2 * h)
    W = Rd @ rot(th).T
    assert np.allclose(om, [W[2, 1], W[0, 2], W[1, 0]], atol=1e-6)


def test_compiled_node_frame_equals_rotation_matrix_kinematics():
    """kernels.contact.node_frame (the one kinematics implementation): omega and the body x axis equal
    G theta_dot and the first column of R = Rx Ry Rz of the reference formulas to 1e-12 relative."""
    from rotorbearing.kernels.contact import node_frame

    rng = np.random.default_rng(3)
    for _ in range(20):
        ref = rng.normal(0.0, 1.0, (1, 6))
        q, qt = rng.normal(0.0, 0.5, 6), rng.normal(0.0, 5.0, 6)
        fr = node_frame(ref, q, qt, 0)
        R, om, _ = node_kinematics("rxyz", ref[0] + q, qt)
        assert np.allclose(fr[10:13], om, rtol=1e-12, atol=1e-12 * np.abs(om).max())
        assert np.allclose(fr[13:16], R[:, 0], rtol=1e-12, atol=1e-14)
        assert fr[0] == ref[0, 1] + q[1] and fr[3] == qt[2]


def test_kernel_force_matches_vectorised_law():
    """The per-step kernel gives the same segment forces as contact_forces (to 1e-9 relative)."""
    ev, q, qt = _evaluator(4)
    Q = ev.force(q, qt)
    st = ev.state(q, qt)
    assert st.normal_force_n.min() > 0.0
    assert Q[1:18:6].sum() == pytest.approx(st.shaft_force_n[:, 0].sum(), rel=1e-9)
    assert Q[2:18:6].sum() == pytest.approx(st.shaft_force_n[:, 1].sum(), rel=1e-9)
    assert np.allclose(Q[18:], st.friction_force_n, rtol=1e-9)
    # spin torque: -F_f R plus the moments of the lateral forces about the node axes (small)
    assert Q[3:18:6].sum() == pytest.approx(st.shaft_torque_n_m.sum(), rel=2e-2)


def _numerical_jacobian(ev, q, qt, f_q, h):
    """Central differences of the element force: -dQ/dq (f_q != 0) or -dQ/dq_t, step h."""
    n = len(q)
    Jn = np.zeros((n, n))
    for k in range(n):
        dq = np.zeros(n)
        dq[k] = h
        if f_q:
            Jn[:, k] = -(ev.force(q + dq, qt) - ev.force(q - dq, qt)) / (2 * h)
        else:
            Jn[:, k] = -(ev.force(q, qt + dq) - ev.force(q, qt - dq)) / (2 * h)
    return Jn


def test_kernel_jacobian_matches_finite_differences():
    """Analytic Jacobian vs central differences of the kernel force: the law terms are exact; the
    omitted geometric terms (lever-arm rotation x force) are below 1e-3 of the largest entry."""
    ev, q, qt = _evaluator(5)
    for f_q, f_v, h in ((1.0, 0.0, 1e-10), (0.0, 1.0, 1e-7)):
        J = ev.jacobian(q, qt, f_q, f_v)
        Jn = _numerical_jacobian(ev, q, qt, f_q, h)
        assert np.abs(J - Jn).max() < 1e-3 * np.abs(Jn).max()


#: Projected area of one of six segments of the 0.608 m bearing on the 0.185 m shaft [m^2].
SEGMENT_AREA = 0.608 / 6 * 0.185


def _pressure_laws():
    from rotorbearing.friction.fit import best_law, hersey_law
    from rotorbearing.friction.pressure import PressureTable

    table = PressureTable((5e4, 2e5, 4e5), ((0.1, 0.5, 1.0, 3.0),) * 3,
                          ((0.2, 0.13, 0.11, 0.11), (0.4, 0.22, 0.15, 0.11), (0.5, 0.3, 0.2, 0.12)), outside="clip")
    return {"hersey": hersey_law(best_law()), "table": table}


@pytest.mark.parametrize("which", ["hersey", "table"])
def test_kernel_jacobian_matches_finite_differences_pressure_dependent_law(which):
    """With mu(v, p), p = F_n / area, the analytic Jacobian (with the F_n dmu/dp / area term) matches
    central differences of the kernel force to the same 1e-3 of the largest entry as the load-independent
    law, for the Hersey law of the best fit and a three-pressure table; the segment pressures (about
    0.1-0.4 MPa here) lie where dmu/dp != 0."""
    law = _pressure_laws()[which]
    ev, q, qt = _evaluator(5, law, area=SEGMENT_AREA)
    st = ev.state(q, qt)
    p = st.normal_force_n / SEGMENT_AREA
    assert p.min() > 5e4 and p.max() < 4e5
    assert np.all(np.abs(law.dmu_dp(np.abs(st.sliding_speed_m_s), p)) > 1e-9)
    for f_q, f_v, h in ((1.0, 0.0, 1e-10), (0.0, 1.0, 1e-7)):
        J = ev.jacobian(q, qt, f_q, f_v)
        Jn = _numerical_jacobian(ev, q, qt, f_q, h)
        assert np.abs(J - Jn).max() < 1e-3 * np.abs(Jn).max()
        # the stave rows (friction force on the staves) alone, so the dmu/dp term is not hidden
        # behind the normal-stiffness entries
        rows = slice(18, 24)
        assert np.abs(J[rows] - Jn[rows]).max() < 1e-3 * np.abs(Jn[rows]).max()


def test_out_of_contact_segment_with_pressure_dependent_law_gives_no_nan():
    """A segment lifted out of the liner (F_n = 0, p = 0) with the Hersey law or a table: the bearing force
    and Jacobian are finite and that segment's friction force is exactly 0."""
    for law in _pressure_laws().values():
        ev, q, qt = _evaluator(7, law, area=SEGMENT_AREA)
        q[6 * 2 + 2] = -1e-4
        st = ev.state(q, qt)
        out = st.normal_force_n == 0.0
        assert out.any()
        Q = ev.force(q, qt)
        assert np.all(np.isfinite(Q)) and np.all(np.isfinite(ev.jacobian(q, qt, 1.0, 0.5)))
        assert np.all(st.friction_force_n[out] == 0.0)


# ----------------------------------------------------------------------------- compiled = reference
def _stribeck_reference(law, v, v_reg):
    """Signed Stribeck law written out: (mu1 + (mu0 - mu1) e^(-a|v|) + b|v|) tanh(v / v_reg) and its slope
    (reference_bearing.reference_signed_coefficient)."""
    return reference_signed_coefficient(law, v, v_reg)


def test_friction_kernels_equal_reference_formulas():
    """The compiled friction kernel of every library law equals its formula to 1e-12 relative, over stick
    (|v| < v_reg), slip, both signs and v = 0: Stribeck (best fit) against the formula written out, the
    quadratic against c0 + c1 x + c2 x^2 (x in rpm), PCHIP against scipy's PchipInterpolator (with the
    clip policy: mu(clip(v)), slope 0 outside), and dmu/dp = 0 for these load-independent laws."""
    from scipy.interpolate import PchipInterpolator

    from rotorbearing.friction.fit import best_law, law_by_name
    from rotorbearing.kernels.friction import law_mu_array, signed_mu_array

    v = np.concatenate([[0.0, 1e-4, -1e-4, 5e-3, -5e-3], np.linspace(-3.0, 6.0, 91)])
    p = np.full(v.shape, 1e5)
    law = best_law()
    code, coef = law.kernel()
    mu, dmu, dp = signed_mu_array(code, coef, v, p, 1.0 / 1e-2)
    rmu, rdmu = _stribeck_reference(law, v, 1e-2)
    assert np.allclose(mu, rmu, rtol=1e-12, atol=1e-15)
    assert np.allclose(dmu, rdmu, rtol=1e-12, atol=1e-12)
    assert np.all(dp == 0.0)
    q = law_by_name("quadratic_rpm")
    n = 60.0 * np.abs(v) / (np.pi * q.diameter_m)
    mq, dq, _ = law_mu_array(*q.kernel(), np.abs(v), p)
    assert np.allclose(mq, q.c0 + q.c1 * n + q.c2 * n**2, rtol=1e-12, atol=1e-15)
    assert np.allclose(dq, (q.c1 + 2 * q.c2 * n) * 60.0 / (np.pi * q.diameter_m), rtol=1e-12, atol=1e-15)
    pc = law_by_name("pchip")
    ref = PchipInterpolator(pc.v_nodes_m_s, pc.mu_nodes)
    lo, hi = pc.valid_range_m_s
    a = np.abs(v)
    mp, dmp, _ = law_mu_array(*pc.kernel(), a, p)
    assert np.allclose(mp, ref(np.clip(a, lo, hi)), rtol=1e-12, atol=1e-15)
    inside = (a >= lo) & (a <= hi)
    assert np.allclose(dmp[inside], ref.derivative()(a[inside]), rtol=1e-10, atol=1e-13)
    assert np.all(dmp[~inside] == 0.0) and inside.sum() > 20 and (~inside).sum() > 5


def test_python_only_law_is_refused_by_the_compiled_paths():
    """A FrictionLaw with only mu/dmu_dv has no kernel: the bearing refuses it with a TypeError naming it
    (no silent slow path)."""
    from rotorbearing.friction.base import FrictionLaw

    class PyLaw(FrictionLaw):
        name = "python-only"

        def mu(self, v):
            return 0.1 + 0 * np.asarray(v)

        def dmu_dv(self, v):
            return 0 * np.asarray(v)

    ref, offs, bore = _geometry()
    with pytest.raises(TypeError, match="python-only"):
        BearingKernel(3, 6, ref, _SEG_NODE, offs, np.arange(6), bore, CP, PyLaw(), True)


def _evaluator_pair(seed, kreg=0.0):
    """The compiled element (best-fit law) and the numpy reference on the same state, one segment lifted
    out of the liner."""
    from rotorbearing.friction.fit import best_law

    law = best_law()
    ev, q, qt = _evaluator(seed, law)
    ref = ReferenceBearing(3, 6, ev.node_ref, _SEG_NODE, ev.seg_off, np.arange(6), ev.bore, CP, law, kreg)
    ev.k_reg_n_m = kreg
    # lift node 2 out of the liner: one segment in clearance
    q[6 * 2 + 2] = -1e-4
    return ev, ref, q, qt


@pytest.mark.parametrize("kreg", [0.0, 1e7])
def test_compiled_force_equals_reference_formulas(kreg):
    """Compiled bearing force = the force assembled from the reference segment table (numpy law) to 1e-12
    relative, with and without the static regularising stiffness, with a segment out of contact."""
    ev, ref, q, qt = _evaluator_pair(7, kreg)
    st = ev.state(q, qt)
    assert (st.normal_force_n == 0.0).any() and (st.normal_force_n > 0.0).any()
    a = ev.force(q, qt)
    b = ref.force(q, qt)
    assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()


@pytest.mark.parametrize("kreg", [0.0, 1e7])
def test_compiled_jacobian_equals_reference_products(kreg):
    """Compiled Jacobian (products written out) = the reference W D B products (numpy) to 1e-12 of the
    largest entry, for position, velocity and mixed factors."""
    ev, ref, q, qt = _evaluator_pair(8, kreg)
    for f_q, f_v in ((1.0, 0.0), (0.0, 1.0), (1.3, 0.7)):
        A = ev.jacobian(q, qt, f_q, f_v)
        B = ref.jacobian_reference(q, qt, f_q, f_v)
        assert np.abs(A - B).max() <= 1e-12 * np.abs(B).max()


#: A liner law with exponent 1.5 (the documented range of the exponent is [1, 3]); the stiffness [N/m^1.5]
#: chosen so that k d^1.5 equals the linear law's k d at d = 1e-4 m, the penetrations of these states.
CP15 = CP.replace(exponent=1.5, stiffness_n_m=K / np.sqrt(1e-4))


def test_nonlinear_liner_force_is_k_d_to_the_p():
    """Liner exponent p = 1.5 (and 3, the upper end of its range): beyond the onset the normal force is
    k d^p + c d_dot (exact formula, 1e-12), inside the onset s(d / delta) k d^p, zero in the clearance."""
    for p in (1.5, 3.0):
        cp = CP.replace(exponent=p, stiffness_n_m=K / 1e-4 ** (p - 1.0))
        d = np.array([-1e-9, 0.0, 0.5e-6, 2e-6, 5e-5, 2e-4])
        f = normal_force(d, 0.0, cp)
        assert f[0] == 0.0 and f[1] == 0.0
        assert f[2] == pytest.approx(0.5 * cp.stiffness_n_m * 0.5e-6**p, rel=1e-12)  # s(1/2) = 1/2
        assert np.allclose(f[3:], cp.stiffness_n_m * d[3:] ** p, rtol=1e-12, atol=0.0)
        assert normal_force(5e-5, 0.01, cp) == pytest.approx(cp.stiffness_n_m * 5e-5**p + cp.damping_n_s_m * 0.01,
                                                             rel=1e-12)


def _assert_kernel_matches_reference_and_differences(ev, ref, q, qt):
    """The compiled force equals the numpy reference (1e-12 of its largest entry); its Jacobians (position
    and velocity parts) equal the reference W D B products (1e-12) and central differences (1e-3)."""
    assert np.abs(ev.force(q, qt) - ref.force(q, qt)).max() <= 1e-12 * np.abs(ref.force(q, qt)).max()
    for f_q, f_v, h in ((1.0, 0.0, 1e-10), (0.0, 1.0, 1e-7)):
        J = ev.jacobian(q, qt, f_q, f_v)
        assert np.abs(J - ref.jacobian_reference(q, qt, f_q, f_v)).max() <= 1e-12 * np.abs(J).max()
        Jn = _numerical_jacobian(ev, q, qt, f_q, h)
        assert np.abs(J - Jn).max() < 1e-3 * np.abs(Jn).max()


def test_nonlinear_liner_kernel_equals_reference_and_finite_differences():
    """Liner exponent 1.5 through the compiled element: force = the numpy reference segment table (1e-12,
    one segment lifted out), analytic Jacobian = the reference W D B products (1e-12) and = central
    differences of the kernel force below 1e-3 of the largest entry (as for p = 1)."""
    from rotorbearing.friction.fit import best_law

    law = best_law()
    ref_n, offs, bore = _geometry()
    ev = BearingKernel(3, 6, ref_n, _SEG_NODE, offs, np.arange(6), bore, CP15, law, True)
    _, q, qt = _evaluator(11, law)
    ref = ReferenceBearing(3, 6, ev.node_ref, _SEG_NODE, ev.seg_off, np.arange(6), ev.bore, CP15, law)
    d = ev.state(q, qt).penetration_m
    assert d.min() > CP.onset_m  # all six in contact, beyond the onset: the k d^p branch
    _assert_kernel_matches_reference_and_differences(ev, ref, q, qt)
    q[6 * 2 + 2] = -1e-4  # one segment in the clearance
    assert np.abs(ev.force(q, qt) - ref.force(q, qt)).max() <= 1e-12 * np.abs(ref.force(q, qt)).max()


@pytest.mark.parametrize("option", ["onset 0 (plain law)", "exponent 3", "clipped law outside its range"])
def test_kernel_options_at_the_ends_of_their_ranges(option):
    """Options of the bearing kernel at the ends of their documented ranges, each through its force (= the
    numpy reference, 1e-12) and its Jacobian (= the reference W D B products, 1e-12; = central differences
    below 1e-3 of the largest entry): contact onset delta = 0 (the plain law, its documented lower end),
    liner exponent 3 (upper end of [1, 3]), and the best-fit law with outside = "clip" at sliding speeds
    beyond its Table 1 range (0.21-4.7 m/s: mu held at the edge value, slope 0)."""
    import dataclasses

    from rotorbearing.friction.fit import best_law

    law, cp = best_law(), CP
    if option.startswith("onset"):
        cp = CP.replace(onset_m=0.0)
    elif option.startswith("exponent"):
        cp = CP.replace(exponent=3.0, stiffness_n_m=K / 1e-4**2)
    else:
        law = dataclasses.replace(law, outside="clip")
    ref_n, offs, bore = _geometry()
    ev = BearingKernel(3, 6, ref_n, _SEG_NODE, offs, np.arange(6), bore, cp, law, True)
    _, q, qt = _evaluator(12, law)
    if option.startswith("clipped"):
        qt[18:21] = [0.75, 0.8, 0.9]  # stave speeds near Omega R = 0.84 m/s: sliding below the range's 0.21 m/s
        qt[21:24] = [-4.0, -5.0, -6.0]  # ... and above its 4.7 m/s
    ref = ReferenceBearing(3, 6, ev.node_ref, _SEG_NODE, ev.seg_off, np.arange(6), ev.bore, cp, law)
    vs = np.abs(ev.state(q, qt).sliding_speed_m_s)
    if option.startswith("clipped"):
        assert (vs < law.valid_range_m_s[0]).any() and (vs > law.valid_range_m_s[1]).any()
    _assert_kernel_matches_reference_and_differences(ev, ref, q, qt)


def test_speed_profile_scalar_fast_path_equals_array_path():
    """SpeedProfile.omega/angle/alpha for Python floats (plain-math path used by the Exudyn drive
    user functions) equal the numpy path to 1e-12, before, during and after the ramp, and for T = 0."""
    from rotorbearing.multibody.shaft import SpeedProfile

    for T in (0.0, 0.05):
        prof = SpeedProfile(9.11, T)
        ts = [-0.01, 0.0, 1e-5, 0.0125, 0.025, 0.05, 0.0500001, 0.3]
        for name in ("omega", "angle", "alpha"):
            f = getattr(prof, name)
            fast = [f(t) for t in ts]
            assert all(type(x) is float for x in fast)
            assert np.allclose(fast, f(np.array(ts)), rtol=1e-12, atol=1e-12)


# ----------------------------------------------------------------------------- partitioned staves
def _partitioned_pair(seed, kreg=0.0):
    """Monolithic element and the partitioned one (shaft coordinates only) on the same state, the
    partitioned friction coefficients set to the law at the monolithic sliding speeds."""
    mono, _, q, qt = _evaluator_pair(seed, kreg)
    part = BearingKernel(3, 6, mono.node_ref, _SEG_NODE, mono.seg_off, np.arange(6), mono.bore, CP, mono.law, True,
                         monolithic=False)
    part.k_reg_n_m = kreg
    st = mono.state(q, qt)
    part.mu_seg[:] = np.where(st.normal_force_n > 0.0,
                              reference_signed_coefficient(mono.law, st.sliding_speed_m_s, 1e-2)[0], 0.0)
    part.stave_v[:] = qt[18:]
    return mono, part, q, qt, st


@pytest.mark.parametrize("kreg", [0.0, 1e7])
def test_partitioned_force_equals_monolithic_shaft_force(kreg):
    """Partitioned bearing force with the friction coefficients given (= the law at the current sliding
    speeds) equals the shaft rows of the monolithic element force to 1e-12 of the largest entry, with a
    segment out of contact and with/without the static regularising stiffness; its stave inputs are the
    normal forces of contact_forces and the journal surface speeds v_s + v_stave (1e-12)."""
    mono, part, q, qt, st = _partitioned_pair(9, kreg)
    assert (st.normal_force_n == 0.0).any()
    a = part.force(q[:18], qt[:18])
    b = mono.force(q, qt)[:18]
    assert a.shape == (18,)
    assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()
    fn, w = part.stave_inputs(q[:18], qt[:18])
    assert np.allclose(fn, st.normal_force_n, rtol=1e-12, atol=1e-9)
    inc = st.normal_force_n > 0.0
    assert np.allclose(np.array(w)[inc] - qt[18:][inc], st.sliding_speed_m_s[inc], rtol=1e-12, atol=1e-12)


def test_partitioned_jacobian_matches_finite_differences():
    """Partitioned Jacobian (friction coefficients fixed) vs central differences of its own force: below
    1e-3 of the largest entry (as for the monolithic kernel: only the geometric terms are left out)."""
    _, part, q, qt, _ = _partitioned_pair(10)
    q, qt = q[:18], qt[:18]
    for f_q, f_v, h in ((1.0, 0.0, 1e-10), (0.0, 1.0, 1e-7)):
        J = part.jacobian(q, qt, f_q, f_v)
        assert J.shape == (18, 18)
        Jn = _numerical_jacobian(part, q, qt, f_q, h)
        assert np.abs(J - Jn).max() < 1e-3 * np.abs(Jn).max()


def _stave_reference(law, fn_fun, w_fun, m, k, c, t_end_s, v_reg):
    """Radau solution (rtol 1e-10) of m x'' + c x' + k x = F_n(t) mu_s(w(t) - x')."""
    from scipy.integrate import solve_ivp

    def rhs(t, y):  # the friction law written out in numpy (reference_bearing), not the kernel under test
        f = fn_fun(t) * float(reference_signed_coefficient(law, w_fun(t) - y[1], v_reg)[0])
        return [y[1], (f - c * y[1] - k * y[0]) / m]

    return solve_ivp(rhs, (0.0, t_end_s), [0.0, 0.0], method="Radau", rtol=1e-10, atol=1e-13, dense_output=True)


def test_stave_substepper_matches_reference_through_stick_slip():
    """One stave (0.25 kg, 1350 Hz, zeta 0.001) driven by the best-fit law at F_n = 3.8 kN with a surface
    speed 0.84 m/s modulated by 0.2 m/s at 150 Hz, fed shaft inputs every 2e-5 s (linear in between): it
    runs into stick-slip (sliding speed below v_reg in part of the cycles, checked). Against Radau at
    rtol 1e-10 on the same piecewise-linear inputs over 10 ms (13.5 stave periods):
    - default tol_v 1e-3 m/s: displacement error below 4 % of the amplitude (measured 2.7 %: the phase
      error of the second-order rule at about 37 steps per period in slip, about 1.5 % a period, which
      the stick phases reset), velocity error below 6 % (measured 4.4 %), and the error does not grow:
      over the last 5 ms at most 1.5x that of the first 5 ms;
    - tol_v 1e-5 m/s: below 1 % / 1.5 % (measured 0.55 % / 0.75 %): the scheme converges to the ODE."""
    from rotorbearing.friction.fit import best_law
    from rotorbearing.multibody.stave_stepper import StaveSubstepper

    law = best_law()
    m, f0, zeta = 0.25, 1350.0, 0.001
    k = m * (2 * np.pi * f0) ** 2
    c = 2 * zeta * np.sqrt(k * m)
    H, T = 2e-5, 0.01
    tg = np.arange(0.0, T + 0.5 * H, H)
    wg = 0.84 + 0.2 * np.sin(2 * np.pi * 150.0 * tg)
    ref = _stave_reference(law, lambda s: 3.8e3, lambda s: np.interp(s, tg, wg), m, k, c, T, 1e-2)
    xr, vr = ref.sol(tg)
    vs = wg - vr
    assert (np.abs(vs[tg > 0.002]) < 1e-2).mean() > 0.01  # stick phases present
    for tol, ex_max, ev_max in ((1e-3, 0.04, 0.06), (1e-5, 0.01, 0.015)):
        st = StaveSubstepper([0], m, k, c, law, 1e-2, tol_v_m_s=tol)
        st.set_samples(0.0, 1.0 / H, len(tg))
        st.start(0.0, [3.8e3], [wg[0]])
        for i in range(1, len(tg)):
            st.advance(tg[i], [3.8e3], [wg[i]])
        t, x, v, a = st.history()
        assert np.allclose(t, tg)
        ex = np.abs(x[:, 0] - xr)
        assert ex.max() < ex_max * np.abs(xr).max()
        assert np.abs(v[:, 0] - vr).max() < ev_max * np.abs(vr).max()
        assert ex[tg > 0.005].max() < 1.5 * ex[tg <= 0.005].max()
        assert st.stats["substeps"] > len(tg)  # sub-steps at the transitions


@pytest.mark.parametrize("exponent", [1.0, 1.5])
def test_static_tangent_stiffness_is_the_derivative_of_the_force(exponent):
    """contact_stiffness_n_m (the static linearisation's segment stiffness) against a central finite
    difference of the kernel's force normal_force(d, 0) at rest, h = 1e-12 m: inside the onset smoothing
    (d = 0.2, 0.5, 0.9 delta, where s'(d/delta) k d^p adds to s k p d^(p-1)), beyond it (2 delta, 50 delta)
    and out of contact (0). The force is a polynomial of degree <= 4 in d inside the onset, so the central
    difference is exact up to rounding: rtol 1e-6. At d = delta / 5 the smoothed law's stiffness is
    (s'(0.2) 0.2 + p s(0.2)) k d^(p-1) = (0.192 + 0.104 p) k d^(p-1), not the unsmoothed p k d^(p-1)
    (checked too, so the test fails on a formula that ignores the onset)."""
    from dataclasses import replace
    from types import SimpleNamespace

    from rotorbearing.multibody.static import contact_stiffness_n_m

    base = MultibodyParams()
    params = replace(base, stern_bearing=replace(base.stern_bearing, liner_exponent=exponent))
    cp = contact_law_params(params)
    assert cp.exponent == exponent and cp.onset_m > 0.0
    d = np.array([0.2, 0.5, 0.9, 2.0, 50.0]) * cp.onset_m
    result = SimpleNamespace(eccentricity_m=np.concatenate([cp.clearance_m + d, [cp.clearance_m - 1e-6]]))
    got = np.array(contact_stiffness_n_m(result, params))
    h = 1e-12
    fd = (normal_force(d + h, 0.0, cp) - normal_force(d - h, 0.0, cp)) / (2.0 * h)
    np.testing.assert_allclose(got[:-1], fd, rtol=1e-6)
    assert got[-1] == 0.0
    no_smoothing = exponent * cp.stiffness_n_m * d ** (exponent - 1.0)
    assert got[0] / no_smoothing[0] == pytest.approx((0.192 + 0.104 * exponent) / exponent, rel=1e-9)
