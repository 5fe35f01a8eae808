"""The polar-safe method: record.py, kernels.py, polar_safe.glsl."""
