"""Table 1 of the paper (stern-bearing friction test) as data, and checks of its columns.

The table is stored in ``models/table1_friction.csv`` (comment lines start with ``#`` and
cite the source). :func:`load_table1` reads it into a frozen :class:`Table1`;
:func:`velocity_check` compares its velocity column with ``v = pi D n / 60``.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotorbearing._validation import ParameterError, check_array, check_real
from rotorbearing.units import SHAFT_DIAMETER_M, rpm_to_surface_speed

__all__ = [
    "TABLE1_COLUMNS",
    "VELOCITY_ROUNDING_M_S",
    "Table1",
    "default_table1_path",
    "load_table1",
    "velocity_check",
    "velocity_check_summary",
]

#: Column names of ``models/table1_friction.csv``, in order.
TABLE1_COLUMNS = ("speed_rpm", "friction_coefficient", "slope_per_rpm", "velocity_m_s")

#: Half a unit in the last printed digit of the velocity column (2 decimals) [m/s].
VELOCITY_ROUNDING_M_S = 0.005


def default_table1_path() -> Path:
    """Path of the package's ``models/table1_friction.csv`` (:mod:`rotorbearing.presets`)."""
    from rotorbearing.presets import model_path

    return model_path("table1_friction.csv")


def _readonly(arr):
    arr = np.array(arr, dtype=float)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Table1:
    """Friction test of the stern bearing (paper, Table 1), one entry per row.

    Attributes
    ----------
    speed_rpm : ndarray
        Shaft speed n [rpm], in the order of the paper (descending).
    mu : ndarray
        Friction coefficient [-].
    slope_per_rpm : ndarray
        The paper's "Slope" column [1/rpm]; NaN where the paper leaves it empty.
    velocity_m_s : ndarray
        The printed journal velocity [m/s] (2 decimals).
    diameter_m : float
        Shaft diameter used to convert rpm to surface speed [m] (0.185 m in the paper).
    source : str
        The comment lines of the file (citation).
    path : str
        File the table was read from ("" if built in memory).

    Notes
    -----
    Arrays are read-only. Equality is identity (arrays have no single truth value).
    """

    speed_rpm: np.ndarray
    mu: np.ndarray
    slope_per_rpm: np.ndarray
    velocity_m_s: np.ndarray
    diameter_m: float = SHAFT_DIAMETER_M
    source: str = ""
    path: str = ""

    def __post_init__(self):
        n = check_array("speed_rpm", self.speed_rpm, min_len=2)
        mu = check_array("friction_coefficient", self.mu, min_len=2)
        slope = check_array("slope_per_rpm", self.slope_per_rpm, min_len=2, finite=False)
        vel = check_array("velocity_m_s", self.velocity_m_s, min_len=2)
        if not (len(n) == len(mu) == len(slope) == len(vel)):
            raise ParameterError(
                "Table1 columns must have equal lengths, got "
                f"speed_rpm {len(n)}, friction_coefficient {len(mu)}, "
                f"slope_per_rpm {len(slope)}, velocity_m_s {len(vel)}"
            )
        if np.any(n <= 0):
            raise ParameterError(f"speed_rpm must be > 0, got min {n.min():g}")
        if len(np.unique(n)) != len(n):
            raise ParameterError("speed_rpm contains repeated speeds")
        if np.any(mu <= 0) or np.any(mu > 2):
            raise ParameterError(
                f"friction_coefficient must be in (0, 2], got range [{mu.min():g}, {mu.max():g}]"
            )
        if np.any(np.isinf(slope)):
            raise ParameterError("slope_per_rpm contains infinite values")
        check_real("diameter_m", self.diameter_m, lo=0, lo_open=True)
        object.__setattr__(self, "speed_rpm", _readonly(n))
        object.__setattr__(self, "mu", _readonly(mu))
        object.__setattr__(self, "slope_per_rpm", _readonly(slope))
        object.__setattr__(self, "velocity_m_s", _readonly(vel))
        object.__setattr__(self, "diameter_m", float(self.diameter_m))

    def mu_by_speed(self) -> dict:
        """The table as ``{speed [rpm]: friction coefficient [-]}`` (floats)."""
        return dict(zip(map(float, self.speed_rpm), map(float, self.mu)))

    @property
    def n_rows(self) -> int:
        """Number of rows."""
        return int(len(self.speed_rpm))

    @property
    def v_m_s(self) -> np.ndarray:
        """Surface speed computed from the shaft speed, ``pi D n / 60`` [m/s].

        This, not the printed velocity column, is the abscissa used for every fit
        (the rpm column is the measured quantity; see :func:`velocity_check`).
        """
        return rpm_to_surface_speed(self.speed_rpm, self.diameter_m)

    @property
    def range_m_s(self) -> tuple:
        """(min, max) of :attr:`v_m_s` [m/s]."""
        v = self.v_m_s
        return (float(v.min()), float(v.max()))


def load_table1(path=None) -> Table1:
    """Read Table 1 from its CSV file.

    Parameters
    ----------
    path : str or Path, optional
        CSV file with the columns :data:`TABLE1_COLUMNS`; lines starting with ``#`` are
        comments. Default: the repository's ``models/table1_friction.csv``.

    Returns
    -------
    Table1

    Raises
    ------
    ParameterError
        If the file is missing, a column is missing or a value is not a number.

    Examples
    --------
    >>> t = load_table1()
    >>> t.n_rows, float(t.mu[-1])
    (11, 0.391)
    """
    path = Path(path) if path is not None else default_table1_path()
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ParameterError(f"friction table {path} does not exist") from None
    comments, data_lines = [], []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            comments.append(stripped.lstrip("#").strip())
        else:
            data_lines.append((lineno, line))
    if not data_lines:
        raise ParameterError(f"friction table {path} has no header line")
    header = [h.strip() for h in next(csv.reader([data_lines[0][1]]))]
    missing = [c for c in TABLE1_COLUMNS if c not in header]
    if missing:
        raise ParameterError(f"friction table {path}: missing column(s) {missing}; header {header}")
    idx = {c: header.index(c) for c in TABLE1_COLUMNS}
    cols = {c: [] for c in TABLE1_COLUMNS}
    for lineno, line in data_lines[1:]:
        row = next(csv.reader([line]))
        if len(row) != len(header):
            raise ParameterError(
                f"friction table {path}, line {lineno}: expected {len(header)} fields, got {len(row)}"
            )
        for c in TABLE1_COLUMNS:
            cell = row[idx[c]].strip()
            if cell == "" and c == "slope_per_rpm":
                cols[c].append(math.nan)
                continue
            try:
                cols[c].append(float(cell))
            except ValueError:
                raise ParameterError(
                    f"friction table {path}, line {lineno}: {c} = {cell!r} is not a number"
                ) from None
    return Table1(
        speed_rpm=np.array(cols["speed_rpm"]),
        mu=np.array(cols["friction_coefficient"]),
        slope_per_rpm=np.array(cols["slope_per_rpm"]),
        velocity_m_s=np.array(cols["velocity_m_s"]),
        source="\n".join(comments),
        path=str(path),
    )


def velocity_check(table: Table1, diameter_m=SHAFT_DIAMETER_M) -> np.ndarray:
    """Relative deviation of the printed velocity column from ``v = pi D n / 60``.

    Parameters
    ----------
    table : Table1
    diameter_m : float
        Shaft diameter D [m].

    Returns
    -------
    ndarray
        ``(v_table - v_calc) / v_calc`` [-], one entry per row.

    Notes
    -----
    The column is printed to 0.01 m/s, so rounding alone allows
    ``|v_table - v_calc| <= 0.005`` m/s. With D = 0.185 m six rows satisfy this; five do
    not: 489 rpm (4.73 vs 4.737), 196 (1.89 vs 1.899), 87 (0.83 vs 0.843), 33 (0.31 vs
    0.320) and 22 rpm (0.20 vs 0.213 m/s, the largest relative deviation, -6.1 %). Some
    rows look truncated rather than rounded, others not, and no single diameter explains
    them, so the printed velocities are treated as a secondary column and the fits use
    ``pi D n / 60``.
    """
    d = check_real("diameter_m", diameter_m, lo=0, lo_open=True)
    v_calc = rpm_to_surface_speed(table.speed_rpm, d)
    return (table.velocity_m_s - v_calc) / v_calc


def velocity_check_summary(table: Table1, diameter_m=SHAFT_DIAMETER_M) -> dict:
    """Summary of :func:`velocity_check` for reports and JSON.

    Returns
    -------
    dict
        ``relative_deviation`` (list), ``abs_deviation_m_s`` (list), ``max_abs_rel_deviation``,
        ``speed_at_max_rpm``, ``rounding_m_s`` (0.005) and ``rows_beyond_rounding_rpm``
        (speeds whose printed velocity differs from ``pi D n / 60`` by more than the rounding).
    """
    rel = velocity_check(table, diameter_m)
    v_calc = rpm_to_surface_speed(table.speed_rpm, diameter_m)
    absdev = table.velocity_m_s - v_calc
    k = int(np.argmax(np.abs(rel)))
    beyond = np.abs(absdev) > VELOCITY_ROUNDING_M_S + 1e-12
    return {
        "diameter_m": float(diameter_m),
        "relative_deviation": [float(x) for x in rel],
        "abs_deviation_m_s": [float(x) for x in absdev],
        "max_abs_rel_deviation": float(abs(rel[k])),
        "speed_at_max_rpm": float(table.speed_rpm[k]),
        "rounding_m_s": VELOCITY_ROUNDING_M_S,
        "rows_beyond_rounding_rpm": [float(x) for x in table.speed_rpm[beyond]],
    }
