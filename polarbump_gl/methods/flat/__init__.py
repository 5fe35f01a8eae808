"""The flat floor: record.py, kernels.py, flat.glsl."""
