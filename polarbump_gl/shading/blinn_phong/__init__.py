"""The blinn-phong shading model: the paper's, as the project always drew it."""
