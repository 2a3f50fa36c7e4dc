"""Loads on the shaft: self weight, the bearing load of the load case, and an unbalance.

- gravity (``params.load_case.gravity``) as ``LoadMassProportional`` on every body (-z);
- the extra bearing load ``params.extra_load_n`` (downward, -z), distributed uniformly
  over the stern bearing ``x in [aft_end - length, aft_end]``: every body that overlaps
  this interval gets the share ``F * overlap / length`` applied at the centre of its
  overlap (so resultant and moment of the uniform load are exact);
- the unbalance ``params.load_case.unbalance_kg_m`` (m e) as a rotating force at the aft
  end x = L, ``F = m e (phi'^2 [cos p, sin p] + phi'' [sin p, -cos p])`` in (y, z),
  ``p = phi(t) + unbalance_phase_rad``, where ``phi(t)`` is the imposed drive angle (the
  inertia force of an eccentric point mass; the twist between drive and aft end, about
  1e-4 rad at 200 N m, is neglected in its phase; the point mass itself is not added to
  the mass matrix). It needs the drive's speed profile (handle ``"drive"``).
"""

from __future__ import annotations

import math

import numpy as np

from rotorbearing.multibody.component import Component

__all__ = ["GRAVITY_M_S2", "Loads", "bearing_load_distribution", "applied_load_n", "unbalance_force_yz_n"]

#: Standard gravity [m/s^2], acting along -z.
GRAVITY_M_S2 = 9.81


def bearing_load_distribution(params, system):
    """Split the extra bearing load over the segments under the stern bearing.

    Returns
    -------
    list of (body_index, x_m, force_n)
        For every segment overlapping ``[aft_end - length, aft_end]``: its index,
        the centre of the overlap [m] and its share ``F * overlap / length`` [N]
        (positive downward). The shares sum to ``params.extra_load_n``.
    """
    F = params.extra_load_n
    b1 = params.bearing_aft_end_m
    b0 = b1 - params.stern_bearing.length_m
    l = system.element_length_m
    out = []
    for i in range(system.n_bodies):
        lo, hi = max(i * l, b0), min((i + 1) * l, b1)
        if hi - lo > 1e-12:
            out.append((i, 0.5 * (lo + hi), F * (hi - lo) / (b1 - b0)))
    return out


def unbalance_force_yz_n(unbalance_kg_m, phase_rad, profile, t_s):
    """Inertia force (y, z) [N] of the unbalance ``m e`` [kg m] at time ``t_s`` [s] of the speed
    ``profile`` (a SpeedProfile): ``m e (phi'^2 [cos p, sin p] + phi'' [sin p, -cos p])``,
    ``p = phi(t) + phase_rad`` (module docstring)."""
    w, a, phi = profile.omega(t_s), profile.alpha(t_s), profile.angle(t_s) + phase_rad
    c, s = math.cos(phi), math.sin(phi)
    return unbalance_kg_m * (w * w * c + a * s), unbalance_kg_m * (w * w * s - a * c)


def applied_load_n(params):
    """Static downward load on the shaft [N]: its weight (if gravity is on) plus the extra bearing load."""
    lc = params.load_case
    return (params.shaft.mass_kg * GRAVITY_M_S2 if lc.gravity else 0.0) + params.extra_load_n


class Loads(Component):
    """The load case's loads (see the module docstring). Handle: name -> tuple of load numbers."""

    name = "loads"

    def __init__(self, params):
        self.params = params

    def add(self, mbs, built):
        import exudyn.itemInterface as eii

        from rotorbearing.multibody.shaft import shaft_marker_at

        params, chain = self.params, built.handles["shaft"]
        lc = params.load_case
        loads = {}
        if lc.gravity:
            nums = []
            for b in chain.body_numbers:
                mm = mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=b))
                nums.append(int(mbs.AddLoad(eii.LoadMassProportional(markerNumber=mm,
                                                                     loadVector=[0.0, 0.0, -GRAVITY_M_S2]))))
            loads["gravity"] = tuple(nums)
        if params.extra_load_n > 0.0:
            nums = []
            for _, x, f in bearing_load_distribution(params, chain):
                mm = shaft_marker_at(mbs, chain, x)
                nums.append(int(mbs.AddLoad(eii.LoadForceVector(markerNumber=mm, loadVector=[0.0, 0.0, -f]))))
            loads["extra_load"] = tuple(nums)
        drive = built.handles.get("drive")
        if lc.unbalance_kg_m > 0.0 and drive is not None:
            me, ph, prof = lc.unbalance_kg_m, lc.unbalance_phase_rad, drive.speed

            def _unbalance(mbs_, t, load_vector, _p=prof):
                fy, fz = unbalance_force_yz_n(me, ph, _p, t)
                return [0.0, fy, fz]

            mm = shaft_marker_at(mbs, chain, chain.length_m)
            loads["unbalance"] = (int(mbs.AddLoad(eii.LoadForceVector(markerNumber=mm,
                                                                      loadVectorUserFunction=_unbalance))),)
        return loads

    def static_force_yz_n(self, built):
        return np.array([0.0, -applied_load_n(self.params)])

    def static_summary(self, built):
        return {"applied_load_n": float(applied_load_n(self.params))}
