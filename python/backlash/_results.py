"""Results as Python objects: attributes and ``to_dict()`` from the command line's JSON
document, tables as numpy columns (``result.columns``, ``result["amplitude"]``) and
``to_pandas()``."""

from __future__ import annotations

import json
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

__all__ = ["Result", "Table", "Points"]


class Lazy:
    """A document made when first asked for: ``json()`` writes what ``make()`` gives."""

    __slots__ = ("_make",)

    def __init__(self, make: Any):
        self._make = make

    def json(self) -> str:
        return json.dumps(self._make())


def rows_of(values: np.ndarray) -> List[List[Any]]:
    """A table's rows as the command line's JSON holds them (null where not finite)."""
    return [[None if isinstance(v, float) and v != v else v for v in row] for row in values.tolist()]

#: Fields whose values are lists of [re, im] pairs: read as complex numbers.
_COMPLEX = ("floquet_multipliers", "multipliers")


def _value(key: str, value: Any) -> Any:
    if key in _COMPLEX and isinstance(value, list):
        return [complex(re, im) for re, im in value]
    if isinstance(value, dict):
        return Result(value)
    if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        return [Result(v) for v in value]
    return value


class Result:
    """A result of backlash: each field of its document (``backlash.steady/2``, ...) is an
    attribute; ``format`` and ``program`` say which document and which build. Floquet
    multipliers are complex numbers; nested objects are results too. The document's JSON is
    read on first use: a call whose result is only passed on or counted does not pay for it."""

    __slots__ = ("_text", "_parsed")

    def __init__(self, document: Any):
        # A dict, its JSON text, or the library's document written when first asked for.
        parsed = document if isinstance(document, dict) else None
        object.__setattr__(self, "_text", json.dumps(document) if parsed is not None else document)
        object.__setattr__(self, "_parsed", parsed)

    def _json(self) -> str:
        if not isinstance(self._text, str):
            object.__setattr__(self, "_text", self._text.json())
        return self._text

    @property
    def _document(self) -> Dict[str, Any]:
        if self._parsed is None:
            object.__setattr__(self, "_parsed", json.loads(self._json()))
        return self._parsed

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return _value(name, self._document[name])
        except KeyError:
            fields = ", ".join(self._document)
            raise AttributeError(f"{type(self).__name__} has no field `{name}` (it has {fields})") from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("results are read-only")

    def __contains__(self, name: str) -> bool:
        return name in self._document

    def __eq__(self, other: object) -> bool:
        # Results are equal where their documents are.
        return isinstance(other, Result) and self._document == other._document

    __hash__ = None  # type: ignore[assignment]

    def __dir__(self) -> List[str]:
        return sorted(set(self._document) | set(super().__dir__()))

    def to_dict(self) -> Dict[str, Any]:
        """The document as the command line writes it with ``--format json`` (a new dict each
        call)."""
        return json.loads(self._json())

    def to_json(self) -> str:
        """The document's JSON text, as the command line writes it."""
        return self._json()

    def __repr__(self) -> str:
        head = self._document.get("format", type(self).__name__)
        shown = [f"{k}={v!r}" for k, v in self._document.items() if isinstance(v, (int, float, str, bool))][:6]
        return f"<{head} {' '.join(shown)}>"


def _column(values: Sequence[Any]) -> np.ndarray:
    """Numbers as float64 (None, the value that does not exist, as NaN); booleans as bool;
    anything else as an object array (words, None where empty)."""
    if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in values):
        return np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
    if values and all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool)
    out = np.empty(len(values), dtype=object)
    out[:] = list(values)
    return out


def _array(values: Any) -> np.ndarray:
    """A column from the library: its numpy array as it is; a list (words, flags: True, False
    or None) as an object array, whatever values a run happened to give."""
    if isinstance(values, np.ndarray):
        return values
    out = np.empty(len(values), dtype=object)
    out[:] = list(values)
    return out


class Table(Result):
    """A result with rows: ``columns`` are the names, ``result[name]`` a column as a numpy
    array (float64 with NaN where a row has no value; int64 for counts; object for words and
    for flags, True, False or None), ``values`` the float64 columns as one 2-D array,
    ``to_pandas()`` a DataFrame. A column's dtype depends on its name only."""

    __slots__ = ("_columns", "_data")

    def __init__(self, document: Union[Dict[str, Any], str], columns: List[str], data: Dict[str, Any]):
        super().__init__(document)
        object.__setattr__(self, "_columns", list(columns))
        object.__setattr__(self, "_data", {c: _array(v) for c, v in data.items()})

    @property
    def columns(self) -> List[str]:
        """The column names, in order."""
        return list(self._columns)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._data[name]
        except KeyError:
            raise KeyError(f"no column `{name}` (the columns are {', '.join(self._columns)})") from None

    @property
    def values(self) -> np.ndarray:
        """The numeric columns side by side: a (rows, columns) float64 array."""
        numeric = [self._data[c] for c in self._columns if self._data[c].dtype == np.float64]
        return np.column_stack(numeric) if numeric else np.empty((len(self), 0))

    def __len__(self) -> int:
        return len(self._data[self._columns[0]]) if self._columns else 0

    def to_pandas(self) -> Any:
        """The table as a pandas DataFrame (pandas must be installed)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame({c: self._data[c] for c in self._columns})


class Points(Table):
    """A table whose rows are the objects of one list of its document (a sweep's ``points``, a
    branch's ``rows``, a comparison's ``methods``): ``rows`` are those objects as results, the
    columns their scalar fields (a sweep's and a branch's: their CSV's columns)."""

    __slots__ = ("_key",)

    def __init__(
        self,
        document: Union[Dict[str, Any], str],
        key: str,
        columns: Optional[List[str]] = None,
        data: Optional[Dict[str, Any]] = None,
    ):
        if columns is None or data is None:
            parsed = document if isinstance(document, dict) else json.loads(document if isinstance(document, str) else document.json())
            rows = parsed.get(key) or []
            columns = []
            for row in rows:
                for k, v in row.items():
                    if k not in columns and not isinstance(v, (dict, list)):
                        columns.append(k)
            data = {c: [row.get(c) for row in rows] for c in columns}
            document = parsed
        super().__init__(document, columns, data)
        object.__setattr__(self, "_key", key)

    @property
    def rows(self) -> List[Result]:
        """Each row as a result of its own (its nested fields too)."""
        return [Result(r) for r in self._document.get(self._key, [])]
