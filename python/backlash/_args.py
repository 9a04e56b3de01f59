"""The arguments the package's functions take, checked and put in the form the compiled core
takes: numbers as numbers (not bools or strings), settings as ``--opt`` writes them, a model
from itself or a preset's name."""

from __future__ import annotations

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _core
from ._core import InputError, Model, Train, UnsupportedError

Progress = Optional[Callable[[int, int], Any]]


def _setting(value: Any) -> str:
    """A setting's value as ``--opt`` takes it: booleans as true/false, floats in their
    shortest round-trip form."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return ",".join(_setting(v) for v in value)
    return str(value)


def _settings(settings: Dict[str, Any]) -> List[Tuple[str, str]]:
    return [(k, _setting(v)) for k, v in settings.items()]


def _number(value: Any, name: str) -> float:
    """A number given as one (int or float, not a bool or a string)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(f"{name}: expected a number, got {value!r}")
    return float(value)


def _whole(value: Any, name: str) -> int:
    """A whole number given as one (an int, not a float or a bool)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{name}: expected a whole number, got {value!r}")
    return int(value)


def _maybe(value: Any, name: str, kind: Callable[[Any, str], Any]) -> Any:
    return None if value is None else kind(value, name)


def _state(initial: Optional[Sequence[float]]) -> Optional[Tuple[float, float]]:
    if initial is None:
        return None
    values = [_number(x, "initial") for x in initial]
    if len(values) != 2:
        raise InputError(f"initial: a gear pair's state is 2 numbers (d, v), not {len(values)}")
    return (values[0], values[1])


def _progress(progress: Progress) -> Progress:
    if progress is not None and not callable(progress):
        raise TypeError(f"progress: expected a callable f(done, total), got {progress!r}")
    return progress


def _model(model: Any, trains: bool = False) -> Any:
    """A Model (or, where the function takes one, a Train) from itself or a preset's name."""
    if isinstance(model, Model) or (trains and isinstance(model, Train)):
        return model
    name = model.name if isinstance(model, Train) else model if isinstance(model, str) else None
    is_train = isinstance(model, Train) or (isinstance(model, str) and model in _core.trains())
    if is_train and not trains:
        raise UnsupportedError(f"{name} is a gear train; this function takes a gear pair's Model so far")
    if isinstance(model, str):
        return Train.preset(model) if is_train else Model.preset(model)
    raise TypeError(f"model: expected a backlash.Model, a backlash.Train or a preset's name, got {type(model).__name__}")


def _state_vector(initial: Optional[Sequence[float]]) -> Optional[List[float]]:
    return None if initial is None else [_number(x, "initial") for x in initial]


def _omega(omega: Optional[float]) -> Optional[float]:
    return _maybe(omega, "omega", _number)
