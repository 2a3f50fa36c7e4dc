"""Fits of the friction laws to Table 1, their errors, and what the table's slope column is.

All fits and errors use the abscissa ``v = pi D n / 60`` computed from the rpm column
(:attr:`rotorbearing.friction.table.Table1.v_m_s`), not the printed velocity column
(three of its rows disagree with the rpm beyond rounding, see
:func:`rotorbearing.friction.table.velocity_check`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from rotorbearing._validation import ParameterError, check_choice
from rotorbearing.friction.base import FrictionLaw
from rotorbearing.friction.laws import MonotoneInterpolation, PaperEq8, Quadratic, Stribeck
from rotorbearing.friction.table import Table1, load_table1
from rotorbearing.kernels.friction import stribeck_array
from rotorbearing.units import rpm_to_surface_speed

__all__ = [
    "LAW_NAMES",
    "HERSEY_LAW_NAMES",
    "friction_law_choices",
    "hersey_law",
    "SMOOTH_FIT_NAMES",
    "REPRODUCTION_RMS_FACTOR",
    "FitReport",
    "residual_stats",
    "fit_quadratic",
    "fit_stribeck",
    "fit_pchip",
    "paper_eq8_assessment",
    "fit_all",
    "best_law",
    "law_by_name",
    "slope_column_analysis",
    "best_slope_hypothesis",
]

#: Names accepted by :func:`law_by_name`, in the order of :func:`fit_all`.
LAW_NAMES = ("paper_eq8", "quadratic_rpm", "quadratic_m_s", "stribeck", "stribeck_viscous", "pchip")

#: Hersey-scaled variants of :data:`LAW_NAMES` (``"<name>_hersey"``, :class:`~rotorbearing.friction.pressure.HerseyScaled`
#: with Table 1 at :data:`~rotorbearing.friction.pressure.TABLE1_PRESSURE_PA`).
HERSEY_LAW_NAMES = tuple(f"{n}_hersey" for n in LAW_NAMES)


def friction_law_choices() -> tuple:
    """Allowed ``friction_law`` of the multibody parameters.

    ``"best"`` (the default, load-independent), ``"best_hersey"`` (its Hersey scaling),
    :data:`LAW_NAMES`, :data:`HERSEY_LAW_NAMES` and ``"table"`` (a CSV table mu(v, p) named
    by ``friction_table``).
    """
    return ("best", "best_hersey", *LAW_NAMES, *HERSEY_LAW_NAMES, "table")


def hersey_law(base: FrictionLaw, p_ref_pa=None) -> FrictionLaw:
    """:class:`~rotorbearing.friction.pressure.HerseyScaled` of ``base`` (default p_ref: Table 1's 0.2 MPa)."""
    from rotorbearing.friction.pressure import TABLE1_PRESSURE_PA, HerseyScaled

    return HerseyScaled(base, p_ref_pa=TABLE1_PRESSURE_PA if p_ref_pa is None else p_ref_pa)


#: Smooth parametric least-squares fits among which :func:`best_law` chooses.
SMOOTH_FIT_NAMES = ("quadratic_rpm", "quadratic_m_s", "stribeck", "stribeck_viscous")

#: Eq. (8) "reproduces" Table 1 if its rms error is at most this factor times the rms of
#: the least-squares quadratic. Rounding the least-squares coefficients to the digits
#: printed in eq. (8) (0.354, -0.0019, 0.000003) raises the rms by only 0.15 %, so 10 %
#: is a generous allowance for printing precision.
REPRODUCTION_RMS_FACTOR = 1.10


@dataclass(frozen=True, eq=False)
class FitReport:
    """A friction law and how well it reproduces Table 1.

    Attributes
    ----------
    name : str
        Law name (a key of :data:`LAW_NAMES`).
    law : FrictionLaw
        The (fitted or published) law.
    coefficients : dict
        Its coefficients, units in the keys or as documented by the law class.
    rms : float
        Root-mean-square of ``mu_law - mu_table`` over the rows [-].
    max_abs_error : float
        Largest ``|mu_law - mu_table|`` [-].
    speed_at_max_rpm, v_at_max_m_s : float
        Where that error occurs [rpm], [m/s].
    residuals : tuple of float
        ``mu_law - mu_table`` per row, in table order [-].
    reproduces_table : bool or None
        For eq. (8): whether it reproduces Table 1 (see :data:`REPRODUCTION_RMS_FACTOR`);
        None for the fitted laws.
    note : str
        Plain-language remark (for eq. (8), the verdict with numbers).
    """

    name: str
    law: FrictionLaw
    coefficients: dict
    rms: float
    max_abs_error: float
    speed_at_max_rpm: float
    v_at_max_m_s: float
    residuals: tuple
    reproduces_table: bool | None = None
    note: str = ""
    extra: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready summary (without the law object)."""
        out = {
            "law": type(self.law).__name__,
            "coefficients": dict(self.coefficients),
            "rms": self.rms,
            "max_abs_error": self.max_abs_error,
            "speed_at_max_rpm": self.speed_at_max_rpm,
            "v_at_max_m_s": self.v_at_max_m_s,
            "residuals": list(self.residuals),
            "valid_range_m_s": list(self.law.valid_range_m_s),
            "outside": self.law.outside,
        }
        if self.reproduces_table is not None:
            out["reproduces_table"] = self.reproduces_table
        if self.note:
            out["note"] = self.note
        out.update(self.extra)
        return out


def residual_stats(law: FrictionLaw, table: Table1) -> dict:
    """Errors of ``law`` against Table 1 at ``v = pi D n / 60``.

    Returns
    -------
    dict
        ``residuals`` (ndarray, law - table), ``rms``, ``max_abs_error``,
        ``speed_at_max_rpm``, ``v_at_max_m_s``.
    """
    res = np.asarray(law.mu(table.v_m_s), dtype=float) - table.mu
    k = int(np.argmax(np.abs(res)))
    return {
        "residuals": res,
        "rms": float(np.sqrt(np.mean(res**2))),
        "max_abs_error": float(abs(res[k])),
        "speed_at_max_rpm": float(table.speed_rpm[k]),
        "v_at_max_m_s": float(table.v_m_s[k]),
    }


def fit_quadratic(table: Table1, variable="rpm", *, name=None) -> Quadratic:
    """Least-squares quadratic ``mu = c0 + c1 x + c2 x^2`` through all rows of Table 1.

    Parameters
    ----------
    table : Table1
    variable : {"rpm", "m_s"}
        x = n [rpm] or x = v = pi D n / 60 [m/s].
    name : str, optional
        Default ``"quadratic_<variable>"``.

    Returns
    -------
    Quadratic
        Its residual satisfies the normal equations ``A^T r = 0``, A = [1, x, x^2].

    Notes
    -----
    Both variables give the same curve (rms 0.0372); with n in rpm the coefficients are
    c0 = 0.3536, c1 = -1.923e-3 /rpm, c2 = 3.042e-6 /rpm^2.
    """
    check_choice("variable", variable, ("rpm", "m_s"))
    x = table.speed_rpm if variable == "rpm" else table.v_m_s
    basis = np.column_stack([np.ones_like(x), x, x**2])
    coef, *_ = np.linalg.lstsq(basis, table.mu, rcond=None)
    return Quadratic(
        c0=float(coef[0]),
        c1=float(coef[1]),
        c2=float(coef[2]),
        variable=variable,
        diameter_m=table.diameter_m,
        valid_range_m_s=table.range_m_s,
        name=name or f"quadratic_{variable}",
    )


def fit_stribeck(table: Table1, viscous=False, *, name=None) -> Stribeck:
    """Nonlinear least-squares fit of ``mu1 + (mu0 - mu1) exp(-a v) + b v`` to Table 1.

    Parameters
    ----------
    table : Table1
    viscous : bool
        Fit the viscous slope b >= 0 too (else b = 0, eq. (5) of the paper).
    name : str, optional
        Default ``"stribeck"`` or ``"stribeck_viscous"``.

    Returns
    -------
    Stribeck

    Notes
    -----
    ``scipy.optimize.least_squares`` (trust-region reflective) with bounds mu0, mu1, a > 0
    and b >= 0, started from mu0 = 1.5 max(mu), mu1 = min(mu), a = 2 / median(v). On
    Table 1: mu0 = 0.633, mu1 = 0.112, a = 3.18 s/m, rms 0.0076; with b the fit barely
    moves (b = 5e-4 s/m, rms 0.0076 as well). Starts with a between 1 and 10 s/m reach
    the same minimum.
    """
    v, mu = table.v_m_s, table.mu
    x0 = [1.5 * float(mu.max()), float(mu.min()), 2.0 / float(np.median(v))]
    lower = [1e-9, 1e-9, 1e-9]
    if viscous:
        x0.append(1e-3)
        lower.append(0.0)

    v = np.ascontiguousarray(v, dtype=float)

    def resid(p):
        b = p[3] if viscous else 0.0
        return stribeck_array(float(p[0]), float(p[1]), float(p[2]), float(b), v) - mu

    sol = least_squares(resid, x0, bounds=(lower, [np.inf] * len(x0)), x_scale="jac", xtol=1e-14, ftol=1e-14)
    if not sol.success:  # pragma: no cover - not observed on Table 1
        raise ParameterError(f"Stribeck fit did not converge: {sol.message}")
    p = sol.x
    return Stribeck(
        mu0=float(p[0]),
        mu1=float(p[1]),
        a=float(p[2]),
        b=float(p[3]) if viscous else 0.0,
        valid_range_m_s=table.range_m_s,
        name=name or ("stribeck_viscous" if viscous else "stribeck"),
    )


def fit_pchip(table: Table1, *, name="pchip") -> MonotoneInterpolation:
    """PCHIP interpolation of mu against ``v = pi D n / 60`` through every row of Table 1."""
    return MonotoneInterpolation(
        v_nodes_m_s=tuple(table.v_m_s), mu_nodes=tuple(table.mu), name=name
    )


def paper_eq8_assessment(table: Table1) -> dict:
    """How well the published eq. (8) reproduces Table 1, with numbers.

    Returns
    -------
    dict
        ``rms``, ``max_abs_error``, ``speed_at_max_rpm``, ``mean_error`` (bias),
        ``rms_least_squares`` (best possible quadratic), ``rms_ratio``,
        ``least_squares_coefficients_rpm``, ``best_c0_with_published_c1_c2`` and the rms
        it gives, ``rms_if_variable_m_s`` (the formula read with v in m/s),
        ``reproduces_table`` and ``text`` (a plain sentence).

    Notes
    -----
    On Table 1: rms 0.068 against 0.037 for the least-squares quadratic (ratio 1.83),
    worst +0.108 at 87 rpm, mean bias +0.057. The published c1, c2 are the least-squares
    values rounded (-1.92e-3 -> -0.0019, 3.04e-6 -> 0.000003); with them the best constant
    is 0.352, not 0.409.
    """
    eq8 = PaperEq8(diameter_m=table.diameter_m)
    st = residual_stats(eq8, table)
    lsq = fit_quadratic(table, "rpm")
    rms_lsq = residual_stats(lsq, table)["rms"]
    n = table.speed_rpm
    best_c0 = float(np.mean(table.mu - eq8.c1 * n - eq8.c2 * n**2))
    rms_best_c0 = residual_stats(PaperEq8(c0=best_c0, diameter_m=table.diameter_m), table)["rms"]
    v = table.v_m_s
    mu_m_s = eq8.c0 + eq8.c1 * v + eq8.c2 * v**2
    rms_m_s = float(np.sqrt(np.mean((mu_m_s - table.mu) ** 2)))
    ratio = st["rms"] / rms_lsq
    worst = float(st["residuals"][np.argmax(np.abs(st["residuals"]))])
    ok = bool(ratio <= REPRODUCTION_RMS_FACTOR)
    if ok:
        text = (
            f"Eq. (8) reproduces Table 1 to printing precision: rms {st['rms']:.4f} vs "
            f"{rms_lsq:.4f} for the least-squares quadratic."
        )
    else:
        text = (
            f"Eq. (8) (f = 0.000003 n^2 - 0.0019 n + 0.409, n in rpm) does not reproduce Table 1: "
            f"its rms error is {st['rms']:.4f}, {ratio:.2f} times the {rms_lsq:.4f} of the "
            f"least-squares quadratic, and its worst error is {worst:+.3f}"
            f" at {st['speed_at_max_rpm']:g} rpm (mean bias {float(np.mean(st['residuals'])):+.3f}). "
            f"The least-squares constant is {lsq.c0:.4f}, not 0.409; read with v in m/s "
            f"the formula is off by rms {rms_m_s:.3f}."
        )
    return {
        "rms": st["rms"],
        "max_abs_error": st["max_abs_error"],
        "speed_at_max_rpm": st["speed_at_max_rpm"],
        "mean_error": float(np.mean(st["residuals"])),
        "rms_least_squares": rms_lsq,
        "rms_ratio": ratio,
        "least_squares_coefficients_rpm": lsq.coefficients,
        "best_c0_with_published_c1_c2": best_c0,
        "rms_with_best_c0": rms_best_c0,
        "rms_if_variable_m_s": rms_m_s,
        "reproduces_table": ok,
        "text": text,
    }


def _report(name, law, table, **kw) -> FitReport:
    st = residual_stats(law, table)
    return FitReport(
        name=name,
        law=law,
        coefficients=law.coefficients,
        rms=st["rms"],
        max_abs_error=st["max_abs_error"],
        speed_at_max_rpm=st["speed_at_max_rpm"],
        v_at_max_m_s=st["v_at_max_m_s"],
        residuals=tuple(float(r) for r in st["residuals"]),
        **kw,
    )


def fit_all(table: Table1 | None = None) -> dict:
    """Fit every law to Table 1 and report its errors.

    Parameters
    ----------
    table : Table1, optional
        Default :func:`~rotorbearing.friction.table.load_table1` ().

    Returns
    -------
    dict of str -> FitReport
        Keys :data:`LAW_NAMES`: ``paper_eq8`` (published, not fitted; carries
        ``reproduces_table`` and a ``note``), ``quadratic_rpm``, ``quadratic_m_s``,
        ``stribeck``, ``stribeck_viscous``, ``pchip`` (rms 0 by construction).
    """
    table = table if table is not None else load_table1()
    a = paper_eq8_assessment(table)
    out = {
        "paper_eq8": _report(
            "paper_eq8",
            PaperEq8(diameter_m=table.diameter_m, valid_range_m_s=table.range_m_s),
            table,
            reproduces_table=a["reproduces_table"],
            note=a["text"],
            extra={
                "rms_ratio_to_least_squares": a["rms_ratio"],
                "best_c0_with_published_c1_c2": a["best_c0_with_published_c1_c2"],
            },
        )
    }
    for name in LAW_NAMES[1:]:
        out[name] = _report(name, law_by_name(name, table), table)
    return out


def best_law(table: Table1 | None = None, fits=None) -> FrictionLaw:
    """The smooth parametric fit with the lowest rms error against Table 1.

    Chooses among :data:`SMOOTH_FIT_NAMES` (the two least-squares quadratics and the two
    Stribeck fits). The PCHIP interpolation is excluded: it passes through every point,
    so its rms is zero by construction and says nothing about the quality of a law.
    Eq. (8) is published, not fitted, and is excluded too. Note that "stribeck_viscous"
    contains "stribeck" (b = 0), so its rms can only be lower or equal; on Table 1 the
    difference is 0.14 % (0.007609 vs 0.007619).

    Parameters
    ----------
    table : Table1, optional
    fits : dict of str -> FitReport, optional
        Output of :func:`fit_all` (computed if omitted).
    """
    fits = fits if fits is not None else fit_all(table)
    name = min(SMOOTH_FIT_NAMES, key=lambda k: fits[k].rms)
    return fits[name].law


def law_by_name(name: str, table: Table1 | None = None) -> FrictionLaw:
    """A law of :data:`LAW_NAMES` or :data:`HERSEY_LAW_NAMES`, fitted to ``table`` (default: Table 1 from models/).

    Raises
    ------
    ParameterError
        For an unknown name; the message lists the allowed names.
    """
    if name in HERSEY_LAW_NAMES:
        return hersey_law(law_by_name(name[: -len("_hersey")], table))
    if name not in LAW_NAMES:
        raise ParameterError(
            f"friction law name = {name!r} is unknown; allowed names: {list(LAW_NAMES) + list(HERSEY_LAW_NAMES)}"
        )
    table = table if table is not None else load_table1()
    if name == "paper_eq8":
        return PaperEq8(diameter_m=table.diameter_m, valid_range_m_s=table.range_m_s)
    if name == "quadratic_rpm":
        return fit_quadratic(table, "rpm")
    if name == "quadratic_m_s":
        return fit_quadratic(table, "m_s")
    if name == "stribeck":
        return fit_stribeck(table, viscous=False)
    if name == "stribeck_viscous":
        return fit_stribeck(table, viscous=True)
    return fit_pchip(table)


# --------------------------------------------------------------------------- slope column
def _difference_candidates(table: Table1) -> dict:
    """Finite-difference slope estimates per rpm (NaN where undefined) and their rounding bound."""
    order = np.argsort(table.speed_rpm)  # ascending speed
    n, mu = table.speed_rpm[order], table.mu[order]
    vt = table.velocity_m_s[order]
    m = len(n)
    fwd, bwd, cen, grad = (np.full(m, np.nan) for _ in range(4))
    fwd_tol, bwd_tol, cen_tol = (np.full(m, np.nan) for _ in range(3))
    fwd_v = np.full(m, np.nan)
    dn = np.diff(n)
    seg = np.diff(mu) / dn
    fwd[:-1], fwd_tol[:-1] = seg, 1e-3 / dn  # mu printed to 0.001: each value +-0.0005
    bwd[1:], bwd_tol[1:] = seg, 1e-3 / dn
    cen[1:-1] = (mu[2:] - mu[:-2]) / (n[2:] - n[:-2])
    cen_tol[1:-1] = 1e-3 / (n[2:] - n[:-2])
    h1, h2 = n[1:-1] - n[:-2], n[2:] - n[1:-1]  # derivative of the quadratic through 3 nodes
    grad[1:-1] = (h1**2 * mu[2:] - h2**2 * mu[:-2] + (h2**2 - h1**2) * mu[1:-1]) / (h1 * h2 * (h1 + h2))
    dv_dn = float(rpm_to_surface_speed(1.0, table.diameter_m))
    fwd_v[:-1] = np.diff(mu) / np.diff(vt) * dv_dn
    inv = np.empty(m, dtype=int)
    inv[order] = np.arange(m)  # back to table order
    return {
        "forward_difference_rpm": (fwd[inv], fwd_tol[inv]),
        "backward_difference_rpm": (bwd[inv], bwd_tol[inv]),
        "central_difference_rpm": (cen[inv], cen_tol[inv]),
        "three_point_quadratic_rpm": (grad[inv], None),
        "forward_difference_velocity_column": (fwd_v[inv], None),
    }


def slope_column_analysis(table: Table1 | None = None) -> dict:
    """Compare the paper's "Slope" column with candidate definitions of d mu / d n [1/rpm].

    Candidates (speed-ascending terms; the table itself is printed in descending speed):

    - ``forward_difference_rpm``: ``(mu(n_next_higher) - mu(n)) / (n_next_higher - n)``, the
      slope of the segment to the row printed above; undefined at 489 rpm, exactly where
      the paper leaves the cell empty;
    - ``backward_difference_rpm``: segment to the next lower speed (undefined at 22 rpm);
    - ``central_difference_rpm``: ``(mu_{k+1} - mu_{k-1}) / (n_{k+1} - n_{k-1})``;
    - ``three_point_quadratic_rpm``: derivative at the node of the quadratic through it and
      its two neighbours (a local fit);
    - ``forward_difference_velocity_column``: like the first but against the printed
      velocity column, converted to per rpm with ``dv/dn = pi D / 60``;
    - ``<law>_derivative`` for ``paper_eq8``, ``quadratic_rpm``, ``stribeck`` and ``pchip``:
      ``dmu_dv * dv/dn``.

    Parameters
    ----------
    table : Table1, optional

    Returns
    -------
    dict of str -> dict
        Per candidate: ``n_compared`` (rows where both exist), ``rms_abs_per_rpm``,
        ``max_abs_per_rpm``, ``speed_at_max_rpm``, ``rms_rel`` and ``max_rel`` (relative
        to the paper's value), ``sign_matches`` (rows with the same sign) and, for the
        finite differences in rpm, ``within_rounding`` (rows whose deviation is within
        the +-0.001/dn that the 3-decimal rounding of mu allows); ``rms_rel_negative_rows``
        and ``max_rel_negative_rows`` restrict the relative error to the negative slopes
        (22-141 rpm), the ones the paper uses as q_s.

    Notes
    -----
    Result on Table 1: the paper's slope is a forward difference (slope of the segment to
    the next higher speed), not a derivative of eq. (8) or of any global or local fit.
    Best is the forward difference against the printed velocity column converted to per
    rpm: rms deviation 1.5e-4 /rpm, within 4.6 % of every negative slope (22-141 rpm), but
    +83 % at 196 rpm where the slope is tiny. The same difference against the rpm column:
    rms 7.7e-4 /rpm, within 19.5 % of the negative slopes, within the +-0.001/dn rounding
    bound in 6 of 10 rows. Both reproduce the empty cell at 489 rpm. Neither is exact
    (q_s = -0.000722545 at 87 rpm vs -0.000718 and -0.000741), which suggests the slopes
    were computed from unrounded measurements. Backward and central differences and the
    three-point quadratic have rms_rel 1.1-3.5 and a wrong sign at 196 rpm; derivatives
    of eq. (8) or the least-squares quadratic have rms_rel about 16 and the wrong sign at
    196 and 222 rpm.
    """
    table = table if table is not None else load_table1()
    paper = table.slope_per_rpm
    cands = _difference_candidates(table)
    dv_dn = float(rpm_to_surface_speed(1.0, table.diameter_m))
    for law_name in ("paper_eq8", "quadratic_rpm", "stribeck", "pchip"):
        law = law_by_name(law_name, table)
        cands[f"{law_name}_derivative"] = (np.asarray(law.dmu_dv(table.v_m_s)) * dv_dn, None)
    out = {}
    for name, (est, tol) in cands.items():
        ok = np.isfinite(est) & np.isfinite(paper)
        dev = est[ok] - paper[ok]
        rel = dev / np.abs(paper[ok])
        k = int(np.argmax(np.abs(dev)))
        entry = {
            "n_compared": int(ok.sum()),
            "rms_abs_per_rpm": float(np.sqrt(np.mean(dev**2))),
            "max_abs_per_rpm": float(np.abs(dev[k])),
            "speed_at_max_rpm": float(table.speed_rpm[ok][k]),
            "rms_rel": float(np.sqrt(np.mean(rel**2))),
            "max_rel": float(np.max(np.abs(rel))),
            "sign_matches": int(np.sum(np.sign(est[ok]) == np.sign(paper[ok]))),
            "estimate_per_rpm": [None if not np.isfinite(x) else float(x) for x in est],
        }
        neg = paper[ok] < 0  # the rows the paper uses as q_s (22-141 rpm)
        entry["rms_rel_negative_rows"] = float(np.sqrt(np.mean(rel[neg] ** 2))) if neg.any() else None
        entry["max_rel_negative_rows"] = float(np.max(np.abs(rel[neg]))) if neg.any() else None
        if tol is not None:
            entry["within_rounding"] = int(np.sum(np.abs(dev) <= tol[ok] * (1 + 1e-9)))
        out[name] = entry
    return out


def best_slope_hypothesis(analysis: dict, *, metric="rms_rel") -> str:
    """Name of the candidate in :func:`slope_column_analysis` output with the smallest ``metric``.

    Only candidates compared on at least all but one of the paper's slope values count
    (the paper gives 10 slopes; central differences cover only 9, which is allowed).
    """
    check_choice("metric", metric, ("rms_rel", "rms_abs_per_rpm", "max_rel", "max_abs_per_rpm"))
    n_max = max(e["n_compared"] for e in analysis.values())
    eligible = {k: e for k, e in analysis.items() if e["n_compared"] >= n_max - 1}
    return min(eligible, key=lambda k: eligible[k][metric])
