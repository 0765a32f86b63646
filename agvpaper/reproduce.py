"""The registry of artefacts (figures and tables) and the ``reproduce`` command behind them.

Each module in :mod:`agvpaper.artefacts` defines ``ARTEFACTS``, a list of :class:`Artefact`.
An artefact's ``build`` is the same function its notebook calls; it writes its file through
:func:`agvpaper.figures.save_figure` or :func:`agvpaper.figures.save_table` and returns the
path(s) written. Modules are visited in name order, so the list is stable.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

__all__ = ["Artefact", "all_artefacts", "get_artefact", "figure_builder"]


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
        from .errors import AgvPaperError

        raise AgvPaperError(f"no artefact named {name!r}; run 'python -m agvpaper reproduce --list'")
    return arts[name]


def figure_builder(fn: Callable[..., object], name: str) -> Callable[[], Path]:
    """The ``build`` of a figure artefact: call ``fn(save=True)`` (which draws the figure and
    saves it as ``figures/<name>.png`` through :func:`agvpaper.figures.save_figure`), close the
    figure, return the path."""

    def build() -> Path:
        import matplotlib.pyplot as plt

        from .paths import figures_dir

        plt.close(fn(save=True))
        return figures_dir() / f"{name}.png"

    return build
