"""Type stubs of the extension module `backlash._core` (the package `backlash` wraps it)."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
PROGRAM: str

class BacklashError(Exception): ...
class InputError(BacklashError): ...
class SolverError(BacklashError): ...
class UnsupportedError(BacklashError): ...
class FileError(BacklashError): ...

class Model:
    """A gear pair's model with the preset it came from."""

    def __init__(self, **parameters: float) -> None: ...
    @staticmethod
    def preset(name: str) -> "Model": ...
    @staticmethod
    def from_toml(path: str) -> "Model": ...
    def with_(self, **parameters: float) -> "Model": ...
    def get(self, key: str) -> float: ...
    def model_json(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def sweep_range(self) -> Tuple[float, float, int]: ...
    @property
    def initial(self) -> Tuple[float, float]: ...

class Train:
    """A gear train with the preset it came from."""

    @staticmethod
    def preset(name: str) -> "Train": ...
    def with_(self, **parameters: float) -> "Train": ...
    def get(self, key: str) -> float: ...
    def keys(self) -> List[str]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def coordinates(self) -> int: ...
    @property
    def clearances(self) -> int: ...
    @property
    def sweep_range(self) -> Tuple[float, float, int]: ...

class Document:
    """A result's JSON document, written when first asked for."""

    def json(self) -> str: ...

Progress = Optional[Callable[[int, int], Any]]
Settings = List[Tuple[str, str]]
State = Optional[Tuple[float, float]]

def presets() -> List[str]: ...
def parameters() -> List[Tuple[str, str]]: ...
def method_names() -> List[str]: ...
def steady(
    model: Model, omega: Optional[float], method_name: str, settings: Settings, initial_state: State, progress: Progress
) -> Document: ...
def sweep(
    model: Model,
    start: Optional[float],
    stop: Optional[float],
    points: Optional[int],
    direction: str,
    method_name: str,
    settings: Settings,
    initial_state: State,
    progress: Progress,
) -> Tuple[Document, List[str], Dict[str, Any]]: ...
def time(
    model: Model,
    omega: Optional[float],
    periods: float,
    samples_per_period: int,
    at: Optional[Sequence[float]],
    method_name: str,
    settings: Settings,
    initial_state: State,
    progress: Progress,
) -> Tuple[List[str], npt.NDArray[np.float64]]: ...
def compare(model: Model, omega: Optional[float], initial_state: State, progress: Progress) -> str: ...
def compare_range(
    model: Model,
    start: Optional[float],
    stop: Optional[float],
    points: Optional[int],
    direction: str,
    initial_state: State,
    progress: Progress,
) -> Document: ...
def branch(
    model: Model,
    key: str,
    start: float,
    stop: float,
    max_points: int,
    settings: Settings,
    initial_state: State,
    progress: Progress,
) -> Tuple[Document, List[str], Dict[str, Any]]: ...
def boundary(
    model: Model,
    event: str,
    x: Tuple[str, float, float],
    y: Tuple[str, float, float],
    points: int,
    settings: Settings,
    initial_state: State,
    progress: Progress,
) -> Tuple[Document, List[str], Dict[str, Any]]: ...
def library_steady_seconds(model: Model, repeat: int) -> float: ...
def poincare(
    model: Model, omega: Optional[float], periods: int, transient: int, initial_state: State, progress: Progress
) -> npt.NDArray[np.float64]: ...
def bifurcation(
    model: Model,
    start: Optional[float],
    stop: Optional[float],
    points: Optional[int],
    direction: str,
    periods: int,
    transient: int,
    initial_state: State,
    progress: Progress,
) -> Tuple[List[str], Dict[str, Any]]: ...
def attractors(
    model: Model, omega: Optional[float], grid: int, method_name: str, settings: Settings, progress: Progress
) -> Document: ...
def map(
    model: Model,
    x: Tuple[str, float, float, int],
    y: Tuple[str, float, float, int],
    measures: Optional[List[str]],
    direction: str,
    method_name: str,
    settings: Settings,
    initial_state: State,
    progress: Progress,
) -> Tuple[List[str], Dict[str, Any]]: ...
def trains() -> List[str]: ...
def train_steady(
    train: Train,
    omega: Optional[float],
    method_name: str,
    settings: Settings,
    initial_state: Optional[List[float]],
    which: int,
    progress: Progress,
) -> Document: ...
def train_sweep(
    train: Train,
    start: Optional[float],
    stop: Optional[float],
    points: Optional[int],
    direction: str,
    method_name: str,
    settings: Settings,
    which: int,
    progress: Progress,
) -> Tuple[Document, List[str], Dict[str, Any]]: ...
def train_time(
    train: Train,
    omega: Optional[float],
    periods: float,
    samples_per_period: int,
    method_name: str,
    settings: Settings,
    initial_state: Optional[List[float]],
    progress: Progress,
) -> Tuple[List[str], npt.NDArray[np.float64]]: ...
def train_branch(
    train: Train,
    key: str,
    start: float,
    stop: float,
    max_points: int,
    settings: Settings,
    initial_state: Optional[List[float]],
    progress: Progress,
) -> Tuple[Document, List[str], Dict[str, Any]]: ...
def train_compare(
    train: Train, omega: Optional[float], initial_state: Optional[List[float]], which: int, progress: Progress
) -> Document: ...
def train_map(
    train: Train,
    x: Tuple[str, float, float, int],
    y: Tuple[str, float, float, int],
    measures: Optional[List[str]],
    direction: str,
    method_name: str,
    settings: Settings,
    initial_state: Optional[List[float]],
    progress: Progress,
) -> Tuple[List[str], Dict[str, Any]]: ...
def train_boundary(
    train: Train,
    event: str,
    x: Tuple[str, float, float],
    y: Tuple[str, float, float],
    points: int,
    settings: Settings,
    initial_state: Optional[List[float]],
    progress: Progress,
) -> Tuple[Document, List[str], Dict[str, Any]]: ...
def train_poincare(
    train: Train,
    omega: Optional[float],
    periods: int,
    transient: int,
    initial_state: Optional[List[float]],
    progress: Progress,
) -> Tuple[Document, List[str], Dict[str, Any]]: ...
def train_bifurcation(
    train: Train,
    start_omega: Optional[float],
    stop_omega: Optional[float],
    points: Optional[int],
    direction: str,
    periods: int,
    transient: int,
    initial_state: Optional[List[float]],
    progress: Progress,
) -> Tuple[Document, List[str], Dict[str, Any]]: ...
def train_attractors(
    train: Train, omega: Optional[float], grid: int, which: int, settings: Settings, progress: Progress
) -> Document: ...
def train_compare_range(
    train: Train,
    start_omega: Optional[float],
    stop_omega: Optional[float],
    points: Optional[int],
    direction: str,
    which: int,
    progress: Progress,
) -> Document: ...
def spectrum(
    model: Model,
    omega: Optional[float],
    up_to: float,
    method_name: str,
    settings: Settings,
    initial_state: State,
    progress: Progress,
) -> npt.NDArray[np.float64]: ...
def train_spectrum(
    train: Train,
    omega: Optional[float],
    up_to: float,
    method_name: str,
    settings: Settings,
    initial_state: Optional[List[float]],
    which: int,
    progress: Progress,
) -> Tuple[Document, npt.NDArray[np.float64]]: ...
