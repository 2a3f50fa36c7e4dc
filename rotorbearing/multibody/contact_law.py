"""Contact and friction law of one stern-bearing segment (pure numpy, vectorised).

The journal of radius R runs in a bore of radial clearance c. At the centre of each
axial segment the journal centre's displacement relative to the bore centre is the
eccentricity vector ``e = (e_y, e_z)`` (lateral plane y horizontal, z up); its
magnitude is ``e = |e|`` and its direction ``n = e / e`` points from the bore centre
to the contact point on the liner.

Normal force (liner compression), per segment::

    d      = e - c                                   penetration [m]
    d_dot  = e_dot . n                               penetration rate [m/s]
    F_n    = max(0, s(d/delta) * (k d**p + c_d d_dot))   for d > 0
    F_n    = 0                                       for d <= 0 (exactly)

with ``k = liner_stiffness_n_m2 * segment_length`` [N/m], ``c_d = ratio * k``
[N s/m] (damping only acts in contact) and the onset smoothing
``s(x) = x**2 (3 - 2 x)`` for ``0 <= x < 1``, ``s = 1`` for ``x >= 1``. The
smoothing makes the force continuously differentiable at the onset of contact
(C1 at ``d = 0`` and at ``d = delta``), which the numerically differentiated
Jacobian of the implicit integrator needs; it alters the law only for
penetrations below ``delta`` (default 1 micrometre, a few percent of the static
penetration of the zero-load case). ``delta = 0`` gives the plain law. The
``max(0, .)`` keeps the damping term from pulling (no tensile contact force).

Friction, per segment in contact. The contact point moves with ``n``; the
journal surface there moves along the tangent ``t = e_x x n = (-n_z, n_y)``
(for spin +Omega about +x)::

    v_s   = Omega R + e_dot . t - v_stave           sliding speed [m/s]
    mu    = mu(|v_s|) tanh(v_s / v_reg)             signed_coefficient (rotorbearing.friction.base)
    F_f   = mu F_n                                  friction force [N] (signed, along t)

The forces on the shaft at the journal centre are ``-F_n n - F_f t`` (lateral) and
the torque ``-F_f R`` about the shaft axis +x; the stave (1-DOF oscillator in the
sliding direction) receives ``+F_f``.

The law is evaluated by the compiled kernels of :mod:`rotorbearing.kernels.contact` (the
same code the simulations run); this module holds its constants and the array API.

References
----------
Paper eq. (7): friction force ``K_b y_j [C_0 + q_s (x_j_dot - x_b_dot)]`` -- the
normal force proportional to the journal's normal displacement, the friction
coefficient a function of the relative sliding speed; this module is its
distributed, two-dimensional form.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import check_int, check_real
from rotorbearing.kernels.contact import CPAR_FIELDS, contact_array, normal_law, normal_law_array
from rotorbearing.kernels.friction import NO_FRICTION

__all__ = [
    "DEFAULT_ONSET_M",
    "ContactLawParams",
    "ContactState",
    "contact_law_params",
    "normal_force",
    "contact_forces",
    "contact_state",
]

#: Default onset smoothing depth delta [m] (1 micrometre).
DEFAULT_ONSET_M = 1e-6


@dataclass(frozen=True)
class ContactLawParams:
    """Constants of the segment contact law (SI).

    Parameters
    ----------
    clearance_m : float
        Radial clearance c [m].
    stiffness_n_m : float
        Segment liner stiffness k [N/m] (for p != 1: [N/m**p]).
    exponent : float
        Liner exponent p [-] (>= 1).
    damping_n_s_m : float
        Segment contact damping c_d [N s/m].
    radius_m : float
        Journal radius R [m].
    v_reg_m_s : float
        Friction regularisation speed [m/s].
    onset_m : float
        Onset smoothing depth delta [m]; 0 = none.
    film_n_s_m2 : float
        Squeeze-film coefficient of one land over the segment, ``mu_w L w^3`` [N s m^2]; 0 = no
        film (:func:`rotorbearing.kernels.contact.film_force`).
    film_lands : int
        Lands around the bore [-].
    film_min_gap_m : float
        Gap below which a land's film coefficient is tapered to 0 [m].
    """

    clearance_m: float
    stiffness_n_m: float
    exponent: float = 1.0
    damping_n_s_m: float = 0.0
    radius_m: float = 0.0925
    v_reg_m_s: float = 1e-2
    onset_m: float = DEFAULT_ONSET_M
    film_n_s_m2: float = 0.0
    film_lands: int = 12
    film_min_gap_m: float = 5e-6

    def __post_init__(self):
        check_real("clearance_m", self.clearance_m, 0.0, 1.0, lo_open=True)
        check_real("stiffness_n_m", self.stiffness_n_m, 0.0, lo_open=True)
        check_real("exponent", self.exponent, 1.0, 3.0)
        check_real("damping_n_s_m", self.damping_n_s_m, 0.0)
        check_real("radius_m", self.radius_m, 0.0, 10.0, lo_open=True)
        check_real("v_reg_m_s", self.v_reg_m_s, 0.0, 1.0, lo_open=True)
        check_real("onset_m", self.onset_m, 0.0, 1e-3)
        check_real("film_n_s_m2", self.film_n_s_m2, 0.0)
        check_int("film_lands", self.film_lands, 3, 64)
        check_real("film_min_gap_m", self.film_min_gap_m, 0.0, 1e-4, lo_open=True)

    def replace(self, **changes):
        """Return a copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def as_array(self, *, k_reg_n_m=0.0, area_m2=1.0):
        """The constants as the kernels' float64 vector (:data:`rotorbearing.kernels.contact.CPAR_FIELDS`).

        ``k_reg_n_m``: regularising lateral stiffness [N/m] (static solves); ``area_m2``: the
        segment's projected area [m^2] (contact pressure for the friction law).
        """
        vals = {"clearance_m": self.clearance_m, "stiffness_n_m": self.stiffness_n_m, "exponent": self.exponent,
                "damping_n_s_m": self.damping_n_s_m, "onset_m": self.onset_m, "radius_m": self.radius_m,
                "inv_v_reg_s_m": 1.0 / self.v_reg_m_s, "k_reg_n_m": float(k_reg_n_m), "area_m2": float(area_m2),
                "film_n_s_m2": self.film_n_s_m2, "film_lands": float(self.film_lands),
                "film_min_gap_m": self.film_min_gap_m}
        return np.array([vals[k] for k in CPAR_FIELDS], dtype=float)


def contact_law_params(params) -> ContactLawParams:
    """Segment law constants from :class:`rotorbearing.multibody.params.MultibodyParams`.

    ``k = liner_stiffness_n_m2 * segment_length_m``, ``c_d = contact_damping_ratio_s * k``,
    onset depth ``stern_bearing.onset_m``, the water film's ``mu_w L w^3`` over the segment length L.
    """
    sb = params.stern_bearing
    k = params.segment_stiffness_n_m
    return ContactLawParams(
        clearance_m=sb.clearance_m,
        stiffness_n_m=k,
        exponent=sb.liner_exponent,
        damping_n_s_m=sb.contact_damping_ratio_s * k,
        radius_m=params.shaft.radius_m,
        v_reg_m_s=params.solver.friction_v_reg_m_s,
        onset_m=sb.onset_m,
        film_n_s_m2=sb.water_viscosity_pa_s * params.segment_length_m * sb.film_land_width_m**3,
        film_lands=sb.film_lands,
        film_min_gap_m=sb.film_min_gap_m,
    )


def normal_force(d_m, d_dot_m_s, cp: ContactLawParams):
    """Normal contact force of a segment [N] (never negative, exactly 0 for d <= 0).

    Parameters
    ----------
    d_m : array_like
        Penetration ``e - c`` [m].
    d_dot_m_s : array_like
        Penetration rate [m/s].
    cp : ContactLawParams

    Returns
    -------
    ndarray
        ``max(0, s(d/delta) (k d^p + c_d d_dot))`` where d > 0, else 0 [N].
    """
    d, dd = np.broadcast_arrays(np.asarray(d_m, dtype=float), np.asarray(d_dot_m_s, dtype=float))
    f = normal_law_array(np.ascontiguousarray(d.ravel()), np.ascontiguousarray(dd.ravel()), cp.stiffness_n_m,
                         cp.exponent, cp.damping_n_s_m, cp.onset_m)
    return float(f[0]) if d.ndim == 0 else f.reshape(d.shape)


def normal_stiffness_n_m(d_m, cp: ContactLawParams):
    """Tangent normal stiffness ``dF_n/dd`` of a segment at rest (``d_dot = 0``) [N/m].

    The derivative the compiled law returns (:func:`rotorbearing.kernels.contact.normal_law`), onset smoothing
    included: ``s'(d/delta) k d^p + s(d/delta) p k d^(p-1)`` for ``0 < d < delta``, ``p k d^(p-1)`` deeper,
    0 out of contact.

    Parameters
    ----------
    d_m : array_like
        Penetration ``e - c`` [m].
    cp : ContactLawParams

    Returns
    -------
    float or ndarray
        [N/m], the shape of ``d_m``.
    """
    d = np.asarray(d_m, dtype=float)
    k = np.array([normal_law(float(di), 0.0, cp.stiffness_n_m, cp.exponent, cp.damping_n_s_m, cp.onset_m)[1]
                  for di in d.ravel()])
    return float(k[0]) if d.ndim == 0 else k.reshape(d.shape)


@dataclass(frozen=True)
class ContactState:
    """Everything the contact law computes for a set of segments (arrays, leading dims kept).

    Attributes
    ----------
    eccentricity_m : ndarray (...)
        ``|e|`` [m].
    normal : ndarray (..., 2)
        Unit vector n (y, z) [-].
    tangent : ndarray (..., 2)
        Unit vector t = e_x x n (y, z) [-].
    penetration_m : ndarray (...)
        ``e - c`` [m] (negative in clearance).
    normal_force_n : ndarray (...)
        F_n [N].
    sliding_speed_m_s : ndarray (...)
        v_s [m/s].
    mu : ndarray (...)
        Signed friction coefficient [-].
    friction_force_n : ndarray (...)
        F_f = mu F_n [N], along t on the stave, against t on the shaft.
    shaft_force_n : ndarray (..., 2)
        Lateral force on the journal centre, ``-F_n n - F_f t`` (y, z) [N].
    shaft_torque_n_m : ndarray (...)
        Torque on the shaft about +x, ``-F_f R`` [N m].
    """

    eccentricity_m: np.ndarray
    normal: np.ndarray
    tangent: np.ndarray
    penetration_m: np.ndarray
    normal_force_n: np.ndarray
    sliding_speed_m_s: np.ndarray
    mu: np.ndarray
    friction_force_n: np.ndarray
    shaft_force_n: np.ndarray
    shaft_torque_n_m: np.ndarray


def contact_forces(e_m, e_dot_m_s, omega_rad_s, v_stave_m_s, law, cp: ContactLawParams, *, friction=True):
    """Normal and friction forces of the segments for given journal and stave states.

    Parameters
    ----------
    e_m : array_like, shape (..., 2)
        Journal-centre displacement relative to the bore centre (y, z) [m].
    e_dot_m_s : array_like, shape (..., 2)
        Its velocity [m/s].
    omega_rad_s : array_like, broadcastable to (...)
        Spin rate of the shaft about +x [rad/s].
    v_stave_m_s : array_like, broadcastable to (...)
        Velocity of the stave in contact with each segment, along t [m/s].
    law : FrictionLaw or None
        Friction law; None (or ``friction=False``) gives frictionless contact.
    cp : ContactLawParams
    friction : bool
        Switch friction off (static equilibrium).

    Returns
    -------
    ContactState
        See the module docstring for the equations.

    Examples
    --------
    >>> cp = ContactLawParams(clearance_m=1e-4, stiffness_n_m=1e8, onset_m=0.0)
    >>> st = contact_forces([[0.0, -1.5e-4]], [[0.0, 0.0]], 0.0, 0.0, None, cp)
    >>> round(float(st.normal_force_n[0]), 6), [round(float(f), 6) + 0.0 for f in st.shaft_force_n[0]]
    (5000.0, [0.0, 5000.0])
    """
    spec = law.kernel() if (friction and law is not None) else NO_FRICTION
    return contact_state(e_m, e_dot_m_s, omega_rad_s, v_stave_m_s, spec, cp)


def contact_state(e_m, e_dot_m_s, omega_rad_s, v_stave_m_s, spec, cp: ContactLawParams, *, area_m2=1.0):
    """:func:`contact_forces` with the friction law given as its kernel spec ``(code, coef)``.

    ``area_m2`` is the segment's projected area [m^2] (contact pressure for the friction law).
    """
    e = np.asarray(e_m, dtype=float)
    ed = np.asarray(e_dot_m_s, dtype=float)
    shape = np.broadcast_shapes(e.shape[:-1], ed.shape[:-1], np.shape(omega_rad_s), np.shape(v_stave_m_s))
    e = np.broadcast_to(e, shape + (2,))
    ed = np.broadcast_to(ed, shape + (2,))

    def flat(x):
        return np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=float), shape).ravel())

    code, coef = spec
    out = contact_array(flat(e[..., 0]), flat(e[..., 1]), flat(ed[..., 0]), flat(ed[..., 1]), flat(omega_rad_s),
                        flat(v_stave_m_s), cp.as_array(area_m2=area_m2), code, coef)
    emag, ny, nz, d, fn, vs, mu, ff = (out[:, i].reshape(shape) for i in range(8))
    ty, tz = -nz, ny
    fy = -fn * ny - ff * ty
    fz = -fn * nz - ff * tz
    return ContactState(
        eccentricity_m=emag,
        normal=np.stack([ny, nz], axis=-1),
        tangent=np.stack([ty, tz], axis=-1),
        penetration_m=d,
        normal_force_n=fn,
        sliding_speed_m_s=vs,
        mu=mu,
        friction_force_n=ff,
        shaft_force_n=np.stack([fy, fz], axis=-1),
        shaft_torque_n_m=-ff * cp.radius_m,
    )
