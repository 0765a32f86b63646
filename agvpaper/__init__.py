"""agvpaper: a reproduction of Zhang et al., *Development of Path Planning Approach Using
Improved A-star Algorithm in AGV System*.

The coordinate convention used everywhere is written once, in :mod:`agvpaper.grid`.
"""

from .planning.aco import AcoResult, aco
from .planning.astar import DIRECTIONS, PlanResult, SearchEvent, astar
from .errors import AgvPaperError, InvalidQueryError, MapFormatError, NoPathError
from .grid import Cell, GridMap, as_cell, cell_centre, cell_of_point
from .planning.geometry import blocking_cells, line_of_sight
from .planning.keypoints import ImprovedResult, improved_astar, key_point_trace, select_key_points
from .mapio import Scenario, read_map, read_movingai_map, read_movingai_scenarios, write_map
from .planning.metrics import PathMetrics, path_metrics
from .planning.obstacles import obstacle_rectangles, path_clearance, standardize_obstacles
from .planning.rotation import Turn, turn_instructions

__version__ = "0.1.0"

__all__ = [
    "AcoResult",
    "aco",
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
    "Turn",
    "turn_instructions",
    "standardize_obstacles",
    "obstacle_rectangles",
    "path_clearance",
    "ImprovedResult",
    "improved_astar",
    "key_point_trace",
    "select_key_points",
    "line_of_sight",
    "blocking_cells",
]
