"""Benchmark: agvpaper.planning.astar against networkx and python-pathfinding.

Same inputs for every library: the 20x20 canonical map (both orientations) with the paper's
two queries, and every Moving AI map in data/movingai/ with an evenly spaced sample of its
scenarios. 8-connected, no corner cutting, moves of cost 1 and sqrt(2). For each query the
median wall time over a few repeats is taken (the first call, which compiles or warms caches,
is not counted); the table gives per map the median over queries and the median ratio
library / ours. Path lengths are checked against ours (and the .scen optimum where known).

Run (peer libraries live in a separate venv, see benchmarks/README.md):

    /tmp/peers-venv/bin/python benchmarks/bench_astar.py [--csv out.csv]
"""

from __future__ import annotations

import argparse
import sys

import _peers


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", help="also write the per-query rows to this CSV file")
    ap.add_argument("--per-map", type=int, default=10, help="scenarios sampled per large Moving AI map")
    args = ap.parse_args(argv)

    planners = {
        "agvpaper.planning.astar": _peers.ours("euclidean"),
        "agvpaper.planning.astar(octile)": _peers.ours("octile"),
        "networkx.astar_path": _peers.networkx_astar(),
        "pathfinding.AStarFinder": _peers.pathfinding_astar(),
    }
    benches = _peers.paper_maps() + _peers.movingai_maps(per_map=args.per_map)
    rows = _peers.run(benches, planners, reference="agvpaper.planning.astar", progress=lambda m: print(m, file=sys.stderr))
    table, df = _peers.summarize(rows, ours_name="agvpaper.planning.astar")
    import pandas as pd

    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    scen = df[df.optimal.notna() & (df.library == "agvpaper.planning.astar")]
    if len(scen):
        print(f"\nagvpaper.astar vs .scen optimal length: max |diff| = {abs(scen.length - scen.optimal).max():.2e}")
    slower = table[(table.library != "agvpaper.planning.astar") & (table.library.str.startswith("agvpaper") == False)]  # noqa: E712
    bad = slower[slower.ratio_to_ours < 1.0]
    print("\ntarget (faster than networkx and python-pathfinding on every map):", "MET" if bad.empty else "NOT MET")
    if not bad.empty:
        print(bad.to_string(index=False))
    if args.csv:
        df.to_csv(args.csv, index=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
