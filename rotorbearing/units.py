"""Unit conversions at the input/output boundary. Everything inside is SI.

The journal surface speed of a shaft of diameter D [m] turning at n [rpm] is
``v = pi * D * n / 60`` [m/s].
"""

from __future__ import annotations

import numpy as np

#: Stern-shaft diameter of the test rig [m] (paper, section 2.2).
SHAFT_DIAMETER_M = 0.185


def rpm_to_rad_s(n_rpm):
    """Shaft speed [rpm] -> angular speed [rad/s]."""
    return np.asarray(n_rpm, dtype=float) * (2.0 * np.pi / 60.0)


def rpm_to_surface_speed(n_rpm, diameter_m=SHAFT_DIAMETER_M):
    """Shaft speed [rpm] -> journal surface speed ``v = pi D n / 60`` [m/s].

    Examples
    --------
    >>> round(float(rpm_to_surface_speed(87)), 3)
    0.843
    """
    return np.pi * diameter_m * np.asarray(n_rpm, dtype=float) / 60.0


def surface_speed_to_rpm(v_m_s, diameter_m=SHAFT_DIAMETER_M):
    """Journal surface speed [m/s] -> shaft speed [rpm]."""
    return np.asarray(v_m_s, dtype=float) * 60.0 / (np.pi * diameter_m)


def hz_to_rad_s(f_hz):
    """Frequency [Hz] -> angular frequency [rad/s]."""
    return 2.0 * np.pi * np.asarray(f_hz, dtype=float)


def projected_bearing_load_n(pressure_pa, diameter_m, length_m):
    """Radial load of a bearing at a given specific (projected-area) pressure [N].

    ``F = p * D * L``; 0.2 MPa on a 185 mm x 608 mm bearing gives 22.5 kN.
    """
    return float(pressure_pa) * float(diameter_m) * float(length_m)
