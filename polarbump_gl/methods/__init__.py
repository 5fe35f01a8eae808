"""The normal-mapping methods, one folder each (NAME/: record.py, kernels.py, NAME.glsl), found by
registry.py; record.py says what a record holds, shared_kernels.py the float64 kernels several
methods share, attributes.py the per-vertex inputs they may ask for (docs/adding_a_method.md)."""
