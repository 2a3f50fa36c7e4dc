"""Stability maps in seconds: the assembled linear model over speed x one parameter, per load case.

:func:`point_stability` reduces one assembled model (:mod:`rotorbearing.stability.assembly`)
to the numbers a map needs: the largest growth rate of all modes, of the stave modes and of
the shaft modes (a mode belongs to the staves when more than half of its kinetic energy is in
the stave coordinates), the frequency of the least stable mode and the stave-only criterion
``min(c + N dmu/dv)``. :func:`stability_map` evaluates it on a grid of speeds and values of any
numeric parameter of :class:`~rotorbearing.multibody.params.MultibodyParams`, named
``"section.field"`` (``"stave.damping_ratio"``, ``"stern_bearing.liner_stiffness_n_m2"``, ...),
set by :func:`with_parameter` (so every value is validated by its record).

A speed is **unstable** when the largest growth rate exceeds ``unstable_tol_1_s``
(:data:`rotorbearing.stability.scan.UNSTABLE_TOL_1_S`, 0.01 1/s); :func:`onset_speed_rpm`
interpolates the highest speed where a growth rate changes sign from unstable (below) to
stable (above) between grid speeds.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.stability.scan import UNSTABLE_TOL_1_S

__all__ = ["POINT_FIELDS", "with_parameter", "point_stability", "StabilityMap", "stability_map",
           "onset_speed_rpm"]

#: Numbers of :func:`point_stability`, in this order.
POINT_FIELDS = ("max_growth_1_s", "stave_growth_1_s", "shaft_growth_1_s", "frequency_hz",
                "stave_only_damping_n_s_m", "converged")


def with_parameter(params, path, value):
    """``params`` with the numeric field ``path`` (``"section.field"``) set to ``value``.

    Raises
    ------
    ParameterError
        If ``path`` names no numeric field of a parameter record (naming the path), or the record
        refuses the value (its own error).
    """
    parts = str(path).split(".")
    if len(parts) != 2 or not hasattr(params, parts[0]) or not dataclasses.is_dataclass(getattr(params, parts[0])):
        raise ParameterError(f"parameter = {path!r} must be 'section.field' of a parameter record "
                             "(e.g. 'stave.damping_ratio')")
    section, name = parts
    rec = getattr(params, section)
    if name not in {f.name for f in dataclasses.fields(rec)} or isinstance(getattr(rec, name), bool) \
            or not isinstance(getattr(rec, name), (int, float)):
        raise ParameterError(f"parameter = {path!r}: {section} has no numeric field {name!r}")
    cast = int if isinstance(getattr(rec, name), int) else float
    return dataclasses.replace(params, **{section: dataclasses.replace(rec, **{name: cast(value)})})


def point_stability(model):
    """The map's numbers of one assembled model (module docstring).

    Parameters
    ----------
    model : AssembledModel

    Returns
    -------
    tuple
        :data:`POINT_FIELDS`: largest growth rate [1/s] of all, the stave and the shaft modes
        (-inf if there is none of a kind), frequency of the least stable mode [Hz],
        ``min(c + N dmu/dv)`` over the staves [N s/m], static convergence.
    """
    from rotorbearing.analysis.complex_modes import state_matrix

    n = model.mass.shape[0]
    lam, vec = np.linalg.eig(state_matrix(model.mass, model.damping, model.stiffness))
    up = lam.imag >= 0.0
    lam, phi = lam[up], vec[:n, up]
    mphi = model.mass @ phi
    energy = np.real(np.conj(phi) * mphi)
    total = np.sum(energy, axis=0)
    st = model.stave_index
    share = np.sum(energy[st], axis=0) / np.where(total > 0.0, total, np.inf) if st.size else np.zeros(lam.size)
    stave = share > 0.5
    j = int(np.argmax(lam.real))
    sig = lam.real
    return (float(sig[j]), float(np.max(sig[stave])) if stave.any() else -np.inf,
            float(np.max(sig[~stave])) if (~stave).any() else -np.inf, float(lam[j].imag / (2.0 * np.pi)),
            float(np.min(model.stave_only_damping_n_s_m())) if st.size else np.inf, bool(model.static_converged))


def onset_speed_rpm(speeds_rpm, growth_1_s, tol_1_s=UNSTABLE_TOL_1_S):
    """Highest speed [rpm] where ``growth - tol`` falls through zero with rising speed (linear
    interpolation between grid speeds); NaN if stable at every speed, ``speeds[-1]`` if unstable
    at the highest one.

    Parameters
    ----------
    speeds_rpm : array_like (n,)
        Ascending speeds [rpm].
    growth_1_s : array_like (..., n)
        Growth rates [1/s] at those speeds (leading axes: several maps at once).
    tol_1_s : float

    Returns
    -------
    ndarray (...)
    """
    s = np.asarray(speeds_rpm, dtype=float)
    g = np.asarray(growth_1_s, dtype=float) - tol_1_s
    g = np.where(np.isfinite(g), g, -1.0)
    out = np.full(g.shape[:-1], np.nan)
    flat_g, flat_o = g.reshape(-1, g.shape[-1]), out.reshape(-1)
    for r, row in enumerate(flat_g):
        if row[-1] > 0.0:
            flat_o[r] = s[-1]
            continue
        up = np.flatnonzero((row[:-1] > 0.0) & (row[1:] <= 0.0))
        if up.size:
            i = up[-1]
            flat_o[r] = s[i] + (s[i + 1] - s[i]) * row[i] / (row[i] - row[i + 1])
    return out


@dataclass(frozen=True, eq=False)
class StabilityMap:
    """Map of one load case over parameter values x speeds.

    Attributes
    ----------
    load_case, parameter : str
    values : ndarray (n_values,)
    speeds_rpm : ndarray (n_speeds,)
    data : dict of str -> ndarray (n_values, n_speeds)
        :data:`POINT_FIELDS`.
    unstable_tol_1_s : float
    wall_s, cpu_s : float
        Wall and process CPU time of the whole map [s].
    settings : dict
        The assembly settings used.
    """

    load_case: str
    parameter: str
    values: np.ndarray
    speeds_rpm: np.ndarray
    data: dict
    unstable_tol_1_s: float = UNSTABLE_TOL_1_S
    wall_s: float = 0.0
    cpu_s: float = 0.0
    settings: dict = field(default_factory=dict)

    @property
    def unstable(self):
        """(n_values, n_speeds) bool: some mode grows faster than ``unstable_tol_1_s``."""
        return self.data["max_growth_1_s"] > self.unstable_tol_1_s

    @property
    def stave_unstable(self):
        """(n_values, n_speeds) bool: some stave mode grows faster than ``unstable_tol_1_s``."""
        return self.data["stave_growth_1_s"] > self.unstable_tol_1_s

    @property
    def seconds_per_point(self) -> float:
        return self.wall_s / max(self.values.size * self.speeds_rpm.size, 1)

    def onset_speed_rpm(self, kind="stave_growth_1_s"):
        """:func:`onset_speed_rpm` per parameter value of the growth rates ``kind`` (a :data:`POINT_FIELDS`
        growth field)."""
        return onset_speed_rpm(self.speeds_rpm, self.data[kind], self.unstable_tol_1_s)

    def to_dict(self) -> dict:
        """JSON-ready: axes, every field as nested lists, onset speeds, timing."""
        d = {k: np.where(np.isfinite(v), v, np.nan).tolist() if v.dtype != bool else v.tolist()
             for k, v in self.data.items()}
        return {"load_case": self.load_case, "parameter": self.parameter, "values": self.values.tolist(),
                "speeds_rpm": self.speeds_rpm.tolist(), "unstable_tol_1_s": self.unstable_tol_1_s, "data": d,
                "stave_onset_speed_rpm": self.onset_speed_rpm().tolist(),
                "wall_s": self.wall_s, "cpu_s": self.cpu_s, "seconds_per_point": self.seconds_per_point,
                "settings": self.settings}


def stability_map(params, speeds_rpm, parameter, values, *, settings=None, load_case="",
                  unstable_tol_1_s=UNSTABLE_TOL_1_S) -> StabilityMap:
    """The assembled model's stability over ``values`` of ``parameter`` x ``speeds_rpm``.

    Parameters
    ----------
    params : MultibodyParams
        The model (one load case).
    speeds_rpm : sequence of float
        Ascending shaft speeds [rpm], each in (0, 2000].
    parameter : str
        ``"section.field"`` of a numeric parameter (:func:`with_parameter`).
    values : sequence of float
        Its values (SI, as the record's field).
    settings : AssemblySettings, optional
    load_case : str
        Name recorded with the map.
    unstable_tol_1_s : float
        Growth rate above which a mode counts as unstable [1/s], >= 0.

    Returns
    -------
    StabilityMap

    Examples
    --------
    >>> from rotorbearing.multibody.params import MultibodyParams
    >>> m = stability_map(MultibodyParams(), [22.0, 141.0], "stave.damping_ratio", [0.02, 1.0])
    >>> m.stave_unstable.tolist()  # zero load: zeta_crit is 0.74 at 22 rpm, below 0.02 at 141 rpm
    [[True, False], [False, False]]
    """
    from rotorbearing.stability.assembly import AssemblySettings, assemble_linear_model, reduced_shaft

    settings = AssemblySettings() if settings is None else settings
    tol = check_real("unstable_tol_1_s", unstable_tol_1_s, 0.0)
    speeds = np.array([check_real("speeds_rpm", s, 0.0, 2000.0, lo_open=True) for s in np.atleast_1d(speeds_rpm)])
    if speeds.size == 0 or np.any(np.diff(speeds) <= 0.0):
        raise ParameterError(f"speeds_rpm = {speeds.tolist()} must be non-empty and strictly ascending")
    vals = np.atleast_1d(np.asarray(values, dtype=float))
    if vals.size == 0:
        raise ParameterError("values is empty: give at least one parameter value")
    t0, c0 = time.perf_counter(), time.process_time()
    out = {k: np.empty((vals.size, speeds.size), dtype=bool if k == "converged" else float) for k in POINT_FIELDS}
    for i, v in enumerate(vals):
        p = with_parameter(params, parameter, v)
        basis = reduced_shaft(p, settings)
        q0 = None
        for j, s in enumerate(speeds):
            model = assemble_linear_model(p, s, settings, basis=basis, q0=q0)
            q0 = model.state.x if model.static_converged else None  # warm start at the next speed
            res = point_stability(model)
            for k, x in zip(POINT_FIELDS, res):
                out[k][i, j] = x
    return StabilityMap(load_case=load_case, parameter=str(parameter), values=vals, speeds_rpm=speeds, data=out,
                        unstable_tol_1_s=tol, wall_s=time.perf_counter() - t0, cpu_s=time.process_time() - c0, settings=dataclasses.asdict(settings))
