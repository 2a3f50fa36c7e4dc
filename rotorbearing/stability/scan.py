"""Complex modes of the whole multibody model over speeds, beside the stave-only criterion.

:func:`stability_scan` linearises the model about steady sliding at each speed
(:func:`rotorbearing.stability.linearise.linearise_steady_sliding`), computes its complex
modes (:func:`rotorbearing.analysis.complex_modes.complex_modes`, with the mechanism of each
unstable mode) and, for comparison, the stave-only criterion ``c + N dmu/dv`` of every stave
at its own normal force and sliding speed (the onset criterion the project used so far) and
the growth rate it implies, ``-(c + N dmu/dv) / (2 m)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real

__all__ = ["SpeedPoint", "StabilityScan", "stability_scan", "UNSTABLE_TOL_1_S"]

#: Growth rate above which a mode counts as unstable [1/s]. The numerical differentiation of the
#: linearisation moved the slow shaft modes' growth rates by < 1e-4 1/s when its relative increment
#: was scaled by 0.1 and 10 (0.2 MPa, 87 rpm), so 1e-2 1/s is far above that noise.
UNSTABLE_TOL_1_S = 1e-2


@dataclass(frozen=True, eq=False)
class SpeedPoint:
    """The complex modes at one speed.

    Attributes
    ----------
    speed_rpm : float
    modes : ComplexModes
        All modes, least stable first.
    stave_only_damping_n_s_m : ndarray
        ``c + sum N dmu/dv`` per stave [N s/m].
    stave_only_growth_1_s : ndarray
        ``-(c + N dmu/dv) / (2 m)`` per stave [1/s].
    static_converged : bool
    wall_s : float
        Wall time of the linearisation and eigen-analysis [s].
    """

    speed_rpm: float
    modes: object
    stave_only_damping_n_s_m: np.ndarray
    stave_only_growth_1_s: np.ndarray
    static_converged: bool
    wall_s: float

    def rows(self, n_modes):
        """The ``n_modes`` least stable modes as JSON-ready dicts."""
        m = self.modes
        out = []
        for j in range(min(int(n_modes), m.n_modes)):
            out.append({
                "speed_rpm": self.speed_rpm, "frequency_hz": float(m.frequency_hz[j]),
                "growth_rate_1_s": float(m.growth_rate_1_s[j]), "damping_ratio": float(m.damping_ratio[j]),
                "location": m.location(j), "mechanism": m.mechanism[j],
                "growth_rate_symmetric_k_1_s": float(m.growth_rate_symmetric_1_s[j]),
                "energy_share": {g: float(m.energy_share[j, i]) for i, g in enumerate(m.group_names)},
            })
        return out


@dataclass(frozen=True, eq=False)
class StabilityScan:
    """Complex modes at several speeds of one load case.

    Attributes
    ----------
    load_case : str
    points : tuple of SpeedPoint
    unstable_tol_1_s : float
    parameters : dict
        Provenance (friction law, stave modal values, discretisation).
    """

    load_case: str
    points: tuple
    unstable_tol_1_s: float = UNSTABLE_TOL_1_S
    parameters: dict = field(default_factory=dict)

    @property
    def speeds_rpm(self):
        return np.array([p.speed_rpm for p in self.points])

    def to_dict(self, n_modes=8) -> dict:
        """JSON-ready summary: per speed the ``n_modes`` least stable modes, the unstable ones, the
        stave-only criterion and whether the two verdicts agree."""
        speeds = []
        for p in self.points:
            unstable = [r for r in p.rows(p.modes.n_modes) if r["growth_rate_1_s"] > self.unstable_tol_1_s]
            speeds.append({
                "speed_rpm": p.speed_rpm, "static_converged": p.static_converged, "wall_s": p.wall_s,
                "least_stable": p.rows(n_modes), "unstable": unstable,
                "stave_only_damping_n_s_m": p.stave_only_damping_n_s_m.tolist(),
                "stave_only_growth_1_s": p.stave_only_growth_1_s.tolist(),
                "stave_only_unstable": bool(np.any(p.stave_only_damping_n_s_m < 0.0)),
                "whole_model_unstable": bool(unstable),
            })
        return {"load_case": self.load_case, "unstable_tol_1_s": self.unstable_tol_1_s,
                "parameters": self.parameters, "speeds": speeds}


def stability_scan(params, speeds_rpm, *, load_case="", n_track_steps=10, unstable_tol_1_s=UNSTABLE_TOL_1_S,
                   progress=None) -> StabilityScan:
    """Complex modes of the model of ``params`` at each speed (module docstring).

    Parameters
    ----------
    params : MultibodyParams
    speeds_rpm : sequence of float
        Shaft speeds [rpm], each in (0, 2000].
    load_case : str
        Name recorded with the result.
    n_track_steps : int
        Steps of the mechanism tracking (:func:`~rotorbearing.analysis.complex_modes.track_circulatory`);
        10, 20 and 40 steps gave the same s = 0 growth rates of the 10 least stable modes at 0.2 MPa, 87 rpm.
    unstable_tol_1_s : float
        Growth rate above which a mode counts as unstable [1/s].
    progress : callable, optional
        Called with each finished SpeedPoint.

    Returns
    -------
    StabilityScan
    """
    import time

    from rotorbearing.stability.linearise import linearise_steady_sliding

    speeds = [check_real("speeds_rpm", s, 0.0, 2000.0, lo_open=True) for s in np.atleast_1d(speeds_rpm)]
    if not speeds:
        raise ParameterError("speeds_rpm is empty: give at least one speed")
    check_int("n_track_steps", n_track_steps, 1, 10_000)
    points = []
    for s in speeds:
        t0 = time.perf_counter()
        lin = linearise_steady_sliding(params, s)
        modes = lin.modes(n_track_steps=n_track_steps, unstable_tol_1_s=unstable_tol_1_s)
        damp = lin.stave_only_damping_n_s_m()
        point = SpeedPoint(speed_rpm=float(s), modes=modes, stave_only_damping_n_s_m=damp,
                           stave_only_growth_1_s=-damp / (2.0 * lin.stave_mass_kg),
                           static_converged=lin.static_converged, wall_s=time.perf_counter() - t0)
        points.append(point)
        if progress is not None:
            progress(point)
    m, k, c = params.stave_modal()
    prov = {"friction_law": params.friction_law, "stave_mass_kg": m, "stave_stiffness_n_m": k,
            "stave_damping_n_s_m": c, "stave_frequency_hz": math.sqrt(k / m) / (2.0 * math.pi),
            "n_elements": params.shaft.n_elements, "n_segments": params.stern_bearing.n_segments,
            "n_track_steps": int(n_track_steps)}
    return StabilityScan(load_case=load_case, points=tuple(points), unstable_tol_1_s=float(unstable_tol_1_s),
                         parameters=prov)
