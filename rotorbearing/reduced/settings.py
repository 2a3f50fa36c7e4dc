"""Time-integration settings of the reduced model (:class:`ReducedSolverSettings`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_int, check_real
from rotorbearing.ranges import check_reduced
from rotorbearing.reduced.paper_set import paper_default

__all__ = ["ReducedSolverSettings"]


def _set(obj, name, value):
    object.__setattr__(obj, name, value)


# Presets: "ode45" mirrors MATLAB's ode45 defaults (Dormand-Prince 5(4), RelTol 1e-3,
# AbsTol 1e-6, MaxStep = |tspan|/10); "reference" is a tight DOP853 run.
_PRESETS = {
    "ode45": {"solver": "RK45", "rtol": 1e-3, "atol": 1e-6},
    "reference": {"solver": "DOP853", "rtol": 1e-10, "atol": 1e-12},
}


@dataclass(frozen=True)
class ReducedSolverSettings:
    """Time integration settings of :func:`rotorbearing.reduced.solve.simulate_reduced`.

    Parameters
    ----------
    t_end_s : float
        End time [s] (start is 0), in (0, 1e4] (paper: 100 s; :data:`rotorbearing.ranges.REDUCED_RANGES`).
    method : {"ode45", "reference"}
        ``"ode45"``: scipy ``RK45`` (Dormand-Prince 5(4), the pair MATLAB's ode45 uses)
        with MATLAB's default tolerances rtol 1e-3, atol 1e-6 and MaxStep
        ``t_end/10``. ``"reference"``: ``DOP853`` with rtol 1e-10, atol 1e-12.
    rtol, atol : float or None
        Override the preset tolerances. rtol in [1e-13, 0.1], atol in (0, 1].
    max_step : float or None
        Largest step [s], > 0. None: ``t_end/10`` for ode45 (MATLAB's default),
        unbounded for reference.
    n_samples : int or None
        Number of uniformly spaced output samples on ``[0, t_end]`` (>= 2).
    sample_dt_s : float or None
        Output sample spacing [s] (> 0, <= t_end); samples at ``k * sample_dt_s <= t_end``.
        Give either this or ``n_samples``. When both are None, 10001 samples are used.
    x_max : float
        Divergence threshold: the run stops as "divergent" when ``|x|`` or ``|x'|``
        exceeds it (> 0, default 1e6).
    max_wall_time_s : float
        Wall-clock budget [s] (> 0, default 300); past it the run stops as "failed".

    Notes
    -----
    MATLAB measures the error in the max norm, scipy in the RMS norm, so the step
    sequence of the ode45 preset is close to, not identical with, MATLAB's.
    """

    t_end_s: float = paper_default("t_end_s")
    method: str = "ode45"
    rtol: float | None = None
    atol: float | None = None
    max_step: float | None = None
    n_samples: int | None = None
    sample_dt_s: float | None = None
    x_max: float = 1e6
    max_wall_time_s: float = 300.0

    def __post_init__(self):
        _set(self, "t_end_s", check_reduced("t_end_s", self.t_end_s))
        check_choice("method", self.method, tuple(_PRESETS))
        if self.rtol is not None:
            _set(self, "rtol", check_real("rtol", self.rtol, lo=1e-13, hi=0.1))
        if self.atol is not None:
            _set(self, "atol", check_real("atol", self.atol, lo=0.0, hi=1.0, lo_open=True))
        if self.max_step is not None:
            _set(self, "max_step", check_real("max_step", self.max_step, lo=0.0, lo_open=True))
        if self.n_samples is not None and self.sample_dt_s is not None:
            raise ParameterError("give either n_samples or sample_dt_s, not both")
        if self.n_samples is not None:
            _set(self, "n_samples", check_int("n_samples", self.n_samples, lo=2, hi=100_000_000))
        if self.sample_dt_s is not None:
            _set(
                self,
                "sample_dt_s",
                check_real("sample_dt_s", self.sample_dt_s, lo=0.0, hi=self.t_end_s, lo_open=True),
            )
        _set(self, "x_max", check_real("x_max", self.x_max, lo=0.0, lo_open=True))
        _set(
            self,
            "max_wall_time_s",
            check_real("max_wall_time_s", self.max_wall_time_s, lo=0.0, lo_open=True),
        )

    @property
    def solver(self) -> str:
        """The scipy ``solve_ivp`` method name (``"RK45"`` or ``"DOP853"``)."""
        return _PRESETS[self.method]["solver"]

    def resolved(self) -> dict:
        """The effective ``solve_ivp`` options (preset values filled in)."""
        p = _PRESETS[self.method]
        if self.max_step is not None:
            max_step = self.max_step
        elif self.method == "ode45":
            max_step = 0.1 * self.t_end_s
        else:
            max_step = math.inf
        return {
            "method": p["solver"],
            "rtol": p["rtol"] if self.rtol is None else self.rtol,
            "atol": p["atol"] if self.atol is None else self.atol,
            "max_step": max_step,
        }

    def sample_times(self) -> np.ndarray:
        """Uniform output times [s] on ``[0, t_end_s]``."""
        if self.sample_dt_s is not None:
            n = int(math.floor(self.t_end_s / self.sample_dt_s + 1e-9)) + 1
            return np.arange(n) * self.sample_dt_s
        return np.linspace(0.0, self.t_end_s, self.n_samples or 10001)
