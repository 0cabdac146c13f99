"""rotorbear from Python: the rotor–bearing simulator, its analyses and sweeps.

Nonlinear dynamics of a rigid rotor on a rolling bearing with elastoplastic ball–race contacts
(the model of the source paper: 2-DOF rotor, 6804 hybrid bearing, Komvopoulos–Ye contact).
Results come back as NumPy arrays, dicts and pandas (or polars) data frames; the numbers are
the ones the ``rotorbear`` command-line tool writes, bit for bit.

>>> import rotorbear as rb
>>> case = rb.Case.builtin("paper-6804").with_(**{"simulation.duration": 0.01})
>>> run = rb.simulate(case, analysis=False)
>>> run.x.shape
(301,)

Units are SI (m, s, kg, Pa) except ``speed.rpm``. Long calls release the GIL, honour Ctrl-C
(``KeyboardInterrupt`` within a fraction of a second, during the integration and the analysis
alike) and show a tqdm progress bar when tqdm is installed and the call takes more than a
second (``pip install "rotorbear[examples]"`` or ``[progress]`` installs tqdm).
"""

from __future__ import annotations

import importlib
import json
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._core import Case, CaseError, SimulationError, __version__
from . import _core

if TYPE_CHECKING:  # pragma: no cover
    import pandas

__all__ = [
    "Case",
    "CaseError",
    "SimulationError",
    "Run",
    "SweepTables",
    "Calibration",
    "simulate",
    "sweep",
    "calibrate",
    "modes",
    "orbit",
    "continue_",
    "OrbitError",
    "__version__",
]

#: What ``progress=`` accepts: None (a tqdm bar if tqdm is installed and the call is long),
#: True (a tqdm bar after one second, tqdm required), False (none), or a callable
#: ``f(done, total)`` called about ten times a second. For :func:`simulate`, ``done`` counts
#: the samples integrated; the analysis that follows calls it with ``done == total`` (the bar
#: then says "analysis" and keeps its clock running).
Progress = Union[None, bool, Callable[[int, int], object]]


def _case_error(key: str, value: object, rule: str) -> CaseError:
    """A CaseError about a Python argument, worded like the library's."""
    error = CaseError(f"invalid case: `{key}` = {value}: {rule}")
    error.key, error.value, error.rule = key, str(value), rule
    return error


class _Bar:
    """Adapts ``progress=`` to the native ``progress(done, total)`` callback."""

    def __init__(self, progress: Progress, unit: str, description: str, finishing: Optional[str] = None) -> None:
        self._bar: Any = None
        self._finishing = finishing
        self._tqdm: Any = None
        self._callback: Optional[Callable[[int, int], object]] = None
        self._started = time.monotonic()
        self._unit = unit
        self._description = description
        if callable(progress) and not isinstance(progress, bool):
            self._callback = progress
        elif progress is None or progress is True:
            try:
                self._tqdm = importlib.import_module("tqdm.auto").tqdm
            except ImportError:
                if progress is True:
                    raise

    def native(self) -> Optional[Callable[[int, int], None]]:
        """The callback to hand to the native call, or None when nothing is shown."""
        if self._callback is None and self._tqdm is None:
            return None
        return self._update

    def _update(self, done: int, total: int) -> None:
        if self._callback is not None:
            self._callback(done, total)
            return
        if self._bar is None:
            if time.monotonic() - self._started < 1.0:
                return  # short calls show nothing
            self._bar = self._tqdm(total=total, unit=self._unit, desc=self._description, leave=False)
        if done > self._bar.n:
            self._bar.update(done - self._bar.n)
        if self._finishing is not None and total > 0 and done >= total:
            # the last phase (simulate's analysis) has no count of its own: say so, keep the
            # elapsed time running
            label = f"{self._description}: {self._finishing}"
            if self._bar.desc != label:
                self._bar.set_description_str(label, refresh=False)
            self._bar.refresh()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Run:
    """One simulated operating point (what ``rotorbear simulate --out DIR`` writes).

    The arrays hold every ``decimate``-th sample of the run, like ``timeseries.csv``: time
    ``t`` (s), displacements ``x``, ``y`` (m), velocities ``vx``, ``vy`` (m/s) and the number
    of balls in elastoplastic contact; for a ``speed.profile = "ramp"`` case also
    ``shaft_speed_rpm``, the shaft speed ω(t) in rpm (None at constant speed), the last column
    of its ``timeseries.csv``. ``summary`` has the keys of ``summary.json``;
    ``analysis`` those of ``analysis.json``, and ``poincare`` and ``spectrum`` are the pandas
    DataFrames of ``poincare.csv`` (stroboscopic points per clock) and ``spectrum.csv``
    (amplitude spectra of x and y, m, against Hz); all three are None when run with
    ``analysis=False``.
    """

    case: Case
    t: FloatArray
    x: FloatArray
    vx: FloatArray
    y: FloatArray
    vy: FloatArray
    elastoplastic_balls: npt.NDArray[np.uint32]
    summary: Dict[str, Any]
    analysis: Optional[Dict[str, Any]] = None
    poincare: Any = None
    spectrum: Any = None
    shaft_speed_rpm: Optional[FloatArray] = None

    def to_frame(self) -> "pandas.DataFrame":
        """The time series as a pandas DataFrame with the columns of ``timeseries.csv``."""
        import pandas as pd

        columns: Dict[str, Any] = {
            "t": self.t,
            "x": self.x,
            "vx": self.vx,
            "y": self.y,
            "vy": self.vy,
            "elastoplastic_balls": self.elastoplastic_balls,
        }
        if self.shaft_speed_rpm is not None:
            columns["shaft_speed_rpm"] = self.shaft_speed_rpm
        return pd.DataFrame(columns)


def simulate(
    case: Case,
    decimate: int = 1,
    analysis: bool = True,
    *,
    progress: Progress = None,
) -> Run:
    """Simulates ``case`` and, unless ``analysis=False``, analyses its steady window.

    ``decimate`` keeps every N-th sample in the arrays (the analysis always uses every
    sample). Raises :class:`CaseError` for an invalid argument and :class:`SimulationError`
    when the run diverges or a contact leaves the contact law's range.
    """
    if not isinstance(case, Case):
        raise TypeError(f"case must be a rotorbear.Case, not {type(case).__name__}")
    if isinstance(decimate, bool) or not isinstance(decimate, (int, np.integer)) or decimate < 1:
        raise _case_error("decimate", repr(decimate), "must be a whole number ≥ 1")
    bar = _Bar(progress, "samples", case.name, finishing="analysis" if analysis else None)
    try:
        arrays, summary, report = _core.simulate(case, int(decimate), True, analysis, bar.native())
    finally:
        bar.close()
    assert arrays is not None
    return Run(
        case=case,
        t=arrays["t"],
        x=arrays["x"],
        vx=arrays["vx"],
        y=arrays["y"],
        vy=arrays["vy"],
        elastoplastic_balls=arrays["elastoplastic_balls"],
        summary=json.loads(summary),
        analysis=None if report is None else json.loads(report[0]),
        poincare=None if report is None else _read_csv(report[1]),
        spectrum=None if report is None else _read_csv(report[2]),
        shaft_speed_rpm=arrays.get("shaft_speed_rpm"),
    )


def _read_csv(text: str) -> Any:
    """A CSV table written by the library as a DataFrame (floats read back exactly)."""
    import io

    import pandas as pd

    # pandas < 3 parses floats approximately unless asked; pandas 3 is exact by default
    exact: Dict[str, Any] = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}
    return pd.read_csv(io.StringIO(text), **exact)


@dataclass(frozen=True)
class SweepTables:
    """The tables of a sweep, as ``rotorbear sweep`` writes them to ``NAME.parquet``.

    ``points`` has one row per grid point (and branch, with ``follow``): the swept keys, x/y
    mean and peak-to-peak (m), most elastoplastic balls, max Q, motion class, period,
    Lyapunov exponent (1/s), 0–1 test K, dominant line (Hz), status and final state. The
    companion tables ``peaks``, ``poincare``, ``spectra`` and ``timing`` are keyed by
    ``point`` and ``branch``.
    """

    points: Any
    peaks: Any
    poincare: Any
    spectra: Any
    timing: Any
    keys: List[str] = field(default_factory=list)


def _frame(columns: Sequence[Tuple[str, Any]], frame: str) -> Any:
    if frame == "pandas":
        import pandas as pd

        return pd.DataFrame({name: values for name, values in columns})
    if frame == "polars":
        import polars as pl

        return pl.DataFrame({name: values for name, values in columns})
    return {name: np.asarray(values) for name, values in columns}


def sweep(
    case: Case,
    params: Mapping[str, npt.ArrayLike],
    threads: Optional[int] = None,
    follow: Optional[Literal["up", "down", "both"]] = None,
    *,
    frame: Literal["pandas", "polars", "numpy"] = "pandas",
    spectrum_fmax: float = 1000.0,
    spectrum_bins: int = 500,
    max_peaks: int = 200,
    max_poincare: int = 200,
    progress: Progress = None,
) -> SweepTables:
    """Sweeps one or two numeric case keys, e.g. ``{"rotor.mass": np.arange(0.2, 2.5, 0.01)}``.

    Like ``rotorbear sweep --param KEY=V1,V2,…`` (the first key is the outer axis): every
    point is simulated and analysed, in parallel on ``threads`` threads (None: every core),
    with results independent of the thread count. ``follow`` continues along the last key
    from each point's final state (``"up"``, ``"down"`` or ``"both"``). ``frame`` picks pandas
    DataFrames, polars DataFrames or dicts of NumPy arrays. A point that fails has
    ``status`` set to the error; invalid keys or values raise :class:`CaseError`.
    """
    if not isinstance(case, Case):
        raise TypeError(f"case must be a rotorbear.Case, not {type(case).__name__}")
    if frame not in ("pandas", "polars", "numpy"):
        raise _case_error("frame", repr(frame), 'must be "pandas", "polars" or "numpy"')
    if not isinstance(params, Mapping):
        raise _case_error("params", repr(params), 'must be a dict of swept keys and their values, e.g. {"rotor.mass": [1.0, 1.1]}')
    axes: List[Tuple[str, List[float]]] = []
    for key, values in params.items():
        if isinstance(values, (str, bytes)):
            raise _case_error(key, repr(values), "must be a sequence of numbers (a list or a 1-D array), not text")
        try:
            array = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError):
            raise _case_error(key, repr(values), "must be a sequence of numbers (a list or a 1-D array)") from None
        if array.ndim != 1:
            what = "a single number" if array.ndim == 0 else f"a {array.ndim}-D array"
            raise _case_error(
                key,
                repr(values),
                f"a sweep axis is a sequence of values (a list or a 1-D array), not {what}; "
                f"for one point use case.with_(**{{{key!r}: ...}}) or a one-element list",
            )
        axes.append((key, array.tolist()))
    bar = _Bar(progress, "tasks", f"sweep {', '.join(params)}")
    try:
        tables = _core.sweep(
            case,
            axes,
            "none" if follow is None else follow,
            threads,
            float(spectrum_fmax),
            int(spectrum_bins),
            int(max_peaks),
            int(max_poincare),
            bar.native(),
        )
    finally:
        bar.close()
    by_name = {name: _frame(columns, frame) for name, columns in tables}
    return SweepTables(
        points=by_name["points"],
        peaks=by_name["peaks"],
        poincare=by_name["poincare"],
        spectra=by_name["spectra"],
        timing=by_name["timing"],
        keys=[k for k, _ in axes],
    )


@dataclass(frozen=True)
class Calibration:
    """The result of :func:`calibrate` (``rotorbear calibrate --json``)."""

    parameter: str
    value: float
    onset_mass: float
    bracket: Tuple[float, float]
    trials: List[Dict[str, Optional[float]]]
    simulations: int


def calibrate(
    case: Case,
    target_mass: float,
    parameter: str = "contact.yield_stress",
    *,
    at: Optional[Mapping[str, Any]] = None,
    bracket: Tuple[float, float] = (50e6, 200e6),
    mass_range: Tuple[float, float] = (0.2, 2.5),
    mass_resolution: float = 0.01,
    resolution: float = 1e-3,
) -> Calibration:
    """Finds the value of ``parameter`` at which elastoplastic contact first appears at
    ``target_mass`` kg, like ``rotorbear calibrate --target onset-mass=KG``.

    ``at`` sets the operating point (e.g. ``{"speed.rpm": 2500}``); ``bracket`` is the
    initial search interval of the parameter (widened until it brackets the target),
    ``mass_range`` the masses scanned (kg) to ``mass_resolution`` (kg), ``resolution`` the
    relative resolution of the result.
    """
    if at:
        case = case.with_(**dict(at))
    text = _core.calibrate(
        case,
        parameter,
        float(target_mass),
        (float(bracket[0]), float(bracket[1])),
        (float(mass_range[0]), float(mass_range[1])),
        float(mass_resolution),
        float(resolution),
    )
    r = json.loads(text)
    return Calibration(
        parameter=parameter,
        value=r["value"],
        onset_mass=r["onset_mass"],
        bracket=(r["bracket"][0], r["bracket"][1]),
        trials=r["trials"],
        simulations=r["simulations"],
    )


def modes(case: Case, positions: int = 32) -> Dict[str, Any]:
    """Linearised modes of ``case``, like ``rotorbear modes --json``: the static displacement
    (m), the bearing stiffness matrix (N/m) and the natural frequencies (Hz) in x and y, each
    averaged over ``positions`` cage positions of one ball spacing, with their ranges and the
    operating point. Raises :class:`CaseError` for a bad case or ``positions < 1``.
    """
    result: Dict[str, Any] = json.loads(_core.modes(case, int(positions)))
    return result


from ._core import OrbitError  # noqa: E402  (periodic orbits, issue 33)
from ._orbit import continue_, orbit  # noqa: E402
