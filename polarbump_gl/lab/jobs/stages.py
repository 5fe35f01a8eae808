"""One render job's stages, timed in a process of its own, as the render command runs them:

    python -m polarbump_gl.lab.jobs.stages MESH METHOD WxH OUT.png [STARTED]

prints one JSON line {"wall": {stage: seconds}, "cpu": {stage: seconds}}: start + imports (from STARTED, the parent's time.time()
just before it started this process, else from this module's first line), parse (the mesh file), materials (map decoding),
context, tangents, textures (upload and mipmaps), first frame (vertex buffers, compile, draw,
finish, read-back), PNG (sRGB encode, zlib, write). Each stage is what its code does alone, run in the
order the render command runs it; a stage a job does not have (tangents for a method without
them) is left out.
"""

from __future__ import annotations

import json
import os
import sys
import time
from contextlib import contextmanager

_T0 = time.time()

from polarbump_gl.formats import loader  # noqa: E402
from polarbump_gl.formats.output.frame import save_frame  # noqa: E402
from polarbump_gl.geometry.tangents import tangents_for  # noqa: E402
from polarbump_gl.gl.renderer import Renderer  # noqa: E402
from polarbump_gl.methods.registry import get_method  # noqa: E402


def _cpu() -> float:
    """CPU seconds of this process and of its finished children (the OBJ reader's worker)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


class _Stages:
    """Wall and CPU seconds per stage; CPU time barely moves when other processes load the
    machine, wall time does."""

    def __init__(self):
        self.wall: dict[str, float] = {}
        self.cpu: dict[str, float] = {}

    @contextmanager
    def stage(self, name: str):
        wall, cpu = time.perf_counter(), _cpu()
        try:
            yield
        finally:
            self.wall[name] = self.wall.get(name, 0.0) + time.perf_counter() - wall
            self.cpu[name] = self.cpu.get(name, 0.0) + _cpu() - cpu

    def wrap(self, name: str, fn):
        def wrapper(*args, **kwargs):
            with self.stage(name):
                return fn(*args, **kwargs)

        return wrapper


def measure(mesh: str, method: str, size: tuple[int, int], out: str, started: float = _T0) -> dict:
    st = _Stages()
    st.wall["start + imports"], st.cpu["start + imports"] = time.time() - started, _cpu()
    # the loader's two steps, timed where scene_from_file calls them
    loader.load_mesh_file = st.wrap("parse", loader.load_mesh_file)
    loader.material_from = st.wrap("materials", loader.material_from)
    with st.stage("scene (rest)"):
        scene = loader.scene_from_file(mesh)
    for clock in (st.wall, st.cpu):
        clock["scene (rest)"] -= clock["parse"] + clock["materials"]
    m = get_method(method)
    with st.stage("context"):
        renderer = Renderer()
    if m.reads_tangents:  # a method without them builds none (Scene.for_method)
        with st.stage("tangents"):
            tangents_for(scene.mesh)  # cached on the mesh: the frame below reuses it
    with st.stage("textures"):
        for mat in scene.materials:
            for tex in (mat.normal_map, mat.base_color_map):
                if tex is not None and (tex is mat.base_color_map or m.uses_normal_map):
                    renderer.texture(tex)  # cached: the frame below reuses it
        renderer.ctx.finish()
    with st.stage("first frame"):
        frame = renderer.render(scene, m, size)
    with st.stage("PNG"):
        save_frame(frame, out)
    return {"wall": st.wall, "cpu": st.cpu}


def main(argv: list[str]) -> int:
    w, h = (int(x) for x in argv[2].split("x"))
    started = float(argv[4]) if len(argv) > 4 else _T0
    print(json.dumps(measure(argv[0], argv[1], (w, h), argv[3], started)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
