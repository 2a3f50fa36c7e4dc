"""The friction law of a bearing, from its parameter record.

:func:`resolve_friction_law` turns a bearing's ``friction_law`` (and ``friction_table``) into
the law object whose compiled kernel family the bearing element and the stave sub-stepper
evaluate (:mod:`rotorbearing.friction`, :mod:`rotorbearing.kernels.friction`).
"""

from __future__ import annotations

__all__ = ["resolve_friction_law"]


def resolve_friction_law(name, table=""):
    """Friction law for ``params.friction_law`` (and ``params.friction_table``).

    ``"best"`` = the best smooth fit to Table 1 (load-independent, the default);
    ``"best_hersey"`` = its Hersey scaling (Table 1 at 0.2 MPa); ``"table"`` = the CSV table
    mu(v, p) at the path ``table``; else by name (:func:`rotorbearing.friction.fit.law_by_name`).
    """
    from rotorbearing.friction import fit

    if name == "best":
        return fit.best_law()
    if name == "best_hersey":
        return fit.hersey_law(fit.best_law())
    if name == "table":
        from rotorbearing.friction.pressure import load_pressure_table

        return load_pressure_table(table)
    return fit.law_by_name(name)
