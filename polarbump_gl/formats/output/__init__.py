"""What the renderer writes: frame.py the sRGB PNG and linear NPY of a frame, heatmap.py difference
pictures, png_queue.py PNGs written on a background thread."""
