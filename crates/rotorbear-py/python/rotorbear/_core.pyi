"""Type stubs of the native module ``rotorbear._core`` (see ``rotorbear`` for the API)."""

from os import PathLike
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class CaseError(ValueError):
    """A case key or value breaks a rule (the CLI's rules and messages)."""

    key: Optional[str]
    value: Optional[str]
    rule: Optional[str]

class SimulationError(RuntimeError):
    """A run diverged, a contact left the law's range, or the step controller gave up."""

    time: Optional[float]

class Case:
    """A rotorbear case (bearing, rotor, contact law, solver, analysis settings)."""

    @staticmethod
    def builtin(name: str) -> Case: ...
    @staticmethod
    def from_toml(path: Union[str, PathLike[str]]) -> Case: ...
    @staticmethod
    def from_toml_text(text: str) -> Case: ...
    def set(self, key: str, value: object) -> None: ...
    def with_(self, **overrides: object) -> Case: ...
    def keys(self) -> List[str]: ...
    def numeric_keys(self) -> List[str]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...
    def __getitem__(self, key: str) -> Any: ...
    @property
    def name(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...
    def __copy__(self) -> Case: ...
    def __deepcopy__(self, memo: object) -> Case: ...

def simulate(
    case: Case,
    decimate: int,
    record: bool,
    analysis: bool,
    progress: Optional[Callable[[int, int], None]] = None,
) -> Tuple[Optional[Dict[str, npt.NDArray[Any]]], str, Optional[Tuple[str, str, str]]]: ...
def sweep(
    case: Case,
    params: List[Tuple[str, List[float]]],
    follow: str,
    threads: Optional[int],
    spectrum_fmax: float,
    spectrum_bins: int,
    max_peaks: int,
    max_poincare: int,
    progress: Optional[Callable[[int, int], None]] = None,
) -> List[Tuple[str, List[Tuple[str, Union[npt.NDArray[np.float64], npt.NDArray[np.int64], List[str]]]]]]: ...
def calibrate(
    case: Case,
    parameter: str,
    target_mass: float,
    bracket: Tuple[float, float],
    mass_range: Tuple[float, float],
    mass_resolution: float,
    resolution: float,
) -> str: ...
def modes(case: Case, positions: int) -> str: ...

class OrbitError(RuntimeError): ...

def orbit(case: Case, periods: int, steps: int, settle: int) -> str: ...
def continue_(
    case: Case,
    key: str,
    start: float,
    end: float,
    periods: int,
    steps: int,
    settle: int,
    max_points: int,
) -> Tuple[Tuple[str, List[Tuple[str, Union[npt.NDArray[np.float64], npt.NDArray[np.int64], List[str]]]]], Optional[str]]: ...
