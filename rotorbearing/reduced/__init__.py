"""The paper's reduced 1-DOF friction oscillator with a time-varying normal force.

``m x'' + c x' + k x = N(t) mu(v - x')`` (paper eq 7, generalised); with the
linearised friction, ``m = k = K_b = 1``, ``c = 0`` and ``N = A sin(w t)`` it is the
paper's eq (10). Modules:

* :mod:`~rotorbearing.reduced.params` -- the one parameter record :class:`ReducedParams` and the paper's
  set :data:`PAPER_PARAMETERS` (declared in ``models/paper_reduced.toml``), named cases;
* :mod:`~rotorbearing.reduced.settings` -- the solver settings;
* :mod:`~rotorbearing.reduced.normal_force` -- normal-force histories N(t);
* :mod:`~rotorbearing.reduced.model` -- ``build_reduced`` / ``paper_system``;
* :mod:`~rotorbearing.reduced.solve` -- ``simulate_reduced``, ``compare_ode45_reference``;
* :mod:`~rotorbearing.reduced.floquet` -- monodromy, Floquet multipliers, periodic orbit,
  batched monodromy for regime maps.
"""

from rotorbearing.reduced.floquet import (  # noqa: F401
    FloquetResult,
    PeriodicOrbit,
    floquet_analysis,
    floquet_multipliers,
    forced_periodic_orbit,
    monodromy,
    monodromy_batch,
    multipliers_from_monodromy,
)
from rotorbearing.reduced.model import ReducedSystem, build_case, build_reduced, paper_system  # noqa: F401
from rotorbearing.reduced.normal_force import (  # noqa: F401
    ConstantNormal,
    NormalForce,
    PaperNormal,
    SampledNormal,
    SineNormal,
)
from rotorbearing.reduced.params import (  # noqa: F401
    PAPER_PARAMETERS,
    LinearizedFriction,
    OscillatorParams,
    ReducedCase,
    ReducedParams,
    ReducedOperatingPoint,
    ReducedSolverSettings,
    load_cases_toml,
)
from rotorbearing.reduced.solve import compare_ode45_reference, simulate_reduced  # noqa: F401
