"""The polar method: its record (record.py), float64 kernels (kernels.py) and GLSL hooks (polar.glsl)."""
