"""The stern bearing as linear springs: the same DOF as the contact model, no clearance, no friction.

``stern_bearing.model = "linear"``: one isotropic lateral spring-damper to ground
(``ObjectConnectorCartesianSpringDamper``, Exudyn's built-in element) at every segment
centre, with the segment liner stiffness ``liner_stiffness_n_m2 * segment_length`` and the
contact damping ``contact_damping_ratio_s * k``. It is the speed lower bound of the contact
model (no user function, no staves) and runs through the same
:func:`~rotorbearing.multibody.simulate.simulate_multibody`.

Signals: ``normal_force`` (n, n_seg), the radial spring force of each segment [N], and
``normal_force_total``.
"""

from __future__ import annotations

import numpy as np

from rotorbearing._validation import check_real
from rotorbearing.multibody.component import Component, interp_columns, journal_displacement_check, stored

__all__ = ["LinearBearing", "LinearisedBearing", "add_linear_bearing"]


def add_linear_bearing(mbs, system, x_positions_m, stiffness_n_m, damping_n_s_m=0.0, base_marker=None):
    """Add linear isotropic lateral spring-dampers to ground at the given axial positions.

    Parameters
    ----------
    mbs : exudyn.MainSystem
    system : ShaftSystem
    x_positions_m : sequence of float
        Axial positions [m] on the shaft.
    stiffness_n_m : float or sequence of float
        Lateral stiffness (y and z) of each spring [N/m]; a scalar applies to all.
    damping_n_s_m : float or sequence of float
        Lateral damping of each spring [N s/m].
    base_marker : int or None
        Position marker the springs go to (the bearing housing's in the linear model); None:
        ground, at each spring's axial position.

    Returns
    -------
    tuple of int
        The ObjectConnectorCartesianSpringDamper numbers (no axial stiffness).
    """
    import exudyn.itemInterface as eii

    from rotorbearing.multibody.shaft import ground_marker, shaft_marker_at

    xs = [float(x) for x in np.atleast_1d(np.asarray(x_positions_m, dtype=float))]
    k = np.broadcast_to(np.asarray(stiffness_n_m, dtype=float), (len(xs),))
    c = np.broadcast_to(np.asarray(damping_n_s_m, dtype=float), (len(xs),))
    out = []
    for x, ki, ci in zip(xs, k, c):
        check_real("stiffness_n_m", ki, 0.0, 1e14)
        check_real("damping_n_s_m", ci, 0.0, 1e12)
        mg = ground_marker(mbs, system.ground_object, x) if base_marker is None else int(base_marker)
        ms = shaft_marker_at(mbs, system, x)
        out.append(int(mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
            markerNumbers=[mg, ms], stiffness=[0.0, float(ki), float(ki)], damping=[0.0, float(ci), float(ci)]))))
    return tuple(out)


class LinearBearing(Component):
    """Linear springs at the segment centres (see the module docstring). Handle: dict with
    ``objects`` (connector numbers), ``sensors`` (their Force sensors), ``stiffness_n_m``."""

    name = "stern_bearing"

    def __init__(self, params):
        self.params = params

    def add(self, mbs, built):
        import exudyn as exu
        import exudyn.itemInterface as eii

        p = self.params
        k = p.segment_stiffness_n_m
        c = p.stern_bearing.contact_damping_ratio_s * k
        objs = add_linear_bearing(mbs, built.handles["shaft"], p.segment_centres_m(), k, c)
        sensors = tuple(int(mbs.AddSensor(eii.SensorObject(objectNumber=o, outputVariableType=exu.OutputVariableType.Force,
                                                           storeInternal=True, writeToFile=False))) for o in objs)
        return {"objects": objs, "sensors": sensors, "stiffness_n_m": k}

    def _forces_now(self, built):
        import exudyn as exu

        h = built.handles[self.name]
        return np.array([np.asarray(built.mbs.GetObjectOutput(o, exu.OutputVariableType.Force), dtype=float)[1:3]
                         for o in h["objects"]])

    def static_force_yz_n(self, built):
        return -self._forces_now(built).sum(axis=0)

    def static_summary(self, built):
        f = self._forces_now(built)
        fn = np.hypot(f[:, 0], f[:, 1])
        return {"force_n": float(fn.sum()), "force_yz_n": -f.sum(axis=0),
                "segment_forces_n": fn, "segment_x_m": np.asarray(self.params.segment_centres_m())}

    def divergence_check(self, built, factor):
        """As the contact bearing's: the shaft's aft node beyond ``factor`` clearances."""
        node = built.handles["shaft"].node_numbers[-1]
        return journal_displacement_check(node, factor * self.params.stern_bearing.clearance_m, factor)

    def modal_component(self, supports):
        return LinearisedBearing(self.params, self.name) if supports.carries_bearings else None

    def signals(self, built, t, keep, ts):
        h = built.handles[self.name]
        f = np.stack([stored(built.mbs, s, keep)[:, 2:4] for s in h["sensors"]], axis=1)
        fn = interp_columns(ts, t, np.hypot(f[..., 0], f[..., 1]))
        return {"normal_force": (fn, "N"), "normal_force_total": (fn.sum(axis=-1), "N")}


class LinearisedBearing(Component):
    """A bearing in the linear model of the modes: an undamped isotropic spring at every segment centre.

    Parameters
    ----------
    params : MultibodyParams
        The bearing's parameters (its view, :meth:`~rotorbearing.multibody.params.MultibodyParams.bearing_view`).
    name : str
        The bearing's instance name.
    segment_stiffness_n_m : sequence of float or None
        Per-segment stiffness [N/m]; None: ``liner_stiffness_n_m2 * segment_length`` (all in contact).
    """

    def __init__(self, params, name="stern_bearing", segment_stiffness_n_m=None):
        self.params, self.name = params, name
        k = segment_stiffness_n_m
        self.stiffness_n_m = [params.segment_stiffness_n_m] * params.stern_bearing.n_segments if k is None else list(k)

    def add(self, mbs, built):
        housing = built.handles.get("housing") if self.name == "stern_bearing" else None
        base = getattr(housing, "marker", None)  # the linearised housing carries the bore
        return add_linear_bearing(mbs, built.handles["shaft"], self.params.segment_centres_m(), self.stiffness_n_m, 0.0,
                                  base_marker=base)
