"""Notebook 07 (Sec. 4.3): Fig. 13 from the paper's formulas, the measured scaling behind it,
and Table 4 (calculation times) side by side with ours.

Everything here reads the cached CSVs of :mod:`agvpaper.paper.sweep` (``complexity_sweep.csv``,
``table4_timings.csv``); ``python -m agvpaper reproduce --rerun`` recomputes them.
"""

from __future__ import annotations

import numpy as np

from ..complexity import PAPER_NC, fit_loglog_slope, t_ant, t_astar, t_heap_astar, t_improved_astar
from ..registry import save_figure, save_table
from ..locations import results_dir
from ..registry import Artefact, figure_builder
from ..sweep import load_sweep, load_table4_timings, rerun_sweep, rerun_table4_timings

__all__ = [
    "ALGORITHM_LABELS",
    "FIT_MIN_SIZE",
    "model_frame",
    "slopes_frame",
    "load_slopes",
    "table4_frame",
    "fig13_complexity_models",
    "fig13_complexity_measured",
]

ALGORITHM_LABELS = {
    "astar": "A* (binary heap, Euclidean H)",
    "dijkstra": "A* with H = 0 (all nodes)",
    "improved": "improved A* (A* + key points)",
    "aco": "ant colony (50 ants, 100 it.)",
}
_COLORS = {"astar": "tab:blue", "dijkstra": "tab:purple", "improved": "tab:green", "aco": "tab:red"}
#: Slopes are fitted on maps of at least this side length (smaller maps are dominated by
#: fixed per-call overheads).
FIT_MIN_SIZE = 64
#: The map size of the paper's experiments (20x20 nodes), where the relative curves are 1.
PAPER_N = 400


def model_frame(n=None):
    """The paper's models (Eqs. 22-24) and the binary-heap bound at the nodes counts ``n``."""
    import pandas as pd

    n = np.unique(np.r_[np.linspace(1, 1000, 1000), [PAPER_N]]) if n is None else np.asarray(n, dtype=float)
    return pd.DataFrame(
        {
            "n": n,
            "eq22_astar": t_astar(n),
            "eq22_improved_astar": t_improved_astar(n),
            "eq24_ant_colony": t_ant(n, PAPER_NC),
            "heap_astar_8nlog2n": t_heap_astar(n),
        }
    )


def slopes_frame(sweep=None):
    """Fitted log-log slopes of the measured sweep, per algorithm and obstacle density.

    Columns: algorithm, density, quantity (``wall_ms``, ``expanded``, ``pushes``), the map
    sizes used (sides ``>= FIT_MIN_SIZE``; for the ant colony every size on which at least
    half of the runs reached the goal), the fitted slope, and the local slope of the
    paper's model for that algorithm over the same range of ``n`` (Eq. 22 for the A* rows,
    Eq. 24 for the ant colony) for comparison.
    """
    import pandas as pd

    df = load_sweep() if sweep is None else sweep
    rows = []
    for (alg, dens), sub in df.groupby(["algorithm", "density"], sort=True):
        if alg == "aco":
            # only maps where most runs reached the goal: on larger ones the ants die in dead
            # ends early and the run time measures how soon, not the algorithm's growth
            sub = sub[(sub.found >= 0.5) & np.isfinite(sub.wall_ms)]
        else:
            sub = sub[(sub["size"] >= FIT_MIN_SIZE) & np.isfinite(sub.wall_ms)]
        if sub["n"].nunique() < 2:
            continue
        n = sub["n"].to_numpy(float)
        model = t_ant(n) if alg == "aco" else t_astar(n)
        model_slope, _ = fit_loglog_slope(n, model)
        for qty in ("wall_ms", "expanded", "pushes"):
            y = sub[qty].to_numpy(float)
            if np.any(y <= 0):
                continue
            s, _ = fit_loglog_slope(n, y)
            rows.append(dict(algorithm=alg, density=dens, quantity=qty, size_min=int(sub["size"].min()),
                             size_max=int(sub["size"].max()), slope=round(s, 3), paper_model_slope=round(model_slope, 3)))
    return pd.DataFrame(rows)


def load_slopes():
    """The committed slopes, ``data/results/complexity_slopes.csv`` (what :func:`slopes_frame`
    gave on the committed sweep; ``reproduce --only complexity_slopes`` rewrites it)."""
    import pandas as pd

    path = results_dir() / "complexity_slopes.csv"
    if not path.exists():
        _build_slopes()
    return pd.read_csv(path)


def table4_frame(timings=None):
    """Table 4 side by side: paper's MATLAB seconds and ours, with the ACO / improved ratios.

    One row per map and query; a reconstructed map (``paper_reconstructed_*``) only for the
    query it was reconstructed for (:func:`agvpaper.paper.artefacts.nb06_aco.map_queries`). The
    paper's seconds and its "shortened about 93 % / 97 %" come from ``data/paper/reported.csv``;
    ours are the medians in ``table4_timings.csv``.
    """
    import pandas as pd

    from ..reported import reported_value
    from .nb06_aco import map_queries

    t = load_table4_timings() if timings is None else timings
    rows = []
    for (mname, q), sub in t.groupby(["map", "query"], sort=False):
        if q not in map_queries(mname):
            continue
        by = sub.set_index("algorithm")
        p_aco = reported_value("table4", q, "aco", "seconds")
        p_imp = reported_value("table4", q, "improved", "seconds")
        o_aco = float(by.loc["aco", "wall_ms"]) / 1e3 if "aco" in by.index else np.nan
        o_imp = float(by.loc["improved", "wall_ms"]) / 1e3
        rows.append(
            dict(map=mname, query=q,
                 paper_aco_s=p_aco, paper_improved_s=p_imp, paper_ratio=round(p_aco / p_imp, 1),
                 ours_aco_s=o_aco, ours_improved_s=o_imp,
                 ours_ratio=round(o_aco / o_imp, 0) if np.isfinite(o_aco) else np.nan,
                 paper_time_reduction_pct_printed=reported_value("text44", q, "improved_vs_aco", "time_reduction_pct"),
                 paper_time_reduction_pct_recomputed=round(100 * (1 - p_imp / p_aco), 1),
                 ours_time_reduction_pct=round(100 * (1 - o_imp / o_aco), 3) if np.isfinite(o_aco) else np.nan,
                 aco_found_share=float(by.loc["aco", "found"]) if "aco" in by.index else np.nan)
        )
    return pd.DataFrame(rows)


# --- figures --------------------------------------------------------------------------------


def fig13_complexity_models(save: bool = True):
    """Fig. 13 redrawn from Eqs. 22-24 (Nc = 100): (a) linear axes as the paper, (b) log-log.

    x is the number of map nodes n, y the operation count T(n). Panel (b) adds the textbook
    binary-heap bound 8 n log2 n and marks n = 400, the paper's 20x20 map.
    """
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    m = model_frame()
    ax1.plot(m.n, m.eq24_ant_colony, color=_COLORS["aco"], label="ant colony, Eq. 24: $N_c(n^{5/2}+n^{3/2})/2$")
    ax1.plot(m.n, m.eq22_improved_astar, color=_COLORS["improved"], label="improved A*: $8n^2\\log_2 n + n - 2$")
    ax1.set_xlim(0, 1000)
    ax1.set_ylim(0, None)
    ax1.set_xlabel("number of map nodes n")
    ax1.set_ylabel("T(n)  (statement executions)")
    ax1.set_title("(a) Fig. 13 from the formulas (linear axes)", fontsize=9)
    ax1.legend(fontsize=7, loc="upper left")
    ax1.grid(alpha=0.3)

    n = np.geomspace(4, 1e6, 400)
    ml = model_frame(n)
    ax2.loglog(ml.n, ml.eq24_ant_colony, color=_COLORS["aco"], label="ant colony, Eq. 24")
    ax2.loglog(ml.n, ml.eq22_improved_astar, color=_COLORS["improved"], label="(improved) A*, Eq. 22")
    ax2.loglog(ml.n, ml.heap_astar_8nlog2n, color="0.4", ls="--", label="binary-heap A*: $8n\\log_2 n$")
    ax2.axvline(PAPER_N, color="0.6", lw=0.8, ls=":")
    ax2.text(PAPER_N * 1.15, 1e2, "n = 400\n(20x20 map)", fontsize=7, color="0.4")
    ax2.set_xlabel("number of map nodes n")
    ax2.set_ylabel("T(n)")
    ax2.set_title("(b) the same models, log-log, with the heap bound", fontsize=9)
    ax2.legend(fontsize=7, loc="upper left")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    if save:
        save_figure(fig, "fig13-complexity-models")
    return fig


def fig13_complexity_measured(save: bool = True, sweep=None):
    """The measured scaling on the axes of Fig. 13 (x = map nodes n), log-log.

    (a) Work counts of A* (Euclidean H) and of A* with H = 0 (which expands every node, the
    case Eq. 22 assumes): expanded nodes and heap pushes against n, at each obstacle density,
    with the lines n and 8 n log2 n and Eq. 22.
    (b) Wall time relative to the 20x20 map (n = 400) for every algorithm at density 0.2,
    beside the paper's models normalised the same way.
    """
    import matplotlib.pyplot as plt

    df = load_sweep() if sweep is None else sweep
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.6))
    markers = {0.0: "o", 0.1: "s", 0.2: "^", 0.3: "D"}
    for alg in ("astar", "dijkstra"):
        sub = df[df.algorithm == alg]
        for dens, d in sub.groupby("density"):
            ax1.loglog(d.n, d.pushes, marker=markers.get(dens, "o"), ms=3.5, lw=0.8, color=_COLORS[alg], alpha=0.85,
                       label=f"{ALGORITHM_LABELS[alg]}: pushes" if dens == 0.2 else None)
        for dens, dy in ((0.2, 2.2 if alg == "dijkstra" else 0.5), (0.0, 1.0)):
            fit = sub[(sub["size"] >= FIT_MIN_SIZE) & (sub.density == dens)]
            if alg == "dijkstra" and dens == 0.0 or fit["n"].nunique() < 2:
                continue
            s, _ = fit_loglog_slope(fit.n, fit.pushes)
            last = fit[fit.n == fit.n.max()]
            what = "empty map" if dens == 0.0 else f"density {dens:g}"
            ax1.text(float(last.n.iloc[0]) * 1.25, float(last.pushes.iloc[0]) * dy, f"slope {s:.2f} ({what})",
                     fontsize=6.5, color=_COLORS[alg], va="center")
    n = np.geomspace(df.n.min(), df.n.max(), 100)
    ax1.loglog(n, t_heap_astar(n), color="0.4", ls="--", lw=1, label="$8n\\log_2 n$")
    ax1.loglog(n, n, color="0.6", ls=":", lw=1, label="$n$")
    ax1.loglog(n, t_astar(n), color=_COLORS["improved"], ls="-.", lw=1, label="Eq. 22: $8n^2\\log_2 n$")
    ax1.set_xlim(df.n.min() / 1.5, df.n.max() * 40)
    ax1.set_xlabel("number of map nodes n")
    ax1.set_ylabel("heap pushes (markers: density 0, 0.1, 0.2, 0.3)")
    ax1.set_title("(a) measured work of A*: heap pushes vs the models", fontsize=9)
    ax1.legend(fontsize=6.5, loc="upper left")
    ax1.grid(alpha=0.3)

    dens = 0.2
    slopes = slopes_frame(df)
    for alg in ("astar", "dijkstra", "improved", "aco"):
        d = df[(df.algorithm == alg) & (df.density == dens)].sort_values("n")
        base = d.wall_ms[d.n == PAPER_N]
        if d.empty or base.empty:
            continue
        srow = slopes[(slopes.algorithm == alg) & (slopes.density == dens) & (slopes.quantity == "wall_ms")]
        slope = f", slope {float(srow.slope.iloc[0]):.2f}" if len(srow) else ""
        rel = d.wall_ms / float(base.iloc[0])
        ax2.loglog(d.n, rel, marker="o", ms=3.5, color=_COLORS[alg], label=f"{ALGORITHM_LABELS[alg]}{slope}")
        failed = d.found < 0.5
        if failed.any():
            ax2.loglog(d.n[failed], rel[failed], "o", ms=7, mfc="white", color=_COLORS[alg],
                       label="ant colony: most runs found no path")
    n = np.geomspace(PAPER_N, df.n.max(), 100)
    ax2.loglog(n, t_ant(n) / t_ant(PAPER_N), color=_COLORS["aco"], ls="-.", lw=1, label="Eq. 24 / Eq. 24 at n = 400")
    ax2.loglog(n, t_astar(n) / t_astar(PAPER_N), color=_COLORS["improved"], ls="-.", lw=1, label="Eq. 22 / Eq. 22 at n = 400")
    ax2.loglog(n, t_heap_astar(n) / t_heap_astar(PAPER_N), color="0.4", ls="--", lw=1, label="$8n\\log_2 n$, same")
    ax2.set_xlabel("number of map nodes n")
    ax2.set_ylabel("T(n) / T(400)")
    ax2.set_title(f"(b) wall time relative to the 20x20 map (density {dens})", fontsize=9)
    ax2.legend(fontsize=6.5, loc="upper left")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    if save:
        save_figure(fig, "fig13-complexity-measured")
    return fig


# --- registry ---------------------------------------------------------------------------------




def _build_slopes():
    return save_table(slopes_frame(), "complexity_slopes")


def _build_table4():
    return save_table(table4_frame(), "table4_comparison")


ARTEFACTS = [
    Artefact("fig13-complexity-models", "figure", "Fig. 13: the paper's Eqs. 22-24 (linear and log-log)",
             figure_builder(fig13_complexity_models, "fig13-complexity-models")),
    Artefact("fig13-complexity-measured", "figure", "Fig. 13 measured: work and wall time vs map nodes (sweep cache)",
             figure_builder(fig13_complexity_measured, "fig13-complexity-measured"), rerun=rerun_sweep),
    Artefact("complexity_slopes", "table", "Sec. 4.3: fitted log-log slopes of the measured sweep", _build_slopes),
    Artefact("table4_comparison", "table", "Table 4: paper's seconds vs ours, ACO / improved A* ratio",
             _build_table4, rerun=rerun_table4_timings),
]
