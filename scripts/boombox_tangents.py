"""docs/img/boombox_tangents.png: Khronos' BoomBox drawn with its file's TANGENT (left) and with
MikkTSpace's (right), close on the three round buttons and the PLAY button's rim, one light
from straight above (ambient 0.3). docs/check.md reads it:

    python -m scripts.boombox_tangents
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl import Renderer, scene_from_file
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import PunctualLight

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "assets/third_party/BoomBox/BoomBox.gltf"
OUT = ROOT / "docs/img/boombox_tangents.png"


def main() -> int:
    renderer = Renderer()
    halves = []
    for keep_file_tangents in (True, False):
        scene = scene_from_file(MODEL)
        scene.shading = "pbr"
        scene.camera = Camera(np.array([0.0045, 0.0005, -0.025]), np.array([0.0045, 0.0005, 0.0]), fov_y=14)
        scene.lights = (PunctualLight("directional", intensity=3.0, direction=np.array([0.0, -1.0, 0.4])),)
        scene.light.ambient = 0.3
        if not keep_file_tangents:  # as an engine that ignores TANGENT: MikkTSpace from the mesh
            scene.mesh = dataclasses.replace(scene.mesh, tangents=None)
        frame = renderer.render(scene, "tbn", (400, 400))
        halves.append(to_srgb8(frame.color, frame.mask))
    Image.fromarray(np.concatenate(halves, axis=1)).save(OUT, optimize=True)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
