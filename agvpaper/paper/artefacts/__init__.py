"""Artefact generators, one module per notebook (``nb01_...``, ``nb02_...``).

Each generator is decorated with :func:`agvpaper.paper.registry.artefact` and returns its figure
or table; the notebook of the same number calls the same functions, and ``python -m agvpaper
reproduce`` saves what they return.
"""
