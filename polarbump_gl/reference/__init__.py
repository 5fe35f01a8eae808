"""The float64 NumPy reference: shading.py mirrors the host's GLSL chunks (each method's own
kernels are in its folder, polarbump_gl/methods/NAME/kernels.py), kernels.py dispatches on the
method record, frame.py renders a reference frame (reference.frame.render)."""
