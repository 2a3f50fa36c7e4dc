"""The state a run hands over to the next: Exudyn's system state, the components' own state, the drive.

A run-down (:func:`rotorbearing.case.rundown.run_rundown`) starts each speed from the final
state of the previous one. That state is

- Exudyn's system state, ``mbs.systemData.GetSystemState()`` (exudyn 1.13.6:
  ``[ODE2 coordinates, ODE2 velocities, ODE1 coordinates, AE coordinates, data coordinates]``):
  the shaft, the drive's hub (motor), the housing, the monolithic staves, any further component
  with Exudyn coordinates;
- the state the components keep in Python (:meth:`rotorbearing.multibody.component.Component.run_state`):
  the partitioned staves' displacements and velocities (their accelerations and friction
  coefficients follow from them and the shaft state at the start, as after a static solve);
- the drive reference at the end: its angle and speed, from which the next run's
  :class:`~rotorbearing.multibody.drive.ContinuedProfile` starts (the imposed drive's constraint
  and the drive train's controller integral, ``i (phi_ref - psi)``, continue without a jump, and
  so does the unbalance, which turns with the reference angle).

The next run restarts its clock at t = 0 (its record window keeps its meaning,
``[ramp_s + settle_s, ...]``): the model is autonomous but for the drive reference, which the
continued profile shifts. Not handed over: the generalized-alpha algorithmic accelerations
(Exudyn computes consistent initial accelerations at the start of each run) and the stave
sub-stepper's step-size history (it restarts from the shaft step) and the last shaft step length
over which the staves' reaction on a bearing housing is predicted (0 at a start): they change the
next steps at the level of the integration error, not the state. Accelerations are no state: at
the restart the housing's acceleration differs from the previous run's last one by about 2 %
(measured, 141 rpm zero load), positions and velocities are continuous to round-off.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rotorbearing._validation import ParameterError

__all__ = ["RunState", "capture_run_state", "restore_run_state", "SYSTEM_STATE_PARTS"]

#: The parts of Exudyn's system state list, in its order (exudyn 1.13.6, ``SystemData.GetSystemState``).
SYSTEM_STATE_PARTS = ("ode2", "ode2_t", "ode1", "ae", "data")


@dataclass(frozen=True, eq=False)
class RunState:
    """The final state of a run (module docstring).

    Attributes
    ----------
    system_state : tuple of ndarray
        Exudyn's system state, the parts of :data:`SYSTEM_STATE_PARTS`.
    components : dict
        Component name -> its Python state (name -> ndarray).
    drive_angle_rad : float
        Drive reference angle at the end of the run [rad].
    drive_speed_rad_s : float
        Drive reference speed at the end of the run [rad/s].
    t_s : float
        Time the run reached [s] (its own clock).
    """

    system_state: tuple
    components: dict = field(default_factory=dict)
    drive_angle_rad: float = 0.0
    drive_speed_rad_s: float = 0.0
    t_s: float = 0.0

    def max_abs_difference(self, other) -> dict:
        """Largest absolute difference per part to ``other`` (``ode2`` ... ``data``, each component's
        arrays as ``"name.key"``, ``drive_angle_rad``, ``drive_speed_rad_s``); ValueError if the shapes differ."""
        out = {}
        for name, a, b in zip(SYSTEM_STATE_PARTS, self.system_state, other.system_state):
            out[name] = _max_diff(a, b, name)
        for cname in sorted(set(self.components) | set(other.components)):
            mine, theirs = self.components.get(cname, {}), other.components.get(cname, {})
            for key in sorted(set(mine) | set(theirs)):
                out[f"{cname}.{key}"] = _max_diff(mine.get(key), theirs.get(key), f"{cname}.{key}")
        out["drive_angle_rad"] = abs(self.drive_angle_rad - other.drive_angle_rad)
        out["drive_speed_rad_s"] = abs(self.drive_speed_rad_s - other.drive_speed_rad_s)
        return out


def _max_diff(a, b, name):
    if a is None or b is None or np.shape(a) != np.shape(b):
        raise ValueError(f"run states differ in the shape of {name}: {np.shape(a)} and {np.shape(b)}")
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b)))) if np.size(a) else 0.0


def _system_state(mbs, configuration):
    import exudyn as exu

    cfg = getattr(exu.ConfigurationType, configuration)
    return tuple(np.array(v, dtype=float) for v in mbs.systemData.GetSystemState(configuration=cfg))


def capture_run_state(built, t_s, configuration="Current") -> RunState:
    """The state of ``built`` at the end of a run (or of ``configuration``, e.g. ``"Initial"``).

    Parameters
    ----------
    built : BuiltModel
        Assembled model.
    t_s : float
        Time of that state on the run's clock [s] (the drive reference is read there).
    configuration : str
        Exudyn configuration of the system state (``"Current"``: the end of a run).
    """
    drive = built.handles.get("drive")
    speed = getattr(drive, "speed", None)
    comps = {}
    for c in built.components:
        part = c.run_state(built)
        if part:
            comps[c.name] = {k: np.array(v, dtype=float) for k, v in part.items()}
    return RunState(system_state=_system_state(built.mbs, configuration), components=comps,
                    drive_angle_rad=float(speed.angle(float(t_s))) if speed is not None else 0.0,
                    drive_speed_rad_s=float(speed.omega(float(t_s))) if speed is not None else 0.0, t_s=float(t_s))


def restore_run_state(built, state: RunState) -> None:
    """Make ``state`` the initial state of the assembled model ``built`` (Exudyn's Initial configuration,
    and every component's Python state).

    Raises
    ------
    ParameterError
        ``state`` is not a RunState, or does not fit the model (another number of coordinates in a
        part of the system state, or a component's state missing or of another shape): a state is
        handed over between runs of the same model only (the speed, the protocol and the record
        window may differ).
    """
    import exudyn as exu

    if not isinstance(state, RunState):
        raise ParameterError(f"initial_state must be a RunState (capture_run_state), got {type(state).__name__}")
    now = _system_state(built.mbs, "Initial")
    for name, a, b in zip(SYSTEM_STATE_PARTS, state.system_state, now):
        if np.shape(a) != np.shape(b):
            raise ParameterError(f"initial_state does not fit this model: its {name} part has {np.size(a)} "
                                 f"coordinates, the model {np.size(b)} (hand a state over between runs of the "
                                 "same model only)")
    built.mbs.systemData.SetSystemState([np.asarray(v, dtype=float) for v in state.system_state],
                                        configuration=exu.ConfigurationType.Initial)
    for c in built.components:
        mine = c.run_state(built)
        if mine:
            given = state.components.get(c.name)
            if given is None or set(given) != set(mine) or any(np.shape(given[k]) != np.shape(mine[k]) for k in mine):
                raise ParameterError(f"initial_state does not fit this model: component {c.name!r} keeps "
                                     f"{ {k: np.shape(v) for k, v in mine.items()} }, the state has "
                                     f"{None if given is None else {k: np.shape(v) for k, v in given.items()} }")
            c.restore_run_state(built, given)
