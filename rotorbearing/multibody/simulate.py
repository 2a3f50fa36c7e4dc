"""Time simulation of the multibody model: start-up from static equilibrium, recorded window.

Sequence of :func:`simulate_multibody`: build the model (:mod:`rotorbearing.multibody.build`),
find the static equilibrium at rest (:func:`rotorbearing.multibody.static.equilibrate`,
friction off), then integrate with implicit generalized-alpha from t = 0 (the speed
ramps up from rest over ``ramp_s``) to ``t_end_s`` (default ``ramp_s + settle_s +
record_s``). Sensors are stored in memory at every step; every component gives its signals at the
sample times ``operating.sample_rate_hz`` over the recorded window ``[ramp_s + settle_s,
t_end_s]`` (:meth:`rotorbearing.multibody.component.Component.signals`): the stern bearing
recomputes its contact quantities from the stored node states with the same compiled law
and interpolates them, its partitioned staves are sampled by the sub-stepper itself.

Signals (first axis time; n_seg segments, n_st staves):
``journal_y``, ``journal_z`` (n, n_seg): journal-centre displacement relative to the bore
centre at the segment centres (the eccentricity vector) [m]; ``journal_y_mid``,
``journal_z_mid`` (n,): the same at mid-bearing; ``eccentricity`` (n, n_seg);
``normal_force`` (n, n_seg) and ``normal_force_total`` (n,) [N]; ``sliding_speed``,
``friction_coefficient`` (signed), ``friction_force`` (n, n_seg) (force on the stave along
t, see :mod:`rotorbearing.multibody.contact_law`); ``friction_torque`` (n,): the bearing's
braking torque ``sum F_f R`` [N m]; ``stave_x``, ``stave_v``, ``stave_a`` (n, n_st);
``drive_torque`` (n,): torque the drive delivers to the shaft about +x [N m] (with
``drive.model = "train"`` also ``motor_speed`` [rad/s] and ``motor_torque`` [N m],
:data:`rotorbearing.multibody.drive_train.DRIVE_TRAIN_SIGNAL_UNITS`);
``forward_bearing_force`` (n, 2): force of the forward support on the shaft (y, z) [N];
``spin_rate`` (n,): angular velocity of the aft shaft segment about x [rad/s]. The sliding
speed uses the actual spin rate of the shaft segment carrying each contact segment (so
the torsional vibration enters it), not the imposed speed profile.

A failing solve (Exudyn exception, Newton failure below the minimum step size), a
state that is not finite or whose eccentricity exceeds ``divergence_factor`` times
the clearance, or a run that exceeds ``max_wall_s`` returns a result with status
``"failed"`` or ``"divergent"`` and ``t_fail``; no files are written. A Ctrl-C is not a
failed solve: it raises ``KeyboardInterrupt`` (:mod:`rotorbearing.interrupt`), although Exudyn
reports it as one.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from rotorbearing.console import capture_console
from rotorbearing.interrupt import interrupt_guard, interrupt_requested
from rotorbearing.io import to_jsonable
from rotorbearing.multibody.bearing_object import SIGNAL_UNITS as _BEARING_UNITS
from rotorbearing.multibody.component import stored
from rotorbearing.results import STATUS_DIVERGENT, STATUS_FAILED, STATUS_SUCCESS, SimulationResult

__all__ = ["SIGNAL_UNITS", "simulate_multibody", "run_dynamic", "collect_signals"]

#: Units of the signals of :func:`simulate_multibody` with the default components (the imposed
#: drive; the drive train adds :data:`rotorbearing.multibody.drive_train.DRIVE_TRAIN_SIGNAL_UNITS`).
SIGNAL_UNITS = {
    "journal_y": "m",
    "journal_z": "m",
    "journal_y_mid": "m",
    "journal_z_mid": "m",
    **{k: v for k, v in _BEARING_UNITS.items() if k not in ("journal_y", "journal_z")},
    "drive_torque": "N m",
    "forward_bearing_force": "N",
    "spin_rate": "rad/s",
}


def _stored_times(built):
    """Strictly increasing stored sensor times [s] and the mask of the stored rows they keep."""
    t = stored(built.mbs, built.shaft.sensors["aft_angular_velocity"])[:, 0]
    # the solver may store the last step twice; keep strictly increasing times
    keep = np.concatenate([[True], np.diff(t) > 0.0]) if len(t) else np.zeros(0, dtype=bool)
    return t[keep], keep


def collect_signals(built, t_samples=None):
    """Signals of a finished run at all stored steps, or at ``t_samples`` [s], from every component.

    Returns
    -------
    t : ndarray
    signals : dict of str -> ndarray
        Per-segment signals have shape (n, n_seg), stave signals (n, n_staves),
        ``forward_bearing_force`` (n, 2) with columns (y, z). The signals of the instances of
        the component list other than the stern bearing are prefixed with their name
        (``"tmd.displacement_z"``); a name given twice raises ValueError.
    units : dict of str -> str
    """
    t, keep = _stored_times(built)
    ts = t if t_samples is None else np.asarray(t_samples, dtype=float)
    signals, units = {}, {}
    for c in built.components:
        prefix = c.signal_prefix
        for short, (arr, unit) in c.signals(built, t, keep, ts).items():
            name = prefix + short
            if name in signals:
                raise ValueError(f"two components give the signal {name!r} (the second is {c.name!r})")
            signals[name], units[name] = arr, unit
    return ts, signals, units


def run_dynamic(built, t_end_s, *, t_start_s=0.0, max_wall_s=None, divergence_factor=20.0, progress=False,
                timers=False):
    """Integrate an assembled, equilibrated model from ``t_start_s`` to ``t_end_s``.

    Parameters
    ----------
    built : BuiltModel
        Assembled contact model with its initial state set.
    t_end_s, t_start_s : float
        Time span [s].
    max_wall_s : float, optional
        Wall-clock limit [s].
    divergence_factor : float
        Divergence when a bearing's journal displacement exceeds this many of its clearances
        (each component's :meth:`~rotorbearing.multibody.component.Component.divergence_check`).
    progress : bool
        tqdm progress bar.
    timers : bool
        Let Exudyn time its parts (printed, and returned in ``info["timers_s"]``).

    Returns
    -------
    dict
        ``status``, ``message``, ``t_fail``, ``wall_s``, solver statistics.
    """
    import exudyn as exu

    from rotorbearing.multibody.build import solver_settings

    mbs, params = built.mbs, built.params
    ss = solver_settings(params, t_end_s, t_start_s=t_start_s)
    ss.show.computationTime = bool(timers)
    state = {"status": STATUS_SUCCESS, "message": "", "t": t_start_s, "next": t_start_s}
    t_wall0 = time.perf_counter()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=100, desc="multibody", unit="%")
    mbs.SetPreStepUserFunction(_pre_step_hook(built, state, divergence_factor, max_wall_s, t_wall0, bar,
                                              (t_start_s, t_end_s)))
    for c in built.components:
        c.start(built, t_start_s)
    hooks = [h for h in (c.post_step(built) for c in built.components) if h is not None]
    if len(hooks) == 1:
        mbs.SetPostStepUserFunction(hooks[0])
    elif hooks:
        def post_step(mbs_, t):
            return all([h(mbs_, t) for h in hooks])

        mbs.SetPostStepUserFunction(post_step)
    ok = False
    try:
        ok = bool(mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.GeneralizedAlpha))
    except Exception as exc:  # noqa: BLE001 - any solver failure becomes a failed result
        if interrupt_requested():  # Exudyn turned a Ctrl-C in a user function into a solver error
            raise KeyboardInterrupt from None
        if state["status"] == STATUS_SUCCESS:
            state.update(status=STATUS_FAILED, message=f"Exudyn solver error: {exc}")
    finally:
        if bar is not None:
            bar.close()
        mbs.SetPreStepUserFunction(0)
        if hooks:
            mbs.SetPostStepUserFunction(0)
    wall = time.perf_counter() - t_wall0
    info = _solver_info(mbs, timers)
    t_reached = float(mbs.systemData.GetTime())
    if state["status"] == STATUS_SUCCESS and (not ok or t_reached < t_end_s - 0.5 * params.solver.step_s):
        state.update(status=STATUS_FAILED, message=f"solver stopped at t = {t_reached:.6g} s (Newton failure)")
    t_fail = None if state["status"] == STATUS_SUCCESS else t_reached
    for c in built.components:
        info.update(c.run_info(built))
    return {"status": state["status"], "message": state["message"] or "completed", "t_fail": t_fail,
            "wall_s": wall, "info": info}


def _pre_step_hook(built, state, divergence_factor, max_wall_s, t_wall0, bar, span_s):
    """:func:`run_dynamic`'s pre-step function: every 100 steps, the non-finite check of the aft shaft
    node, the components' divergence hooks, the wall-time limit and the progress bar (``state`` is
    updated with the status and message of a stop)."""
    import exudyn as exu

    checks = [f for f in (c.divergence_check(built, divergence_factor) for c in built.components) if f is not None]
    n0 = built.shaft.node_numbers[-1]  # the aft segment
    every_s = 100.0 * built.params.solver.step_s
    t0, span = span_s[0], max(span_s[1] - span_s[0], 1e-300)

    def pre_step(mbs_, t):
        state["t"] = t
        if t >= state["next"]:
            state["next"] = t + every_s
            q = mbs_.GetNodeOutput(n0, exu.OutputVariableType.Coordinates)
            if not np.all(np.isfinite(q)):
                state.update(status=STATUS_DIVERGENT, message=f"non-finite state at t = {t:.6g} s")
                return False
            for check in checks:  # the components' hooks (a bearing: its journal beyond the clearances)
                message = check(mbs_, t)
                if message is not None:
                    state.update(status=STATUS_DIVERGENT, message=message)
                    return False
            if max_wall_s is not None and time.perf_counter() - t_wall0 > max_wall_s:
                state.update(status=STATUS_FAILED, message=f"wall-time limit {max_wall_s:g} s reached at t = {t:.6g} s")
                return False
            if bar is not None:
                bar.n = int(100 * (t - t0) / span)
                bar.refresh()
        return True

    return pre_step


def _solver_info(mbs, timers):
    """Statistics of the dynamic solver of ``mbs`` (steps, Newton iterations, ...; Exudyn's timers)."""
    solver = mbs.sys.get("dynamicSolver") if hasattr(mbs, "sys") else None
    if solver is None:
        return {}
    it = solver.it
    info = {
        "steps": int(it.currentStepIndex),
        "newton_iterations": int(it.newtonStepsCount),
        "jacobian_updates": int(it.newtonJacobiCount),
        "rejected_modified_newton_steps": int(it.rejectedModifiedNewtonSteps),
        "final_step_size_s": float(it.currentStepSize),
    }
    if timers:
        tm = solver.timer
        info["timers_s"] = {k: float(getattr(tm, k)) for k in dir(tm)
                            if not k.startswith("_") and isinstance(getattr(tm, k), float)}
    return info


@interrupt_guard()
def simulate_multibody(params, *, t_end_s=None, progress=False, law=None, max_wall_s=None, preload=True,
                       extra_components=(), initial_state=None):
    """Simulate the shaft in its stern bearing and return the sampled signals.

    Parameters
    ----------
    params : MultibodyParams
    t_end_s : float, optional
        End time [s]; default ``ramp_s + settle_s + record_s``. The recorded window
        starts at ``min(ramp_s + settle_s, t_end_s)``.
    progress : bool
        Show a progress bar (tqdm, stderr).
    law : FrictionLaw, optional
        Friction law (default from ``params.friction_law``).
    max_wall_s : float, optional
        Wall-clock limit [s]; the run stops with status "failed" beyond it.
    preload : bool
        For a run that starts at speed (``ramp_s = 0``): start in steady sliding
        (:func:`rotorbearing.multibody.steady_sliding.bring_to_steady_sliding`: the staves at their
        friction deflection, the journal where contact and friction balance at the spin, the bent shaft's
        steady tilt rates; ``info["steady_sliding_start"]``; the run fails if it does not converge). False
        starts from the equilibrium at rest with the spin and the staves at rest, so the friction force
        steps onto them at t = 0. Before 2026-12-18 (eighth session) True only preloaded the staves, from
        a static solve that felt the spin's velocities (see :func:`static_from`).
    extra_components : sequence of Component
        Further parts of the model (:func:`rotorbearing.multibody.build.build_multibody`).
    initial_state : RunState, optional
        With ``operating.start = "previous"`` (and only then): start from this state (the final
        state of a previous run of the same model,
        ``result.final_state``; :mod:`rotorbearing.multibody.run_state`) instead of the static
        equilibrium at rest: the drive reference continues from the state's angle and speed to
        ``operating.speed_rpm`` over ``ramp_s`` (:class:`~rotorbearing.multibody.drive.ContinuedProfile`)
        and the staves are not preloaded. The static equilibrium is still solved (from the
        state, as starting guess) for ``info["static"]``; ``settings["initial_state"]`` records
        the hand-over.

    Returns
    -------
    SimulationResult
        Signals listed in :data:`SIGNAL_UNITS`; ``final_state`` the state at the end of a
        successful run (None otherwise); ``info`` holds the static state,
        solver statistics, ``seconds_per_simulated_second`` and, when Exudyn printed
        anything, ``console`` (its output, captured from file descriptor 1 so that it does not
        mix with a progress bar or a notebook's output; :mod:`rotorbearing.console`).
    """
    with capture_console(fds=(1,)) as console:  # Exudyn prints to fd 1 from C++
        res = _simulate(params, t_end_s=t_end_s, progress=progress, law=law, max_wall_s=max_wall_s, preload=preload,
                        extra_components=extra_components, initial_state=initial_state)
    if console.text:
        res.info["console"] = console.text
    return res


def at_rest(state):
    """``state`` (a RunState) with its second-order velocities zero (``ode2_t``): a static solve's guess."""
    from rotorbearing.multibody.run_state import SYSTEM_STATE_PARTS

    parts = list(state.system_state)
    k = SYSTEM_STATE_PARTS.index("ode2_t")
    parts[k] = np.zeros_like(np.asarray(parts[k], dtype=float))
    return dataclasses.replace(state, system_state=tuple(parts))


def static_from(built, initial_state=None):
    """Static equilibrium of the assembled model ``built`` (in place), solved from ``initial_state``.

    The previous run's state is only the starting guess of the static solve (its spin angles continue);
    the solution does not depend on it. The guess is taken at rest, its velocities zero: the equilibrium
    is at rest, and Exudyn's static solver evaluates the forces at the velocities it is given, so that
    the velocity-dependent forces (the liner's contact damping, the water film, every damper) of a
    moving guess would otherwise enter the static solution (the water film did: under 0.2 MPa it moved the
    static bearing force of a run-down's later speeds from 28.2 kN to up to 38 kN, and at 43 rpm the solve
    failed; the contact damping moved the segment forces by up to 0.6 %, and a whirling guess made Newton
    fail). Far from equilibrium (a guess whose positions alone are far off)
    Newton can fail from there, so the solve is repeated from the assembled configuration, the guess
    every run from rest converges from, and the result says so
    (``StaticResult.retried_from_assembled``).

    Parameters
    ----------
    built : BuiltModel
        Assembled, not yet solved.
    initial_state : RunState, optional
        The guess; None: the assembled configuration (at rest too; its velocities, the spin of a start at
        speed, are given back afterwards).

    Returns
    -------
    StaticResult
    """
    from rotorbearing.multibody.run_state import capture_run_state, restore_run_state
    from rotorbearing.multibody.static import equilibrate

    assembled = capture_run_state(built, 0.0, configuration="Initial")
    if initial_state is None:
        return _static_at_rest(built, assembled)
    restore_run_state(built, at_rest(initial_state))
    static = equilibrate(built)
    if static.converged:
        return static
    restore_run_state(built, assembled)
    return dataclasses.replace(_static_at_rest(built, assembled), retried_from_assembled=True)


def _static_at_rest(built, assembled):
    """:func:`equilibrate` from the assembled state ``assembled`` (a RunState) taken at rest, then its
    velocities given back to the solution (a run that starts at speed, ``ramp_s = 0``, starts spinning from
    the equilibrium at rest; :func:`simulate_multibody` then brings it to steady sliding). Before
    (to 2026-12-18), a start at speed solved the static problem with the assembled spin, whose sagging
    shaft, its rotating tilts without their steady rates, whirls the journal at the spin: the water film
    resisted that whirl in the solve (under 0.2 MPa at 489 rpm the journal sat 5.7 um aside with the 0.25 mm
    clearance, and with 0.1 mm Newton failed), and the force balance, read after it with friction on, showed
    the spin's friction as a 12 % residual. A state already at rest is solved as it is (the runs from rest,
    bit for bit)."""
    from rotorbearing.multibody.run_state import SYSTEM_STATE_PARTS, capture_run_state, restore_run_state
    from rotorbearing.multibody.static import equilibrate

    k = SYSTEM_STATE_PARTS.index("ode2_t")
    velocities = np.asarray(assembled.system_state[k], dtype=float)
    if not np.any(velocities):
        return equilibrate(built)
    restore_run_state(built, at_rest(assembled))
    static = equilibrate(built)
    solved = capture_run_state(built, 0.0, configuration="Initial")
    parts = list(solved.system_state)
    parts[k] = velocities
    restore_run_state(built, dataclasses.replace(solved, system_state=tuple(parts)))
    return static


def _simulate(params, *, t_end_s, progress, law, max_wall_s, preload, extra_components, initial_state=None):
    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.multibody.run_state import capture_run_state, restore_run_state

    op = params.operating
    t_rec0 = op.ramp_s + op.settle_s
    t_end_s = float(t_rec0 + op.record_s if t_end_s is None else t_end_s)
    t_rec0 = min(t_rec0, t_end_s)
    wall0 = time.perf_counter()
    settings = {
        "integrator": "generalized-alpha",
        "linear_solver": "EigenSparse",
        **dataclasses.asdict(params.solver),
        "t_end_s": t_end_s,
        "record_start_s": t_rec0,
        "sample_rate_hz": op.sample_rate_hz,
        "sensor_period_s": params.solver.step_s,
    }
    if (initial_state is not None) != (op.start == "previous"):
        from rotorbearing._validation import ParameterError

        raise ParameterError(f"operating.start = {op.start!r} " + (
            "needs the previous run's final state (initial_state; a run-down: rotorbearing.case.rundown)"
            if initial_state is None else "refuses an initial_state (set operating.start = \"previous\")"))
    profile = None
    if initial_state is not None:
        from rotorbearing.multibody.drive import continued_profile

        profile = continued_profile(op, initial_state.drive_speed_rad_s, initial_state.drive_angle_rad)
        settings["initial_state"] = {"from": "previous run", "drive_speed_rad_s": initial_state.drive_speed_rad_s,
                                     "drive_angle_rad": initial_state.drive_angle_rad}
    built = build_multibody(params, law=law, extra=extra_components, speed_profile=profile)
    settings["build"] = to_jsonable(built.options)
    built.mbs.Assemble()
    static = static_from(built, initial_state)
    info = {"static": static.to_dict()}
    if initial_state is not None:
        restore_run_state(built, initial_state)
    from rotorbearing.multibody.drive import start_spin_rad_s

    omega0 = start_spin_rad_s(built)
    sliding = None
    if initial_state is None and preload and omega0 > 0.0 and static.converged and built.bearing is not None:
        from rotorbearing.multibody.steady_sliding import bring_to_steady_sliding

        sliding = bring_to_steady_sliding(built, omega0)  # a start at speed: from steady sliding
        info["steady_sliding_start"] = sliding
    for c in built.components:
        info.update(c.before_run(built, preload=preload and initial_state is None))
    failed = ("static equilibrium did not converge" if not static.converged else
              "steady sliding at the start speed did not converge" if sliding is not None and not sliding["converged"]
              else None)
    if failed:
        return SimulationResult(
            t=np.zeros(0), signals={}, units=dict(SIGNAL_UNITS), status=STATUS_FAILED,
            message=failed, t_fail=0.0, params=to_jsonable(params),
            settings=settings, info=info, wall_time_s=time.perf_counter() - wall0)
    n_samples = int(math.floor((t_end_s - t_rec0) * op.sample_rate_hz + 1e-9)) + 1
    for c in built.components:
        c.set_samples(built, t_rec0, op.sample_rate_hz, n_samples)
    run = run_dynamic(built, t_end_s, max_wall_s=max_wall_s, progress=progress)
    info.update(run["info"])
    info["dynamic_wall_s"] = run["wall_s"]
    info["seconds_per_simulated_second"] = run["wall_s"] / max(t_end_s, 1e-300)
    try:
        t_all, _ = _stored_times(built)
        t_last = float(t_all[-1]) if len(t_all) else 0.0
        n = int(math.floor((min(t_end_s, t_last) - t_rec0) * op.sample_rate_hz + 1e-9)) + 1
        ts = t_rec0 + np.arange(max(n, 0)) / op.sample_rate_hz
        ts, signals, units = collect_signals(built, ts)
    except Exception as exc:  # noqa: BLE001
        return SimulationResult(
            t=np.zeros(0), signals={}, units=dict(SIGNAL_UNITS), status=STATUS_FAILED,
            message=f"reading the results failed: {exc}", t_fail=run["t_fail"], params=to_jsonable(params),
            settings=settings, info=info, wall_time_s=time.perf_counter() - wall0)
    status, message = run["status"], run["message"]
    if status == STATUS_SUCCESS and not all(np.all(np.isfinite(v)) for v in signals.values()):
        status, message = STATUS_DIVERGENT, "non-finite values in the recorded signals"
    final = capture_run_state(built, float(built.mbs.systemData.GetTime())) if status == STATUS_SUCCESS else None
    return SimulationResult(
        t=ts, signals=signals, units=units, status=status, message=message, t_fail=run["t_fail"],
        params=to_jsonable(params), settings=settings, info=info, wall_time_s=time.perf_counter() - wall0,
        final_state=final)
