"""The reusable planner: A* and its compiled kernel, key-point selection, geometry, AGV rotation,
obstacle standardization, path metrics and the ant-colony baseline.

Nothing here imports pandas, matplotlib or :mod:`agvpaper.paper`.
"""
