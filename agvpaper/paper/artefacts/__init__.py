"""Artefact generators, one module per notebook (``nb01_...``, ``nb02_...``).

Each module defines ``ARTEFACTS: list[agvpaper.paper.registry.Artefact]``; the notebook of the same
number calls the same functions.
"""
