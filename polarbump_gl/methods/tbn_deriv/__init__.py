"""The tbn-deriv method: record.py, kernels.py, tbn_deriv.glsl."""
