"""The tbn-vertex method: record.py, kernels.py, tbn_vertex.glsl."""
