"""Tests of agvpaper.reconstruct: the search, its objective, the committed maps and the bounds."""

from __future__ import annotations

import math

import pandas as pd
import pytest
from hypothesis import given, strategies as st

from agvpaper import GridMap, read_map
from agvpaper.metrics import PathMetrics
from agvpaper.obstacles import standardize_obstacles
from agvpaper.paths import results_dir
from agvpaper.reconstruct import (
    ALGORITHMS,
    METRICS,
    OBJECTIVE_TABLE,
    PLANS,
    VARIANTS,
    evaluate,
    layout_grid,
    layout_ok,
    load_reconstructed_maps,
    min_length_bound,
    objective_terms,
    paper_targets,
    query_cells,
    reconstructed_map_path,
    search,
    segment_multisets,
)
from agvpaper.reported import reported_value


def test_search_is_deterministic_for_a_seed():
    a = search(("q2",), seed=7, restarts=2, steps=40, polish=1)
    b = search(("q2",), seed=7, restarts=2, steps=40, polish=1)
    assert a.rects == b.rects and a.objective == b.objective and a.grid == b.grid
    assert layout_ok(a.rects, [c for sg in query_cells().values() for c in sg])


def test_search_result_objective_is_its_terms_sum():
    r = search(("q1",), seed=3, restarts=1, steps=30, polish=0)
    assert r.objective == pytest.approx(sum(r.terms.values()))
    # recomputing the objective from the map gives the same terms
    assert objective_terms(evaluate(r.grid, ("q1",)), paper_targets(("q1",))) == r.terms


def _targets_as_metrics(targets):
    return {q: {a: PathMetrics(int(t[a]["nodes"]), t[a]["length"], int(t[a]["turns"])) for a in ALGORITHMS}
            for q, t in targets.items()}


def test_objective_is_zero_exactly_at_the_targets():
    tg = paper_targets()
    ours = _targets_as_metrics(tg)
    assert sum(objective_terms(ours, tg).values()) == 0.0
    # a length that prints as the paper's 3 decimals (here + 0.0004) still scores 0
    ours_q2 = dict(ours["q2"])
    ours_q2["improved"] = PathMetrics(8, tg["q2"]["improved"]["length"] + 0.0004, 6)
    assert sum(objective_terms({**ours, "q2": ours_q2}, tg).values()) == 0.0


@given(st.sampled_from(["q1", "q2"]), st.sampled_from(ALGORITHMS), st.sampled_from(METRICS),
       st.sampled_from([-2, -1, 1, 3]))
def test_objective_is_positive_when_any_metric_differs(q, a, m, delta):
    tg = paper_targets()
    ours = _targets_as_metrics(tg)
    pm = ours[q][a]
    changed = {"nodes": pm.nodes, "length": pm.length, "turns": pm.turns}
    changed[m] = changed[m] + (delta * 0.001 if m == "length" else delta)
    ours[q] = {**ours[q], a: PathMetrics(**changed)}
    terms = objective_terms(ours, tg)
    assert terms[(q, a, m)] > 0
    assert sum(v for k, v in terms.items() if k != (q, a, m)) == 0.0


def test_no_path_is_penalised():
    tg = paper_targets(("q2",))
    assert sum(objective_terms({"q2": None}, tg).values()) > 0


def test_targets_come_from_the_reported_file():
    tg = paper_targets()
    assert tg["q1"]["improved"]["length"] == reported_value("table3", "q1", "improved", "length")
    assert tg["q2"]["astar"]["turns"] == reported_value("table2", "q2", "astar", "turns")
    assert tg["q1"]["astar"]["nodes"] == reported_value("table3", "q1", "astar", "nodes")


def test_table2_q1_node_count_is_impossible():
    # Table 2 prints 50 nodes with length 29.000: 49 moves of length >= 1 each.
    n = reported_value("table2", "q1", "astar", "nodes")
    assert min_length_bound(int(n)) > reported_value("table2", "q1", "astar", "length")


def test_layout_rules():
    assert layout_ok([(0, 0, 2, 2), (3, 3, 1, 1)])
    assert not layout_ok([(0, 0, 2, 2), (2, 0, 1, 1)])  # sides touch
    assert not layout_ok([(19, 0, 2, 1)])  # off the map
    g = layout_grid([(0, 0, 2, 2), (5, 5, 3, 1)])
    assert g.blocked.sum() == 7 and standardize_obstacles(g) == g


# --- segment enumeration: cases worked by hand --------------------------------------------------
def test_segment_multisets_by_hand():
    # (3, 4) in one segment: only itself, length 5.
    assert segment_multisets((3, 4), 5.0, 1) == [(((3, 4),), 5.0)]
    # (2, 2) in two monotone segments of total 4: (0,2)+(2,0) only ((1,1)+(1,1) is 2.828).
    assert segment_multisets((2, 2), 4.0, 2) == [(((0, 2), (2, 0)), 4.0)]
    # 2*sqrt(2) = 2.828427: (1,1)+(1,1)
    assert segment_multisets((2, 2), 2.828, 2) == [(((1, 1), (1, 1)), round(2 * math.sqrt(2), 9))]
    # below the straight-line distance nothing exists
    assert segment_multisets((2, 2), 2.8, 2) == []


def test_segment_multisets_add_up():
    for vecs, ln in segment_multisets((14, 15), 25.447, 4):
        assert tuple(map(sum, zip(*vecs))) == (14, 15)
        assert abs(sum(math.hypot(*v) for v in vecs) - 25.447) <= 0.0005
        assert abs(ln - 25.447) <= 0.0005


# --- the committed maps and the cached objective CSV ---------------------------------------------
def test_committed_maps_read_back_and_are_standardized():
    maps = load_reconstructed_maps()
    assert set(maps) == {p.stem for p in PLANS}
    for stem, g in maps.items():
        again = read_map(reconstructed_map_path(stem))
        assert again == g and g.shape == (20, 20)
        assert standardize_obstacles(g) == g


def test_committed_maps_give_the_cached_metrics():
    df = pd.read_csv(results_dir() / f"{OBJECTIVE_TABLE}.csv")
    maps = load_reconstructed_maps()
    assert len(df) == sum(6 * len(p.queries) for p in PLANS)
    for p in PLANS:
        ev = evaluate(maps[p.stem], p.queries)
        for r in df[df["map"] == p.stem].itertuples():
            ours = getattr(ev[r.query][r.algorithm], r.metric)
            assert ours == pytest.approx(r.ours, abs=1e-6)
            assert r.paper == paper_targets((r.query,))[r.query][r.algorithm][r.metric]
