"""Text and JSON helpers shared by the reports of paper 1 (report.py), paper 2 (paper2/report.py)
and the robust study (robust/report.py), and by the command line.

Two number styles exist on purpose, because the reports were written with them and their outputs
must not change: ``fmt`` (paper 1, the robust study) and ``fmt_compact`` (paper 2's tables).
"""

from __future__ import annotations

import math

import numpy as np


def fmt(x, digits: int = 4, scale: float = 1.0) -> str:
    """x·scale to `digits` significant digits; scientific below 10^-(digits-1) or from 1e6; None → —."""
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if not math.isfinite(x):
        return "∞" if x > 0 else "−∞" if x < 0 else "nan"
    x = x * scale
    if x != 0 and (abs(x) < 10 ** -(digits - 1) or abs(x) >= 10**6):
        return f"{x:.{max(1, digits - 1)}e}"
    return f"{x:.{digits}g}"


def fmt_compact(x, digits: int = 3) -> str:
    """Paper 2's cells: floats to `digits` significant digits (scientific below 1e-3 or from 1e4),
    other numbers as str, lists as "a / b" (one value per joint), None → —."""
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (list, tuple)):
        return " / ".join(fmt_compact(v, digits) for v in x)
    if isinstance(x, float) and (abs(x) >= 1e4 or (0 < abs(x) < 1e-3)):
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}" if isinstance(x, float) else str(x)


def markdown_table(header: list[str], rows: list[list[str]], escape: bool = True) -> str:
    """A Markdown table of string cells. ``escape`` protects a "|" inside a cell; paper 2's report
    was written without it (its header "max |θ − q|" is kept as it has always been printed)."""

    def line(cells):
        return "| " + " | ".join(c.replace("|", "\\|") if escape else c for c in cells) + " |"

    return "\n".join([line(header), "|" + "|".join("---" for _ in header) + "|"] + [line(r) for r in rows])


def json_clean(x):
    """JSON-safe: inf/nan → None (with the reason kept elsewhere), numpy → Python."""
    if isinstance(x, dict):
        return {k: json_clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_clean(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def json_round(x, digits: int = 4):
    """A number (or a sequence of them) rounded to `digits` significant digits for JSON; None for non-finite."""
    if x is None:
        return None
    if isinstance(x, (list, tuple, np.ndarray)):
        return [json_round(v, digits) for v in np.asarray(x).tolist()]
    x = float(x)
    return float(f"{x:.{digits}g}") if math.isfinite(x) else None


def json_default(x):
    """``json.dumps(default=...)`` for the numpy scalars and arrays left in a result."""
    if isinstance(x, (np.bool_,)):
        return bool(x)
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(type(x))


def pick(rows: list[dict], experiment: str, controller: str, gain_set: str) -> dict | None:
    """The reproduction's result row of this experiment, controller and gain set (None if absent)."""
    return next(
        (
            r
            for r in rows
            if r["experiment"] == experiment and r["controller"] == controller and r["gain_set"] == gain_set
        ),
        None,
    )
