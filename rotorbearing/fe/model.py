"""Assembled finite-element shaft: constant M, K, G (and C) with supports, stations and damping.

:func:`assemble` adds the element matrices of :mod:`rotorbearing.fe.elements` into the global
matrices of the mesh (6 DOF per node, node-major: node ``i``'s DOF ``d`` is ``6 i + d``, see
:mod:`rotorbearing.fe.params`). :func:`build_fe_shaft` applies the supports (fixed DOFs are
eliminated, springs and dampers added) and returns an :class:`FeShaftModel`,

    M q'' + (C + Omega G) q' + K q = B^T f,        u = B q,

with ``u`` the 6 n_nodes mesh DOFs, ``q`` the model coordinates and ``B`` its :attr:`basis`
(a selection of the free DOFs; after :func:`rotorbearing.fe.reduction.craig_bampton` the
boundary DOFs followed by fixed-interface modal coordinates). The gyroscopic matrix is per
rad/s of spin. Damping (:class:`RayleighDamping`, :class:`ModalDamping`) is added with
:func:`with_damping`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.fe.elements import SectionProperties, element_line_load, element_matrices
from rotorbearing.fe.params import DOF_NAMES, PointSupport, dof_index

__all__ = ["FeShaftModel", "assemble", "node_index", "build_fe_shaft", "RayleighDamping", "ModalDamping",
           "with_damping"]


def assemble(params):
    """Global mass, stiffness and gyroscopic matrices of the free mesh.

    Parameters
    ----------
    params : FeShaftParams

    Returns
    -------
    x_m : ndarray, shape (n_nodes,)
        Node positions [m].
    m, k, g : ndarray, shape (6 n_nodes, 6 n_nodes)
        Mass, stiffness and gyroscopic (per rad/s) matrices, node-major DOF order.
    """
    x = params.node_positions_m()
    nd = 6 * len(x)
    m, k, g = np.zeros((nd, nd)), np.zeros((nd, nd)), np.zeros((nd, nd))
    sec = SectionProperties.from_params(params)
    cache = {}
    for e, le in enumerate(np.diff(x)):
        key = round(float(le), 12)
        if key not in cache:
            cache[key] = element_matrices(sec, float(le))
        me, ke, ge = cache[key]
        sl = slice(6 * e, 6 * e + 12)
        m[sl, sl] += me
        k[sl, sl] += ke
        g[sl, sl] += ge
    return x, m, k, g


def node_index(node_x_m, length_m, position_m, tol_m=None):
    """Index of the node at axial position ``position_m`` [m] (a station of the mesh).

    Raises ParameterError when no node lies within ``tol_m`` (default 1e-9 L), naming the
    nearest node: put the position into ``FeShaftParams.station_positions_m``.
    """
    x = check_real("position_m", position_m, 0.0, length_m)
    tol = 1e-9 * length_m if tol_m is None else float(tol_m)
    i = int(np.argmin(np.abs(node_x_m - x)))
    if abs(node_x_m[i] - x) > tol:
        raise ParameterError(f"position_m = {x:g} is not a node (nearest node {i} at {node_x_m[i]:g} m); "
                             "add it to station_positions_m")
    return i


@dataclass(frozen=True, eq=False)
class FeShaftModel:
    """Constant matrices of a supported FE shaft in model coordinates ``q`` (see the module docstring).

    Attributes
    ----------
    params : FeShaftParams
    supports : tuple of PointSupport
    node_x_m : ndarray, shape (n_nodes,)
        Node positions [m].
    mass, stiffness, gyroscopic, damping : ndarray, shape (n, n)
        M, K, G (per rad/s of spin) and C in model coordinates.
    basis : ndarray, shape (6 n_nodes, n)
        Mesh DOFs ``u = basis @ q``.
    mesh_mass, mesh_stiffness : ndarray, shape (6 n_nodes, 6 n_nodes)
        Mass and stiffness of the free mesh, without supports (energy shares of mode shapes,
        support reactions).
    labels : tuple of str
        One per coordinate: ``"<node>.<dof>"`` for a mesh DOF, ``"mode<k>"`` for a modal one.
    reduction : str
        ``"none"`` or ``"craig-bampton"``.
    """

    params: object
    supports: tuple
    node_x_m: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray
    damping: np.ndarray
    basis: np.ndarray
    mesh_mass: np.ndarray
    mesh_stiffness: np.ndarray
    labels: tuple
    reduction: str = "none"

    @property
    def n_coordinates(self) -> int:
        """Number of model coordinates n."""
        return self.mass.shape[0]

    def node_at(self, position_m, tol_m=None):
        """Index of the node at axial position ``position_m`` [m] (see :func:`node_index`)."""
        return node_index(self.node_x_m, self.params.length_m, position_m, tol_m)

    def mesh_dof(self, position_m, dof):
        """Mesh DOF index ``6 node + d`` of DOF name ``dof`` at the station ``position_m``."""
        return 6 * self.node_at(position_m) + dof_index(dof)

    def coordinate(self, position_m, dof):
        """Index in ``q`` of a mesh DOF kept as a coordinate (a free DOF, or a boundary DOF after CB)."""
        label = f"{self.node_at(position_m)}.{dof}"
        if dof not in DOF_NAMES or label not in self.labels:
            raise ParameterError(f"dof {dof!r} at {position_m:g} m is not a coordinate of this model "
                                 "(fixed by a support, or not a boundary DOF of the reduction)")
        return self.labels.index(label)

    def static_deflection(self, load_n):
        """Static mesh displacements ``u = B K^-1 B^T f`` [m, rad] under mesh loads ``f`` [N, N m]."""
        f = np.asarray(load_n, dtype=float)
        if f.shape != (self.basis.shape[0],):
            raise ParameterError(f"load_n must have {self.basis.shape[0]} entries (6 per node), got {f.shape}")
        try:
            return self.basis @ np.linalg.solve(self.stiffness, self.basis.T @ f)
        except np.linalg.LinAlgError as exc:
            raise ParameterError("the stiffness matrix is singular: the supports leave a rigid-body motion "
                                 "(e.g. torsion of pinned-pinned ends); add a support") from exc

    def line_load(self, q_y_n_m=0.0, q_z_n_m=0.0, x0_m=0.0, x1_m=None):
        """Mesh load vector [N, N m] of uniform line loads q_y, q_z [N/m] on [x0, x1] (nodes; default the
        whole shaft), consistent (:func:`~rotorbearing.fe.elements.element_line_load`)."""
        i0 = self.node_at(x0_m)
        i1 = self.node_at(self.params.length_m if x1_m is None else x1_m)
        if i1 <= i0:
            raise ParameterError(f"line load from x0_m = {x0_m:g} to x1_m = {x1_m:g}: x1 must lie beyond x0")
        sec = SectionProperties.from_params(self.params)
        f = np.zeros(6 * self.node_x_m.size)
        for e in range(i0, i1):
            f[6 * e: 6 * e + 12] += element_line_load(sec, self.node_x_m[e + 1] - self.node_x_m[e], q_y_n_m, q_z_n_m)
        return f

    def support_reactions(self, u, load_n):
        """Force/moment of each support on the shaft [N, N m] at static mesh displacements ``u``.

        Fixed DOFs: ``K_mesh u - f`` there (the force that holds them); springs: ``-k u``. Returns an
        array of shape (n_supports, 6) in DOF order; a support's share of a DOF fixed by two supports
        at one node is all given to the first.
        """
        r_fixed = self.mesh_stiffness @ u - np.asarray(load_n, dtype=float)
        out = np.zeros((len(self.supports), 6))
        taken = set()
        for j, s in enumerate(self.supports):
            i = 6 * self.node_at(s.position_m) + np.arange(6)
            out[j] -= np.asarray(s.stiffness) * u[i]
            for d in s.fixed:
                g = i[dof_index(d)]
                if g not in taken:
                    out[j, dof_index(d)] += r_fixed[g]
                    taken.add(g)
        return out


def build_fe_shaft(params, supports=()):
    """Assemble the FE shaft of ``params`` with ``supports`` (no structural damping).

    Parameters
    ----------
    params : FeShaftParams
    supports : sequence of PointSupport
        Each at a node (its position in ``params.station_positions_m`` or an end); ``()``:
        free-free. :func:`rotorbearing.fe.params.pinned_pinned` gives the chain's pinned ends.

    Returns
    -------
    FeShaftModel
        ``damping`` holds the support dampers only; add structural damping with :func:`with_damping`.

    Examples
    --------
    >>> from rotorbearing.fe.params import FeShaftParams, pinned_pinned
    >>> m = build_fe_shaft(FeShaftParams(n_elements=10), pinned_pinned(5.0))
    >>> m.n_coordinates  # 66 mesh DOFs minus 5 fixed
    61
    """
    x, m, k, g = assemble(params)
    k_mesh = k.copy()
    nd = m.shape[0]
    c = np.zeros((nd, nd))
    fixed = set()
    for s in supports:
        if not isinstance(s, PointSupport):
            raise ParameterError(f"supports must be PointSupport instances, got {type(s).__name__}")
        node = node_index(x, params.length_m, s.position_m)
        for d in s.fixed:
            fixed.add(6 * node + dof_index(d))
        i = 6 * node + np.arange(6)
        k[i, i] += np.asarray(s.stiffness)
        c[i, i] += np.asarray(s.damping)
    free = np.array([i for i in range(nd) if i not in fixed])
    basis = np.eye(nd)[:, free]
    labels = tuple(f"{i // 6}.{DOF_NAMES[i % 6]}" for i in free)
    sub = np.ix_(free, free)
    return FeShaftModel(params, tuple(supports), x, m[sub], k[sub], g[sub], c[sub], basis, m, k_mesh, labels)


@dataclass(frozen=True)
class RayleighDamping:
    """Proportional damping ``C = alpha M + beta K`` (K with the support springs).

    Parameters
    ----------
    mass_coefficient_1_s : float
        alpha [1/s], [0, 1e4].
    stiffness_coefficient_s : float
        beta [s], [0, 1]; 1e-5 s is the rigid chain's ``shaft.damping_s``.
    """

    mass_coefficient_1_s: float = 0.0
    stiffness_coefficient_s: float = 0.0

    def __post_init__(self):
        check_real("damping.mass_coefficient_1_s", self.mass_coefficient_1_s, 0.0, 1e4)
        check_real("damping.stiffness_coefficient_s", self.stiffness_coefficient_s, 0.0, 1.0)

    def matrix(self, model):
        """C [N s/m] in the model's coordinates."""
        return self.mass_coefficient_1_s * model.mass + self.stiffness_coefficient_s * model.stiffness


@dataclass(frozen=True)
class ModalDamping:
    """The same damping ratio in every undamped mode: ``C = M Phi diag(2 zeta omega) Phi^T M``.

    Parameters
    ----------
    ratio : float
        zeta [-], [0, 1] (rigid-body modes, omega = 0, stay undamped).
    """

    ratio: float = 0.0

    def __post_init__(self):
        check_real("damping.ratio", self.ratio, 0.0, 1.0)

    def matrix(self, model):
        """C [N s/m] in the model's coordinates (Phi mass-normalised, ``Phi^T M Phi = I``)."""
        w2, phi = sla.eigh(model.stiffness, model.mass)
        mp = model.mass @ phi
        return mp @ np.diag(2.0 * self.ratio * np.sqrt(np.clip(w2, 0.0, None))) @ mp.T


def with_damping(model, damping):
    """``model`` with structural ``damping`` (:class:`RayleighDamping` or :class:`ModalDamping`) added to C."""
    if not isinstance(damping, (RayleighDamping, ModalDamping)):
        raise ParameterError(f"damping must be RayleighDamping or ModalDamping, got {type(damping).__name__}")
    return dataclasses.replace(model, damping=model.damping + damping.matrix(model))
