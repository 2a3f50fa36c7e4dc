"""Exudyn's console output is captured on every path, the API included (refactor issue, section 5).

Exudyn warns "... detected large amount (N) of memory allocations ..." from its solver when the
count of allocations during a run exceeds ``exudyn.solver.solverCheckMemoryAllocationsThreshold``
(100 000; a default-preset run crosses it, as the tutorial t1 showed on screen). Lowering the
threshold to 0 makes the quick run print that real warning, through Exudyn's own channel.
"""

from __future__ import annotations

import os

import pytest

from rotorbearing.console import capture_console


def test_nested_captures_both_get_the_text(capfd):
    """An inner capture reads its part of the outer one's file; the outer one keeps everything;
    nothing reaches the terminal."""
    with capture_console() as outer:
        os.write(1, b"before\n")
        with capture_console(fds=(1,)) as inner:
            os.write(1, b"inner out\n")
            os.write(2, b"inner err\n")
        os.write(2, b"after\n")
    assert inner.text == "inner out\ninner err\n"
    assert outer.text == "before\ninner out\ninner err\nafter\n"
    captured = capfd.readouterr()
    assert captured.out == "" and captured.err == ""


@pytest.mark.exudyn
def test_api_simulate_captures_exudyn_output(capfd, monkeypatch):
    """rb.simulate: Exudyn's warning is not printed to the terminal; it is in
    result.info["console"], and one line on stderr counts it."""
    import exudyn.solver

    import rotorbearing as rb

    monkeypatch.setattr(exudyn.solver, "solverCheckMemoryAllocationsThreshold", 0)
    res = rb.simulate(rb.load_comparison_params("zero-load", 87.0, "quick"))
    assert res.success
    captured = capfd.readouterr()
    assert "memory allocations" in res.info["console"]
    assert "memory allocations" not in captured.out
    lines = [line for line in captured.err.splitlines() if "console warning line(s)" in line]
    assert len(lines) == 1 and lines[0].startswith("simulate: 1 console warning line(s)") and "memory allocatio" in lines[0]
    assert lines[0].endswith('full console output in result.info["console"]')
