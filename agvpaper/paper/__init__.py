"""What exists because of the paper: its reported numbers and query variants, the map
reconstruction, the all-shortest-paths analysis, complexity models and sweeps, and the artefact
generators behind ``python -m agvpaper reproduce``.
"""
