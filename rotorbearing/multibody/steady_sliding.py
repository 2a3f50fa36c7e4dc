"""Bring an assembled model, at its static equilibrium at rest, to steady sliding at a spin (in place).

Steady sliding is the state in which the journal spins at Omega and nothing else moves: contact,
friction at the sliding speed ``Omega R``, staves, shaft and supports balance. Two uses:

- the linearisation of :mod:`rotorbearing.stability.linearise` is taken about it;
- a run that starts at speed (``operating.ramp_s = 0`` with the staves preloaded, the start of a run-down
  from the top speed, ``scenarios/calibration_multibody.py --protocol rundown_sliding``) starts from it
  (:func:`rotorbearing.multibody.simulate.simulate_multibody`).

Procedure: the staves are set to their sliding deflection ``F_n mu(Omega R) / k``
(:meth:`SternBearing.preload_staves <rotorbearing.multibody.bearing_object.SternBearing.preload_staves>`),
the spinning nodes get the tilt rates of a steadily turning bent shaft, and a static solve with friction on
finds the balance; twice, since the tilt rates follow the tilts. The rates: the shaft nodes are Tait-Bryan
rigid bodies whose first angle is the spin, so their tilts ``u = (theta_y, theta_z)`` turn with the shaft;
a bend that stands still in the inertial frame has ``u' = -Omega J u`` (``J = [[0, -1], [1, 0]]``):
``theta_y' = Omega theta_z``, ``theta_z' = -Omega theta_y``. Without them the sagging journal would whirl
at the spin in the static solve's velocities, and the water film and the liner's damping would push it.

If the direct solves fail (Newton, from the frictionless equilibrium; met with the 0.1 mm clearance of
preset ``calibrated_film_tight``), the solve is continued through the stern bearing's regularising
stiffness (:data:`rotorbearing.multibody.bearing_object.K_REG_SEQUENCE`), each stage from the last
converged state, and ends with the unregularised solve twice; the state is steady sliding only if those
last two converge. If they do not either, the two solves are repeated without the lands' squeeze film
(its coefficient 0): in steady sliding the journal's centre stands still, so the film carries nothing, but
at a 0.1 mm clearance its coefficient ``c0 / h^3`` on the loaded lands is so large that the velocities the
bent shaft's segments are left with make Newton fail (calibrated_film_tight at 423 rpm). The result says
which way it went (``continued``, ``film_off``, ``stages``).
"""

from __future__ import annotations

import numpy as np

__all__ = ["spinning_tilt_pairs", "set_steady_tilt_rates", "bring_to_steady_sliding"]


def spinning_tilt_pairs(built) -> list:
    """The ODE2 indices ``(theta_y, theta_z)`` of every spinning node: the shaft's nodes and the drive hub."""
    sd = built.mbs.systemData
    pairs = []
    for nd in built.shaft.node_numbers:
        ltg = list(sd.GetNodeLTGODE2(nd))
        pairs.append((ltg[4], ltg[5]))
    hub = getattr(built.handles.get("drive"), "hub_node", None)
    if hub is not None:
        ltg = list(sd.GetNodeLTGODE2(hub))
        pairs.append((ltg[4], ltg[5]))
    return pairs


def set_steady_tilt_rates(built, omega_rad_s, pairs=None) -> None:
    """Spin ``omega_rad_s`` [rad/s] on every spinning node and the tilt rates of a steadily turning bent
    shaft (module docstring), in the Initial and Current configurations."""
    import exudyn as exu

    sd = built.mbs.systemData
    pairs = spinning_tilt_pairs(built) if pairs is None else pairs
    cfgs = (exu.ConfigurationType.Initial, exu.ConfigurationType.Current)
    q = np.array(sd.GetODE2Coordinates(configuration=cfgs[0]))
    qt = np.array(sd.GetODE2Coordinates_t(configuration=cfgs[0]))
    for iy, iz in pairs:
        qt[iy - 1], qt[iy], qt[iz] = omega_rad_s, omega_rad_s * q[iz], -omega_rad_s * q[iy]
    for c in cfgs:
        sd.SetODE2Coordinates(q, configuration=c)
        sd.SetODE2Coordinates_t(qt, configuration=c)


def _solve(built, settings) -> bool:
    import exudyn as exu

    try:  # Exudyn raises when Newton fails (it does not return False)
        return bool(built.mbs.SolveStatic(settings, updateInitialValues=True))
    except exu.SolverError:
        return False


def bring_to_steady_sliding(built, omega_rad_s) -> dict:
    """Steady sliding at ``omega_rad_s`` [rad/s] from the frictionless static equilibrium (module docstring).

    Parameters
    ----------
    built : BuiltModel
        Assembled and at its static equilibrium at rest (:func:`rotorbearing.multibody.static.equilibrate`).
    omega_rad_s : float
        Spin [rad/s].

    Returns
    -------
    dict
        ``converged`` (bool: the last two unregularised solves converged), ``continued`` (bool: the direct
        solves failed and the regularised continuation ran), ``film_off`` (bool: the last two solves ran
        without the water film), ``stages`` (per solve: ``k_reg_fraction``, ``success``, ``film`` when off).
    """
    from rotorbearing.multibody.bearing_object import K_REG_SEQUENCE
    from rotorbearing.multibody.static import static_solver_settings

    bearing = next(c for c in built.components if c.name == "stern_bearing")
    bearing.preload_staves(built, omega_rad_s)
    settings = static_solver_settings(built.params)
    pairs = spinning_tilt_pairs(built)
    ev = built.handles[bearing.name].user_function
    stages = []

    def solves(fractions, **mark) -> bool:
        """One static solve per regularising-stiffness fraction, the tilt rates set before each (they follow
        the tilts of the previous solve); True when the last two converged."""
        for frac in fractions:
            ev.k_reg_n_m = float(frac) * ev.cp.stiffness_n_m
            set_steady_tilt_rates(built, omega_rad_s, pairs)
            stages.append({"k_reg_fraction": float(frac), **mark, "success": _solve(built, settings)})
        return stages[-1]["success"] and stages[-2]["success"]

    try:
        ok = solves((0.0, 0.0))
        continued = not ok
        if continued:
            ok = solves((*K_REG_SEQUENCE, 0.0))  # ends with two unregularised solves
        film_off = not ok and ev.cp.film_n_s_m2 > 0.0
        if film_off:  # the squeeze film carries nothing in steady sliding (the journal's centre stands still)
            ev.film = False
            ok = solves((0.0, 0.0), film=False)
    finally:
        ev.k_reg_n_m, ev.film = 0.0, True
    set_steady_tilt_rates(built, omega_rad_s, pairs)
    return {"converged": bool(ok), "continued": continued, "film_off": film_off, "stages": stages}
