"""Modes of an :class:`~rotorbearing.fe.model.FeShaftModel`: frequencies, kinds, whirl (numpy/scipy).

- :func:`undamped_modes`: ``K phi = omega^2 M phi`` (no spin, no damping), mass-normalised;
- :func:`mode_kinds`: each mode's kind from its kinetic-energy shares on the mesh DOF groups
  (axial ``ux``; lateral ``uy, uz, ry, rz``; torsion ``rx``);
- :func:`complex_modes`: the first-order eigenproblem of ``M q'' + (C + Omega G) q' + K q = 0``;
- :func:`whirl_frequencies`: backward and forward whirl of the bending pairs at a spin, told
  apart by the orbit sense at the nodes (forward: the orbit turns from +y to +z, as the spin).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla

from rotorbearing._validation import check_int, check_real

__all__ = ["undamped_modes", "mode_kinds", "energy_shares", "complex_modes", "whirl_frequencies",
           "frequencies_by_kind"]

_GROUP_OF_DOF = np.array([0, 1, 1, 2, 1, 1])  # ux axial, uy uz lateral, rx torsion, ry rz lateral
KINDS = ("axial", "bending", "torsion")


def undamped_modes(model):
    """Undamped natural frequencies [Hz] (ascending) and mass-normalised modes (model coordinates)."""
    w2, phi = sla.eigh(model.stiffness, model.mass)
    return np.sqrt(np.clip(w2, 0.0, None)) / (2.0 * math.pi), phi


def energy_shares(model, vectors):
    """Kinetic-energy shares (axial, lateral, torsion) of mode shapes given in model coordinates.

    Parameters
    ----------
    vectors : ndarray, shape (n, n_modes)
        Real or complex mode shapes ``q``.

    Returns
    -------
    ndarray, shape (n_modes, 3)
        Shares summing to 1 per mode.
    """
    u = model.basis @ vectors
    e = np.real(np.conj(u) * (model.mesh_mass @ u))
    group = np.tile(_GROUP_OF_DOF, model.node_x_m.size)
    out = np.stack([e[group == g].sum(axis=0) for g in range(3)], axis=1)
    return out / np.where(out.sum(axis=1, keepdims=True) > 0, out.sum(axis=1, keepdims=True), 1.0)


def mode_kinds(model, freqs_hz, vectors, rigid_tol_hz=0.5):
    """``"rigid"``, ``"axial"``, ``"bending"`` or ``"torsion"`` for each mode (largest energy share)."""
    sh = energy_shares(model, vectors)
    return tuple("rigid" if f < rigid_tol_hz else KINDS[int(np.argmax(s))] for f, s in zip(freqs_hz, sh))


def frequencies_by_kind(model, f_max_hz=None, rigid_tol_hz=0.5, pair_rel_tol=1e-6):
    """Undamped elastic frequencies [Hz] by kind, bending pairs (the two planes) merged.

    Returns
    -------
    dict
        ``{"bending": ndarray, "torsion": ndarray, "axial": ndarray, "n_rigid": int}``; only
        frequencies <= ``f_max_hz`` when given.
    """
    f, phi = undamped_modes(model)
    kinds = mode_kinds(model, f, phi, rigid_tol_hz)
    out = {"n_rigid": sum(k == "rigid" for k in kinds)}
    for kind in KINDS:
        vals = [fi for fi, k in zip(f, kinds) if k == kind and (f_max_hz is None or fi <= f_max_hz)]
        if kind == "bending":
            merged = []
            for v in vals:
                if not merged or v - merged[-1] > pair_rel_tol * v:
                    merged.append(v)
            vals = merged
        out[kind] = np.array(vals)
    return out


def complex_modes(model, speed_rad_s=0.0):
    """Eigenvalues ``s`` [1/s] with Im(s) > 0 (ascending Im) and their mesh mode shapes.

    Solves ``(s^2 M + s (C + Omega G) + K) q = 0`` as the standard eigenproblem of
    ``A = [[0, I], [-M^-1 K, -M^-1 (C + Omega G)]]`` (dense; n up to a few hundred).

    Returns
    -------
    s : ndarray of complex, shape (n_osc,)
    q : ndarray of complex, shape (n, n_osc)
        Mode shapes in model coordinates.
    """
    om = check_real("speed_rad_s", speed_rad_s, -1e5, 1e5)
    n = model.n_coordinates
    minv = np.linalg.inv(model.mass)
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-minv @ model.stiffness, -minv @ (model.damping + om * model.gyroscopic)]])
    s, x = np.linalg.eig(a)
    keep = s.imag > 1e-6
    s, x = s[keep], x[:n, keep]
    order = np.argsort(s.imag)
    return s[order], x[:, order]


def whirl_frequencies(model, speed_rad_s, n_modes=5, rigid_tol_hz=0.5):
    """Backward and forward whirl frequencies [Hz] of the lowest ``n_modes`` bending pairs.

    Parameters
    ----------
    speed_rad_s : float
        Spin Omega [rad/s], (0, 1e5] (about +x; at zero spin the orbit sense is undefined).
    n_modes : int
        Number of bending pairs.

    Returns
    -------
    backward_hz, forward_hz : ndarray, shape (n_modes,)

    Notes
    -----
    Of each lateral mode, the orbit sense ``sum_nodes Im(u_y conj(u_z))`` is positive for
    forward whirl (``u_y = cos wt, u_z = sin wt`` has ``u_z = -i u_y``).
    """
    n_modes = check_int("n_modes", n_modes, 1, 500)
    check_real("speed_rad_s", speed_rad_s, 0.0, 1e5, lo_open=True)  # the orbit sense needs a spin
    s, q = complex_modes(model, speed_rad_s)
    f = s.imag / (2.0 * math.pi)
    sh = energy_shares(model, q)
    u = model.basis @ q
    sense = np.sum(np.imag(u[1::6] * np.conj(u[2::6])), axis=0)
    lateral = (np.argmax(sh, axis=1) == 1) & (f >= rigid_tol_hz)
    fwd = np.sort(f[lateral & (sense > 0)])[:n_modes]
    bwd = np.sort(f[lateral & (sense < 0)])[:n_modes]
    return bwd, fwd
