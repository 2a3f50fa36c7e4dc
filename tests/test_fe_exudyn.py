"""The Exudyn prototype of the FE shaft (benchmarks/bench_fe_shaft.py): ObjectGenericODE2 with its matrices.

References: scipy's generalized symmetric eigensolver on the same matrices (an independent solver),
and the exact free vibration of one undamped mode, ``q(t) = phi cos(omega t)``; generalized-alpha
without numerical damping (spectral radius 1, the trapezoidal rule) lengthens the period by
(omega h)^2 / 12 (Hughes 1987, sec. 9.3), 7e-6 for the 15 Hz mode at h = 1e-4 s.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from rotorbearing.fe import FeShaftParams, build_fe_shaft, pinned_pinned
from rotorbearing.fe.modal import undamped_modes
from rotorbearing.fe.reduction import craig_bampton

pytestmark = pytest.mark.exudyn

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_fe_shaft.py"


@pytest.fixture
def bench():
    spec = importlib.util.spec_from_file_location("bench_fe_shaft", BENCH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("reduced", [False, True])
def test_generic_ode2_eigenvalues_equal_numpy(bench, reduced):
    """Free-free, 10 elements (full: 66 coordinates; CB with the ends as boundary and 8 modes): Exudyn's
    ComputeODE2Eigenvalues equals scipy's eigh on the same M, K to 1e-8 for every elastic frequency,
    with 6 rigid-body modes in both."""
    model = build_fe_shaft(FeShaftParams(n_elements=10))
    if reduced:
        model = craig_bampton(model, (0.0, 5.0), 8)
    r = bench.eigen_check(model, f_max_hz=1e6)
    assert r["n_rigid_exudyn"] == r["n_rigid_numpy"] == 6
    assert r["n_compared"] == model.n_coordinates - 6
    assert r["max_rel_diff"] < 1e-8


def test_generic_ode2_free_vibration_of_one_mode(bench):
    """Pinned-pinned, no damping, started in the first bending mode (15 Hz): over 0.1 s (1.5 periods, step
    1e-4 s) Exudyn's response equals phi cos(omega t) to 1e-3 of the amplitude at every step (the
    integrator's phase error is ~7e-5 rad by then)."""
    import exudyn as exu

    model = build_fe_shaft(FeShaftParams(n_elements=10), pinned_pinned(5.0))
    f, phi = undamped_modes(model)
    k = int(np.argmax(f > 0.5))  # first elastic mode (after the free torsion)
    mode = phi[:, k] / np.max(np.abs(phi[:, k])) * 1e-3
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node, _ = bench.add_generic_ode2(mbs, model, sparse=True)
    mbs.SetNodeParameter(node, "initialCoordinates", list(mode))
    sens = mbs.AddSensor(exu.itemInterface.SensorNode(nodeNumber=node, storeInternal=True,
                                                      outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    ss = bench._settings(1e-4, 0.1)
    ss.timeIntegration.generalizedAlpha.spectralRadius = 1.0  # no numerical damping
    assert mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.GeneralizedAlpha)
    data = np.asarray(mbs.GetSensorStoredData(sens))
    t, q = data[:, 0], data[:, 1:]
    exact = np.outer(np.cos(2 * math.pi * f[k] * t), mode)
    assert t[-1] == pytest.approx(0.1)
    assert np.max(np.abs(q - exact)) < 1e-3 * np.max(np.abs(mode))


def test_generic_ode2_gyroscopic_eigenvalues_equal_numpy(bench):
    """Pinned-pinned, 10 elements, 3000 rpm, the gyroscopic matrix times the spin as ObjectGenericODE2's
    damping matrix: Exudyn's complex eigenvalues (computeComplexEigenvalues) equal the first-order
    eigenproblem solved by numpy (rotorbearing.fe.modal.complex_modes) to 1e-8 for every mode above
    0.5 Hz (forward and backward whirl split included), with zero real parts (gyroscopic forces do no work)."""
    import exudyn as exu

    from rotorbearing.fe.modal import complex_modes

    model = build_fe_shaft(FeShaftParams(n_elements=10), pinned_pinned(5.0))
    om = 3000.0 * 2 * math.pi / 60.0
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    bench.add_generic_ode2(mbs, model, damping=om * model.gyroscopic)
    mbs.Assemble()
    ev, _ = mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=True, useAbsoluteValues=False)
    ev = np.asarray(ev)
    w_exu = np.sort(ev.imag[ev.imag > 2 * math.pi * 0.5])
    s, _ = complex_modes(model, om)
    w_np = s.imag[s.imag > 2 * math.pi * 0.5]
    assert w_exu.size == w_np.size == model.n_coordinates - 1  # one rigid (torsion) mode
    np.testing.assert_allclose(w_exu, w_np, rtol=1e-8)
    assert np.max(np.abs(ev.real)) < 1e-6 * np.max(np.abs(ev.imag))
