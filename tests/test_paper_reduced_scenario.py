"""Smoke test of the study ``rotorbearing run paper-reduced --quick`` (scenarios/paper_reduced_cases.py).

Runs the four cases of the paper's Figs 6-9 for 20 s into a temporary folder and checks that every
output exists and that the numbers in summary.json are the closed-form ones:

* Fig 6 (y_j = 1): growth rate ``sigma = -q_s / 2`` exactly (eigenvalues of the constant-coefficient
  system) and the equilibrium ``x* = C0 + q_s v``;
* Figs 7-9: ``|mu| = 1`` within 1e-8 (Liouville: zero-mean damping, det = 1);
* Fig 9: the rotation number ``1/w = 0.01`` within 1e-8 (the unperturbed rotation per forcing period).
"""

from __future__ import annotations

import json

import pytest

from rotorbearing.cli import main

Q_S = -0.000722545
C0 = 0.409
V = 0.83
CASES = ("fig6", "fig7", "fig8", "fig9")
KINDS = ("time", "phase", "poincare", "spectrum")


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper_reduced")
    rc = main(["run", "paper-reduced", "--quick", "--out", str(out)])
    return rc, out


def test_quick_run_writes_every_file(quick_run):
    """Exit 0; one PNG per case and plot kind plus the two investigation figures, each < 300 kB."""
    rc, out = quick_run
    assert rc == 0
    pngs = [out / f"{c}_{k}.png" for c in CASES for k in KINDS]
    pngs += [out / "artefact_fig9.png", out / "artefact_fig9_hz.png", out / "omega_unit_check.png"]
    for p in pngs + [out / "summary.json", out / "report.md"]:
        assert p.exists(), p
    for p in pngs:
        assert 1_000 < p.stat().st_size < 300_000, p


def test_summary_has_four_cases_with_regimes_and_exact_numbers(quick_run):
    """summary.json: four cases, each with a regime, verdict, multipliers or eigenvalues matching closed forms.

    The regimes follow from the closed forms asserted below: Fig 6's linear growth rate -q_s / 2 > 0
    (divergent); Figs 7-9 have Floquet moduli 1 and rotation numbers 1/10, 1/10, 1/100 (multipliers
    roots of unity: periodic). The verdicts on the paper's statements are those of the committed
    results/paper_reduced/summary.json (holds for Fig 8 only, partly for Fig 7). (Was: a regime and a
    verdict "among the allowed values", which could not fail.)"""
    _, out = quick_run
    s = json.loads((out / "summary.json").read_text())
    assert set(s["cases"]) == set(CASES)
    assert {n: s["cases"][n]["regime"] for n in CASES} == {"fig6": "divergent", "fig7": "periodic",
                                                            "fig8": "periodic", "fig9": "periodic"}
    assert {n: s["cases"][n]["verdict"] for n in CASES} == {"fig6": "does not hold", "fig7": "partly",
                                                             "fig8": "holds", "fig9": "does not hold"}
    for name in CASES:
        c = s["cases"][name]
        assert c["inputs"]["t_end_s"] == pytest.approx(20.0, abs=0)
        assert "versions" in c and "timings_s" in c and "ode45_vs_reference" in c
    lin6 = s["cases"]["fig6"]["linear"]
    assert lin6["growth_rate_1_s"] == pytest.approx(-Q_S / 2.0, rel=1e-9)
    assert lin6["equilibrium_x"] == pytest.approx(C0 + Q_S * V, abs=1e-12)
    for name in ("fig7", "fig8", "fig9"):
        for m in s["cases"][name]["floquet_moduli"]:
            assert m == pytest.approx(1.0, abs=1e-8)
    assert s["cases"]["fig9"]["rotation_number"] == pytest.approx(0.01, abs=1e-8)
    for name in ("fig7", "fig8"):
        assert s["cases"][name]["rotation_number"] == pytest.approx(0.1, abs=1e-6)
    assert s["cases"]["fig9"]["lyapunov_1_s"] == pytest.approx(0.0, abs=1e-8)
    assert set(s["omega_unit_alternative"]) == {"fig7", "fig8", "fig9"}


def test_report_mentions_each_figure_and_embeds_images(quick_run):
    """report.md takes Figs 6-9 one by one with a verdict, and embeds the figures by relative path."""
    _, out = quick_run
    text = (out / "report.md").read_text()
    for n in (6, 7, 8, 9):
        assert f"## Fig {n}" in text
    assert text.count("**Verdict:") == 4
    for c in CASES:
        for k in KINDS:
            assert f"]({c}_{k}.png)" in text
    assert "conclusion 1" in text and "rad/s vs Hz" in text and "ode45 artefact" in text


def test_report_reads_its_numbers_from_the_run(quick_run):
    """report.md states the run's own values, not numbers typed into its text: the quick run's 20 s (not the
    paper's 100 s) in the Fig 6 verdict, the resonance check of summary.json (A, the tongue's centre 2 w_n and
    max|mu| there), and the paper's v, q_s, C0 (section 3.2, the constants above) in the equation line."""
    _, out = quick_run
    report = (out / "report.md").read_text()
    s = json.loads((out / "summary.json").read_text())
    assert s["settings"]["t_end_s"] == 20.0
    assert "over 20 s the growth is small" in report and "over 100 s" not in report
    res = s["settings"]["resonance"]
    assert (res["amplitude"], res["centre_rad_s"], res["outside_rad_s"]) == (10.0, 2.0, 2.01)
    assert f"(A = 10: max|mu| = {res['w2_A10']:.5f} at w = 2 rad/s, but {res['w2.01_A10']:.12f}" in report
    assert f"v = {V:g} m/s, q_s = {Q_S!r} s/m, C0 = {C0!r}, x(0) = (0.1, 0.1)" in report
    assert "rtol 1e-3, atol 1e-6, MaxStep t_end/10" in report and "(rtol 1e-10, atol 1e-12)" in report
