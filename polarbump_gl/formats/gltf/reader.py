"""Minimal glTF 2.0 / GLB reader that keeps TANGENT attributes (trimesh drops them).

Conventions: glTF's bitangent is ``w * cross(N, T.xyz)`` in a UV space whose v
axis points down the image.  We flip ``v' = 1 - v`` and the renderer flips image
rows on GPU upload, so that bitangent points towards +v', which is our OpenGL
convention: tangents need only the node transform (and a handedness flip for
mirroring transforms), never a UV-related sign change.

Read beside the core: sparse accessors (gltf_sparse.py) and KHR_draco_mesh_compression
(gltf/draco.py, the `draco` extra). Not supported: MAT accessors, skins, morph targets and
texture extensions (EXT_meshopt_compression and KHR_texture_basisu get a line naming a
converter, gltf_converters.py).  Images are what Pillow gives
(a 16-bit RGB PNG arrives as 8-bit).  A zero-length NORMAL/TANGENT stays zero
rather than NaN.

Every size the file states is checked against what the file holds before anything is
allocated: a buffer's byteLength against the file, a view against its buffer, an accessor's
count x stride against its view; an accessor without a bufferView (all zeros) has at most
MAX_ZERO_COUNT elements; the node graph at most MAX_NODE_DEPTH levels and MAX_NODE_VISITS
node instances; images at most maps/decode.MAX_IMAGE_PIXELS pixels. Every failure is an
InputError naming the file and the problem.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.gltf.container import GltfMaterial, GltfPrimitive, Reader
from polarbump_gl.formats.gltf.draco import decode_primitive as decode_draco
from polarbump_gl.formats.gltf.pbr import node_light
from polarbump_gl.scene.light import PunctualLight
from polarbump_gl.vectors import unit_rows

__all__ = ["GltfMaterial", "GltfPrimitive", "read_gltf"]

_MODES = {0: "POINTS", 1: "LINES", 2: "LINE_LOOP", 3: "LINE_STRIP", 5: "TRIANGLE_STRIP", 6: "TRIANGLE_FAN"}
MAX_NODE_DEPTH = 256
MAX_NODE_VISITS = 100_000  # node instances: a node may be the child of many


def read_gltf(path) -> list[GltfPrimitive]:
    """Read every triangle primitive of the default scene, in world space."""
    return read_gltf_scene(path)[0]


def read_gltf_scene(path) -> tuple[list[GltfPrimitive], list[PunctualLight]]:
    """Every triangle primitive of the default scene and its KHR_lights_punctual lights, in world space."""
    try:
        reader = _SceneReader(Path(path))
        return reader.primitives(), reader.lights
    except KeyError as err:  # safety nets for structurally wrong JSON the checks above missed
        raise InputError(path, f"malformed glTF: missing {err}") from None
    except (TypeError, AttributeError, IndexError):
        raise InputError(path, "malformed glTF: a field holds the wrong kind of JSON value") from None
    except (ValueError, OverflowError) as err:
        raise InputError(path, f"malformed glTF: {err}") from None


class _SceneReader(Reader):
    """The scene graph: nodes, meshes and primitives, in world space."""

    visits = 0
    lights: list[PunctualLight]

    def primitives(self) -> list[GltfPrimitive]:
        self.lights = []
        out: list[GltfPrimitive] = []
        nodes = self.list_(self.doc.get("nodes", []), "nodes")
        if self.doc.get("scenes"):
            scene = self.item("scenes", self.doc.get("scene", 0), "scene")
            roots = self.list_(scene.get("nodes", []), "scene nodes")
        elif nodes:
            children = {
                c
                for n in nodes
                for c in self.list_(self.dict_(n, "node").get("children", []), "children")
                if isinstance(c, int)
            }
            roots = [i for i in range(len(nodes)) if i not in children]
        else:
            # No scene graph at all: show every mesh untransformed.
            for m in range(len(self.doc.get("meshes", []))):
                out += self.mesh_primitives(m, np.eye(4))
            return out
        for root in roots:
            self.walk(root, np.eye(4), set(), out)
        return out

    def walk(self, root: int, parent: np.ndarray, path: set, out: list):
        """Depth first from `root`, without recursion; bounded in depth and node instances."""
        stack: list[tuple[int, np.ndarray, tuple[int, ...]]] = [(root, parent, ())]
        while stack:
            index, parent, above = stack.pop()
            node = self.item("nodes", index, "node")
            if index in above:
                self.fail(f"node graph has a cycle through node {index}")
            if len(above) >= MAX_NODE_DEPTH:
                self.fail(f"node graph is more than {MAX_NODE_DEPTH} levels deep")
            self.visits += 1
            if self.visits > MAX_NODE_VISITS:
                self.fail(f"node graph expands to more than {MAX_NODE_VISITS} node instances")
            world = parent @ _local_matrix(node, index, self)
            if abs(np.linalg.det(world[:3, :3])) < 1e-300:
                continue  # a zero scale hides the node and its children (valid glTF): nothing to draw
            if "mesh" in node:
                out += self.mesh_primitives(node["mesh"], world)
            light = node_light(self, node, index, world)
            if light is not None:
                self.lights.append(light)
            children = self.list_(node.get("children", []), f"node {index} children")
            stack += [(c, world, (*above, index)) for c in reversed(children)]

    def mesh_primitives(self, mesh_index: int, world: np.ndarray) -> list[GltfPrimitive]:
        mesh = self.item("meshes", mesh_index, "mesh")
        return [
            self.primitive(p, f"mesh {mesh_index} primitive {i}", world)
            for i, p in enumerate(self.list_(mesh.get("primitives"), f"mesh {mesh_index} primitives"))
        ]

    def primitive(self, prim: dict, where: str, world: np.ndarray) -> GltfPrimitive:
        prim = self.dict_(prim, where)
        mode = prim.get("mode", 4)
        if mode != 4:
            self.fail(f"{where} uses mode {mode} ({_MODES.get(mode, '?')}); only TRIANGLES (4) is supported")
        attrs = self.dict_(prim.get("attributes"), f"{where} attributes")
        decode_draco(self, prim, where)  # KHR_draco_mesh_compression: fills the accessors it stands for
        if "POSITION" not in attrs:
            self.fail(f"{where} has no POSITION attribute")
        pos = self.attribute(attrs, "POSITION", 3, where, None)
        count = len(pos)
        m3, t = world[:3, :3], world[:3, 3]
        positions = pos @ m3.T + t
        normals = tangents = None
        if "NORMAL" in attrs:
            nrm = self.attribute(attrs, "NORMAL", 3, where, count)
            normals = unit_rows(nrm @ np.linalg.inv(m3))[0]  # row-vector form of inv(M)^T @ n
        if "TANGENT" in attrs:
            tan = self.attribute(attrs, "TANGENT", 4, where, count)
            flip = -1.0 if np.linalg.det(m3) < 0 else 1.0
            w = np.where(tan[:, 3] < 0, -1.0, 1.0) * flip
            tangents = np.column_stack([unit_rows(tan[:, :3] @ m3.T)[0], w])
        texcoords, k = [], 0
        while f"TEXCOORD_{k}" in attrs:
            uv = self.attribute(attrs, f"TEXCOORD_{k}", 2, where, count)
            texcoords.append(np.column_stack([uv[:, 0], 1.0 - uv[:, 1]]))
            k += 1
        if "indices" in prim:
            idx = self.accessor(prim["indices"])
            if idx.shape[1] != 1 or idx.dtype.kind != "i":
                self.fail(f"{where}: indices must be a SCALAR unsigned integer accessor")
            idx = idx[:, 0]
        else:
            idx = np.arange(count, dtype=np.int64)
        if len(idx) % 3:
            self.fail(f"{where}: {len(idx)} indices is not a multiple of 3")
        if len(idx) and (idx.max() >= count or idx.min() < 0):
            bad = int(idx.max() if idx.max() >= count else idx.min())
            self.fail(f"{where}: index {bad} out of range of {count} vertices")
        return GltfPrimitive(
            positions,
            normals,
            texcoords,
            tangents,
            idx.reshape(-1, 3).astype(np.int64),
            self.material(prim.get("material")),
        )


def _local_matrix(node: dict, index: int, reader: Reader) -> np.ndarray:
    if "matrix" in node:
        m = np.array(node["matrix"], dtype=np.float64)
        if m.shape != (16,) or not np.isfinite(m).all():
            reader.fail(f"node {index}: matrix must be 16 finite numbers")
        return m.reshape(4, 4).T  # glTF stores column-major
    t = np.array(node.get("translation", [0, 0, 0]), dtype=np.float64)
    q = np.array(node.get("rotation", [0, 0, 0, 1]), dtype=np.float64)
    s = np.array(node.get("scale", [1, 1, 1]), dtype=np.float64)
    if t.shape != (3,) or q.shape != (4,) or s.shape != (3,) or not np.isfinite(np.r_[t, q, s]).all():
        reader.fail(f"node {index}: bad translation/rotation/scale")
    qn = np.linalg.norm(q)
    if qn == 0:
        reader.fail(f"node {index}: rotation quaternion has zero length")
    x, y, z, w = q / qn
    rot = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    m = np.eye(4)
    m[:3, :3] = rot * s  # R @ diag(s)
    m[:3, 3] = t
    return m
