"""sweep: tables equal the CLI's Parquet files read with pandas."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import rotorbear as rb
from conftest import run_cli

SHORT = {"simulation.duration": 0.3}
MASSES = [1.0, 1.25, 1.46, 1.7]


def cli_sweep(tmp_path: Path, *extra: str) -> Path:
    out = tmp_path / "sweep"
    args = ["sweep", "--set", "simulation.duration=0.3", "--out", str(out), "--quiet", *extra]
    run_cli(*args)
    return out


def test_points_and_companions_equal_points_parquet(tmp_path: Path, paper: rb.Case) -> None:
    out = cli_sweep(tmp_path, "--param", "rotor.mass=" + ",".join(map(str, MASSES)))
    tables = rb.sweep(paper.with_(**SHORT), {"rotor.mass": np.array(MASSES)})
    for name in ("points", "peaks", "poincare", "spectra"):
        expected = pd.read_parquet(out / f"{name}.parquet")
        pd.testing.assert_frame_equal(getattr(tables, name), expected, check_exact=True)
    assert list(tables.points["rotor.mass"]) == MASSES
    assert list(tables.timing.columns) == ["point", "branch", "wall_seconds"]
    assert tables.keys == ["rotor.mass"]


def test_two_axes_with_continuation_and_any_thread_count(tmp_path: Path, paper: rb.Case) -> None:
    out = cli_sweep(
        tmp_path, "--param", "speed.rpm=2000,3000", "--param", "rotor.mass=1.2,1.5,1.8", "--follow", "both"
    )
    case = paper.with_(**SHORT)
    params = {"speed.rpm": [2000, 3000], "rotor.mass": np.array([1.2, 1.5, 1.8])}
    one = rb.sweep(case, params, threads=1, follow="both")
    two = rb.sweep(case, params, threads=2, follow="both")
    expected = pd.read_parquet(out / "points.parquet")
    pd.testing.assert_frame_equal(one.points, expected, check_exact=True)
    pd.testing.assert_frame_equal(two.points, expected, check_exact=True)
    assert sorted(set(one.points["branch"])) == ["down", "up"] and len(one.points) == 12


def test_polars_and_numpy_frames(paper: rb.Case) -> None:
    pl = pytest.importorskip("polars")
    case = paper.with_(**{"simulation.duration": 0.1})
    pandas_tables = rb.sweep(case, {"rotor.mass": [1.0, 1.5]})
    polars_tables = rb.sweep(case, {"rotor.mass": [1.0, 1.5]}, frame="polars")
    numpy_tables = rb.sweep(case, {"rotor.mass": [1.0, 1.5]}, frame="numpy")
    assert isinstance(polars_tables.points, pl.DataFrame)
    for col in ("x_pp", "max_q", "motion", "point"):
        assert list(polars_tables.points[col]) == list(pandas_tables.points[col])
        assert list(numpy_tables.points[col]) == list(pandas_tables.points[col])


def test_bad_sweeps_raise_case_error(paper: rb.Case) -> None:
    with pytest.raises(rb.CaseError) as info:
        rb.sweep(paper, {"rotor.mas": [1.0]})
    assert info.value.key == "rotor.mas"
    with pytest.raises(rb.CaseError) as info:
        rb.sweep(paper, {"rotor.mass": []})
    assert info.value.key == "rotor.mass"
    with pytest.raises(rb.CaseError) as info:
        rb.sweep(paper, {"rotor.mass": [1.0, -1.0]})
    assert info.value.key == "rotor.mass" and info.value.rule == "must be > 0"
    with pytest.raises(rb.CaseError) as info:
        rb.sweep(paper, {"contact.law": [1.0]})
    with pytest.raises(rb.CaseError) as info:
        rb.sweep(paper, {"rotor.mass": [1.0]}, follow="sideways")  # type: ignore[arg-type]
    assert info.value.key == "follow"
    with pytest.raises(rb.CaseError) as info:
        rb.sweep(paper, {"rotor.mass": [1.0]}, threads=0)
    assert info.value.key == "threads"
