"""Ctrl-C: SIGINT sent to the process stops a long call with KeyboardInterrupt."""

from __future__ import annotations

import os
import signal
import threading
import time
from typing import Iterator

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
