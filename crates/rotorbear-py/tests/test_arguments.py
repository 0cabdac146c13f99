"""Mistakes a new user makes, refused with CaseError naming the Python argument (issue 32)."""

from __future__ import annotations

import numpy as np
import pytest

import rotorbear as rb


def test_a_sweep_without_keys_names_params_not_a_cli_flag(paper: rb.Case) -> None:
    for params in ({}, {"rotor.mass": [1.0], "speed.rpm": [2500.0], "rotor.damping": [0.0]}):
        with pytest.raises(rb.CaseError) as info:
            rb.sweep(paper, params)
        assert info.value.key == "params"
        assert "one or two swept keys" in info.value.rule
        assert "--" not in str(info.value), str(info.value)
    with pytest.raises(rb.CaseError) as info:
        rb.sweep(paper, [("rotor.mass", [1.0])])  # type: ignore[arg-type]
    assert info.value.key == "params"


def test_a_scalar_where_a_sweep_axis_is_expected_is_refused(paper: rb.Case) -> None:
    for scalar in (1.2, np.float64(1.2), "1.2"):
        with pytest.raises(rb.CaseError) as info:
            rb.sweep(paper, {"rotor.mass": scalar})
        assert info.value.key == "rotor.mass"
        assert info.value.value == repr(scalar)
        assert "--" not in str(info.value)
    with pytest.raises(rb.CaseError, match="2-D array"):
        rb.sweep(paper, {"rotor.mass": [[1.0, 1.1]]})
    with pytest.raises(rb.CaseError, match="finite") as info:
        rb.sweep(paper, {"rotor.mass": [1.0, float("nan")]})
    assert info.value.key == "rotor.mass"


def test_a_value_of_the_wrong_type_is_refused(paper: rb.Case) -> None:
    for key, value, expected in [
        ("rotor.mass", "1.2", "a number"),
        ("speed.rpm", "2500", "a number"),
        ("bearing.ball_count", "11", "an integer"),
        ("bearing.ball_count", 11.5, "an integer"),
        ("rotor.mass", True, "a number"),
        ("contact.unloading", 1, "true or false"),
        ("contact.law", 3, "a string"),
        ("simulation.initial_state", 0.0, "an array"),
    ]:
        with pytest.raises(rb.CaseError) as info:
            paper.with_(**{key: value})
        assert info.value.key == key, (key, value)
        assert info.value.rule == f"expected {expected}", (key, value, info.value.rule)
    # text where text is expected still works, with quotes and escapes kept
    assert paper.with_(**{"contact.law": "hertz"})["contact.law"] == "hertz"
    assert paper.with_(**{"name": 'a "quoted" \\ name'}).name == 'a "quoted" \\ name'
    # the case was not changed by the refused calls
    assert paper["rotor.mass"] == 1.46


def test_calibrate_errors_name_its_arguments(paper: rb.Case) -> None:
    with pytest.raises(rb.CaseError) as info:
        rb.calibrate(paper, 1.46, parameter="contact.law")
    assert info.value.key == "parameter"
    with pytest.raises(rb.CaseError) as info:
        rb.calibrate(paper, 3.0)
    assert info.value.key == "target_mass"
    with pytest.raises(rb.CaseError) as info:
        rb.calibrate(paper, 1.46, mass_range=(2.0, 1.0))
    assert info.value.key == "mass_range"
    with pytest.raises(rb.CaseError) as info:
        rb.calibrate(paper, 1.46, bracket=(2e8, 1e8))
    assert info.value.key == "bracket"
