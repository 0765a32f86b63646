"""Reconstructing the paper's unpublished 20x20 map from the numbers of its Tables 2 and 3.

The paper never published the map of its Figs. 11-12, only what A* and the improved A* gave on
it for two queries: (nodes, length, turns) of each path. This module searches for a map that
gives the same numbers, and bounds what any map can give.

The search
----------
A map is a *layout*: a tuple of axis-aligned obstacle rectangles ``(x, y, w, h)`` of cells on
a 20x20 grid (Sec. 4.1's standardized obstacles). Two rectangles never touch, not even at a
corner, so every 8-connected obstacle region of the map is one filled rectangle and
:func:`agvpaper.planning.obstacles.standardize_obstacles` leaves the map unchanged. The start and goal
cells of both queries are kept free. :func:`search` is simulated annealing with random
restarts over such layouts (moves: shift, grow or shrink one rectangle, add, remove or replace
one), driven by one :class:`numpy.random.Generator` built from the seed, so the same seed
gives the same map. Its energy is :func:`objective`: the sum over queries, over A* and the
improved A*, over nodes, length and turns, of ``|ours - paper|`` (the length rounded to the
paper's three decimals first). It is 0 exactly when every number equals the paper's.

The A* variant is chosen per query (:data:`VARIANTS`): q1's A* path has 30 nodes and length
29.000, i.e. 29 unit moves and no diagonal one over a displacement (14, 15): a 4-connected
shortest path; q2's 19 nodes and 22.142 = 8 + 10 sqrt(2) are an 8-connected path with
diagonal moves, corner cutting allowed as in the canonical MATLAB programs.

The bounds
----------
:func:`segment_multisets` enumerates the ways a key-point path of ``k`` segments between cell
centres can reach a reported length: each segment is an integer vector ``(a, b)`` of length
``sqrt(a^2 + b^2)``, the vectors add up to the query's displacement. :func:`min_length_bound`
is the trivial bound that an ``n``-node grid path is at least ``n - 1`` long.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, Mapping, Sequence

import numpy as np

from ..errors import InvalidQueryError, NoPathError
from ..grid import GridMap
from .variants import VARIANTS, QueryVariant

__all__ = [
    "QueryVariant",
    "VARIANTS",
    "MAP_SIZE",
    "METRICS",
    "ALGORITHMS",
    "TARGET_TABLES",
    "paper_targets",
    "query_cells",
    "layout_grid",
    "layout_ok",
    "evaluate",
    "objective_terms",
    "objective",
    "SearchResult",
    "search",
    "segment_multisets",
    "min_length_bound",
    "key_point_polylines",
    "polyline_distance",
    "bend_seed_layout",
    "targeted_search",
    "staircase_requirements",
    "staircase_competitors",
    "staircase_search",
]

MAP_SIZE = 20
METRICS = ("nodes", "length", "turns")
ALGORITHMS = ("astar", "improved")
#: The penalty of a query with no path (the map cuts the start off the goal).
NO_PATH_PENALTY = 100.0
#: Weight of a length difference (per unit of length) against a node or turn (per unit).
LENGTH_WEIGHT = 10.0
#: Which printed table gives the targets of each query. Table 2's q1 rows are damaged: the
#: improved row is lost from the printed table and its A* row prints 50 nodes for a path of
#: length 29.000, impossible since an n-node grid path is at least n - 1 long
#: (:func:`min_length_bound`); Table 3 prints the same query whole (30 nodes).
TARGET_TABLES = {"q1": "table3", "q2": "table2"}


def query_cells() -> dict[str, tuple[tuple[int, int], tuple[int, int]]]:
    """The paper's queries as cells (read from ``data/paper/queries.csv``)."""
    from .reported import queries

    return queries()


def paper_targets(queries: Iterable[str] = ("q1", "q2")) -> dict[str, dict[str, dict[str, float]]]:
    """The paper's (nodes, length, turns) per query and algorithm, from ``data/paper/reported.csv``.

    Returns ``{query: {"astar": {...}, "improved": {...}}}``; the table used per query is
    :data:`TARGET_TABLES`. For q2 Table 2 is used (Table 3 prints only its A* row).

    Examples
    --------
    >>> t = paper_targets()
    >>> sorted(t), sorted(t["q1"]), sorted(t["q1"]["astar"])
    (['q1', 'q2'], ['astar', 'improved'], ['length', 'nodes', 'turns'])
    """
    from .reported import reported_value

    out: dict[str, dict[str, dict[str, float]]] = {}
    for q in queries:
        if q not in TARGET_TABLES:
            raise InvalidQueryError(f"unknown query {q!r}; the paper has {', '.join(TARGET_TABLES)}")
        table = TARGET_TABLES[q]
        out[q] = {a: {m: reported_value(table, q, a, m) for m in METRICS} for a in ALGORITHMS}
    return out


# ------------------------------------------------------------------------------------------------
# layouts
# ------------------------------------------------------------------------------------------------
Rect = tuple[int, int, int, int]


def _protected_cells(qcells=None) -> list[tuple[int, int]]:
    cells = []
    for s, g in (query_cells() if qcells is None else qcells).values():
        cells += [s, g]
    return cells


def _touches(a: Rect, b: Rect) -> bool:
    """True if the rectangles overlap or touch (sides or corners): gap < 1 cell in x and y."""
    ax, ay, aw, ah = a
    bx, by, bw, bh = b
    return ax <= bx + bw and bx <= ax + aw and ay <= by + bh and by <= ay + ah


def layout_ok(rects: Sequence[Rect], protected: Iterable[Sequence[int]] = (), size: int = MAP_SIZE) -> bool:
    """Whether a layout is admissible: rectangles inside the map, pairwise not touching (not
    even at a corner, so each is its own standardized obstacle), no protected cell covered.

    Examples
    --------
    >>> layout_ok([(0, 0, 2, 2), (3, 0, 1, 1)])
    True
    >>> layout_ok([(0, 0, 2, 2), (2, 2, 1, 1)])    # corners touch
    False
    >>> layout_ok([(0, 0, 2, 2)], protected=[(1, 1)])
    False
    """
    for r in rects:
        x, y, w, h = r
        if w < 1 or h < 1 or x < 0 or y < 0 or x + w > size or y + h > size:
            return False
        for px, py in protected:
            if x <= px < x + w and y <= py < y + h:
                return False
    for i in range(len(rects)):
        for j in range(i + 1, len(rects)):
            if _touches(rects[i], rects[j]):
                return False
    return True


def layout_grid(rects: Sequence[Rect], size: int = MAP_SIZE, name: str | None = None) -> GridMap:
    """The y-up map of a layout.

    >>> print(layout_grid([(1, 0, 2, 1)], size=4).to_text(free="-"))
    ----
    ----
    ----
    -##-
    """
    return GridMap.from_rectangles(size, size, rects, y_up=True, name=name)


# ------------------------------------------------------------------------------------------------
# evaluation and objective
# ------------------------------------------------------------------------------------------------
def evaluate(grid: GridMap, queries: Iterable[str] = ("q1", "q2"),
             variants: Mapping[str, QueryVariant] | None = None, cells=None) -> dict[str, dict]:
    """Run A* and the improved A* on ``grid`` for each query (``cells``: :func:`query_cells`).

    Returns ``{query: {"astar": PathMetrics, "improved": PathMetrics, "result": ImprovedResult}}``
    or ``{query: None}`` for a query with no path.
    """
    from ..planning.keypoints import improved_astar

    variants = VARIANTS if variants is None else variants
    cells = query_cells() if cells is None else cells
    out: dict[str, dict | None] = {}
    for q in queries:
        v = variants[q]
        s, g = cells[q]
        try:
            r = improved_astar(grid, s, g, line_of_sight=v.line_of_sight, mode=v.mode, **v.astar_options())
        except NoPathError:
            out[q] = None
            continue
        out[q] = {"astar": r.astar_metrics, "improved": r.metrics, "result": r}
    return out


def objective_terms(measured: Mapping[str, Mapping | None], targets: Mapping[str, Mapping]) -> dict:
    """The terms of the objective: ``{(query, algorithm, metric): w * |ours - paper|}``,
    ``w`` = 1 for nodes and turns, :data:`LENGTH_WEIGHT` for lengths.

    ``measured`` is what :func:`evaluate` returns (PathMetrics per algorithm, or None for
    no path: every term of that query is then :data:`NO_PATH_PENALTY` / 6). Lengths are
    rounded to the paper's three decimals before the difference, so a term is 0 exactly when
    our number prints as the paper's.

    Examples
    --------
    >>> from agvpaper.planning.metrics import PathMetrics
    >>> tg = {"q": {"astar": {"nodes": 3, "length": 2.0, "turns": 1},
    ...             "improved": {"nodes": 2, "length": 1.414, "turns": 0}}}
    >>> ours = {"q": {"astar": PathMetrics(3, 2.0, 1), "improved": PathMetrics(2, 2 ** 0.5, 0)}}
    >>> sum(objective_terms(ours, tg).values())
    0.0
    """
    terms = {}
    for q, tq in targets.items():
        mq = measured.get(q)
        for a in ALGORITHMS:
            for m in METRICS:
                if mq is None:
                    terms[(q, a, m)] = NO_PATH_PENALTY / 6.0
                    continue
                ours = getattr(mq[a], m)
                paper = float(tq[a][m])
                if m == "length":
                    d = abs(round(float(ours), 3) - paper)
                    d = 0.0 if d < 1e-9 else LENGTH_WEIGHT * d
                else:
                    d = float(abs(int(ours) - paper))
                terms[(q, a, m)] = d
    return terms


def objective(grid: GridMap, queries: Iterable[str] = ("q1", "q2"), targets=None,
              variants: Mapping[str, QueryVariant] | None = None) -> float:
    """Sum of :func:`objective_terms` for ``grid``: 0 exactly when every number matches."""
    queries = tuple(queries)
    targets = paper_targets(queries) if targets is None else targets
    return float(sum(objective_terms(evaluate(grid, queries, variants), targets).values()))


# ------------------------------------------------------------------------------------------------
# the search
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SearchResult:
    """What :func:`search` returns: the best layout found and how it scores."""

    rects: tuple[Rect, ...]
    grid: GridMap
    objective: float
    terms: dict = field(repr=False)
    queries: tuple[str, ...]
    seed: int
    evaluations: int
    restarts: int


def _random_rect(rng, size: int, max_side: int) -> Rect:
    w = int(rng.integers(1, max_side + 1))
    h = int(rng.integers(1, max_side + 1))
    x = int(rng.integers(0, size - w + 1))
    y = int(rng.integers(0, size - h + 1))
    return (x, y, w, h)


def _random_layout(rng, n: int, size: int, max_side: int, protected) -> tuple[Rect, ...]:
    rects: list[Rect] = []
    tries = 0
    while len(rects) < n and tries < 50 * n:
        tries += 1
        r = _random_rect(rng, size, max_side)
        if layout_ok(rects + [r], protected, size):
            rects.append(r)
    return tuple(rects)


def _mutate(rng, rects: tuple[Rect, ...], size: int, max_side: int, n_range, protected):
    rects = list(rects)
    u = rng.random()
    if (u < 0.08 or not rects) and len(rects) < n_range[1]:
        rects.append(_random_rect(rng, size, max_side))
    elif u < 0.16 and len(rects) > n_range[0]:
        rects.pop(int(rng.integers(len(rects))))
    elif u < 0.24 and rects:
        rects[int(rng.integers(len(rects)))] = _random_rect(rng, size, max_side)
    elif rects:
        i = int(rng.integers(len(rects)))
        x, y, w, h = rects[i]
        kind = int(rng.integers(6))
        step = 1 if rng.random() < 0.5 else -1
        if kind == 0:
            x += step
        elif kind == 1:
            y += step
        elif kind == 2:  # move the right edge
            w += step
        elif kind == 3:  # move the top edge
            h += step
        elif kind == 4:  # move the left edge
            x, w = x - step, w + step
        else:  # move the bottom edge
            y, h = y - step, h + step
        if w > max_side or h > max_side:
            return None
        rects[i] = (x, y, w, h)
    cand = tuple(sorted(rects))
    return cand if layout_ok(cand, protected, size) else None


def _search_setup(queries, targets, variants, restarts: int, steps: int, seed):
    """Defaults and checks shared by :func:`search` and :func:`targeted_search`:
    ``(targets, variants, rng, query cells, protected cells)``."""
    targets = paper_targets(queries) if targets is None else targets
    variants = VARIANTS if variants is None else variants
    if restarts < 1 or steps < 0:
        raise InvalidQueryError(f"restarts must be >= 1 and steps >= 0, got {restarts}, {steps}")
    qcells = query_cells()
    return targets, variants, np.random.default_rng(seed), qcells, _protected_cells(qcells)


def _shake(rng, rects: tuple[Rect, ...], mutate) -> tuple[Rect, ...]:
    """``rects`` moved by 1-5 random mutations (a mutation that fails is skipped)."""
    cur = rects
    for _ in range(int(rng.integers(1, 6))):
        cand = mutate(cur)
        cur = cand if cand is not None else cur
    return cur


def _anneal(rng, cur, energy, key, done, mutate, steps: int, t_start: float, t_end: float, best):
    """One simulated-annealing run from ``cur``, shared by :func:`search` and :func:`targeted_search`.

    ``energy(rects)`` decides acceptance (Metropolis rule, geometric temperature schedule from
    ``t_start`` to ``t_end``); ``key(rects)`` ranks layouts for the best one kept; the run stops
    early once ``done(best_key)``. ``best = (best_key, best_rects)`` is updated and returned.
    """
    e = energy(cur)
    if key(cur) < best[0]:
        best = (key(cur), cur)
    for k in range(steps):
        if done(best[0]):
            break
        T = t_start * (t_end / t_start) ** (k / max(steps - 1, 1))
        cand = mutate(cur)
        if cand is None:
            continue
        ec = energy(cand)
        if ec <= e or rng.random() < math.exp(-(ec - e) / T):
            cur, e = cand, ec
            if key(cur) < best[0]:
                best = (key(cur), cur)
    return best


def search(queries: Sequence[str] = ("q1", "q2"), *, seed: int = 0, restarts: int = 20, steps: int = 4000,
           n_rects: tuple[int, int] = (3, 14), max_side: int = 8, t_start: float = 2.0, t_end: float = 0.05,
           polish: int = 10, variants: Mapping[str, QueryVariant] | None = None, targets=None,
           size: int = MAP_SIZE) -> SearchResult:
    """Simulated annealing with random restarts for a layout that reproduces the paper's numbers.

    Parameters
    ----------
    queries : sequence of {"q1", "q2"}
        The queries the map must serve.
    seed : int
        Seeds the one :class:`numpy.random.Generator` of the search: same seed, same map.
    restarts, steps : int
        Number of annealing runs and steps per run. Odd runs start from a fresh random layout,
        even runs from the best layout so far shaken by 1-5 random moves. The search stops
        early when the objective reaches 0.
    n_rects : (int, int)
        Least and most rectangles in a layout.
    max_side : int
        Largest rectangle side (cells).
    t_start, t_end : float
        Geometric temperature schedule of each run (in objective units).
    polish : int
        After the annealing, the ``polish`` best layouts seen are each improved by steepest
        descent over their whole neighbourhood (:func:`_neighbours`: every one-cell shift or
        edge move, every removal, every added 1x1 obstacle).
    variants, targets
        Override :data:`VARIANTS` and :func:`paper_targets`.

    Returns
    -------
    SearchResult

    Examples
    --------
    >>> r = search(("q2",), seed=1, restarts=1, steps=30)
    >>> r == search(("q2",), seed=1, restarts=1, steps=30)
    True
    >>> r.objective >= 0 and layout_ok(r.rects, _protected_cells())
    True
    """
    queries = tuple(queries)
    targets, variants, rng, qcells, protected = _search_setup(queries, targets, variants, restarts, steps, seed)
    cache: dict[tuple, tuple[float, dict]] = {}

    def energy(rects):
        hit = cache.get(rects)
        if hit is None:
            terms = objective_terms(evaluate(layout_grid(rects, size), queries, variants, qcells), targets)
            hit = (float(sum(terms.values())), terms)
            cache[rects] = hit
        return hit

    def mutate(rects):
        return _mutate(rng, rects, size, max_side, n_rects, protected)

    best_e, best_rects = math.inf, None
    runs = 0
    for _ in range(restarts):
        runs += 1
        if best_rects is not None and runs % 2 == 0:
            # every second run starts from the best layout so far, shaken by a few moves
            cur = _shake(rng, best_rects, mutate)
        else:
            n0 = int(rng.integers(n_rects[0], n_rects[1] + 1))
            cur = tuple(sorted(_random_layout(rng, n0, size, max_side, protected)))
        best_e, best_rects = _anneal(rng, cur, lambda r: energy(r)[0], lambda r: energy(r)[0], lambda k: k == 0.0,
                                     mutate, steps, t_start, t_end, (best_e, best_rects))
        if best_e == 0.0:
            break
    best_terms = energy(best_rects)[1]
    # polish: best-improvement descent over the whole neighbourhood of the best layouts
    elite = sorted(((v[0], k) for k, v in cache.items()), key=lambda t: (t[0], t[1]))[:polish]
    for e0, start in elite:
        if best_e == 0.0:
            break
        cur, e = start, e0
        while e > 0.0:
            nbrs = _neighbours(cur, size, max_side, n_rects, protected)
            scored = [(energy(n)[0], n) for n in nbrs]
            if not scored:
                break
            en, nb = min(scored, key=lambda t: (t[0], t[1]))
            if en >= e:
                break
            cur, e = nb, en
        if e < best_e:
            best_rects, best_e, best_terms = cur, e, energy(cur)[1]
    grid = layout_grid(best_rects, size)
    return SearchResult(tuple(best_rects), grid, best_e, best_terms, queries, int(seed), len(cache), runs)


def _neighbours(rects: tuple[Rect, ...], size: int, max_side: int, n_range, protected) -> list[tuple[Rect, ...]]:
    """Every admissible layout one move away: shift or move one edge of a rectangle by one cell,
    remove a rectangle, or add a 1x1 obstacle anywhere."""
    out = set()
    rl = list(rects)
    for i, (x, y, w, h) in enumerate(rl):
        for step in (1, -1):
            for r in ((x + step, y, w, h), (x, y + step, w, h), (x, y, w + step, h), (x, y, w, h + step),
                      (x - step, y, w + step, h), (x, y - step, w, h + step)):
                if r[2] > max_side or r[3] > max_side:
                    continue
                out.add(tuple(sorted(rl[:i] + [r] + rl[i + 1:])))
        if len(rl) > n_range[0]:
            out.add(tuple(sorted(rl[:i] + rl[i + 1:])))
    if len(rl) < n_range[1]:
        for yy in range(size):
            for xx in range(size):
                out.add(tuple(sorted(rl + [(xx, yy, 1, 1)])))
    return sorted(c for c in out if layout_ok(c, protected, size))


# ------------------------------------------------------------------------------------------------
# the targeted search: steer the annealing towards one exact key-point polyline
# ------------------------------------------------------------------------------------------------
def key_point_polylines(query: str, targets=None) -> list[tuple[tuple[int, int], ...]]:
    """Every key-point polyline (cells, start to goal) with the paper's improved-A* node count,
    turn count and length (to 3 decimals) for ``query``: the orderings of the monotone
    segment multisets of :func:`segment_multisets` in which no two consecutive segments are
    parallel (the paper's turns are its nodes - 2, so every interior key point is a turn).
    Sorted.

    Examples
    --------
    >>> P = key_point_polylines("q1")
    >>> len(P) > 0 and all(len(p) == 5 and p[0] == (4, 4) and p[-1] == (18, 19) for p in P)
    True
    """
    import itertools

    (sx, sy), (gx, gy) = query_cells()[query]
    tg = (paper_targets((query,)) if targets is None else targets)[query]["improved"]
    n_seg = int(tg["nodes"]) - 1
    if int(tg["turns"]) != n_seg - 1:
        raise InvalidQueryError(f"{query}: key_point_polylines assumes turns = nodes - 2")
    out = set()
    for vecs, _ in segment_multisets((gx - sx, gy - sy), tg["length"], n_seg):
        for perm in set(itertools.permutations(vecs)):
            if any(a[0] * b[1] - a[1] * b[0] == 0 for a, b in zip(perm[:-1], perm[1:])):
                continue
            pts = [(sx, sy)]
            for a, b in perm:
                pts.append((pts[-1][0] + a, pts[-1][1] + b))
            out.add(tuple(pts))
    return sorted(out)


def _cheb(a, b) -> int:
    return max(abs(a[0] - b[0]), abs(a[1] - b[1]))


def polyline_distance(measured: Mapping[str, Mapping | None], polylines: Mapping[str, Sequence]) -> float:
    """How far the improved-A* results are from the wanted key-point polylines: for each query,
    the Chebyshev distance from every wanted interior key point to the nearest of ours and
    from each of ours to the nearest wanted one, plus 1 for every wanted key point that the A*
    path misses. 0 when our key points are exactly the polyline's.

    Examples
    --------
    >>> from agvpaper import GridMap, improved_astar
    >>> g = GridMap.empty(3, 3)
    >>> ev = {"q": {"result": improved_astar(g, (0, 0), (2, 2))}}
    >>> polyline_distance(ev, {"q": [(0, 0), (2, 2)]}), polyline_distance(ev, {"q": [(0, 0), (2, 1), (2, 2)]})
    (0.0, 2.0)
    """
    total = 0.0
    for q, T in polylines.items():
        r = measured.get(q)
        if r is None:
            total += NO_PATH_PENALTY
            continue
        K = r["result"].key_points
        on_path = set(r["result"].astar_path)
        for t in T[1:-1]:
            total += min(_cheb(t, k) for k in K) + (0 if tuple(t) in on_path else 1)
        for k in K[1:-1]:
            total += min(_cheb(t, k) for t in T)
    return float(total)


def bend_seed_layout(polylines: Iterable[Sequence], protected: Iterable[Sequence[int]] = (),
                     size: int = MAP_SIZE) -> tuple[Rect, ...]:
    """A 1x1 obstacle on the inner side of every bend of the polylines, next to the key point:
    the obstacle that stops the Fig. 7 loop there (the segment from the previous key point to
    any later cell would cut through it). Obstacles that would break :func:`layout_ok` (or
    cover a polyline point) are left out.

    >>> bend_seed_layout([[(0, 0), (4, 0), (4, 4)]])
    ((3, 1, 1, 1),)
    """
    polylines = [list(map(tuple, T)) for T in polylines]
    keep = list(protected) + [p for T in polylines for p in T]
    rects: list[Rect] = []
    for T in polylines:
        for a, k, b in zip(T[:-2], T[1:-1], T[2:]):
            u = (k[0] - a[0], k[1] - a[1])
            v = (b[0] - k[0], b[1] - k[1])
            nu, nv = math.hypot(*u), math.hypot(*v)
            w = (v[0] / nv - u[0] / nu, v[1] / nv - u[1] / nu)
            off = tuple(0 if abs(c) < 1e-9 else (1 if c > 0 else -1) for c in w)
            r = (k[0] + off[0], k[1] + off[1], 1, 1)
            if layout_ok(rects + [r], keep, size):
                rects.append(r)
    return tuple(sorted(rects))


def targeted_search(polylines: Mapping[str, Sequence], *, seed: int = 0, restarts: int = 3, steps: int = 3000,
                    weight: float = 0.2, t_start: float = 1.0, t_end: float = 0.02, n_rects: tuple[int, int] = (3, 14),
                    max_side: int = 8, variants: Mapping[str, QueryVariant] | None = None, targets=None,
                    size: int = MAP_SIZE) -> SearchResult:
    """Simulated annealing steered towards chosen exact key-point polylines.

    The energy is :func:`objective` + ``weight`` * :func:`polyline_distance`; the search stops
    as soon as the objective alone is 0 (any exact map will do, on the wanted polyline or
    not). Every run starts from :func:`bend_seed_layout` of the polylines (runs after the first
    shake it by 1-5 random moves), so the map is built around the polyline's inflections.

    Parameters
    ----------
    polylines : {query: sequence of cells}
        The wanted key points per query (e.g. one of :func:`key_point_polylines`); the keys
        are the queries the map must serve.
    seed, restarts, steps, t_start, t_end, n_rects, max_side, variants, targets
        As for :func:`search`.
    weight : float
        Weight of the polyline distance against the objective.

    Returns
    -------
    SearchResult
        The layout with the least objective (then the least polyline distance) seen.

    Examples
    --------
    >>> P = key_point_polylines("q2")[0]
    >>> r = targeted_search({"q2": P}, seed=0, restarts=1, steps=20)
    >>> r == targeted_search({"q2": P}, seed=0, restarts=1, steps=20)
    True
    """
    queries = tuple(polylines)
    targets, variants, rng, qcells, protected = _search_setup(queries, targets, variants, restarts, steps, seed)
    cache: dict = {}

    def energy(rects):
        hit = cache.get(rects)
        if hit is None:
            ev = evaluate(layout_grid(rects, size), queries, variants, qcells)
            terms = objective_terms(ev, targets)
            obj = float(sum(terms.values()))
            dist = polyline_distance(ev, polylines)
            hit = (obj + weight * dist, obj, dist, terms)
            cache[rects] = hit
        return hit

    def mutate(rects):
        return _mutate(rng, rects, size, max_side, n_rects, protected)

    base = bend_seed_layout(polylines.values(), protected, size)
    best = ((math.inf, math.inf), base)
    runs = 0
    for run in range(restarts):
        runs += 1
        cur = _shake(rng, base, mutate) if run > 0 else base
        best = _anneal(rng, cur, lambda r: energy(r)[0], lambda r: energy(r)[1:3], lambda k: k[0] == 0.0,
                       mutate, steps, t_start, t_end, best)
        if best[0][0] == 0.0:
            break
    best_rects = best[1]
    _, obj, _, terms = energy(best_rects)
    return SearchResult(tuple(best_rects), layout_grid(best_rects, size), obj, terms, queries, int(seed), len(cache), runs)


# ------------------------------------------------------------------------------------------------
# the constructive search: a 4-connected staircase steered by obstacles next to it
# ------------------------------------------------------------------------------------------------
def _staircase_moves(a: int, b: int):
    """Every E/N move string with ``a`` E and ``b`` N moves (lexicographic order of E positions)."""
    import itertools

    for pos in itertools.combinations(range(a + b), a):
        s = ["N"] * (a + b)
        for i in pos:
            s[i] = "E"
        yield "".join(s)


def _diagonal_crossed(a, c) -> list[tuple[int, int]]:
    """The cells whose diagonals the segment between the centres of ``a`` and ``c`` strictly
    crosses: the cells an obstacle in which makes the paper's test (Eqs. 12-15) refuse it."""
    from ..planning.geometry import _hits_paper

    X0, Y0, X1, Y1 = 2 * a[0] + 1, 2 * a[1] + 1, 2 * c[0] + 1, 2 * c[1] + 1
    return [(ox, oy) for oy in range(min(a[1], c[1]), max(a[1], c[1]) + 1)
            for ox in range(min(a[0], c[0]), max(a[0], c[0]) + 1) if _hits_paper(X0, Y0, X1, Y1, 2 * ox, 2 * oy)]


def _cells_to_layout(cells, forbidden, protected, size: int):
    """Cover ``cells`` by non-touching rectangles: bounding boxes of groups of touching cells,
    merged until no two touch. None if a box covers a ``forbidden`` cell or breaks a layout rule."""
    rects = sorted({(x, y, 1, 1) for x, y in cells})
    merged = True
    while merged:
        merged = False
        for i in range(len(rects)):
            for j in range(i + 1, len(rects)):
                if _touches(rects[i], rects[j]):
                    (ax, ay, aw, ah), (bx, by, bw, bh) = rects[i], rects[j]
                    x0, y0 = min(ax, bx), min(ay, by)
                    rects[i] = (x0, y0, max(ax + aw, bx + bw) - x0, max(ay + ah, by + bh) - y0)
                    del rects[j]
                    merged = True
                    break
            if merged:
                break
    for x, y, w, h in rects:
        if any(x <= fx < x + w and y <= fy < y + h for fx, fy in forbidden):
            return None
    rects = tuple(sorted(rects))
    return rects if layout_ok(rects, protected, size) else None


def staircase_requirements(path: Sequence, key_points: Sequence, line_of_sight: str = "paper"):
    """What the Fig. 7 loop (``mode="paper"``) needs of a map to turn the monotone 4-connected
    ``path`` into exactly ``key_points``.

    From anchor ``P(j)`` the loop walks along the path: a point collinear with the anchor and
    the last point kept is deleted untested; any other point must be visible from the anchor;
    the point after ``P(j+1)`` must not be collinear and must be hidden (else ``P(j+1)`` would
    be deleted).

    Returns
    -------
    (forbidden, blockers) or None
        ``forbidden``: the path cells and every cell whose diagonal a segment that must stay
        clear strictly crosses (no obstacle may cover them); ``blockers``: for each segment that
        must be refused, the cells an obstacle in which refuses it (not forbidden ones). None
        if a requirement cannot be met (a point collinear where it must be hidden, or a segment
        that only free cells could block).

    Examples
    --------
    From (0, 0) the loop deletes (0, 1) (collinear) and must refuse (0, 0) -> (1, 2): only an
    obstacle in (1, 1) does, the path cells being free:

    >>> forbidden, blockers = staircase_requirements([(0, 0), (0, 1), (0, 2), (1, 2), (2, 2)],
    ...                                              [(0, 0), (0, 2), (2, 2)])
    >>> sorted(forbidden), blockers
    ([(0, 0), (0, 1), (0, 2), (1, 2), (2, 2)], [[(1, 1)]])
    >>> staircase_requirements([(0, 0), (1, 0), (1, 1), (2, 1), (2, 2)], [(0, 0), (1, 1), (2, 2)]) is None
    True
    """
    if line_of_sight != "paper":
        raise InvalidQueryError("staircase_requirements models the paper's line-of-sight test only")
    path = [tuple(c) for c in path]
    try:
        kidx = [path.index(tuple(p)) for p in key_points]
    except ValueError:
        return None
    forbidden, blockers = set(path), []
    for j in range(len(kidx) - 1):
        a = path[kidx[j]]
        for m in range(kidx[j] + 2, kidx[j + 1] + 1):
            b, c = path[m - 1], path[m]
            if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) != 0:
                forbidden.update(_diagonal_crossed(a, c))
        if j + 1 < len(kidx) - 1:
            b, c = path[kidx[j + 1]], path[kidx[j + 1] + 1]
            if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) == 0:
                return None
            blockers.append((a, c))
    cands = []
    for a, c in blockers:
        cc = [x for x in _diagonal_crossed(a, c) if x not in forbidden]
        if not cc:
            return None
        cands.append(cc)
    return forbidden, cands


def staircase_competitors(path: Sequence, goal) -> tuple[list, list]:
    """The cells that compete with a monotone 4-connected ``path`` for the parent of one of its
    cells in a 4-connected Euclidean A*: the W or S neighbour of a path cell that is not its
    predecessor and lies in the start's quadrant. ``(strict, tie)``: a competitor nearer the
    goal than the predecessor (smaller H, so expanded first: it must be blocked or cut off
    from the start), and one at the same distance (the tie-break decides).

    Examples
    --------
    >>> staircase_competitors([(0, 0), (1, 0), (1, 1)], (1, 1))
    ([], [(0, 1)])
    """
    s, gx, gy = path[0], goal[0], goal[1]
    strict, tie = [], []
    for k in range(1, len(path)):
        (x, y), p = path[k], path[k - 1]
        hp = math.hypot(gx - p[0], gy - p[1])
        for c in ((x - 1, y), (x, y - 1)):
            if c == tuple(p) or c[0] < s[0] or c[1] < s[1]:
                continue
            hc = math.hypot(gx - c[0], gy - c[1])
            if hc < hp - 1e-12:
                strict.append(c)
            elif abs(hc - hp) <= 1e-12:
                tie.append(c)
    return strict, tie


def staircase_search(query: str = "q1", *, max_layouts: int = 200_000, variants=None, targets=None,
                     size: int = MAP_SIZE) -> SearchResult:
    """A constructive search for a map on which a 4-connected A* and the improved A* give the
    paper's numbers exactly.

    For every exact key-point polyline (:func:`key_point_polylines`, sorted) and every
    monotone staircase through its vertices with the paper's A* turn count (in lexicographic
    order of its moves), the obstacles are derived, not searched: the cells that refuse the
    segments the Fig. 7 loop must refuse (:func:`staircase_requirements`), and the competitors
    that would give a staircase cell another parent (:func:`staircase_competitors`; strict
    ones always, each subset of the tie ones), grouped into non-touching rectangles. The
    first layout that :func:`evaluate` scores 0 is returned. Deterministic, no randomness.

    Parameters
    ----------
    query : str
        A query whose :data:`VARIANTS` entry is 4-connected with line of sight ``"paper"``
        and loop ``"paper"``.
    max_layouts : int
        Stop after evaluating this many layouts.

    Returns
    -------
    SearchResult
        ``seed`` 0, ``restarts`` the number of staircases tried, ``evaluations`` the number
        of layouts evaluated. If none is exact, the layout with the least objective.

    Raises
    ------
    InvalidQueryError
        If the query's variant is not the one modelled.
    """
    import itertools

    variants = VARIANTS if variants is None else variants
    v = variants[query]
    if v.connectivity != 4 or v.line_of_sight != "paper" or v.mode != "paper":
        raise InvalidQueryError(f"staircase_search models 4-connected A* with the paper's key points, not {v.describe()}")
    targets = paper_targets((query,)) if targets is None else targets
    (sx, sy), goal = query_cells()[query]
    protected = _protected_cells()
    want_turns = int(targets[query]["astar"]["turns"])
    best_e, best_rects, tried, evals = math.inf, (), 0, 0
    seen = set()
    for poly in key_point_polylines(query, targets):
        vecs = [(b[0] - a[0], b[1] - a[1]) for a, b in zip(poly[:-1], poly[1:])]
        for parts in itertools.product(*(list(_staircase_moves(a, b)) for a, b in vecs)):
            moves = "".join(parts)
            if sum(moves[i] != moves[i - 1] for i in range(1, len(moves))) != want_turns:
                continue
            path = [(sx, sy)]
            for mv in moves:
                x, y = path[-1]
                path.append((x + 1, y) if mv == "E" else (x, y + 1))
            req = staircase_requirements(path, poly)
            if req is None:
                continue
            forbidden, cands = req
            strict, tie = staircase_competitors(path, goal)
            if any(c in forbidden for c in strict):
                continue
            tried += 1
            free_ties = [c for c in tie if c not in forbidden]
            for choice in itertools.product(*cands):
                for r in range(len(free_ties) + 1):
                    for sub in itertools.combinations(free_ties, r):
                        rects = _cells_to_layout(list(choice) + strict + list(sub), forbidden, protected, size)
                        if rects is None or rects in seen:
                            continue
                        seen.add(rects)
                        evals += 1
                        e = objective(layout_grid(rects, size), (query,), targets, variants)
                        if e < best_e:
                            best_e, best_rects = e, rects
                        if best_e == 0.0 or evals >= max_layouts:
                            grid = layout_grid(best_rects, size)
                            terms = objective_terms(evaluate(grid, (query,), variants), targets)
                            return SearchResult(best_rects, grid, best_e, terms, (query,), 0, evals, tried)
    grid = layout_grid(best_rects, size)
    terms = objective_terms(evaluate(grid, (query,), variants), targets)
    return SearchResult(best_rects, grid, best_e, terms, (query,), 0, evals, tried)


# ------------------------------------------------------------------------------------------------
# bounds
# ------------------------------------------------------------------------------------------------


def min_length_bound(nodes: int) -> int:
    """Least length of a grid path with ``nodes`` cells: every move is 1 or sqrt(2) long.

    >>> min_length_bound(50) > 29.000     # Table 2's 50 nodes cannot go with 29.000
    True
    """
    if nodes < 1:
        raise InvalidQueryError(f"a path has at least one node, got {nodes}")
    return nodes - 1


def segment_multisets(displacement: Sequence[int], length: float, n_segments: int, *, tol: float = 0.0005,
                      monotone: bool = True, radius: int = 20) -> list[tuple[tuple[tuple[int, int], ...], float]]:
    """All multisets of ``n_segments`` integer vectors that add up to ``displacement`` and whose
    Euclidean lengths add up to ``length`` within ``tol`` (the rounding of a 3-decimal number).

    A key-point path between cell centres is such a sum; an empty answer proves that no
    key-point path with that many segments has that length. ``monotone=True`` keeps only
    vectors pointing the way of the displacement in x and in y (the key points of a monotone
    A* path); otherwise components run over ``-radius..radius``.

    Returns a sorted list of ``(vectors, total_length)``, vectors sorted.

    Examples
    --------
    >>> segment_multisets((3, 4), 5.0, 1)
    [(((3, 4),), 5.0)]
    >>> segment_multisets((3, 4), 7.0, 2)
    [(((0, 4), (3, 0)), 7.0)]
    >>> segment_multisets((3, 4), 6.0, 2)
    []
    """
    dx, dy = (int(v) for v in displacement)
    if n_segments < 1:
        raise InvalidQueryError(f"n_segments must be >= 1, got {n_segments}")
    if monotone:
        sx = 1 if dx >= 0 else -1
        sy = 1 if dy >= 0 else -1
        vecs = [(a * sx, b * sy) for a in range(abs(dx) + 1) for b in range(abs(dy) + 1) if (a, b) != (0, 0)]
    else:
        vecs = [(a, b) for a in range(-radius, radius + 1) for b in range(-radius, radius + 1) if (a, b) != (0, 0)]
    vecs.sort()
    norms = [math.hypot(a, b) for a, b in vecs]
    hi = length + tol + 1e-12
    out = set()

    def rec(start, k, px, py, ln, chosen):
        # prune: what is left cannot be shorter than the straight remainder
        if ln + math.hypot(dx - px, dy - py) > hi:
            return
        if k == n_segments:
            if (px, py) == (dx, dy) and abs(ln - length) <= tol + 1e-12:
                out.add((tuple(chosen), round(ln, 9)))
            return
        for i in range(start, len(vecs)):
            a, b = vecs[i]
            chosen.append((a, b))
            rec(i, k + 1, px + a, py + b, ln + norms[i], chosen)
            chosen.pop()

    rec(0, 0, 0, 0, 0.0, [])
    return sorted(out)


# ------------------------------------------------------------------------------------------------
# the committed reconstruction: maps in data/maps, objective terms in data/results
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ReconstructionPlan:
    """One map to reconstruct: its file stem, the queries it must serve and the search budget.

    With ``polylines`` (``((query, key-point cells), ...)``) the map is found by
    :func:`targeted_search` steered towards those exact key-point polylines (``weight``);
    with ``method="staircase"`` by the deterministic :func:`staircase_search` (one query;
    ``seed``, ``restarts`` and ``steps`` unused); otherwise by the plain :func:`search`.
    """

    stem: str
    queries: tuple[str, ...]
    seed: int
    restarts: int
    steps: int
    polylines: tuple = ()
    weight: float = 0.2
    method: str = "search"

    def run(self) -> SearchResult:
        if self.method == "staircase":
            return staircase_search(self.queries[0])
        if self.polylines:
            return targeted_search(dict(self.polylines), seed=self.seed, restarts=self.restarts, steps=self.steps,
                                   weight=self.weight)
        return search(self.queries, seed=self.seed, restarts=self.restarts, steps=self.steps)

    def describe(self) -> str:
        if self.method == "staircase":
            return ("agvpaper.paper.reconstruct.staircase_search (constructive, deterministic: for each exact key-point "
                    "polyline and each monotone staircase through it with the paper's A* turn count, the obstacles "
                    "that make the Fig. 7 loop keep exactly those key points and that steer the 4-connected A* "
                    "onto the staircase, as non-touching rectangles)")
        if self.polylines:
            return ("agvpaper.paper.reconstruct.targeted_search (simulated annealing over non-touching obstacle rectangles, "
                    "seeded with an obstacle inside every bend of, and steered towards, the exact key-point polyline "
                    + "; ".join(f"{q}: " + "-".join(f"({x},{y})" for x, y in pl) for q, pl in self.polylines)
                    + f", weight {self.weight})")
        return "agvpaper.paper.reconstruct.search (simulated annealing over non-touching obstacle rectangles)"


#: The polyline the q2 map is steered towards: one of :func:`key_point_polylines` ("q2"),
#: the one nearest (Chebyshev, point by point) to the key points of the plain search's best map.
Q2_POLYLINE = ((12, 1), (11, 3), (11, 5), (8, 10), (7, 12), (6, 12), (4, 14), (0, 17))

#: The maps written by :func:`reconstruct_paper_maps`: one per query (no single layout serving
#: both was found).
PLANS: tuple[ReconstructionPlan, ...] = (
    ReconstructionPlan("paper_reconstructed_q1", ("q1",), seed=0, restarts=0, steps=0, method="staircase"),
    ReconstructionPlan("paper_reconstructed_q2", ("q2",), seed=0, restarts=3, steps=3000,
                       polylines=(("q2", Q2_POLYLINE),)),
)
#: The CSV (in ``data/results/``) of the final objective terms of the committed maps.
OBJECTIVE_TABLE = "reconstruction-objective"


def reconstructed_map_path(stem: str):
    from .locations import maps_dir

    return maps_dir() / f"{stem}.txt"


def terms_frame(stem: str, grid: GridMap, queries: Sequence[str], variants=None):
    """One row per (query, algorithm, metric): paper, ours, |difference| term, for ``grid``."""
    import pandas as pd

    variants = VARIANTS if variants is None else variants
    targets = paper_targets(queries)
    ev = evaluate(grid, queries, variants)
    terms = objective_terms(ev, targets)
    rows = []
    for q in queries:
        for a in ALGORITHMS:
            for m in METRICS:
                ours = None if ev[q] is None else getattr(ev[q][a], m)
                rows.append(dict(map=stem, query=q, algorithm=a, metric=m, paper_table=TARGET_TABLES[q],
                                 paper=targets[q][a][m], ours=ours, term=terms[(q, a, m)],
                                 variant=variants[q].describe()))
    return pd.DataFrame(rows)


def reconstruct_paper_maps(plans: Sequence[ReconstructionPlan] = PLANS, *, write: bool = True):
    """Run every plan (:meth:`ReconstructionPlan.run`), write each map to
    ``data/maps/<stem>.txt`` (seed, budget and runtime in its header) and the objective terms
    to ``data/results/reconstruction-objective.csv``; return ``[(plan, SearchResult, seconds)]``.

    This is the slow step (about a minute); ``python -m agvpaper reproduce --rerun`` calls it.
    """
    import time

    import pandas as pd

    from .registry import save_table
    from ..mapio import write_map

    results, frames = [], []
    for p in plans:
        t0 = time.perf_counter()
        r = p.run()
        secs = time.perf_counter() - t0
        results.append((p, r, secs))
        if write:
            comments = [
                f"Reconstruction of the paper's unpublished 20x20 map (Figs. 11-12) for {', '.join(p.queries)},",
                f"found by {p.describe()}",
                (f"with no seed (deterministic): final objective {r.objective:.3f}" if p.method == "staircase"
                 else f"with seed={p.seed}, restarts={p.restarts}, steps={p.steps}: final objective {r.objective:.3f}"),
                (f"after {r.evaluations} layouts from {r.restarts} staircase(s), {secs:.1f} s. Variants: "
                 if p.method == "staircase" else f"after {r.evaluations} distinct layouts in {r.restarts} run(s), {secs:.1f} s. Variants: ")
                + "; ".join(f"{q}: {VARIANTS[q].describe()}" for q in p.queries) + ".",
                "Rectangles (x, y, w, h): " + " ".join(f"({x},{y},{w},{h})" for x, y, w, h in r.rects),
            ]
            write_map(r.grid, reconstructed_map_path(p.stem), comments=comments)
        fr = terms_frame(p.stem, r.grid, p.queries)
        # a deterministic (staircase) plan has no seed or budget: leave those cells empty
        fr["seed"], fr["restarts"], fr["steps"] = (None, None, None) if p.method == "staircase" else (p.seed, p.restarts, p.steps)
        fr["evaluations"], fr["runs"], fr["runtime_s"] = r.evaluations, r.restarts, round(secs, 1)
        fr["method"] = "staircase_search" if p.method == "staircase" else ("targeted_search" if p.polylines else "search")
        frames.append(fr)
    if write:
        save_table(pd.concat(frames, ignore_index=True), OBJECTIVE_TABLE)
    return results


def load_reconstructed_maps(plans: Sequence[ReconstructionPlan] = PLANS) -> dict[str, GridMap]:
    """The committed reconstructed maps, ``{stem: GridMap}``, validated: 20x20, query cells free,
    every obstacle region a filled rectangle."""
    from ..errors import MapFormatError
    from ..mapio import read_map
    from ..planning.obstacles import standardize_obstacles

    cells = query_cells()
    out = {}
    for p in plans:
        g = read_map(reconstructed_map_path(p.stem), name=p.stem)
        if g.shape != (MAP_SIZE, MAP_SIZE):
            raise MapFormatError(f"{p.stem}: expected a {MAP_SIZE}x{MAP_SIZE} map, got {g.width}x{g.height}")
        for s, t in cells.values():
            for c in (s, t):
                if g.is_blocked(c):
                    raise MapFormatError(f"{p.stem}: query cell {c} is an obstacle")
        if standardize_obstacles(g) != g:
            raise MapFormatError(f"{p.stem}: an obstacle region is not a filled rectangle")
        out[p.stem] = g
    return out


def map_for_query(query: str, plans: Sequence[ReconstructionPlan] = PLANS) -> str:
    """The stem of the reconstructed map that serves ``query``."""
    for p in plans:
        if query in p.queries:
            return p.stem
    raise InvalidQueryError(f"no reconstructed map serves query {query!r}")
