"""Where the project's data, results and figures live.

The project root is the checkout that holds ``data/`` and ``figures/``: the directory above
this package for an editable install (``pip install -e .``), or the directory named by the
environment variable ``AGVPAPER_ROOT``.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["project_root", "data_dir", "maps_dir", "results_dir", "figures_dir", "paper_dir", "movingai_dir", "scenario_file"]


def project_root() -> Path:
    env = os.environ.get("AGVPAPER_ROOT")
    if env:
        return Path(env).resolve()
    return Path(__file__).resolve().parents[2]


def data_dir() -> Path:
    return project_root() / "data"


def maps_dir() -> Path:
    return data_dir() / "maps"


def movingai_dir() -> Path:
    return data_dir() / "movingai"


def results_dir() -> Path:
    return data_dir() / "results"


def paper_dir() -> Path:
    return data_dir() / "paper"


def figures_dir() -> Path:
    return project_root() / "figures"


def scenario_file(map_path) -> Path | None:
    """The Moving AI scenario file of a ``.map`` file: ``<name>.map.scen`` or, for the 32x32
    maps, ``<stem>-random-1.scen`` beside it; None if there is neither."""
    path = Path(map_path)
    for cand in (path.with_name(path.name + ".scen"), path.with_name(path.stem + "-random-1.scen")):
        if cand.exists():
            return cand
    return None
