"""backlash: gear rattle, the non-linear torsional vibration of gear pairs with backlash,
solved exactly (the piecewise-linear closed form), by perturbation, Ritz, step-wise
integration and harmonic balance.

>>> import backlash
>>> model = backlash.Model.preset("table1_b01")
>>> state = backlash.steady(model, 0.8)
>>> state.verdict, state.period
('orbit', 1)
>>> response = backlash.sweep(model, 0.6, 1.2, 50)
>>> response["amplitude"].shape
(100,)

Every function makes the library's own calls with the command line's defaults, and its result
says what ``backlash <command> --format json`` says for the same inputs. Settings are keyword
arguments, checked against the ranges ``--opt`` takes (``backlash.steady(model, method="hbm",
harmonics=40)``). Errors are exceptions with the library's one-line message. The GIL is
released while a solver runs; Ctrl-C raises KeyboardInterrupt within a fraction of a second;
``progress=callable(done, total)`` is called while long work runs.
"""

from __future__ import annotations

import json
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _core
from ._core import (
    BacklashError,
    FileError,
    InputError,
    Model,
    SolverError,
    UnsupportedError,
    parameters,
    presets,
)
from ._results import Points, Result, Table

__version__: str = _core.__version__
#: The program that computes every result: ``backlash <version>``, as each document's ``program``.
PROGRAM: str = _core.PROGRAM

__all__ = [
    "Model",
    "steady",
    "sweep",
    "time",
    "compare",
    "branch",
    "boundary",
    "methods",
    "presets",
    "parameters",
    "Result",
    "Table",
    "Points",
    "BacklashError",
    "InputError",
    "SolverError",
    "UnsupportedError",
    "FileError",
    "PROGRAM",
]

Progress = Optional[Callable[[int, int], Any]]


def methods() -> List[str]:
    """The methods by name, as ``method=`` takes them: exact, integration, perturbation, ritz,
    hbm."""
    return list(_core.method_names())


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


def _state(initial: Optional[Sequence[float]]) -> Optional[Tuple[float, float]]:
    if initial is None:
        return None
    d, v = initial
    return (float(d), float(v))


def _model(model: Any) -> Model:
    if isinstance(model, Model):
        return model
    if isinstance(model, str):
        return Model.preset(model)
    raise TypeError(f"model: expected a backlash.Model or a preset's name, got {type(model).__name__}")


def _omega(omega: Optional[float]) -> Optional[float]:
    return None if omega is None else float(omega)


def model_dict(model: Model) -> Dict[str, Any]:
    """The model's parameters as its preset file's ``[model]`` table."""
    return json.loads(model.model_json())


def steady(
    model: Any,
    omega: Optional[float] = None,
    method: str = "exact",
    *,
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
    **settings: Any,
) -> Result:
    """The steady state at ``omega`` (the model's own where None) by ``method``, from
    ``initial`` (d, v) at t = 0 (the preset's, else rest): ``backlash steady``. Its fields are
    those of ``backlash.steady/2`` (docs/FORMATS.md): ``amplitude``, ``period``, ``verdict``,
    ``stability``, ``floquet_multipliers`` (complex), the rattle measures, ``exact_check``...
    """
    return Result(_core.steady(_model(model), _omega(omega), method, _settings(settings), _state(initial), progress))


def sweep(
    model: Any,
    start: Optional[float] = None,
    stop: Optional[float] = None,
    points: Optional[int] = None,
    *,
    method: str = "exact",
    direction: str = "both",
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
    **settings: Any,
) -> Points:
    """A frequency response from ``start`` to ``stop`` at ``points`` frequencies (the preset's
    range where None), swept ``direction`` ("up", "down" or "both"), each steady state
    continued from the previous: ``backlash sweep``. ``result["amplitude"]`` is a column
    (float64), ``result.rows`` the points, ``result.bifurcations`` the jumps and folds."""
    text, columns, data = _core.sweep(
        _model(model),
        None if start is None else float(start),
        None if stop is None else float(stop),
        None if points is None else int(points),
        direction,
        method,
        _settings(settings),
        _state(initial),
        progress,
    )
    return Points(text, "points", columns, data)


def time(
    model: Any,
    omega: Optional[float] = None,
    periods: float = 20.0,
    samples_per_period: int = 64,
    *,
    at: Optional[Sequence[float]] = None,
    method: str = "exact",
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
    **settings: Any,
) -> Table:
    """The trajectory from ``initial`` (d, v) over ``periods`` excitation periods at
    ``samples_per_period`` (or at the times ``at``): ``backlash time``. Its columns are t, d,
    v (and u = d - e(t) where the model has a transmission error); ``result.values`` is the
    whole table as one (rows, columns) float64 array."""
    m = _model(model)
    times = None if at is None else [float(t) for t in at]
    columns, values = _core.time(
        m,
        _omega(omega),
        float(periods),
        int(samples_per_period),
        times,
        method,
        _settings(settings),
        _state(initial),
        progress,
    )
    w = m.get("omega") if omega is None else float(omega)
    document = {
        "format": "backlash.time/1",
        "program": PROGRAM,
        "method": method,
        "omega": w,
        "columns": list(columns),
    }
    data = {c: values[:, i] for i, c in enumerate(columns)}
    return Table(document, list(columns), data)


def compare(
    model: Any,
    omega: Optional[float] = None,
    *,
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
) -> Points:
    """Every method at ``omega``, each against the exact method: ``backlash compare``.
    ``result.rows`` are the methods' answers (``method``, ``steady`` or ``error``,
    ``difference``, ``seconds``)."""
    text = _core.compare(_model(model), _omega(omega), _state(initial), progress)
    return Points(text, "methods")


def branch(
    model: Any,
    key: str = "omega",
    start: Optional[float] = None,
    stop: Optional[float] = None,
    *,
    max_points: int = 20_000,
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
    **settings: Any,
) -> Points:
    """The exact periodic orbit continued in ``key`` from ``start`` to ``stop`` (w over the
    preset's sweep range by default), through folds onto its unstable parts, with every fold,
    period doubling and grazing located on its own condition: ``backlash branch``. Settings are
    the continuation's knobs (``step``, ``step_max``, ``follow_doubling``, ...). ``result.rows``
    are the branch's points, ``result["amplitude"]`` a column, ``result.events`` the events."""
    m = _model(model)
    if (start is None) != (stop is None):
        raise InputError("branch: give both start and stop, or neither (the preset's sweep range)")
    if start is None:
        if key != "omega":
            raise InputError(f"branch: `{key}` has no default range; give start and stop")
        start, stop, _ = m.sweep_range
    text, columns, data = _core.branch(
        m, key, float(start), float(stop), int(max_points), _settings(settings), _state(initial), progress
    )
    return Points(text, "rows", columns, data)


def boundary(
    model: Any,
    event: str,
    x: Tuple[str, float, float],
    y: Tuple[str, float, float],
    *,
    points: int = 2000,
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
    **settings: Any,
) -> Result:
    """The curves where ``event`` (fold, period_doubling, grazing_drive, grazing_back,
    stage_boundary) happens in the window ``x`` = (key, from, to) by ``y`` = (key, from, to):
    ``backlash boundary``, such as the rattle thresholds. ``result.curves`` are the curves,
    each with its ``points``."""
    xk, x0, x1 = x
    yk, y0, y1 = y
    text = _core.boundary(
        _model(model),
        event,
        (str(xk), float(x0), float(x1)),
        (str(yk), float(y0), float(y1)),
        int(points),
        _settings(settings),
        _state(initial),
        progress,
    )
    return Result(text)
