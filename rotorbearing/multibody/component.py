"""The protocol every part of the multibody model implements.

A model is a tuple of components (:func:`rotorbearing.multibody.build.build_multibody`):
the shaft chain, its supports, the drive, the loads and the stern bearing (the contact
element or the linear-spring lower bound). :func:`~rotorbearing.multibody.build.build_multibody`,
:func:`~rotorbearing.multibody.simulate.simulate_multibody` and
:func:`~rotorbearing.multibody.static.equilibrate` only call the methods below, so a new
part (a housing, a drive train) is one new component and touches no other.

Methods (all but :meth:`Component.add` have defaults that do nothing):

``add(mbs, built) -> handle``
    Add the Exudyn items; the handle (item numbers, sensors) is stored as
    ``built.handles[component.name]``. Components are added in order, so a component
    may use the handles of those before it (the bearing uses the shaft's nodes).
``static_mode(built)``
    Context manager around the static solve (the bearing switches friction off).
``static_stages(built)``
    Callables run before each of several static solves (the bearing's continuation in
    a regularising stiffness); one solve when no component has stages.
``static_force_yz_n(built)``
    Lateral force (y, z) [N] this component exerts on the shaft at the current state:
    the static force balance of the whole model is their sum.
``static_summary(built)``
    Its part of the static result (dict).
``before_run(built, preload)``
    After the static solve, before the time integration (the staves' preload).
``set_samples(built, t0_s, rate_hz, n_samples)``
    The output sample times of the coming run (the partitioned staves record there).
``start(built, t_start_s)`` / ``post_step(built)``
    Start of the integration; a per-step hook ``f(mbs, t)`` or None (the partitioned
    staves are advanced after every accepted shaft step).
``signals(built, t, keep, ts)``
    Its signals as ``name -> (array, unit)`` at the sample times ``ts`` [s], from the
    stored steps ``t`` (``keep`` masks the stored rows that ``t`` keeps).
``run_info(built)``
    Statistics of a finished run (dict).
``run_state(built)`` / ``restore_run_state(built, state)``
    The state the component keeps outside Exudyn's coordinates (name -> array; the
    partitioned staves' displacements and velocities), and setting it as the initial state
    of the next run (:mod:`rotorbearing.multibody.run_state`). Default: none.
``divergence_check(built, factor)``
    A check ``f(mbs, t) -> message or None`` that the time integration calls every 100
    steps (a bearing: its journal leaving ``factor`` clearances), or None.
``modal_component(supports)``
    The component that stands for this one in the linear model of the modes and the
    Campbell diagram (:mod:`rotorbearing.multibody.modes`) with the support set
    ``supports`` (a :class:`~rotorbearing.multibody.supports.Supports` instance): itself
    (default; linear parts), a linearised stand-in (a contact bearing: springs of its
    segment stiffness, only on supports that ``carries_bearings``, the service supports) or
    None (left out: loads).
``coordinate_groups(built)``
    ``((node, groups), ...)``: the coordinate groups (0 axial, 1 lateral, 2 torsion) of
    the component's own nodes, for the modes' energy classification.
``signal_prefix``
    Prefix of its signal names: ``name + "."`` for every instance of the component list
    but the stern bearing; "" for the fixed parts and the stern bearing, whose signals
    keep their established names (``normal_force``, ``stave_x``, ...). Two components
    giving the same (prefixed) name is an error.

Instances of the component list are built from their records by
``cls.from_record(record, params, law=..., friction=...)``
(:mod:`rotorbearing.multibody.registry`).
"""

from __future__ import annotations

import contextlib

import numpy as np

__all__ = ["Component", "stored", "interp_columns", "journal_displacement_check"]


def stored(mbs, sensor, keep=None):
    """Stored sensor data (first column time) as a float array, rows masked by ``keep``."""
    data = np.asarray(mbs.GetSensorStoredData(sensor), dtype=float)
    return data if keep is None else data[keep]


def interp_columns(ts, t, arr):
    """Linear interpolation of every column of ``arr`` (first axis time ``t``) at ``ts``."""
    arr = np.asarray(arr, dtype=float)
    a2 = arr.reshape(len(t), -1)
    out = np.stack([np.interp(ts, t, a2[:, j]) for j in range(a2.shape[1])], axis=-1)
    return out.reshape((len(ts),) + arr.shape[1:])


def journal_displacement_check(node, limit_m, factor, label=""):
    """A divergence check: the lateral displacement of ``node`` beyond ``limit_m`` [m] (``factor`` clearances).

    Returns ``f(mbs, t) -> message or None`` (the message names ``label``, the displacement and t).
    """
    import math

    def check(mbs, t):
        import exudyn as exu

        q = mbs.GetNodeOutput(node, exu.OutputVariableType.Coordinates)
        e = math.hypot(q[1], q[2])
        if e > limit_m:
            return f"{label}journal displacement {e:.3g} m exceeds {factor:g} x clearance at t = {t:.6g} s"
        return None

    return check


class Component:
    """Base class of the model's components (see the module docstring for the protocol).

    Attributes
    ----------
    name : str
        Key of the component's handle in ``BuiltModel.handles``.
    """

    name = "component"

    def add(self, mbs, built):  # pragma: no cover - every component implements it
        raise NotImplementedError

    def static_mode(self, built):
        return contextlib.nullcontext()

    def static_stages(self, built):
        return ()

    def static_force_yz_n(self, built):
        return np.zeros(2)

    def static_summary(self, built):
        return {}

    def before_run(self, built, *, preload=True):
        return {}

    def set_samples(self, built, t0_s, rate_hz, n_samples):
        return None

    def start(self, built, t_start_s):
        return None

    def post_step(self, built):
        return None

    def signals(self, built, t, keep, ts):
        return {}

    def run_info(self, built):
        return {}

    def run_state(self, built):
        return {}

    def restore_run_state(self, built, state):
        return None

    @property
    def signal_prefix(self):
        return ""

    def divergence_check(self, built, factor):
        return None

    def modal_component(self, supports):
        return self

    def coordinate_groups(self, built):
        return ()
