"""The one place figures and result tables are written (stable names, deterministic bytes).

:func:`save_figure` writes ``figures/<name>.png`` with no timestamp or version metadata, at a
fixed DPI, through a temporary file and a rename, so regenerating a figure in the same
environment rewrites it byte for byte. :func:`save_table` does the same for
``data/results/<name>.csv``.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

from .atomic import write_bytes_atomic, write_text_atomic
from .paths import figures_dir, results_dir

__all__ = ["save_figure", "save_table", "FIGURE_DPI"]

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
