"""Parameters of how the multibody model is run: operating point, drive and solver settings.

Part of :mod:`rotorbearing.multibody.params` (which re-exports these classes); split off to
keep each module under the style guide's length. SI units throughout; every field is
validated on construction with an error that names it, its value and the allowed range.
"""

from __future__ import annotations

from dataclasses import dataclass

from rotorbearing._validation import ParameterError, check_choice, check_int, check_real

__all__ = ["OperatingParams", "DriveParams", "MultibodySolverSettings"]


@dataclass(frozen=True)
class OperatingParams:
    """Operating point and time windows.

    Parameters
    ----------
    speed_rpm : float
        Shaft speed n [rpm], imposed at the forward end (> 0; the paper's range is 22-489 rpm).
    ramp_s : float
        Duration of the start-up ramp from rest [s].
    settle_s : float
        Settling time after the ramp, not recorded [s].
    record_s : float
        Length of the recorded window [s].
    sample_rate_hz : float
        Output sampling rate [Hz] (>= 10 kHz).
    start : {"rest", "previous"}
        Where the run starts: ``"rest"`` (default), the static equilibrium at rest, the speed
        ramping up from 0 over ``ramp_s``; ``"previous"``, the final state of the previous run of
        a run-down (:func:`rotorbearing.case.rundown.run_rundown`, which sets it), the speed going
        from the previous one to ``speed_rpm`` over ``ramp_s``. A run with ``"previous"`` needs that
        state (``simulate_multibody(..., initial_state=...)``) and one with ``"rest"`` refuses it,
        so that the stored parameters say how the record was reached.
    """

    speed_rpm: float = 87.0
    ramp_s: float = 0.05
    settle_s: float = 0.05
    record_s: float = 0.2
    sample_rate_hz: float = 20000.0
    start: str = "rest"

    def __post_init__(self):
        check_real("operating.speed_rpm", self.speed_rpm, 0.0, 2000.0, lo_open=True)
        check_real("operating.ramp_s", self.ramp_s, 0.0, 100.0)
        check_real("operating.settle_s", self.settle_s, 0.0, 100.0)
        check_real("operating.record_s", self.record_s, 0.0, 1000.0, lo_open=True)
        check_real("operating.sample_rate_hz", self.sample_rate_hz, 10000.0, 1e7)
        check_choice("operating.start", self.start, ("rest", "previous"))


@dataclass(frozen=True)
class DriveParams:
    """The drive at the forward end: the imposed speed, or a motor, gear, coupling and speed controller.

    The rig of the paper (section 2.3) is driven by a frequency-conversion motor through a
    decelerator and a thrust bearing; Table 2 of the paper relates motor and shaft speed but
    is garbled in the text: only the motor speeds 40, 60 and 80 rpm are legible. They would
    match the test speeds 22, 33 and 43 rpm at a ratio of about 1.8 (40/22 = 1.82,
    60/33 = 1.82, 80/43 = 1.86); the cell alignment is lost, so this is a reading, not a
    datum. The fields other than ``model`` are used by ``model = "train"`` only
    (:mod:`rotorbearing.multibody.drive_train`).

    Parameters
    ----------
    model : {"imposed", "train"}
        ``"imposed"`` (default): the speed profile imposed at x = 0 through the half-segment
        torsional spring (:mod:`rotorbearing.multibody.drive`); ``"train"``: the motor rotor
        turned by a PI speed controller, a rigid gear and a flexible coupling.
    motor_inertia_kg_m2 : float
        Rotor inertia of the motor, with the fast gear wheel lumped in [kg m^2]; 0.5: a
        frequency-conversion induction motor of 30-45 kW, 4 poles (IEC frame 200-225:
        0.3-0.6 kg m^2 in maker catalogues), enough for the friction torque (about 0.2 kN m
        at 0.2 MPa) at the shaft speeds of the paper through the gear.
    gear_ratio : float
        Motor speed / shaft speed [-]; 1.8, the reading of Table 2 above.
    coupling_stiffness_n_m_rad : float
        Torsional stiffness of the flexible coupling between the gear output and the shaft
        [N m/rad]; 5e4, a rubber coupling of a few kN m nominal torque (dynamic stiffness
        of order 1e4-1e5 N m/rad). It acts in series with the half segment 2 G J / l of the
        shaft between x = 0 and the centre of segment 0.
    coupling_damping_n_m_s_rad : float
        Viscous damping of the coupling [N m s/rad]; 40: a rubber coupling's relative
        damping psi of about 1 (loss factor psi / (2 pi) = 0.16) at the drive-train mode of
        about 30 Hz, c = 0.16 k / omega.
    speed_gain_n_m_s_rad : float
        Proportional gain of the PI controller, motor torque per motor speed error
        [N m s/rad] (>= 0); 240: a speed-loop crossover of about 20 Hz on the inertia seen
        by the motor, J_m + J_shaft / i^2 = 1.9 kg m^2 (1.9 * 2 pi * 20 = 239), below the
        drive-train mode (about 30 Hz).
    integral_gain_n_m_rad : float
        Integral gain of the PI controller, motor torque per motor angle error [N m/rad]
        (> 0: the integral also holds the angle in the static solve); 7500, the PI corner
        at a quarter of the crossover (240 * 2 pi * 20 / 4 = 7540). Measured at 87 rpm and
        0.2 MPa (default window): the mean shaft speed 0.10 % below the reference; half
        these gains (120, 2000) leave it 3 % above (the angle lost in the start-up is
        still being made up in the recorded window), twice the integral gain raises the
        spin variation from 12 to 33 %.
    """

    model: str = "imposed"
    motor_inertia_kg_m2: float = 0.5
    gear_ratio: float = 1.8
    coupling_stiffness_n_m_rad: float = 5e4
    coupling_damping_n_m_s_rad: float = 40.0
    speed_gain_n_m_s_rad: float = 240.0
    integral_gain_n_m_rad: float = 7500.0

    def __post_init__(self):
        from rotorbearing.multibody.registry import KINDS

        check_choice("drive.model", self.model, tuple(k for k, e in KINDS.items() if e.role == "drive"))
        check_real("drive.motor_inertia_kg_m2", self.motor_inertia_kg_m2, 0.0, 1e5, lo_open=True)
        check_real("drive.gear_ratio", self.gear_ratio, 0.0, 1e3, lo_open=True)
        check_real("drive.coupling_stiffness_n_m_rad", self.coupling_stiffness_n_m_rad, 0.0, 1e12, lo_open=True)
        check_real("drive.coupling_damping_n_m_s_rad", self.coupling_damping_n_m_s_rad, 0.0, 1e9)
        check_real("drive.speed_gain_n_m_s_rad", self.speed_gain_n_m_s_rad, 0.0, 1e9)
        check_real("drive.integral_gain_n_m_rad", self.integral_gain_n_m_rad, 0.0, 1e12, lo_open=True)


@dataclass(frozen=True)
class MultibodySolverSettings:
    """Implicit time integration (generalized-alpha) settings.

    Parameters
    ----------
    step_s : float
        Time step [s]; 2e-5 s resolves the 1.35 kHz stave with about 37 steps per period.
    newton_rel_tol : float
        Newton relative tolerance; 1e-6 (1e-8 stalls, see docs).
    spectral_radius : float
        Generalized-alpha spectral radius at infinity (numerical damping of high modes).
    friction_v_reg_m_s : float
        Regularisation speed of the friction sign [m/s]; 1e-2. Between 5e-3 and 1e-2 the
        stave amplitude moves by 2 % and the band peak by 6 % (benchmarks/README.md).
    stave_coupling : {"partitioned", "monolithic"}
        ``"partitioned"`` (default): the staves are sub-stepped after each accepted shaft
        step and act through friction coefficients held for the next step; validated
        against ``"monolithic"`` (staves inside Exudyn's Newton iteration) to within 1 % on
        amplitude, band peak and mean forces at 87 rpm (friction torque 1.6 % at zero load)
        and about 4x faster (benchmarks/README.md). A solver setting, not a component kind:
        both couplings integrate the same equations of the same bearing (one Newton
        iteration for shaft and staves, or the staves sub-stepped between shaft steps), so
        it stays a choice inside the bearing's build (``bearing_build.add_stern_bearing_at``)
        and is stored with the solver settings of every result.
    stave_tol_v_m_s : float
        ``"partitioned"``: local error tolerance of the stave velocity per sub-step [m/s];
        1e-3, a tenth of v_reg (benchmarks/README.md: convergence study).
    newton_abs_tol : float
        Absolute Newton tolerance (Exudyn's residual norm per coordinate); 1e-4. Exudyn's
        default 1e-10 lies below the round-off floor of this model (about 2e-5, from the
        1e10 N/m joint stiffnesses), where the relative criterion stalls.
    newton_max_iterations : int
        Newton iterations before a step is rejected and halved; 12 (Exudyn's default 25:
        a stick-slip step not converged in about 10 modified-Newton iterations rarely
        converges later; measured 15-25 % less wall time, results within 0.5 %).
    newton_contractivity : float
        Exudyn's ``modifiedNewtonContractivity``: the modified Newton iteration updates its
        Jacobian when the residual falls by less than this factor per iteration; 0.02
        (Exudyn's default 0.5). At 2e-5 s it cut the Newton iterations per step from 4.2 to
        2.9-3.0 and the run time by 20-25 % (0.2 MPa and zero load, 87 rpm), with stave
        amplitude and friction torque unchanged to 5 digits (benchmarks/README.md).
    min_step_fraction : float
        Smallest step of the adaptive step control, as a fraction of ``step_s``; 1/64.
    analytic_jacobian : bool
        Supply the bearing element's analytic Jacobian (else Exudyn differentiates the
        force numerically: the same solution, about 10x slower).
    """

    step_s: float = 2e-5
    newton_rel_tol: float = 1e-6
    spectral_radius: float = 0.8
    friction_v_reg_m_s: float = 1e-2
    stave_coupling: str = "partitioned"
    stave_tol_v_m_s: float = 1e-3
    newton_abs_tol: float = 1e-4
    newton_max_iterations: int = 12
    newton_contractivity: float = 0.02
    min_step_fraction: float = 1.0 / 64.0
    analytic_jacobian: bool = True

    def __post_init__(self):
        check_real("solver.stave_tol_v_m_s", self.stave_tol_v_m_s, 0.0, 1.0, lo_open=True)
        check_real("solver.newton_abs_tol", self.newton_abs_tol, 0.0, 1.0, lo_open=True)
        check_int("solver.newton_max_iterations", self.newton_max_iterations, 2, 200)
        check_real("solver.newton_contractivity", self.newton_contractivity, 0.0, 1.0, lo_open=True, hi_open=True)
        check_real("solver.min_step_fraction", self.min_step_fraction, 0.0, 1.0, lo_open=True)
        if not isinstance(self.analytic_jacobian, bool):
            raise ParameterError(f"solver.analytic_jacobian must be true or false, got {self.analytic_jacobian!r}")
        check_real("solver.step_s", self.step_s, 0.0, 1e-2, lo_open=True)
        check_real("solver.newton_rel_tol", self.newton_rel_tol, 0.0, 1e-2, lo_open=True)
        check_real("solver.spectral_radius", self.spectral_radius, 0.0, 1.0)
        check_real("solver.friction_v_reg_m_s", self.friction_v_reg_m_s, 0.0, 1.0, lo_open=True)
        check_choice("solver.stave_coupling", self.stave_coupling, ("partitioned", "monolithic"))
