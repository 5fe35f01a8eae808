"""The fetch floor: record.py, kernels.py, fetch.glsl."""
