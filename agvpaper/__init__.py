"""agvpaper: a reproduction of Zhang et al., *Development of Path Planning Approach Using
Improved A-star Algorithm in AGV System*.

The coordinate convention used everywhere is written once, in :mod:`agvpaper.grid`.
"""

from .astar import DIRECTIONS, PlanResult, SearchEvent, astar
from .errors import AgvPaperError, InvalidQueryError, MapFormatError, NoPathError
from .grid import Cell, GridMap, as_cell, cell_centre, cell_of_point
from .mapio import Scenario, read_map, read_movingai_map, read_movingai_scenarios, write_map
from .metrics import PathMetrics, path_metrics

__version__ = "0.1.0"

__all__ = [
    "AgvPaperError",
    "Cell",
    "DIRECTIONS",
    "GridMap",
    "InvalidQueryError",
    "MapFormatError",
    "NoPathError",
    "PathMetrics",
    "PlanResult",
    "Scenario",
    "SearchEvent",
    "as_cell",
    "astar",
    "cell_centre",
    "cell_of_point",
    "path_metrics",
    "read_map",
    "read_movingai_map",
    "read_movingai_scenarios",
    "write_map",
]
