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

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from . import _core
from ._core import (
    BacklashError,
    FileError,
    InputError,
    Model,
    SolverError,
    Train,
    UnsupportedError,
    parameters,
    presets,
    trains,
)
from ._args import (
    _maybe,
    _model,
    _number,
    _omega,
    _progress,
    _settings,
    _state,
    _state_vector,
    _whole,
)
from ._results import Lazy, Points, Result, Table, rows_of
from ._tables import _agreement_table, _compare_table

__version__: str = _core.__version__
#: The program that computes every result: ``backlash <version>``, as each document's ``program``.
PROGRAM: str = _core.PROGRAM

__all__ = [
    "Model",
    "Train",
    "trains",
    "steady",
    "sweep",
    "time",
    "compare",
    "branch",
    "boundary",
    "poincare",
    "bifurcation",
    "attractors",
    "map",
    "spectrum",
    "methods",
    "presets",
    "parameters",
    "model_dict",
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


def trains_names() -> List[str]:
    """The built-in train presets' names."""
    return list(trains())


def methods() -> List[str]:
    """The methods by name, as ``method=`` takes them: exact, integration, perturbation, ritz,
    hbm."""
    return list(_core.method_names())


def model_dict(model: Model) -> Dict[str, Any]:
    """The model's parameters as its preset file's ``[model]`` table (``model.to_dict()``)."""
    return model.to_dict()


def steady(
    model: Any,
    omega: Optional[float] = None,
    method: str = "exact",
    *,
    initial: Optional[Sequence[float]] = None,
    clearance: int = 1,
    progress: Progress = None,
    **settings: Any,
) -> Result:
    """The steady state at ``omega`` (the model's own where None) by ``method``, from
    ``initial`` (d, v) at t = 0 (the preset's, else rest): ``backlash steady``. Its fields are
    those of ``backlash.steady/2`` (docs/FORMATS.md): ``amplitude``, ``period``,
    ``stability``, ``floquet_multipliers`` (complex), the rattle measures, ``exact_check``
    (its ``verdict``: whether the answer is the exact orbit)...
    A Train's (``backlash.train_steady/1``) has every clearance's and coordinate's measures,
    its scalar fields those of ``clearance`` (1-based); its ``initial`` is q1..qn, v1..vn."""
    m = _model(model, trains=True)
    if isinstance(m, Train):
        return Result(
            _core.train_steady(m, _omega(omega), method, _settings(settings), _state_vector(initial), clearance, _progress(progress))
        )
    return Result(_core.steady(m, _omega(omega), method, _settings(settings), _state(initial), _progress(progress)))


def sweep(
    model: Any,
    start: Optional[float] = None,
    stop: Optional[float] = None,
    points: Optional[int] = None,
    *,
    method: str = "exact",
    direction: str = "both",
    initial: Optional[Sequence[float]] = None,
    clearance: int = 1,
    progress: Progress = None,
    **settings: Any,
) -> Points:
    """A frequency response from ``start`` to ``stop`` at ``points`` frequencies (the preset's
    range where None), swept ``direction`` ("up", "down" or "both"), each steady state
    continued from the previous: ``backlash sweep``. ``result["amplitude"]`` is a column
    (float64), ``result.rows`` the points, ``result.bifurcations`` the folds a method's own
    continuation finds (harmonic balance's: it follows its branch by arc length, so its rows are
    the branch's, ``direction`` "branch", not ``points`` of a grid; the exact method's jumps are
    where its up and down rows differ, its folds ``branch``'s events). A
    Train's columns are its CSV's (``u1_amplitude``, ``u2_regime``, ...), its rows' scalar
    fields those of ``clearance``; it starts from rest."""
    m = _model(model, trains=True)
    if isinstance(m, Train):
        if initial is not None:
            raise InputError("initial: a train's sweep starts from rest")
        text, columns, data = _core.train_sweep(
            m,
            _maybe(start, "start", _number),
            _maybe(stop, "stop", _number),
            _maybe(points, "points", _whole),
            direction,
            method,
            _settings(settings),
            _whole(clearance, "clearance"),
            _progress(progress),
        )
        return Points(text, "points", columns, data)
    text, columns, data = _core.sweep(
        m,
        _maybe(start, "start", _number),
        _maybe(stop, "stop", _number),
        _maybe(points, "points", _whole),
        direction,
        method,
        _settings(settings),
        _state(initial),
        _progress(progress),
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
    v (and u = d - e(t) where the model has a transmission error; a Train's t, q1..qn,
    v1..vn, u1..um); ``result.values`` is the
    whole table as one (rows, columns) float64 array."""
    m = _model(model, trains=True)
    if isinstance(m, Train):
        if at is not None:
            raise InputError("at: a gear train's time response takes periods and samples_per_period")
        columns, values = _core.train_time(
            m, _omega(omega), _number(periods, "periods"), _whole(samples_per_period, "samples_per_period"),
            method, _settings(settings),
            _state_vector(initial), _progress(progress),
        )
        w = m.get("omega") if omega is None else float(omega)
        head = {"format": "backlash.train_time/1", "program": PROGRAM, "method": method, "omega": w,
                "columns": list(columns)}
        data = {c: values[:, i] for i, c in enumerate(columns)}
        return Table(Lazy(lambda: {**head, "rows": rows_of(values)}), list(columns), data)
    times = None if at is None else [_number(t, "at") for t in at]
    if times is not None and any(b <= a for a, b in zip(times, times[1:])):
        raise InputError("at: the times must increase (sort them first: the rows come in their order)")
    columns, values = _core.time(
        m,
        _omega(omega),
        _number(periods, "periods"),
        _whole(samples_per_period, "samples_per_period"),
        times,
        method,
        _settings(settings),
        _state(initial),
        _progress(progress),
    )
    w = m.get("omega") if omega is None else float(omega)
    head = {"format": "backlash.time/1", "program": PROGRAM, "method": method, "omega": w, "columns": list(columns)}
    data = {c: values[:, i] for i, c in enumerate(columns)}
    return Table(Lazy(lambda: {**head, "rows": rows_of(values)}), list(columns), data)


def compare(
    model: Any,
    omega: Optional[float] = None,
    *,
    start: Optional[float] = None,
    stop: Optional[float] = None,
    points: Optional[int] = None,
    direction: str = "both",
    initial: Optional[Sequence[float]] = None,
    clearance: int = 1,
    progress: Progress = None,
) -> Points:
    """Every method at ``omega``, each against the exact method: ``backlash compare``.
    ``result.rows`` are the methods' answers (``method``, ``steady`` or ``error``,
    ``difference``, ``seconds``); its columns method, period, amplitude, max, min, mean,
    stability, verdict (the exact check's), d_amplitude (from exact), seconds and error. A
    Train's measure ``clearance``. With ``start``, ``stop`` or ``points`` (the preset's range
    where one is not given): every method's sweep over the range held against the exact sweep
    on the same grid (``backlash compare --from --to``); the columns are then method, missed,
    extra, non_orbits, verified, distance_median, distance_worst, seconds and error."""
    m = _model(model, trains=True)
    if start is not None or stop is not None or points is not None:
        if omega is not None:
            raise InputError("compare: omega, or a range (start, stop, points); not both")
        span = (_maybe(start, "start", _number), _maybe(stop, "stop", _number), _maybe(points, "points", _whole))
        if isinstance(m, Train):
            if initial is not None:
                raise InputError("initial: a train's sweeps start from rest")
            document = _core.train_compare_range(m, *span, direction, _whole(clearance, "clearance"), _progress(progress))
        else:
            document = _core.compare_range(m, *span, direction, _state(initial), _progress(progress))
        return _agreement_table(document)
    if isinstance(m, Train):
        document = _core.train_compare(m, _omega(omega), _state_vector(initial), _whole(clearance, "clearance"), _progress(progress))
        return _compare_table(document, clearance)
    return _compare_table(_core.compare(m, _omega(omega), _state(initial), _progress(progress)))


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
    are the branch's points, ``result["amplitude"]`` a column, ``result.events`` the events. A
    Train's branch (any of its keys) has Neimark-Sacker points too, and every clearance's
    measures (``u1_amplitude``, ...)."""
    m = _model(model, trains=True)
    if (start is None) != (stop is None):
        raise InputError("branch: give both start and stop, or neither (the preset's sweep range)")
    if start is None:
        if key != "omega":
            raise InputError(f"branch: `{key}` has no default range; give start and stop")
        start, stop, _ = m.sweep_range
    if isinstance(m, Train):
        text, columns, data = _core.train_branch(
            m, key, _number(start, "start"), _number(stop, "stop"), _whole(max_points, "max_points"),
            _settings(settings), _state_vector(initial), _progress(progress),
        )
        return Points(text, "rows", columns, data)
    text, columns, data = _core.branch(
        m, key, _number(start, "start"), _number(stop, "stop"), _whole(max_points, "max_points"),
        _settings(settings), _state(initial), _progress(progress),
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
) -> Points:
    """The curves where ``event`` (fold, period_doubling, grazing_drive, grazing_back,
    stage_boundary; a Train's fold, period_doubling, neimark_sacker, grazing_drive:J,
    grazing_back:J) happens in the window ``x`` = (key, from, to) by ``y`` = (key, from, to):
    ``backlash boundary``, such as the rattle thresholds. ``result.curves`` are the curves,
    each with its ``points`` and ``ends``; the columns are every curve's points, as the CSV's
    (``curve``, ``x``, ``y``, ``amplitude``, ...)."""
    xk, x0, x1 = x
    yk, y0, y1 = y
    m = _model(model, trains=True)
    if isinstance(m, Train):
        text, columns, data = _core.train_boundary(
            m,
            event,
            (str(xk), _number(x0, "x"), _number(x1, "x")),
            (str(yk), _number(y0, "y"), _number(y1, "y")),
            _whole(points, "points"),
            _settings(settings),
            _state_vector(initial),
            _progress(progress),
        )
        return Points(text, "curves", columns, data)
    text, columns, data = _core.boundary(
        m,
        event,
        (str(xk), _number(x0, "x"), _number(x1, "x")),
        (str(yk), _number(y0, "y"), _number(y1, "y")),
        _whole(points, "points"),
        _settings(settings),
        _state(initial),
        _progress(progress),
    )
    return Points(text, "curves", columns, data)


def poincare(
    model: Any,
    omega: Optional[float] = None,
    periods: int = 200,
    transient: int = 500,
    *,
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
) -> Table:
    """The Poincare section: the state (d, v) once an excitation period, ``periods`` of them
    after ``transient`` periods, on the exact flow: ``backlash poincare``. Columns d and v (a
    Train's: n, every q, v, u and u')."""
    m = _model(model, trains=True)
    if isinstance(m, Train):
        text, columns, data = _core.train_poincare(
            m, _omega(omega), _whole(periods, "periods"), _whole(transient, "transient"), _state_vector(initial),
            _progress(progress),
        )
        return Table(text, columns, data)
    values = _core.poincare(m, _omega(omega), _whole(periods, "periods"), _whole(transient, "transient"), _state(initial), _progress(progress))
    w = m.get("omega") if omega is None else float(omega)
    head = {"format": "backlash.poincare/1", "program": PROGRAM, "omega": w, "columns": ["d", "v"]}
    return Table(Lazy(lambda: {**head, "rows": rows_of(values)}), ["d", "v"], {"d": values[:, 0], "v": values[:, 1]})


def bifurcation(
    model: Any,
    start: Optional[float] = None,
    stop: Optional[float] = None,
    points: Optional[int] = None,
    *,
    direction: str = "both",
    periods: int = 100,
    transient: int = 300,
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
) -> Table:
    """The bifurcation diagram: ``periods`` Poincare samples at each of ``points`` frequencies
    after ``transient`` periods, each frequency continued from the last: ``backlash
    bifurcation``. Columns omega, direction, d, v (a Train's: every q, v, u and u')."""
    m = _model(model, trains=True)
    if isinstance(m, Train):
        text, columns, data = _core.train_bifurcation(
            m,
            _maybe(start, "start", _number),
            _maybe(stop, "stop", _number),
            _maybe(points, "points", _whole),
            direction,
            _whole(periods, "periods"),
            _whole(transient, "transient"),
            _state_vector(initial),
            _progress(progress),
        )
        return Table(text, columns, data)
    columns, data = _core.bifurcation(
        m,
        _maybe(start, "start", _number),
        _maybe(stop, "stop", _number),
        _maybe(points, "points", _whole),
        direction,
        _whole(periods, "periods"),
        _whole(transient, "transient"),
        _state(initial),
        _progress(progress),
    )
    head = {"format": "backlash.bifurcation/1", "program": PROGRAM, "columns": list(columns)}

    def document() -> Dict[str, Any]:
        rows = zip(data["omega"].tolist(), data["direction"], data["d"].tolist(), data["v"].tolist())
        return {**head, "rows": [list(r) for r in rows]}

    return Table(Lazy(document), columns, data)


def attractors(
    model: Any,
    omega: Optional[float] = None,
    grid: int = 12,
    method: str = "exact",
    *,
    clearance: int = 1,
    progress: Progress = None,
    **settings: Any,
) -> Points:
    """The coexisting attractors found from a grid of ``grid`` x ``grid`` initial states, each
    with its share of the starts: ``backlash steady --all``. ``result.rows`` are the
    attractors (``share``, ``start``, and each one's steady state). A Train's grid is over
    clearance ``clearance``'s u and u'."""
    m = _model(model, trains=True)
    if isinstance(m, Train):
        if method != "exact":
            raise InputError("method: a train's attractors are searched on its exact flow")
        document = _core.train_attractors(
            m, _omega(omega), _whole(grid, "grid"), _whole(clearance, "clearance"), _settings(settings),
            _progress(progress),
        )
        return Points(document, "attractors")
    document = _core.attractors(m, _omega(omega), _whole(grid, "grid"), method, _settings(settings), _progress(progress))
    return Points(document, "attractors")


def map(
    model: Any,
    x: Tuple[str, float, float, int],
    y: Tuple[str, float, float, int],
    *,
    measures: Optional[Sequence[str]] = None,
    direction: str = "up",
    method: str = "exact",
    initial: Optional[Sequence[float]] = None,
    progress: Progress = None,
    **settings: Any,
) -> Table:
    """The steady state over a grid: ``x`` = (key, from, to, points) swept along each row,
    one row per value of ``y`` = (key, from, to, points), rows in parallel: ``backlash map``.
    Columns row, x, y, each of ``measures`` (default amplitude, period, regime; the names
    ``--measure`` takes) and error (None, or why the method found no steady state there). A
    Train's keys are its own, its measures per clearance (default every ``uJ_amplitude``, the
    period, every ``uJ_regime``)."""
    xk, x0, x1, xn = x
    yk, y0, y1, yn = y
    m = _model(model, trains=True)
    core = _core.train_map if isinstance(m, Train) else _core.map
    start = _state_vector(initial) if isinstance(m, Train) else _state(initial)
    columns, data = core(
        m,
        (str(xk), _number(x0, "x"), _number(x1, "x"), _whole(xn, "x points")),
        (str(yk), _number(y0, "y"), _number(y1, "y"), _whole(yn, "y points")),
        None if measures is None else [str(m) for m in measures],
        direction,
        method,
        _settings(settings),
        start,
        _progress(progress),
    )
    names = [str(n) for n in (measures or [])] or [c for c in columns if c not in ("row", "x", "y", "error")]
    head = {
        "format": "backlash.train_map/1" if isinstance(m, Train) else "backlash.map/1",
        "program": PROGRAM,
        "map": {
            "x": f"{xk}={float(x0)!r}:{float(x1)!r}:{int(xn)}",
            "y": f"{yk}={float(y0)!r}:{float(y1)!r}:{int(yn)}",
            "direction": direction,
            "method": method,
            "measures": ",".join(names),
        },
    }

    def document() -> Dict[str, Any]:
        def value(c: str, i: int) -> Any:
            v = data[c][i]
            v = v.item() if hasattr(v, "item") else v
            return None if isinstance(v, float) and v != v else v

        count = len(data["row"])
        return {**head, "cells": [{c: value(c, i) for c in columns} for i in range(count)]}

    return Table(Lazy(document), columns, data)


def spectrum(
    model: Any,
    omega: Optional[float] = None,
    up_to: float = 10.0,
    method: str = "exact",
    *,
    initial: Optional[Sequence[float]] = None,
    clearance: int = 1,
    progress: Progress = None,
    **settings: Any,
) -> Table:
    """The amplitude spectrum of the steady state at ``omega`` up to ``up_to`` orders of w:
    ``backlash spectrum``. Columns frequency, order (frequency / w), amplitude and phase; a
    periodic orbit's lines are exact (whole periods), motion with no period is windowed (Hann).
    A Train's is clearance ``clearance``'s u."""
    m = _model(model, trains=True)
    columns = ["frequency", "order", "amplitude", "phase"]
    if isinstance(m, Train):
        document, values = _core.train_spectrum(
            m, _omega(omega), _number(up_to, "up_to"), method, _settings(settings), _state_vector(initial),
            _whole(clearance, "clearance"), _progress(progress),
        )
        return Table(document, columns, {c: values[:, i] for i, c in enumerate(columns)})
    values = _core.spectrum(
        m, _omega(omega), _number(up_to, "up_to"), method, _settings(settings), _state(initial), _progress(progress)
    )
    w = m.get("omega") if omega is None else float(omega)
    head = {"format": "backlash.spectrum/1", "program": PROGRAM, "method": method, "omega": w, "columns": columns}
    return Table(Lazy(lambda: {**head, "rows": rows_of(values)}), columns, {c: values[:, i] for i, c in enumerate(columns)})
