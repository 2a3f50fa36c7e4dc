"""The shaft with its supports, drive and loads, without the bearing (shaft-only studies and tests).

The modes and the Campbell diagram do not use it: they are built from the model's component
list (:func:`rotorbearing.multibody.modes.linear_components`), so that every instance
(bearings, a tuned mass damper) is in them.

:func:`add_shaft_system` adds the components of :mod:`rotorbearing.multibody.shaft`,
:mod:`~rotorbearing.multibody.supports`, :mod:`~rotorbearing.multibody.drive_train` and
:mod:`~rotorbearing.multibody.loads` to a system. It lives here, above those modules, so that
each of them can use the shaft's markers and profiles without a circle back to the shaft.
"""

from __future__ import annotations

import dataclasses

from rotorbearing.multibody.loads import Loads
from rotorbearing.multibody.registry import drive_component, shaft_component, supports_component

__all__ = ["add_shaft_system"]


class _Handles:
    """The ``built`` argument of the components when they are added outside build_multibody."""

    def __init__(self):
        self.handles = {}


def add_shaft_system(mbs, params, *, supports=None, speed_profile=None, drive=True, n_elements=None, loads=True):
    """Add the flexible shaft with its supports, loads and drive to ``mbs`` (shaft-only studies).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        System to add to (not assembled here).
    params : MultibodyParams
    supports : {"service", "pinned-pinned", "free-free"} or None
        Support set (:mod:`rotorbearing.multibody.supports`); None:
        ``params.forward_support.arrangement``.
    speed_profile : SpeedProfile or None
        Imposed drive speed; None: ``speed_profile(params.operating)``.
    drive : bool
        Add the drive of ``params.drive.model`` (False: the shaft is torsionally free and
        starts at rest; modal analysis).
    n_elements : int or None
        Number of segments; None: ``params.shaft.n_elements``.
    loads : bool
        Add gravity, extra load and unbalance as given by ``params.load_case``.

    Returns
    -------
    ShaftSystem
        The chain's handle with the supports' and the drive's handles merged in.
    """
    sup = supports_component(params, supports)
    drv = drive_component(params, speed_profile) if drive else None
    shaft = shaft_component(params, n_elements=n_elements, omega0_rad_s=float(drv.speed.omega(0.0)) if drv else 0.0)
    fixed = (sup, drv, Loads(params) if loads else None)
    if hasattr(shaft, "fixed_parts"):  # a shaft without rigid bodies (the FE shaft) brings its own
        fixed = shaft.fixed_parts(fixed)
    parts = [shaft, *(c for c in fixed if c is not None)]
    ctx = _Handles()
    for c in parts:
        ctx.handles[c.name] = c.add(mbs, ctx)
    h = ctx.handles
    sensors = {**h["shaft"].sensors, **h["supports"].sensors}
    fields = {"supports": h["supports"].arrangement, "support_objects": h["supports"].objects,
              "loads": h.get("loads", {})}
    if drv is not None:
        d = h["drive"]
        sensors.update(d.sensors)
        fields.update(drive_object=d.drive_object, coupling_object=d.coupling_object, hub_node=d.hub_node,
                      speed=d.speed)
    return dataclasses.replace(h["shaft"], sensors=sensors, **fields)
