"""Allowed ranges of the reduced model's inputs, one table for the command line and for sweeps.

``rotorbearing reduced --slope`` and a sweep's ``q_s`` are the same quantity, so they obey
the same range: :data:`REDUCED_RANGES` maps the sweep parameter name
to ``(lo, hi, lo_open)`` (closed at ``hi``), and :data:`REDUCED_OPTIONS` maps each option of
``rotorbearing reduced`` to its parameter.
"""

from __future__ import annotations

from rotorbearing._validation import check_real

__all__ = ["REDUCED_RANGES", "REDUCED_OPTIONS", "check_reduced"]

#: Parameter name -> (lo, hi, lo_open) [SI units of the parameter].
REDUCED_RANGES = {
    "amplitude": (0.0, 1e4, False),
    "omega_rad_s": (0.0, 1e4, True),   # rotorbearing reduced --omega-unit Hz: the bound / (2 pi)
    "speed_m_s": (0.0, 1e3, True),
    "q_s": (-10.0, 10.0, False),
    "c0": (-10.0, 10.0, False),
    "x0": (-1e3, 1e3, False),
    "t_end_s": (0.0, 1e4, True),
}

#: Option of ``rotorbearing reduced`` -> parameter name in :data:`REDUCED_RANGES`.
REDUCED_OPTIONS = {
    "--amplitude": "amplitude",
    "--omega": "omega_rad_s",
    "--speed": "speed_m_s",
    "--slope": "q_s",
    "--c0": "c0",
    "--x0": "x0",
    "--t-end": "t_end_s",
}


def check_reduced(param: str, value, label: str | None = None) -> float:
    """``value`` as a float inside the range of ``param``; the error names ``label`` (default ``param``)."""
    lo, hi, lo_open = REDUCED_RANGES[param]
    return check_real(label or param, value, lo=lo, hi=hi, lo_open=lo_open)
