"""Shared fixtures: the CLI binary the Python results are compared with, and a short case."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import List, Mapping

import pytest

import rotorbear as rb

ROOT = Path(__file__).resolve().parents[3]


def cli_path() -> Path:
    """The `rotorbear` binary: $ROTORBEAR_CLI, else the workspace's debug build."""
    p = Path(os.environ.get("ROTORBEAR_CLI", ROOT / "target" / "debug" / "rotorbear"))
    if not p.exists():
        pytest.fail(f"{p}: no rotorbear binary (cargo build -p rotorbear-cli, or set ROTORBEAR_CLI)")
    return p


def run_cli(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    """Runs the CLI with `args`; returns the completed process (text mode)."""
    r = subprocess.run([str(cli_path()), *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"rotorbear {' '.join(args)} failed ({r.returncode}): {r.stderr}")
    return r


def set_args(overrides: Mapping[str, object]) -> List[str]:
    """`--set KEY=VALUE` arguments (a float as Python writes it, which TOML reads back to the
    same double)."""
    out: List[str] = []
    for k, v in overrides.items():
        out += ["--set", f"{k}={v}"]
    return out


@pytest.fixture
def paper() -> rb.Case:
    return rb.Case.builtin("paper-6804")
