"""The float64 NumPy reference: shading.py (and shading_world.py) mirror the GLSL chunks, kernels.py
dispatches on the method record, frame.py renders a reference frame (reference.frame.render)."""
