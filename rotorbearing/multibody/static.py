"""Static equilibrium of the loaded shaft in the stern bearing (no spin, no friction).

Without contact the journal is free inside the clearance, so the stiffness matrix of
the unloaded system is singular (the shaft can pivot about the forward support).
The equilibrium is found by continuation in a regularising stiffness: every segment
gets a lateral spring ``k_reg`` pulling the journal to the bore centre, and the
static problem is solved for ``k_reg / k_seg = 1, 1e-2, 1e-4, 0`` in turn, each
solve starting from the previous solution (the stages of the stern-bearing component,
:class:`rotorbearing.multibody.bearing.SternBearing`). The first (stiff, well-posed)
solve puts the journal near the bore; the later ones let it settle into the liner; the
last one has no regularisation at all, so the reported state is the equilibrium of the
unmodified model. Its force residual is checked independently: the vertical and
horizontal force balance of the whole shaft (the components' reactions against weight
and applied load).

Used by :func:`rotorbearing.multibody.simulate.simulate_multibody` for the initial
state of a run, and by ``rotorbearing static``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["StaticResult", "equilibrate", "solve_static"]


@dataclass
class StaticResult:
    """Static equilibrium.

    Attributes
    ----------
    stern_bearing_force_n : float
        Total normal force of the stern bearing (sum over segments) [N].
    stern_bearing_force_yz_n : ndarray (2,)
        Resultant force of the stern bearing on the shaft (y, z) [N].
    forward_bearing_force_n : ndarray (2,)
        Force of the forward support on the shaft (y, z) [N].
    segment_forces_n : ndarray (n_seg,)
        Normal force of every segment [N].
    segment_x_m : ndarray (n_seg,)
        Segment centres [m].
    eccentricity_m : ndarray (n_seg,)
        Journal eccentricity |e| at every segment [m].
    eccentricity_yz_m : ndarray (n_seg, 2)
        Eccentricity vector (y, z) relative to the bore centre [m].
    applied_load_n : float
        Weight plus extra bearing load [N] (downward).
    residual_n : ndarray (2,)
        Force balance residual (y, z): reactions + applied loads [N].
    relative_residual : float
        ``|residual| / applied_load``.
    converged : bool
        All continuation stages converged.
    stages : list of dict
        Per stage: k_reg fraction, success.
    extra : dict
        The housing's static summary (``housing_deflection_yz_m``), as plain data.
    components : dict
        Every component's static summary under its instance name (``"stern_bearing"``:
        ``force_n``, ``force_yz_n``, ``segment_forces_n``, ...; ``"supports"``, ``"loads"``,
        ``"tmd"``: its ``force_on_shaft_yz_n``, ...), as plain data. The fields above are the
        stern bearing's, the forward support's and the loads' entries of it.
    """

    stern_bearing_force_n: float
    stern_bearing_force_yz_n: np.ndarray
    forward_bearing_force_n: np.ndarray
    segment_forces_n: np.ndarray
    segment_x_m: np.ndarray
    eccentricity_m: np.ndarray
    eccentricity_yz_m: np.ndarray
    applied_load_n: float
    residual_n: np.ndarray
    relative_residual: float
    converged: bool
    stages: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)
    components: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """Plain data for JSON output."""
        return {
            "stern_bearing_force_n": float(self.stern_bearing_force_n),
            "stern_bearing_force_yz_n": [float(v) for v in self.stern_bearing_force_yz_n],
            "forward_bearing_force_n": [float(v) for v in self.forward_bearing_force_n],
            "segment_forces_n": [float(v) for v in self.segment_forces_n],
            "segment_x_m": [float(v) for v in self.segment_x_m],
            "eccentricity_m": [float(v) for v in self.eccentricity_m],
            "eccentricity_yz_m": [[float(a), float(b)] for a, b in self.eccentricity_yz_m],
            "max_eccentricity_m": float(np.max(self.eccentricity_m)),
            "applied_load_n": float(self.applied_load_n),
            "residual_n": [float(v) for v in self.residual_n],
            "relative_residual": float(self.relative_residual),
            "converged": bool(self.converged),
            "stages": self.stages,
            **self.extra,
            "components": self.components,
        }


def _static_settings(params):
    from rotorbearing.multibody.build import solver_settings

    ss = solver_settings(params, 1.0)
    st = ss.staticSolver
    st.newton.relativeTolerance = 1e-8
    # absolute tolerance on the residual norm per coordinate [N]: the later stages start
    # almost converged, where a relative criterion cannot be met
    st.newton.absoluteTolerance = 1e-3
    st.newton.useModifiedNewton = False
    # quasi-time of the static solve: tiny, so the drive angle phi(t) stays at phi(0) = 0
    st.loadStepDuration = 1e-9
    st.numberOfLoadSteps = 1
    st.verboseMode = 0
    return ss


def equilibrate(built):
    """Bring an assembled model to static equilibrium (in place) and store it as initial state.

    Every component takes part through its static hooks
    (:mod:`rotorbearing.multibody.component`): the static modes are entered (the stern
    bearing switches friction off), one static solve runs per stage of the components'
    stages (the stern bearing's continuation in a regularising stiffness) or one solve if
    there are none, each from the previous solution. The force balance of the whole shaft
    is then the sum of the components' lateral forces on it (reactions and applied loads).

    Returns
    -------
    StaticResult
    """
    import contextlib

    import exudyn as exu

    mbs, params = built.mbs, built.params
    ss = _static_settings(params)
    stages, ok_all = [], True
    with contextlib.ExitStack() as modes:
        for c in built.components:
            modes.enter_context(c.static_mode(built))
        plan = _stage_plan(built) or [lambda: {}]  # one solve when no component has stages
        for set_stage in plan:
            entry = dict(set_stage() or {})
            try:
                ok = bool(mbs.SolveStatic(ss, updateInitialValues=True))
            except exu.SolverError:  # pragma: no cover - reported through `converged`
                ok = False
            entry["success"] = ok
            stages.append(entry)
            ok_all = ok_all and ok
            if not ok:
                break
    summaries = {}
    for c in built.components:
        part = c.static_summary(built)
        if part:
            if c.name in summaries:
                raise ValueError(f"two components are named {c.name!r}: their static summaries would overwrite")
            summaries[c.name] = part
    residual = sum((np.asarray(c.static_force_yz_n(built), dtype=float) for c in built.components), np.zeros(2))
    bearing = summaries.get("stern_bearing", {})
    applied = float(summaries.get("loads", {}).get("applied_load_n", 0.0))
    n_seg = len(bearing.get("segment_forces_n", ()))
    return StaticResult(
        stern_bearing_force_n=float(bearing.get("force_n", 0.0)),
        stern_bearing_force_yz_n=np.asarray(bearing.get("force_yz_n", np.zeros(2))),
        forward_bearing_force_n=np.asarray(summaries.get("supports", {}).get("forward_bearing_force_n", np.zeros(2))),
        segment_forces_n=np.asarray(bearing.get("segment_forces_n", np.zeros(0))),
        segment_x_m=np.asarray(bearing.get("segment_x_m", np.zeros(0))),
        eccentricity_m=np.asarray(bearing.get("eccentricity_m", np.full(n_seg, np.nan))),
        eccentricity_yz_m=np.asarray(bearing.get("eccentricity_yz_m", np.full((n_seg, 2), np.nan))),
        applied_load_n=applied,
        residual_n=residual,
        relative_residual=float(np.linalg.norm(residual) / max(applied, 1e-300)),
        converged=ok_all,
        stages=stages,
        extra={k: np.asarray(v).tolist() for k, v in summaries.get("housing", {}).items()},
        components={name: {k: (np.asarray(v).tolist() if not isinstance(v, (str, bool)) else v)
                           for k, v in part.items()} for name, part in summaries.items()},
    )


def _stage_plan(built):
    """The static solves: stage i sets the i-th stage of every component that has one (a bearing's
    regularising stiffness), so two bearings run their continuations side by side."""
    import itertools

    per = [tuple(c.static_stages(built)) for c in built.components]
    per = [p for p in per if p]
    if len(per) == 1:
        return list(per[0])

    def together(fns):
        def set_stage():
            entry = {}
            for fn in fns:
                if fn is not None:
                    entry.update(fn() or {})
            return entry
        return set_stage

    return [together(fns) for fns in itertools.zip_longest(*per)]


def solve_static(params) -> StaticResult:
    """Static equilibrium of ``params`` (builds a frictionless model, see module docstring).

    Parameters
    ----------
    params : MultibodyParams
    """
    from rotorbearing.multibody.build import build_multibody

    built = build_multibody(params, friction=False)
    built.mbs.Assemble()
    return equilibrate(built)


def contact_stiffness_n_m(result, params):
    """Tangent radial stiffness of each segment's liner at a static equilibrium [N/m].

    ``dF/dd = p k d**(p-1)`` for a segment in contact (penetration ``d = e - c > 0``), 0 for
    one that has lifted off: the stern bearing linearised about its static contact.

    Parameters
    ----------
    result : StaticResult
    params : MultibodyParams
    """
    sb = params.stern_bearing
    k = params.segment_stiffness_n_m
    d = np.asarray(result.eccentricity_m, dtype=float) - sb.clearance_m
    p = sb.liner_exponent
    return [float(p * k * di ** (p - 1.0)) if di > 0.0 else 0.0 for di in d]

