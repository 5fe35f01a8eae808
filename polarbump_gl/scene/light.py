"""Lights: the paper's one directional light plus ambient (Light), and punctual lights
(PunctualLight: KHR_lights_punctual's directional, point and spot, from a file or --light).

The constant ambient term is Light.ambient: a uniform white light of that radiance, which
Blinn-Phong scales by the base colour (I_a C) and pbr by the base colour times the occlusion
map (shading/pbr/pbr.glsl). A scene without punctual lights is lit by Light's direction alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

MAX_LIGHTS = 8  # lights in one pass (chunks/lights.glsl's MAX_LIGHTS); more is an error, never a cut
KINDS = ("directional", "point", "spot")  # also the order a pass draws them in (Scene.punctual_lights)


@dataclass
class Light:
    """direction points *towards* the light, in world space; it is normalised here."""

    direction: np.ndarray = field(default_factory=lambda: np.array([0.45, 0.7, 0.55]))
    intensity: float = 1.0
    ambient: float = 0.08

    def __post_init__(self) -> None:
        d = np.asarray(self.direction, dtype=np.float64)
        n = np.linalg.norm(d)
        if not np.isfinite(d).all() or n == 0:
            raise ValueError("light direction must be a finite, non-zero vector")
        self.direction = d / n


def _unit(v: object, what: str) -> np.ndarray:
    d = np.asarray(v, dtype=np.float64).reshape(3)
    n = float(np.linalg.norm(d))
    if not np.isfinite(d).all() or n == 0:
        raise ValueError(f"{what} must be a finite, non-zero vector")
    return d / n


@dataclass
class PunctualLight:
    """One KHR_lights_punctual light in world space. kind: directional, point or spot.
    direction: the way the light shines (glTF: the node's -Z), normalised here; a directional
    light's L is -direction. intensity in the extension's units: lux (lm/m^2) for directional,
    candela (lm/sr) for point and spot. range: None = infinite, else the recommended smooth
    window clamp(1 - (d/range)^4, 0, 1) on 1/d^2. Cone angles in radians, 0 <= inner < outer <= pi/2."""

    kind: str = "directional"
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    direction: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, -1.0]))
    range: float | None = None
    inner_cone: float = 0.0
    outer_cone: float = math.pi / 4

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"light type {self.kind!r}: choose from {', '.join(KINDS)}")
        self.direction = _unit(self.direction, "light direction")
        self.position = np.asarray(self.position, dtype=np.float64).reshape(3)
        c = tuple(float(x) for x in self.color)
        if len(c) != 3 or not all(math.isfinite(x) and x >= 0 for x in c):
            raise ValueError(f"light color must be three numbers >= 0 (got {list(c)})")
        self.color = (c[0], c[1], c[2])
        if not (math.isfinite(self.intensity) and self.intensity >= 0):
            raise ValueError(f"light intensity must be a number >= 0 (got {self.intensity})")
        if not np.isfinite(self.position).all():
            raise ValueError("light position must be finite")
        if self.range is not None and not (math.isfinite(self.range) and self.range > 0):
            raise ValueError(f"light range must be > 0 (got {self.range})")
        if not (0 <= self.inner_cone < self.outer_cone <= math.pi / 2):
            raise ValueError(
                f"spot cone angles must satisfy 0 <= inner < outer <= pi/2 (got {self.inner_cone}, {self.outer_cone})"
            )

    @classmethod
    def from_light(cls, light: Light) -> PunctualLight:
        """The paper's directional light as a punctual one (white, its intensity)."""
        return cls("directional", (1.0, 1.0, 1.0), float(light.intensity), direction=-light.direction)

    @property
    def spot_scale_offset(self) -> tuple[float, float]:
        """KHR_lights_punctual's lightAngleScale and lightAngleOffset (the extension's README):
        angular attenuation = clamp(cos(angle) * scale + offset, 0, 1)^2."""
        cos_outer = math.cos(self.outer_cone)
        scale = 1.0 / max(0.001, math.cos(self.inner_cone) - cos_outer)
        return scale, -cos_outer * scale


def check_light_count(lights: tuple[PunctualLight, ...] | list[PunctualLight], where: str = "lights") -> None:
    if len(lights) > MAX_LIGHTS:
        raise ValueError(f"{len(lights)} lights; one pass draws at most {MAX_LIGHTS} ({where})")


LIGHT_SYNTAX = (
    "KIND[:KEY=VALUE]...: KIND directional, point or spot; keys pos=X,Y,Z (point, spot), "
    "dir=X,Y,Z (the way the light shines: KHR_lights_punctual's -Z; directional and spot; "
    "default 0,0,-1), color=R,G,B (linear, default 1,1,1), intensity=I (lux for directional, "
    "candela for point and spot; default 1), range=R (point, spot; default none), "
    "inner=DEG, outer=DEG (spot cone, default 0 and 45)"
)
_KEYS = {"pos", "dir", "color", "intensity", "range", "inner", "outer"}


def parse_light(spec: str) -> PunctualLight:
    """One --light value (LIGHT_SYNTAX), e.g. point:pos=1,2,3:color=1,1,1:intensity=10.
    Raises ValueError with the problem on one line."""
    kind, *fields = spec.strip().split(":")
    if kind not in KINDS:
        raise ValueError(f"light {spec!r}: type {kind!r} is not one of {', '.join(KINDS)}")
    values: dict[str, list[float]] = {}
    for f in fields:
        key, eq, text = f.partition("=")
        if not eq or key not in _KEYS:
            raise ValueError(f"light {spec!r}: {f!r} is not KEY=VALUE with KEY one of {', '.join(sorted(_KEYS))}")
        try:
            values[key] = [float(x) for x in text.split(",")]
        except ValueError:
            raise ValueError(f"light {spec!r}: {key}={text!r} is not a number list") from None
        want = 3 if key in ("pos", "dir", "color") else 1
        if len(values[key]) != want or not all(math.isfinite(x) for x in values[key]):
            raise ValueError(f"light {spec!r}: {key} takes {want} finite number{'s' if want > 1 else ''}")
    if kind == "directional" and "pos" in values:
        raise ValueError(f"light {spec!r}: a directional light has no pos")
    if kind == "point" and "dir" in values:
        raise ValueError(f"light {spec!r}: a point light has no dir")
    colour = values.get("color", [1.0, 1.0, 1.0])
    return PunctualLight(
        kind,
        (colour[0], colour[1], colour[2]),
        values.get("intensity", [1.0])[0],
        position=np.array(values.get("pos", [0.0, 0.0, 0.0])),
        direction=np.array(values.get("dir", [0.0, 0.0, -1.0])),
        range=values["range"][0] if "range" in values else None,
        inner_cone=math.radians(values.get("inner", [0.0])[0]),
        outer_cone=math.radians(values.get("outer", [45.0])[0]),
    )
