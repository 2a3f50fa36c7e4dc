"""Closed-form natural frequencies and static deflections of a uniform shaft (numpy/scipy only).

Used to validate the Exudyn shaft model (:mod:`rotorbearing.multibody.shaft`).
All functions take a :class:`~rotorbearing.multibody.params.ShaftParams` (or the
equivalent keyword values) and return SI values.

For the reference shaft (5 m x 185 mm steel, E = 210 GPa, rho = 7850 kg/m^3,
nu = 0.3, k_s = 0.886):

==============================  ======  ======  ======
pinned-pinned bending [Hz]       n = 1   n = 2   n = 3
==============================  ======  ======  ======
Euler-Bernoulli                  15.03   60.12  135.27
Timoshenko (shear + rotary)      15.005  59.73  133.31
==============================  ======  ======  ======

The Timoshenko correction (shear deformation and rotary inertia) lowers the
frequencies by 0.17 %, 0.65 % and 1.45 % for n = 1, 2, 3: the slenderness
parameter (n pi r_g / L)^2 (1 + E / (k_s G)) grows with n^2.

References
----------
.. [1] S. M. Han, H. Benaroya, T. Wei, "Dynamics of transversely vibrating beams
   using four engineering theories", J. Sound Vib. 225(5) (1999) 935-988
   (hinged-hinged and free-free Timoshenko frequency equations).
.. [2] S. S. Rao, Vibration of Continuous Systems, Wiley 2007, ch. 5 (torsion)
   and ch. 11 (Euler-Bernoulli and Timoshenko beams).
.. [3] R. D. Blevins, Formulas for Natural Frequency and Mode Shape, Van
   Nostrand 1979, table 8-1 (free-free roots beta_n L = 4.7300, 7.8532, 10.9956).
.. [4] J. S. Przemieniecki, Theory of Matrix Structural Analysis, McGraw-Hill
   1968, sec. 5.6 (beam stiffness with shear deformation).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from rotorbearing._validation import ParameterError, check_int, check_real

__all__ = [
    "FREE_FREE_BETA_L",
    "free_free_beta_l",
    "eb_pinned_pinned_hz",
    "eb_free_free_hz",
    "timoshenko_pinned_pinned_hz",
    "timoshenko_free_free_hz",
    "torsion_free_free_hz",
    "torsion_fixed_free_hz",
    "torsion_drive_train_hz",
    "axial_free_free_hz",
    "simply_supported_sag_m",
    "beam_static_deflection",
    "reference_support_sag",
]

#: First roots of cos(bL) cosh(bL) = 1 (free-free Euler-Bernoulli beam) [3].
FREE_FREE_BETA_L = (4.730040745, 7.853204624, 10.995607838, 14.137165491, 17.278759657)


def _props(shaft):
    E, G, rho = shaft.youngs_modulus_pa, shaft.shear_modulus_pa, shaft.density_kg_m3
    A, I, J = shaft.area_m2, shaft.second_moment_m4, shaft.polar_moment_m4
    return E, G, rho, A, I, J, shaft.shear_coefficient, shaft.length_m


def _modes(n_modes):
    return np.arange(1, check_int("n_modes", n_modes, 1, 1000) + 1)


def free_free_beta_l(n_modes=3):
    """Roots beta_n L of ``cos(x) cosh(x) = 1`` (x > 0), n = 1..n_modes.

    Solved with brentq on ``cos(x) - 1/cosh(x)`` in ((n + 1/2) pi -/+ pi/2); for
    n > 5 the root tends to (n + 1/2) pi.
    """
    out = []
    for n in _modes(n_modes):
        c = (n + 0.5) * math.pi
        out.append(brentq(lambda x: math.cos(x) - 1.0 / math.cosh(x), c - 0.5 * math.pi + 1e-9, c + 0.5 * math.pi - 1e-9))
    return np.array(out)


def eb_pinned_pinned_hz(shaft, n_modes=3):
    """Euler-Bernoulli pinned-pinned bending frequencies [Hz].

    ``f_n = (n pi / L)^2 sqrt(E I / (rho A)) / (2 pi)`` ([2], ch. 11).
    """
    E, G, rho, A, I, J, ks, L = _props(shaft)
    n = _modes(n_modes)
    return (n * math.pi / L) ** 2 * math.sqrt(E * I / (rho * A)) / (2.0 * math.pi)


def eb_free_free_hz(shaft, n_modes=3):
    """Euler-Bernoulli free-free bending frequencies [Hz]: ``(beta_n L / L)^2 sqrt(EI/(rho A)) / (2 pi)``."""
    E, G, rho, A, I, J, ks, L = _props(shaft)
    bl = free_free_beta_l(n_modes)
    return (bl / L) ** 2 * math.sqrt(E * I / (rho * A)) / (2.0 * math.pi)


def timoshenko_pinned_pinned_hz(shaft, n_modes=3):
    """Timoshenko pinned-pinned bending frequencies [Hz] (shear deformation and rotary inertia).

    Notes
    -----
    With ``w = W sin(k x)``, ``psi = Psi cos(k x)``, ``k = n pi / L``, the Timoshenko
    equations ``rho A w_tt = k_s G A (w_xx - psi_x)`` and
    ``rho I psi_tt = E I psi_xx + k_s G A (w_x - psi)`` give, per mode number n, the
    quadratic frequency equation in omega^2 ([1], hinged-hinged case; [2], ch. 11)

        rho A rho I w^4 - [rho A (E I k^2 + k_s G A) + rho I k_s G A k^2] w^2
        + k_s G A E I k^4 = 0,

    whose smaller root is the bending frequency (the larger is the shear branch).
    """
    E, G, rho, A, I, J, ks, L = _props(shaft)
    n = _modes(n_modes)
    k = n * math.pi / L
    kGA = ks * G * A
    a = rho * A * rho * I
    b = rho * A * (E * I * k**2 + kGA) + rho * I * kGA * k**2
    c = kGA * E * I * k**4
    w2 = 2.0 * c / (b + np.sqrt(b * b - 4.0 * a * c))  # same root, without cancellation
    return np.sqrt(w2) / (2.0 * math.pi)


def _timoshenko_free_free_det(omega, shaft):
    """Scaled determinant of the free-free Timoshenko boundary conditions at ``omega`` [rad/s]."""
    E, G, rho, A, I, J, ks, L = _props(shaft)
    kGA = ks * G * A
    w2 = omega * omega
    # k_s G A E I s^2 + (rho A E I + k_s G A rho I) w^2 s + rho A w^2 (rho I w^2 - k_s G A) = 0, s = mu^2
    qa = kGA * E * I
    qb = (rho * A * E * I + kGA * rho * I) * w2
    qc = rho * A * w2 * (rho * I * w2 - kGA)
    disc = math.sqrt(qb * qb - 4.0 * qa * qc)
    s1 = (-qb + disc) / (2.0 * qa)  # > 0 below the shear cut-off
    s2 = (-qb - disc) / (2.0 * qa)  # < 0
    al, be = math.sqrt(s1), math.sqrt(-s2)
    r = (rho * A * w2 + kGA * s1) / (kGA * al)  # psi/w ratio of the exponential branch
    q = (rho * A * w2 - kGA * be * be) / (kGA * be)
    # basis (w, psi): (cosh, r sinh), (sinh, r cosh), (cos, q sin), (sin, -q cos)
    # free ends: w' - psi = 0 (shear force) and psi' = 0 (moment) at x = 0 and x = L
    aL, bL = al * L, be * L
    ch, sh, c, s = math.cosh(aL), math.sinh(aL), math.cos(bL), math.sin(bL)
    M = np.array(
        [
            [0.0, al - r, 0.0, be + q],  # shear at 0
            [r * al, 0.0, q * be, 0.0],  # moment at 0
            [(al - r) * sh, (al - r) * ch, -(be + q) * s, (be + q) * c],  # shear at L
            [r * al * ch, r * al * sh, q * be * c, q * be * s],  # moment at L
        ]
    )
    M[2:] /= ch  # remove the exponential growth
    scale = np.max(np.abs(M), axis=1, keepdims=True)
    return float(np.linalg.det(M / scale))


def timoshenko_free_free_hz(shaft, n_modes=3):
    """Timoshenko free-free bending frequencies [Hz] (elastic modes; the two rigid modes excluded).

    Notes
    -----
    The general solution of the Timoshenko equations at frequency omega below the
    shear cut-off ``sqrt(k_s G A / (rho I))`` is a combination of cosh/sinh(alpha x)
    and cos/sin(beta x), alpha^2 and -beta^2 the roots of

        k_s G A E I s^2 + (rho A E I + k_s G A rho I) w^2 s
        + rho A w^2 (rho I w^2 - k_s G A) = 0.

    The four free-end conditions (zero shear force ``k_s G A (w' - psi)`` and zero
    moment ``E I psi'`` at both ends) give a 4x4 determinant ([1], free-free case);
    its roots are bracketed by scanning from 0.5 to 1.05 times the Euler-Bernoulli
    values and refined with brentq.
    """
    eb = eb_free_free_hz(shaft, n_modes)
    out = []
    for f_eb in eb:
        f = lambda fh: _timoshenko_free_free_det(2.0 * math.pi * fh, shaft)  # noqa: E731
        grid = np.linspace(f_eb * 1.02, f_eb * 0.6, 400)
        vals = [f(x) for x in grid]
        root = None
        for i in range(len(grid) - 1):
            if vals[i] == 0.0:
                root = grid[i]
                break
            if vals[i] * vals[i + 1] < 0.0:
                root = brentq(f, grid[i + 1], grid[i], xtol=1e-12, rtol=1e-13)
                break
        if root is None:  # pragma: no cover - would mean a wrong bracket
            raise ParameterError(f"no Timoshenko free-free root found below EB value {f_eb:g} Hz")
        out.append(root)
    return np.array(out)


def torsion_free_free_hz(shaft, n_modes=3):
    """Free-free torsional frequencies [Hz]: ``f_n = n / (2 L) sqrt(G / rho)`` ([2], ch. 5)."""
    E, G, rho, A, I, J, ks, L = _props(shaft)
    return _modes(n_modes) / (2.0 * L) * math.sqrt(G / rho)


def torsion_fixed_free_hz(shaft, n_modes=3):
    """Fixed-free torsional frequencies [Hz]: ``f_n = (2 n - 1) / (4 L) sqrt(G / rho)`` ([2], ch. 5)."""
    E, G, rho, A, I, J, ks, L = _props(shaft)
    return (2 * _modes(n_modes) - 1) / (4.0 * L) * math.sqrt(G / rho)


def torsion_drive_train_hz(shaft, inertia_kg_m2, coupling_n_m_rad, ground_n_m_rad=0.0, n_modes=3):
    """Torsional frequencies [Hz] of a uniform shaft free at x = L, driven at x = 0 through a spring.

    A rigid inertia ``J`` (the motor reflected through the gear), tied to ground by the
    spring ``k_g`` (the integral gain of the speed controller) and to the shaft end x = 0
    by the spring ``k``. With ``theta(x) = cos(beta (L - x))``, ``beta = omega sqrt(rho/G)``
    (free at x = L), the end condition ``G J_p theta'(0) = -k (theta_m - theta(0))`` and the
    motor's ``theta_m (k + k_g - omega^2 J) = k theta(0)`` give, free of poles,

        G J_p beta sin(beta L) (k + k_g - omega^2 J) + k cos(beta L) (omega^2 J - k_g) = 0

    ([2], ch. 5: a rod with end springs and masses). Limits: ``k -> inf`` is the rod with an
    end inertia and spring; ``J = k_g = 0`` the free-free rod. With ``k_g = 0`` there is a
    rigid-body mode at 0 Hz, not listed. Roots by a scan in steps of a twentieth of the
    free-free spacing and brentq.

    Parameters
    ----------
    shaft : ShaftParams
    inertia_kg_m2 : float
        J [kg m^2] (> 0).
    coupling_n_m_rad : float
        k [N m/rad] (> 0).
    ground_n_m_rad : float
        k_g [N m/rad] (>= 0).
    n_modes : int

    Returns
    -------
    ndarray
        The lowest ``n_modes`` non-zero frequencies [Hz].
    """
    E, G, rho, A, I, Jp, ks, L = _props(shaft)
    J = check_real("inertia_kg_m2", inertia_kg_m2, 0.0, None, lo_open=True)
    k = check_real("coupling_n_m_rad", coupling_n_m_rad, 0.0, None, lo_open=True)
    kg = check_real("ground_n_m_rad", ground_n_m_rad, 0.0, None)
    n = len(_modes(n_modes))
    c = math.sqrt(G / rho)

    def g(w):
        b = w / c
        return G * Jp * b * math.sin(b * L) * (k + kg - w * w * J) + k * math.cos(b * L) * (w * w * J - kg)

    step = math.pi * c / L / 20.0
    roots, w0 = [], 1e-9 * step
    while len(roots) < n:
        w1 = w0 + step
        if g(w0) == 0.0 or g(w0) * g(w1) < 0.0:
            roots.append(w0 if g(w0) == 0.0 else brentq(g, w0, w1, xtol=1e-12 * w1, rtol=1e-14))
        w0 = w1
    return np.array(roots) / (2.0 * math.pi)


def axial_free_free_hz(shaft, n_modes=3):
    """Free-free axial frequencies [Hz]: ``f_n = n / (2 L) sqrt(E / rho)``."""
    E, G, rho, A, I, J, ks, L = _props(shaft)
    return _modes(n_modes) / (2.0 * L) * math.sqrt(E / rho)


# --------------------------------------------------------------------------- statics


def simply_supported_sag_m(shaft, *, g_m_s2=9.81, shear=True):
    """Mid-span sag of a simply supported uniform beam under self weight [m] (positive down).

    ``w = 5 q L^4 / (384 E I) + q L^2 / (8 k_s G A)``, ``q = rho A g``; the second
    (shear) term is left out with ``shear=False``. For the reference shaft
    (q = 2070 N/m): 1.3951 mm bending + 0.0034 mm shear = 1.3985 mm.
    """
    E, G, rho, A, I, J, ks, L = _props(shaft)
    q = rho * A * g_m_s2
    w = 5.0 * q * L**4 / (384.0 * E * I)
    if shear:
        w += q * L**2 / (8.0 * ks * G * A)
    return w


def _beam_element_stiffness(EI, kGA, le):
    """4x4 stiffness of a Timoshenko beam element in (w1, theta1, w2, theta2) ([4], sec. 5.6).

    Exact for a prismatic beam loaded at its ends: ``phi = 12 E I / (k_s G A l^2)``.
    """
    phi = 0.0 if kGA is None else 12.0 * EI / (kGA * le * le)
    c = EI / (le**3 * (1.0 + phi))
    return c * np.array(
        [
            [12.0, 6 * le, -12.0, 6 * le],
            [6 * le, (4.0 + phi) * le * le, -6 * le, (2.0 - phi) * le * le],
            [-12.0, -6 * le, 12.0, -6 * le],
            [6 * le, (2.0 - phi) * le * le, -6 * le, (4.0 + phi) * le * le],
        ]
    )


def _beam_stiffness_and_loads(xs, EI, kGA, dist):
    """Stiffness matrix and consistent load vector of the free beam of :func:`beam_static_deflection`.

    Parameters
    ----------
    xs : ndarray
        Sorted node positions [m]; elements shorter than 1e-12 m are skipped.
    EI : float
        Bending stiffness [N m^2].
    kGA : float or None
        Shear stiffness [N] (None: Euler-Bernoulli).
    dist : sequence of (x0_m, x1_m, q_n_m)
        Uniform downward line loads [N/m].

    Returns
    -------
    K : ndarray (2 n, 2 n)
        Over (w, theta) of every node [N/m, N, N m].
    f : ndarray (2 n,)
        Nodal loads, w positive up [N, N m].
    """
    nn = len(xs)
    K = np.zeros((2 * nn, 2 * nn))
    f = np.zeros(2 * nn)
    for e in range(nn - 1):
        le = xs[e + 1] - xs[e]
        if le <= 1e-12:
            continue
        idx = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]
        K[np.ix_(idx, idx)] += _beam_element_stiffness(EI, kGA, le)
        xm = 0.5 * (xs[e] + xs[e + 1])
        q = sum(qq for a, b, qq in dist if a - 1e-12 <= xm <= b + 1e-12)
        # consistent load of a uniform downward q (w positive up)
        f[idx] += -q * np.array([le / 2.0, le * le / 12.0, le / 2.0, -le * le / 12.0])
    return K, f


def beam_static_deflection(
    shaft,
    x_eval_m,
    *,
    springs=(),
    point_loads=(),
    distributed_loads=(),
    self_weight=True,
    g_m_s2=9.81,
    shear=True,
):
    """Static deflection of a uniform free beam on point springs (exact at every evaluation point).

    Parameters
    ----------
    shaft : ShaftParams
    x_eval_m : array_like
        Axial positions where the deflection is wanted [m].
    springs : sequence of (x_m, stiffness_n_m, ground_offset_m)
        Point supports: the force on the beam is ``-k (w(x) - ground_offset)``;
        use a large k (e.g. 1e14) for a rigid support.
    point_loads : sequence of (x_m, force_n)
        Downward point loads [N] (positive down).
    distributed_loads : sequence of (x0_m, x1_m, q_n_m)
        Uniform downward line loads [N/m] on [x0, x1].
    self_weight : bool
        Add q = rho A g over the whole length.
    shear : bool
        Include shear deformation (Timoshenko); False: Euler-Bernoulli.

    Returns
    -------
    w_m : ndarray
        Deflection at ``x_eval_m``, positive upward (+z) [m].
    reactions_n : ndarray
        Spring forces on the beam, positive upward [N], one per spring.

    Notes
    -----
    The beam is cut into elements at every support, load edge and evaluation
    point. Timoshenko elements with exact end stiffness [4] and the fixed-end
    forces of a uniform load (``q l / 2``, ``q l^2 / 12``, unchanged by shear) give
    nodal displacements equal to the beam-theory solution (the element is exact
    for piecewise-uniform loads), so this is the analytic superposition solution
    evaluated by a linear solve, not an approximation.
    """
    E, G, rho, A, I, J, ks, L = _props(shaft)
    EI = E * I
    kGA = ks * G * A if shear else None
    x_eval = np.atleast_1d(np.asarray(x_eval_m, dtype=float))
    dist = [(float(a), float(b), float(q)) for a, b, q in distributed_loads]
    if self_weight:
        dist.append((0.0, L, rho * A * g_m_s2))
    pts = {0.0, L, *map(float, x_eval)}
    pts |= {float(s[0]) for s in springs} | {float(p[0]) for p in point_loads}
    for a, b, _ in dist:
        pts |= {a, b}
    for x in pts:
        check_real("x_m", x, 0.0, L)
    xs = np.array(sorted(pts))
    K, f = _beam_stiffness_and_loads(xs, EI, kGA, dist)
    node = {x: i for i, x in enumerate(xs)}

    def nid(x):
        return node[min(node, key=lambda y: abs(y - x))]

    for x, F in point_loads:
        f[2 * nid(x)] -= float(F)
    for x, k, z0 in springs:
        i = 2 * nid(x)
        K[i, i] += float(k)
        f[i] += float(k) * float(z0)
    try:
        u = np.linalg.solve(K, f)
    except np.linalg.LinAlgError:
        raise ParameterError("beam_static_deflection: the springs do not support the beam (singular)") from None
    w = np.array([u[2 * nid(x)] for x in x_eval])
    reactions = np.array([-float(k) * (u[2 * nid(x)] - float(z0)) for x, k, z0 in springs])
    return w, reactions


def reference_support_sag(params, x_eval_m, *, segment_stiffness_n_m=None, g_m_s2=9.81, shear=True):
    """Static deflection of the shaft on the reference supports, all stern segments in contact.

    Forward support: spring ``params.forward_support.stiffness_n_m`` at its position.
    Stern bearing: one spring per contact segment at the segment centre with
    stiffness ``liner_stiffness_n_m2 * segment_length`` (or ``segment_stiffness_n_m``),
    grounded at ``-clearance`` (the bore bottom lies one radial clearance below the
    line of the forward support; bore offsets and slopes are added). Loads: self
    weight (if ``params.load_case.gravity``) and ``params.extra_load_n`` uniform over
    the bearing length.

    Returns
    -------
    w_m : ndarray
        Vertical deflection of the shaft axis at ``x_eval_m`` (+z up) [m].
    reactions_n : ndarray
        Forward support reaction followed by the segment reactions (+ up) [N]; a
        negative segment reaction means that segment would lift off, i.e. the
        all-in-contact assumption fails there (the linear liner law is assumed).
    """
    sb = params.stern_bearing
    x_c = params.segment_centres_m()
    ks = (
        [params.segment_stiffness_n_m] * len(x_c)
        if segment_stiffness_n_m is None
        else list(segment_stiffness_n_m)
    )
    if len(ks) != len(x_c):
        raise ParameterError(f"segment_stiffness_n_m needs {len(x_c)} values, got {len(ks)}")
    xm = params.bearing_centre_m
    springs = [(params.forward_support.position_m, params.forward_support.stiffness_n_m, 0.0)]
    for x, k in zip(x_c, ks):
        z0 = -sb.clearance_m + sb.bore_offset_z_m + sb.bore_slope_z * (x - xm)
        springs.append((x, k, z0))
    dist = []
    if params.extra_load_n > 0:
        b1 = params.bearing_aft_end_m
        dist.append((b1 - sb.length_m, b1, params.extra_load_n / sb.length_m))
    return beam_static_deflection(
        params.shaft,
        x_eval_m,
        springs=springs,
        distributed_loads=dist,
        self_weight=params.load_case.gravity,
        g_m_s2=g_m_s2,
        shear=shear,
    )
