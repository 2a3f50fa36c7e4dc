"""Element matrices of a rotating Timoshenko shaft element (12 DOF: two nodes of six).

Each matrix is one integral of the element's shape functions, evaluated once by 4-point
Gauss-Legendre quadrature (exact: the integrands are polynomials of degree <= 6).

Bending, in each lateral plane, uses the interdependent interpolation of Timoshenko beam
theory (Reddy 1997; the element of Nelson 1980 and of Friswell et al. 2010, ch. 5, which
ROSS's ``ShaftElement`` also uses): with ``xi = s / l`` and ``phi = 12 E I / (k_s G A l^2)``,

    N_w   = [1 - 3 xi^2 + 2 xi^3 + phi (1 - xi),  l (xi - 2 xi^2 + xi^3 + phi (xi - xi^2) / 2),
             3 xi^2 - 2 xi^3 + phi xi,            l (-xi^2 + xi^3 - phi (xi - xi^2) / 2)] / (1 + phi)
    N_psi = [6 (xi^2 - xi) / l,  1 - 4 xi + 3 xi^2 + phi (1 - xi),
             6 (xi - xi^2) / l,  -2 xi + 3 xi^2 + phi xi] / (1 + phi)

for the plane's (w1, psi1, w2, psi2). These solve the static Timoshenko equations exactly, so
the stiffness is the exact end stiffness of a prismatic beam (Przemieniecki 1968, sec. 5.6)
and the shear strain ``N_w' - N_psi`` is constant over the element. Planes: x-y with
``(w, psi) = (uy, rz)``; x-z with ``(w, psi) = (uz, -ry)`` (right-handed small rotations).

    M = int rho A N_w^T N_w + rho I N_psi^T N_psi ds        (both planes)
    K = int E I N_psi'^T N_psi' + k_s G A (N_w' - N_psi)^T (N_w' - N_psi) ds
    G = int rho J (N_ry^T N_rz - N_rz^T N_ry) ds             (skew; times the spin Omega)

so that ``M q'' + Omega G q' + K q = f``. The gyroscopic term comes from the moment
``rho J Omega (rz', -ry')`` per unit length (a spinning section: ``d/dt`` of the angular
momentum ``rho J Omega e_x'`` with ``e_x' = e_x + rz e_y - ry e_z``). Torsion and axial motion
use linear shape functions (consistent mass): ``K = GJ/l [[1, -1], [-1, 1]]``,
``M = rho J l / 6 [[2, 1], [1, 2]]`` and the same with E A, rho A.

References
----------
.. [1] H. D. Nelson, "A finite rotating shaft element using Timoshenko beam theory", J. Mech.
   Des. 102 (1980) 793-803; H. D. Nelson, J. M. McVaugh, "The dynamics of rotor-bearing
   systems using finite elements", J. Eng. Ind. 98 (1976) 593-600.
.. [2] M. I. Friswell, J. E. T. Penny, S. D. Garvey, A. W. Lees, Dynamics of Rotating
   Machines, Cambridge University Press 2010, ch. 5.
.. [3] J. N. Reddy, "On locking-free shear deformable beam finite elements", Comput. Methods
   Appl. Mech. Eng. 149 (1997) 113-132.
.. [4] J. S. Przemieniecki, Theory of Matrix Structural Analysis, McGraw-Hill 1968, sec. 5.6.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import check_real

__all__ = ["SectionProperties", "plane_shape_functions", "element_matrices", "element_line_load"]

_XG, _WG = np.polynomial.legendre.leggauss(4)
#: element DOFs of the two bending planes (w1, psi1, w2, psi2) and the sign of psi
_PLANE_Y = (np.array([1, 5, 7, 11]), np.array([1.0, 1.0, 1.0, 1.0]))
_PLANE_Z = (np.array([2, 4, 8, 10]), np.array([1.0, -1.0, 1.0, -1.0]))
_AXIAL = np.array([0, 6])
_TORSION = np.array([3, 9])


@dataclass(frozen=True)
class SectionProperties:
    """Section and material constants of a uniform element (SI).

    Attributes
    ----------
    rho_a_kg_m : float
        Mass per length rho A [kg/m].
    rho_i_kg_m : float
        Rotary inertia per length about a diameter rho I [kg m].
    rho_j_kg_m : float
        Polar inertia per length rho J [kg m].
    ea_n, ei_n_m2, gj_n_m2, ksga_n : float
        Axial E A [N], bending E I [N m^2], torsional G J [N m^2], shear k_s G A [N]
        stiffness (``ksga_n = inf``: Euler-Bernoulli).
    """

    rho_a_kg_m: float
    rho_i_kg_m: float
    rho_j_kg_m: float
    ea_n: float
    ei_n_m2: float
    gj_n_m2: float
    ksga_n: float

    @classmethod
    def from_params(cls, p):
        """The section of :class:`~rotorbearing.fe.params.FeShaftParams` ``p``."""
        rho, A, I, J = p.density_kg_m3, p.area_m2, p.second_moment_m4, p.polar_moment_m4
        ksga = p.effective_shear_coefficient * p.shear_modulus_pa * A if p.shear else np.inf
        return cls(rho * A, rho * I if p.rotary_inertia else 0.0, rho * J, p.youngs_modulus_pa * A,
                   p.youngs_modulus_pa * I, p.shear_modulus_pa * J, ksga)


def plane_shape_functions(xi, length_m, phi):
    """Interdependent Timoshenko shape functions of one bending plane at ``xi`` in [0, 1].

    Returns
    -------
    n_w, n_psi, dn_w, dn_psi : ndarray, shape (len(xi), 4)
        Displacement and rotation interpolations and their derivatives d/ds [1/m], for the
        plane DOFs (w1, psi1, w2, psi2).
    """
    xi = np.atleast_1d(np.asarray(xi, dtype=float))[:, None]
    le = length_m
    c = 1.0 / (1.0 + phi)
    one = np.ones_like(xi)
    n_w = c * np.hstack([1 - 3 * xi**2 + 2 * xi**3 + phi * (1 - xi),
                         le * (xi - 2 * xi**2 + xi**3 + 0.5 * phi * (xi - xi**2)),
                         3 * xi**2 - 2 * xi**3 + phi * xi,
                         le * (-(xi**2) + xi**3 - 0.5 * phi * (xi - xi**2))])
    dn_w = c / le * np.hstack([-6 * xi + 6 * xi**2 - phi * one,
                               le * (1 - 4 * xi + 3 * xi**2 + 0.5 * phi * (1 - 2 * xi)),
                               6 * xi - 6 * xi**2 + phi * one,
                               le * (-2 * xi + 3 * xi**2 - 0.5 * phi * (1 - 2 * xi))])
    n_psi = c * np.hstack([6 * (xi**2 - xi) / le, 1 - 4 * xi + 3 * xi**2 + phi * (1 - xi),
                           6 * (xi - xi**2) / le, -2 * xi + 3 * xi**2 + phi * xi])
    dn_psi = c / le * np.hstack([(12 * xi - 6) / le, -4 + 6 * xi - phi * one,
                                 (6 - 12 * xi) / le, -2 + 6 * xi + phi * one])
    return n_w, n_psi, dn_w, dn_psi


def _embed(n_plane, plane):
    """Plane interpolation rows (n_q, 4) as rows over the 12 element DOFs."""
    idx, sign = plane
    out = np.zeros((n_plane.shape[0], 12))
    out[:, idx] = n_plane * sign
    return out


def element_matrices(section, length_m):
    """Mass, stiffness and gyroscopic matrices (12 x 12) of one element of length ``length_m``.

    Parameters
    ----------
    section : SectionProperties
    length_m : float
        Element length l [m] (> 0).

    Returns
    -------
    m, k, g : ndarray, shape (12, 12)
        Consistent mass [kg, kg m, kg m^2], stiffness [N/m, N, N m] and gyroscopic matrix
        (per rad/s of spin) in the element DOF order (node 1: ux, uy, uz, rx, ry, rz; node 2).

    Examples
    --------
    >>> s = SectionProperties(1.0, 0.0, 0.0, 1.0, 1.0, 1.0, np.inf)
    >>> m, k, g = element_matrices(s, 2.0)
    >>> round(float(m[1, 1] + m[1, 7]), 6)  # half the element mass per node, by rows
    1.0
    """
    le = check_real("element length_m", length_m, 0.0, None, lo_open=True)
    s = section
    phi = 0.0 if np.isinf(s.ksga_n) else 12.0 * s.ei_n_m2 / (s.ksga_n * le * le)
    xi = 0.5 * (_XG + 1.0)
    w = 0.5 * le * _WG
    n_w, n_psi, dn_w, dn_psi = plane_shape_functions(xi, le, phi)
    m = np.zeros((12, 12))
    k = np.zeros((12, 12))
    rot = {}
    for plane in (_PLANE_Y, _PLANE_Z):
        nw, npsi, dnw, dnpsi = (_embed(a, plane) for a in (n_w, n_psi, dn_w, dn_psi))
        m += s.rho_a_kg_m * nw.T @ (w[:, None] * nw) + s.rho_i_kg_m * npsi.T @ (w[:, None] * npsi)
        k += s.ei_n_m2 * dnpsi.T @ (w[:, None] * dnpsi)
        if phi > 0.0:
            gam = dnw - npsi
            k += s.ksga_n * gam.T @ (w[:, None] * gam)
        rot[plane[0][1]] = npsi * plane[1][1]  # the field rz = psi_y (index 5), ry = -psi_z (index 4)
    n_rz, n_ry = rot[5], rot[4]
    g = s.rho_j_kg_m * (n_ry.T @ (w[:, None] * n_rz) - n_rz.T @ (w[:, None] * n_ry))
    bar_k = np.array([[1.0, -1.0], [-1.0, 1.0]]) / le
    bar_m = np.array([[2.0, 1.0], [1.0, 2.0]]) * le / 6.0
    for idx, kk, mm in ((_AXIAL, s.ea_n, s.rho_a_kg_m), (_TORSION, s.gj_n_m2, s.rho_j_kg_m)):
        k[np.ix_(idx, idx)] += kk * bar_k
        m[np.ix_(idx, idx)] += mm * bar_m
    return 0.5 * (m + m.T), 0.5 * (k + k.T), 0.5 * (g - g.T)


def element_line_load(section, length_m, q_y_n_m, q_z_n_m):
    """Consistent nodal loads (12,) of uniform line loads q_y, q_z [N/m] on one element.

    ``f = int N_w^T q ds`` in each plane: ``(q l / 2, q l^2 / 12, q l / 2, -q l^2 / 12)`` for
    (w1, psi1, w2, psi2), independent of phi, so that the element's nodal displacements under a
    piecewise-uniform load are the beam-theory ones (the element is exact statically).
    """
    le = check_real("element length_m", length_m, 0.0, None, lo_open=True)
    s = section
    phi = 0.0 if np.isinf(s.ksga_n) else 12.0 * s.ei_n_m2 / (s.ksga_n * le * le)
    n_w = plane_shape_functions(0.5 * (_XG + 1.0), le, phi)[0]
    w = 0.5 * le * _WG
    f = np.zeros(12)
    for plane, q in ((_PLANE_Y, q_y_n_m), (_PLANE_Z, q_z_n_m)):
        f += float(q) * (w @ _embed(n_w, plane))
    return f
