"""pyrender doing the render command's job as a user would write it, run as a plain script (no
polarbump_gl import): trimesh loads the OBJ, the normal map is a PIL image, one offscreen
frame over EGL, Pillow writes the PNG. The camera, light and size come from a JSON file that
lab/jobs/run.py writes from our scene, so both draw the same view.

    PYOPENGL_PLATFORM=egl python polarbump_gl/lab/jobs/scripts/pyrender_job.py JOB.json
"""

import json
import os
import sys

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import numpy as np  # noqa: E402
import pyrender  # noqa: E402
import trimesh  # noqa: E402
from PIL import Image  # noqa: E402

job = json.loads(open(sys.argv[1]).read())
w, h = job["size"]
tm = trimesh.load(job["mesh"], force="mesh")
texture = pyrender.Texture(source=Image.open(job["normal_map"]).convert("RGB"), source_channels="RGB")
material = pyrender.MetallicRoughnessMaterial(
    baseColorFactor=job["base_color"] + [1.0], metallicFactor=0.0, roughnessFactor=0.5, normalTexture=texture
)
scene = pyrender.Scene(bg_color=[0.12, 0.12, 0.14, 1.0], ambient_light=np.full(3, 0.08))
scene.add(pyrender.Mesh.from_trimesh(tm, material=material))
cam = pyrender.PerspectiveCamera(yfov=np.radians(job["fov_y"]), aspectRatio=w / h, znear=job["near"], zfar=job["far"])
scene.add(cam, pose=np.linalg.inv(np.array(job["view"])))
z = np.array(job["light_dir"]) / np.linalg.norm(job["light_dir"])  # a pyrender light shines along its -Z
x = np.cross([0.0, 1.0, 0.0] if abs(z[1]) < 0.9 else [1.0, 0.0, 0.0], z)
x /= np.linalg.norm(x)
pose = np.eye(4)
pose[:3, :3] = np.column_stack([x, np.cross(z, x), z])
scene.add(pyrender.DirectionalLight(intensity=3.0), pose=pose)
color, _ = pyrender.OffscreenRenderer(w, h).render(scene)
Image.fromarray(color).save(job["output"])
