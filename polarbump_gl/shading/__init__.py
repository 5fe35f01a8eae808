"""The shading models, a second axis beside the normal-mapping methods: one folder each
(blinn_phong, pbr), each with its record (record.py), its GLSL hook and its float64 mirror
(kernels.py). Discovered by registry.py; the host shader includes the scene's model as
`#include "shading"` and calls its hooks (record.py of this package says which)."""
