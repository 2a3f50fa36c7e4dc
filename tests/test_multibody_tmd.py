"""The tuned mass damper: closed-form two-degree-of-freedom frequencies, static deflection, and its
presence in the static problem, the modes, the Campbell diagram, the time simulation and the CLI.

Closed forms (computed here, not by the code under test):

- the first pinned-pinned bending mode of the shaft as a lumped primary system: modal mass
  ``M = rho A L / 2`` at midspan (sine mode of unit midspan amplitude) and the Euler-Bernoulli
  frequency ``w1 = (pi / L)^2 sqrt(E I / (rho A))``; with a damper of mass ``m = mu M`` tuned to w1
  at midspan, the undamped two-degree-of-freedom system ``[[M, 0], [0, m]] x'' + [[K + k, -k],
  [-k, k]] x = 0`` has ``(w / w1)^2 = 1 + mu / 2 -/+ sqrt(mu + mu^2 / 4)`` (Den Hartog 1956,
  section 3.2). The shaft model differs from this lumped system by shear and rotary inertia
  (Timoshenko 0.17 % below Euler-Bernoulli for mode 1) and by the other modes' flexibility at
  midspan (mode 2 has a node there; mode 3, 9x the frequency, shifts the pair by about
  mu (w1/w3)^2 = 6e-4): 0.5 % tolerance against a split of +-10 %;
- the static stretch of the damper's spring under its weight, ``-m g / k`` (g = 9.81 m/s^2), and
  the force balance of the shaft with it: the supports and the stern bearing carry the shaft's
  weight, the extra load and the damper's weight.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import rotorbearing as rb
from rotorbearing.multibody.modes import campbell, compute_modes
from rotorbearing.multibody.static import solve_static

pytestmark = pytest.mark.exudyn

MU = 0.05


def _lumped_mode1(p):
    s = p.shaft
    w1 = (math.pi / s.length_m) ** 2 * math.sqrt(s.youngs_modulus_pa * s.second_moment_m4
                                               / (s.density_kg_m3 * s.area_m2))
    return s.density_kg_m3 * s.area_m2 * s.length_m / 2.0, w1


def _with_tmd(p, **fields):
    M, w1 = _lumped_mode1(p)
    m = MU * M
    tmd = {"kind": "tuned_mass_damper", "name": "tmd", "position_m": 0.5 * p.shaft.length_m, "mass_kg": m,
           "stiffness_n_m": m * w1**2, **fields}
    return rb.override(p, {"components": [tmd]})


def _expected_pair_hz(w1):
    r = 1.0 + MU / 2.0
    root = math.sqrt(MU + MU**2 / 4.0)
    return (w1 * math.sqrt(r - root) / (2 * math.pi), w1 * math.sqrt(r + root) / (2 * math.pi))


def test_tmd_splits_the_first_pinned_pinned_mode_as_the_two_dof_closed_form():
    """Modes of the shaft with the tuned damper at midspan: the first bending pair splits into the two
    frequencies of the lumped two-degree-of-freedom system (module docstring), within 0.5 %."""
    p = _with_tmd(rb.load_params())
    _, w1 = _lumped_mode1(p)
    lo, hi = _expected_pair_hz(w1)
    res = compute_modes(p, "pinned-pinned", 0.0, 4)
    f = res.bending_frequencies_hz
    assert f[0] == pytest.approx(lo, rel=5e-3)
    assert f[1] == pytest.approx(hi, rel=5e-3)
    assert hi / lo > 1.2  # the split is real: 13.4 vs 16.8 Hz
    # without the damper the first mode sits between the two
    plain = compute_modes(rb.load_params(), "pinned-pinned", 0.0, 2).bending_frequencies_hz[0]
    assert lo < plain < hi


def test_tmd_in_the_campbell_diagram_and_the_service_modes():
    """The Campbell diagram is built from the same component list: at 0 rpm its first forward and
    backward whirl are the lower closed-form frequency (0.5 %); at 489 rpm they split by less than
    the shaft's own gyroscopic split allows (a point mass has no polar inertia). In the service
    supports the damper adds one bending pair below the first one of the shaft alone."""
    p = _with_tmd(rb.load_params())
    lo, _ = _expected_pair_hz(_lumped_mode1(p)[1])
    c = campbell(p, [0.0, 489.0], supports="pinned-pinned", n_modes=2)
    assert c.forward_hz[0, 0] == pytest.approx(lo, rel=5e-3)
    assert c.backward_hz[0, 0] == pytest.approx(lo, rel=5e-3)
    assert 0.0 <= c.forward_hz[1, 0] - c.backward_hz[1, 0] < 0.05
    with_tmd = compute_modes(p, "service", 0.0, 3).bending_frequencies_hz
    alone = compute_modes(rb.load_params(), "service", 0.0, 3).bending_frequencies_hz
    assert with_tmd[0] < alone[0] < with_tmd[1]


def _quick_loaded():
    return rb.CaseSpec.from_preset("quick", "0.2mpa", 87.0).params


def test_tmd_static_deflection_and_force_balance():
    """Static problem: the damper's spring stretches by -m g / k, and the supports and the stern bearing
    carry the shaft's weight, the 0.2 MPa load and the damper's weight (relative residual < 1e-6)."""
    p = _with_tmd(_quick_loaded())
    tmd = p.component("tmd")
    r = solve_static(p)
    assert r.converged
    part = r.components["tmd"]
    assert part["relative_displacement_yz_m"][1] == pytest.approx(-tmd.mass_kg * 9.81 / tmd.stiffness_n_m, rel=1e-9)
    assert part["force_on_shaft_yz_n"][1] == pytest.approx(-tmd.mass_kg * 9.81, rel=1e-9)
    s = p.shaft
    weight = s.density_kg_m3 * s.area_m2 * s.length_m * 9.81
    extra = 0.2e6 * s.diameter_m * p.stern_bearing.length_m
    carried = r.stern_bearing_force_yz_n[1] + r.forward_bearing_force_n[1]
    assert carried == pytest.approx(weight + extra + tmd.mass_kg * 9.81, rel=1e-6)
    assert r.to_dict()["components"]["tmd"]["force_on_shaft_yz_n"][1] == pytest.approx(-tmd.mass_kg * 9.81, rel=1e-9)


def test_tmd_in_the_time_simulation_signals_namespaced():
    """A short run of the quick model with the damper: its signals come under its name, the spring law
    holds on them (force on the shaft = k x stretch, from two different sensors, 1e-6) and the
    stern bearing's signals keep their names."""
    p = rb.override(_with_tmd(_quick_loaded()), {"operating.record_s": 0.01, "operating.settle_s": 0.0})
    res = rb.simulate(p)
    assert res.status == "success", res.message
    for key in ("displacement_y", "displacement_z", "relative_y", "relative_z", "force_on_shaft_y",
                "force_on_shaft_z"):
        assert f"tmd.{key}" in res.signals and np.all(np.isfinite(res.signals[f"tmd.{key}"]))
    assert "normal_force" in res.signals and "displacement_z" not in res.signals
    k = p.component("tmd").stiffness_n_m
    np.testing.assert_allclose(res.signals["tmd.force_on_shaft_z"], k * res.signals["tmd.relative_z"],
                               rtol=1e-6, atol=1e-6 * k * 1e-6)
    assert res.units["tmd.relative_z"] == "m"


def test_tmd_reaches_the_cli(tmp_path, capsys):
    """`rotorbearing static --params FILE --json` with a [[components]] damper reports its summary under
    its name (stretch -m g / k); `rotorbearing modes --params FILE --set tmd.position_m=2.5` gives the
    lower closed-form frequency of the damper tuned to the first pinned-pinned mode (0.5 %)."""
    from rotorbearing.cli import main

    M, w1 = _lumped_mode1(rb.load_params())
    m, k = MU * M, MU * M * w1**2
    f = tmp_path / "tmd.toml"
    f.write_text(f'[shaft]\nn_elements = 20\n[stern_bearing]\nn_segments = 4\n[[components]]\n'
                 f'kind = "tuned_mass_damper"\nname = "tmd"\nposition_m = 1.0\nmass_kg = {m!r}\n'
                 f'stiffness_n_m = {k!r}\n')
    assert main(["static", "--params", str(f), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["components"]["tmd"]["relative_displacement_yz_m"][1] == pytest.approx(-m * 9.81 / k, rel=1e-9)
    assert main(["modes", "--params", str(f), "--set", "tmd.position_m=2.5", "--json"]) == 0
    modes = json.loads(capsys.readouterr().out)
    assert modes["bending_frequencies_hz"][0] == pytest.approx(_expected_pair_hz(w1)[0], rel=5e-3)


def test_den_hartog_damper_complex_eigenvalues_match_the_two_dof_closed_form():
    """Damped: the damper at Den Hartog's optimum for the first pinned-pinned mode (mu = 0.05; f_d =
    f1 / (1 + mu), zeta_d = sqrt(3 mu / (8 (1 + mu)^3)), written out here). The model's linearisation,
    built from the same component list as the modes (mass, stiffness and damping matrices from Exudyn,
    projected into the constraints' null space), has the two lowest complex eigenvalues of the lumped
    system ``(M s^2 + c s + K + k)(m s^2 + c s + k) - (c s + k)^2 = 0`` (numpy roots of the quartic):
    within 1 % in frequency and 0.005 in damping ratio (the shaft's own damping, beta = 1e-5 s, adds
    beta w1 / 2 = 5e-4)."""
    import exudyn as exu

    from rotorbearing.multibody.modes import linear_components

    p0 = rb.load_params()
    M, w1 = _lumped_mode1(p0)
    m = MU * M
    w_d = w1 / (1.0 + MU)
    zeta_d = math.sqrt(3.0 * MU / (8.0 * (1.0 + MU) ** 3))
    k, c = m * w_d**2, 2.0 * zeta_d * m * w_d
    p = _with_tmd(p0, stiffness_n_m=k, damping_n_s_m=c)
    quartic = np.polymul([M, c, M * w1**2 + k], [m, c, k]) - np.pad(np.polymul([c, k], [c, k]), (2, 0))
    expected = sorted((r for r in np.roots(quartic) if r.imag > 0), key=lambda r: r.imag)

    mbs = exu.SystemContainer().AddSystem()

    class _Ctx:
        handles = {}

    for comp in linear_components(p, "pinned-pinned"):
        _Ctx.handles[comp.name] = comp.add(mbs, _Ctx)
    mbs.Assemble()
    Mr, Kr, Dr = (np.asarray(a) for a in mbs.ComputeLinearizedSystem(projectIntoConstraintNullspace=True)[:3])
    n = Mr.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(Mr, Kr), -np.linalg.solve(Mr, Dr)]])
    s = np.linalg.eigvals(A)
    s = sorted((v for v in s if v.imag > 2 * math.pi * 1.0), key=lambda v: v.imag)
    got = [s[0], s[2]]  # each root twice: the y and z planes
    assert abs(s[0] - s[1]) < 1e-6 * abs(s[0]) and abs(s[2] - s[3]) < 1e-6 * abs(s[2])
    for g, e in zip(got, expected):
        assert abs(g) == pytest.approx(abs(e), rel=1e-2)
        assert -g.real / abs(g) == pytest.approx(-e.real / abs(e), abs=5e-3)
    assert -expected[0].real / abs(expected[0]) > 0.05  # the optimum damps both modes by several per cent


def test_tmd_sweep_end_to_end(tmp_path):
    """A sweep spec with [[components]] and the damper's mass on its grid runs through the sweep engine
    (serial executor, two short cases): every case's record carries the damper (the swept value, its kind)."""
    import json as _json

    from rotorbearing.sweep.run import run_sweep

    spec = tmp_path / "tmd_sweep.toml"
    spec.write_text('base_model = "multibody"\nname = "tmd_sweep"\n'
                    '[[components]]\nkind = "tuned_mass_damper"\nname = "tmd"\nposition_m = 2.5\n'
                    'mass_kg = 20.0\nstiffness_n_m = 2e6\n'
                    '[base]\n"shaft.n_elements" = 10\n"stern_bearing.n_segments" = 4\n"operating.ramp_s" = 0.02\n'
                    '"operating.settle_s" = 0.0\n"operating.record_s" = 0.01\n'
                    '[grid]\n"tmd.mass_kg" = [10.0, 40.0]\n')
    _, outcomes, summary = run_sweep(spec, tmp_path / "out", executor="serial", progress=False)
    assert [o.status for o in outcomes] == ["done", "done"], [(o.status, o.error) for o in outcomes]
    files = sorted((tmp_path / "out" / "cases").glob("*.json"))
    records = [_json.loads(f.read_text())["record"] for f in files]
    assert sorted(r["params"]["tmd.mass_kg"] for r in records) == [10.0, 40.0]
    assert all(r["params"]["tmd.kind"] == "tuned_mass_damper" for r in records)
