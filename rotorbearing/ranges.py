"""Allowed ranges of the reduced model's inputs: one table for the parameter records, the command line and sweeps.

``rotorbearing reduced --slope``, a sweep's ``q_s``, :class:`~rotorbearing.reduced.params.LinearizedFriction`'s
``q_s`` and :class:`~rotorbearing.reduced.params.ReducedParams`' ``q_s`` (the record the sweep and the
regime map build on) are the same quantity, so they obey the same range: :data:`REDUCED_RANGES` maps the parameter name to ``(lo, hi, lo_open)``
(closed at ``hi``; ``hi`` None: unbounded), the records check with :func:`check_reduced`, and
:data:`REDUCED_OPTIONS` maps each option of ``rotorbearing reduced`` to its parameter.
"""

from __future__ import annotations

from rotorbearing._validation import check_real

__all__ = ["REDUCED_RANGES", "REDUCED_OPTIONS", "check_reduced"]

#: Parameter name -> (lo, hi, lo_open) [SI units of the parameter; the paper's unit system m = k = K_b = 1
#: reads them as dimensionless]. The bounds above the physics (1e4, 1e3, 10) keep a run finite and its
#: inputs plausible: |q_s| <= 10 s/m is four orders above Table 1, x0 within 1 km, at most 1e4 s.
REDUCED_RANGES = {
    "amplitude": (0.0, 1e4, False),
    "omega_rad_s": (0.0, 1e4, True),   # rotorbearing reduced --omega-unit Hz: the bound / (2 pi)
    "speed_m_s": (0.0, 1e3, True),
    "q_s": (-10.0, 10.0, False),
    "c0": (-10.0, 10.0, False),
    "x0": (-1e3, 1e3, False),
    "t_end_s": (0.0, 1e4, True),
    "mass_kg": (0.0, None, True),
    "stiffness_n_m": (0.0, None, False),
    "damping_n_s_m": (0.0, None, False),
    "k_b": (0.0, None, True),
    "n0": (None, None, False),         # mean normal displacement N0 [m]: any finite value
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
