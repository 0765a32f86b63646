"""Drawing maps and paths in the paper's axes, honouring the map's y direction.

Cell ``(x, y)`` is drawn as the unit square ``[x, x+1] x [y, y+1]``; points are in the same
units (a cell's centre is ``(x + 0.5, y + 0.5)``). For ``grid.y_up`` maps the y axis grows
upwards (the paper's figures); otherwise it is inverted so row 0 is at the top (Moving AI).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .errors import InvalidQueryError
from .grid import GridMap, cell_centre

__all__ = ["plot_grid", "plot_path", "plot_cells_path", "plot_planner_path", "new_axes", "PLANNER_STYLES", "planner_style"]

#: One colour, marker and label per planner, used by every figure (matplotlib's colour-blind
#: friendly "tab" palette). Keys are the planner names used in the result tables.
PLANNER_STYLES: dict[str, dict[str, str]] = {
    "astar": {"color": "tab:blue", "marker": "o", "label": "A*"},
    "improved": {"color": "tab:red", "marker": "s", "label": "improved A* (paper)"},
    "improved-safe": {"color": "tab:orange", "marker": "D", "label": "improved A* (safe test)"},
    "aco": {"color": "tab:purple", "marker": "^", "label": "ant colony"},
    "dijkstra": {"color": "tab:gray", "marker": "v", "label": "Dijkstra"},
    "theta": {"color": "tab:green", "marker": "P", "label": "Theta*"},
    "lazy-theta": {"color": "tab:olive", "marker": "X", "label": "Lazy Theta*"},
    "taut": {"color": "tab:cyan", "marker": "h", "label": "taut path"},
    "optimum": {"color": "black", "marker": "*", "label": "any-angle optimum"},
    "fastest": {"color": "tab:pink", "marker": "p", "label": "fastest path"},
    "fastest-smoothed": {"color": "tab:brown", "marker": "8", "label": "fastest path, smoothed"},
}


def planner_style(planner: str) -> dict[str, str]:
    """The colour, marker and label of ``planner`` (a key of :data:`PLANNER_STYLES`).

    >>> planner_style("astar")["color"]
    'tab:blue'
    """
    try:
        return dict(PLANNER_STYLES[planner])
    except KeyError:
        raise InvalidQueryError(f"no style for planner {planner!r}; known: {', '.join(PLANNER_STYLES)}") from None


def new_axes(grid: GridMap | None = None, *, size: float = 4.5, ncols: int = 1, nrows: int = 1):
    """A figure with ``nrows x ncols`` square axes; returns ``(fig, axes)``."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, ncols, figsize=(size * ncols, size * nrows), squeeze=False)
    return fig, axes if (nrows * ncols > 1) else axes[0, 0]


def plot_grid(ax, grid: GridMap, *, obstacle_color: str = "0.15", free_color: str = "white", grid_lines: bool = True, ticks: int | None = None):
    """Draw the occupancy grid on ``ax`` (obstacles dark) with the paper's axes."""
    from matplotlib.colors import ListedColormap

    W, H = grid.width, grid.height
    cmap = ListedColormap([free_color, obstacle_color])
    ax.imshow(grid.blocked.astype(np.uint8), cmap=cmap, vmin=0, vmax=1, origin="lower",
              extent=(0, W, 0, H), interpolation="nearest")
    if grid_lines and max(W, H) <= 64:
        ax.set_xticks(np.arange(0, W + 1), minor=True)
        ax.set_yticks(np.arange(0, H + 1), minor=True)
        ax.grid(which="minor", color="0.75", linewidth=0.5)
        ax.tick_params(which="minor", length=0)
    step = ticks if ticks is not None else (2 if max(W, H) <= 24 else max(1, max(W, H) // 8))
    ax.set_xticks(np.arange(0, W + 1, step))
    ax.set_yticks(np.arange(0, H + 1, step))
    ax.set_xlim(0, W)
    if grid.y_up:
        ax.set_ylim(0, H)
    else:
        ax.set_ylim(H, 0)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    return ax


def plot_path(ax, points: Sequence[Sequence[float]], *, label: str | None = None, color: str = "tab:red",
              marker: str | None = "o", linewidth: float = 1.8, markersize: float = 3.5, **kwargs):
    """Draw a polyline through ``points`` given in the paper's units (e.g. cell centres)."""
    pts = np.asarray(points, dtype=float)
    (line,) = ax.plot(pts[:, 0], pts[:, 1], color=color, marker=marker, linewidth=linewidth,
                      markersize=markersize, label=label, **kwargs)
    return line


def plot_cells_path(ax, cells: Sequence[Sequence[int]], **kwargs):
    """Draw a path given as cells, through their centres; start and end marked."""
    pts = [cell_centre(c) for c in cells]
    line = plot_path(ax, pts, **kwargs)
    ax.plot(*pts[0], marker="s", color="tab:green", markersize=8, zorder=5)
    ax.plot(*pts[-1], marker="*", color="tab:blue", markersize=11, zorder=5)
    return line


def plot_planner_path(ax, planner: str, points: Sequence[Sequence[float]], *, label: str | None = None, **kwargs):
    """Draw ``points`` (paper units) in the style of ``planner`` (:data:`PLANNER_STYLES`)."""
    style = planner_style(planner)
    kwargs.setdefault("marker", style["marker"])
    return plot_path(ax, points, label=style["label"] if label is None else label, color=style["color"], **kwargs)
