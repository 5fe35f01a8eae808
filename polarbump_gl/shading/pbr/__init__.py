"""The pbr shading model: glTF 2.0's metallic-roughness BRDF (the specification's Appendix B)."""
