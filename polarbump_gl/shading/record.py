"""What a shading model's record holds (the `MODEL` of its folder's record.py).

Its GLSL (one file in its folder) defines, for shaders/scene.frag:
    struct ShadingInputs;                                   what the model reads per fragment
    ShadingInputs shading_inputs(vec3 base, vec2 uv, vec2 base_uv);  its own maps and factors
    vec3 ambient_term(ShadingInputs m, float ambient);      the constant ambient term
    vec3 direct_term(vec3 n, vec3 l, vec3 h, vec3 v, ShadingInputs m, vec3 radiance);
                                                            one light, n, l, h, v in one frame
    vec3 finish_shading(ShadingInputs m, vec3 c);           after the lights (emission)
The host gates each light on the geometric horizon and sums direct_term over the lights; the
method decides the frame (tangent space or world space). `kernels` mirrors the four functions
in float64 with the same names; `uniforms` and `flags` give the values and #defines a material
draws with. tests/test_shading_models.py fails when a part is missing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from polarbump_gl.scene.material import Material

Uniforms = dict[str, Any]


@dataclass(frozen=True)
class ShadingKernels:
    """float64 mirror of the GLSL hooks: shading_inputs(material, uv, base_uv, base, texture) -> m
    (texture: the reference's sampler),
    ambient_term(m, ambient), direct_term(n, l, h, v, m, radiance), finish_shading(m, c)."""

    shading_inputs: Callable[..., Any]
    ambient_term: Callable[..., Any]
    direct_term: Callable[..., Any]
    finish_shading: Callable[..., Any]


@dataclass(frozen=True)
class ShadingModel:
    name: str
    define: str  # the SHADING_* flag that names the model in a program (gl/shaders.py finds its GLSL)
    chunk: Path
    summary: str
    kernels: ShadingKernels = field(compare=False)
    uniforms: Callable[[Material, str], Uniforms] = field(compare=False)  # (material, filter) -> values
    flags: Callable[[Material], tuple[str, ...]] = field(compare=False, default=lambda m: ())
    variant_flags: tuple[str, ...] = ()  # every define `flags` can give, so tests compile each
    reads_uv: Callable[[Material], bool] = field(compare=False, default=lambda m: False)
    order: int = 1000
