"""Wavefront OBJ: reader.py reads it at NumPy speed (text.py, smoothing_groups.py, face_index.py,
parallel_numbers.py its parts), mtl.py its material libraries; writer.py writes OBJ."""
