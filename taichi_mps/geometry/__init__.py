"""Geometry: polygons, body outlines, the particle lattices and where a surface is read from particles.

Numbers and numpy arrays in, numbers out; nothing here knows a Scene.
"""
