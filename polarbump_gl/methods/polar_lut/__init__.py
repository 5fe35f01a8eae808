"""The polar-lut variants (table size x filter): record.py, kernels.py, polar_lut.glsl."""
