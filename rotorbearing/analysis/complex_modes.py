"""Complex eigenvalue analysis of a linear second-order system with non-symmetric matrices.

The linearised equations of motion about a steady state::

    M q'' + C q' + K q = 0                                                    (1)

with ``C`` and ``K`` possibly non-symmetric (gyroscopic and friction terms in ``C``, the
circulatory friction coupling ``mu dN/dq`` in ``K``) are written in first-order form
``z' = A z``, ``z = [q, q']``::

    A = [[0, I], [-M^-1 K, -M^-1 C]]                                          (2)

and the eigenvalues ``lambda = sigma + i omega_d`` of ``A`` give the growth rate ``sigma``
[1/s], the damped frequency ``omega_d / 2 pi`` [Hz] and the damping ratio
``zeta = -sigma / |lambda|`` of each mode. A mode with ``sigma > 0`` is unstable.

Mechanism of an unstable mode (the distinction of brake-squeal work, e.g. Hoffmann et al.
2002, Kinkaid et al. 2003): the stiffness is split into its symmetric and skew parts,
``K = K_s + K_a``, and the eigenvalues are followed along ``K(s) = K_s + s K_a`` from
``s = 0`` to ``s = 1`` (matched step to step by a minimum-distance assignment). A mode that
is already unstable at ``s = 0`` is unstable without the circulatory coupling:
**negative damping** (e.g. the falling friction curve, ``c + N dmu/dv < 0``). A mode that
is stable at ``s = 0`` and unstable at ``s = 1`` is made unstable by the non-symmetric
stiffness: **mode coupling** (two modes approach, their frequencies merge and one member
of the pair becomes unstable, the flutter of the brake-squeal literature; its partner is
reported).

Energy location: the share of mode j in coordinate group g is the group's part of the
mass-weighted norm ``Re(phi_g^H (M phi)_g) / Re(phi^H M phi)`` (the kinetic energy of the
mode's displacement shape; the shares add up to 1).

References
----------
N. Hoffmann, M. Fischer, R. Allert, L. Gaul, "A minimal model for studying properties of the
mode-coupling type instability in friction induced oscillations", Mechanics Research
Communications 29 (2002) 197-205 (the two-degree-of-freedom model of the tests).
N. M. Kinkaid, O. M. O'Reilly, P. Papadopoulos, "Automotive disc brake squeal", Journal of
Sound and Vibration 267 (2003) 105-166, section 5 (complex eigenvalue analysis).

Examples
--------
>>> import numpy as np
>>> r = complex_modes(np.eye(1), np.array([[-0.2]]), np.array([[4.0]]))
>>> round(float(r.growth_rate_1_s[0]), 6), r.mechanism[0]
(0.1, 'negative damping')
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from rotorbearing._validation import ParameterError, check_int, check_real

__all__ = ["MECHANISMS", "ComplexModes", "state_matrix", "complex_modes", "track_circulatory", "stability_boundary"]

#: Mechanism labels of :attr:`ComplexModes.mechanism`.
MECHANISMS = ("stable", "negative damping", "mode coupling")


def _square(name, a, n=None):
    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or (n is not None and a.shape[0] != n):
        want = "square" if n is None else f"({n}, {n})"
        raise ParameterError(f"{name} must be a {want} matrix, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"{name} has non-finite entries")
    return a


def state_matrix(M, C, K):
    """First-order state matrix ``A`` of eq. (2) for ``z = [q, q']``.

    Parameters
    ----------
    M : array_like (n, n)
        Mass matrix [kg, kg m^2], non-singular.
    C : array_like (n, n)
        Damping matrix [N s/m, ...] (may be non-symmetric).
    K : array_like (n, n)
        Stiffness matrix [N/m, ...] (may be non-symmetric).

    Returns
    -------
    ndarray (2n, 2n)
        [1/s] and [1/s^2] blocks.
    """
    M = _square("M", M)
    n = M.shape[0]
    C, K = _square("C", C, n), _square("K", K, n)
    try:
        MiK, MiC = np.linalg.solve(M, K), np.linalg.solve(M, C)
    except np.linalg.LinAlgError:
        raise ParameterError("M is singular: eliminate constrained or massless coordinates first") from None
    return np.block([[np.zeros((n, n)), np.eye(n)], [-MiK, -MiC]])


def _eig_sorted(M, C, K, freq_tol=1e-9):
    """Eigenvalues (one of each conjugate pair, real ones all) and displacement shapes, least stable first."""
    lam, vec = np.linalg.eig(state_matrix(M, C, K))
    n = M.shape[0]
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    keep = lam.imag >= -freq_tol * scale
    real = np.abs(lam.imag) < freq_tol * scale
    lam, vec = lam[keep], vec[:n, keep]
    lam = np.where(real[keep], lam.real + 0j, lam)
    order = np.lexsort((-lam.imag, -lam.real))
    return lam[order], vec[:, order]


def track_circulatory(M, C, K, n_steps=20):
    """Eigenvalues along ``K(s) = K_s + s K_a`` (module docstring), matched step to step.

    Parameters
    ----------
    M, C, K : array_like (n, n)
        As in :func:`state_matrix`.
    n_steps : int
        Steps from s = 0 to s = 1 (>= 1).

    Returns
    -------
    lam_s0 : ndarray (complex)
        Eigenvalue of every mode of ``_eig_sorted(M, C, K)`` (same order) at s = 0 [1/s].
    partner : ndarray (int)
        For every mode, the index of the mode whose eigenvalue at s = 0 was nearest its own
        (the candidate coalescence partner), -1 for a single mode.
    """
    check_int("n_steps", n_steps, 1, 10_000)
    K = np.asarray(K, dtype=float)
    Ks, Ka = 0.5 * (K + K.T), 0.5 * (K - K.T)
    lam_end, _ = _eig_sorted(M, C, K)
    origin = current = None
    for s in np.linspace(0.0, 1.0, int(n_steps) + 1):  # the full spectrum, slot by slot
        lam = np.linalg.eigvals(state_matrix(M, C, Ks + s * Ka))
        if current is None:
            origin = current = lam
            continue
        rows, cols = linear_sum_assignment(np.abs(current[:, None] - lam[None, :]))
        current = np.empty_like(current)
        current[rows] = lam[cols]
    rows, cols = linear_sum_assignment(np.abs(lam_end[:, None] - current[None, :]))
    s0 = np.empty(len(lam_end), dtype=complex)
    s0[rows] = origin[cols]
    s0 = np.where(s0.imag < 0, s0.conj(), s0)
    partner = np.full(len(lam_end), -1, dtype=int)
    if len(s0) > 1:
        d = np.abs(s0[:, None] - s0[None, :])
        np.fill_diagonal(d, np.inf)
        partner = np.argmin(d, axis=1)
    return s0, partner


@dataclass(frozen=True, eq=False)
class ComplexModes:
    """Complex modes of eq. (1), least stable first (one eigenvalue of each conjugate pair).

    Attributes
    ----------
    eigenvalue_1_s : ndarray (complex, n_modes)
        ``sigma + i omega_d`` [1/s].
    shape : ndarray (complex, n_coords, n_modes)
        Displacement part of each eigenvector (in the coordinates of ``groups``).
    growth_rate_1_s : ndarray
        ``sigma`` [1/s]; > 0 is unstable.
    frequency_hz : ndarray
        Damped frequency ``omega_d / 2 pi`` [Hz] (0 for a real eigenvalue).
    damping_ratio : ndarray
        ``-sigma / |lambda|`` [-].
    group_names : tuple of str
    energy_share : ndarray (n_modes, n_groups)
        Mass-weighted share of each group [-] (module docstring).
    mechanism : tuple of str
        :data:`MECHANISMS` per mode ("stable" for a mode with sigma <= ``unstable_tol_1_s``).
    growth_rate_symmetric_1_s : ndarray
        The mode's growth rate with the skew part of K removed (s = 0) [1/s] (NaN if not tracked).
    partner : ndarray (int)
        Coalescence-partner candidate (index into these modes), -1 if none or not tracked.
    unstable_tol_1_s : float
        Growth rate above which a mode counts as unstable [1/s].
    """

    eigenvalue_1_s: np.ndarray
    shape: np.ndarray
    growth_rate_1_s: np.ndarray
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    group_names: tuple
    energy_share: np.ndarray
    mechanism: tuple
    growth_rate_symmetric_1_s: np.ndarray
    partner: np.ndarray
    unstable_tol_1_s: float = 0.0

    @property
    def n_modes(self) -> int:
        return len(self.eigenvalue_1_s)

    @property
    def unstable(self) -> np.ndarray:
        """Boolean mask of the unstable modes."""
        return self.growth_rate_1_s > self.unstable_tol_1_s

    def location(self, j) -> str:
        """Name of the group holding the largest energy share of mode ``j`` ("" without groups)."""
        if not self.group_names:
            return ""
        return self.group_names[int(np.argmax(self.energy_share[j]))]

    def columns(self, n=None) -> dict:
        """Column name -> array of the first ``n`` modes (all by default)."""
        n = self.n_modes if n is None else min(int(n), self.n_modes)
        cols = {"frequency [Hz]": self.frequency_hz[:n], "growth_rate [1/s]": self.growth_rate_1_s[:n],
                "damping_ratio [-]": self.damping_ratio[:n],
                "growth_rate_symmetric_K [1/s]": self.growth_rate_symmetric_1_s[:n],
                "mechanism": np.array(self.mechanism[:n], dtype=object),
                "location": np.array([self.location(j) for j in range(n)], dtype=object)}
        for g, name in enumerate(self.group_names):
            cols[f"energy_{name} [-]"] = self.energy_share[:n, g]
        return cols

    def to_frame(self, n=None, backend="auto"):
        """The modes as a table (pandas DataFrame if available, else a numpy structured array)."""
        from rotorbearing.results import pandas_frame

        cols = self.columns(n)
        frame = pandas_frame(cols, backend)
        if frame is not None:
            return frame
        dt = [(k, "U32" if v.dtype == object else v.dtype) for k, v in cols.items()]
        out = np.empty(len(cols["frequency [Hz]"]), dtype=dt)
        for k, v in cols.items():
            out[k] = v
        return out


def _energy_shares(shape, mass, groups, n_coords):
    names = tuple(groups)
    share = np.zeros((shape.shape[1], len(names)))
    if not names:
        return names, share
    mphi = mass @ shape
    total = np.real(np.sum(shape.conj() * mphi, axis=0))
    for g, name in enumerate(names):
        idx = np.asarray(groups[name])
        if idx.size and (idx.min() < 0 or idx.max() >= n_coords):
            raise ParameterError(f"groups[{name!r}] has indices outside 0 ... {n_coords - 1}")
        share[:, g] = np.real(np.sum(shape[idx].conj() * mphi[idx], axis=0)) / np.where(total > 0, total, np.inf)
    return names, share


def complex_modes(M, C, K, *, groups=None, basis=None, shape_mass=None, classify=True, n_track_steps=20,
                  unstable_tol_1_s=0.0):
    """Complex eigenvalues, eigenvectors, energy location and mechanism of eq. (1).

    Parameters
    ----------
    M, C, K : array_like (n, n)
        Mass, damping and stiffness matrices (SI) of eq. (1); C and K may be non-symmetric.
    groups : dict of str -> sequence of int, optional
        Named coordinate groups (indices into the shape coordinates) for the energy shares.
    basis : array_like (n_full, n), optional
        Maps the coordinates of (1) to the shape coordinates, ``q_full = basis q`` (e.g. the
        null space of the constraints); default identity.
    shape_mass : array_like (n_full, n_full), optional
        Mass matrix in the shape coordinates for the energy shares (default ``M``; with a
        basis it is needed unless ``basis.T @ shape_mass @ basis == M``).
    classify : bool
        Track the eigenvalues with the skew part of K switched off (:func:`track_circulatory`).
    n_track_steps : int
        Steps of that tracking.
    unstable_tol_1_s : float
        Growth rate above which a mode counts as unstable [1/s] (>= 0).

    Returns
    -------
    ComplexModes
    """
    M = _square("M", M)
    n = M.shape[0]
    C, K = _square("C", C, n), _square("K", K, n)
    tol = check_real("unstable_tol_1_s", unstable_tol_1_s, 0.0)
    lam, phi = _eig_sorted(M, C, K)
    if basis is not None:
        basis = np.asarray(basis, dtype=float)
        if basis.ndim != 2 or basis.shape[1] != n:
            raise ParameterError(f"basis must have shape (n_full, {n}), got {basis.shape}")
        phi = basis @ phi
    mass = M if shape_mass is None else _square("shape_mass", shape_mass, phi.shape[0])
    if mass.shape[0] != phi.shape[0]:
        raise ParameterError(f"shape_mass is needed with a basis of {phi.shape[0]} coordinates")
    names, share = _energy_shares(phi, mass, groups or {}, phi.shape[0])
    s0, partner = track_circulatory(M, C, K, n_track_steps) if classify else (np.full(len(lam), np.nan), None)
    sigma0 = np.real(s0)
    mech = []
    for j, sig in enumerate(lam.real):
        if sig <= tol:
            mech.append("stable")
        elif not classify:
            mech.append("")
        else:
            mech.append("negative damping" if sigma0[j] > tol else "mode coupling")
    absl = np.abs(lam)
    return ComplexModes(
        eigenvalue_1_s=lam, shape=phi, growth_rate_1_s=lam.real.copy(), frequency_hz=lam.imag / (2.0 * np.pi),
        damping_ratio=np.where(absl > 0, -lam.real / np.where(absl > 0, absl, 1.0), 0.0), group_names=names,
        energy_share=share, mechanism=tuple(mech), growth_rate_symmetric_1_s=sigma0,
        partner=np.full(len(lam), -1) if partner is None else partner, unstable_tol_1_s=tol)


def stability_boundary(max_growth, lo, hi, *, rtol=1e-12, max_iter=200):
    """Parameter value where the largest growth rate changes sign, by bisection.

    Parameters
    ----------
    max_growth : callable
        ``p -> largest growth rate [1/s]`` of the system at parameter p.
    lo, hi : float
        Bracket; ``max_growth`` must be <= 0 at one end and > 0 at the other.
    rtol : float
        Relative width of the final bracket.
    max_iter : int

    Returns
    -------
    float
        The boundary (mid-point of the final bracket).

    Raises
    ------
    ParameterError
        If the bracket does not contain a sign change.
    """
    lo, hi = float(lo), float(hi)
    ulo, uhi = max_growth(lo) > 0.0, max_growth(hi) > 0.0
    if ulo == uhi:
        raise ParameterError(f"stability_boundary: [{lo:g}, {hi:g}] does not bracket a change of stability "
                             f"(unstable at both ends: {ulo})")
    for _ in range(int(max_iter)):
        mid = 0.5 * (lo + hi)
        if (max_growth(mid) > 0.0) == ulo:
            lo = mid
        else:
            hi = mid
        if abs(hi - lo) <= rtol * max(abs(lo), abs(hi)):
            break
    return 0.5 * (lo + hi)
