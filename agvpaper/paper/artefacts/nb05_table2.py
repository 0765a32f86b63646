"""Notebook 05 (Sec. 4.2): Table 2 and Fig. 11, A* against the improved A*, on the canonical map
and on the reconstructed paper maps (:mod:`agvpaper.paper.reconstruct`)."""

from __future__ import annotations

from ..registry import save_figure, save_table
from ...mapio import read_map
from ..locations import maps_dir, results_dir
from ..reconstruct import (
    ALGORITHMS,
    METRICS,
    OBJECTIVE_TABLE,
    PLANS,
    TARGET_TABLES,
    VARIANTS,
    evaluate,
    load_reconstructed_maps,
    map_for_query,
    paper_targets,
    query_cells,
    reconstruct_paper_maps,
    reconstructed_map_path,
)
from ..registry import Artefact, figure_builder

__all__ = [
    "CANONICAL_MAP",
    "QUERIES",
    "environments",
    "plans",
    "table2_frame",
    "claims_frame",
    "fig11_astar_vs_improved",
    "build_maps",
    "segments_frame",
    "canonical_range_frame",
    "safe_test_frame",
]

#: The canonical map, in the orientation that gives the paper's A* row of q2 (first row at the
#: bottom; see ``data/maps/README.md``).
CANONICAL_MAP = "canonical_aco_20x20_bottom"
QUERIES = ("q1", "q2")


def environments() -> list[tuple[str, dict]]:
    """``[(environment, {query: (map stem, GridMap)})]``: the canonical map for both queries,
    and the reconstructed map that serves each query."""
    canon = read_map(maps_dir() / f"{CANONICAL_MAP}.txt", name=CANONICAL_MAP)
    recon = load_reconstructed_maps()
    return [
        ("canonical (first row at the bottom)", {q: (CANONICAL_MAP, canon) for q in QUERIES}),
        ("reconstructed", {q: (map_for_query(q), recon[map_for_query(q)]) for q in QUERIES}),
    ]


def plans():
    """``{(environment, query): (map stem, GridMap, ImprovedResult)}`` with :data:`VARIANTS`."""
    out = {}
    for env, maps in environments():
        for q, (stem, g) in maps.items():
            ev = evaluate(g, (q,))
            out[(env, q)] = (stem, g, ev[q]["result"])
    return out


def table2_frame(save: bool = True):
    """Table 2 (with Table 3's q1 rows) side by side: for every environment, query, algorithm
    and metric the paper's number, ours and ours - paper (CSV ``table2-astar-vs-improved``)."""
    import pandas as pd

    targets = paper_targets(QUERIES)
    cells = query_cells()
    rows = []
    for (env, q), (stem, _g, res) in plans().items():
        s, t = cells[q]
        for a in ALGORITHMS:
            m_ours = res.astar_metrics if a == "astar" else res.metrics
            for m in METRICS:
                ours = getattr(m_ours, m)
                paper = targets[q][a][m]
                rows.append(dict(environment=env, map=stem, query=q,
                                 start=f"({s[0] + 0.5}, {s[1] + 0.5})", goal=f"({t[0] + 0.5}, {t[1] + 0.5})",
                                 algorithm=a, metric=m, paper=paper, paper_table=TARGET_TABLES[q],
                                 ours=float(ours), difference=float(ours) - paper,
                                 variant=VARIANTS[q].describe()))
    df = pd.DataFrame(rows)
    if save:
        save_table(df, "table2-astar-vs-improved", float_format="%.3f")
    return df


def claims_frame(save: bool = True):
    """The Sec. 4.2 text's claims (length and turn reductions, absolute and in %) recomputed
    from our numbers on each environment, beside the paper's (CSV ``table2-claims``)."""
    import pandas as pd

    from ..reported import reported_value

    t2 = table2_frame(save=False)
    rows = []
    for (env, q), grp in t2.groupby(["environment", "query"], sort=False):
        val = {(r.algorithm, r.metric): r.ours for r in grp.itertuples()}
        for what, metric in (("length", "length"), ("turn", "turns")):
            a, i = val[("astar", metric)], val[("improved", metric)]
            red = a - i
            pct = 100.0 * red / a if a else float("nan")
            rows.append(dict(environment=env, query=q, claim=f"{what} reduction",
                             paper=reported_value("text42", q, "improved_vs_astar", f"{what}_reduction"),
                             ours=red,
                             paper_pct=reported_value("text42", q, "improved_vs_astar", f"{what}_reduction_pct"),
                             ours_pct=pct))
    df = pd.DataFrame(rows)
    if save:
        save_table(df, "table2-claims", float_format="%.3f")
    return df


def fig11_astar_vs_improved(save: bool = True):
    """Fig. 11 redrawn: A* path and key-point path for both queries (columns) on the canonical
    and the reconstructed maps (rows), in the paper's axes (x right, y up, 0..20)."""
    import matplotlib.pyplot as plt

    from ...plotting import plot_cells_path, plot_grid

    pl = plans()
    envs = [e for e, _ in environments()]
    fig, axes = plt.subplots(len(envs), len(QUERIES), figsize=(9.6, 10.2), squeeze=False)
    for r, env in enumerate(envs):
        for c, q in enumerate(QUERIES):
            ax = axes[r, c]
            stem, g, res = pl[(env, q)]
            plot_grid(ax, g)
            am, km = res.astar_metrics, res.metrics
            plot_cells_path(ax, res.astar_path, color="tab:blue", marker=".", linewidth=1.2,
                            label=f"A*: {am.nodes} nodes, {am.length:.3f}, {am.turns} turns")
            plot_cells_path(ax, res.key_points, color="tab:red", marker="o", linewidth=1.8,
                            label=f"improved: {km.nodes} nodes, {km.length:.3f}, {km.turns} turns")
            s, t = res.astar_path[0], res.astar_path[-1]
            ax.set_title(f"{env}: {q} ({s[0] + 0.5}, {s[1] + 0.5}) -> ({t[0] + 0.5}, {t[1] + 0.5})\n"
                         f"map {stem}", fontsize=8.5)
            ax.legend(loc="upper right" if q == "q2" else "lower right", fontsize=7, framealpha=0.9)
    fig.suptitle("Fig. 11: A* (blue) and improved A* key points (red); start = green square, "
                 "goal = blue star", fontsize=9.5)
    fig.tight_layout()
    if save:
        save_figure(fig, "fig11-astar-vs-improved")
    return fig


SEGMENTS_TABLE = "reconstruction-segments"


def segments_frame(save: bool = True):
    """Every multiset of integer segment vectors that a key-point path with the paper's node
    count could be made of, for each query (:func:`agvpaper.paper.reconstruct.segment_multisets`,
    monotone vectors; CSV ``reconstruction-segments``). Takes ~10 s, so it is cached with the
    maps and rewritten only by ``reproduce --rerun``."""
    import pandas as pd

    from ..reconstruct import segment_multisets

    targets = paper_targets(QUERIES)
    cells = query_cells()
    rows = []
    for q in QUERIES:
        (sx, sy), (gx, gy) = cells[q]
        n_seg = int(targets[q]["improved"]["nodes"]) - 1
        length = targets[q]["improved"]["length"]
        for vecs, total in segment_multisets((gx - sx, gy - sy), length, n_seg):
            rows.append(dict(query=q, segments=n_seg, paper_length=length,
                             vectors=" ".join(f"({a},{b})" for a, b in vecs), length=total))
    df = pd.DataFrame(rows)
    if save:
        save_table(df, SEGMENTS_TABLE, float_format="%.6f")
    return df


CANONICAL_RANGE_TABLE = "reconstruction-canonical-range"


def canonical_range_frame(save: bool = True):
    """What ANY optimal A* could report on the canonical map: for each query (with its
    :data:`~agvpaper.paper.variants.VARIANTS` move set), the exact least and most turns over all
    shortest paths (:func:`~agvpaper.paper.shortest_paths.turn_range_of_shortest_paths`) and the range of
    the improved A* (paper line of sight and loop) run on every one of them
    (:func:`~agvpaper.paper.shortest_paths.keypoint_range_of_shortest_paths`), beside the paper's numbers
    and whether they are attainable (CSV ``reconstruction-canonical-range``; ~1 s)."""
    import pandas as pd

    from ..shortest_paths import keypoint_range_of_shortest_paths, shortest_paths, turn_range_of_shortest_paths

    canon = read_map(maps_dir() / f"{CANONICAL_MAP}.txt", name=CANONICAL_MAP)
    targets = paper_targets(QUERIES)
    cells = query_cells()
    rows = []
    for q in QUERIES:
        v = VARIANTS[q]
        opts = dict(connectivity=v.connectivity, corner_cutting=v.corner_cutting)
        s, t = cells[q]
        lo, hi, n = turn_range_of_shortest_paths(canon, s, t, **opts)
        first = next(iter(shortest_paths(canon, s, t, **opts)))
        kr = keypoint_range_of_shortest_paths(canon, s, t, line_of_sight=v.line_of_sight, mode=v.mode, **opts)
        ta, ti = targets[q]["astar"], targets[q]["improved"]
        exact = kr[(kr["nodes"] == ti["nodes"]) & (kr["length"].round(3) == ti["length"]) & (kr["turns"] == ti["turns"])]
        rows.append(dict(
            query=q, variant=f"{v.connectivity}-connected" + (", corner cutting" if v.connectivity == 8 and v.corner_cutting else ""),
            shortest_paths=n, astar_nodes=len(first), paper_astar_nodes=ta["nodes"],
            astar_turns_min=lo, astar_turns_max=hi, paper_astar_turns=ta["turns"],
            paper_astar_turns_attainable=bool(lo <= ta["turns"] <= hi),
            paths_with_paper_turns=int(kr.loc[kr["astar_turns"] == ta["turns"], "paths"].sum()),
            improved_nodes_min=int(kr["nodes"].min()), improved_nodes_max=int(kr["nodes"].max()),
            improved_length_min=float(kr["length"].min()), improved_length_max=float(kr["length"].max()),
            improved_turns_min=int(kr["turns"].min()), improved_turns_max=int(kr["turns"].max()),
            paper_improved=f"{int(ti['nodes'])} / {ti['length']:.3f} / {int(ti['turns'])}",
            paper_improved_attainable=bool(int(exact["paths"].sum()) > 0)))
    df = pd.DataFrame(rows)
    if save:
        save_table(df, CANONICAL_RANGE_TABLE, float_format="%.3f")
    return df


def build_maps():
    """Validate and load the committed reconstructed maps (the search is not rerun); return
    their paths and the objective CSV's."""
    load_reconstructed_maps()
    return [reconstructed_map_path(p.stem) for p in PLANS] + [
        results_dir() / f"{OBJECTIVE_TABLE}.csv", results_dir() / f"{SEGMENTS_TABLE}.csv"]


def _rerun_maps():
    reconstruct_paper_maps(PLANS, write=True)
    segments_frame(save=True)


def safe_test_frame(save: bool = True):
    """The improved A* of every (environment, query) under the paper's obstacle test and under
    the safe one: metrics of both, and the key-point segments the paper's test accepts but the
    safe test refuses (they graze an obstacle corner or pass between two diagonally touching
    obstacles)."""
    import pandas as pd

    from ...planning.geometry import line_of_sight
    from ...planning.keypoints import select_key_points
    from ...planning.metrics import path_metrics

    rows = []
    for (env, q), (stem, g, res) in plans().items():
        keys = res.key_points
        unsafe = [(a, c) for a, c in zip(keys, keys[1:]) if not line_of_sight(g, a, c, "safe")]
        safe = path_metrics(select_key_points(g, res.astar_path, line_of_sight="safe", mode="complete"))
        rows.append(dict(environment=env, query=q, map=stem,
                         paper_test=f"{res.metrics.nodes} / {res.metrics.length:.3f} / {res.metrics.turns}",
                         segments_refused_by_safe_test=" ".join(f"{a}->{c}" for a, c in unsafe) or "none",
                         safe_test=f"{safe.nodes} / {safe.length:.3f} / {safe.turns}"))
    df = pd.DataFrame(rows)
    if save:
        save_table(df, "table2-safe-line-of-sight")
    return df


def _build_table():
    table2_frame(save=True)
    claims_frame(save=True)
    canonical_range_frame(save=True)
    safe_test_frame(save=True)
    return [results_dir() / "table2-astar-vs-improved.csv", results_dir() / "table2-claims.csv",
            results_dir() / f"{CANONICAL_RANGE_TABLE}.csv", results_dir() / "table2-safe-line-of-sight.csv"]


ARTEFACTS = [
    Artefact("paper-reconstructed-maps", "map",
             "The reconstructed paper maps (data/maps/paper_reconstructed_*.txt) and their objective terms",
             build_maps, rerun=_rerun_maps),
    Artefact("fig11-astar-vs-improved", "figure",
             "Fig. 11: A* vs improved A* paths, both queries, canonical and reconstructed maps", figure_builder(fig11_astar_vs_improved, "fig11-astar-vs-improved")),
    Artefact("table2-astar-vs-improved", "table",
             "Table 2 side by side (paper, ours, difference) and the Sec. 4.2 percentage claims", _build_table),
]
