"""The stern bearing in Exudyn: contact segments, friction and staves in one element.

All segments are evaluated together by one ``ObjectGenericODE2`` whose nodes are the
shaft's rigid-body nodes that carry the segment centres plus one ``NodeGenericODE2``
(1 coordinate) per stave. The stave mass, stiffness and damping are the element's
constant matrices; the contact and friction law is its force user function. Force,
Jacobian, stave inputs and the post-processing of recorded states are the compiled
kernels of :mod:`rotorbearing.kernels.bearing` (numba), built from the one segment
kinematics and contact law of :mod:`rotorbearing.kernels.contact` and the friction kernel
of the law. The Jacobian has the exact derivatives of the segment law with respect to
the segment inputs (e, e_dot, Omega, v_stave), mapped to the node coordinates with the
kinematic Jacobians (the rotation-dependence of the lever arms times the force, a small
geometric term, is left out: the residual is exact, only Newton's convergence rate
depends on the Jacobian). Exudyn's own numerical Jacobian of the same element was 10x
slower (see benchmarks/README.md).

Kinematics. A segment centre sits on the shaft axis at local offset ``a`` from the
body reference point of node j: ``p = p_j + R_j a``, ``v = v_j + omega_j x (R_j a)``.
The spin rate used in the sliding speed is the body's actual angular velocity about
+x (``omega_j . e_x``), so the torsional vibration of the shaft enters the sliding
speed. Generalised forces of a force F at p and a torque T about x:
``Q_pos = F``, ``Q_rot = G_j^T (R_j a x F + T e_x)`` with ``omega = G theta_dot``.

Node types: the kernels need ``RigidBodyRxyz`` (Tait-Bryan xyz) nodes, which the shaft of
:mod:`rotorbearing.multibody.shaft` uses.
"""

from __future__ import annotations

import numpy as np

from rotorbearing.multibody.bearing_build import (
    STAVE_COUPLINGS,
    BearingKernel,
    SternBearingSystem,
    add_stern_bearing,
    add_stern_bearing_at,
    bore_centres_m,
)
from rotorbearing.multibody.component import Component, interp_columns, journal_displacement_check, stored

__all__ = [
    "STAVE_COUPLINGS",
    "K_REG_SEQUENCE",
    "SternBearing",
    "SternBearingSystem",
    "BearingKernel",
    "bearing_state_now",
    "add_stern_bearing",
    "add_stern_bearing_at",
    "bore_centres_m",
    "evaluate_bearing",
]


def evaluate_bearing(bearing: SternBearingSystem, q_nodes, q_t_nodes, stave_v, housing=None):
    """Contact state from recorded node coordinates (vectorised over time).

    Parameters
    ----------
    bearing : SternBearingSystem
    q_nodes, q_t_nodes : ndarray (n_t, n_nodes, nc)
        Displacement coordinates (without reference) and velocities of the shaft nodes.
    stave_v : ndarray (n_t, n_staves)
        Stave velocities [m/s].
    housing : (ndarray (n_t, 2), ndarray (n_t, 2)) or None
        Housing displacement [m] and velocity [m/s] (None: fixed bore).

    Returns
    -------
    ContactState
        With leading time axis, e.g. ``normal_force_n`` of shape (n_t, n_seg).
    """
    ev = bearing.user_function
    n_t = np.shape(q_nodes)[0]
    if bearing.stave_stepper is not None and np.size(stave_v) == 0:
        # partitioned staves have no Exudyn nodes: the current sub-stepper velocities
        stave_v = np.tile(np.asarray(bearing.stave_stepper.v, dtype=float), (n_t, 1))
    q = np.concatenate([np.reshape(q_nodes, (n_t, -1)), np.zeros((n_t, ev.n_staves))], axis=1)
    q_t = np.concatenate([np.reshape(q_t_nodes, (n_t, -1)), np.reshape(stave_v, (n_t, ev.n_staves))], axis=1)
    return ev.state(q, q_t, housing)


def bearing_state_now(built, configuration="Current", name="stern_bearing"):
    """ContactState of the contact bearing ``name`` at the current (or initial) state of ``built``."""
    import exudyn as exu

    cfg = getattr(exu.ConfigurationType, configuration)
    mbs, br = built.mbs, built.handles[name]
    OVT = exu.OutputVariableType
    q = np.array([mbs.GetNodeOutput(n, OVT.Coordinates, configuration=cfg) for n in br.shaft_nodes])
    qt = np.array([mbs.GetNodeOutput(n, OVT.Coordinates_t, configuration=cfg) for n in br.shaft_nodes])
    sv = np.array([np.ravel(mbs.GetNodeOutput(n, OVT.Coordinates_t, configuration=cfg))[0] for n in br.stave_nodes])
    housing = None
    if br.housing_node is not None:
        housing = tuple(np.asarray(mbs.GetNodeOutput(br.housing_node, ovt, configuration=cfg), dtype=float)[None]
                        for ovt in (OVT.Coordinates, OVT.Coordinates_t))
    return evaluate_bearing(br, q[None], qt[None], sv[None], housing)


#: Regularising stiffness sequence of the static solve, as fractions of the segment liner stiffness.
K_REG_SEQUENCE = (1.0, 1e-2, 1e-4, 0.0)

#: Units of the stern bearing's signals.
SIGNAL_UNITS = {
    "journal_y": "m", "journal_z": "m", "eccentricity": "m", "normal_force": "N", "normal_force_total": "N",
    "sliding_speed": "m/s", "friction_coefficient": "dimensionless", "friction_force": "N",
    "friction_torque": "N m", "stave_x": "m", "stave_v": "m/s", "stave_a": "m/s^2",
}


class SternBearing(Component):
    """The stern bearing: distributed compliant contact, friction and staves (component).

    Parameters
    ----------
    params : MultibodyParams
    law : FrictionLaw or None
    friction : bool
        False: frictionless contact.

    Notes
    -----
    Static problem: without contact the journal is free in the clearance, so the static
    stiffness matrix is singular; the equilibrium is found by continuation in a
    regularising stiffness ``k_reg`` pulling every segment to the bore centre, solved for
    ``k_reg / k_seg`` = :data:`K_REG_SEQUENCE` in turn, each from the previous solution;
    the last stage has none, so the state is the equilibrium of the unmodified model.
    Friction is off during the static solve.

    Signals: journal eccentricity vector at the segments (``journal_y``, ``journal_z``),
    ``eccentricity``, ``normal_force`` (and ``normal_force_total``), ``sliding_speed``,
    ``friction_coefficient`` (signed), ``friction_force`` (on the stave along t),
    ``friction_torque`` (the braking torque ``sum F_f R``), ``stave_x``, ``stave_v``,
    ``stave_a``. The contact quantities are evaluated at the solver's steps (the shaft and
    stave states it had there) and interpolated to the sample times; the staves are the
    sub-stepper's own samples at the sample times (partitioned coupling, see
    :mod:`rotorbearing.multibody.stave_stepper`) or the Exudyn stave coordinates interpolated
    (monolithic).
    """

    name = "stern_bearing"

    def __init__(self, params, law, friction=True, name="stern_bearing"):
        self.params, self.law, self.friction, self.name = params, law, bool(friction), str(name)

    @classmethod
    def from_record(cls, record, params, *, law=None, friction=True):
        """The component of a ContactBearingParams ``record`` of ``params`` (kind ``"contact_bearing"``).

        The stern bearing with ``bearing.model = "linear"`` is the linear-spring lower bound
        (:class:`~rotorbearing.multibody.linear_bearing.LinearBearing`). ``law`` None: the
        record's own friction law (when ``friction``).
        """
        from rotorbearing.multibody.friction_law import params_friction_law
        from rotorbearing.multibody.linear_bearing import LinearBearing

        view = params.bearing_view(record)
        if record.bearing.model == "linear":
            return LinearBearing(view)
        if law is None and friction:
            law = params_friction_law(params, record)
        return cls(view, law, friction, name=record.name)

    @property
    def signal_prefix(self):
        """"" for the stern bearing (its signals keep the names the FIV analysis reads), else ``name + "."``."""
        return "" if self.name == "stern_bearing" else f"{self.name}."

    def add(self, mbs, built):
        housing = built.handles.get("housing") if self.name == "stern_bearing" else None
        return add_stern_bearing(mbs, built.handles["shaft"], self.params, self.law, friction=self.friction,
                                 housing_node=None if housing is None else housing.node)

    def divergence_check(self, built, factor):
        """Divergence when the journal at the bearing's aft segment leaves ``factor`` clearances."""
        br = built.handles[self.name]
        node = br.shaft_nodes[int(br.segment_node_index[-1])]
        label = "" if self.name == "stern_bearing" else f"{self.name}: "
        return journal_displacement_check(node, factor * self.params.stern_bearing.clearance_m, factor, label)

    def modal_component(self, supports):
        """In the linear model of the modes: its segments as linear springs (service supports only)."""
        if not supports.carries_bearings:
            return None
        from rotorbearing.multibody.linear_bearing import LinearisedBearing

        return LinearisedBearing(self.params, self.name)

    # -- static problem ------------------------------------------------------------------------
    def static_mode(self, built):
        import contextlib

        ev = built.handles[self.name].user_function

        @contextlib.contextmanager
        def frictionless():
            on = ev.friction
            ev.friction = False
            try:
                yield
            finally:
                ev.k_reg_n_m = 0.0
                ev.friction = on

        return frictionless()

    def static_stages(self, built):
        ev = built.handles[self.name].user_function

        def stage(frac):
            def set_stage():
                ev.k_reg_n_m = float(frac) * ev.cp.stiffness_n_m
                return {"k_reg_fraction": float(frac)}
            return set_stage

        return tuple(stage(f) for f in K_REG_SEQUENCE)

    def static_force_yz_n(self, built):
        return bearing_state_now(built, name=self.name).shaft_force_n[0].sum(axis=0)

    def static_summary(self, built):
        st = bearing_state_now(built, name=self.name)
        fn = st.normal_force_n[0]
        ecc = st.eccentricity_m[0]
        return {"force_n": float(fn.sum()), "force_yz_n": st.shaft_force_n[0].sum(axis=0),
                "segment_forces_n": fn, "segment_x_m": np.asarray(built.handles[self.name].segment_x_m),
                "eccentricity_m": ecc, "eccentricity_yz_m": st.normal[0] * ecc[:, None]}

    # -- dynamic run ---------------------------------------------------------------------------
    def before_run(self, built, *, preload=True):
        from rotorbearing.multibody.drive import start_spin_rad_s

        omega0 = start_spin_rad_s(built)
        if preload and omega0 > 0.0:
            return {"stave_preload_m": self.preload_staves(built, omega0).tolist()}
        return {}

    def preload_staves(self, built, omega_rad_s):
        """Set the initial stave displacements to their static friction deflection ``F_f / k_stave``
        (``k(p)`` at the stave's static pressure when ``stave.stiffness_pressure_exponent != 0``).

        For a run that starts at speed (``ramp_s = 0``), the friction force on the staves
        steps from 0 to mu(Omega R) F_n at t = 0; starting the staves at the deflection of
        that force removes the step response. ``F_f`` is evaluated with the static normal
        forces, the journal at rest and the stave at rest. Returns the displacements [m].
        """
        import exudyn as exu

        from rotorbearing.friction.base import signed_coefficient
        from rotorbearing.kernels.contact import surface_speed

        mbs, br = built.mbs, built.handles[self.name]
        fn = bearing_state_now(built, configuration="Initial", name=self.name).normal_force_n[0]
        if not br.friction or br.law is None or omega_rad_s == 0.0:
            return np.zeros(br.n_staves)
        w = surface_speed(float(omega_rad_s), br.contact.radius_m, 0.0)  # journal at rest in the bore, stave at rest
        mu = signed_coefficient(br.law, np.full(fn.shape, w), br.contact.v_reg_m_s)
        x0 = np.bincount(br.segment_stave_index, weights=mu * fn, minlength=br.n_staves) / self.params.stave_modal()[1]
        if br.stave_stepper is not None:  # k(p) at each stave's static pressure (ones for beta = 0; the
            x0 = x0 / br.stave_stepper.stiffness_factors(fn)  # monolithic coupling refuses beta != 0)
            br.stave_stepper.x[:] = x0
            return x0
        cfg = exu.ConfigurationType.Initial
        q = np.array(mbs.systemData.GetODE2Coordinates(configuration=cfg))
        ltg = mbs.systemData.GetObjectLTGODE2(br.object_number)
        for i, x in enumerate(x0):
            q[ltg[len(ltg) - br.n_staves + i]] = x
        mbs.systemData.SetODE2Coordinates(q, configuration=cfg)
        return x0

    def _slice(self, built):
        br = built.handles[self.name]
        ltg = list(built.mbs.systemData.GetObjectLTGODE2(br.object_number))
        return slice(ltg[0], ltg[0] + len(ltg)) if ltg == list(range(ltg[0], ltg[0] + len(ltg))) else ltg

    def start(self, built, t_start_s):
        import exudyn as exu

        br = built.handles[self.name]
        if br.stave_stepper is None:
            return
        sd, sl = built.mbs.systemData, self._slice(built)
        cfg = exu.ConfigurationType.Initial
        q0 = np.asarray(sd.GetODE2Coordinates(configuration=cfg))[sl]
        qt0 = np.asarray(sd.GetODE2Coordinates_t(configuration=cfg))[sl]
        br.stave_stepper.start(t_start_s, *br.user_function.stave_inputs(q0, qt0))

    def post_step(self, built):
        br = built.handles[self.name]
        if br.stave_stepper is None:
            return None
        # partitioned staves: advanced over every accepted step (the state is the converged one
        # at t); the segment friction coefficients they leave are the shaft's for its next step
        sd, sl = built.mbs.systemData, self._slice(built)
        get_q, get_qt, inputs, advance = (sd.GetODE2Coordinates, sd.GetODE2Coordinates_t,
                                          br.user_function.stave_inputs, br.stave_stepper.advance)

        def hook(mbs_, t):
            advance(t, *inputs(get_q()[sl], get_qt()[sl]))
            return True

        return hook

    def run_state(self, built):
        """The partitioned staves' displacements [m] and velocities [m/s] (the monolithic staves are
        Exudyn coordinates): what a following run starts from (:mod:`rotorbearing.multibody.run_state`)."""
        stepper = built.handles[self.name].stave_stepper
        return {} if stepper is None else {"stave_x": stepper.x.copy(), "stave_v": stepper.v.copy()}

    def restore_run_state(self, built, state):
        stepper = built.handles[self.name].stave_stepper
        if stepper is not None:  # start() derives accelerations and friction coefficients from them
            stepper.x[:], stepper.v[:] = state["stave_x"], state["stave_v"]

    def run_info(self, built):
        br = built.handles[self.name]
        info = {"user_function_calls": int(br.user_function.calls),
                "jacobian_user_function_calls": int(br.user_function.jac_calls)}
        if br.stave_stepper is not None:
            info["stave_substeps"] = dict(br.stave_stepper.stats)
        return info

    # -- signals -------------------------------------------------------------------------------
    def set_samples(self, built, t0_s, rate_hz, n_samples):
        """Let the partitioned staves record at ``t0_s + i / rate_hz`` (i < n_samples)."""
        stepper = built.handles[self.name].stave_stepper
        if stepper is not None:
            stepper.set_samples(t0_s, rate_hz, n_samples)

    def _staves(self, built, t, keep, ts):
        br = built.handles[self.name]
        if br.stave_stepper is None:
            rec = [np.stack([stored(built.mbs, s, keep)[:, 1] for s in br.stave_sensors[k]], axis=1)
                   for k in ("x", "v", "a")]
            return rec[1], tuple(interp_columns(ts, t, r) for r in rec)
        tr, xr, vr, ar = br.stave_stepper.history()
        ts_, vs_ = br.stave_stepper.step_velocities()
        v_steps = interp_columns(t, ts_, vs_)
        if len(tr) >= len(ts) and np.allclose(tr[: len(ts)], ts, rtol=0.0, atol=1e-12):
            return v_steps, (xr[: len(ts)], vr[: len(ts)], ar[: len(ts)])
        if len(tr) == 0:
            raise ValueError("the stave sub-stepper recorded no samples (set_samples before the run)")
        return v_steps, tuple(interp_columns(ts, tr, r) for r in (xr, vr, ar))

    def signals(self, built, t, keep, ts):
        br, mbs = built.handles[self.name], built.mbs
        q = np.stack([stored(mbs, s, keep)[:, 1:] for s in br.node_sensors["q"]], axis=1)
        qt = np.stack([stored(mbs, s, keep)[:, 1:] for s in br.node_sensors["q_t"]], axis=1)
        v_steps, (sx, sv, sa) = self._staves(built, t, keep, ts)
        housing = None
        if br.housing_node is not None:
            hs = built.handles["housing"].sensors  # only the stern bearing has a housing
            housing = tuple(stored(mbs, hs[k], keep)[:, 1:3] for k in ("q", "q_t"))
        st = evaluate_bearing(br, q, qt, v_steps, housing)
        e = st.normal * st.eccentricity_m[..., None]
        at_steps = {
            "journal_y": e[..., 0], "journal_z": e[..., 1], "eccentricity": st.eccentricity_m,
            "normal_force": st.normal_force_n, "normal_force_total": st.normal_force_n.sum(axis=-1),
            "sliding_speed": st.sliding_speed_m_s, "friction_coefficient": st.mu, "friction_force": st.friction_force_n,
            "friction_torque": -st.shaft_torque_n_m.sum(axis=-1),
        }
        out = {k: (interp_columns(ts, t, v), SIGNAL_UNITS[k]) for k, v in at_steps.items()}
        out.update(stave_x=(sx, "m"), stave_v=(sv, "m/s"), stave_a=(sa, "m/s^2"))
        return out
