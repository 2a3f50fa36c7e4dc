"""The drive train (motor, gear, coupling, PI speed controller) in place of the imposed spin
(rotorbearing.multibody.drive_train; parameters: rotorbearing.multibody.params.DriveParams)."""

import dataclasses
import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.multibody import closed_form as cf
from rotorbearing.multibody.params import DriveParams, LoadCase, MultibodyParams, multibody_params_from_dict

TRAIN = MultibodyParams(drive=DriveParams(model="train"))


@pytest.mark.parametrize("field, value", [
    ("motor_inertia_kg_m2", 0.0),
    ("gear_ratio", 0.0),
    ("gear_ratio", -1.8),
    ("coupling_stiffness_n_m_rad", 0.0),
    ("coupling_damping_n_m_s_rad", -1.0),
    ("speed_gain_n_m_s_rad", -240.0),
    ("integral_gain_n_m_rad", -7500.0),
    ("integral_gain_n_m_rad", 0.0),  # nothing would hold the spin in the static solve
    ("model", "motor"),
])
def test_bad_drive_parameter_is_named(field, value):
    with pytest.raises(ParameterError, match=f"drive.{field}"):
        DriveParams(**{field: value})


def test_drive_table_is_validated():
    """[drive] is a parameter section: its keys are checked, unknown ones rejected."""
    p = multibody_params_from_dict({"drive": {"model": "train", "gear_ratio": 2.0}})
    assert p.drive.model == "train" and p.drive.gear_ratio == 2.0
    with pytest.raises(ParameterError, match="gear_ration"):
        multibody_params_from_dict({"drive": {"gear_ration": 2.0}})
    with pytest.raises(ParameterError, match="drive.speed_gain_n_m_s_rad"):
        multibody_params_from_dict({"drive": {"speed_gain_n_m_s_rad": -1.0}})


def test_default_drive_is_imposed():
    """The default model keeps the imposed-speed drive (its results are unchanged)."""
    from rotorbearing.multibody.build import default_components
    from rotorbearing.multibody.drive import ImposedSpeedDrive
    from rotorbearing.multibody.drive_train import DriveTrain

    assert MultibodyParams().drive.model == "imposed"
    kinds = [type(c) for c in default_components(MultibodyParams(), None, friction=False)]
    assert ImposedSpeedDrive in kinds and DriveTrain not in kinds
    assert DriveTrain in [type(c) for c in default_components(TRAIN, None, friction=False)]


def test_closed_form_limits():
    """The frequency equation of torsion_drive_train_hz tends to the fixed-free rod for a
    rigid coupling to a huge inertia and to the free-free rod without motor (Rao, ch. 5)."""
    s = TRAIN.shaft
    np.testing.assert_allclose(cf.torsion_drive_train_hz(s, 1e9, 1e14, 0.0, 3), cf.torsion_fixed_free_hz(s, 3),
                               rtol=1e-6)
    np.testing.assert_allclose(cf.torsion_drive_train_hz(s, 1e-6, 1e-3, 0.0, 3)[1:],
                               cf.torsion_free_free_hz(s, 2), rtol=1e-6)


@pytest.mark.validation
def test_drive_train_torsion_vs_closed_form():
    """Undamped torsion of the linearised model with the drive train (service supports) against
    the frequency equation of the motor (i^2 J_m = 1.62 kg m^2) on the controller's integral
    gain (i^2 k_i = 24300 N m/rad) and the coupling (5e4 N m/rad) at the end of the free shaft
    (closed_form.torsion_drive_train_hz: 8.831 / 36.808 / 321.64 Hz). Measured with 20 segments:
    -1e-6 / -4e-6 / -0.10 %; the shaft's own mode carries the chain's discretisation (the
    fixed-free mode of the imposed drive: -0.03 %), hence 5e-3 as there."""
    from rotorbearing.multibody.modes import closed_form_reference, compute_modes

    r = compute_modes(TRAIN, "service", n_modes=3)
    ref = closed_form_reference(TRAIN, "service", n_modes=3)["torsional_hz"]
    assert r.n_rigid == 0
    f = np.array(r.torsional_frequencies_hz[:3])
    np.testing.assert_allclose(f[:2], ref[:2], rtol=1e-4)
    np.testing.assert_allclose(f[2], ref[2], rtol=5e-3)
    # the docstring's values of the frequency equation, to their printed digits
    assert np.all(np.abs(np.asarray(ref[:3]) - [8.831, 36.808, 321.64]) <= [5e-4, 5e-4, 5e-3]), ref


@pytest.mark.validation
def test_two_inertia_limit():
    """With the controller almost off (k_i = 1e-6 N m/rad) the motor and the shaft are two
    inertias on the coupling: w = sqrt(k (J1 + J2) / (J1 J2)), J1 = i^2 J_m = 1.62 kg m^2,
    J2 = the shaft's polar inertia 4.514 kg m^2, k = 5e4 N m/rad: 32.594 Hz. The shaft's own
    torsional flexibility (G J_p / L = 1.86e6 N m/rad, 37 x k) puts the frequency equation
    (32.448 Hz) 0.45 % below it; the model is compared with the frequency equation (1e-4) and
    with the two-inertia formula (1 %: about twice the flexibility effect)."""
    from rotorbearing.multibody.drive_train import reflected
    from rotorbearing.multibody.modes import compute_modes

    p = dataclasses.replace(TRAIN, drive=dataclasses.replace(TRAIN.drive, integral_gain_n_m_rad=1e-6))
    s = p.shaft
    j1, kg, _ = reflected(p.drive)
    j2 = s.density_kg_m3 * s.polar_moment_m4 * s.length_m
    k = p.drive.coupling_stiffness_n_m_rad
    two = math.sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * math.pi)
    exact = cf.torsion_drive_train_hz(s, j1, k, kg, 2)
    r = compute_modes(p, "service", n_modes=2)
    tors = [f for f in r.torsional_frequencies_hz if f > 1.0]  # the motor on 1e-6 N m/rad is a rigid mode
    assert tors[0] == pytest.approx(exact[1], rel=1e-4)
    assert tors[0] == pytest.approx(two, rel=1e-2)


@pytest.fixture(scope="module")
def loaded_train_run():
    from rotorbearing.multibody.simulate import simulate_multibody

    p = dataclasses.replace(TRAIN, load_case=LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6))
    return p, simulate_multibody(p)


@pytest.mark.validation
def test_mean_speed_held_under_loaded_friction(loaded_train_run):
    """87 rpm, 0.2 MPa (friction torque about 370 N m), default window (ramp 0.05 s, settle
    0.05 s, record 0.2 s): the mean shaft spin rate over the record is within 0.5 % of the
    reference (measured -0.10 %), the motor turns at the gear ratio times
    the shaft, and the drive delivers a positive torque."""
    p, res = loaded_train_run
    assert res.status == "success"
    ref = p.operating.speed_rpm * 2 * math.pi / 60
    w = res.signals["spin_rate"]
    assert abs(w.mean() / ref - 1.0) < 5e-3
    assert res.signals["motor_speed"].mean() == pytest.approx(p.drive.gear_ratio * w.mean(), rel=5e-3)
    assert res.signals["drive_torque"].mean() > 0.0 and res.signals["motor_torque"].mean() > 0.0


def test_drive_train_signals(loaded_train_run):
    """The train gives the default signals (SIGNAL_UNITS) plus motor speed and torque."""
    from rotorbearing.multibody.drive_train import DRIVE_TRAIN_SIGNAL_UNITS
    from rotorbearing.multibody.simulate import SIGNAL_UNITS

    _, res = loaded_train_run
    assert set(res.signals) == set(SIGNAL_UNITS) | set(DRIVE_TRAIN_SIGNAL_UNITS) == set(res.units)
    assert res.units["motor_speed"] == "rad/s" and res.units["motor_torque"] == "N m"
