"""The polar-world-lean method: record.py, kernels.py, polar_world_lean.glsl."""
