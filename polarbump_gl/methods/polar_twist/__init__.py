"""The polar-twist method: record.py, kernels.py, polar_twist.glsl."""
