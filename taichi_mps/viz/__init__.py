"""Visualisation: frames, video, phase images, VTK files and plots of a run directory."""
