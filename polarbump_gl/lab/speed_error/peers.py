"""pyrender as a peer: the same mesh, normal map, camera, light and size, timed frame by frame.

pyrender runs in a child process with its own EGL context (two GL contexts made current
by two libraries in one process would fight over the current context), fed the scene as an
.npz file and driven over a pipe, so the benchmark can interleave its frames with ours.
Install with `pip install -e ".[peers]"` (pyrender 0.1.45, which pins PyOpenGL 3.1.0; that
works over EGL, which is what the child uses; OSMesa needs `pip install PyOpenGL==3.1.10`
afterwards, which an extra cannot express because pip refuses the conflicting pin).

What is comparable and what is not:
- same triangles, vertex normals, UVs, normal map (8-bit, as committed), camera, light
  direction, frame size, and the same llvmpipe in the same run;
- pyrender never reads supplied tangents: its fragment shader builds the frame from
  dFdx/dFdy (like our tbn-deriv), then shades metallic-roughness PBR (ours: Blinn-Phong),
  into its own 4x multisampled RGBA8 target (ours: one sample, RGBA32F), with back faces
  culled (ours: not culled). Its frame is timed as draw + MSAA resolve + glFinish, without
  the read-back, as ours is draw + glFinish.

    python -m polarbump_gl.lab.speed_error.peers SCENE.npz   # the child: reads commands on stdin
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from polarbump_gl.resources import CHECKOUT_DIR

INSTALL_HINT = 'pip install -e ".[peers]"'


def unavailable() -> str | None:
    """None when pyrender imports for EGL here, else the reason, in one line."""
    env = dict(os.environ, PYOPENGL_PLATFORM="egl")
    try:
        proc = subprocess.run(
            [sys.executable, "-c", "import pyrender, OpenGL; print(OpenGL.__version__)"],
            env=env,
            capture_output=True,
            text=True,
            timeout=60,
        )
    except (OSError, subprocess.TimeoutExpired) as err:
        return f"could not start Python to import pyrender: {err}"
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return f"pyrender does not import ({last}); install it with {INSTALL_HINT}"
    return None


def _scene_arrays(scene, size, pbr: bool = False) -> dict:
    """With pbr, pyrender gets the material's own metallic and roughness and the light's own
    intensity (lab/pbr_peer.py); without, the bench's fixed half-rough dielectric under 3 x I_l."""
    mat, cam, mesh = scene.material, scene.camera, scene.mesh
    near, far = cam.near_far(mesh.bounds)
    nmap = mat.normal_map if mat.normal_map is not None else np.array([[[0.0, 0.0, 1.0]]])
    encoded = np.clip(np.rint((np.asarray(nmap, dtype=np.float64) + 1.0) * 0.5 * 255.0), 0, 255).astype(np.uint8)
    return dict(
        positions=mesh.positions.astype(np.float32),
        normals=mesh.normals.astype(np.float32),
        uvs=mesh.uvs.astype(np.float32),
        indices=mesh.indices.astype(np.uint32),
        normal_map=encoded,
        base_color=np.asarray(mat.base_color, dtype=np.float64),
        view=cam.view_matrix(),
        fov_y=np.float64(cam.fov_y),
        near=np.float64(near),
        far=np.float64(far),
        light_dir=np.asarray(scene.light.direction, dtype=np.float64),
        light_intensity=np.float64(scene.light.intensity),
        size=np.array(size, dtype=np.int64),
        metallic=np.float64(mat.metallic if pbr else 0.0),
        roughness=np.float64(mat.roughness if pbr else 0.5),
        light_scale=np.float64(1.0 if pbr else 3.0),
        ambient=np.float64(scene.light.ambient),
    )


class PyrenderPeer:
    """A running pyrender child for one scene: frame() -> seconds, image() -> (H, W, 3) uint8."""

    def __init__(self, scene, size, pbr: bool = False):
        self._dir = tempfile.TemporaryDirectory(prefix="polarbump-peer-")
        path = Path(self._dir.name) / "scene.npz"
        np.savez(path, **_scene_arrays(scene, size, pbr))
        env = dict(os.environ, PYOPENGL_PLATFORM="egl")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "polarbump_gl.lab.speed_error.peers", str(path)],
            env=env,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            cwd=str(CHECKOUT_DIR),
        )
        self.renderer = self._ask("info")

    def _ask(self, command: str) -> str:
        self.proc.stdin.write(command + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            err = self.proc.stderr.read().strip().splitlines()
            raise RuntimeError(f"pyrender child failed: {err[-1] if err else 'no output'}")
        return line.strip()

    def frame(self) -> float:
        return float(self._ask("frame"))

    def render_seconds(self) -> float:
        """pyrender's whole OffscreenRenderer.render(), read-back and depth conversion included."""
        return float(self._ask("render"))

    def image(self) -> np.ndarray:
        path = Path(self._dir.name) / "peer.npy"
        self._ask(f"image {path}")
        return np.load(path)

    def close(self) -> None:
        if self.proc.poll() is None:
            try:
                self._ask("quit")
            except (RuntimeError, BrokenPipeError, OSError):
                pass
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
        self._dir.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# -- the child ---------------------------------------------------------------------------
def _child(path: str) -> int:
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import pyrender
    from OpenGL import GL

    d = np.load(path)
    w, h = (int(x) for x in d["size"])
    texture = pyrender.Texture(source=d["normal_map"], source_channels="RGB")
    material = pyrender.MetallicRoughnessMaterial(
        baseColorFactor=np.r_[d["base_color"], 1.0],
        metallicFactor=float(d["metallic"]),
        roughnessFactor=float(d["roughness"]),
        normalTexture=texture,
    )
    prim = pyrender.Primitive(
        positions=d["positions"],
        normals=d["normals"],
        texcoord_0=d["uvs"],
        indices=d["indices"].reshape(-1, 3),
        material=material,
    )
    scene = pyrender.Scene(bg_color=np.zeros(4), ambient_light=np.full(3, float(d["ambient"])))
    scene.add(pyrender.Mesh([prim]))
    cam = pyrender.PerspectiveCamera(
        yfov=np.radians(float(d["fov_y"])), aspectRatio=w / h, znear=float(d["near"]), zfar=float(d["far"])
    )
    scene.add(cam, pose=np.linalg.inv(d["view"]))
    z = d["light_dir"] / np.linalg.norm(d["light_dir"])  # a pyrender light shines along its -Z
    x = np.cross([0.0, 1.0, 0.0] if abs(z[1]) < 0.9 else [1.0, 0.0, 0.0], z)
    x /= np.linalg.norm(x)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    scene.add(pyrender.DirectionalLight(intensity=float(d["light_scale"]) * float(d["light_intensity"])), pose=pose)
    r = pyrender.OffscreenRenderer(w, h)
    inner = r._renderer  # pyrender's Renderer: its render() is the draw plus a read-back

    def resolve_only(_scene, _flags):
        fw, fh = inner._main_fb_dims
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, inner._main_fb_ms)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, inner._main_fb)
        GL.glBlitFramebuffer(0, 0, fw, fh, 0, 0, fw, fh, GL.GL_COLOR_BUFFER_BIT, GL.GL_LINEAR)
        return None

    read_back = inner._read_main_framebuffer
    color, _ = r.render(scene)  # compiles and uploads
    out = sys.stdout
    for line in sys.stdin:
        cmd = line.split()
        if not cmd:
            continue
        if cmd[0] == "info":
            out.write(GL.glGetString(GL.GL_RENDERER).decode() + "\n")
        elif cmd[0] == "frame":
            inner._read_main_framebuffer = resolve_only
            r._platform.make_current()
            start = time.perf_counter()
            inner.render(scene, pyrender.RenderFlags.OFFSCREEN)
            GL.glFinish()
            out.write(f"{time.perf_counter() - start:.9f}\n")
            inner._read_main_framebuffer = read_back
        elif cmd[0] == "render":
            start = time.perf_counter()
            color, _ = r.render(scene)
            out.write(f"{time.perf_counter() - start:.9f}\n")
        elif cmd[0] == "image":
            color, _ = r.render(scene)
            np.save(cmd[1], np.ascontiguousarray(color[:, :, :3]))
            out.write("ok\n")
        elif cmd[0] == "quit":
            out.write("bye\n")
            out.flush()
            break
        out.flush()
    r.delete()
    return 0


if __name__ == "__main__":
    raise SystemExit(_child(sys.argv[1]))
