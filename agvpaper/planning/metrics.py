"""Path metrics: the columns of the paper's Tables 2 and 3."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..errors import InvalidQueryError

__all__ = ["PathMetrics", "path_metrics"]


@dataclass(frozen=True)
class PathMetrics:
    """``nodes``: points on the path, start and end included; ``length``: sum of the
    Euclidean segment lengths (grid units); ``turns``: interior points where the heading
    changes."""

    nodes: int
    length: float
    turns: int


def path_metrics(points: Sequence[Sequence[float]]) -> PathMetrics:
    """Nodes, length and turns of a polyline given by its points.

    Works on grid paths (cells, or cell centres: the same lengths and turns) and on any-angle
    key-point paths. A heading change is detected with the exact cross product for integer
    points (and to 1e-12 relative for floats); a point where the path reverses counts as a
    turn, a repeated point (zero-length segment) is skipped when computing headings.

    Examples
    --------
    >>> path_metrics([(0, 0), (1, 0), (2, 0), (3, 1), (3, 2)])
    PathMetrics(nodes=5, length=4.414213562373095, turns=2)
    >>> path_metrics([(4, 4)])
    PathMetrics(nodes=1, length=0.0, turns=0)
    """
    try:
        pts = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise InvalidQueryError("points must be a sequence of (x, y) pairs of numbers") from None
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] == 0:
        raise InvalidQueryError(f"points must be a non-empty sequence of (x, y) pairs, got shape {pts.shape}")
    if not np.isfinite(pts).all():
        raise InvalidQueryError("points must be finite (found NaN or infinity)")
    seg = np.diff(pts, axis=0)
    length = float(np.hypot(seg[:, 0], seg[:, 1]).sum()) if len(seg) else 0.0
    # headings of non-degenerate segments
    nz = seg[(seg[:, 0] != 0) | (seg[:, 1] != 0)]
    turns = 0
    for a, b in zip(nz[:-1], nz[1:]):
        cross = a[0] * b[1] - a[1] * b[0]
        dot = a[0] * b[0] + a[1] * b[1]
        scale = math.hypot(*a) * math.hypot(*b)
        if abs(cross) > 1e-12 * scale or dot < 0:
            turns += 1
    return PathMetrics(int(pts.shape[0]), length, turns)
