"""Pure build of the complete multibody model: shaft, forward support, loads, drive, stern bearing.

:func:`build_multibody` creates a fresh ``exudyn.SystemContainer`` with one
``MainSystem`` and adds the shaft system (:mod:`rotorbearing.multibody.shaft`) and
the stern bearing (:mod:`rotorbearing.multibody.bearing`); it does not assemble or
solve. :func:`solver_settings` makes the time-integration settings of
``params.solver`` (implicit generalized-alpha, EigenSparse, no files).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from rotorbearing._validation import ParameterError, check_choice
from rotorbearing.multibody.contact import DEFAULT_ONSET_M

__all__ = ["BEARING_MODELS", "DEFAULT_NEWTON_ABS_TOL", "DEFAULT_NEWTON_MAX_ITERATIONS", "BuiltModel", "resolve_friction_law", "build_multibody", "solver_settings"]

#: ``"contact"``: the segment contact + friction element; ``"linear"``: Exudyn's built-in
#: linear springs at the segment centres (no clearance, no friction; the speed lower bound).
BEARING_MODELS = ("contact", "linear")


@dataclass
class BuiltModel:
    """A built (not yet assembled) Exudyn model and the handles into it.

    Attributes
    ----------
    SC : exudyn.SystemContainer
    mbs : exudyn.MainSystem
    params : MultibodyParams
    shaft : ShaftSystem
    bearing : SternBearingSystem or None
        The contact element (``bearing_model="contact"``).
    linear_bearing : tuple of int
        Linear spring connectors (``bearing_model="linear"``).
    law : FrictionLaw or None
    options : dict
        The build options (for provenance).
    extra_sensors : dict
        Sensors added by the simulation driver.
    """

    SC: object
    mbs: object
    params: object
    shaft: object
    bearing: object = None
    linear_bearing: tuple = ()
    law: object = None
    options: dict = field(default_factory=dict)
    extra_sensors: dict = field(default_factory=dict)


def resolve_friction_law(name):
    """Friction law for ``params.friction_law``: ``"best"`` = the best smooth fit to Table 1, else by name."""
    from rotorbearing.friction import fit

    if name == "best":
        return fit.best_law()
    return fit.law_by_name(name)


def build_multibody(
    params,
    *,
    law=None,
    bearing_model="contact",
    friction=True,
    hold_staves=False,
    onset_m=DEFAULT_ONSET_M,
    analytic_jacobian=True,
    linear_stiffness_n_m=None,
    n_elements=None,
    supports="service",
    speed_profile=None,
    shaft_options=None,
    stave_coupling=None,
    stave_tol_v_m_s=None,
) -> BuiltModel:
    """Build the multibody model of ``params`` in a fresh SystemContainer (not assembled).

    Parameters
    ----------
    params : MultibodyParams
    law : FrictionLaw, optional
        Friction law; default from ``params.friction_law`` (:func:`resolve_friction_law`).
    bearing_model : {"contact", "linear"}
        Stern bearing as contact + friction element, or as linear springs (lower bound).
    friction : bool
        False: frictionless contact.
    hold_staves : bool
        Constrain the staves (no stave motion).
    onset_m : float
        Contact onset smoothing depth [m] (not a field of SternBearingParams).
    analytic_jacobian : bool
        Segment-space Jacobian user function for the bearing element.
    linear_stiffness_n_m : float, optional
        Per-segment stiffness of the linear springs [N/m] (``"linear"``); default the
        segment liner stiffness ``liner_stiffness_n_m2 * segment_length``.
    n_elements : int, optional
        Shaft segments (default ``params.shaft.n_elements``).
    supports, speed_profile :
        Passed to :func:`rotorbearing.multibody.shaft.add_shaft_system`.
    shaft_options : dict, optional
        Further keyword arguments of ``add_shaft_system`` (e.g. ``shaft_damping_s``).
    stave_coupling : {"monolithic", "partitioned"} or None
        None: ``params.solver.stave_coupling``. ``"monolithic"``: the staves are Exudyn coordinates, solved with the shaft in one
        implicit Newton iteration. ``"partitioned"``: the staves are integrated between
        accepted shaft steps by an adaptive sub-stepper (:mod:`rotorbearing.multibody.staves`)
        and act on the shaft through segment friction coefficients held for the next step;
        run it with :func:`rotorbearing.multibody.simulate.run_dynamic`.
    stave_tol_v_m_s : float, optional
        ``"partitioned"``: local velocity tolerance of the stave sub-steps [m/s].

    Returns
    -------
    BuiltModel
    """
    import exudyn as exu

    from rotorbearing.multibody.bearing import add_stern_bearing
    from rotorbearing.multibody.shaft import add_linear_bearing, add_shaft_system

    check_choice("bearing_model", bearing_model, BEARING_MODELS)
    stave_coupling = params.solver.stave_coupling if stave_coupling is None else stave_coupling
    if law is None and friction and bearing_model == "contact":
        law = resolve_friction_law(params.friction_law)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    shaft = add_shaft_system(mbs, params, supports=supports, speed_profile=speed_profile, n_elements=n_elements,
                             **dict(shaft_options or {}))
    options = dict(
        bearing_model=bearing_model,
        friction=bool(friction),
        hold_staves=bool(hold_staves),
        onset_m=float(onset_m),
        analytic_jacobian=bool(analytic_jacobian),
        n_elements=int(shaft.n_bodies),
        supports=supports,
        friction_law=getattr(law, "name", None),
        shaft_options=dict(shaft_options or {}),
        stave_coupling=str(stave_coupling),
    )
    check_choice("stave_coupling", stave_coupling, ("monolithic", "partitioned"))
    if stave_coupling == "partitioned":
        from rotorbearing.multibody.staves import DEFAULT_TOL_V_M_S

        options["stave_tol_v_m_s"] = float(DEFAULT_TOL_V_M_S if stave_tol_v_m_s is None else stave_tol_v_m_s)
    built = BuiltModel(SC=SC, mbs=mbs, params=params, shaft=shaft, law=law, options=options)
    if bearing_model == "contact":
        built.bearing = add_stern_bearing(
            mbs, shaft, params, law, onset_m=onset_m, friction=friction, hold_staves=hold_staves,
            analytic_jacobian=analytic_jacobian, stave_coupling=stave_coupling, stave_tol_v_m_s=stave_tol_v_m_s,
        )
    else:
        k = params.stern_bearing.liner_stiffness_n_m2 * params.segment_length_m
        k = k if linear_stiffness_n_m is None else float(linear_stiffness_n_m)
        if k <= 0.0:
            raise ParameterError(f"linear_stiffness_n_m = {k:g} must be positive")
        c = params.stern_bearing.contact_damping_ratio_s * k
        built.linear_bearing = add_linear_bearing(mbs, shaft, params.segment_centres_m(), k, c)
        options["linear_stiffness_n_m"] = k
    return built


#: Absolute Newton tolerance of the dynamic solves (Exudyn's residual norm per coordinate).
#: Exudyn's default 1e-10 lies below the round-off floor of this model (about 2e-5, from
#: the 1e10 N/m shaft joint stiffnesses), where the relative criterion stalls when a step
#: starts almost converged. Not a field of MultibodySolverSettings.
DEFAULT_NEWTON_ABS_TOL = 1e-4


#: Newton iterations per step before the step is rejected and halved (Exudyn's default 25).
#: In stave stick-slip a step that has not converged in about 10 modified-Newton iterations
#: rarely converges later; failing it early and halving the step is cheaper. Measured
#: (benchmarks/README.md): 15-25 % less wall time, results within 0.5 % (band peak 2 %);
#: 8 failed (step below the minimum). Not a field of MultibodySolverSettings.
DEFAULT_NEWTON_MAX_ITERATIONS = 12


def solver_settings(params, t_end_s, *, t_start_s=0.0, sensor_period_s=None, verbose=0,
                    newton_abs_tol=DEFAULT_NEWTON_ABS_TOL):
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
    newton_abs_tol : float
        Absolute Newton tolerance (see :data:`DEFAULT_NEWTON_ABS_TOL`).
    """
    import exudyn as exu

    sv = params.solver
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.startTime = float(t_start_s)
    ti.endTime = float(t_end_s)
    ti.numberOfSteps = max(1, int(round((t_end_s - t_start_s) / sv.step_s)))
    ti.newton.relativeTolerance = sv.newton_rel_tol
    ti.newton.absoluteTolerance = float(newton_abs_tol)
    ti.newton.maxIterations = DEFAULT_NEWTON_MAX_ITERATIONS
    ti.newton.useModifiedNewton = True
    ti.generalizedAlpha.spectralRadius = sv.spectral_radius
    ti.verboseMode = int(verbose)
    ti.stepInformation = 0 if not verbose else ti.stepInformation
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = sv.step_s if sensor_period_s is None else float(sensor_period_s)
    ss.show.computationTime = False
    ss.linearSolver.reuseAnalyzedPattern = True
    return ss
