"""The tbn-world method: record.py, kernels.py, tbn_world.glsl."""
