"""One render job's stages, timed in a process of its own, as the render command runs them:

    python -m polarbump_gl.lab.jobs_stages MESH METHOD WxH OUT.png [STARTED]

prints one JSON line {stage: seconds}: start + imports (from STARTED, the parent's time.time()
just before it started this process, else from this module's first line), parse (the mesh file), materials (map decoding),
context, tangents, textures (upload and mipmaps), first frame (vertex buffers, compile, draw,
finish, read-back), PNG (sRGB encode, zlib, write). Each stage is what its code does alone, run in the
order the render command runs it; a stage a job does not have (tangents for a method without
them) is left out.
"""

from __future__ import annotations

import json
import sys
import time

_T0 = time.time()

from polarbump_gl.formats import loader  # noqa: E402
from polarbump_gl.formats.image import save_frame  # noqa: E402
from polarbump_gl.geometry.tangents import tangents_for  # noqa: E402
from polarbump_gl.gl.renderer import Renderer  # noqa: E402
from polarbump_gl.methods.registry import get_method  # noqa: E402


def _timed(stages: dict, name: str, fn):
    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            stages[name] = stages.get(name, 0.0) + time.perf_counter() - start

    return wrapper


def measure(mesh: str, method: str, size: tuple[int, int], out: str, started: float = _T0) -> dict:
    stages = {"start + imports": time.time() - started}
    # the loader's two steps, timed where scene_from_file calls them
    loader.load_mesh_file = _timed(stages, "parse", loader.load_mesh_file)
    loader.material_from = _timed(stages, "materials", loader.material_from)
    start = time.perf_counter()
    scene = loader.scene_from_file(mesh)
    stages["scene (rest)"] = time.perf_counter() - start - stages["parse"] - stages["materials"]
    m = get_method(method)
    start = time.perf_counter()
    renderer = Renderer()
    stages["context"] = time.perf_counter() - start
    if "tangent" in m.attributes:
        start = time.perf_counter()
        tangents_for(scene.mesh)  # cached on the mesh: the frame below reuses it
        stages["tangents"] = time.perf_counter() - start
    start = time.perf_counter()
    for mat in scene.materials:
        for tex in (mat.normal_map, mat.base_color_map):
            if tex is not None and (tex is mat.base_color_map or m.uses_normal_map):
                renderer.texture(tex)  # cached: the frame below reuses it
    renderer.ctx.finish()
    stages["textures"] = time.perf_counter() - start
    start = time.perf_counter()
    frame = renderer.render(scene, m, size)
    stages["first frame"] = time.perf_counter() - start
    start = time.perf_counter()
    save_frame(frame, out)
    stages["PNG"] = time.perf_counter() - start
    return stages


def main(argv: list[str]) -> int:
    w, h = (int(x) for x in argv[2].split("x"))
    started = float(argv[4]) if len(argv) > 4 else _T0
    print(json.dumps(measure(argv[0], argv[1], (w, h), argv[3], started)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
