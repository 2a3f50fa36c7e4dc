"""Parameters of the multibody model (SI units), with the reasoning behind each default.

The paper gives the shaft (5 m, 185 mm), the bearing length (608 mm), the load
(0.2 MPa) and the friction curve (Table 1). Everything else is an assumption,
documented here and in ``models/README.md``, and studied for sensitivity.

Axial coordinate x [m] runs from the forward (drive) end x = 0 to the aft end
x = L. Lateral axes: y horizontal, z vertical (up); gravity acts along -z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from rotorbearing._validation import ParameterError, check_choice, check_int, check_real
from rotorbearing.multibody.params_run import DriveParams, MultibodySolverSettings, OperatingParams
from rotorbearing.units import projected_bearing_load_n

__all__ = [
    "ShaftParams",
    "SupportParams",
    "SternBearingParams",
    "StaveParams",
    "HousingParams",
    "LoadCase",
    "OperatingParams",
    "DriveParams",
    "MultibodySolverSettings",
    "MultibodyParams",
    "multibody_params_from_dict",
    "load_multibody_params",
    "read_load_case",
]


@dataclass(frozen=True)
class ShaftParams:
    """Solid steel stern shaft.

    Parameters
    ----------
    length_m : float
        Shaft length [m]; 5 m (paper, section 2.2).
    diameter_m : float
        Shaft (journal) diameter [m]; 185 mm (paper, section 2.2).
    youngs_modulus_pa : float
        Young's modulus [Pa]; 210 GPa, structural steel.
    density_kg_m3 : float
        Density [kg/m^3]; 7850, structural steel.
    poisson_ratio : float
        Poisson's ratio [-]; 0.3, steel.
    n_elements : int
        Number of shaft elements along the length (representation chosen by
        measurement, see ``rotorbearing.multibody.shaft``).
    damping_s : float
        Stiffness-proportional (Rayleigh beta) damping of the section springs and the
        drive coupling [s]; 1e-5 s, a loss factor of about 0.5 % at the 87 rpm
        torsional mode (~80 Hz) and 0.1 % at the first bending mode: steel with
        little joint damping.
    """

    length_m: float = 5.0
    diameter_m: float = 0.185
    youngs_modulus_pa: float = 210e9
    density_kg_m3: float = 7850.0
    poisson_ratio: float = 0.3
    n_elements: int = 20
    damping_s: float = 1e-5

    def __post_init__(self):
        check_real("shaft.damping_s", self.damping_s, 0.0, 1.0)
        check_real("shaft.length_m", self.length_m, 0.0, 100.0, lo_open=True)
        check_real("shaft.diameter_m", self.diameter_m, 0.0, 2.0, lo_open=True)
        check_real("shaft.youngs_modulus_pa", self.youngs_modulus_pa, 0.0, 1e13, lo_open=True)
        check_real("shaft.density_kg_m3", self.density_kg_m3, 0.0, 1e5, lo_open=True)
        check_real("shaft.poisson_ratio", self.poisson_ratio, -1.0, 0.5, lo_open=True, hi_open=True)
        check_int("shaft.n_elements", self.n_elements, 2, 400)

    @property
    def radius_m(self) -> float:
        """Journal radius R [m]."""
        return 0.5 * self.diameter_m

    @property
    def area_m2(self) -> float:
        """Cross-section area A [m^2]."""
        return math.pi * self.diameter_m**2 / 4.0

    @property
    def second_moment_m4(self) -> float:
        """Second moment of area I = pi D^4 / 64 [m^4]."""
        return math.pi * self.diameter_m**4 / 64.0

    @property
    def polar_moment_m4(self) -> float:
        """Polar moment J = pi D^4 / 32 [m^4]."""
        return math.pi * self.diameter_m**4 / 32.0

    @property
    def shear_modulus_pa(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def shear_coefficient(self) -> float:
        """Timoshenko shear coefficient of a solid circle, 6(1+nu)/(7+6nu) (Cowper 1966) [-]."""
        nu = self.poisson_ratio
        return 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)

    @property
    def mass_kg(self) -> float:
        """Total shaft mass [kg] (about 1055 kg)."""
        return self.density_kg_m3 * self.area_m2 * self.length_m


@dataclass(frozen=True)
class SupportParams:
    """Forward (oil-lubricated) support bearing: linear, isotropic spring-damper.

    Parameters
    ----------
    position_m : float
        Axial position of the bearing centre [m]; 0.3 m (reference layout).
    stiffness_n_m : float
        Radial stiffness [N/m]; 5e8. An oil-film journal bearing of this size
        under a few kN has a film stiffness of order 1e8-1e9 N/m.
    damping_n_s_m : float
        Radial damping [N s/m]; 5e4 (c/k = 1e-4 s, order of oil-film damping).
    axial_stiffness_n_m : float
        Axial stiffness of the forward support [N/m]; 1e9 (a thrust bearing of this size
        is of order 1e9 N/m; the axial mode does not interact with the bearing).
    arrangement : {"service", "pinned-pinned", "free-free"}
        ``"service"``: this forward support plus the stern bearing; ``"pinned-pinned"``
        and ``"free-free"``: the validation supports of the shaft alone.
    """

    position_m: float = 0.3
    stiffness_n_m: float = 5e8
    damping_n_s_m: float = 5e4
    axial_stiffness_n_m: float = 1e9
    arrangement: str = "service"

    def __post_init__(self):
        check_real("forward_support.position_m", self.position_m, 0.0, 100.0)
        check_real("forward_support.stiffness_n_m", self.stiffness_n_m, 0.0, 1e13, lo_open=True)
        check_real("forward_support.damping_n_s_m", self.damping_n_s_m, 0.0, 1e10)
        check_real("forward_support.axial_stiffness_n_m", self.axial_stiffness_n_m, 0.0, 1e14, lo_open=True)
        check_choice("forward_support.arrangement", self.arrangement, ("service", "pinned-pinned", "free-free"))


@dataclass(frozen=True)
class SternBearingParams:
    """Water-lubricated stern bearing with a compliant liner and distributed contact.

    Parameters
    ----------
    length_m : float
        Bearing length [m]; 608 mm (paper).
    aft_end_m : float or None
        Axial position of the bearing's aft end [m]; None = flush with the shaft end.
    clearance_m : float
        Radial clearance c [m]; 0.25 mm. Water-lubricated polymer/rubber bearings
        run with a diametral clearance of roughly 0.2-0.3 % of the journal
        diameter; 0.5 mm diametral on 185 mm is 0.27 %.
    n_segments : int
        Number of axial contact segments (>= 1; default 6).
    liner_stiffness_n_m2 : float
        Liner contact stiffness per unit bearing length [N/m per m]; 5e8. A
        polymer liner about 15 mm thick with compression modulus of order 100 MPa
        over a contact arc of about 75 mm gives E*b/t = 5e8 N/m^2.
    liner_exponent : float
        Exponent of the liner law F = k * d**p (1 = linear).
    contact_damping_ratio_s : float
        Contact damping as c = ratio * k (stiffness-proportional) [s]; 1e-4 s,
        i.e. a loss factor of about 0.1 at 160 Hz, typical of elastomers.
    bore_offset_y_m, bore_offset_z_m : float
        Offset of the bore centre at the bearing's mid-length from the line of
        the forward support [m] (misalignment).
    bore_slope_y, bore_slope_z : float
        Inclination of the bore axis [rad] (slope boring / misalignment).
    onset_m : float
        Contact onset smoothing depth delta [m]; 1 um, a few percent of the zero-load
        static penetration (0 = the plain law; see :mod:`rotorbearing.multibody.contact`).
    model : {"contact", "linear"}
        ``"contact"``: the segment contact, friction and staves; ``"linear"``: Exudyn's
        built-in linear springs at the segment centres (segment liner stiffness and
        contact damping, no clearance, no friction): the speed lower bound.
    """

    length_m: float = 0.608
    aft_end_m: float | None = None
    clearance_m: float = 0.25e-3
    n_segments: int = 6
    liner_stiffness_n_m2: float = 5e8
    liner_exponent: float = 1.0
    contact_damping_ratio_s: float = 1e-4
    bore_offset_y_m: float = 0.0
    bore_offset_z_m: float = 0.0
    bore_slope_y: float = 0.0
    bore_slope_z: float = 0.0
    onset_m: float = 1e-6
    model: str = "contact"

    def __post_init__(self):
        check_real("stern_bearing.onset_m", self.onset_m, 0.0, 1e-3)
        check_choice("stern_bearing.model", self.model, ("contact", "linear"))
        check_real("stern_bearing.length_m", self.length_m, 0.0, 100.0, lo_open=True)
        if self.aft_end_m is not None:
            check_real("stern_bearing.aft_end_m", self.aft_end_m, 0.0, 100.0)
        check_real("stern_bearing.clearance_m", self.clearance_m, 0.0, 0.05, lo_open=True)
        check_int("stern_bearing.n_segments", self.n_segments, 1, 200)
        check_real("stern_bearing.liner_stiffness_n_m2", self.liner_stiffness_n_m2, 0.0, 1e14, lo_open=True)
        check_real("stern_bearing.liner_exponent", self.liner_exponent, 1.0, 3.0)
        check_real("stern_bearing.contact_damping_ratio_s", self.contact_damping_ratio_s, 0.0, 1.0)
        for name in ("bore_offset_y_m", "bore_offset_z_m"):
            check_real(f"stern_bearing.{name}", getattr(self, name), -0.05, 0.05)
        for name in ("bore_slope_y", "bore_slope_z"):
            check_real(f"stern_bearing.{name}", getattr(self, name), -0.1, 0.1)


@dataclass(frozen=True)
class StaveParams:
    """Bearing stave: a 1-DOF mass-spring-damper in the sliding (circumferential) direction.

    Parameters
    ----------
    mass_kg : float
        Modal mass of the stave over ``reference_length_m`` of bearing [kg]; 0.25 kg:
        a bottom stave about 48 mm wide (pi D / 12), 20 mm polymer (1300 kg/m^3) on a
        3 mm steel backing strip, over one of six 101 mm segments. A segment of another
        length carries ``mass_kg * segment_length / reference_length_m``, so that
        refining the contact segments does not change the stave per unit length
        (stiffness and damping scale alike; the natural frequency and damping ratio
        stay).
    reference_length_m : float
        Bearing length that ``mass_kg`` refers to [m]; 0.608 / 6 m.
    natural_frequency_hz : float
        Natural frequency [Hz]; 1350 Hz, the centre of the 1.1-1.6 kHz band in
        which the paper measured friction vibration (section 3.1, Fig. 3). The
        stiffness follows as k = m (2 pi f)^2.
    damping_ratio : float
        Modal damping ratio [-]; 0.02, typical of a polymer stave bonded in a
        metal shell (1-5 %); a sensitivity study varies it.
    lumped : bool
        If True, a single stave carries all segments (an option; default False).
    held : bool
        If True, the staves are held at rest (validation of the contact without stave motion).
    stiffness_pressure_exponent : float
        beta in [0, 1] of the load-dependent tangential stiffness
        ``k(p) = k_ref (p / p_ref)^beta`` [-], the damping ratio held (c = 2 zeta sqrt(k m)),
        so that f_n(p) = natural_frequency_hz (p / p_ref)^(beta / 2); p is the stave's
        pressure, the sum of its segments' normal forces over their projected area, floored
        at 1 % of p_ref (:data:`rotorbearing.kernels.staves.PRESSURE_FLOOR_FRACTION`: a stave
        out of contact keeps k_ref 0.01^beta instead of becoming a free mass). 0 (default):
        constant stiffness. The range [0, 1]: the tangential stiffness of an elastic contact
        grows with the normal load as N^(1/3) for one Hertz-Mindlin sphere (Mindlin 1949) and
        as N^1 for a rough surface of exponentially distributed asperity heights
        (Greenwood-Williamson 1966 with Mindlin asperities); Persson's contact theory gives
        the same linear law for randomly rough elastomer surfaces at small loads, and
        simulations and ultrasonic measurements report tangential stiffness roughly
        proportional to the normal one (the last two quoted from memory, see
        models/README.md). beta > 1 is supported by none of them and is refused. Only the
        partitioned stave coupling follows k(p); the monolithic coupling refuses beta != 0
        and the reduced-model replays keep k_ref.
    reference_pressure_pa : float
        p_ref [Pa]: the stave pressure at which ``natural_frequency_hz`` holds; 0.2 MPa, the
        paper's specific bearing pressure of the loaded case and the reference pressure of
        the friction laws' Table 1 (:class:`rotorbearing.friction.pressure.HerseyScaled`),
        so the 1350 Hz stave belongs to the load case the friction vibration was measured in.
    """

    mass_kg: float = 0.25
    reference_length_m: float = 0.608 / 6.0
    natural_frequency_hz: float = 1350.0
    damping_ratio: float = 0.02
    lumped: bool = False
    held: bool = False
    stiffness_pressure_exponent: float = 0.0
    reference_pressure_pa: float = 0.2e6

    def __post_init__(self):
        check_real("stave.mass_kg", self.mass_kg, 0.0, 1e4, lo_open=True)
        check_real("stave.stiffness_pressure_exponent", self.stiffness_pressure_exponent, 0.0, 1.0)
        check_real("stave.reference_pressure_pa", self.reference_pressure_pa, 0.0, 1e9, lo_open=True)
        check_real("stave.reference_length_m", self.reference_length_m, 0.0, 100.0, lo_open=True)
        check_real("stave.natural_frequency_hz", self.natural_frequency_hz, 0.0, 1e5, lo_open=True)
        check_real("stave.damping_ratio", self.damping_ratio, 0.0, 10.0)
        for name in ("lumped", "held"):
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(f"stave.{name} must be true or false, got {getattr(self, name)!r}")

    @property
    def stiffness_n_m(self) -> float:
        """k = m (2 pi f)^2 over the reference length [N/m]."""
        return self.mass_kg * (2.0 * math.pi * self.natural_frequency_hz) ** 2

    @property
    def damping_n_s_m(self) -> float:
        """c = 2 zeta sqrt(k m) over the reference length [N s/m]."""
        return 2.0 * self.damping_ratio * math.sqrt(self.stiffness_n_m * self.mass_kg)

    def stiffness_factor(self, pressure_pa):
        """k(p) / k_ref = (max(p, 0.01 p_ref) / p_ref)^beta [-] at the stave pressure p [Pa]
        (the kernel's :func:`rotorbearing.kernels.staves.stiffness_factor`)."""
        from rotorbearing.kernels.staves import stiffness_factor

        return stiffness_factor(float(pressure_pa), float(self.stiffness_pressure_exponent),
                                float(self.reference_pressure_pa))

    def modal(self, length_m):
        """(m [kg], k [N/m], c [N s/m]) of the stave over ``length_m`` of bearing."""
        scale = float(length_m) / self.reference_length_m
        return self.mass_kg * scale, self.stiffness_n_m * scale, self.damping_n_s_m * scale


@dataclass(frozen=True)
class HousingParams:
    """Bearing housing: a rigid mass carrying the bore, on springs and dampers to ground in y and z.

    With ``enabled`` the bore centre moves with the housing's lateral displacement; the
    segments' normal forces and the staves' reactions act on it
    (:mod:`rotorbearing.multibody.housing`), and its horizontal acceleration is what the
    rig's accelerometers measured (paper section 2.3, Fig. 2). The paper gives no figure
    for the housing; the defaults are estimates, varied in the load-mechanisms study.

    Parameters
    ----------
    enabled : bool
        False (default): the bore is fixed to ground (the model without housing).
    mass_kg : float
        Housing mass [kg], > 0; 300 kg: a steel sleeve of 0.36 m outer diameter around the
        bearing's 0.21 m bush over its 0.608 m length is about 320 kg (7850 kg/m^3); the
        staves (about 1.5 kg in all) are part of it in the normal direction.
    stiffness_y_n_m, stiffness_z_n_m : float
        Stiffness of the housing's mount to ground, horizontal and vertical [N/m], > 0;
        5e8 N/m each: shaft-line bearing pedestals and stern-tube supports are commonly
        modelled with 1e8-1e9 N/m (order of magnitude quoted from memory, see
        models/README.md), which puts the housing's own mode at about 205 Hz, between the
        shaft's first bending modes and the 1.1-1.6 kHz friction band.
    damping_ratio : float
        Modal damping ratio of the housing on its mount [-], in [0, 2]; 0.05, the few
        per cent of a bolted steel structure (quoted from memory). The damping is
        ``c = 2 zeta sqrt(k m)`` in each direction.

    A housing needs ``solver.stave_coupling = "partitioned"`` and distributed staves
    (``stave.lumped = false``); a stiff housing (``stiffness * 1e4``) reduces to the model
    without one (tested).
    """

    enabled: bool = False
    mass_kg: float = 300.0
    stiffness_y_n_m: float = 5e8
    stiffness_z_n_m: float = 5e8
    damping_ratio: float = 0.05

    def __post_init__(self):
        if not isinstance(self.enabled, bool):
            raise ParameterError(f"housing.enabled must be true or false, got {self.enabled!r}")
        check_real("housing.mass_kg", self.mass_kg, 0.0, 1e5, lo_open=True)
        check_real("housing.stiffness_y_n_m", self.stiffness_y_n_m, 0.0, 1e14, lo_open=True)
        check_real("housing.stiffness_z_n_m", self.stiffness_z_n_m, 0.0, 1e14, lo_open=True)
        check_real("housing.damping_ratio", self.damping_ratio, 0.0, 2.0)

    @property
    def stiffness_yz_n_m(self):
        """(k_y, k_z) [N/m]."""
        return (float(self.stiffness_y_n_m), float(self.stiffness_z_n_m))

    @property
    def damping_yz_n_s_m(self):
        """(c_y, c_z) = 2 zeta sqrt(k m) [N s/m]."""
        return tuple(2.0 * self.damping_ratio * math.sqrt(k * self.mass_kg) for k in self.stiffness_yz_n_m)

    @property
    def natural_frequency_yz_hz(self):
        """Undamped natural frequencies sqrt(k / m) / 2 pi of the housing on its mount [Hz]."""
        return tuple(math.sqrt(k / self.mass_kg) / (2.0 * math.pi) for k in self.stiffness_yz_n_m)


@dataclass(frozen=True)
class LoadCase:
    """Static and rotating loads.

    Parameters
    ----------
    name : str
        ``"zero-load"`` (self weight only) or ``"0.2mpa"`` etc.
    bearing_pressure_pa : float
        Specific bearing pressure of the extra radial load [Pa]; the load is
        p * D * L (0.2 MPa * 0.185 m * 0.608 m = 22.5 kN), acting downwards on
        the shaft, distributed uniformly over the bearing length (the rig's
        hydraulic loading stands in for the propeller weight).
    gravity : bool
        Include self weight (g = 9.81 m/s^2, along -z).
    unbalance_kg_m : float
        Unbalance m*e [kg m] at the aft end (rotates with the shaft).
    unbalance_phase_rad : float
        Angular position of the unbalance at t = 0 [rad].
    """

    name: str = "zero-load"
    bearing_pressure_pa: float = 0.0
    gravity: bool = True
    unbalance_kg_m: float = 0.0
    unbalance_phase_rad: float = 0.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError(f"load_case.name must be a non-empty string, got {self.name!r}")
        check_real("load_case.bearing_pressure_pa", self.bearing_pressure_pa, 0.0, 50e6)
        check_real("load_case.unbalance_kg_m", self.unbalance_kg_m, 0.0, 100.0)
        check_real("load_case.unbalance_phase_rad", self.unbalance_phase_rad, -10.0, 10.0)


@dataclass(frozen=True)
class MultibodyParams:
    """All parameters of one multibody case, with cross-component checks."""

    shaft: ShaftParams = field(default_factory=ShaftParams)
    forward_support: SupportParams = field(default_factory=SupportParams)
    stern_bearing: SternBearingParams = field(default_factory=SternBearingParams)
    stave: StaveParams = field(default_factory=StaveParams)
    housing: HousingParams = field(default_factory=HousingParams)
    load_case: LoadCase = field(default_factory=LoadCase)
    operating: OperatingParams = field(default_factory=OperatingParams)
    drive: DriveParams = field(default_factory=DriveParams)
    solver: MultibodySolverSettings = field(default_factory=MultibodySolverSettings)
    friction_law: str = "best"
    friction_table: str = ""

    def __post_init__(self):
        L = self.shaft.length_m
        sb = self.stern_bearing
        if sb.length_m >= L:
            raise ParameterError(
                f"stern_bearing.length_m = {sb.length_m:g} must be shorter than shaft.length_m = {L:g}"
            )
        aft = self.bearing_aft_end_m
        if aft > L:
            raise ParameterError(f"stern_bearing.aft_end_m = {aft:g} lies beyond the shaft end {L:g} m")
        beta = self.stave.stiffness_pressure_exponent
        if beta != 0.0 and self.solver.stave_coupling != "partitioned":
            raise ParameterError(
                f"stave.stiffness_pressure_exponent = {beta:g} needs solver.stave_coupling = \"partitioned\" "
                f"(the monolithic coupling has constant stave stiffness and damping matrices); "
                f"got solver.stave_coupling = {self.solver.stave_coupling!r}"
            )
        if self.housing.enabled:
            if self.solver.stave_coupling != "partitioned":
                raise ParameterError(
                    "housing.enabled = true needs solver.stave_coupling = \"partitioned\" (the staves' reactions on "
                    f"the housing come from the stave sub-stepper); got solver.stave_coupling = "
                    f"{self.solver.stave_coupling!r}")
            if self.stave.lumped:
                raise ParameterError("housing.enabled = true needs stave.lumped = false (each stave's reaction acts "
                                     "on the housing along its own segment's sliding direction)")
            if self.stern_bearing.model != "contact":
                raise ParameterError(f"housing.enabled = true needs stern_bearing.model = \"contact\", got "
                                     f"{self.stern_bearing.model!r}")
        fwd = self.forward_support.position_m
        if not 0.0 <= fwd < aft - sb.length_m:
            raise ParameterError(
                f"forward_support.position_m = {fwd:g} must lie in [0, {aft - sb.length_m:g}) m, "
                "forward of the stern bearing"
            )
        from rotorbearing.friction.fit import friction_law_choices

        check_choice("friction_law", self.friction_law, friction_law_choices())
        if not isinstance(self.friction_table, str):
            raise ParameterError(f"friction_table must be a CSV file path (string), got {self.friction_table!r}")
        if self.friction_law == "table":
            if not self.friction_table:
                raise ParameterError(
                    "friction_law = 'table' needs friction_table = the path of a CSV table mu(v, p) "
                    "(columns pressure_pa, v_m_s, mu; see models/README.md)"
                )
            from rotorbearing.friction.pressure import load_pressure_table

            load_pressure_table(self.friction_table)  # a bad table is reported here, with its line
        elif self.friction_table:
            raise ParameterError(
                f"friction_table = {self.friction_table!r} is used only with friction_law = 'table', "
                f"got friction_law = {self.friction_law!r}"
            )

    @property
    def bearing_aft_end_m(self) -> float:
        """Aft end of the stern bearing [m]."""
        sb = self.stern_bearing
        return self.shaft.length_m if sb.aft_end_m is None else sb.aft_end_m

    @property
    def bearing_centre_m(self) -> float:
        """Axial position of the stern bearing's mid-length [m]."""
        return self.bearing_aft_end_m - 0.5 * self.stern_bearing.length_m

    def segment_centres_m(self):
        """Axial centres of the contact segments [m] (equal lengths)."""
        sb = self.stern_bearing
        n = sb.n_segments
        start = self.bearing_aft_end_m - sb.length_m
        seg = sb.length_m / n
        return [start + (i + 0.5) * seg for i in range(n)]

    @property
    def segment_length_m(self) -> float:
        """Axial length of one contact segment [m]."""
        return self.stern_bearing.length_m / self.stern_bearing.n_segments

    @property
    def segment_stiffness_n_m(self) -> float:
        """Liner stiffness of one contact segment ``k = liner_stiffness_n_m2 * segment_length`` [N/m]
        (the coefficient of the plain contact law ``F = k d^p``; the onset smoothing of
        :mod:`rotorbearing.multibody.contact` is applied on top of it)."""
        return self.stern_bearing.liner_stiffness_n_m2 * self.segment_length_m

    @property
    def segment_area_m2(self) -> float:
        """Projected area of one contact segment ``segment_length * D`` [m^2]: its contact pressure is
        ``F_n / segment_area_m2``."""
        return self.segment_length_m * self.shaft.diameter_m

    @property
    def bearing_area_m2(self) -> float:
        """Projected area of the stern bearing ``L D`` [m^2] (0.608 m * 0.185 m): the specific bearing
        pressure is a load over it."""
        return self.stern_bearing.length_m * self.shaft.diameter_m

    def stave_modal(self):
        """(m [kg], k [N/m], c [N s/m]) of one modelled stave: one segment's, or the whole
        bearing's when ``stave.lumped``."""
        length = self.stern_bearing.length_m if self.stave.lumped else self.segment_length_m
        return self.stave.modal(length)

    @property
    def extra_load_n(self) -> float:
        """Extra radial load p D L [N] (22.5 kN at 0.2 MPa)."""
        return projected_bearing_load_n(self.load_case.bearing_pressure_pa, self.shaft.diameter_m,
                                        self.stern_bearing.length_m)


_SECTIONS = {
    "shaft": ShaftParams,
    "forward_support": SupportParams,
    "stern_bearing": SternBearingParams,
    "stave": StaveParams,
    "housing": HousingParams,
    "load_case": LoadCase,
    "operating": OperatingParams,
    "drive": DriveParams,
    "solver": MultibodySolverSettings,
}


def multibody_params_from_dict(data: dict, *, where: str = "multibody parameters", base=None):
    """Build :class:`MultibodyParams` from nested tables, overriding ``base`` (default: defaults).

    Unknown tables or keys raise ParameterError naming them and ``where``.
    """
    import dataclasses

    from rotorbearing.io import dataclass_from_dict

    base = MultibodyParams() if base is None else base
    allowed = set(_SECTIONS) | {"friction_law", "friction_table"}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ParameterError(f"{where}: unknown table(s) {unknown}; allowed: {sorted(allowed)}")
    kwargs = {}
    for name, cls in _SECTIONS.items():
        if name not in data:
            continue
        table = data[name]
        if not isinstance(table, dict):
            raise ParameterError(f"{where}: [{name}] must be a table, got {type(table).__name__}")
        allowed_keys = {f.name for f in dataclasses.fields(cls)}
        bad = sorted(set(table) - allowed_keys)
        if bad:
            raise ParameterError(
                f"{where} [{name}]: unknown parameter(s) {bad}; allowed: {sorted(allowed_keys)}"
            )
        merged = {**dataclasses.asdict(getattr(base, name)), **table}
        kwargs[name] = dataclass_from_dict(cls, merged, where=f"{where} [{name}]")
    for key in ("friction_law", "friction_table"):
        if key in data:
            kwargs[key] = data[key]
    return dataclasses.replace(base, **kwargs)


def load_multibody_params(*paths, base=None):
    """Read one or more TOML files (later files override earlier ones) into MultibodyParams."""
    from rotorbearing.io import read_toml

    params = MultibodyParams() if base is None else base
    for path in paths:
        params = multibody_params_from_dict(read_toml(path), where=str(path), base=params)
    return params


def read_load_case(path):
    """The :class:`LoadCase` of a load-case file: exactly one ``[load_case]`` table (e.g.
    ``rotorbearing.presets.load_case_path("0.2mpa")``); unknown keys raise ParameterError naming the file."""
    from rotorbearing.io import read_toml

    data = read_toml(path)
    if set(data) != {"load_case"}:
        raise ParameterError(f"{path}: a load-case file holds exactly one [load_case] table, got {sorted(data)}")
    return multibody_params_from_dict(data, where=str(path), base=MultibodyParams()).load_case
