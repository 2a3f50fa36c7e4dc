"""Static equilibrium of the loaded shaft in the stern bearing (no spin, no friction).

Without contact the journal is free inside the clearance, so the stiffness matrix of
the unloaded system is singular (the shaft can pivot about the forward support).
The equilibrium is found by continuation in a regularising stiffness: every segment
gets a lateral spring ``k_reg`` pulling the journal to the bore centre, and the
static problem is solved for ``k_reg / k_seg = 1, 1e-2, 1e-4, 0`` in turn, each
solve starting from the previous solution (the stages of the stern-bearing component,
:class:`rotorbearing.multibody.bearing_object.SternBearing`). The first (stiff, well-posed)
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

__all__ = ["StaticResult", "equilibrate", "solve_static", "static_solver_settings"]


@dataclass
class StaticResult:
    """Static equilibrium: every component's summary under its instance name, and the force balance.

    Attributes
    ----------
    components : dict
        Every component's static summary under its instance name, as plain data (lists):
        ``"stern_bearing"`` (and any further bearing): ``force_n`` (total normal force [N]),
        ``force_yz_n`` (resultant on the shaft (y, z) [N]), ``segment_forces_n``, ``segment_x_m``,
        ``eccentricity_m``, ``eccentricity_yz_m``; ``"supports"``: ``forward_bearing_force_n``;
        ``"loads"``: ``applied_load_n``; ``"housing"``: ``housing_deflection_yz_m``; a tuned mass
        damper: ``force_on_shaft_yz_n``, ``relative_displacement_yz_m``. A name is never merged
        into another.
    applied_load_n : float
        Weight plus extra bearing load [N] (downward).
    residual_n : ndarray (2,)
        Force balance residual (y, z): the sum of every component's lateral force on the shaft
        (reactions and applied loads) [N].
    relative_residual : float
        ``|residual| / applied_load``.
    converged : bool
        All continuation stages converged.
    stages : list of dict
        Per stage: k_reg fraction, success.
    retried_from_assembled : bool
        The solve from a previous run's state failed and this is the solve from the assembled
        configuration (:func:`rotorbearing.multibody.simulate.static_from`); written to
        :meth:`to_dict` only when True.

    The properties ``stern_bearing_force_n``, ``stern_bearing_force_yz_n``, ``segment_forces_n``,
    ``segment_x_m``, ``eccentricity_m``, ``eccentricity_yz_m`` (the stern bearing's entry),
    ``forward_bearing_force_n`` (the supports') and ``extra`` (the housing's) read ``components``.
    """

    components: dict
    applied_load_n: float
    residual_n: np.ndarray
    relative_residual: float
    converged: bool
    stages: list = field(default_factory=list)
    retried_from_assembled: bool = False

    def _bearing(self, key, default):
        value = self.components.get("stern_bearing", {}).get(key)
        return np.asarray(default if value is None else value, dtype=float)

    @property
    def stern_bearing_force_n(self) -> float:
        """Total normal force of the stern bearing (sum over segments) [N]."""
        return float(self._bearing("force_n", 0.0))

    @property
    def stern_bearing_force_yz_n(self) -> np.ndarray:
        """Resultant force of the stern bearing on the shaft (y, z) [N]."""
        return self._bearing("force_yz_n", np.zeros(2))

    @property
    def segment_forces_n(self) -> np.ndarray:
        """Normal force of every segment of the stern bearing [N]."""
        return self._bearing("segment_forces_n", np.zeros(0))

    @property
    def segment_x_m(self) -> np.ndarray:
        """Segment centres of the stern bearing [m]."""
        return self._bearing("segment_x_m", np.zeros(0))

    @property
    def eccentricity_m(self) -> np.ndarray:
        """Journal eccentricity |e| at every segment of the stern bearing [m] (NaN: not given)."""
        return self._bearing("eccentricity_m", np.full(len(self.segment_forces_n), np.nan))

    @property
    def eccentricity_yz_m(self) -> np.ndarray:
        """Eccentricity vector (y, z) relative to the bore centre at every segment [m]."""
        return self._bearing("eccentricity_yz_m", np.full((len(self.segment_forces_n), 2), np.nan))

    @property
    def forward_bearing_force_n(self) -> np.ndarray:
        """Force of the forward support on the shaft (y, z) [N]."""
        return np.asarray(self.components.get("supports", {}).get("forward_bearing_force_n", np.zeros(2)),
                          dtype=float)

    @property
    def extra(self) -> dict:
        """The housing's summary (``housing_deflection_yz_m``), or {}."""
        return dict(self.components.get("housing", {}))

    def to_dict(self) -> dict:
        """Plain data for JSON output: the stern bearing's, the support's and the housing's values under
        their established keys, and every component's summary under ``"components"``."""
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
            **({"retried_from_assembled": True} if self.retried_from_assembled else {}),
        }


def static_solver_settings(params):
    """Exudyn static-solver settings of every static solve of the model (the equilibrium at rest, steady
    sliding): full Newton, relative tolerance 1e-8, absolute 1e-3 N, a quasi-time so short that the drive
    angle stays at phi(0) = 0."""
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
    ss = static_solver_settings(params)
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
    applied = float(summaries.get("loads", {}).get("applied_load_n", 0.0))
    return StaticResult(
        components={name: {k: (np.asarray(v).tolist() if not isinstance(v, (str, bool)) else v)
                           for k, v in part.items()} for name, part in summaries.items()},
        applied_load_n=applied,
        residual_n=residual,
        relative_residual=float(np.linalg.norm(residual) / max(applied, 1e-300)),
        converged=ok_all,
        stages=stages,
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

    ``dF_n/dd`` of the contact law at rest (:func:`rotorbearing.multibody.contact_law.normal_stiffness_n_m`, the
    compiled law's own derivative, onset smoothing included) at each segment's penetration ``d = e - c``;
    0 for one that has lifted off: the stern bearing linearised about its static contact.

    Parameters
    ----------
    result : StaticResult
    params : MultibodyParams
    """
    from rotorbearing.multibody.contact_law import contact_law_params, normal_stiffness_n_m

    cp = contact_law_params(params)
    d = np.asarray(result.eccentricity_m, dtype=float) - cp.clearance_m
    return [float(k) for k in np.atleast_1d(normal_stiffness_n_m(d, cp))]
