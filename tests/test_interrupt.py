"""Ctrl-C stops a run and loses nothing (refactor issue, section 5): real SIGINT to real runs.

Each test starts the command in its own session (a process group, as a terminal's foreground
job), sends SIGINT to the group (what a terminal's Ctrl-C does) or to the process alone, and
asserts: exit code 130, a message saying how to resume and no traceback, no process of the group
left (the workers stopped too), no lock, no temporary file, no case recorded as failed, the
finished case files intact and, for the campaign, reused byte for byte by the rerun.

Latency: the issue asks for a stop within 2 s; the assertion allows 10 s because the 2-core test
machine is shared with other jobs (measured here: see the README's error-handling paragraph).
Before the fix the campaign ignored SIGINT and ran to the end, and `simulate` recorded a failed run.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from rotorbearing.faults import EXIT_INTERRUPTED

LOCK_NAME = ".rotorbearing.lock"
CLI = [sys.executable, "-c", "import sys; from rotorbearing.cli import main; sys.exit(main())"]
ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "MPLBACKEND": "Agg"}
#: Generous: the issue's 2 s on a shared 2-core machine (see the module docstring).
MAX_STOP_S = 10.0


class Run:
    """A command in its own process group, with its stderr collected as it comes."""

    def __init__(self, args):
        self.proc = subprocess.Popen(CLI + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=ENV,
                                     start_new_session=True)
        self.err_chunks, self.out_chunks = [], []
        self.pumps = [threading.Thread(target=self._pump, args=(stream, sink), daemon=True)
                      for stream, sink in ((self.proc.stderr, self.err_chunks), (self.proc.stdout, self.out_chunks))]
        for pump in self.pumps:
            pump.start()

    @staticmethod
    def _pump(stream, sink):
        with stream:
            for chunk in iter(lambda: stream.read1(4096), b""):
                sink.append(chunk)

    @property
    def err(self) -> str:
        return b"".join(self.err_chunks).decode(errors="replace")

    def wait_for(self, condition, timeout_s=240.0):
        t0 = time.monotonic()
        while not condition():
            assert self.proc.poll() is None, f"ended before the signal: {self.err}"
            assert time.monotonic() - t0 < timeout_s, f"condition not met in {timeout_s} s: {self.err}"
            time.sleep(0.05)

    def interrupt(self, target) -> float:
        """SIGINT to the group or the process; returns the seconds until the process ended."""
        t0 = time.monotonic()
        if target == "group":
            os.killpg(self.proc.pid, signal.SIGINT)
        else:
            os.kill(self.proc.pid, signal.SIGINT)
        self.proc.wait(timeout=60)
        latency = time.monotonic() - t0
        for pump in self.pumps:  # drained and closed at the end of the output
            pump.join(timeout=10)
        return latency

    def group_gone(self) -> bool:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 3.0:
            try:
                os.killpg(self.proc.pid, 0)
            except ProcessLookupError:
                return True
            time.sleep(0.1)
        return False


def _assert_stopped_clean(run, out, latency):
    err = run.err
    assert run.proc.returncode == EXIT_INTERRUPTED, err
    assert latency < MAX_STOP_S, f"stopped {latency:.1f} s after SIGINT"
    assert "interrupted (Ctrl-C)" in err and "Traceback" not in err, err
    assert run.group_gone(), "a process of the run (a worker) is still alive"
    out = Path(out)
    assert not (out / LOCK_NAME).exists()
    assert not list(out.rglob(".*.tmp"))
    assert not list(out.glob("cases/*.error.json"))
    for path in out.glob("cases/*.json"):
        assert json.loads(path.read_text())["error"] is None
    print(f"stop latency {latency:.2f} s")


@pytest.mark.parametrize("target", ["group", "process"])
def test_ctrl_c_stops_a_campaign_and_the_rerun_resumes(tmp_path, target):
    """`run load-comparison --quick` (3 cases of 1 realization, 2 workers), SIGINT once the first case is saved:
    exit 130 within the limit, workers gone, the message names the kept cases and says to rerun;
    the rerun (group case) reuses the kept case files unchanged and completes."""
    out = tmp_path / "out"
    argv = ["run", "load-comparison", "--quick", "--speeds", "87", "141", "54", "--load-cases", "zero-load",
            "--realizations", "1", "--workers", "2", "--no-progress", "--out", str(out),
            "--protocol", "rest"]  # independent cases (the run-down would be one chain)
    run = Run(argv)
    run.wait_for(lambda: any(out.glob("cases/*.json")))
    latency = run.interrupt(target)
    _assert_stopped_clean(run, out, latency)
    assert "kept in" in run.err and "same command is given again (it resumes)" in run.err
    kept = {p.name: p.read_bytes() for p in out.glob("cases/*.json")}
    assert 1 <= len(kept) < 3
    if target == "group":
        again = subprocess.run(CLI + argv, capture_output=True, text=True, env=ENV, timeout=300)
        assert again.returncode == 0, again.stderr
        assert {k: v for k, v in ((p.name, p.read_bytes()) for p in out.glob("cases/*.json")) if k in kept} == kept
        assert len(list(out.glob("cases/*.json"))) == 3 and (out / "report.md").exists()


def test_ctrl_c_stops_simulate_without_a_failed_result(tmp_path):
    """`simulate --preset quick --out DIR`, SIGINT to the group while Exudyn integrates (its progress
    bar is on screen): exit 130, no case.json (before: the run was saved as status 'failed')."""
    out = tmp_path / "sim"
    run = Run(["simulate", "--preset", "quick", "--out", str(out)])
    run.wait_for(lambda: "multibody" in run.err)
    latency = run.interrupt("group")
    _assert_stopped_clean(run, out, latency)
    assert not (out / "case.json").exists()


SWEEP = """
base_model = "reduced"
name = "ctrl_c"
[base]
t_end_s = 150.0
[grid]
amplitude = [1.0, 2.0, 3.0, 4.0]
"""


def test_ctrl_c_stops_a_sweep(tmp_path):
    """`sweep` of 4 reduced cases (a few seconds each) on 2 workers, SIGINT to the group while the
    first two are in flight: exit 130, both workers gone, nothing recorded as failed."""
    spec = tmp_path / "s.toml"
    spec.write_text(SWEEP)
    out = tmp_path / "out"
    run = Run(["sweep", str(spec), "--workers", "2", "--no-progress", "--out", str(out)])
    run.wait_for(lambda: (out / "cases").is_dir())
    time.sleep(1.0)
    latency = run.interrupt("group")
    _assert_stopped_clean(run, out, latency)
    assert "sweep ctrl_c: interrupted (Ctrl-C)" in run.err


def test_ctrl_c_arriving_inside_a_finalizer_is_delivered_again(capfd):
    """A SIGINT handled while a ``__del__`` runs (a garbage-collected llvmlite object, as seen once in
    `simulate`) raised KeyboardInterrupt inside the finalizer: Python printed "Exception ignored ...
    Traceback" and dropped it, and the run went on. The guard notes it and delivers it again once the
    finalizer has returned (rotorbearing.interrupt.FINALIZER_RETRY_S later), so it raises in the code
    that runs next and nothing is printed."""
    from rotorbearing.interrupt import FINALIZER_RETRY_S, interrupt_guard

    class SignalsInFinalizer:
        def __del__(self):
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):  # give the handler the chance to run inside the finalizer
                sum(range(100))

    reached_end = False
    with pytest.raises(KeyboardInterrupt):
        with interrupt_guard():
            obj = SignalsInFinalizer()
            del obj
            t0 = time.perf_counter()
            while time.perf_counter() - t0 < 50 * FINALIZER_RETRY_S:
                time.sleep(0.001)
            reached_end = True
    assert not reached_end, "the SIGINT was lost inside the finalizer"
    err = capfd.readouterr().err
    assert "Exception ignored" not in err and "Traceback" not in err, err


def test_ctrl_c_arriving_inside_an_llvmlite_callback_is_delivered_after_it(capfd):
    """A SIGINT handled while llvmlite's ctypes callback ran (numba's object cache, called from C during
    a kernel's compilation) raised KeyboardInterrupt inside the callback: "Exception ignored on calling
    ctypes callback function", garbage returned to C and a segmentation fault (CI of 73de11e,
    `simulate --preset quick` on a cold numba cache). Here a real ctypes callback (libc's qsort
    comparator) runs as code of an llvmlite module and signals itself: the guard must let every call of
    the callback finish and raise once qsort has returned, printing nothing."""
    import ctypes
    import ctypes.util

    from rotorbearing.interrupt import FINALIZER_RETRY_S, interrupt_guard

    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    compare_type = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_int))
    calls = []
    namespace = {"__name__": "llvmlite.binding.executionengine", "os": os, "signal": signal, "calls": calls,
                 "time": time, "wait_s": 4 * FINALIZER_RETRY_S}
    exec(  # noqa: S102 -- a function that belongs to an llvmlite module, as the real callback does
        "def compare(a, b):\n"
        "    if not calls:\n"
        "        os.kill(os.getpid(), signal.SIGINT)\n"
        "        t0 = time.perf_counter()\n"
        "        while time.perf_counter() - t0 < wait_s:  # the handler and its retries run in here\n"
        "            sum(range(100))\n"
        "    calls.append(1)\n"
        "    return a[0] - b[0]\n", namespace)
    values = (ctypes.c_int * 8)(5, 3, 8, 1, 7, 2, 6, 4)
    sorted_in_c = None
    with pytest.raises(KeyboardInterrupt):
        with interrupt_guard():
            libc.qsort(values, len(values), ctypes.sizeof(ctypes.c_int), compare_type(namespace["compare"]))
            sorted_in_c = list(values)
            t0 = time.perf_counter()
            while time.perf_counter() - t0 < 50 * FINALIZER_RETRY_S:  # the retried delivery raises here
                time.sleep(0.001)
    assert sorted_in_c == [1, 2, 3, 4, 5, 6, 7, 8], "the callback was interrupted inside C"
    err = capfd.readouterr().err
    assert "Exception ignored" not in err and "Traceback" not in err, err
