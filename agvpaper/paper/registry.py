"""The registry of artefacts (figures and tables) and the ``reproduce`` command behind them.

Each module in :mod:`agvpaper.paper.artefacts` defines ``ARTEFACTS``, a list of :class:`Artefact`.
An artefact's ``build`` is the same function its notebook calls; it writes its file through
:func:`agvpaper.paper.registry.save_figure` or :func:`agvpaper.paper.registry.save_table` and returns the
path(s) written. Modules are visited in name order, so the list is stable.
"""

from __future__ import annotations

import importlib
import io
import re
import pkgutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..atomic import write_bytes_atomic, write_text_atomic
from .locations import figures_dir, results_dir

__all__ = ["Artefact", "all_artefacts", "get_artefact", "figure_builder", "save_figure", "save_table", "FIGURE_DPI"]


@dataclass(frozen=True)
class Artefact:
    """A figure or table that ``python -m agvpaper reproduce`` regenerates."""

    name: str
    kind: str  # "figure", "table" or "map"
    description: str
    build: Callable[[], "Path | list[Path]"]
    #: Optional: recompute a cached input (a long sweep or search) before ``build``; run only
    #: with ``reproduce --rerun``.
    rerun: Callable[[], object] | None = None


def all_artefacts() -> list[Artefact]:
    from . import artefacts as pkg

    out: list[Artefact] = []
    seen: set[str] = set()
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{pkg.__name__}.{info.name}")
        for art in getattr(mod, "ARTEFACTS", []):
            if art.name in seen:
                raise RuntimeError(f"artefact name {art.name!r} is registered twice")
            seen.add(art.name)
            out.append(art)
    return out


def get_artefact(name: str) -> Artefact:
    arts = {a.name: a for a in all_artefacts()}
    if name not in arts:
        from ..errors import AgvPaperError

        raise AgvPaperError(f"no artefact named {name!r}; run 'python -m agvpaper reproduce --list'")
    return arts[name]


def figure_builder(fn: Callable[..., object], name: str) -> Callable[[], Path]:
    """The ``build`` of a figure artefact: call ``fn(save=True)`` (which draws the figure and
    saves it as ``figures/<name>.png`` through :func:`agvpaper.paper.registry.save_figure`), close the
    figure, return the path."""

    def build() -> Path:
        import matplotlib.pyplot as plt

        from .locations import figures_dir

        plt.close(fn(save=True))
        return figures_dir() / f"{name}.png"

    return build


FIGURE_DPI = 110
_NAME = re.compile(r"^[a-z0-9][a-z0-9_\-]*$")


def _check_name(name: str) -> str:
    if not _NAME.match(name):
        raise ValueError(f"artefact name {name!r} must be lower-case letters, digits, '-' or '_'")
    return name


def save_figure(fig, name: str, directory: str | Path | None = None) -> Path:
    """Save a matplotlib figure as ``<directory or figures/>/<name>.png``; return the path."""
    _check_name(name)
    out = Path(directory) if directory is not None else figures_dir()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=FIGURE_DPI, metadata={"Software": None})
    path = out / f"{name}.png"
    write_bytes_atomic(path, buf.getvalue())
    return path


def save_table(df, name: str, directory: str | Path | None = None, *, float_format: str = "%.6f") -> Path:
    """Save a pandas DataFrame as ``<directory or data/results/>/<name>.csv`` (no index)."""
    _check_name(name)
    out = Path(directory) if directory is not None else results_dir()
    path = out / f"{name}.csv"
    write_text_atomic(path, df.to_csv(index=False, float_format=float_format, lineterminator="\n"))
    return path
