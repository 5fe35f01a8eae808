"""The tbn method: its record (record.py), float64 kernels (kernels.py) and GLSL hooks (tbn.glsl)."""
