"""The finite-element shaft's coordinates as the multibody model uses them (pure numpy, no Exudyn).

:func:`fe_shaft_layout` builds the FE shaft of :mod:`rotorbearing.fe` for a
:class:`~rotorbearing.multibody.params.MultibodyParams` (its shaft, support set, stern-bearing
stations and loads), optionally reduced by Craig-Bampton, and orders its coordinates into the
groups that become Exudyn nodes (:mod:`rotorbearing.multibody.fe_shaft`):

1. one group of six per contact-segment centre, ``ux, uy, uz, rx, ry, rz`` of that station (the
   bearing kernels read the journal centre ``uy, uz`` and the spin angle ``rx`` there, with the
   layout of a rigid-body node, :class:`~rotorbearing.multibody.fe_parts.FeStationKernel`);
2. the *signal stations*: ``ux, uy, uz, rx`` at x = 0 (the drive imposes ``rx``), ``ux, uy, uz`` at
   the forward support, ``uy, uz`` at the bearing's mid-length and ``uy, uz, rx`` at x = L (the
   unbalance, the aft spin rate), each unless a support fixes it or an earlier group has it;
3. the rest: the other mesh DOFs (full mesh) or the fixed-interface modal coordinates (CB).

With Craig-Bampton the boundary is groups 1 and 2, so every coordinate another component
reads is a physical one.

Matrices: ``M``, ``K`` of the Timoshenko mesh with the support springs of the arrangement,
``C = beta K_struct + C_supports`` (``beta = shaft.damping_s``, the chain's stiffness-proportional
damping, on the structural stiffness only) and ``G`` (per rad/s of spin). Loads: self weight as a
consistent line load and the extra bearing load as a uniform line load over the bearing length
(the chain spreads it over its segments the same way, :func:`~rotorbearing.multibody.loads.bearing_load_distribution`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.fe import FeShaftParams, PointSupport, build_fe_shaft, pinned_pinned
from rotorbearing.fe.reduction import boundary_coordinates, craig_bampton
from rotorbearing.multibody.loads import GRAVITY_M_S2

__all__ = ["FeLayout", "fe_shaft_layout", "fe_supports", "SEGMENT_DOFS"]

#: DOFs of a segment station, in the kernels' node layout (translation, spin, bending rotations).
SEGMENT_DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")


def fe_supports(params, arrangement):
    """The support set ``arrangement`` of ``params`` as PointSupports of the FE mesh.

    ``"service"``: the forward support's spring-damper (axial ``axial_stiffness_n_m`` damped with
    ``shaft.damping_s`` times it, lateral ``stiffness_n_m``, ``damping_n_s_m``), the connector of
    :class:`~rotorbearing.multibody.supports.ServiceSupports`; ``"pinned-pinned"``: ux, uy, uz fixed
    at x = 0, uy, uz at x = L (the spherical joints of the chain); ``"free-free"``: none.
    """
    if arrangement == "pinned-pinned":
        return pinned_pinned(params.shaft.length_m)
    if arrangement == "free-free":
        return ()
    if arrangement != "service":
        raise ParameterError(f"forward_support.arrangement = {arrangement!r} is not one of "
                             "['service', 'pinned-pinned', 'free-free']")
    fs, beta = params.forward_support, params.shaft.damping_s
    k_ax = fs.axial_stiffness_n_m
    return (PointSupport(fs.position_m, stiffness=(k_ax, fs.stiffness_n_m, fs.stiffness_n_m, 0.0, 0.0, 0.0),
                         damping=(beta * k_ax, fs.damping_n_s_m, fs.damping_n_s_m, 0.0, 0.0, 0.0), name="forward"),)


@dataclass(frozen=True)
class FeLayout:
    """The FE shaft in the multibody model's coordinate order (module docstring).

    Attributes
    ----------
    model : FeShaftModel
        Full or reduced model (its coordinates in the model's own order).
    order : ndarray of int
        ``q_exudyn = q_model[order]``.
    group_sizes : tuple of int
        Coordinates per Exudyn node: six per segment station, then the signal stations, then the rest.
    mass, stiffness, damping, gyroscopic : ndarray
        The matrices in Exudyn order (damping without the gyroscopic term).
    load_n : ndarray
        Generalised load vector in Exudyn order (self weight and extra load) [N, N m].
    mesh_load_n : ndarray
        The same load on the mesh DOFs [N, N m] (support reactions).
    segment_x_m : tuple of float
        Segment centres [m] (the first groups, in this order).
    labels : tuple of str
        Model labels in Exudyn order (``"<node>.<dof>"`` or ``"mode<k>"``).
    """

    model: object
    order: np.ndarray
    group_sizes: tuple
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gyroscopic: np.ndarray
    load_n: np.ndarray
    mesh_load_n: np.ndarray
    segment_x_m: tuple
    labels: tuple

    @property
    def n_coordinates(self) -> int:
        return int(self.order.size)

    def index(self, position_m, dof):
        """Index in the Exudyn coordinate vector of ``dof`` at the station ``position_m`` [m]."""
        label = f"{self.model.node_at(position_m)}.{dof}"
        if label not in self.labels:
            raise ParameterError(f"dof {dof!r} at {position_m:g} m is not a coordinate of the FE shaft "
                                 "(fixed by a support, or not a station of the layout)")
        return self.labels.index(label)

    def mesh_displacement(self, q):
        """Mesh DOFs ``u = B q_model`` [m, rad] of Exudyn-ordered coordinates ``q`` (..., n)."""
        qm = np.empty_like(np.asarray(q, dtype=float))
        qm[..., self.order] = q
        return qm @ self.model.basis.T


def _signal_stations(params, length_m):
    return ((0.0, ("ux", "uy", "uz", "rx")), (params.forward_support.position_m, ("ux", "uy", "uz")),
            (params.bearing_centre_m, ("uy", "uz")), (length_m, ("uy", "uz", "rx")))


def _mesh_load(model, params):
    lc, sh = params.load_case, params.shaft
    f = model.line_load(q_z_n_m=-sh.density_kg_m3 * sh.area_m2 * GRAVITY_M_S2) if lc.gravity else \
        np.zeros(6 * model.node_x_m.size)
    if params.extra_load_n > 0.0:
        b1 = params.bearing_aft_end_m
        b0 = b1 - params.stern_bearing.length_m
        f = f + model.line_load(q_z_n_m=-params.extra_load_n / (b1 - b0), x0_m=b0, x1_m=b1)
    return f


def fe_shaft_layout(params, arrangement=None, *, n_elements=None, n_modes=None) -> FeLayout:
    """The FE shaft of ``params`` in Exudyn order (module docstring).

    Parameters
    ----------
    params : MultibodyParams
    arrangement : {"service", "pinned-pinned", "free-free"} or None
        Support set; None: ``params.forward_support.arrangement``.
    n_elements : int or None
        Target number of elements; None: ``params.shaft.fe_n_elements``.
    n_modes : int or None
        Craig-Bampton fixed-interface modes (0: full mesh); None: ``params.shaft.fe_modes``.

    Returns
    -------
    FeLayout
    """
    sh = params.shaft
    arrangement = params.forward_support.arrangement if arrangement is None else arrangement
    n_el = sh.fe_n_elements if n_elements is None else int(n_elements)
    n_modes = sh.fe_modes if n_modes is None else int(n_modes)
    seg = tuple(float(x) for x in params.segment_centres_m())
    b1 = params.bearing_aft_end_m
    stations = (*seg, params.forward_support.position_m, params.bearing_centre_m, b1 - params.stern_bearing.length_m, b1)
    p = FeShaftParams.from_shaft(sh, n_elements=n_el, station_positions_m=stations)
    model = build_fe_shaft(p, fe_supports(params, arrangement))
    # structural stiffness-proportional damping on top of the support dampers
    k_struct = model.basis.T @ model.mesh_stiffness @ model.basis
    model = dataclasses.replace(model, damping=model.damping + sh.damping_s * k_struct)
    groups = []
    for x in seg:
        idx = boundary_coordinates(model, [x], SEGMENT_DOFS)
        if idx.size != 6:
            raise ParameterError(f"contact segment at {x:g} m: a support fixes one of its DOFs; the bearing "
                                 "needs all six as coordinates")
        groups.append(idx)
    taken = set(np.concatenate(groups).tolist())
    extra = []
    for x, dofs in _signal_stations(params, sh.length_m):
        node = model.node_at(x)
        for d in dofs:
            label = f"{node}.{d}"
            if label in model.labels and model.labels.index(label) not in taken:
                extra.append(model.labels.index(label))
                taken.add(extra[-1])
    groups.append(np.array(extra, dtype=int))
    boundary_labels = [model.labels[i] for g in groups for i in g]
    if n_modes > 0:
        model = craig_bampton(model, [x for x in seg] + [x for x, _ in _signal_stations(params, sh.length_m)],
                              n_modes, [SEGMENT_DOFS] * len(seg) + [d for _, d in _signal_stations(params, sh.length_m)])
        # CB puts its boundary first in its own order: find ours by label
    head = np.array([model.labels.index(lab) for lab in boundary_labels], dtype=int)
    rest = np.setdiff1d(np.arange(model.n_coordinates), head)
    order = np.concatenate([head, rest])
    sizes = tuple([6] * len(seg) + [len(extra)] + ([rest.size] if rest.size else []))
    sub = np.ix_(order, order)
    f_mesh = _mesh_load(model, params)
    return FeLayout(model=model, order=order, group_sizes=sizes, mass=model.mass[sub], stiffness=model.stiffness[sub],
                    damping=model.damping[sub], gyroscopic=model.gyroscopic[sub],
                    load_n=(model.basis.T @ f_mesh)[order], mesh_load_n=f_mesh, segment_x_m=seg,
                    labels=tuple(model.labels[i] for i in order))
