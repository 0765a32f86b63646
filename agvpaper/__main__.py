"""Command line: ``python -m agvpaper reproduce`` and ``python -m agvpaper plan``.

Errors on bad input print one line (``agvpaper: error: ...``) and exit with status 2.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .errors import AgvPaperError


def _cmd_reproduce(args) -> int:
    from .paper.locations import project_root
    from .paper.registry import all_artefacts, get_artefact

    if args.list:
        for art in all_artefacts():
            print(f"{art.name:40s} {art.kind:7s} {art.description}{'  [--rerun available]' if art.rerun else ''}")
        return 0
    arts = [get_artefact(n) for n in args.only] if args.only else all_artefacts()
    root = project_root()
    for art in arts:
        t0 = time.perf_counter()
        if args.rerun and art.rerun is not None:
            art.rerun()
        out = art.build()
        paths = out if isinstance(out, (list, tuple)) else [out]
        rel = ", ".join(str(Path(p).resolve().relative_to(root)) if Path(p).resolve().is_relative_to(root) else str(p) for p in paths)
        print(f"[{art.kind}] {art.name}: {rel} ({time.perf_counter() - t0:.1f} s)", flush=True)
    return 0


def _cmd_plan(args) -> int:
    from .planning.astar import astar
    from .mapio import read_map, read_movingai_map
    from .planning.metrics import path_metrics

    path = Path(args.map)
    grid = read_movingai_map(path) if path.suffix == ".map" else read_map(path)
    opts = dict(connectivity=args.connectivity, corner_cutting=args.corner_cutting, heuristic=args.heuristic)
    start, goal = tuple(args.start), tuple(args.goal)
    res = astar(grid, start, goal, **opts)
    print(f"A* path     : {path_metrics(res.path)}  expanded={res.expanded}")
    print("cells       : " + " ".join(f"({x},{y})" for x, y in res.path))
    if args.improved:
        from .planning.keypoints import select_key_points
        from .planning.rotation import turn_instructions

        keys = select_key_points(grid, res.path, line_of_sight=args.line_of_sight, mode=args.mode)
        centres = [(x + 0.5, y + 0.5) for x, y in keys]
        print(f"key points  : {path_metrics(keys)}  (line of sight {args.line_of_sight!r}, loop {args.mode!r})")
        print("centres     : " + " ".join(f"({px:g},{py:g})" for px, py in centres))
        for t in turn_instructions(centres, y_up=grid.y_up):
            print(f"turn at ({t.point[0]:g},{t.point[1]:g}): {t.angle_deg:.1f} deg {t.direction}")
    return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m agvpaper", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("reproduce", help="regenerate figures/ and data/results/ (one line per artefact)")
    r.add_argument("--only", action="append", metavar="NAME", help="regenerate only this artefact (repeatable)")
    r.add_argument("--list", action="store_true", help="list the artefacts and exit")
    r.add_argument("--rerun", action="store_true", help="also recompute cached searches and sweeps (slow)")
    r.set_defaults(func=_cmd_reproduce)
    q = sub.add_parser("plan", help="plan one path on a map file (.txt project map or Moving AI .map)")
    q.add_argument("map")
    q.add_argument("--start", nargs=2, type=int, required=True, metavar=("X", "Y"))
    q.add_argument("--goal", nargs=2, type=int, required=True, metavar=("X", "Y"))
    q.add_argument("--connectivity", type=int, default=8, choices=(4, 8))
    q.add_argument("--corner-cutting", action="store_true")
    q.add_argument("--heuristic", default="euclidean", choices=("euclidean", "octile", "manhattan", "zero"))
    q.add_argument("--improved", action="store_true", help="also run key-point selection (improved A*) and print the turns")
    q.add_argument("--line-of-sight", default="safe", choices=("safe", "paper"),
                   help="obstacle test of key-point selection: 'safe' (default) or the paper's diagonal test")
    q.add_argument("--mode", default="complete", choices=("complete", "paper"),
                   help="key-point loop: 'complete' (default) or the paper's Fig. 7 loop as printed")
    q.set_defaults(func=_cmd_plan)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except AgvPaperError as exc:
        print(f"agvpaper: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"agvpaper: error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("agvpaper: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
