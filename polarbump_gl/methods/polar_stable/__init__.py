"""The polar-stable method: record.py, kernels.py, polar_stable.glsl."""
