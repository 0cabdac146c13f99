"""Ctrl-C: SIGINT sent to the process stops a long call with KeyboardInterrupt."""

from __future__ import annotations

import os
import signal
import threading
import time
from typing import Iterator, List

import pytest

import rotorbear as rb


@pytest.fixture(autouse=True)
def sigint_raises_keyboard_interrupt() -> Iterator[None]:
    # A process started in the background by a non-interactive shell inherits SIGINT ignored,
    # and Python then installs no handler of its own: these tests would see no interrupt.
    # Python's own handler for their duration, whatever the process inherited.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def interrupt_after(seconds: float) -> threading.Timer:
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_sigint_stops_a_long_run_within_a_second(paper: rb.Case) -> None:
    # 10 000 s simulated: minutes of work if nothing stopped it.
    case = paper.with_(**{"simulation.duration": 10_000.0})
    timer = interrupt_after(0.5)
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        rb.simulate(case, decimate=100_000, analysis=False, progress=False)
    timer.join()
    assert time.monotonic() - started < 0.5 + 1.0
    # the stop request is withdrawn: the next run completes
    short = rb.simulate(paper.with_(**{"simulation.duration": 0.01}), analysis=False)
    assert short.summary["steps"] == 300


def test_sigint_stops_a_sweep(paper: rb.Case) -> None:
    case = paper.with_(**{"simulation.duration": 100.0, "analysis.lyapunov": False})
    timer = interrupt_after(0.5)
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        rb.sweep(case, {"rotor.mass": [1.0, 1.1, 1.2, 1.3]}, threads=2, follow="up", progress=False)
    timer.join()
    assert time.monotonic() - started < 0.5 + 1.0


def test_sigint_during_the_analysis_of_a_long_run_stops_it_within_half_a_second(paper: rb.Case) -> None:
    # 300 s simulated: the analysis of its 150 s steady window (the variational equations for
    # SALI/GALI and the exponent, the spectra, the sections, the 0–1 test) takes seconds.
    case = paper.with_(**{"simulation.duration": 300.0})
    phases: List[str] = []
    sent: List[float] = []

    def send() -> None:
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer: List[threading.Timer] = []

    def progress(done: int, total: int) -> None:
        # done == total: the integration has finished and the analysis runs
        if done == total and not timer:
            phases.append("analysis")
            timer.append(threading.Timer(1.0, send))
            timer[0].start()

    with pytest.raises(KeyboardInterrupt):
        try:
            rb.simulate(case, decimate=10_000, progress=progress)
        finally:
            caught = time.monotonic()
            for t in timer:
                t.cancel()  # never a stray SIGINT after the call
    assert phases == ["analysis"], "the progress callback never reported the analysis phase"
    timer[0].join()
    assert sent, "the interrupt was not sent"
    latency = caught - sent[0]
    # measured from the signal to the exception, so a loaded machine's slow integration does
    # not count; the worker stops within one pass of an analysis loop
    assert latency < 0.5, f"KeyboardInterrupt {latency:.3f} s after SIGINT"
    # the stop request is withdrawn: the next run (with its analysis) completes
    short = rb.simulate(paper.with_(**{"simulation.duration": 0.2}))
    assert short.analysis is not None
