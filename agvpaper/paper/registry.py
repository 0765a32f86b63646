"""The one registry of artefacts (figures, tables, maps) behind ``python -m agvpaper reproduce``.

A generator is a plain function that *returns* its figure (a matplotlib ``Figure``) or its
table (a pandas ``DataFrame``); the :func:`artefact` decorator names it once and says what it
is. Calling a generator (as a notebook does) writes nothing; :meth:`Artefact.build` calls it
and saves the result with :func:`save_figure` (``figures/<name>.png``) or :func:`save_table`
(``data/results/<name>.csv``), with no timestamps or version metadata and through a temporary
file and a rename, so regenerating in the same environment rewrites each file byte for byte.

Generators live in the modules of :mod:`agvpaper.paper.artefacts` (one per notebook); they are
listed in module-name order, then in the order they are defined.

Examples
--------
>>> from agvpaper.paper.registry import artefact
>>> @artefact("table-example", kind="table", description="a one-row table")
... def example():
...     import pandas as pd
...     return pd.DataFrame({"a": [1]})
>>> example.artefact.name, example.artefact.kind
('table-example', 'table')
>>> example().shape          # calling the generator writes nothing
(1, 1)
"""

from __future__ import annotations

import importlib
import io
import pkgutil
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..atomic import write_bytes_atomic, write_text_atomic
from ..errors import AgvPaperError
from .locations import figures_dir, results_dir

__all__ = [
    "Artefact",
    "ArtefactError",
    "artefact",
    "all_artefacts",
    "get_artefact",
    "save_figure",
    "save_table",
    "FIGURE_DPI",
    "KINDS",
]

FIGURE_DPI = 110
#: Artefact kinds: a figure (PNG under ``figures/``), a table (CSV under ``data/results/``) or
#: a map (files under ``data/maps/`` that only ``--rerun`` rewrites; ``build`` checks them).
KINDS = ("figure", "table", "map")
#: One naming style for every artefact: lower case, words joined by ``-`` (dots allowed, e.g.
#: ``sec3.3``).
_NAME = re.compile(r"^[a-z0-9][a-z0-9.]*(-[a-z0-9.]+)*$")


class ArtefactError(AgvPaperError):
    """An artefact is unknown, misnamed, registered twice, or its generator returned the wrong
    kind of object."""


def _check_name(name) -> str:
    if not isinstance(name, str) or not _NAME.match(name):
        raise ArtefactError(f"artefact name {name!r} must be lower-case letters, digits and dots, words joined by '-'")
    return name


@dataclass(frozen=True)
class Artefact:
    """A figure, table or map that ``python -m agvpaper reproduce`` regenerates.

    Attributes
    ----------
    name : str
        The file stem (``figures/<name>.png``, ``data/results/<name>.csv``).
    kind : {"figure", "table", "map"}
    description : str
        One line for ``reproduce --list``.
    generator : callable
        Called with no arguments; returns a ``Figure`` (figure), a ``DataFrame`` (table) or the
        list of map paths it checked (map).
    rerun : callable or None
        Recomputes a cached long computation (a search or a sweep) before ``generator``; run
        only by ``reproduce --rerun``.
    float_format : str
        How a table's floats are written.
    """

    name: str
    kind: str
    description: str
    generator: Callable[[], object]
    rerun: Callable[[], object] | None = None
    float_format: str = "%.6f"

    def build(self) -> list[Path]:
        """Call the generator and save what it returns; return the paths written (or checked)."""
        out = self.generator()
        if self.kind == "figure":
            import matplotlib.pyplot as plt
            from matplotlib.figure import Figure

            if not isinstance(out, Figure):
                raise ArtefactError(f"figure artefact {self.name!r} returned {type(out).__name__}, not a Figure")
            try:
                return [save_figure(out, self.name)]
            finally:
                plt.close(out)
        if self.kind == "table":
            import pandas as pd

            if not isinstance(out, pd.DataFrame):
                raise ArtefactError(f"table artefact {self.name!r} returned {type(out).__name__}, not a DataFrame")
            return [save_table(out, self.name, float_format=self.float_format)]
        return [Path(p) for p in out]


def artefact(name: str, *, kind: str, description: str, rerun: Callable[[], object] | None = None,
             float_format: str = "%.6f") -> Callable[[Callable], Callable]:
    """Mark ``fn`` as the generator of artefact ``name``; ``fn`` itself is returned unchanged
    (with an ``artefact`` attribute), so a notebook calls it like any function.

    Raises
    ------
    ArtefactError
        If ``name`` breaks the naming style or ``kind`` is not one of :data:`KINDS`.
    """
    _check_name(name)
    if kind not in KINDS:
        raise ArtefactError(f"artefact kind must be one of {', '.join(KINDS)}, got {kind!r}")

    def mark(fn: Callable) -> Callable:
        fn.artefact = Artefact(name, kind, description, fn, rerun, float_format)
        return fn

    return mark


def all_artefacts() -> list[Artefact]:
    """Every registered artefact, in module-name order, then in order of definition.

    Raises
    ------
    ArtefactError
        If two generators claim the same name.
    """
    from . import artefacts as pkg

    out: list[Artefact] = []
    seen: dict[str, str] = {}
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{pkg.__name__}.{info.name}")
        found = [v.artefact for v in vars(mod).values()
                 if callable(v) and isinstance(getattr(v, "artefact", None), Artefact)
                 and getattr(v, "__module__", None) == mod.__name__]
        found.sort(key=lambda a: a.generator.__code__.co_firstlineno)
        for art in found:
            if art.name in seen:
                raise ArtefactError(f"artefact name {art.name!r} is registered twice ({seen[art.name]}, {mod.__name__})")
            seen[art.name] = mod.__name__
            out.append(art)
    return out


def get_artefact(name: str) -> Artefact:
    """The artefact called ``name``.

    Raises
    ------
    ArtefactError
        If there is none.
    """
    arts = {a.name: a for a in all_artefacts()}
    if name not in arts:
        raise ArtefactError(f"no artefact named {name!r}; run 'python -m agvpaper reproduce --list'")
    return arts[name]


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

