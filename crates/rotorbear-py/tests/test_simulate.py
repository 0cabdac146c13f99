"""simulate: arrays, summary and analysis equal the CLI's files bit for bit."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Dict

import numpy as np
import pandas as pd
import pytest

import rotorbear as rb
from conftest import run_cli, set_args

# pandas < 3 parses floats approximately unless asked; pandas 3 is exact and deprecates the option
EXACT_FLOATS = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}
COLUMNS = ["t", "x", "vx", "y", "vy", "elastoplastic_balls"]


def read_timeseries(path: Path) -> Dict[str, np.ndarray]:
    """timeseries.csv parsed with Python's own float(): exact for shortest round-trip text."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == COLUMNS
    cols = list(zip(*rows[1:]))
    out = {name: np.array([float(v) for v in col]) for name, col in zip(COLUMNS[:-1], cols)}
    out["elastoplastic_balls"] = np.array([int(v) for v in cols[-1]], dtype=np.uint32)
    return out


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and bool((a.view(np.uint8) == b.view(np.uint8)).all())


def cli_run(tmp_path: Path, overrides: Dict[str, object], *extra: str) -> Path:
    out = tmp_path / "cli"
    run_cli("simulate", *set_args(overrides), "--out", str(out), "--quiet", *extra)
    return out


@pytest.mark.parametrize("decimate", [1, 7])
def test_arrays_equal_the_clis_timeseries_csv(tmp_path: Path, paper: rb.Case, decimate: int) -> None:
    overrides = {"simulation.duration": 0.3, "rotor.mass": 1.6}
    out = cli_run(tmp_path, overrides, "--decimate", str(decimate), "--no-analysis")
    run = rb.simulate(paper.with_(**overrides), decimate=decimate, analysis=False)
    expected = read_timeseries(out / "timeseries.csv")
    assert len(run.t) == 9000 // decimate + 1
    for name in COLUMNS:
        got = getattr(run, name)
        assert same_bits(got, expected[name]), name
    assert run.analysis is None and run.poincare is None and run.spectrum is None
    assert run.elastoplastic_balls.max() >= 1  # 1.6 kg is past the onset mass (1.46 kg)


def test_paper_run_summary_and_analysis_equal_the_clis_json(tmp_path: Path, paper: rb.Case) -> None:
    out = cli_run(tmp_path, {})
    run = rb.simulate(paper)
    summary = json.loads((out / "summary.json").read_text())
    assert set(run.summary) == set(summary)
    for key in summary:
        if key != "wall_seconds":
            assert run.summary[key] == summary[key], key
    assert run.analysis == json.loads((out / "analysis.json").read_text())
    for name in ("poincare", "spectrum"):
        expected_table = pd.read_csv(out / f"{name}.csv", **EXACT_FLOATS)
        pd.testing.assert_frame_equal(getattr(run, name), expected_table, check_exact=True)
    expected = read_timeseries(out / "timeseries.csv")
    assert same_bits(run.x, expected["x"]) and same_bits(run.vy, expected["vy"])
    # Independent checks: 1X = rpm / 60; ball pass n/2 · f_s · (1 − d_b/d_m) (Eq. 13, α = 0).
    f_s = 2500.0 / 60.0
    assert math.isclose(run.summary["shaft_frequency_hz"], f_s, rel_tol=1e-12)
    bpf = 11 / 2 * f_s * (1 - 3.465e-3 / 26.0e-3)
    assert math.isclose(run.summary["ball_pass_frequency_hz"], bpf, rel_tol=1e-12)
    # The paper's elastoplastic onset is at 1.46 kg: one ball past the elastic range.
    assert run.summary["max_elastoplastic_balls"] == 1
    assert run.summary["steps"] == 60000 and len(run.t) == 60001


def test_to_frame_and_dtypes(paper: rb.Case) -> None:
    run = rb.simulate(paper.with_(**{"simulation.duration": 0.01}), analysis=False)
    assert run.x.dtype == np.float64 and run.x.flags.c_contiguous
    assert run.elastoplastic_balls.dtype == np.uint32
    df = run.to_frame()
    assert list(df.columns) == COLUMNS and len(df) == 301
    assert np.array_equal(df["t"].to_numpy(), run.t)


def test_bad_arguments(paper: rb.Case) -> None:
    for bad in (0, -3, 1.5, True):
        with pytest.raises(rb.CaseError) as info:
            rb.simulate(paper, decimate=bad)  # type: ignore[arg-type]
        assert info.value.key == "decimate"
    with pytest.raises(TypeError):
        rb.simulate("paper-6804")  # type: ignore[arg-type]


def test_a_diverging_run_raises_simulation_error(paper: rb.Case) -> None:
    # 10⁴ g pushes a ball deeper into the race than its own radius within a few steps.
    overrides = {"rotor.gravity": "1e5", "simulation.duration": "0.5"}
    case = paper.with_(**{k: float(v) for k, v in overrides.items()})
    with pytest.raises(rb.SimulationError) as info:
        rb.simulate(case, analysis=False)
    assert info.value.time is not None and 0.0 < info.value.time < 0.01
    assert "contact out of range" in str(info.value)
    cli = run_cli("simulate", *set_args(overrides), check=False)
    assert cli.returncode == 2 and cli.stderr.strip() == f"error: {info.value}"


def test_progress_callback_reports_samples(paper: rb.Case) -> None:
    seen: list[tuple[int, int]] = []
    case = paper.with_(**{"simulation.duration": 40.0})  # 1.2 million steps: about half a second
    rb.simulate(case, decimate=1000, analysis=False, progress=lambda d, t: seen.append((d, t)))
    assert seen, "a half-second run reports progress"
    assert all(t == 1_200_000 and 0 <= d <= t for d, t in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_a_ramp_run_has_the_clis_speed_column(tmp_path: Path, paper: rb.Case) -> None:
    ramp = {
        "speed.profile": "ramp",
        "speed.rpm_start": 1000.0,
        "speed.rpm_end": 3000.0,
        "speed.ramp_duration": 0.2,
        "simulation.duration": 0.3,
    }
    out = cli_run(tmp_path, ramp, "--decimate", "5", "--no-analysis")
    run = rb.simulate(paper.with_(**ramp), decimate=5, analysis=False)
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == COLUMNS + ["shaft_speed_rpm"]
    expected = np.array([float(r[-1]) for r in rows[1:]])
    assert run.shaft_speed_rpm is not None
    assert same_bits(run.shaft_speed_rpm, expected)
    # ω(t) = 1000 + 2000 · t / 0.2 rpm during the ramp, then held at 3000 rpm
    closed = np.where(run.t < 0.2, 1000.0 + 2000.0 * run.t / 0.2, 3000.0)
    assert np.allclose(run.shaft_speed_rpm, closed, rtol=1e-12, atol=0.0)
    assert list(run.to_frame().columns) == COLUMNS + ["shaft_speed_rpm"]
    constant = rb.simulate(paper.with_(**{"simulation.duration": 0.05}), analysis=False)
    assert constant.shaft_speed_rpm is None
    assert "shaft_speed_rpm" not in constant.to_frame().columns
