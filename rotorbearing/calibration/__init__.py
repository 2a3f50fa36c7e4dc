"""Stave-level calibration to the rig's Table 1.

- :mod:`~rotorbearing.calibration.liners`: liner presets (rubber, polymer, composite) as data
  (``models/liners.toml``) and the stave mass, stiffness and frequency they give.
- :mod:`~rotorbearing.calibration.stave_mean`: the time-mean friction coefficient
  ``mu_mean(v)`` of a 1-DOF stave under a local law, through the compiled stave sub-stepper.
- :mod:`~rotorbearing.calibration.inverse`: the inverse problem, a local law (and stave damping
  and material within a preset) whose ``mu_mean`` reproduces Table 1 (scipy least squares), and
  the set of parameters consistent with the data.
- :mod:`~rotorbearing.calibration.study`: the scenario-free study (docs/calibration.md).
- :mod:`~rotorbearing.calibration.joint`: the joint calibration, Table 1 at the bearing level (the
  force-weighted stave means at the multibody model's segment forces) and the Fig. 3 band at 87 rpm.
- :mod:`~rotorbearing.calibration.record`: the calibrated set as data (``models/calibration.toml``)
  and the ``calibration`` entry of a summary; :mod:`~rotorbearing.calibration.plot` its figure.

Layer: with ``fiv`` and ``viewer`` (it uses the multibody stave sub-stepper and the friction laws).
"""

from rotorbearing.calibration.liners import (  # noqa: F401
    LinerPreset,
    StaveGeometry,
    StaveMaterialPoint,
    load_liners,
    stave_frequency_hz,
    stave_mass_bounds_kg,
    stave_stiffness_n_m,
)
from rotorbearing.calibration.stave_mean import (  # noqa: F401
    RecordSettings,
    StaveMean,
    StaveOscillator,
    critical_damping_ratio,
    mean_friction,
    mean_friction_curve,
    segment_normal_force_n,
)
from rotorbearing.calibration.inverse import (  # noqa: F401
    CalibrationBounds,
    ConsistentSet,
    FitResult,
    consistent_set,
    fit_table1,
    table1_targets,
)
from rotorbearing.calibration.study import CalibrationStudy, calibration_study  # noqa: F401
from rotorbearing.calibration.joint import BearingMean, JointFit, bearing_mean, fit_joint, joint_residuals  # noqa: F401
from rotorbearing.calibration.record import CalibrationRecord, calibration_summary, load_calibration  # noqa: F401
