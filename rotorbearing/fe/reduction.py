"""Craig-Bampton reduction of an FE shaft: boundary DOFs at the stations kept, interior in modes.

With the model coordinates split into boundary ``b`` (the DOFs of the bearing, contact segment
and support stations) and interior ``i``,

    q_b = q_b,    q_i = Psi q_b + Phi eta,    Psi = -K_ii^-1 K_ib,

``Psi`` the static constraint modes and ``Phi`` the lowest ``n_modes`` fixed-interface modes
(``K_ii phi = omega^2 M_ii phi``, mass-normalised). The reduced matrices are ``T^T X T`` for
X = M, K, G, C, and the reduced basis is ``B T``. A static load on boundary DOFs is reproduced
exactly (``Psi`` is the interior's static response to the boundary displacements), and the
fixed-interface modes converge the dynamics from below the cut-off frequency.

References
----------
.. [1] R. R. Craig, M. C. C. Bampton, "Coupling of substructures for dynamic analyses",
   AIAA J. 6(7) (1968) 1313-1319.
.. [2] R. R. Craig, A. J. Kurdila, Fundamentals of Structural Dynamics, 2nd ed., Wiley 2006,
   (component-mode synthesis).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg as sla

from rotorbearing._validation import ParameterError, check_int
from rotorbearing.fe.params import DOF_NAMES, dof_index

__all__ = ["boundary_coordinates", "craig_bampton"]


def _dof_sets(positions_m, dofs):
    """One tuple of DOF names per position: ``dofs`` is one tuple of names or one tuple per position."""
    positions = list(positions_m)
    if all(isinstance(d, str) for d in dofs):
        sets = [tuple(dofs)] * len(positions)
    else:
        sets = [tuple(d) for d in dofs]
        if len(sets) != len(positions):
            raise ParameterError(f"dofs has {len(sets)} entries for {len(positions)} positions_m")
    for ds in sets:
        for d in ds:
            dof_index(d)
    return positions, sets


def boundary_coordinates(model, positions_m, dofs=DOF_NAMES):
    """Indices in ``q`` of the DOFs ``dofs`` at the stations ``positions_m`` (fixed DOFs skipped).

    ``dofs``: one tuple of DOF names for every station, or one tuple per station.
    """
    idx = []
    for x, ds in zip(*_dof_sets(positions_m, dofs)):
        node = model.node_at(x)
        for d in ds:
            label = f"{node}.{d}"
            if label in model.labels and model.labels.index(label) not in idx:
                idx.append(model.labels.index(label))
    if not idx:
        raise ParameterError(f"positions_m = {list(positions_m)!r} with dofs {list(dofs)!r} give no boundary DOF")
    return np.array(idx)


def craig_bampton(model, positions_m, n_modes, dofs=DOF_NAMES):
    """Craig-Bampton reduced model keeping ``dofs`` at ``positions_m`` as physical coordinates.

    Parameters
    ----------
    model : FeShaftModel
        Unreduced (``model.reduction == "none"``).
    positions_m : sequence of float
        Boundary stations [m] (nodes of the mesh).
    n_modes : int
        Number of fixed-interface modes kept, [0, number of interior DOFs].
    dofs : sequence of str, or sequence of sequences of str
        DOF names kept at every station (default all six), or one sequence per station (e.g.
        ``("uy", "uz", "rx")`` at the contact segments, ``("ux", "uy", "uz")`` at the support).

    Returns
    -------
    FeShaftModel
        Coordinates: the boundary DOFs (labels ``"<node>.<dof>"``) then ``n_modes`` modal
        coordinates (labels ``"mode<k>"``); ``reduction == "craig-bampton"``.

    Examples
    --------
    >>> from rotorbearing.fe import FeShaftParams, build_fe_shaft
    >>> full = build_fe_shaft(FeShaftParams(n_elements=10))
    >>> craig_bampton(full, [0.0, 5.0], 8).n_coordinates
    20
    """
    if model.reduction != "none":
        raise ParameterError(f"model.reduction = {model.reduction!r}: reduce the unreduced model")
    b = boundary_coordinates(model, positions_m, dofs)
    i = np.setdiff1d(np.arange(model.n_coordinates), b)
    n_modes = check_int("n_modes", n_modes, 0, i.size)
    k, m = model.stiffness, model.mass
    kii = k[np.ix_(i, i)]
    try:
        cho = sla.cho_factor(kii)
    except np.linalg.LinAlgError as exc:
        raise ParameterError("the interior stiffness K_ii is singular: the boundary DOFs must fix every "
                             "rigid-body motion of the interior (keep all six DOFs at one station at least)") from exc
    psi = -sla.cho_solve(cho, k[np.ix_(i, b)])
    if n_modes:
        _, phi = sla.eigh(kii, m[np.ix_(i, i)], subset_by_index=[0, n_modes - 1])
    else:
        phi = np.zeros((i.size, 0))
    t = np.zeros((model.n_coordinates, b.size + n_modes))
    t[b, : b.size] = np.eye(b.size)
    t[np.ix_(i, np.arange(b.size))] = psi
    t[i, b.size:] = phi
    red = {name: t.T @ getattr(model, name) @ t for name in ("mass", "stiffness", "gyroscopic", "damping")}
    red["mass"] = 0.5 * (red["mass"] + red["mass"].T)
    red["stiffness"] = 0.5 * (red["stiffness"] + red["stiffness"].T)
    labels = tuple(model.labels[j] for j in b) + tuple(f"mode{j}" for j in range(n_modes))
    return dataclasses.replace(model, basis=model.basis @ t, labels=labels, reduction="craig-bampton", **red)
