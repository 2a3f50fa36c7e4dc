"""Parameter records of the stern bearing: its liner and contact, its staves, its housing.

Part of :mod:`rotorbearing.multibody.params` (which re-exports them); the records of one
contact bearing, :class:`ContactBearingParams` (kind ``"contact_bearing"``, a bearing
with its staves and friction law, at its own station), are what a second bearing in the
model's component list is made of (:mod:`rotorbearing.multibody.registry`). SI units;
every field validated on construction with an error naming it, its value and the range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from rotorbearing._validation import ParameterError, check_choice, check_int, check_real

__all__ = ["SternBearingParams", "StaveParams", "HousingParams", "ContactBearingParams"]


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
        Inclination of the bore axis [rad] (slope boring / misalignment). The straight
        bore (0, the default) meets the static shaft at its sag slope, 0.25 mrad under
        0.2 MPa and 0.41 mrad at zero load, at the 0.3 mrad alignment tolerance: the rig's
        misaligned bearing. :func:`rotorbearing.multibody.alignment.misaligned_bore` sets
        the bore for a chosen relative slope (0 = slope-bored); docs/rig_protocol.md.
    onset_m : float
        Contact onset smoothing depth delta [m]; 1 um, a few percent of the zero-load
        static penetration (0 = the plain law; see :mod:`rotorbearing.multibody.contact_law`).
    model : {"contact", "linear"}
        ``"contact"``: the segment contact, friction and staves; ``"linear"``: Exudyn's
        built-in linear springs at the segment centres (segment liner stiffness and
        contact damping, no clearance, no friction): the speed lower bound.
    water_viscosity_pa_s : float
        Dynamic viscosity of the water between the journal and the lands [Pa s]: the squeeze film
        of :func:`rotorbearing.kernels.contact.film_force` (each land a parallel strip between two
        water grooves, ``mu_w L w^3 / h^3`` per land). 0 (the default): no film, the contact law
        alone. Fresh water is 1.0e-3 Pa s at 20 C (0.80e-3 at 30 C, 1.31e-3 at 10 C; sea water
        about 8 % more); [0, 0.1].
    film_lands : int
        Lands around the bore (the staves' faces between the water grooves); 12, the stave
        record's pitch pi D / 12 (48.4 mm on 185 mm). The first is centred at the bottom.
    film_land_width_m : float
        Circumferential width w of a land [m]: the pitch less one water groove; 0.040 m, an
        assumed groove of about 8 mm with its chamfers (no source in the paper; the film force
        goes with w^3, so 0.030-0.048 m spans a factor 4: a sensitivity).
    film_min_gap_m : float
        Gap below which a land counts as in contact [m]: its film coefficient is tapered to 0
        from this gap to 0 (the liner carries that land; its damping is the contact law's).
        5e-6 m, of the order of the combined roughness of a polymer stave and a bronze or
        stainless sleeve (about 1-3 um Ra); (0, 1e-4].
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
    water_viscosity_pa_s: float = 0.0
    film_lands: int = 12
    film_land_width_m: float = 0.040
    film_min_gap_m: float = 5e-6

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
        check_real("stern_bearing.water_viscosity_pa_s", self.water_viscosity_pa_s, 0.0, 0.1)
        check_int("stern_bearing.film_lands", self.film_lands, 3, 64)
        check_real("stern_bearing.film_land_width_m", self.film_land_width_m, 0.0, 1.0, lo_open=True)
        check_real("stern_bearing.film_min_gap_m", self.film_min_gap_m, 0.0, 1e-4, lo_open=True)
        if self.water_viscosity_pa_s > 0.0 and self.model != "contact":
            raise ParameterError(f"stern_bearing.water_viscosity_pa_s = {self.water_viscosity_pa_s:g} needs "
                                 f"stern_bearing.model = 'contact' (the linear bearing has no gap); got "
                                 f"{self.model!r}")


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

    ``lumped`` and ``held`` are options of a contact bearing's stave set, not component kinds:
    they change the number of staves (one, or one per segment) and a flag of the compiled
    stave kernels, both inside the bearing's own build (``bearing_build``, ``staves``), and no
    other module reads them (the viewer draws the one lumped stave over the whole bearing).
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

    def check_in(self, params):
        """Checks against the whole model ``params`` (MultibodyParams): a housing needs the partitioned
        stave coupling, distributed staves and the contact stern bearing (ParameterError otherwise)."""
        if not self.enabled:
            return
        if params.solver.stave_coupling != "partitioned":
            raise ParameterError(
                "housing.enabled = true needs solver.stave_coupling = \"partitioned\" (the staves' reactions on "
                f"the housing come from the stave sub-stepper); got solver.stave_coupling = "
                f"{params.solver.stave_coupling!r}")
        if params.stave.lumped:
            raise ParameterError("housing.enabled = true needs stave.lumped = false (each stave's reaction acts "
                                 "on the housing along its own segment's sliding direction)")
        if params.stern_bearing.model != "contact":
            raise ParameterError(f"housing.enabled = true needs stern_bearing.model = \"contact\", got "
                                 f"{params.stern_bearing.model!r}")

    @property
    def kind(self) -> str:
        """The bore mount's kind in the registry (role ``"housing"``, :mod:`rotorbearing.multibody.registry`):
        ``"bearing_housing"`` with ``enabled`` (the component
        :class:`~rotorbearing.multibody.housing.BearingHousing`), else ``"fixed_bore"`` (no component).
        ``enabled`` stays the TOML name, so the committed files keep their meaning."""
        return "bearing_housing" if self.enabled else "fixed_bore"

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
class ContactBearingParams:
    """One contact bearing of the model's component list (kind ``"contact_bearing"``).

    The stern bearing is the instance named ``"stern_bearing"``, declared by the
    ``[stern_bearing]``, ``[stave]`` and ``[housing]`` tables and ``friction_law`` /
    ``friction_table`` (:attr:`rotorbearing.multibody.params.MultibodyParams.stern_bearing_record`);
    a further bearing is an entry of ``[[components]]``::

        [[components]]
        kind = "contact_bearing"
        name = "midship_bearing"
        bearing = {aft_end_m = 2.8, length_m = 0.3, n_segments = 3}
        stave = {damping_ratio = 0.05}

    Parameters
    ----------
    name : str
        Instance name: the prefix of its signals (``"midship_bearing.normal_force"``) and the
        key of its static summary and handle.
    bearing : SternBearingParams
        Liner, contact and geometry; ``bearing.aft_end_m`` is its station [m] (the aft end
        of the bearing; required for every bearing but the stern bearing, which may be
        flush with the shaft end). ``bearing.model`` picks the kind of the stern bearing
        only (``"linear"``: :class:`rotorbearing.multibody.linear_bearing.LinearBearing`).
    stave : StaveParams
        Its staves.
    friction_law : str or StribeckLaw or QuadraticLaw
        Its friction law: a name, or a record with its coefficients (a TOML table with a
        ``kind``; :mod:`rotorbearing.multibody.friction_law`).
    friction_table : str
        The CSV table of ``friction_law = "table"``.
    kind : str
        ``"contact_bearing"`` (fixed).
    """

    name: str = "stern_bearing"
    bearing: SternBearingParams = field(default_factory=SternBearingParams)
    stave: StaveParams = field(default_factory=StaveParams)
    friction_law: object = "best"
    friction_table: str = ""
    kind: str = "contact_bearing"

    def __post_init__(self):
        check_choice(f"{self.name}.kind", self.kind, ("contact_bearing",))
        for name, cls in (("bearing", SternBearingParams), ("stave", StaveParams)):
            if not isinstance(getattr(self, name), cls):
                raise ParameterError(f"{self.name}.{name} must be a {cls.__name__}, got {getattr(self, name)!r}")
        from rotorbearing.multibody.friction_law import check_friction_law

        object.__setattr__(self, "friction_law", check_friction_law(self.friction_law, self.friction_table,
                                                                    where=f"{self.name}."))
        if self.bearing.model != "contact" and self.name != "stern_bearing":
            raise ParameterError(f"{self.name}.bearing.model = {self.bearing.model!r}: a further bearing is a contact "
                                 "bearing (\"contact\"); the linear springs replace the stern bearing only")

    @property
    def position_m(self):
        """Station of the bearing: its aft end [m] (None: flush with the shaft end)."""
        return self.bearing.aft_end_m
