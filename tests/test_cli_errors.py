"""Bad command lines are messages, not tracebacks: exit 2, nothing computed or written first.

Tests run as root, who passes every permission check, so a place that cannot be written is
simulated two ways: a path under a regular file (mkdir fails with ENOTDIR), and a path under
/proc (mkdir fails with ENOENT for root too), which exercises the probe-write branch. Where a
command would compute before writing, the computation is replaced by a function that fails
the test, so "nothing computed first" is checked, not assumed.
"""

from __future__ import annotations

import socket

import pytest

from rotorbearing.cli import build_parser
from rotorbearing.cli import main as cli_main
from rotorbearing.commands.run import load_scenario


def _must_not_run(*args, **kwargs):
    raise AssertionError("computed before the --out check")


def _bad_outs(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    return {"file": a_file, "under a file": a_file / "out", "not creatable": "/proc/rotorbearing-test/out"}


SMALL_SPEC = 'base_model = "reduced"\n[base]\nt_end_s = 2.0\n[grid]\namplitude = [1.0]\n'

# command line (the --out value is appended); every command that writes into --out
WRITERS = {
    "reduced": ["reduced"],
    "friction": ["friction"],
    "modes": ["modes"],
    "sweep": ["sweep", "{spec}", "--executor", "serial", "--no-progress"],
    "paper-reduced": ["run", "paper-reduced", "--quick"],
    "load-comparison": ["run", "load-comparison", "--quick", "--no-progress"],
    "regime-map": ["run", "regime-map", "--quick", "--no-benchmark"],
    "fiv-onset-map": ["run", "fiv-onset-map", "--quick", "--no-progress"],
    "load-modulation-map": ["run", "load-modulation-map", "--quick"],
    "load-mechanisms": ["run", "load-mechanisms", "--quick", "--no-progress"],
    "plausible-space": ["run", "plausible-space", "--quick", "--no-progress"],
}


# ---------------------------------------------------------------- class 7: --out
@pytest.mark.parametrize("command", sorted(WRITERS))
@pytest.mark.parametrize("kind", ["file", "under a file", "not creatable"])
def test_bad_out_is_exit_2_before_computing(tmp_path, capsys, monkeypatch, command, kind):
    """--out at a file, under a file, or somewhere it cannot be created: exit 2 with a message
    naming --out, and the computation is never called (it is monkeypatched to fail if called: that, not
    a wall-clock bound, is what "before computing" means; the bound of 20 s was removed)."""
    import rotorbearing.commands.modes as modes_cmd
    import rotorbearing.friction.fit as fit
    import rotorbearing.reduced.study as study

    monkeypatch.setattr(study, "analyze_case", _must_not_run)
    monkeypatch.setattr(modes_cmd, "modes_summary", _must_not_run)
    monkeypatch.setattr(fit, "fit_all", _must_not_run)
    spec = tmp_path / "s.toml"
    spec.write_text(SMALL_SPEC)
    out = _bad_outs(tmp_path)[kind]
    argv = [a.replace("{spec}", str(spec)) for a in WRITERS[command]] + ["--out", str(out)]
    assert cli_main(argv) == 2  # "within seconds": the computation is monkeypatched to fail if called
    err = capsys.readouterr().err
    assert "--out" in err and str(out) in err and "Traceback" not in err


# ---------------------------------------------------------------- class 8: --scheduler
def _unused_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("address,pattern", [
    ("tcp://127.0.0.1:{port}", "unreachable"),
    ("tcp://127.0.0.1", "not an address of the form"),
    ("127.0.0.1:99999", r"port 99999 is outside the allowed range \[1, 65535\]"),
    ("http://127.0.0.1:{port}", "protocol 'http'"),
])
def test_bad_scheduler_is_exit_2_and_writes_nothing(tmp_path, capsys, monkeypatch, address, pattern):
    """An unreachable (a free loopback port) or malformed --scheduler: exit 2 with a clear message
    that reports the stated timeout (set to 3 s here; a free port refuses at once, so the time is not
    measured), and no spec copy or cases folder is left."""
    import re

    monkeypatch.setenv("ROTORBEARING_SCHEDULER_TIMEOUT_S", "3")
    spec = tmp_path / "s.toml"
    spec.write_text(SMALL_SPEC)
    out = tmp_path / "out"
    code = cli_main(["sweep", str(spec), "--scheduler", address.format(port=_unused_port()), "--out", str(out),
                     "--no-progress"])
    assert code == 2
    err = capsys.readouterr().err
    assert re.search(pattern, err)
    if pattern == "unreachable":  # the timeout set here is the one used (was a wall-clock bound of 3 + 5 s)
        assert "waited at most 3 s" in err
    assert not out.exists()


def test_unknown_protocol_is_exit_2_and_writes_nothing(tmp_path, capsys):
    """`run load-comparison --protocol runup`: exit 2 naming ensemble.protocol, its value and the allowed
    values (rest, rundown; rotorbearing.case.ensemble.PROTOCOLS), before anything is written."""
    out = tmp_path / "out"
    assert cli_main(["run", "load-comparison", "--quick", "--protocol", "runup", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "ensemble.protocol" in err and "'runup'" in err and "rundown" in err and "rest" in err
    assert "Traceback" not in err and not out.exists()


# ---------------------------------------------------------------- class 9: folder for a file
def test_folder_given_for_a_file(tmp_path, capsys):
    """`sweep DIR`, base_files naming a folder, --params DIR and --table DIR: exit 2, "is a folder"."""
    folder = tmp_path / "folder"
    folder.mkdir()
    spec = tmp_path / "s.toml"
    spec.write_text('base_model = "multibody"\nbase_files = ["folder"]\n[grid]\n"operating.speed_rpm" = [50.0]\n')
    for argv in (["sweep", str(folder)], ["sweep", str(spec), "--dry-run"], ["static", "--params", str(folder)],
                 ["modes", "--params", str(folder)], ["friction", "--table", str(folder)]):
        assert cli_main(argv) == 2, argv
        err = capsys.readouterr().err
        assert "is a folder" in err and str(folder) in err, argv


# ---------------------------------------------------------------- class 10: zero counts
@pytest.mark.parametrize("argv,option", [
    (["run", "regime-map", "--quick", "--no-benchmark", "--n-a", "0"], "--n-a"),
    (["run", "regime-map", "--quick", "--no-benchmark", "--n-w", "-3"], "--n-w"),
    (["run", "regime-map", "--quick", "--subset", "0"], "--subset"),
    (["run", "load-comparison", "--quick", "--workers", "0"], "--workers"),
    (["run", "fiv-onset-map", "--quick", "--workers", "-1"], "--workers"),
    (["sweep", "{spec}", "--workers", "0"], "--workers"),
    (["modes", "--n-modes", "0"], "--n-modes"),
])
def test_zero_and_negative_counts_are_rejected(tmp_path, capsys, argv, option):
    """0 (or a negative) for a count is an error naming the option and its range, not a silent
    default (before: `--n-a 0` ran the 200 x 200 map); nothing is written to --out."""
    spec = tmp_path / "s.toml"
    spec.write_text(SMALL_SPEC)
    out = tmp_path / "out"
    argv = [a.replace("{spec}", str(spec)) for a in argv] + ["--out", str(out)]
    assert cli_main(argv) == 2
    err = capsys.readouterr().err
    assert f"{option} = " in err and "outside the allowed range" in err
    assert not out.exists()


# ---------------------------------------------------------------- class 11: negative values
def test_negative_numbers_are_option_values():
    """`--slope -7.2e-4` (exponent form), `--x0 -1e-3 -.5` and `--q-s -7.2e-4` of a study are read
    as values; plain argparse only recognises -7 and -7.2 and took -7.2e-4 for an option."""
    args = build_parser().parse_args(["reduced", "--slope", "-7.2e-4", "--x0", "-1e-3", "-.5", "--c0", "-1E-1"])
    assert args.slope == -7.2e-4 and tuple(args.x0) == (-1e-3, -0.5) and args.c0 == -0.1
    args = load_scenario("regime-map").build_parser().parse_args(["--q-s", "-7.2e-4", "--n0", "-1e-3"])
    assert args.q_s == -7.2e-4 and args.n0 == -1e-3
    args = load_scenario("load-comparison").parse_args(["--speeds", "-8.7e1"])
    assert args.speeds == [-87.0]


def test_negative_value_reaches_the_range_check(capsys):
    """A negative value outside the range gets the range message (exit 2), not an argparse
    "expected one argument" usage error."""
    assert cli_main(["reduced", "--slope", "-2e1"]) == 2
    assert "--slope = -20 is outside the allowed range [-10, 10]" in capsys.readouterr().err
