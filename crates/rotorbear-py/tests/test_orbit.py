"""orbit and continue_ mirror `rotorbear orbit --json` and `rotorbear continue` (issue 33)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

import rotorbear as rb
from conftest import run_cli

BALANCED = {"rotor.unbalance_eccentricity": 0.0, "rotor.damping": 100.0}


def test_orbit_equals_the_cli_and_obeys_liouville() -> None:
    case = rb.Case.builtin("paper-6804").with_(**BALANCED)
    o = rb.orbit(case)
    cli = run_cli(
        "orbit", "--set", "rotor.unbalance_eccentricity=0", "--set", "rotor.damping=100", "--json"
    )
    assert o == json.loads(cli.stdout)
    product = math.prod(m["abs"] for m in o["multipliers"])
    # Liouville: |prod mu| = exp(-2 c T / M) for the rotor (each saltation has determinant 1)
    assert math.isclose(product, math.exp(-2 * 100.0 * o["period_s"] / 1.46), rel_tol=1e-9)
    assert o["stable"] is True


def test_orbit_refuses_a_case_without_a_period_naming_the_keys() -> None:
    with pytest.raises(rb.CaseError) as info:
        rb.orbit(rb.Case.builtin("paper-6804"))
    assert "rotor.unbalance_eccentricity" in str(info.value)
    with pytest.raises(rb.CaseError):
        rb.orbit(rb.Case.builtin("paper-6804").with_(**BALANCED), periods=0)


def test_continue_equals_branch_csv(tmp_path: Path) -> None:
    case = rb.Case.builtin("paper-6804").with_(**BALANCED)
    df = rb.continue_(case, "speed.rpm", 2400.0, 2600.0)
    out = tmp_path / "b"
    run_cli(
        "continue", "--set", "rotor.unbalance_eccentricity=0", "--set", "rotor.damping=100",
        "--param", "speed.rpm=2400:2600", "--out", str(out), "--quiet",
    )
    lines = (out / "branch.csv").read_text().splitlines()
    assert lines[0].split(",") == list(df.columns)
    assert len(lines) - 1 == len(df)
    for line, (_, row) in zip(lines[1:], df.iterrows()):
        for cell, name in zip(line.split(","), df.columns):
            if name == "bifurcation":
                assert cell == row[name]
            else:
                assert float(cell) == float(row[name]), name
    assert df["speed.rpm"].iloc[0] == 2400.0 and df["speed.rpm"].iloc[-1] == 2600.0


def test_a_stopped_branch_keeps_its_points() -> None:
    case = rb.Case.builtin("paper-6804").with_(**BALANCED)
    with pytest.raises(rb.OrbitError) as info:
        rb.continue_(case, "speed.rpm", 2400.0, 2600.0, max_points=3)
    assert "3 points" in str(info.value)
    assert len(info.value.branch) == 3  # type: ignore[attr-defined]
