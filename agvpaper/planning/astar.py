"""A* on an occupancy grid, as in Sec. 2 of the paper (Figs. 1-3, Eqs. 1-3).

The search is the paper's: ``F(n) = G(n) + H(n)`` with the Euclidean ``H`` of Eq. 2, an *open
table* ordered by ``F`` and a *close table* of expanded nodes; a child already in the open
table keeps the smaller ``F`` (Fig. 3, step 3) and a child already in the close table that is
reached more cheaply is restored to the open table (Fig. 3, step 2). The open table is a
binary heap rather than a list re-sorted after every insertion (the paper's Step 5): the
order in which nodes leave it is the same, the cost per node is ``O(log n)`` instead of
``O(n log n)``.

Moves cost 1 (straight) and ``sqrt(2)`` (diagonal) in grid units, so the path length is the
sum of the Euclidean distances between consecutive cell centres.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _astar_kernel as _k
from ..errors import InvalidQueryError, NoPathError
from ..grid import Cell, GridMap

__all__ = ["astar", "PlanResult", "SearchEvent", "DIRECTIONS", "HEURISTICS", "TIE_BREAKS"]

#: The children directions (dx, dy) in the order they are generated (y up): E, N, W, S, NE, NW, SW, SE.
DIRECTIONS: tuple[tuple[int, int], ...] = ((1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1))

HEURISTICS = {"euclidean": _k.H_EUCLIDEAN, "octile": _k.H_OCTILE, "manhattan": _k.H_MANHATTAN, "zero": _k.H_ZERO}
TIE_BREAKS = {"fifo": _k.T_FIFO, "lifo": _k.T_LIFO, "min-h": _k.T_MIN_H}
_EVENT_NAMES = {_k.EV_CLOSE: "close", _k.EV_OPEN: "open", _k.EV_UPDATE: "update", _k.EV_REOPEN: "reopen"}


@dataclass(frozen=True)
class SearchEvent:
    """One change of the open or close table, in the order it happened.

    ``kind`` is ``"open"`` (a new child enters the open table, Fig. 3 step 4), ``"update"``
    (a child already open gets a smaller F, step 3), ``"reopen"`` (a closed child reached more
    cheaply returns to the open table, step 2) or ``"close"`` (the open node of least F moves to
    the close table, Fig. 2 step 2).
    """

    kind: str
    cell: Cell
    parent: Cell | None
    g: float
    f: float


@dataclass(frozen=True)
class PlanResult:
    """What :func:`astar` returns.

    Attributes
    ----------
    path : list of (x, y)
        Cells from start to goal, both included.
    length : float
        Path length in grid units (sum of 1 and sqrt(2) moves).
    expanded : int
        Nodes moved to the close table (the goal included).
    pushes : int
        Entries pushed onto the open table's heap (the start included).
    reopened : int
        Closed nodes restored to the open table (0 with a consistent heuristic).
    events : list of SearchEvent or None
        The open/close table history, when ``trace=True``.
    """

    path: list[Cell]
    length: float
    expanded: int
    pushes: int
    reopened: int = 0
    events: list[SearchEvent] | None = field(default=None, repr=False)

    def tables(self, step: int) -> tuple[list[tuple[Cell, float, float]], list[Cell]]:
        """The open and close tables after the ``step``-th node was closed (1-based).

        Returns ``(open_rows, closed)``: open rows ``(cell, G, F)`` sorted as the open table
        is (by F, then by the tie-break's order), and the closed cells in closing order.
        Needs ``trace=True``.
        """
        if self.events is None:
            raise ValueError("this result has no trace; call astar(..., trace=True)")
        open_: dict[Cell, tuple[float, float, int]] = {}
        closed: list[Cell] = []
        n_close = 0
        order = 0
        for ev in self.events:
            if ev.kind == "close":
                if n_close == step:
                    break
                n_close += 1
                open_.pop(ev.cell, None)
                closed.append(ev.cell)
            else:
                if ev.kind == "reopen" and ev.cell in closed:
                    closed.remove(ev.cell)
                open_[ev.cell] = (ev.g, ev.f, order)
                order += 1
        rows = sorted(open_.items(), key=lambda kv: (round(kv[1][1], 9), kv[1][2]))
        return [(c, g, f) for c, (g, f, _) in rows], closed


def _check_directions(connectivity: int, directions) -> tuple[np.ndarray, np.ndarray]:
    allowed = DIRECTIONS if connectivity == 8 else DIRECTIONS[:4]
    if directions is None:
        order = allowed
    else:
        try:
            order = tuple((int(dx), int(dy)) for dx, dy in directions)
        except (TypeError, ValueError):
            raise InvalidQueryError(f"directions must be a sequence of (dx, dy) integer moves, got {directions!r}") from None
        if sorted(order) != sorted(allowed):
            raise InvalidQueryError(
                f"directions must list each of the {len(allowed)} moves of {connectivity}-connectivity exactly once, "
                f"got {list(order)}"
            )
    return (np.array([d[0] for d in order], dtype=np.int64), np.array([d[1] for d in order], dtype=np.int64))


def _check_options(connectivity, heuristic, tie_break) -> tuple[int, int, int]:
    if isinstance(connectivity, bool) or connectivity not in (4, 8):
        raise InvalidQueryError(f"connectivity must be 4 or 8, got {connectivity!r}")
    if heuristic not in HEURISTICS:
        raise InvalidQueryError(f"unknown heuristic {heuristic!r}; choose one of {', '.join(HEURISTICS)}")
    if tie_break not in TIE_BREAKS:
        raise InvalidQueryError(f"unknown tie_break {tie_break!r}; choose one of {', '.join(TIE_BREAKS)}")
    return int(connectivity), HEURISTICS[heuristic], TIE_BREAKS[tie_break]


def astar(
    grid: GridMap,
    start,
    goal,
    *,
    connectivity: int = 8,
    corner_cutting: bool = False,
    heuristic: str = "euclidean",
    tie_break: str = "fifo",
    directions=None,
    trace: bool = False,
) -> PlanResult:
    """Shortest grid path from ``start`` to ``goal`` by A* (the paper's Sec. 2).

    Parameters
    ----------
    grid : GridMap
        The occupancy grid.
    start, goal : (x, y)
        Integer cells (column x, row y). The paper's point ``(4.5, 4.5)`` is cell ``(4, 4)``;
        see :func:`agvpaper.grid.cell_of_point`.
    connectivity : {8, 4}
        8: the eight children of Fig. 1; 4: straight moves only.
    corner_cutting : bool, default False
        Whether a diagonal move may pass the corner of an obstacle, i.e. be taken when one of
        the two cells it sweeps past is blocked. The paper does not say. The default, False, is
        what an AGV engineer wants: a vehicle of non-zero width that cuts a corner touches the
        obstacle, and it is also the Moving AI benchmark convention. ``True`` allows a diagonal
        whenever both end cells are free, as the canonical MATLAB programs do.
    heuristic : {"euclidean", "octile", "manhattan", "zero"}
        H of Eq. 2 ("euclidean", the paper's), the exact obstacle-free 8-connected distance
        ("octile"), ``|dx| + |dy|`` ("manhattan": admissible only with ``connectivity=4``), or
        0 (Dijkstra's algorithm). All but "manhattan" with 8-connectivity return optimal paths.
    tie_break : {"fifo", "lifo", "min-h"}
        Order among open nodes of equal F (to 1e-9): first inserted first ("fifo", the default,
        as networkx), last inserted first ("lifo"), or smaller H first, then first inserted
        ("min-h"). Children are inserted in the order of :data:`DIRECTIONS`. Among several
        equal-length paths this decides which one comes out, and so the number of turns. A
        child's parent changes only when the new cost is smaller by more than 1e-9, so the first
        parent found wins ties.
    directions : sequence of (dx, dy), optional
        The order in which the children are generated (Fig. 1); a permutation of
        :data:`DIRECTIONS` (of its first four, straight moves, with ``connectivity=4``). The
        default is :data:`DIRECTIONS`. Like ``tie_break`` it only changes which of several
        equally short paths is returned.
    trace : bool
        Record every change of the open and close tables in ``result.events``.

    Returns
    -------
    PlanResult
        ``path`` (cells, start and goal included), ``length``, ``expanded``, ``pushes``,
        ``reopened`` and, with ``trace``, ``events``.

    Raises
    ------
    InvalidQueryError
        If ``grid`` is not a GridMap, start or goal is not an integer cell, is off the map or
        on an obstacle, or an option is unknown.
    NoPathError
        If the goal cannot be reached from the start.

    Examples
    --------
    >>> from agvpaper import GridMap, astar
    >>> g = GridMap([[0, 0, 0],
    ...              [0, 1, 0],
    ...              [0, 0, 0]])
    >>> r = astar(g, (0, 0), (2, 2))
    >>> r.path
    [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2)]
    >>> r.length
    4.0
    >>> round(astar(g, (0, 0), (2, 2), corner_cutting=True).length, 6)
    3.414214

    References
    ----------
    .. [1] P. E. Hart, N. J. Nilsson, B. Raphael, "A Formal Basis for the Heuristic
       Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968.
    .. [2] Y. Zhang et al., "Development of Path Planning Approach Using Improved A-star
       Algorithm in AGV System", Sec. 2.
    """
    if not isinstance(grid, GridMap):
        raise InvalidQueryError(f"grid must be a GridMap, got {type(grid).__name__}")
    conn, hcode, tcode = _check_options(connectivity, heuristic, tie_break)
    ddx, ddy = _check_directions(conn, directions)
    s = grid.check_free_cell(start, "start")
    t = grid.check_free_cell(goal, "goal")
    n = grid.width * grid.height
    cap = (10 * n + 16) if trace else 0
    found, parent, g, expanded, pushes, reopened, ek, en, ep, eg, ef, nev = _k.search(
        grid.blocked, s, t, ddx, ddy, bool(corner_cutting), hcode, tcode, cap
    )
    if not found:
        reach = int(np.isfinite(g).sum())
        raise NoPathError(
            f"no path from start {s} to goal {t}: the goal is not reachable "
            f"({reach} cells reachable from the start, {conn}-connected, "
            f"corner_cutting={bool(corner_cutting)})"
        )
    W = grid.width
    goal_id = t[1] * W + t[0]
    ids = [goal_id]
    while parent[ids[-1]] >= 0:
        ids.append(int(parent[ids[-1]]))
    ids.reverse()
    path = [(int(i % W), int(i // W)) for i in ids]
    events = None
    if trace:
        events = [
            SearchEvent(
                _EVENT_NAMES[int(ek[i])],
                (int(en[i] % W), int(en[i] // W)),
                None if ep[i] < 0 else (int(ep[i] % W), int(ep[i] // W)),
                float(eg[i]),
                float(ef[i]),
            )
            for i in range(nev)
        ]
    return PlanResult(path, float(g[goal_id]), int(expanded), int(pushes), int(reopened), events)
