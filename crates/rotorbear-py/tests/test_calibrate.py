"""calibrate mirrors `rotorbear calibrate --json`."""

from __future__ import annotations

import json

import pytest

import rotorbear as rb
from conftest import run_cli


def test_calibrate_equals_the_cli(paper: rb.Case) -> None:
    # coarse and short, so that it takes a second; the same search as the CLI's
    short = {"simulation.duration": 0.5}
    r = rb.calibrate(
        paper.with_(**short), 1.46, at={"speed.rpm": 2500}, mass_resolution=0.05, resolution=0.02
    )
    cli = run_cli(
        "calibrate", "--set", "simulation.duration=0.5", "--target", "onset-mass=1.46",
        "--at", "speed.rpm=2500", "--mass-resolution", "0.05", "--resolution", "0.02", "--json",
    )
    expected = json.loads(cli.stdout)
    assert r.value == expected["value"] and r.onset_mass == expected["onset_mass"]
    assert list(r.bracket) == expected["bracket"] and r.trials == expected["trials"]
    assert r.simulations == expected["simulations"]
    assert r.bracket[0] <= r.value <= r.bracket[1]
    assert r.onset_mass >= 1.46


def test_calibrate_rejects_a_target_outside_the_range(paper: rb.Case) -> None:
    with pytest.raises(rb.CaseError) as info:
        rb.calibrate(paper, 3.0)
    assert info.value.key == "target_mass"
