"""The polar-vertex method: record.py, kernels.py, polar_vertex.glsl."""
