"""The A-w regime map of the reduced model (rotorbearing.reduced.regime_map).

Expected values come from:

* per-point :func:`rotorbearing.reduced.floquet.floquet_analysis` (DOP853, rtol 1e-11) for the
  batched multipliers (target 1e-6, the accuracy of the map);
* first-order averaging for ``x'' + eps sin(w t) x' + x = 0``: the first tongue is
  ``|w - 2| < eps / 2`` (total width eps) with ``ln|mu| = pi eps / 4`` at its centre;
* Liouville: with mean damping c the multipliers' product is ``exp(-c T)``, so a stable
  complex pair has ``|mu| = exp(-c T / 2)`` exactly (T = 2 pi / w, m = 1).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from rotorbearing.commands.run import load_scenario
from rotorbearing.io import load_json
from rotorbearing.reduced import LinearizedFriction, OscillatorParams, PaperNormal, SineNormal, build_reduced
from rotorbearing.reduced.floquet import floquet_analysis
from rotorbearing.reduced.magnus import monodromy_batch
from rotorbearing.reduced.params import PAPER_PARAMETERS
from rotorbearing.reduced.regime_map import (
    REGIMES,
    RegimeMapParams,
    classify_multipliers,
    compute_regime_map,
    multiplier_error,
    multipliers_2x2,
    tongue_index,
)

Q_S = -0.000722545


def _system(a, w, n0=0.0, c=0.0):
    normal = PaperNormal(1.0, a, w) if n0 == 0.0 else SineNormal(n0, a, w)
    return build_reduced(OscillatorParams(1.0, 1.0, c), LinearizedFriction(0.409, Q_S), normal, 0.83)


@pytest.mark.parametrize("n0, c", [(0.0, 0.0), (1.0, 0.02)])
def test_batched_multipliers_match_floquet_analysis(n0, c):
    """5 x 6 grid (A up to 2500, w 0.3-3.5) with and without a mean damping: the batched
    multipliers agree with per-point floquet_analysis within 1e-6 (relative to max(1, |mu|))."""
    p = RegimeMapParams(model=replace(PAPER_PARAMETERS, n0=n0, damping_n_s_m=c), a_max=2500.0, n_a=5,
                        omega_min_rad_s=0.3, omega_max_rad_s=3.5, n_omega=6)
    rmap = compute_regime_map(p)
    ref = np.array([[floquet_analysis(_system(a, w, n0, c)).multipliers for w in rmap.omega_rad_s]
                    for a in rmap.amplitude])
    err = multiplier_error(rmap.multipliers, ref)
    assert err.max() < 1e-6
    assert np.count_nonzero(~rmap.stable) >= 2 and np.count_nonzero(rmap.stable) >= 6  # tongue 1 at A = 2500


def test_first_tongue_unstable_and_far_point_stable():
    """w = 2, |q_s| A = 1: inside the first tongue (real negative multipliers, |mu| > 1, tongue 1).
    w = 3.5, |q_s| A = 0.22 with c = 0.05 > 0: stable, |mu| = exp(-c pi / 3.5) to 1e-9, forced
    orbit attracting ("periodic")."""
    mu, real = multipliers_2x2(monodromy_batch(-1.0, 2.0))
    assert real and mu[0].real < -1.5
    assert tongue_index(mu, real, 2.0) == 1
    code, _, _ = classify_multipliers(mu, True)
    assert REGIMES[int(code)] == "divergent"
    c = 0.05
    mu, real = multipliers_2x2(monodromy_batch(-0.22, 3.5, c=c))
    assert not real
    assert np.abs(mu) == pytest.approx([math.exp(-c * math.pi / 3.5)] * 2, abs=1e-9)
    code, period, _ = classify_multipliers(mu, True)
    assert REGIMES[int(code)] == "periodic" and period == 1
    code, _, _ = classify_multipliers(mu, False)
    assert REGIMES[int(code)] == "decaying"


def test_first_tongue_width_matches_averaging():
    """At eps = |q_s| A = 0.1 the unstable interval around w = 2 has width eps (|w - 2| < eps/2)
    to O(eps^2) + the grid spacing 1e-4."""
    eps = 0.1
    w = np.linspace(1.8, 2.2, 4001)
    mu, _ = multipliers_2x2(monodromy_batch(-eps, w))
    unstable = w[np.abs(mu[:, 0]) > 1 + 1e-6]
    assert unstable.max() - unstable.min() == pytest.approx(eps, abs=eps**2 + 2e-4)
    assert 0.5 * (unstable.max() + unstable.min()) == pytest.approx(2.0, abs=eps**2)


def test_rules_on_the_unit_circle():
    """Rotation number 1/3 (to 1e-9): periodic with period 3; an irrational one: quasi-periodic."""
    for rho, name, k in ((1.0 / 3.0, "periodic", 3), (0.1234567891, "quasi-periodic", 0)):
        z = np.exp(2j * math.pi * rho)
        code, period, r = classify_multipliers(np.array([z, np.conj(z)]), True)
        assert REGIMES[int(code)] == name and int(period) == k
        assert float(r) == pytest.approx(rho, abs=1e-12)


def test_scenario_quick_writes_its_files(tmp_path):
    """``rotorbearing run regime-map --quick``: npz, figure and summary; the benchmark's batched and
    per-point errors are within the 1e-6 target and the first tongue edges at eps ~ 0.2 lie within
    one grid spacing + eps^2 of the averaging edges 2 -+ eps/2."""
    module = load_scenario("regime-map")
    assert module.main(["--quick", "--out", str(tmp_path)]) == 0
    for name in ("regime_map.npz", "regime_map.png", "summary.json"):
        assert (tmp_path / name).stat().st_size > 0
    s = load_json(tmp_path / "summary.json")
    with np.load(tmp_path / "regime_map.npz") as d:
        assert d["largest_modulus"].shape == (60, 60)
    b = s["benchmark"]
    assert b["batched_grid"]["max_error_on_subset"] <= 1e-6
    assert b["per_point_loop"]["max_error"] <= 1e-6
    chk = s["first_tongue_check"]
    tol = chk["grid_spacing_rad_s"] + chk["eps"] ** 2
    assert chk["edges_rad_s"][0] == pytest.approx(chk["averaging_edges_rad_s"][0], abs=tol)
    assert chk["edges_rad_s"][1] == pytest.approx(chk["averaging_edges_rad_s"][1], abs=tol)


def test_one_regimes_tuple():
    """The map's codes index the shared tuple of rotorbearing.analysis.classify (one REGIMES): a multiplier of
    modulus 2 is code REGIMES.index("divergent")."""
    from rotorbearing.analysis import classify
    from rotorbearing.reduced import regime_map

    assert regime_map.REGIMES is classify.REGIMES
    assert set(regime_map.MAP_REGIMES) <= set(classify.REGIMES)
    code, _, _ = classify_multipliers(np.array([[2.0 + 0j, 0.5 + 0j]]), True)
    assert classify.REGIMES[int(code[0])] == "divergent"
