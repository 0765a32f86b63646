"""The committed reconstruction: the plans behind ``data/maps/paper_reconstructed_*.txt``, the
files themselves and their objective terms in ``data/results/``."""

from __future__ import annotations

from dataclasses import dataclass
import time
from typing import Sequence

from ...errors import InvalidQueryError, MapFormatError
from ...grid import GridMap
from ...mapio import read_map, write_map
from ...planning.obstacles import standardize_obstacles
from ..locations import maps_dir
from ..registry import save_table
from ..variants import VARIANTS
from .annealing import search, SearchResult, targeted_search
from .objective import ALGORITHMS, MAP_SIZE, METRICS, TARGET_TABLES, evaluate, objective_terms, paper_targets, query_cells
from .staircase import staircase_search

__all__ = ['ReconstructionPlan', 'Q2_POLYLINE', 'PLANS', 'OBJECTIVE_TABLE', 'reconstructed_map_path', 'terms_frame', 'reconstruct_paper_maps', 'load_reconstructed_maps', 'map_for_query']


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

    import pandas as pd


    results, frames = [], []
    for p in plans:
        t0 = time.perf_counter()
        r = p.run()
        secs = time.perf_counter() - t0
        results.append((p, r, secs))
        if write:
            comments = [
                f"Reconstruction of the paper's 20x20 map (Figs. 11-12; not available to us as data) for {', '.join(p.queries)},",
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
