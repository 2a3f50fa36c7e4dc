"""Natural frequencies and Campbell diagram of the Exudyn shaft model (rotorbearing.multibody.modes).

Closed forms from rotorbearing.multibody.closed_form (Timoshenko: Han, Benaroya & Wei 1999;
torsion: Rao 2007; spinning Rayleigh shaft: Friswell et al. 2010).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.multibody import closed_form as cf
from rotorbearing.multibody.params import MultibodyParams

pytestmark = pytest.mark.exudyn

P = MultibodyParams()


@pytest.fixture(scope="module")
def pinned():
    from rotorbearing.multibody.modes import compute_modes

    return compute_modes(P, "pinned-pinned", n_modes=4)


@pytest.fixture(scope="module")
def free():
    from rotorbearing.multibody.modes import compute_modes

    return compute_modes(P, "free-free", n_modes=4)


@pytest.mark.validation
def test_pinned_pinned_bending_vs_timoshenko(pinned):
    """First three pinned-pinned bending frequencies within 0.5 % of Timoshenko theory
    (15.005 / 59.73 / 133.31 Hz; measured errors +0.012 / +0.047 / +0.097 % at 20 segments).
    Euler-Bernoulli (15.030 / 60.12 / 135.27 Hz) neglects shear and rotary inertia and is
    0.15 / 0.6 / 1.4 % higher: the model must be below it for modes 2 and 3."""
    f = np.array(pinned.bending_frequencies_hz[:3])
    assert f == pytest.approx(cf.timoshenko_pinned_pinned_hz(P.shaft, 3), rel=5e-3)
    eb = cf.eb_pinned_pinned_hz(P.shaft, 3)
    assert np.all(f[1:] < eb[1:] * (1 - 4e-3))


@pytest.mark.validation
def test_free_free_bending_and_torsion(free):
    """Free-free: bending within 0.5 % of the Timoshenko roots (33.948 / 92.959 / 180.50 Hz;
    measured -0.001 / -0.005 / -0.019 %), first torsion within 0.5 % of c/(2L) = 320.77 Hz
    (measured -0.10 %), and six rigid-body modes."""
    assert np.array(free.bending_frequencies_hz[:3]) == pytest.approx(cf.timoshenko_free_free_hz(P.shaft, 3), rel=5e-3)
    assert free.torsional_frequencies_hz[0] == pytest.approx(cf.torsion_free_free_hz(P.shaft, 1)[0], rel=5e-3)
    assert free.n_rigid == 6


def test_pairs_merged_once(pinned):
    """Isotropic supports: every bending frequency is a double eigenvalue (y-z and x-z planes).
    The merged list has each once (neighbours > 1 % apart) and the raw list has each twice."""
    b = np.array(pinned.bending_frequencies_hz)
    assert np.all(np.diff(b) / b[:-1] > 0.01)
    raw = np.array(pinned.raw_frequencies_hz)
    kinds = np.array(pinned.mode_kinds)
    for f in b:
        assert np.sum((np.abs(raw - f) < 1e-4 * f) & (kinds == "bending")) == 2


@pytest.mark.validation
def test_service_torsion_is_fixed_free():
    """With the drive constraint at x = 0 the torsion is fixed-free: c/(4L) = 160.38 Hz
    (measured 160.34 Hz, -0.03 %); bending lies between the free-free and a clamped value
    (the stern bearing, 3.04e8 N/m over 608 mm, and the forward support)."""
    from rotorbearing.multibody.modes import compute_modes

    r = compute_modes(P, "service", n_modes=3)
    assert r.torsional_frequencies_hz[0] == pytest.approx(cf.torsion_fixed_free_hz(P.shaft, 1)[0], rel=5e-3)
    assert r.n_rigid == 0
    assert 15.0 < r.bending_frequencies_hz[0] < 34.0


def test_segment_stiffness_argument():
    """Per-segment stiffness: wrong length is a ParameterError; a 10x stiffer liner raises the
    first service bending frequency (stiffer support, Rayleigh quotient)."""
    from rotorbearing.multibody.modes import compute_modes

    with pytest.raises(ParameterError, match="segment_stiffness_n_m"):
        compute_modes(P, "service", segment_stiffness_n_m=[1e8, 1e8])
    k = P.stern_bearing.liner_stiffness_n_m2 * P.segment_length_m
    soft = compute_modes(P, "service", n_modes=1, segment_stiffness_n_m=[k] * 6)
    stiff = compute_modes(P, "service", n_modes=1, segment_stiffness_n_m=[10 * k] * 6)
    assert stiff.bending_frequencies_hz[0] > soft.bending_frequencies_hz[0] * 1.01


@pytest.mark.validation
def test_gyroscopic_split_vs_spinning_rayleigh_shaft():
    """Forward/backward whirl split of a pinned-pinned shaft at 2000 rpm vs the spinning
    Rayleigh beam, w_f - w_b = 2 rho I Omega k^2 / (rho A + rho I k^2): 0.0563 / 0.2244 Hz
    for modes 1, 2 (model: 0.0561 / 0.2223 Hz; 2 % tolerance covers shear and lumping).
    Forward whirl is above backward (gyroscopic stiffening of the forward branch)."""
    from rotorbearing.multibody.modes import compute_modes, rayleigh_spinning_pinned_pinned_hz

    r = compute_modes(P, "pinned-pinned", speed_rpm=2000.0, n_modes=2)
    bw, fw = rayleigh_spinning_pinned_pinned_hz(P.shaft, 2000.0 * np.pi / 30.0, 2)
    split = np.array(r.forward_whirl_hz) - np.array(r.backward_whirl_hz)
    assert split == pytest.approx(fw - bw, rel=0.02)
    # the formula written out from the shaft's inputs (7850 kg/m^3, 185 mm, 5 m; k = n pi / L), and the
    # docstring's values: 0.0563 / 0.2244 Hz
    rho, d, length, om = 7850.0, 0.185, 5.0, 2000.0 * np.pi / 30.0
    area, inertia = np.pi * d**2 / 4, np.pi * d**4 / 64
    kn = np.array([1.0, 2.0]) * np.pi / length
    own = 2 * rho * inertia * om * kn**2 / (rho * area + rho * inertia * kn**2) / (2 * np.pi)
    assert fw - bw == pytest.approx(own, rel=1e-9)
    assert own == pytest.approx([0.0563, 0.2244], abs=5e-5)
    assert split == pytest.approx(own, rel=0.02)
    assert np.all(split > 0)


def test_campbell_split_tiny_in_paper_range():
    """At 22-141 rpm the split is below 0.01 Hz for the first mode (Rayleigh estimate:
    0.0040 Hz at 141 rpm pinned-pinned, model 0.0061 Hz with the service supports), and the
    pair mean stays at the non-rotating frequency within 1e-4."""
    from rotorbearing.multibody.modes import campbell, compute_modes

    c = campbell(P, [0.0, 22.0, 87.0, 141.0], supports="service", n_modes=2)
    split = c.forward_hz[:, 0] - c.backward_hz[:, 0]
    assert np.all(split[1:] > 0) and split[-1] < 0.01
    f0 = compute_modes(P, "service", n_modes=1).bending_frequencies_hz[0]
    assert 0.5 * (c.forward_hz[-1, 0] + c.backward_hz[-1, 0]) == pytest.approx(f0, rel=1e-4)


def test_bad_supports_in_modes():
    """compute_modes with an unknown supports name raises ParameterError naming 'supports'
    and the allowed values."""
    from rotorbearing.multibody.modes import compute_modes

    with pytest.raises(ParameterError, match=r"supports = 'clamped-free' is not one of \['service', 'pinned-pinned', 'free-free'\]"):
        compute_modes(P, "clamped-free")


def test_modes_command_json_and_out(tmp_path, capsys):
    """`rotorbearing modes --supports pinned-pinned --json --out DIR`: JSON object with the
    ascending bending list, errors vs Timoshenko below 0.5 % (see above); files written."""
    from rotorbearing.cli import main

    assert main(["modes", "--supports", "pinned-pinned", "--json", "--out", str(tmp_path), "--n-modes", "3"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["supports"] == "pinned-pinned" and out["n_elements"] == 20
    b = out["bending_frequencies_hz"]
    assert b == sorted(b) and len(b) == 3
    assert max(abs(e) for e in out["relative_error"]["bending_timoshenko_hz"]) < 5e-3
    assert (tmp_path / "modes.json").exists() and (tmp_path / "campbell.png").stat().st_size > 1000
    assert main(["modes", "--supports", "bogus"]) == 2
    assert "supports" in capsys.readouterr().err


def test_plot_campbell_axes():
    """The Campbell plot labels its axes as required and draws the 1x line (n/60 Hz)."""
    from rotorbearing.multibody.modes import campbell
    from rotorbearing.multibody.modes_plot import plot_campbell

    c = campbell(P, [0.0, 141.0, 489.0], supports="pinned-pinned", n_modes=2)
    fig = plot_campbell(c)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "shaft speed n [rpm]" and ax.get_ylabel() == "frequency [Hz]"
    one_x = [ln for ln in ax.get_lines() if ln.get_label() == "1x (n / 60)"][0]
    assert one_x.get_ydata()[-1] == pytest.approx(489.0 / 60.0)
    import matplotlib.pyplot as plt

    plt.close(fig)


@pytest.mark.exudyn
def test_service_modes_linearised_about_static_contact():
    """`modes --supports service` linearises the stern bearing about its static contact: at zero load
    only the two forward segments touch (static solution), so only they get the liner stiffness
    k = 5e8 N/m^2 * 0.1013 m; removing springs cannot raise any frequency (Rayleigh), so every
    bending frequency is at most the all-segments-in-contact value, and the first is lower."""
    from rotorbearing.commands.modes import modes_summary, service_segment_stiffness
    from rotorbearing.multibody.params import MultibodyParams

    p = MultibodyParams()
    k = service_segment_stiffness(p)
    k_seg = 5e8 * 0.608 / 6
    assert k[:2] == pytest.approx([k_seg, k_seg], rel=1e-12)
    assert k[2:] == [0.0, 0.0, 0.0, 0.0]
    lin = modes_summary(p, "service", 3, None, k)["bending_frequencies_hz"]
    full = modes_summary(p, "service", 3)["bending_frequencies_hz"]
    assert all(a <= b * (1 + 1e-9) for a, b in zip(lin, full))
    assert lin[0] < 0.95 * full[0]
