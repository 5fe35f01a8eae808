"""The float64 NumPy mirror of shaders/chunks/*.glsl, function by function with the same names:
shading.py (the tangent-space methods and Blinn-Phong), shading_world.py (the world-space ones)."""
