"""Reconstructing the paper's 20x20 map (not available to us as data) from the numbers of its Tables 2 and 3.

Our copy of the paper has no images, so the map of its Figs. 11-12 is not available to us: we
have only what A* and the improved A* gave on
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

Modules: :mod:`.objective` (targets, layouts, the objective), :mod:`.annealing` (the two
annealing searches), :mod:`.staircase` (the constructive q1 search), :mod:`.bounds` (what any
map can give), :mod:`.maps` (the committed maps and their files). Every name is importable from
this package.
"""

from __future__ import annotations

from ..variants import VARIANTS, QueryVariant
from .objective import ALGORITHMS, LENGTH_WEIGHT, MAP_SIZE, METRICS, NO_PATH_PENALTY, TARGET_TABLES, evaluate, layout_grid, layout_ok, objective, objective_terms, paper_targets, query_cells, Rect
from .annealing import bend_seed_layout, key_point_polylines, polyline_distance, search, SearchResult, targeted_search
from .staircase import staircase_competitors, staircase_requirements, staircase_search
from .bounds import min_length_bound, segment_multisets
from .maps import OBJECTIVE_TABLE, PLANS, Q2_POLYLINE, load_reconstructed_maps, map_for_query, reconstruct_paper_maps, reconstructed_map_path, ReconstructionPlan, terms_frame

__all__ = ["QueryVariant", "VARIANTS", 'MAP_SIZE', 'METRICS', 'ALGORITHMS', 'NO_PATH_PENALTY', 'LENGTH_WEIGHT', 'TARGET_TABLES', 'query_cells', 'paper_targets', 'Rect', 'layout_ok', 'layout_grid', 'evaluate', 'objective_terms', 'objective', 'SearchResult', 'search', 'key_point_polylines', 'polyline_distance', 'bend_seed_layout', 'targeted_search', 'staircase_requirements', 'staircase_competitors', 'staircase_search', 'min_length_bound', 'segment_multisets', 'ReconstructionPlan', 'Q2_POLYLINE', 'PLANS', 'OBJECTIVE_TABLE', 'reconstructed_map_path', 'terms_frame', 'reconstruct_paper_maps', 'load_reconstructed_maps', 'map_for_query']
