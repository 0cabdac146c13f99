"""Case: built-in, TOML files, overrides, and the CLI's validation as CaseError."""

from __future__ import annotations

import copy
import pickle
from pathlib import Path

import pytest

import rotorbear as rb
from conftest import run_cli


def test_builtin_holds_the_papers_table_1(paper: rb.Case) -> None:
    # Table 1 of the source paper: 11 balls of 3.465 mm, 1.46 kg rotor at 2500 rpm.
    assert paper.name == "paper-6804"
    assert paper["bearing.ball_count"] == 11
    assert paper["bearing.ball_diameter"] == 3.465e-3
    assert paper["rotor.mass"] == 1.46
    assert paper.to_dict()["speed"]["rpm"] == 2500.0
    assert "rotor.mass" in paper.keys() and "contact.law" in paper.keys()
    assert "rotor.mass" in paper.numeric_keys() and "contact.law" not in paper.numeric_keys()


def test_set_changes_in_place_and_with_returns_a_copy(paper: rb.Case) -> None:
    lighter = paper.with_(**{"rotor.mass": 1.2, "speed.rpm": 5000})
    assert lighter["rotor.mass"] == 1.2 and lighter["speed.rpm"] == 5000.0
    assert paper["rotor.mass"] == 1.46
    paper.set("rotor.mass", 1.5)
    paper.set("contact.law", "hertz")
    paper.set("simulation.initial_state", [1e-6, 0.0, 0.0, 0.0])
    assert paper["rotor.mass"] == 1.5 and paper["contact.law"] == "hertz"
    assert paper["simulation.initial_state"] == [1e-6, 0.0, 0.0, 0.0]


def test_toml_file_round_trip_and_pickle(paper: rb.Case, tmp_path: Path) -> None:
    changed = paper.with_(**{"rotor.damping": 100.0})
    f = tmp_path / "case.toml"
    f.write_text(changed.to_toml())
    assert rb.Case.from_toml(f) == changed
    assert rb.Case.from_toml(str(f)) != paper
    assert pickle.loads(pickle.dumps(changed)) == changed
    assert copy.deepcopy(changed) == changed


@pytest.mark.parametrize(
    "key, value, cli_value, rule",
    [
        ("rotor.mass", -1.0, "-1", "must be > 0"),
        ("speed.rpm", float("nan"), "nan", "must be a finite number"),
        ("bearing.ball_count", 2, "2", "a bearing needs at least 3 balls"),
        # a Python str is TOML text, as a quoted --set value is
        ("rotor.mass", "heavy", '"heavy"', "expected a number"),
        ("rotor.mass", "1.2", '"1.2"', "expected a number"),
    ],
)
def test_bad_values_raise_case_error_like_the_cli(
    paper: rb.Case, key: str, value: object, cli_value: str, rule: str
) -> None:
    with pytest.raises(rb.CaseError) as info:
        paper.set(key, value)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.key == key and rule in (e.rule or "")
    cli = run_cli("simulate", "--set", f"{key}={cli_value}", check=False)
    assert cli.returncode == 2
    assert cli.stderr.strip() == f"error: {e}"
    # the failed set left the case as it was
    assert paper == rb.Case.builtin("paper-6804")


def test_unknown_key_names_the_key_like_the_cli(paper: rb.Case) -> None:
    with pytest.raises(rb.CaseError) as info:
        paper.with_(**{"rotor.mas": 1.5})
    assert info.value.key == "rotor.mas"
    assert "mass" in str(info.value)  # the message lists the keys of `rotor`
    cli = run_cli("simulate", "--set", "rotor.mas=1.5", check=False)
    assert cli.returncode == 2 and cli.stderr.strip() == f"error: {info.value}"
    with pytest.raises(KeyError, match="rotor.mas"):
        paper["rotor.mas"]


def test_unknown_builtin_and_unreadable_file(tmp_path: Path) -> None:
    with pytest.raises(rb.CaseError) as info:
        rb.Case.builtin("paper-6805")
    assert info.value.value == "paper-6805" and "paper-6804" in str(info.value)
    with pytest.raises(OSError):
        rb.Case.from_toml(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text(rb.Case.builtin("paper-6804").to_toml().replace("[rotor]", "[rotr]"))
    with pytest.raises(rb.CaseError, match="rotr|rotor"):
        rb.Case.from_toml(bad)


def test_unsupported_value_type(paper: rb.Case) -> None:
    with pytest.raises(rb.CaseError) as info:
        paper.set("rotor.mass", {"kg": 1.5})
    assert info.value.key == "rotor.mass"
