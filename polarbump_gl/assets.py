"""Procedural test geometry and normal maps, and the generator of the committed assets/.

    python -m polarbump_gl.assets [--out assets]

writes the default scene: default.obj + default.mtl (a UV sphere and a torus) and
bumps_normal.png (hemispherical bumps, 8-bit, OpenGL green-up).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image

from .mesh import Mesh

def _assets_dir() -> Path:
    """The checkout's assets/, else the copy a wheel carries as polarbump_gl/_assets."""
    here = Path(__file__).resolve().parent
    checkout = here.parent / "assets"
    return checkout if (checkout / "default.obj").is_file() or not (here / "_assets").is_dir() else here / "_assets"


ASSETS_DIR = _assets_dir()


def _grid_faces(n_u: int, n_v: int) -> np.ndarray:
    """Two CCW triangles per cell of a (n_u+1) x (n_v+1) vertex grid indexed [j * (n_u+1) + i]."""
    i, j = np.meshgrid(np.arange(n_u), np.arange(n_v))
    a = (j * (n_u + 1) + i).ravel()
    b, c, d = a + 1, a + n_u + 1, a + n_u + 2
    return np.concatenate([np.column_stack([a, b, d]), np.column_stack([a, d, c])])


def uv_sphere(radius=1.0, n_lon=96, n_lat=48, centre=(0.0, 0.0, 0.0), uv_repeat=(1.0, 1.0),
              name="uv_sphere") -> Mesh:
    """A UV sphere around +Y: u grows with beta = atan2(x, z), v grows with y.

    The seam (beta = +-pi, direction -Z) has duplicated vertices; the zero-area halves of
    the pole cells are left out.
    """
    u = np.linspace(0.0, 1.0, n_lon + 1)
    v = np.linspace(0.0, 1.0, n_lat + 1)
    uu, vv = np.meshgrid(u, v)
    beta, alpha = -np.pi + 2 * np.pi * uu, -np.pi / 2 + np.pi * vv
    n = np.stack([np.cos(alpha) * np.sin(beta), np.sin(alpha), np.cos(alpha) * np.cos(beta)], -1)
    n = n.reshape(-1, 3)
    faces = _grid_faces(n_lon, n_lat)
    row = faces // (n_lon + 1)
    bottom, top = row.min(axis=1) == 0, row.max(axis=1) == n_lat
    pole_degenerate = (bottom & (np.sum(row == 0, axis=1) == 2)) | (top & (np.sum(row == n_lat, axis=1) == 2))
    faces = faces[~pole_degenerate]
    uvs = np.column_stack([uu.ravel() * uv_repeat[0], vv.ravel() * uv_repeat[1]])
    return Mesh(n * radius + np.asarray(centre), n, uvs, faces, None, name)


def torus(major=0.8, minor=0.3, n_major=96, n_minor=48, centre=(0.0, 0.0, 0.0), uv_repeat=(1.0, 1.0),
          name="torus") -> Mesh:
    """A torus around +Y: u runs along the big circle, v around the tube."""
    u = np.linspace(0.0, 1.0, n_major + 1)
    v = np.linspace(0.0, 1.0, n_minor + 1)
    uu, vv = np.meshgrid(u, v)
    phi, theta = 2 * np.pi * uu, 2 * np.pi * vv
    ring = np.stack([np.sin(phi), np.zeros_like(phi), np.cos(phi)], -1)
    nrm = ring * np.cos(theta)[..., None] + np.array([0.0, 1.0, 0.0]) * np.sin(theta)[..., None]
    pos = ring * major + nrm * minor
    uvs = np.column_stack([uu.ravel() * uv_repeat[0], vv.ravel() * uv_repeat[1]])
    faces = _grid_faces(n_major, n_minor)
    return Mesh(pos.reshape(-1, 3) + np.asarray(centre), nrm.reshape(-1, 3), uvs, faces, None, name)


def plane(size=2.0, n=8, uv_repeat=(1.0, 1.0), name="plane") -> Mesh:
    """A square in z = 0 facing +Z: u along +X, v along +Y."""
    s = np.linspace(0.0, 1.0, n + 1)
    uu, vv = np.meshgrid(s, s)
    pos = np.column_stack([(uu.ravel() - 0.5) * size, (vv.ravel() - 0.5) * size, np.zeros(uu.size)])
    nrm = np.tile([0.0, 0.0, 1.0], (uu.size, 1))
    uvs = np.column_stack([uu.ravel() * uv_repeat[0], vv.ravel() * uv_repeat[1]])
    return Mesh(pos, nrm, uvs, _grid_faces(n, n), None, name)


def rotation(axis, degrees: float) -> np.ndarray:
    """4x4 rotation about `axis` (right-handed)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) * c + s * k + (1 - c) * np.outer(a, a)
    return m


def translation(offset) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = offset
    return m


def bump_normals(size=256, bumps=4, radius=0.42) -> np.ndarray:
    """(size, size, 3) float64 unit normals of a grid of hemispherical bumps, row 0 = top.

    Each cell holds one hemisphere of `radius` cells; x = +u (right), y = +v (image up).
    """
    c = (np.arange(size) + 0.5) / size * bumps
    fx = c % 1.0 - 0.5
    fy = -(c % 1.0 - 0.5)  # image rows run downward, +v runs up
    x, y = np.meshgrid(fx, fy)
    r2 = (x * x + y * y) / radius ** 2
    inside = r2 < 1.0
    z = np.sqrt(np.clip(1.0 - r2, 0.0, 1.0))
    n = np.stack([np.where(inside, x / radius, 0.0), np.where(inside, y / radius, 0.0),
                  np.where(inside, z, 1.0)], -1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def encode_normals_8bit(n: np.ndarray) -> Image.Image:
    t = np.clip(np.rint((n + 1.0) * 0.5 * 255.0), 0, 255).astype(np.uint8)
    return Image.fromarray(t, "RGB")


def default_meshes() -> list[Mesh]:
    sphere = uv_sphere(1.0, 96, 48, centre=(-1.15, 0.0, 0.0), uv_repeat=(6.0, 3.0), name="sphere")
    ring = torus(0.75, 0.3, 96, 48, uv_repeat=(8.0, 2.0), name="torus")
    ring = ring.transformed(translation((1.25, 0.0, 0.0)) @ rotation((1.0, 0.0, 0.0), 55.0))
    ring.name = "torus"
    return [sphere, ring]


def write_obj(path: Path, meshes: list[Mesh], mtl_name: str, material: str) -> None:
    lines = [f"# generated by python -m polarbump_gl.assets", f"mtllib {mtl_name}"]
    base = 1
    for m in meshes:
        lines += [f"o {m.name}", f"usemtl {material}"]
        lines += [f"v {x:.7g} {y:.7g} {z:.7g}" for x, y, z in m.positions]
        lines += [f"vt {u:.7g} {v:.7g}" for u, v in m.uvs]
        lines += [f"vn {x:.7g} {y:.7g} {z:.7g}" for x, y, z in m.normals]
        lines += ["f " + " ".join(f"{k}/{k}/{k}" for k in f + base) for f in m.indices]
        base += len(m.positions)
    path.write_text("\n".join(lines) + "\n")


def write_default_scene(out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    encode_normals_8bit(bump_normals(256, 4)).save(out / "bumps_normal.png", optimize=True)
    (out / "default.mtl").write_text(
        "# generated by python -m polarbump_gl.assets\n"
        "newmtl bumps\nKd 0.75 0.75 0.75\nKs 0.35 0.35 0.35\nNs 40\nnorm bumps_normal.png\n")
    write_obj(out / "default.obj", default_meshes(), "default.mtl", "bumps")
    return [out / "default.obj", out / "default.mtl", out / "bumps_normal.png"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m polarbump_gl.assets", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ASSETS_DIR, help="output folder (default: %(default)s)")
    args = ap.parse_args(argv)
    for p in write_default_scene(args.out):
        print(f"wrote {p} ({p.stat().st_size} bytes)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
