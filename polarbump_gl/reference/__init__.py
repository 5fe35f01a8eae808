"""The float64 NumPy reference: shading.py mirrors the GLSL chunks, frame.py renders a frame."""

from polarbump_gl.reference.frame import render

__all__ = ["render"]
