"""A comparison's document as a table with its methods as rows (``compare``)."""

from __future__ import annotations

import json
from typing import Any, Dict, Optional

import numpy as np

from ._results import Points


def _compare_table(document: Any, clearance: int = 1) -> Points:
    """A comparison with its methods as rows: each method's answer (the measures of its steady
    state, or its error), its exact check's verdict, its difference from exact and its time."""
    parsed = json.loads(document if isinstance(document, str) else document.json())
    rows = parsed.get("methods") or []

    def steady(r: Dict[str, Any]) -> Dict[str, Any]:
        return r.get("steady") if isinstance(r.get("steady"), dict) else {}

    def found(r: Dict[str, Any], key: str) -> Any:
        s = steady(r)
        return None if "error" in s and len(s) == 1 else s.get(key)

    numbers = ["period", "amplitude", "max", "min", "mean"]
    data: Dict[str, Any] = {"method": [r.get("method") for r in rows]}
    for key in numbers:
        data[key] = np.array([np.nan if found(r, key) is None else float(found(r, key)) for r in rows])
    data["stability"] = [found(r, "stability") for r in rows]
    data["verdict"] = [(found(r, "exact_check") or {}).get("verdict") for r in rows]
    def difference(r: Dict[str, Any]) -> Optional[float]:
        d = r.get("difference")
        # A train's: one per clearance; the chosen one's.
        d = d[clearance - 1] if isinstance(d, list) else d
        return None if not d or d.get("amplitude") is None else float(d["amplitude"])

    data["d_amplitude"] = np.array([np.nan if difference(r) is None else difference(r) for r in rows])
    data["seconds"] = np.array([np.nan if r.get("seconds") is None else float(r["seconds"]) for r in rows])
    data["error"] = [steady(r).get("error") if len(steady(r)) == 1 else None for r in rows]
    return Points(parsed, "methods", list(data), data)


def _agreement_table(document: Any) -> Points:
    """A range comparison with its methods as rows: how each method's sweep agrees with the
    exact one (missed, extra, non-orbits, verified, the checks' distances), its time, its error."""
    parsed = json.loads(document if isinstance(document, str) else document.json())
    rows = parsed.get("methods") or []

    def agreement(r: Dict[str, Any], key: str) -> float:
        a = r.get("agreement") or {}
        return np.nan if a.get(key) is None else float(a[key])

    data: Dict[str, Any] = {"method": [r.get("method") for r in rows]}
    for key in ("missed", "extra", "non_orbits", "verified", "distance_median", "distance_worst"):
        data[key] = np.array([agreement(r, key) for r in rows])
    data["seconds"] = np.array([np.nan if r.get("seconds") is None else float(r["seconds"]) for r in rows])

    def error(r: Dict[str, Any]) -> Optional[str]:
        answer = r.get("response", r.get("sweep"))
        return answer.get("error") if isinstance(answer, dict) and len(answer) == 1 else None

    data["error"] = [error(r) for r in rows]
    return Points(parsed, "methods", list(data), data)
