"""The paper's reported numbers, read from ``data/paper/reported.csv`` (never typed into code)."""

from __future__ import annotations

from functools import lru_cache

from ..errors import InvalidQueryError
from .locations import paper_dir

__all__ = ["reported", "reported_value", "queries", "conclusion_range"]


@lru_cache(maxsize=None)
def _load():
    import pandas as pd

    return pd.read_csv(paper_dir() / "reported.csv", dtype={"value": str})


def reported():
    """All reported numbers as a DataFrame (``value`` kept as printed text)."""
    return _load().copy()


def reported_value(table: str, query: str, algorithm: str, metric: str) -> float:
    """One reported number as a float, e.g. ``reported_value("table3", "q1", "improved", "length")``."""
    df = _load()
    row = df[(df.table == table) & (df["query"] == query) & (df.algorithm == algorithm) & (df.metric == metric)]
    if len(row) != 1:
        raise InvalidQueryError(f"no single reported value for {(table, query, algorithm, metric)}")
    return float(row.value.iloc[0])


def queries() -> dict[str, tuple[tuple[int, int], tuple[int, int]]]:
    """The paper's two queries as cells: ``{"q1": ((4, 4), (18, 19)), "q2": ((12, 1), (0, 17))}``."""
    import pandas as pd

    df = pd.read_csv(paper_dir() / "queries.csv")
    return {r.query: ((int(r.start_x), int(r.start_y)), (int(r.goal_x), int(r.goal_y))) for r in df.itertuples()}


def conclusion_range(algorithm: str, metric: str) -> tuple[float, float]:
    """A range the paper's Sec. 5 states, e.g. ``("improved_vs_astar",
    "length_reduction_pct_range")`` -> ``(2.0, 25.0)`` (from ``data/paper/reported.csv``)."""
    df = reported()
    row = df[(df.table == "conclusion") & (df.algorithm == algorithm) & (df.metric == metric)]
    if len(row) != 1:
        raise InvalidQueryError(f"no single Sec. 5 range for {(algorithm, metric)} in data/paper/reported.csv")
    lo, hi = (float(v) for v in row.value.iloc[0].split("-"))
    return lo, hi
