"""The bearing housing: a rigid mass that carries the bore, on springs and dampers to ground.

Equations of motion of the housing's lateral displacement ``h = (h_y, h_z)`` [m]::

    m_h h'' + C h' + K h = sum_i (F_n,i n_i + g_i t_i)       K = diag(k_y, k_z), C = diag(c_y, c_z)

The right-hand side is what the stern bearing's segments exert on the bore
(:mod:`rotorbearing.kernels.bearing`): each segment's normal force along its contact normal
``n_i`` and, along its sliding direction ``t_i``, the force its stave transmits, ``g_i =
k x_i + c x_i'`` (the stave's spring and damper; held staves pass the friction force
itself). The bore moves with the housing, so the journal's eccentricity and its rate are
relative to it. Gravity on the housing is carried by its mount (a constant offset of a
linear mount: left out).

Left out, with its size: the staves ride on the housing, so in the housing's frame each
stave also feels ``-m_s h'' . t``; with a stave of 0.04 kg per segment and housing
accelerations of at most some 10-100 m/s^2 that is at most a few N against friction forces
of 10^2-10^3 N, and the staves' mass moves with the housing in ``m_h``.

The horizontal acceleration ``h_y''`` (signal ``housing_a_y``) is what the rig's
accelerometers on the bearing housing measured (paper section 2.3, Fig. 2); see
:mod:`rotorbearing.analysis.sensor` and :mod:`rotorbearing.analysis.detection`.

In Exudyn: one ``NodeGenericODE2`` with the two coordinates and one ``ObjectGenericODE2``
with the constant mass, stiffness and damping matrices; the stern-bearing element takes
the node as its last node (:func:`rotorbearing.multibody.bearing_object.add_stern_bearing_at`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing.multibody.component import Component, interp_columns, stored

__all__ = ["HousingSystem", "BearingHousing", "LinearisedHousing", "add_housing", "housing_frf"]


@dataclass(frozen=True)
class HousingSystem:
    """What :func:`add_housing` added (Exudyn item numbers).

    Attributes
    ----------
    node : int
        The housing's NodeGenericODE2 (coordinates y, z [m]).
    object_number : int
        Its ObjectGenericODE2 (mass, stiffness and damping matrices).
    sensors : dict
        ``"q"``, ``"q_t"``, ``"q_tt"`` -> sensor number.

    The mass, stiffness and damping are those of ``params.housing`` (HousingParams).
    """

    node: int
    object_number: int
    sensors: dict


def add_housing(mbs, housing_params):
    """Add the housing node and its mass, mount stiffness and damping (HousingParams) to ``mbs``."""
    import exudyn as exu
    import exudyn.itemInterface as ei

    hp = housing_params
    k, c = hp.stiffness_yz_n_m, hp.damping_yz_n_s_m
    node = mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0, 0.0], initialCoordinates=[0.0, 0.0],
                                          initialCoordinates_t=[0.0, 0.0], numberOfODE2Coordinates=2))
    obj = mbs.AddObject(ei.ObjectGenericODE2(
        nodeNumbers=[node],
        massMatrix=exu.MatrixContainer(np.diag([hp.mass_kg, hp.mass_kg])),
        stiffnessMatrix=exu.MatrixContainer(np.diag(k)),
        dampingMatrix=exu.MatrixContainer(np.diag(c)),
        visualization={"show": False, "color": [-1.0, -1.0, -1.0, -1.0], "triangleMesh": [], "showNodes": False,
                       "graphicsDataUserFunction": 0},
    ))
    OVT = exu.OutputVariableType
    sensors = {key: mbs.AddSensor(ei.SensorNode(nodeNumber=node, outputVariableType=ovt, storeInternal=True,
                                                writeToFile=False))
               for key, ovt in (("q", OVT.Coordinates), ("q_t", OVT.Coordinates_t), ("q_tt", OVT.Coordinates_tt))}
    return HousingSystem(node=int(node), object_number=int(obj), sensors=sensors)


def housing_frf(frequency_hz, housing_params):
    """Closed-form receptance of the housing on its mount, X / F = 1 / (k - m w^2 + i c w) [m/N], (y, z).

    Parameters
    ----------
    frequency_hz : float or array_like
        Forcing frequency [Hz].
    housing_params : HousingParams

    Returns
    -------
    ndarray (..., 2) of complex
    """
    w = 2.0 * np.pi * np.asarray(frequency_hz, dtype=float)[..., None]
    k = np.asarray(housing_params.stiffness_yz_n_m)
    c = np.asarray(housing_params.damping_yz_n_s_m)
    return 1.0 / (k - housing_params.mass_kg * w**2 + 1j * c * w)


#: Units of the housing's signals.
SIGNAL_UNITS = {"housing_y": "m", "housing_z": "m", "housing_v_y": "m/s", "housing_v_z": "m/s",
                "housing_a_y": "m/s^2", "housing_a_z": "m/s^2"}


class BearingHousing(Component):
    """The bearing housing (component): added before the stern bearing, which moves its bore with it.

    Parameters
    ----------
    params : MultibodyParams
        ``params.housing`` (HousingParams) has the mass, mount stiffness and damping.

    Signals: ``housing_y``, ``housing_z`` [m], ``housing_v_y``, ``housing_v_z`` [m/s],
    ``housing_a_y``, ``housing_a_z`` [m/s^2] (Exudyn's accelerations at the solver steps,
    interpolated to the sample times). Static summary: the housing's static deflection.
    """

    name = "housing"

    def __init__(self, params):
        self.params = params

    def add(self, mbs, built):
        return add_housing(mbs, self.params.housing)

    def modal_component(self, supports):
        """In the linear model of the modes (service supports): :class:`LinearisedHousing`."""
        return LinearisedHousing(self.params) if supports.carries_bearings else None

    def static_summary(self, built):
        import exudyn as exu

        node = built.handles[self.name].node
        q = np.asarray(built.mbs.GetNodeOutput(node, exu.OutputVariableType.Coordinates), dtype=float)
        return {"housing_deflection_yz_m": q}

    def signals(self, built, t, keep, ts):
        hs, mbs = built.handles[self.name], built.mbs
        out = {}
        for key, names in (("q", ("housing_y", "housing_z")), ("q_t", ("housing_v_y", "housing_v_z")),
                           ("q_tt", ("housing_a_y", "housing_a_z"))):
            rec = interp_columns(ts, t, stored(mbs, hs.sensors[key], keep)[:, 1:3])
            for j, name in enumerate(names):
                out[name] = (rec[:, j], SIGNAL_UNITS[name])
        return out


@dataclass(frozen=True)
class LinearHousingSystem:
    """What :class:`LinearisedHousing` added: its point node, mass point and position marker."""

    node: int
    body: int
    marker: int


class LinearisedHousing(Component):
    """The housing in the linear model of the modes: a point mass on its mount springs and dampers.

    The same mass, stiffness and damping as :class:`BearingHousing`, as an Exudyn point mass at
    the stern bearing's mid-length (axial coordinate held) on an
    ``ObjectConnectorCartesianSpringDamper`` to ground, so that the stern bearing's linear springs
    (:class:`~rotorbearing.multibody.linear_bearing.LinearisedBearing`) can go from the shaft to it
    (a ``NodeGenericODE2`` has no position marker). Its coordinates count as lateral in the modes.
    """

    name = "housing"

    def __init__(self, params):
        self.params = params

    def add(self, mbs, built):
        import exudyn.itemInterface as eii

        from rotorbearing.multibody.shaft import ground_marker

        hp, x = self.params.housing, float(self.params.bearing_centre_m)
        node = int(mbs.AddNode(eii.NodePoint(referenceCoordinates=[x, 0.0, 0.0])))
        body = int(mbs.AddObject(eii.ObjectMassPoint(mass=hp.mass_kg, nodeNumber=node)))
        gnode = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[x, 0.0, 0.0]))
        mg = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
        mx = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
        mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[mg, mx]))
        marker = int(mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=node)))
        (ky, kz), (cy, cz) = hp.stiffness_yz_n_m, hp.damping_yz_n_s_m
        mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
            markerNumbers=[ground_marker(mbs, built.handles["shaft"].ground_object, x), marker],
            stiffness=[0.0, ky, kz], damping=[0.0, cy, cz]))
        return LinearHousingSystem(node=node, body=body, marker=marker)

    def coordinate_groups(self, built):
        return ((built.handles[self.name].node, (0, 1, 1)),)
