"""Periodic orbits of the rotor and their continuation (``rotorbear orbit`` / ``continue``)."""

from __future__ import annotations

from typing import Any, Dict, Literal

from . import _core
from ._core import OrbitError


def orbit(case: _core.Case, periods: int = 1, steps: int = 400, settle: int = 0) -> Dict[str, Any]:
    """The periodic orbit of ``case`` and its Floquet multipliers, like ``rotorbear orbit
    --json``: ``period_s``, ``state`` (x, ẋ, y, ẏ at t = 0), ``x_mean``, ``x_pp``, ``y_pp``,
    ``stable``, ``stability`` (stable, unstable or neutral), ``multipliers`` (``abs``,
    ``arg_deg``, by decreasing modulus) and more.

    The case needs one forcing period: a balanced rotor (``rotor.unbalance_eccentricity = 0``)
    or ``bearing.cage_kinematics = "gamma-zero"``; otherwise :class:`CaseError` says which keys to
    set. ``periods`` forcing periods per orbit, ``steps`` RK4 steps per ball passage, ``settle``
    brute-force periods from the static equilibrium before Newton. Raises :class:`OrbitError`
    when Newton does not converge.
    """
    import json

    result: Dict[str, Any] = json.loads(_core.orbit(case, int(periods), int(steps), int(settle)))
    return result


def continue_(
    case: _core.Case,
    key: str,
    start: float,
    end: float,
    periods: int = 1,
    steps: int = 400,
    settle: int = 0,
    max_points: int = 2000,
    frame: Literal["pandas", "polars", "dict"] = "pandas",
) -> Any:
    """The branch of ``case``'s periodic orbit over the numeric case key ``key`` from ``start``
    to ``end`` (pseudo-arclength continuation), as a DataFrame with the columns of
    ``branch.csv``: the parameter, ``x_mean_m``, ``x_pp_m``, ``y_pp_m``, ``period_s``,
    ``stable``, ``mu1_abs`` … ``mu4_arg_deg``, ``bifurcation`` (fold, period-doubling,
    neimark-sacker, branch-point, grazing, or empty), ….

    When the branch stops short (Newton fails, it folds back past ``start``, it fills
    ``max_points``) :class:`OrbitError` is raised with the points computed up to there in its
    ``branch`` attribute.
    """
    from . import _frame

    (_, columns), error = _core.continue_(
        case, key, float(start), float(end), int(periods), int(steps), int(settle), int(max_points)
    )
    table = _frame(columns, frame)
    if error is not None:
        e = OrbitError(f"{error} ({len(columns[0][1])} point(s) computed up to there are in .branch)")
        e.branch = table  # type: ignore[attr-defined]
        raise e
    return table
