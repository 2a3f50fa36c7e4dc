"""Misalignment of the stern bearing from the shaft's static sag and an alignment tolerance.

The bore's offset and inclination are fields of the bearing
(:class:`~rotorbearing.multibody.params.SternBearingParams` ``bore_offset_y_m``, ``bore_offset_z_m``,
``bore_slope_y``, ``bore_slope_z``: the bore centre at a segment is ``offset + slope (x - x_mid)``,
:func:`rotorbearing.multibody.bearing_build.bore_centres_m`). What they should be follows from the
shaft line: under its weight and the bearing load the shaft, carried by the forward support and
the stern bearing, crosses the bearing inclined by its sag slope. A straight bore (the model's
default, slopes 0) then meets the journal at that slope: a relative misalignment equal to the sag
slope, with the load pressed to one end of the bearing. Shipyards slope-bore the aft stern-tube
bearing to the shaft's static slope when it exceeds the alignment criterion.

- :func:`shaft_slope_in_bearing` measures the shaft's inclination relative to the bore (and its
  mean height in it) from the model's own static solution (friction off, at rest).
- :func:`misaligned_bore` gives the bore inclination for a chosen relative misalignment (the
  journal's static slope in the bore): 0 is the slope-bored (aligned) bearing, ``theta_s`` that
  of the straight bore.
- :data:`SLOPE_TOLERANCE_RAD`: 0.3 mrad, the relative slope between shaft and aft stern-tube
  bearing that classification societies' shaft-alignment rules accept (e.g. ABS, Guidance Notes on
  Propulsion Shafting Alignment: 3e-4 rad; quoted from memory, no copy at hand).
- :data:`OFFSET_TOLERANCE_M`: 0.1 mm, by reasoning, not from a standard: a bore offset of the stern
  bearing from the line of the forward support only tilts a shaft on two supports (statically
  determinate: the reactions do not change) by offset / span, 0.1 mm / 4.4 m = 2.3e-5 rad, under a
  tenth of the slope tolerance; 0.1 mm is 40 % of the radial clearance, the order of a bore's
  positioning tolerance. The sensitivity (docs/rig_protocol.md) confirms that it is secondary.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rotorbearing._validation import check_real

__all__ = ["SLOPE_TOLERANCE_RAD", "OFFSET_TOLERANCE_M", "shaft_slope_in_bearing", "misaligned_bore"]

#: Accepted relative slope between shaft and aft stern-tube bearing [rad] (module docstring).
SLOPE_TOLERANCE_RAD = 3e-4

#: Bore offset tolerance [m] (module docstring: reasoning).
OFFSET_TOLERANCE_M = 1e-4


def shaft_slope_in_bearing(params):
    """The shaft's static line in the stern bearing, relative to its bore.

    Builds the model of ``params`` and solves its static equilibrium (friction off, at rest,
    :func:`rotorbearing.multibody.static.equilibrate`); fits a straight line to the journal
    centre relative to the bore centre at the segment centres (least squares in x).

    Parameters
    ----------
    params : MultibodyParams

    Returns
    -------
    dict
        ``slope_z``, ``slope_y`` [rad]: d(e_z)/dx, d(e_y)/dx of the journal relative to the bore
        (positive: the journal rises / moves to +y towards the aft end); ``offset_z_m``,
        ``offset_y_m`` [m]: the fitted relative position at mid-bearing; ``segment_x_m``,
        ``eccentricity_yz_m`` (n_seg, 2): the static values fitted.

    Raises
    ------
    RuntimeError
        The static solution did not converge.
    """
    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.multibody.static import equilibrate

    built = build_multibody(params, friction=False)
    built.mbs.Assemble()
    static = equilibrate(built)
    if not static.converged:
        raise RuntimeError("shaft_slope_in_bearing: the static equilibrium did not converge")
    part = static.components["stern_bearing"]
    x = np.asarray(part["segment_x_m"], dtype=float)
    e = np.asarray(part["eccentricity_yz_m"], dtype=float)
    dx = x - params.bearing_centre_m
    (sy, oy), (sz, oz) = (np.polyfit(dx, e[:, j], 1) if len(x) > 1 else (0.0, e[0, j]) for j in (0, 1))
    return {"slope_z": float(sz), "slope_y": float(sy), "offset_z_m": float(oz), "offset_y_m": float(oy),
            "segment_x_m": x, "eccentricity_yz_m": e}


def misaligned_bore(params, relative_slope_rad=0.0, offset_z_m=0.0, *, tol_rad=1e-7, max_iter=40):
    """``params`` with the stern bearing's bore inclined so that the static shaft meets it at ``relative_slope_rad``.

    The relative slope is the journal's static inclination in the bore, d(e_z)/dx of
    :func:`shaft_slope_in_bearing`: a straight bore gives the shaft's sag slope ``theta_s``
    (positive: the forward end of the bearing carries the load), 0 is the slope-bored, aligned
    bearing. Tilting the bore moves the shaft line too (the liner is compliant), so the bore
    slope is found by the fixed-point iteration ``b_{k+1} = b_k + (s(b_k) - s_target)`` (it
    contracts: measured 0.15 per step at zero load, 0.5 under 0.2 MPa).

    Parameters
    ----------
    params : MultibodyParams
        Its stern bearing's ``bore_slope_z`` and ``bore_offset_z_m`` are replaced.
    relative_slope_rad : float
        Target relative slope [rad], in [-0.01, 0.01].
    offset_z_m : float
        Bore offset at mid-bearing from the line of the forward support [m], in [-clearance, clearance].
    tol_rad : float
        Accepted error of the relative slope [rad].
    max_iter : int
        Iterations before RuntimeError.

    Returns
    -------
    MultibodyParams
    """
    sb = params.stern_bearing
    check_real("relative_slope_rad", relative_slope_rad, -0.01, 0.01)
    check_real("offset_z_m", offset_z_m, -sb.clearance_m, sb.clearance_m)
    check_real("tol_rad", tol_rad, 0.0, 1e-3, lo_open=True)
    b = 0.0
    for _ in range(int(max_iter)):
        trial = dataclasses.replace(params, stern_bearing=dataclasses.replace(sb, bore_slope_z=b,
                                                                               bore_offset_z_m=float(offset_z_m)))
        err = shaft_slope_in_bearing(trial)["slope_z"] - float(relative_slope_rad)
        if abs(err) <= tol_rad:
            return trial
        b += err  # s(b) falls with b (ds/db = -0.85 at zero load, -0.49 under 0.2 MPa)
    raise RuntimeError(f"misaligned_bore: relative slope {relative_slope_rad!r} rad not reached in {max_iter} "
                       f"iterations (last error {err:.3g} rad)")
