"""Benchmark: agvpaper.planning.astar and improved_astar against networkx, python-pathfinding,
pyastar2d, tcod and scipy's csgraph Dijkstra.

Inputs: the 20x20 maps with the paper's two queries, a seeded random 512x512 map with 20 %
obstacles and 10 seeded random connected queries, and every Moving AI map in data/movingai/
with an evenly spaced sample of its scenarios. All planners: 8-connected, moves 1 and sqrt(2),
no corner cutting, except pyastar2d (it always cuts corners, and its paths are not optimal)
and "tcod.SimpleGraph(cuts corners)", shown for contrast. Lengths are compared with scipy's
Dijkstra (exact). improved_astar is timed for the whole call (A* plus key-point selection);
its length column is that of the A* grid path it starts from.

Run (peer libraries live in a separate venv, see benchmarks/README.md):

    /tmp/peers-venv/bin/python benchmarks/bench_peers.py [--csv out.csv]
"""

from __future__ import annotations

import argparse
import sys

import _peers


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", help="also write the per-query rows to this CSV file")
    ap.add_argument("--per-map", type=int, default=10, help="scenarios sampled per large Moving AI map")
    ap.add_argument("--skip-slow", action="store_true", help="leave out networkx and python-pathfinding")
    args = ap.parse_args(argv)

    planners = {
        "agvpaper.planning.astar": _peers.ours("euclidean"),
        "agvpaper.planning.astar(octile)": _peers.ours("octile"),
        "agvpaper.improved_astar": _peers.ours_improved(),
        "scipy.csgraph.dijkstra": _peers.scipy_dijkstra(),
        "tcod.Pathfinder(no-cut)": _peers.tcod_no_corner_cutting(),
        "tcod.SimpleGraph(cuts corners)": _peers.tcod_simple_graph(),
        "pyastar2d(cuts corners)": _peers.pyastar2d_astar(),
    }
    if not args.skip_slow:
        planners["networkx.astar_path"] = _peers.networkx_astar()
        planners["pathfinding.AStarFinder"] = _peers.pathfinding_astar()
    benches = _peers.paper_maps() + [_peers.random_map(512, 0.2, seed=0)] + _peers.movingai_maps(per_map=args.per_map)
    rows = _peers.run(benches, planners, reference="scipy.csgraph.dijkstra", progress=lambda m: print(m, file=sys.stderr))
    table, df = _peers.summarize(rows, ours_name="agvpaper.planning.astar")
    import pandas as pd

    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    # targets: faster than networkx and python-pathfinding, within 3x of tcod's no-corner-cutting Pathfinder
    print()
    for name, cond, what in (
        ("networkx.astar_path", lambda r: r > 1.0, "ours faster than"),
        ("pathfinding.AStarFinder", lambda r: r > 1.0, "ours faster than"),
        ("tcod.Pathfinder(no-cut)", lambda r: r >= 1.0 / 3.0, "ours within 3x of"),
    ):
        sub = table[table.library == name]
        if sub.empty:
            continue
        ok = sub.ratio_to_ours.map(cond)
        print(f"{what} {name}: {int(ok.sum())}/{len(sub)} maps"
              + ("" if ok.all() else "  (not on: " + ", ".join(sub[~ok]["map"]) + ")"))
    if args.csv:
        df.to_csv(args.csv, index=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
