"""The polar-world method: record.py, kernels.py, polar_world.glsl."""
