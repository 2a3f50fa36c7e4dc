"""Loads on the shaft: self weight, the bearing load of the load case, and an unbalance.

- gravity (``params.load_case.gravity``) as ``LoadMassProportional`` on every body (-z);
- the extra bearing load ``params.extra_load_n`` (downward, -z), distributed uniformly
  over the stern bearing ``x in [aft_end - length, aft_end]``: every body that overlaps
  this interval gets the share ``F * overlap / length`` applied at the centre of its
  overlap (so resultant and moment of the uniform load are exact);
- the unbalance :func:`unbalance_kg_m` (m e: ``load_case.unbalance_kg_m``, or the permissible
  residual unbalance of the balance quality grade ``load_case.balance_grade_mm_s``,
  :func:`grade_unbalance_kg_m`) as a rotating force at the aft end x = L, ``F = m e (phi'^2 [cos p, sin p] + phi'' [sin p, -cos p])`` in (y, z),
  ``p = phi(t) + unbalance_phase_rad``, where ``phi(t)`` is the imposed drive angle (the
  inertia force of an eccentric point mass; the twist between drive and aft end, about
  1e-4 rad at 200 N m, is neglected in its phase; the point mass itself is not added to
  the mass matrix). It needs the drive's speed profile (handle ``"drive"``).
"""

from __future__ import annotations

import math

import numpy as np

from rotorbearing.multibody.component import Component

__all__ = ["GRAVITY_M_S2", "Loads", "bearing_load_distribution", "applied_load_n", "grade_unbalance_kg_m",
           "unbalance_force_yz_n", "unbalance_kg_m"]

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


def grade_unbalance_kg_m(grade_mm_s, rotor_mass_kg, service_speed_rpm):
    """Permissible residual unbalance of a balance quality grade (ISO 21940-11) [kg m].

    Parameters
    ----------
    grade_mm_s : float
        Balance quality grade G [mm/s] (>= 0): the product e_per Omega_max.
    rotor_mass_kg : float
        Rotor mass m [kg] (> 0).
    service_speed_rpm : float
        Maximum service speed n_max [rpm] (> 0), at which the grade is stated.

    Returns
    -------
    float
        ``U_per = e_per m``, ``e_per = G / Omega_max`` [kg m] (G converted to m/s,
        ``Omega_max = 2 pi n_max / 60``).

    Notes
    -----
    ISO 21940-11 (formerly ISO 1940-1), definition of the grade: ``G = e_per Omega``, so
    ``U_per = 1000 G m / Omega`` with U in g mm, G in mm/s, m in kg, Omega in rad/s; here all in
    SI. The unbalance of a rotor is a property of the rotor: it is stated once, at the maximum
    service speed, and the same U rotates at every speed the shaft runs at.

    Examples
    --------
    >>> round(grade_unbalance_kg_m(6.3, 1000.0, 60.0 / (2.0 * 3.141592653589793)), 9)  # Omega = 1 rad/s
    6.3
    """
    from rotorbearing._validation import check_real
    from rotorbearing.units import rpm_to_rad_s

    check_real("balance_grade_mm_s", grade_mm_s, 0.0, 4000.0)
    check_real("rotor_mass_kg", rotor_mass_kg, 0.0, 1e9, lo_open=True)
    check_real("balance_speed_rpm", service_speed_rpm, 0.0, 2000.0, lo_open=True)
    return 1e-3 * float(grade_mm_s) / float(rpm_to_rad_s(service_speed_rpm)) * float(rotor_mass_kg)


def unbalance_kg_m(params):
    """The unbalance m e of ``params`` [kg m]: ``load_case.unbalance_kg_m``, or with a balance
    grade (``load_case.balance_grade_mm_s > 0``) :func:`grade_unbalance_kg_m` of the grade, the
    shaft's mass and ``load_case.balance_speed_rpm`` (the two are exclusive, :class:`LoadCase`)."""
    lc = params.load_case
    if lc.balance_grade_mm_s > 0.0:
        return grade_unbalance_kg_m(lc.balance_grade_mm_s, params.shaft.mass_kg, lc.balance_speed_rpm)
    return float(lc.unbalance_kg_m)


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
        me = unbalance_kg_m(params)
        if me > 0.0 and drive is not None:
            ph, prof = lc.unbalance_phase_rad, drive.speed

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
