"""Pure build of the complete multibody model from its components.

:func:`build_multibody` creates a fresh ``exudyn.SystemContainer`` with one ``MainSystem``
and adds the components of :func:`default_components` (shaft chain, supports, drive,
loads, stern bearing; :mod:`rotorbearing.multibody.component` has their protocol) and any
extra ones; it does not assemble or solve. :func:`solver_settings` makes the time-integration settings of
``params.solver`` (implicit generalized-alpha, EigenSparse, no files).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from rotorbearing.multibody.friction_law import resolve_friction_law

__all__ = ["BuiltModel", "default_components", "model_components", "resolve_friction_law", "build_multibody", "solver_settings"]


@dataclass
class BuiltModel:
    """A built (not yet assembled) Exudyn model: its components and their handles.

    Attributes
    ----------
    SC : exudyn.SystemContainer
    mbs : exudyn.MainSystem
    params : MultibodyParams
    components : tuple of Component
        In the order they were added (:mod:`rotorbearing.multibody.component`).
    handles : dict
        Component name -> what its ``add`` returned.
    law : FrictionLaw or None
    options : dict
        The build's provenance (model, law, coupling, discretisation).
    """

    SC: object
    mbs: object
    params: object
    components: tuple = ()
    handles: dict = field(default_factory=dict)
    law: object = None
    options: dict = field(default_factory=dict)

    @property
    def shaft(self):
        """The shaft chain's handle (:class:`rotorbearing.multibody.shaft.ShaftSystem`)."""
        return self.handles["shaft"]

    @property
    def bearing(self):
        """The contact stern bearing's handle (SternBearingSystem), or None for another bearing model."""
        h = self.handles.get("stern_bearing")
        return h if hasattr(h, "user_function") else None


def default_components(params, law, *, friction=True, speed_profile=None):
    """The components of the model of ``params``, in build order (:func:`model_components`)."""
    return model_components(params, law, friction=friction, speed_profile=speed_profile)


def model_components(params, law=None, *, friction=True, speed_profile=None):
    """The model as components: shaft, supports, drive, loads, then every instance of
    ``params.component_records`` (the stern bearing first), each built by the class its
    ``kind`` is registered with (:mod:`rotorbearing.multibody.registry`).

    The support set, the drive and the bore mount are classes of their families, looked up in
    the registry by ``forward_support.arrangement``, ``drive.model`` and ``housing.kind``
    (:func:`~rotorbearing.multibody.registry.supports_component`,
    :func:`~rotorbearing.multibody.registry.drive_component`,
    :func:`~rotorbearing.multibody.registry.housing_components`): with ``housing.enabled`` the
    bearing housing (:class:`~rotorbearing.multibody.housing.BearingHousing`) comes before the
    stern bearing, whose bore it carries.

    Parameters
    ----------
    params : MultibodyParams
    law : FrictionLaw or None
        A friction law for every bearing (the FIV reference run's speed-independent law);
        None: each bearing's own (``friction_law`` of its record).
    friction : bool
        False: frictionless contact (the static equilibrium).
    speed_profile : SpeedProfile, optional
        The drive's speed reference.
    """
    from rotorbearing.multibody.loads import Loads
    from rotorbearing.multibody.registry import (component_class, drive_component, housing_components,
                                                 shaft_component, supports_component)

    drive = drive_component(params, speed_profile)
    parts = [component_class(rec).from_record(rec, params, law=law, friction=friction)
             for rec in params.component_records]
    shaft = shaft_component(params, omega0_rad_s=float(drive.speed.omega(0.0)))
    fixed = (supports_component(params), drive, Loads(params))
    if hasattr(shaft, "fixed_parts"):  # a shaft without rigid bodies (the FE shaft) brings its own
        fixed = shaft.fixed_parts(fixed)
    return (shaft, *fixed, *housing_components(params), *parts)


def build_multibody(params, *, law=None, friction=True, speed_profile=None, extra=()) -> BuiltModel:
    """Build the multibody model of ``params`` in a fresh SystemContainer (not assembled).

    Every setting that changes a result is a field of ``params``: the stern-bearing model
    (``stern_bearing.model``: ``"contact"``, the segment contact + friction element, or
    ``"linear"``, Exudyn's built-in linear springs at the segment centres with the segment
    liner stiffness and contact damping: the speed lower bound), the supports
    (``forward_support.arrangement``), the shaft damping and discretisation, the contact
    onset depth, held staves, the stave coupling and the solver settings.

    Parameters
    ----------
    params : MultibodyParams
    law : FrictionLaw, optional
        Friction law; default from ``params.friction_law`` (:func:`resolve_friction_law`).
        (The FIV reference run passes a speed-independent law.)
    friction : bool
        False: frictionless contact (the static equilibrium).
    speed_profile : SpeedProfile, optional
        Imposed drive speed (the drive train's speed reference); default from ``params.operating``.
    extra : sequence of Component
        Further components, added after :func:`default_components` (a new part of the
        model is one component: see :mod:`rotorbearing.multibody.component`).

    Returns
    -------
    BuiltModel
    """
    import dataclasses

    import exudyn as exu

    model = params.stern_bearing.model
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    parts = tuple(model_components(params, law, friction=friction, speed_profile=speed_profile)) + tuple(extra)
    if law is None:
        law = getattr(next((c for c in parts if c.name == "stern_bearing"), None), "law", None)
    options = dict(
        bearing_model=model,
        friction=bool(friction),
        friction_law=getattr(law, "name", None),
        n_elements=int(params.shaft.n_elements),
        supports=params.forward_support.arrangement,
        drive=params.drive.model,
        housing=bool(params.housing.enabled),
        stave_coupling=params.solver.stave_coupling,
        components=[type(c).__name__ for c in parts],
        parameters={k: dataclasses.asdict(getattr(params, k)) for k in ("solver", "stave")},
    )
    built = BuiltModel(SC=SC, mbs=mbs, params=params, components=parts, law=law, options=options)
    for c in parts:
        if c.name in built.handles:
            raise ValueError(f"two components are named {c.name!r}")
        built.handles[c.name] = c.add(mbs, built)
    return built


def solver_settings(params, t_end_s, *, t_start_s=0.0, sensor_period_s=None, verbose=0):
    """Generalized-alpha settings from ``params.solver`` (EigenSparse, no files, sensors in memory).

    Parameters
    ----------
    params : MultibodyParams
    t_end_s : float
        End time [s].
    t_start_s : float
        Start time [s].
    sensor_period_s : float, optional
        Sensor storage period [s] (default: every step).
    verbose : int
        Exudyn verbose mode.
    """
    import exudyn as exu

    sv = params.solver
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.startTime = float(t_start_s)
    ti.endTime = float(t_end_s)
    ti.numberOfSteps = max(1, int(round((t_end_s - t_start_s) / sv.step_s)))
    ti.newton.relativeTolerance = sv.newton_rel_tol
    ti.newton.absoluteTolerance = sv.newton_abs_tol
    ti.newton.maxIterations = sv.newton_max_iterations
    ti.newton.modifiedNewtonContractivity = sv.newton_contractivity
    ti.newton.useModifiedNewton = True
    ti.generalizedAlpha.spectralRadius = sv.spectral_radius
    ti.verboseMode = int(verbose)
    ti.stepInformation = 0 if not verbose else ti.stepInformation
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = sv.step_s if sensor_period_s is None else float(sensor_period_s)
    ss.show.computationTime = False
    ss.linearSolver.reuseAnalyzedPattern = True
    ti.minimumStepSize = sv.step_s * sv.min_step_fraction
    return ss
